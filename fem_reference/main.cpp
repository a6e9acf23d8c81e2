// depostress-fem: the deal.II reference for the half-space superposition.
//   single-patch  one traction patch at the centre of the top face; stresses along the axis
// Exit codes as depostress: 0 ok, 2 bad input, 3 numerical failure, 1 internal error.
#include "block_elasticity.h"
#include "compare.h"
#include "substrate/patch_closed_forms.h"

#include <CLI/CLI.hpp>
#include <deal.II/base/mpi.h>

#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>

namespace ds = depostress;
namespace fem = depostress::fem;

namespace {

bool is_root() { return dealii::Utilities::MPI::this_mpi_process(MPI_COMM_WORLD) == 0; }

// Options of the block shared by both subcommands.
struct MeshOptions {
  std::string mesh_file, vtu_dir;
  unsigned kelly_cycles = 0;
  double kelly_fraction = 0.3;
};

int single_patch(double radius, double force, double tangential, const std::string& profile, double depth, double width,
                 double nu, double youngs, const std::string& bottom, unsigned refinements, unsigned degree,
                 unsigned base_cells, int n_points, double cell_size, bool rigid_modes, const MeshOptions& mesh,
                 const std::string& out_path) {
  fem::BlockParameters p;
  p.mesh_file = mesh.mesh_file, p.kelly_cycles = mesh.kelly_cycles, p.kelly_fraction = mesh.kelly_fraction;
  p.width = width > 0 ? width : 20.0 * radius;
  p.depth = depth > 0 ? depth : 10.0 * radius;
  p.poisson = nu, p.youngs = youngs, p.degree = degree, p.base_cells = base_cells;
  p.local_refinements = refinements;
  p.refine_target = cell_size;
  p.rigid_body_modes = rigid_modes;
  p.profile = profile == "hertz" ? fem::PatchProfile::Hertz : fem::PatchProfile::Uniform;
  p.bottom = bottom == "rollers" ? fem::BottomSupport::Rollers : fem::BottomSupport::Clamped;
  p.sides = bottom == "rollers" ? fem::SideSupport::Rollers : fem::SideSupport::Free;
  ds::ContactLoads loads(1);
  loads[0].force = ds::Vec3(tangential, 0.0, force);
  loads[0].contact_radius = radius;
  fem::BlockElasticity block(p, loads);
  const fem::SolveInfo info = block.solve(loads);

  std::vector<ds::Vec3> axis;
  for (int k = 0; k < n_points; ++k) axis.emplace_back(0.0, 0.0, radius * (0.05 + 4.0 * k / std::max(1, n_points - 1)));
  const auto stress = block.stress_at(axis);  // collective
  if (!mesh.vtu_dir.empty()) {
    std::filesystem::create_directories(mesh.vtu_dir);
    block.write_vtu(mesh.vtu_dir, "single_patch", 0);
  }
  if (!is_root()) return 0;
  std::ofstream out(out_path);
  if (!out) throw ds::InputError("error: " + out_path + ":0: (output): cannot create the output file");
  out << std::setprecision(12) << "z,sxx,syy,szz,sxy,syz,szx,dev_norm\n";
  double worst_z = 0.0, worst_r = 0.0;
  const double area = M_PI * radius * radius;
  for (std::size_t k = 0; k < axis.size(); ++k) {
    const ds::Stress& s = stress[k];
    out << axis[k].z() << ',' << s.xx << ',' << s.yy << ',' << s.zz << ',' << s.xy << ',' << s.yz << ',' << s.zx << ','
        << ds::deviatoric_norm(s) << '\n';
    const ds::AxisStress exact = p.profile == fem::PatchProfile::Hertz
                                     ? ds::hertz_on_axis(1.5 * force / area, radius, axis[k].z(), nu)
                                     : ds::uniform_disc_on_axis(force / area, radius, axis[k].z(), nu);
    const double scale = force / area;
    if (axis[k].z() >= 0.25 * radius && axis[k].z() <= 3.0 * radius) {
      worst_z = std::max(worst_z, std::abs(s.zz - exact.vertical) / scale);
      worst_r = std::max(worst_r, std::abs(s.xx - exact.radial) / scale);
    }
  }
  std::cout << "depostress-fem single-patch: " << info.n_cells << " cells, " << info.n_dofs << " DoFs (Q" << degree << "), "
            << info.n_ranks << " MPI rank(s)\n"
            << "  applied force  : " << info.applied_force[2] << " N normal, " << info.applied_force[0]
            << " N tangential (requested " << force << ", " << tangential << ")\n"
            << "  CG iterations  : " << info.cg_iterations
            << (rigid_modes ? " (AMG, rigid-body modes as near-null space)" : " (AMG, translations only)") << "\n"
            << "  time           : setup " << info.setup_seconds << " s (mesh + matrix " << info.matrix_seconds << " s), assemble " << info.assemble_seconds << " s, solve "
            << info.solve_seconds << " s\n"
            << "  vs closed form : max |szz - exact| / p_mean = " << worst_z << ", max |srr - exact| / p_mean = " << worst_r
            << " on 0.25a <= z <= 3a" << (tangential != 0.0 ? " (normal part only)" : "") << "\n"
            << "  written        : " << out_path << "\n";
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  CLI::App app{"depostress-fem: deal.II reference model of the substrate block"};
  app.require_subcommand(1);
  double radius = 0.01, force = 10.0, tangential = 0.0, depth = 0.0, width = 0.0, nu = 0.3, youngs = 70e9;
  std::string profile = "uniform", bottom = "clamped", out = "single_patch.csv";
  unsigned refinements = 4, degree = 2, base_cells = 4;
  int n_points = 40;
  double cell_size = 0.0;
  bool no_rigid_modes = false;
  CLI::App* sp = app.add_subcommand("single-patch", "One patch at the centre of the top face; stresses on the axis");
  sp->add_option("--radius", radius, "Patch radius a [m]")->check(CLI::PositiveNumber);
  sp->add_option("--force", force, "Normal force Fz [N] (> 0 presses)");
  sp->add_option("--tangential", tangential, "Tangential force Fx [N]");
  sp->add_option("--profile", profile, "Pressure profile")->check(CLI::IsMember({"uniform", "hertz"}));
  sp->add_option("--depth", depth, "Block depth H [m] (default 10 a)")->check(CLI::NonNegativeNumber);
  sp->add_option("--width", width, "Block width L [m] (default 20 a)")->check(CLI::NonNegativeNumber);
  sp->add_option("--nu", nu, "Poisson ratio")->check(CLI::Range(-0.999, 0.499));
  sp->add_option("--youngs", youngs, "Young's modulus [Pa]")->check(CLI::PositiveNumber);
  sp->add_option("--bottom", bottom, "Bottom support")->check(CLI::IsMember({"clamped", "rollers"}));
  sp->add_option("--refinements", refinements, "Local refinement cycles toward the patch");
  sp->add_option("--degree", degree, "Polynomial degree")->check(CLI::Range(1, 4));
  sp->add_option("--base-cells", base_cells, "Coarse cells per side")->check(CLI::Range(1, 64));
  sp->add_option("--points", n_points, "Points on the axis")->check(CLI::Range(2, 10000));
  sp->add_option("--cell-size", cell_size, "Refine toward the patch until cells are this small [m] (default a/2)")
      ->check(CLI::NonNegativeNumber);
  sp->add_flag("--no-rigid-modes", no_rigid_modes, "Give ML only the translations as near-null space");
  sp->add_option("-o,--output", out, "Output CSV (z,sxx,syy,szz,sxy,syz,szx,dev_norm)");
  MeshOptions mesh;
  auto add_mesh_options = [&mesh](CLI::App* cmd) {
    cmd->add_option("--mesh", mesh.mesh_file, "gmsh .msh of the block (faces tagged 0..5, top at z = 0; meshes/block.geo)")
        ->check(CLI::ExistingFile);
    cmd->add_option("--kelly-cycles", mesh.kelly_cycles, "Kelly-estimator refinement cycles after the geometric ones")
        ->check(CLI::Range(0, 6));
    cmd->add_option("--kelly-fraction", mesh.kelly_fraction, "Fraction of cells refined per Kelly cycle")
        ->check(CLI::Range(0.01, 1.0));
    cmd->add_option("--vtu", mesh.vtu_dir, "Write the FEM fields for ParaView (.pvtu + .vtu per rank) into this folder");
  };
  add_mesh_options(sp);
  fem::CompareOptions copt;
  std::string cmp_bottom = "clamped", cmp_profile = "uniform";
  CLI::App* cmp = app.add_subcommand("compare", "FEM block vs the superposition stored in a run.h5, per evaluation set");
  cmp->add_option("run", copt.run_path, "run.h5 of a depostress run (with stresses)")->required()->check(CLI::ExistingFile);
  cmp->add_option("--frames", copt.frames, "Frame numbers (default: the last)");
  cmp->add_option("--depth", copt.depth, "Block depth [m] (default substrate.thickness)")->check(CLI::NonNegativeNumber);
  cmp->add_option("--base-cells", copt.base_cells, "Coarse cells per side (default: cells of half the depth)");
  cmp->add_option("--cell-size", copt.cell_size, "Refinement target near the loads [m] (default depth/4)");
  cmp->add_option("--refinements", copt.refinements, "Refinement cycles toward the loads");
  cmp->add_option("--bottom", cmp_bottom, "Bottom support")->check(CLI::IsMember({"clamped", "rollers"}));
  cmp->add_option("--profile", cmp_profile, "Patch pressure profile")->check(CLI::IsMember({"uniform", "hertz"}));
  cmp->add_option("--degree", copt.degree, "Polynomial degree")->check(CLI::Range(1, 4));
  cmp->add_option("-o,--output", copt.output_dir, "Output folder")->required();
  add_mesh_options(cmp);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  try {
    if (*cmp) {
      copt.bottom = cmp_bottom == "rollers" ? fem::BottomSupport::Rollers : fem::BottomSupport::Clamped;
      copt.profile = cmp_profile == "hertz" ? fem::PatchProfile::Hertz : fem::PatchProfile::Uniform;
      copt.mesh_file = mesh.mesh_file, copt.kelly_cycles = mesh.kelly_cycles, copt.kelly_fraction = mesh.kelly_fraction;
      copt.write_vtu = !mesh.vtu_dir.empty();
      fem::compare_run(copt);
      return 0;
    }
    if (*sp)
      return single_patch(radius, force, tangential, profile, depth, width, nu, youngs, bottom, refinements, degree,
                          base_cells, n_points, cell_size, !no_rigid_modes, mesh, out);
  } catch (const ds::InputError& e) {
    // Every rank fails the same way (the input is the same): one message, from rank 0.
    if (is_root()) std::cerr << e.what() << "\n";
    return 2;
  } catch (const std::invalid_argument& e) {
    if (is_root()) std::cerr << "error: (command line): " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 3;
  }
  return 1;
}
