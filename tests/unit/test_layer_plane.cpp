// Planes of layer stresses by FFT (issue 14, core/substrate/layer_plane.h) against the Hankel
// point evaluation (layer_point_load), the periodic-image rule, resultants and cost.
#include "substrate/fft_plane.h"
#include "substrate/layer_kernels.h"
#include "substrate/layer_plane.h"
#include "substrate/patch_surface.h"

#include "../plane_compare.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <random>

namespace ds = depostress;
using depostress::testing::plane_nodes;
using depostress::testing::relative_difference;
using Base = ds::LayerSpec::Base;

namespace {

ds::ContactLoads random_loads(int n, const ds::PlaneGrid& g, bool tangential, unsigned seed, double a_min = 0.0,
                              double a_max = 0.0) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> ux(g.x0, g.x0 + (g.nx - 1) * g.hx), uy(g.y0, g.y0 + (g.ny - 1) * g.hy);
  std::uniform_real_distribution<double> f(-1.0, 1.0), ua(a_min, a_max);
  ds::ContactLoads loads(n);
  for (auto& l : loads) {
    l.position = ds::Vec2(ux(rng), uy(rng));
    l.force = ds::Vec3(tangential ? 0.3 * f(rng) : 0.0, tangential ? 0.3 * f(rng) : 0.0, 1.0 + 0.5 * f(rng));
    l.contact_radius = ua(rng);
  }
  return loads;
}

}  // namespace

// The plane against the Hankel evaluation at every node (which has no images, no band, no
// gridding): 1e-4 of the peak, bonded with all components, smooth with normal loads, at
// depths from 4 h to the base.
TEST(LayerFftPlane, MatchesHankelPoints) {
  struct Case {
    Base base;
    double depth_over_h;
    bool tangential;
  };
  const double H = 8.0;
  for (const Case& c : {Case{Base::Bonded, 1.0, true}, Case{Base::Bonded, 3.0, true}, Case{Base::Bonded, 6.0, true},
                        Case{Base::Bonded, 8.0, true}, Case{Base::Smooth, 1.0, false}, Case{Base::Smooth, 3.0, false},
                        Case{Base::Smooth, 6.0, false}, Case{Base::Smooth, 8.0, false}}) {
    ds::PlaneGrid g;
    g.nx = 28, g.ny = 24, g.hx = 1.0, g.hy = 1.0, g.x0 = -14.0, g.y0 = -12.0, g.depth = c.depth_over_h;
    const ds::LayerSpec layer{H, 0.3, c.base};
    ds::LayerPlaneOptions o;
    o.tangential = c.tangential;
    const auto loads = random_loads(8, g, c.tangential, 7);
    ds::LayerFftPlane plane(g, layer, o);
    const auto fft = plane.evaluate(loads);
    const auto ref = ds::superpose_layer_loads(loads, plane_nodes(g), ds::PatchProfile::Uniform, layer);
    const double e = relative_difference(fft, ref);
    std::printf("%s z = %.0f h (H = %.0f h), %s, %s: FFT %d x %d, R = %.1f H, error %.2e of the peak\n",
                c.base == Base::Bonded ? "bonded" : "smooth", g.depth, H, c.tangential ? "all loads" : "normal loads",
                plane.hybrid() ? "half-space FftPlane + spectral correction" : "spectral",
                plane.fft_nx(), plane.fft_ny(), plane.image_distance() / H, e);
    EXPECT_LT(e, 1e-4);
  }
}

// Patches of six different radii (uniform and Hertz, a = 1.6 h .. 2.5 h) on a spectral plane
// (z = 6 h): the profile spectra per radius group (exact radii) and by the Taylor series in
// (kappa a)^2 (PatchSpectrum::Moments). Printed too: the same loads on a hybrid plane (z = 2 h),
// whose half-space part (FftPlane) takes the point kernel for patches beyond its correction
// radius (its documented approximation, not asserted here).
TEST(LayerFftPlane, PatchesMatchHankelPoints) {
  ds::PlaneGrid g;
  g.nx = 28, g.ny = 28, g.hx = 0.5, g.hy = 0.5, g.x0 = -7.0, g.y0 = -7.0, g.depth = 3.0;
  const ds::LayerSpec layer{4.0, 0.3, Base::Bonded};
  const auto loads = random_loads(6, g, true, 11, 0.8, 1.25);
  for (auto profile : {ds::PatchProfile::Uniform, ds::PatchProfile::Hertz}) {
    ds::LayerPointOptions po;
    po.patch.tolerance = 1e-10;
    const auto ref = ds::superpose_layer_loads(loads, plane_nodes(g), profile, layer, po);
    ds::LayerPlaneOptions o;
    o.patches = true, o.profile = profile, o.radius_bin = 0.0;
    o.patch_spectrum = ds::LayerPlaneOptions::PatchSpectrum::Groups;
    ds::LayerFftPlane groups(g, layer, o);
    const double e_groups = relative_difference(groups.evaluate(loads), ref);
    o.patch_spectrum = ds::LayerPlaneOptions::PatchSpectrum::Moments;
    ds::LayerFftPlane moments(g, layer, o);
    const double e_moments = relative_difference(moments.evaluate(loads), ref);
    ds::PlaneGrid g2 = g;
    g2.depth = 1.0;
    const auto ref2 = ds::superpose_layer_loads(loads, plane_nodes(g2), profile, layer, po);
    o.patch_spectrum = ds::LayerPlaneOptions::PatchSpectrum::Auto;
    const double e_hybrid = relative_difference(ds::layer_plane_fft(loads, g2, layer, o), ref2);
    std::printf("patches (%s, 6 radii 1.6 h .. 2.5 h), spectral z = 6 h: groups (%d passes) %.2e, Taylor (%d passes) "
                "%.2e of the peak; hybrid z = 2 h: %.2e\n",
                profile == ds::PatchProfile::Uniform ? "uniform" : "Hertz", groups.spreading_passes(), e_groups,
                moments.spreading_passes(), e_moments, e_hybrid);
    EXPECT_LT(e_groups, 1e-4);
    EXPECT_LT(e_moments, 1e-4);
  }
}

// Periodic images: the plane with the default period against one with a period twice as far
// out (image_tolerance 1e-8): they differ by < 1e-4 of the peak, and the default period's
// images are what the tolerance says.
TEST(LayerFftPlane, PeriodicImagesBelowTolerance) {
  for (Base b : {Base::Bonded, Base::Smooth}) {
    ds::PlaneGrid g;
    g.nx = 48, g.ny = 48, g.hx = 1.0, g.hy = 1.0, g.x0 = 0.0, g.y0 = 0.0, g.depth = 6.0;
    const ds::LayerSpec layer{6.0, 0.3, b};
    ds::LayerPlaneOptions o, far;
    o.tangential = far.tangential = b == Base::Bonded;
    // Bonded: exponential decay, 1e-8 is 2x further out; smooth: the 1/r^2 membrane tail, 3e-5 is ~2x.
    far.image_tolerance = b == Base::Bonded ? 1e-8 : 3e-5;
    // Loads along the edges: their images come closest to the far side of the plane.
    ds::ContactLoads loads;
    for (double x : {0.0, 47.0})
      for (double y : {0.0, 23.5, 47.0}) {
        ds::ContactLoad l;
        l.position = ds::Vec2(x, y);
        l.force = ds::Vec3(b == Base::Bonded ? 0.4 : 0.0, b == Base::Bonded ? -0.2 : 0.0, 1.0);
        loads.push_back(l);
      }
    ds::LayerFftPlane near_plane(g, layer, o), far_plane(g, layer, far);
    const double e = relative_difference(near_plane.evaluate(loads), far_plane.evaluate(loads));
    std::printf("%s: period %d vs %d nodes (R = %.1f H vs %.1f H): images %.2e of the peak\n",
                b == Base::Bonded ? "bonded" : "smooth", near_plane.fft_nx(), far_plane.fft_nx(),
                near_plane.image_distance() / layer.thickness, far_plane.image_distance() / layer.thickness, e);
    EXPECT_LT(e, 1e-4);
    EXPECT_GT(far_plane.fft_nx(), near_plane.fft_nx());
  }
}

// Resultants over a plane wide enough to hold the field: sum sigma_zz dA = -sum Fz at every
// depth including the base; bonded also sum sigma_zx dA = -sum Fx.
TEST(LayerFftPlane, ResultantsBalanceTheLoads) {
  for (Base b : {Base::Bonded, Base::Smooth})
    for (double z : {1.0, 2.0, 4.0}) {
      const double H = 4.0;
      ds::PlaneGrid g;
      g.nx = 160, g.ny = 160, g.hx = 0.5, g.hy = 0.5, g.x0 = -40.0, g.y0 = -40.0, g.depth = z;  // +-10 H
      ds::LayerPlaneOptions o;
      o.tangential = b == Base::Bonded;
      ds::ContactLoads loads(3);
      loads[0].position = ds::Vec2(0.0, 0.0), loads[0].force = ds::Vec3(o.tangential ? 0.5 : 0.0, 0.0, 1.0);
      loads[1].position = ds::Vec2(1.3, -0.7), loads[1].force = ds::Vec3(0.0, o.tangential ? -0.25 : 0.0, 2.0);
      loads[2].position = ds::Vec2(-2.1, 0.4), loads[2].force = ds::Vec3(0.0, 0.0, 0.5);
      const auto s = ds::layer_plane_fft(loads, g, {H, 0.3, b}, o);
      double fz = 0.0, fx = 0.0, fy = 0.0;
      for (const auto& t : s) fz += t.zz * g.hx * g.hy, fx += t.zx * g.hx * g.hy, fy += t.yz * g.hx * g.hy;
      // 2e-4 relative: the part of the field outside the +-10 H plane (the half-space tail of the
      // hybrid planes, z^3 / R^3 ~ 1e-4 at z = 2).
      EXPECT_NEAR(fz, -3.5, 7e-4) << "z " << z;
      if (b == Base::Bonded) {
        // 1e-3 relative: Cerruti's shear tail beyond the plane in the hybrid planes (z <= 2).
        EXPECT_NEAR(fx, -0.5, 5e-4) << "z " << z;
        EXPECT_NEAR(fy, 0.25, 5e-4) << "z " << z;
      }
      std::printf("%s z = %.0f: sum szz dA = %.6f (-3.5)%s\n", b == Base::Bonded ? "bonded" : "smooth", z, fz,
                  b == Base::Bonded ? (", sum szx dA = " + std::to_string(fx) + " (-0.5)").c_str() : "");
    }
}

// Depth 0 (the top face): the correction plane alone (correction_only) plus the half-space's
// surface closed forms (patch_surface) against the Hankel evaluation, normal patch loads.
TEST(LayerFftPlane, SurfacePlaneFromCorrectionOnly) {
  for (Base b : {Base::Bonded, Base::Smooth}) {
    ds::PlaneGrid g;
    g.nx = 32, g.ny = 32, g.hx = 0.5, g.hy = 0.5, g.x0 = -8.0, g.y0 = -8.0, g.depth = 0.0;
    const ds::LayerSpec layer{4.0, 0.3, b};
    auto loads = random_loads(6, g, false, 3, 0.75, 1.25);
    ds::LayerPlaneOptions o;
    o.tangential = false, o.patches = true, o.correction_only = true;
    o.min_contact_radius = 0.75;  // the peak is the patches' pressure, not a point load's
    ds::LayerFftPlane plane(g, layer, o);
    EXPECT_TRUE(plane.correction_only());
    auto s = plane.evaluate(loads);
    const auto pts = plane_nodes(g);
    for (std::size_t k = 0; k < pts.size(); ++k)
      for (const auto& l : loads)
        s[k] += ds::patch_surface(l.force.z(), l.contact_radius, pts[k].x() - l.position.x(), pts[k].y() - l.position.y(),
                                  0.3, ds::PatchProfile::Uniform);
    const auto ref = ds::superpose_layer_loads(loads, pts, ds::PatchProfile::Uniform, layer);
    const double e = relative_difference(s, ref);
    std::printf("%s depth 0, correction_only + patch_surface: FFT %d^2, error %.2e of the peak\n",
                b == Base::Bonded ? "bonded" : "smooth", plane.fft_nx(), e);
    EXPECT_LT(e, 1e-4);
  }
}

// A layer only 1.5 grid spacings thick is not resolved by the correction's band: the estimate
// says so (> 1e-4), and the measured error is of its order; at H = 8 h both are small.
TEST(LayerFftPlane, BandErrorEstimateFlagsThinLayers) {
  for (double H : {1.5, 8.0}) {
    ds::PlaneGrid g;
    g.nx = 20, g.ny = 20, g.hx = 1.0, g.hy = 1.0, g.x0 = -10.0, g.y0 = -10.0, g.depth = H;
    const ds::LayerSpec layer{H, 0.3, Base::Bonded};
    ds::LayerFftPlane plane(g, layer);
    const auto loads = random_loads(4, g, true, 9);
    const double e = relative_difference(plane.evaluate(loads),
                                         ds::superpose_layer_loads(loads, plane_nodes(g), ds::PatchProfile::Uniform, layer));
    std::printf("H = %.1f h, plane on the base (%s): estimate %.2e, measured %.2e of the peak\n", H,
                plane.hybrid() ? "hybrid" : "spectral", plane.band_error_estimate(), e);
    if (H < 2.0) {
      EXPECT_GT(plane.band_error_estimate(), 1e-4);
      EXPECT_GT(e, 1e-4);
    } else {
      EXPECT_LT(plane.band_error_estimate(), 1e-4);
      EXPECT_LT(e, 1e-4);
    }
  }
}

TEST(LayerFftPlane, RefusesWhatItCannotBound) {
  ds::PlaneGrid g;
  g.nx = 16, g.ny = 16, g.depth = 2.0;
  EXPECT_THROW(ds::LayerFftPlane(g, {4.0, 0.3, Base::Smooth}), std::invalid_argument);   // tangential planned
  EXPECT_THROW(ds::LayerFftPlane(g, {1.5, 0.3, Base::Bonded}), std::invalid_argument);   // below the base
  ds::LayerPlaneOptions o;
  o.tangential = false;
  ds::LayerFftPlane p(g, {4.0, 0.3, Base::Smooth}, o);
  ds::ContactLoads l(1);
  l[0].position = ds::Vec2(3.0, 3.0), l[0].force = ds::Vec3(0.1, 0.0, 1.0);
  EXPECT_THROW(p.evaluate(l), std::invalid_argument);
  l[0].force = ds::Vec3(0.0, 0.0, 1.0);
  l[0].position = ds::Vec2(100.0, 3.0);
  EXPECT_THROW(p.evaluate(l), std::invalid_argument);
}

// Cost of a 256^2 plane with 2000 loads (all components), against the half-space FftPlane on
// the same grid and loads. Printed, not asserted (shared cores).
TEST(LayerFftPlane, CostOf256SquaredPlane) {
  ds::PlaneGrid g;
  g.nx = 256, g.ny = 256, g.hx = 1.0, g.hy = 1.0, g.depth = 10.0;
  const auto loads = random_loads(2000, g, true, 5);
  for (double H : {20.0, 60.0}) {
    const ds::LayerSpec layer{H, 0.3, Base::Bonded};
    auto t0 = std::chrono::steady_clock::now();
    ds::LayerFftPlane plane(g, layer);
    auto t1 = std::chrono::steady_clock::now();
    auto s = plane.evaluate(loads);
    auto t2 = std::chrono::steady_clock::now();
    ds::FftPlane hs(g, 0.3);
    auto t3 = std::chrono::steady_clock::now();
    auto r = hs.evaluate(loads);
    auto t4 = std::chrono::steady_clock::now();
    auto ms = [](auto a, auto b) { return std::chrono::duration<double, std::milli>(b - a).count(); };
    std::printf("256^2, 2000 loads, z = 10 h, H = %.0f h: layer FFT %d^2: setup %.0f ms, evaluate %.1f ms, %.0f MB; "
                "half-space FftPlane: setup %.0f ms, evaluate %.1f ms\n",
                H, plane.fft_nx(), ms(t0, t1), ms(t1, t2), plane.memory_bytes() / 1e6, ms(t2, t3), ms(t3, t4));
    EXPECT_EQ(s.size(), r.size());
  }
  // The same loads as uniform patches of 2000 different radii, 0.5 h .. 1.5 h (Taylor passes).
  const auto patches = random_loads(2000, g, true, 5, 0.5, 1.5);
  ds::LayerPlaneOptions o;
  o.patches = true, o.min_contact_radius = 0.5;
  ds::LayerFftPlane plane(g, {20.0, 0.3, Base::Bonded}, o);
  const auto t0 = std::chrono::steady_clock::now();
  const auto s = plane.evaluate(patches);
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  std::printf("256^2, 2000 uniform patches of 2000 radii (0.5-1.5 h), H = 20 h: %d spreading passes, evaluate %.1f ms\n",
              plane.spreading_passes(), ms);
  EXPECT_EQ(s.size(), static_cast<std::size_t>(256 * 256));
}

// LayerCorrectionGrid (zero-padded convolution with the tabulated correction kernel, loads spread
// by 8-point Lagrange weights, the coarse grid interpolated to the plane's nodes) against the
// direct sum of the same table at every node, H = 0.5 and a plane of spacing H/10 (so the
// default coarse spacing 0.2 H coarsens by m = 2), 300 loads with tangential parts, some beyond
// the load region (added by the table). Measured relative to the largest correction component:
// 5.0e-6 at z = 0.1 H, 9.5e-5 at H/2, 8.9e-4 at the base (the correction is least smooth there: its
// spectrum decays like e^{-kappa (2H - z)}); order 6 at m = 1 (spacing
// 0.1 H): 1.5e-5 at the base. Half-space FftPlane + grid vs Hankel at the base: 1.8e-4 of the peak.
TEST(LayerCorrectionGrid, MatchesTheTableSums) {
  const ds::LayerSpec layer{0.5, 0.3, Base::Bonded};
  const ds::LayerCorrectionTable table(layer, true);
  for (const double depth : {0.05, 0.25, 0.5}) {
    const ds::PlaneGrid g{-1.5, -1.0, 0.05, 0.05, 61, 41, depth};
    ds::ContactLoads loads = random_loads(300, ds::PlaneGrid{-1.8, -1.3, 0.1, 0.1, 37, 27, depth}, true, 7);
    ds::LayerCorrectionGridOptions o;  // load region: the plane's extent; the rest directly
    ds::LayerCorrectionGrid grid(g, table, o);
    EXPECT_EQ(grid.coarsening_x(), 2);
    const std::vector<ds::Stress> c = grid.evaluate(loads);
    std::vector<ds::Stress> ref(c.size());
    const std::vector<ds::Vec3> p = plane_nodes(g);
    for (std::size_t k = 0; k < p.size(); ++k)
      for (const auto& l : loads) ref[k] += table.correction(l.force, p[k].x() - l.position.x(), p[k].y() - l.position.y(), depth);
    const double d = relative_difference(c, ref);
    std::printf("correction grid z = %.2f H: %.2e of the correction's peak\n", depth / 0.5, d);
    EXPECT_LT(d, depth < 0.1 ? 2e-5 : depth < 0.3 ? 2e-4 : 1.5e-3);
  }
}

// Halfspace FftPlane + LayerCorrectionGrid against the Hankel evaluation (layer_point_load) at
// sampled nodes, 40 loads: the whole chain of the point-kernel layer planes in StressEvaluator.
TEST(LayerCorrectionGrid, PlusHalfspacePlaneMatchesHankelPoints) {
  const ds::LayerSpec layer{0.5, 0.3, Base::Bonded};
  const ds::LayerCorrectionTable table(layer, true);
  const ds::PlaneGrid g{-1.0, -1.0, 0.05, 0.05, 41, 41, 0.5};
  const ds::ContactLoads loads = random_loads(40, g, true, 3);
  ds::FftPlane hs(g, layer.nu, 10.0);
  std::vector<ds::Stress> s = hs.evaluate(loads);
  ds::LayerCorrectionGrid grid(g, table);
  const std::vector<ds::Stress> c = grid.evaluate(loads);
  for (std::size_t k = 0; k < s.size(); ++k) s[k] += c[k];
  std::vector<ds::Vec3> sample;
  std::vector<ds::Stress> got;
  const std::vector<ds::Vec3> p = plane_nodes(g);
  for (std::size_t k = 0; k < p.size(); k += 37) sample.push_back(p[k]), got.push_back(s[k]);
  const auto ref = ds::superpose_layer_loads(loads, sample, ds::PatchProfile::Uniform, layer);
  const double d = relative_difference(got, ref);
  std::printf("half-space plane + correction grid vs Hankel (base): %.2e of the peak\n", d);
  EXPECT_LT(d, 2e-3);
  ds::ContactLoads tangential(1);
  tangential[0].force = ds::Vec3(1, 0, 1);
  const ds::LayerCorrectionTable normal(layer, false);
  ds::LayerCorrectionGrid normal_grid(g, normal);
  EXPECT_THROW(normal_grid.evaluate(tangential), std::invalid_argument);
  EXPECT_THROW(ds::LayerCorrectionGrid(ds::PlaneGrid{0, 0, 0.1, 0.1, 8, 8, 0.6}, table), std::invalid_argument);
}
