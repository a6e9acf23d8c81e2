// FEM reference (label fem): the semi-analytic layer solution (fem_reference/layer_solution.h)
// and the Richardson/GCI estimate as a pure function.
#include "compare.h"
#include "estimate.h"
#include "layer_solution.h"
#include "substrate/patch_closed_forms.h"

#include <gtest/gtest.h>

#include <cmath>

namespace ds = depostress;
namespace fem = depostress::fem;

TEST(LayerSolution, HalfSpaceLimitReproducesTheClosedFormsOnTheAxis) {
  // The Hankel-transform code with h = infinity against Johnson's closed forms: this is what makes
  // the finite-h values below trustworthy (same code, two more boundary conditions).
  const double a = 0.05, nu = 0.3;
  for (double z : {0.25 * a, a, 2 * a, 5 * a}) {
    const ds::AxisStress u = fem::layer_on_axis(fem::PatchProfile::Uniform, 1.0, a, fem::kHalfSpace, z, nu, fem::LayerBase::Bonded);
    const ds::AxisStress ue = ds::uniform_disc_on_axis(1.0, a, z, nu);
    EXPECT_NEAR(u.vertical, ue.vertical, 1e-7) << z;
    EXPECT_NEAR(u.radial, ue.radial, 1e-7) << z;
    const ds::AxisStress h = fem::layer_on_axis(fem::PatchProfile::Hertz, 1.0, a, fem::kHalfSpace, z, nu, fem::LayerBase::Smooth);
    const ds::AxisStress he = ds::hertz_on_axis(1.0, a, z, nu);
    EXPECT_NEAR(h.vertical, he.vertical, 1e-7) << z;
    EXPECT_NEAR(h.radial, he.radial, 1e-7) << z;
  }
}

TEST(LayerSolution, TwoRadiiThickLayerOnARigidBaseMatchesThePublishedValues) {
  // Uniform pressure q on a disc of radius a, layer h = 2a, nu = 0.3, vertical stress on the axis
  // at the base: -sigma_zz(0, h)/q = 0.28 for the half-space, about 0.40 on a rough (bonded) rigid
  // base and 0.47 on a smooth one; the values quoted in issue 13 from the classical layer tables
  // (Burmister 1943/45; Poulos & Davis, Elastic Solutions for Soil and Rock Mechanics, 1974, ch. 5
  // "finite layer on a rigid base"). We could not read the tables themselves; this code reproduces
  // the quoted two-digit values: 0.4002 bonded, 0.4711 smooth, 0.2845 half-space.
  const double a = 1.0, h = 2.0, nu = 0.3;
  const double bonded = -fem::layer_on_axis(fem::PatchProfile::Uniform, 1.0, a, h, h, nu, fem::LayerBase::Bonded).vertical;
  const double smooth = -fem::layer_on_axis(fem::PatchProfile::Uniform, 1.0, a, h, h, nu, fem::LayerBase::Smooth).vertical;
  const double half = -fem::layer_on_axis(fem::PatchProfile::Uniform, 1.0, a, fem::kHalfSpace, h, nu, fem::LayerBase::Bonded).vertical;
  EXPECT_NEAR(half, 0.28, 0.005);
  EXPECT_NEAR(bonded, 0.40, 0.005);
  EXPECT_NEAR(smooth, 0.47, 0.005);
  // Near the top a layer is a half-space: at z = a/4 within 2 % of q even for h = 2a.
  EXPECT_NEAR(fem::layer_on_axis(fem::PatchProfile::Uniform, 1.0, a, h, 0.25, nu, fem::LayerBase::Bonded).vertical,
              ds::uniform_disc_on_axis(1.0, a, 0.25, nu).vertical, 0.02);
  // A deep layer tends to the half-space: h = 200a, z = 5a within 1e-3 q.
  EXPECT_NEAR(fem::layer_on_axis(fem::PatchProfile::Uniform, 1.0, a, 200.0, 5.0, nu, fem::LayerBase::Bonded).vertical,
              ds::uniform_disc_on_axis(1.0, a, 5.0, nu).vertical, 1e-3);
}

TEST(RichardsonEstimate, ObservedOrderAndABoundOnTheTrueErrorOfAConvergingSequence) {
  // q_k = q* + C 2^{-p k} (+ a small second-order term) on three meshes: the observed order is p
  // and the estimate of the finest answer's error is at least the true error.
  for (double p : {1.0, 1.5, 2.0}) {
    std::vector<std::vector<ds::Stress>> levels;
    const double exact = -1.0, c = 0.2;
    for (int k = 0; k < 3; ++k) {
      ds::Stress s;
      s.zz = exact + c * std::pow(2.0, -p * k) + 0.01 * std::pow(4.0, -k);
      s.xx = 0.5 * s.zz;
      levels.push_back({s});
    }
    const fem::EstimatedSet e = fem::richardson_estimate(levels, 1.0);
    EXPECT_TRUE(e.order_observed);
    EXPECT_NEAR(e.order, p, 0.15) << p;
    const double true_error = std::abs(levels.back()[0].zz - exact);
    EXPECT_GE(e.error[0].zz, true_error) << p;
    EXPECT_LT(e.error[0].zz, 3.0 * true_error) << p;  // not uselessly pessimistic
    EXPECT_NEAR(e.max_relative_error, std::max(e.error[0].zz, e.dev_error[0]), 1e-15);
  }
  // Two meshes: assumed order 1, safety factor 3; one mesh: no estimate (infinite).
  std::vector<std::vector<ds::Stress>> two(2, std::vector<ds::Stress>(1));
  two[0][0].zz = -0.9, two[1][0].zz = -0.95;
  const fem::EstimatedSet e2 = fem::richardson_estimate(two, 1.0);
  EXPECT_FALSE(e2.order_observed);
  EXPECT_NEAR(e2.error[0].zz, 3.0 * 0.05, 1e-12);
  EXPECT_TRUE(std::isinf(fem::richardson_estimate({two[0]}, 1.0).max_relative_error));
}

TEST(CompareMetrics, ThreeNumbersAndUnresolvedPoints) {
  // Four points: FEM |s'| with estimates, patch and point superpositions.
  const std::vector<double> fem = {100.0, 50.0, 10.0, 0.5}, err = {1.0, 5.0, 0.1, 0.01};
  const std::vector<double> patch = {95.0, 48.0, 10.2, 0.4}, point = {120.0, 49.0, 10.2, 0.4};
  const fem::SetMetrics m = fem::compare_metrics(fem, err, patch, point);
  EXPECT_DOUBLE_EQ(m.peak_fem, 100.0);
  EXPECT_DOUBLE_EQ(m.peak_patch, 95.0);
  EXPECT_DOUBLE_EQ(m.fe_error, 5.0 / 100.0);
  // Point 1: estimate 5 > |50 - 48| / 3: unresolved; point 2: 0.1 <= 0.2 / 3? no: 0.1 > 0.0667 -> unresolved.
  EXPECT_EQ(m.unresolved, (std::vector<int>{0, 1, 1, 0}));
  EXPECT_EQ(m.n_unresolved, 2);
  EXPECT_TRUE(std::isnan(m.rel_finite_depth[1]));
  EXPECT_NEAR(m.rel_finite_depth[0], 5.0 / 95.0, 1e-15);
  // Point 3: floored at 1 % of the patch peak (0.95): |0.5 - 0.4| / 0.95.
  EXPECT_NEAR(m.rel_finite_depth[3], 0.1 / 0.95, 1e-15);
  EXPECT_NEAR(m.finite_depth_max, 0.1 / 0.95, 1e-15);
  EXPECT_NEAR(m.finite_depth_mean, 0.5 * (5.0 / 95.0 + 0.1 / 0.95), 1e-15);
  EXPECT_NEAR(m.near_field_max, 25.0 / 95.0, 1e-15);
  EXPECT_NEAR(m.near_field_mean, (25.0 / 95.0 + 1.0 / 48.0) / 4.0, 1e-15);
}

TEST(CompareMetrics, TheRunsModelAgainstTheFemAtEveryPoint) {
  // The same four FEM points against a model column (model_metrics, compare.h).
  const std::vector<double> fem = {100.0, 50.0, 10.0, 0.5}, err = {1.0, 5.0, 0.1, 0.01};
  const std::vector<double> model = {98.0, 53.0, 10.05, 0.2};
  const fem::ModelMetrics m = fem::model_metrics(fem, err, model);
  EXPECT_DOUBLE_EQ(m.peak_model, 98.0);
  // Relative to the model value, floored at 1 % of its peak (0.98) for the last point.
  EXPECT_NEAR(m.rel_model[0], 2.0 / 98.0, 1e-15);
  EXPECT_NEAR(m.rel_model[1], 3.0 / 53.0, 1e-15);
  EXPECT_NEAR(m.rel_model[3], 0.3 / 0.98, 1e-15);
  EXPECT_NEAR(m.max, 0.3 / 0.98, 1e-15);
  EXPECT_NEAR(m.mean, (2.0 / 98.0 + 3.0 / 53.0 + 0.05 / 10.05 + 0.3 / 0.98) / 4.0, 1e-15);
  // The largest difference relative to the FEM peak: 3 at point 1.
  EXPECT_NEAR(m.peak_relative, 3.0 / 100.0, 1e-15);
  // Beyond the FEM's own estimate: 2 > 1 (point 0), 3 <= 5, 0.05 <= 0.1, 0.3 > 0.01.
  EXPECT_EQ(m.beyond, (std::vector<int>{1, 0, 0, 1}));
  EXPECT_EQ(m.n_beyond, 2);
  // The model equal to the FEM: nothing beyond, every difference zero.
  const fem::ModelMetrics same = fem::model_metrics(fem, err, fem);
  EXPECT_EQ(same.n_beyond, 0);
  EXPECT_DOUBLE_EQ(same.max, 0.0);
  EXPECT_DOUBLE_EQ(same.peak_relative, 0.0);
}

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
