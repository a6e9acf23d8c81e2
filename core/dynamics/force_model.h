// The force model of docs/MODEL.md (1): assembled once from the scene so that only the enabled laws
// exist. Contact categories (normal, dissipation, friction, bonding) are std::variant members
// with a `No...` alternative; one std::visit per evaluation picks the instantiation of the pair
// loop, so a switched-off law has neither code nor a branch in the hot loop. Body forces are a
// list of enabled terms, each applied in its own tight loop.
#pragma once

#include "common/archive.h"
#include "common/contact_load.h"
#include "contact/bonding.h"
#include "contact/dissipation.h"
#include "contact/friction.h"
#include "contact/normal_laws.h"
#include "dynamics/contact_history.h"
#include "dynamics/contact_workspace.h"
#include "fields/body_forces.h"
#include "neighbors/neighbor_list.h"
#include "particles/particle_set.h"
#include "scene/scene.h"

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <variant>
#include <vector>

namespace depostress {

// Substrate surface at the evaluation time.
struct WallState {
  double surface_z = 0.0;          // [m]
  Vec3 velocity{0.0, 0.0, 0.0};    // [m/s]
};

// Kinematic state the forces are evaluated at (an iterate, not necessarily the accepted state).
struct StateRef {
  const std::vector<Vec3>& x;
  const std::vector<Vec3>& v;
  const std::vector<Vec3>& w;
};

// What one evaluation hands out (the integrator, the records and the contact loads read it):
// the loads per particle and per wall candidate, and the contact counts. The two other parts of
// an evaluation's data are the bond state (dynamics/contact_history.h) and the loops' scratch
// (dynamics/contact_workspace.h).
struct ForceLoads {
  std::vector<Vec3> force;   // [N] total per particle
  std::vector<Vec3> moment;  // [N m] (only when rotation is active)
  // per wall candidate m
  std::vector<Vec3> wall_force;             // [N] on the particle
  std::vector<Vec3> wall_moment;            // [N m] on the particle
  std::vector<double> wall_contact_radius;  // [m], 0 when not touching
  int n_pair_contacts = 0;
  int n_wall_contacts = 0;
};

// Every field, bit for bit (checkpoints): the loads of the last evaluation are those of the
// accepted state, which the next step starts from.
void save_state(const ForceLoads& b, ArchiveWriter& a);
void load_state(ForceLoads& b, ArchiveReader& a);
void account_memory(const ForceLoads& b, MemoryAccount& a);  // "loads.<array>"

// Benchmarks: false keeps add_contact_loads_then's two passes on one thread too (the reference
// the fused sweep is measured against; the numbers are the same either way).
inline bool& fused_sweep() {
  static bool on = true;
  return on;
}

class ForceModel {
 public:
  explicit ForceModel(const Scene& scene);

  // Sets the per-particle constants the laws need (K_p,i after thermal softening) for
  // particles [first, size).
  void initialize_particles(ParticleSet& p, std::size_t first) const;

  // Evaluates every enabled force at `state` for time step `dt` (friction (11) depends on it):
  // body_loads on every particle, then add_contact_loads.
  void evaluate(const ParticleSet& p, const StateRef& state, const NeighborList& nl, const WallState& wall,
                double dt, ContactHistory& history, ContactWorkspace& work, ForceLoads& out) const;

  // The part of an evaluation that needs no neighbours: forces of particles [begin, end) set to
  // their body forces at `state`, moments to zero. The integrator runs it on each block of
  // particles right after updating the block, while its state is still in cache.
  void body_loads(const ParticleSet& p, const StateRef& state, int begin, int end, ForceLoads& out) const;

  // The rest: adds the wall, pair and near-field loads at `state` to forces holding the body
  // loads. Reads the accepted bond state of `history` and writes its proposal.
  void add_contact_loads(const ParticleSet& p, const StateRef& state, const NeighborList& nl, const WallState& wall,
                         double dt, ContactHistory& history, ContactWorkspace& work, ForceLoads& out) const;

  // add_contact_loads, then after(b, begin, end) -> int on every block of particles (common/
  // parallel.h's for_blocks) in order; returns the sum of what `after` returned. On one thread
  // the two are one sweep: the pair candidates are taken row block by row block, and a block's
  // particles are handed to `after` as soon as their sums are complete (every pair naming a
  // particle sits in a row at or before its own), while its state, loads and candidates are
  // still in cache; `after` may then change the block's state (the integrator's update), as no
  // later row reads it. The same numbers as the two calls in turn (tested).
  using BlockPass = std::function<int(int block, int begin, int end)>;
  int add_contact_loads_then(const ParticleSet& p, const StateRef& state, const NeighborList& nl,
                             const WallState& wall, double dt, ContactHistory& history, ContactWorkspace& work,
                             ForceLoads& out, const BlockPass& after) const;

  // At an accepted state, after its evaluation: the proposed bond state becomes the state.
  void accept_bonds(const NeighborList& nl, ContactHistory& history) const;

  // Before a neighbour rebuild of `nl` in place: the bond flags to carry over are noted.
  void prepare_rebuild(const NeighborList& nl, ContactHistory& history) const;
  // After it: the noted bond flags carried over to the new lists, the workspace and the loads sized.
  void resize_after_rebuild(const NeighborList& new_nl, std::size_t n_particles, ContactHistory& history,
                            ContactWorkspace& work, ForceLoads& out) const;
  // The workspace sized for `nl` (also after a checkpoint is loaded: it is not stored).
  void size_workspace(const NeighborList& nl, ContactWorkspace& work) const;

  // The loads the particles apply to the substrate, from the last evaluation.
  ContactLoads contact_loads(const ParticleSet& p, const NeighborList& nl, const ForceLoads& out) const;

  bool rotation_active() const { return rotation_; }
  double pair_cutoff() const { return near_field_ ? near_field_->cutoff : 0.0; }
  // True when a law can add energy to the particles from outside: Lorentz, magnetic, near field.
  bool has_field_terms() const;
  std::string describe() const;

 private:
  using NormalVariant = std::variant<OverlapPowerLaw<SquarePower>, OverlapPowerLaw<RealPower>, HertzLaw>;
  using DampingVariant = std::variant<NoDamping, ContactDashpot>;
  using FrictionVariant = std::variant<NoFriction, RegularizedFriction>;
  using BondVariant = std::variant<NoBonding, AdhesiveBond<SquarePower>, AdhesiveBond<RealPower>>;
  using BodyTerm = std::variant<Gravity, StokesDamping, LorentzForce, MagneticGradientForce>;

  NormalVariant normal_;
  DampingVariant damping_;
  FrictionVariant friction_, wall_friction_;
  BondVariant bonding_, wall_bonding_;
  std::vector<BodyTerm> body_terms_;
  std::optional<NearFieldLaw> near_field_;
  NearFieldScaling near_field_scaling_ = NearFieldScaling::None;
  ContactParams contact_;
  bool rotation_ = false;
};

}  // namespace depostress
