// Writes run.h5 (layout in docs/user-guide.md "Outputs") and its XDMF sidecar for ParaView. The file is
// flushed with every time-series write (the run writes the series at most once a second and on
// an interrupt), so an interrupted run keeps every completed frame readable.
#pragma once

#include "common/archive.h"
#include "common/contact_load.h"
#include "io/hdf5_file.h"
#include "particles/particle_set.h"
#include "substrate/evaluation_set.h"
#include "substrate/set_stress.h"

#include <cstdint>
#include <map>
#include <ostream>
#include <string>
#include <vector>

namespace depostress {

struct TimeseriesRow {
  double time, dt;
  int iterations, restarts;
  double kinetic_energy;
  Vec3 substrate_force;
  int n_wall_contacts, n_pair_contacts;
  double n_particles;
};

struct FrameSeriesRow {
  double time;
  double volume_metric;
  std::vector<double> peak_dev_norm;  // per evaluation set
  int n_loads;
};

class RunWriter {
 public:
  RunWriter(const std::string& h5_path, const std::string& resolved_scene, const std::string& scene_file,
            const std::vector<EvaluationSet>& sets, bool write_particles);

  // Continues the run.h5 at h5_path (restored from a checkpoint); load_state then restores what
  // the writer knew of it.
  struct ContinueExisting {};
  RunWriter(ContinueExisting, const std::string& h5_path, const std::vector<EvaluationSet>& sets, bool write_particles);

  // Attributes validity_point_kernel_error and validity_halfspace_error (fractions, the worst
  // over the set's depths; the second is the finite-depth error of the run's model, 0 when
  // modelled) and validity_finite_depth ("estimated" | "modelled") on /sets/<name>
  // (pipeline/validity.h).
  void write_set_validity(const std::string& set, double point_kernel_error, double halfspace_error,
                          const std::string& finite_depth);
  // The same attributes for the volume metric (24), on the dataset /timeseries/volume_metric.
  void write_volume_validity(double point_kernel_error, double halfspace_error, const std::string& finite_depth);
  // /load_model: attributes kernel, profile, components (how the stored maps were computed).
  void write_load_model(const LoadModel& model);
  // `realization` 0 writes under /, others under /realizations/NNNN. A frame that would not fit
  // (io/disk_room.h) is refused before it is begun, and one the system refuses half-way is
  // unlinked again: OutputError either way, and the file holds the frames before it.
  void write_frame(int realization, int frame, double time, const ParticleSet& particles, const ContactLoads& loads,
                   const FrameStress* stress);
  // Appends the rows of `steps` and `frames` not written yet for this realization (the series
  // so far may be passed at every frame: a run that is killed keeps its series up to the last
  // frame written). The datasets grow along their rows.
  void write_timeseries(int realization, const std::vector<TimeseriesRow>& steps,
                        const std::vector<FrameSeriesRow>& frames);
  // Across-realization statistics of ||s'|| per set and of the frame series.
  void write_statistics(const std::vector<double>& frame_times,
                        const std::vector<std::vector<std::vector<double>>>& set_mean,  // [frame][set][point]
                        const std::vector<std::vector<std::vector<double>>>& set_std,
                        const std::vector<std::vector<std::vector<double>>>& set_max,
                        const std::vector<std::vector<double>>& metric_samples);  // [realization][frame]
  // The XDMF sidecar for realization 0, one temporal collection each: the particles (points
  // with radius, velocity, angular velocity), every plane (structured grid), line (polyline)
  // and probe set (points) with ||s'||, von Mises, the tensor and its six components, and the
  // contact loads (points on the surface with the force on the substrate, for glyphs).
  // Written to XDMF_PATH.tmp and renamed over it.
  void write_xdmf(const std::string& xdmf_path) const;
  void flush() { h5::flush(file_.id()); }
  const std::string& path() const { return h5_path_; }
  // Closes the file (complete and consistent on disk: it may be copied) and opens it again.
  // close() reports a write the system refused at close (OutputError) and leaves it closed.
  void close() { h5::close_file(file_); }
  void reopen() { file_ = h5::open_file_rw(h5_path_); }
  bool is_open() const { return static_cast<bool>(file_); }
  // An upper estimate of the bytes a frame adds to the file (raw data and metadata).
  std::uintmax_t frame_bytes(std::size_t n_particles, std::size_t n_loads, bool stress) const;
  // The frames of realization 0 (for the XDMF sidecar) and the series rows written (checkpoints).
  void save_state(ArchiveWriter& a) const;
  void load_state(ArchiveReader& a);

 private:
  void write_frame_data(const std::string& path, const ParticleSet& p, const ContactLoads& loads,
                        const FrameStress* stress, double time);
  void write_xdmf_text(std::ostream& x) const;

  std::string h5_path_;
  h5::Handle file_;
  std::vector<EvaluationSet> sets_;
  bool write_particles_;
  struct FrameInfo {
    int frame;
    double time;
    std::size_t n_particles;
    std::size_t n_loads;
    bool stress;
  };
  std::vector<FrameInfo> frames0_;
  std::map<int, std::pair<std::size_t, std::size_t>> series_written_;  // realization -> (steps, frames)
};

}  // namespace depostress
