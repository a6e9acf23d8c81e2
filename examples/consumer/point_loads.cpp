// The stress under three point loads on the half-space, by the installed library: Boussinesq
// superposition (docs/MODEL.md section 9) and the deviatoric norm the paper maps. Prints one
// line per point: depth [m], sigma_zz [Pa], ||s'|| [Pa]; and, as a check a user can read, the
// closed form sigma_zz = -3 F z^3 / (2 pi R^5) summed over the loads (R: distance to each).
#include <depostress/substrate/stress_tensor.h>
#include <depostress/substrate/superposition.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <vector>

int main() {
  namespace ds = depostress;
  const double nu = 0.3, force = 10.0;  // [N] each, pressing
  ds::ContactLoads loads(3);
  loads[0].position = {0.0, 0.0}, loads[0].force = {0.0, 0.0, force};
  loads[1].position = {0.5, 0.0}, loads[1].force = {0.0, 0.0, force};
  loads[2].position = {0.0, 0.5}, loads[2].force = {0.0, 0.0, force};
  std::vector<ds::Vec3> points;
  for (double z : {0.01, 0.02, 0.05}) points.emplace_back(0.0, 0.0, z);

  const std::vector<ds::Stress> s = ds::superpose_point_loads(loads, points, nu);
  const ds::DerivedFields d = ds::derive_fields(s);
  double worst = 0.0;
  for (std::size_t k = 0; k < points.size(); ++k) {
    const double z = points[k].z();
    double closed = 0.0;
    for (const ds::ContactLoad& l : loads) {
      const double r2 = (points[k].head<2>() - l.position).squaredNorm(), big_r = std::sqrt(r2 + z * z);
      closed -= 3.0 * l.force.z() * z * z * z / (2.0 * std::numbers::pi * std::pow(big_r, 5));
    }
    std::printf("depth %.3f m  szz %.6e Pa  |s'| %.6e Pa  (closed form: szz %.6e Pa)\n", z, s[k].zz, d.dev_norm[k], closed);
    worst = std::max(worst, std::abs(s[k].zz - closed) / std::abs(closed));
  }
  std::printf("largest difference from the closed form: %.2e\n", worst);
  return worst < 1e-10 ? 0 : 1;
}
