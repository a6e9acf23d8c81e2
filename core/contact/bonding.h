// Adhesive bonding (16)-(17). In contact with |E| >= E* a normal bond pulls i toward j with
// K_nb |E|^pb A n_ij and a rotational bond of stick form K_rb |v_tau,rel| A dt tau acts.
// Persistence rule ([choice], docs/MODEL.md): a bond that formed stays active while the bodies stay in
// contact even if |E| falls below E* again (hysteresis), and breaks when they separate (delta <= 0),
// where law (16) carries no force anyway (A = 0). Bond state is updated only at accepted states.
#pragma once

#include "contact/normal_laws.h"
#include "common/types.h"

#include <cstdint>

namespace depostress {

// Per-contact bond state (0/1). Four bytes, the lane width of the candidate indices: with
// one-byte flags the vectorizer widens every double of the contact loop to 64 lanes and spills
// (47 vs 92 us per 6 000 candidates measured).
using BondFlag = std::int32_t;

struct NoBonding {
  static constexpr bool active = false;
};

template <class Power>  // SquarePower or RealPower (contact/normal_laws.h)
struct AdhesiveBond {
  static constexpr bool active = true;
  double e_star = 0.02;
  double knb = 0.0;
  Power power;  // |E|^pb
  double krb = 0.0;

  bool activates(double strain) const { return strain >= e_star; }
  // Attractive normal magnitude (acts along +n_ij on i).
  double normal(double strain, double area) const { return knb * power(strain) * area; }
  // Rotational bond force on i (17), v_tau_rel = v_tau,j^c - v_tau,i^c.
  template <class V>  // Vec3 or LaneVec3
  V rotational(const V& v_tau_rel, double area, double dt) const { return (krb * area * dt) * v_tau_rel; }
};

}  // namespace depostress
