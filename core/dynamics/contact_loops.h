// The two contact loops of one force evaluation (MODEL.md (5)-(17) and section 3), written once
// and instantiated per law combination by the force model.
//
// Why they look like this: one evaluation of the paper scene visits ~6 000 pair candidates, half
// of them touching, and the phi-scheme needs two evaluations per step. A loop with a branch per
// candidate and sqrt -> divide chains per contact is latency- and misprediction-bound, so the loops
// run flat over the candidates with no branch at all: every lane computes its contact (at zero
// overlap when not touching) and is scaled by 0 or 1. Compiled as SIMD clones (AVX-512, AVX2,
// baseline; picked at load time) this evaluates 4-8 candidates per instruction. The laws are the
// same inline functions the unit tests check; they are written branch-free for this reason.
//
// Each candidate k (or wall candidate m) is written by exactly one iteration, so any split of the
// range over threads gives the same numbers.
#pragma once

#include "common/lane_vec3.h"
#include "common/simd_clones.h"
#include "common/types.h"
#include "contact/bonding.h"
#include "contact/contact_area.h"
#include "contact/friction.h"
#include "contact/normal_laws.h"
#include "contact/thermal_softening.h"

#include <cmath>
#include <cstdint>

namespace depostress::contact_loops {

// Raw views of the state an evaluation reads. Vec3 arrays are read as three doubles per
// particle (Eigen's Vector3d is exactly that), so ParticleSet keeps its layout.
struct StateView {
  const double* x;          // [3 n] positions
  const double* v;          // [3 n] velocities
  const double* w;          // [3 n] angular velocities
  const double* radius;     // [n]
  const double* stiffness;  // [n] K_p,i
};

using V = LaneVec3;  // not Eigen inside the loops (see common/lane_vec3.h)
inline V load3(const double* a, int i) { return V(a[3 * i], a[3 * i + 1], a[3 * i + 2]); }
inline void store3(double* a, int k, const V& v) { a[3 * k] = v.x(), a[3 * k + 1] = v.y(), a[3 * k + 2] = v.z(); }

// Pair candidates k in [k_begin, k_end) of the half list (row[k] = i < col[k] = j).
// Writes per candidate: force[k] on i, moment[k] = n_ij x F_tangential (each body's moment is its
// radius times this), bonded_out[k] (the bond state this iterate would accept). Returns the number
// of touching candidates.
template <class Normal, class Damping, class Friction, class Bond>
DEPOSTRESS_SIMD_CLONES int pair_contacts(const Normal normal, const Damping damping, const Friction friction,
                                         const Bond bond, const StateView s, const int* __restrict row,
                                         const int* __restrict col, int k_begin, int k_end, double dt,
                                         double* __restrict force, double* __restrict moment,
                                         const BondFlag* __restrict bonded_in, BondFlag* __restrict bonded_out) {
  constexpr bool kTangential = Friction::active || Bond::active;
  // Restrict-qualified copies: the outputs never alias the state, so no runtime alias checks.
  const double* __restrict x = s.x;
  const double* __restrict v = s.v;
  const double* __restrict w = s.w;
  const double* __restrict radius = s.radius;
  const double* __restrict stiffness = s.stiffness;
  int contacts = 0;
#pragma GCC ivdep
  for (int k = k_begin; k < k_end; ++k) {
    const int i = row[k], j = col[k];
    const V dx = load3(x, j) - load3(x, i);
    const double d2 = dx.squaredNorm();
    const double ri = radius[i], rj = radius[j], rsum = ri + rj;
    const bool touching = d2 < rsum * rsum;  // (5)
    contacts += touching ? 1 : 0;
    // Lanes that do not touch are evaluated at zero overlap (finite, zero force) and scaled by
    // on = 0: a product, not a select, so no load or law is made conditional (conditional loads
    // become masked gathers that GCC does not vectorize).
    const double on = touching ? 1.0 : 0.0;
    const double inv_d = 1.0 / std::sqrt(d2);
    const double d = d2 * inv_d;
    const V nij = inv_d * dx;                           // (9)
    const double overlap = touching ? rsum - d : 0.0;   // (6)
    const NormalContact c = normal.pair(ri, rj, d, overlap, pair_stiffness(stiffness[i], stiffness[j]));  // (7), (37)
    V f = -c.force * nij;                 // pushes i away from j
    if constexpr (Damping::active) f += damping(load3(v, j) - load3(v, i), nij, c.area);  // (10)
    if constexpr (kTangential) {
      // (3): contact-point velocities; (13)-(14): relative tangential velocity j - i.
      const V vci = load3(v, i) + load3(w, i).cross(ri * nij);
      const V vcj = load3(v, j) - load3(w, j).cross(rj * nij);
      const V vt = tangential_part(vcj - vci, nij);
      V ft = V::Zero();
      if constexpr (Friction::active) ft += friction(vt, c.area, dt, c.force);  // (11)-(15)
      if constexpr (Bond::active) {
        const double strain = overlap / rsum;  // (8)
        const bool bonded = touching & ((bonded_in[k] != 0) | bond.activates(strain));  // no short circuit
        const double held = bonded ? 1.0 : 0.0;
        f += (held * bond.normal(strain, c.area)) * nij;  // (16): toward j
        ft += held * bond.rotational(vt, c.area, dt);      // (17)
        bonded_out[k] = bonded ? 1 : 0;
      }
      f += ft;
      store3(moment, k, on * nij.cross(ft));
    }
    store3(force, k, on * f);
  }
  return contacts;
}

// Wall candidates m in [m_begin, m_end) (particle cand[m]) against the substrate plane at
// surface_z moving with wall_velocity; the normal from a particle toward the substrate is -z.
// Writes force[m] and moment[m] on the particle, contact_radius[m] (0 when not touching) and
// bonded_out[m]; bonded_in is per particle. Returns the number of touching candidates.
template <class Normal, class Damping, class Friction, class Bond>
DEPOSTRESS_SIMD_CLONES int wall_contacts(const Normal normal, const Damping damping, const Friction friction,
                                         const Bond bond, const StateView s, const int* __restrict cand,
                                         int m_begin, int m_end, double surface_z, const Vec3 wall_velocity_in, double dt,
                                         double* __restrict force, double* __restrict moment,
                                         double* __restrict contact_radius, const BondFlag* __restrict bonded_in,
                                         BondFlag* __restrict bonded_out) {
  constexpr bool kTangential = Friction::active || Bond::active;
  const V n_wall(0.0, 0.0, -1.0);
  const V wall_velocity(wall_velocity_in.x(), wall_velocity_in.y(), wall_velocity_in.z());
  const double* __restrict x = s.x;
  const double* __restrict v = s.v;
  const double* __restrict w = s.w;
  const double* __restrict radius = s.radius;
  int contacts = 0;
#pragma GCC ivdep
  for (int m = m_begin; m < m_end; ++m) {
    const int i = cand[m];
    const double r = radius[i];
    const double gap_overlap = r - (x[3 * i + 2] - surface_z);
    const bool touching = gap_overlap > 0.0;
    contacts += touching ? 1 : 0;
    const double on = touching ? 1.0 : 0.0;  // as in pair_contacts: zero overlap, then scaled
    const double overlap = touching ? gap_overlap : 0.0;
    const NormalContact c = normal.wall(r, overlap);
    V f = -c.force * n_wall;
    if constexpr (Damping::active) f += damping(wall_velocity - load3(v, i), n_wall, c.area);
    if constexpr (kTangential) {
      const V vci = load3(v, i) + load3(w, i).cross(r * n_wall);
      const V vt = tangential_part(wall_velocity - vci, n_wall);
      V ft = V::Zero();
      if constexpr (Friction::active) ft += friction(vt, c.area, dt, c.force);
      if constexpr (Bond::active) {
        const double strain = overlap / r;  // [choice] E_iw = delta/R_i
        const bool bonded = touching & ((bonded_in[i] != 0) | bond.activates(strain));
        const double held = bonded ? 1.0 : 0.0;
        f += (held * bond.normal(strain, c.area)) * n_wall;
        ft += held * bond.rotational(vt, c.area, dt);
        bonded_out[m] = bonded ? 1 : 0;
      }
      f += ft;
      store3(moment, m, on * (r * n_wall).cross(ft));
    }
    store3(force, m, on * f);
    contact_radius[m] = on * c.contact_radius;
  }
  return contacts;
}

}  // namespace depostress::contact_loops
