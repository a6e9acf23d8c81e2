// Contact dissipation (10): Psi^con,d_i = c_cd (v_n,j - v_n,i) A_ij, v_n = (v.n) n, only in contact.
#pragma once

#include "common/types.h"

namespace depostress {

struct NoDamping {
  static constexpr bool active = false;
};

struct ContactDashpot {
  static constexpr bool active = true;
  double c_cd = 0.0;
  // Force on body i; v_rel = v_j - v_i, n = unit normal from i to j.
  template <class V>  // Vec3 or LaneVec3
  V operator()(const V& v_rel, const V& n, double area) const {
    return (c_cd * area * v_rel.dot(n)) * n;
  }
};

}  // namespace depostress
