#include "run_comparison.h"

#include "io/hdf5_file.h"
#include "io/output_error.h"
#include "io/output_path.h"
#include "io/run_layout.h"
#include "pipeline/frame_stress.h"
#include "scene/scene_parser.h"
#include "substrate/patch_kernels.h"
#include "substrate/superposition.h"

#include <deal.II/base/mpi.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <stdexcept>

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

std::string describe(const SubstrateStack& s) {
  if (s.stack.layers.empty())
    return "the homogeneous block of " + s.file + " (E " + std::to_string(s.stack.base_youngs) + " Pa)";
  return s.stack.describe() + " (" + s.file + ")";
}

}  // namespace

void compare_run(const CompareOptions& options) { RunComparison(options).run(); }

RunComparison::RunComparison(const CompareOptions& options)
    : o_(options),
      root_(dealii::Utilities::MPI::this_mpi_process(MPI_COMM_WORLD) == 0),
      log_(std::cout, root_) {}

RunComparison::~RunComparison() = default;

void RunComparison::run() {
  read_run();
  size_block();
  build_queries();
  solve();
  compare_and_output();
}

void RunComparison::read_run() {
  run_ = std::make_unique<RunReader>(o_.run_path);
  const std::string where = "error: " + o_.run_path + ":0: ";
  scene_ = parse_scene(run_->scene_text(), o_.run_path + ":/scene");
  load_model_ = run_->load_model(&stored_model_);
  if (!stored_model_) {
    // Files written before /load_model: the scene says which kernel made the stored maps.
    load_model_.kernel = scene_.output.kernel == KernelKind::Patch ? "patch" : "point";
    load_model_.profile = scene_.output.patch_profile;
    load_model_.components = "all";
    load_model_.substrate = scene_.substrate.model;
  } else if (load_model_.substrate != scene_.substrate.model) {
    throw InputError(where + "/load_model substrate: \"" + load_model_.substrate + "\" disagrees with /scene's substrate.model = \"" +
                     scene_.substrate.model + "\" (a file edited by hand?)");
  }
  fem_profile_name_ = o_.profile.empty() ? load_model_.profile : o_.profile;
  fem_profile_ = fem_profile_name_ == "hertz" ? PatchProfile::Hertz : PatchProfile::Uniform;

  const std::vector<int> all = run_->frames();
  if (all.empty()) throw InputError(where + "/frames: the run has no frames");
  frames_ = o_.frames.empty() ? std::vector<int>{all.back()} : o_.frames;
  for (int f : frames_)
    if (std::find(all.begin(), all.end(), f) == all.end())
      throw InputError(where + "--frames: frame " + std::to_string(f) + " is not in the run (0.." + std::to_string(all.back()) + ")");
  sets_ = run_->sets();
  if (sets_.empty()) throw InputError(where + "/sets: the run declares no evaluation sets");

  // The model the run used, as `depostress stress --from` rebuilds it: the scene's substrate and
  // the stored load model (kernel, profile, components).
  SubstrateOptions model_options = substrate_options_of(scene_);
  model_options.normal_only = load_model_.components == "normal";
  model_options.patch.reset();
  if (load_model_.kernel == "patch") {
    PatchKernelOptions patch;
    patch.profile = load_model_.profile == "hertz" ? PatchProfile::Hertz : PatchProfile::Uniform;
    patch.tolerance = kMapPatchTolerance;
    model_options.patch = patch;
  }
  try {
    run_model_ = std::make_unique<SubstrateModel>(model_options, std::vector<EvaluationSet>{}, std::nullopt);
  } catch (const std::invalid_argument& e) {
    throw InputError(where + "/scene substrate: " + e.what());
  }
  halfspace_nu_ = model_options.stack.surface_poisson();

  // The FEM block's substrate: a --substrate-file, else the run's own stack (a layer or layered
  // run); a half-space run's block is the scene's homogeneous material.
  if (!o_.substrate_file.empty()) {
    stack_ = std::make_unique<SubstrateStack>(read_substrate_file(o_.substrate_file));
  } else if (scene_.substrate.model != "halfspace") {
    stack_ = std::make_unique<SubstrateStack>(substrate_of(scene_.substrate, o_.run_path + ":/scene"));
    stack_is_runs_ = true;
  }
  if (stack_) check_stack_options(*stack_, o_.depth > 0, o_.depth, o_.bottom_given, o_.bottom);

  // The loads: as stored for the run's model; for the FEM and the patch columns, the normal parts
  // only if the run's model took only those, and every contact a patch of at least 1 nm.
  for (int f : frames_) {
    ContactLoads stored = run_->contact_loads(f);
    if (!model_options.normal_only) {
      try {
        run_model_->check_loads(stored);
      } catch (const std::invalid_argument& e) {
        throw InputError(where + frame_group(f) + "/contact_loads: " + e.what());
      }
    }
    ContactLoads l = load_model_.components == "normal" ? normal_part(stored) : stored;
    for (ContactLoad& c : l) c.contact_radius = std::max(c.contact_radius, 1e-9);
    mesh_loads_.insert(mesh_loads_.end(), l.begin(), l.end());
    run_loads_.push_back(std::move(stored));
    loads_.push_back(std::move(l));
  }
}

void RunComparison::size_block() {
  double x_lo = 1e300, x_hi = -1e300, y_lo = 1e300, y_hi = -1e300, r_max = 0.0;
  std::vector<double> radii;
  for (const ContactLoad& c : mesh_loads_) {
    radii.push_back(c.contact_radius);
    r_max = std::max(r_max, c.contact_radius);
    x_lo = std::min(x_lo, c.position.x()), x_hi = std::max(x_hi, c.position.x());
    y_lo = std::min(y_lo, c.position.y()), y_hi = std::max(y_hi, c.position.y());
  }
  for (const StoredSet& s : sets_)
    for (const Vec3& x : s.points)
      x_lo = std::min(x_lo, x.x()), x_hi = std::max(x_hi, x.x()), y_lo = std::min(y_lo, x.y()), y_hi = std::max(y_hi, x.y());
  if (!radii.empty()) {
    std::nth_element(radii.begin(), radii.begin() + radii.size() / 2, radii.end());
    median_radius_ = radii[radii.size() / 2];
  }
  BlockParameters& p = p_;
  // The block's depth: --depth, else the stack's substrate.thickness, else the run's.
  p.depth = o_.depth > 0 ? o_.depth : stack_ ? stack_->block_depth : scene_.substrate.thickness;
  // Spans every point and every whole patch of the chosen frames.
  p.width = 1.02 * std::max(x_hi - x_lo, y_hi - y_lo) + 2.0 * r_max;
  p.center_x = 0.5 * (x_lo + x_hi), p.center_y = 0.5 * (y_lo + y_hi);
  p.youngs = scene_.substrate.youngs, p.poisson = scene_.substrate.poisson;
  p.degree = o_.degree, p.bottom = o_.bottom, p.profile = fem_profile_;
  p.sides = o_.bottom == BottomSupport::Rollers ? SideSupport::Rollers : SideSupport::Free;
  if (stack_) apply_substrate(*stack_, p);  // a rigid base sets the depth and the supports
  p.base_cells = o_.base_cells > 0 ? o_.base_cells : std::min(48u, static_cast<unsigned>(std::ceil(p.width / (0.5 * p.depth))));
  p.refine_target = o_.cell_size > 0 ? o_.cell_size : (median_radius_ > 0 ? 4.0 * median_radius_ : 0.25 * p.depth);
  p.local_refinements = o_.refinements;
  p.depth_grading = true;
  p.mesh_file = o_.mesh_file, p.kelly_cycles = o_.kelly_cycles, p.kelly_fraction = o_.kelly_fraction;
  // The nested meshes and their estimate (BlockElasticity::run); cells near the loads start at
  // p.refine_target.
  p.refinement.target_error = o_.target_error, p.refinement.max_dofs = o_.max_dofs, p.refinement.min_levels = o_.min_levels;
  p.refinement.verbose = true;
  // After the inputs, before the solves (minutes): an earlier comparison is not replaced silently.
  prepare_output_dir(o_.output_dir, {"compare.h5", "summary.csv"}, o_.overwrite);

  block_ = std::make_unique<BlockElasticity>(p, mesh_loads_);
  const Vec3 lo = block_->lower_corner(), hi = block_->upper_corner();
  if (stack_) check_stack_depth(*stack_, hi.z() - lo.z(), o_.mesh_file);
  log_ << "depostress-fem compare: " << o_.run_path << ", " << frames_.size() << " frame(s), block " << hi.x() - lo.x()
       << " x " << hi.y() - lo.y() << " x " << hi.z() - lo.z() << " m, bottom "
       << (p.bottom == BottomSupport::Clamped ? "clamped" : "rollers") << (o_.mesh_file.empty() ? "" : " (" + o_.mesh_file + ")")
       << "\n  FEM substrate: "
       << (stack_ ? describe(*stack_) + (stack_is_runs_ ? ", the run's own" : "")
                  : "the run's homogeneous block (E " + std::to_string(p.youngs) + " Pa, nu " + std::to_string(p.poisson) + ")")
       << "\n  run's model: " << substrate_kind_name(run_model_->kind()) << " (" << scene_.substrate.model << "), kernel "
       << load_model_.kernel << ", profile " << load_model_.profile << ", components " << load_model_.components
       << (stored_model_ ? " (/load_model)" : " (from /scene: no /load_model)") << "; half-space columns for nu "
       << halfspace_nu_ << "\n  FEM patches " << fem_profile_name_ << ", first-mesh cells near the loads " << p.refine_target
       << " m (median contact radius " << median_radius_ << " m)\n";
}

void RunComparison::build_queries() {
  const Vec3 lo = block_->lower_corner(), hi = block_->upper_corner();
  const double tol = 1e-9 * (hi.z() - lo.z());
  for (std::size_t k = 0; k < frames_.size(); ++k)
    for (std::size_t si = 0; si < sets_.size(); ++si) {
      const StoredSet& s = sets_[si];
      EstimateQuery q;
      q.load_case = k;
      Query owner{k, si, {}};
      for (std::size_t i = 0; i < s.points.size(); ++i) {
        const Vec3& x = s.points[i];
        if (x.x() >= lo.x() - tol && x.x() <= hi.x() + tol && x.y() >= lo.y() - tol && x.y() <= hi.y() + tol &&
            x.z() >= lo.z() - tol && x.z() <= hi.z() + tol)
          q.points.push_back(x), owner.index.push_back(i);
      }
      if (q.points.empty()) continue;
      if (!run_->has_stress(frames_[k], s.name))
        throw InputError("error: " + o_.run_path + ":0: " + frame_group(frames_[k]) + "/stress/" + s.name +
                         ": missing (run without --no-stress; compute it with depostress stress --from)");
      // Cells holding a point start at max(first-mesh cell, half its distance to the nearest load),
      // at most a quarter of the depth: the field varies on that scale. (A budget guard, not a
      // guarantee: --max-dofs stops the loop.)
      for (const Vec3& x : q.points) {
        double d2 = 1e300;
        for (const ContactLoad& c : loads_[k])
          d2 = std::min(d2, (x.x() - c.position.x()) * (x.x() - c.position.x()) +
                                (x.y() - c.position.y()) * (x.y() - c.position.y()) + x.z() * x.z());
        q.point_targets.push_back(std::min(std::max(p_.refine_target, 0.5 * std::sqrt(d2)), 0.25 * p_.depth));
      }
      // Scale of the set: the peak |s'| of the half-space patch superposition (FEM-independent).
      const std::vector<Stress> patch = superpose_patch_loads(loads_[k], q.points, halfspace_nu_, PatchKernelOptions{fem_profile_});
      double peak = 0.0;
      for (const Stress& x : patch) peak = std::max(peak, deviatoric_norm(x));
      q.scale = peak > 0 ? peak : 1.0;
      queries_.push_back(std::move(q)), owners_.push_back(std::move(owner));
    }
}

void RunComparison::solve() {
  // At least two meshes must fit the budget (else there is no estimate): while the first one would
  // take more than a quarter of --max-dofs (a mesh has ~3.5x the DoFs of the one before), start
  // with cells twice as wide (loads and points).
  std::vector<Vec3> all_points;
  std::vector<double> all_targets;
  for (const EstimateQuery& q : queries_) all_points.insert(all_points.end(), q.points.begin(), q.points.end());
  for (int attempt = 0;; ++attempt) {
    all_targets.clear();
    for (const EstimateQuery& q : queries_) all_targets.insert(all_targets.end(), q.point_targets.begin(), q.point_targets.end());
    const std::size_t dofs = block_->refine_grid(p_.refine_target, all_points, all_targets);
    if (dofs <= o_.max_dofs / 4 || attempt == 8 || !o_.mesh_file.empty()) break;
    log_ << "  first mesh would have " << dofs << " DoFs (> max-dofs / 4): cells near loads and points twice as wide\n";
    p_.refine_target *= 2.0;
    for (EstimateQuery& q : queries_)
      for (double& t : q.point_targets) t *= 2.0;
    block_ = std::make_unique<BlockElasticity>(p_, mesh_loads_);
  }
  const EstimateOptions& eo = block_->parameters().refinement;
  est_ = block_->run(loads_, queries_);
  log_ << "  FEM: " << est_.levels.size() << " meshes solved, finest " << est_.last_info.n_cells << " cells, "
       << est_.last_info.n_dofs << " DoFs on " << est_.last_info.n_ranks << " MPI rank(s); stopped: " << est_.stopped_by
       << " (target " << eo.target_error << ", max-dofs " << eo.max_dofs << ")\n";
  double total_fz = 0.0;
  for (const ContactLoad& c : loads_.back()) total_fz += c.force.z();
  log_ << "  applied on the finest mesh (frame " << frames_.back() << "): " << est_.last_info.applied_force[2]
       << " N of the frame's " << total_fz << " N normal; " << est_.last_info.point_loads
       << " patch(es) smaller than the top faces' quadrature spacing applied as point forces at their centres\n";
  std::filesystem::create_directories(o_.output_dir);
  if (o_.write_vtu)
    for (std::size_t k = 0; k < frames_.size(); ++k) {
      block_->solve(loads_[k]);
      block_->output_results(o_.output_dir, "fem", static_cast<unsigned>(frames_[k]));
    }
}

void RunComparison::compare_and_output() {
  if (!root_) return;
  const std::filesystem::path dir(o_.output_dir);
  h5::Handle out = h5::create_file((dir / "compare.h5").string());
  h5::create_group(out.id(), "frames");
  h5::set_attribute(out.id(), "load_model_kernel", load_model_.kernel);
  h5::set_attribute(out.id(), "load_model_profile", load_model_.profile);
  h5::set_attribute(out.id(), "load_model_components", load_model_.components);
  h5::set_attribute(out.id(), "substrate_model", std::string(substrate_kind_name(run_model_->kind())));
  h5::set_attribute(out.id(), "fem_substrate", stack_ ? stack_->stack.describe() : std::string("homogeneous block"));
  h5::set_attribute(out.id(), "fem_profile", fem_profile_name_);
  h5::set_attribute(out.id(), "fem_error_method",
                    std::string("Richardson/GCI over nested meshes refined near the loads (estimate.h)"));
  std::ofstream csv(dir / "summary.csv");
  csv << "frame,time,set,depth_min,depth_max,n_points,n_unresolved,peak_fem,peak_model,peak_patch,peak_point,peak_stored,"
         "fe_error,model_vs_fem_max,model_vs_fem_mean,model_vs_fem_peak,n_model_beyond_estimate,"
         "finite_depth_max,finite_depth_mean,near_field_max,near_field_mean,stored_vs_fem_mean,"
         "n_dofs,meshes,order,order_observed,stopped_by\n";
  log_ << std::setprecision(3) << "  model: the run's " << substrate_kind_name(run_model_->kind())
       << " model; half-space: patches as the FEM's; point: half-space point loads\n"
       << "  frame  time[s]  set      depth[m]    peak|s'| FEM / model / half-space / point [Pa]   (i) FE est"
          "  (m) model vs FEM max/mean [beyond est]  (ii) half-space vs FEM max/mean [unresolved]  (iii) near field "
          "max/mean\n";
  int last_frame = -1;
  h5::Handle fg;
  for (std::size_t qi = 0; qi < queries_.size(); ++qi) {
    const std::size_t k = owners_[qi].frame;
    const int f = frames_[k];
    const StoredSet& s = sets_[owners_[qi].set];
    const EstimateQuery& q = queries_[qi];
    const EstimatedSet& e = est_.sets[qi];
    const std::size_t n = q.points.size();
    if (f != last_frame) {
      fg = h5::create_group(out.id(), frame_group(f));
      h5::set_attribute(fg.id(), "time", run_->frame_time(f));
      last_frame = f;
    }
    // The four answers at the FEM's points: the run's model (as `stress --from`), the half-space
    // patches the FEM carries, the half-space point loads, and the maps the run stored.
    std::vector<Stress> model;
    try {
      model = run_model_->at_points(run_loads_[k], q.points);
    } catch (const std::invalid_argument& ex) {
      throw InputError("error: " + o_.run_path + ":0: " + frame_group(f) + "/" + s.name + ": " + ex.what());
    }
    const std::vector<Stress> patch = superpose_patch_loads(loads_[k], q.points, halfspace_nu_, PatchKernelOptions{fem_profile_});
    const std::vector<Stress> point = superpose_point_loads(loads_[k], q.points, halfspace_nu_);
    std::vector<Stress> stored;
    const auto all_stored = run_->stress(f, s.name);
    for (std::size_t i : owners_[qi].index) stored.push_back(all_stored[i]);
    const std::vector<double> dev_model = dev_norms(model), dev_patch = dev_norms(patch), dev_point = dev_norms(point),
                              dev_stored = dev_norms(stored);
    for (double v : dev_model)
      if (!std::isfinite(v)) throw NumericalError("compare: the run's model gave a non-finite stress on set " + s.name);
    const SetMetrics m = compare_metrics(e.dev_value, e.dev_error, dev_patch, dev_point);
    const ModelMetrics mm = model_metrics(e.dev_value, e.dev_error, dev_model);
    double peak_stored = 0, sum_stored = 0, d_lo = 1e300, d_hi = 0;
    std::vector<double> rel_stored(n);
    for (std::size_t i = 0; i < n; ++i) peak_stored = std::max(peak_stored, dev_stored[i]);
    for (std::size_t i = 0; i < n; ++i) {
      rel_stored[i] = std::abs(e.dev_value[i] - dev_stored[i]) / std::max(dev_stored[i], 0.01 * peak_stored);
      sum_stored += rel_stored[i];
      d_lo = std::min(d_lo, q.points[i].z()), d_hi = std::max(d_hi, q.points[i].z());
    }
    h5::Handle sg = h5::create_group(fg.id(), s.name);
    std::vector<double> flat_pts;
    for (const Vec3& x : q.points) flat_pts.insert(flat_pts.end(), {x.x(), x.y(), x.z()});
    h5::write_doubles(sg.id(), "points", flat_pts, n, 3, "m");
    h5::write_doubles(sg.id(), "fem_tensor", flatten(e.value), n, 6, "Pa");
    h5::write_doubles(sg.id(), "fem_error_tensor", flatten(e.error), n, 6, "Pa");
    h5::write_doubles(sg.id(), "analytic_tensor", flatten(stored), n, 6, "Pa");  // as stored in the run
    h5::write_doubles(sg.id(), "model_tensor", flatten(model), n, 6, "Pa");      // the run's model, evaluated again
    h5::write_doubles(sg.id(), "patch_tensor", flatten(patch), n, 6, "Pa");
    h5::write_doubles(sg.id(), "point_tensor", flatten(point), n, 6, "Pa");
    h5::write_doubles(sg.id(), "fem_dev_norm", e.dev_value, n, 1, "Pa");
    h5::write_doubles(sg.id(), "fem_error_dev_norm", e.dev_error, n, 1, "Pa");
    h5::write_doubles(sg.id(), "analytic_dev_norm", dev_stored, n, 1, "Pa");
    h5::write_doubles(sg.id(), "model_dev_norm", dev_model, n, 1, "Pa");
    h5::write_doubles(sg.id(), "patch_dev_norm", dev_patch, n, 1, "Pa");
    h5::write_doubles(sg.id(), "point_dev_norm", dev_point, n, 1, "Pa");
    std::vector<double> diff(n), unresolved(m.unresolved.begin(), m.unresolved.end()),
        beyond(mm.beyond.begin(), mm.beyond.end());
    for (std::size_t i = 0; i < n; ++i) diff[i] = e.dev_value[i] - dev_stored[i];
    h5::write_doubles(sg.id(), "diff_dev_norm", diff, n, 1, "Pa");
    h5::write_doubles(sg.id(), "rel_diff_dev_norm", rel_stored, n, 1, "1");
    h5::write_doubles(sg.id(), "rel_model", mm.rel_model, n, 1, "1");
    h5::write_doubles(sg.id(), "model_beyond_estimate", beyond, n, 1, "1");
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
    h5::set_attribute(sg.id(), "model_vs_fem_max", mm.max);
    h5::set_attribute(sg.id(), "model_vs_fem_mean", mm.mean);
    h5::set_attribute(sg.id(), "model_vs_fem_peak", mm.peak_relative);
    h5::set_attribute(sg.id(), "n_model_beyond_estimate", static_cast<double>(mm.n_beyond));
    h5::set_attribute(sg.id(), "finite_depth_max", m.finite_depth_max);
    h5::set_attribute(sg.id(), "finite_depth_mean", m.finite_depth_mean);
    h5::set_attribute(sg.id(), "near_field_max", m.near_field_max);
    h5::set_attribute(sg.id(), "near_field_mean", m.near_field_mean);
    h5::set_attribute(sg.id(), "n_unresolved", static_cast<double>(m.n_unresolved));
    csv << f << ',' << run_->frame_time(f) << ',' << s.name << ',' << d_lo << ',' << d_hi << ',' << n << ',' << m.n_unresolved
        << ',' << m.peak_fem << ',' << mm.peak_model << ',' << m.peak_patch << ',' << m.peak_point << ',' << peak_stored << ','
        << m.fe_error << ',' << mm.max << ',' << mm.mean << ',' << mm.peak_relative << ',' << mm.n_beyond << ','
        << m.finite_depth_max << ',' << m.finite_depth_mean << ',' << m.near_field_max << ',' << m.near_field_mean << ','
        << sum_stored / n << ',' << est_.last_info.n_dofs << ',' << est_.levels.size() << ',' << e.order << ','
        << (e.order_observed ? 1 : 0) << ',' << est_.stopped_by << '\n';
    log_ << "  " << std::setw(5) << f << "  " << std::setw(7) << run_->frame_time(f) << "  " << std::left << std::setw(8)
         << s.name << std::right << " " << std::setw(5) << d_lo << "-" << std::setw(5) << d_hi << "   " << std::setw(9)
         << m.peak_fem << " / " << std::setw(9) << mm.peak_model << " / " << std::setw(9) << m.peak_patch << " / "
         << std::setw(9) << m.peak_point << "   " << std::setw(8) << m.fe_error << "   " << std::setw(8) << mm.max << " / "
         << std::setw(8) << mm.mean << " [" << mm.n_beyond << " of " << n << "]   " << std::setw(8) << m.finite_depth_max
         << " / " << std::setw(8) << m.finite_depth_mean << " [" << m.n_unresolved << " of " << n << "]   "
         << m.near_field_max << " / " << m.near_field_mean << "\n";
    h5::flush(out.id());
  }
  csv.close();  // a write the system refused (no space, a size limit): exit 4, naming the file
  if (csv.fail()) throw_output_error((dir / "summary.csv").string(), errno);
  log_ << "  written: " << o_.output_dir << "/compare.h5, " << o_.output_dir << "/summary.csv\n";
  block_->print_timing_summary();
}

}  // namespace depostress::fem
