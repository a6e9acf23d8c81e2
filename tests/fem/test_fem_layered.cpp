// FEM reference (label fem): layered blocks (issue 22). The per-layer materials against the exact
// 1-D solution of a stack under a uniform pressure, the interfaces on cell faces through
// refinement and on a gmsh mesh, two identical layers against one block, and the stacks the FEM
// refuses (frictionless interfaces, a mesh crossing an interface).
#include "block_elasticity.h"
#include "common/types.h"
#include "compare.h"
#include "single_patch.h"
#include "substrate_file.h"
#include "io/hdf5_file.h"
#include "io/run_writer.h"
#include "pipeline/evaluation_sets.h"
#include "scene/scene_parser.h"
#include "substrate/patch_closed_forms.h"
#include "substrate/superposition.h"
#include "../layered_reference.h"
#include "../temp_dir.h"
#include "one_load_run.h"

#include <deal.II/base/mpi.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace ds = depostress;
namespace fem = depostress::fem;

namespace {

fem::Layer layer(double t, double e, double nu, fem::InterfaceContact c = fem::InterfaceContact::Bonded) {
  fem::Layer l;
  l.thickness = t, l.youngs = e, l.poisson = nu, l.interface = c;
  return l;
}

// Constrained modulus E (1 - nu) / ((1 + nu)(1 - 2 nu)): sigma_zz / eps_zz under lateral restraint.
double constrained_modulus(double e, double nu) { return e * (1 - nu) / ((1 + nu) * (1 - 2 * nu)); }

// The exact 1-D solution of a stack (layers over the block's own material down to H) under a
// uniform pressure q on the whole top, rollers on the sides and the bottom: sigma_zz = -q,
// sigma_xx = sigma_yy = nu_i / (1 - nu_i) sigma_zz, u_depth(z) = q int_z^H dz' / M(z').
struct OneDimensional {
  std::vector<double> bottoms, e, nu;  // per material: layers then the base (bottom = H)
  double depth_of(unsigned i) const { return bottoms[i]; }
  unsigned material(double z) const {  // an interface belongs to the layer above
    unsigned i = 0;
    while (i + 1 < bottoms.size() && z > bottoms[i]) ++i;
    return i;
  }
  double u_depth(double q, double z) const {
    double u = 0.0, top = 0.0;
    for (unsigned i = 0; i < bottoms.size(); ++i) {
      const double lo = std::max(top, z), hi = bottoms[i];
      if (hi > lo) u += q * (hi - lo) / constrained_modulus(e[i], nu[i]);
      top = bottoms[i];
    }
    return u;
  }
};

OneDimensional exact_for(const fem::BlockParameters& p, double depth) {
  OneDimensional s;
  double b = 0.0;
  for (const fem::Layer& l : p.layers) s.bottoms.push_back(b += l.thickness), s.e.push_back(l.youngs), s.nu.push_back(l.poisson);
  if (depth > b * (1 + 1e-12)) s.bottoms.push_back(depth), s.e.push_back(p.youngs), s.nu.push_back(p.poisson);
  return s;
}

// Points through the stack at three (x, y) positions: every layer's middle, and 1e-4 of a layer
// above and below each interface, the top and (almost) the bottom.
std::vector<ds::Vec3> probe_points(const OneDimensional& s, double half_width) {
  std::vector<double> z = {0.0};
  double top = 0.0;
  for (double b : s.bottoms) {
    const double t = b - top;
    z.insert(z.end(), {top + 1e-4 * t, 0.5 * (top + b), b - 1e-4 * t});
    top = b;
  }
  std::vector<ds::Vec3> pts;
  for (const double x : {0.0, 0.37 * half_width, -0.81 * half_width})
    for (double d : z) pts.emplace_back(x, 0.23 * x, d);
  return pts;
}

struct Misfit {
  double stress = 0.0, displacement = 0.0;  // relative to q and to the surface displacement
};

Misfit one_dimensional_misfit(const fem::BlockElasticity& block, const fem::BlockParameters& p, double q,
                              const std::vector<ds::Vec3>& pts) {
  const double h = block.upper_corner().z();
  const OneDimensional exact = exact_for(p, h);
  const std::vector<ds::Stress> s = block.stress_at(pts);
  const std::vector<ds::Vec3> u = block.displacement_at(pts);
  Misfit m;
  const double u0 = exact.u_depth(q, 0.0);
  for (std::size_t k = 0; k < pts.size(); ++k) {
    const unsigned i = exact.material(pts[k].z());
    const double lateral = -q * exact.nu[i] / (1 - exact.nu[i]);
    m.stress = std::max({m.stress, std::abs(s[k].zz + q) / q, std::abs(s[k].xx - lateral) / q, std::abs(s[k].yy - lateral) / q,
                         std::abs(s[k].xy) / q, std::abs(s[k].yz) / q, std::abs(s[k].zx) / q});
    m.displacement = std::max({m.displacement, std::abs(u[k].z() - exact.u_depth(q, pts[k].z())) / u0,
                               std::abs(u[k].x()) / u0, std::abs(u[k].y()) / u0});
  }
  return m;
}

fem::BlockParameters rollers_block() {
  fem::BlockParameters p;
  p.width = 1.0, p.depth = 1.0;
  p.bottom = fem::BottomSupport::Rollers, p.sides = fem::SideSupport::Rollers;
  p.solver_tolerance = 1e-13;
  p.youngs = 5e9, p.poisson = 0.3;  // the base below the layers
  // A stiff top, a thin soft and nearly incompressible one (0.03 m < the coarse cells' 0.25 m),
  // an auxetic one, then the base.
  p.layers = {layer(0.1, 10e9, 0.25), layer(0.03, 0.2e9, 0.45), layer(0.27, 50e9, -0.2)};
  return p;
}

}  // namespace

TEST(FemLayered, StackUnderUniformPressureIsTheExactOneDimensionalSolution) {
  // Q2 holds the piecewise-linear exact solution when every interface is on cell faces: the FEM
  // must reproduce it to solver round-off in every layer, which pins each layer's material, the
  // mesh's alignment and the interface side of stress_at.
  const fem::BlockParameters p = rollers_block();
  fem::BlockElasticity block(p, {});
  const double q = 1e6;
  const fem::SolveInfo info = block.solve({}, q);
  EXPECT_NEAR(info.applied_force[2], q * 1.0, 1e-9 * q);
  const OneDimensional exact = exact_for(p, 1.0);
  const Misfit m = one_dimensional_misfit(block, p, q, probe_points(exact, 0.5));
  EXPECT_LT(m.stress, 1e-8);
  EXPECT_LT(m.displacement, 1e-8);
  // A point on an interface is reported on the upper side: sigma_xx jumps there (stiff 0.25 over
  // soft 0.45: -q/3 above, -0.818 q below).
  const std::vector<ds::Stress> on = block.stress_at({{0.1, 0.0, 0.1}, {0.1, 0.0, 0.1 + 1e-6}});
  EXPECT_NEAR(on[0].xx, -q * 0.25 / 0.75, 1e-8 * q);
  EXPECT_NEAR(on[1].xx, -q * 0.45 / 0.55, 1e-8 * q);
  EXPECT_EQ(block.material_at_depth(0.1), 0u);
  EXPECT_EQ(block.material_at_depth(0.1 + 1e-12), 1u);
  EXPECT_EQ(block.material_at_depth(0.9), 3u);
}

TEST(FemLayered, RefinementNearALoadKeepsTheInterfacesOnCellFaces) {
  // Refined toward a patch (hanging nodes, cells split across all four materials): still exact.
  fem::BlockParameters p = rollers_block();
  p.refine_target = 0.1, p.local_refinements = 2;
  ds::ContactLoads mesh_loads(1);
  mesh_loads[0].position = ds::Vec2(0.05, -0.02), mesh_loads[0].contact_radius = 0.04, mesh_loads[0].force = ds::Vec3(0, 0, 1);
  fem::BlockElasticity block(p, mesh_loads);
  const double q = 2.5e5;
  const fem::SolveInfo info = block.solve({}, q);
  EXPECT_GT(info.n_cells, 16u * 8u);  // refined
  std::cout << "  refined stack: " << info.n_cells << " cells, " << info.n_dofs << " DoFs, CG " << info.cg_iterations << "\n";
  const Misfit m = one_dimensional_misfit(block, p, q, probe_points(exact_for(p, 1.0), 0.5));
  EXPECT_LT(m.stress, 1e-8);
  EXPECT_LT(m.displacement, 1e-8);
}

TEST(FemLayered, TwoIdenticalLayersOnARigidBaseAreOneBlock) {
  // 20a x 20a x 10a, coarse cells 2.5a: the homogeneous block has 4 cells in depth, the stack of
  // two 5a layers 2 + 2 on the same faces; one patch with a tangential part.
  const double a = 0.01;
  fem::BlockParameters one;
  one.width = 20 * a, one.depth = 10 * a, one.base_cells = 8;
  one.local_refinements = 3, one.refine_target = a;
  one.youngs = 70e9, one.poisson = 0.3;
  fem::BlockParameters two = one;
  two.layers = {layer(5 * a, 70e9, 0.3), layer(5 * a, 70e9, 0.3)};
  ds::ContactLoads loads(1);
  loads[0].position = ds::Vec2(0.1 * a, 0.0), loads[0].force = ds::Vec3(1.0, 0.0, 10.0), loads[0].contact_radius = a;
  fem::BlockElasticity b1(one, loads), b2(two, loads);
  b1.solve(loads), b2.solve(loads);
  EXPECT_EQ(b1.info().n_dofs, b2.info().n_dofs);
  // (Not on the interface itself: there the homogeneous block averages the two cells' gradients,
  // the stack reports the upper cell's.)
  std::vector<ds::Vec3> pts;
  for (double z : {0.25 * a, a, 3 * a, 5 * a - 1e-5, 5 * a + 1e-5, 8 * a, 10 * a}) pts.emplace_back(0, 0, z), pts.emplace_back(2 * a, -a, z);
  const auto s1 = b1.stress_at(pts), s2 = b2.stress_at(pts);
  const double p = 10.0 / (M_PI * a * a);
  double worst = 0.0;
  for (std::size_t k = 0; k < pts.size(); ++k)
    for (const auto& [x, y] : {std::pair{s1[k].xx, s2[k].xx}, {s1[k].yy, s2[k].yy}, {s1[k].zz, s2[k].zz},
                               {s1[k].xy, s2[k].xy}, {s1[k].yz, s2[k].yz}, {s1[k].zx, s2[k].zx}})
      worst = std::max(worst, std::abs(x - y) / p);
  EXPECT_LT(worst, 1e-8);  // the solver's tolerance is 1e-10 of the residual
}

TEST(FemLayered, FrictionlessInterfacesAreRefusedNotBonded) {
  fem::BlockParameters p;
  p.width = 1.0, p.depth = 1.0;
  p.layers = {layer(0.1, 10e9, 0.25, fem::InterfaceContact::Frictionless), layer(0.2, 1e9, 0.3)};
  try {
    fem::BlockElasticity block(p, {});
    FAIL() << "a frictionless interface was accepted";
  } catch (const ds::InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("layer 1 of 2: a frictionless interface is not in the FEM"), std::string::npos) << what;
  }
  // The last layer on the block's bottom: frictionless is the smooth rigid base (rollers), and
  // contradicts a clamped bottom.
  p.layers = {layer(0.4, 10e9, 0.25), layer(0.6, 1e9, 0.3, fem::InterfaceContact::Frictionless)};
  EXPECT_THROW(fem::BlockElasticity(p, {}), ds::InputError);
  p.bottom = fem::BottomSupport::Rollers, p.sides = fem::SideSupport::Rollers;
  EXPECT_NO_THROW(fem::BlockElasticity(p, {}));
  // Bad values and a stack deeper than the block.
  p.layers = {layer(0.4, 10e9, 0.5)};
  EXPECT_THROW(fem::BlockElasticity(p, {}), ds::InputError);
  p.layers = {layer(0.4, 0.0, 0.3)};
  EXPECT_THROW(fem::BlockElasticity(p, {}), ds::InputError);
  p.layers = {layer(0.7, 1e9, 0.3), layer(0.4, 1e9, 0.3)};
  EXPECT_THROW(fem::BlockElasticity(p, {}), ds::InputError);
}

namespace {

bool have_test_mesh() { return std::string(DEPOSTRESS_TEST_MESH).size() > 0 && std::filesystem::exists(DEPOSTRESS_TEST_MESH); }

// Depths of the node planes of a gmsh 2.2 mesh (z <= 0), shallow first.
std::vector<double> node_plane_depths(const std::string& path) {
  std::ifstream in(path);
  std::string line;
  while (std::getline(in, line) && line != "$Nodes") {}
  std::size_t n = 0;
  in >> n;
  std::set<long long> keys;  // depths rounded to 1e-12 m
  for (std::size_t k = 0; k < n; ++k) {
    long long id;
    double x, y, z;
    in >> id >> x >> y >> z;
    keys.insert(std::llround(-z * 1e12));
  }
  std::vector<double> out;
  for (long long k : keys) out.push_back(k * 1e-12);
  return out;
}

}  // namespace

TEST(FemLayered, GmshMeshWithAnInterfaceOnItsNodePlanesIsExactAndAMisalignedOneIsRefused) {
  if (!have_test_mesh()) GTEST_SKIP() << "gmsh was not found at configure time";
  const std::vector<double> planes = node_plane_depths(DEPOSTRESS_TEST_MESH);
  ASSERT_GE(planes.size(), 4u);  // 0, the interior planes, H
  fem::BlockParameters p;
  p.mesh_file = DEPOSTRESS_TEST_MESH;
  p.bottom = fem::BottomSupport::Rollers, p.sides = fem::SideSupport::Rollers;
  p.solver_tolerance = 1e-13;
  p.youngs = 5e9, p.poisson = 0.3;
  // One coarse cell thick: refined to two through the layer (assign_materials).
  p.layers = {layer(planes[1], 40e9, 0.2), layer(planes[2] - planes[1], 1e9, 0.4)};
  fem::BlockElasticity block(p, {});
  const double q = 1e5;
  block.solve({}, q);
  const double h = block.upper_corner().z();
  const Misfit m = one_dimensional_misfit(block, p, q, probe_points(exact_for(p, h), 0.4 * 0.1));
  EXPECT_LT(m.stress, 1e-8);
  EXPECT_LT(m.displacement, 1e-8);
  // An interface between two node planes: one clear message naming the mesh and the interface.
  p.layers = {layer(0.5 * (planes[1] + planes[2]), 40e9, 0.2)};
  try {
    fem::BlockElasticity bad(p, {});
    FAIL() << "a cell across an interface was accepted";
  } catch (const ds::InputError& e) {
    const std::string what = e.what();
    EXPECT_EQ(what.rfind("error: " + std::string(DEPOSTRESS_TEST_MESH) + ":0: (mesh): a cell spans depths", 0), 0u) << what;
    EXPECT_NE(what.find("across the layer interface at depth"), std::string::npos) << what;
  }
}

TEST(FemLayered, CompareTakesTheStackFromASubstrateFile) {
  // A synthetic run.h5 (one_load_run.h: one load, a plane 5a deep, as FemCompare in test_fem_single_patch) and a
  // stack of two 10a layers over a half-space base, all of the scene's material: the FEM block has
  // cell faces at 10a and 20a and must still give the uniform-disc value under the load. (Thin
  // layers under coarse cells make flat cells: more CG iterations and DoFs than this test needs.)
  namespace fs = std::filesystem;
  const depostress::testing::ScratchFolder scratch("depostress_cmp_layered");
  const fs::path& dir = scratch.path();
  depostress::testing::write_one_load_run(dir / "run.h5");
  // substrate.thickness: the block's depth over the half-space base (the scene's key and default, 0.5 m).
  std::ofstream(dir / "S.toml") << "[substrate]\nmodel = \"layered\"\nbase = \"halfspace\"\nthickness = 0.4\nbase_youngs = 70e9\n"
                                   "base_poisson = 0.3\n[[substrate.layers]]\nthickness = 0.1\nyoungs = 70e9\npoisson = 0.3\n"
                                   "[[substrate.layers]]\nthickness = 0.1\nyoungs = 70e9\npoisson = 0.3\n";
  std::ofstream(dir / "rigid.toml") << "[substrate]\nmodel = \"layer\"\nthickness = 0.3\nyoungs = 70e9\npoisson = 0.3\n";
  fem::CompareOptions o;
  o.run_path = (dir / "run.h5").string();
  o.output_dir = (dir / "out").string();
  o.base_cells = 4;
  o.cell_size = 0.0125;
  o.max_dofs = 150000;
  // A rigid base 0.3 m down against --depth 0.4: refused before anything is written.
  o.substrate_file = (dir / "rigid.toml").string(), o.depth = 0.4;
  EXPECT_THROW(fem::compare_run(o), ds::InputError);
  EXPECT_FALSE(fs::exists(dir / "out" / "summary.csv"));
  o.substrate_file = (dir / "S.toml").string(), o.depth = 0.0;
  fem::compare_run(o);
  ds::h5::Handle f = ds::h5::open_file((dir / "out" / "compare.h5").string());
  const auto fem_dev = ds::h5::read_doubles(f.id(), "frames/000000/mid/fem_dev_norm");
  const auto err = ds::h5::read_doubles(f.id(), "frames/000000/mid/fem_error_dev_norm");
  ASSERT_EQ(fem_dev.size(), 25u);
  const ds::AxisStress disc = ds::uniform_disc_on_axis(10.0 / (M_PI * 1e-4), 0.01, 0.05, 0.3);
  const double disc_dev = std::sqrt(2.0 / 3.0) * std::abs(disc.vertical - disc.radial);
  // Measured: 0.6 % off, on the second of two meshes (86 247 DoFs) with an estimate of 4.6 %
  // (order assumed, safety factor 3).
  EXPECT_NEAR(fem_dev[12], disc_dev, 0.02 * disc_dev);
  EXPECT_LE(std::abs(fem_dev[12] - disc_dev), err[12]);
  EXPECT_LT(err[12], 0.06 * disc_dev);
}

TEST(FemLayered, TwoLayersOnABondedRigidBaseMatchTheIndependentReferenceOnTheAxisWithinTheEstimate) {
  // Case (v) of tests/reference/layered (Burmister/Love solution in extended precision, written
  // independently of this code): a 5 mm film (E 2 GPa, nu 0.3) on a 10 mm layer (0.5 GPa, 0.4) on a
  // bonded rigid base, a uniform disc a = 10 mm. The FEM reads the reference's own [substrate]
  // file; the block is 20a wide with free sides (the reference's layers are laterally infinite).
  const std::filesystem::path dir = std::filesystem::path(DEPOSTRESS_SOURCE_DIR) / "tests/reference/layered";
  const std::vector<ds::testing::LayeredReferenceRow> rows = ds::testing::read_layered_reference(dir / "two_layers_bonded_base.csv");
  ASSERT_FALSE(rows.empty());
  const fem::SubstrateStack stack = fem::read_substrate_file((dir / "two_layers_bonded_base.toml").string());
  const double a = 0.01, q = 1e5;
  fem::BlockParameters p = fem::single_patch_parameters(a, stack.total_thickness(), 0.0, 0.3, fem::BottomSupport::Clamped,
                                                        fem::PatchProfile::Uniform);
  fem::apply_substrate(stack, p);
  p.refinement.target_error = 1e-2, p.refinement.max_dofs = 250000;
  ds::ContactLoads loads(1);
  loads[0].force = ds::Vec3(0, 0, q * M_PI * a * a), loads[0].contact_radius = a;
  fem::EstimateQuery axis;
  std::vector<const ds::testing::LayeredReferenceRow*> used;
  for (const ds::testing::LayeredReferenceRow& r : rows) {
    if (r.point.x() != 0.0 || r.point.y() != 0.0) continue;
    // "below": just under the interface (an interface point itself is the layer above's).
    axis.points.emplace_back(0.0, 0.0, r.side == "below" ? r.point.z() + 1e-5 * a : r.point.z());
    axis.point_targets.push_back(std::max(p.refine_target, 0.5 * r.point.z()));
    used.push_back(&r);
  }
  axis.scale = q;
  ASSERT_GE(used.size(), 5u);
  fem::BlockElasticity block(p, loads);
  const fem::EstimateResult result = block.run({loads}, {axis});
  const fem::EstimatedSet& e = result.sets[0];
  double worst = 0.0, worst_estimate = 0.0;
  for (std::size_t k = 0; k < used.size(); ++k) worst_estimate = std::max({worst_estimate, e.error[k].zz, e.error[k].xx}) ;
  for (std::size_t k = 0; k < used.size(); ++k) {
    const ds::testing::LayeredReferenceRow& r = *used[k];
    const double dz = std::abs(e.value[k].zz - q * r.s.zz), dx = std::abs(e.value[k].xx - q * r.s.xx);
    worst = std::max({worst, dz / q, dx / q});
    std::cout << "  z = " << r.point.z() << " " << r.side << ": szz " << e.value[k].zz / q << " (ref " << r.s.zz << ", est "
              << e.error[k].zz / q << "), sxx " << e.value[k].xx / q << " (ref " << r.s.xx << ", est " << e.error[k].xx / q
              << ")\n";
    // Each point within its own estimate plus a floor of a tenth of the set's largest one.
    EXPECT_LE(dz, e.error[k].zz + 0.1 * worst_estimate) << "szz at z = " << r.point.z() << " " << r.side;
    EXPECT_LE(dx, e.error[k].xx + 0.1 * worst_estimate) << "sxx at z = " << r.point.z() << " " << r.side;
  }
  std::cout << "  " << result.levels.size() << " meshes, " << result.last_info.n_dofs << " DoFs, stopped: " << result.stopped_by
            << "; largest |FEM - reference| " << worst << " q, largest estimate " << worst_estimate / q << " q\n";
  // Measured: at most 0.014 q off (sxx 0.536 above the interface against 0.523, -0.333 below
  // against -0.330) on the second of two meshes (116 103 DoFs; the third would pass the cap), whose
  // estimate (order assumed, factor 3) is loose: up to 0.30 q, at the interface.
  EXPECT_LT(worst, 0.03);
}

int main(int argc, char** argv) {
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
