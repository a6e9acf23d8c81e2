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

#include "dynamics/chunked_list.h"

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

 private:
  std::vector<std::vector<int>> spills_;  // per thread: positions of its entries whose partner another thread owns
};

}  // namespace depostress
