// Time integration of Appendix A and algorithm A3 (docs/MODEL.md section 8): the trapezoidal
// phi-rule (26)-(28) solved by fixed-point iteration (30), the error eps_K, the step-size factor
// Phi_K = (TOL/eps_0)^(1/(p K_d)) / (eps_K/eps_0)^(1/(p K)), Dt <= Dt_lim, and the restart of a
// step that does not converge within K_d iterations. Rotations use the same phi-rule inside the
// same iteration (skipped entirely when nothing produces moments).
#pragma once

#include "dynamics/force_model.h"
#include "scene/scene.h"

#include <functional>
#include <vector>

namespace depostress {

struct StepResult {
  double dt_used = 0.0;     // [s] the accepted step
  double dt_next = 0.0;     // [s] suggestion for the next step
  int iterations = 0;       // fixed-point iterations K of the accepted attempt
  int restarts = 0;         // attempts thrown away before it
  int evaluations = 0;      // force evaluations spent (all attempts)
  double error = 0.0;       // eps_K at acceptance
  bool measured = false;    // ForceEvaluator::measure saw every block of the accepted state
};

// What the integrator asks of the force model at an iterate, in two parts: `body` sets the forces
// of particles [begin, end) to their body forces (moments to zero), called block by block right
// after the block's update while its state is in cache; `contacts` adds the contact loads once
// every block is done (ForceModel::body_loads and add_contact_loads).
// `contacts_then` adds the contact loads and then runs `after` on every block of particles in
// order (ForceModel::add_contact_loads_then: on one thread one sweep, each block handed over as
// soon as its loads are complete); it returns the sum of what `after` returned.
// `measure` (optional) scans block `block` = particles [begin, end) of an iterate right after its
// update, while it is in cache (Simulation: kinetic energy, largest speed, drift since the list
// build), in the passes of K >= 2. The accepted iterate is the last one updated, so when a step
// is accepted at K >= 2 (StepResult::measured) the last scan of every block is the accepted
// state's; the scans of rejected iterates are overwritten by later ones. At K = 1 nothing is scanned.
struct ForceEvaluator {
  using BlockPass = std::function<int(int block, int begin, int end)>;
  std::function<void(const StateRef& state, int begin, int end, ForceLoads& buf)> body;
  std::function<void(const StateRef& state, double time, double dt, ForceLoads& buf)> contacts;
  std::function<int(const StateRef& state, double time, double dt, ForceLoads& buf, const BlockPass& after)>
      contacts_then;
  std::function<void(const StateRef& state, int block, int begin, int end)> measure;
};

// Phi_K of A3; exposed for tests. Returns +inf when eps_K == 0 (no change at all: grow to Dt_lim).
double step_size_factor(double tol, double eps0, double eps_k, int k, int kd, double p);

class PhiIntegrator {
 public:
  PhiIntegrator(const IntegratorParams& params, bool rotation);

  // Advances `p` from its accepted state at time t by one accepted step of size <= min(dt, dt_cap).
  // `buf` holds the forces at the accepted state on entry and the body forces at the new accepted
  // state on exit (its contact loads are for the caller to add: the neighbour lists may change). Throws NumericalError (with a diagnosis) when Dt falls below dt_min or the state or
  // forces become non-finite.
  // `travel_cap` [m]: no particle may move farther than this within the step (the neighbour
  // lists stay valid); an iterate that does, or that moves a particle more than
  // max_travel * R_i, restarts the step at half the size ([choice], docs/MODEL.md).
  StepResult step(ParticleSet& p, double t, double dt, double dt_cap, double travel_cap,
                  const ForceEvaluator& evaluate, ForceLoads& buf);

  // The iterates' and Psi(t)'s bytes, named "integrator.<array>".
  void account_memory(MemoryAccount& a) const;

 private:
  [[noreturn]] void fail_non_finite(const ParticleSet& p, double t, double dt, const ForceLoads& buf) const;

  IntegratorParams params_;
  bool rotation_;
  std::vector<Vec3> f0_, m0_, xk_, vk_, wk_;  // Psi(t), M(t) and the iterates
  std::vector<double> block_num_, block_den_;  // per block of particles: sums of the eps_K terms
};

}  // namespace depostress
