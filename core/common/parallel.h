// When to fork OpenMP threads. On the 2-vCPU reference machine the paper's 2000-particle DEM runs
// 3.7 s serially and 5.0 s with its ~10 loops per force evaluation forced onto two threads
// (verification/benchmarks/RESULTS.md), so loops over fewer items than the threshold run
// serially; results are identical either way (every loop is
// written so each item is computed by exactly one iteration, and sums are serial).
#pragma once

namespace depostress {

// Items (particles, points) below which loops stay serial. Tests lower it to exercise threads.
inline long& parallel_threshold() {
  static long threshold = 20000;
  return threshold;
}

}  // namespace depostress
