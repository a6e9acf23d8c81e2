// One realization of the computation of Fig. 4: sources -> (DEM step -> contact loads)* with
// output frames at fixed simulated times. The observer receives every accepted step and every
// frame; stress evaluation and file output live outside core/dynamics.
#pragma once

#include "common/contact_load.h"
#include "dynamics/force_model.h"
#include "dynamics/phi_integrator.h"
#include "dynamics/stall_guard.h"
#include "neighbors/neighbor_list.h"
#include "particles/particle_set.h"
#include "particles/sources.h"
#include "scene/scene.h"

#include <cstdint>
#include <memory>
#include <vector>

namespace depostress {

struct StepRecord {
  double time = 0.0;        // [s] after the step
  double dt = 0.0;          // [s] accepted step size (0 for the initial record)
  int iterations = 0;
  int restarts = 0;
  double kinetic_energy = 0.0;   // [J]
  Vec3 substrate_force{0, 0, 0}; // [N] sum of the contact loads, substrate frame (Fz > 0 presses)
  int n_wall_contacts = 0;
  int n_pair_contacts = 0;
  std::size_t n_particles = 0;
};

// Tests and benchmarks: false keeps the per-step scans as passes of their own (the reference
// the folded passes are checked against; the same numbers).
inline bool& fold_state_passes() {
  static bool on = true;
  return on;
}

class Simulation;

class SimulationObserver {
 public:
  virtual ~SimulationObserver() = default;
  virtual void on_step(const StepRecord&) {}
  virtual void on_frame(int /*frame*/, double /*time*/, const ParticleSet&, const ContactLoads&) {}
  // After frame `frame` >= 1 has been handed over: the simulation's state is complete here (no
  // step half done), the moment a checkpoint can be taken (Simulation::save_state).
  virtual void after_frame(int /*frame*/, const Simulation&) {}
};

class Simulation {
 public:
  Simulation(const Scene& scene, std::uint64_t seed);

  // Runs to scene.simulation.duration; frames at k * output.frame_interval and at the end. After
  // load_state it continues with the frame after the checkpoint's.
  void run(SimulationObserver& observer);

  // The complete state between two steps, bit for bit: particles, lists, bond state and forces,
  // step size and counters, the sources' random streams, the stall guard's window, the next
  // frame. load_state on a Simulation constructed from the same scene and seed continues the run
  // exactly as if it had never stopped.
  void save_state(ArchiveWriter& a) const;
  void load_state(ArchiveReader& a);
  int next_frame() const { return next_frame_; }

  // One accepted step that does not pass t_limit. For tests and drivers.
  StepResult advance(double t_limit);

  double time() const { return t_; }
  double dt() const { return dt_; }
  const ParticleSet& particles() const { return particles_; }
  ParticleSet& particles_mutable() { return particles_; }  // tests: set up states by hand
  // Re-evaluates the forces at the accepted state (after editing it by hand).
  void refresh();
  // The loads of the last evaluation (at the accepted state between steps).
  const ForceLoads& forces() const { return loads_; }
  const ContactHistory& contact_history() const { return history_; }
  const ForceModel& model() const { return model_; }
  const NeighborList& neighbors() const { return nl_; }
  ContactLoads contact_loads() const { return model_.contact_loads(particles_, nl_, loads_); }
  StepRecord record(const StepResult* step) const;
  std::int64_t evaluations() const { return evaluations_; }
  std::int64_t steps() const { return steps_; }
  std::int64_t restarts() const { return restarts_; }
  // Neighbour-list builds so far, the initial one included.
  std::int64_t neighbor_builds() const { return builds_; }
  // Every array the DEM holds, by name (common/memory_account.h).
  MemoryAccount memory_account() const;

 private:
  // body_done: loads_ already holds the body forces at `s` (left there by the integrator).
  // update_bonds: `s` is accepted, its proposed bond state becomes the state.
  void evaluate_at(const StateRef& s, double t, double dt, bool update_bonds, bool body_done);
  // Emit from nozzles, rebuild lists when needed, forces at the new state. `measured`: the
  // integrator's pass left the accepted state's block scans (ForceEvaluator::measure).
  void after_accept(bool measured);
  [[noreturn]] void fail_stalled(const StallGuard::Verdict& v, std::int64_t budget) const;
  // The energy a closed, gravity-driven scene can ever have (see energy_bound_); a state beyond it
  // means the time integration is unstable.
  void check_energy() const;
  void rebuild_lists(double surface_z);
  // Kinetic energy (kept for record) and largest |v|^2 [m^2/s^2] of the accepted state.
  double measure_state();
  // The same from the per-block scans already taken (measure_state's, or the integrator's).
  double sum_block_scans();

  const Scene& scene_;
  ParticleSet particles_;
  ForceModel model_;
  NeighborList nl_;
  PhiIntegrator integrator_;
  // An evaluation's data in three parts (dynamics/force_model.h): the bond state that persists
  // across steps, the loops' scratch, and the loads handed out.
  ContactHistory history_;
  ContactWorkspace work_;
  ForceLoads loads_;
  std::vector<NozzleSource> nozzles_;
  double t_ = 0.0;
  double dt_ = 0.0;
  std::int64_t evaluations_ = 0, steps_ = 0, restarts_ = 0, builds_ = 0;
  int next_frame_ = 0;  // the frame run() emits next
  StallGuard stall_;
  NeighborList::Drift drift_;  // since the last build, at the accepted state
  double kinetic_energy_ = 0.0;  // [J] at the accepted state
  // [J] 1.1 x (KE + every joule gravity can release down to one radius below the surface) at
  // t = 0, for scenes whose only energy source is gravity (no nozzles, no moving substrate, no
  // fields, no near field, no moving ambient medium): their laws are dissipative or conservative,
  // so more kinetic energy than this is instability (e.g. phi < 0.5 on stiff contacts). +inf otherwise.
  // Gravity with horizontal components or pointing up: the constant part 1.1 (KE(0) - sum m g.x(0))
  // of a bound that follows the work gravity does (dynamics/stall_guard.h).
  double energy_bound_ = 0.0;
  std::vector<double> block_energy_, block_speed_sq_;  // per block of particles
  std::vector<NeighborList::DriftPart> block_drift_;   // per block, the integrator's scans only
};

}  // namespace depostress
