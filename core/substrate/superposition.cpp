#include "substrate/superposition.h"

#include "common/parallel.h"

#include "substrate/point_kernels.h"

namespace depostress {

std::vector<Stress> superpose_point_loads(const ContactLoads& loads, const std::vector<Vec3>& points, double nu) {
  // Loads as flat arrays: the inner loop streams through them.
  const std::size_t n_loads = loads.size();
  std::vector<double> lx(n_loads), ly(n_loads);
  std::vector<Vec3> lf(n_loads);
  for (std::size_t k = 0; k < n_loads; ++k) lx[k] = loads[k].position.x(), ly[k] = loads[k].position.y(), lf[k] = loads[k].force;
  std::vector<Stress> out(points.size());
  const long n_points = static_cast<long>(points.size());
#pragma omp parallel for schedule(static) if(n_points * static_cast<long>(n_loads) >= 50 * parallel_threshold())
  for (long p = 0; p < n_points; ++p) {
    const Vec3& q = points[p];
    Stress s;
    for (std::size_t k = 0; k < n_loads; ++k) s += point_load(lf[k], q.x() - lx[k], q.y() - ly[k], q.z(), nu);
    out[p] = s;
  }
  return out;
}

DerivedFields derive_fields(const std::vector<Stress>& stresses) {
  DerivedFields d;
  d.dev_norm.resize(stresses.size());
  d.von_mises.resize(stresses.size());
  for (std::size_t i = 0; i < stresses.size(); ++i) {
    const double e = deviatoric_energy(stresses[i]);
    d.dev_norm[i] = std::sqrt(e);
    d.von_mises[i] = std::sqrt(1.5 * e);
  }
  return d;
}

}  // namespace depostress
