// Lagrange interpolation weights, the one place for them: the general n-node rule (the layer
// correction grids' spreading and interpolation) and its four-node case written out for the hot
// loops (FFT planes' load spreading on nodes -1..2, the radial tables' look-ups on nodes 0..3).
#pragma once

namespace depostress {

// Weights of the n nodes first, first + 1, ..., first + n - 1 at position t (in node units).
inline void lagrange_weights(int n, int first, double t, double* w) {
  for (int a = 0; a < n; ++a) {
    double v = 1.0;
    for (int b = 0; b < n; ++b)
      if (b != a) v *= (t - (first + b)) / static_cast<double>(a - b);
    w[a] = v;
  }
}

// Four nodes 0, 1, 2, 3 at t in [0, 3] (= lagrange_weights(4, 0, t, w)).
inline void lagrange4(double t, double w[4]) {
  const double a = t, b = t - 1.0, c = t - 2.0, d = t - 3.0;
  w[0] = -b * c * d / 6.0, w[1] = a * c * d / 2.0, w[2] = -a * b * d / 2.0, w[3] = a * b * c / 6.0;
}

// Cubic on the nodes -1, 0, 1, 2 for t in [0, 1) past node 0 (= lagrange_weights(4, -1, t, w)).
inline void cubic_lagrange_weights(double t, double w[4]) {
  w[0] = -t * (t - 1.0) * (t - 2.0) / 6.0;
  w[1] = (t + 1.0) * (t - 1.0) * (t - 2.0) / 2.0;
  w[2] = -(t + 1.0) * t * (t - 2.0) / 2.0;
  w[3] = (t + 1.0) * t * (t - 1.0) / 6.0;
}

}  // namespace depostress
