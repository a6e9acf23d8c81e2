// FEM reference (label fem): patch force balance and agreement with the closed-form patch
// solutions on the axis of a deep block.
#include "axis_error.h"
#include "block_elasticity.h"
#include "compare.h"
#include "io/hdf5_file.h"
#include "io/run_writer.h"
#include "pipeline/evaluation_sets.h"
#include "scene/scene_parser.h"
#include "substrate/superposition.h"

#include <filesystem>
#include <fstream>
#include "substrate/patch_closed_forms.h"
#include "../temp_dir.h"
#include "one_load_run.h"

#include <deal.II/base/mpi.h>
#include <gtest/gtest.h>
#include <unistd.h>

namespace ds = depostress;
namespace fem = depostress::fem;

namespace {

fem::BlockParameters deep_block(double a, double cell) {
  fem::BlockParameters p;
  p.width = 20 * a, p.depth = 10 * a;
  p.local_refinements = 8;
  p.refine_target = cell;
  return p;
}

using depostress::testing::worst_axis_error;

}  // namespace

TEST(FemPatch, AppliedForceEqualsTheDemForce) {
  // Several patches, off the mesh lines and partly overlapping faces, with tangential parts.
  ds::ContactLoads loads(3);
  loads[0].position = ds::Vec2(0.0013, -0.0021), loads[0].force = ds::Vec3(0.4, -0.2, 10.0), loads[0].contact_radius = 0.01;
  loads[1].position = ds::Vec2(0.031, 0.017), loads[1].force = ds::Vec3(-1.0, 0.0, 3.0), loads[1].contact_radius = 0.006;
  loads[2].position = ds::Vec2(-0.04, 0.03), loads[2].force = ds::Vec3(0.0, 0.7, 5.5), loads[2].contact_radius = 0.008;
  fem::BlockParameters p = deep_block(0.01, 0.01);
  for (const auto profile : {fem::PatchProfile::Uniform, fem::PatchProfile::Hertz}) {
    p.profile = profile;
    fem::BlockElasticity block(p, loads);
    const fem::SolveInfo info = block.solve(loads);
    EXPECT_NEAR(info.applied_force[0], 0.4 - 1.0, 1e-6 * 18.5);
    EXPECT_NEAR(info.applied_force[1], -0.2 + 0.7, 1e-6 * 18.5);
    EXPECT_NEAR(info.applied_force[2], 18.5, 1e-6 * 18.5);
  }
}

TEST(FemPatch, DeepBlockMatchesTheUniformDiscSolutionWithinTwoPercent) {
  const double a = 0.01, f = 10.0;
  ds::ContactLoads loads(1);
  loads[0].force = ds::Vec3(0, 0, f), loads[0].contact_radius = a;
  fem::BlockElasticity block(deep_block(a, 0.5 * a), loads);
  block.solve(loads);
  EXPECT_LT(worst_axis_error(block, fem::PatchProfile::Uniform, a, f, 0.3), 0.02);
}

TEST(FemPatch, DeepBlockMatchesTheHertzSolutionWithinTwoPercent) {
  const double a = 0.01, f = 10.0;
  ds::ContactLoads loads(1);
  loads[0].force = ds::Vec3(0, 0, f), loads[0].contact_radius = a;
  fem::BlockParameters p = deep_block(a, 0.5 * a);
  p.profile = fem::PatchProfile::Hertz;
  fem::BlockElasticity block(p, loads);
  const auto info = block.solve(loads);
  EXPECT_LT(worst_axis_error(block, fem::PatchProfile::Hertz, a, f, 0.3), 0.02);
  EXPECT_LT(info.cg_iterations, 60u);
}

TEST(FemPatch, RigidBodyModesDoNotSlowTheSolver) {
  const double a = 0.01;
  ds::ContactLoads loads(1);
  loads[0].force = ds::Vec3(0.5, 0, 10.0), loads[0].contact_radius = a;
  fem::BlockParameters p = deep_block(a, a);
  fem::BlockElasticity with(p, loads);
  p.rigid_body_modes = false;
  fem::BlockElasticity without(p, loads);
  const unsigned it_with = with.solve(loads).cg_iterations, it_without = without.solve(loads).cg_iterations;
  EXPECT_LE(it_with, it_without);
  // Same answer either way, to the solver tolerance.
  const auto s1 = with.stress_at({ds::Vec3(0.002, 0.001, 0.01)}), s2 = without.stress_at({ds::Vec3(0.002, 0.001, 0.01)});
  EXPECT_NEAR(s1[0].zz, s2[0].zz, 1e-6 * std::abs(s1[0].zz));
}

TEST(FemPatch, PatchSmallerThanTheFaceQuadratureIsAppliedAtItsCentre) {
  // A 1 mm contact on 25 cm top faces (quadrature points ~1 cm apart) misses every quadrature
  // point: it is applied as a point force at its centre, so the block carries the whole DEM force
  // and, many cells below, the same field as a patch the quadrature does see (both are sub-cell).
  fem::BlockParameters p;
  p.width = 1.0, p.depth = 1.0, p.local_refinements = 0, p.refine_target = 0.25;
  ds::ContactLoads tiny(1), seen(1);
  tiny[0].position = ds::Vec2(0.013, -0.021), tiny[0].force = ds::Vec3(0.0, 0.0, 7.0), tiny[0].contact_radius = 0.001;
  seen[0] = tiny[0], seen[0].contact_radius = 0.03;
  fem::BlockElasticity block(p, tiny);
  const fem::SolveInfo info = block.solve(tiny);
  EXPECT_EQ(info.point_loads, 1u);
  EXPECT_NEAR(info.applied_force[2], 7.0, 1e-12 * 7.0);
  const std::vector<ds::Vec3> deep = {ds::Vec3(0.0, 0.0, 0.6), ds::Vec3(0.2, 0.1, 0.75)};
  const auto s_tiny = block.stress_at(deep);
  EXPECT_EQ(block.solve(seen).point_loads, 0u);
  const auto s_seen = block.stress_at(deep);
  for (std::size_t i = 0; i < deep.size(); ++i) {
    EXPECT_LT(s_tiny[i].zz, 0.0) << i;
    EXPECT_NEAR(s_tiny[i].zz, s_seen[i].zz, 0.02 * std::abs(s_seen[i].zz)) << i;
  }
}

TEST(FemCompare, DeepBlockAgreesWithTheStoredSuperpositionAwayFromTheSurface) {
  // A synthetic run.h5: one contact load, a plane 5 contact radii below the surface (one_load_run.h).
  namespace fs = std::filesystem;
  const depostress::testing::ScratchFolder scratch("depostress_cmp");
  const fs::path& dir = scratch.path();
  depostress::testing::write_one_load_run(dir / "run.h5");
  fem::CompareOptions o;
  o.run_path = (dir / "run.h5").string();
  o.output_dir = (dir / "out").string();
  o.base_cells = 4;
  o.cell_size = 0.0125;
  o.max_dofs = 300000;
  fem::compare_run(o);
  // A second comparison into the same folder is refused before any solve, naming the way out.
  try {
    fem::compare_run(o);
    ADD_FAILURE() << "compare replaced an earlier comparison without --overwrite";
  } catch (const ds::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("give --overwrite"), std::string::npos) << e.what();
  }
  ds::h5::Handle f = ds::h5::open_file((dir / "out" / "compare.h5").string());
  const auto rel = ds::h5::read_doubles(f.id(), "frames/000000/mid/rel_diff_dev_norm");
  ASSERT_EQ(rel.size(), 25u);
  // Under the load, 5 a deep in a block 40 a deep, the FEM patch matches the uniform-disc closed
  // form, and the reported difference is the point-vs-patch difference of the kernels (~5 %).
  const auto fem_dev = ds::h5::read_doubles(f.id(), "frames/000000/mid/fem_dev_norm");
  const auto an_dev = ds::h5::read_doubles(f.id(), "frames/000000/mid/analytic_dev_norm");
  const ds::AxisStress disc = ds::uniform_disc_on_axis(10.0 / (M_PI * 1e-4), 0.01, 0.05, 0.3);
  const double disc_dev = std::sqrt(2.0 / 3.0) * std::abs(disc.vertical - disc.radial);
  EXPECT_NEAR(fem_dev[12], disc_dev, 0.02 * disc_dev);
  EXPECT_NEAR(rel[12], std::abs(disc_dev - an_dev[12]) / an_dev[12], 0.015);
  // Per-component differences are stored too, and are fem - analytic.
  const auto fem_t = ds::h5::read_doubles(f.id(), "frames/000000/mid/fem_tensor");
  const auto an_t = ds::h5::read_doubles(f.id(), "frames/000000/mid/analytic_tensor");
  const auto diff_t = ds::h5::read_doubles(f.id(), "frames/000000/mid/diff_tensor");
  ASSERT_EQ(diff_t.size(), 150u);
  for (std::size_t q = 0; q < diff_t.size(); ++q) EXPECT_DOUBLE_EQ(diff_t[q], fem_t[q] - an_t[q]);
  EXPECT_EQ(ds::h5::read_doubles(f.id(), "frames/000000/mid/rel_diff_tensor").size(), 150u);
  // The three numbers, separately. (iii) point vs patch kernel at 5a under the load: the same
  // point-vs-patch difference, now without the FEM in it.
  const auto patch_dev = ds::h5::read_doubles(f.id(), "frames/000000/mid/patch_dev_norm");
  const auto point_dev = ds::h5::read_doubles(f.id(), "frames/000000/mid/point_dev_norm");
  EXPECT_NEAR(patch_dev[12], disc_dev, 1e-6 * disc_dev);
  EXPECT_NEAR(point_dev[12], an_dev[12], 1e-9 * an_dev[12]);
  const auto near = ds::h5::read_doubles(f.id(), "frames/000000/mid/rel_near_field");
  EXPECT_NEAR(near[12], std::abs(point_dev[12] - disc_dev) / disc_dev, 1e-6);
  // (i) the FE estimate is there, per point, and small under the load on this mesh.
  const auto err = ds::h5::read_doubles(f.id(), "frames/000000/mid/fem_error_dev_norm");
  ASSERT_EQ(err.size(), 25u);
  EXPECT_GT(err[12], 0.0);
  EXPECT_LT(err[12], 0.02 * disc_dev);
  // (ii) FEM vs the same patches in a half-space, 40a deep: resolved points agree within 3 %, and a
  // point is unresolved exactly when its estimate exceeds a third of its difference.
  const auto fd = ds::h5::read_doubles(f.id(), "frames/000000/mid/rel_finite_depth");
  const auto unresolved = ds::h5::read_doubles(f.id(), "frames/000000/mid/unresolved");
  for (std::size_t i = 0; i < 25; ++i) {
    EXPECT_EQ(unresolved[i] == 1.0, err[i] > std::abs(fem_dev[i] - patch_dev[i]) / 3.0) << i;
    if (unresolved[i] == 0.0) {
      EXPECT_LT(fd[i], 0.03) << i;
    }
  }
  EXPECT_TRUE(fs::exists(dir / "out" / "summary.csv"));
  std::ifstream summary(dir / "out" / "summary.csv");
  std::string header;
  std::getline(summary, header);
  // A column for the run's model and one for the half-space (the same patches as the FEM).
  EXPECT_NE(header.find("peak_fem,peak_model,peak_patch,peak_point,peak_stored,fe_error,model_vs_fem_max,model_vs_fem_mean,"
                        "model_vs_fem_peak,n_model_beyond_estimate,finite_depth_max,finite_depth_mean,near_field_max"),
            std::string::npos)
      << header;
  // (m) the run's model (a half-space run without /load_model: the scene's point kernel) at the
  // FEM's points is the map it stored, and its difference to the FEM is the point kernel's.
  const auto model_dev = ds::h5::read_doubles(f.id(), "frames/000000/mid/model_dev_norm");
  const auto rel_model = ds::h5::read_doubles(f.id(), "frames/000000/mid/rel_model");
  ASSERT_EQ(model_dev.size(), 25u);
  for (std::size_t i = 0; i < 25; ++i) EXPECT_NEAR(model_dev[i], an_dev[i], 1e-12 * an_dev[12]) << i;
  EXPECT_NEAR(rel_model[12], std::abs(fem_dev[12] - an_dev[12]) / an_dev[12], 1e-9);
}

int main(int argc, char** argv) {
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
