// Closed forms on the load axis for distributed normal loads on a half-space (Johnson, Contact
// Mechanics, 1985, section 3.4 and eq. 3.48), substrate frame (depth z > 0, compression < 0).
// They pin the patch kernels and the FEM reference.
#pragma once

#include <cmath>

namespace depostress {

struct AxisStress {
  double radial;    // sigma_r = sigma_theta [Pa]
  double vertical;  // sigma_z [Pa]
};

// Uniform pressure p over a disc of radius a.
inline AxisStress uniform_disc_on_axis(double p, double a, double z, double nu) {
  const double s = std::sqrt(a * a + z * z);
  const double q = z * z * z / (s * s * s);
  return {-0.5 * p * ((1.0 + 2.0 * nu) - 2.0 * (1.0 + nu) * z / s + q), -p * (1.0 - q)};
}

// Hertz pressure p0 sqrt(1 - r^2/a^2) (total force 2/3 pi a^2 p0).
inline AxisStress hertz_on_axis(double p0, double a, double z, double nu) {
  const double zeta = z / a;
  const double radial = -p0 * ((1.0 + nu) * (1.0 - zeta * std::atan(1.0 / zeta)) - 0.5 / (1.0 + zeta * zeta));
  return {radial, -p0 / (1.0 + zeta * zeta)};
}

}  // namespace depostress
