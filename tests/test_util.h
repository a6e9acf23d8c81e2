// Shared helpers for the test suites: small scenes from TOML text, quadrature.
#pragma once

#include "common/gauss_legendre.h"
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

// Gauss-Legendre nodes and weights on [a, b] (the library's rule).
inline void gauss_legendre(int n, double a, double b, std::vector<double>& x, std::vector<double>& w) {
  const QuadratureRule r = depostress::gauss_legendre(n, a, b);
  x = r.x, w = r.w;
}

}  // namespace depostress::testing
