// Regularized stick/slip friction (11)-(15) at the contact point.
// Trial stick force K_f |v_tau,rel| A dt; stick if below mu_s |Psi^con,n|, else slip with
// mu_d |Psi^con,n|. Direction tau = v_tau,rel/|v_tau,rel|: the force drags body i along with
// the other body's contact point. No force when |v_tau,rel| = 0 ([choice] guard).
#pragma once

#include "common/types.h"

namespace depostress {

// Tangential part of v with respect to the unit normal n (14).
inline Vec3 tangential_part(const Vec3& v, const Vec3& n) { return v - v.dot(n) * n; }

struct NoFriction {
  static constexpr bool active = false;
};

struct RegularizedFriction {
  static constexpr bool active = true;
  double kf = 0.0;
  double mu_s = 0.0;
  double mu_d = 0.0;

  // v_tau_rel = v_tau,j^c - v_tau,i^c (already tangential); normal_force = |Psi^con,n| [N].
  Vec3 operator()(const Vec3& v_tau_rel, double area, double dt, double normal_force) const {
    const double speed = v_tau_rel.norm();
    if (speed == 0.0) return Vec3::Zero();
    const double stick = kf * speed * area * dt;
    const double magnitude = stick < mu_s * normal_force ? stick : mu_d * normal_force;
    return (magnitude / speed) * v_tau_rel;
  }
  bool sticks(double speed, double area, double dt, double normal_force) const {
    return kf * speed * area * dt < mu_s * normal_force;
  }
};

}  // namespace depostress
