// Half-space point-load kernels (docs/MODEL.md section 9), in the substrate frame: (x, y) in the
// surface relative to the load, z = depth > 0 into the solid, rho = |(x, y, z)|.
//  - Boussinesq (19), normal load Fz (Fz > 0 presses into the solid), rotated to Cartesian with
//    (20)-(21). The 1/r^2 terms are rewritten with (1 - z/rho)/r^2 = 1/(rho (rho + z)) so the
//    axis r = 0 is regular.
//  - Cerruti (22), tangential load Fx; Fy by exchanging x and y.
// Signs are pinned by tests: the traction resultant on every plane z = c balances the load,
// and the fields are divergence-free.
#pragma once

#include "substrate/stress_tensor.h"

#include <numbers>

namespace depostress {

inline Stress boussinesq(double fz, double x, double y, double z, double nu) {
  const double r2 = x * x + y * y;
  const double rho2 = r2 + z * z;
  const double rho = std::sqrt(rho2);
  const double rho3 = rho2 * rho;
  const double rho5 = rho3 * rho2;
  const double c = fz / (2.0 * std::numbers::pi);
  const double a = 1.0 - 2.0 * nu;
  const double rpz = rho + z;
  // sigma_thetatheta and (sigma_rr - sigma_thetatheta)/r^2, both regular on the axis.
  const double s_tt = -c * a * (1.0 / (rho * rpz) - z / rho3);
  const double d = c * (a * (2.0 * rho + z) / (rho3 * rpz * rpz) - 3.0 * z / rho5);
  const double s_rz_over_r = -3.0 * c * z * z / rho5;
  Stress s;
  s.xx = s_tt + d * x * x;
  s.yy = s_tt + d * y * y;
  s.xy = d * x * y;
  s.zz = -3.0 * c * z * z * z / rho5;
  s.zx = s_rz_over_r * x;
  s.yz = s_rz_over_r * y;
  return s;
}

inline Stress cerruti_x(double fx, double x, double y, double z, double nu) {
  const double rho2 = x * x + y * y + z * z;
  const double rho = std::sqrt(rho2);
  const double rho3 = rho2 * rho;
  const double rho5 = rho3 * rho2;
  const double rpz = rho + z;
  const double rpz2 = rpz * rpz;
  const double rpz3 = rpz2 * rpz;
  const double c = fx / (2.0 * std::numbers::pi);
  const double a = 1.0 - 2.0 * nu;
  const double x2 = x * x, y2 = y * y;
  Stress s;
  s.xx = c * (-3.0 * x2 * x / rho5 +
              a * (x / rho3 - 3.0 * x / (rho * rpz2) + x2 * x / (rho3 * rpz2) + 2.0 * x2 * x / (rho2 * rpz3)));
  s.yy = c * (-3.0 * x * y2 / rho5 +
              a * (x / rho3 - x / (rho * rpz2) + x * y2 / (rho3 * rpz2) + 2.0 * x * y2 / (rho2 * rpz3)));
  s.zz = -3.0 * c * x * z * z / rho5;
  s.xy = c * (-3.0 * x2 * y / rho5 + a * (-y / (rho * rpz2) + x2 * y / (rho3 * rpz2) + 2.0 * x2 * y / (rho2 * rpz3)));
  s.yz = -3.0 * c * x * y * z / rho5;
  s.zx = -3.0 * c * x2 * z / rho5;
  return s;
}

inline Stress cerruti_y(double fy, double x, double y, double z, double nu) {
  const Stress t = cerruti_x(fy, y, x, z, nu);  // the same solution with x and y exchanged
  return {t.yy, t.xx, t.zz, t.xy, t.zx, t.yz};
}

// Full point load (Fx, Fy, Fz) at the origin evaluated at (x, y, z): the three solutions above
// fused so that rho, 1/rho^k and 1/(rho + z)^k are computed once (one sqrt, two divisions).
// Scalar in, scalar sums out (no Eigen temporaries, no branches), so a loop over loads
// vectorizes under `omp simd` (superposition.cpp). tests/unit/test_point_kernels.cpp checks it
// against the sum of the separate kernels.
inline void add_point_load(double fx, double fy, double fz, double x, double y, double z, double nu, double& sxx,
                           double& syy, double& szz, double& sxy, double& syz, double& szx) {
  const double rho2 = x * x + y * y + z * z;
  const double rho = std::sqrt(rho2);
  const double i_rho = 1.0 / rho, i_rho2 = i_rho * i_rho, i_rho3 = i_rho2 * i_rho;
  const double p5 = 3.0 * i_rho3 * i_rho2;  // 3/rho^5
  const double i_s = 1.0 / (rho + z), i_s2 = i_s * i_s;
  const double b = i_rho * i_s2;                                // 1/(rho (rho+z)^2)
  const double cd = i_rho3 * i_s2 + 2.0 * i_rho2 * i_s2 * i_s;  // 1/(rho^3 (rho+z)^2) + 2/(rho^2 (rho+z)^3)
  constexpr double c = 1.0 / (2.0 * std::numbers::pi);
  const double a = 1.0 - 2.0 * nu;
  // Boussinesq (Fz).
  const double kz = c * fz;
  const double s_tt = -kz * a * (i_rho * i_s - z * i_rho3);
  const double d = kz * (a * (2.0 * rho + z) * i_rho3 * i_s2 - p5 * z);
  const double shear = -kz * p5 * z * z;
  // Cerruti along x (u = x, v = y) and along y (u = y, v = x).
  const double kx = c * fx, ky = c * fy;
  const double x2 = x * x, y2 = y * y;
  sxx += s_tt + d * x2 + kx * (-p5 * x2 * x + a * (x * i_rho3 - 3.0 * x * b + x2 * x * cd)) +
         ky * (-p5 * y * x2 + a * (y * i_rho3 - y * b + y * x2 * cd));
  syy += s_tt + d * y2 + kx * (-p5 * x * y2 + a * (x * i_rho3 - x * b + x * y2 * cd)) +
         ky * (-p5 * y2 * y + a * (y * i_rho3 - 3.0 * y * b + y2 * y * cd));
  sxy += d * x * y + kx * (-p5 * x2 * y + a * (-y * b + x2 * y * cd)) + ky * (-p5 * y2 * x + a * (-x * b + y2 * x * cd));
  szz += shear * z - (kx * x + ky * y) * p5 * z * z;
  szx += shear * x - (kx * x2 + ky * x * y) * p5 * z;
  syz += shear * y - (kx * x * y + ky * y2) * p5 * z;
}

// Boussinesq alone (add_point_load with fx = fy = 0, about half its work): the superposition of
// normal-only loads (output.load_components = "normal") runs this.
inline void add_normal_point_load(double fz, double x, double y, double z, double nu, double& sxx, double& syy,
                                  double& szz, double& sxy, double& syz, double& szx) {
  const double rho2 = x * x + y * y + z * z;
  const double rho = std::sqrt(rho2);
  const double i_rho = 1.0 / rho, i_rho2 = i_rho * i_rho, i_rho3 = i_rho2 * i_rho;
  const double p5 = 3.0 * i_rho3 * i_rho2;
  const double i_s = 1.0 / (rho + z), i_s2 = i_s * i_s;
  constexpr double c = 1.0 / (2.0 * std::numbers::pi);
  const double a = 1.0 - 2.0 * nu;
  const double kz = c * fz;
  const double s_tt = -kz * a * (i_rho * i_s - z * i_rho3);
  const double d = kz * (a * (2.0 * rho + z) * i_rho3 * i_s2 - p5 * z);
  const double shear = -kz * p5 * z * z;
  sxx += s_tt + d * x * x;
  syy += s_tt + d * y * y;
  sxy += d * x * y;
  szz += shear * z;
  szx += shear * x;
  syz += shear * y;
}

inline Stress point_load(const Vec3& f, double x, double y, double z, double nu) {
  Stress s;
  add_point_load(f.x(), f.y(), f.z(), x, y, z, nu, s.xx, s.yy, s.zz, s.xy, s.yz, s.zx);
  return s;
}

}  // namespace depostress
