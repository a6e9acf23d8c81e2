// Per-particle sums of per-contact loads in one fixed order, whatever the number of threads, so a
// run gives the same bits on 1 or 2 threads (tests/integration/test_resume.cpp checks it).
//
// The order, per particle p (after the values already in the output, the body forces):
//   1. its body entries (the wall contacts), in entry order;
//   2. the pair entries naming p as partner j, in list order, each added at once;
//   3. its own row's entries (p as i), summed from zero in list order, that sum added last.
// Moments likewise, with the pair moment scaled by the body's radius (the stored pair moment is
// n_ij x F_t, contact/contact_response.h).
//
// How it is threaded: each thread owns a contiguous range of particles, cut so each holds about
// as many listed entries (+ 1/4 per particle); it alone writes their sums, so there are no atomics.
// An entry whose partner j lies beyond the owner's range is handed over: the owner lists it (a
// spill), and after a barrier the thread owning j adds the spills of the earlier threads (they
// precede its own entries in list order) before its own entries.
#pragma once

#include "common/memory_account.h"
#include "dynamics/chunked_list.h"

#include <string>
#include <vector>

namespace depostress {

class DeterministicReduction {
 public:
  // Entries on one body each: particle[m] receives force[3 m..] (and moment[3 m..]; needed when
  // moments are summed).
  struct BodyEntries {
    const int* particle;
    int n;
    const double* force;
    const double* moment;
  };
  // Pair entries: list position a holds candidate k = list[a] between row[k] < col[k]; force[3 a..]
  // acts on the row body (its opposite on the partner), moment[3 a..] is n_ij x F_t (needed when
  // moments are summed).
  struct PairEntries {
    const int* row;
    const int* col;
    ChunkedList list;
    const double* force;
    const double* moment;
  };

  // Adds the entries to force[3 p..] and, if moment is not null, moment[3 p..] of every particle
  // p < n_particles (threaded like common/parallel.h's in_parallel over the particles).
  void add(const BodyEntries& body, const PairEntries& pairs, const double* radius, int n_particles, double* force,
           double* moment);

  // Serial pieces of the same order, for a sweep that finishes the particles block by block
  // (ForceModel::add_contact_loads_then): step 1 for every body entry, then steps 2 and 3 for
  // the list positions [a_begin, a_end) holding whole rows (list[a] = k). Run over the rows in
  // order after add_body, they give add()'s sums bit for bit; once the rows of particles [0, p)
  // are added, those particles' sums are complete (every entry naming p sits in a row <= p).
  static void add_body(const BodyEntries& body, double* force, double* moment);
  static void add_rows(const int* list, const int* row, const int* col, const double* force_c, const double* moment_c,
                       const double* radius, int a_begin, int a_end, double* force, double* moment);

  void account_memory(MemoryAccount& a) const {
    for (std::size_t t = 0; t < spills_.size(); ++t) a.add("workspace.spills[" + std::to_string(t) + "]", spills_[t]);
  }

 private:
  std::vector<std::vector<int>> spills_;  // per thread: positions of its entries whose partner another thread owns
};

}  // namespace depostress
