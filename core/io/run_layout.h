// The layout of run.h5 in one place (docs/user-guide.md "Outputs"): the names of its top-level
// objects, of the realization, frame, set, stress, time-series and statistics groups, and the
// contact-load record of a frame: its datasets, their shapes and units.
// The writer, the reader (and through it `stress --from` and the FEM comparison) and the
// checkpoints go through these functions only.
#pragma once

#include "common/contact_load.h"
#include "io/hdf5_file.h"

#include <cstdint>
#include <string>
#include <vector>

namespace depostress {

// The top-level objects, and the groups inside a frame.
struct RunLayout {
  static constexpr const char* kScene = "scene";                // the resolved scene TOML (a string)
  static constexpr const char* kFrames = "frames";              // realization 0's frames
  static constexpr const char* kSets = "sets";                  // the evaluation sets: points, kind, nx, ny
  static constexpr const char* kLoadModel = "load_model";       // the kernel and substrate the maps used
  static constexpr const char* kRealizations = "realizations";  // realizations 1.. (their frames, series)
  static constexpr const char* kStatistics = "statistics";      // over the realizations
  static constexpr const char* kParticles = "particles";        // in a frame group
  static constexpr const char* kStress = "stress";              // in a frame group: one group per set
  static constexpr const char* kTimeseries = "timeseries";      // in the file's root or a realization's
};

std::string frame_name(int frame);                   // "000042"
std::string frame_group(int frame);                  // "frames/000042" (realization 0)
std::string realization_base(int realization);       // "" for 0, "/realizations/0003" otherwise
std::string frame_path(int realization, int frame);  // realization_base + "/frames/000042"
std::string particles_path(int realization, int frame);  // frame_path + "/particles"
std::string stress_group(int frame);                      // "frames/000042/stress" (realization 0)
std::string set_stress_group(int frame, const std::string& set);  // stress_group + "/<set>"
std::string set_group(const std::string& set);            // "sets/<set>"
std::string set_points_path(const std::string& set);      // "/sets/<set>/points" (absolute: hard links)
std::string set_display_points_path(const std::string& set);  // "/sets/<set>/display_points"
std::string timeseries_group(int realization);            // "timeseries", "/realizations/0003/timeseries"
std::string volume_metric_series();                       // "timeseries/volume_metric" (realization 0)
std::string statistics_frame_group(int frame);            // "statistics/frames/000042"
std::string statistics_set_group(int frame, const std::string& set);  // statistics_frame_group + "/<set>"

// The contact loads of a frame as stored: one array per quantity (substrate frame, the load ON
// the substrate, Fz > 0 presses; common/contact_load.h), plus the display copies for ParaView.
struct ContactLoadColumns {
  static constexpr const char* kGroup = "contact_loads";
  std::vector<std::int64_t> particle_id;
  std::vector<double> position;        // x, y per load [m]
  std::vector<double> force;           // fx, fy, fz per load [N]
  std::vector<double> contact_radius;  // a per load [m]

  static ContactLoadColumns of(const ContactLoads& loads);
  ContactLoads loads() const;
  std::size_t size() const { return particle_id.size(); }
};

// Writes frame_group/contact_loads (the record and its display copies).
void write_contact_loads(hid_t frame_group, const ContactLoads& loads);

}  // namespace depostress
