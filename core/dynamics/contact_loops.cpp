#include "dynamics/contact_loops.h"


namespace depostress::contact_loops {

namespace {

// Scalar on purpose: a SIMD distance pass plus a separate compaction measured slower (the
// compaction does not vectorize, and the pass had to store every flag). kPrefetch: the
// partners' positions are requested a few candidates ahead (they miss the cache once the
// positions outgrow it; in cache the extra instructions only cost).
template <bool kPrefetch>
int list_touching_impl(const double* __restrict x, const int* __restrict row, const int* __restrict col,
                       const double* __restrict touch2, int k_begin, int k_end, int* __restrict list,
                       BondFlag* __restrict bonded) {
  constexpr int kAhead = 24;
  int n = 0;
  for (int k = k_begin; k < k_end; ++k) {
    if constexpr (kPrefetch)
      if (k + kAhead < k_end) __builtin_prefetch(x + 3 * col[k + kAhead]);
    const int touching = (load3(x, col[k]) - load3(x, row[k])).squaredNorm() < touch2[k] ? 1 : 0;
    list[n] = k;  // branch-free append: write always, advance on a hit
    n += touching;
    // A candidate that does not touch holds no bond. Written only when that clears a flag (rare):
    // storing every flag dirtied the whole array each evaluation, written back once it outgrows L2.
    if (bonded && (bonded[k] != 0) & (touching == 0)) bonded[k] = 0;
  }
  return n;
}

}  // namespace

int list_touching(const double* x, const int* row, const int* col, const double* touch2, int k_begin, int k_end,
                  bool every, bool prefetch, int* list, BondFlag* bonded) {
  if (every) {
    for (int k = k_begin; k < k_end; ++k) list[k - k_begin] = k;
    return k_end - k_begin;
  }
  return prefetch ? list_touching_impl<true>(x, row, col, touch2, k_begin, k_end, list, bonded)
                  : list_touching_impl<false>(x, row, col, touch2, k_begin, k_end, list, bonded);
}

void scatter_bonds(const int* __restrict list, int c_begin, int c_end, const BondFlag* __restrict bonded_c,
                   BondFlag* __restrict bonded) {
  for (int c = c_begin; c < c_end; ++c) bonded[list[c]] = bonded_c[c];
}

}  // namespace depostress::contact_loops
