// The composed contact response (core/contact/contact_response.h) against the laws written out by
// hand, for a pair and a wall contact, with Eigen vectors (the loops use LaneVec3: one formula).
#include "contact/contact_response.h"

#include "contact/bonding.h"
#include "contact/dissipation.h"
#include "contact/friction.h"
#include "contact/normal_laws.h"

#include <gtest/gtest.h>

namespace ds = depostress;

namespace {

using Laws = ds::ContactLaws<ds::OverlapPowerLaw<ds::SquarePower>, ds::ContactDashpot, ds::RegularizedFriction,
                             ds::AdhesiveBond<ds::SquarePower>>;
using NormalOnly = ds::ContactLaws<ds::HertzLaw, ds::NoDamping, ds::NoFriction, ds::NoBonding>;
static_assert(Laws::tangential && Laws::bonding);
static_assert(!NormalOnly::tangential && !NormalOnly::bonding);  // no tangential code is instantiated

const Laws kLaws{{{}, 1e9}, {50.0}, {1e5, 0.5, 0.4}, {0.01, 4e6, {}, 1e5}};

}  // namespace

TEST(ContactResponse, PairEqualsTheLawsWrittenOut) {
  const ds::Vec3 n(0.6, 0.0, 0.8), vi(0.1, -0.2, 0.3), wi(1.0, 2.0, -1.0), vj(-0.3, 0.1, 0.0), wj(0.5, 0.0, 2.0);
  const double ri = 0.05, rj = 0.04, d = 0.088, overlap = ri + rj - d, kij = 1e7, dt = 1e-4;
  const ds::PairGeometry<ds::Vec3> g{true, n, d, overlap, ri, rj, kij, vi, wi, vj, wj, false};
  const auto r = kLaws.respond(g, dt);

  const ds::NormalContact c = kLaws.normal.pair(ri, rj, d, overlap, kij);
  ds::Vec3 f = -c.force * n + kLaws.damping(ds::Vec3(vj - vi), n, c.area);
  const ds::Vec3 vt = ds::tangential_part(ds::Vec3((vj - wj.cross(rj * n)) - (vi + wi.cross(ri * n))), n);
  ds::Vec3 ft = kLaws.friction(vt, c.area, dt, c.force);
  const double strain = overlap / (ri + rj);
  ASSERT_TRUE(kLaws.bond.activates(strain));  // 0.022 > E* = 0.01
  f += kLaws.bond.normal(strain, c.area) * n;
  ft += kLaws.bond.rotational(vt, c.area, dt);
  f += ft;
  EXPECT_TRUE(r.bonded);
  EXPECT_LT((r.force - f).norm(), 1e-12 * f.norm());
  EXPECT_LT((r.moment - n.cross(ft)).norm(), 1e-12 * ft.norm());
  EXPECT_DOUBLE_EQ(r.contact_radius, c.contact_radius);
}

TEST(ContactResponse, WallHoldsABondBelowTheCriticalStrainOnlyIfBondedBefore) {
  const ds::Vec3 n(0.0, 0.0, -1.0), vi(0.2, 0.0, -0.1), wi(0.0, 3.0, 0.0), wall_v(0.0, 0.0, 0.0);
  const double r = 0.05, overlap = 0.0002;  // strain 0.004 < E* = 0.01
  for (const bool before : {false, true}) {
    const ds::WallGeometry<ds::Vec3> g{true, n, overlap, r, vi, wi, wall_v, before};
    const auto out = kLaws.respond(g, 1e-4);
    const ds::NormalContact c = kLaws.normal.wall(r, overlap);
    const ds::Vec3 vt = ds::tangential_part(ds::Vec3(wall_v - (vi + wi.cross(r * n))), n);
    ds::Vec3 ft = kLaws.friction(vt, c.area, 1e-4, c.force);
    ds::Vec3 f = -c.force * n + kLaws.damping(ds::Vec3(wall_v - vi), n, c.area);
    if (before) f += kLaws.bond.normal(overlap / r, c.area) * n, ft += kLaws.bond.rotational(vt, c.area, 1e-4);
    f += ft;
    EXPECT_EQ(out.bonded, before);
    EXPECT_LT((out.force - f).norm(), 1e-12 * f.norm());
    EXPECT_LT((out.moment - (r * n).cross(ft)).norm(), 1e-12 * ft.norm());
  }
  // Not touching: no bond, whatever the state before.
  const ds::WallGeometry<ds::Vec3> apart{false, n, 0.0, r, vi, wi, wall_v, true};
  EXPECT_FALSE(kLaws.respond(apart, 1e-4).bonded);
}
