// The bond flags across a neighbour rebuild in place (ContactHistory::note_bonded_pairs, then
// rebuild): each bonded pair (i, j) keeps its flag at its new candidate slot, pairs no longer
// listed lose it, the proposals are sized to the new lists.
#include "dynamics/contact_history.h"
#include "neighbors/neighbor_list.h"

#include <gtest/gtest.h>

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
