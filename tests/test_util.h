// Shared helpers for the test suites: small scenes from TOML text, quadrature.
#pragma once

#include "scene/scene_parser.h"

#include <cmath>
#include <string>
#include <vector>

namespace depostress::testing {

// A scene with one RSA source of `count` particles (positions are usually overwritten by the
// test) plus `extra` TOML appended; everything else at its default.
inline Scene small_scene(int count, const std::string& extra = "", const std::vector<std::string>& sets = {}) {
  std::string text = "[[sources]]\ncount = " + std::to_string(count) +
                     "\ncylinder_radius = 2.0\nz_min = 1.0\nz_max = 3.0\n" + extra;
  return parse_scene(text, "test.toml", sets);
}

// Gauss-Legendre nodes and weights on [a, b] (Newton on P_n; n up to a few hundred).
inline void gauss_legendre(int n, double a, double b, std::vector<double>& x, std::vector<double>& w) {
  x.resize(n), w.resize(n);
  for (int i = 0; i < n; ++i) {
    double z = std::cos(M_PI * (i + 0.75) / (n + 0.5)), pp = 0.0;
    for (int it = 0; it < 100; ++it) {
      double p1 = 1.0, p2 = 0.0;
      for (int j = 0; j < n; ++j) {
        const double p3 = p2;
        p2 = p1;
        p1 = ((2.0 * j + 1.0) * z * p2 - j * p3) / (j + 1);
      }
      pp = n * (z * p1 - p2) / (z * z - 1.0);
      const double dz = p1 / pp;
      z -= dz;
      if (std::abs(dz) < 1e-15) break;
    }
    x[i] = 0.5 * (a + b) - 0.5 * (b - a) * z;
    w[i] = (b - a) / ((1.0 - z * z) * pp * pp);
  }
}

}  // namespace depostress::testing
