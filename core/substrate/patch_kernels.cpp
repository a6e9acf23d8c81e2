#include "substrate/patch_kernels.h"

#include "common/gauss_legendre.h"
#include "common/parallel.h"
#include "substrate/point_kernels.h"

#include <array>
#include <cmath>
#include <numbers>

namespace depostress {

namespace {

using Rule = QuadratureRule;
Rule gauss(int n) { return gauss_legendre(n); }
const Rule& gauss4() {
  static const Rule r = gauss(4);
  return r;
}
const Rule& gauss8() {
  static const Rule r = gauss(8);
  return r;
}
const Rule& gauss16() {
  static const Rule r = gauss(16);
  return r;
}

struct Integrand {
  Vec3 f;
  double a, x, y, z, nu;
  PatchProfile profile;
  // w dA in (theta, phi) with r' = a sin(theta): uniform (1/pi) sin cos, Hertz (3/(2 pi)) sin cos^2.
  Stress operator()(double theta, double phi) const {
    const double s = std::sin(theta), c = std::cos(theta);
    const double weight = profile == PatchProfile::Hertz ? 1.5 / std::numbers::pi * s * c * c : s * c / std::numbers::pi;
    const double r = a * s;
    return point_load(f, x - r * std::cos(phi), y - r * std::sin(phi), z, nu) * weight;
  }
};

Stress tensor_rule(const Integrand& g, double t0, double t1, double p0, double p1, const Rule& rt, const Rule& rp) {
  Stress sum;
  const double ht = 0.5 * (t1 - t0), hp = 0.5 * (p1 - p0);
  for (std::size_t i = 0; i < rt.x.size(); ++i)
    for (std::size_t j = 0; j < rp.x.size(); ++j)
      sum += g(t0 + ht * (rt.x[i] + 1.0), p0 + hp * (rp.x[j] + 1.0)) * (rt.w[i] * rp.w[j] * ht * hp);
  return sum;
}

double max_abs(const Stress& s) {
  return std::max({std::abs(s.xx), std::abs(s.yy), std::abs(s.zz), std::abs(s.xy), std::abs(s.yz), std::abs(s.zx)});
}

Stress adaptive(const Integrand& g, double t0, double t1, double p0, double p1, const Stress& whole, double tol, int depth) {
  const double tm = 0.5 * (t0 + t1), pm = 0.5 * (p0 + p1);
  const Rule& r = gauss4();
  const Stress c00 = tensor_rule(g, t0, tm, p0, pm, r, r), c01 = tensor_rule(g, t0, tm, pm, p1, r, r);
  const Stress c10 = tensor_rule(g, tm, t1, p0, pm, r, r), c11 = tensor_rule(g, tm, t1, pm, p1, r, r);
  Stress refined = c00;
  refined += c01, refined += c10, refined += c11;
  Stress diff = refined;
  diff += whole * -1.0;
  if (max_abs(diff) <= tol || depth >= 24) return refined;
  Stress out = adaptive(g, t0, tm, p0, pm, c00, 0.5 * tol, depth + 1);
  out += adaptive(g, t0, tm, pm, p1, c01, 0.5 * tol, depth + 1);
  out += adaptive(g, tm, t1, p0, pm, c10, 0.5 * tol, depth + 1);
  out += adaptive(g, tm, t1, pm, p1, c11, 0.5 * tol, depth + 1);
  return out;
}

}  // namespace

Stress patch_load(const Vec3& f, double a, double x, double y, double z, double nu, const PatchKernelOptions& o) {
  if (a <= 0.0) return point_load(f, x, y, z, nu);
  const double s = std::hypot(x, y);
  const double gap = std::max(0.0, s - a);
  const double rho_min = std::sqrt(gap * gap + z * z);
  if (rho_min > o.far_field * a) return point_load(f, x, y, z, nu);
  const Integrand g{f, a, x, y, z, nu, o.profile};
  const double half_pi = 0.5 * std::numbers::pi, two_pi = 2.0 * std::numbers::pi;
  if (rho_min > 2.0 * a) return tensor_rule(g, 0.0, half_pi, 0.0, two_pi, gauss8(), gauss16());
  // Near: 2 x 8 starting cells, each refined until its 4x4 Gauss estimate settles.
  const double tol = o.tolerance * f.norm() / (std::numbers::pi * a * a) / 16.0;
  Stress sum;
  for (int i = 0; i < 2; ++i)
    for (int j = 0; j < 8; ++j) {
      const double t0 = half_pi * i / 2, t1 = half_pi * (i + 1) / 2, p0 = two_pi * j / 8, p1 = two_pi * (j + 1) / 8;
      sum += adaptive(g, t0, t1, p0, p1, tensor_rule(g, t0, t1, p0, p1, gauss4(), gauss4()), tol, 0);
    }
  return sum;
}

std::vector<Stress> superpose_patch_loads(const ContactLoads& loads, const std::vector<Vec3>& points, double nu,
                                          const PatchKernelOptions& o) {
  std::vector<Stress> out(points.size());
  const long n_points = static_cast<long>(points.size());
  const long n_loads = static_cast<long>(loads.size());
#pragma omp parallel for schedule(dynamic, 16) if(n_points * n_loads >= 50 * parallel_threshold())
  for (long p = 0; p < n_points; ++p) {
    const Vec3& q = points[p];
    Stress s;
    for (const ContactLoad& l : loads)
      s += patch_load(l.force, l.contact_radius, q.x() - l.position.x(), q.y() - l.position.y(), q.z(), nu, o);
    out[p] = s;
  }
  return out;
}

}  // namespace depostress
