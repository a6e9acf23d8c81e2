// The kernel benchmarks' clock: the minimum wall time of 3 repetitions of f (the machine is
// shared, so the minimum is the least disturbed figure).
#pragma once

#include <algorithm>
#include <chrono>
#include <functional>

namespace depostress::bench {

inline double min_seconds_of_3(const std::function<void()>& f) {
  double best = 1e300;
  for (int r = 0; r < 3; ++r) {
    const auto t0 = std::chrono::steady_clock::now();
    f();
    best = std::min(best, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  }
  return best;
}

}  // namespace depostress::bench
