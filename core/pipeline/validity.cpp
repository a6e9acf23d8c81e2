#include "pipeline/validity.h"

#include "substrate/fft_plane.h"
#include "substrate/layer_plane.h"
#include "substrate/patch_kernels.h"
#include "substrate/point_kernels.h"
#include "substrate/stack_kernels.h"
#include "substrate/superposition.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>

namespace depostress {

namespace {
// Up to 64^2 nodes over the loads and a margin of the depth (where the map of this depth has its
// field), no finer than depth / 8 (the field's features at depth d are ~d wide; finer nodes only
// make the correction plane's period, ~40 d, cost more).
PlaneGrid grid_over_loads(const ContactLoads& loads, double depth, double thickness) {
  double x_lo = loads[0].position.x(), x_hi = x_lo, y_lo = loads[0].position.y(), y_hi = y_lo;
  for (const ContactLoad& l : loads)
    x_lo = std::min(x_lo, l.position.x()), x_hi = std::max(x_hi, l.position.x()),
    y_lo = std::min(y_lo, l.position.y()), y_hi = std::max(y_hi, l.position.y());
  const double margin = std::max(depth, 0.05 * thickness);
  const double wx = x_hi - x_lo + 2 * margin, wy = y_hi - y_lo + 2 * margin;
  const double h = std::max(std::max(wx, wy) / 63.0, depth / 8.0);
  const int nx = std::max(4, static_cast<int>(std::ceil(wx / h)) + 1), ny = std::max(4, static_cast<int>(std::ceil(wy / h)) + 1);
  return PlaneGrid{x_lo - margin, y_lo - margin, h, h, nx, ny, depth};
}

// The largest |a - b| of ||s'|| relative to b's peak (b: the reference).
double relative_dev_difference(const std::vector<Stress>& a, const std::vector<Stress>& b) {
  double peak = 0.0, worst = 0.0;
  for (std::size_t k = 0; k < a.size(); ++k) {
    const double d_ref = deviatoric_norm(b[k]);
    peak = std::max(peak, d_ref);
    worst = std::max(worst, std::abs(deviatoric_norm(a[k]) - d_ref));
  }
  return peak > 0.0 ? worst / peak : 0.0;
}
}  // namespace

double point_kernel_error(double depth, double a, double nu) {
  if (!(a > 0.0)) return 0.0;
  if (depth == 0.0) return 1.0;  // the point kernel is singular at the surface: no estimate holds
  const Vec3 f(0.0, 0.0, 1.0);
  PatchKernelOptions o;
  o.tolerance = 1e-9;
  double peak = 0.0, worst = 0.0;
  // 0 <= r <= 3a in steps of a/8: the error peaks on the axis or near the rim (verification/validity).
  for (int k = 0; k <= 24; ++k) {
    const double r = a * k / 8.0;
    const double patch = deviatoric_norm(patch_load(f, a, r, 0.0, depth, nu, o));
    const double point = deviatoric_norm(point_load(f, r, 0.0, depth, nu));
    peak = std::max(peak, patch);
    worst = std::max(worst, std::abs(point - patch));
  }
  return peak > 0.0 ? worst / peak : 0.0;
}

double halfspace_error(const ContactLoads& loads, double depth, double thickness, double nu,
                       const std::optional<PatchKernelOptions>& patch) {
  if (loads.empty()) return 0.0;
  if (depth > thickness) return 1.0;
  const PlaneGrid g = grid_over_loads(loads, depth, thickness);
  std::vector<Stress> hs;
  if (depth > 0.0) {
    FftPlane plane(g, nu, 6.0, patch ? &*patch : nullptr, nullptr, 4, !has_tangential_loads(loads));
    hs = plane.evaluate(loads);
  } else {  // the surface: the patch kernel's closed forms (the validator allows no other kernel there)
    hs = superpose_patch_loads(loads, g.nodes(), nu, patch ? *patch : PatchKernelOptions{});  // g.depth is 0 here
  }
  LayerPlaneOptions o;
  o.correction_only = true;
  o.image_tolerance = 1e-3;  // an estimate: periodic images at 1e-3 of the peak are plenty (and cheap)
  o.tangential = has_tangential_loads(loads);
  o.patches = patch.has_value();
  if (patch) o.profile = patch->profile;
  LayerFftPlane correction(g, LayerSpec{thickness, nu, LayerSpec::Base::Bonded}, o);
  const std::vector<Stress> corr = correction.evaluate(loads);
  std::vector<Stress> layer = hs;
  for (std::size_t k = 0; k < layer.size(); ++k) layer[k] += corr[k];
  return relative_dev_difference(hs, layer);
}

const char* finite_depth_name(FiniteDepth f) { return f == FiniteDepth::Modelled ? "modelled" : "estimated"; }

FiniteDepth finite_depth_of(const LayerStack& stack) {
  return stack.rigid_base() ? FiniteDepth::Modelled : FiniteDepth::Estimated;
}

LayerStack block_of(const LayerStack& stack, double thickness) {
  LayerStack block;
  block.base = StackBase::RigidBonded;
  for (std::size_t i = 0; i < stack.layers.size() && stack.top_of(i) < thickness; ++i) {
    StackLayer l = stack.layers[i];
    l.thickness = std::min(l.thickness, thickness - stack.top_of(i));
    block.layers.push_back(l);
  }
  const double below = thickness - stack.depth();
  if (!stack.rigid_base() && below > 0.0)  // the base's material down to the rigid base
    block.layers.push_back({below, stack.base_youngs, stack.base_poisson, LayerInterface::Bonded});
  return block;
}

std::vector<DepthError> stack_finite_depth_errors(const SubstrateOptions& model, const ContactLoads& loads,
                                                  const std::vector<double>& depths, double thickness,
                                                  double surface_depth, double min_correction_length) {
  std::vector<DepthError> out(depths.size());
  for (std::size_t k = 0; k < depths.size(); ++k) out[k] = {depths[k] > thickness ? 1.0 : 0.0, depths[k]};
  if (loads.empty()) {
    for (DepthError& e : out) e.error = 0.0;
    return out;
  }
  // Point loads: the finite depth is felt at depths ~H, where a patch's field is its force's
  // (the validity estimate needs the finite depth only, not the patches' near field).
  SubstrateOptions m = model;
  m.patch.reset();
  m.plane_method = PlaneMethod::Auto;
  SubstrateOptions block = m;
  block.stack = block_of(model.stack, thickness);
  // Where the correction length z (below the top layer) or 2 h0 - z (in it) is short, the depth
  // min_correction_length has it that long (validity.h).
  std::map<double, std::size_t> plane_of;  // evaluation depth -> plane
  std::vector<EvaluationSet> planes;
  for (std::size_t k = 0; k < depths.size(); ++k) {
    if (depths[k] > thickness) continue;
    double d = depths[k] > 0.0 ? depths[k] : surface_depth;
    if (stack_correction_length(model.stack, d) < min_correction_length) d = std::max(d, min_correction_length);
    out[k].depth = d;
    if (plane_of.count(d)) continue;
    plane_of[d] = planes.size();
    const PlaneGrid g = grid_over_loads(loads, d, thickness);
    EvaluationSet s;
    s.name = "depth_" + std::to_string(planes.size()), s.kind = SetKind::Plane, s.nx = g.nx, s.ny = g.ny, s.depth = d;
    for (int j = 0; j < g.ny; ++j)
      for (int i = 0; i < g.nx; ++i) s.points.emplace_back(g.x0 + i * g.hx, g.y0 + j * g.hy, d);
    planes.push_back(std::move(s));
  }
  // One pair of models per plane: a model's tables reach twice over all its sets, and a shallow
  // plane is narrower than a deep one (its tables are the costly ones).
  std::vector<double> error(planes.size());
  for (std::size_t p = 0; p < planes.size(); ++p) {
    SubstrateModel run_model(m, {planes[p]}, std::nullopt), block_model(block, {planes[p]}, std::nullopt);
    error[p] = relative_dev_difference(run_model.evaluate(loads).sets[0].tensor, block_model.evaluate(loads).sets[0].tensor);
  }
  for (std::size_t k = 0; k < depths.size(); ++k)
    if (depths[k] <= thickness) out[k].error = error[plane_of.at(out[k].depth)];
  return out;
}

std::vector<double> sample_depths(const std::vector<double>& point_depths, double thickness, bool as_range) {
  if (point_depths.empty()) return {};
  std::vector<double> d = point_depths;
  std::sort(d.begin(), d.end());
  d.erase(std::unique(d.begin(), d.end()), d.end());
  if (!as_range && d.size() <= 8) return d;
  const double lo = d.front(), hi = d.back();
  std::vector<double> out{lo};
  if (hi > lo) {
    for (int k = 1; k <= 3; ++k)
      if (k * thickness / 4 > lo && k * thickness / 4 < hi) out.push_back(k * thickness / 4);
    if (out.size() == 1) out.push_back(0.5 * (lo + hi));
    out.push_back(hi);
  }
  return out;
}

std::vector<SetValidity> assess_sets(const std::vector<EvaluationSet>& sets, const std::optional<BoxZone>& volume,
                                     const SubstrateOptions& model, double thickness, double contact_radius,
                                     const ContactLoads& frame_loads) {
  const ContactLoads loads = model.normal_only ? normal_part(frame_loads) : frame_loads;
  const double nu = model.stack.surface_poisson();
  const FiniteDepth finite = finite_depth_of(model.stack);
  // Each entry's depths (its range and its samples); then every distinct sample once.
  struct Entry {
    std::string name;
    double lo, hi;
    std::vector<double> samples;
    bool volume = false;
  };
  std::vector<Entry> entries;
  for (const EvaluationSet& s : sets) {
    std::vector<double> z;
    for (const Vec3& p : s.points) z.push_back(p.z());
    if (z.empty()) z.push_back(0.0);
    const std::vector<double> samples = sample_depths(z, thickness, s.kind == SetKind::Line);
    entries.push_back({s.name, samples.front(), samples.back(), samples, false});
  }
  if (volume)
    entries.push_back({kVolumeValidityName, volume->depth_min, volume->depth_max,
                       sample_depths({volume->depth_min, volume->depth_max}, thickness, true), true});
  std::vector<double> all;
  for (const Entry& e : entries) all.insert(all.end(), e.samples.begin(), e.samples.end());
  std::sort(all.begin(), all.end());
  all.erase(std::unique(all.begin(), all.end()), all.end());

  std::map<double, double> point_error;
  std::map<double, DepthError> depth_error;
  for (double z : all) point_error[z] = model.patch ? 0.0 : point_kernel_error(z, contact_radius, nu);
  if (finite == FiniteDepth::Modelled) {
    for (double z : all) depth_error[z] = {0.0, z};
  } else if (model.stack.layers.empty()) {
    for (double z : all) depth_error[z] = {halfspace_error(loads, z, thickness, nu, model.patch), z};
  } else {
    const double surface = contact_radius > 0.0 ? contact_radius : 1e-3 * thickness;
    const std::vector<DepthError> e = stack_finite_depth_errors(model, loads, all, thickness, surface, 0.25 * thickness);
    for (std::size_t k = 0; k < all.size(); ++k) depth_error[all[k]] = e[k];
  }

  std::vector<SetValidity> out;
  for (const Entry& e : entries) {
    SetValidity v;
    v.name = e.name, v.depth = e.lo, v.depth_max = e.hi, v.finite_depth = finite, v.volume = e.volume;
    v.point_kernel_depth = v.halfspace_depth = e.lo;
    for (double z : e.samples) {
      if (point_error[z] > v.point_kernel_error) v.point_kernel_error = point_error[z], v.point_kernel_depth = z;
      const DepthError& d = depth_error[z];
      if (d.error > v.halfspace_error) v.halfspace_error = d.error, v.halfspace_depth = d.depth;
    }
    out.push_back(v);
  }
  return out;
}

std::string describe_finite_depth(const LayerStack& stack, double thickness) {
  std::ostringstream s;
  s.precision(3);
  if (stack.rigid_base()) {
    s << "finite depth modelled (" << (stack.is_single_layer_on_rigid_base() ? "a layer" : "a stack") << " of "
      << stack.depth() << " m on a " << (stack.base == StackBase::RigidSmooth ? "smooth" : "bonded")
      << " rigid base)";
  } else if (stack.layers.empty()) {
    s << "finite depth estimated: the half-space against a block of substrate.thickness " << thickness
      << " m on a bonded base";
  } else {
    s << "finite depth estimated: the stack against itself with its half-space base cut at substrate.thickness "
      << thickness << " m onto a bonded base";
  }
  return s.str();
}

}  // namespace depostress
