// FFT planes on a stack of layers: the half-space FftPlane carrying the stack's tabulated
// correction in its kernel (substrate/fft_plane.h) against the tables summed node by node
// (StackTables::superpose, itself checked against an independent solution in
// test_layered_reference.cpp), on grids finer and coarser than the correction's length.
#include "substrate/fft_plane.h"
#include "substrate/layer_stack.h"
#include "substrate/stack_kernels.h"
#include "substrate/substrate_model.h"

#include "../plane_compare.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <numbers>
#include <random>
#include <stdexcept>

namespace ds = depostress;
using depostress::testing::max_abs;
using depostress::testing::max_abs_difference;
using depostress::testing::relative_difference;

namespace {

// The coated paper scene's stack (paper_figures/scenes/zohdi2016_coated.toml).
ds::LayerStack coating() {
  ds::LayerStack st;
  st.layers = {{0.02, 200e9, 0.25, ds::LayerInterface::Bonded},
               {0.01, 60e9, 0.3, ds::LayerInterface::Bonded},
               {0.03, 30e9, 0.3, ds::LayerInterface::Bonded}};
  st.base = ds::StackBase::HalfSpace;
  st.base_youngs = 20e9;
  st.base_poisson = 0.3;
  return st;
}

// Normal loads over the grid and `outside` spacings beyond its edges.
ds::ContactLoads normal_loads(int n, const ds::PlaneGrid& g, double outside, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> ux(g.x0 - outside * g.hx, g.x0 + (g.nx - 1 + outside) * g.hx);
  std::uniform_real_distribution<double> uy(g.y0 - outside * g.hy, g.y0 + (g.ny - 1 + outside) * g.hy);
  std::uniform_real_distribution<double> f(0.5, 1.5);
  ds::ContactLoads loads(n);
  for (auto& l : loads) l.position = ds::Vec2(ux(rng), uy(rng)), l.force = ds::Vec3(0.0, 0.0, 100.0 * f(rng));
  return loads;
}

}  // namespace

TEST(StackFftPlane, EqualsTheTablesNodeByNodeOnFineAndCoarseGrids) {
  // The correction length at the coat's base (0.02 m) is 0.02 m: spacings of a quarter of it
  // (fine) and of 1.25 times it (the coated scene's 81^2 map over +-1 m). Loads inside the plane,
  // in its load margin (2 spacings out) and beyond it (6 spacings: summed directly). Measured
  // 3e-6 .. 6e-5 of the peak component (the half-space FftPlane's own far-field error).
  const ds::LayerStack stack = coating();
  ds::StackTables tables(stack, false);
  for (const double h : {0.005, 0.025}) {
    for (const double depth : {0.02, 0.045}) {
      const ds::PlaneGrid g{-20 * h, -15 * h, h, h, 41, 31, depth};
      const ds::PointLoadCorrection& table = tables.at(depth, 200 * h);
      ds::FftPlane plane(g, stack.surface_poisson(), 10.0, nullptr, &table);
      for (const double outside : {-1.0, 2.0, 6.0}) {
        const ds::ContactLoads loads = normal_loads(150, g, outside, 7);
        const double e = relative_difference(plane.evaluate(loads), tables.superpose(loads, ds::testing::plane_nodes(g)));
        EXPECT_LT(e, 2e-4) << "h " << h << " depth " << depth << " loads out to " << outside << " spacings";
      }
    }
  }
}

TEST(StackFftPlane, IsTheHalfSpacePlaneWhereTheStackIsTheHalfSpace) {
  // Three layers of the half-space's own material: the correction vanishes, the plane is the
  // half-space FftPlane's (a sign error in the correction's sampling would show here only if the
  // tables did not vanish: test_layer_stack checks they do; this checks the plane adds them).
  ds::LayerStack st;
  st.layers = {{0.02, 70e9, 0.3, ds::LayerInterface::Bonded}, {0.05, 70e9, 0.3, ds::LayerInterface::Bonded}};
  st.base = ds::StackBase::HalfSpace, st.base_youngs = 70e9, st.base_poisson = 0.3;
  ds::StackTables tables(st, false);
  const ds::PlaneGrid g{-0.5, -0.5, 0.025, 0.025, 41, 41, 0.03};
  ds::FftPlane stack_plane(g, 0.3, 10.0, nullptr, &tables.at(g.depth, 2.0));
  ds::FftPlane half_space(g, 0.3, 10.0);
  const ds::ContactLoads loads = normal_loads(100, g, 1.0, 3);
  EXPECT_LT(relative_difference(stack_plane.evaluate(loads), half_space.evaluate(loads)), 1e-9);
}

TEST(StackFftPlane, ANormalLoadPlaneRefusesTangentialLoads) {
  const ds::LayerStack stack = coating();
  ds::StackTables tables(stack, false);
  const ds::PlaneGrid g{-0.5, -0.5, 0.05, 0.05, 21, 21, 0.1};
  ds::FftPlane plane(g, stack.surface_poisson(), 10.0, nullptr, &tables.at(g.depth, 2.0));
  ds::ContactLoads loads = normal_loads(3, g, 0.0, 1);
  loads[1].force.x() = 1.0;
  EXPECT_THROW(plane.evaluate(loads), std::invalid_argument);
}

TEST(StackFftPlane, SubstrateModelFftAndDirectAgreeOnPlanesAndTheVolumeMetric) {
  // The model's Auto/Fft path (the kernel carries the tables) against its Direct path (half-space
  // sums plus the correction node by node or by the correction grid), a coarse and a fine plane.
  ds::SubstrateOptions o;
  o.stack = coating();
  o.normal_only = true;
  std::vector<ds::EvaluationSet> sets;
  for (const auto& [name, h, depth] : {std::tuple{"coarse", 0.025, 0.02}, std::tuple{"fine", 0.005, 0.05}}) {
    ds::EvaluationSet s;
    s.name = name, s.kind = ds::SetKind::Plane, s.nx = s.ny = 41, s.depth = depth;
    for (int j = 0; j < 41; ++j)
      for (int i = 0; i < 41; ++i) s.points.emplace_back(-20 * h + i * h, -20 * h + j * h, depth);
    sets.push_back(s);
  }
  const ds::BoxZone box{-0.2, 0.2, -0.2, 0.2, 0.01, 0.2, 16, 16, 4};
  o.plane_method = ds::PlaneMethod::Fft;
  ds::SubstrateModel fft(o, sets, box);
  o.plane_method = ds::PlaneMethod::Direct;
  ds::SubstrateModel direct(o, sets, box);
  const ds::PlaneGrid g{-0.1, -0.1, 0.01, 0.01, 21, 21, 0.02};
  const ds::ContactLoads loads = normal_loads(200, g, 0.0, 11);
  const ds::FrameStress a = fft.evaluate(loads), b = direct.evaluate(loads);
  for (std::size_t k = 0; k < sets.size(); ++k) {
    EXPECT_LT(relative_difference(a.sets[k].tensor, b.sets[k].tensor), 2e-4) << sets[k].name;
    EXPECT_NEAR(a.sets[k].peak_dev_norm, b.sets[k].peak_dev_norm, 1e-3 * b.sets[k].peak_dev_norm) << sets[k].name;
  }
  EXPECT_NEAR(a.volume_metric, b.volume_metric, 1e-4 * b.volume_metric);  // measured 2.4e-6
}

TEST(StackFftPlane, AFrameDependsOnItsOwnLoadsAlone) {
  // A resumed run starts with a fresh model: the plane's load grid and the tables' reach must be
  // chosen from the frame's loads, not grown from earlier frames. A model that has seen a wide
  // deposit answers a narrow one bit for bit as a fresh model does (plane, line, volume).
  ds::SubstrateOptions o;
  o.stack = coating();
  o.normal_only = true;
  ds::EvaluationSet plane, line;
  plane.name = "plane", plane.kind = ds::SetKind::Plane, plane.nx = plane.ny = 33, plane.depth = 0.02;
  for (int j = 0; j < 33; ++j)
    for (int i = 0; i < 33; ++i) plane.points.emplace_back(-0.4 + 0.025 * i, -0.4 + 0.025 * j, 0.02);
  line.name = "line", line.kind = ds::SetKind::Line;
  for (int k = 0; k < 10; ++k) line.points.emplace_back(0.0, 0.0, 0.01 + 0.05 * k);
  const std::vector<ds::EvaluationSet> sets{plane, line};
  const ds::BoxZone box{-0.2, 0.2, -0.2, 0.2, 0.05, 0.3, 8, 8, 3};
  const ds::PlaneGrid narrow_zone{-0.3, -0.3, 0.02, 0.02, 31, 31, 0.02}, wide_zone{-3.0, -3.0, 0.2, 0.2, 31, 31, 0.02};
  const ds::ContactLoads narrow = normal_loads(120, narrow_zone, 0.0, 21), wide = normal_loads(300, wide_zone, 0.0, 22);
  ds::SubstrateModel seasoned(o, sets, box), fresh(o, sets, box);
  seasoned.evaluate(wide);
  const ds::FrameStress a = seasoned.evaluate(narrow), b = fresh.evaluate(narrow);
  for (std::size_t k = 0; k < sets.size(); ++k)
    for (std::size_t i = 0; i < a.sets[k].tensor.size(); ++i)
      for (int c = 0; c < 6; ++c)
        ASSERT_EQ(a.sets[k].tensor[i].data()[c], b.sets[k].tensor[i].data()[c]) << sets[k].name << " point " << i;
  EXPECT_EQ(a.volume_metric, b.volume_metric);
}

// ---- patch loads on a stack: the tables averaged over each patch --------------------------------

TEST(StackPatchPlanes, TheAveragedTableIsTheHankelQuadratureOfThePatch) {
  // Half-space patch + the point-load table averaged over the disc (four points up to
  // a = delta / 10, 4 radii x 8 angles up to delta / 2, 8 x 16 beyond) against the Hankel quadrature of the patch on the stack
  // (stack_point_load with a > 0), at the coat's base (delta = 0.02 m) and in the base
  // (delta = z), uniform and Hertz, offsets from the axis to 5 radii. Error in units of the mean
  // pressure F / (pi a^2): below 1e-5 up to a = delta (measured <= 6.3e-6; the four points at
  // delta / 4 would give 1e-4; at a = 2 delta, which
  // StackTables hands to the quadrature, 7e-5 uniform and 1.2e-3 Hertz), and the point table
  // alone (no average) fails that from a = delta / 2 on (4e-2 .. 0.7 q).
  const ds::LayerStack stack = coating();
  ds::StackTables tables(stack, /*tangential =*/false);
  const ds::Vec3 f(0.0, 0.0, 1.0);
  for (const ds::PatchProfile profile : {ds::PatchProfile::Uniform, ds::PatchProfile::Hertz})
    for (const double z : {0.02, 0.1}) {
      const double delta = ds::stack_correction_length(stack, z);
      const ds::StackDepthTable& table = tables.at(z, 1.0);
      for (const double a : {0.05 * delta, 0.1 * delta, 0.11 * delta, 0.5 * delta, 0.51 * delta, 1.0 * delta}) {
        const double q = 1.0 / (std::numbers::pi * a * a);
        ds::PatchKernelOptions po;
        po.profile = profile;
        double worst = 0.0, worst_point = 0.0;
        for (const double r : {0.0, 0.4 * a, 1.3 * a, 5.0 * a}) {
          const ds::Stress want = ds::stack_point_load(f, a, profile, r, 0.5 * r, z, stack);
          ds::Stress got = ds::patch_load(f, a, r, 0.5 * r, z, stack.surface_poisson(), po);
          ds::Stress point = got;
          got += table.patch_correction(f, a, profile, r, 0.5 * r, z);
          point += table.correction(f, r, 0.5 * r, z);
          worst = std::max(worst, max_abs_difference(got, want) / q);
          worst_point = std::max(worst_point, max_abs_difference(point, want) / q);
        }
        std::printf("patch on the stack, z %.2f a/delta %.2f %s: averaged table %.1e q, point table %.1e q\n", z, a / delta,
                    profile == ds::PatchProfile::Uniform ? "uniform" : "hertz", worst, worst_point);
        EXPECT_LT(worst, 1e-5) << "z " << z << " a " << a;
        if (a > 0.1 * delta) {
          EXPECT_GT(worst_point, 1e-5) << "the average is needed at z " << z << " a " << a;
        }
      }
    }
}

TEST(StackPatchPlanes, TheModelsFftAndDirectPlanesAndVolumeAgree) {
  // Patch loads (contact radius 2-6 mm) on the coating: the model's FFT plane (the kernel carries
  // the tables, the near field the averaged tables) against its Direct plane (half-space patch
  // sums plus the averaged tables node by node) and (24) by both, and a few nodes against the
  // Hankel quadrature of every patch (the reference, `stress` on CSV points).
  ds::SubstrateOptions o;
  o.stack = coating();
  o.normal_only = true;
  o.patch = ds::PatchKernelOptions{};
  std::vector<ds::EvaluationSet> sets(1);
  ds::EvaluationSet& s = sets.front();
  const double h = 0.01, depth = 0.02;
  s.name = "coat_base", s.kind = ds::SetKind::Plane, s.nx = s.ny = 21, s.depth = depth;
  for (int j = 0; j < 21; ++j)
    for (int i = 0; i < 21; ++i) s.points.emplace_back(-10 * h + i * h, -10 * h + j * h, depth);
  const ds::BoxZone box{-0.1, 0.1, -0.1, 0.1, 0.03, 0.1, 8, 8, 2};
  o.plane_method = ds::PlaneMethod::Fft;
  ds::SubstrateModel fft(o, sets, box);
  o.plane_method = ds::PlaneMethod::Direct;
  ds::SubstrateModel direct(o, sets, box);
  const ds::PlaneGrid g{-0.08, -0.08, 0.008, 0.008, 21, 21, depth};
  ds::ContactLoads loads = normal_loads(24, g, 0.0, 5);
  for (std::size_t k = 0; k < loads.size(); ++k) loads[k].contact_radius = 0.002 + 0.001 * static_cast<double>(k % 5);
  const ds::FrameStress a = fft.evaluate(loads), b = direct.evaluate(loads);
  std::printf("patch planes on the stack: FFT vs direct %.1e of the peak, (24) %.1e\n",
              relative_difference(a.sets[0].tensor, b.sets[0].tensor), std::abs(a.volume_metric / b.volume_metric - 1.0));
  EXPECT_LT(relative_difference(a.sets[0].tensor, b.sets[0].tensor), 2e-4);
  EXPECT_NEAR(a.volume_metric, b.volume_metric, 1e-4 * b.volume_metric);
  const std::vector<ds::Vec3> probe = {s.points[0], s.points[220]};  // the quadrature: ~1 ms per load and point
  const std::vector<ds::Stress> want = ds::superpose_stack_loads(loads, probe, ds::PatchProfile::Uniform, o.stack);
  double peak = 0.0;
  for (const ds::Stress& t : b.sets[0].tensor) peak = std::max(peak, max_abs(t));
  for (std::size_t i = 0; i < probe.size(); ++i) {
    const std::size_t node = i == 0 ? 0 : 220;
    std::printf("patch plane node %zu against the quadrature: %.1e of the peak\n", node, max_abs_difference(b.sets[0].tensor[node], want[i]) / peak);
    EXPECT_LT(max_abs_difference(b.sets[0].tensor[node], want[i]), 1e-5 * peak) << "node " << node;
  }
}
