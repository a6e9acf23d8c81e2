// Body forces on single particles: gravity (drives the example), Stokes-like interstitial damping
// (18), Lorentz force (46) and the magnetic force grad(gamma B.B) for a prescribed linear field.
// Each is a small value type; the force model keeps only the ones a scene switches on.
#pragma once

#include "common/types.h"

#include <numbers>

namespace depostress {

struct BodyInput {
  const Vec3& x;
  const Vec3& v;
  double mass, radius, charge, magnetic_gamma;
};

struct Gravity {
  Vec3 g;
  Vec3 operator()(const BodyInput& p) const { return p.mass * g; }
};

// (18): Psi^damp = c_e 6 pi R (v_e - v).
struct StokesDamping {
  double c_e;
  Vec3 ambient_velocity;
  Vec3 operator()(const BodyInput& p) const {
    return (c_e * 6.0 * std::numbers::pi * p.radius) * (ambient_velocity - p.v);
  }
};

// q (E + v x B) for uniform fields.
struct LorentzForce {
  Vec3 electric, magnetic;
  Vec3 operator()(const BodyInput& p) const { return p.charge * (electric + p.v.cross(magnetic)); }
};

// grad(gamma B.B) with B(x) = B0 + G x: 2 gamma G^T B(x).
struct MagneticGradientForce {
  Vec3 b0;
  Mat3 gradient;
  Vec3 operator()(const BodyInput& p) const {
    return 2.0 * p.magnetic_gamma * (gradient.transpose() * (b0 + gradient * p.x));
  }
};

// Near-field pair law (47) with a cut-off radius [choice]: on i,
// -(a1 s d^-b1 - a2 s d^-b2) n_ij, n_ij from i to j, so the a1 term repels and the a2 term
// attracts; s = 1, m_i m_j or q_i q_j (scaling). Zero beyond the cut-off.
struct NearFieldLaw {
  double alpha1, beta1, alpha2, beta2, cutoff;
  // Signed magnitude along n_ij acting on i (negative = repulsive).
  double along_normal(double d, double scale) const {
    if (d >= cutoff) return 0.0;
    return -(alpha1 * scale * std::pow(d, -beta1) - alpha2 * scale * std::pow(d, -beta2));
  }
};

}  // namespace depostress
