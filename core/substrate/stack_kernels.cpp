#include "substrate/stack_kernels.h"

#include "substrate/hankel_sums.h"
#include "substrate/point_kernels.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

namespace depostress {

using namespace hankel;

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// The correction's integrand falls below e^{-46} ~ 1e-20 (times a polynomial) past 46 / delta.
constexpr double kDecayUnits = 46.0;

// Gauss-Legendre nodes and weights (times kappa / 2 pi) on [0, kmax] by panels of width
// min(cap, max(first, growth kappa)).
struct KappaRule {
  std::vector<double> k, w;
};
KappaRule kappa_rule(double kmax, double first, double cap, double growth, int n) {
  const GaussLegendre& gl = gauss_legendre(n);
  KappaRule r;
  double k0 = 0.0;
  while (k0 < kmax) {
    const double width = std::min({cap, std::max(first, growth * k0), kmax - k0});
    for (int i = 0; i < n; ++i) {
      const double k = k0 + 0.5 * width * (1.0 + gl.x[i]);
      r.k.push_back(k), r.w.push_back(0.5 * width * gl.w[i] * k / (2.0 * std::numbers::pi));
    }
    k0 += width;
  }
  return r;
}

// (stack - half-space of the surface material) radial functions at (kappa, z).
LayerRadial correction_radial(const LayerStack& stack, double kappa, double z) {
  const StackSolution sol(stack, kappa);
  return difference(sol.at(z), layer_radial(kappa * z, kInf, LayerSpec::Base::Bonded, stack.surface_poisson()));
}

bool no_correction(const LayerStack& s) { return s.layers.empty(); }

}  // namespace

double stack_correction_length(const LayerStack& stack, double z) {
  if (stack.layers.empty()) return kInf;
  const double h0 = stack.layers.front().thickness;
  return z <= h0 ? 2.0 * h0 - z : z;
}

Stress stack_point_load(const Vec3& f, double a, PatchProfile profile, double x, double y, double z,
                        const LayerStack& stack, const StackPointOptions& o) {
  stack.layer_at(z);  // throws for a depth outside the substrate
  const double nu = stack.surface_poisson();
  PatchKernelOptions po = o.patch;
  po.profile = profile;
  Stress out = a > 0.0 ? patch_load(f, a, x, y, z, nu, po) : point_load(f, x, y, z, nu);
  if (no_correction(stack)) return out;
  const double r = std::hypot(x, y);
  const double delta = stack_correction_length(stack, z);
  const double cap = std::numbers::pi / std::max(r + std::max(a, 0.0), 1e-300);
  const KappaRule rule = kappa_rule(kDecayUnits / delta, std::min(1.0 / stack.depth(), cap), cap, o.growth, o.nodes_per_panel);
  HankelSums h;
  double j[4];
  for (std::size_t i = 0; i < rule.k.size(); ++i) {
    const double k = rule.k[i];
    bessel_0123(k * r, j);
    h.add(correction_radial(stack, k, z), rule.w[i] * profile_spectrum(k, a, profile), j);
  }
  out += h.stress(f, x, y);
  return out;
}

std::vector<Stress> superpose_stack_loads(const ContactLoads& loads, const std::vector<Vec3>& points,
                                          PatchProfile profile, const LayerStack& stack, const StackPointOptions& o) {
  // Validate before the parallel region (exceptions must not leave it).
  bool surface = false;
  for (const Vec3& p : points) stack.layer_at(p.z()), surface = surface || p.z() == 0.0;
  if (surface)
    for (const ContactLoad& l : loads)
      if (l.contact_radius > 0.0 && (l.force.x() != 0.0 || l.force.y() != 0.0))
        throw std::invalid_argument("surface stresses (depth 0) of tangential patch loads are not implemented");
  std::vector<Stress> out(points.size());
  const long n = static_cast<long>(points.size());
#pragma omp parallel for schedule(dynamic, 2)
  for (long i = 0; i < n; ++i) {
    Stress s;
    for (const ContactLoad& l : loads)
      s += stack_point_load(l.force, l.contact_radius, profile, points[i].x() - l.position.x(),
                            points[i].y() - l.position.y(), points[i].z(), stack, o);
    out[i] = s;
  }
  return out;
}

StackDepthTable::StackDepthTable(const LayerStack& stack, double depth, double r_max, bool tangential)
    : stack_(&stack), depth_(depth), delta_(stack_correction_length(stack, depth)), ns_(tangential ? 13 : 4) {
  const auto t0 = std::chrono::steady_clock::now();
  stack.layer_at(depth);  // throws outside the substrate
  if (no_correction(stack)) return;
  // A bonded rigid base: beyond 16 D the stack's own field is negligible (it decays like
  // e^{-gamma r / D}, gamma ~ 0.9) and the correction is minus the half-space's.
  if (stack.base == StackBase::RigidBonded) r_max = std::min(r_max, 16.0 * stack.depth());
  // Nodes uniform in u = asinh(r / delta) (spacing 1/32): delta/32 apart near the load, where the
  // correction varies on delta, and r/32 far from it, where it varies on r.
  dr_ = 1.0 / 32.0;  // in u
  nr_ = std::max(4, static_cast<int>(std::ceil(std::asinh(std::max(r_max, 0.0) / delta_) / dr_)) + 1);
  r_max_ = delta_ * std::sinh((nr_ - 1) * dr_);
  const double cap = 2.0 * std::numbers::pi / r_max_;
  const KappaRule rule = kappa_rule(kDecayUnits / delta_, std::min(1.0 / stack.depth(), cap), cap, 0.25, 16);
  const std::size_t nk = rule.k.size();
  std::vector<double> R(static_cast<std::size_t>(ns_) * nk);
#pragma omp parallel for schedule(static)
  for (long n = 0; n < static_cast<long>(nk); ++n) {
    double c[13];
    sum_weights(correction_radial(stack, rule.k[n], depth), c);
    for (int s = 0; s < ns_; ++s) R[static_cast<std::size_t>(s) * nk + n] = rule.w[n] * c[s];
  }
  v_.assign(static_cast<std::size_t>(nr_) * ns_, 0.0);
#pragma omp parallel
  {
    std::vector<double> J[4];
    for (auto& v : J) v.resize(nk);
#pragma omp for schedule(dynamic, 8)
    for (int i = 0; i < nr_; ++i) {
      const double r = delta_ * std::sinh(i * dr_);
      double jj[4];
      for (std::size_t n = 0; n < nk; ++n) {
        bessel_0123(rule.k[n] * r, jj);
        J[0][n] = jj[0], J[1][n] = jj[1], J[2][n] = jj[2], J[3][n] = jj[3];
      }
      for (int s = 0; s < ns_; ++s) {
        const double* Rs = &R[static_cast<std::size_t>(s) * nk];
        const double* Js = J[kSumOrder[s]].data();
        double acc = 0.0;
        for (std::size_t n = 0; n < nk; ++n) acc += Rs[n] * Js[n];
        v_[static_cast<std::size_t>(i) * ns_ + s] = acc;
      }
    }
  }
  build_seconds_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

Stress StackDepthTable::correction(const Vec3& f, double x, double y, double z) const {
  if (no_correction(*stack_)) return Stress{};
  if (z != depth_) throw std::invalid_argument("StackDepthTable: asked at another depth than its own");
  const double r = std::hypot(x, y);
  if (r > r_max_) {
    const double nu = stack_->surface_poisson();
    if (stack_->base == StackBase::RigidBonded) return point_load(f, x, y, z, nu) * -1.0;
    Stress c = stack_point_load(f, 0.0, PatchProfile::Uniform, x, y, z, *stack_);
    c += point_load(f, x, y, z, nu) * -1.0;
    return c;
  }
  // Nodes below r = 0 by parity (J0, J2 sums even in r, J1, J3 odd; asinh is odd too).
  double wr[4];
  const double u = std::asinh(r / delta_) / dr_;
  const int i0 = std::min(static_cast<int>(std::floor(u)) - 1, nr_ - 4);
  lagrange4(u - i0, wr);
  double v[13] = {};
  for (int a = 0; a < 4; ++a) {
    const int i = i0 + a;
    const double* p = &v_[static_cast<std::size_t>(std::abs(i)) * ns_];
    const bool mirrored = i < 0;
    for (int s = 0; s < ns_; ++s) v[s] += (mirrored && kSumOrder[s] % 2 ? -wr[a] : wr[a]) * p[s];
  }
  return sums_of(v, ns_).stress(f, x, y);
}

StackTables::StackTables(const LayerStack& stack, bool tangential) : stack_(stack), tangential_(tangential) {}

const StackDepthTable& StackTables::at(double depth, double reach) {
  const std::lock_guard<std::mutex> lock(mutex_);
  auto& slot = tables_[depth];
  // A bonded rigid base caps every table at 16 D by itself (the field beyond is negligible).
  const bool capped = stack_.base == StackBase::RigidBonded && slot && slot->r_max() >= 16.0 * stack_.depth() * (1 - 1e-12);
  if (!slot || (reach > slot->r_max() && !capped)) {
    if (slot) retired_.push_back(std::move(slot));  // correction grids may still hold the old one
    slot = std::make_unique<StackDepthTable>(stack_, depth, 2.0 * reach, tangential_);
  }
  return *slot;
}

double StackTables::build_seconds() const {
  double s = 0.0;
  for (const auto& [z, t] : tables_) s += t->build_seconds();
  return s;
}

std::vector<Stress> StackTables::evaluate(const ContactLoads& loads, const std::vector<Vec3>& points, bool half_space) {
  if (!tangential_)
    for (const ContactLoad& l : loads)
      if (l.force.x() != 0.0 || l.force.y() != 0.0)
        throw std::invalid_argument("StackTables: tangential load on normal-load tables");
  // Each depth's table reaches the farthest load from its points.
  std::map<double, double> reach;
  for (const Vec3& p : points) {
    double& r = reach[p.z()];
    for (const ContactLoad& l : loads) r = std::max(r, std::hypot(p.x() - l.position.x(), p.y() - l.position.y()));
  }
  for (const auto& [z, r] : reach) (void)at(z, std::max(r, 1e-3));
  std::vector<const StackDepthTable*> table(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) table[i] = tables_.at(points[i].z()).get();
  const double nu = stack_.surface_poisson();
  std::vector<Stress> out(points.size());
  const long n = static_cast<long>(points.size());
#pragma omp parallel for schedule(static)
  for (long i = 0; i < n; ++i) {
    Stress s;
    const Vec3& p = points[i];
    for (const ContactLoad& l : loads) {
      const double dx = p.x() - l.position.x(), dy = p.y() - l.position.y();
      if (half_space) s += point_load(l.force, dx, dy, p.z(), nu);
      s += table[i]->correction(l.force, dx, dy, p.z());
    }
    out[i] = s;
  }
  return out;
}

std::vector<Stress> StackTables::superpose(const ContactLoads& loads, const std::vector<Vec3>& points) {
  return evaluate(loads, points, /*half_space =*/true);
}

std::vector<Stress> StackTables::correction(const ContactLoads& loads, const std::vector<Vec3>& points) {
  return evaluate(loads, points, /*half_space =*/false);
}

}  // namespace depostress
