// Shared by the plane tests (FFT planes of the half-space, the layer and the stacks): a plane's
// nodes as points, component maxima, and the difference of two stress fields relative to the
// reference's peak.
#pragma once

#include "substrate/fft_plane.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace depostress::testing {

// The plane's nodes (x, y, depth), x fastest (FftPlane's order).
inline std::vector<Vec3> plane_nodes(const PlaneGrid& g) {
  std::vector<Vec3> p;
  for (int j = 0; j < g.ny; ++j)
    for (int i = 0; i < g.nx; ++i) p.emplace_back(g.x0 + i * g.hx, g.y0 + j * g.hy, g.depth);
  return p;
}

// Largest component of one stress, and of the difference of two.
inline double max_abs(const Stress& s) {
  double m = 0.0;
  for (int c = 0; c < 6; ++c) m = std::max(m, std::abs(s.data()[c]));
  return m;
}
inline double max_abs_difference(const Stress& a, const Stress& b) {
  double m = 0.0;
  for (int c = 0; c < 6; ++c) m = std::max(m, std::abs(a.data()[c] - b.data()[c]));
  return m;
}

// Largest component difference over the nodes relative to the largest component of the reference b.
inline double relative_difference(const std::vector<Stress>& a, const std::vector<Stress>& b) {
  double diff = 0.0, scale = 0.0;
  for (std::size_t k = 0; k < a.size(); ++k)
    for (int c = 0; c < 6; ++c)
      diff = std::max(diff, std::abs(a[k].data()[c] - b[k].data()[c])), scale = std::max(scale, std::abs(b[k].data()[c]));
  return diff / scale;
}

}  // namespace depostress::testing
