#include "pipeline/realization_observer.h"

#include "pipeline/archived_loads.h"

#include <algorithm>

#include <omp.h>

namespace depostress {

// Plain doubles, ints and an Eigen vector without padding: stored as its bytes.
template <>
struct ArchiveBytewise<TimeseriesRow> : std::true_type {};
static_assert(sizeof(TimeseriesRow) == 9 * 8, "padding would be archived");

namespace {
double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}
}  // namespace

RealizationObserver::RealizationObserver(const Scene& scene, int realization, RunWriter& writer,
                                         const std::vector<EvaluationSet>& sets, bool stress, Progress& progress,
                                         const Simulation*& sim, CheckpointFn checkpoint)
    : scene_(scene), realization_(realization), writer_(writer), stress_(stress),
      progress_(progress), sim_(sim), checkpoint_(std::move(checkpoint)),
      evaluator_(evaluator_for(scene, sets)),
      worker_threads_(omp_get_max_threads() >= 2 ? omp_get_max_threads() - 1 : 0) {}

void RealizationObserver::on_step(const StepRecord& r) {
  steps.push_back({r.time, r.dt, r.iterations, r.restarts, r.kinetic_energy, r.substrate_force, r.n_wall_contacts,
                   r.n_pair_contacts, static_cast<double>(r.n_particles)});
  if (sim_) progress_.update(r.time, sim_->dt(), r.iterations, sim_->steps());
}

void RealizationObserver::on_frame(int frame, double time, const ParticleSet& particles, const ContactLoads& loads) {
  double total = 0.0;
  for (const ContactLoad& l : loads) max_contact_radius = std::max(max_contact_radius, l.contact_radius), total += l.force.z();
  if (total > max_total_load) max_total_load = total, heaviest_loads = loads;
  if (!stress_ || worker_threads_ == 0) {  // inline: no copy of the frame
    std::optional<FrameStress> stress;
    const auto t0 = Clock::now();
    if (stress_) stress = evaluator_->evaluate(loads);
    write({frame, time, particles, loads, stress ? &*stress : nullptr, seconds_since(t0)});
    return;
  }
  FrameJob job{frame, time, particles, loads, std::nullopt, 0.0};
  // Write what is finished; wait only when the queue is full.
  while (!pending_.empty() &&
         (pending_.size() >= kMaxInFlight ||
          pending_.front().wait_for(std::chrono::seconds(0)) == std::future_status::ready))
    write_next();
  if (!worker_) worker_ = std::make_unique<OrderedWorker<FrameJob>>(worker_threads_);
  pending_.push_back(worker_->submit([this, job = std::move(job)]() mutable {
    evaluate(job);
    return std::move(job);
  }));
}

void RealizationObserver::after_frame(int frame, const Simulation& sim) {
  const OutputParams& o = scene_.output;
  const double t = sim.time();
  const bool by_time = o.checkpoint_interval > 0.0 && t >= last_checkpoint_time_ + o.checkpoint_interval * (1.0 - 1e-9);
  const bool by_wall = o.checkpoint_wall_interval > 0.0 && seconds_since(last_checkpoint_wall_) >= o.checkpoint_wall_interval;
  if (!checkpoint_ || !(by_time || by_wall)) return;
  flush();
  writer_.write_timeseries(realization_, steps, frames);
  last_checkpoint_time_ = t;
  checkpoint_(sim, *this);
  last_checkpoint_wall_ = Clock::now();
  (void)frame;
}

void RealizationObserver::save_state(ArchiveWriter& a) const {
  a.section("realization_observer");
  a.put_vector(steps);
  a.put<std::uint64_t>(frames.size());
  for (const FrameSeriesRow& f : frames) a.put(f.time), a.put(f.volume_metric), a.put_vector(f.peak_dev_norm), a.put(f.n_loads);
  a.put(max_contact_radius), a.put(max_total_load), put_loads(a, heaviest_loads);
  a.put<std::uint64_t>(dev_norm_frames.size());
  for (const auto& f : dev_norm_frames) a.put_nested(f);
  a.put(stress_seconds), a.put(wait_seconds), a.put(output_seconds), a.put<std::uint64_t>(steps_at_last_frame_);
  a.put(last_checkpoint_time_);
}

void RealizationObserver::load_state(ArchiveReader& a) {
  a.section("realization_observer");
  a.get_vector(steps);
  frames.resize(a.get<std::uint64_t>());
  for (FrameSeriesRow& f : frames) a.get(f.time), a.get(f.volume_metric), a.get_vector(f.peak_dev_norm), a.get(f.n_loads);
  a.get(max_contact_radius), a.get(max_total_load), get_loads(a, heaviest_loads);
  dev_norm_frames.resize(a.get<std::uint64_t>());
  for (auto& f : dev_norm_frames) a.get_nested(f);
  a.get(stress_seconds), a.get(wait_seconds), a.get(output_seconds);
  steps_at_last_frame_ = a.get<std::uint64_t>();
  a.get(last_checkpoint_time_);
}

void RealizationObserver::flush() {
  while (!pending_.empty()) write_next();
}

void RealizationObserver::abandon_frames_in_flight() {
  for (; !pending_.empty(); pending_.pop_front()) try {
      pending_.front().get();
    } catch (const std::exception&) {
    }
}

void RealizationObserver::write_series_to_last_frame() {
  writer_.write_timeseries(realization_, {steps.begin(), steps.begin() + static_cast<long>(steps_at_last_frame_)},
                           frames);
}

void RealizationObserver::write_next() {
  std::future<FrameJob> next = std::move(pending_.front());
  pending_.pop_front();
  const auto t0 = Clock::now();
  FrameJob job = next.get();
  wait_seconds += seconds_since(t0);
  write({job.frame, job.time, job.particles, job.loads, job.stress ? &*job.stress : nullptr, job.seconds});
}

void RealizationObserver::evaluate(FrameJob& job) {
  const auto t0 = Clock::now();
  job.stress = evaluator_->evaluate(job.loads);
  job.seconds = seconds_since(t0);
}

void RealizationObserver::write(const FrameView& job) {
  FrameSeriesRow row{job.time, 0.0, {}, static_cast<int>(job.loads.size())};
  if (job.stress) {
    stress_seconds += job.seconds;
    row.volume_metric = job.stress->volume_metric;
    const bool keep = scene_.realizations.count > 1;
    std::vector<std::vector<double>> dev;
    for (const SetStress& s : job.stress->sets) {
      row.peak_dev_norm.push_back(s.peak_dev_norm);
      if (keep) dev.push_back(s.derived.dev_norm);
    }
    if (keep) dev_norm_frames.push_back(std::move(dev));
  }
  const auto t1 = Clock::now();
  writer_.write_frame(realization_, job.frame, job.time, job.particles, job.loads, job.stress);
  frames.push_back(row);
  steps_at_last_frame_ = steps.size();
  // The series so far, and a flush of the file, at most once per kSeriesInterval of wall time:
  // per frame they cost more than the frames themselves in short runs. An interrupt writes
  // the rest (write_series_to_last_frame); a hard kill loses at most that interval.
  if (seconds_since(last_series_) >= kSeriesInterval) {
    writer_.write_timeseries(realization_, steps, frames);
    last_series_ = Clock::now();
  }
  output_seconds += seconds_since(t1);
}

void flush_quietly(RealizationObserver& obs) {
  for (;;) {
    try {
      obs.flush();
      return;
    } catch (const std::exception&) {  // that frame is lost; keep the ones after it
    }
  }
}

void close_after_output_error(RunWriter& writer, RealizationObserver& obs, const std::string& xdmf_path) {
  obs.abandon_frames_in_flight();
  try {
    if (!writer.is_open()) writer.reopen();
    obs.write_series_to_last_frame();
  } catch (const std::exception&) {
  }
  try {
    writer.write_xdmf(xdmf_path);
  } catch (const std::exception&) {
  }
  try {
    writer.close();
  } catch (const std::exception&) {
  }
}

}  // namespace depostress
