// The bond flags across a neighbour rebuild in place (ContactHistory::note_bonded_pairs, then
// rebuild): each bonded pair (i, j) keeps its flag at its new candidate slot, pairs no longer
// listed lose it, the proposals are sized to the new lists; and the arrays these are held in
// (common/paged_vector.h).
#include "common/paged_vector.h"
#include "dynamics/contact_history.h"
#include "neighbors/neighbor_list.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <vector>

namespace ds = depostress;

namespace {

// The slot of candidate (i, j) in nl, or -1.
int slot(const ds::NeighborList& nl, int i, int j) {
  for (int k = nl.row_begin(i); k < nl.row_end(i); ++k)
    if (nl.col(k) == j) return k;
  return -1;
}

}  // namespace

TEST(ContactHistory, BondsFollowTheirPairsThroughARebuildInPlace) {
  // Five spheres R = 0.05, skin 0.025, on a line 0.12 apart: candidates (0,1) (1,2) (2,3) (3,4).
  std::vector<ds::Vec3> x;
  for (int i = 0; i < 5; ++i) x.emplace_back(0.12 * i, 0.0, 1.0);
  const std::vector<double> r(5, 0.05);
  ds::NeighborList nl;
  nl.build(x, r, 0.025, 0.0, 0.0);
  ASSERT_EQ(nl.n_pairs(), 4u);
  ds::ContactHistory h;
  h.note_bonded_pairs(nl);  // no flags yet: nothing noted
  h.rebuild(nl, x.size());
  ASSERT_EQ(h.pair_bonded.size(), 4u);
  for (const ds::BondFlag f : h.pair_bonded) EXPECT_EQ(f, 0);
  // Bond (1,2) and (3,4); then particle 0 moves next to 2 and 4 moves away: the new lists hold
  // (0,1) (0,2) (1,2) (2,3), so (1,2) moves from slot 1 to slot 2 and (3,4) is gone.
  h.pair_bonded[slot(nl, 1, 2)] = 1;
  h.pair_bonded[slot(nl, 3, 4)] = 1;
  x[0] = ds::Vec3(0.18, 0.1, 1.0);
  x[4] = ds::Vec3(2.0, 0.0, 1.0);
  h.note_bonded_pairs(nl);
  ASSERT_EQ(h.noted_pairs.size(), 2u);
  nl.build(x, r, 0.025, 0.0, 0.0);
  h.rebuild(nl, x.size());
  ASSERT_EQ(nl.n_pairs(), 4u);
  ASSERT_EQ(slot(nl, 1, 2), 2);
  ASSERT_EQ(slot(nl, 3, 4), -1);
  ASSERT_EQ(h.pair_bonded.size(), 4u);
  for (int k = 0; k < 4; ++k) EXPECT_EQ(h.pair_bonded[k], k == 2 ? 1 : 0) << "slot " << k;
  EXPECT_EQ(h.pair_proposed.size(), 4u);
  for (const ds::BondFlag f : h.pair_proposed) EXPECT_EQ(f, 0);
  EXPECT_TRUE(h.noted_pairs.empty());  // scratch, emptied once carried
  EXPECT_EQ(h.wall_bonded.size(), 5u);
}

TEST(PagedVector, GrowsWithAQuarterMoreRoomAndStaysPutWithinIt) {
  ds::PagedVector<int> v;
  ds::size_scratch(v, 1000);
  EXPECT_EQ(v.size(), 1000u);
  EXPECT_EQ(v.capacity(), 1250u);
  v[999] = 7;
  const int* before = v.data();
  ds::size_scratch(v, 1200);  // within the room: no new block, the elements stay
  EXPECT_EQ(v.data(), before);
  EXPECT_EQ(v.size(), 1200u);
  EXPECT_EQ(v[999], 7);
  ds::size_scratch(v, 400);  // shrinking keeps the block
  EXPECT_EQ(v.data(), before);
  EXPECT_EQ(v.size(), 400u);
  ds::size_scratch(v, 2000);  // beyond it: a block of 2500 (the old elements are not copied)
  EXPECT_EQ(v.size(), 2000u);
  EXPECT_EQ(v.capacity(), 2500u);
}

TEST(PagedVector, LargeBlocksAreMappedOnHugePageBoundariesAndHoldTheirValues) {
  // 3 MiB of doubles: mapped on its own, 2 MiB-aligned; grown past its room it moves to a new
  // mapping with its elements (resize copies, size_scratch does not).
  ds::PagedVector<double> v(3 << 17);
  EXPECT_EQ(reinterpret_cast<std::uintptr_t>(v.data()) % (std::uintptr_t{2} << 20), 0u);
  for (std::size_t i = 0; i < v.size(); ++i) v[i] = 0.5 * static_cast<double>(i);
  v.resize(v.size() * 2);
  EXPECT_EQ(reinterpret_cast<std::uintptr_t>(v.data()) % (std::uintptr_t{2} << 20), 0u);
  for (std::size_t i = 0; i < (3u << 17); i += 4099) ASSERT_EQ(v[i], 0.5 * static_cast<double>(i)) << i;
  ds::PagedVector<double> small(100, 1.5);  // below 2 MiB: from the heap, values as asked
  for (const double x : small) ASSERT_EQ(x, 1.5);
}
