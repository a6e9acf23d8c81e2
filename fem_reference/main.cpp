// depostress-fem: the deal.II reference for the half-space superposition.
//   single-patch  one traction patch at the centre of the top face; stresses along the axis
//   compare       the FEM block under a run.h5's contact loads against its half-space superpositions
// Both take --substrate-file S.toml: the block's substrate, a [substrate] table read by core's
// scene reader (substrate_file.h; bonded interfaces only, block_elasticity.h).
// Exit codes as depostress: 0 ok, 2 bad input, 3 numerical failure, 1 internal error.
#include "io/output_error.h"
#include "block_elasticity.h"
#include "compare.h"
#include "estimate.h"
#include "layer_solution.h"
#include "single_patch.h"
#include "substrate_file.h"
#include "substrate/patch_closed_forms.h"

#include <CLI/CLI.hpp>
#include <deal.II/base/conditional_ostream.h>
#include <deal.II/base/mpi.h>
#include <deal.II/base/timer.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <memory>
#include <sstream>

namespace ds = depostress;
namespace fem = depostress::fem;

namespace {

bool is_root() { return dealii::Utilities::MPI::this_mpi_process(MPI_COMM_WORLD) == 0; }

// Options of the block shared by both subcommands.
struct MeshOptions {
  std::string mesh_file, vtu_dir;
  std::string substrate_file;  // --substrate-file: a layered stack (substrate_file.h)
  unsigned kelly_cycles = 0;
  double kelly_fraction = 0.3;
};

struct SinglePatchOptions {
  double radius = 0.01, force = 10.0, tangential = 0.0, depth = 0.0, width = 0.0, nu = 0.3, youngs = 70e9;
  std::string profile = "uniform", bottom = "clamped", out = "single_patch.csv";
  unsigned refinements = 30, degree = 2, base_cells = 4;
  int n_points = 20;
  double cell_size = 0.0;
  bool rigid_modes = true;
  bool depth_given = false, bottom_given = false;
  fem::EstimateOptions estimate;
};

std::string describe_stack(const fem::SubstrateStack& s) {
  std::ostringstream o;
  const ds::LayerStack& stack = s.stack;
  o << std::setprecision(4) << stack.layers.size() << " layer(s) from " << s.file << ":";
  for (const ds::StackLayer& l : stack.layers) o << " [" << l.thickness << " m, E " << l.youngs << " Pa, nu " << l.poisson << "]";
  if (!stack.rigid_base())
    o << " on a half-space base (E " << stack.base_youngs << " Pa, nu " << stack.base_poisson << ") modelled by the block below";
  else
    o << " on a rigid " << (stack.base == ds::StackBase::RigidBonded ? "bonded (clamped)" : "smooth (rollers)") << " base";
  return o.str();
}

// H/a outside [0.25, 200] is outside what the reference is tested for (tests/fem).
constexpr double kMinDepthRatio = 0.25, kMaxDepthRatio = 200.0;

// Axis points: n points on [min(a/4, H/4), min(5a, H)], then 10 log-spaced ones down to the base
// z = H (the last point is the base itself).
std::vector<double> axis_depths(double a, double h, int n) {
  std::vector<double> z;
  const double lo = std::min(0.25 * a, 0.25 * h), hi = std::min(5.0 * a, h);
  for (int k = 0; k < n; ++k) z.push_back(lo + (hi - lo) * k / std::max(1, n - 1));
  if (h > hi * (1 + 1e-12))
    for (int k = 1; k <= 10; ++k) z.push_back(hi * std::pow(h / hi, k / 10.0));
  z.back() = h;
  return z;
}

int single_patch(const SinglePatchOptions& o, const MeshOptions& mesh) {
  const double a = o.radius;
  fem::BlockParameters p;
  p.mesh_file = mesh.mesh_file, p.kelly_cycles = mesh.kelly_cycles, p.kelly_fraction = mesh.kelly_fraction;
  std::unique_ptr<fem::SubstrateStack> stack;
  const fem::BottomSupport asked_bottom = o.bottom == "rollers" ? fem::BottomSupport::Rollers : fem::BottomSupport::Clamped;
  p.depth = o.depth > 0 ? o.depth : 10.0 * a;
  if (!mesh.substrate_file.empty()) {
    stack = std::make_unique<fem::SubstrateStack>(fem::read_substrate_file(mesh.substrate_file));
    fem::check_stack_options(*stack, o.depth_given, o.depth, o.bottom_given, asked_bottom);
    // A rigid base: the stack's depth.
    // A half-space base: the file's substrate.thickness (the scene's default 0.5 m when not written).
    if (!o.depth_given) p.depth = stack->rigid_base() ? stack->total_thickness() : stack->block_depth;
  }
  p.width = o.width > 0 ? o.width : std::max(20.0 * a, 8.0 * p.depth);
  if (mesh.mesh_file.empty()) {
    const double ratio = p.depth / a;
    if (ratio < kMinDepthRatio * (1 - 1e-12) || ratio > kMaxDepthRatio * (1 + 1e-12))
      throw ds::InputError("error: (command line): --depth / --radius = " + std::to_string(ratio) +
                           " is outside the tested range 0.25 <= H/a <= 200");
    if (a >= 0.5 * p.width)
      throw ds::InputError("error: (command line): the patch (radius " + std::to_string(a) +
                           " m) does not fit on the block's top face (width " + std::to_string(p.width) + " m)");
  }
  {
    const fem::BlockParameters sp = fem::single_patch_parameters(
        a, p.depth, p.width, o.nu, asked_bottom,
        o.profile == "hertz" ? fem::PatchProfile::Hertz : fem::PatchProfile::Uniform, o.cell_size);
    const std::string mesh_file = p.mesh_file;
    const unsigned kelly = p.kelly_cycles;
    const double kelly_fraction = p.kelly_fraction;
    p = sp;
    p.mesh_file = mesh_file, p.kelly_cycles = kelly, p.kelly_fraction = kelly_fraction;
  }
  p.youngs = o.youngs, p.degree = o.degree, p.base_cells = o.base_cells;
  if (stack) fem::apply_substrate(*stack, p);  // layers, the base's material or the rigid bottom
  p.local_refinements = o.refinements;
  p.rigid_body_modes = o.rigid_modes;
  // Nested meshes from cells of p.refine_target near the patch (BlockElasticity::run).
  p.refinement = o.estimate;
  p.refinement.verbose = true;
  const fem::EstimateOptions& eo = p.refinement;
  dealii::ConditionalOStream pcout(std::cout, is_root());
  ds::ContactLoads loads(1);
  loads[0].force = ds::Vec3(o.tangential, 0.0, o.force);
  loads[0].contact_radius = a;
  dealii::Timer wall;
  fem::BlockElasticity block(p, loads);
  const double h = block.upper_corner().z();  // the mesh's depth with --mesh
  if (stack) fem::check_stack_depth(*stack, h, mesh.mesh_file);

  const double p_mean = o.force / (M_PI * a * a);
  const double p_peak = p.profile == fem::PatchProfile::Hertz ? 1.5 * p_mean : p_mean;
  fem::EstimateQuery q;
  for (double z : axis_depths(a, h, o.n_points)) {
    q.points.emplace_back(0.0, 0.0, z);
    // Cells holding an axis point start at max(first cell size, z/2): the field varies on the scale of the depth.
    q.point_targets.push_back(std::max(p.refine_target, 0.5 * z));
  }
  q.scale = std::abs(p_peak) > 0 ? std::abs(p_peak) : 1.0;
  // The references below are homogeneous: with a stack, for the top layer's nu (exact only when
  // every layer and the base are one material).
  const double ref_nu = stack ? stack->stack.surface_poisson() : o.nu;
  const std::string bottom_name = p.bottom == fem::BottomSupport::Rollers ? "rollers" : "clamped";
  pcout << "depostress-fem single-patch: a = " << a << " m, H = " << h << " m (H/a = " << h / a << "), L = "
        << block.upper_corner().x() - block.lower_corner().x() << " m, bottom " << bottom_name << ", " << o.profile
        << " patch";
  if (!stack) pcout << ", nu = " << o.nu;
  pcout << "\n";
  if (stack)
    pcout << "  substrate      : " << describe_stack(*stack)
          << "\n  (the half-space and layer columns are homogeneous solutions for the top layer's nu = " << ref_nu << ")\n";
  const fem::EstimateResult r = block.run({loads}, {q});
  if (!mesh.vtu_dir.empty()) {
    std::filesystem::create_directories(mesh.vtu_dir);
    block.output_results(mesh.vtu_dir, "single_patch", 0);
  }
  if (!is_root()) return 0;
  const fem::EstimatedSet& e = r.sets[0];
  const fem::LayerBase base = p.bottom == fem::BottomSupport::Rollers ? fem::LayerBase::Smooth : fem::LayerBase::Bonded;
  std::ofstream out(o.out);
  if (!out) throw ds::InputError("error: " + o.out + ":0: (output): cannot create the output file");
  out << std::setprecision(12)
      << "z,sxx,syy,szz,sxy,syz,szx,dev_norm,err_sxx,err_syy,err_szz,err_sxy,err_syz,err_szx,err_dev_norm,"
         "halfspace_szz,halfspace_srr,layer_szz,layer_srr\n";
  double true_hs = 0.0, est_hs = 0.0, true_layer = 0.0, est_all = 0.0;
  for (std::size_t k = 0; k < q.points.size(); ++k) {
    const double z = q.points[k].z();
    const ds::Stress& s = e.value[k];
    const ds::Stress& d = e.error[k];
    const ds::AxisStress hs = p.profile == fem::PatchProfile::Hertz ? ds::hertz_on_axis(p_peak, a, z, ref_nu)
                                                                     : ds::uniform_disc_on_axis(p_peak, a, z, ref_nu);
    const ds::AxisStress layer = fem::layer_on_axis(p.profile, p_peak, a, h, z, ref_nu, base);
    out << z << ',' << s.xx << ',' << s.yy << ',' << s.zz << ',' << s.xy << ',' << s.yz << ',' << s.zx << ','
        << e.dev_value[k] << ',' << d.xx << ',' << d.yy << ',' << d.zz << ',' << d.xy << ',' << d.yz << ',' << d.zx << ','
        << e.dev_error[k] << ',' << hs.vertical << ',' << hs.radial << ',' << layer.vertical << ',' << layer.radial << '\n';
    const double est = std::max({d.xx, d.yy, d.zz}) / p_peak;
    est_all = std::max(est_all, est);
    true_layer = std::max({true_layer, std::abs(s.zz - layer.vertical) / p_peak, std::abs(s.xx - layer.radial) / p_peak,
                           std::abs(s.yy - layer.radial) / p_peak});
    if (z >= 0.25 * a * (1 - 1e-9) && z <= 5.0 * a * (1 + 1e-9)) {
      est_hs = std::max(est_hs, est);
      true_hs = std::max({true_hs, std::abs(s.zz - hs.vertical) / p_peak, std::abs(s.xx - hs.radial) / p_peak,
                          std::abs(s.yy - hs.radial) / p_peak});
    }
  }
  const fem::SolveInfo& info = r.last_info;
  const ds::AxisStress base_layer = fem::layer_on_axis(p.profile, p_peak, a, h, h, ref_nu, base);
  const ds::AxisStress base_hs = p.profile == fem::PatchProfile::Hertz ? ds::hertz_on_axis(p_peak, a, h, ref_nu)
                                                                        : ds::uniform_disc_on_axis(p_peak, a, h, ref_nu);
  const std::string peak_name = p.profile == fem::PatchProfile::Hertz ? "p0" : "p";
  pcout << std::setprecision(4) << "  final mesh     : " << info.n_cells << " cells, " << info.n_dofs << " DoFs (Q"
            << o.degree << "), " << info.n_ranks << " MPI rank(s), " << r.levels.size() << " meshes solved; stopped: "
            << r.stopped_by << " (target " << eo.target_error << ", max-dofs " << eo.max_dofs << ")\n"
            << "  applied force  : " << info.applied_force[2] << " N normal, " << info.applied_force[0]
            << " N tangential (requested " << o.force << ", " << o.tangential << ")\n"
            << "  CG iterations  : " << info.cg_iterations
            << (o.rigid_modes ? " (AMG, rigid-body modes as near-null space)" : " (AMG, translations only)") << "\n"
            << "  time           : " << wall.wall_time() << " s in all (last mesh: setup " << info.setup_seconds
            << " s, solve " << info.solve_seconds << " s)\n"
            << "  FE error est.  : max " << est_all << " of " << peak_name << " (Richardson/GCI, order " << e.order
            << (e.order_observed ? " observed" : " assumed") << ")\n"
            << "  vs half-space  : max |s - exact| / " << peak_name << " = " << true_hs << " (szz, srr on 0.25a <= z <= 5a"
            << (h < 5 * a ? ", z <= H" : "") << "; estimate there " << est_hs << ")"
            << (o.tangential != 0.0 ? " (normal part only)" : "") << "\n"
            << "  vs layer sol.  : max |s - layer| / " << peak_name << " = " << true_layer << " (all axis points, "
            << (base == fem::LayerBase::Bonded ? "bonded" : "smooth") << " base, laterally infinite layer)\n"
            << "  base z = H     : szz / " << peak_name << " = " << e.value.back().zz / p_peak << " +- "
            << e.error.back().zz / p_peak << " (layer " << base_layer.vertical / p_peak << ", half-space "
            << base_hs.vertical / p_peak << ")\n"
            << "  written        : " << o.out << "\n";
  block.print_timing_summary();
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  CLI::App app{"depostress-fem: deal.II reference model of the substrate block"};
  app.require_subcommand(1);
  SinglePatchOptions spo;
  bool no_rigid_modes = false;
  CLI::App* sp = app.add_subcommand("single-patch", "One patch at the centre of the top face; stresses on the axis");
  sp->add_option("--radius", spo.radius, "Patch radius a [m]")->check(CLI::PositiveNumber);
  sp->add_option("--force", spo.force, "Normal force Fz [N] (> 0 presses)");
  sp->add_option("--tangential", spo.tangential, "Tangential force Fx [N]");
  sp->add_option("--profile", spo.profile, "Pressure profile")->check(CLI::IsMember({"uniform", "hertz"}));
  CLI::Option* sp_depth = sp->add_option("--depth", spo.depth, "Block depth H [m] (default 10 a; 0.25 <= H/a <= 200)")->check(CLI::NonNegativeNumber);
  sp->add_option("--width", spo.width, "Block width L [m] (default max(20 a, 8 H))")->check(CLI::NonNegativeNumber);
  CLI::Option* sp_nu = sp->add_option("--nu", spo.nu, "Poisson ratio")->check(CLI::Range(-0.999, 0.499));
  CLI::Option* sp_youngs = sp->add_option("--youngs", spo.youngs, "Young's modulus [Pa]")->check(CLI::PositiveNumber);
  CLI::Option* sp_bottom = sp->add_option("--bottom", spo.bottom, "Bottom support (rollers: sides on rollers too)")
      ->check(CLI::IsMember({"clamped", "rollers"}));
  sp->add_option("--refinements", spo.refinements, "Most geometric refinement cycles toward the patch on the first mesh");
  sp->add_option("--degree", spo.degree, "Polynomial degree")->check(CLI::Range(1, 4));
  sp->add_option("--base-cells", spo.base_cells, "Coarse cells per side")->check(CLI::Range(1, 64));
  sp->add_option("--points", spo.n_points, "Points on the axis down to min(5a, H) (10 more down to the base)")
      ->check(CLI::Range(2, 10000));
  sp->add_option("--cell-size", spo.cell_size, "Cells near the patch on the first mesh [m] (default a); halved per mesh")
      ->check(CLI::NonNegativeNumber);
  sp->add_option("--target-error", spo.estimate.target_error,
                 "Refine until the estimated FE error is below this fraction of the peak pressure (default 1e-2)")
      ->check(CLI::PositiveNumber);
  sp->add_option("--max-dofs", spo.estimate.max_dofs, "Do not solve a mesh with more DoFs (default 600000)")
      ->check(CLI::PositiveNumber);
  sp->add_option("--min-meshes", spo.estimate.min_levels, "Meshes always solved (2: assumed order; 3: observed)")
      ->check(CLI::Range(2, 8));
  sp->add_flag("--no-rigid-modes", no_rigid_modes, "Give ML only the translations as near-null space");
  sp->add_option("-o,--output", spo.out, "Output CSV (z, stresses, their error estimates, half-space and layer references)");
  MeshOptions mesh;
  auto add_mesh_options = [&mesh](CLI::App* cmd) {
    cmd->add_option("--mesh", mesh.mesh_file, "gmsh .msh of the block (faces tagged 0..5, top at z = 0; meshes/block.geo)")
        ->check(CLI::ExistingFile);
    cmd->add_option("--kelly-cycles", mesh.kelly_cycles, "Kelly-estimator refinement cycles after the geometric ones")
        ->check(CLI::Range(0, 6));
    cmd->add_option("--kelly-fraction", mesh.kelly_fraction, "Fraction of cells refined per Kelly cycle")
        ->check(CLI::Range(0.01, 1.0));
    cmd->add_option("--vtu", mesh.vtu_dir, "Write the FEM fields for ParaView (.pvtu + .vtu per rank) into this folder");
    return cmd->add_option("--substrate-file", mesh.substrate_file,
                           "TOML file with a [substrate] table of the scene's keys (model = \"halfspace\", \"layer\" or "
                           "\"layered\"; bonded interfaces only)")
        ->check(CLI::ExistingFile);
  };
  add_mesh_options(sp)->excludes(sp_nu)->excludes(sp_youngs);
  fem::CompareOptions copt;
  std::string cmp_bottom = "clamped", cmp_profile;
  CLI::App* cmp = app.add_subcommand("compare", "FEM block under a run.h5's loads vs the run's own substrate model and the half-space, per evaluation set");
  cmp->add_option("run", copt.run_path, "run.h5 of a depostress run (with stresses)")->required()->check(CLI::ExistingFile);
  cmp->add_option("--frames", copt.frames, "Frame numbers (default: the last)");
  cmp->add_option("--depth", copt.depth, "Block depth [m] (default substrate.thickness; with a rigid-base --substrate-file, the stack's)")
      ->check(CLI::NonNegativeNumber);
  cmp->add_option("--base-cells", copt.base_cells, "Coarse cells per side (default: cells of half the depth)");
  cmp->add_option("--cell-size", copt.cell_size,
                  "Cells near the loads on the first mesh [m] (default 4 x the median contact radius); halved per mesh");
  cmp->add_option("--refinements", copt.refinements, "Most geometric refinement cycles toward the loads on the first mesh");
  CLI::Option* cmp_bottom_opt = cmp->add_option("--bottom", cmp_bottom, "Bottom support (rollers: sides on rollers too)")
      ->check(CLI::IsMember({"clamped", "rollers"}));
  cmp->add_option("--profile", cmp_profile, "Patch pressure profile (default: the run's /load_model)")
      ->check(CLI::IsMember({"uniform", "hertz"}));
  cmp->add_option("--target-error", copt.target_error, "Refine until the FE estimate is below this fraction of each set's peak |s'| (default 0.02)")
      ->check(CLI::PositiveNumber);
  cmp->add_option("--max-dofs", copt.max_dofs, "Do not solve a mesh with more DoFs (default 600000)")->check(CLI::PositiveNumber);
  cmp->add_option("--min-meshes", copt.min_levels, "Meshes always solved (default 2)")->check(CLI::Range(2, 8));
  cmp->add_option("--degree", copt.degree, "Polynomial degree")->check(CLI::Range(1, 4));
  cmp->add_option("-o,--output", copt.output_dir, "Output folder")->required();
  cmp->add_flag("--overwrite", copt.overwrite, "Replace an earlier comparison's results in the output folder");
  add_mesh_options(cmp);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);  // --help
    // One line, like every other input error.
    if (is_root()) std::cerr << "error: (command line): " << e.what() << "\n";
    return 2;
  }
  try {
    if (*cmp) {
      copt.bottom = cmp_bottom == "rollers" ? fem::BottomSupport::Rollers : fem::BottomSupport::Clamped;
      copt.profile = cmp_profile;
      copt.mesh_file = mesh.mesh_file, copt.kelly_cycles = mesh.kelly_cycles, copt.kelly_fraction = mesh.kelly_fraction;
      copt.write_vtu = !mesh.vtu_dir.empty();
      copt.substrate_file = mesh.substrate_file, copt.bottom_given = cmp_bottom_opt->count() > 0;
      fem::compare_run(copt);
      return 0;
    }
    if (*sp) {
      spo.rigid_modes = !no_rigid_modes;
      spo.depth_given = sp_depth->count() > 0 && spo.depth > 0, spo.bottom_given = sp_bottom->count() > 0;
      return single_patch(spo, mesh);
    }
  } catch (const ds::InputError& e) {
    // Every rank fails the same way (the input is the same): one message, from rank 0.
    if (is_root()) std::cerr << e.what() << "\n";
    return 2;
  } catch (const std::invalid_argument& e) {
    if (is_root()) std::cerr << "error: (command line): " << e.what() << "\n";
    return 2;
  } catch (const ds::OutputError& e) {  // no space, a size limit: the path and the system's reason
    std::cerr << e.what() << "\n";
    return ds::kExitOutput;
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 3;
  }
  return 1;
}
