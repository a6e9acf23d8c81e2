#include "compare.h"

#include "io/output_path.h"

#include "estimate.h"
#include "substrate_file.h"
#include "io/hdf5_file.h"
#include "io/output_error.h"
#include "io/output_path.h"
#include "io/run_reader.h"
#include "scene/scene_parser.h"
#include "substrate/patch_kernels.h"
#include "substrate/superposition.h"

#include <deal.II/base/conditional_ostream.h>
#include <deal.II/base/mpi.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <limits>
#include <memory>

namespace depostress::fem {

namespace {

std::vector<double> flatten(const std::vector<Stress>& s) {
  std::vector<double> out;
  for (const Stress& x : s) out.insert(out.end(), {x.xx, x.yy, x.zz, x.xy, x.yz, x.zx});
  return out;
}

std::vector<double> dev_norms(const std::vector<Stress>& s) {
  std::vector<double> out;
  for (const Stress& x : s) out.push_back(deviatoric_norm(x));
  return out;
}

}  // namespace

SetMetrics compare_metrics(const std::vector<double>& fem, const std::vector<double>& fem_err,
                           const std::vector<double>& patch, const std::vector<double>& point) {
  SetMetrics m;
  const std::size_t n = fem.size();
  for (std::size_t i = 0; i < n; ++i)
    m.peak_fem = std::max(m.peak_fem, fem[i]), m.peak_patch = std::max(m.peak_patch, patch[i]),
    m.peak_point = std::max(m.peak_point, point[i]);
  const double floor = std::max(0.01 * m.peak_patch, std::numeric_limits<double>::min());
  m.rel_finite_depth.resize(n), m.rel_near_field.resize(n), m.unresolved.resize(n);
  double sum_fd = 0, sum_nf = 0;
  int resolved = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double ref = std::max(patch[i], floor);
    const double diff = std::abs(fem[i] - patch[i]);
    m.fe_error = std::max(m.fe_error, m.peak_fem > 0 ? fem_err[i] / m.peak_fem : fem_err[i]);
    m.rel_near_field[i] = std::abs(point[i] - patch[i]) / ref;
    m.near_field_max = std::max(m.near_field_max, m.rel_near_field[i]);
    sum_nf += m.rel_near_field[i];
    m.unresolved[i] = fem_err[i] > diff / 3.0;
    if (m.unresolved[i]) {
      m.rel_finite_depth[i] = std::numeric_limits<double>::quiet_NaN();
      ++m.n_unresolved;
      continue;
    }
    m.rel_finite_depth[i] = diff / ref;
    m.finite_depth_max = std::max(m.finite_depth_max, m.rel_finite_depth[i]);
    sum_fd += m.rel_finite_depth[i];
    ++resolved;
  }
  m.finite_depth_mean = resolved ? sum_fd / resolved : std::numeric_limits<double>::quiet_NaN();
  if (!resolved) m.finite_depth_max = std::numeric_limits<double>::quiet_NaN();
  m.near_field_mean = n ? sum_nf / n : 0.0;
  return m;
}

void compare_run(const CompareOptions& o) {
  const RunReader run(o.run_path);
  const Scene scene = parse_scene(run.scene_text(), o.run_path + ":/scene");
  bool stored_model = false;
  LoadModel model = run.load_model(&stored_model);
  if (!stored_model) {
    // Files written before /load_model: the scene says which kernel made the stored maps.
    model.kernel = scene.output.kernel == KernelKind::Patch ? "patch" : "point";
    model.profile = scene.output.patch_profile;
    model.components = "all";
  }
  const std::string profile_name = o.profile.empty() ? model.profile : o.profile;
  const PatchProfile profile = profile_name == "hertz" ? PatchProfile::Hertz : PatchProfile::Uniform;
  std::vector<int> frames = o.frames;
  const std::vector<int> all = run.frames();
  if (all.empty()) throw InputError("error: " + o.run_path + ":0: /frames: the run has no frames");
  if (frames.empty()) frames.push_back(all.back());
  for (int f : frames)
    if (std::find(all.begin(), all.end(), f) == all.end())
      throw InputError("error: " + o.run_path + ":0: --frames: frame " + std::to_string(f) + " is not in the run (0.." +
                       std::to_string(all.back()) + ")");
  const std::vector<StoredSet> sets = run.sets();
  if (sets.empty()) throw InputError("error: " + o.run_path + ":0: /sets: the run declares no evaluation sets");
  std::unique_ptr<SubstrateStack> stack;
  if (!o.substrate_file.empty()) {
    stack = std::make_unique<SubstrateStack>(read_substrate_file(o.substrate_file));
    check_stack_options(*stack, o.depth > 0, o.depth, o.bottom_given, o.bottom);
  } else if (scene.substrate.model != "halfspace") {
    // The FEM checks the run's own model: a layer or layered run's block takes its stack (the
    // stored maps are that model's; the patch and point columns stay the half-space's, for reference).
    stack = std::make_unique<SubstrateStack>(parse_substrate_text(run.scene_text(), o.run_path + ":/scene"));
    check_stack_options(*stack, o.depth > 0, o.depth, o.bottom_given, o.bottom);
  }
  // The block's depth: --depth, else the stack file's substrate.thickness, else the run's.
  const double default_depth = stack && stack->block_depth > 0 ? stack->block_depth : scene.substrate.thickness;
  // After the inputs, before the solves (minutes): an earlier comparison is not replaced silently.
  prepare_output_dir(o.output_dir, {"compare.h5", "summary.csv"}, o.overwrite);

  // The loads as the run superposed them: normal parts only if its model says so.
  std::vector<ContactLoads> loads;
  ContactLoads mesh_loads;
  double x_lo = 1e300, x_hi = -1e300, y_lo = 1e300, y_hi = -1e300, r_max = 0.0;
  std::vector<double> radii;
  for (int f : frames) {
    ContactLoads l = run.contact_loads(f);
    if (model.components == "normal") l = normal_part(l);
    for (ContactLoad& c : l) c.contact_radius = std::max(c.contact_radius, 1e-9);
    loads.push_back(l);
    for (const ContactLoad& c : l) {
      mesh_loads.push_back(c);
      radii.push_back(c.contact_radius);
      r_max = std::max(r_max, c.contact_radius);
      x_lo = std::min(x_lo, c.position.x()), x_hi = std::max(x_hi, c.position.x());
      y_lo = std::min(y_lo, c.position.y()), y_hi = std::max(y_hi, c.position.y());
    }
  }
  for (const StoredSet& s : sets)
    for (const Vec3& p : s.points)
      x_lo = std::min(x_lo, p.x()), x_hi = std::max(x_hi, p.x()), y_lo = std::min(y_lo, p.y()), y_hi = std::max(y_hi, p.y());
  double median_a = 0.0;
  if (!radii.empty()) {
    std::nth_element(radii.begin(), radii.begin() + radii.size() / 2, radii.end());
    median_a = radii[radii.size() / 2];
  }

  BlockParameters p;
  p.depth = o.depth > 0 ? o.depth : default_depth;
  // Spans every point and every whole patch of the chosen frames.
  p.width = 1.02 * std::max(x_hi - x_lo, y_hi - y_lo) + 2.0 * r_max;
  p.center_x = 0.5 * (x_lo + x_hi), p.center_y = 0.5 * (y_lo + y_hi);
  p.youngs = scene.substrate.youngs, p.poisson = scene.substrate.poisson;
  p.degree = o.degree, p.bottom = o.bottom, p.profile = profile;
  p.sides = o.bottom == BottomSupport::Rollers ? SideSupport::Rollers : SideSupport::Free;
  // The superpositions keep the scene's nu (what the run stored); the block takes the stack.
  const double superposition_nu = p.poisson;
  if (stack) {
    if (stack->base == SubstrateBase::HalfSpace && o.depth <= 0 && p.depth <= stack->total_thickness() * (1 + 1e-9))
      throw InputError("error: " + o.run_path + ":0: /scene substrate.thickness: the block depth " + std::to_string(p.depth) +
                       " m is not deeper than " + stack->file + "'s layers (" + std::to_string(stack->total_thickness()) +
                       " m in all): give --depth for the half-space base");
    apply_substrate(*stack, p);
  }
  p.base_cells = o.base_cells > 0 ? o.base_cells : std::min(48u, static_cast<unsigned>(std::ceil(p.width / (0.5 * p.depth))));
  p.refine_target = o.cell_size > 0 ? o.cell_size : (median_a > 0 ? 4.0 * median_a : 0.25 * p.depth);
  p.local_refinements = o.refinements;
  p.depth_grading = true;
  p.mesh_file = o.mesh_file, p.kelly_cycles = o.kelly_cycles, p.kelly_fraction = o.kelly_fraction;
  // The nested meshes and their estimate (BlockElasticity::run); cells near the loads start at
  // p.refine_target.
  p.refinement.target_error = o.target_error, p.refinement.max_dofs = o.max_dofs, p.refinement.min_levels = o.min_levels;
  p.refinement.verbose = true;
  const bool root = dealii::Utilities::MPI::this_mpi_process(MPI_COMM_WORLD) == 0;
  dealii::ConditionalOStream log(std::cout, root);

  auto block_ptr = std::make_unique<BlockElasticity>(p, mesh_loads);
  const Vec3 lo = block_ptr->lower_corner(), hi = block_ptr->upper_corner();
  if (stack) check_stack_depth(*stack, hi.z() - lo.z(), o.mesh_file);
  log << "depostress-fem compare: " << o.run_path << ", " << frames.size() << " frame(s), block " << hi.x() - lo.x()
      << " x " << hi.y() - lo.y() << " x " << hi.z() - lo.z() << " m, bottom "
      << (p.bottom == BottomSupport::Clamped ? "clamped" : "rollers") << (o.mesh_file.empty() ? "" : " (" + o.mesh_file + ")")
      << (stack ? "\n  substrate: " + std::to_string(stack->layers.size()) + " layer(s) from " + stack->file +
                      (stack->base == SubstrateBase::HalfSpace ? " over the half-space base's material"
                                                               : " on a rigid base") +
                      "; the superpositions compared with are the half-space's (scene nu)"
                : std::string())
      << "\n  run's load model: kernel " << model.kernel << ", profile " << model.profile << ", components "
      << model.components << (stored_model ? " (/load_model)" : " (from /scene: no /load_model)") << "; FEM patches "
      << profile_name << ", first-mesh cells near the loads " << p.refine_target << " m (median contact radius "
      << median_a << " m)\n";

  // One query per (frame, set): the set's points inside the block.
  std::vector<EstimateQuery> queries;
  std::vector<std::vector<std::size_t>> index;
  std::vector<std::pair<std::size_t, std::size_t>> owner;  // (frame k, set s)
  for (std::size_t k = 0; k < frames.size(); ++k)
    for (std::size_t si = 0; si < sets.size(); ++si) {
      const StoredSet& s = sets[si];
      EstimateQuery q;
      q.load_case = k;
      std::vector<std::size_t> idx;
      for (std::size_t i = 0; i < s.points.size(); ++i) {
        const Vec3& x = s.points[i];
        const double tol = 1e-9 * (hi.z() - lo.z());
        if (x.x() >= lo.x() - tol && x.x() <= hi.x() + tol && x.y() >= lo.y() - tol && x.y() <= hi.y() + tol &&
            x.z() >= lo.z() - tol && x.z() <= hi.z() + tol)
          q.points.push_back(x), idx.push_back(i);
      }
      if (q.points.empty()) continue;
      if (!run.has_stress(frames[k], s.name))
        throw InputError("error: " + o.run_path + ":0: " + frame_group(frames[k]) + "/stress/" + s.name +
                         ": missing (run without --no-stress; compute it with depostress stress --from)");
      // Cells holding a point start at max(first-mesh cell, half its distance to the nearest load),
      // at most a quarter of the depth: the field varies on that scale. (A budget guard, not a guarantee: --max-dofs stops the loop.)
      for (const Vec3& x : q.points) {
        double d2 = 1e300;
        for (const ContactLoad& c : loads[k])
          d2 = std::min(d2, (x.x() - c.position.x()) * (x.x() - c.position.x()) +
                                (x.y() - c.position.y()) * (x.y() - c.position.y()) + x.z() * x.z());
        q.point_targets.push_back(std::min(std::max(p.refine_target, 0.5 * std::sqrt(d2)), 0.25 * p.depth));
      }
      // Scale of the set: the peak |s'| of the patch superposition (a FEM-independent scale).
      const std::vector<Stress> patch = superpose_patch_loads(loads[k], q.points, superposition_nu, PatchKernelOptions{profile});
      double peak = 0.0;
      for (const Stress& x : patch) peak = std::max(peak, deviatoric_norm(x));
      q.scale = peak > 0 ? peak : 1.0;
      queries.push_back(q), index.push_back(idx), owner.emplace_back(k, si);
    }
  // At least two meshes must fit the budget (else there is no estimate): while the first one would
  // take more than a quarter of --max-dofs (a mesh has ~3.5x the DoFs of the one before), start with cells twice as wide (loads and points).
  std::vector<Vec3> all_points;
  std::vector<double> all_targets;
  for (const EstimateQuery& q : queries) all_points.insert(all_points.end(), q.points.begin(), q.points.end());
  for (int attempt = 0;; ++attempt) {
    all_targets.clear();
    for (const EstimateQuery& q : queries) all_targets.insert(all_targets.end(), q.point_targets.begin(), q.point_targets.end());
    const std::size_t dofs = block_ptr->refine_grid(p.refine_target, all_points, all_targets);
    if (dofs <= o.max_dofs / 4 || attempt == 8 || !o.mesh_file.empty()) break;
    log << "  first mesh would have " << dofs << " DoFs (> max-dofs / 4): cells near loads and points twice as wide\n";
    p.refine_target *= 2.0;
    for (EstimateQuery& q : queries)
      for (double& t : q.point_targets) t *= 2.0;
    block_ptr = std::make_unique<BlockElasticity>(p, mesh_loads);
  }
  BlockElasticity& block = *block_ptr;
  const EstimateOptions& eo = block.parameters().refinement;
  const EstimateResult est = block.run(loads, queries);
  log << "  FEM: " << est.levels.size() << " meshes solved, finest " << est.last_info.n_cells << " cells, "
      << est.last_info.n_dofs << " DoFs on " << est.last_info.n_ranks << " MPI rank(s); stopped: " << est.stopped_by
      << " (target " << eo.target_error << ", max-dofs " << eo.max_dofs << ")\n";
  double total_fz = 0.0;
  for (const ContactLoad& c : loads.back()) total_fz += c.force.z();
  log << "  applied on the finest mesh (frame " << frames.back() << "): " << est.last_info.applied_force[2] << " N of the frame's "
      << total_fz << " N normal; " << est.last_info.point_loads
      << " patch(es) smaller than the top faces' quadrature spacing applied as point forces at their centres\n";
  std::filesystem::create_directories(o.output_dir);
  if (o.write_vtu)
    for (std::size_t k = 0; k < frames.size(); ++k) {
      block.solve(loads[k]);
      block.output_results(o.output_dir, "fem", static_cast<unsigned>(frames[k]));
    }

  if (!root) return;
  h5::Handle out = h5::create_file((std::filesystem::path(o.output_dir) / "compare.h5").string());
  h5::create_group(out.id(), "frames");
  h5::set_attribute(out.id(), "load_model_kernel", model.kernel);
  h5::set_attribute(out.id(), "load_model_profile", model.profile);
  h5::set_attribute(out.id(), "load_model_components", model.components);
  h5::set_attribute(out.id(), "fem_profile", profile_name);
  h5::set_attribute(out.id(), "fem_error_method",
                    std::string("Richardson/GCI over nested meshes refined near the loads (estimate.h)"));
  std::ofstream csv(std::filesystem::path(o.output_dir) / "summary.csv");
  csv << "frame,time,set,depth_min,depth_max,n_points,n_unresolved,peak_fem,peak_patch,peak_point,peak_stored,"
         "fe_error,finite_depth_max,finite_depth_mean,near_field_max,near_field_mean,stored_vs_fem_mean,"
         "n_dofs,meshes,order,order_observed,stopped_by\n";
  log << std::setprecision(3)
      << "  frame  time[s]  set      depth[m]    peak|s'| FEM / patch / point [Pa]   (i) FE est  (ii) finite depth max/mean"
         " [unresolved]  (iii) near field max/mean\n";
  int last_frame = -1;
  h5::Handle fg;
  for (std::size_t qi = 0; qi < queries.size(); ++qi) {
    const auto [k, si] = owner[qi];
    const int f = frames[k];
    const StoredSet& s = sets[si];
    const EstimateQuery& q = queries[qi];
    const EstimatedSet& e = est.sets[qi];
    if (f != last_frame) {
      fg = h5::create_group(out.id(), frame_group(f));
      h5::set_attribute(fg.id(), "time", run.frame_time(f));
      last_frame = f;
    }
    const std::vector<Stress> patch = superpose_patch_loads(loads[k], q.points, superposition_nu, PatchKernelOptions{profile});
    const std::vector<Stress> point = superpose_point_loads(loads[k], q.points, superposition_nu);
    std::vector<Stress> stored;
    const auto all_stored = run.stress(f, s.name);
    for (std::size_t i : index[qi]) stored.push_back(all_stored[i]);
    const std::vector<double> dev_patch = dev_norms(patch), dev_point = dev_norms(point), dev_stored = dev_norms(stored);
    const SetMetrics m = compare_metrics(e.dev_value, e.dev_error, dev_patch, dev_point);
    double peak_stored = 0, sum_stored = 0, d_lo = 1e300, d_hi = 0;
    std::vector<double> rel_stored(q.points.size());
    for (std::size_t i = 0; i < q.points.size(); ++i) peak_stored = std::max(peak_stored, dev_stored[i]);
    for (std::size_t i = 0; i < q.points.size(); ++i) {
      rel_stored[i] = std::abs(e.dev_value[i] - dev_stored[i]) / std::max(dev_stored[i], 0.01 * peak_stored);
      sum_stored += rel_stored[i];
      d_lo = std::min(d_lo, q.points[i].z()), d_hi = std::max(d_hi, q.points[i].z());
    }
    const std::size_t n = q.points.size();
    h5::Handle sg = h5::create_group(fg.id(), s.name);
    std::vector<double> flat_pts;
    for (const Vec3& x : q.points) flat_pts.insert(flat_pts.end(), {x.x(), x.y(), x.z()});
    h5::write_doubles(sg.id(), "points", flat_pts, n, 3, "m");
    h5::write_doubles(sg.id(), "fem_tensor", flatten(e.value), n, 6, "Pa");
    h5::write_doubles(sg.id(), "fem_error_tensor", flatten(e.error), n, 6, "Pa");
    h5::write_doubles(sg.id(), "analytic_tensor", flatten(stored), n, 6, "Pa");  // as stored in the run
    h5::write_doubles(sg.id(), "patch_tensor", flatten(patch), n, 6, "Pa");
    h5::write_doubles(sg.id(), "point_tensor", flatten(point), n, 6, "Pa");
    h5::write_doubles(sg.id(), "fem_dev_norm", e.dev_value, n, 1, "Pa");
    h5::write_doubles(sg.id(), "fem_error_dev_norm", e.dev_error, n, 1, "Pa");
    h5::write_doubles(sg.id(), "analytic_dev_norm", dev_stored, n, 1, "Pa");
    h5::write_doubles(sg.id(), "patch_dev_norm", dev_patch, n, 1, "Pa");
    h5::write_doubles(sg.id(), "point_dev_norm", dev_point, n, 1, "Pa");
    std::vector<double> diff(n), unresolved(m.unresolved.begin(), m.unresolved.end());
    for (std::size_t i = 0; i < n; ++i) diff[i] = e.dev_value[i] - dev_stored[i];
    h5::write_doubles(sg.id(), "diff_dev_norm", diff, n, 1, "Pa");
    h5::write_doubles(sg.id(), "rel_diff_dev_norm", rel_stored, n, 1, "1");
    h5::write_doubles(sg.id(), "rel_finite_depth", m.rel_finite_depth, n, 1, "1");
    h5::write_doubles(sg.id(), "rel_near_field", m.rel_near_field, n, 1, "1");
    h5::write_doubles(sg.id(), "unresolved", unresolved, n, 1, "1");
    // Per component, FEM vs the stored maps: fem - stored, and |fem - stored| relative to the stored
    // value floored at 1 % of that component's largest magnitude on the set.
    const std::vector<double> fem_flat = flatten(e.value), an_flat = flatten(stored);
    std::vector<double> diff_t(fem_flat.size()), rel_t(fem_flat.size());
    double comp_peak[6] = {0, 0, 0, 0, 0, 0};
    for (std::size_t c = 0; c < an_flat.size(); ++c) comp_peak[c % 6] = std::max(comp_peak[c % 6], std::abs(an_flat[c]));
    for (std::size_t c = 0; c < an_flat.size(); ++c) {
      diff_t[c] = fem_flat[c] - an_flat[c];
      rel_t[c] = std::abs(diff_t[c]) / std::max(std::abs(an_flat[c]), std::max(0.01 * comp_peak[c % 6], 1e-300));
    }
    h5::write_doubles(sg.id(), "diff_tensor", diff_t, n, 6, "Pa");
    h5::write_doubles(sg.id(), "rel_diff_tensor", rel_t, n, 6, "1");
    h5::set_attribute(sg.id(), "fe_error", m.fe_error);
    h5::set_attribute(sg.id(), "finite_depth_max", m.finite_depth_max);
    h5::set_attribute(sg.id(), "finite_depth_mean", m.finite_depth_mean);
    h5::set_attribute(sg.id(), "near_field_max", m.near_field_max);
    h5::set_attribute(sg.id(), "near_field_mean", m.near_field_mean);
    h5::set_attribute(sg.id(), "n_unresolved", static_cast<double>(m.n_unresolved));
    csv << f << ',' << run.frame_time(f) << ',' << s.name << ',' << d_lo << ',' << d_hi << ',' << n << ',' << m.n_unresolved
        << ',' << m.peak_fem << ',' << m.peak_patch << ',' << m.peak_point << ',' << peak_stored << ',' << m.fe_error << ','
        << m.finite_depth_max << ',' << m.finite_depth_mean << ',' << m.near_field_max << ',' << m.near_field_mean << ','
        << sum_stored / n << ',' << est.last_info.n_dofs << ',' << est.levels.size() << ',' << e.order << ','
        << (e.order_observed ? 1 : 0) << ',' << est.stopped_by << '\n';
    log << "  " << std::setw(5) << f << "  " << std::setw(7) << run.frame_time(f) << "  " << std::left << std::setw(8)
        << s.name << std::right << " " << std::setw(5) << d_lo << "-" << std::setw(5) << d_hi << "   " << std::setw(9)
        << m.peak_fem << " / " << std::setw(9) << m.peak_patch << " / " << std::setw(9) << m.peak_point << "   "
        << std::setw(8) << m.fe_error << "   " << std::setw(8) << m.finite_depth_max << " / " << std::setw(8)
        << m.finite_depth_mean << " [" << m.n_unresolved << " of " << n << "]   " << m.near_field_max << " / "
        << m.near_field_mean << "\n";
    h5::flush(out.id());
  }
  csv.close();  // a write the system refused (no space, a size limit): exit 4, naming the file
  if (csv.fail()) throw_output_error((std::filesystem::path(o.output_dir) / "summary.csv").string(), errno);
  log << "  written: " << o.output_dir << "/compare.h5, " << o.output_dir << "/summary.csv\n";
  block.print_timing_summary();
}

}  // namespace depostress::fem
