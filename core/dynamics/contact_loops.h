// The contact loops of one force evaluation (docs/MODEL.md (5)-(17) and section 3), written once and
// instantiated per law combination by the force model.
//
// Why they look like this: one evaluation of the paper scene visits ~4 500 pair candidates (the
// Verlet skin's shell included), about 40 % of them touching, and the phi-scheme needs two
// evaluations per step. A loop with a branch per candidate and sqrt -> divide chains per contact
// is latency- and misprediction-bound, so the pair candidates go through two flat passes:
//   1. list_touching: the distance test over every candidate, the touching ones into a list
//      (branch-free append);
//   2. pair_contacts over the list: the laws, into outputs per list entry;
// then DeterministicReduction adds them to the particles in one order for any thread count
// (dynamics/deterministic_reduction.h). The laws of a contact are composed once,
// contact/contact_response.h: both loops here only load the geometry and store the response.
// Pass 2 has no branch at all: every lane computes its contact (at zero overlap when not
// touching, the case when the list holds every candidate) and is scaled by 0 or 1. Compiled as
// SIMD clones (AVX-512, AVX2, baseline; picked at load time) they evaluate 4-8 candidates per
// instruction. The laws are the same inline functions the unit tests check; they are written
// branch-free for this reason.
//
// Each candidate k (or wall candidate m) is written by exactly one iteration, so any split of the
// range over threads gives the same numbers.
#pragma once

#include "common/lane_vec3.h"
#include "common/simd_clones.h"
#include "common/types.h"
#include "contact/bonding.h"
#include "contact/contact_response.h"
#include "contact/thermal_softening.h"

#include <cmath>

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

// Pass 1: appends to list[0..) every k in [k_begin, k_end) whose pair touches, (5):
// |x_j - x_i|^2 < touch2[k] = (R_i + R_j)^2 (row[k] = i < col[k] = j), or every k when `every`;
// returns how many. The bond state (bonded, if not null) of each candidate that does not touch
// is zeroed, so it is zero for every candidate not listed.
// `prefetch`: request partners' positions ahead (worth it once the positions outgrow the cache,
// prefetch_partners).
inline bool prefetch_partners(int n_particles) { return n_particles > 40000; }  // 24 B each beyond 1 MiB of L2
int list_touching(const double* x, const int* row, const int* col, const double* touch2, int k_begin, int k_end,
                  bool every, bool prefetch, int* list, BondFlag* bonded);

// After pass 2: bond state of list entry c to candidate list[c].
void scatter_bonds(const int* list, int c_begin, int c_end, const BondFlag* bonded_c, BondFlag* bonded);

// Pass 2: the pair candidates k = list[c], c in [c_begin, c_end) (row[k] = i < col[k] = j).
// Writes per entry c: force[c] on i, moment[c] = n_ij x F_tangential (each body's moment is its
// radius times this), bonded_out[c] (the bond state this iterate would accept); bonded_in is per
// candidate k. Returns the number of touching entries.
template <class Laws>
DEPOSTRESS_SIMD_CLONES int pair_contacts(const Laws laws, const StateView s, const int* __restrict row,
                                         const int* __restrict col, const int* __restrict list, int c_begin,
                                         int c_end, double dt, double* __restrict force, double* __restrict moment,
                                         const BondFlag* __restrict bonded_in, BondFlag* __restrict bonded_out) {
  // Restrict-qualified copies: the outputs never alias the state, so no runtime alias checks.
  const double* __restrict x = s.x;
  const double* __restrict v = s.v;
  const double* __restrict w = s.w;
  const double* __restrict radius = s.radius;
  const double* __restrict stiffness = s.stiffness;
  int contacts = 0;
#pragma GCC ivdep
  for (int e = c_begin; e < c_end; ++e) {
    const int k = list[e];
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
    const PairGeometry<V> g{touching, inv_d * dx, d, touching ? rsum - d : 0.0, ri, rj,
                            pair_stiffness(stiffness[i], stiffness[j]), load3(v, i), load3(w, i), load3(v, j),
                            load3(w, j), bonded_in[k] != 0};
    const auto r = laws.respond(g, dt);
    if constexpr (Laws::tangential) store3(moment, e, on * r.moment);
    if constexpr (Laws::bonding) bonded_out[e] = r.bonded ? 1 : 0;
    store3(force, e, on * r.force);
  }
  return contacts;
}

// Wall candidates m in [m_begin, m_end) (particle cand[m]) against the substrate plane at
// surface_z moving with wall_velocity; the normal from a particle toward the substrate is -z.
// Writes force[m] and moment[m] on the particle, contact_radius[m] (0 when not touching) and
// bonded_out[m]; bonded_in is per particle. Returns the number of touching candidates.
template <class Laws>
DEPOSTRESS_SIMD_CLONES int wall_contacts(const Laws laws, const StateView s, const int* __restrict cand, int m_begin,
                                         int m_end, double surface_z, const Vec3 wall_velocity_in, double dt,
                                         double* __restrict force, double* __restrict moment,
                                         double* __restrict contact_radius, const BondFlag* __restrict bonded_in,
                                         BondFlag* __restrict bonded_out) {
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
    const WallGeometry<V> g{touching,     n_wall,       touching ? gap_overlap : 0.0, r, load3(v, i), load3(w, i),
                            wall_velocity, bonded_in[i] != 0};
    const auto c = laws.respond(g, dt);
    if constexpr (Laws::tangential) store3(moment, m, on * c.moment);
    if constexpr (Laws::bonding) bonded_out[m] = c.bonded ? 1 : 0;
    store3(force, m, on * c.force);
    contact_radius[m] = on * c.contact_radius;
  }
  return contacts;
}

}  // namespace depostress::contact_loops
