// The private scratch of one force evaluation (ForceModel::add_contact_loads): every value in it
// is written before it is read within the same evaluation, so it is neither part of the state
// nor of a checkpoint. Sized by ForceModel::size_workspace; no allocation in the step once sized.
#pragma once

#include "common/types.h"
#include "contact/bonding.h"
#include "dynamics/chunked_list.h"
#include "dynamics/deterministic_reduction.h"

#include <vector>

namespace depostress {

struct ContactWorkspace {
  // piece c of the pair candidates lists its touching ones at [first, first + count) (chunked_list.h)
  std::vector<int> pair_list;
  std::vector<ListChunk> list_chunks;
  // per list entry: force on the row particle i, n_ij x F_tangential, the proposed bond state
  std::vector<Vec3> list_force, list_moment;
  std::vector<BondFlag> list_bonded;
  DeterministicReduction reduction;  // its per-thread hand-over lists

  void account_memory(MemoryAccount& a) const {
    a.add("workspace.pair_list", pair_list), a.add("workspace.list_chunks", list_chunks);
    a.add("workspace.list_force", list_force), a.add("workspace.list_moment", list_moment);
    a.add("workspace.list_bonded", list_bonded);
    reduction.account_memory(a);
  }
};

}  // namespace depostress
