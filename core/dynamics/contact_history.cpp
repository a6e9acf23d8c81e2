#include "dynamics/contact_history.h"

#include "common/paged_vector.h"

#include <cstdint>

namespace depostress {

void ContactHistory::note_bonded_pairs(const NeighborList& nl) {
  noted_pairs.clear();
  if (pair_bonded.size() != nl.n_pairs()) return;  // no lists yet
  for (std::size_t i = 0; i < nl.n_particles(); ++i)
    for (int k = nl.row_begin(i); k < nl.row_end(i); ++k)
      if (pair_bonded[k]) noted_pairs.emplace_back(static_cast<int>(i), nl.col(k));
}

void ContactHistory::rebuild(const NeighborList& new_nl, std::size_t n_particles) {
  const std::size_t n_pairs = new_nl.n_pairs();
  // The flags are set in the proposal's array, then swapped in: both arrays keep their capacity
  // from one rebuild to the next (a fresh array per rebuild left the old one free but resident).
  reserve_room(pair_proposed, n_pairs);
  pair_proposed.assign(n_pairs, 0);
  // Rows are sorted by partner: a binary search finds (i, j) in the new row.
  for (const auto& [i, j] : noted_pairs) {
    if (static_cast<std::size_t>(i) >= new_nl.n_particles()) continue;
    int lo = new_nl.row_begin(i), hi = new_nl.row_end(i);
    while (lo < hi) {
      const int mid = (lo + hi) / 2;
      if (new_nl.col(mid) < j) lo = mid + 1;
      else hi = mid;
    }
    if (lo < new_nl.row_end(i) && new_nl.col(lo) == j) pair_proposed[lo] = 1;
  }
  noted_pairs.clear();
  pair_bonded.swap(pair_proposed);
  // The contact passes keep the proposal of every candidate not touching at zero
  // (contact_loops::list_touching).
  reserve_room(pair_proposed, n_pairs);
  pair_proposed.assign(n_pairs, 0);
  wall_bonded.resize(n_particles, 0);
  wall_proposed.assign(new_nl.wall_candidates().size(), 0);
}

void ContactHistory::accept_wall(const std::vector<int>& wall_candidates) {
  for (std::size_t m = 0; m < wall_candidates.size(); ++m) wall_bonded[wall_candidates[m]] = wall_proposed[m];
}

void ContactHistory::account_memory(MemoryAccount& a) const {
  a.add("history.pair_bonded", pair_bonded), a.add("history.pair_proposed", pair_proposed);
  a.add("history.wall_bonded", wall_bonded), a.add("history.wall_proposed", wall_proposed);
  a.add("history.noted_pairs", noted_pairs);
}

void save_state(const ContactHistory& h, ArchiveWriter& a) {
  a.section("contact_history");
  a.put_vector(h.pair_bonded), a.put_vector(h.wall_bonded);
  a.put<std::uint64_t>(h.pair_proposed.size()), a.put<std::uint64_t>(h.wall_proposed.size());
}

void load_state(ContactHistory& h, ArchiveReader& a) {
  a.section("contact_history");
  a.get_vector(h.pair_bonded), a.get_vector(h.wall_bonded);
  h.pair_proposed.assign(a.get<std::uint64_t>(), 0);
  h.wall_proposed.assign(a.get<std::uint64_t>(), 0);
}

}  // namespace depostress
