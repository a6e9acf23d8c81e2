// The layout of run.h5 in one place (docs/user-guide.md "Outputs"): the names of its top-level
// objects, of the realization, frame, set, stress, time-series and statistics groups, of the
// datasets and attributes inside them, and the contact-load record of a frame: its datasets,
// their shapes and units.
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

// The attributes of /load_model (common/contact_load.h, LoadModel).
struct LoadModelLayout {
  static constexpr const char* kKernel = "kernel";          // point | patch
  static constexpr const char* kProfile = "profile";        // uniform | hertz
  static constexpr const char* kComponents = "components";  // normal | all
  static constexpr const char* kSubstrate = "substrate";    // halfspace | layer | layered
  static constexpr const char* kThickness = "thickness";    // [m]
  static constexpr const char* kBase = "base";
  static constexpr const char* kStack = "stack";            // layered only
};

// A frame group's attribute.
struct FrameLayout {
  static constexpr const char* kTime = "time";  // [s] (also on a statistics frame group)
};

// A frame's particles group: one row per particle.
struct ParticleColumns {
  static constexpr const char* kId = "id";                            // int64
  static constexpr const char* kPosition = "position";                // x, y, z [m] (world frame)
  static constexpr const char* kVelocity = "velocity";                // [m/s]
  static constexpr const char* kAngularVelocity = "angular_velocity";  // [rad/s]
  static constexpr const char* kRadius = "radius";                    // [m]
  static constexpr const char* kMass = "mass";                        // [kg]
};

// An evaluation set: /sets/<set> (its points and attributes) and frames/NNNNNN/stress/<set> (its
// stress at those points, one row per point).
struct SetLayout {
  static constexpr const char* kKind = "kind";                     // attribute: plane | line | probes
  static constexpr const char* kNx = "nx";                         // attribute: plane shape, x fastest
  static constexpr const char* kNy = "ny";
  static constexpr const char* kPoints = "points";                 // x, y, depth [m] (stress group: a hard link)
  static constexpr const char* kDisplayPoints = "display_points";  // x, y, -depth [m] (ParaView)
  static constexpr const char* kTensor = "tensor";                 // xx, yy, zz, xy, yz, zx [Pa]
  static constexpr const char* kDevNorm = "dev_norm";              // ||s'|| [Pa]
  static constexpr const char* kVonMises = "von_mises";            // [Pa]
  // Attributes on /sets/<set> (and, for the volume metric, on timeseries/volume_metric).
  static constexpr const char* kValidityPointKernelError = "validity_point_kernel_error";
  static constexpr const char* kValidityHalfspaceError = "validity_halfspace_error";
  static constexpr const char* kValidityFiniteDepth = "validity_finite_depth";
  static constexpr const char* kVolumeMetric = "volume_metric";    // attribute of a frame's stress group [Pa]
};

// A time-series group: one row per accepted step (row 0: the initial state), and the frame_*
// datasets one row per output frame.
struct TimeseriesLayout {
  static constexpr const char* kTime = "time";                        // [s]
  static constexpr const char* kDt = "dt";                            // [s]
  static constexpr const char* kIterations = "iterations";
  static constexpr const char* kRestarts = "restarts";
  static constexpr const char* kKineticEnergy = "kinetic_energy";     // [J]
  static constexpr const char* kSubstrateForce = "substrate_force";   // x, y, z [N]
  static constexpr const char* kNWallContacts = "n_wall_contacts";
  static constexpr const char* kNPairContacts = "n_pair_contacts";
  static constexpr const char* kNParticles = "n_particles";
  static constexpr const char* kFrameTime = "frame_time";             // [s] per frame
  static constexpr const char* kVolumeMetric = "volume_metric";       // (24) [Pa] per frame
  static constexpr const char* kFrameNLoads = "frame_n_loads";        // per frame
  static std::string peak_dev_norm(const std::string& set) { return "peak_dev_norm_" + set; }  // [Pa] per frame
};

// The statistics over the realizations: one row per frame (the group's datasets), and per frame
// and set (statistics_set_group) one row per point.
struct StatisticsLayout {
  static constexpr const char* kRealizations = "realizations";  // attribute: how many
  static constexpr const char* kFrameTime = "frame_time";       // [s]
  static constexpr const char* kVolumeMetricMean = "volume_metric_mean";  // [Pa]
  static constexpr const char* kVolumeMetricStd = "volume_metric_std";
  static constexpr const char* kVolumeMetricMax = "volume_metric_max";
  static constexpr const char* kVolumeMetricCi95Low = "volume_metric_ci95_low";  // 95 % band of the mean
  static constexpr const char* kVolumeMetricCi95High = "volume_metric_ci95_high";
  static constexpr const char* kDevNormMean = "dev_norm_mean";  // [Pa] per point
  static constexpr const char* kDevNormStd = "dev_norm_std";
  static constexpr const char* kDevNormMax = "dev_norm_max";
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
  static constexpr const char* kParticleId = "particle_id";            // int64
  static constexpr const char* kPosition = "position";                 // x, y [m]
  static constexpr const char* kForce = "force";                       // fx, fy, fz [N]
  static constexpr const char* kContactRadius = "contact_radius";      // a [m]
  static constexpr const char* kDisplayPosition = "display_position";  // x, y, 0 [m] (ParaView)
  static constexpr const char* kDisplayForce = "display_force";        // world-like axes [N] (ParaView)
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
