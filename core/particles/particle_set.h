// Structure-of-arrays particle storage: accepted state (r, v, omega) and per-particle constants.
// Sphere inertia I = 2/5 m R^2 (docs/MODEL.md section 1).
#pragma once

#include "common/archive.h"
#include "common/memory_account.h"
#include "common/types.h"

#include <cstdint>
#include <vector>

namespace depostress {

struct ParticleProperties {
  double radius = 0.05;       // [m]
  double density = 2000.0;    // [kg/m^3]
  double temperature = 500.0; // [K]
  double charge = 0.0;        // [C]
  double magnetic_gamma = 0.0;
  double identifier = 1.0;    // c_i of the near-field coefficients (47): +1 or -1
  int source = 0;             // index of the emitting source
};

struct ParticleSet {
  // state
  std::vector<Vec3> position;          // [m] world frame, z up
  std::vector<Vec3> velocity;          // [m/s]
  std::vector<Vec3> angular_velocity;  // [rad/s]
  // constants
  std::vector<std::int64_t> id;
  std::vector<double> radius;       // [m]
  std::vector<double> mass;         // [kg]
  std::vector<double> inv_mass;     // [1/kg]
  std::vector<double> inv_inertia;  // [1/(kg m^2)]
  std::vector<double> temperature;  // [K]
  std::vector<double> charge;       // [C]
  std::vector<double> magnetic_gamma;
  std::vector<double> identifier;   // c_i = +-1 (47)
  std::vector<double> stiffness;    // [N/m^2] K_p,i after thermal softening (35)-(37)
  std::vector<int> source;

  std::size_t size() const { return position.size(); }
  void reserve(std::size_t n);
  // Appends one sphere; stiffness is set later by the force model (it knows the contact law).
  std::size_t add(const Vec3& x, const Vec3& v, const ParticleProperties& p);
  double kinetic_energy() const;  // translational + rotational [J]
  // Of particles [begin, end) at the given velocities (the state's or an iterate's), summed in
  // the fixed order kinetic_energy() uses per block of kBlock (common/parallel.h); with
  // max_speed_sq, also the largest |v|^2 there.
  double kinetic_energy(const Vec3* velocities, const Vec3* angular_velocities, long begin, long end,
                        double* max_speed_sq = nullptr) const;
  // Reorders the particles along a Morton (Z-order) curve of cubes of side `cell`, so spheres that
  // touch sit close in memory and the pair loop's gathers hit the cache (2.5x per particle-step at
  // 100 000 randomly placed particles otherwise). Ids travel with their particles.
  void sort_spatially(double cell);

  // Every array, bit for bit (checkpoints).
  void save_state(ArchiveWriter& a) const;
  void load_state(ArchiveReader& a);
  // Every array's bytes (common/memory_account.h), named "particles.<array>".
  void account_memory(MemoryAccount& a) const;
};

}  // namespace depostress
