// The private scratch of one force evaluation (ForceModel::add_contact_loads): every value in it
// is written before it is read within the same evaluation, so it is neither part of the state
// nor of a checkpoint. Sized by ForceModel::size_workspace for every pair candidate (the threaded
// pieces list each piece's touching candidates at the piece's own positions); the one-thread
// sweep lists them all from position 0 on, and the arrays hold no zeroed or copied elements
// (common/paged_vector.h), so only the touching part becomes resident. No allocation in the
// step once sized.
#pragma once

#include "common/paged_vector.h"
#include "common/types.h"
#include "contact/bonding.h"
#include "dynamics/chunked_list.h"
#include "dynamics/deterministic_reduction.h"

#include <vector>

namespace depostress {

struct ContactWorkspace {
  // piece c of the pair candidates lists its touching ones at [first, first + count) (chunked_list.h)
  PagedVector<int> pair_list;
  std::vector<ListChunk> list_chunks;
  // per list entry: force on the row particle i, n_ij x F_tangential, the proposed bond state
  PagedVector<Vec3> list_force, list_moment;
  PagedVector<BondFlag> list_bonded;
  DeterministicReduction reduction;  // its per-thread hand-over lists

  void account_memory(MemoryAccount& a) const {
    a.add("workspace.pair_list", pair_list), a.add("workspace.list_chunks", list_chunks);
    a.add("workspace.list_force", list_force), a.add("workspace.list_moment", list_moment);
    a.add("workspace.list_bonded", list_bonded);
    reduction.account_memory(a);
  }
};

}  // namespace depostress
