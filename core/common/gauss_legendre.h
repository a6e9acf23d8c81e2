// Gauss-Legendre nodes and weights on [a, b] (Newton on P_n), the one rule of the code: the patch
// kernels, the Hankel quadratures of the layer and stack kernels (gauss_legendre_rule, cached)
// and the tests' reference quadratures.
#pragma once

#include <cmath>
#include <map>
#include <numbers>
#include <vector>

namespace depostress {

struct QuadratureRule {
  std::vector<double> x, w;
};

inline QuadratureRule gauss_legendre(int n, double a = -1.0, double b = 1.0) {
  QuadratureRule r{std::vector<double>(n), std::vector<double>(n)};
  for (int i = 0; i < n; ++i) {
    double z = std::cos(std::numbers::pi * (i + 0.75) / (n + 0.5)), dp = 0.0;
    for (int it = 0; it < 100; ++it) {
      double p1 = 1.0, p2 = 0.0;
      for (int j = 0; j < n; ++j) {
        const double p3 = p2;
        p2 = p1;
        p1 = ((2.0 * j + 1.0) * z * p2 - j * p3) / (j + 1);
      }
      dp = n * (z * p1 - p2) / (z * z - 1.0);
      const double step = p1 / dp;
      z -= step;
      if (std::abs(step) < 1e-16) break;
    }
    r.x[i] = 0.5 * (a + b) - 0.5 * (b - a) * z;
    r.w[i] = (b - a) / ((1.0 - z * z) * dp * dp);
  }
  return r;
}

// The n-point rule on [-1, 1], computed once per thread and kept (references stay valid).
inline const QuadratureRule& gauss_legendre_rule(int n) {
  static thread_local std::map<int, QuadratureRule> cache;
  auto it = cache.find(n);
  if (it == cache.end()) it = cache.emplace(n, gauss_legendre(n)).first;
  return it->second;
}

}  // namespace depostress
