#include "substrate/stack_kernels.h"

#include "common/parallel.h"
#include "common/simd_clones.h"

#include "substrate/hankel_sums.h"
#include "substrate/point_kernels.h"
#include "substrate/superposition.h"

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
// The tables stop at 30 / delta_nodes: every depth of an octave of delta (delta >= delta_nodes)
// has decayed below e^{-30} ~ 1e-13 there (times a polynomial), far below the tables' r
// interpolation error (1.3e-6 F / delta^2); 46 cost 1.5x more and changed no table by more than
// 1e-7 F / delta^2 (four stacks, nine depths, 14 offsets to 7.9 m: measured).
constexpr double kTableDecayUnits = 30.0;

// Gauss-Legendre nodes and weights (times kappa / 2 pi) on [0, kmax] by panels of width
// min(cap, max(first, growth kappa)).
struct KappaRule {
  std::vector<double> k, w;
};
KappaRule kappa_rule(double kmax, double first, double cap, double growth, int n) {
  const QuadratureRule& gl = gauss_legendre_rule(n);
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
LayerRadial correction_radial(const StackSolution& sol, const LayerStack& stack, double z) {
  return difference(sol.at(z), layer_radial(sol.kappa() * z, kInf, LayerSpec::Base::Bonded, stack.surface_poisson()));
}
LayerRadial correction_radial(const LayerStack& stack, double kappa, double z) {
  return correction_radial(StackSolution(stack, kappa), stack, z);
}

bool no_correction(const LayerStack& s) { return s.layers.empty(); }

// Normal loads as flat arrays (positions, forces) for the tables' SIMD sums over loads.
struct NormalLoads {
  explicit NormalLoads(const ContactLoads& loads) : n(static_cast<long>(loads.size())), x(loads.size()), y(loads.size()), fz(loads.size()) {
    for (std::size_t k = 0; k < loads.size(); ++k) x[k] = loads[k].position.x(), y[k] = loads[k].position.y(), fz[k] = loads[k].force.z();
  }
  long n;
  std::vector<double> x, y, fz;
};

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

StackTableGrid::StackTableGrid(const LayerStack& s, double delta_n, double reach) : stack(&s), delta_nodes(delta_n) {
  // A bonded rigid base: beyond 16 D the stack's own field is negligible (it decays like
  // e^{-gamma r / D}, gamma ~ 0.9) and the correction is minus the half-space's.
  if (s.base == StackBase::RigidBonded) reach = std::min(reach, 16.0 * s.depth());
  // Nodes uniform in u = asinh(r / delta_nodes) (spacing 1/32): delta_nodes/32 apart near the load,
  // where the correction varies on delta, and r/32 far from it, where it varies on r.
  nr = std::max(4, static_cast<int>(std::ceil(std::asinh(std::max(reach, 0.0) / delta_nodes) / dr)) + 1);
  r_max = delta_nodes * std::sinh((nr - 1) * dr);
  // Octaves of r from the top, down to 4 delta_nodes (below it the panels' growth, not the cap,
  // sets their width) or 16 octaves.
  int i_hi = nr;
  for (int b = 0; i_hi > 0; ++b) {
    const double r_top = delta_nodes * std::sinh((i_hi - 1) * dr);
    const bool last = b == 15 || r_top <= 4.0 * delta_nodes;
    const int i_lo = last ? 0 : std::max(0, static_cast<int>(std::floor(std::asinh(0.5 * r_top / delta_nodes) / dr)) + 1);
    // Eight nodes per panel: a panel at the cap spans one and a half periods of J(kappa r_top);
    // the table's error stays its r interpolation's (test_layer_stack: at most 1.3e-6 F / delta^2
    // with panels of one period, of 1.5 (0.7x the cost) and with 16 nodes (2x); two periods:
    // 5.3e-6). Up to kTableDecayUnits / delta_nodes.
    const double cap = 3.0 * std::numbers::pi / r_top;
    KappaRule rule = kappa_rule(kTableDecayUnits / delta_nodes, std::min(1.0 / s.depth(), cap), cap, 0.25, 8);
    bands.push_back(Band{i_lo, i_hi, std::move(rule.k), std::move(rule.w)});
    i_hi = i_lo;
  }
}

std::vector<std::unique_ptr<StackDepthTable>> StackDepthTable::make(const StackTableGrid& grid, const std::vector<double>& depths,
                                                                    bool tangential) {
  const auto t0 = std::chrono::steady_clock::now();
  const LayerStack& stack = *grid.stack;
  const int ns = tangential ? 13 : 4;
  const std::size_t nd = depths.size();
  for (double z : depths) {
    stack.layer_at(z);  // throws outside the substrate
    if (stack_correction_length(stack, z) < grid.delta_nodes)
      throw std::invalid_argument("StackDepthTable: the grid's nodes are too coarse for this depth");
  }
  std::vector<std::vector<double>> sums(nd, std::vector<double>(static_cast<std::size_t>(grid.nr) * ns, 0.0));
  for (const StackTableGrid::Band& band : grid.bands) {
    // Each depth's radial functions at each kappa node (the stack solved once per node for all),
    // then their sums against J0..J3 at each r node (the Bessel functions once per node pair).
    const std::size_t nk = band.k.size();
    std::vector<double> R(nd * ns * nk);  // [depth][sum][kappa]
#pragma omp parallel for schedule(static)
    for (long n = 0; n < static_cast<long>(nk); ++n) {
      const StackSolution sol(stack, band.k[n]);
      for (std::size_t d = 0; d < nd; ++d) {
        double c[13];
        sum_weights(correction_radial(sol, stack, depths[d]), c);
        for (int s = 0; s < ns; ++s) R[(d * ns + s) * nk + n] = band.w[n] * c[s];
      }
    }
#pragma omp parallel
    {
      std::vector<double> J[4];
      for (auto& v : J) v.resize(nk);
#pragma omp for schedule(dynamic, 8)
      for (int i = band.i_lo; i < band.i_hi; ++i) {
        const double r = grid.delta_nodes * std::sinh(i * grid.dr);
        double jj[4];
        for (std::size_t n = 0; n < nk; ++n) {
          bessel_0123(band.k[n] * r, jj);
          J[0][n] = jj[0], J[1][n] = jj[1], J[2][n] = jj[2], J[3][n] = jj[3];
        }
        for (std::size_t d = 0; d < nd; ++d)
          for (int s = 0; s < ns; ++s) {
            const double* Rs = &R[(d * ns + s) * nk];
            const double* Js = J[kSumOrder[s]].data();
            double acc = 0.0;
#pragma omp simd reduction(+ : acc)
            for (std::size_t n = 0; n < nk; ++n) acc += Rs[n] * Js[n];
            sums[d][static_cast<std::size_t>(i) * ns + s] = acc;
          }
      }
    }
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::vector<std::unique_ptr<StackDepthTable>> out;
  for (std::size_t d = 0; d < nd; ++d)
    out.push_back(std::unique_ptr<StackDepthTable>(new StackDepthTable(grid, depths[d], tangential, std::move(sums[d]), seconds / nd)));
  return out;
}

StackDepthTable::StackDepthTable(const LayerStack& stack, double depth, bool tangential)
    : stack_(&stack), depth_(depth), delta_(stack_correction_length(stack, depth)), ns_(tangential ? 13 : 4) {
  stack.layer_at(depth);  // throws outside the substrate
  if (!no_correction(stack)) throw std::invalid_argument("StackDepthTable: a stack of layers needs a grid (make)");
}

StackDepthTable::StackDepthTable(const StackTableGrid& grid, double depth, bool tangential, std::vector<double> sums, double seconds)
    : stack_(grid.stack), depth_(depth), delta_(stack_correction_length(*grid.stack, depth)), delta_nodes_(grid.delta_nodes),
      dr_(grid.dr), r_max_(grid.r_max), build_seconds_(seconds), ns_(tangential ? 13 : 4), nr_(grid.nr), v_(std::move(sums)) {
  const auto t0 = std::chrono::steady_clock::now();
  resample_normal_sums();
  build_seconds_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// The normal sums again on nodes uniform in u = sqrt(r / delta), du = 1/64: r-spacing
// sqrt(r delta) / 32, finer than the asinh nodes' sqrt(r^2 + delta^2) / 32 everywhere (so the
// resampling adds little error beyond theirs), and a look-up needs two square roots instead of a
// logarithm. A
// function of r, even or odd, is an even smooth function of u (r = delta u^2): the node below
// u = 0 is the mirror image of the one above, with no sign.
void StackDepthTable::resample_normal_sums() {
  du_ = 1.0 / 64.0;
  u_per_sqrt_r_ = 1.0 / (du_ * std::sqrt(delta_));
  const int n = static_cast<int>(std::ceil(std::sqrt(r_max_ / delta_) / du_)) + 1;
  nq_ = n + 1;
  q_.assign(static_cast<std::size_t>(nq_) * 4, 0.0);
  for (int i = 0; i < n; ++i) {
    const double u = i * du_, r = delta_ * u * u;
    double wr[4];
    const double w = std::asinh(r / delta_nodes_) / dr_;
    const int i0 = std::min(static_cast<int>(std::floor(w)) - 1, nr_ - 4);
    lagrange4(w - i0, wr);
    for (int a = 0; a < 4; ++a) {
      const int k = i0 + a;
      const double* p = &v_[static_cast<std::size_t>(std::abs(k)) * ns_];
      for (int s = 0; s < 4; ++s) q_[static_cast<std::size_t>(i + 1) * 4 + s] += (k < 0 && kSumOrder[s] % 2 ? -wr[a] : wr[a]) * p[s];
    }
  }
  for (int s = 0; s < 4; ++s) q_[s] = q_[8 + s];  // u = -du: the image of u = du
}

namespace {
// The normal sums' look-up, shared by normal_sum and normal_one: the cubic Lagrange weights of the
// nodes i-1 .. i+2 at t = u - i + 1 in [1, 2) (node i-1 at 0), and the 4 sums read from the
// 16 consecutive doubles of those nodes.
inline void sqrt_node_weights(double t, double& w0, double& w1, double& w2, double& w3) {
  const double a = t, b = t - 1.0, c = t - 2.0, d = t - 3.0;
  w0 = -b * c * d / 6.0, w1 = a * c * d / 2.0, w2 = -a * b * d / 2.0, w3 = a * b * c / 6.0;
}
inline void read_normal_sums(const double* p, double w0, double w1, double w2, double w3, double* sums) {
  for (int s = 0; s < 4; ++s) sums[s] = w0 * p[s] + w1 * p[4 + s] + w2 * p[8 + s] + w3 * p[12 + s];
}
// The stress of normal load fz from its 4 sums I = (I0, I2, It, Iz) at angle (cos, sin) of its
// offset, with c2t = cos 2 theta, s2t = sin 2 theta.
inline Stress normal_stress(const double* I, double fz, double cs, double sn, double c2t, double s2t) {
  return Stress{fz * (I[0] - I[1] * c2t), fz * (I[0] + I[1] * c2t), fz * I[3], -fz * I[1] * s2t, -fz * I[2] * sn, -fz * I[2] * cs};
}
}  // namespace

// Four doubles in one vector register (GCC vector extension: AVX in the x86-64-v3/v4 clones);
// QuadIn reads them from any double array (unaligned, aliasing doubles).
typedef double Quad __attribute__((vector_size(32)));
typedef double QuadIn __attribute__((vector_size(32), aligned(8), may_alias));
#define DEPOSTRESS_QUAD_AT(p) (*reinterpret_cast<const QuadIn*>(p))
// Eight doubles (one AVX-512 register in the x86-64-v4 clone): two nodes' 4 sums at a time.
typedef double Oct __attribute__((vector_size(64)));
typedef double OctIn __attribute__((vector_size(64), aligned(8), may_alias));
#define DEPOSTRESS_OCT_AT(p) (*reinterpret_cast<const OctIn*>(p))

// In blocks of loads, per block: (1) SIMD over loads, each load's sqrt(r) and its angle terms as
// two coefficient vectors over the 4 sums (I0, I2, It, Iz), shared by every depth of the column;
// then per depth (2) SIMD over loads, the node index and the Lagrange weights (u = sqrt(r) /
// (du sqrt(delta)): one multiply); (3) load by load, the 16 consecutive doubles of its 4 nodes
// as two 8-lane vectors, weighted (2 vector FMAs) and accumulated against the coefficients
// (2 vector FMAs; 6 in 4-lane vectors, 1.1x the time; one SIMD pass over loads would gather 16
// scattered doubles per load instead).
DEPOSTRESS_SIMD_CLONES
void StackDepthTable::normal_sums(const StackDepthTable* const* tables, int n_tables, double x, double y, long n,
                                  const double* px, const double* py, const double* fz, Stress* out) {
  for (int d = 0; d < n_tables; ++d) out[d] = Stress{};
  constexpr long kLoads = 128;  // a block: its passes stay in L1
  // sxx = A0 - A1, syy = A0 + A1, szx = -A2, szz = A3 with A = sum coef_a * I; sxy = -B1,
  // syz = -B2 with B = sum coef_b * I (I = (I0, I2, It, Iz)).
  alignas(64) double ca[kLoads][4], cb[kLoads][4], sr[kLoads], w[4][kLoads];
  alignas(64) int node[kLoads];
  for (long k0 = 0; k0 < n; k0 += kLoads) {
    const long m = std::min(kLoads, n - k0);
#pragma omp simd
    for (long j = 0; j < m; ++j) {
      const double dx = x - px[k0 + j], dy = y - py[k0 + j];
      const double r = std::sqrt(dx * dx + dy * dy);
      sr[j] = std::sqrt(r);
      const double inv_r = r > 0.0 ? 1.0 / r : 0.0;
      const double c = r > 0.0 ? dx * inv_r : 1.0, s = dy * inv_r, f = fz[k0 + j];
      ca[j][0] = f, ca[j][1] = f * (c * c - s * s), ca[j][2] = f * c, ca[j][3] = f;
      cb[j][0] = 0.0, cb[j][1] = f * (2.0 * c * s), cb[j][2] = f * s, cb[j][3] = 0.0;
    }
    for (int d = 0; d < n_tables; ++d) {
      const StackDepthTable& t = *tables[d];
      if (t.q_.empty()) continue;
      const double* q = t.q_.data();
      const double scale = t.u_per_sqrt_r_;
      const int last = t.nq_ - 4;  // first node of the last full stencil (indices in q_, mirror = 0)
#pragma omp simd
      for (long j = 0; j < m; ++j) {
        const double u = sr[j] * scale;
        const int i = std::min(static_cast<int>(u), last);  // q_ index of node floor(u) - 1
        sqrt_node_weights(u - i + 1.0, w[0][j], w[1][j], w[2][j], w[3][j]);
        node[j] = 4 * i;
      }
      // Eight lanes: the low half carries nodes 0 and 2 of a load's stencil, the high half nodes
      // 1 and 3 (v = [w0 w0 w0 w0 w1 w1 w1 w1] q[0..7] + [w2 .. w3 ..] q[8..15]); the halves are
      // added once at the end (sum of both = the 4 interpolated sums against the coefficients).
      // Two accumulator pairs: consecutive loads do not wait on one FMA chain.
      Oct a0 = {0, 0, 0, 0, 0, 0, 0, 0}, a1 = a0, b0 = a0, b1 = a0;
      const auto add = [&](long k, Oct& a, Oct& b) {
        const double* p = q + node[k];
        const double w0 = w[0][k], w1 = w[1][k], w2 = w[2][k], w3 = w[3][k];
        const Oct w01 = {w0, w0, w0, w0, w1, w1, w1, w1}, w23 = {w2, w2, w2, w2, w3, w3, w3, w3};
        const Oct v = w01 * DEPOSTRESS_OCT_AT(p) + w23 * DEPOSTRESS_OCT_AT(p + 8);
        const Quad ck = DEPOSTRESS_QUAD_AT(ca[k]), bk = DEPOSTRESS_QUAD_AT(cb[k]);
        a += __builtin_shufflevector(ck, ck, 0, 1, 2, 3, 0, 1, 2, 3) * v;
        b += __builtin_shufflevector(bk, bk, 0, 1, 2, 3, 0, 1, 2, 3) * v;
      };
      long j = 0;
      for (; j + 1 < m; j += 2) add(j, a0, b0), add(j + 1, a1, b1);
      if (j < m) add(j, a0, b0);
      const Oct a8 = a0 + a1, b8 = b0 + b1;
      const Quad a = __builtin_shufflevector(a8, a8, 0, 1, 2, 3) + __builtin_shufflevector(a8, a8, 4, 5, 6, 7);
      const Quad b = __builtin_shufflevector(b8, b8, 0, 1, 2, 3) + __builtin_shufflevector(b8, b8, 4, 5, 6, 7);
      out[d] += Stress{a[0] - a[1], a[0] + a[1], a[3], -b[1], -b[2], -a[2]};
    }
  }
}

Stress StackDepthTable::normal_sum(double x, double y, long n, const double* px, const double* py, const double* fz) const {
  const StackDepthTable* self = this;
  Stress s;
  normal_sums(&self, 1, x, y, n, px, py, fz, &s);
  return s;
}

// One load (the FFT planes' near fields): normal_sum's three passes without the blocks.
Stress StackDepthTable::normal_one(double dx, double dy, double fz) const {
  if (q_.empty()) return Stress{};
  const double r = std::sqrt(dx * dx + dy * dy);
  const double u = std::sqrt(r) * u_per_sqrt_r_;
  const int i = std::min(static_cast<int>(u), nq_ - 4);
  double w0, w1, w2, w3, I[4];
  sqrt_node_weights(u - i + 1.0, w0, w1, w2, w3);
  read_normal_sums(q_.data() + 4 * i, w0, w1, w2, w3, I);
  const double inv_r = r > 0.0 ? 1.0 / r : 0.0;
  const double cs = r > 0.0 ? dx * inv_r : 1.0, sn = dy * inv_r, c2t = cs * cs - sn * sn, s2t = 2.0 * cs * sn;
  return normal_stress(I, fz, cs, sn, c2t, s2t);
}

Stress StackDepthTable::normal_loads_correction(double x, double y, double z, long n, const double* px, const double* py,
                                                const double* fz) const {
  if (z != depth_) throw std::invalid_argument("StackDepthTable: asked at another depth than its own");
  double r2 = 0.0;
#pragma omp simd reduction(max : r2)
  for (long k = 0; k < n; ++k) r2 = std::max(r2, (x - px[k]) * (x - px[k]) + (y - py[k]) * (y - py[k]));
  if (r2 <= r_max_ * r_max_) return normal_sum(x, y, n, px, py, fz);
  return PointLoadCorrection::normal_loads_correction(x, y, z, n, px, py, fz);
}

namespace {
// normal_one at the n <= 64 nodes of a row (StackDepthTable::add_normal_row): (1) SIMD over
// nodes, radius, angle terms, node index and Lagrange weights; (2) node by node, the 4 sums from
// the 16 consecutive doubles of its 4 nodes (4 vector FMAs) and the six components.
constexpr int kRow = 64;
DEPOSTRESS_SIMD_CLONES
void normal_row(const double* q, int last, double u_per_sqrt_r, double fz, int n, const double* dx, double dy,
                const double* mask, double* out, std::size_t stride) {
  alignas(64) double c2t[kRow], s2t[kRow], cs[kRow], sn[kRow], w0[kRow], w1[kRow], w2[kRow], w3[kRow];
  alignas(64) int node[kRow];
#pragma omp simd
  for (int k = 0; k < n; ++k) {
    const double r = std::sqrt(dx[k] * dx[k] + dy * dy);
    const double u = std::sqrt(r) * u_per_sqrt_r;
    const int i = std::min(static_cast<int>(u), last);
    double a, b, c, d;
    sqrt_node_weights(u - i + 1.0, a, b, c, d);
    w0[k] = a, w1[k] = b, w2[k] = c, w3[k] = d;
    node[k] = 4 * i;
    const double inv_r = r > 0.0 ? 1.0 / r : 0.0;
    const double co = r > 0.0 ? dx[k] * inv_r : 1.0, si = dy * inv_r;
    cs[k] = co, sn[k] = si, c2t[k] = co * co - si * si, s2t[k] = 2.0 * co * si;
  }
  for (int k = 0; k < n; ++k) {
    const double* p = q + node[k];
    const Quad I = w0[k] * DEPOSTRESS_QUAD_AT(p) + w1[k] * DEPOSTRESS_QUAD_AT(p + 4) + w2[k] * DEPOSTRESS_QUAD_AT(p + 8) +
                   w3[k] * DEPOSTRESS_QUAD_AT(p + 12);
    const double sums[4] = {I[0], I[1], I[2], I[3]};
    const Stress c = normal_stress(sums, mask[k] * fz, cs[k], sn[k], c2t[k], s2t[k]);
    for (int comp = 0; comp < 6; ++comp) out[comp * stride + k] += c.data()[comp];
  }
}
}  // namespace

void StackDepthTable::add_normal_row(double fz, int n, const double* dx, double dy, double z, const double* mask,
                                     double* out, std::size_t stride) const {
  if (v_.empty() || q_.empty()) return;  // no layers: no correction
  if (z != depth_) throw std::invalid_argument("StackDepthTable: asked at another depth than its own");
  double r2_far = 0.0;  // the farthest node the row keeps
  for (int k = 0; k < std::min(n, kRow); ++k)
    if (mask[k] != 0.0) r2_far = std::max(r2_far, dx[k] * dx[k] + dy * dy);
  if (n > kRow || r2_far > r_max_ * r_max_) {
    PointLoadCorrection::add_normal_row(fz, n, dx, dy, z, mask, out, stride);
    return;
  }
  normal_row(q_.data(), nq_ - 4, u_per_sqrt_r_, fz, n, dx, dy, mask, out, stride);
}

Stress StackDepthTable::correction(const Vec3& f, double x, double y, double z) const {
  if (v_.empty()) return Stress{};  // no layers: no correction
  if (z != depth_) throw std::invalid_argument("StackDepthTable: asked at another depth than its own");
  // The hot path of FFT planes' near fields, lines and probes: no hypot (r is never near overflow)
  // and the normal-load sums alone when there is no tangential part.
  const double r2 = x * x + y * y, r = std::sqrt(r2);
  if (r > r_max_) {
    const double nu = stack_->surface_poisson();
    if (stack_->base == StackBase::RigidBonded) return point_load(f, x, y, z, nu) * -1.0;
    Stress c = stack_point_load(f, 0.0, PatchProfile::Uniform, x, y, z, *stack_);
    c += point_load(f, x, y, z, nu) * -1.0;
    return c;
  }
  const bool tangential = ns_ == 13 && (f.x() != 0.0 || f.y() != 0.0);
  if (!tangential) return normal_one(x, y, f.z());
  // Nodes below r = 0 by parity (J0, J2 sums even in r, J1, J3 odd; asinh is odd too).
  double wr[4];
  const double t = r / delta_nodes_;
  const double u = std::log(t + std::sqrt(t * t + 1.0)) / dr_;  // asinh(t) / dr
  const int i0 = std::min(static_cast<int>(u) - 1, nr_ - 4);    // u >= 0: truncation = floor
  lagrange4(u - i0, wr);
  double v[13] = {};
  for (int a = 0; a < 4; ++a) {
    const int i = i0 + a;
    const double* p = &v_[static_cast<std::size_t>(std::abs(i)) * ns_];
    const bool mirrored = i < 0;
    for (int s = 0; s < 13; ++s) v[s] += (mirrored && kSumOrder[s] % 2 ? -wr[a] : wr[a]) * p[s];
  }
  return sums_of(v, 13).stress(f, x, y);
}

StackTables::StackTables(const LayerStack& stack, bool tangential) : stack_(stack), tangential_(tangential) {}

std::pair<int, int> StackTables::key_of(double depth, double reach, double* r_max) const {
  // The table answering a request is a function of the request alone (a resumed run evaluates a
  // frame exactly as the run that never stopped): its grid's nodes from the octave of delta
  // (delta_nodes = 2^floor(log2 delta) m), its reach on the ladder delta_nodes 2^k, the smallest
  // one covering `reach`. A bonded rigid base caps every table at 16 D by itself (the field
  // beyond is negligible): one level for all beyond. No layers: one empty table per depth.
  if (stack_.layers.empty()) return {0, 0};
  const int octave = static_cast<int>(std::floor(std::log2(stack_correction_length(stack_, depth))));
  const double delta_nodes = std::ldexp(1.0, octave);
  int level = std::max(0, static_cast<int>(std::ceil(std::log2(std::max(reach, 1e-300) / delta_nodes))));
  *r_max = delta_nodes * std::ldexp(1.0, level);
  if (stack_.base == StackBase::RigidBonded && *r_max >= 16.0 * stack_.depth()) level = kCappedLevel, *r_max = 16.0 * stack_.depth();
  return {octave, level};
}

void StackTables::prepare(const std::vector<std::pair<double, double>>& requests) {
  const std::lock_guard<std::mutex> lock(mutex_);
  std::map<std::pair<int, int>, std::vector<double>> missing;  // per grid: the depths to make
  std::map<std::pair<int, int>, double> reach_of;
  for (const auto& [depth, reach] : requests) {
    double r_max = 0.0;
    const std::pair<int, int> key = key_of(depth, reach, &r_max);
    if (tables_.count({depth, key.second})) continue;
    std::vector<double>& d = missing[key];
    if (std::find(d.begin(), d.end(), depth) == d.end()) d.push_back(depth);
    reach_of[key] = r_max;
  }
  for (auto& [key, depths] : missing) {
    if (stack_.layers.empty()) {
      for (double z : depths) tables_[{z, key.second}] = std::make_unique<StackDepthTable>(stack_, z, tangential_);
      continue;
    }
    std::sort(depths.begin(), depths.end());  // the same pass for the same requests in any order
    auto& grid = grids_[key];
    if (!grid) grid = std::make_unique<StackTableGrid>(stack_, std::ldexp(1.0, key.first), reach_of[key]);
    std::vector<std::unique_ptr<StackDepthTable>> made = StackDepthTable::make(*grid, depths, tangential_);
    for (std::size_t d = 0; d < depths.size(); ++d) tables_[{depths[d], key.second}] = std::move(made[d]);
  }
}

const StackDepthTable& StackTables::at(double depth, double reach) {
  prepare({{depth, reach}});
  double r_max = 0.0;
  const int level = key_of(depth, reach, &r_max).second;
  const std::lock_guard<std::mutex> lock(mutex_);
  return *tables_.at({depth, level});
}

double StackTables::build_seconds() const {
  double s = 0.0;
  for (const auto& [key, t] : tables_) s += t->build_seconds();
  return s;
}

std::vector<const StackDepthTable*> StackTables::tables_for(const ContactLoads& loads, const std::vector<Vec3>& points) {
  // Each depth's table reaches the farthest corner of the loads' bounding box (and of the reach
  // box) from its points.
  std::map<double, double> reach;
  if (!loads.empty()) {
    double x0 = loads[0].position.x(), x1 = x0, y0 = loads[0].position.y(), y1 = y0;
    if (has_reach_box_) x0 = std::min(x0, box_[0]), x1 = std::max(x1, box_[1]), y0 = std::min(y0, box_[2]), y1 = std::max(y1, box_[3]);
    for (const ContactLoad& l : loads)
      x0 = std::min(x0, l.position.x()), x1 = std::max(x1, l.position.x()), y0 = std::min(y0, l.position.y()),
      y1 = std::max(y1, l.position.y());
    for (const Vec3& p : points) {
      double& r = reach[p.z()];
      r = std::max(r, std::hypot(std::max(std::abs(p.x() - x0), std::abs(p.x() - x1)), std::max(std::abs(p.y() - y0), std::abs(p.y() - y1))));
    }
  }
  std::vector<const StackDepthTable*> table(points.size());
  std::map<double, const StackDepthTable*> of_depth;
  std::vector<std::pair<double, double>> requests;
  for (const auto& [z, r] : reach) requests.emplace_back(z, std::max(r, 1e-3));
  prepare(requests);  // the depths of one octave in one pass
  for (const auto& [z, r] : reach) of_depth[z] = &at(z, std::max(r, 1e-3));
  for (std::size_t i = 0; i < points.size(); ++i) table[i] = of_depth.at(points[i].z());
  return table;
}

std::vector<Stress> StackTables::evaluate(const ContactLoads& loads, const std::vector<Vec3>& points, bool half_space) {
  if (!tangential_)
    for (const ContactLoad& l : loads)
      if (l.force.x() != 0.0 || l.force.y() != 0.0)
        throw std::invalid_argument("StackTables: tangential load on normal-load tables");
  if (loads.empty()) return std::vector<Stress>(points.size());
  const std::vector<const StackDepthTable*> table = tables_for(loads, points);
  const double nu = stack_.surface_poisson();
  if (!has_tangential_loads(loads)) {  // the half-space's SIMD sums, then the tables' (normal_sum)
    std::vector<Stress> out = half_space ? superpose_point_loads(loads, points, nu) : std::vector<Stress>(points.size());
    const NormalLoads l(loads);
    const long n = static_cast<long>(points.size());
#pragma omp parallel for schedule(static) if (n * l.n >= 50 * parallel_threshold())
    for (long i = 0; i < n; ++i) out[i] += table[i]->normal_sum(points[i].x(), points[i].y(), l.n, l.x.data(), l.y.data(), l.fz.data());
    return out;
  }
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

std::vector<Stress> StackTables::correction_in_columns(const ContactLoads& loads, const std::vector<Vec3>& points,
                                                       std::size_t n_columns) {
  if (n_columns == 0 || points.size() % n_columns != 0)
    throw std::invalid_argument("StackTables: points in columns must be n_columns per depth");
  const std::size_t nd = points.size() / n_columns;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Vec3& top = points[i % n_columns];
    if (points[i].x() != top.x() || points[i].y() != top.y())
      throw std::invalid_argument("StackTables: the points of a column must share x and y");
  }
  if (loads.empty() || has_tangential_loads(loads)) return evaluate(loads, points, /*half_space =*/false);
  const std::vector<const StackDepthTable*> table = tables_for(loads, points);  // every depth in one prepare
  const NormalLoads l(loads);
  std::vector<Stress> out(points.size());
  const long nc = static_cast<long>(n_columns);
#pragma omp parallel if (static_cast<long>(points.size()) * l.n >= 50 * parallel_threshold())
  {
    std::vector<const StackDepthTable*> t(nd);
    std::vector<Stress> s(nd);
#pragma omp for schedule(static)
    for (long c = 0; c < nc; ++c) {
      for (std::size_t d = 0; d < nd; ++d) t[d] = table[d * n_columns + static_cast<std::size_t>(c)];
      StackDepthTable::normal_sums(t.data(), static_cast<int>(nd), points[c].x(), points[c].y(), l.n, l.x.data(), l.y.data(),
                                   l.fz.data(), s.data());
      for (std::size_t d = 0; d < nd; ++d) out[d * n_columns + static_cast<std::size_t>(c)] = s[d];
    }
  }
  return out;
}

std::vector<Stress> StackTables::patch_correction(const ContactLoads& loads, const std::vector<Vec3>& points, PatchProfile profile) {
  if (loads.empty()) return std::vector<Stress>(points.size());
  const std::vector<const StackDepthTable*> table = tables_for(loads, points);
  const double nu = stack_.surface_poisson();
  PatchKernelOptions po;
  po.profile = profile;
  std::vector<Stress> out(points.size());
  const long n = static_cast<long>(points.size());
#pragma omp parallel for schedule(static)
  for (long i = 0; i < n; ++i) {
    const Vec3& p = points[i];
    const double delta = stack_correction_length(stack_, p.z());
    Stress s;
    for (const ContactLoad& l : loads) {
      const double dx = p.x() - l.position.x(), dy = p.y() - l.position.y(), a = l.contact_radius;
      // The averaged table holds to 6.3e-6 of the mean pressure up to a = delta (tested); a wider
      // patch by the Hankel quadrature (its correction: the stack's patch minus the half-space's).
      if (a <= delta) {
        s += table[i]->patch_correction(l.force, a, profile, dx, dy, p.z());
      } else {
        s += stack_point_load(l.force, a, profile, dx, dy, p.z(), stack_);
        s += patch_load(l.force, a, dx, dy, p.z(), nu, po) * -1.0;
      }
    }
    out[i] = s;
  }
  return out;
}

}  // namespace depostress
