#include "substrate/volume_metric.h"

#include "common/parallel.h"
#include "common/simd_clones.h"
#include "substrate/point_kernels.h"
#include "substrate/superposition.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace depostress {

std::vector<Vec3> midpoints(const BoxZone& b) {
  std::vector<Vec3> pts;
  pts.reserve(static_cast<std::size_t>(b.nx) * b.ny * b.nz);
  const double hx = (b.x_max - b.x_min) / b.nx, hy = (b.y_max - b.y_min) / b.ny;
  const double hz = (b.depth_max - b.depth_min) / b.nz;
  for (int k = 0; k < b.nz; ++k)
    for (int j = 0; j < b.ny; ++j)
      for (int i = 0; i < b.nx; ++i)
        pts.emplace_back(b.x_min + (i + 0.5) * hx, b.y_min + (j + 0.5) * hy, b.depth_min + (k + 0.5) * hz);
  return pts;
}

double volume_metric_from_energy(const std::vector<double>& e) {
  if (e.empty()) return 0.0;
  double sum = 0.0;
  for (double v : e) sum += v;
  return std::sqrt(sum / static_cast<double>(e.size()));
}

void VolumeMetricSum::add_layer(const Stress* first, std::size_t row_stride) {
  for (int j = 0; j < box_.ny; ++j)
    for (int i = 0; i < box_.nx; ++i) sum_ += deviatoric_energy(first[static_cast<std::size_t>(j) * row_stride + i]);
  ++layers_;
}

double VolumeMetricSum::value() const {
  if (layers_ != box_.nz) throw std::logic_error("VolumeMetricSum: " + std::to_string(layers_) + " of " + std::to_string(box_.nz) + " layers added");
  const double cells = static_cast<double>(box_.nx) * box_.ny * box_.nz;
  return cells > 0.0 ? std::sqrt(sum_ / cells) : 0.0;
}

double volume_metric(const ContactLoads& loads, const BoxZone& box, double nu) {
  const auto stresses = superpose_point_loads(loads, midpoints(box), nu);
  VolumeMetricSum sum(box);
  const std::size_t per = static_cast<std::size_t>(box.nx) * box.ny;
  for (int k = 0; k < box.nz; ++k) sum.add_layer(stresses.data() + k * per, static_cast<std::size_t>(box.nx));
  return sum.value();
}

namespace {

constexpr long kSumBlock = 256;  // loads summed in float before the double accumulation
// The largest term, f_z / rho^5 of E below, within single_precision_suits()'s range (forces
// below 1e10 N, depths from 1e-5 m): a block's sum of them stays finite in float.
static_assert(kSumBlock * (1e10 * 1e25) < 3.4e38, "a block of (24)'s float terms could overflow");

// A column's loads in float, each with what every depth shares: r^2 = dx^2 + dy^2 of its offset
// (point - load) and its force times dx^2, dy^2, dx dy, dx, dy (the force itself is the column's
// fz, the same for every column).
struct ColumnLoads {
  std::vector<float> r2, wxx, wyy, wxy, wx, wy;
  explicit ColumnLoads(std::size_t n) : r2(n), wxx(n), wyy(n), wxy(n), wx(n), wy(n) {}
};

// The loads seen from the lateral point (x, y). The offsets in double, then rounded: each is
// float's nearest to the exact one (a load close to the point keeps its relative accuracy; x and
// the load's x rounded apart would not).
DEPOSTRESS_SIMD_CLONES
void fill_column_loads(long n, double x, double y, const double* __restrict lx, const double* __restrict ly,
                       const float* __restrict fz, ColumnLoads& cl) {
  float* __restrict r2 = cl.r2.data();
  float* __restrict wxx = cl.wxx.data();
  float* __restrict wyy = cl.wyy.data();
  float* __restrict wxy = cl.wxy.data();
  float* __restrict wx = cl.wx.data();
  float* __restrict wy = cl.wy.data();
#pragma omp simd
  for (long k = 0; k < n; ++k) {
    const float dx = static_cast<float>(x - lx[k]), dy = static_cast<float>(y - ly[k]), f = fz[k];
    r2[k] = dx * dx + dy * dy;
    wxx[k] = f * dx * dx, wyy[k] = f * dy * dy, wxy[k] = f * dx * dy, wx[k] = f * dx, wy[k] = f * dy;
  }
}

// The stresses at one lateral point and nz depths, out[m * stride]. Boussinesq's normal point
// load (point_kernels.h, add_normal_point_load) with the force and the offsets' products taken
// out of the depth loop and its constant factors out of the sum over loads:
//   s_xx = c (-a T + D_xx), s_yy = c (-a T + D_yy), s_xy = c D_xy,
//   s_zz = -3 c z^3 E, s_zx = -3 c z^2 E_x, s_yz = -3 c z^2 E_y,
// with c = 1 / (2 pi), a = 1 - 2 nu, and over the loads (weights w = f_z, w_xx = f_z dx^2, ...)
//   T = sum w (1 / (rho (rho + z)) - z / rho^3),
//   D_ij = sum w_ij (a (2 rho + z) / (rho^3 (rho + z)^2) - 3 z / rho^5), E_i = sum w_i / rho^5:
// 19 operations per load and depth besides the square root and two divisions (34 in
// add_normal_point_load's form).
DEPOSTRESS_SIMD_CLONES
void column_stresses(long n, const float* __restrict w, const ColumnLoads& l, const float* depth, int nz, float nu,
                     Stress* out, std::size_t stride) {
  const float* __restrict r2 = l.r2.data();
  const float* __restrict wxx = l.wxx.data();
  const float* __restrict wyy = l.wyy.data();
  const float* __restrict wxy = l.wxy.data();
  const float* __restrict wx = l.wx.data();
  const float* __restrict wy = l.wy.data();
  const float a = 1.0f - 2.0f * nu;
  constexpr double c = 1.0 / (2.0 * std::numbers::pi);
  for (int m = 0; m < nz; ++m) {
    const float z = depth[m], z2 = z * z, z3 = 3.0f * z, a2 = 2.0f * a, az = a * z;
    double acc[7] = {0, 0, 0, 0, 0, 0, 0};
    for (long k0 = 0; k0 < n; k0 += kSumBlock) {
      const long k1 = std::min(n, k0 + kSumBlock);
      float t = 0, dxx = 0, dyy = 0, dxy = 0, e = 0, ex = 0, ey = 0;
#pragma omp simd reduction(+ : t, dxx, dyy, dxy, e, ex, ey)
      for (long k = k0; k < k1; ++k) {
        const float rho = std::sqrt(r2[k] + z2);
        const float i_rho = 1.0f / rho, i_rho2 = i_rho * i_rho, i_rho3 = i_rho2 * i_rho, i_rho5 = i_rho3 * i_rho2;
        const float i_s = 1.0f / (rho + z);
        const float d = (a2 * rho + az) * i_rho3 * (i_s * i_s) - z3 * i_rho5;
        t += w[k] * (i_rho * i_s - z * i_rho3);
        dxx += wxx[k] * d, dyy += wyy[k] * d, dxy += wxy[k] * d;
        e += w[k] * i_rho5, ex += wx[k] * i_rho5, ey += wy[k] * i_rho5;
      }
      acc[0] += t, acc[1] += dxx, acc[2] += dyy, acc[3] += dxy, acc[4] += e, acc[5] += ex, acc[6] += ey;
    }
    const double zd = z, at = a * acc[0];
    out[static_cast<std::size_t>(m) * stride] =
        Stress{c * (acc[1] - at), c * (acc[2] - at), -3.0 * c * zd * zd * zd * acc[4], c * acc[3],
               -3.0 * c * zd * zd * acc[6], -3.0 * c * zd * zd * acc[5]};
  }
}

}  // namespace

bool single_precision_suits(const ContactLoads& loads, const BoxZone& box) {
  if (!(box.depth_min + 0.5 * (box.depth_max - box.depth_min) / box.nz >= 1e-5)) return false;
  for (const ContactLoad& l : loads)
    if (l.force.x() != 0.0 || l.force.y() != 0.0 || !(std::abs(l.force.z()) < 1e10)) return false;
  return true;
}

std::vector<Stress> box_normal_stresses_single(const ContactLoads& loads, const BoxZone& b, double nu) {
  // Padded to whole SIMD vectors (16 floats) by loads of zero force at the origin (zero terms,
  // finite at every depth > 0): no scalar remainder loop per column and depth.
  const long n = (static_cast<long>(loads.size()) + 15) / 16 * 16;
  const std::size_t per = static_cast<std::size_t>(b.nx) * b.ny;
  std::vector<Stress> out(per * b.nz);
  std::vector<double> lx(n, 0.0), ly(n, 0.0);
  std::vector<float> fz(n, 0.0f), depth(b.nz);
  for (long k = 0; k < static_cast<long>(loads.size()); ++k)
    lx[k] = loads[k].position.x(), ly[k] = loads[k].position.y(), fz[k] = static_cast<float>(loads[k].force.z());
  const std::vector<Vec3> points = midpoints(b);  // column p's points: p + m * per
  for (int m = 0; m < b.nz; ++m) depth[m] = static_cast<float>(points[m * per].z());
  const long columns = static_cast<long>(per);
#pragma omp parallel if (columns * n * b.nz >= 50 * parallel_threshold())
  {
    ColumnLoads cl(static_cast<std::size_t>(n));
#pragma omp for schedule(static)
    for (long p = 0; p < columns; ++p) {
      const double x = points[p].x(), y = points[p].y();
      fill_column_loads(n, x, y, lx.data(), ly.data(), fz.data(), cl);
      column_stresses(n, fz.data(), cl, depth.data(), b.nz, static_cast<float>(nu), out.data() + p, per);
    }
  }
  return out;
}

}  // namespace depostress
