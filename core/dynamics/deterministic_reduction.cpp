#include "dynamics/deterministic_reduction.h"

#include "common/lane_vec3.h"
#include "common/parallel.h"

#include <algorithm>
#include <type_traits>

#include <omp.h>

namespace depostress {

namespace {

using V = LaneVec3;  // plain doubles, as in the contact loops (common/lane_vec3.h)
inline V load3(const double* a, int i) { return V(a[3 * i], a[3 * i + 1], a[3 * i + 2]); }
inline void store3(double* a, int k, const V& v) { a[3 * k] = v.x(), a[3 * k + 1] = v.y(), a[3 * k + 2] = v.z(); }

// The particle range [cut(q), cut(q + 1)) of thread q of nt: about equal weight (listed entries +
// 1/4 per particle) per thread.
int cut(const DeterministicReduction::PairEntries& e, int n_listed, int n, int q, int nt) {
  if (q == 0 || q == nt) return q == 0 ? 0 : n;
  const double target = (n_listed + 0.25 * n) * q / nt;
  int lo = 0, hi = n;
  while (lo < hi) {
    const int mid = lo + (hi - lo) / 2;
    if (e.list.first_of_row(e.row, mid) + 0.25 * mid < target) lo = mid + 1;
    else hi = mid;
  }
  return lo;
}

void collect_spills(const int* __restrict col, const ChunkedList& l, int o_begin, int o_end, int p_end,
                    std::vector<int>& out) {
  l.for_runs(o_begin, o_end, [&](int a_begin, int a_end) {
    for (int a = a_begin; a < a_end; ++a)
      if (col[l.list[a]] >= p_end) out.push_back(a);
  });
}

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

// Steps 2 and 3 of the order (see the header) for particles [p_begin, p_end), whose rows hold the
// entries with ordinals [o_begin, o_end); spills[0..n_spills) are the earlier threads' hand-overs.
template <bool kMoment, bool kRanged>
void add_pair_loads(const int* __restrict row, const int* __restrict col, const ChunkedList& l, int o_begin,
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

void DeterministicReduction::add_body(const BodyEntries& body, double* force, double* moment) {
  for (int m = 0; m < body.n; ++m) {
    const int i = body.particle[m];
    store3(force, i, load3(force, i) + load3(body.force, m));
    if (moment) store3(moment, i, load3(moment, i) + load3(body.moment, m));
  }
}

void DeterministicReduction::add_rows(const int* list, const int* row, const int* col, const double* force_c,
                                      const double* moment_c, const double* radius, int a_begin, int a_end,
                                      double* force, double* moment) {
  RowSum r;
  if (moment) {
    walk_entries<true, false>(list, row, col, force_c, moment_c, radius, a_begin, a_end, 0, force, moment, r);
    flush_row<true>(r, radius, force, moment);
  } else {
    walk_entries<false, false>(list, row, col, force_c, moment_c, radius, a_begin, a_end, 0, force, moment, r);
    flush_row<false>(r, radius, force, moment);
  }
}

void DeterministicReduction::add(const BodyEntries& body, const PairEntries& pairs, const double* radius,
                                 int n_particles, double* force, double* moment) {
  const int n = n_particles;
  spills_.resize(static_cast<std::size_t>(std::max(1, omp_get_max_threads())));
  in_parallel(n, [&](int t, int nt) {
    const ChunkedList& l = pairs.list;
    const int n_listed = l.size();
    const int begin = cut(pairs, n_listed, n, t, nt), end = cut(pairs, n_listed, n, t + 1, nt);
    const int o_begin = l.first_of_row(pairs.row, begin), o_end = l.first_of_row(pairs.row, end);
    for (int m = 0; m < body.n; ++m) {  // 1.
      const int i = body.particle[m];
      if (i < begin || i >= end) continue;
      store3(force, i, load3(force, i) + load3(body.force, m));
      if (moment) store3(moment, i, load3(moment, i) + load3(body.moment, m));
    }
    spills_[t].clear();
    if (t + 1 < nt) collect_spills(pairs.col, l, o_begin, o_end, end, spills_[t]);
    if (nt > 1) {
#pragma omp barrier
    }
    auto run = [&](auto with_moment, auto ranged) {  // 2. and 3.
      add_pair_loads<decltype(with_moment)::value, decltype(ranged)::value>(
          pairs.row, pairs.col, l, o_begin, o_end, spills_.data(), t, pairs.force, pairs.moment, radius, begin, end,
          force, moment);
    };
    const bool ranged = end < n;  // the last range owns every partner of its rows
    if (moment) ranged ? run(std::true_type{}, std::true_type{}) : run(std::true_type{}, std::false_type{});
    else ranged ? run(std::false_type{}, std::true_type{}) : run(std::false_type{}, std::false_type{});
    return 0;
  });
}

}  // namespace depostress
