// The FEM tests' accuracy measure: the largest |sigma_FEM - sigma_exact| / p_mean of szz, sxx and
// syy on the axis of one patch at the origin, over 0.25a <= z <= 3a, against the closed forms.
#pragma once

#include "block_elasticity.h"
#include "substrate/patch_closed_forms.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace depostress::testing {

inline double worst_axis_error(const fem::BlockElasticity& block, fem::PatchProfile profile, double a, double f,
                               double nu) {
  std::vector<Vec3> axis;
  for (double z = 0.25 * a; z <= 3.0 * a; z += 0.25 * a) axis.emplace_back(0, 0, z);
  const auto s = block.stress_at(axis);
  const double p_mean = f / (M_PI * a * a);
  double worst = 0.0;
  for (std::size_t k = 0; k < axis.size(); ++k) {
    const AxisStress e = profile == fem::PatchProfile::Hertz ? hertz_on_axis(1.5 * p_mean, a, axis[k].z(), nu)
                                                             : uniform_disc_on_axis(p_mean, a, axis[k].z(), nu);
    worst = std::max({worst, std::abs(s[k].zz - e.vertical) / p_mean, std::abs(s[k].xx - e.radial) / p_mean,
                      std::abs(s[k].yy - e.radial) / p_mean});
  }
  return worst;
}

}  // namespace depostress::testing
