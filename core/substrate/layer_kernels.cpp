#include "substrate/layer_kernels.h"

#include "common/gauss_legendre.h"
#include "substrate/hankel_sums.h"
#include "substrate/point_kernels.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace depostress {

using namespace hankel;

namespace {

// Plane strain along k: with G = kappa = 1 (s = kappa z, zeta = t - s),
//   U = (a + b s) e^{-s} + (A + B zeta) e^{-zeta},          u_xi = i U e^{i kappa xi}
//   W = (-a + b (4 nu - 3 - s)) e^{-s} + (A + B (zeta - 4 nu + 3)) e^{-zeta},   u_z = W e^{...}
// solve Navier's equations (the second pair is the mirror image of the first about the mid
// plane); the four constants follow from the two top and the two base conditions, solved in
// closed form (sympy; docs/layer_model.md). E = e^{-t}: every term is bounded for any t.
struct Coefficients {
  double a, b, A, B;
};

// Normal unit load: s_zz(0) = -1, tau(0) = 0. Tangential (along xi): s_zz(0) = 0, tau(0) = 1
// (tau = U' + W, s_xiz = i tau, so the actual load is q^_xi = 1 after multiplying by i).
void coefficients(double t, LayerSpec::Base base, double nu, Coefficients& n, Coefficients& q) {
  const bool finite = std::isfinite(t);
  const double E = finite ? std::exp(-t) : 0.0;
  const double E2 = E * E, E4 = E2 * E2;
  const double tt = finite ? t : 0.0;  // t only ever appears multiplied by a power of E
  if (base == LayerSpec::Base::Bonded) {
    const double D = (3.0 - 4.0 * nu) * (1.0 + E4) + E2 * (16.0 * nu * nu - 24.0 * nu + 10.0 + 4.0 * tt * tt);
    const double h = 0.5 / D;
    n.a = -(E2 * (8.0 * nu * nu - 4.0 * nu * tt - 10.0 * nu + 2.0 * tt * tt + 2.0 * tt + 3.0) -
            (8.0 * nu * nu - 10.0 * nu + 3.0)) * h;
    n.b = (E2 * (2.0 * tt - 1.0) + 4.0 * nu - 3.0) * h;
    n.A = -E * (4.0 * nu - 3.0) * (E2 * (1.0 - 2.0 * nu + tt) + 2.0 * nu + tt - 1.0) * h;
    n.B = -E * (E2 * (3.0 - 4.0 * nu) + 2.0 * tt + 1.0) * h;
    q.a = -(E2 * (4.0 * nu * nu - 2.0 * nu * tt - 7.0 * nu + tt * tt + 2.0 * tt + 3.0) + 4.0 * nu * nu - 7.0 * nu + 3.0) *
          2.0 * h;
    q.b = (E2 * (2.0 * tt + 1.0) - 4.0 * nu + 3.0) * h;
    q.A = -E * (4.0 * nu - 3.0) * (E2 * (2.0 - 2.0 * nu + tt) + 2.0 - 2.0 * nu - tt) * h;
    q.B = E * (E2 * (4.0 * nu - 3.0) + 2.0 * tt - 1.0) * h;
  } else {
    // D = 1 - E^4 + 4 t E^2 ~ 8 t for t -> 0: the differences are written with expm1 so that
    // nothing cancels there (relative round-off ~ 1e-16 / t).
    const double m2 = -std::expm1(-2.0 * tt);  // 1 - E^2 (1 when t = infinity)
    const double m4 = finite ? -std::expm1(-4.0 * t) : 1.0;
    const double D = m4 + 4.0 * tt * E2;
    const double h = 0.5 / D;
    const double om2 = finite ? m2 : 1.0;
    n.a = -(2.0 * tt * E2 - om2 * (1.0 - 2.0 * nu)) * h;
    n.b = -om2 * h;
    n.A = -E * (tt * (1.0 + E2) - om2 * (1.0 - 2.0 * nu)) * h;
    n.B = -E * om2 * h;
    q.a = -((1.0 - nu) * (1.0 + E2) + tt * E2) * 2.0 * h;
    q.b = (1.0 + E2) * h;
    q.A = -E * ((2.0 - 2.0 * nu) * (1.0 + E2) - tt * om2) * h;
    q.B = E * (1.0 + E2) * h;
  }
}

struct Fields {
  double U, W, sxx, szz, syy, tau;
};

Fields fields(const Coefficients& c, double s, double e1, double zeta, double e2, double nu) {
  const double p1 = c.a + c.b * s, p2 = c.A + c.B * zeta;
  Fields f;
  f.U = p1 * e1 + p2 * e2;
  f.W = (-c.a + c.b * (4.0 * nu - 3.0 - s)) * e1 + (c.A + c.B * (zeta - 4.0 * nu + 3.0)) * e2;
  f.sxx = (-2.0 * p1 + 4.0 * nu * c.b) * e1 + (-2.0 * p2 + 4.0 * nu * c.B) * e2;
  f.szz = (2.0 * p1 + c.b * (4.0 - 4.0 * nu)) * e1 + (2.0 * p2 + c.B * (4.0 - 4.0 * nu)) * e2;
  f.syy = 4.0 * nu * (c.b * e1 + c.B * e2);
  f.tau = (-2.0 * p1 + c.b * (4.0 * nu - 2.0)) * e1 + (2.0 * p2 + c.B * (2.0 - 4.0 * nu)) * e2;
  return f;
}

}  // namespace

LayerRadial layer_radial(double s, double t, const LayerSpec::Base base, double nu) {
  const bool finite = std::isfinite(t);
  Coefficients cn{}, cq{};
  coefficients(t, base, nu, cn, cq);
  const double e1 = std::exp(-s);
  const double zeta = finite ? std::max(t - s, 0.0) : 0.0;
  const double e2 = finite ? std::exp(-zeta) : 0.0;
  const Fields fn = fields(cn, s, e1, zeta, e2, nu), fq = fields(cq, s, e1, zeta, e2, nu);
  LayerRadial r;
  r.nxi = fn.sxx, r.neta = fn.syy, r.nzz = fn.szz, r.nt = fn.tau, r.nu_xi = fn.U, r.nu_z = fn.W;
  r.txi = fq.sxx, r.teta = fq.syy, r.tzz = fq.szz, r.tt = fq.tau, r.tu_xi = fq.U, r.tu_z = fq.W;
  // Antiplane shear: u_eta = V, V'' = V, -V'(0) = 1 (s_etaz = V' = -1 on top); bonded V(t) = 0,
  // smooth V'(t) = 0: V = (e^{-s} -+ e^{-(2t - s)}) / (1 +- e^{-2t}).
  const double Ee2 = finite ? std::exp(-t) * e2 : 0.0;  // e^{-(2t - s)}
  if (base == LayerSpec::Base::Bonded) {
    const double d = 1.0 + (finite ? std::exp(-2.0 * t) : 0.0);
    r.hs = (e1 - Ee2) / d, r.ht = (e1 + Ee2) / d, r.hu = r.hs;
  } else {
    const double d = finite ? -std::expm1(-2.0 * t) : 1.0;
    // e^{-s} - e^{-(2t - s)} = e^{-s} (1 - e^{-2 zeta}): no cancellation near the base.
    r.hs = (e1 + Ee2) / d, r.ht = (finite ? -e1 * std::expm1(-2.0 * zeta) : e1) / d, r.hu = r.hs;
  }
  return r;
}

LayerTransfer layer_transfer(double kx, double ky, double z, const LayerSpec& layer) {
  const double kappa = std::hypot(kx, ky);
  const double H = layer.thickness;
  const bool finite = std::isfinite(H);
  LayerTransfer T{};
  using C = std::complex<double>;
  constexpr C I(0.0, 1.0);
  if (kappa == 0.0 || (finite && kappa * H < 1e-7)) {
    // The limit k -> 0. Bonded: regular, evaluate at t = 0 (E = 1). Smooth: t -> 0 taken at
    // t = 1e-7 (the terms are smooth in t up to the 1/t membrane part, which is odd in k and
    // dropped). Half-space: the transforms at k -> 0 depend on the direction; the average.
    if (!finite) {
      const LayerRadial r = layer_radial(0.0, std::numeric_limits<double>::infinity(), layer.base, layer.nu);
      T.t[0][2] = T.t[1][2] = 0.5 * (r.nxi + r.neta);
      T.t[2][2] = r.nzz;
      T.t[5][0] = T.t[4][1] = -0.5 * (r.tt + r.ht);
      return T;
    }
    const double t = layer.base == LayerSpec::Base::Bonded ? 0.0 : 1e-7;
    const LayerRadial r = layer_radial(t * z / H, t, layer.base, layer.nu);
    T.t[0][2] = T.t[1][2] = 0.5 * (r.nxi + r.neta);
    T.t[2][2] = r.nzz;
    T.t[5][0] = T.t[4][1] = -0.5 * (r.tt + r.ht);
    return T;
  }
  const LayerRadial r = layer_radial(kappa * z, finite ? kappa * H : H, layer.base, layer.nu);
  const double c = kx / kappa, s = ky / kappa;
  const double c2 = c * c, s2 = s * s, cs = c * s;
  // Normal load.
  T.t[0][2] = c2 * r.nxi + s2 * r.neta;
  T.t[1][2] = s2 * r.nxi + c2 * r.neta;
  T.t[2][2] = r.nzz;
  T.t[3][2] = cs * (r.nxi - r.neta);
  T.t[4][2] = I * (s * r.nt);
  T.t[5][2] = I * (c * r.nt);
  // Fx: q_xi = c, q_eta = -s.
  T.t[0][0] = I * (r.txi * c2 * c + r.teta * c * s2 + 2.0 * r.hs * c * s2);
  T.t[1][0] = I * (r.txi * c * s2 + r.teta * c2 * c - 2.0 * r.hs * c * s2);
  T.t[2][0] = I * (r.tzz * c);
  T.t[3][0] = I * ((r.txi - r.teta) * c2 * s - r.hs * (c2 - s2) * s);
  T.t[4][0] = (r.ht - r.tt) * cs;
  T.t[5][0] = -r.tt * c2 - r.ht * s2;
  // Fy: q_xi = s, q_eta = c.
  T.t[0][1] = I * (r.txi * c2 * s + r.teta * s2 * s - 2.0 * r.hs * c2 * s);
  T.t[1][1] = I * (r.txi * s2 * s + r.teta * c2 * s + 2.0 * r.hs * c2 * s);
  T.t[2][1] = I * (r.tzz * s);
  T.t[3][1] = I * ((r.txi - r.teta) * c * s2 + r.hs * (c2 - s2) * c);
  T.t[4][1] = -r.tt * s2 - r.ht * c2;
  T.t[5][1] = (r.ht - r.tt) * cs;
  return T;
}

double profile_spectrum(double kappa, double a, PatchProfile profile) {
  if (!(a > 0.0)) return 1.0;
  const double x = kappa * a;
  if (profile == PatchProfile::Uniform) {
    if (x < 1e-3) return 1.0 - x * x / 8.0;
    return 2.0 * ::j1(x) / x;
  }
  if (x < 0.05) {
    const double x2 = x * x;
    return 1.0 - x2 / 10.0 + x2 * x2 / 280.0;  // 3 (1/3 - x^2/30 + x^4/840)
  }
  return 3.0 * (std::sin(x) - x * std::cos(x)) / (x * x * x);
}

namespace {

void check_depth(double z, const LayerSpec& layer) {
  if (!(z >= 0.0)) throw std::invalid_argument("layer: depth must be >= 0");
  if (z > layer.thickness * (1.0 + 1e-12))
    throw std::invalid_argument("layer: depth " + std::to_string(z) + " lies below the base (thickness " +
                                std::to_string(layer.thickness) + ")");
  if (!(layer.thickness > 0.0)) throw std::invalid_argument("layer: thickness must be > 0");
}

}  // namespace

Stress layer_point_load(const Vec3& f, double a, PatchProfile profile, double x, double y, double z,
                        const LayerSpec& layer, const LayerPointOptions& o) {
  check_depth(z, layer);
  PatchKernelOptions po = o.patch;
  po.profile = profile;
  Stress out = a > 0.0 ? patch_load(f, a, x, y, z, layer.nu, po) : point_load(f, x, y, z, layer.nu);
  const double H = layer.thickness;
  if (!std::isfinite(H)) return out;
  const double r = std::hypot(x, y);
  const double zh = std::min(z / H, 1.0);
  // The correction decays like poly(t) e^{-t (2 - z/H)}: 46 / (2 - z/H) units of t leave < 1e-15.
  const double kmax = 46.0 / ((2.0 - zh) * H);
  const double dk = o.panel_scale * std::min(1.0 / H, std::numbers::pi / std::max(r + std::max(a, 0.0), 1e-300));
  const auto base = layer.base;
  const double nu = layer.nu;
  const double inf = std::numeric_limits<double>::infinity();
  const HankelSums h = integrate(r, a, profile, kmax, dk, o.nodes_per_panel, [&](double k) {
    return difference(layer_radial(k * z, k * H, base, nu), layer_radial(k * z, inf, base, nu));
  });
  out += h.stress(f, x, y);
  return out;
}

Stress layer_point_load_direct(const Vec3& f, double a, PatchProfile profile, double x, double y, double z,
                               const LayerSpec& layer) {
  check_depth(z, layer);
  if (!(z > 0.0)) throw std::invalid_argument("layer_point_load_direct: depth must be > 0");
  const double H = layer.thickness;
  const double r = std::hypot(x, y);
  // Integrand ~ poly(kappa z) e^{-kappa z}: 50 / z; panels resolve e^{-kappa z} (width 1/z) and the
  // oscillation of J(kappa r) P(kappa a).
  const double kmax = 50.0 / z;
  const double scale = std::max(r + std::max(a, 0.0), 1e-300);
  const double dk = std::min(std::min(1.0 / z, std::isfinite(H) ? 1.0 / H : 1.0 / z), std::numbers::pi / scale);
  const auto base = layer.base;
  const double nu = layer.nu;
  const HankelSums h = integrate(r, a, profile, kmax, dk, 16, [&](double k) {
    return layer_radial(k * z, std::isfinite(H) ? k * H : H, base, nu);
  });
  return h.stress(f, x, y);
}

std::vector<Stress> superpose_layer_loads(const ContactLoads& loads, const std::vector<Vec3>& points,
                                          PatchProfile profile, const LayerSpec& layer, const LayerPointOptions& o) {
  std::vector<Stress> out(points.size());
  const long n = static_cast<long>(points.size());
  // Validate before the parallel region (exceptions must not leave it).
  bool surface = false;
  for (const Vec3& p : points) check_depth(p.z(), layer), surface = surface || p.z() == 0.0;
  if (surface)
    for (const ContactLoad& l : loads)
      if (l.contact_radius > 0.0 && (l.force.x() != 0.0 || l.force.y() != 0.0))
        throw std::invalid_argument(
            "superpose_layer_loads: surface stresses (depth 0) of tangential patch loads are not implemented");
#pragma omp parallel for schedule(dynamic, 4)
  for (long i = 0; i < n; ++i) {
    Stress s;
    for (const ContactLoad& l : loads)
      s += layer_point_load(l.force, l.contact_radius, profile, points[i].x() - l.position.x(),
                            points[i].y() - l.position.y(), points[i].z(), layer, o);
    out[i] = s;
  }
  return out;
}


LayerCorrectionTable::LayerCorrectionTable(const LayerSpec& layer, bool tangential, const LayerTableOptions& o)
    : layer_(layer), ns_(tangential ? 13 : 4) {
  const auto t0 = std::chrono::steady_clock::now();
  const double H = layer.thickness;
  if (!std::isfinite(H) || !(H > 0.0))
    throw std::invalid_argument("LayerCorrectionTable: a finite layer thickness > 0 is needed");
  nz_ = std::max(3, static_cast<int>(std::ceil(1.0 / o.dz))) + 1;
  dz_ = H / (nz_ - 1);
  nr_ = std::max(3, static_cast<int>(std::ceil(o.r_max / o.dr))) + 1;
  dr_ = o.dr * H;
  r_max_ = (nr_ - 1) * dr_;
  // One kappa rule for every node: panels of width panel_scale min(1/H, pi/r_max), 16 nodes.
  const QuadratureRule& gl = gauss_legendre_rule(16);
  const double width = o.panel_scale * std::min(1.0 / H, std::numbers::pi / r_max_);
  const int panels = static_cast<int>(std::ceil(46.0 / H / width));
  std::vector<double> k, w;
  for (int p = 0; p < panels; ++p)
    for (int i = 0; i < 16; ++i) {
      const double kk = (p + 0.5 * (1.0 + gl.x[i])) * width;
      k.push_back(kk), w.push_back(0.5 * width * gl.w[i] * kk / (2.0 * std::numbers::pi));
    }
  const std::size_t nk = k.size();
  // Radial-function differences times the weights, per depth: R[j][s][n]; n < used[j] only
  // (the correction decays like e^{-kappa (2H - z)}: 46 / ((2 - z/H) H) leaves < 1e-15).
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<double> R(static_cast<std::size_t>(nz_) * ns_ * nk, 0.0);
  std::vector<std::size_t> used(nz_);
#pragma omp parallel for schedule(dynamic)
  for (int j = 0; j < nz_; ++j) {
    const double z = std::min(j * dz_, H), zh = z / H;
    const double kmax = 46.0 / ((2.0 - zh) * H);
    used[j] = std::min(nk, static_cast<std::size_t>(std::ceil(kmax / width)) * 16);
    double c[13];
    for (std::size_t n = 0; n < used[j]; ++n) {
      sum_weights(difference(layer_radial(k[n] * z, k[n] * H, layer.base, layer.nu),
                             layer_radial(k[n] * z, inf, layer.base, layer.nu)),
                  c);
      for (int s = 0; s < ns_; ++s) R[(static_cast<std::size_t>(j) * ns_ + s) * nk + n] = w[n] * c[s];
    }
  }
  v_.assign(static_cast<std::size_t>(nz_) * nr_ * ns_, 0.0);
#pragma omp parallel
  {
    std::vector<double> J[4];
    for (auto& v : J) v.resize(nk);
#pragma omp for schedule(dynamic, 8)
    for (int i = 0; i < nr_; ++i) {
      const double r = i * dr_;
      double jj[4];
      for (std::size_t n = 0; n < nk; ++n) {
        bessel_0123(k[n] * r, jj);
        J[0][n] = jj[0], J[1][n] = jj[1], J[2][n] = jj[2], J[3][n] = jj[3];
      }
      for (int j = 0; j < nz_; ++j)
        for (int s = 0; s < ns_; ++s) {
          const double* Rs = &R[(static_cast<std::size_t>(j) * ns_ + s) * nk];
          const double* Js = J[kSumOrder[s]].data();
          double acc = 0.0;
          for (std::size_t n = 0; n < used[j]; ++n) acc += Rs[n] * Js[n];
          v_[(static_cast<std::size_t>(j) * nr_ + i) * ns_ + s] = acc;
        }
    }
  }
  build_seconds_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

Stress PointLoadCorrection::normal_loads_correction(double x, double y, double z, long n, const double* px, const double* py,
                                                   const double* fz) const {
  Stress s;
  for (long k = 0; k < n; ++k) s += correction(Vec3(0.0, 0.0, fz[k]), x - px[k], y - py[k], z);
  return s;
}

void PointLoadCorrection::add_normal_row(double fz, int n, const double* dx, double dy, double z, const double* mask,
                                         double* out, std::size_t stride) const {
  for (int k = 0; k < n; ++k) {
    if (mask[k] == 0.0) continue;
    const Stress c = correction(Vec3(0.0, 0.0, fz), dx[k], dy, z);
    for (int q = 0; q < 6; ++q) out[q * stride + k] += c.data()[q];
  }
}

// Patches narrower than this fraction of the correction length take the four-point rule.
constexpr double kNarrowPatch = 0.1;

Stress PointLoadCorrection::patch_correction(const Vec3& f, double a, PatchProfile profile, double x, double y, double z) const {
  if (!(a > 0.0)) return correction(f, x, y, z);
  const double delta = smoothing_length(z);
  if (a <= kNarrowPatch * delta) {
    // A narrow patch: four points at the radius whose mean square is the profile's (uniform:
    // <rho^2> = a^2 / 2, Hertz: 2 a^2 / 5), exact for the correction's quadratic part, the
    // error of order (a / delta)^4.
    const double r = a * std::sqrt(profile == PatchProfile::Uniform ? 0.5 : 0.4);
    Stress s = correction(f, x - r, y, z);
    s += correction(f, x + r, y, z);
    s += correction(f, x, y - r, z);
    s += correction(f, x, y + r, z);
    return s * 0.25;
  }
  // Twice the nodes each way for a patch wider than half the correction length.
  const bool wide = a > 0.5 * delta;
  const int kRadial = wide ? 8 : 4, kAngles = wide ? 16 : 8;
  const QuadratureRule& gl = gauss_legendre_rule(kRadial);
  Stress s;
  for (int i = 0; i < kRadial; ++i) {
    const double t = 0.5 * (1.0 + gl.x[i]);  // in (0, 1)
    // Uniform: dA / (pi a^2) = d(rho^2) dtheta / 2 pi, nodes in v = rho^2. Hertz:
    // p dA = 3 sqrt(1 - rho^2) rho d rho dtheta / 2 pi = 3 u^2 du dtheta / 2 pi, u = sqrt(1 - rho^2).
    const double rho = profile == PatchProfile::Uniform ? std::sqrt(t) : std::sqrt(1.0 - t * t);
    const double w = 0.5 * gl.w[i] * (profile == PatchProfile::Uniform ? 1.0 : 3.0 * t * t) / kAngles;
    for (int j = 0; j < kAngles; ++j) {
      const double theta = 2.0 * std::numbers::pi * (j + 0.5) / kAngles;
      s += correction(f, x - a * rho * std::cos(theta), y - a * rho * std::sin(theta), z) * w;
    }
  }
  return s;
}

Stress LayerCorrectionTable::correction(const Vec3& f, double x, double y, double z) const {
  const double r = std::hypot(x, y);
  if (r > r_max_) {
    if (layer_.base == LayerSpec::Base::Bonded) return point_load(f, x, y, z, layer_.nu) * -1.0;
    check_depth(z, layer_);
    Stress c = layer_point_load(f, 0.0, PatchProfile::Uniform, x, y, z, layer_);
    c += point_load(f, x, y, z, layer_.nu) * -1.0;
    return c;
  }
  // In r the stencil may reach below r = 0: nodes -i by parity (J0, J2 sums even in r, J1, J3
  // odd), so the interpolant stays smooth through the axis.
  double wr[4], wz[4];
  const int i0 = std::min(static_cast<int>(std::floor(r / dr_)) - 1, nr_ - 4);
  lagrange4(r / dr_ - i0, wr);
  const int j0 = stencil(std::min(z, layer_.thickness) / dz_, nz_, wz);
  double v[13] = {};
  for (int b = 0; b < 4; ++b)
    for (int a = 0; a < 4; ++a) {
      const double wab = wz[b] * wr[a];
      const int i = i0 + a;
      const double* p = &v_[(static_cast<std::size_t>(j0 + b) * nr_ + std::abs(i)) * ns_];
      if (i >= 0) {
        for (int s = 0; s < ns_; ++s) v[s] += wab * p[s];
      } else {
        for (int s = 0; s < ns_; ++s) v[s] += (kSumOrder[s] % 2 ? -wab : wab) * p[s];
      }
    }
  return sums_of(v, ns_).stress(f, x, y);
}

Stress LayerCorrectionTable::stress(const Vec3& f, double x, double y, double z) const {
  Stress s = point_load(f, x, y, z, layer_.nu);
  s += correction(f, x, y, z);
  return s;
}

std::vector<Stress> superpose_layer_loads_tabulated(const ContactLoads& loads, const std::vector<Vec3>& points,
                                                    const LayerCorrectionTable& table) {
  for (const Vec3& p : points) check_depth(p.z(), table.layer());
  if (!table.tangential())
    for (const ContactLoad& l : loads)
      if (l.force.x() != 0.0 || l.force.y() != 0.0)
        throw std::invalid_argument("superpose_layer_loads_tabulated: tangential load on a normal-load table");
  std::vector<Stress> out(points.size());
  const long n = static_cast<long>(points.size());
#pragma omp parallel for schedule(static)
  for (long i = 0; i < n; ++i) {
    Stress s;
    for (const ContactLoad& l : loads)
      s += table.stress(l.force, points[i].x() - l.position.x(), points[i].y() - l.position.y(), points[i].z());
    out[i] = s;
  }
  return out;
}

double layer_decay_rate(const LayerSpec& layer) {
  if (!std::isfinite(layer.thickness)) return 0.0;
  if (layer.base == LayerSpec::Base::Smooth) return 2.10619611524533;
  // t = i y: (3 - 4 nu) cos 2y + 5 - 12 nu + 8 nu^2 - 2 y^2 = 0, smallest root y > 0 (Newton
  // from y = 1; the root lies in [0.73, 1.19] for 0 <= nu <= 0.5).
  const double nu = layer.nu;
  double y = 1.0;
  for (int it = 0; it < 60; ++it) {
    const double f = (3.0 - 4.0 * nu) * std::cos(2.0 * y) + 5.0 - 12.0 * nu + 8.0 * nu * nu - 2.0 * y * y;
    const double df = -2.0 * (3.0 - 4.0 * nu) * std::sin(2.0 * y) - 4.0 * y;
    const double dy = f / df;
    y -= dy;
    if (std::abs(dy) < 1e-15) break;
  }
  return y;
}

}  // namespace depostress
