// When to fork OpenMP threads. On the 2-vCPU reference machine the paper's 2000-particle DEM runs
// 3.7 s serially and 5.0 s with its ~10 loops per force evaluation forced onto two threads
// (verification/benchmarks/RESULTS.md), so loops over fewer items than the threshold run
// serially; results are identical either way (every loop is
// written so each item is computed by exactly one iteration, and sums are serial).
#pragma once

#include <omp.h>

#include <algorithm>

namespace depostress {

// Items (particles, points) below which loops stay serial. Tests lower it to exercise threads.
inline long& parallel_threshold() {
  static long threshold = 20000;
  return threshold;
}

// Runs body(thread, n_threads) -> int once on every thread of one parallel region, or once as
// (0, 1) on the calling thread below the threshold (no OpenMP runtime at all). The body may hold
// `#pragma omp barrier`s under `if (n_threads > 1)` (so none runs when called serially, even
// inside some other region). The ints come back summed.
template <class Body>
int in_parallel(long n, const Body& body) {
  if (n < parallel_threshold()) return body(0, 1);
  int total = 0;
#pragma omp parallel reduction(+ : total)
  total += body(omp_get_thread_num(), omp_get_num_threads());
  return total;
}

// Splits [0, n) into one contiguous chunk per thread and runs body(begin, end) -> int on each
// (one plain call below the threshold). Loops written so each item is computed by one iteration
// give the same numbers for any split; the ints come back summed.
template <class Body>
int for_chunks(long n, const Body& body) {
  return in_parallel(n, [&](int t, int nt) {
    return body(static_cast<int>(n * t / nt), static_cast<int>(n * (t + 1) / nt));
  });
}

// Items per block of the blocked passes: a block's scratch and outputs stay in L1 (256 Vec3 are
// 6 KiB), so passes over one block after another reach memory once instead of once each.
constexpr int kBlock = 256;
inline long n_blocks(long n) { return (n + kBlock - 1) / kBlock; }

// Runs body(block, begin, end) -> int on the blocks [b kBlock, min(n, (b + 1) kBlock)) of [0, n),
// each thread a contiguous run of whole blocks (serial below the threshold). Per-block results
// are independent of the thread count, so sums taken over blocks in order are too.
template <class Body>
int for_blocks(long n, const Body& body) {
  const long nb = n_blocks(n);
  return in_parallel(n, [&](int t, int nt) {
    int total = 0;
    for (long b = nb * t / nt; b < nb * (t + 1) / nt; ++b)
      total += body(static_cast<int>(b), static_cast<int>(b * kBlock), static_cast<int>(std::min(n, (b + 1) * kBlock)));
    return total;
  });
}

// Sum of a[0..n) in a fixed order independent of the ISA and the thread count (eight interleaved
// partial sums, then a fixed tree): vectorizes, and every decision taken from it is reproducible.
double fixed_order_sum(const double* a, long n);

}  // namespace depostress
