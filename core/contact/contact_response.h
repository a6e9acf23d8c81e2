// The response of one contact, docs/MODEL.md (7)-(17): normal law, dissipation, friction and
// bonding composed once into the force and moment on body i. The pair and the wall loops
// (dynamics/contact_loops.h) both call it; they differ only in the geometry they hand over
// (PairGeometry, WallGeometry below).
//
// Each law is a type with a static `active`; a switched-off law is a `No...` type and its part is
// removed by `if constexpr`, so it costs neither code nor a branch. The geometry carries the
// loaded velocities by value: what a switched-off law would have read is never used, and the
// compiler drops the load. Written branch-free (selects, products by 0/1) so the loops vectorize.
#pragma once

#include "contact/friction.h"
#include "contact/normal_laws.h"

namespace depostress {

// The two bodies of a pair contact (i < j), seen from i.
template <class V>
struct PairGeometry {
  bool touching;     // (5)
  V n;               // n_ij, unit normal from i toward j (9)
  double d;          // centre distance
  double overlap;    // delta (6), 0 when not touching
  double r_i, r_j;
  double k_ij;       // pair stiffness K_p,ij (37)
  V v_i, w_i, v_j, w_j;
  bool bonded_before;  // the accepted bond state (contact/bonding.h)

  template <class Normal>
  [[gnu::always_inline]] NormalContact normal_contact(const Normal& law) const { return law.pair(r_i, r_j, d, overlap, k_ij); }
  [[gnu::always_inline]] V centre_velocity() const { return v_j - v_i; }  // (10)
  // (3), (13): the contact-point velocity of j minus that of i.
  [[gnu::always_inline]] V contact_velocity() const {
    const V vci = v_i + w_i.cross(r_i * n);
    const V vcj = v_j - w_j.cross(r_j * n);
    return vcj - vci;
  }
  [[gnu::always_inline]] double strain() const { return overlap / (r_i + r_j); }  // (8)
  // The stored moment is n_ij x F_t: each body's moment is its radius times it (the reduction
  // applies the radii, dynamics/deterministic_reduction.h).
  [[gnu::always_inline]] V moment_arm() const { return n; }
};

// A particle against the substrate plane, whose normal from the particle is -z.
template <class V>
struct WallGeometry {
  bool touching;
  V n;               // (0, 0, -1)
  double overlap;    // R_i - (z_i - surface), 0 when not touching
  double r;
  V v_i, w_i;
  V wall_velocity;
  bool bonded_before;

  template <class Normal>
  [[gnu::always_inline]] NormalContact normal_contact(const Normal& law) const { return law.wall(r, overlap); }
  [[gnu::always_inline]] V centre_velocity() const { return wall_velocity - v_i; }
  [[gnu::always_inline]] V contact_velocity() const { return wall_velocity - (v_i + w_i.cross(r * n)); }
  [[gnu::always_inline]] double strain() const { return overlap / r; }  // [choice] E_iw = delta/R_i
  [[gnu::always_inline]] V moment_arm() const { return r * n; }
};

template <class V>
struct ContactResponse {
  V force;                      // on body i, before the 0/1 factor of a lane that does not touch
  V moment;                     // moment_arm x F_t (only with friction or bonding)
  bool bonded;                  // the bond state this iterate would accept (only with bonding)
  double contact_radius;        // a [m]
};

template <class Normal, class Damping, class Friction, class Bond>
struct ContactLaws {
  Normal normal;
  Damping damping;
  Friction friction;
  Bond bond;

  static constexpr bool tangential = Friction::active || Bond::active;  // anything that makes moments
  static constexpr bool bonding = Bond::active;

  // Always inlined: the loops are compiled per ISA (common/simd_clones.h), and a call left out of
  // line would run the baseline ISA's code (no FMA: other bits) and stop the vectorization.
  template <class Geometry>
  [[gnu::always_inline]] auto respond(const Geometry& g, double dt) const {
    using V = decltype(g.n);
    const NormalContact c = g.normal_contact(normal);  // (7) or (44)
    V f = -c.force * g.n;                               // pushes i away from the other body
    if constexpr (Damping::active) f += damping(g.centre_velocity(), g.n, c.area);  // (10)
    V moment = V::Zero();
    bool bonded = false;
    if constexpr (tangential) {
      const V vt = tangential_part(g.contact_velocity(), g.n);  // (14)
      V ft = V::Zero();
      if constexpr (Friction::active) ft += friction(vt, c.area, dt, c.force);  // (11)-(15)
      if constexpr (Bond::active) {
        const double strain = g.strain();
        bonded = g.touching & (g.bonded_before | bond.activates(strain));  // no short circuit
        const double held = bonded ? 1.0 : 0.0;
        f += (held * bond.normal(strain, c.area)) * g.n;  // (16): toward the other body
        ft += held * bond.rotational(vt, c.area, dt);      // (17)
      }
      f += ft;
      moment = g.moment_arm().cross(ft);
    }
    return ContactResponse<V>{f, moment, bonded, c.contact_radius};
  }
};

}  // namespace depostress
