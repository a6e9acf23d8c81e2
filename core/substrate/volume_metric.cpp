#include "substrate/volume_metric.h"

#include "common/parallel.h"
#include "common/simd_clones.h"
#include "substrate/point_kernels.h"
#include "substrate/superposition.h"

#include <algorithm>
#include <cmath>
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

// The stresses at one lateral point and nz depths, out[m * stride], from the loads' offsets
// (point - load) dx, dy and forces fz, already in float.
DEPOSTRESS_SIMD_CLONES
void column_stresses(long n, const float* dx, const float* dy, const float* fz, const float* depth, int nz, float nu,
                     Stress* out, std::size_t stride) {
  for (int m = 0; m < nz; ++m) {
    const float z = depth[m];
    double acc[6] = {0, 0, 0, 0, 0, 0};
    for (long k0 = 0; k0 < n; k0 += kSumBlock) {
      const long k1 = std::min(n, k0 + kSumBlock);
      float sxx = 0, syy = 0, szz = 0, sxy = 0, syz = 0, szx = 0;
#pragma omp simd reduction(+ : sxx, syy, szz, sxy, syz, szx)
      for (long k = k0; k < k1; ++k) add_normal_point_load<float>(fz[k], dx[k], dy[k], z, nu, sxx, syy, szz, sxy, syz, szx);
      acc[0] += sxx, acc[1] += syy, acc[2] += szz, acc[3] += sxy, acc[4] += syz, acc[5] += szx;
    }
    out[static_cast<std::size_t>(m) * stride] = Stress{acc[0], acc[1], acc[2], acc[3], acc[4], acc[5]};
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
  const long n = static_cast<long>(loads.size());
  const std::size_t per = static_cast<std::size_t>(b.nx) * b.ny;
  std::vector<Stress> out(per * b.nz);
  std::vector<double> lx(n), ly(n);
  std::vector<float> fz(n), depth(b.nz);
  for (long k = 0; k < n; ++k)
    lx[k] = loads[k].position.x(), ly[k] = loads[k].position.y(), fz[k] = static_cast<float>(loads[k].force.z());
  const std::vector<Vec3> points = midpoints(b);  // column p's points: p + m * per
  for (int m = 0; m < b.nz; ++m) depth[m] = static_cast<float>(points[m * per].z());
  const long columns = static_cast<long>(per);
#pragma omp parallel if (columns * n * b.nz >= 50 * parallel_threshold())
  {
    // The offsets in double, then rounded: each is float's nearest to the exact one (a load close
    // to the point keeps its relative accuracy; x and px rounded apart would not).
    std::vector<float> dx(n), dy(n);
#pragma omp for schedule(static)
    for (long p = 0; p < columns; ++p) {
      const double x = points[p].x(), y = points[p].y();
      for (long k = 0; k < n; ++k) dx[k] = static_cast<float>(x - lx[k]), dy[k] = static_cast<float>(y - ly[k]);
      column_stresses(n, dx.data(), dy.data(), fz.data(), depth.data(), b.nz, static_cast<float>(nu), out.data() + p, per);
    }
  }
  return out;
}

}  // namespace depostress
