#include "pipeline/run.h"

#include "common/archive.h"
#include "dynamics/simulation.h"
#include "io/checkpoint_file.h"
#include "io/output_error.h"
#include "io/output_path.h"
#include "io/run_writer.h"
#include "pipeline/archived_loads.h"
#include "pipeline/evaluation_sets.h"
#include "pipeline/frame_stress.h"
#include "pipeline/memory_estimate.h"
#include "pipeline/progress.h"
#include "pipeline/realization_observer.h"
#include "pipeline/run_lock.h"
#include "pipeline/validity.h"
#include "substrate/statistics.h"

#include <chrono>
#include <filesystem>
#include <memory>
#include <optional>

#include <omp.h>

namespace depostress {

namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

// What run_scene carries from one realization to the next, and into a checkpoint: the
// realization in progress and everything the finished ones contributed.
struct RunState {
  int realization = 0;
  bool stress = true;
  ContactLoads heaviest_loads;  // realization 0's frame of the largest total load
  std::vector<FieldStatistics> stats;  // per (frame, set), flattened
  std::vector<std::vector<double>> metric_samples;
  std::vector<double> frame_times;
  std::vector<double> peak;
  RunSummary summary;

  void save_state(ArchiveWriter& a) const {
    a.section("run");
    a.put(realization), a.put(stress), put_loads(a, heaviest_loads);
    a.put<std::uint64_t>(stats.size());
    for (const FieldStatistics& st : stats) st.save_state(a);
    a.put_nested(metric_samples), a.put_vector(frame_times), a.put_vector(peak);
    const RunSummary& m = summary;
    a.put<std::uint64_t>(m.n_particles), a.put(m.n_settled), a.put(m.n_substrate_contacts), a.put(m.peak_volume_metric);
    a.put(m.dem_seconds), a.put(m.stress_seconds), a.put(m.output_seconds), a.put(m.stress_wait_seconds);
    a.put(m.stress_on_worker), a.put(m.steps), a.put(m.evaluations), a.put(m.restarts), a.put(m.neighbor_builds);
    a.put(m.final_time), a.put(m.max_contact_radius);
  }
  void load_state(ArchiveReader& a) {
    a.section("run");
    a.get(realization), a.get(stress), get_loads(a, heaviest_loads);
    stats.resize(a.get<std::uint64_t>());
    for (FieldStatistics& st : stats) st.load_state(a);
    a.get_nested(metric_samples), a.get_vector(frame_times), a.get_vector(peak);
    RunSummary& m = summary;
    m.n_particles = a.get<std::uint64_t>(), a.get(m.n_settled), a.get(m.n_substrate_contacts), a.get(m.peak_volume_metric);
    a.get(m.dem_seconds), a.get(m.stress_seconds), a.get(m.output_seconds), a.get(m.stress_wait_seconds);
    a.get(m.stress_on_worker), a.get(m.steps), a.get(m.evaluations), a.get(m.restarts), a.get(m.neighbor_builds);
    a.get(m.final_time), a.get(m.max_contact_radius);
  }
};

constexpr const char* kCheckpointFormat = "depostress checkpoint v1";

// SIGINT/SIGTERM between two steps: the frames in flight go to disk, the series up to the last
// frame with them, and a checkpoint of this step (whatever output.checkpoint_interval says; the
// steps since that frame are in its state), so `run --resume` continues exactly from here; then
// the sidecar. An output error on the way is reported instead (exit 4).
template <class Checkpoint>
void stop_at_step_boundary(const Simulation& sim, RealizationObserver& obs, RunWriter& writer, const Checkpoint& checkpoint,
                           const std::string& xdmf_path) {
  try {
    obs.flush();
    obs.write_series_to_last_frame();
    checkpoint(sim, obs);
    writer.write_xdmf(xdmf_path);
  } catch (const OutputError&) {
    close_after_output_error(writer, obs, xdmf_path);
    throw;
  }
}

// One `depostress run`, phase by phase: open (or resume) the output, each realization in turn
// (run it, then accumulate what it contributed), the statistics across the realizations, the
// validity estimates, and the closing of the run.
class SceneRun {
 public:
  // Open or resume: the memory check, the lock, the folder, the sets and the writer.
  SceneRun(const Scene& scene, const RunOptions& options);

  int first_realization() const { return state_.realization; }
  int realizations() const { return scene_.realizations.count; }

  void run_realization(int r);
  void write_statistics();
  void assess_validity();
  RunSummary finish();

 private:
  void write_checkpoint(const Simulation& sim, const RealizationObserver& obs);
  void accumulate(int r, RealizationObserver& obs, const Simulation& sim, double elapsed);

  const Scene& scene_;
  const RunOptions& options_;
  const Clock::time_point t_start_ = Clock::now();
  const std::string h5_path_;
  RunState state_;
  std::unique_ptr<Simulation> first_;  // realization 0, set up before anything is written
  std::unique_ptr<RunWriter> writer_;
  std::optional<ArchiveReader> resumed_;  // the checkpoint's state, read part by part
  RunLock lock_;  // held while this run writes the folder (pipeline/run_lock.h)
  MemoryEstimate memory_;
  std::vector<EvaluationSet> sets_;
  bool checkpoints_ = false;
};

SceneRun::SceneRun(const Scene& scene, const RunOptions& options)
    : scene_(scene), options_(options), h5_path_((std::filesystem::path(options.output_dir) / "run.h5").string()) {
  state_.stress = options.stress;
  // Before anything is allocated or written: a scene that cannot fit is bad input (exit 2).
  memory_ = estimate_memory(scene, options.resume || options.stress, omp_get_max_threads() >= 2);
  refuse_if_it_cannot_fit(scene, memory_);
  if (options.resume) {
    lock_ = RunLock::acquire(options.output_dir, "--resume");
    const StoredCheckpoint c = read_checkpoint_file(options.output_dir);
    resumed_.emplace(c.state, c.path);
    resumed_->section(kCheckpointFormat);
    state_.load_state(*resumed_);
    restore_run_file(options.output_dir);
  } else {
    // Realization 0 is set up before anything is written, so a source that cannot be placed (bad
    // input) leaves no output folder behind.
    first_ = std::make_unique<Simulation>(scene, scene.realizations.seed_of(0, scene.simulation.seed));
    lock_ = RunLock::acquire(options.output_dir, "-o");
    if (!options.overwrite && std::filesystem::exists(std::filesystem::path(options.output_dir) / kCheckpointFile))
      throw InputError("error: " + options.output_dir + ":0: -o: holds a checkpoint of an unfinished run (" +
                       kCheckpointFile + "); continue it with depostress run --resume " + options.output_dir +
                       ", or give --overwrite to start again");
    prepare_output_dir(options.output_dir, {"run.h5", "run.xdmf", kCheckpointFile}, options.overwrite);
    std::error_code ec;
    std::filesystem::remove(std::filesystem::path(options.output_dir) / kCheckpointFile, ec);  // an older run's
  }
  const bool stress = state_.stress;
  RunSummary& summary = state_.summary;
  summary.h5_path = h5_path_;
  summary.xdmf_path = (std::filesystem::path(options.output_dir) / "run.xdmf").string();
  sets_ = stress ? build_evaluation_sets(scene.output) : std::vector<EvaluationSet>{};
  if (resumed_) {
    writer_ = std::make_unique<RunWriter>(RunWriter::ContinueExisting{}, h5_path_, sets_, scene.output.particles);
    writer_->load_state(*resumed_);
  } else {
    writer_ = std::make_unique<RunWriter>(h5_path_, scene.resolved_toml, scene.file, sets_, scene.output.particles);
    writer_->write_load_model(load_model_of(scene.output, scene.substrate));  // also without maps: stress --from reads it
  }
  if (state_.peak.empty()) state_.peak.assign(sets_.size(), 0.0);
  checkpoints_ = scene.output.checkpoint_interval > 0.0 || scene.output.checkpoint_wall_interval > 0.0;
}

void SceneRun::write_checkpoint(const Simulation& sim, const RealizationObserver& obs) {
  RunWriter& writer = *writer_;
  ArchiveWriter a;
  a.section(kCheckpointFormat);
  state_.save_state(a);
  writer.save_state(a);
  sim.save_state(a);
  obs.save_state(a);
  writer.close();  // complete on disk, so the copy is a valid file
  try {
    write_checkpoint_file(h5_path_, options_.output_dir, a.finish(), {sim.time(), state_.realization, sim.next_frame() - 1});
  } catch (const OutputError&) {
    try {
      writer.reopen();  // the run's file stays usable for closing it with its series
    } catch (const std::exception&) {  // gone with its folder: the output error is the news
    }
    throw;
  }
  writer.reopen();
}

// One realization: its DEM with the stresses of every frame, then what it adds to the run.
void SceneRun::run_realization(int r) {
  const int m = realizations();
  RunWriter& writer = *writer_;
  RunSummary& summary = state_.summary;
  state_.realization = r;
  const std::uint64_t seed = scene_.realizations.seed_of(r, scene_.simulation.seed);
  Progress progress(!options_.quiet, scene_.simulation.duration,
                    m > 1 ? "[" + std::to_string(r + 1) + "/" + std::to_string(m) + "]" : std::string("run"));
  const Simulation* sim_ptr = nullptr;
  const auto checkpoint = [this](const Simulation& sim, const RealizationObserver& obs) { write_checkpoint(sim, obs); };
  RealizationObserver obs(scene_, r, writer, sets_, state_.stress, progress, sim_ptr,
                          checkpoints_ ? RealizationObserver::CheckpointFn(checkpoint) : nullptr);
  const auto t0 = Clock::now();
  std::unique_ptr<Simulation> owned = first_ ? std::move(first_) : std::make_unique<Simulation>(scene_, seed);
  Simulation& sim = *owned;
  if (resumed_) {
    sim.load_state(*resumed_);
    obs.load_state(*resumed_);
    if (!resumed_->at_end()) resumed_->fail("holds more than one run's state");
    resumed_.reset();
  }
  sim_ptr = &sim;
  try {
    sim.run(obs);
    obs.flush();
  } catch (const NumericalError&) {
    flush_quietly(obs);
    progress.finish();
    writer.write_timeseries(r, obs.steps, obs.frames);
    writer.write_xdmf(summary.xdmf_path);
    throw;
  } catch (const Interrupted& e) {
    progress.finish();
    stop_at_step_boundary(sim, obs, writer, checkpoint, summary.xdmf_path);
    throw Interrupted(e.signal(), std::string(e.what()) + "; a checkpoint at that step is in " + options_.output_dir +
                                      ": continue with depostress run --resume " + options_.output_dir);
  } catch (const OutputError&) {
    progress.finish();
    close_after_output_error(writer, obs, summary.xdmf_path);
    throw;
  }
  progress.finish();
  accumulate(r, obs, sim, seconds_since(t0));
}

// A finished realization's times, counts, series, peaks and per-point statistics.
void SceneRun::accumulate(int r, RealizationObserver& obs, const Simulation& sim, double elapsed) {
  RunSummary& summary = state_.summary;
  summary.stress_seconds += obs.stress_seconds;
  summary.output_seconds += obs.output_seconds;
  // The DEM thread's own time: what it did not spend writing or waiting for a stress frame.
  summary.dem_seconds += elapsed - obs.wait_seconds - obs.output_seconds;
  summary.stress_wait_seconds += obs.wait_seconds;
  summary.stress_on_worker = obs.on_worker();
  writer_->write_timeseries(r, obs.steps, obs.frames);
  summary.steps += sim.steps(), summary.evaluations += sim.evaluations(), summary.restarts += sim.restarts();
  summary.neighbor_builds += sim.neighbor_builds();

  std::vector<double> metric;
  state_.frame_times.clear();
  for (const FrameSeriesRow& f : obs.frames) {
    metric.push_back(f.volume_metric), state_.frame_times.push_back(f.time);
    summary.peak_volume_metric = std::max(summary.peak_volume_metric, f.volume_metric);
    for (std::size_t k = 0; k < f.peak_dev_norm.size(); ++k) state_.peak[k] = std::max(state_.peak[k], f.peak_dev_norm[k]);
  }
  state_.metric_samples.push_back(metric);
  if (realizations() > 1 && state_.stress) {
    if (state_.stats.empty()) state_.stats.resize(obs.dev_norm_frames.size() * sets_.size());
    for (std::size_t f = 0; f < obs.dev_norm_frames.size() && f * sets_.size() < state_.stats.size(); ++f)
      for (std::size_t k = 0; k < sets_.size(); ++k) state_.stats[f * sets_.size() + k].add(obs.dev_norm_frames[f][k]);
  }
  summary.max_contact_radius = std::max(summary.max_contact_radius, obs.max_contact_radius);
  if (r == 0) state_.heaviest_loads = std::move(obs.heaviest_loads);
  if (r == 0) {
    const ParticleSet& p = sim.particles();
    summary.n_particles = p.size();
    summary.n_substrate_contacts = sim.forces().n_wall_contacts;
    summary.n_settled = 0;
    for (std::size_t i = 0; i < p.size(); ++i) summary.n_settled += p.velocity[i].norm() < 0.05 ? 1 : 0;
    summary.final_time = sim.time();
  }
}

// Across the realizations (two or more): the volume metric's band and the per-point maps.
void SceneRun::write_statistics() {
  if (realizations() <= 1) return;
  const bool stress = state_.stress;
  const std::vector<double>& frame_times = state_.frame_times;
  const std::size_t nf = frame_times.size(), ns = sets_.size();
  std::vector<std::vector<std::vector<double>>> mean(nf), sd(nf), mx(nf);
  if (stress)
    for (std::size_t f = 0; f < nf; ++f)
      for (std::size_t k = 0; k < ns; ++k) {
        const FieldStatistics& st = state_.stats[f * ns + k];
        mean[f].push_back(st.mean()), sd[f].push_back(st.stddev()), mx[f].push_back(st.max());
      }
  if (!stress) mean.clear(), sd.clear(), mx.clear();
  writer_->write_statistics(frame_times, mean, sd, mx, state_.metric_samples);
}

// The validity estimates of every set (pipeline/validity.h), in the summary and in run.h5.
void SceneRun::assess_validity() {
  if (!state_.stress) return;
  RunSummary& summary = state_.summary;
  const std::optional<BoxZone> volume =
      scene_.output.volume.enabled ? std::optional<BoxZone>(volume_zone(scene_.output.volume)) : std::nullopt;
  summary.validity = assess_sets(sets_, volume, substrate_options_of(scene_), scene_.substrate.thickness,
                                 summary.max_contact_radius, state_.heaviest_loads);
  for (const SetValidity& v : summary.validity)
    if (v.volume) writer_->write_volume_validity(v.point_kernel_error, v.halfspace_error, finite_depth_name(v.finite_depth));
    else writer_->write_set_validity(v.name, v.point_kernel_error, v.halfspace_error, finite_depth_name(v.finite_depth));
}

// The sidecar, the checkpoint gone (nothing is left to continue) and the summary's totals.
RunSummary SceneRun::finish() {
  RunSummary& summary = state_.summary;
  writer_->write_xdmf(summary.xdmf_path);
  std::error_code ec;
  std::filesystem::remove(std::filesystem::path(options_.output_dir) / kCheckpointFile, ec);
  summary.realizations = realizations();
  summary.stress = state_.stress;
  for (std::size_t k = 0; k < sets_.size(); ++k) summary.peak_dev_norm.emplace_back(sets_[k].name, state_.peak[k]);
  summary.wall_seconds = seconds_since(t_start_);
  summary.memory_estimate = memory_.total(), summary.memory_peak = peak_resident_memory();
  return summary;
}

}  // namespace

RunSummary run_scene(const Scene& scene, const RunOptions& options) {
  SceneRun run(scene, options);
  for (int r = run.first_realization(); r < run.realizations(); ++r) run.run_realization(r);
  run.write_statistics();
  run.assess_validity();
  return run.finish();
}

}  // namespace depostress
