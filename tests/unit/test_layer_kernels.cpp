// Elastic layer on a rigid base (issue 14): transfer functions and their evaluation at points
// (core/substrate/layer_kernels.h, docs/layer_model.md).
#include "substrate/layer_kernels.h"
#include "substrate/patch_closed_forms.h"
#include "substrate/patch_kernels.h"
#include "substrate/point_kernels.h"

#include "../fem_reference/layer_solution.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>

namespace ds = depostress;

namespace {

using Base = ds::LayerSpec::Base;
constexpr double kInf = std::numeric_limits<double>::infinity();

double max_abs(const ds::Stress& s) {
  double m = 0.0;
  for (int c = 0; c < 6; ++c) m = std::max(m, std::abs(s.data()[c]));
  return m;
}
double max_diff(const ds::Stress& a, const ds::Stress& b) {
  double m = 0.0;
  for (int c = 0; c < 6; ++c) m = std::max(m, std::abs(a.data()[c] - b.data()[c]));
  return m;
}

const Base kBases[] = {Base::Bonded, Base::Smooth};
const char* name(Base b) { return b == Base::Bonded ? "bonded" : "smooth"; }

}  // namespace

// t -> infinity: the layer's transfer functions become the half-space's (Boussinesq
// s_zz^ = -(1 + s) e^{-s}, s_xiz^ = i s e^{-s}; Cerruti s_zz^ = i s e^{-s}, s_xiz^ = -(1 - s) e^{-s},
// s_etaz^ = -e^{-s}), bit for bit once e^{-t} underflows, to 1e-15 at t = 40.
TEST(LayerRadial, ThickLayerIsTheHalfSpace) {
  for (Base b : kBases)
    for (double nu : {0.0, 0.3, 0.5})
      for (double s : {0.0, 0.3, 1.0, 4.0}) {
        const ds::LayerRadial h = ds::layer_radial(s, kInf, b, nu);
        const double e = std::exp(-s);
        EXPECT_NEAR(h.nzz, -(1.0 + s) * e, 1e-15);
        EXPECT_NEAR(h.nt, s * e, 1e-15);
        EXPECT_NEAR(h.tzz, s * e, 1e-15);
        EXPECT_NEAR(h.tt, (1.0 - s) * e, 1e-15);
        EXPECT_NEAR(h.ht, e, 1e-15);
        EXPECT_NEAR(h.neta, nu * (h.nxi + h.nzz), 1e-15);
        for (double t : {40.0, 800.0}) {
          const ds::LayerRadial l = ds::layer_radial(s, t, b, nu);
          const double* x = &l.nxi;
          const double* y = &h.nxi;
          for (int k = 0; k < 15; ++k) EXPECT_NEAR(x[k], y[k], 1e-14) << name(b) << " t " << t << " field " << k;
        }
      }
}

// Top: s_zz = -p^, s_xiz = -q^_xi, s_etaz = -q^_eta; base: bonded u = 0, smooth u_z = 0 and no
// shear. Over 0.001 <= kappa H <= 300 (displacements in units of 1 / (G kappa), compared with
// their own scale).
TEST(LayerRadial, TopAndBaseConditions) {
  double worst = 0.0;
  for (Base b : kBases)
    for (double nu : {0.0, 0.3, 0.45, 0.5})
      for (double t : {1e-3, 0.01, 0.1, 0.5, 1.0, 3.0, 10.0, 30.0, 300.0}) {
        const ds::LayerRadial top = ds::layer_radial(0.0, t, b, nu), bot = ds::layer_radial(t, t, b, nu);
        const double errs_top[] = {top.nzz + 1.0, top.nt, top.tzz, top.tt - 1.0, top.ht - 1.0};
        for (double e : errs_top) EXPECT_NEAR(e, 0.0, 1e-12) << name(b) << " nu " << nu << " t " << t;
        const double du = std::max({1.0, std::abs(top.nu_xi), std::abs(top.nu_z), std::abs(top.tu_xi), std::abs(top.tu_z),
                                    std::abs(top.hu)});
        std::vector<double> errs;
        if (b == Base::Bonded)
          errs = {bot.nu_xi / du, bot.nu_z / du, bot.tu_xi / du, bot.tu_z / du, bot.hu / du};
        else
          errs = {bot.nu_z / du, bot.nt, bot.tu_z / du, bot.tt, bot.ht};
        for (double e : errs) {
          EXPECT_NEAR(e, 0.0, 1e-8) << name(b) << " nu " << nu << " t " << t;
          worst = std::max(worst, std::abs(e));
        }
        for (double e : errs_top) worst = std::max(worst, std::abs(e));
      }
  std::printf("top and base conditions: worst residual %.2e\n", worst);
}

// The fields solve the equations independently of how the constants were found: equilibrium
// (d s_zz/ds = nt etc.) and Hooke's law against the displacements, by central differences
// (step 1e-4 in s: truncation ~2e-9).
TEST(LayerRadial, EquilibriumAndHookeByDifferences) {
  const double h = 1e-4;
  double worst = 0.0;
  for (Base b : kBases)
    for (double nu : {0.2, 0.3, 0.49})
      for (double t : {0.05, 0.7, 2.0, 12.0}) {
        for (double f : {0.1, 0.5, 0.9}) {
          const double s = f * t;
          const ds::LayerRadial m = ds::layer_radial(s - h, t, b, nu), p = ds::layer_radial(s + h, t, b, nu);
          const ds::LayerRadial c = ds::layer_radial(s, t, b, nu);
          auto d = [&](double ds::LayerRadial::*field) { return (p.*field - m.*field) / (2.0 * h); };
          const double scale = std::max({1.0, std::abs(c.txi), std::abs(c.hs), std::abs(c.tu_xi), std::abs(c.hu)});
          const double res[] = {
              d(&ds::LayerRadial::nzz) - c.nt,   // i k s_xiz + d_z s_zz = 0
              d(&ds::LayerRadial::nt) + c.nxi,   // i k s_xixi + d_z s_xiz = 0
              d(&ds::LayerRadial::tzz) - c.tt,   // the same for the tangential load
              d(&ds::LayerRadial::tt) + c.txi,
              d(&ds::LayerRadial::ht) + c.hs,    // i k s_xieta + d_z s_etaz = 0
              c.neta - nu * (c.nxi + c.nzz),     // plane strain across k
              c.teta - nu * (c.txi + c.tzz),
              d(&ds::LayerRadial::nu_xi) + c.nu_z - c.nt,  // s_xiz = G (u_xi,z + u_z,xi)
              d(&ds::LayerRadial::tu_xi) + c.tu_z - c.tt,
              d(&ds::LayerRadial::hu) + c.ht,              // s_etaz = G u_eta,z
              c.hu - c.hs,                                 // s_xieta = G u_eta,xi
              c.nzz - c.nxi - 2.0 * (d(&ds::LayerRadial::nu_z) + c.nu_xi),  // s_zz - s_xixi = 2G (e_zz - e_xixi)
          };
          for (double r : res) {
            EXPECT_NEAR(r / scale, 0.0, 1e-7) << name(b) << " nu " << nu << " t " << t << " s " << s;
            worst = std::max(worst, std::abs(r / scale));
          }
        }
      }
  std::printf("equilibrium and Hooke residuals (central differences): worst %.2e\n", worst);
}

// Resultants: sigma^(k -> 0) is the integral of the stress over the plane z = const. Normal load:
// s_zz integrates to -Fz at every depth (both bases). Tangential: bonded carries -Fx through every
// plane; a smooth base carries no shear, and the plane z integrates to -Fx (1 - z/H) (the rest is
// the 1/r membrane stress of the layer, see docs/layer_model.md).
TEST(LayerTransfer, PlaneResultantsBalanceTheLoad) {
  for (Base b : kBases)
    for (double zf : {0.0, 0.25, 0.6, 1.0}) {
      const ds::LayerSpec layer{2.0, 0.3, b};
      const double z = zf * layer.thickness;
      for (double k : {0.0, 1e-9}) {
        const ds::LayerTransfer T = ds::layer_transfer(k, 0.0, z, layer);
        EXPECT_NEAR(T.t[2][2].real(), -1.0, 1e-6) << name(b) << " z " << z << " k " << k;
        const double expect = b == Base::Bonded ? -1.0 : -(1.0 - zf);
        const ds::LayerTransfer Ty = ds::layer_transfer(0.0, k, z, layer);
        EXPECT_NEAR(T.t[5][0].real(), expect, 1e-6) << name(b) << " z " << z << " k " << k;
        EXPECT_NEAR(Ty.t[4][1].real(), expect, 1e-6) << name(b) << " z " << z << " k " << k;
        EXPECT_NEAR(std::abs(T.t[2][0]), 0.0, 1e-6);  // no net normal force from a tangential load
      }
    }
}

// H -> infinity: the Hankel integrals of the half-space transforms reproduce Boussinesq and
// Cerruti (point_load) and the patch kernels, to 1e-8 of the peak.
TEST(LayerPointLoad, HalfSpaceHankelReproducesClosedForms) {
  const ds::LayerSpec hs{kInf, 0.3, Base::Bonded};
  const ds::Vec3 f(0.7, -0.4, 1.3);
  double worst = 0.0;
  for (double z : {0.3, 1.0, 2.5})
    for (double x : {0.0, 0.4, 1.7, 5.0})
      for (double y : {0.0, -0.9, 3.0}) {
        const ds::Stress ref = ds::point_load(f, x, y, z, 0.3);
        const ds::Stress got = ds::layer_point_load_direct(f, 0.0, ds::PatchProfile::Uniform, x, y, z, hs);
        const double peak = max_abs(ds::point_load(f, 0.0, 0.0, z, 0.3));
        EXPECT_LT(max_diff(got, ref) / peak, 1e-8) << x << " " << y << " " << z;
        worst = std::max(worst, max_diff(got, ref) / peak);
      }
  std::printf("half-space Hankel vs Boussinesq + Cerruti: %.2e of the peak\n", worst);
  worst = 0.0;
  ds::PatchKernelOptions po;
  po.tolerance = 1e-11;
  po.point_centred = false;  // the adaptive cubature: the studies' reference
  for (auto profile : {ds::PatchProfile::Uniform, ds::PatchProfile::Hertz}) {
    po.profile = profile;
    const ds::Vec3 fn(0.0, 0.0, 1.0);
    for (double z : {0.25, 1.0, 3.0})
      for (double x : {0.0, 0.5, 1.2, 4.0}) {
        const double y = 0.3 * x;
        const double peak = max_abs(ds::patch_load(fn, 1.0, 0.0, 0.0, z, 0.3, po));
        const ds::Stress ref = ds::patch_load(f, 1.0, x, y, z, 0.3, po);
        const ds::Stress got = ds::layer_point_load_direct(f, 1.0, profile, x, y, z, hs);
        EXPECT_LT(max_diff(got, ref) / peak, 1e-8) << x << " " << z;
        worst = std::max(worst, max_diff(got, ref) / peak);
      }
  }
  std::printf("half-space Hankel vs patch kernels: %.2e of the peak\n", worst);
}

// A very thick layer approaches the half-space like (z / H)^2: H = 1e5 z agrees to 1e-8.
TEST(LayerPointLoad, ThickLayerApproachesHalfSpace) {
  for (Base b : kBases) {
    const ds::LayerSpec thick{1e5, 0.3, b};
    const ds::Vec3 f(0.2, 0.5, 1.0);
    for (double x : {0.0, 0.7, 2.0}) {
      const double peak = max_abs(ds::point_load(f, 0.0, 0.0, 1.0, 0.3));
      const ds::Stress ref = ds::point_load(f, x, 0.4, 1.0, 0.3);
      const ds::Stress got = ds::layer_point_load(f, 0.0, ds::PatchProfile::Uniform, x, 0.4, 1.0, thick);
      EXPECT_LT(max_diff(got, ref) / peak, 1e-8) << name(b);
    }
  }
}

// The split evaluation (half-space closed form + correction integral) against the whole field
// by one Hankel integral: independent paths for the half-space part, the same transfer functions.
TEST(LayerPointLoad, SplitEqualsDirect) {
  double worst = 0.0;
  ds::LayerPointOptions tight;
  tight.patch.tolerance = 1e-11;
  tight.patch.point_centred = false;
  for (Base b : kBases)
    for (double H : {0.5, 2.0, 10.0}) {
      const ds::LayerSpec layer{H, 0.3, b};
      const ds::Vec3 f(0.6, -0.3, 1.0);
      for (double zf : {0.2, 0.6, 1.0})
        for (double a : {0.0, 0.4})
          for (double x : {0.0, 0.3, 1.1, 3.0}) {
            const double z = zf * H, y = -0.5 * x;
            const double peak = max_abs(ds::layer_point_load(f, a, ds::PatchProfile::Uniform, 0.0, 0.0, z, layer));
            const ds::Stress s = ds::layer_point_load(f, a, ds::PatchProfile::Hertz, x, y, z, layer, tight);
            const ds::Stress d = ds::layer_point_load_direct(f, a, ds::PatchProfile::Hertz, x, y, z, layer);
            EXPECT_LT(max_diff(s, d) / peak, 1e-7) << name(b) << " H " << H << " z " << z << " a " << a << " x " << x;
            worst = std::max(worst, max_diff(s, d) / peak);
          }
    }
  std::printf("split vs direct Hankel: worst %.2e of the peak\n", worst);
}

// Quadrature error of the correction integral: halving the panels and 24 nodes per panel change
// it by < 1e-11 of F / H^2 (the correction's own scale).
TEST(LayerPointLoad, CorrectionQuadratureConverged) {
  ds::LayerPointOptions coarse, fine;
  coarse.patch.tolerance = fine.patch.tolerance = 1e-11;
  fine.panel_scale = 0.5;
  fine.nodes_per_panel = 24;
  double worst = 0.0;
  for (Base b : kBases) {
    const ds::LayerSpec layer{1.0, 0.3, b};
    for (double z : {0.0, 0.5, 1.0})
      for (double x : {0.0, 0.8, 4.0, 20.0})
        for (double a : {0.0, 0.3}) {
          // Depth 0: the half-space patch kernels take normal loads only.
          const ds::Vec3 f = z > 0.0 ? ds::Vec3(0.5, 0.5, 1.0) : ds::Vec3(0.0, 0.0, 1.0);
          const ds::Stress s = ds::layer_point_load(f, a, ds::PatchProfile::Uniform, x, 0.25 * x, z, layer, coarse);
          const ds::Stress r = ds::layer_point_load(f, a, ds::PatchProfile::Uniform, x, 0.25 * x, z, layer, fine);
          // z = 0 with a point load: the half-space part is singular only at the load point.
          if (a == 0.0 && z == 0.0 && x == 0.0) continue;
          EXPECT_LT(max_diff(s, r), 1e-11) << name(b) << " z " << z << " x " << x;
          worst = std::max(worst, max_diff(s, r));
        }
  }
  std::printf("correction quadrature: default vs refined %.2e F/H^2\n", worst);
}

// Points on the base are allowed, below it not.
TEST(LayerPointLoad, DepthRange) {
  const ds::LayerSpec layer{1.0, 0.3, Base::Bonded};
  EXPECT_NO_THROW(ds::layer_point_load(ds::Vec3(0, 0, 1), 0.0, ds::PatchProfile::Uniform, 0.2, 0.0, 1.0, layer));
  EXPECT_THROW(ds::layer_point_load(ds::Vec3(0, 0, 1), 0.0, ds::PatchProfile::Uniform, 0.2, 0.0, 1.01, layer),
               std::invalid_argument);
}

// On the axis against the colleague's independent Burmister solution (fem_reference/
// layer_solution.cpp: Love's stress function, Simpson's rule), both bases, H/a from 0.5 to 50,
// uniform and Hertz, sigma_zz and sigma_rr, to 1e-6 of the peak pressure (its Simpson rule).
TEST(LayerPointLoad, AgreesWithBurmisterAxisReference) {
  double worst = 0.0;
  for (Base b : kBases)
    for (auto profile : {ds::PatchProfile::Uniform, ds::PatchProfile::Hertz})
      for (double Ha : {0.5, 2.0, 10.0, 50.0})
        for (double zf : {0.1, 0.5, 1.0}) {
          const double a = 1.0, H = Ha * a, z = zf * H, nu = 0.3;
          const double F = 1.0;
          const double p_peak = profile == ds::PatchProfile::Uniform ? F / (M_PI * a * a) : 1.5 * F / (M_PI * a * a);
          const auto ref = ds::fem::layer_on_axis(profile, p_peak, a, H, z, nu,
                                                  b == Base::Bonded ? ds::fem::LayerBase::Bonded : ds::fem::LayerBase::Smooth);
          const ds::Stress s = ds::layer_point_load(ds::Vec3(0, 0, F), a, profile, 0.0, 0.0, z, {H, nu, b});
          EXPECT_NEAR(s.zz / p_peak, ref.vertical / p_peak, 1e-6) << name(b) << " H/a " << Ha << " z/H " << zf;
          EXPECT_NEAR(s.xx / p_peak, ref.radial / p_peak, 1e-6) << name(b) << " H/a " << Ha << " z/H " << zf;
          EXPECT_NEAR(s.yy, s.xx, 1e-9 * p_peak);  // the half-space patch rule's tolerance
          worst = std::max({worst, std::abs(s.zz - ref.vertical) / p_peak, std::abs(s.xx - ref.radial) / p_peak});
        }
  std::printf("axis vs fem_reference layer_on_axis: worst %.2e of the peak pressure\n", worst);
}

// The values the issue quotes: uniform circular load q over radius a, nu = 0.3, layer h = 2a:
// -sigma_zz(0, h)/q about 0.40 on a bonded base and 0.47 on a smooth one (half-space 0.28).
TEST(LayerPointLoad, QuotedUniformDiscOnLayer) {
  const double a = 1.0, h = 2.0, q = 1.0 / M_PI;
  const ds::Vec3 f(0, 0, 1.0);
  const double bonded = -ds::layer_point_load(f, a, ds::PatchProfile::Uniform, 0, 0, h, {h, 0.3, Base::Bonded}).zz / q;
  const double smooth = -ds::layer_point_load(f, a, ds::PatchProfile::Uniform, 0, 0, h, {h, 0.3, Base::Smooth}).zz / q;
  const double half = -ds::uniform_disc_on_axis(q, a, h, 0.3).vertical / q;
  std::printf("-szz(0, h)/q at h = 2a, nu = 0.3: bonded %.4f smooth %.4f half-space %.4f\n", bonded, smooth, half);
  EXPECT_NEAR(half, 0.2845, 1e-4);
  EXPECT_NEAR(bonded, 0.40, 0.02);
  EXPECT_NEAR(smooth, 0.47, 0.02);
}

TEST(LayerPointLoad, CostPerEvaluation) {
  const ds::LayerSpec layer{2.0, 0.3, Base::Bonded};
  const ds::Vec3 f(0.3, 0.2, 1.0);
  double sink = 0.0;
  for (double a : {0.0, 0.5}) {
    const int n = 400;
    const auto t0 = std::chrono::steady_clock::now();
    for (int i = 0; i < n; ++i)
      sink += ds::layer_point_load(f, a, ds::PatchProfile::Uniform, 0.01 * i, 0.3, 1.0, layer).zz;
    const double us = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count() / n;
    std::printf("layer_point_load (a = %.1f, r < 4 H): %.1f us per load and point\n", a, us);
  }
  EXPECT_TRUE(std::isfinite(sink));
}

// The tabulated correction (LayerCorrectionTable) against the Hankel quadrature of
// layer_point_load, over depths 0..H and offsets 0..15.8 H, both bases (bonded with tangential
// loads, smooth with normal ones). Measured at the defaults (dr = dz = H/32): 9.9e-6 F/H^2
// (bonded), 1.3e-6 F/H^2 (smooth); halving dr and dz gives 4e-7, so the error is the bicubic
// interpolation's (fourth order), not the quadrature's.
TEST(LayerCorrectionTable, MatchesTheHankelQuadrature) {
  for (const auto base : {ds::LayerSpec::Base::Bonded, ds::LayerSpec::Base::Smooth}) {
    const ds::LayerSpec layer{0.5, 0.3, base};
    const bool tangential = base == ds::LayerSpec::Base::Bonded;
    const ds::LayerCorrectionTable table(layer, tangential);
    EXPECT_NEAR(table.r_max(), 16.0 * 0.5, 1e-12);
    double err = 0.0;
    for (double z : {0.0, 0.013, 0.05, 0.17, 0.333, 0.49, 0.5})
      for (double r : {0.0, 0.021, 0.1, 0.37, 0.8, 1.55, 3.1, 5.7, 7.9}) {
        const double x = 0.8 * r, y = 0.6 * r;
        for (const ds::Vec3& f : {ds::Vec3(0, 0, 1), ds::Vec3(1, 0, 0), ds::Vec3(0, 1, 0)}) {
          if (!tangential && f.z() == 0.0) continue;
          ds::Stress exact = ds::layer_point_load(f, 0.0, ds::PatchProfile::Uniform, x, y, z, layer);
          exact += ds::point_load(f, x, y, z, layer.nu) * -1.0;
          const ds::Stress c = table.correction(f, x, y, z);
          for (int k = 0; k < 6; ++k) err = std::max(err, std::abs(exact.data()[k] - c.data()[k]));
        }
      }
    const double unit = 1.0 / (0.5 * 0.5);  // F / H^2
    EXPECT_LT(err / unit, tangential ? 2e-5 : 3e-6) << "base " << static_cast<int>(base);
  }
}

// Beyond r_max = 16 H the bonded layer's own field is negligible (the table returns minus the
// half-space): the layer kernel there is below 1e-6 F/H^2 (e^{-0.913 * 16} = 4.5e-7).
TEST(LayerCorrectionTable, BondedFieldVanishesBeyondTheTable) {
  const ds::LayerSpec layer{0.5, 0.3, ds::LayerSpec::Base::Bonded};
  const ds::LayerCorrectionTable table(layer, true);
  double m = 0.0;
  for (double z : {0.0, 0.25, 0.5})
    for (const ds::Vec3& f : {ds::Vec3(0, 0, 1), ds::Vec3(1, 0, 0)}) {
      const ds::Stress s = ds::layer_point_load(f, 0.0, ds::PatchProfile::Uniform, 8.0, 0.3, z, layer);
      for (int k = 0; k < 6; ++k) m = std::max(m, std::abs(s.data()[k]));
      const ds::Stress t = table.stress(f, 8.2, 0.3, z);  // beyond r_max: exactly zero
      for (int k = 0; k < 6; ++k) EXPECT_NEAR(t.data()[k], 0.0, 1e-15);
    }
  EXPECT_LT(m * 0.25, 1e-6);
}

// superpose_layer_loads_tabulated against superpose_layer_loads (Hankel) for a few loads.
TEST(LayerCorrectionTable, SuperpositionMatchesHankelPoints) {
  const ds::LayerSpec layer{1.0, 0.3, ds::LayerSpec::Base::Bonded};
  const ds::LayerCorrectionTable table(layer, true);
  ds::ContactLoads loads(5);
  for (int i = 0; i < 5; ++i) {
    loads[i].position = ds::Vec2(0.3 * i - 0.6, 0.2 * i - 0.3);
    loads[i].force = ds::Vec3(0.1 * i, -0.05 * i, 1.0 + 0.2 * i);
  }
  const std::vector<ds::Vec3> pts = {{0.1, 0.2, 0.05}, {-0.7, 0.4, 0.5}, {1.5, -1.0, 1.0}, {0.0, 0.0, 0.3}};
  const auto a = ds::superpose_layer_loads_tabulated(loads, pts, table);
  const auto b = ds::superpose_layer_loads(loads, pts, ds::PatchProfile::Uniform, layer);
  for (std::size_t i = 0; i < pts.size(); ++i)
    for (int k = 0; k < 6; ++k) EXPECT_NEAR(a[i].data()[k], b[i].data()[k], 1e-4) << i << " " << k;
  ds::ContactLoads tangential(1);
  tangential[0].force = ds::Vec3(1, 0, 1);
  const ds::LayerCorrectionTable normal(layer, false);
  EXPECT_THROW(ds::superpose_layer_loads_tabulated(tangential, pts, normal), std::invalid_argument);
  EXPECT_THROW(ds::superpose_layer_loads_tabulated(loads, {{0, 0, 1.5}}, table), std::invalid_argument);
}
