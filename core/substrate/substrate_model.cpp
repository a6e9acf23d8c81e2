#include "substrate/substrate_model.h"

#include "substrate/layer_plane.h"
#include "substrate/stack_kernels.h"
#include "substrate/superposition.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>

namespace depostress {

namespace {
void finish_set(SetStress& s) {
  s.derived = derive_fields(s.tensor);
  for (double v : s.derived.dev_norm) s.peak_dev_norm = std::max(s.peak_dev_norm, v);
}

// The loads of interest lie over the plane sets and the volume box: their bounding box.
struct Extent {
  double x_lo = 0, x_hi = 0, y_lo = 0, y_hi = 0;
  bool empty = true;
  void add(double x, double y) {
    if (empty) x_lo = x_hi = x, y_lo = y_hi = y, empty = false;
    x_lo = std::min(x_lo, x), x_hi = std::max(x_hi, x), y_lo = std::min(y_lo, y), y_hi = std::max(y_hi, y);
  }
};
Extent planes_extent(const std::vector<EvaluationSet>& sets, const std::optional<BoxZone>& volume, bool all_sets) {
  Extent e;
  for (const EvaluationSet& s : sets)
    if (all_sets || s.kind == SetKind::Plane)
      for (const Vec3& p : s.points) e.add(p.x(), p.y());
  if (volume) e.add(volume->x_min, volume->y_min), e.add(volume->x_max, volume->y_max);
  return e;
}
}  // namespace

SubstrateOptions SubstrateOptions::half_space(double poisson, double youngs) {
  SubstrateOptions o;
  o.stack.base = StackBase::HalfSpace;
  o.stack.base_poisson = poisson;
  o.stack.base_youngs = youngs;
  return o;
}

SubstrateKind substrate_kind(const LayerStack& stack) {
  if (stack.layers.empty()) return SubstrateKind::HalfSpace;
  if (stack.is_single_layer_on_rigid_base()) return SubstrateKind::Layer;
  return SubstrateKind::Stack;
}

const char* substrate_kind_name(SubstrateKind k) {
  switch (k) {
    case SubstrateKind::HalfSpace: return "halfspace";
    case SubstrateKind::Layer: return "layer";
    case SubstrateKind::Stack: return "layered";
  }
  return "?";
}

// ---- The corrections: (substrate - half-space of the surface material) -------------------------

struct SubstrateModel::Correction {
  virtual ~Correction() = default;
  // The whole stress (half-space part included) at arbitrary points: CSV points (`stress`), and
  // by default lines and probes.
  virtual std::vector<Stress> points(const ContactLoads& loads, const std::vector<Vec3>& points) = 0;
  // The same at a run's lines and probes, where a model may take a faster method than the
  // reference `points` (its error stated where it does).
  virtual std::vector<Stress> set_points(const ContactLoads& loads, const std::vector<Vec3>& pts) { return points(loads, pts); }
  // The correction on a plane grid; `key` names the plane (sets: their index; volume layers:
  // n_sets + layer) so that its plans are made once and reused frame after frame.
  virtual std::vector<Stress> plane(std::size_t key, const PlaneGrid& grid, const ContactLoads& loads) = 0;
  // The correction on the volume box's layers (layer m: key first_key + m), layer after layer:
  // each layer's plane() unless the model has a faster way for the box.
  virtual std::vector<Stress> volume(std::size_t first_key, const std::vector<PlaneGrid>& layers, const ContactLoads& loads) {
    std::vector<Stress> out;
    for (std::size_t m = 0; m < layers.size(); ++m) {
      const std::vector<Stress> c = plane(first_key + m, layers[m], loads);
      out.insert(out.end(), c.begin(), c.end());
    }
    return out;
  }
  // The correction an FFT plane adds to its kernel (FftPlane's `correction`) so that it needs no
  // correction plane of its own, reaching from every load to every node of `grid`; null where the
  // model adds a correction plane instead.
  virtual const PointLoadCorrection* plane_kernel(const PlaneGrid&, int /*load_margin*/, const ContactLoads&) { return nullptr; }
  virtual double table_seconds() const = 0;
};

namespace {
// The correction grids of point loads: loads over any plane set or the volume box, plus two of
// the grid's spacings, are gridded; loads beyond are added by the table (exact).
LayerCorrectionGridOptions correction_grid_options(const PlaneGrid& grid, const Extent& planes) {
  LayerCorrectionGridOptions o;
  o.has_load_region = true;
  Extent e = planes;
  e.add(grid.x0, grid.y0), e.add(grid.x0 + (grid.nx - 1) * grid.hx, grid.y0 + (grid.ny - 1) * grid.hy);
  const double mx = 2.0 * grid.hx, my = 2.0 * grid.hy;
  o.load_x_min = e.x_lo - mx, o.load_x_max = e.x_hi + mx, o.load_y_min = e.y_lo - my, o.load_y_max = e.y_hi + my;
  return o;
}
}  // namespace

// One layer on a rigid base (layer_kernels.h, layer_plane.h). Point kernel: one
// LayerCorrectionTable per run, by LayerCorrectionGrid convolutions on planes and volume layers and
// by table look-ups on lines and probes (docs/layer_model.md, "Tabulated correction"). Patch
// kernel: correction planes by LayerFftPlane, lines and probes by the Hankel integrals.
struct SubstrateModel::LayerCorrection final : SubstrateModel::Correction {
  LayerSpec layer;
  std::optional<PatchKernelOptions> patch;
  bool tangential;
  Extent planes;
  std::unique_ptr<LayerCorrectionTable> table_;
  std::map<std::size_t, std::unique_ptr<LayerCorrectionGrid>> grids;
  std::map<std::size_t, std::unique_ptr<LayerFftPlane>> fft;

  LayerCorrection(const LayerSpec& l, const std::optional<PatchKernelOptions>& p, bool t, const Extent& e)
      : layer(l), patch(p), tangential(t), planes(e) {}
  const LayerCorrectionTable& table() {
    if (!table_) table_ = std::make_unique<LayerCorrectionTable>(layer, tangential);
    return *table_;
  }
  std::vector<Stress> points(const ContactLoads& loads, const std::vector<Vec3>& points) override {
    if (!patch) return superpose_layer_loads_tabulated(loads, points, table());
    return superpose_layer_loads(loads, points, patch->profile, layer);
  }
  std::vector<Stress> plane(std::size_t key, const PlaneGrid& grid, const ContactLoads& loads) override {
    if (!patch) {
      auto& slot = grids[key];
      if (!slot) slot = std::make_unique<LayerCorrectionGrid>(grid, table(), correction_grid_options(grid, planes));
      return slot->evaluate(loads);
    }
    auto& slot = fft[key];
    // Loads up to 8 H beyond the grid enter the correction; farther ones are left out: the
    // correction decays like e^{-0.91 r / H} (bonded, nu = 0.3), below 1e-3 there.
    const double m = 8.0 * layer.thickness;
    if (!slot) {
      LayerPlaneOptions o;
      o.correction_only = true;
      o.tangential = tangential;
      o.patches = true;
      o.profile = patch->profile;
      o.load_margin = m;
      slot = std::make_unique<LayerFftPlane>(grid, layer, o);
    }
    const PlaneGrid& g = slot->grid();
    ContactLoads near;
    for (const ContactLoad& l : loads)
      if (l.position.x() >= g.x0 - m && l.position.x() <= g.x0 + (g.nx - 1) * g.hx + m && l.position.y() >= g.y0 - m &&
          l.position.y() <= g.y0 + (g.ny - 1) * g.hy + m)
        near.push_back(l);
    return slot->evaluate(near);
  }
  double table_seconds() const override { return table_ ? table_->build_seconds() : 0.0; }
};

// N layers over a half-space or a rigid base (stack_kernels.h). Point kernel: one StackDepthTable
// per depth asked (the depths of one octave of delta made together); FFT planes and volume layers
// carry it in their kernel (plane_kernel), direct planes add it by LayerCorrectionGrid
// convolutions (or node by node on grids coarser than a quarter of the correction length), lines
// and probes by table look-ups. Patch kernel: the same with the table averaged over each patch
// (StackTables::patch_correction), except `stress` on CSV points (points()): the Hankel integrals.
struct SubstrateModel::StackCorrection final : SubstrateModel::Correction {
  std::optional<PatchKernelOptions> patch;
  Extent planes;
  StackTables tables;
  struct Slot {
    const StackDepthTable* table = nullptr;
    std::unique_ptr<LayerCorrectionGrid> grid;
  };
  std::map<std::size_t, Slot> grids;

  StackCorrection(const LayerStack& s, const std::optional<PatchKernelOptions>& p, bool tangential, const Extent& e)
      : patch(p), planes(e), tables(s, tangential) {
    if (!e.empty) tables.reach_over(e.x_lo, e.x_hi, e.y_lo, e.y_hi);
  }
  std::vector<Stress> points(const ContactLoads& loads, const std::vector<Vec3>& points) override {
    if (!patch) return tables.superpose(loads, points);
    StackPointOptions o;
    o.patch = *patch;
    return superpose_stack_loads(loads, points, patch->profile, tables.stack(), o);
  }
  // Patches at a run's lines and probes: the half-space's patch sums plus the tables averaged over
  // each patch (StackTables::patch_correction: within 6.3e-6 of the mean pressure of the Hankel
  // quadrature that `points` takes, at ~1 ms per load and point).
  std::vector<Stress> set_points(const ContactLoads& loads, const std::vector<Vec3>& pts) override {
    if (!patch) return tables.superpose(loads, pts);
    std::vector<Stress> out = superpose_patch_loads(loads, pts, tables.stack().surface_poisson(), *patch);
    const std::vector<Stress> c = tables.patch_correction(loads, pts, patch->profile);
    for (std::size_t i = 0; i < out.size(); ++i) out[i] += c[i];
    return out;
  }
  // The box's layers that go node by node (node_by_node) in one pass over their columns
  // (StackTables::correction_in_columns: the tables of every depth made together, each load's
  // radius and angle once per column); the others by their correction grids.
  std::vector<Stress> volume(std::size_t first_key, const std::vector<PlaneGrid>& layers, const ContactLoads& loads) override {
    if (patch || layers.empty()) return Correction::volume(first_key, layers, loads);
    const std::size_t per = static_cast<std::size_t>(layers[0].nx) * layers[0].ny;
    std::vector<Stress> out(per * layers.size());
    std::vector<std::size_t> columns_of;  // the layers summed in columns
    std::vector<Vec3> nodes;
    for (std::size_t m = 0; m < layers.size(); ++m) {
      const PlaneGrid& g = layers[m];
      if (!node_by_node(g)) {
        const std::vector<Stress> c = plane(first_key + m, g, loads);
        std::copy(c.begin(), c.end(), out.begin() + static_cast<std::ptrdiff_t>(m * per));
        continue;
      }
      columns_of.push_back(m);
      const std::vector<Vec3> layer = g.nodes();
      nodes.insert(nodes.end(), layer.begin(), layer.end());
    }
    if (columns_of.empty()) return out;
    const std::vector<Stress> c = tables.correction_in_columns(loads, nodes, per);
    for (std::size_t d = 0; d < columns_of.size(); ++d)
      std::copy(c.begin() + static_cast<std::ptrdiff_t>(d * per), c.begin() + static_cast<std::ptrdiff_t>((d + 1) * per),
                out.begin() + static_cast<std::ptrdiff_t>(columns_of[d] * per));
    return out;
  }
  // A grid coarser than a quarter of the correction's length cannot carry it (its convolution
  // would alias); a grid of at most 64 x 64 nodes costs less node by node than by its correction
  // grid (whose loads outside the grid are summed at each of its coarse nodes anyway: the coated
  // paper scene's two deepest box layers, 20 x 20 nodes, took 0.2 s by their grids against
  // ~0.1 s node by node).
  bool node_by_node(const PlaneGrid& g) const { return too_coarse(g) || static_cast<long>(g.nx) * g.ny <= 64L * 64L; }
  bool too_coarse(const PlaneGrid& g) const {
    return std::max(g.hx, g.hy) > 0.25 * stack_correction_length(tables.stack(), g.depth);
  }
  std::vector<Stress> plane(std::size_t key, const PlaneGrid& grid, const ContactLoads& loads) override {
    // A grid coarser than the correction's length cannot carry it (the convolution would alias):
    // the table at every node instead (exact to the table's error, n_nodes x n_loads look-ups).
    // Patch loads: the table averaged over each patch at every node (PointLoadCorrection::
    // patch_correction: 32 look-ups per load and node).
    if (patch || too_coarse(grid)) {
      const std::vector<Vec3> nodes = grid.nodes();
      return patch ? tables.patch_correction(loads, nodes, patch->profile) : tables.correction(loads, nodes);
    }
    // The grid samples the correction at every offset between its nodes and its load region (the
    // plane itself: the loads of interest lie over it), and adds the loads beyond that region by
    // the table at each coarse node: the table must reach from every load to the farthest node.
    const double x1 = grid.x0 + (grid.nx - 1) * grid.hx, y1 = grid.y0 + (grid.ny - 1) * grid.hy;
    const double margin = 4.0 * std::hypot(grid.hx, grid.hy) + 0.4 * stack_correction_length(tables.stack(), grid.depth);
    double reach = std::hypot(x1 - grid.x0, y1 - grid.y0) + margin;
    for (const ContactLoad& l : loads)
      reach = std::max(reach, std::hypot(std::max(std::abs(l.position.x() - grid.x0), std::abs(l.position.x() - x1)),
                                         std::max(std::abs(l.position.y() - grid.y0), std::abs(l.position.y() - y1))) +
                                  margin);
    auto& slot = grids[key];
    const StackDepthTable* table = &tables.at(grid.depth, reach);  // the same one unless the reach level changed
    if (!slot.grid || table != slot.table) {
      Extent own;
      own.add(grid.x0, grid.y0);
      own.add(x1, y1);
      slot.table = table;
      slot.grid = std::make_unique<LayerCorrectionGrid>(grid, *slot.table, correction_grid_options(grid, own));
    }
    return slot.grid->evaluate(loads);
  }
  const PointLoadCorrection* plane_kernel(const PlaneGrid& grid, int margin, const ContactLoads& loads) override {
    // The kernel's samples span every offset between the load grid and the plane; loads beyond
    // the load grid are added at every node directly.
    const double x1 = grid.x0 + (grid.nx - 1) * grid.hx, y1 = grid.y0 + (grid.ny - 1) * grid.hy;
    double reach = std::hypot((grid.nx - 1 + margin) * grid.hx, (grid.ny - 1 + margin) * grid.hy);
    for (const ContactLoad& l : loads)
      reach = std::max(reach, std::hypot(std::max(std::abs(l.position.x() - grid.x0), std::abs(l.position.x() - x1)),
                                         std::max(std::abs(l.position.y() - grid.y0), std::abs(l.position.y() - y1))));
    return &tables.at(grid.depth, reach + 2.0 * std::hypot(grid.hx, grid.hy));
  }
  double table_seconds() const override { return tables.build_seconds(); }
};

// ---- The model ---------------------------------------------------------------------------------

SubstrateModel::SubstrateModel(const SubstrateOptions& options, std::vector<EvaluationSet> sets,
                               std::optional<BoxZone> volume)
    : options_(options), kind_(substrate_kind(options.stack)), sets_(std::move(sets)), volume_(volume),
      nu_(options.stack.surface_poisson()) {
  options_.stack.validate();
  fft_.resize(sets_.size());
  const Extent planes = planes_extent(sets_, volume_, false);
  const bool tangential = !options_.normal_only;
  if (kind_ == SubstrateKind::Layer) {
    const StackLayer& l = options_.stack.layers.front();
    const LayerSpec spec{l.thickness, l.poisson,
                         options_.stack.base == StackBase::RigidSmooth ? LayerSpec::Base::Smooth : LayerSpec::Base::Bonded};
    correction_ = std::make_unique<LayerCorrection>(spec, options_.patch, tangential, planes);
  } else if (kind_ == SubstrateKind::Stack) {
    correction_ = std::make_unique<StackCorrection>(options_.stack, options_.patch, tangential, planes);
  }
  for (const EvaluationSet& s : sets_)
    for (const Vec3& p : s.points) check_point(p);
  if (volume_) {
    check_point(Vec3(volume_->x_min, volume_->y_min, volume_->depth_min));
    check_point(Vec3(volume_->x_max, volume_->y_max, volume_->depth_max));
  }
}

SubstrateModel::~SubstrateModel() = default;

void SubstrateModel::check_point(const Vec3& p) const {
  if (!(p.z() >= 0.0)) throw std::invalid_argument("depth " + std::to_string(p.z()) + " m is above the surface");
  if (options_.stack.rigid_base() && p.z() > options_.stack.depth() * (1.0 + 1e-12))
    throw std::invalid_argument("depth " + std::to_string(p.z()) + " m lies below the rigid base at " +
                                std::to_string(options_.stack.depth()) + " m");
}

void SubstrateModel::check_loads(const ContactLoads& loads) const {
  if (options_.normal_only || kind_ == SubstrateKind::HalfSpace) return;
  const int face = options_.stack.first_shear_free_face();
  if (face < 0) return;
  double fx = 0.0, fy = 0.0, scale = 0.0;
  for (const ContactLoad& l : loads) fx += l.force.x(), fy += l.force.y(), scale += l.force.norm();
  if (std::hypot(fx, fy) > 1e-12 * scale || (kind_ == SubstrateKind::Stack && has_tangential_loads(loads)))
    throw std::invalid_argument(
        "tangential loads (net " + std::to_string(fx) + ", " + std::to_string(fy) +
        " N) on a substrate whose face below layer " + std::to_string(face + 1) +
        " carries no shear (" +
        (face + 1 == static_cast<int>(options_.stack.layers.size()) && options_.stack.rigid_base() ? "a smooth base"
                                                                                                  : "a frictionless interface") +
        "): nothing holds the layers above it horizontally, they would slide; take the normal load components only");
}

double SubstrateModel::layer_table_seconds() const { return correction_ ? correction_->table_seconds() : 0.0; }

std::vector<Stress> SubstrateModel::direct(const ContactLoads& loads, const std::vector<Vec3>& points) const {
  return options_.patch ? superpose_patch_loads(loads, points, nu_, *options_.patch) : superpose_point_loads(loads, points, nu_);
}

std::vector<Stress> SubstrateModel::points_stress(const ContactLoads& loads, const std::vector<Vec3>& points) {
  return correction_ ? correction_->points(loads, points) : direct(loads, points);
}

std::vector<Stress> SubstrateModel::at_points(const ContactLoads& loads, const std::vector<Vec3>& points) {
  for (const Vec3& p : points) check_point(p);
  if (options_.normal_only && has_tangential_loads(loads)) return points_stress(normal_part(loads), points);
  check_loads(loads);
  return points_stress(loads, points);
}

PlaneGrid SubstrateModel::volume_grid(int k) const {
  const BoxZone& b = *volume_;
  const double hx = (b.x_max - b.x_min) / b.nx, hy = (b.y_max - b.y_min) / b.ny, hz = (b.depth_max - b.depth_min) / b.nz;
  return PlaneGrid{b.x_min + 0.5 * hx, b.y_min + 0.5 * hy, hx, hy, b.nx, b.ny, b.depth_min + (k + 0.5) * hz};
}

bool SubstrateModel::auto_uses_fft(std::size_t n_loads, std::size_t n_points) {
  // Below this much work the direct sum is already cheap (and exact).
  return n_loads >= 16 && n_points >= 1024;
}

FrameStress SubstrateModel::evaluate(const ContactLoads& loads) {
  if (options_.normal_only && has_tangential_loads(loads)) return evaluate_loads(normal_part(loads));
  check_loads(loads);
  return evaluate_loads(loads);
}

FrameStress SubstrateModel::evaluate_loads(const ContactLoads& loads) {
  FrameStress fs;
  fs.sets.reserve(sets_.size());
  const PlaneMethod method = options_.plane_method;
  for (std::size_t k = 0; k < sets_.size(); ++k) {
    const EvaluationSet& set = sets_[k];
    SetStress s;
    const bool grid = set.kind == SetKind::Plane && set.nx >= 4 && set.ny >= 4;
    // The surface (depth 0, patch kernel) has closed forms but no FFT kernel: direct sums.
    const bool plane = grid && set.depth > 0.0;
    const bool fft = plane && (method == PlaneMethod::Fft ||
                               (method == PlaneMethod::Auto && auto_uses_fft(loads.size(), set.points.size())));
    std::vector<Stress> correction;
    if (correction_ && !grid) {
      s.tensor = correction_->set_points(loads, set.points);  // lines and probes, point by point
    } else {
      const PointLoadCorrection* kernel = nullptr;  // the substrate's correction inside the FFT kernel
      if (fft) {
        FftPlane& p = fft_plane(fft_[k], grid_of(set), loads);
        kernel = p.correction();
        s.tensor = p.evaluate(loads);
      } else {
        s.tensor = direct(loads, set.points);
      }
      if (correction_ && !kernel) {  // the half-space plane plus the substrate's correction plane
        correction = correction_->plane(k, grid_of(set), loads);
        for (std::size_t i = 0; i < s.tensor.size(); ++i) s.tensor[i] += correction[i];
      }
    }
    finish_set(s);
    if (set.kind == SetKind::Plane && (!correction_ || grid))
      s.peak_dev_norm = std::max(s.peak_dev_norm, peak_under_loads(set, loads, correction));
    fs.sets.push_back(std::move(s));
  }
  if (volume_) {
    // Auto takes the direct sums (exact): the layers' FFT planes, each extended over the maps'
    // extent and with a near field of ~100 nodes x 16 stencil samples per load and layer, cost
    // more than the sums at every box measured (paper scene's loads, one thread: 20 x 20 x 9
    // 7.9 s against 0.21 s, 40 x 40 x 18 49.8 s against 2.1 s). plane_method = "fft" still takes them.
    const bool fft = volume_->nx >= 4 && volume_->ny >= 4 && method == PlaneMethod::Fft;
    if (fft) {
      fs.volume_metric = volume_metric_fft(loads);
    } else {
      std::vector<Stress> stress;
      // The half-space part of normal point loads in single precision (volume_metric.h: within
      // 2e-6 of the peak, against the midpoint rule's ~2.5 %); else the double sums.
      const auto halfspace = [&] {
        return !options_.patch && single_precision_suits(loads, *volume_) ? box_normal_stresses_single(loads, *volume_, nu_)
                                                                           : direct(loads, midpoints(*volume_));
      };
      // The half-space sums plus the correction grid of each cell layer (on a stack also for
      // patches: the tables averaged over each patch, not the Hankel integrals point by point).
      if (correction_ && (!options_.patch || kind_ == SubstrateKind::Stack)) {
        stress = halfspace();
        std::vector<PlaneGrid> layers;
        for (int m = 0; m < volume_->nz; ++m) layers.push_back(volume_grid(m));
        const std::vector<Stress> c = correction_->volume(sets_.size(), layers, loads);
        for (std::size_t i = 0; i < stress.size(); ++i) stress[i] += c[i];
      } else {
        stress = correction_ ? points_stress(loads, midpoints(*volume_)) : halfspace();
      }
      VolumeMetricSum sum(*volume_);
      const std::size_t per = static_cast<std::size_t>(volume_->nx) * volume_->ny;
      for (int m = 0; m < volume_->nz; ++m) sum.add_layer(stress.data() + m * per, static_cast<std::size_t>(volume_->nx));
      fs.volume_metric = sum.value();
    }
  }
  return fs;
}

// A map's nodes (50 mm apart on the paper scene) miss the peaks of ||s'|| under the contacts: at
// depth d a load's field peaks within ~d of the point below it. The peak of a plane is taken over
// its nodes and the points below its kPeakLoads largest loads inside its extent (direct sums:
// kPeakLoads x n_loads kernel evaluations, ~1 % of a frame's stress time). It can only raise the
// node maximum towards the true one (study_runtime_vs_error: 29 % -> see README).
PlaneGrid SubstrateModel::grid_of(const EvaluationSet& set) {
  const Vec3& p0 = set.points.front();
  const double hx = set.points[1].x() - p0.x();
  const double hy = set.points[static_cast<std::size_t>(set.nx)].y() - p0.y();
  return PlaneGrid{p0.x(), p0.y(), hx, hy, set.nx, set.ny, set.depth};
}

double SubstrateModel::peak_under_loads(const EvaluationSet& set, const ContactLoads& loads,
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
  // On a stack: the tables at the points (exact to the table's error; the FFT planes of a stack
  // have no separate correction plane to read).
  if (kind_ == SubstrateKind::Stack) {
    double peak = 0.0;
    for (const Stress& s : correction_->set_points(loads, below)) peak = std::max(peak, deviatoric_norm(s));
    return peak;
  }
  std::vector<Stress> at = direct(loads, below);
  if (!correction.empty()) {
    // On a layered substrate: plus its correction at the nearest node (smooth on the scale of
    // the layers).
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

// A plane's FftPlane for this frame's loads: its load grid covers them with a margin on the ladder
// 4, 6, 9, 13, ... nodes (the smallest step that covers them, up to four plane widths, beyond which
// the few far loads are summed at every node), so a spreading deposit costs a few rebuilds and a
// frame's stress depends on its own loads alone (a resumed run is bit-identical); made anew when
// the step or the substrate's table changes. The step is widened to all its FFT period holds
// (FftPlane::filled_margin): a deposit reaching a node past the paper maps' edge keeps its plane.
FftPlane& SubstrateModel::fft_plane(std::unique_ptr<FftPlane>& slot, const PlaneGrid& g, const ContactLoads& loads) {
  const int needed = FftPlane::margin_for(g, loads), cap = std::max(4, 4 * std::max(g.nx, g.ny));
  int margin = 4;
  while (margin < needed && margin < cap) margin = margin * 3 / 2;
  margin = FftPlane::filled_margin(g, std::min(margin, cap));
  const PointLoadCorrection* kernel = correction_ ? correction_->plane_kernel(g, margin, loads) : nullptr;
  if (!slot || slot->correction() != kernel || slot->load_margin() != margin)
    slot = std::make_unique<FftPlane>(g, nu_, options_.fft_correction_radius, options_.patch ? &*options_.patch : nullptr, kernel,
                                      margin, options_.normal_only);
  return *slot;
}

double SubstrateModel::volume_metric_fft(const ContactLoads& loads) {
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
    volume_layers_.resize(static_cast<std::size_t>(b.nz));
    for (int k = 0; k < b.nz; ++k)
      volume_layer_grids_.push_back(PlaneGrid{b.x_min + 0.5 * hx - volume_offset_x_ * hx, b.y_min + 0.5 * hy - volume_offset_y_ * hy,
                                              hx, hy, nx, ny, b.depth_min + (k + 0.5) * hz});
  }
  VolumeMetricSum sum(b);
  for (std::size_t m = 0; m < volume_layers_.size(); ++m) {
    auto& layer = volume_layers_[m];
    const PlaneGrid& g = volume_layer_grids_[m];
    const PointLoadCorrection* kernel = fft_plane(layer, g, loads).correction();
    std::vector<Stress> s = layer->evaluate(loads);
    const int nx = g.nx;
    if (kernel) {
      // the correction is in the kernel
    } else if (correction_ && options_.patch) {  // plus the correction plane on the same grid
      const std::vector<Stress> c = correction_->plane(sets_.size() + m, layer->grid(), loads);
      for (std::size_t i = 0; i < s.size(); ++i) s[i] += c[i];
    } else if (correction_) {  // plus the correction grid on the box's cells
      const std::vector<Stress> c = correction_->plane(sets_.size() + m, volume_grid(static_cast<int>(m)), loads);
      for (int j = 0; j < b.ny; ++j)
        for (int i = 0; i < b.nx; ++i)
          s[static_cast<std::size_t>(j + volume_offset_y_) * nx + (i + volume_offset_x_)] += c[static_cast<std::size_t>(j) * b.nx + i];
    }
    sum.add_layer(s.data() + static_cast<std::size_t>(volume_offset_y_) * nx + volume_offset_x_, static_cast<std::size_t>(nx));
  }
  return sum.value();  // (24), midpoint rule
}

}  // namespace depostress
