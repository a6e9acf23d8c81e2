// FEM reference (label fem): patch force balance and agreement with the closed-form patch
// solutions on the axis of a deep block.
#include "block_elasticity.h"
#include "substrate/patch_closed_forms.h"

#include <deal.II/base/mpi.h>
#include <gtest/gtest.h>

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

double worst_axis_error(const fem::BlockElasticity& block, fem::PatchProfile profile, double a, double f, double nu) {
  std::vector<ds::Vec3> axis;
  for (double z = 0.25 * a; z <= 3.0 * a; z += 0.25 * a) axis.emplace_back(0, 0, z);
  const auto s = block.stress_at(axis);
  const double p_mean = f / (M_PI * a * a);
  double worst = 0.0;
  for (std::size_t k = 0; k < axis.size(); ++k) {
    const ds::AxisStress e = profile == fem::PatchProfile::Hertz ? ds::hertz_on_axis(1.5 * p_mean, a, axis[k].z(), nu)
                                                                 : ds::uniform_disc_on_axis(p_mean, a, axis[k].z(), nu);
    worst = std::max({worst, std::abs(s[k].zz - e.vertical) / p_mean, std::abs(s[k].xx - e.radial) / p_mean,
                      std::abs(s[k].yy - e.radial) / p_mean});
  }
  return worst;
}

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

int main(int argc, char** argv) {
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
