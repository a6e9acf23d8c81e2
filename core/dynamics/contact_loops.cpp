#include "dynamics/contact_loops.h"

#include <type_traits>

namespace depostress::contact_loops {

// Scalar on purpose: a SIMD distance pass plus a separate compaction measured slower (the
// compaction does not vectorize, and the pass had to store every flag).
int list_touching(const double* __restrict x, const int* __restrict row, const int* __restrict col,
                  const double* __restrict touch2, int k_begin, int k_end, bool every, int* __restrict list,
                  BondFlag* __restrict bonded) {
  int n = 0;
  if (every) {
    for (int k = k_begin; k < k_end; ++k) list[n++] = k;
    return n;
  }
  for (int k = k_begin; k < k_end; ++k) {
    const int touching = (load3(x, col[k]) - load3(x, row[k])).squaredNorm() < touch2[k] ? 1 : 0;
    list[n] = k;  // branch-free append: write always, advance on a hit
    n += touching;
    if (bonded) bonded[k] *= touching;  // a candidate that does not touch holds no bond
  }
  return n;
}

void scatter_bonds(const int* __restrict list, int c_begin, int c_end, const BondFlag* __restrict bonded_c,
                   BondFlag* __restrict bonded) {
  for (int c = c_begin; c < c_end; ++c) bonded[list[c]] = bonded_c[c];
}

namespace {

// The row particle i repeats over consecutive entries (rows are contiguous in the list): its sum
// stays in registers until the row changes; partners j are added to memory at once. kRanged:
// only particles in [p_begin, p_end) are touched (one thread's share).
template <bool kRanged, bool kMoment>
void add_pair_loads_impl(const int* __restrict row, const int* __restrict col, const int* __restrict list,
                         const ListChunk* chunks, int n_chunks, const double* __restrict force_c,
                         const double* __restrict moment_c, const double* __restrict radius, int p_begin, int p_end,
                         double* __restrict force, double* __restrict moment) {
  auto mine = [&](int i) { return !kRanged || (i >= p_begin && i < p_end); };
  int current = -1;
  V f_row, m_row;
  auto flush = [&] {
    if (current < 0 || !mine(current)) return;
    store3(force, current, load3(force, current) + f_row);
    if constexpr (kMoment) store3(moment, current, load3(moment, current) + radius[current] * m_row);
  };
  // A row may straddle two chunks: the running sum carries over, so the order is the same for any split.
  for (int chunk = 0; chunk < n_chunks; ++chunk)
  for (int c = chunks[chunk].first, c_end = c + chunks[chunk].second; c < c_end; ++c) {
    const int k = list[c], i = row[k], j = col[k];
    if (i != current) {
      flush();
      current = i, f_row = V::Zero(), m_row = V::Zero();
    }
    const V f = load3(force_c, c);
    f_row += f;
    if (mine(j)) store3(force, j, load3(force, j) - f);
    if constexpr (kMoment) {
      const V m = load3(moment_c, c);
      m_row += m;
      if (mine(j)) store3(moment, j, load3(moment, j) + radius[j] * m);
    }
  }
  flush();
}

}  // namespace

void add_pair_loads(const int* row, const int* col, const int* list, const ListChunk* chunks, int n_chunks,
                    const double* force_c, const double* moment_c, const double* radius, int p_begin, int p_end,
                    int n_particles, double* force, double* moment) {
  auto run = [&](auto ranged, auto with_moment) {
    add_pair_loads_impl<decltype(ranged)::value, decltype(with_moment)::value>(
        row, col, list, chunks, n_chunks, force_c, moment_c, radius, p_begin, p_end, force, moment);
  };
  const bool ranged = !(p_begin == 0 && p_end == n_particles);
  if (moment) ranged ? run(std::true_type{}, std::true_type{}) : run(std::false_type{}, std::true_type{});
  else ranged ? run(std::true_type{}, std::false_type{}) : run(std::false_type{}, std::false_type{});
}

}  // namespace depostress::contact_loops
