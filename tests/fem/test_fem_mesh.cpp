// FEM reference (label fem): the gmsh block of meshes/block.geo and Kelly refinement.
#include "axis_error.h"
#include "block_elasticity.h"
#include "common/types.h"
#include "../temp_dir.h"

#include <deal.II/base/mpi.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

namespace ds = depostress;
namespace fem = depostress::fem;
namespace fs = std::filesystem;

namespace {

constexpr double kRadius = 0.01, kForce = 10.0;

double axis_error(const fem::BlockElasticity& block) {
  return ds::testing::worst_axis_error(block, fem::PatchProfile::Uniform, kRadius, kForce, 0.3);
}

ds::ContactLoads one_patch() {
  ds::ContactLoads loads(1);
  loads[0].force = ds::Vec3(0, 0, kForce), loads[0].contact_radius = kRadius;
  return loads;
}

bool have_test_mesh() { return std::string(DEPOSTRESS_TEST_MESH).size() > 0 && fs::exists(DEPOSTRESS_TEST_MESH); }

// The build's gmsh block, refined geometrically toward the patch down to a/2.
fem::BlockParameters gmsh_block() {
  fem::BlockParameters p;
  p.mesh_file = DEPOSTRESS_TEST_MESH;
  p.local_refinements = 8, p.refine_target = 0.5 * kRadius;
  return p;
}

}  // namespace

TEST(FemGmshMesh, GradedBlockFromTheGeoSourceMatchesTheClosedForm) {
  if (!have_test_mesh()) GTEST_SKIP() << "gmsh was not found at configure time";
  fem::BlockElasticity block(gmsh_block(), one_patch());
  // The mesh sets the block: 20a x 20a x 10a, top at z = 0.
  EXPECT_NEAR(block.lower_corner().x(), -0.1, 1e-12);
  EXPECT_NEAR(block.upper_corner().y(), 0.1, 1e-12);
  EXPECT_NEAR(block.lower_corner().z(), 0.0, 1e-12);
  EXPECT_NEAR(block.upper_corner().z(), 0.1, 1e-12);
  const fem::SolveInfo info = block.solve(one_patch());
  EXPECT_NEAR(info.applied_force[2], kForce, 1e-6 * kForce);
  // Coarser away from the patch than the generated block (which reaches 0.9 %): 1.9 % measured.
  EXPECT_LT(axis_error(block), 0.03);
}

TEST(FemGmshMesh, KellyRefinementReducesTheAxisError) {
  if (!have_test_mesh()) GTEST_SKIP() << "gmsh was not found at configure time";
  fem::BlockParameters p = gmsh_block();
  fem::BlockElasticity geometric(p, one_patch());
  geometric.solve(one_patch());
  p.kelly_cycles = 1;
  fem::BlockElasticity kelly(p, one_patch());
  kelly.solve(one_patch());
  EXPECT_GT(kelly.info().n_cells, geometric.info().n_cells);
  // Measured: 1.56 % -> 1.11 % with one cycle refining 30 % of the cells (the estimator spends
  // cells at the pressure jump r = a, where the axis error is born).
  EXPECT_LT(axis_error(kelly), 0.85 * axis_error(geometric));
}

TEST(FemGmshMesh, UnreadableOrUntaggedMeshesAreInputErrors) {
  const depostress::testing::ScratchFolder scratch("depostress_fem_badmesh");
  const fs::path& dir = scratch.path();
  std::ofstream(dir / "garbage.msh") << "this is not a mesh\n";
  fem::BlockParameters p;
  p.mesh_file = (dir / "garbage.msh").string();
  try {
    fem::BlockElasticity block(p, one_patch());
    FAIL() << "no error for a garbage mesh";
  } catch (const ds::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("garbage.msh"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("(mesh)"), std::string::npos) << e.what();
  }
}

int main(int argc, char** argv) {
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
