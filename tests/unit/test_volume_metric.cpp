// Volume metric (24) and realization statistics.
#include "pipeline/frame_stress.h"
#include "substrate/layer_kernels.h"
#include "substrate/point_kernels.h"
#include "substrate/statistics.h"
#include "substrate/superposition.h"
#include "substrate/volume_metric.h"
#include "test_util.h"

#include <gtest/gtest.h>

#include <cstdio>

namespace ds = depostress;

TEST(VolumeMetric, UniformFieldGivesItsNorm) {
  // With no loads the metric is 0; for a field of constant s':s' it is sqrt(s':s').
  EXPECT_EQ(ds::volume_metric({}, ds::BoxZone{-1, 1, -1, 1, 0.1, 0.5, 4, 4, 4}, 0.3), 0.0);
  EXPECT_NEAR(ds::volume_metric_from_energy({4.0, 4.0, 4.0}), 2.0, 1e-15);
}

TEST(VolumeMetric, MidpointRuleConvergesAtSecondOrder) {
  // One normal load at the centre over a box below it; reference by 24-point Gauss per axis.
  ds::ContactLoads loads(1);
  loads[0].force = ds::Vec3(0.2, 0.0, 10.0);
  const double nu = 0.3;
  const ds::BoxZone box{-0.5, 0.5, -0.5, 0.5, 0.2, 0.6, 1, 1, 1};
  std::vector<double> gx, gw, gz, gwz;
  ds::testing::gauss_legendre(24, -0.5, 0.5, gx, gw);
  ds::testing::gauss_legendre(24, 0.2, 0.6, gz, gwz);
  double integral = 0.0;
  for (std::size_t i = 0; i < gx.size(); ++i)
    for (std::size_t j = 0; j < gx.size(); ++j)
      for (std::size_t k = 0; k < gz.size(); ++k)
        integral += gw[i] * gw[j] * gwz[k] * ds::deviatoric_energy(ds::point_load(loads[0].force, gx[i], gx[j], gz[k], nu));
  const double exact = std::sqrt(integral / (1.0 * 1.0 * 0.4));
  std::vector<double> err;
  for (int n : {4, 8, 16, 32}) {
    ds::BoxZone b = box;
    b.nx = b.ny = n, b.nz = n / 2;
    err.push_back(std::abs(ds::volume_metric(loads, b, nu) - exact) / exact);
  }
  for (std::size_t k = 1; k < err.size(); ++k) EXPECT_NEAR(std::log2(err[k - 1] / err[k]), 2.0, 0.25) << k;
  EXPECT_LT(err.back(), 1e-3);
}

TEST(Statistics, WelfordMatchesTheTwoPassFormulas) {
  ds::FieldStatistics s;
  const std::vector<std::vector<double>> samples{{1.0, 10.0}, {2.0, 30.0}, {4.0, 20.0}, {5.0, 0.0}};
  for (const auto& x : samples) s.add(x);
  EXPECT_EQ(s.count(), 4u);
  EXPECT_NEAR(s.mean()[0], 3.0, 1e-15);
  EXPECT_NEAR(s.mean()[1], 15.0, 1e-15);
  EXPECT_NEAR(s.stddev()[0], std::sqrt(10.0 / 3.0), 1e-14);  // sum of squares 10, M - 1 = 3
  EXPECT_NEAR(s.stddev()[1], std::sqrt(500.0 / 3.0), 1e-12);
  EXPECT_EQ(s.max()[1], 30.0);
}

TEST(Statistics, StudentQuantileByTableAndExpansion) {
  EXPECT_NEAR(ds::student_t_975(1), 12.706, 1e-3);
  EXPECT_NEAR(ds::student_t_975(7), 2.365, 1e-3);   // M = 8 realizations
  EXPECT_NEAR(ds::student_t_975(30), 2.042, 1e-3);
  EXPECT_NEAR(ds::student_t_975(40), 2.021, 1e-3);  // the expansion beyond the table
  EXPECT_NEAR(ds::student_t_975(120), 1.980, 1e-3);
  EXPECT_NEAR(ds::student_t_975(100000), 1.960, 1e-3);
  for (int n = 1; n < 200; ++n) EXPECT_GT(ds::student_t_975(n), ds::student_t_975(n + 1)) << n;  // decreasing
}

// The volume metric (24) on the elastic layer (point kernel), through StressEvaluator: the
// half-space sums (or FFT planes) plus the layer's correction grid per cell layer.
namespace {
ds::BoxZone layer_box() { return ds::BoxZone{-0.4, 0.4, -0.4, 0.4, 0.05, 0.45, 8, 8, 4}; }
ds::ContactLoads layer_loads() {
  ds::ContactLoads loads(30);
  for (int i = 0; i < 30; ++i) {
    loads[i].position = ds::Vec2(0.6 * std::sin(1.3 * i), 0.6 * std::cos(2.1 * i + 0.4));
    loads[i].force = ds::Vec3(0.0, 0.0, 1.0 + 0.03 * i);
  }
  return loads;
}
double metric_of(const std::vector<ds::Stress>& s) {
  std::vector<double> e(s.size());
  for (std::size_t i = 0; i < e.size(); ++i) e[i] = ds::deviatoric_energy(s[i]);
  return ds::volume_metric_from_energy(e);
}
}  // namespace

// Against the brute force: the Hankel quadrature (superpose_layer_loads) at every midpoint,
// H = 0.5, bonded and smooth, direct and FFT half-space paths. Measured: 3.1e-6 (bonded),
// 2.6e-6 (smooth) relative; the box's spacing is 0.2 H (no coarsening of the correction grid).
TEST(VolumeMetric, LayerMatchesHankelAtTheMidpoints) {
  const ds::BoxZone box = layer_box();
  const ds::ContactLoads loads = layer_loads();
  for (const auto base : {ds::LayerSpec::Base::Bonded, ds::LayerSpec::Base::Smooth}) {
    const ds::LayerSpec layer{0.5, 0.3, base};
    const double ref = metric_of(ds::superpose_layer_loads(loads, ds::midpoints(box), ds::PatchProfile::Uniform, layer));
    for (const auto method : {ds::PlaneMethod::Direct, ds::PlaneMethod::Fft}) {
      ds::StressEvaluator ev({}, box, 0.3, method, 10.0, std::nullopt, ds::LoadComponents::Normal);
      ev.use_layer(layer);
      const double m = ev.evaluate(loads).volume_metric;
      std::printf("layer metric vs Hankel brute force (base %d, method %d): %.2e relative\n", static_cast<int>(base),
                  static_cast<int>(method), m / ref - 1.0);
      EXPECT_NEAR(m / ref, 1.0, 5e-5) << "base " << static_cast<int>(base) << " method " << static_cast<int>(method);
      EXPECT_GT(ev.layer_table_seconds(), 0.0);
    }
    // The half-space metric differs by far more than the tolerance (the layer matters here).
    EXPECT_GT(std::abs(ds::volume_metric(loads, box, 0.3) / ref - 1.0), 1e-2);
  }
}

// H -> infinity: the layer's metric tends to the half-space's; the correction falls like
// (depth / H)^2 or faster, so H = 500 (1000 x the box's depth) leaves < 1e-5 relative.
TEST(VolumeMetric, LayerTendsToHalfspaceAsThicknessGrows) {
  const ds::BoxZone box = layer_box();
  const ds::ContactLoads loads = layer_loads();
  const double hs = ds::volume_metric(loads, box, 0.3);
  double previous = 1.0;
  for (const double H : {5.0, 50.0, 500.0}) {
    ds::StressEvaluator ev({}, box, 0.3, ds::PlaneMethod::Direct, 10.0, std::nullopt, ds::LoadComponents::Normal);
    ev.use_layer(ds::LayerSpec{H, 0.3, ds::LayerSpec::Base::Bonded});
    const double d = std::abs(ev.evaluate(loads).volume_metric / hs - 1.0);
    std::printf("H = %g: layer metric / half-space metric - 1 = %.2e\n", H, d);
    EXPECT_LT(d, previous);
    previous = d;
  }
  EXPECT_LT(previous, 1e-5);
}

TEST(VolumeMetricSum, IsTheMidpointRuleOverLayersInsideAWiderGrid) {
  // Two layers of 2 x 2 cells read out of a 4-wide grid (offset 1): cells with s':s' = 2 x 1^2
  // (a pure shear xy = 1 has s':s' = 2) in the first layer and 2 x 3^2 in the second:
  // (24) = sqrt((4 x 2 + 4 x 18) / 8) = sqrt(10).
  const ds::BoxZone box{0, 1, 0, 1, 0.1, 0.2, 2, 2, 2};
  std::vector<ds::Stress> wide(4 * 3);
  for (auto& s : wide) s.xy = 100.0;  // outside the box: must not count
  ds::VolumeMetricSum sum(box);
  std::vector<ds::Stress> a = wide, b = wide;
  for (int j = 0; j < 2; ++j)
    for (int i = 0; i < 2; ++i) a[j * 4 + 1 + i].xy = 1.0, b[j * 4 + 1 + i].xy = 3.0;
  sum.add_layer(a.data() + 1, 4);
  EXPECT_THROW(sum.value(), std::logic_error);  // one layer of two
  sum.add_layer(b.data() + 1, 4);
  EXPECT_NEAR(sum.value(), std::sqrt(10.0), 1e-14);
}

namespace {
// 1400 normal loads of 1-30 N over a 3 m disc (the paper scene's last frame has 1414).
ds::ContactLoads paper_like_loads() {
  ds::ContactLoads loads(1400);
  for (std::size_t k = 0; k < loads.size(); ++k) {
    const double r = 3.0 * std::sqrt((k + 0.5) / loads.size()), t = 2.39996 * k;  // a sunflower spiral
    loads[k].position = ds::Vec2(r * std::cos(t), r * std::sin(t));
    loads[k].force = ds::Vec3(0.0, 0.0, 1.0 + 29.0 * std::fmod(0.618 * k, 1.0));
  }
  return loads;
}
}  // namespace

TEST(VolumeMetric, SinglePrecisionBoxSumsAreTheDoubleSumsToTwoMillionthsOfThePeak) {
  // The paper's box (20 x 20 x 9 cells over 6 m x 6 m, 0.05-0.5 m deep), loads up to a
  // cell's midpoint and far beyond it.
  const ds::BoxZone box{-3.0, 3.0, -3.0, 3.0, 0.05, 0.5, 20, 20, 9};
  const ds::ContactLoads loads = paper_like_loads();
  ASSERT_TRUE(ds::single_precision_suits(loads, box));
  const auto single = ds::box_normal_stresses_single(loads, box, 0.3);
  const auto reference = ds::superpose_point_loads(loads, ds::midpoints(box), 0.3);
  ASSERT_EQ(single.size(), reference.size());
  double peak = 0.0, worst = 0.0;
  for (std::size_t i = 0; i < single.size(); ++i)
    for (int c = 0; c < 6; ++c)
      peak = std::max(peak, std::abs(reference[i].data()[c])),
      worst = std::max(worst, std::abs(single[i].data()[c] - reference[i].data()[c]));
  std::printf("single against double: %.2e of the peak stress\n", worst / peak);
  EXPECT_LT(worst / peak, 2e-6);
  EXPECT_GT(worst, 0.0);  // it is the float path
  // (24) itself: the model's (single) against volume_metric (double).
  ds::StressEvaluator ev({}, box, 0.3, ds::PlaneMethod::Direct, 10.0, std::nullopt, ds::LoadComponents::Normal);
  const double metric = ev.evaluate(loads).volume_metric, exact = ds::volume_metric(loads, box, 0.3);
  EXPECT_NEAR(metric, exact, 1e-6 * exact);
  EXPECT_NE(metric, exact);
}

TEST(VolumeMetric, SinglePrecisionOnlyWhereItsRangeHolds) {
  const ds::BoxZone box{-1.0, 1.0, -1.0, 1.0, 0.05, 0.5, 4, 4, 3};
  ds::ContactLoads loads = paper_like_loads();
  EXPECT_TRUE(ds::single_precision_suits(loads, box));
  EXPECT_FALSE(ds::single_precision_suits(loads, ds::BoxZone{-1.0, 1.0, -1.0, 1.0, 0.0, 1e-5, 4, 4, 1}));  // too shallow
  loads[3].force.x() = 0.1;  // a tangential part: the Cerruti terms are double only
  EXPECT_FALSE(ds::single_precision_suits(loads, box));
  loads[3].force.x() = 0.0, loads[5].force.z() = 2e10;  // beyond float's comfortable range
  EXPECT_FALSE(ds::single_precision_suits(loads, box));
  // The model then takes the double sums: (24) equals volume_metric's bit for bit.
  ds::StressEvaluator ev({}, box, 0.3, ds::PlaneMethod::Direct, 10.0, std::nullopt, ds::LoadComponents::Normal);
  EXPECT_EQ(ev.evaluate(loads).volume_metric, ds::volume_metric(loads, box, 0.3));
}
