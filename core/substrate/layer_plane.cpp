#include "substrate/layer_plane.h"

#include "common/lagrange.h"
#include "substrate/real_fft2d.h"

#include "substrate/point_kernels.h"


#include <algorithm>
#include <array>
#include <cmath>
#include <complex>
#include <limits>
#include <map>
#include <numbers>
#include <stdexcept>
#include <string>

namespace depostress {

namespace {

constexpr int kComponents = 6;
constexpr int kForces = 3;

double max_component(const Stress& s) {
  double m = 0.0;
  for (int c = 0; c < 6; ++c) m = std::max(m, std::abs(s.data()[c]));
  return m;
}

// hybrid: the kernel is layer - half-space (the correction plane's). For the image-radius scan
// alone, which compares it with a level of 1e-4 - 1e-3 of the peak: 8 Gauss nodes per panel,
// not 16 (half the cost; the two agree to 1e-10 of the peak and 3e-9 of the value: bonded and
// smooth bases, normal and tangential loads, z = 0.02-1 H, r = 0.2-400 H), so a radius could move
// only where the kernel lies that close to the level.
Stress kernel(const Vec3& f, double x, double y, double z, const LayerSpec& layer, bool hybrid) {
  LayerPointOptions o;
  o.nodes_per_panel = 8;
  Stress s = layer_point_load(f, 0.0, PatchProfile::Uniform, x, y, z, layer, o);
  if (hybrid) s += point_load(f, x, y, z, layer.nu) * -1.0;
  return s;
}

// Distance beyond which the plane's unit point-load kernel at depth z stays below tol / 4 of the
// peak (peak = 3 / (2 pi max(z, l)^2), the half-space's axial sigma_zz, l = max(h, smallest
// patch radius); the 4 leaves room for
// the several nearest images): scanned outwards on radii growing by 6 %, directions 0 and 45
// degrees, normal (and tangential) unit loads, until the kernel has stayed below for a factor
// 1.5 in r (the smooth base's membrane tail and the half-space's can cancel over a short range).
double image_radius(const LayerSpec& layer, double z, double h, double tol, bool tangential, bool hybrid) {
  const double H = layer.thickness;
  const double ze = std::max(z, h);
  const double level = 0.25 * tol * 3.0 / (2.0 * std::numbers::pi * ze * ze);
  double first_below = 0.0;
  bool below = false;
  for (double r = std::min(0.5 * H, 2.0 * ze); r < 400.0 * H; r *= 1.06) {
    // The normal load's field is axisymmetric: at (r, 0) xx, yy, zx are its rr, tt, rz parts, and
    // at 45 degrees xx = yy = (rr + tt) / 2, xy = (rr - tt) / 2, yz = zx = rz / sqrt 2.
    const Stress n = kernel(Vec3(0, 0, 1), r, 0.0, z, layer, hybrid);
    double v = std::max({max_component(n), 0.5 * std::abs(n.xx + n.yy), 0.5 * std::abs(n.xx - n.yy)});
    if (tangential)
      for (double th : {0.0, 0.25 * std::numbers::pi})
        v = std::max(v, max_component(kernel(Vec3(1, 0, 0), r * std::cos(th), r * std::sin(th), z, layer, hybrid)));
    if (v < level) {
      if (!below) first_below = r, below = true;
      if (r > 1.5 * first_below) return first_below;
    } else {
      below = false;
    }
  }
  throw std::invalid_argument("LayerFftPlane: the layer kernel does not fall below the image tolerance within 400 H");
}

}  // namespace

struct LayerFftPlane::Impl {
  LayerSpec layer;
  LayerPlaneOptions opt;
  bool hybrid = false;      // internal half-space FftPlane + correction
  bool correction = false;  // the spectral part is layer - half-space
  std::unique_ptr<FftPlane> halfspace;
  int px = 0, py = 0, pxc = 0;
  double margin = 0.0, image_r = 0.0;
  std::unique_ptr<RealFft2d> fft;
  // Transfer functions times 1 / (g^(k) px py), band-limited; one double per entry, real or
  // imaginary as `imaginary` says.
  std::vector<double> transfer[kComponents * kForces];
  bool imaginary[kComponents * kForces] = {};
  std::vector<double> kx, ky;  // per spectrum column / row
  std::vector<unsigned char> in_band;
  std::vector<std::complex<double>> load_hat[kForces];
  int last_passes = 0;
};

LayerFftPlane::LayerFftPlane(const PlaneGrid& g, const LayerSpec& layer, const LayerPlaneOptions& o)
    : impl_(std::make_unique<Impl>()), grid_(g) {
  Impl& m = *impl_;
  m.layer = layer, m.opt = o;
  if (!std::isfinite(layer.thickness) || !(layer.thickness > 0.0))
    throw std::invalid_argument("LayerFftPlane: a finite layer thickness > 0 is needed (the half-space: FftPlane)");
  if (!(g.depth >= 0.0) || g.depth > layer.thickness * (1.0 + 1e-12))
    throw std::invalid_argument("LayerFftPlane: depth " + std::to_string(g.depth) + " outside the layer [0, " +
                                std::to_string(layer.thickness) + "]");
  if (o.tangential && layer.base == LayerSpec::Base::Smooth)
    throw std::invalid_argument(
        "LayerFftPlane: tangential loads on a smooth base leave a 1/r membrane field that no affordable FFT "
        "period bounds; plan with tangential = false (normal loads) or use superpose_layer_loads");
  const double h = std::max(g.hx, g.hy);
  m.margin = o.load_margin < 0.0 ? 4.0 * h : o.load_margin;
  m.correction = o.correction_only || g.depth < o.spectral_min_depth * h;
  m.hybrid = m.correction && !o.correction_only;
  if (m.hybrid) {
    if (!(g.depth > 0.0)) throw std::invalid_argument("LayerFftPlane: depth must be > 0 (the half-space FftPlane's rule)");
    PatchKernelOptions po{o.profile, kMapPatchTolerance};
    m.halfspace = std::make_unique<FftPlane>(g, layer.nu, o.halfspace_correction_radius, o.patches ? &po : nullptr);
  }
  const double peak_length = std::max(h, o.patches ? o.min_contact_radius : 0.0);
  m.image_r = image_radius(layer, std::min(g.depth, layer.thickness), peak_length, o.image_tolerance, o.tangential,
                           m.correction);
  // Periodic: the period covers the plane, the load margin and the images' reach.
  m.fft = std::make_unique<RealFft2d>(static_cast<int>(std::ceil(((g.nx - 1) * g.hx + m.margin + m.image_r) / g.hx)) + 1,
                                      static_cast<int>(std::ceil(((g.ny - 1) * g.hy + m.margin + m.image_r) / g.hy)) + 1);
  m.px = m.fft->nx(), m.py = m.fft->ny(), m.pxc = m.fft->nxc();
  const std::size_t n_real = m.fft->n_real(), n_spec = m.fft->n_spec();

  m.kx.resize(m.pxc), m.ky.resize(m.py);
  for (int i = 0; i < m.pxc; ++i) m.kx[i] = 2.0 * std::numbers::pi * i / (m.px * g.hx);
  for (int j = 0; j < m.py; ++j) m.ky[j] = 2.0 * std::numbers::pi * (j <= m.py / 2 ? j : j - m.py) / (m.py * g.hy);
  const double tau_x = o.beta * g.hx * g.hx, tau_y = o.beta * g.hy * g.hy;
  const double g0 = 4.0 * std::numbers::pi * std::sqrt(tau_x * tau_y);
  for (auto& t : m.transfer) t.assign(n_spec, 0.0);
  m.in_band.assign(n_spec, 0);
  // Which part each pair carries (layer_kernels.h): normal xx, yy, zz, xy real, yz, zx imaginary;
  // tangential the other way round.
  for (int c = 0; c < kComponents; ++c)
    for (int f = 0; f < kForces; ++f) {
      const bool shear = c == 4 || c == 5;
      m.imaginary[c * kForces + f] = (f == 2) ? shear : !shear;
    }
  const double scale = 1.0 / static_cast<double>(n_real);
  for (int j = 0; j < m.py; ++j)
    for (int i = 0; i < m.pxc; ++i) {
      const double kx = m.kx[i], ky = m.ky[j];
      const double bx = kx * g.hx / std::numbers::pi, by = ky * g.hy / std::numbers::pi;
      if (bx * bx + by * by > o.band * o.band) continue;
      const std::size_t q = static_cast<std::size_t>(j) * m.pxc + i;
      m.in_band[q] = 1;
      LayerTransfer T = layer_transfer(kx, ky, g.depth, layer);
      if (m.correction) {
        const LayerTransfer Th = layer_transfer(kx, ky, g.depth, {std::numeric_limits<double>::infinity(), layer.nu, layer.base});
        for (int c = 0; c < kComponents; ++c)
          for (int f = 0; f < kForces; ++f) T.t[c][f] -= Th.t[c][f];
      }
      const double w = scale / (g0 * std::exp(-tau_x * kx * kx - tau_y * ky * ky));
      for (int c = 0; c < kComponents; ++c)
        for (int f = 0; f < kForces; ++f) {
          const int p = c * kForces + f;
          m.transfer[p][q] = w * (m.imaginary[p] ? T.t[c][f].imag() : T.t[c][f].real());
        }
    }
  for (auto& lh : m.load_hat) lh.resize(n_spec);
}

LayerFftPlane::~LayerFftPlane() = default;

int LayerFftPlane::fft_nx() const { return impl_->px; }
int LayerFftPlane::fft_ny() const { return impl_->py; }
double LayerFftPlane::image_distance() const { return impl_->image_r; }
bool LayerFftPlane::hybrid() const { return impl_->hybrid; }
int LayerFftPlane::spreading_passes() const { return impl_->last_passes; }
bool LayerFftPlane::correction_only() const { return impl_->correction && !impl_->hybrid; }
double LayerFftPlane::band_error_estimate() const {
  const double kc = impl_->opt.band * std::numbers::pi / std::max(grid_.hx, grid_.hy);
  const double d = impl_->correction ? 2.0 * impl_->layer.thickness - grid_.depth : grid_.depth;
  return 0.5 * kc * d * kc * d * std::exp(-kc * d);
}
std::size_t LayerFftPlane::memory_bytes() const {
  const std::size_t n_spec = static_cast<std::size_t>(impl_->pxc) * impl_->py;
  return (kComponents * kForces * 8 + kForces * 16 + 16 + 1) * n_spec + static_cast<std::size_t>(impl_->px) * impl_->py * 8;
}

std::vector<Stress> LayerFftPlane::evaluate(const ContactLoads& loads) {
  Impl& m = *impl_;
  const bool patches = m.opt.patches;
  const PatchProfile profile = m.opt.profile;
  const PlaneGrid& g = grid_;
  const std::size_t n_real = static_cast<std::size_t>(m.px) * m.py;
  const std::size_t n_spec = static_cast<std::size_t>(m.pxc) * m.py;
  const double x_lo = g.x0 - m.margin, x_hi = g.x0 + (g.nx - 1) * g.hx + m.margin;
  const double y_lo = g.y0 - m.margin, y_hi = g.y0 + (g.ny - 1) * g.hy + m.margin;

  // Point loads in one spreading pass; patches either in groups of equal (binned) radius (one
  // pass each, times P(kappa a_group)) or, when that needs more passes, by the Taylor series of
  // the profile transform, P(kappa a) = sum_m p_m (kappa a)^{2m}: pass m spreads F (a/a_max)^{2m}
  // and is multiplied by p_m (kappa a_max)^{2m}, M terms for |p_M| x^{2M} < 1e-11 at the band's
  // largest x = kappa a_max.
  std::vector<const ContactLoad*> points, patch_loads;
  std::map<double, std::vector<const ContactLoad*>> groups;
  bool active[kForces] = {false, false, false};
  double a_max = 0.0;
  for (const ContactLoad& l : loads) {
    const double x = l.position.x(), y = l.position.y();
    if (!(x >= x_lo && x <= x_hi && y >= y_lo && y <= y_hi))
      throw std::invalid_argument("LayerFftPlane: a load at (" + std::to_string(x) + ", " + std::to_string(y) +
                                  ") lies beyond the plane's load margin");
    if (!m.opt.tangential && (l.force.x() != 0.0 || l.force.y() != 0.0))
      throw std::invalid_argument("LayerFftPlane: tangential load on a plane planned for normal loads only");
    for (int f = 0; f < kForces; ++f) active[f] = active[f] || l.force[f] != 0.0;
    if (!(patches && l.contact_radius > 0.0)) {
      points.push_back(&l);
      continue;
    }
    patch_loads.push_back(&l);
    a_max = std::max(a_max, l.contact_radius);
    const double key = m.opt.radius_bin > 0.0
                           ? static_cast<double>(std::lround(std::log(l.contact_radius) / std::log1p(m.opt.radius_bin)))
                           : l.contact_radius;
    groups[key].push_back(&l);
  }
  std::vector<double> taylor;  // p_m
  if (!patch_loads.empty()) {
    const double x = m.opt.band * std::numbers::pi / std::min(g.hx, g.hy) * a_max;
    for (int k = 0; k < 200; ++k) {
      const double p = profile == PatchProfile::Uniform
                           ? std::pow(-0.25, k) / (std::tgamma(k + 1.0) * std::tgamma(k + 2.0))
                           : 3.0 * std::pow(-1.0, k) * 2.0 * (k + 1.0) / std::tgamma(2.0 * k + 4.0);
      taylor.push_back(p);
      if (k > x && std::abs(p) * std::pow(x, 2.0 * k) < 1e-11) break;
    }
  }
  const bool use_moments = m.opt.patch_spectrum == LayerPlaneOptions::PatchSpectrum::Moments ||
                           (m.opt.patch_spectrum == LayerPlaneOptions::PatchSpectrum::Auto && taylor.size() < groups.size());
  struct Pass {
    const std::vector<const ContactLoad*>* members;
    int moment;  // -1: a group (or the point loads) with radius `a`
    double a;
  };
  std::vector<Pass> passes;
  if (!points.empty()) passes.push_back({&points, -1, 0.0});
  if (use_moments) {
    for (int k = 0; k < static_cast<int>(taylor.size()); ++k) passes.push_back({&patch_loads, k, a_max});
  } else {
    for (const auto& [key, members] : groups) {
      double a_mean = 0.0;
      for (const ContactLoad* l : members) a_mean += l->contact_radius;
      passes.push_back({&members, -1, a_mean / static_cast<double>(members.size())});
    }
  }

  for (auto& lh : m.load_hat) std::fill(lh.begin(), lh.end(), std::complex<double>(0.0, 0.0));
  const int W = m.opt.spread_half_width;
  const double tau_x = m.opt.beta * g.hx * g.hx, tau_y = m.opt.beta * g.hy * g.hy;
  std::vector<double> grid[kForces];
  for (auto& gr : grid) gr.resize(n_real);
  std::vector<double> wx(2 * W), wy(2 * W);
  std::vector<int> ix(2 * W), iy(2 * W);
  std::complex<double>* spec = m.fft->spec();
  std::vector<double> multiplier(n_spec, 0.0);  // zero outside the band
  for (const Pass& pass : passes) {
    for (int f = 0; f < kForces; ++f)
      if (active[f]) std::fill(grid[f].begin(), grid[f].end(), 0.0);
    for (const ContactLoad* l : *pass.members) {
      const double u = (l->position.x() - g.x0) / g.hx, v = (l->position.y() - g.y0) / g.hy;
      const int iu = static_cast<int>(std::floor(u)), iv = static_cast<int>(std::floor(v));
      const double weight = pass.moment > 0 ? std::pow(l->contact_radius / pass.a, 2.0 * pass.moment) : 1.0;
      for (int k = 0; k < 2 * W; ++k) {
        const int ni = iu - W + 1 + k, nj = iv - W + 1 + k;
        const double dx = (ni - u) * g.hx, dy = (nj - v) * g.hy;
        wx[k] = std::exp(-dx * dx / (4.0 * tau_x)), wy[k] = weight * std::exp(-dy * dy / (4.0 * tau_y));
        ix[k] = ((ni % m.px) + m.px) % m.px, iy[k] = ((nj % m.py) + m.py) % m.py;
      }
      for (int f = 0; f < kForces; ++f) {
        if (!active[f] || l->force[f] == 0.0) continue;
        double* gr = grid[f].data();
        for (int b = 0; b < 2 * W; ++b) {
          const double fb = l->force[f] * wy[b];
          double* row = gr + static_cast<std::size_t>(iy[b]) * m.px;
          for (int a = 0; a < 2 * W; ++a) row[ix[a]] += fb * wx[a];
        }
      }
    }
    const bool plain = pass.moment < 0 && pass.a == 0.0;  // point loads: multiplier 1
    if (!plain)
      for (int j = 0; j < m.py; ++j)
        for (int i = 0; i < m.pxc; ++i) {
          const std::size_t q = static_cast<std::size_t>(j) * m.pxc + i;
          if (!m.in_band[q]) continue;
          const double kappa = std::hypot(m.kx[i], m.ky[j]);
          multiplier[q] = pass.moment < 0 ? profile_spectrum(kappa, pass.a, profile)
                                          : taylor[pass.moment] * std::pow(kappa * pass.a, 2.0 * pass.moment);
        }
    for (int f = 0; f < kForces; ++f) {
      if (!active[f]) continue;
      std::copy(grid[f].begin(), grid[f].end(), m.fft->real());
      m.fft->forward();
      std::complex<double>* lh = m.load_hat[f].data();
      if (plain) {
        for (std::size_t q = 0; q < n_spec; ++q) lh[q] += spec[q];
      } else {
        for (std::size_t q = 0; q < n_spec; ++q) lh[q] += multiplier[q] * spec[q];
      }
    }
  }
  m.last_passes = static_cast<int>(passes.size());

  std::vector<Stress> out(static_cast<std::size_t>(g.nx) * g.ny);
  for (int c = 0; c < kComponents; ++c) {
    m.fft->sum_products(active, kForces, [&](int f, bool assign) {
      m.fft->accumulate(m.transfer[c * kForces + f].data(), m.imaginary[c * kForces + f], m.load_hat[f].data(), assign);
    });
    m.fft->inverse();
    m.fft->crop(0, 0, g.nx, g.ny, 1.0, out.data()->data() + c, kComponents);
  }
  if (m.hybrid) {
    const std::vector<Stress> hs = m.halfspace->evaluate(loads);
    for (std::size_t k = 0; k < out.size(); ++k) out[k] += hs[k];
  }
  return out;
}

namespace {
// Lagrange weights on the n nodes 1 - n/2, ..., n/2 (n even) at t in [0, 1) past node 0.
void lagrange_weights(int n, double t, double* w) { depostress::lagrange_weights(n, 1 - n / 2, t, w); }
}  // namespace

struct LayerCorrectionGrid::Impl {
  int order = 6, half = 3;     // Lagrange nodes per direction (spreading and interpolation)
  const PointLoadCorrection* table = nullptr;
  int mx = 1, my = 1;          // coarsening
  double hcx = 0, hcy = 0;     // coarse spacing
  double xc0 = 0, yc0 = 0;     // coarse output node (0, 0)
  int nox = 0, noy = 0;        // coarse output nodes
  double xl0 = 0, yl0 = 0;     // load grid node (0, 0)
  int nlx = 0, nly = 0;        // load grid nodes
  int px = 0, py = 0, pxc = 0; // FFT size
  int forces[3] = {2, 0, 1};
  int n_forces = 1;
  std::unique_ptr<RealFft2d> fft;
  std::vector<std::complex<double>> kernel[kComponents * kForces];  // spectra / (px py)
  std::vector<std::complex<double>> load_hat[kForces];
};

LayerCorrectionGrid::LayerCorrectionGrid(const PlaneGrid& g, const PointLoadCorrection& table,
                                         const LayerCorrectionGridOptions& o)
    : impl_(std::make_unique<Impl>()), grid_(g) {
  Impl& m = *impl_;
  m.table = &table;
  if (const auto* layer = dynamic_cast<const LayerCorrectionTable*>(&table)) {
    const double H = layer->layer().thickness;
    if (!(g.depth >= 0.0) || g.depth > H * (1.0 + 1e-12))
      throw std::invalid_argument("LayerCorrectionGrid: depth " + std::to_string(g.depth) + " outside the layer [0, " +
                                  std::to_string(H) + "]");
  }
  const double H = table.smoothing_length(g.depth);
  m.n_forces = table.tangential() ? 3 : 1;
  if (o.order < 2 || o.order > 12 || o.order % 2 != 0)
    throw std::invalid_argument("LayerCorrectionGrid: order must be even, 2..12");
  m.order = o.order, m.half = o.order / 2;
  const int hw = m.half;
  m.mx = std::max(1, static_cast<int>(std::floor(o.coarse_spacing * H / g.hx + 1e-9)));
  m.my = std::max(1, static_cast<int>(std::floor(o.coarse_spacing * H / g.hy + 1e-9)));
  m.hcx = m.mx * g.hx, m.hcy = m.my * g.hy;
  // Coarse output nodes from hw - 1 coarse spacings before node 0 to hw past the last fine node:
  // every fine node has its `order`-node stencil (fine node i sits at coarse u = i / m + hw - 1).
  m.xc0 = g.x0 - (hw - 1) * m.hcx, m.yc0 = g.y0 - (hw - 1) * m.hcy;
  m.nox = (g.nx - 1) / m.mx + 2 * hw, m.noy = (g.ny - 1) / m.my + 2 * hw;
  const double lx0 = o.has_load_region ? o.load_x_min : g.x0, lx1 = o.has_load_region ? o.load_x_max : g.x0 + (g.nx - 1) * g.hx;
  const double ly0 = o.has_load_region ? o.load_y_min : g.y0, ly1 = o.has_load_region ? o.load_y_max : g.y0 + (g.ny - 1) * g.hy;
  const int ax = std::max(0, static_cast<int>(std::ceil((m.xc0 - lx0) / m.hcx))) + hw - 1;
  const int ay = std::max(0, static_cast<int>(std::ceil((m.yc0 - ly0) / m.hcy))) + hw - 1;
  m.xl0 = m.xc0 - ax * m.hcx, m.yl0 = m.yc0 - ay * m.hcy;
  m.nlx = std::max(2 * hw, static_cast<int>(std::ceil((std::max(lx1, m.xc0) - m.xl0) / m.hcx)) + hw + 1);
  m.nly = std::max(2 * hw, static_cast<int>(std::ceil((std::max(ly1, m.yc0) - m.yl0) / m.hcy)) + hw + 1);
  m.fft = std::make_unique<RealFft2d>(m.nox + m.nlx - 1, m.noy + m.nly - 1);  // linear: no wrap-around
  m.px = m.fft->nx(), m.py = m.fft->ny(), m.pxc = m.fft->nxc();
  const std::size_t n_real = m.fft->n_real(), n_spec = m.fft->n_spec();
  // The kernel at offset (n_x + ax) hcx, (n_y + ay) hcy for n in [-(nl - 1), no - 1], stored
  // circularly (px >= no + nl - 1: no wrap-around reaches an output node).
  std::vector<Stress> samples[kForces];
  for (int fi = 0; fi < m.n_forces; ++fi) samples[fi].resize(n_real);
#pragma omp parallel for schedule(static)
  for (int jy = 0; jy < m.py; ++jy) {
    const int ny = jy < m.noy ? jy : jy - m.py;
    if (ny < -(m.nly - 1)) continue;  // never reaches an output node
    for (int jx = 0; jx < m.px; ++jx) {
      const int nx = jx < m.nox ? jx : jx - m.px;
      if (nx < -(m.nlx - 1)) continue;
      const double dx = (nx + ax) * m.hcx, dy = (ny + ay) * m.hcy;
      for (int fi = 0; fi < m.n_forces; ++fi) {
        Vec3 f(0, 0, 0);
        f[m.forces[fi]] = 1.0;
        samples[fi][static_cast<std::size_t>(jy) * m.px + jx] = table.correction(f, dx, dy, g.depth);
      }
    }
  }
  std::complex<double>* spec = m.fft->spec();
  const double scale = 1.0 / static_cast<double>(n_real);
  for (int fi = 0; fi < m.n_forces; ++fi)
    for (int c = 0; c < kComponents; ++c) {
      for (std::size_t q = 0; q < n_real; ++q) m.fft->real()[q] = samples[fi][q].data()[c];
      m.fft->forward();
      auto& k = m.kernel[c * kForces + m.forces[fi]];
      k.resize(n_spec);
      for (std::size_t q = 0; q < n_spec; ++q) k[q] = scale * spec[q];
    }
  for (int fi = 0; fi < m.n_forces; ++fi) m.load_hat[m.forces[fi]].resize(n_spec);
}

LayerCorrectionGrid::~LayerCorrectionGrid() = default;

int LayerCorrectionGrid::coarsening_x() const { return impl_->mx; }
int LayerCorrectionGrid::coarsening_y() const { return impl_->my; }
int LayerCorrectionGrid::fft_nx() const { return impl_->px; }
int LayerCorrectionGrid::fft_ny() const { return impl_->py; }

std::vector<Stress> LayerCorrectionGrid::evaluate(const ContactLoads& loads) {
  Impl& m = *impl_;
  const PlaneGrid& g = grid_;
  const std::size_t n_real = static_cast<std::size_t>(m.px) * m.py, n_spec = static_cast<std::size_t>(m.pxc) * m.py;
  if (!m.table->tangential())
    for (const ContactLoad& l : loads)
      if (l.force.x() != 0.0 || l.force.y() != 0.0)
        throw std::invalid_argument("LayerCorrectionGrid: tangential load on a normal-load table");
  // Spread the loads inside the load grid (Lagrange, nodes 1 - hw..hw); the rest directly.
  const int hw = m.half, n = m.order;
  bool active[kForces] = {false, false, false};
  std::vector<double> grids[kForces];
  std::vector<const ContactLoad*> outside;
  for (int fi = 0; fi < m.n_forces; ++fi) grids[m.forces[fi]].assign(n_real, 0.0);
  for (const ContactLoad& l : loads) {
    const double u = (l.position.x() - m.xl0) / m.hcx, v = (l.position.y() - m.yl0) / m.hcy;
    const double fu = std::floor(u), fv = std::floor(v);
    if (!(fu >= hw - 1 && fu + hw <= m.nlx - 1 && fv >= hw - 1 && fv + hw <= m.nly - 1)) {
      outside.push_back(&l);
      continue;
    }
    double wx[12], wy[12];
    lagrange_weights(n, u - fu, wx);
    lagrange_weights(n, v - fv, wy);
    const int iu = static_cast<int>(fu), iv = static_cast<int>(fv);
    for (int fi = 0; fi < m.n_forces; ++fi) {
      const int f = m.forces[fi];
      const double F = l.force[f];
      if (F == 0.0) continue;
      active[f] = true;
      double* gr = grids[f].data();
      for (int b = 0; b < n; ++b) {
        double* row = gr + static_cast<std::size_t>(iv - hw + 1 + b) * m.px + (iu - hw + 1);
        for (int a = 0; a < n; ++a) row[a] += F * wy[b] * wx[a];
      }
    }
  }
  std::complex<double>* spec = m.fft->spec();
  for (int f = 0; f < kForces; ++f) {
    if (!active[f]) continue;
    std::copy(grids[f].begin(), grids[f].end(), m.fft->real());
    m.fft->forward();
    std::copy(spec, spec + n_spec, m.load_hat[f].begin());
  }
  const std::size_t n_coarse = static_cast<std::size_t>(m.nox) * m.noy;
  std::vector<Stress> coarse(n_coarse);
  const bool any = active[0] || active[1] || active[2];
  for (int c = 0; c < kComponents && any; ++c) {
    m.fft->sum_products(active, kForces, [&](int f, bool assign) {
      m.fft->accumulate(m.kernel[c * kForces + f].data(), m.load_hat[f].data(), assign);
    });
    m.fft->inverse();
    m.fft->crop(0, 0, m.nox, m.noy, 1.0, coarse.data()->data() + c, kComponents);
  }
  if (!outside.empty()) {
    // Normal loads as flat arrays for the table's own sum over loads (SIMD on a stack's table).
    bool normal = true;
    std::vector<double> ox, oy, oz;
    for (const ContactLoad* l : outside) {
      normal = normal && l->force.x() == 0.0 && l->force.y() == 0.0;
      ox.push_back(l->position.x()), oy.push_back(l->position.y()), oz.push_back(l->force.z());
    }
    const long n_out = static_cast<long>(outside.size());
#pragma omp parallel for schedule(static)
    for (long q = 0; q < static_cast<long>(n_coarse); ++q) {
      const double x = m.xc0 + static_cast<double>(q % m.nox) * m.hcx, y = m.yc0 + static_cast<double>(q / m.nox) * m.hcy;
      if (normal) {
        coarse[q] += m.table->normal_loads_correction(x, y, g.depth, n_out, ox.data(), oy.data(), oz.data());
        continue;
      }
      for (const ContactLoad* l : outside)
        coarse[q] += m.table->correction(l->force, x - l->position.x(), y - l->position.y(), g.depth);
    }
  }
  // Fine node i at coarse u = i / m + hw - 1: tensor Lagrange (exact copies when m = 1).
  std::vector<Stress> out(static_cast<std::size_t>(g.nx) * g.ny);
  std::vector<int> ix(g.nx), iy(g.ny);
  std::vector<std::array<double, 12>> wx(g.nx), wy(g.ny);
  for (int i = 0; i < g.nx; ++i) {
    ix[i] = i / m.mx;  // stencil start: floor(u) - hw + 1
    lagrange_weights(n, static_cast<double>(i % m.mx) / m.mx, wx[i].data());
  }
  for (int j = 0; j < g.ny; ++j) {
    iy[j] = j / m.my;
    lagrange_weights(n, static_cast<double>(j % m.my) / m.my, wy[j].data());
  }
  for (int j = 0; j < g.ny; ++j)
    for (int i = 0; i < g.nx; ++i) {
      Stress s;
      for (int b = 0; b < n; ++b) {
        if (wy[j][b] == 0.0) continue;
        for (int a = 0; a < n; ++a) {
          if (wx[i][a] == 0.0) continue;
          s += coarse[static_cast<std::size_t>(iy[j] + b) * m.nox + (ix[i] + a)] * (wy[j][b] * wx[i][a]);
        }
      }
      out[static_cast<std::size_t>(j) * g.nx + i] = s;
    }
  return out;
}

std::vector<Stress> layer_plane_fft(const ContactLoads& loads, const PlaneGrid& grid, const LayerSpec& layer,
                                    const LayerPlaneOptions& o) {
  LayerFftPlane plane(grid, layer, o);
  return plane.evaluate(loads);
}

}  // namespace depostress
