#include "pipeline/run.h"

#include "common/archive.h"
#include "dynamics/simulation.h"
#include "io/checkpoint_file.h"
#include "io/output_error.h"
#include "io/output_path.h"
#include "io/run_layout.h"
#include "io/run_writer.h"
#include "pipeline/evaluation_sets.h"
#include "pipeline/frame_stress.h"
#include "pipeline/memory_estimate.h"
#include "pipeline/progress.h"
#include "pipeline/run_lock.h"
#include "pipeline/validity.h"
#include "substrate/statistics.h"

#include <chrono>
#include <filesystem>
#include <condition_variable>
#include <deque>
#include <functional>
#include <future>
#include <mutex>
#include <thread>
#include <memory>
#include <optional>

#include <omp.h>

namespace depostress {

// Plain doubles, ints and an Eigen vector without padding: stored as its bytes.
template <>
struct ArchiveBytewise<TimeseriesRow> : std::true_type {};
static_assert(sizeof(TimeseriesRow) == 9 * 8, "padding would be archived");

namespace {

// As run.h5 stores them (io/run_layout.h): ContactLoad itself has padding (Vec2 is 16-byte aligned).
void put_loads(ArchiveWriter& a, const ContactLoads& loads) {
  const ContactLoadColumns c = ContactLoadColumns::of(loads);
  a.put_vector(c.particle_id), a.put_vector(c.position), a.put_vector(c.force), a.put_vector(c.contact_radius);
}
void get_loads(ArchiveReader& a, ContactLoads& loads) {
  ContactLoadColumns c;
  a.get_vector(c.particle_id), a.get_vector(c.position), a.get_vector(c.force), a.get_vector(c.contact_radius);
  if (c.position.size() != 2 * c.size() || c.force.size() != 3 * c.size() || c.contact_radius.size() != c.size())
    a.fail("contact-load columns of different lengths");
  loads = c.loads();
}

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

// One thread running submitted tasks in submission order; their futures become ready in that
// order. Used so the (stateful) stress evaluator is only ever touched by one thread.
template <class Result>
class OrderedWorker {
 public:
  explicit OrderedWorker(int omp_threads) : thread_([this, omp_threads] { loop(omp_threads); }) {}
  ~OrderedWorker() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stop_ = true;
    }
    wake_.notify_all();
    thread_.join();
  }
  std::future<Result> submit(std::function<Result()> f) {
    std::packaged_task<Result()> task(std::move(f));
    std::future<Result> done = task.get_future();
    {
      std::lock_guard<std::mutex> lock(mutex_);
      queue_.push_back(std::move(task));
    }
    wake_.notify_one();
    return done;
  }

 private:
  void loop(int omp_threads) {
    omp_set_num_threads(omp_threads);  // this thread's parallel regions only
    for (;;) {
      std::packaged_task<Result()> task;
      {
        std::unique_lock<std::mutex> lock(mutex_);
        wake_.wait(lock, [this] { return stop_ || !queue_.empty(); });
        if (queue_.empty()) return;  // stop requested and nothing left
        task = std::move(queue_.front());
        queue_.pop_front();
      }
      task();
    }
  }
  std::mutex mutex_;
  std::condition_variable wake_;
  std::deque<std::packaged_task<Result()>> queue_;
  bool stop_ = false;
  std::thread thread_;  // last: starts after the members it uses exist
};

// Collects one realization: the step series, and per frame the stresses.
// The stress of frame f is evaluated on a worker thread while the DEM integrates toward frame
// f + 1: a paper-size DEM runs on one core (below the OpenMP threshold), so the second core would
// otherwise idle through the whole run. Up to kMaxInFlight frames queue for the worker, so the DEM
// never stalls on one slow frame. HDF5 is written from this thread only, in frame order (a frame
// goes to disk at the first on_frame after its stress is done, or at flush()). With one thread
// the stress is evaluated inline.
class RealizationObserver : public SimulationObserver {
 public:
  // `checkpoint` writes a checkpoint of the whole run (run_scene's part, then this observer's and
  // the simulation's); it is called after a frame once the frames in flight are on disk.
  using CheckpointFn = std::function<void(const Simulation&, const RealizationObserver&)>;
  RealizationObserver(const Scene& scene, int realization, RunWriter& writer, const std::vector<EvaluationSet>& sets,
                      bool stress, Progress& progress, const Simulation*& sim, CheckpointFn checkpoint)
      : scene_(scene), realization_(realization), writer_(writer), stress_(stress),
        progress_(progress), sim_(sim), checkpoint_(std::move(checkpoint)),
        evaluator_(evaluator_for(scene, sets)),
        worker_threads_(omp_get_max_threads() >= 2 ? omp_get_max_threads() - 1 : 0) {}

  void on_step(const StepRecord& r) override {
    steps.push_back({r.time, r.dt, r.iterations, r.restarts, r.kinetic_energy, r.substrate_force, r.n_wall_contacts,
                     r.n_pair_contacts, static_cast<double>(r.n_particles)});
    if (sim_) progress_.update(r.time, sim_->dt(), r.iterations, sim_->steps());
  }

  void on_frame(int frame, double time, const ParticleSet& particles, const ContactLoads& loads) override {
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

  // A checkpoint at the first frame after output.checkpoint_interval of simulated time or
  // output.checkpoint_wall_interval of wall time since the last one (or the start).
  int realization() const { return realization_; }

  void after_frame(int frame, const Simulation& sim) override {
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

  // Everything collected so far (checkpoints; called with no frame in flight).
  void save_state(ArchiveWriter& a) const {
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
  void load_state(ArchiveReader& a) {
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

  // Waits for every frame in flight (rethrowing the first error) and writes them in order.
  void flush() {
    while (!pending_.empty()) write_next();
  }

  bool on_worker() const { return stress_ && worker_threads_ > 0; }

  // After an output error: waits for the frames in flight (the worker uses them) and drops
  // them unwritten, so run.h5 ends at the last frame written whole.
  void abandon_frames_in_flight() {
    for (; !pending_.empty(); pending_.pop_front()) try {
        pending_.front().get();
      } catch (const std::exception&) {
      }
  }

  // The step series up to the last frame written, and the frame series (on an interrupt).
  void write_series_to_last_frame() {
    writer_.write_timeseries(realization_, {steps.begin(), steps.begin() + static_cast<long>(steps_at_last_frame_)},
                             frames);
  }

  std::vector<TimeseriesRow> steps;
  std::vector<FrameSeriesRow> frames;
  double max_contact_radius = 0.0;  // [m] over every frame's loads (the validity estimate)
  double max_total_load = 0.0;      // [N] the largest total normal load of a frame
  ContactLoads heaviest_loads;      // that frame's loads (the half-space error estimate)
  std::vector<std::vector<std::vector<double>>> dev_norm_frames;  // [frame][set][point]
  // stress: evaluation time (on the worker, overlapping the DEM); wait: time the DEM thread
  // stood waiting for it; output: writing.
  double stress_seconds = 0.0, wait_seconds = 0.0, output_seconds = 0.0;

 private:
  struct FrameJob {
    int frame;
    double time;
    ParticleSet particles;  // copies: the DEM moves on while the stress is evaluated
    ContactLoads loads;
    std::optional<FrameStress> stress;
    double seconds;
  };

  static constexpr std::size_t kMaxInFlight = 8;  // bounds the particle copies held
  static constexpr double kSeriesInterval = 1.0;   // [s] of wall time between series writes

  void write_next() {
    std::future<FrameJob> next = std::move(pending_.front());
    pending_.pop_front();
    const auto t0 = Clock::now();
    FrameJob job = next.get();
    wait_seconds += seconds_since(t0);
    write({job.frame, job.time, job.particles, job.loads, job.stress ? &*job.stress : nullptr, job.seconds});
  }

  void evaluate(FrameJob& job) {
    const auto t0 = Clock::now();
    job.stress = evaluator_->evaluate(job.loads);
    job.seconds = seconds_since(t0);
  }

  // A finished frame, wherever its parts live.
  struct FrameView {
    int frame;
    double time;
    const ParticleSet& particles;
    const ContactLoads& loads;
    const FrameStress* stress;  // null: no stress sets
    double seconds;             // spent on the stress
  };

  void write(const FrameView& job) {
    FrameSeriesRow row{job.time, 0.0, {}, static_cast<int>(job.loads.size())};
    if (job.stress) {
      stress_seconds += job.seconds;
      row.volume_metric = job.stress->volume_metric;
      std::vector<std::vector<double>> dev;
      for (const SetStress& s : job.stress->sets)
        row.peak_dev_norm.push_back(s.peak_dev_norm), dev.push_back(s.derived.dev_norm);
      dev_norm_frames.push_back(std::move(dev));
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

  const Scene& scene_;
  int realization_;
  RunWriter& writer_;
  bool stress_;
  Progress& progress_;
  const Simulation*& sim_;
  CheckpointFn checkpoint_;  // empty: no checkpoints
  double last_checkpoint_time_ = 0.0;  // [s] simulated
  Clock::time_point last_checkpoint_wall_ = Clock::now();
  std::unique_ptr<SubstrateModel> evaluator_;
  int worker_threads_;  // 0: evaluate inline
  std::size_t steps_at_last_frame_ = 0;
  Clock::time_point last_series_ = Clock::now();
  std::deque<std::future<FrameJob>> pending_;  // in frame order
  std::unique_ptr<OrderedWorker<FrameJob>> worker_;  // last: joined before the members it uses go
};

// On the error paths: the frames in flight go to disk if they can; their own errors must not
// mask the one being reported.
void flush_quietly(RealizationObserver& obs) {
  for (;;) {
    try {
      obs.flush();
      return;
    } catch (const std::exception&) {  // that frame is lost; keep the ones after it
    }
  }
}

// After an output error: the time series up to the last frame written, the XDMF sidecar and a
// closed file, as far as the system still takes them; the first error is the one reported.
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

}  // namespace

namespace {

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

}  // namespace

RunSummary run_scene(const Scene& scene, const RunOptions& options) {
  const auto t_start = Clock::now();
  const std::string h5_path = (std::filesystem::path(options.output_dir) / "run.h5").string();
  RunState state;
  state.stress = options.stress;
  std::unique_ptr<Simulation> first;
  std::unique_ptr<RunWriter> writer_owned;
  std::optional<ArchiveReader> resumed;  // the checkpoint's state, read part by part below
  RunLock lock;  // held while this run writes the folder (pipeline/run_lock.h)
  // Before anything is allocated or written: a scene that cannot fit is bad input (exit 2).
  const MemoryEstimate memory = estimate_memory(scene, options.resume || options.stress, omp_get_max_threads() >= 2);
  refuse_if_it_cannot_fit(scene, memory);
  if (options.resume) {
    lock = RunLock::acquire(options.output_dir, "--resume");
    const StoredCheckpoint c = read_checkpoint_file(options.output_dir);
    resumed.emplace(c.state, c.path);
    resumed->section(kCheckpointFormat);
    state.load_state(*resumed);
    restore_run_file(options.output_dir);
  } else {
    // Realization 0 is set up before anything is written, so a source that cannot be placed (bad
    // input) leaves no output folder behind.
    first = std::make_unique<Simulation>(scene, scene.realizations.seed_of(0, scene.simulation.seed));
    lock = RunLock::acquire(options.output_dir, "-o");
    if (!options.overwrite && std::filesystem::exists(std::filesystem::path(options.output_dir) / kCheckpointFile))
      throw InputError("error: " + options.output_dir + ":0: -o: holds a checkpoint of an unfinished run (" +
                       kCheckpointFile + "); continue it with depostress run --resume " + options.output_dir +
                       ", or give --overwrite to start again");
    prepare_output_dir(options.output_dir, {"run.h5", "run.xdmf", kCheckpointFile}, options.overwrite);
    std::error_code ec;
    std::filesystem::remove(std::filesystem::path(options.output_dir) / kCheckpointFile, ec);  // an older run's
  }
  const bool stress = state.stress;
  RunSummary& summary = state.summary;
  summary.h5_path = h5_path;
  summary.xdmf_path = (std::filesystem::path(options.output_dir) / "run.xdmf").string();
  const std::vector<EvaluationSet> sets = stress ? build_evaluation_sets(scene.output) : std::vector<EvaluationSet>{};
  if (resumed) {
    writer_owned = std::make_unique<RunWriter>(RunWriter::ContinueExisting{}, h5_path, sets, scene.output.particles);
    writer_owned->load_state(*resumed);
  } else {
    writer_owned = std::make_unique<RunWriter>(h5_path, scene.resolved_toml, scene.file, sets, scene.output.particles);
    writer_owned->write_load_model(load_model_of(scene.output, scene.substrate));  // also without maps: stress --from reads it
  }
  RunWriter& writer = *writer_owned;
  if (state.peak.empty()) state.peak.assign(sets.size(), 0.0);

  const int m = scene.realizations.count;
  const auto write_checkpoint = [&](const Simulation& sim, const RealizationObserver& obs) {
    ArchiveWriter a;
    a.section(kCheckpointFormat);
    state.save_state(a);
    writer.save_state(a);
    sim.save_state(a);
    obs.save_state(a);
    writer.close();  // complete on disk, so the copy is a valid file
    try {
      write_checkpoint_file(h5_path, options.output_dir, a.finish(), {sim.time(), state.realization, sim.next_frame() - 1});
    } catch (const OutputError&) {
      try {
        writer.reopen();  // the run's file stays usable for closing it with its series
      } catch (const std::exception&) {  // gone with its folder: the output error is the news
      }
      throw;
    }
    writer.reopen();
  };
  const bool checkpoints = scene.output.checkpoint_interval > 0.0 || scene.output.checkpoint_wall_interval > 0.0;

  for (int r = state.realization; r < m; ++r) {
    state.realization = r;
    const std::uint64_t seed = scene.realizations.seed_of(r, scene.simulation.seed);
    Progress progress(!options.quiet, scene.simulation.duration,
                      m > 1 ? "[" + std::to_string(r + 1) + "/" + std::to_string(m) + "]" : std::string("run"));
    const Simulation* sim_ptr = nullptr;
    RealizationObserver obs(scene, r, writer, sets, stress, progress, sim_ptr,
                            checkpoints ? RealizationObserver::CheckpointFn(write_checkpoint) : nullptr);
    const auto t0 = Clock::now();
    std::unique_ptr<Simulation> owned = first ? std::move(first) : std::make_unique<Simulation>(scene, seed);
    Simulation& sim = *owned;
    if (resumed) {
      sim.load_state(*resumed);
      obs.load_state(*resumed);
      if (!resumed->at_end()) resumed->fail("holds more than one run's state");
      resumed.reset();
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
      stop_at_step_boundary(sim, obs, writer, write_checkpoint, summary.xdmf_path);
      throw Interrupted(e.signal(), std::string(e.what()) + "; a checkpoint at that step is in " + options.output_dir +
                                        ": continue with depostress run --resume " + options.output_dir);
    } catch (const OutputError&) {
      progress.finish();
      close_after_output_error(writer, obs, summary.xdmf_path);
      throw;
    }
    progress.finish();
    const double elapsed = seconds_since(t0);
    summary.stress_seconds += obs.stress_seconds;
    summary.output_seconds += obs.output_seconds;
    // The DEM thread's own time: what it did not spend writing or waiting for a stress frame.
    summary.dem_seconds += elapsed - obs.wait_seconds - obs.output_seconds;
    summary.stress_wait_seconds += obs.wait_seconds;
    summary.stress_on_worker = obs.on_worker();
    writer.write_timeseries(r, obs.steps, obs.frames);
    summary.steps += sim.steps(), summary.evaluations += sim.evaluations(), summary.restarts += sim.restarts();
    summary.neighbor_builds += sim.neighbor_builds();

    std::vector<double> metric;
    state.frame_times.clear();
    for (const FrameSeriesRow& f : obs.frames) {
      metric.push_back(f.volume_metric), state.frame_times.push_back(f.time);
      summary.peak_volume_metric = std::max(summary.peak_volume_metric, f.volume_metric);
      for (std::size_t k = 0; k < f.peak_dev_norm.size(); ++k) state.peak[k] = std::max(state.peak[k], f.peak_dev_norm[k]);
    }
    state.metric_samples.push_back(metric);
    if (m > 1 && stress) {
      if (state.stats.empty()) state.stats.resize(obs.dev_norm_frames.size() * sets.size());
      for (std::size_t f = 0; f < obs.dev_norm_frames.size() && f * sets.size() < state.stats.size(); ++f)
        for (std::size_t k = 0; k < sets.size(); ++k) state.stats[f * sets.size() + k].add(obs.dev_norm_frames[f][k]);
    }
    summary.max_contact_radius = std::max(summary.max_contact_radius, obs.max_contact_radius);
    if (r == 0) state.heaviest_loads = std::move(obs.heaviest_loads);
    if (r == 0) {
      const ParticleSet& p = sim.particles();
      summary.n_particles = p.size();
      summary.n_substrate_contacts = sim.forces().n_wall_contacts;
      summary.n_settled = 0;
      for (std::size_t i = 0; i < p.size(); ++i) summary.n_settled += p.velocity[i].norm() < 0.05 ? 1 : 0;
      summary.final_time = sim.time();
    }
  }
  const std::vector<double>& frame_times = state.frame_times;
  if (m > 1) {
    const std::size_t nf = frame_times.size(), ns = sets.size();
    std::vector<std::vector<std::vector<double>>> mean(nf), sd(nf), mx(nf);
    if (stress)
      for (std::size_t f = 0; f < nf; ++f)
        for (std::size_t k = 0; k < ns; ++k) {
          const FieldStatistics& st = state.stats[f * ns + k];
          mean[f].push_back(st.mean()), sd[f].push_back(st.stddev()), mx[f].push_back(st.max());
        }
    if (!stress) mean.clear(), sd.clear(), mx.clear();
    writer.write_statistics(frame_times, mean, sd, mx, state.metric_samples);
  }
  if (stress) {
    const std::optional<BoxZone> volume =
        scene.output.volume.enabled ? std::optional<BoxZone>(volume_zone(scene.output.volume)) : std::nullopt;
    summary.validity = assess_sets(sets, volume, substrate_options_of(scene), scene.substrate.thickness,
                                   summary.max_contact_radius, state.heaviest_loads);
    for (const SetValidity& v : summary.validity)
      if (v.volume) writer.write_volume_validity(v.point_kernel_error, v.halfspace_error, finite_depth_name(v.finite_depth));
      else writer.write_set_validity(v.name, v.point_kernel_error, v.halfspace_error, finite_depth_name(v.finite_depth));
  }
  writer.write_xdmf(summary.xdmf_path);
  // The run is complete: its checkpoint has nothing left to continue.
  std::error_code ec;
  std::filesystem::remove(std::filesystem::path(options.output_dir) / kCheckpointFile, ec);
  summary.realizations = m;
  summary.stress = stress;
  for (std::size_t k = 0; k < sets.size(); ++k) summary.peak_dev_norm.emplace_back(sets[k].name, state.peak[k]);
  summary.wall_seconds = seconds_since(t_start);
  summary.memory_estimate = memory.total(), summary.memory_peak = peak_resident_memory();
  return summary;
}

}  // namespace depostress
