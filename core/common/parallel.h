// When to fork OpenMP threads. On the 2-vCPU reference machine the paper's 2000-particle DEM runs
// 3.7 s serially and 5.0 s with its ~10 loops per force evaluation forced onto two threads
// (verification/benchmarks/RESULTS.md), so loops over fewer items than the threshold run
// serially; results are identical either way (every loop is
// written so each item is computed by exactly one iteration, and sums are serial).
#pragma once

#include <omp.h>

namespace depostress {

// Items (particles, points) below which loops stay serial. Tests lower it to exercise threads.
inline long& parallel_threshold() {
  static long threshold = 20000;
  return threshold;
}

// Splits [0, n) into one contiguous chunk per thread and runs body(begin, end) -> int on each;
// below the threshold it is one plain call (no OpenMP runtime at all). Loops written so each item
// is computed by one iteration give the same numbers for any split; the ints come back summed.
template <class Body>
int for_chunks(long n, const Body& body) {
  if (n < parallel_threshold()) return body(0, static_cast<int>(n));
  int total = 0;
#pragma omp parallel reduction(+ : total)
  {
    const long nt = omp_get_num_threads(), t = omp_get_thread_num();
    total += body(static_cast<int>(n * t / nt), static_cast<int>(n * (t + 1) / nt));
  }
  return total;
}

// As for_chunks, with body(chunk, begin, end) told its chunk's number (chunks are numbered in
// the order of their ranges); `n_chunks` receives how many there were.
template <class Body>
int for_numbered_chunks(long n, int& n_chunks, const Body& body) {
  if (n < parallel_threshold()) {
    n_chunks = 1;
    return body(0, 0, static_cast<int>(n));
  }
  int total = 0, used = 1;
#pragma omp parallel reduction(+ : total)
  {
    const long nt = omp_get_num_threads(), t = omp_get_thread_num();
    if (t == 0) used = static_cast<int>(nt);
    total += body(static_cast<int>(t), static_cast<int>(n * t / nt), static_cast<int>(n * (t + 1) / nt));
  }
  n_chunks = used;
  return total;
}

// Sum of a[0..n) in a fixed order independent of the ISA and the thread count (eight interleaved
// partial sums, then a fixed tree): vectorizes, and every decision taken from it is reproducible.
double fixed_order_sum(const double* a, long n);

}  // namespace depostress
