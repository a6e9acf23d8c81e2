// Portable, seedable random numbers: the same seed gives the same stream on every platform
// (std::uniform_real_distribution is implementation-defined, so we do the mapping ourselves).
#pragma once

#include <cmath>
#include <cstdint>
#include <numbers>
#include <random>
#include <sstream>
#include <string>

namespace depostress {

class Random {
 public:
  explicit Random(std::uint64_t seed) : engine_(seed) {}
  // Uniform in [0, 1) with 53 random bits.
  double uniform() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }
  double uniform(double a, double b) { return a + (b - a) * uniform(); }
  // Standard normal by Box-Muller (one value per call; simple and reproducible).
  double normal() {
    const double u1 = 1.0 - uniform();  // (0, 1]
    const double u2 = uniform();
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
  }

  // The engine's full state as text (the standard's exact, portable form), for checkpoints.
  std::string state() const {
    std::ostringstream s;
    s << engine_;
    return s.str();
  }
  bool restore(const std::string& state) {
    std::istringstream s(state);
    s >> engine_;
    return !s.fail();
  }

 private:
  std::mt19937_64 engine_;
};

}  // namespace depostress
