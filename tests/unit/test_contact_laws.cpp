// Contact laws of docs/MODEL.md sections 2-5 and Appendix B, against hand-worked numbers.
#include "common/lane_vec3.h"
#include "contact/bonding.h"
#include "contact/contact_area.h"
#include "contact/dissipation.h"
#include "contact/friction.h"
#include "contact/normal_laws.h"
#include "contact/thermal_softening.h"

#include <gtest/gtest.h>

#include <cmath>

namespace ds = depostress;

TEST(ContactArea, EqualRadiiHandWorked) {
  // R = 0.05, d = 0.09: L = 0.045, a^2 = 0.0025 - 0.002025 = 4.75e-4.
  EXPECT_NEAR(ds::pair_contact_radius_sq(0.05, 0.05, 0.09), 4.75e-4, 1e-15);
  EXPECT_NEAR(ds::disc_area(4.75e-4), M_PI * 4.75e-4, 1e-15);
}

TEST(ContactArea, UnequalRadiiHandWorkedAndSymmetric) {
  // R_i = 0.05, R_j = 0.1, d = 0.14: L_i = (0.14 - 0.0075/0.14)/2 = 0.0432142857, a^2 = 6.3252551e-4.
  const double a2_i = ds::pair_contact_radius_sq(0.05, 0.1, 0.14);
  const double a2_j = ds::pair_contact_radius_sq(0.1, 0.05, 0.14);
  EXPECT_NEAR(a2_i, 6.3252551e-4, 1e-11);
  EXPECT_NEAR(a2_j, a2_i, 1e-15);  // the lens is the same seen from either sphere
}

TEST(ContactArea, WallCapHandWorked) {
  // R = 0.05, delta = 0.002: a^2 = 2 R delta - delta^2 = 1.96e-4.
  EXPECT_NEAR(ds::wall_contact_radius_sq(0.05, 0.002), 1.96e-4, 1e-16);
  EXPECT_EQ(ds::wall_contact_radius_sq(0.05, 0.0), 0.0);
  EXPECT_EQ(ds::pair_contact_radius_sq(0.05, 0.05, 0.1), 0.0);  // touching: zero area
}

TEST(OverlapPowerLaw, WallForceOfARestingSphere) {
  // docs/MODEL.md: R = 0.05, delta = 0.4 mm, K_w = 1e9: E = 0.008, A = pi (4e-5 - 1.6e-7),
  // F = 1e9 * 6.4e-5 * 1.25161e-4 = 8.0103 N.
  const ds::OverlapPowerLaw<ds::SquarePower> law{{}, 1e9};
  const auto c = law.wall(0.05, 4e-4);
  EXPECT_NEAR(c.area, M_PI * 3.984e-5, 1e-12);
  EXPECT_NEAR(c.force, 1e9 * 6.4e-5 * M_PI * 3.984e-5, 1e-9);
  EXPECT_NEAR(c.force, 8.0103, 1e-4);
}

TEST(OverlapPowerLaw, PairForceAndGeneralExponent) {
  const ds::OverlapPowerLaw<ds::SquarePower> law{{}, 1e9};
  const auto c = law.pair(0.05, 0.05, 0.09, 0.01, 1e7);
  // E = 0.01/0.1 = 0.1: F = 1e7 * 0.01 * pi * 4.75e-4.
  EXPECT_NEAR(c.force, 1e7 * 0.01 * M_PI * 4.75e-4, 1e-9);
  const ds::OverlapPowerLaw<ds::RealPower> law3{{3.0}, 1e9};
  EXPECT_NEAR(law3.pair(0.05, 0.05, 0.09, 0.01, 1e7).force, 1e7 * 1e-3 * M_PI * 4.75e-4, 1e-10);
  // The p = 2 fast path is the general law at p = 2.
  const ds::OverlapPowerLaw<ds::RealPower> law2{{2.0}, 1e9};
  EXPECT_NEAR(law2.pair(0.05, 0.05, 0.09, 0.01, 1e7).force, c.force, 1e-14 * c.force);
  EXPECT_NEAR(law2.wall_energy(0.05, 1e-3), law.wall_energy(0.05, 1e-3), 1e-14 * law.wall_energy(0.05, 1e-3));
}

TEST(OverlapPowerLaw, WallEnergyIsTheIntegralOfTheForce) {
  const ds::OverlapPowerLaw<ds::SquarePower> law{{}, 1e9};
  const double delta = 3e-3;
  // Simpson on F(delta') from 0 to delta.
  const int n = 2000;
  double sum = 0.0;
  for (int k = 0; k <= n; ++k) {
    const double w = (k == 0 || k == n) ? 1 : (k % 2 ? 4 : 2);
    sum += w * law.wall(0.05, delta * k / n).force;
  }
  EXPECT_NEAR(law.wall_energy(0.05, delta), sum * delta / (3 * n), 1e-9 * sum * delta / (3 * n));
}

TEST(Hertz, ForceAndContactRadius) {
  // E* for equal materials E = 1e9, nu = 0.3: (2 (1 - 0.09) / 1e9)^-1 = 5.4945e8 Pa.
  const double e_star = ds::HertzLaw::effective_modulus(1e9, 0.3, 1e9, 0.3);
  EXPECT_NEAR(e_star, 1e9 / 1.82, 1.0);
  ds::HertzLaw h{e_star, e_star};
  const auto c = h.pair(0.05, 0.05, 0.099, 1e-3, 0.0);
  const double r_star = 0.025;
  EXPECT_NEAR(c.force, 4.0 / 3.0 * std::sqrt(r_star) * e_star * std::pow(1e-3, 1.5), 1e-6);
  EXPECT_NEAR(c.contact_radius, std::sqrt(r_star * 1e-3), 1e-15);
  EXPECT_NEAR(h.wall(0.05, 1e-3).contact_radius, std::sqrt(0.05 * 1e-3), 1e-15);  // (45): R* = R
}

TEST(Dissipation, OpposesTheNormalApproachOnly) {
  const ds::ContactDashpot d{1e5};
  const ds::Vec3 n(0, 0, 1);
  // j approaches i (v_rel . n < 0): force on i along -n of magnitude c A |v_n|.
  const ds::Vec3 f = d(ds::Vec3(0.3, 0.0, -2.0), n, 1e-3);
  EXPECT_NEAR(f.z(), -1e5 * 1e-3 * 2.0, 1e-9);
  EXPECT_EQ(f.x(), 0.0);  // tangential relative motion is not damped by (10)
}

TEST(Friction, SticksBelowThresholdSlipsAbove) {
  const ds::RegularizedFriction f{1e7, 0.4, 0.3};
  const double area = 1e-3, dt = 2.5e-4, normal = 10.0;
  // Trial stick force K_f |v| A dt = 2.5 |v|; threshold mu_s N = 4 N -> stick below |v| = 1.6 m/s.
  const ds::Vec3 slow = f(ds::Vec3(1.0, 0.0, 0.0), area, dt, normal);
  EXPECT_NEAR(slow.x(), 2.5, 1e-12);
  EXPECT_TRUE(f.sticks(1.0, area, dt, normal));
  const ds::Vec3 fast = f(ds::Vec3(0.0, -2.0, 0.0), area, dt, normal);
  EXPECT_NEAR(fast.y(), -0.3 * normal, 1e-12);  // slip: mu_d N along tau
  EXPECT_FALSE(f.sticks(2.0, area, dt, normal));
  const ds::Vec3 zero = ds::Vec3::Zero();
  EXPECT_EQ(f(zero, area, dt, normal).norm(), 0.0);  // no direction, no force
  EXPECT_EQ(f(zero, area, dt, 0.0).norm(), 0.0);     // nor without a normal force
  EXPECT_EQ(f(ds::Vec3(1.0, 0.0, 0.0), area, dt, 0.0).norm(), 0.0);
}

TEST(Friction, TangentialPartRemovesTheNormalComponent) {
  const ds::Vec3 n = ds::Vec3(1, 1, 0).normalized();
  const ds::Vec3 t = ds::tangential_part(ds::Vec3(1, 0, 2), n);
  EXPECT_NEAR(t.dot(n), 0.0, 1e-15);
  EXPECT_NEAR(t.z(), 2.0, 1e-15);
}

TEST(Bonding, ActivatesAtTheCriticalStrain) {
  const ds::AdhesiveBond<ds::SquarePower> b{0.02, 1e6, {}, 1e3};
  EXPECT_FALSE(b.activates(0.0199999));
  EXPECT_TRUE(b.activates(0.02));
  EXPECT_NEAR(b.normal(0.03, 1e-3), 1e6 * 9e-4 * 1e-3, 1e-15);
  EXPECT_NEAR(b.rotational(ds::Vec3(2, 0, 0), 1e-3, 1e-4).x(), 1e3 * 2 * 1e-3 * 1e-4, 1e-18);
  const ds::AdhesiveBond<ds::RealPower> b3{0.02, 1e6, {3.0}, 1e3};
  EXPECT_NEAR(b3.normal(0.03, 1e-3), 1e6 * 2.7e-5 * 1e-3, 1e-16);
}

TEST(ThermalSoftening, ReachesTheFloorAndAveragesPairs) {
  // theta = theta*: K = K_p0; hot enough: exp(-a (theta/theta* - 1)) K_p0 < K_lim -> K_lim.
  EXPECT_DOUBLE_EQ(ds::softened_stiffness(1e7, 1.0, 500.0, 500.0, 1e6), 1e7);
  EXPECT_NEAR(ds::softened_stiffness(1e7, 1.0, 1000.0, 500.0, 1e6), 1e7 * std::exp(-1.0), 1e-6);
  EXPECT_DOUBLE_EQ(ds::softened_stiffness(1e7, 1.0, 5000.0, 500.0, 1e6), 1e6);  // exp(-9) K0 < K_lim
  EXPECT_DOUBLE_EQ(ds::pair_stiffness(1e7, 1e6), 5.5e6);
}

// The SIMD loops call the same law templates with LaneVec3: same numbers as with Eigen vectors.
TEST(LaneVec3, LawsGiveTheSameNumbersAsWithEigenVectors) {
  const ds::RegularizedFriction f{1e7, 0.4, 0.3};
  const ds::ContactDashpot d{1e5};
  const ds::AdhesiveBond<ds::SquarePower> b{0.02, 1e6, {}, 1e3};
  const ds::Vec3 n = ds::Vec3(0.3, -0.4, 0.866).normalized();
  const ds::LaneVec3 ln(n.x(), n.y(), n.z());
  for (const double speed : {0.0, 0.5, 1.6, 3.0}) {
    const ds::Vec3 v = speed * ds::Vec3(1.0, 2.0, -0.5);
    const ds::LaneVec3 lv(v.x(), v.y(), v.z());
    const ds::Vec3 te = ds::tangential_part(v, n);
    const ds::LaneVec3 tl = ds::tangential_part(lv, ln);
    EXPECT_NEAR(tl.dot(ln), 0.0, 1e-14 * (1.0 + speed));
    const ds::Vec3 fe = f(te, 1e-3, 2.5e-4, 10.0);
    const ds::LaneVec3 fl = f(tl, 1e-3, 2.5e-4, 10.0);
    const ds::Vec3 de = d(v, n, 1e-3);
    const ds::LaneVec3 dl = d(lv, ln, 1e-3);
    const ds::Vec3 be = b.rotational(te, 1e-3, 2.5e-4);
    const ds::LaneVec3 bl = b.rotational(tl, 1e-3, 2.5e-4);
    for (int c = 0; c < 3; ++c) {
      const double lane_f[3] = {fl.x(), fl.y(), fl.z()}, lane_d[3] = {dl.x(), dl.y(), dl.z()},
                   lane_b[3] = {bl.x(), bl.y(), bl.z()};
      EXPECT_NEAR(lane_f[c], fe[c], 1e-14 * (1.0 + fe.norm()));
      EXPECT_NEAR(lane_d[c], de[c], 1e-14 * (1.0 + de.norm()));
      EXPECT_NEAR(lane_b[c], be[c], 1e-16 * (1.0 + be.norm()));
    }
  }
  // cross follows the right-hand rule: x cross y = z.
  const ds::LaneVec3 z = ds::LaneVec3(1, 0, 0).cross(ds::LaneVec3(0, 1, 0));
  EXPECT_EQ(z.x(), 0.0);
  EXPECT_EQ(z.y(), 0.0);
  EXPECT_EQ(z.z(), 1.0);
}
