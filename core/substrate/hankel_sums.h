// The Hankel-integral machinery shared by the layer and stack kernels (layer_kernels.cpp,
// stack_kernels.cpp): Bessel functions J0..J3, a Gauss-Legendre rule per node count, the 13
// Hankel sums of one load at one point and their assembly into a stress (docs/layer_model.md,
// "Points: Hankel integrals"), and the 4-point Lagrange stencil of the tabulated corrections.
// Internal to core/substrate.
#pragma once

#include "common/gauss_legendre.h"
#include "common/lagrange.h"
#include "substrate/layer_kernels.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <utility>
#include <vector>

namespace depostress::hankel {

// J0..J3(x): glibc's j0, j1; J2, J3 by upward recurrence for x >= 3 (stable for n < x), by
// their power series below.
// J0 and J1 at x >= 25 by Hankel's asymptotic expansion (Abramowitz & Stegun 9.2.5, 9.2.9-10) with
// one sincos for both (the tables' builds evaluate ~10^6-10^7 of them; libm's j0 and j1 take a
// sincos each): J_nu = sqrt(2 / (pi x)) (P cos chi - Q sin chi), chi = x - (nu / 2 + 1/4) pi,
// the series' terms a_k / x^k = a_{k-1} / x^{k-1} (4 nu^2 - (2k - 1)^2) / (8 k x), summed until
// they fall below 1e-17 (20 terms at x = 25, 6 at x = 1000). cos chi0 = (cos x + sin x) / sqrt 2,
// sin chi0 = (sin x - cos x) / sqrt 2: no subtraction of pi/4 from a large x.
inline void bessel_01_asymptotic(double x, double& j0, double& j1) {
  double p0 = 1.0, q0 = 0.0, p1 = 1.0, q1 = 0.0;
  double t0 = 1.0, t1 = 1.0;  // a_k(nu) / x^k for nu = 0, 1
  const double inv8x = 1.0 / (8.0 * x);
  for (int k = 1; k < 40; ++k) {
    const double odd = (2.0 * k - 1.0) * (2.0 * k - 1.0);
    t0 *= (0.0 - odd) * inv8x / k;
    t1 *= (4.0 - odd) * inv8x / k;
    // k odd: Q gets (-1)^((k-1)/2) a_k / x^k; k even: P gets (-1)^(k/2) a_k / x^k.
    const double sign = ((k / 2) % 2 == 0) ? 1.0 : -1.0;
    if (k % 2) q0 += sign * t0, q1 += sign * t1;
    else p0 += sign * t0, p1 += sign * t1;
    if (std::abs(t0) < 1e-17 && std::abs(t1) < 1e-17) break;
  }
  double sx, cx;
  ::sincos(x, &sx, &cx);
  const double c0 = (cx + sx) * std::numbers::sqrt2 * 0.5, s0 = (sx - cx) * std::numbers::sqrt2 * 0.5;
  const double amp = std::sqrt(2.0 / (std::numbers::pi * x));
  j0 = amp * (p0 * c0 - q0 * s0);
  j1 = amp * (p1 * s0 + q1 * c0);  // chi1 = chi0 - pi/2
}

inline void bessel_0123(double x, double j[4]) {
  if (x >= 25.0) {
    bessel_01_asymptotic(x, j[0], j[1]);
  } else {
    j[0] = ::j0(x);
    j[1] = ::j1(x);
  }
  if (x >= 3.0) {
    j[2] = 2.0 * j[1] / x - j[0];
    j[3] = 4.0 * j[2] / x - j[1];
    return;
  }
  const double h = 0.5 * x, q = -h * h;
  double t2 = h * h / 2.0, t3 = t2 * h / 3.0, s2 = t2, s3 = t3;
  for (int m = 1; m < 30; ++m) {
    t2 *= q / (m * (m + 2.0));
    t3 *= q / (m * (m + 3.0));
    s2 += t2, s3 += t3;
    if (std::abs(t2) < 1e-18 * std::abs(s2) && std::abs(t3) < 1e-18 * std::abs(s3)) break;
  }
  j[2] = s2, j[3] = s3;
}

// The Hankel integrals of one load at one point (see the header and docs/layer_model.md):
// normal I0, I2, It, Iz; tangential (Fx) K1xx, K3xx, K1yy, K3yy, K1xy, K3xy, L0, L2, Kzz.
struct HankelSums {
  double I0 = 0, I2 = 0, It = 0, Iz = 0;
  double K1xx = 0, K3xx = 0, K1yy = 0, K3yy = 0, K1xy = 0, K3xy = 0, L0 = 0, L2 = 0, Kzz = 0;
  void add(const LayerRadial& d, double w, const double j[4]) {
    I0 += w * 0.5 * (d.nxi + d.neta) * j[0];
    I2 += w * 0.5 * (d.nxi - d.neta) * j[2];
    It += w * d.nt * j[1];
    Iz += w * d.nzz * j[0];
    K1xx += w * 0.25 * (3.0 * d.txi + d.teta + 2.0 * d.hs) * j[1];
    K3xx += w * 0.25 * (d.txi - d.teta - 2.0 * d.hs) * j[3];
    K1yy += w * 0.25 * (d.txi + 3.0 * d.teta - 2.0 * d.hs) * j[1];
    K3yy += w * 0.25 * (d.teta - d.txi + 2.0 * d.hs) * j[3];
    K1xy += w * (0.25 * (d.txi - d.teta) + 0.5 * d.hs) * j[1];
    K3xy += w * (0.25 * (d.txi - d.teta) - 0.5 * d.hs) * j[3];
    L0 += w * 0.5 * (d.tt + d.ht) * j[0];
    L2 += w * 0.5 * (d.ht - d.tt) * j[2];
    Kzz += w * d.tzz * j[1];
  }
  Stress stress(const Vec3& f, double x, double y) const {
    const double r = std::hypot(x, y);
    const double c = r > 0.0 ? x / r : 1.0, s = r > 0.0 ? y / r : 0.0;
    const double c2t = c * c - s * s, s2t = 2.0 * c * s;
    const double c3t = c * (4.0 * c * c - 3.0), s3t = s * (3.0 - 4.0 * s * s);
    Stress out;
    // Normal.
    out.xx = f.z() * (I0 - I2 * c2t);
    out.yy = f.z() * (I0 + I2 * c2t);
    out.xy = -f.z() * I2 * s2t;
    out.zx = -f.z() * It * c;
    out.yz = -f.z() * It * s;
    out.zz = f.z() * Iz;
    // Fx.
    out.xx += f.x() * (-K1xx * c + K3xx * c3t);
    out.yy += f.x() * (-K1yy * c + K3yy * c3t);
    out.xy += f.x() * (-K1xy * s + K3xy * s3t);
    out.zx += f.x() * (-L0 - L2 * c2t);
    out.yz += f.x() * (-L2 * s2t);
    out.zz += f.x() * (-Kzz * c);
    // Fy: the Fx field at the mirrored point (y, x) with x and y exchanged; at the mirrored
    // point cos -> s, sin -> c, cos 2 -> -cos 2, sin 2 -> sin 2, cos 3 -> -sin 3, sin 3 -> -cos 3.
    out.yy += f.y() * (-K1xx * s - K3xx * s3t);
    out.xx += f.y() * (-K1yy * s - K3yy * s3t);
    out.xy += f.y() * (-K1xy * c - K3xy * c3t);
    out.yz += f.y() * (-L0 + L2 * c2t);
    out.zx += f.y() * (-L2 * s2t);
    out.zz += f.y() * (-Kzz * s);
    return out;
  }
};

inline LayerRadial difference(const LayerRadial& a, const LayerRadial& b) {
  LayerRadial d;
  d.nxi = a.nxi - b.nxi, d.neta = a.neta - b.neta, d.nzz = a.nzz - b.nzz, d.nt = a.nt - b.nt;
  d.txi = a.txi - b.txi, d.teta = a.teta - b.teta, d.tzz = a.tzz - b.tzz, d.tt = a.tt - b.tt;
  d.hs = a.hs - b.hs, d.ht = a.ht - b.ht;
  return d;
}

// int_0^kmax over panels of width dk, n Gauss-Legendre nodes each, of kappa P(kappa a) R(kappa)
// J_n(kappa r) / (2 pi), R = radial(kappa).
template <class Radial>
HankelSums integrate(double r, double a, PatchProfile profile, double kmax, double dk, int n, Radial radial) {
  const QuadratureRule& gl = gauss_legendre_rule(n);
  HankelSums h;
  const int panels = std::max(1, static_cast<int>(std::ceil(kmax / dk)));
  const double width = kmax / panels;
  double j[4];
  for (int p = 0; p < panels; ++p) {
    const double k0 = p * width;
    for (int i = 0; i < n; ++i) {
      const double k = k0 + 0.5 * width * (1.0 + gl.x[i]);
      const double w = 0.5 * width * gl.w[i] * k * profile_spectrum(k, a, profile) / (2.0 * std::numbers::pi);
      bessel_0123(k * r, j);
      h.add(radial(k), w, j);
    }
  }
  return h;
}

// Bessel order of each of the 13 Hankel sums, in HankelSums' order (I0, I2, It, Iz, K1xx, K3xx,
// K1yy, K3yy, K1xy, K3xy, L0, L2, Kzz), and their radial-function combinations (HankelSums::add).
constexpr int kSumOrder[13] = {0, 2, 1, 0, 1, 3, 1, 3, 1, 3, 0, 2, 1};
inline void sum_weights(const LayerRadial& d, double out[13]) {
  out[0] = 0.5 * (d.nxi + d.neta), out[1] = 0.5 * (d.nxi - d.neta), out[2] = d.nt, out[3] = d.nzz;
  out[4] = 0.25 * (3.0 * d.txi + d.teta + 2.0 * d.hs), out[5] = 0.25 * (d.txi - d.teta - 2.0 * d.hs);
  out[6] = 0.25 * (d.txi + 3.0 * d.teta - 2.0 * d.hs), out[7] = 0.25 * (d.teta - d.txi + 2.0 * d.hs);
  out[8] = 0.25 * (d.txi - d.teta) + 0.5 * d.hs, out[9] = 0.25 * (d.txi - d.teta) - 0.5 * d.hs;
  out[10] = 0.5 * (d.tt + d.ht), out[11] = 0.5 * (d.ht - d.tt), out[12] = d.tzz;
}
inline HankelSums sums_of(const double v[13], int ns) {
  HankelSums h;
  h.I0 = v[0], h.I2 = v[1], h.It = v[2], h.Iz = v[3];
  if (ns == 13)
    h.K1xx = v[4], h.K3xx = v[5], h.K1yy = v[6], h.K3yy = v[7], h.K1xy = v[8], h.K3xy = v[9], h.L0 = v[10],
    h.L2 = v[11], h.Kzz = v[12];
  return h;
}
// First node of the 4-point stencil around u (in nodes) on n nodes, and the weights.
inline int stencil(double u, int n, double w[4]) {
  const int i0 = std::clamp(static_cast<int>(std::floor(u)) - 1, 0, n - 4);
  lagrange4(u - i0, w);
  return i0;
}

}  // namespace depostress::hankel
