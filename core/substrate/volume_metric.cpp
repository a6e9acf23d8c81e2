#include "substrate/volume_metric.h"

#include "substrate/superposition.h"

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

}  // namespace depostress
