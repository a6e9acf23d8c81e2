#include "dynamics/contact_loops.h"

#include <type_traits>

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
    if (bonded) bonded[k] *= touching;  // a candidate that does not touch holds no bond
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

void collect_spills(const int* __restrict col, const ChunkedList& l, int o_begin, int o_end, int p_end,
                    std::vector<int>& out) {
  l.for_runs(o_begin, o_end, [&](int a_begin, int a_end) {
    for (int a = a_begin; a < a_end; ++a)
      if (col[l.list[a]] >= p_end) out.push_back(a);
  });
}

namespace {

// The row particle i repeats over consecutive entries (rows are contiguous in the list): its sum
// stays in registers until the row changes; partners j are added to memory at once. Plain
// functions with restrict parameters (GCC drops restrict through lambda captures).
struct RowSum {
  int current = -1;
  V force, moment;
};

template <bool kMoment>
inline void flush_row(const RowSum& r, const double* __restrict radius, double* __restrict force,
                      double* __restrict moment) {
  if (r.current < 0) return;
  store3(force, r.current, load3(force, r.current) + r.force);
  if constexpr (kMoment) store3(moment, r.current, load3(moment, r.current) + radius[r.current] * r.moment);
}

// Entries at positions [a_begin, a_end); kRanged: partners at or beyond p_end are skipped.
template <bool kMoment, bool kRanged>
void walk_entries(const int* __restrict list, const int* __restrict row, const int* __restrict col,
                  const double* __restrict force_c, const double* __restrict moment_c,
                  const double* __restrict radius, int a_begin, int a_end, int p_end, double* __restrict force,
                  double* __restrict moment, RowSum& r) {
  for (int a = a_begin; a < a_end; ++a) {
    const int k = list[a], i = row[k], j = col[k];
    if (i != r.current) {
      flush_row<kMoment>(r, radius, force, moment);
      r.current = i, r.force = V::Zero(), r.moment = V::Zero();
    }
    const V f = load3(force_c, a);
    r.force += f;
    if (!kRanged || j < p_end) store3(force, j, load3(force, j) - f);
    if constexpr (kMoment) {
      const V m = load3(moment_c, a);
      r.moment += m;
      if (!kRanged || j < p_end) store3(moment, j, load3(moment, j) + radius[j] * m);
    }
  }
}

template <bool kMoment, bool kRanged>
void add_pair_loads_impl(const int* __restrict row, const int* __restrict col, const ChunkedList& l, int o_begin,
                         int o_end, const std::vector<int>* spills, int n_spills, const double* __restrict force_c,
                         const double* __restrict moment_c, const double* __restrict radius, int p_begin, int p_end,
                         double* __restrict force, double* __restrict moment) {
  const int* __restrict list = l.list;
  for (int t = 0; t < n_spills; ++t)
    for (const int a : spills[t]) {
      const int j = col[list[a]];
      if (j < p_begin || j >= p_end) continue;
      store3(force, j, load3(force, j) - load3(force_c, a));
      if constexpr (kMoment) store3(moment, j, load3(moment, j) + radius[j] * load3(moment_c, a));
    }
  RowSum r;  // a row may straddle two chunks: the running sum carries over
  l.for_runs(o_begin, o_end, [&](int a_begin, int a_end) {
    walk_entries<kMoment, kRanged>(list, row, col, force_c, moment_c, radius, a_begin, a_end, p_end, force, moment, r);
  });
  flush_row<kMoment>(r, radius, force, moment);
}

}  // namespace

void add_pair_loads(const int* row, const int* col, const ChunkedList& l, int o_begin, int o_end,
                    const std::vector<int>* spills, int n_spills, const double* force_c, const double* moment_c,
                    const double* radius, int p_begin, int p_end, int n_particles, double* force, double* moment) {
  auto run = [&](auto with_moment, auto ranged) {
    add_pair_loads_impl<decltype(with_moment)::value, decltype(ranged)::value>(
        row, col, l, o_begin, o_end, spills, n_spills, force_c, moment_c, radius, p_begin, p_end, force, moment);
  };
  const bool ranged = p_end < n_particles;  // the last range owns every partner of its rows
  if (moment) ranged ? run(std::true_type{}, std::true_type{}) : run(std::true_type{}, std::false_type{});
  else ranged ? run(std::false_type{}, std::true_type{}) : run(std::false_type{}, std::false_type{});
}

}  // namespace depostress::contact_loops
