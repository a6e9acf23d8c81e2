// Thermal softening (35)-(37): K_p,i = max(K_p0 exp(-a (theta_i/theta* - 1)), K_p,lim),
// pair value K_p,ij = (K_p,i + K_p,j)/2. Without softening K_p,i = K_p0 ([choice], docs/MODEL.md).
#pragma once

#include <algorithm>
#include <cmath>

namespace depostress {

inline double softened_stiffness(double kp0, double a, double theta, double theta_star, double kp_lim) {
  return std::max(kp0 * std::exp(-a * (theta / theta_star - 1.0)), kp_lim);
}

inline double pair_stiffness(double k_i, double k_j) { return 0.5 * (k_i + k_j); }

}  // namespace depostress
