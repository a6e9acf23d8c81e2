#include "common/simd_clones.h"
#include "substrate/fft_plane.h"

#include "substrate/layer_kernels.h"
#include "substrate/point_kernels.h"
#include "substrate/real_fft2d.h"


#include <algorithm>
#include <array>
#include <cmath>
#include <complex>
#include <stdexcept>

namespace depostress {

namespace {

constexpr int kComponents = 6;  // xx, yy, zz, xy, yz, zx
constexpr int kForces = 3;      // fx, fy, fz
constexpr int kPairs = kComponents * kForces;
constexpr int kPad = 8;  // SIMD lanes (AVX-512 doubles): the near field's rows are padded to it

// A force component the kernel carries: all three, or the normal one on a plane planned for
// normal loads (FftPlane::normal_only_: asked for, or a normal-load correction).
bool carried(int f, bool normal_only) { return f == 2 || !normal_only; }

// The stress of a unit force along f: the half-space's plus the substrate's correction.
Stress unit_response(int f, double x, double y, double z, double nu, const PointLoadCorrection* correction) {
  Vec3 unit = Vec3::Zero();
  unit[f] = 1.0;
  Stress s = point_load(unit, x, y, z, nu);
  if (correction) s += correction->correction(unit, x, y, z);
  return s;
}

std::array<double, kPairs> kernel_samples(double x, double y, double z, double nu, bool normal_only,
                                          const PointLoadCorrection* correction) {
  std::array<double, kPairs> out{};
  for (int f = 0; f < kForces; ++f) {
    if (!carried(f, normal_only)) continue;
    const Stress s = unit_response(f, x, y, z, nu, correction);
    const double c[kComponents] = {s.xx, s.yy, s.zz, s.xy, s.yz, s.zx};
    for (int k = 0; k < kComponents; ++k) out[k * kForces + f] = c[k];
  }
  return out;
}

// Component k (xx, yy, zz, xy, yz, zx) of a unit normal load's Boussinesq stress at offsets
// (di hx, y, z), di = di_lo .. di_hi, into out[0 ..].
DEPOSTRESS_SIMD_CLONES
void normal_kernel_row(int k, int di_lo, int di_hi, double hx, double y, double z, double nu, double* __restrict out) {
#pragma omp simd
  for (int di = di_lo; di <= di_hi; ++di) {
    double c[kComponents] = {0, 0, 0, 0, 0, 0};
    add_normal_point_load(1.0, di * hx, y, z, nu, c[0], c[1], c[2], c[3], c[4], c[5]);
    out[di - di_lo] = c[k];
  }
}

}  // namespace

struct FftPlane::Impl {
  int margin = 4;  // load-grid nodes beyond each edge
  std::unique_ptr<RealFft2d> fft;
  int px = 0, py = 0, pxc = 0;
  double nu = 0.3;
  // Each kernel is even or odd in x and in y (about the zero offset), so its transform is purely
  // real (even-even, odd-odd) or purely imaginary (odd-even): one double per entry is stored,
  // with `kernel_imaginary` saying which (half the memory of complex spectra).
  std::vector<double> kernel_hat[kPairs];
  bool kernel_imaginary[kPairs] = {};
  RealFft2d::Spectrum load_hat[kForces];  // written by the forward transform itself
  std::vector<double> load_grid[kForces];
  // Near-field table of kernel samples at node offsets |di|, |dj| <= r_table.
  int r_table = 0;
  double r_correct = 0.0;  // [m] correction radius in rho
  std::vector<double> table;

  const double* sample(int di, int dj) const {
    return &table[(static_cast<std::size_t>(dj + r_table) * (2 * r_table + 1) + (di + r_table)) * kPairs];
  }
  // The fz column alone, one row of offsets per component and dj (di contiguous): the near field
  // of normal loads, a row of plane nodes per SIMD pass.
  std::vector<double> table_z;
  const double* row_z(int c, int dj) const {  // at di = 0
    return &table_z[(static_cast<std::size_t>(c) * (2 * r_table + 1) + (dj + r_table)) * (2 * r_table + 1) + r_table];
  }
};

FftPlane::FftPlane(const PlaneGrid& g, double nu, double correction_radius, const PatchKernelOptions* patch,
                   const PointLoadCorrection* correction, int load_margin, bool normal_only)
    : impl_(std::make_unique<Impl>()), grid_(g), patch_(patch != nullptr),
      normal_only_(normal_only || (correction && !correction->tangential())), correction_(correction) {
  if (load_margin < 2) throw std::invalid_argument("FftPlane: the load margin must be >= 2 nodes");
  impl_->margin = load_margin;
  if (patch) patch_options_ = *patch;
  if (!(g.depth > 0.0)) throw std::invalid_argument("FftPlane: depth must be > 0");
  Impl& m = *impl_;
  m.nu = nu;
  // Load nodes -margin .. n - 1 + margin, output nodes 0 .. n - 1: offsets up to n + margin - 1
  // either way, so a period of 2 (n + margin) - 1 has no wrap-around.
  m.fft = std::make_unique<RealFft2d>(2 * (g.nx + m.margin) - 1, 2 * (g.ny + m.margin) - 1);
  m.px = m.fft->nx(), m.py = m.fft->ny(), m.pxc = m.fft->nxc();
  const std::size_t n_real = m.fft->n_real();
  const std::size_t n_spec = m.fft->n_spec();

  // Kernel transforms: samples at every node offset of the linear convolution (-w .. w per
  // direction, w = n + margin - 1), stored at index offset mod period.
  const int wx = g.nx + m.margin - 1, wy = g.ny + m.margin - 1;
  const std::complex<double>* spec = m.fft->spec();
  const auto transform = [&](int pair) {  // the sampled m.fft->real() into kernel_hat[pair]
    m.fft->forward();
    double re = 0.0, im = 0.0;
    for (std::size_t q = 0; q < n_spec; ++q) re = std::max(re, std::abs(spec[q].real())), im = std::max(im, std::abs(spec[q].imag()));
    m.kernel_imaginary[pair] = im > re;
    // The other part is round-off only (tests/unit/test_fft_plane.cpp: FFT = direct to 1e-8).
    m.kernel_hat[pair].resize(n_spec);
    for (std::size_t q = 0; q < n_spec; ++q) m.kernel_hat[pair][q] = im > re ? spec[q].imag() : spec[q].real();
  };
  if (normal_only_ && !correction) {
    // Boussinesq alone, one component at a time straight into the transform's input, a row of
    // offsets per SIMD pass: no transient grids (their fresh pages were most of the build).
    for (int k = 0; k < kComponents; ++k) {
      double* re = m.fft->real();
      std::fill(re, re + n_real, 0.0);
      for (int dj = -wy; dj <= wy; ++dj) {
        double* row = re + static_cast<std::size_t>((dj + m.py) % m.py) * m.px;
        normal_kernel_row(k, 0, wx, g.hx, dj * g.hy, g.depth, nu, row);                 // di = 0 .. w
        normal_kernel_row(k, -wx, -1, g.hx, dj * g.hy, g.depth, nu, row + m.px - wx);  // di = -w .. -1
      }
      transform(k * kForces + 2);
    }
  } else {
    // One unit force at a time, all six components per sample (six transient grids).
    std::vector<double> component[kComponents];
    for (auto& c : component) c.assign(n_real, 0.0);
    for (int f = 0; f < kForces; ++f) {
      if (!carried(f, normal_only_)) continue;  // its transforms stay empty; evaluate() refuses the force
      for (int dj = -wy; dj <= wy; ++dj)
        for (int di = -wx; di <= wx; ++di) {
          const std::size_t q = static_cast<std::size_t>((dj + m.py) % m.py) * m.px + (di + m.px) % m.px;
          const Stress st = unit_response(f, di * g.hx, dj * g.hy, g.depth, nu, correction);
          const double c[kComponents] = {st.xx, st.yy, st.zz, st.xy, st.yz, st.zx};
          for (int k = 0; k < kComponents; ++k) component[k][q] = c[k];
        }
      for (int k = 0; k < kComponents; ++k) {
        std::copy(component[k].begin(), component[k].end(), m.fft->real());
        transform(k * kForces + f);
      }
    }
  }
  for (int f = 0; f < kForces; ++f)
    if (carried(f, normal_only_)) m.load_grid[f].assign(n_real, 0.0), m.load_hat[f] = m.fft->make_spectrum();

  const double h = std::max(g.hx, g.hy);
  m.r_correct = correction_radius * h;
  m.r_table = static_cast<int>(std::ceil(m.r_correct / std::min(g.hx, g.hy))) + 3;
  m.table.resize(static_cast<std::size_t>(2 * m.r_table + 1) * (2 * m.r_table + 1) * kPairs);
  for (int dj = -m.r_table; dj <= m.r_table; ++dj)
    for (int di = -m.r_table; di <= m.r_table; ++di) {
      const auto s = kernel_samples(di * g.hx, dj * g.hy, g.depth, nu, normal_only_, correction);
      std::copy(s.begin(), s.end(), const_cast<double*>(m.sample(di, dj)));
    }
  m.table_z.resize(m.table.size() / kForces + kPad, 0.0);  // padded: see the near field
  for (int c = 0; c < kComponents; ++c)
    for (int dj = -m.r_table; dj <= m.r_table; ++dj)
      for (int di = -m.r_table; di <= m.r_table; ++di) const_cast<double*>(m.row_z(c, dj))[di] = m.sample(di, dj)[c * kForces + 2];
}

int FftPlane::load_margin() const { return impl_->margin; }

int FftPlane::filled_margin(const PlaneGrid& g, int margin) {
  // Period p = fast_size(2 (n + margin) - 1) holds 2 (n + m) - 1 <= p, m <= (p + 1) / 2 - n.
  const int px = RealFft2d::fast_size(2 * (g.nx + margin) - 1), py = RealFft2d::fast_size(2 * (g.ny + margin) - 1);
  return std::max(margin, std::min((px + 1) / 2 - g.nx, (py + 1) / 2 - g.ny));
}

int FftPlane::margin_for(const PlaneGrid& g, const ContactLoads& loads) {
  double out = 0.0;  // [nodes] the farthest load beyond an edge
  const double x1 = g.x0 + (g.nx - 1) * g.hx, y1 = g.y0 + (g.ny - 1) * g.hy;
  for (const ContactLoad& l : loads)
    out = std::max({out, (g.x0 - l.position.x()) / g.hx, (l.position.x() - x1) / g.hx, (g.y0 - l.position.y()) / g.hy,
                    (l.position.y() - y1) / g.hy});
  return std::max(4, static_cast<int>(std::ceil(out)) + 3);
}

FftPlane::~FftPlane() = default;

std::size_t FftPlane::memory_bytes() const {
  const Impl& m = *impl_;
  const std::size_t n_spec = static_cast<std::size_t>(m.pxc) * m.py, n_real = static_cast<std::size_t>(m.px) * m.py;
  const std::size_t forces = normal_only_ ? 1 : kForces;  // the kernels and load grids made
  return forces * kComponents * n_spec * 8 + forces * n_spec * 16 + (forces + 1) * n_real * 8 + n_spec * 16 +
         (m.table.size() + m.table_z.size()) * 8;
}

Stress FftPlane::exact(const ContactLoad& l, double dx, double dy) const {
  const double z = grid_.depth, nu = impl_->nu;
  if (patch_) {
    Stress s = patch_load(l.force, l.contact_radius, dx, dy, z, nu, patch_options_);
    if (correction_) s += correction_->patch_correction(l.force, l.contact_radius, patch_options_.profile, dx, dy, z);
    return s;
  }
  Stress s = point_load(l.force, dx, dy, z, nu);
  if (correction_) s += correction_->correction(l.force, dx, dy, z);
  return s;
}

// Cloned per SIMD level: the near-field correction (16 stencil samples x 18 products per point)
// is most of the time.
DEPOSTRESS_SIMD_CLONES
std::vector<Stress> FftPlane::evaluate(const ContactLoads& loads) {
  Impl& m = *impl_;
  const PlaneGrid& g = grid_;
  const std::size_t n_real = static_cast<std::size_t>(m.px) * m.py;
  std::vector<Stress> out(static_cast<std::size_t>(g.nx) * g.ny);
  if (normal_only_)
    for (const ContactLoad& l : loads)
      if (l.force.x() != 0.0 || l.force.y() != 0.0)
        throw std::invalid_argument("FftPlane: a tangential load on a plane planned for normal loads");

  struct Spread {
    const ContactLoad* load;
    int ib, jb;  // node 0 of the stencil (nodes ib-1 .. ib+2)
    double wx[4], wy[4];
  };
  std::vector<Spread> gridded;
  std::vector<const ContactLoad*> direct;
  // The load grid fills rows 0 .. ny + 2 margin - 1 of the period, the rest is zero padding
  // (never written, never read: the pruned forward transform takes it as zero).
  const int rows = g.ny + 2 * m.margin;
  for (auto& lg : m.load_grid)
    if (!lg.empty()) std::fill(lg.begin(), lg.begin() + static_cast<std::ptrdiff_t>(rows) * m.px, 0.0);
  for (const ContactLoad& l : loads) {
    const double u = (l.position.x() - g.x0) / g.hx, v = (l.position.y() - g.y0) / g.hy;
    const double fu = std::floor(u), fv = std::floor(v);
    const int ib = static_cast<int>(fu), jb = static_cast<int>(fv);
    if (!(ib - 1 >= -m.margin && ib + 2 < g.nx + m.margin && jb - 1 >= -m.margin && jb + 2 < g.ny + m.margin)) {
      direct.push_back(&l);
      continue;
    }
    Spread s{&l, ib, jb, {}, {}};
    cubic_lagrange_weights(u - fu, s.wx);
    cubic_lagrange_weights(v - fv, s.wy);
    for (int b = 0; b < 4; ++b)
      for (int a = 0; a < 4; ++a) {
        const std::size_t q = static_cast<std::size_t>(jb - 1 + b + m.margin) * m.px + (ib - 1 + a + m.margin);
        const double w = s.wx[a] * s.wy[b];
        for (int f = 0; f < kForces; ++f)
          if (!m.load_grid[f].empty()) m.load_grid[f][q] += w * l.force[f];
      }
    gridded.push_back(s);
  }

  // A force component no gridded load carries (the tangential ones under load_components =
  // "normal") costs no transform and no products.
  bool active[kForces] = {false, false, false};
  for (const Spread& s : gridded)
    for (int f = 0; f < kForces; ++f) active[f] = active[f] || s.load->force[f] != 0.0;

  if (!gridded.empty()) {
    RealFft2d& fft = *m.fft;
    for (int f = 0; f < kForces; ++f) {
      if (!active[f]) continue;
      std::copy(m.load_grid[f].begin(), m.load_grid[f].begin() + static_cast<std::ptrdiff_t>(rows) * m.px, fft.real());
      fft.forward_rows(rows, m.load_hat[f].get());
    }
    static_assert(sizeof(Stress) == kComponents * sizeof(double), "crop writes one component of packed Stress");
    for (int c = 0; c < kComponents; ++c) {
      fft.sum_products(active, kForces, [&](int f, bool assign) {
        fft.accumulate(m.kernel_hat[c * kForces + f].data(), m.kernel_imaginary[c * kForces + f], m.load_hat[f].get(), assign);
      });
      fft.inverse_rows(m.margin, g.ny);  // the plane's rows alone are read
      fft.crop(m.margin, m.margin, g.nx, g.ny, 1.0 / static_cast<double>(n_real), out.data()->data() + c, kComponents);
    }
  }

  // Near field: exact minus gridded wherever rho < r_correct.
  const double r2_lim = m.r_correct * m.r_correct - g.depth * g.depth;
  // Calls node(i, j, dx, dy) at every plane node within the near field of load l.
  const auto for_near_nodes = [&](const ContactLoad& l, auto&& node) {
    const double r_lim = std::sqrt(r2_lim);
    const int i_lo = std::max(0, static_cast<int>(std::ceil((l.position.x() - r_lim - g.x0) / g.hx)));
    const int i_hi = std::min(g.nx - 1, static_cast<int>(std::floor((l.position.x() + r_lim - g.x0) / g.hx)));
    const int j_lo = std::max(0, static_cast<int>(std::ceil((l.position.y() - r_lim - g.y0) / g.hy)));
    const int j_hi = std::min(g.ny - 1, static_cast<int>(std::floor((l.position.y() + r_lim - g.y0) / g.hy)));
    for (int j = j_lo; j <= j_hi; ++j)
      for (int i = i_lo; i <= i_hi; ++i) {
        const double dx = g.x0 + i * g.hx - l.position.x(), dy = g.y0 + j * g.hy - l.position.y();
        if (dx * dx + dy * dy < r2_lim) node(i, j, dx, dy);
      }
  };
  // Adds exact + corr (the gridded part, negated) at node (i, j).
  const auto add_at = [&](int i, int j, const Stress& ex, const double corr[kComponents]) {
    const double e[kComponents] = {ex.xx, ex.yy, ex.zz, ex.xy, ex.yz, ex.zx};
    double* dst = out[static_cast<std::size_t>(j) * g.nx + i].data();
    for (int c = 0; c < kComponents; ++c) dst[c] += e[c] + corr[c];
  };
  if (r2_lim > 0.0 && !active[0] && !active[1] && !patch_) {
    // Normal loads only (the paper's section 3.3): the fz column of the samples (6 products per
    // stencil node instead of 18) and Boussinesq alone, a row of nodes per SIMD pass into a
    // component-major buffer (and a substrate's correction, PointLoadCorrection::add_normal_row).
    const std::size_t n_nodes = out.size();
    std::vector<double> near(kComponents * n_nodes + kPad, 0.0);
    const double r_lim = std::sqrt(r2_lim), z = g.depth, nu = m.nu;
    const std::size_t row_max = static_cast<std::size_t>(2 * r_lim / g.hx) + 2 + kPad;  // nodes of a row of the disc, padded
    std::vector<double> ex[kComponents], mask(row_max), dxs(row_max);
    for (auto& e : ex) e.resize(row_max);
    // The stencil is separable: the table rows filtered along x by the load's x weights once per
    // load (xw, a row per component and table row dj), then each node sums 4 of them by the y
    // weights (about half the products of the 4 x 4 stencil per node).
    const std::size_t dj_max = static_cast<std::size_t>(2 * r_lim / g.hy) + 2 + 4;  // rows of the disc + 3, and 1 to spare
    std::vector<double> xw(kComponents * dj_max * row_max);
    for (const Spread& s : gridded) {
      const ContactLoad& l = *s.load;
      const double lx = l.position.x(), ly = l.position.y(), fz = l.force.z();
      double wy[4];
      for (int b = 0; b < 4; ++b) wy[b] = s.wy[b] * fz;
      const double wx0 = s.wx[0], wx1 = s.wx[1], wx2 = s.wx[2], wx3 = s.wx[3];
      const int i_lo = std::max(0, static_cast<int>(std::ceil((lx - r_lim - g.x0) / g.hx)));
      const int i_hi = std::min(g.nx - 1, static_cast<int>(std::floor((lx + r_lim - g.x0) / g.hx)));
      const int j_lo = std::max(0, static_cast<int>(std::ceil((ly - r_lim - g.y0) / g.hy)));
      const int j_hi = std::min(g.ny - 1, static_cast<int>(std::floor((ly + r_lim - g.y0) / g.hy)));
      // A row's length rounded up to 8 nodes: no scalar remainder loop (a row has ~13 nodes);
      // the extra ones carry zero weight, read finite table entries and write into padding.
      const int n = i_hi >= i_lo ? (i_hi - i_lo + 1 + kPad - 1) / kPad * kPad : 0;
      // Table rows dj = j - (jb - 1 + b) for the disc's rows j and b = 0..3.
      const int dj_lo = j_lo - (s.jb + 2), n_dj = j_hi >= j_lo ? j_hi - j_lo + 4 : 0;
      for (int c = 0; c < kComponents && n > 0; ++c)
        for (int r = 0; r < n_dj; ++r) {
          const double* t = m.row_z(c, dj_lo + r) + (i_lo - (s.ib - 1));
          double* x = xw.data() + (static_cast<std::size_t>(c) * dj_max + r) * row_max;
#pragma omp simd
          for (int k = 0; k < n; ++k) x[k] = wx0 * t[k] + wx1 * t[k - 1] + wx2 * t[k - 2] + wx3 * t[k - 3];
        }
      for (int j = j_lo; j <= j_hi && n > 0; ++j) {
        const double dy = g.y0 + j * g.hy - ly;
        // Boussinesq at the row's nodes (zero weight outside the near field's disc) ...
#pragma omp simd
        for (int k = 0; k < n; ++k) {
          const double dx = g.x0 + (i_lo + k) * g.hx - lx;
          dxs[k] = dx;
          mask[k] = dx * dx + dy * dy < r2_lim && i_lo + k <= i_hi ? 1.0 : 0.0;
          double e0 = 0, e1 = 0, e2 = 0, e3 = 0, e4 = 0, e5 = 0;
          add_normal_point_load(fz, dx, dy, z, nu, e0, e1, e2, e3, e4, e5);
          ex[0][k] = e0, ex[1][k] = e1, ex[2][k] = e2, ex[3][k] = e3, ex[4][k] = e4, ex[5][k] = e5;
        }
        // ... minus the gridded part: the x-filtered table rows of this row's 4 stencil rows by
        // the y weights, component by component.
        for (int c = 0; c < kComponents; ++c) {
          const double* t[4];
          for (int b = 0; b < 4; ++b)
            t[b] = xw.data() + (static_cast<std::size_t>(c) * dj_max + (j - (s.jb - 1 + b) - dj_lo)) * row_max;
          double* d = near.data() + c * n_nodes + static_cast<std::size_t>(j) * g.nx + i_lo;
          const double* e = ex[c].data();
#pragma omp simd
          for (int k = 0; k < n; ++k) {
            const double corr = wy[0] * t[0][k] + wy[1] * t[1][k] + wy[2] * t[2][k] + wy[3] * t[3][k];
            d[k] += mask[k] * (e[k] - corr);
          }
        }
        // The substrate's correction at the row's nodes (a stack's table: SIMD over the row).
        if (correction_)
          correction_->add_normal_row(fz, n, dxs.data(), dy, z, mask.data(),
                                      near.data() + static_cast<std::size_t>(j) * g.nx + i_lo, n_nodes);
      }
    }
    for (std::size_t q = 0; q < n_nodes; ++q) {
      double* o = out[q].data();
      for (int c = 0; c < kComponents; ++c) o[c] += near[c * n_nodes + q];
    }
  } else if (r2_lim > 0.0) {
    for (const Spread& s : gridded) {
      const ContactLoad& l = *s.load;
      double stencil_force[16][kForces];
      for (int b = 0; b < 4; ++b)
        for (int a = 0; a < 4; ++a)
          for (int f = 0; f < kForces; ++f) stencil_force[b * 4 + a][f] = s.wx[a] * s.wy[b] * l.force[f];
      for_near_nodes(l, [&](int i, int j, double dx, double dy) {
        double corr[kComponents] = {0, 0, 0, 0, 0, 0};
        for (int b = 0; b < 4; ++b)
          for (int a = 0; a < 4; ++a) {
            const double* t = m.sample(i - (s.ib - 1 + a), j - (s.jb - 1 + b));
            const double* fq = stencil_force[b * 4 + a];
            for (int c = 0; c < kComponents; ++c)
              corr[c] -= t[c * kForces] * fq[0] + t[c * kForces + 1] * fq[1] + t[c * kForces + 2] * fq[2];
          }
        const Stress ex = patch_ || correction_ ? exact(l, dx, dy) : point_load(l.force, dx, dy, g.depth, m.nu);
        add_at(i, j, ex, corr);
      });
    }
  }

  for (const ContactLoad* l : direct)
    for (int j = 0; j < g.ny; ++j)
      for (int i = 0; i < g.nx; ++i)
        out[static_cast<std::size_t>(j) * g.nx + i] += exact(*l, g.x0 + i * g.hx - l->position.x(), g.y0 + j * g.hy - l->position.y());
  return out;
}

}  // namespace depostress
