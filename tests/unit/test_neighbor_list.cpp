// Neighbour lists: candidates, the drift measures and the rebuild rule (numbers by hand).
#include "neighbors/neighbor_list.h"

#include "common/parallel.h"

#include <gtest/gtest.h>
#include <omp.h>

#include <cmath>
#include <cstdint>

namespace ds = depostress;

namespace {

// Three spheres R = 0.05 on a line 0.12 apart at z = 1, skin 0.025: (0,1) and (1,2) are
// candidates (0.12 < 0.1 + 0.025), (0,2) is not (0.24).
ds::NeighborList three_on_a_line(std::vector<ds::Vec3>& x) {
  x = {ds::Vec3(0.0, 0, 1), ds::Vec3(0.12, 0, 1), ds::Vec3(0.24, 0, 1)};
  ds::NeighborList nl;
  nl.build(x, {0.05, 0.05, 0.05}, 0.025, 0.0, 0.0);
  return nl;
}

}  // namespace

TEST(NeighborList, ListsPairsWithinContactPlusSkinAndTheirTouchDistance) {
  std::vector<ds::Vec3> x;
  const ds::NeighborList nl = three_on_a_line(x);
  ASSERT_EQ(nl.n_pairs(), 2u);
  EXPECT_EQ(nl.rows()[0], 0);
  EXPECT_EQ(nl.cols()[0], 1);
  EXPECT_EQ(nl.rows()[1], 1);
  EXPECT_EQ(nl.cols()[1], 2);
  EXPECT_DOUBLE_EQ(nl.touch_distance_sq()[0], 0.01);  // (R_i + R_j)^2
  EXPECT_TRUE(nl.wall_candidates().empty());           // gaps of 0.95 m to the plane z = 0
}

TEST(NeighborList, DriftOfARigidTranslationHasNoSpread) {
  std::vector<ds::Vec3> x;
  const ds::NeighborList nl = three_on_a_line(x);
  for (ds::Vec3& p : x) p += ds::Vec3(0.0, 0.0, -0.02);  // all fall 0.02 m: more than skin/2
  const ds::NeighborList::Drift d = nl.drift(x);
  EXPECT_NEAR(d.spread, 0.0, 1e-15);           // every displacement the same: no relative motion
  EXPECT_NEAR(d.wall_clearance, 0.93, 1e-15);  // gaps 1 - 0.05 - 0.02
  // Pairs: 0 + 2 * 0.003 < 0.025; wall: 0.93 > 2 * 0.003: the lists stay (the classic rule,
  // 0.02 > skin / 2, would rebuild).
  EXPECT_FALSE(nl.needs_rebuild(3, d, 0.0, 0.003));
  // Allowance: min(0.025 / 2, 0.93 - 0 - 0.001) = 0.0125.
  EXPECT_NEAR(nl.travel_allowance(d, 0.0, 0.001), 0.0125, 1e-15);
  // The same fall with one particle left behind: spread 0.02, pairs 0.02 + 2 * 0.003 >= 0.025.
  x[1].z() += 0.02;
  EXPECT_NEAR(nl.drift(x).spread, 0.02, 1e-15);
  EXPECT_TRUE(nl.needs_rebuild(3, nl.drift(x), 0.0, 0.003));
  EXPECT_FALSE(nl.needs_rebuild(3, nl.drift(x), 0.0, 0.002));
}

TEST(NeighborList, WallListHoldsWhileTheGapsOfTheOthersStayOpen) {
  std::vector<ds::Vec3> x;
  const ds::NeighborList nl = three_on_a_line(x);
  for (ds::Vec3& p : x) p.z() -= 0.94;  // gaps 0.01 m left
  const ds::NeighborList::Drift d = nl.drift(x);
  EXPECT_NEAR(d.wall_clearance, 0.01, 1e-14);
  EXPECT_FALSE(nl.needs_rebuild(3, d, 0.0, 0.004));  // 0.01 > 2 * 0.004
  EXPECT_TRUE(nl.needs_rebuild(3, d, 0.0, 0.006));   // 0.01 <= 2 * 0.006
  EXPECT_TRUE(nl.needs_rebuild(3, d, 0.005, 0.003)); // the substrate rose 0.005: 0.005 <= 0.006
  // Allowance: min(0.0125, 0.01 - 0.002 - 0.001) = 0.007.
  EXPECT_NEAR(nl.travel_allowance(d, 0.002, 0.001), 0.007, 1e-14);
  // A wall candidate does not count: one sphere 0.02 m above the plane is in the list.
  ds::NeighborList low;
  low.build({ds::Vec3(0, 0, 0.07)}, {0.05}, 0.025, 0.0, 0.0);
  ASSERT_EQ(low.wall_candidates().size(), 1u);
  EXPECT_TRUE(std::isinf(low.drift({ds::Vec3(0, 0, 0.05)}).wall_clearance));
}

TEST(NeighborList, DriftOfParticlesApproachingEachOtherIsTheirRelativeMotion) {
  std::vector<ds::Vec3> x;
  const ds::NeighborList nl = three_on_a_line(x);
  x[0].x() += 0.007, x[2].x() -= 0.007;  // 0 and 2 close in by 0.014 m: relative motion 0.014
  const ds::NeighborList::Drift d = nl.drift(x);
  EXPECT_NEAR(d.spread, 0.014, 1e-15);  // box diagonal 0.014 = 2 * max |dx|
  EXPECT_FALSE(nl.needs_rebuild(3, d, 0.0, 0.005));  // 0.014 + 0.010 < 0.025
  EXPECT_TRUE(nl.needs_rebuild(3, d, 0.0, 0.0056));  // 0.014 + 0.0112 >= 0.025
  const std::vector<ds::Vec3> y = {ds::Vec3(0.0, 0.01, 1), ds::Vec3(0.12, 0, 1.01), ds::Vec3(0.23, 0, 1)};
  const ds::NeighborList::Drift e = nl.drift(y);
  // Displacements (0, .01, 0), (0, 0, .01), (-.01, 0, 0): box diagonal sqrt(3) 0.01 = 0.01732,
  // twice the largest 0.02: the bound is the box.
  EXPECT_NEAR(e.spread, std::sqrt(3.0) * 0.01, 1e-15);
  // (.01, 0, 0), (0, .01, 0), (-.01, 0, 0): box sqrt(.02^2 + .01^2) = 0.02236 > 2 * 0.01: the
  // bound is twice the largest displacement.
  const std::vector<ds::Vec3> u = {ds::Vec3(0.01, 0.0, 1), ds::Vec3(0.12, 0.01, 1), ds::Vec3(0.23, 0.0, 1)};
  EXPECT_NEAR(nl.drift(u).spread, 0.02, 1e-15);
  EXPECT_TRUE(nl.needs_rebuild(2, e, 0.0, 0.0));  // a particle count change always rebuilds
}

// The threaded build (slabs of z-layers swept in parallel) gives exactly the serial rows, and
// every pair within reach is listed once: a random cloud against a plain double loop.
TEST(NeighborList, ThreadedBuildListsEveryPairWithinReachOnceAsTheSerialOne) {
  std::vector<ds::Vec3> x;
  std::vector<double> r;
  std::uint64_t state = 12345;
  auto uniform = [&] {
    state = state * 6364136223846793005ULL + 1442695040888963407ULL;
    return static_cast<double>(state >> 11) * 0x1.0p-53;
  };
  for (int i = 0; i < 3000; ++i) {
    x.emplace_back(uniform(), uniform(), 3.0 * uniform());
    r.push_back(0.02 + 0.02 * uniform());
  }
  const double skin = 0.01;
  auto build = [&](long threshold, int threads) {
    const long saved = ds::parallel_threshold();
    ds::parallel_threshold() = threshold;
    omp_set_num_threads(threads);
    ds::NeighborList nl;
    nl.build(x, r, skin, 0.0, 0.0);
    omp_set_num_threads(omp_get_num_procs());
    ds::parallel_threshold() = saved;
    return nl;
  };
  const ds::NeighborList serial = build(1L << 40, 1), threaded = build(0, 3);
  ASSERT_EQ(serial.n_pairs(), threaded.n_pairs());
  for (std::size_t k = 0; k < serial.n_pairs(); ++k) {
    ASSERT_EQ(serial.rows()[k], threaded.rows()[k]) << k;
    ASSERT_EQ(serial.cols()[k], threaded.cols()[k]) << k;
  }
  std::size_t expected = 0;
  for (std::size_t i = 0; i < x.size(); ++i)
    for (std::size_t j = i + 1; j < x.size(); ++j) expected += (x[j] - x[i]).norm() < r[i] + r[j] + skin;
  EXPECT_EQ(threaded.n_pairs(), expected);
  EXPECT_GT(expected, 1000u);
}
