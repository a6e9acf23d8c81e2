// The persistent contact state: which contacts are bonded (contact/bonding.h), the one thing an
// evaluation reads that an earlier step wrote. Owned by the simulation. Every evaluation reads the
// accepted state and writes the state its iterate would accept (the proposal); at an accepted
// state ForceModel::accept_bonds makes the proposal the state (a swap for the pairs).
#pragma once

#include "common/archive.h"
#include "common/memory_account.h"
#include "contact/bonding.h"
#include "neighbors/neighbor_list.h"

#include <vector>

namespace depostress {

struct ContactHistory {
  std::vector<BondFlag> pair_bonded;    // per pair candidate k of the current lists
  std::vector<BondFlag> pair_proposed;  // per candidate, rewritten by every evaluation
  std::vector<BondFlag> wall_bonded;    // per particle
  std::vector<BondFlag> wall_proposed;  // per wall candidate, rewritten by every evaluation

  // After a neighbour rebuild: each bonded pair (i, j) moves to its slot in new_nl (carry_pairs),
  // new particles start unbonded, the proposals are sized to the new lists.
  void rebuild(const NeighborList& old_nl, const NeighborList& new_nl, std::size_t n_particles, bool carry_pairs);
  void accept_pairs() { pair_bonded.swap(pair_proposed); }
  void accept_wall(const std::vector<int>& wall_candidates);
  void account_memory(MemoryAccount& a) const;  // "history.<array>"
};

// The accepted state (the proposals are rewritten before they are read, only their sizes kept).
void save_state(const ContactHistory& h, ArchiveWriter& a);
void load_state(ContactHistory& h, ArchiveReader& a);

}  // namespace depostress
