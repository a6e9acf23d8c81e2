// Regularized stick/slip friction (11)-(15) at the contact point.
// Trial stick force K_f |v_tau,rel| A dt; stick if below mu_s |Psi^con,n|, else slip with
// mu_d |Psi^con,n|. Direction tau = v_tau,rel/|v_tau,rel|: the force drags body i along with
// the other body's contact point. No force when |v_tau,rel| = 0 ([choice] guard).
#pragma once

#include "common/types.h"

namespace depostress {

// Tangential part of v with respect to the unit normal n (14).
// (Templates over the vector type: Eigen's Vec3 or the SIMD loops' LaneVec3, common/lane_vec3.h.)
template <class V>
V tangential_part(const V& v, const V& n) { return v - v.dot(n) * n; }

struct NoFriction {
  static constexpr bool active = false;
};

struct RegularizedFriction {
  static constexpr bool active = true;
  double kf = 0.0;
  double mu_s = 0.0;
  double mu_d = 0.0;

  // v_tau_rel = v_tau,j^c - v_tau,i^c (already tangential); normal_force = |Psi^con,n| [N].
  // Written without branches (selects) so the contact loops vectorize: the stick force is
  // K_f A dt v (no division), the slip force mu_d N v/|v|; |v| = 0 sticks with zero force.
  template <class V>
  V operator()(const V& v_tau_rel, double area, double dt, double normal_force) const {
    const double speed = v_tau_rel.norm();
    const double stick_per_speed = kf * area * dt;
    const double slip_per_speed = speed > 0.0 ? mu_d * normal_force / speed : 0.0;
    return (stick_per_speed * speed < mu_s * normal_force ? stick_per_speed : slip_per_speed) * v_tau_rel;
  }
  bool sticks(double speed, double area, double dt, double normal_force) const {
    return kf * speed * area * dt < mu_s * normal_force;
  }
};

}  // namespace depostress
