// When to fork OpenMP threads. A parallel region costs ~2 us on one core and ~18 us with two
// threads on the 2-vCPU reference machine (verification/benchmarks/RESULTS.md), so loops over
// fewer items than the threshold run serially; results are identical either way (every loop is
// written so each item is computed by exactly one iteration, and sums are serial).
#pragma once

namespace depostress {

// Items (particles, points) below which loops stay serial. Tests lower it to exercise threads.
inline long& parallel_threshold() {
  static long threshold = 20000;
  return threshold;
}

}  // namespace depostress
