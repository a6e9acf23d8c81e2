// `depostress sweep`: the points of a SweepSpec times M realizations, run as independent tasks
// over the MPI ranks (task i on rank i mod N; one process runs them all without mpirun). Each task
// writes SWEEP_DIR/point_PPPP/realization_RRRR/run.h5; rank 0 gathers one record per task and
// writes SWEEP_DIR/summary.csv, summary.h5 and tasks.csv (and summary.png when plotting works).
#pragma once

#include "sweep/sweep_spec.h"

#include <string>
#include <vector>

namespace depostress {

struct SweepOptions {
  std::string output_dir;  // overrides the sweep file's `output`
  bool quiet = true;       // per-task progress bars off (one line per finished task instead)
  bool plot = true;        // rank 0 runs scripts/plot_sweep.py on the summary
  bool overwrite = false;  // replace an earlier sweep's results in the folder (--overwrite)
};

struct TaskRecord {
  int task = 0, point = 0, realization = 0, rank = 0;
  int status = 0;  // exit code of the task: 0 ok, 2 bad input, 3 numerical failure, 4 output error, 1 internal
  double seed = 0, wall_seconds = 0, steps = 0, peak_volume_metric = 0;
  std::vector<double> peak_dev_norm;  // per evaluation set, over all frames
  std::string message;                // the error of a failed task
};

struct SweepResult {
  std::vector<std::string> set_names;
  std::vector<TaskRecord> tasks;  // complete on rank 0 only
  int n_failed = 0;
  std::string summary_csv;
};

// Collective when MPI is initialized (every rank calls it). Validates every point's scene before
// any task starts (bad input throws on every rank, nothing is created).
SweepResult run_sweep(const SweepSpec& spec, const SweepOptions& options);

}  // namespace depostress
