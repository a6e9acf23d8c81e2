// The whole job of `depostress run`: M realizations of the DEM with stresses at every output
// frame, written to DIR/run.h5 (+ run.xdmf), and across-realization statistics.
#pragma once

#include "pipeline/validity.h"
#include "scene/scene.h"

#include <cstdint>
#include <string>
#include <vector>

namespace depostress {

struct RunOptions {
  std::string output_dir;
  bool quiet = false;
  bool stress = true;  // false: skip stress evaluation (--no-stress)
  bool overwrite = false;  // replace the results of an earlier run in output_dir (--overwrite)
  // Continue the run in output_dir from its checkpoint (--resume); `stress` is then the run's.
  // The scene must be the one stored in the checkpoint (read_checkpoint_file).
  bool resume = false;
};

struct RunSummary {
  std::string h5_path, xdmf_path;
  int realizations = 0;
  bool stress = true;  // stresses were evaluated (not --no-stress)
  std::size_t n_particles = 0;
  int n_settled = 0;          // particles touching the substrate or resting on others at the end
  int n_substrate_contacts = 0;
  std::vector<std::pair<std::string, double>> peak_dev_norm;  // per set, over all frames [Pa]
  double peak_volume_metric = 0.0;
  // stress_seconds: evaluation time, on a worker thread overlapping the DEM when there are two
  // or more threads; stress_wait_seconds: how long the DEM thread waited for it.
  double wall_seconds = 0.0, dem_seconds = 0.0, stress_seconds = 0.0, output_seconds = 0.0;
  double stress_wait_seconds = 0.0;
  bool stress_on_worker = false;  // evaluated on a worker thread alongside the DEM
  long long steps = 0, evaluations = 0, restarts = 0, neighbor_builds = 0;
  double final_time = 0.0;
  double max_contact_radius = 0.0;     // [m] largest contact radius in any frame's loads
  std::vector<SetValidity> validity;   // per set (pipeline/validity.h)
  // [bytes] the estimate checked before the run (pipeline/memory_estimate.h) and the measured
  // peak resident set of the process (VmHWM) at its end.
  std::uintmax_t memory_estimate = 0, memory_peak = 0;
};

RunSummary run_scene(const Scene& scene, const RunOptions& options);

}  // namespace depostress
