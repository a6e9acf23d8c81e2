// Collects one realization of `depostress run`: the step series, and per frame the stresses,
// written to run.h5 as the DEM goes (pipeline/run.cpp drives it).
// The stress of frame f is evaluated on a worker thread while the DEM integrates toward frame
// f + 1: a paper-size DEM runs on one core (below the OpenMP threshold), so the second core would
// otherwise idle through the whole run. Up to kMaxInFlight frames queue for the worker, so the DEM
// never stalls on one slow frame. HDF5 is written from this thread only, in frame order (a frame
// goes to disk at the first on_frame after its stress is done, or at flush()). With one thread
// the stress is evaluated inline.
#pragma once

#include "common/archive.h"
#include "common/ordered_worker.h"
#include "dynamics/simulation.h"
#include "io/run_writer.h"
#include "pipeline/evaluation_sets.h"
#include "pipeline/frame_stress.h"
#include "pipeline/progress.h"
#include "scene/scene.h"

#include <chrono>
#include <deque>
#include <functional>
#include <future>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace depostress {

class RealizationObserver : public SimulationObserver {
 public:
  // `checkpoint` writes a checkpoint of the whole run (run_scene's part, then this observer's and
  // the simulation's); it is called after a frame once the frames in flight are on disk.
  using CheckpointFn = std::function<void(const Simulation&, const RealizationObserver&)>;
  RealizationObserver(const Scene& scene, int realization, RunWriter& writer, const std::vector<EvaluationSet>& sets,
                      bool stress, Progress& progress, const Simulation*& sim, CheckpointFn checkpoint);

  void on_step(const StepRecord& r) override;
  void on_frame(int frame, double time, const ParticleSet& particles, const ContactLoads& loads) override;
  // A checkpoint at the first frame after output.checkpoint_interval of simulated time or
  // output.checkpoint_wall_interval of wall time since the last one (or the start).
  void after_frame(int frame, const Simulation& sim) override;

  int realization() const { return realization_; }

  // Everything collected so far (checkpoints; called with no frame in flight).
  void save_state(ArchiveWriter& a) const;
  void load_state(ArchiveReader& a);

  // Waits for every frame in flight (rethrowing the first error) and writes them in order.
  void flush();

  bool on_worker() const { return stress_ && worker_threads_ > 0; }

  // After an output error: waits for the frames in flight (the worker uses them) and drops
  // them unwritten, so run.h5 ends at the last frame written whole.
  void abandon_frames_in_flight();

  // The step series up to the last frame written, and the frame series (on an interrupt).
  void write_series_to_last_frame();

  std::vector<TimeseriesRow> steps;
  std::vector<FrameSeriesRow> frames;
  double max_contact_radius = 0.0;  // [m] over every frame's loads (the validity estimate)
  double max_total_load = 0.0;      // [N] the largest total normal load of a frame
  ContactLoads heaviest_loads;      // that frame's loads (the half-space error estimate)
  // [frame][set][point], for the statistics across realizations: kept only when the scene has
  // two or more (one realization's would be ~2 x 117 kB per frame on the paper scene, held to
  // the end of the run for nothing).
  std::vector<std::vector<std::vector<double>>> dev_norm_frames;
  // stress: evaluation time (on the worker, overlapping the DEM); wait: time the DEM thread
  // stood waiting for it; output: writing.
  double stress_seconds = 0.0, wait_seconds = 0.0, output_seconds = 0.0;

 private:
  using Clock = std::chrono::steady_clock;

  struct FrameJob {
    int frame;
    double time;
    ParticleSet particles;  // copies: the DEM moves on while the stress is evaluated
    ContactLoads loads;
    std::optional<FrameStress> stress;
    double seconds;
  };

  // A finished frame, wherever its parts live.
  struct FrameView {
    int frame;
    double time;
    const ParticleSet& particles;
    const ContactLoads& loads;
    const FrameStress* stress;  // null: no stress sets
    double seconds;             // spent on the stress
  };

  static constexpr std::size_t kMaxInFlight = 8;  // bounds the particle copies held
  static constexpr double kSeriesInterval = 1.0;   // [s] of wall time between series writes

  void write_next();
  void evaluate(FrameJob& job);
  void write(const FrameView& job);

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
void flush_quietly(RealizationObserver& obs);

// After an output error: the time series up to the last frame written, the XDMF sidecar and a
// closed file, as far as the system still takes them; the first error is the one reported.
void close_after_output_error(RunWriter& writer, RealizationObserver& obs, const std::string& xdmf_path);

}  // namespace depostress
