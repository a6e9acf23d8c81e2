// FFT plane superposition against the direct sum (issue 4).
#include "substrate/fft_plane.h"
#include "substrate/real_fft2d.h"
#include "substrate/point_kernels.h"
#include "substrate/superposition.h"

#include "../plane_compare.h"

#include <gtest/gtest.h>

#include <random>

namespace ds = depostress;
using depostress::testing::relative_difference;
using depostress::testing::plane_nodes;

namespace {

ds::ContactLoads random_loads(int n, const ds::PlaneGrid& g, bool on_nodes, unsigned seed, double margin = 0.0) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> ux(g.x0 + margin, g.x0 + (g.nx - 1) * g.hx - margin);
  std::uniform_real_distribution<double> uy(g.y0 + margin, g.y0 + (g.ny - 1) * g.hy - margin);
  std::uniform_real_distribution<double> f(-1.0, 1.0);
  ds::ContactLoads loads(n);
  for (auto& l : loads) {
    double x = ux(rng), y = uy(rng);
    if (on_nodes) x = g.x0 + std::round((x - g.x0) / g.hx) * g.hx, y = g.y0 + std::round((y - g.y0) / g.hy) * g.hy;
    l.position = ds::Vec2(x, y);
    l.force = ds::Vec3(0.3 * f(rng), 0.3 * f(rng), 10.0 + 5.0 * f(rng));
  }
  return loads;
}

}  // namespace

TEST(CubicLagrange, ReproducesCubicsAndSumsToOne) {
  for (double t : {0.0, 0.25, 0.5, 0.9}) {
    double w[4];
    ds::cubic_lagrange_weights(t, w);
    for (int k = 0; k <= 3; ++k) {
      double m = 0.0;
      for (int a = 0; a < 4; ++a) m += w[a] * std::pow(a - 1.0, k);
      EXPECT_NEAR(m, std::pow(t, k), 1e-14) << "t " << t << " moment " << k;
    }
  }
}

TEST(FftPlane, MatchesDirectSumForLoadsOnNodes) {
  // Same discretized loads: agreement to 1e-8 relative on every plane point.
  const ds::PlaneGrid g{-1.0, -0.8, 0.05, 0.05, 41, 33, 0.05};
  const auto loads = random_loads(300, g, true, 1, 0.1);
  ds::FftPlane fft(g, 0.3);
  const auto a = fft.evaluate(loads);
  const auto b = ds::superpose_point_loads(loads, plane_nodes(g), 0.3);
  EXPECT_LT(relative_difference(a, b), 1e-8);
}

TEST(FftPlane, OffGridLoadsAgreeWithTheDirectSum) {
  // Shallow plane (depth = h: the near-field correction works) and a deep one (depth = 10 h).
  for (double depth : {0.05, 0.5}) {
    const ds::PlaneGrid g{-1.0, -1.0, 0.05, 0.05, 41, 41, depth};
    const auto loads = random_loads(400, g, false, 2, 0.1);
    ds::FftPlane fft(g, 0.3);
    const auto a = fft.evaluate(loads);
    const auto b = ds::superpose_point_loads(loads, plane_nodes(g), 0.3);
    EXPECT_LT(relative_difference(a, b), 2e-4) << "depth " << depth;
  }
}

TEST(FftPlane, LoadsOutsideTheGridAreAddedExactly) {
  const ds::PlaneGrid g{0.0, 0.0, 0.1, 0.1, 16, 16, 0.2};
  ds::ContactLoads loads(2);
  loads[0].position = ds::Vec2(-0.5, 0.7), loads[0].force = ds::Vec3(0.2, 0.1, 5.0);  // off the plane
  loads[1].position = ds::Vec2(1.5, 1.5), loads[1].force = ds::Vec3(0.0, 0.0, 3.0);   // on the last node
  ds::FftPlane fft(g, 0.25);
  EXPECT_LT(relative_difference(fft.evaluate(loads), ds::superpose_point_loads(loads, plane_nodes(g), 0.25)), 1e-12);
}

TEST(FftPlane, ReusesItsPlansAcrossFrames) {
  const ds::PlaneGrid g{-0.5, -0.5, 0.05, 0.05, 21, 21, 0.1};
  ds::FftPlane fft(g, 0.3);
  const auto l1 = random_loads(50, g, false, 3, 0.1), l2 = random_loads(80, g, false, 4, 0.1);
  const auto first = fft.evaluate(l1);
  fft.evaluate(l2);
  const auto again = fft.evaluate(l1);  // no state leaks from one frame into the next
  EXPECT_LT(relative_difference(again, first), 1e-14);
}


TEST(FftPlane, ANormalOnlyPlaneIsTheFullPlaneOnNormalLoadsAtAThirdOfItsKernels) {
  // Its Boussinesq kernels are sampled row by row (add_normal_point_load), the full plane's by
  // point_load node by node: the same field to round-off, on and off the grid, near and far.
  for (double depth : {0.05, 0.5}) {
    const ds::PlaneGrid g{-1.0, -0.9, 0.05, 0.05, 41, 37, depth};
    ds::ContactLoads loads = random_loads(300, g, false, 5, -0.2);  // some beyond the edges
    for (auto& l : loads) l.force.x() = 0.0, l.force.y() = 0.0;
    ds::FftPlane full(g, 0.3, 6.0, nullptr, nullptr, 8), normal(g, 0.3, 6.0, nullptr, nullptr, 8, true);
    EXPECT_TRUE(normal.normal_only());
    EXPECT_FALSE(full.normal_only());
    EXPECT_LT(relative_difference(normal.evaluate(loads), full.evaluate(loads)), 1e-12) << "depth " << depth;
    // 6 kernel spectra and one load grid instead of 18 and three.
    EXPECT_LT(normal.memory_bytes(), 0.45 * full.memory_bytes());
    loads[7].force.x() = 0.1;
    EXPECT_THROW(normal.evaluate(loads), std::invalid_argument);
    EXPECT_NO_THROW(full.evaluate(loads));
  }
}
#include "pipeline/frame_stress.h"

TEST(StressEvaluator, FftAndDirectPathsAgreeOnPlanesAndTheVolumeMetric) {
  ds::OutputParams out;
  ds::PlaneSet plane;
  plane.name = "top", plane.depth = 0.05, plane.x_min = plane.y_min = -1.0, plane.x_max = plane.y_max = 1.0;
  plane.nx = plane.ny = 41;
  out.planes.push_back(plane);
  const auto sets = ds::build_evaluation_sets(out);
  const ds::BoxZone box{-0.5, 0.5, -0.5, 0.5, 0.05, 0.3, 12, 12, 5};
  const ds::PlaneGrid g{-1.0, -1.0, 0.05, 0.05, 41, 41, 0.05};
  const auto loads = random_loads(300, g, false, 9, 0.1);
  ds::StressEvaluator fft(sets, box, 0.3, ds::PlaneMethod::Fft, 6.0), direct(sets, box, 0.3, ds::PlaneMethod::Direct, 6.0);
  const ds::FrameStress a = fft.evaluate(loads), b = direct.evaluate(loads);
  EXPECT_LT(relative_difference(a.sets[0].tensor, b.sets[0].tensor), 2e-4);
  EXPECT_NEAR(a.volume_metric, b.volume_metric, 1e-3 * b.volume_metric);
  EXPECT_NEAR(a.sets[0].peak_dev_norm, b.sets[0].peak_dev_norm, 1e-3 * b.sets[0].peak_dev_norm);
}

TEST(StressEvaluator, NormalComponentsEqualTheFieldOfTheNormalLoadsOnEveryPath) {
  // load_components = "normal": FFT (which then skips the tangential transforms) and direct both
  // give the field of normal_part(loads); "all" differs from it by the Cerruti fields.
  ds::OutputParams out;
  ds::PlaneSet plane;
  plane.name = "top", plane.depth = 0.05, plane.x_min = plane.y_min = -1.0, plane.x_max = plane.y_max = 1.0;
  plane.nx = plane.ny = 41;
  out.planes.push_back(plane);
  const auto sets = ds::build_evaluation_sets(out);
  const ds::PlaneGrid g{-1.0, -1.0, 0.05, 0.05, 41, 41, 0.05};
  const auto loads = random_loads(300, g, false, 11, 0.1);
  const ds::BoxZone box{-0.5, 0.5, -0.5, 0.5, 0.05, 0.3, 12, 12, 5};
  for (ds::PlaneMethod method : {ds::PlaneMethod::Fft, ds::PlaneMethod::Direct}) {
    ds::StressEvaluator normal(sets, box, 0.3, method, 6.0, std::nullopt, ds::LoadComponents::Normal);
    ds::StressEvaluator all(sets, box, 0.3, method, 6.0, std::nullopt, ds::LoadComponents::All);
    ds::StressEvaluator reference(sets, box, 0.3, ds::PlaneMethod::Direct, 6.0);
    const ds::FrameStress n = normal.evaluate(loads), a = all.evaluate(loads);
    const ds::FrameStress r = reference.evaluate(ds::normal_part(loads));
    EXPECT_LT(relative_difference(n.sets[0].tensor, r.sets[0].tensor), 2e-4);
    EXPECT_NEAR(n.volume_metric, r.volume_metric, 1e-3 * r.volume_metric);
    EXPECT_GT(relative_difference(a.sets[0].tensor, r.sets[0].tensor), 1e-3);
  }
}

TEST(StressEvaluator, SurfacePlaneTakesThePatchClosedForms) {
  // A plane at depth 0 with the patch kernel and normal loads: the direct closed forms (no FFT
  // kernel exists at the surface), equal to patch_load at depth 0 node by node.
  ds::OutputParams out;
  ds::PlaneSet plane;
  plane.name = "surface", plane.depth = 0.0, plane.x_min = plane.y_min = -0.5, plane.x_max = plane.y_max = 0.5;
  plane.nx = plane.ny = 33;
  out.planes.push_back(plane);
  const auto sets = ds::build_evaluation_sets(out);
  ds::ContactLoads loads(2);
  loads[0].position = ds::Vec2(0.01, 0.02), loads[0].force = ds::Vec3(0.3, 0.1, 10.0), loads[0].contact_radius = 0.02;
  loads[1].position = ds::Vec2(-0.2, 0.1), loads[1].force = ds::Vec3(0.0, 0.0, 5.0), loads[1].contact_radius = 0.015;
  ds::PatchKernelOptions o;
  ds::StressEvaluator e(sets, std::nullopt, 0.3, ds::PlaneMethod::Auto, 6.0, o, ds::LoadComponents::Normal);
  const ds::FrameStress f = e.evaluate(loads);
  for (std::size_t k = 0; k < sets[0].points.size(); k += 37) {
    const ds::Vec3& q = sets[0].points[k];
    ds::Stress ref = ds::patch_load(ds::Vec3(0, 0, 10.0), 0.02, q.x() - 0.01, q.y() - 0.02, 0.0, 0.3, o);
    ref += ds::patch_load(ds::Vec3(0, 0, 5.0), 0.015, q.x() + 0.2, q.y() - 0.1, 0.0, 0.3, o);
    for (int c = 0; c < 6; ++c) EXPECT_NEAR(const_cast<ds::Stress&>(f.sets[0].tensor[k]).data()[c], ref.data()[c], 1e-9) << k;
  }
}

#include "substrate/layer_kernels.h"

TEST(StressEvaluator, LayerPlanesAreTheHalfspacePlanePlusTheLayerCorrection) {
  // substrate.model = "layer": a plane (FFT half-space + correction) and a probe set equal the
  // layer's Hankel point evaluation at their points.
  ds::OutputParams out;
  ds::PlaneSet plane;
  plane.name = "base", plane.depth = 0.3, plane.x_min = plane.y_min = -0.6, plane.x_max = plane.y_max = 0.6;
  plane.nx = plane.ny = 25;
  out.planes.push_back(plane);
  ds::ProbeSet probes;
  probes.name = "p", probes.points = {ds::Vec3(0.05, -0.1, 0.15), ds::Vec3(0.0, 0.0, 0.3)};
  out.probes.push_back(probes);
  const auto sets = ds::build_evaluation_sets(out);
  ds::ContactLoads loads(20);
  for (int k = 0; k < 20; ++k) {
    loads[k].position = ds::Vec2(0.3 * std::cos(2.4 * k) * std::sqrt(k / 20.0), 0.3 * std::sin(2.4 * k) * std::sqrt(k / 20.0));
    loads[k].force = ds::Vec3(0.0, 0.0, 5.0 + k % 3);
  }
  const ds::LayerSpec layer{0.3, 0.3, ds::LayerSpec::Base::Bonded};
  ds::StressEvaluator e(sets, std::nullopt, 0.3, ds::PlaneMethod::Fft, 6.0, std::nullopt, ds::LoadComponents::Normal);
  e.use_layer(layer);
  const ds::FrameStress f = e.evaluate(loads);
  double peak = 0.0, diff = 0.0;
  for (std::size_t k = 0; k < sets[0].points.size(); k += 29) {
    const ds::Stress ref = ds::superpose_layer_loads(loads, {sets[0].points[k]}, ds::PatchProfile::Uniform, layer)[0];
    for (int c = 0; c < 6; ++c)
      diff = std::max(diff, std::abs(f.sets[0].tensor[k].data()[c] - ref.data()[c])), peak = std::max(peak, std::abs(ref.data()[c]));
  }
  EXPECT_LT(diff, 5e-4 * peak);  // the half-space FFT (r_c = 6) and the correction plane, ~1e-4 each
  // Probes with the point kernel take the tabulated correction (substrate/layer_kernels.h,
  // LayerCorrectionTable): within its stated 1e-5 F/H^2 per load of the Hankel evaluation.
  const auto ref = ds::superpose_layer_loads(loads, sets[1].points, ds::PatchProfile::Uniform, layer);
  double total = 0.0;
  for (const ds::ContactLoad& l : loads) total += std::abs(l.force.z());
  for (std::size_t k = 0; k < ref.size(); ++k)
    EXPECT_NEAR(f.sets[1].tensor[k].zz, ref[k].zz, 1e-5 * total / (layer.thickness * layer.thickness));
  // The base carries more than the half-space says (bonded): |szz| larger at the centre node.
  ds::StressEvaluator hs(sets, std::nullopt, 0.3, ds::PlaneMethod::Fft, 6.0, std::nullopt, ds::LoadComponents::Normal);
  const std::size_t centre = 12 * 25 + 12;
  EXPECT_GT(std::abs(f.sets[0].tensor[centre].zz), 1.1 * std::abs(hs.evaluate(loads).sets[0].tensor[centre].zz));
}

namespace {
// The paper scene's sets (paper_figures/scenes/zohdi2016.toml): two 121^2 maps over +-3 m at
// depths 0.05 and 0.5 m, the volume box 20 x 20 x 9 cells over +-1 m, 0.05-0.5 m deep.
std::vector<ds::EvaluationSet> paper_sets() {
  ds::OutputParams out;
  for (const double depth : {0.05, 0.5}) {
    ds::PlaneSet plane;
    plane.name = depth < 0.1 ? "top" : "bottom", plane.depth = depth;
    plane.x_min = plane.y_min = -3.0, plane.x_max = plane.y_max = 3.0, plane.nx = plane.ny = 121;
    out.planes.push_back(plane);
  }
  return ds::build_evaluation_sets(out);
}
}  // namespace

// Issue 23: the volume metric (24) on FFT planes (plane_method = "fft") against the direct sums
// on the paper scene's box, 400 normal loads spread over the pile's footprint, near-field radius 6
// spacings (the scene default). Measured: -5.7e-5 relative here (either grid extent); on the
// paper run's own 101 frames (stress --from, --method fft against direct) 1.5e-5 of the largest
// (24), 3.0e-5 of a frame's own at worst.
TEST(StressEvaluator, VolumeMetricOnFftPlanesMatchesTheDirectSumOnThePaperBox) {
  const ds::BoxZone box{-1.0, 1.0, -1.0, 1.0, 0.05, 0.5, 20, 20, 9};
  const ds::PlaneGrid footprint{-1.0, -1.0, 0.05, 0.05, 41, 41, 0.05};
  const auto loads = random_loads(400, footprint, false, 23, 0.1);
  ds::StressEvaluator fft({}, box, 0.3, ds::PlaneMethod::Fft, 6.0, std::nullopt, ds::LoadComponents::Normal);
  ds::StressEvaluator direct({}, box, 0.3, ds::PlaneMethod::Direct, 6.0, std::nullopt, ds::LoadComponents::Normal);
  ds::StressEvaluator fft_maps(paper_sets(), box, 0.3, ds::PlaneMethod::Fft, 6.0, std::nullopt, ds::LoadComponents::Normal);
  const double ref = direct.evaluate(loads).volume_metric;
  const double a = fft.evaluate(loads).volume_metric, b = fft_maps.evaluate(loads).volume_metric;
  std::printf("(24) on FFT planes / direct - 1: %.2e (box alone), %.2e (layers over the maps' extent)\n", a / ref - 1.0,
              b / ref - 1.0);
  EXPECT_NEAR(a / ref, 1.0, 1.5e-4);
  EXPECT_NEAR(b / ref, 1.0, 1.5e-4);
}

// Auto sums the volume metric directly at any box size (the FFT layers cost more, see
// SubstrateModel::evaluate_loads), while a map of as many nodes takes the FFT.
TEST(StressEvaluator, AutoSumsTheVolumeMetricDirectlyEvenOnLargeLayers) {
  const ds::BoxZone box{-1.0, 1.0, -1.0, 1.0, 0.05, 0.5, 40, 40, 3};  // 1600 nodes per layer
  const ds::PlaneGrid footprint{-1.0, -1.0, 0.05, 0.05, 41, 41, 0.05};
  const auto loads = random_loads(200, footprint, false, 5, 0.1);
  ASSERT_TRUE(ds::StressEvaluator::auto_uses_fft(loads.size(), 40 * 40));
  ds::StressEvaluator autom({}, box, 0.3, ds::PlaneMethod::Auto, 6.0, std::nullopt, ds::LoadComponents::Normal);
  ds::StressEvaluator direct({}, box, 0.3, ds::PlaneMethod::Direct, 6.0, std::nullopt, ds::LoadComponents::Normal);
  ds::StressEvaluator fft({}, box, 0.3, ds::PlaneMethod::Fft, 6.0, std::nullopt, ds::LoadComponents::Normal);
  const double a = autom.evaluate(loads).volume_metric, d = direct.evaluate(loads).volume_metric;
  EXPECT_EQ(a, d);
  EXPECT_NE(fft.evaluate(loads).volume_metric, d);  // the FFT's round-off shows: the paths differ
}

TEST(LagrangeWeights, TheFourNodeCasesAreTheGeneralRule) {
  for (double t : {0.0, 0.3, 0.77}) {
    double g[4], w[4];
    ds::lagrange_weights(4, -1, t, g);
    ds::cubic_lagrange_weights(t, w);
    for (int a = 0; a < 4; ++a) EXPECT_NEAR(w[a], g[a], 1e-15) << "cubic, t " << t;
    ds::lagrange_weights(4, 0, t + 1.0, g);
    ds::lagrange4(t + 1.0, w);
    for (int a = 0; a < 4; ++a) EXPECT_NEAR(w[a], g[a], 1e-15) << "lagrange4, t " << t;
  }
}

TEST(FftPlane, AFilledMarginKeepsThePeriodAndGridsLoadsFartherOut) {
  const ds::PlaneGrid g{-3.0, -3.0, 0.05, 0.05, 121, 121, 0.05};  // the paper's maps: period 256 for margin 4
  EXPECT_EQ(ds::FftPlane::filled_margin(g, 4), 7);
  EXPECT_EQ(ds::FftPlane::filled_margin(g, 6), 7);  // the same period: the same plane
  EXPECT_EQ(ds::FftPlane::filled_margin(g, 7), 7);
  for (int m : {4, 9, 13, 20}) {
    const int f = ds::FftPlane::filled_margin(g, m);
    EXPECT_GE(f, m);
    EXPECT_EQ(ds::RealFft2d::fast_size(2 * (121 + f) - 1), ds::RealFft2d::fast_size(2 * (121 + m) - 1)) << m;
    EXPECT_GT(ds::RealFft2d::fast_size(2 * (121 + f + 1) - 1), ds::RealFft2d::fast_size(2 * (121 + m) - 1)) << m;
  }
  // A load 4 nodes past the edge: gridded with the filled margin 7, as exact as the direct sum.
  ds::ContactLoads loads(2);
  loads[0].position = ds::Vec2(3.2, 0.31), loads[0].force = ds::Vec3(0.0, 0.0, 5.0);
  loads[1].position = ds::Vec2(-1.0, 2.0), loads[1].force = ds::Vec3(0.0, 0.0, 3.0);
  ds::FftPlane plane(g, 0.3, 6.0, nullptr, nullptr, ds::FftPlane::filled_margin(g, 4), true);
  EXPECT_LT(relative_difference(plane.evaluate(loads), ds::superpose_point_loads(loads, plane_nodes(g), 0.3)), 2e-4);
}
