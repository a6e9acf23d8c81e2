#include "pipeline/frame_stress.h"

#include "substrate/layer_plane.h"
#include "substrate/volume_metric.h"

#include <algorithm>
#include <cmath>

namespace depostress {

namespace {
void finish_set(SetStress& s) {
  s.derived = derive_fields(s.tensor);
  for (double v : s.derived.dev_norm) s.peak_dev_norm = std::max(s.peak_dev_norm, v);
}
}  // namespace

PlaneMethod plane_method_of(const OutputParams& o) {
  return o.plane_method == "fft" ? PlaneMethod::Fft : o.plane_method == "direct" ? PlaneMethod::Direct : PlaneMethod::Auto;
}

LoadModel load_model_of(const OutputParams& o, const SubstrateParams& s) {
  return {o.kernel == KernelKind::Patch ? "patch" : "point", o.patch_profile,
          o.load_components == LoadComponents::Normal ? "normal" : "all", s.model,
          s.model == "layer" ? s.thickness : 0.0, s.base};
}

std::optional<LayerSpec> layer_of(const SubstrateParams& s) {
  if (s.model != "layer") return std::nullopt;
  return LayerSpec{s.thickness, s.poisson, s.base == "smooth" ? LayerSpec::Base::Smooth : LayerSpec::Base::Bonded};
}

std::optional<PatchKernelOptions> patch_options_of(const OutputParams& o) {
  if (o.kernel != KernelKind::Patch) return std::nullopt;
  PatchKernelOptions p;
  p.profile = o.patch_profile == "hertz" ? PatchProfile::Hertz : PatchProfile::Uniform;
  p.tolerance = kMapPatchTolerance;
  return p;
}

StressEvaluator::StressEvaluator(std::vector<EvaluationSet> sets, std::optional<BoxZone> volume, double nu,
                                 PlaneMethod method, double fft_correction_radius, std::optional<PatchKernelOptions> patch,
                                 LoadComponents components)
    : sets_(std::move(sets)), volume_(volume), nu_(nu), method_(method), correction_radius_(fft_correction_radius),
      patch_(patch), components_(components) {
  fft_.resize(sets_.size());
}

std::vector<Stress> StressEvaluator::direct(const ContactLoads& loads, const std::vector<Vec3>& points) const {
  return patch_ ? superpose_patch_loads(loads, points, nu_, *patch_) : superpose_point_loads(loads, points, nu_);
}

std::vector<Stress> StressEvaluator::layer_direct(const ContactLoads& loads, const std::vector<Vec3>& points) {
  if (!patch_) return superpose_layer_loads_tabulated(loads, points, layer_table());
  if (patch_) return superpose_layer_loads(loads, points, patch_->profile, *layer_);
  ContactLoads point_loads = loads;  // the point kernel: contact radii play no part
  for (ContactLoad& l : point_loads) l.contact_radius = 0.0;
  return superpose_layer_loads(point_loads, points, PatchProfile::Uniform, *layer_);
}

void StressEvaluator::use_layer(const LayerSpec& layer) {
  layer_ = layer;
  layer_correction_.clear();
  layer_correction_.resize(sets_.size());
  volume_corrections_.clear();
  layer_table_.reset();
  layer_grids_.clear();
  layer_grids_.resize(sets_.size());
  volume_grids_.clear();
}

double StressEvaluator::layer_table_seconds() const { return layer_table_ ? layer_table_->build_seconds() : 0.0; }

const LayerCorrectionTable& StressEvaluator::layer_table() {
  if (!layer_table_) layer_table_ = std::make_unique<LayerCorrectionTable>(*layer_, components_ == LoadComponents::All);
  return *layer_table_;
}

PlaneGrid StressEvaluator::volume_grid(int k) const {
  const BoxZone& b = *volume_;
  const double hx = (b.x_max - b.x_min) / b.nx, hy = (b.y_max - b.y_min) / b.ny, hz = (b.depth_max - b.depth_min) / b.nz;
  return PlaneGrid{b.x_min + 0.5 * hx, b.y_min + 0.5 * hy, hx, hy, b.nx, b.ny, b.depth_min + (k + 0.5) * hz};
}

std::vector<Stress> StressEvaluator::layer_grid_correction(std::unique_ptr<LayerCorrectionGrid>& slot,
                                                           const PlaneGrid& grid, const ContactLoads& loads) {
  if (!slot) {
    // Gridded loads: those over any plane set or the volume box (where the loads of interest
    // lie), plus two of the grid's spacings; loads beyond are added by the table (exact).
    LayerCorrectionGridOptions o;
    o.has_load_region = true;
    double x_lo = grid.x0, x_hi = grid.x0 + (grid.nx - 1) * grid.hx, y_lo = grid.y0, y_hi = grid.y0 + (grid.ny - 1) * grid.hy;
    for (const EvaluationSet& s : sets_)
      if (s.kind == SetKind::Plane)
        for (const Vec3& p : s.points)
          x_lo = std::min(x_lo, p.x()), x_hi = std::max(x_hi, p.x()), y_lo = std::min(y_lo, p.y()), y_hi = std::max(y_hi, p.y());
    if (volume_)
      x_lo = std::min(x_lo, volume_->x_min), x_hi = std::max(x_hi, volume_->x_max), y_lo = std::min(y_lo, volume_->y_min),
      y_hi = std::max(y_hi, volume_->y_max);
    const double mx = 2.0 * grid.hx, my = 2.0 * grid.hy;
    o.load_x_min = x_lo - mx, o.load_x_max = x_hi + mx, o.load_y_min = y_lo - my, o.load_y_max = y_hi + my;
    slot = std::make_unique<LayerCorrectionGrid>(grid, layer_table(), o);
  }
  return slot->evaluate(loads);
}

std::vector<Stress> StressEvaluator::layer_correction(std::unique_ptr<LayerFftPlane>& plane, const PlaneGrid& grid,
                                                      const ContactLoads& loads) {
  if (!plane) {
    LayerPlaneOptions o;
    o.correction_only = true;
    o.tangential = components_ == LoadComponents::All;
    o.patches = patch_.has_value();
    if (patch_) o.profile = patch_->profile;
    // Loads up to 8 H beyond the grid enter the correction; farther ones are left out: the
    // correction decays like e^{-0.91 r / H} (bonded, nu = 0.3), below 1e-3 there.
    o.load_margin = 8.0 * layer_->thickness;
    plane = std::make_unique<LayerFftPlane>(grid, *layer_, o);
  }
  const PlaneGrid& g = plane->grid();
  const double m = 8.0 * layer_->thickness;
  ContactLoads near;
  for (const ContactLoad& l : loads)
    if (l.position.x() >= g.x0 - m && l.position.x() <= g.x0 + (g.nx - 1) * g.hx + m && l.position.y() >= g.y0 - m &&
        l.position.y() <= g.y0 + (g.ny - 1) * g.hy + m)
      near.push_back(l);
  return plane->evaluate(near);
}

StressEvaluator::~StressEvaluator() = default;

bool StressEvaluator::auto_uses_fft(std::size_t n_loads, std::size_t n_points) {
  // Below this much work the direct sum is already cheap (and exact).
  return n_loads >= 16 && n_points >= 1024;
}

FrameStress StressEvaluator::evaluate(const ContactLoads& loads) {
  if (components_ == LoadComponents::Normal && has_tangential_loads(loads)) return evaluate_loads(normal_part(loads));
  return evaluate_loads(loads);
}

FrameStress StressEvaluator::evaluate_loads(const ContactLoads& loads) {
  FrameStress fs;
  fs.sets.reserve(sets_.size());
  for (std::size_t k = 0; k < sets_.size(); ++k) {
    const EvaluationSet& set = sets_[k];
    SetStress s;
    const bool grid = set.kind == SetKind::Plane && set.nx >= 4 && set.ny >= 4;
    // The surface (depth 0, patch kernel) has closed forms but no FFT kernel: direct sums.
    const bool plane = grid && set.depth > 0.0;
    const bool fft = plane && (method_ == PlaneMethod::Fft ||
                               (method_ == PlaneMethod::Auto && auto_uses_fft(loads.size(), set.points.size())));
    std::vector<Stress> correction;
    if (layer_ && !grid) {
      s.tensor = layer_direct(loads, set.points);  // lines and probes on the layer, point by point
    } else {
      if (fft) {
        if (!fft_[k]) fft_[k] = std::make_unique<FftPlane>(grid_of(set), nu_, correction_radius_, patch_ ? &*patch_ : nullptr);
        s.tensor = fft_[k]->evaluate(loads);
      } else {
        s.tensor = direct(loads, set.points);
      }
      if (layer_) {  // the half-space plane plus the layer's correction plane
        correction = patch_ ? layer_correction(layer_correction_[k], grid_of(set), loads)
                            : layer_grid_correction(layer_grids_[k], grid_of(set), loads);
        for (std::size_t i = 0; i < s.tensor.size(); ++i) s.tensor[i] += correction[i];
      }
    }
    finish_set(s);
    if (set.kind == SetKind::Plane && (!layer_ || grid))
      s.peak_dev_norm = std::max(s.peak_dev_norm, peak_under_loads(set, loads, correction));
    fs.sets.push_back(std::move(s));
  }
  if (volume_) {
    // Auto judges by one layer: a small layer gains nothing from the FFT (the near-field
    // correction alone touches ~100 nodes per load).
    const std::size_t layer = static_cast<std::size_t>(volume_->nx) * volume_->ny;
    const bool fft = volume_->nx >= 4 && volume_->ny >= 4 &&
                     (method_ == PlaneMethod::Fft || (method_ == PlaneMethod::Auto && auto_uses_fft(loads.size(), layer)));
    if (fft) {
      fs.volume_metric = volume_metric_fft(loads);
    } else {
      std::vector<Stress> stress;
      if (layer_ && !patch_) {  // the half-space sums plus the correction grid of each cell layer
        stress = direct(loads, midpoints(*volume_));
        if (volume_grids_.empty()) volume_grids_.resize(static_cast<std::size_t>(volume_->nz));
        const std::size_t per = static_cast<std::size_t>(volume_->nx) * volume_->ny;
        for (int m = 0; m < volume_->nz; ++m) {
          const std::vector<Stress> c = layer_grid_correction(volume_grids_[m], volume_grid(m), loads);
          for (std::size_t i = 0; i < per; ++i) stress[m * per + i] += c[i];
        }
      } else {
        stress = layer_ ? layer_direct(loads, midpoints(*volume_)) : direct(loads, midpoints(*volume_));
      }
      std::vector<double> e(stress.size());
      for (std::size_t i = 0; i < e.size(); ++i) e[i] = deviatoric_energy(stress[i]);
      fs.volume_metric = volume_metric_from_energy(e);
    }
  }
  return fs;
}

// A map's nodes (50 mm apart on the paper scene) miss the peaks of ||s'|| under the contacts: at
// depth d a load's field peaks within ~d of the point below it. The peak of a plane is taken over
// its nodes and the points below its kPeakLoads largest loads inside its extent (direct sums:
// kPeakLoads x n_loads kernel evaluations, ~1 % of a frame's stress time). It can only raise the
// node maximum towards the true one (study_runtime_vs_error: 29 % -> see README).
PlaneGrid StressEvaluator::grid_of(const EvaluationSet& set) {
  const Vec3& p0 = set.points.front();
  const double hx = set.points[1].x() - p0.x();
  const double hy = set.points[static_cast<std::size_t>(set.nx)].y() - p0.y();
  return PlaneGrid{p0.x(), p0.y(), hx, hy, set.nx, set.ny, set.depth};
}

double StressEvaluator::peak_under_loads(const EvaluationSet& set, const ContactLoads& loads,
                                         const std::vector<Stress>& correction) const {
  constexpr std::size_t kPeakLoads = 64;
  if (loads.empty() || set.points.empty()) return 0.0;
  const Vec3& lo = set.points.front();
  const Vec3& hi = set.points.back();
  std::vector<const ContactLoad*> inside;
  for (const ContactLoad& l : loads)
    if (l.position.x() >= lo.x() && l.position.x() <= hi.x() && l.position.y() >= lo.y() && l.position.y() <= hi.y())
      inside.push_back(&l);
  const std::size_t k = std::min(kPeakLoads, inside.size());
  std::partial_sort(inside.begin(), inside.begin() + static_cast<long>(k), inside.end(),
                    [](const ContactLoad* a, const ContactLoad* b) { return a->force.z() > b->force.z(); });
  std::vector<Vec3> below;
  for (std::size_t i = 0; i < k; ++i) below.emplace_back(inside[i]->position.x(), inside[i]->position.y(), set.depth);
  std::vector<Stress> at = direct(loads, below);
  if (!correction.empty()) {
    // On the layer: plus its correction at the nearest node (smooth on the scale of the thickness).
    const PlaneGrid g = grid_of(set);
    for (std::size_t i = 0; i < k; ++i) {
      const int ix = std::clamp(static_cast<int>(std::lround((below[i].x() - g.x0) / g.hx)), 0, g.nx - 1);
      const int iy = std::clamp(static_cast<int>(std::lround((below[i].y() - g.y0) / g.hy)), 0, g.ny - 1);
      at[i] += correction[static_cast<std::size_t>(iy) * g.nx + ix];
    }
  }
  double peak = 0.0;
  for (const Stress& s : at) peak = std::max(peak, deviatoric_norm(s));
  return peak;
}

double StressEvaluator::volume_metric_fft(const ContactLoads& loads) {
  const BoxZone& b = *volume_;
  const double hx = (b.x_max - b.x_min) / b.nx, hy = (b.y_max - b.y_min) / b.ny, hz = (b.depth_max - b.depth_min) / b.nz;
  if (volume_layers_.empty()) {
    // Extend the layer grids over every plane set (where the loads of interest lie).
    double x_lo = b.x_min, x_hi = b.x_max, y_lo = b.y_min, y_hi = b.y_max;
    for (const EvaluationSet& s : sets_)
      if (s.kind == SetKind::Plane)
        for (const Vec3& p : s.points)
          x_lo = std::min(x_lo, p.x()), x_hi = std::max(x_hi, p.x()), y_lo = std::min(y_lo, p.y()), y_hi = std::max(y_hi, p.y());
    volume_offset_x_ = static_cast<int>(std::ceil((b.x_min - x_lo) / hx)) + 2;
    volume_offset_y_ = static_cast<int>(std::ceil((b.y_min - y_lo) / hy)) + 2;
    const int nx = volume_offset_x_ + b.nx + static_cast<int>(std::ceil((x_hi - b.x_max) / hx)) + 2;
    const int ny = volume_offset_y_ + b.ny + static_cast<int>(std::ceil((y_hi - b.y_max) / hy)) + 2;
    for (int k = 0; k < b.nz; ++k) {
      const PlaneGrid g{b.x_min + 0.5 * hx - volume_offset_x_ * hx, b.y_min + 0.5 * hy - volume_offset_y_ * hy, hx, hy, nx, ny,
                        b.depth_min + (k + 0.5) * hz};
      volume_layers_.push_back(std::make_unique<FftPlane>(g, nu_, correction_radius_, patch_ ? &*patch_ : nullptr));
    }
  }
  if (layer_ && patch_ && volume_corrections_.empty()) volume_corrections_.resize(volume_layers_.size());
  if (layer_ && !patch_ && volume_grids_.empty()) volume_grids_.resize(volume_layers_.size());
  double sum = 0.0;
  for (std::size_t m = 0; m < volume_layers_.size(); ++m) {
    auto& layer = volume_layers_[m];
    std::vector<Stress> s = layer->evaluate(loads);
    const int nx = layer->grid().nx;
    if (layer_ && patch_) {  // plus the layer's correction plane on the same grid
      const std::vector<Stress> c = layer_correction(volume_corrections_[m], layer->grid(), loads);
      for (std::size_t i = 0; i < s.size(); ++i) s[i] += c[i];
    } else if (layer_) {  // plus the correction grid on the box's cells
      const std::vector<Stress> c = layer_grid_correction(volume_grids_[m], volume_grid(static_cast<int>(m)), loads);
      for (int j = 0; j < b.ny; ++j)
        for (int i = 0; i < b.nx; ++i)
          s[static_cast<std::size_t>(j + volume_offset_y_) * nx + (i + volume_offset_x_)] += c[static_cast<std::size_t>(j) * b.nx + i];
    }
    for (int j = 0; j < b.ny; ++j)
      for (int i = 0; i < b.nx; ++i)
        sum += deviatoric_energy(s[static_cast<std::size_t>(j + volume_offset_y_) * nx + (i + volume_offset_x_)]);
  }
  return std::sqrt(sum / (static_cast<double>(b.nx) * b.ny * b.nz));  // (24), midpoint rule
}

std::unique_ptr<StressEvaluator> evaluator_for(const Scene& scene, std::vector<EvaluationSet> sets) {
  const OutputParams& o = scene.output;
  auto e = std::make_unique<StressEvaluator>(std::move(sets),
                                             o.volume.enabled ? std::optional<BoxZone>(volume_zone(o.volume)) : std::nullopt,
                                             scene.substrate.poisson, plane_method_of(o), o.fft_correction_radius,
                                             patch_options_of(o), o.load_components);
  if (const auto layer = layer_of(scene.substrate)) e->use_layer(*layer);
  return e;
}

}  // namespace depostress
