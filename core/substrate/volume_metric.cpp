#include "substrate/volume_metric.h"

#include "substrate/superposition.h"

#include <cmath>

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

double volume_metric(const ContactLoads& loads, const BoxZone& box, double nu) {
  const auto stresses = superpose_point_loads(loads, midpoints(box), nu);
  std::vector<double> e(stresses.size());
  for (std::size_t i = 0; i < e.size(); ++i) e[i] = deviatoric_energy(stresses[i]);
  return volume_metric_from_energy(e);
}

}  // namespace depostress
