#include "scene/scene.h"

#include <algorithm>

namespace depostress {

Vec3 SubstrateParams::velocity_at(double t) const {
  if (velocity_table.empty()) return velocity;
  if (t <= velocity_table.front().time) return velocity_table.front().velocity;
  if (t >= velocity_table.back().time) return velocity_table.back().velocity;
  auto hi = std::upper_bound(velocity_table.begin(), velocity_table.end(), t,
                             [](double x, const VelocitySample& s) { return x < s.time; });
  auto lo = hi - 1;
  const double w = (t - lo->time) / (hi->time - lo->time);
  return (1.0 - w) * lo->velocity + w * hi->velocity;
}

double SubstrateParams::surface_at(double t) const {
  if (velocity_table.empty()) return surface_z + velocity.z() * t;
  // Exact integral of the piecewise-linear v_z(t), constant before the first and after the last row.
  const auto& tab = velocity_table;
  double z = surface_z;
  auto vz = [&](double s) { return velocity_at(s).z(); };
  std::vector<double> knots{0.0};
  for (const auto& s : tab)
    if (s.time > 0.0 && s.time < t) knots.push_back(s.time);
  knots.push_back(t);
  for (std::size_t k = 1; k < knots.size(); ++k) {
    const double a = knots[k - 1], b = knots[k];
    z += 0.5 * (vz(a) + vz(b)) * (b - a);
  }
  return z;
}

double Scene::largest_radius() const {
  double r = 0.0;
  for (const auto& s : sources) r = std::max(r, s.radius.largest());
  return r;
}

}  // namespace depostress
