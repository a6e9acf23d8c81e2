// The persistent contact state: which contacts are bonded (contact/bonding.h), the one thing an
// evaluation reads that an earlier step wrote. Owned by the simulation. Every evaluation reads the
// accepted state and writes the state its iterate would accept (the proposal); at an accepted
// state ForceModel::accept_bonds makes the proposal the state (a swap for the pairs).
#pragma once

#include "common/archive.h"
#include "common/memory_account.h"
#include "common/paged_vector.h"
#include "contact/bonding.h"
#include "neighbors/neighbor_list.h"

#include <utility>
#include <vector>

namespace depostress {

struct ContactHistory {
  PagedVector<BondFlag> pair_bonded;    // per pair candidate k of the current lists
  PagedVector<BondFlag> pair_proposed;  // per candidate, rewritten by every evaluation
  std::vector<BondFlag> wall_bonded;    // per particle
  std::vector<BondFlag> wall_proposed;  // per wall candidate, rewritten by every evaluation

  // A neighbour rebuild in two halves, so the lists are rebuilt in place (no second set of lists
  // kept for the carry): before it, the bonded pairs (i, j) of the current lists `nl` are noted
  // (a few per particle at most, 8 B each); after it, each moves to its slot in the new lists,
  // new particles start unbonded, the proposals are sized to the new lists.
  void note_bonded_pairs(const NeighborList& nl);
  void rebuild(const NeighborList& new_nl, std::size_t n_particles);
  void accept_pairs() { pair_bonded.swap(pair_proposed); }
  void accept_wall(const std::vector<int>& wall_candidates);
  void account_memory(MemoryAccount& a) const;  // "history.<array>"

  std::vector<std::pair<int, int>> noted_pairs;  // scratch between the two halves of a rebuild
};

// The accepted state (the proposals are rewritten before they are read, only their sizes kept).
void save_state(const ContactHistory& h, ArchiveWriter& a);
void load_state(ContactHistory& h, ArchiveReader& a);

}  // namespace depostress
