#include "dynamics/simulation.h"

#include "common/interrupt.h"
#include "common/parallel.h"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <limits>
#include <sstream>
#include <string>

namespace depostress {

Simulation::Simulation(const Scene& scene, std::uint64_t seed)
    : scene_(scene), model_(scene), integrator_(scene.integrator, model_.rotation_active()), dt_(scene.integrator.dt0),
      stall_(scene.simulation.duration, scene.integrator.max_steps > 0
                                            ? scene.integrator.max_steps
                                            : default_step_budget(scene.simulation.duration, scene.integrator.dt_lim)) {
  // Each source draws from its own stream derived from the realization seed.
  for (std::size_t s = 0; s < scene.sources.size(); ++s) {
    const SourceParams& src = scene.sources[s];
    const std::uint64_t source_seed = seed * 0x9E3779B97F4A7C15ULL + 0x632BE59BD9B4E019ULL * (s + 1);
    if (src.type == SourceType::RsaCylinder) {
      Random rng(source_seed);
      place_rsa_cylinder(src, static_cast<int>(s), rng, particles_, scene.file);
    } else {
      nozzles_.emplace_back(src, static_cast<int>(s), source_seed);
    }
  }
  // The pre-placed stream in Morton order of the neighbour cells (placement order is random).
  if (!particles_.radius.empty())
    particles_.sort_spatially(2.0 * *std::max_element(particles_.radius.begin(), particles_.radius.end()) +
                              scene.neighbors.skin);
  for (auto& nz : nozzles_) nz.emit_until(0.0, particles_);
  model_.initialize_particles(particles_, 0);
  rebuild_lists(scene.substrate.surface_at(0.0));
  measure_state();
  evaluate_at(StateRef{particles_.position, particles_.velocity, particles_.angular_velocity}, 0.0, dt_, true, false);
  energy_bound_ = std::numeric_limits<double>::infinity();
  const SubstrateParams& sub = scene.substrate;
  const bool closed = nozzles_.empty() && sub.velocity.squaredNorm() == 0.0 && sub.velocity_table.empty() &&
                      (scene.damping.c_e == 0.0 || scene.damping.ambient_velocity.squaredNorm() == 0.0) &&
                      !model_.has_field_terms();
  const Vec3& gravity = scene.simulation.gravity;
  if (closed && gravity_bound_follows_work(gravity)) {
    // The constant part of 1.1 (KE(0) + W(t)) (dynamics/stall_guard.h); check_energy adds the rest.
    energy_bound_ = 1.1 * (kinetic_energy_ - gravity_potential_work(gravity, particles_.mass, particles_.position)) + 1e-12;
  } else if (closed) {
    const double g = std::abs(gravity.z()), zs = sub.surface_at(0.0);
    double released = 0.0;
    for (std::size_t i = 0; i < particles_.size(); ++i)
      released += particles_.mass[i] * g * std::max(0.0, particles_.position[i].z() - zs + particles_.radius[i]);
    energy_bound_ = 1.1 * (kinetic_energy_ + released) + 1e-12;
  }
}

void Simulation::check_energy() const {
  double bound = energy_bound_;
  const Vec3& g = scene_.simulation.gravity;
  if (std::isfinite(bound) && gravity_bound_follows_work(g)) {
    double mass = 0.0;
    bound += 1.1 * gravity_potential_work(g, particles_.mass, particles_.position, &mass) +
             1.1 * free_flight_energy_allowance(scene_.integrator.phi, mass, g, scene_.integrator.dt_lim, t_);
  }
  if (!(kinetic_energy_ > bound)) return;
  std::ostringstream m;
  m << std::setprecision(4) << "the time integration is unstable: at t = " << t_ << " s the kinetic energy "
    << kinetic_energy_ << " J exceeds all the energy gravity can release in this scene (" << bound / 1.1
    << " J, +10 %); the laws dissipate or conserve energy, so the step size " << dt_
    << " s is too large for the contact stiffness"
    << (scene_.integrator.phi < 0.5 ? " and integrator.phi < 0.5 amplifies contact oscillations at any step (use phi >= 0.5)"
                                    : " (lower integrator.dt_lim or integrator.tol)");
  throw NumericalError(m.str());
}

void Simulation::evaluate_at(const StateRef& s, double t, double dt, bool update_bonds, bool body_done) {
  const WallState wall{scene_.substrate.surface_at(t), scene_.substrate.velocity_at(t)};
  // With the body forces in place, the one-thread fused sweep (nothing to do per block after
  // it): each block's loads are summed while its candidates and contacts are in cache, instead
  // of one reduction pass over the whole list. The same numbers (ForceModel::add_contact_loads_then).
  static const ForceModel::BlockPass nothing = [](int, int, int) { return 0; };
  if (body_done) model_.add_contact_loads_then(particles_, s, nl_, wall, dt, history_, work_, loads_, nothing);
  else model_.evaluate(particles_, s, nl_, wall, dt, history_, work_, loads_);
  if (update_bonds) model_.accept_bonds(nl_, history_);
  ++evaluations_;
}

// In place: the bonded pairs are noted before and carried to the new lists after (one set of
// lists and one builder's scratch, not two).
void Simulation::rebuild_lists(double surface_z) {
  model_.prepare_rebuild(nl_, history_);
  nl_.build(particles_.position, particles_.radius, scene_.neighbors.skin, model_.pair_cutoff(), surface_z);
  model_.resize_after_rebuild(nl_, particles_.size(), history_, work_, loads_);
  ++builds_;
  drift_ = {};
}

void Simulation::refresh() {
  rebuild_lists(scene_.substrate.surface_at(t_));
  measure_state();
  evaluate_at(StateRef{particles_.position, particles_.velocity, particles_.angular_velocity}, t_, dt_, true, false);
}

// One pass over the accepted state: the kinetic energy (block sums in a fixed order, as
// ParticleSet::kinetic_energy) and the largest speed.
double Simulation::measure_state() {
  const long n = static_cast<long>(particles_.size());
  block_energy_.resize(static_cast<std::size_t>(n_blocks(n)));
  block_speed_sq_.resize(block_energy_.size());
  for_blocks(n, [&](int b, int begin, int end) {
    block_energy_[b] = particles_.kinetic_energy(particles_.velocity.data(), particles_.angular_velocity.data(), begin,
                                                 end, &block_speed_sq_[b]);
    return 0;
  });
  return sum_block_scans();
}

double Simulation::sum_block_scans() {
  kinetic_energy_ = fixed_order_sum(block_energy_.data(), static_cast<long>(block_energy_.size()));
  double v_max_sq = 0.0;
  for (const double v_sq : block_speed_sq_) v_max_sq = std::max(v_max_sq, v_sq);
  return v_max_sq;
}

void Simulation::after_accept(bool measured) {
  const std::size_t before = particles_.size();
  for (auto& nz : nozzles_) nz.emit_until(t_, particles_);
  const bool emitted = particles_.size() != before;
  if (emitted) model_.initialize_particles(particles_, before);
  const double zs = scene_.substrate.surface_at(t_);
  // The integrator's scans cover the accepted state unless particles were just emitted.
  const bool scanned = measured && !emitted;
  const double v_max_sq = scanned ? sum_block_scans() : measure_state();
  const double v_max = std::sqrt(std::max(v_max_sq, scene_.substrate.velocity_at(t_).squaredNorm()));
  const double reach = scene_.integrator.dt_lim;
  // The coming step moves a particle about |v|max dt; 1.5x leaves room for impacts speeding a
  // particle up within the step (an iterate beyond the allowance restarts the step, see
  // PhiIntegrator::step), and at least a tenth of the skin stays in hand.
  const double margin = std::max(1.5 * v_max * reach + scene_.simulation.gravity.norm() * reach * reach,
                                 0.1 * scene_.neighbors.skin);
  // One scan of the displacements serves this check and the next step's travel allowance.
  if (emitted) drift_ = {};
  else if (scanned) drift_ = NeighborList::drift_of(block_drift_.data(), static_cast<long>(block_drift_.size()));
  else drift_ = nl_.drift(particles_.position);
  if (emitted || nl_.needs_rebuild(particles_.size(), drift_, zs, margin)) rebuild_lists(zs);
  // The integrator left the body forces at the accepted state in loads_ (not for new particles).
  evaluate_at(StateRef{particles_.position, particles_.velocity, particles_.angular_velocity}, t_, dt_, true,
              !emitted);
}

StepResult Simulation::advance(double t_limit) {
  // The lists stay valid through the iterates: the rebuild check after each accepted step keeps
  // a margin of the coming step's travel (see NeighborList::needs_rebuild).
  ForceEvaluator eval{
      [this](const StateRef& s, int begin, int end, ForceLoads& out) { model_.body_loads(particles_, s, begin, end, out); },
      [this](const StateRef& s, double t, double dt, ForceLoads&) { evaluate_at(s, t, dt, false, true); },
      [this](const StateRef& s, double t, double dt, ForceLoads&, const ForceEvaluator::BlockPass& after) {
        ++evaluations_;
        return model_.add_contact_loads_then(particles_, s, nl_, WallState{scene_.substrate.surface_at(t),
                                                                           scene_.substrate.velocity_at(t)},
                                             dt, history_, work_, loads_, after);
      },
      {}};
  // after_accept's scans of the accepted state, taken in the integrator's pass.
  if (fold_state_passes())
    eval.measure = [this](const StateRef& s, int b, int begin, int end) {
      block_energy_[b] = particles_.kinetic_energy(s.v.data(), s.w.data(), begin, end, &block_speed_sq_[b]);
      block_drift_[b] = nl_.drift_part(s.x.data(), begin, end);
    };
  const std::size_t blocks = static_cast<std::size_t>(n_blocks(static_cast<long>(particles_.size())));
  block_energy_.resize(blocks), block_speed_sq_.resize(blocks), block_drift_.resize(blocks);
  // Wall motion eats into the same allowance as particle motion.
  const double wall_travel = scene_.substrate.velocity_at(t_).norm() * dt_;
  const double allowance = nl_.travel_allowance(drift_, scene_.substrate.surface_at(t_), wall_travel);
  StepResult r;
  try {
    r = integrator_.step(particles_, t_, dt_, t_limit - t_, std::max(allowance, 0.0), eval, loads_);
  } catch (const NumericalError& e) {
    throw NumericalError("step " + std::to_string(steps_ + 1) + ": " + e.what());
  }
  t_ += r.dt_used;
  if (std::abs(t_ - t_limit) <= 1e-12 * std::max(1.0, std::abs(t_limit))) t_ = t_limit;
  dt_ = r.dt_next;
  ++steps_;
  restarts_ += r.restarts;
  after_accept(r.measured);
  return r;
}

void Simulation::fail_stalled(const StallGuard::Verdict& v, std::int64_t budget) const {
  double f_max = 0.0, speed_max = 0.0;
  std::size_t i_max = 0;
  for (std::size_t i = 0; i < particles_.size(); ++i) {
    if (loads_.force[i].norm() > f_max) f_max = loads_.force[i].norm(), i_max = i;
    speed_max = std::max(speed_max, particles_.velocity[i].norm());
  }
  std::ostringstream m;
  m << std::setprecision(4) << "the run stalled: at t = " << t_ << " s after " << steps_
    << " steps the mean step over the last window is " << v.mean_dt << " s (smallest " << v.min_dt
    << " s, integrator.dt_lim = " << scene_.integrator.dt_lim << " s; " << v.mean_iterations
    << " fixed-point iterations per step, " << v.restarts << " restarts), so reaching simulation.duration = "
    << scene_.simulation.duration << " s would take about " << v.projected_steps
    << " steps, beyond integrator.max_steps = " << budget << ". Largest force " << f_max << " N on particle "
    << (particles_.size() ? particles_.id[i_max] : -1) << (particles_.size() ? " at (" : "");
  if (particles_.size()) {
    const Vec3& x = particles_.position[i_max];
    m << x.x() << ", " << x.y() << ", " << x.z() << ") m";
  }
  m << ", largest speed " << speed_max
    << " m/s. The laws are too stiff for the step (or ill-posed: e.g. a bond stronger than the contact "
       "repulsion); soften them, or raise integrator.max_steps if the cost is intended.";
  throw NumericalError(m.str());
}

StepRecord Simulation::record(const StepResult* step) const {
  StepRecord rec;
  rec.time = t_;
  if (step) rec.dt = step->dt_used, rec.iterations = step->iterations, rec.restarts = step->restarts;
  rec.kinetic_energy = kinetic_energy_;
  for (std::size_t m = 0; m < nl_.wall_candidates().size(); ++m) {
    const Vec3& f = loads_.wall_force[m];
    rec.substrate_force += substrate_load_from_wall_force(f);
  }
  rec.n_wall_contacts = loads_.n_wall_contacts;
  rec.n_pair_contacts = loads_.n_pair_contacts;
  rec.n_particles = particles_.size();
  return rec;
}

void Simulation::run(SimulationObserver& observer) {
  const double duration = scene_.simulation.duration;
  const double interval = scene_.output.frame_interval;
  std::vector<double> frame_times;
  for (int k = 0;; ++k) {
    const double tf = k * interval;
    if (tf > duration * (1.0 + 1e-12)) break;
    frame_times.push_back(std::min(tf, duration));
  }
  if (duration - frame_times.back() > 1e-12 * duration) frame_times.push_back(duration);

  if (next_frame_ == 0) {
    observer.on_step(record(nullptr));
    observer.on_frame(0, t_, particles_, contact_loads());
    next_frame_ = 1;
  }
  for (std::size_t f = static_cast<std::size_t>(next_frame_); f < frame_times.size(); ++f) {
    while (t_ < frame_times[f]) {
      if (const int sig = stop_signal().load())
        throw Interrupted(sig, "interrupted by signal " + std::to_string(sig) + " at t = " + std::to_string(t_) +
                                   " s (frames up to t = " + std::to_string(frame_times[f - 1]) + " s are kept)");
      const StepResult r = advance(frame_times[f]);
      observer.on_step(record(&r));
      if (const auto v = stall_.after_step(t_, r.dt_used, r.iterations, r.restarts, steps_)) fail_stalled(*v, stall_.budget());
      check_energy();
    }
    observer.on_frame(static_cast<int>(f), t_, particles_, contact_loads());
    next_frame_ = static_cast<int>(f) + 1;
    observer.after_frame(static_cast<int>(f), *this);
  }
}

MemoryAccount Simulation::memory_account() const {
  MemoryAccount a;
  particles_.account_memory(a);
  integrator_.account_memory(a);
  depostress::account_memory(loads_, a);
  nl_.account_memory(a, "neighbors");
  history_.account_memory(a);
  work_.account_memory(a);
  a.add("simulation.block_energy", block_energy_), a.add("simulation.block_speed_sq", block_speed_sq_);
  a.add("simulation.block_drift", block_drift_);
  return a;
}

void Simulation::save_state(ArchiveWriter& a) const {
  a.section("simulation");
  a.put(t_), a.put(dt_), a.put(evaluations_), a.put(steps_), a.put(restarts_), a.put(builds_), a.put(next_frame_);
  a.put(drift_), a.put(kinetic_energy_), a.put(energy_bound_);
  particles_.save_state(a);
  nl_.save_state(a);
  depostress::save_state(history_, a);
  depostress::save_state(loads_, a);
  a.put<std::uint64_t>(nozzles_.size());
  for (const NozzleSource& nz : nozzles_) nz.save_state(a);
  stall_.save_state(a);
}

void Simulation::load_state(ArchiveReader& a) {
  a.section("simulation");
  a.get(t_), a.get(dt_), a.get(evaluations_), a.get(steps_), a.get(restarts_), a.get(builds_), a.get(next_frame_);
  a.get(drift_), a.get(kinetic_energy_), a.get(energy_bound_);
  particles_.load_state(a);
  nl_.load_state(a);
  depostress::load_state(history_, a);
  depostress::load_state(loads_, a);
  model_.size_workspace(nl_, work_);  // scratch, not stored
  if (a.get<std::uint64_t>() != nozzles_.size()) a.fail("another number of nozzle sources than the scene's");
  for (NozzleSource& nz : nozzles_) nz.load_state(a);
  stall_.load_state(a);
}

}  // namespace depostress
