// Stops a run whose step size has collapsed so far that it cannot finish in a reasonable number
// of steps, with a diagnosis, instead of leaving it to grind on for hours. Every `window`
// accepted steps it projects the steps still needed from the mean step of that window:
//   projected = steps so far + (duration - t) / mean(dt over the window),
// and trips when the projection exceeds the budget (integrator.max_steps). A dip of Dt at the
// first impacts that recovers within a window does not trip it; a step held 100x below Dt_lim
// for a whole window does, whatever the cause (a stiff or ill-posed law, an unresolvable jam).
#pragma once

#include "common/archive.h"
#include "common/types.h"

#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>

namespace depostress {

class StallGuard {
 public:
  struct Verdict {
    double mean_dt, min_dt;          // [s] over the last window
    double mean_iterations;          // fixed-point iterations per step over the window
    std::int64_t restarts;           // over the window
    std::int64_t projected_steps;    // to reach the end at the window's mean step
  };

  StallGuard(double duration, std::int64_t budget, int window = 1000)
      : duration_(duration), budget_(budget), window_(window) {}

  // After each accepted step; returns the verdict when the run should stop.
  std::optional<Verdict> after_step(double t, double dt_used, int iterations, int restarts, std::int64_t steps) {
    sum_dt_ += dt_used, min_dt_ = dt_used < min_dt_ ? dt_used : min_dt_;
    iterations_ += iterations, restarts_ += restarts;
    if (++count_ < window_) return std::nullopt;
    Verdict v{sum_dt_ / count_, min_dt_, double(iterations_) / count_, restarts_, 0};
    const double remaining = duration_ - t;
    const double projected = double(steps) + (remaining > 0.0 ? remaining / v.mean_dt : 0.0);
    v.projected_steps = projected > 9e18 ? std::numeric_limits<std::int64_t>::max() : std::llround(projected);
    count_ = 0, sum_dt_ = 0.0, min_dt_ = std::numeric_limits<double>::infinity(), iterations_ = 0, restarts_ = 0;
    if (budget_ > 0 && projected > double(budget_)) return v;
    return std::nullopt;
  }

  std::int64_t budget() const { return budget_; }
  // The window in progress (checkpoints).
  void save_state(ArchiveWriter& a) const {
    a.section("stall_guard");
    a.put(count_), a.put(sum_dt_), a.put(min_dt_), a.put(iterations_), a.put(restarts_);
  }
  void load_state(ArchiveReader& a) {
    a.section("stall_guard");
    a.get(count_), a.get(sum_dt_), a.get(min_dt_), a.get(iterations_), a.get(restarts_);
  }

 private:
  double duration_;
  std::int64_t budget_;  // <= 0: never trips
  int window_;
  int count_ = 0;
  double sum_dt_ = 0.0, min_dt_ = std::numeric_limits<double>::infinity();
  std::int64_t iterations_ = 0, restarts_ = 0;
};

// The energy guard of a closed scene (gravity its only energy source; Simulation::check_energy):
// its laws dissipate or conserve energy, so the kinetic energy never exceeds what it had plus the
// work gravity has done, W(t) = sum_i m_i g . (x_i(t) - x_i(0)), for the gravity vector as given.
// Straight down (or zero), W is bounded in advance by the drop to one radius below the surface:
// a constant bound, free to check. With horizontal components, or pointing up (away from the
// substrate), nothing bounds W in advance, so the bound follows it: 1.1 (KE(0) + W(t)).
inline bool gravity_bound_follows_work(const Vec3& g) { return g.x() != 0.0 || g.y() != 0.0 || g.z() > 0.0; }

// sum_i m_i g . x_i [J] (minus the potential energy of the particles in the field g); the total
// mass [kg] in *total_mass.
template <class Masses, class Positions>
double gravity_potential_work(const Vec3& g, const Masses& mass, const Positions& x, double* total_mass = nullptr) {
  double w = 0.0, m = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i) w += mass[i] * g.dot(x[i]), m += mass[i];
  if (total_mass) *total_mass = m;
  return w;
}

// What the time discretization itself adds in free flight, where the bound follows the work: the
// phi-method moves a falling body by dt^2 g (n^2/2 + n (phi - 1/2)) in n steps, so its kinetic
// energy exceeds the work by M |g|^2 dt t (1/2 - phi) (zero for phi >= 1/2) [J].
inline double free_flight_energy_allowance(double phi, double total_mass, const Vec3& g, double dt_lim, double t) {
  return phi < 0.5 ? (0.5 - phi) * total_mass * g.squaredNorm() * dt_lim * t : 0.0;
}

// The default budget of integrator.max_steps = 0: 100 x duration / Dt_lim (a mean step of 1 %
// of Dt_lim over the whole run) and at least 10^5 steps.
inline std::int64_t default_step_budget(double duration, double dt_lim) {
  const double b = 100.0 * duration / dt_lim;
  return b < 1e5 ? 100000 : (b > 9e18 ? std::numeric_limits<std::int64_t>::max() : std::int64_t(b));
}

}  // namespace depostress
