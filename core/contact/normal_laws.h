// Normal contact laws. Overlap power law (7)-(9) with the Appendix-B area, and Hertz (44)-(45).
// Each returns the repulsive force magnitude together with the contact area A and radius a that
// the dissipation, friction and bonding laws use.
#pragma once

#include "contact/contact_area.h"

#include <cmath>

namespace depostress {

// |E|^p as a type: the paper's p = 2 is a multiply, so the contact loops (compiled for SIMD) hold
// no pow call and no branch; any other exponent is RealPower.
struct SquarePower {
  double operator()(double strain) const { return strain * strain; }
  double exponent() const { return 2.0; }
};
struct RealPower {
  double p = 2.0;
  double operator()(double strain) const { return std::pow(strain, p); }
  double exponent() const { return p; }
};

struct NormalContact {
  double force = 0.0;           // [N] repulsive magnitude, >= 0
  double area = 0.0;            // [m^2] A = pi a^2
  double contact_radius = 0.0;  // [m] a
};

// (7): |Psi^con,n| = K_p,ij |E_ij|^pp A_ij, E_ij = delta/(R_i + R_j); wall: K_w |E|^pp A with
// E = delta/R_i (docs/MODEL.md section 3 [choice]).
template <class Power>
struct OverlapPowerLaw {
  Power power;      // |E|^pp
  double kw = 1e9;  // [N/m^2] wall stiffness K_w

  NormalContact pair(double r_i, double r_j, double d, double overlap, double k_ij) const {
    const double a2 = pair_contact_radius_sq(r_i, r_j, d);
    const double area = disc_area(a2);
    return {k_ij * power(overlap / (r_i + r_j)) * area, area, std::sqrt(a2)};
  }
  NormalContact wall(double r, double overlap) const {
    const double a2 = wall_contact_radius_sq(r, overlap);
    const double area = disc_area(a2);
    return {kw * power(overlap / r) * area, area, std::sqrt(a2)};
  }
  // Elastic energy stored in a wall contact at overlap delta (for energy-conservation tests):
  // U = K_w pi / R^pp * (2R delta^(pp+2)/(pp+2) - delta^(pp+3)/(pp+3)).
  double wall_energy(double r, double overlap) const {
    if (overlap <= 0) return 0.0;
    const double pp = power.exponent();
    return kw * std::numbers::pi / std::pow(r, pp) *
           (2.0 * r * std::pow(overlap, pp + 2) / (pp + 2) - std::pow(overlap, pp + 3) / (pp + 3));
  }
};

// (44): |Psi^con,n| = 4/3 sqrt(R*) E* delta^(3/2), a = sqrt(R* delta); (45) wall: R* = R_i.
struct HertzLaw {
  double e_star_pair = 0.0;  // [Pa] ((1-nu_i^2)/E_i + (1-nu_j^2)/E_j)^-1, equal materials
  double e_star_wall = 0.0;  // [Pa] particle against the substrate material

  static double effective_modulus(double e1, double nu1, double e2, double nu2) {
    return 1.0 / ((1.0 - nu1 * nu1) / e1 + (1.0 - nu2 * nu2) / e2);
  }
  NormalContact pair(double r_i, double r_j, double /*d*/, double overlap, double /*k_ij*/) const {
    const double r_star = r_i * r_j / (r_i + r_j);
    return hertz(r_star, e_star_pair, overlap);
  }
  NormalContact wall(double r, double overlap) const { return hertz(r, e_star_wall, overlap); }
  double wall_energy(double r, double overlap) const {
    return overlap <= 0 ? 0.0 : 8.0 / 15.0 * std::sqrt(r) * e_star_wall * std::pow(overlap, 2.5);
  }

 private:
  static NormalContact hertz(double r_star, double e_star, double overlap) {
    const double a2 = r_star * overlap;
    return {4.0 / 3.0 * std::sqrt(r_star) * e_star * overlap * std::sqrt(overlap), disc_area(a2), std::sqrt(a2)};
  }
};

}  // namespace depostress
