#include "dynamics/contact_loops.h"

namespace depostress::contact_loops {

DEPOSTRESS_SIMD_CLONES void pair_touching(const double* __restrict x, const int* __restrict row,
                                          const int* __restrict col, const double* __restrict touch2, int k_begin,
                                          int k_end, std::int32_t* __restrict touching) {
#pragma GCC ivdep
  for (int k = k_begin; k < k_end; ++k)
    touching[k] = (load3(x, col[k]) - load3(x, row[k])).squaredNorm() < touch2[k] ? 1 : 0;
}

int compact_touching(const std::int32_t* __restrict touching, std::int32_t* __restrict was_touching, int k_begin,
                     int k_end, bool every, int* __restrict list, BondFlag* __restrict bonded) {
  int n = 0;
  if (every) {
    for (int k = k_begin; k < k_end; ++k) list[n++] = k;
    return n;
  }
  for (int k = k_begin; k < k_end; ++k) {
    const std::int32_t now = touching[k];
    if (bonded && was_touching[k] > now) bonded[k] = 0;  // separated since the last evaluation (rare)
    was_touching[k] = now;
    list[n] = k;  // branch-free append: write always, advance on a hit
    n += now;
  }
  return n;
}

void scatter_bonds(const int* __restrict list, int c_begin, int c_end, const BondFlag* __restrict bonded_c,
                   BondFlag* __restrict bonded) {
  for (int c = c_begin; c < c_end; ++c) bonded[list[c]] = bonded_c[c];
}

void add_pair_loads(const int* __restrict row, const int* __restrict col, const int* __restrict list, int c_begin,
                    int c_end, const double* __restrict force_c, const double* __restrict moment_c,
                    const double* __restrict radius, int p_begin, int p_end, double* __restrict force,
                    double* __restrict moment) {
  for (int c = c_begin; c < c_end; ++c) {
    const int k = list[c], i = row[k], j = col[k];
    const V f = load3(force_c, c);
    if (i >= p_begin && i < p_end) store3(force, i, load3(force, i) + f);
    if (j >= p_begin && j < p_end) store3(force, j, load3(force, j) - f);
    if (moment) {
      const V m = load3(moment_c, c);
      if (i >= p_begin && i < p_end) store3(moment, i, load3(moment, i) + radius[i] * m);
      if (j >= p_begin && j < p_end) store3(moment, j, load3(moment, j) + radius[j] * m);
    }
  }
}

}  // namespace depostress::contact_loops
