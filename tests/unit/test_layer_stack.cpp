// The stack's transfer functions (substrate/layer_stack.h) against the closed forms they must
// reduce to, and the interface conditions they must meet.
#include "substrate/layer_kernels.h"
#include "substrate/layer_stack.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

namespace ds = depostress;

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// The 12 stress and displacement values of a LayerRadial, and their largest |difference|.
std::vector<double> values(const ds::LayerRadial& r) {
  return {r.nxi, r.neta, r.nzz, r.nt, r.nu_xi, r.nu_z, r.txi, r.teta, r.tzz, r.tt, r.tu_xi, r.tu_z, r.hs, r.ht, r.hu};
}
double max_difference(const ds::LayerRadial& a, const ds::LayerRadial& b, bool displacements = true) {
  const std::vector<double> x = values(a), y = values(b);
  double m = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    const bool displacement = i == 4 || i == 5 || i == 10 || i == 11 || i == 14;
    if (displacements || !displacement) m = std::max(m, std::abs(x[i] - y[i]));
  }
  return m;
}

ds::LayerStack identical_layers(int n, double h, double E, double nu, ds::StackBase base) {
  ds::LayerStack s;
  for (int i = 0; i < n; ++i) s.layers.push_back({h, E, nu, ds::LayerInterface::Bonded});
  s.base = base;
  s.base_youngs = E, s.base_poisson = nu;
  return s;
}

}  // namespace

TEST(LayerStack, IdenticalLayersOverTheSameHalfSpaceAreTheHalfSpace) {
  // Boussinesq / Cerruti in transform space: layer_radial(s, infinity) (checked against the
  // closed forms in test_layer_kernels), to 1e-12 of the unit traction at every depth.
  for (double nu : {0.0, 0.3, 0.49}) {
    const ds::LayerStack s = identical_layers(3, 0.02, 5e9, nu, ds::StackBase::HalfSpace);
    for (double kappa : {0.01, 1.0, 30.0, 300.0, 3e4}) {
      const ds::StackSolution sol(s, kappa);
      for (double z : {0.0, 0.005, 0.02, 0.03, 0.06, 0.061, 0.2}) {
        const ds::LayerRadial h = ds::layer_radial(kappa * z, kInf, ds::LayerSpec::Base::Bonded, nu);
        EXPECT_LT(max_difference(sol.at(z), h), 1e-12) << "nu " << nu << " kappa " << kappa << " z " << z;
      }
    }
  }
}

TEST(LayerStack, OneLayerCutInTwoIsTheClosedFormLayerOnARigidBase) {
  // The general recursion (two bonded halves of one layer) against layer_kernels' closed forms,
  // both bases, 1e-12.
  for (const auto base : {ds::StackBase::RigidBonded, ds::StackBase::RigidSmooth}) {
    const auto b = base == ds::StackBase::RigidBonded ? ds::LayerSpec::Base::Bonded : ds::LayerSpec::Base::Smooth;
    const double H = 0.1, nu = 0.3;
    const ds::LayerStack s = identical_layers(2, H / 2, 70e9, nu, base);
    for (double kappa : {0.5, 5.0, 20.0, 100.0, 1000.0}) {
      const ds::StackSolution sol(s, kappa);
      for (double z : {0.0, 0.01, 0.05, 0.07, 0.1}) {
        const ds::LayerRadial c = ds::layer_radial(kappa * z, kappa * H, b, nu);
        EXPECT_LT(max_difference(sol.at(z), c), 1e-12) << "kappa " << kappa << " z " << z;
      }
    }
  }
}

TEST(LayerStack, SingleLayerTakesTheClosedForm) {
  const ds::LayerStack s = ds::LayerStack::single_layer(0.2, 1e9, 0.25, /*smooth_base =*/false);
  const ds::StackSolution sol(s, 7.0);
  EXPECT_EQ(max_difference(sol.at(0.1), ds::layer_radial(7.0 * 0.1, 7.0 * 0.2, ds::LayerSpec::Base::Bonded, 0.25)), 0.0);
}

namespace {
// Interface conditions of one solution at the face between z- (above) and z+ (below), evaluated
// by the two layers' own constants: sigma_zz and the shear continuous; u continuous where bonded;
// no shear where frictionless.
void expect_interface(const ds::StackSolution& sol, double z, bool bonded, double tol, const std::string& where) {
  const double dz = 1e-13 * std::max(z, 1e-300);
  const ds::LayerRadial a = sol.at(z), b = sol.at(z * (1.0 + 1e-15) + dz);  // just below
  EXPECT_NEAR(a.nzz, b.nzz, tol) << where;
  EXPECT_NEAR(a.nt, b.nt, tol) << where;
  EXPECT_NEAR(a.tzz, b.tzz, tol) << where;
  EXPECT_NEAR(a.tt, b.tt, tol) << where;
  EXPECT_NEAR(a.ht, b.ht, tol) << where;
  EXPECT_NEAR(a.nu_z, b.nu_z, tol * 10) << where;
  EXPECT_NEAR(a.tu_z, b.tu_z, tol * 10) << where;
  if (bonded) {
    EXPECT_NEAR(a.nu_xi, b.nu_xi, tol * 10) << where;
    EXPECT_NEAR(a.tu_xi, b.tu_xi, tol * 10) << where;
    EXPECT_NEAR(a.hu, b.hu, tol * 10) << where;
  } else {
    EXPECT_NEAR(a.nt, 0.0, tol) << where;
    EXPECT_NEAR(a.tt, 0.0, tol) << where;
    EXPECT_NEAR(a.ht, 0.0, tol) << where;
  }
}
}  // namespace

TEST(LayerStack, TractionsAndDisplacementsMeetTheInterfaceConditions) {
  // A stiff film, a compliant interlayer (frictionless below it) and a stiffer half-space.
  ds::LayerStack s;
  s.layers = {{0.01, 100e9, 0.25, ds::LayerInterface::Bonded},
              {0.03, 2e9, 0.45, ds::LayerInterface::Frictionless},
              {0.02, 30e9, 0.2, ds::LayerInterface::Bonded}};
  s.base = ds::StackBase::HalfSpace, s.base_youngs = 70e9, s.base_poisson = 0.33;
  for (double kappa : {0.3, 10.0, 80.0, 2000.0}) {
    const ds::StackSolution sol(s, kappa);
    // Top: sigma_zz = -1 under the normal load, shear -1 under the tangential ones.
    const ds::LayerRadial top = sol.at(0.0);
    EXPECT_NEAR(top.nzz, -1.0, 1e-13);
    EXPECT_NEAR(top.nt, 0.0, 1e-13);
    EXPECT_NEAR(top.tzz, 0.0, 1e-13);
    EXPECT_NEAR(top.tt, 1.0, 1e-13);
    EXPECT_NEAR(top.ht, 1.0, 1e-13);
    expect_interface(sol, 0.01, true, 1e-11, "film/interlayer, kappa " + std::to_string(kappa));
    expect_interface(sol, 0.04, false, 1e-11, "interlayer/layer 3, kappa " + std::to_string(kappa));
    expect_interface(sol, 0.06, true, 1e-11, "layer 3/base, kappa " + std::to_string(kappa));
  }
}

TEST(LayerStack, HundredGradedLayersStayFiniteAndMeetEveryCondition) {
  // Modulus graded geometrically by 1e3 over 100 layers of 1 mm on a half-space, kappa h from
  // 1e-4 to 1e3: no overflow, no NaN, and the interface conditions at 1e-9.
  ds::LayerStack s;
  for (int i = 0; i < 100; ++i) s.layers.push_back({1e-3, 1e9 * std::pow(1e3, i / 99.0), 0.2 + 0.002 * i, ds::LayerInterface::Bonded});
  s.base = ds::StackBase::HalfSpace, s.base_youngs = 2e12, s.base_poisson = 0.3;
  for (double kappa : {0.1, 10.0, 1e3, 1e4, 1e6}) {
    const ds::StackSolution sol(s, kappa);
    for (int i = 1; i < 100; i += 7) {
      const double z = i * 1e-3;
      for (double v : values(sol.at(z))) ASSERT_TRUE(std::isfinite(v)) << kappa << " " << z;
      expect_interface(sol, z, true, 1e-9, "face " + std::to_string(i) + ", kappa " + std::to_string(kappa));
    }
    EXPECT_NEAR(sol.at(0.0).nzz, -1.0, 1e-12);
  }
}

TEST(LayerStack, ThinAndThickLayersOfTheBaseMaterialChangeNothing) {
  // Layer thicknesses from 1e-3 to 1e3 contact radii (a = 1 cm) at kappa a = 0.01 .. 50: a layer
  // of the base's own material is the half-space, to 1e-9 (the bounded basis loses digits like
  // 1/(kappa h)^2 as kappa h -> 0: 1e-16 / 1e-10 at the thinnest).
  const double a = 0.01, nu = 0.3;
  for (double h : {1e-3 * a, 1e-1 * a, 10 * a, 1e3 * a}) {
    ds::LayerStack s = identical_layers(1, h, 3e9, nu, ds::StackBase::HalfSpace);
    s.layers.push_back({h, 3e9, nu, ds::LayerInterface::Bonded});
    for (double ka : {0.01, 1.0, 50.0}) {
      const double kappa = ka / a;
      const ds::StackSolution sol(s, kappa);
      for (double z : {0.5 * h, h, 1.5 * h, 2 * h, 3 * h}) {
        const ds::LayerRadial hs = ds::layer_radial(kappa * z, kInf, ds::LayerSpec::Base::Bonded, nu);
        EXPECT_LT(max_difference(sol.at(z), hs), 1e-9) << "h/a " << h / a << " kappa a " << ka << " z/h " << z / h;
      }
    }
  }
}

TEST(LayerStack, ValidationNamesTheLayerAndTheQuantity) {
  ds::LayerStack s = identical_layers(2, 0.01, 1e9, 0.3, ds::StackBase::HalfSpace);
  s.layers[1].poisson = 0.5;
  try {
    s.validate();
    FAIL() << "nu = 0.5 accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("layer 2: Poisson ratio"), std::string::npos) << e.what();
  }
  s.layers[1].poisson = 0.3, s.layers[0].thickness = 0.0;
  EXPECT_THROW(s.validate(), std::invalid_argument);
  ds::LayerStack rigid;
  rigid.base = ds::StackBase::RigidBonded;
  EXPECT_THROW(rigid.validate(), std::invalid_argument);  // a rigid base under no layer
  const ds::LayerStack one = ds::LayerStack::single_layer(0.1, 1e9, 0.3, false);
  EXPECT_THROW(one.layer_at(0.2), std::invalid_argument);  // below the rigid base
  EXPECT_EQ(one.layer_at(0.1), 0u);
  s.layers[0].thickness = 0.01;
  EXPECT_EQ(s.layer_at(0.01), 0u);   // an interface belongs to the layer above
  EXPECT_EQ(s.layer_at(0.015), 1u);
  EXPECT_EQ(s.layer_at(0.5), 2u);    // the half-space base
}

TEST(LayerStack, ShearFreeFacesAreFound) {
  ds::LayerStack s = identical_layers(3, 0.01, 1e9, 0.3, ds::StackBase::HalfSpace);
  EXPECT_EQ(s.first_shear_free_face(), -1);
  s.layers[1].bottom = ds::LayerInterface::Frictionless;
  EXPECT_EQ(s.first_shear_free_face(), 1);
  EXPECT_FALSE(s.holds_tangential_loads());
  const ds::LayerStack smooth = ds::LayerStack::single_layer(0.1, 1e9, 0.3, true);
  EXPECT_EQ(smooth.first_shear_free_face(), 0);
}

// ---- Points: the Hankel evaluation (stack_kernels.h) ----------------------------------------

#include "substrate/point_kernels.h"
#include "substrate/stack_kernels.h"

#include "../plane_compare.h"

using depostress::testing::max_abs;
using depostress::testing::max_abs_difference;

TEST(StackPointLoad, IdenticalLayersOverTheSameHalfSpaceGiveBoussinesqAndCerruti) {
  // A point force with every component, at depths in each layer and in the base: 1e-12 of the
  // field's magnitude |F| / z^2.
  const ds::LayerStack s = identical_layers(3, 0.01, 2e9, 0.3, ds::StackBase::HalfSpace);
  const ds::Vec3 f(0.3, -0.2, 1.0);
  for (double z : {0.002, 0.01, 0.025, 0.05, 0.2})
    for (double r : {0.0, 0.004, 0.03})
      EXPECT_LT(max_abs_difference(ds::stack_point_load(f, 0.0, ds::PatchProfile::Uniform, r, 0.5 * r, z, s),
                                   ds::point_load(f, r, 0.5 * r, z, 0.3)),
                1e-12 / (z * z))
          << z << " " << r;
}

TEST(StackPointLoad, OneLayerCutInTwoEqualsTheLayerKernels) {
  // Through the general recursion and the stack's kappa rule against layer_point_load (the
  // closed-form constants, its own rule): 1e-9 F / H^2, point and patch loads, both bases.
  const double H = 0.1;
  for (const auto base : {ds::StackBase::RigidBonded, ds::StackBase::RigidSmooth}) {
    const ds::LayerStack s = identical_layers(2, H / 2, 70e9, 0.3, base);
    const ds::LayerSpec spec{H, 0.3, base == ds::StackBase::RigidBonded ? ds::LayerSpec::Base::Bonded : ds::LayerSpec::Base::Smooth};
    const ds::Vec3 f = base == ds::StackBase::RigidBonded ? ds::Vec3(0.4, 0.1, 1.0) : ds::Vec3(0.0, 0.0, 1.0);
    for (double a : {0.0, 0.02})
      for (double z : {0.01, 0.05, 0.1})
        for (double r : {0.0, 0.03, 0.2}) {
          const ds::Stress got = ds::stack_point_load(f, a, ds::PatchProfile::Uniform, r, -0.3 * r, z, s);
          const ds::Stress want = ds::layer_point_load(f, a, ds::PatchProfile::Uniform, r, -0.3 * r, z, spec);
          EXPECT_LT(max_abs_difference(got, want), 1e-9 / (H * H)) << "a " << a << " z " << z << " r " << r;
        }
  }
}

TEST(StackPointLoad, PlanesCarryTheLoad) {
  // Equilibrium of the slab above a plane z: int sigma_zz dA = -Fz, int sigma_zx dA = -Fx (bonded
  // stack on a half-space, moduli 3 : 1.5 : 1; midpoint rule on a 1 m square at 2 mm: the tails
  // beyond it carry ~1e-3 of F). A sign error in the correction would miss by its whole size.
  ds::LayerStack s;
  s.layers = {{0.01, 3e9, 0.22, ds::LayerInterface::Bonded}, {0.02, 1.5e9, 0.4, ds::LayerInterface::Bonded}};
  s.base = ds::StackBase::HalfSpace, s.base_youngs = 1e9, s.base_poisson = 0.3;
  ds::StackTables tables(s, /*tangential =*/true);
  const double h = 0.003, L = 1.0;
  const int n = static_cast<int>(L / h);
  for (double z : {0.012, 0.05}) {
    std::vector<ds::Vec3> points;
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) points.emplace_back(-0.5 * L + (i + 0.5) * h, -0.5 * L + (j + 0.5) * h, z);
    ds::ContactLoads loads(1);
    loads[0].position = ds::Vec2(0.0, 0.0), loads[0].force = ds::Vec3(0.5, 0.0, 1.0);
    const std::vector<ds::Stress> st = tables.superpose(loads, points);
    double fz = 0.0, fx = 0.0;
    for (const ds::Stress& v : st) fz += v.zz * h * h, fx += v.zx * h * h;
    EXPECT_NEAR(fz, -1.0, 3e-3) << z;
    (void)fx;  // the Cerruti tail beyond the square carries ~z / L of Fx: checked on a rigid base below
  }
  // On a bonded rigid base every field decays like e^{-0.9 r / D}: the square holds all of Fx.
  s.base = ds::StackBase::RigidBonded;
  ds::StackTables rigid(s, /*tangential =*/true);
  const double hr = 0.002, Lr = 0.4;
  const int nr = static_cast<int>(Lr / hr);
  for (double z : {0.02}) {
    std::vector<ds::Vec3> points;
    for (int j = 0; j < nr; ++j)
      for (int i = 0; i < nr; ++i) points.emplace_back(-0.5 * Lr + (i + 0.5) * hr, -0.5 * Lr + (j + 0.5) * hr, z);
    ds::ContactLoads loads(1);
    loads[0].position = ds::Vec2(0.0, 0.0), loads[0].force = ds::Vec3(0.5, 0.0, 1.0);
    double fz = 0.0, fx = 0.0;
    for (const ds::Stress& v : rigid.superpose(loads, points)) fz += v.zz * hr * hr, fx += v.zx * hr * hr;
    EXPECT_NEAR(fz, -1.0, 3e-3) << z;
    EXPECT_NEAR(fx, -0.5, 5e-3) << z;  // the midpoint rule's error on Cerruti's near field
  }
}

TEST(StackDepthTable, ReadsBackTheQuadratureAtEveryOffset) {
  // The tabulated correction against the Hankel quadrature: 1e-5 of |F| / delta^2 (measured 1.3e-6) at depths in
  // the film, at its base (the layer above), in the interlayer and in the base half-space.
  ds::LayerStack s;
  s.layers = {{0.02, 100e9, 0.25, ds::LayerInterface::Bonded}, {0.05, 10e9, 0.35, ds::LayerInterface::Frictionless}};
  s.base = ds::StackBase::HalfSpace, s.base_youngs = 30e9, s.base_poisson = 0.3;
  const ds::Vec3 f(0.0, 0.0, 1.0);
  // Each depth twice: on the grid its octave shares (StackTables: nodes for delta_nodes =
  // 2^floor(log2 delta), up to twice as fine as delta needs) and on a grid of its own delta.
  // Reaching 0.5 m and 8 m: the latter's r nodes fall in up to 9 octaves, each with its own
  // kappa rule (StackTableGrid::Band), every one of them read here.
  ds::StackTables tables(s, /*tangential =*/false);
  for (const double reach : {0.5, 8.0})
  for (double z : {0.005, 0.02, 0.04, 0.3}) {
    const double delta = ds::stack_correction_length(s, z);
    const ds::StackTableGrid own_grid(s, delta, reach);
    const auto made = ds::StackDepthTable::make(own_grid, {z}, /*tangential =*/false);
    const ds::StackDepthTable& own = *made.front();
    const ds::StackDepthTable& shared = tables.at(z, reach);
    for (const ds::StackDepthTable* t : {&own, &shared})
      for (double r : {0.0, 0.0013, 0.011, 0.07, 0.33, 0.45, 0.9, 1.7, 3.3, 5.1, 7.9}) {
        if (r > reach) continue;
        const ds::Stress want = ds::stack_point_load(f, 0.0, ds::PatchProfile::Uniform, r, 0.4 * r, z, s);
        ds::Stress got = ds::point_load(f, r, 0.4 * r, z, 0.25);
        got += t->correction(f, r, 0.4 * r, z);
        EXPECT_LT(max_abs_difference(got, want), 1e-5 / (delta * delta)) << "z " << z << " r " << r << (t == &own ? " own" : " shared");
        EXPECT_GT(max_abs(want), 0.0);
      }
  }
}

TEST(StackDepthTable, DepthsOfOneOctaveShareAGridAndKeepTheirAccuracy) {
  // 40 depths in the base half-space (delta = z from 0.06 to 0.5: four octaves) through one
  // StackTables: every table within 1e-5 |F| / delta^2 of the quadrature at two offsets, and the
  // tables of two depths in one octave on the same r nodes (their reach and node spacing agree).
  ds::LayerStack s;
  s.layers = {{0.02, 200e9, 0.25, ds::LayerInterface::Bonded}, {0.04, 30e9, 0.3, ds::LayerInterface::Bonded}};
  s.base = ds::StackBase::HalfSpace, s.base_youngs = 20e9, s.base_poisson = 0.3;
  ds::StackTables tables(s, /*tangential =*/false);
  const ds::Vec3 f(0.0, 0.0, 1.0);
  for (int i = 0; i < 40; ++i) {
    const double z = 0.06 + i * (0.44 / 39.0), delta = ds::stack_correction_length(s, z);
    const ds::StackDepthTable& t = tables.at(z, 3.0);
    EXPECT_GE(t.r_max(), 3.0);
    for (double r : {0.37 * z, 2.1}) {
      const ds::Stress want = ds::stack_point_load(f, 0.0, ds::PatchProfile::Uniform, r, 0.3 * r, z, s);
      ds::Stress got = ds::point_load(f, r, 0.3 * r, z, 0.25);
      got += t.correction(f, r, 0.3 * r, z);
      EXPECT_LT(max_abs_difference(got, want), 1e-5 / (delta * delta)) << "z " << z << " r " << r;
    }
  }
  EXPECT_EQ(tables.at(0.13, 3.0).r_max(), tables.at(0.24, 3.0).r_max()) << "0.13 and 0.24 m lie in the octave [0.125, 0.25)";
  // A table made in a batch is the table made alone, bit for bit (a resumed run meets its depths
  // in other batches).
  ds::StackTables alone(s, false);
  for (double z : {0.24, 0.13, 0.2}) {
    const ds::Stress a = alone.at(z, 3.0).correction(f, 0.31, -0.12, z), b = tables.at(z, 3.0).correction(f, 0.31, -0.12, z);
    EXPECT_EQ(a.xx, b.xx);
    EXPECT_EQ(a.zz, b.zz);
    EXPECT_EQ(a.zx, b.zx);
  }
  EXPECT_NE(tables.at(0.13, 3.0).r_max(), tables.at(0.26, 3.0).r_max());
}

TEST(StackTables, CorrectionInColumnsIsTheCorrectionPointByPoint) {
  // The volume box's path (every depth of a column in one normal_sums pass) against the same
  // tables read load by load (correction(): normal_one's scalar look-up) and point by point
  // (normal_sum): they agree to rounding (1e-12 of the largest value) at 4 x 3 columns and 5
  // depths over three octaves of delta; a tangential load takes the point-by-point path;
  // ill-formed columns are refused.
  ds::LayerStack s;
  s.layers = {{0.02, 200e9, 0.25, ds::LayerInterface::Bonded}, {0.04, 30e9, 0.3, ds::LayerInterface::Bonded}};
  s.base = ds::StackBase::HalfSpace, s.base_youngs = 20e9, s.base_poisson = 0.3;
  ds::ContactLoads loads;
  double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
  for (int k = 0; k < 300; ++k) {  // 300 loads: more than one block of normal_sums (128)
    ds::ContactLoad l;
    l.position = ds::Vec2(0.8 * std::sin(1.3 * k), 0.7 * std::cos(0.7 * k));
    l.force = ds::Vec3(0.0, 0.0, 1.0 + 0.5 * std::sin(0.37 * k));
    loads.push_back(l);
    x0 = std::min(x0, l.position.x()), x1 = std::max(x1, l.position.x()), y0 = std::min(y0, l.position.y()), y1 = std::max(y1, l.position.y());
  }
  const std::vector<double> depths = {0.01, 0.03, 0.075, 0.2, 0.45};
  std::vector<ds::Vec3> points;
  double reach = 0.0;  // as StackTables::tables_for takes it: to the loads' farthest corner
  for (double z : depths)
    for (int j = 0; j < 3; ++j)
      for (int i = 0; i < 4; ++i) {
        points.emplace_back(-0.9 + 0.55 * i, -0.6 + 0.5 * j, z);
        const ds::Vec3& p = points.back();
        reach = std::max(reach, std::hypot(std::max(std::abs(p.x() - x0), std::abs(p.x() - x1)),
                                           std::max(std::abs(p.y() - y0), std::abs(p.y() - y1))));
      }
  const std::size_t columns = 12;
  ds::StackTables tables(s, /*tangential =*/false);
  const std::vector<ds::Stress> got = tables.correction_in_columns(loads, points, columns);
  const std::vector<ds::Stress> by_point = tables.correction(loads, points);
  ASSERT_EQ(got.size(), points.size());
  double peak = 0.0, worst = 0.0, worst_by_point = 0.0;
  for (std::size_t p = 0; p < points.size(); ++p) {
    const ds::StackDepthTable& t = tables.at(points[p].z(), reach);  // the table the columns read
    ds::Stress want;
    for (const ds::ContactLoad& l : loads)
      want += t.correction(l.force, points[p].x() - l.position.x(), points[p].y() - l.position.y(), points[p].z());
    peak = std::max(peak, max_abs(want));
    worst = std::max(worst, max_abs_difference(got[p], want));
    worst_by_point = std::max(worst_by_point, max_abs_difference(got[p], by_point[p]));
  }
  EXPECT_GT(peak, 0.0);
  EXPECT_LT(worst, 1e-12 * peak);
  EXPECT_LT(worst_by_point, 1e-12 * peak);
  EXPECT_THROW(tables.correction_in_columns(loads, points, 7), std::invalid_argument);  // 60 points are not columns of 7
  std::vector<ds::Vec3> skewed = points;
  skewed[30].x() += 1e-3;
  EXPECT_THROW(tables.correction_in_columns(loads, skewed, columns), std::invalid_argument);
  // A tangential part anywhere: the point-by-point sums (the tables' 13 sums), equal to correction().
  ds::StackTables tangential_tables(s, /*tangential =*/true);
  ds::ContactLoads few(loads.begin(), loads.begin() + 20);
  few[7].force.x() = 0.3;
  const std::vector<ds::Vec3> shallow(points.begin(), points.begin() + 24);  // two depths
  const std::vector<ds::Stress> tangential = tangential_tables.correction_in_columns(few, shallow, columns);
  const std::vector<ds::Stress> tangential_by_point = tangential_tables.correction(few, shallow);
  for (std::size_t p = 0; p < shallow.size(); ++p) EXPECT_EQ(max_abs_difference(tangential[p], tangential_by_point[p]), 0.0);
}

#include "substrate/hankel_sums.h"

TEST(Bessel, TheAsymptoticJ0J1AreLibmsFromTwentyFiveOn) {
  // The tables' builds take J0, J1 at x >= 25 from Hankel's expansion with one sincos: against
  // libm's j0 / j1 (a few ulp) to 1e-15 of the envelope sqrt(2 / (pi x)), and J2 = 2 J1 / x - J0
  // by the recurrence both ways.
  for (double x = 25.0; x < 2e5; x *= 1.0137) {
    double j[4];
    ds::hankel::bessel_0123(x, j);
    const double env = std::sqrt(2.0 / (std::numbers::pi * x));
    EXPECT_NEAR(j[0], ::j0(x), 1e-15 * env) << "x " << x;
    EXPECT_NEAR(j[1], ::j1(x), 1e-15 * env) << "x " << x;
    EXPECT_NEAR(j[2], 2.0 * ::j1(x) / x - ::j0(x), 2e-15 * env) << "x " << x;
  }
}
