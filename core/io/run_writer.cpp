#include "io/run_writer.h"

#include "io/disk_room.h"
#include "io/output_error.h"
#include "io/run_layout.h"

#include "substrate/statistics.h"

#include <cerrno>
#include <cstddef>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <sstream>
#include <stdexcept>

namespace depostress {

namespace {

std::vector<double> flatten(const std::vector<Vec3>& v) {
  std::vector<double> out;
  out.reserve(3 * v.size());
  for (const Vec3& x : v) out.insert(out.end(), {x.x(), x.y(), x.z()});
  return out;
}

h5::Handle ensure_group(hid_t file, const std::string& path) {
  std::string partial;
  std::size_t pos = 0;
  while (pos < path.size()) {
    std::size_t next = path.find('/', pos + 1);
    if (next == std::string::npos) next = path.size();
    partial = path.substr(0, next);
    if (!h5::exists(file, partial)) h5::create_group(file, partial);
    pos = next;
  }
  return h5::open_group(file, path);
}

}  // namespace

RunWriter::RunWriter(const std::string& h5_path, const std::string& resolved_scene, const std::string& scene_file,
                     const std::vector<EvaluationSet>& sets, bool write_particles)
    : h5_path_(h5_path), file_(h5::create_file(h5_path)), sets_(sets), write_particles_(write_particles) {
  h5::write_string(file_.id(), RunLayout::kScene, resolved_scene);
  h5::Handle root = h5::open_group(file_.id(), "/");
  h5::set_attribute(root.id(), "scene_file", scene_file);
  h5::set_attribute(root.id(), "format", std::string("depostress run v1"));
  h5::set_attribute(root.id(), "stress_frame",
                    std::string("substrate frame: x, y in the surface (world axes), z = depth below the surface"));
  h5::create_group(file_.id(), RunLayout::kFrames);
  h5::Handle g = h5::create_group(file_.id(), RunLayout::kSets);
  for (const EvaluationSet& s : sets_) {
    h5::Handle sg = h5::create_group(g.id(), s.name);
    h5::set_attribute(sg.id(), SetLayout::kKind, std::string(kind_name(s.kind)));
    h5::set_attribute(sg.id(), SetLayout::kNx, static_cast<double>(s.nx));
    h5::set_attribute(sg.id(), SetLayout::kNy, static_cast<double>(s.ny));
    h5::write_doubles(sg.id(), SetLayout::kPoints, flatten(s.points), s.points.size(), 3, "m");
    // For display: world-like coordinates (x, y, -depth) with the surface at z = 0.
    std::vector<Vec3> display = s.points;
    for (Vec3& q : display) q.z() = -q.z();
    h5::write_doubles(sg.id(), SetLayout::kDisplayPoints, flatten(display), s.points.size(), 3, "m");
  }
  flush();
}

RunWriter::RunWriter(ContinueExisting, const std::string& h5_path, const std::vector<EvaluationSet>& sets,
                     bool write_particles)
    : h5_path_(h5_path), file_(h5::open_file_rw(h5_path)), sets_(sets), write_particles_(write_particles) {}

void RunWriter::save_state(ArchiveWriter& a) const {
  a.section("run_writer");
  a.put<std::uint64_t>(frames0_.size());
  for (const FrameInfo& f : frames0_)
    a.put(f.frame), a.put(f.time), a.put<std::uint64_t>(f.n_particles), a.put<std::uint64_t>(f.n_loads), a.put(f.stress);
  a.put<std::uint64_t>(series_written_.size());
  for (const auto& [r, rows] : series_written_) a.put(r), a.put<std::uint64_t>(rows.first), a.put<std::uint64_t>(rows.second);
}

void RunWriter::load_state(ArchiveReader& a) {
  a.section("run_writer");
  frames0_.resize(a.get<std::uint64_t>());
  for (FrameInfo& f : frames0_)
    a.get(f.frame), a.get(f.time), f.n_particles = a.get<std::uint64_t>(), f.n_loads = a.get<std::uint64_t>(), a.get(f.stress);
  series_written_.clear();
  for (auto n = a.get<std::uint64_t>(); n > 0; --n) {
    const int r = a.get<int>();
    const auto steps = a.get<std::uint64_t>();
    series_written_[r] = {steps, a.get<std::uint64_t>()};
  }
}

namespace {
void set_validity_attributes(hid_t object, double point_kernel_error, double halfspace_error,
                             const std::string& finite_depth) {
  h5::set_attribute(object, SetLayout::kValidityPointKernelError, point_kernel_error);
  h5::set_attribute(object, SetLayout::kValidityHalfspaceError, halfspace_error);
  h5::set_attribute(object, SetLayout::kValidityFiniteDepth, finite_depth);
}
}  // namespace

void RunWriter::write_set_validity(const std::string& set, double point_kernel_error, double halfspace_error,
                                   const std::string& finite_depth) {
  h5::Handle g = h5::open_group(file_.id(), set_group(set));
  set_validity_attributes(g.id(), point_kernel_error, halfspace_error, finite_depth);
}

void RunWriter::write_volume_validity(double point_kernel_error, double halfspace_error, const std::string& finite_depth) {
  const std::string path = volume_metric_series();
  const hid_t id = H5Dopen2(file_.id(), path.c_str(), H5P_DEFAULT);
  if (id < 0) throw std::runtime_error("HDF5: opening " + path + " for its validity attributes failed");
  h5::Handle d(id, H5Dclose);
  set_validity_attributes(d.id(), point_kernel_error, halfspace_error, finite_depth);
}

void RunWriter::write_load_model(const LoadModel& model) {
  h5::Handle g = h5::exists(file_.id(), RunLayout::kLoadModel) ? h5::open_group(file_.id(), RunLayout::kLoadModel)
                                                              : h5::create_group(file_.id(), RunLayout::kLoadModel);
  using L = LoadModelLayout;
  h5::set_attribute(g.id(), L::kKernel, model.kernel);
  h5::set_attribute(g.id(), L::kProfile, model.profile);
  h5::set_attribute(g.id(), L::kComponents, model.components);
  h5::set_attribute(g.id(), L::kSubstrate, model.substrate);
  h5::set_attribute(g.id(), L::kThickness, model.thickness);
  h5::set_attribute(g.id(), L::kBase, model.base);
  if (!model.stack.empty()) h5::set_attribute(g.id(), L::kStack, model.stack);
}

std::uintmax_t RunWriter::frame_bytes(std::size_t n_particles, std::size_t n_loads, bool stress) const {
  // Raw data: 12 numbers per particle (id, position, velocity, spin, radius, mass), 13 per load
  // (run_layout.h's columns with their display copies), 8 per stress point (tensor, ||s'||, von
  // Mises); and about 2 kB of HDF5 metadata (object header, heap, B-tree node) per object.
  std::uintmax_t raw = 13 * 8 * n_loads, objects = 8;
  if (write_particles_) raw += 12 * 8 * n_particles, objects += 7;
  if (stress)
    for (const EvaluationSet& s : sets_) raw += 8 * 8 * s.points.size(), objects += 5;
  return raw + 2048 * objects;
}

void RunWriter::write_frame(int realization, int frame, double time, const ParticleSet& p, const ContactLoads& loads,
                            const FrameStress* stress) {
  // A frame that does not fit is not begun (io/disk_room.h); one the system refuses half-way is
  // unlinked again, so run.h5 holds complete frames only.
  const std::uintmax_t bytes = frame_bytes(p.size(), loads.size(), stress != nullptr);
  const std::uintmax_t size = h5::file_size(file_.id());
  if (const int err = room_for(h5_path_, size, bytes))
    throw OutputError(h5_path_, system_reason(err) + " (before frame " + std::to_string(frame) + ": " +
                                    room_detail(h5_path_, size, bytes) + ")");
  const std::string path = frame_path(realization, frame);
  try {
    write_frame_data(path, p, loads, stress, time);
  } catch (...) {
    if (h5::exists(file_.id(), path)) H5Ldelete(file_.id(), path.c_str(), H5P_DEFAULT);
    H5Eclear2(H5E_DEFAULT);
    throw;
  }
  if (realization == 0) frames0_.push_back({frame, time, p.size(), loads.size(), stress != nullptr});
}

void RunWriter::write_frame_data(const std::string& path, const ParticleSet& p, const ContactLoads& loads,
                                 const FrameStress* stress, double time) {
  h5::Handle fg = ensure_group(file_.id(), path);
  h5::set_attribute(fg.id(), FrameLayout::kTime, time);
  if (write_particles_) {
    h5::Handle pg = h5::create_group(fg.id(), RunLayout::kParticles);
    h5::write_int64(pg.id(), ParticleColumns::kId, p.id);
    h5::write_doubles(pg.id(), ParticleColumns::kPosition, flatten(p.position), p.size(), 3, "m");
    h5::write_doubles(pg.id(), ParticleColumns::kVelocity, flatten(p.velocity), p.size(), 3, "m/s");
    h5::write_doubles(pg.id(), ParticleColumns::kAngularVelocity, flatten(p.angular_velocity), p.size(), 3, "rad/s");
    h5::write_doubles(pg.id(), ParticleColumns::kRadius, p.radius, p.size(), 1, "m");
    h5::write_doubles(pg.id(), ParticleColumns::kMass, p.mass, p.size(), 1, "kg");
  }
  write_contact_loads(fg.id(), loads);
  if (stress) {
    h5::Handle sg = h5::create_group(fg.id(), RunLayout::kStress);
    h5::set_attribute(sg.id(), SetLayout::kVolumeMetric, stress->volume_metric);
    for (std::size_t k = 0; k < sets_.size(); ++k) {
      const SetStress& s = stress->sets[k];
      h5::Handle g = h5::create_group(sg.id(), sets_[k].name);
      // The points never change: a hard link to /sets/<name>/points keeps the layout at no cost.
      if (H5Lcreate_hard(file_.id(), set_points_path(sets_[k].name).c_str(), g.id(), SetLayout::kPoints, H5P_DEFAULT,
                         H5P_DEFAULT) < 0)
        throw std::runtime_error("HDF5: linking the points of set " + sets_[k].name + " failed");
      // Stress is six packed doubles in the layout's order (xx, yy, zz, xy, yz, zx): written in place.
      static_assert(sizeof(Stress) == 6 * sizeof(double) && offsetof(Stress, zx) == 5 * sizeof(double));
      const std::span<const double> t(s.tensor.empty() ? nullptr : s.tensor.front().data(), 6 * s.tensor.size());
      h5::write_doubles(g.id(), SetLayout::kTensor, t, s.tensor.size(), 6, "Pa");
      h5::write_doubles(g.id(), SetLayout::kDevNorm, s.derived.dev_norm, s.tensor.size(), 1, "Pa");
      h5::write_doubles(g.id(), SetLayout::kVonMises, s.derived.von_mises, s.tensor.size(), 1, "Pa");
    }
  }
}

void RunWriter::write_timeseries(int realization, const std::vector<TimeseriesRow>& steps,
                                 const std::vector<FrameSeriesRow>& frames) {
  const std::string path = timeseries_group(realization);
  auto& [steps_done, frames_done] = series_written_[realization];
  h5::Handle g = ensure_group(file_.id(), path);
  if (steps_done == 0 && frames_done == 0 && !h5::exists(g.id(), TimeseriesLayout::kTime))
    h5::set_attribute(g.id(), "rows", std::string("one row per accepted step (row 0: initial state); frame_* per output frame"));
  std::vector<double> time, dt, it, rs, ke, sf, nw, np, npart;
  // Rows from where the last complete write ended (or the end of a shorter series: the file's
  // is cut to it): a write the system refused half-way is written again whole by the next call.
  const std::size_t s0 = std::min(steps_done, steps.size()), f0 = std::min(frames_done, frames.size());
  for (std::size_t k = s0; k < steps.size(); ++k) {
    const TimeseriesRow& r = steps[k];
    time.push_back(r.time), dt.push_back(r.dt), it.push_back(r.iterations), rs.push_back(r.restarts);
    ke.push_back(r.kinetic_energy);
    sf.insert(sf.end(), {r.substrate_force.x(), r.substrate_force.y(), r.substrate_force.z()});
    nw.push_back(r.n_wall_contacts), np.push_back(r.n_pair_contacts), npart.push_back(r.n_particles);
  }
  h5::write_rows(g.id(), TimeseriesLayout::kTime, time, 1, s0, "s");
  h5::write_rows(g.id(), TimeseriesLayout::kDt, dt, 1, s0, "s");
  h5::write_rows(g.id(), TimeseriesLayout::kIterations, it, 1, s0, "1");
  h5::write_rows(g.id(), TimeseriesLayout::kRestarts, rs, 1, s0, "1");
  h5::write_rows(g.id(), TimeseriesLayout::kKineticEnergy, ke, 1, s0, "J");
  h5::write_rows(g.id(), TimeseriesLayout::kSubstrateForce, sf, 3, s0, "N");
  h5::write_rows(g.id(), TimeseriesLayout::kNWallContacts, nw, 1, s0, "1");
  h5::write_rows(g.id(), TimeseriesLayout::kNPairContacts, np, 1, s0, "1");
  h5::write_rows(g.id(), TimeseriesLayout::kNParticles, npart, 1, s0, "1");
  std::vector<double> ft, vm, nl;
  for (std::size_t k = f0; k < frames.size(); ++k)
    ft.push_back(frames[k].time), vm.push_back(frames[k].volume_metric), nl.push_back(frames[k].n_loads);
  h5::write_rows(g.id(), TimeseriesLayout::kFrameTime, ft, 1, f0, "s");
  h5::write_rows(g.id(), TimeseriesLayout::kVolumeMetric, vm, 1, f0, "Pa");
  h5::write_rows(g.id(), TimeseriesLayout::kFrameNLoads, nl, 1, f0, "1");
  for (std::size_t s = 0; s < sets_.size(); ++s) {
    std::vector<double> peak;
    for (std::size_t k = f0; k < frames.size(); ++k)
      peak.push_back(s < frames[k].peak_dev_norm.size() ? frames[k].peak_dev_norm[s] : 0.0);
    h5::write_rows(g.id(), TimeseriesLayout::peak_dev_norm(sets_[s].name), peak, 1, f0, "Pa");
  }
  flush();
  steps_done = steps.size(), frames_done = frames.size();
}

void RunWriter::write_statistics(const std::vector<double>& frame_times,
                                 const std::vector<std::vector<std::vector<double>>>& set_mean,
                                 const std::vector<std::vector<std::vector<double>>>& set_std,
                                 const std::vector<std::vector<std::vector<double>>>& set_max,
                                 const std::vector<std::vector<double>>& metric_samples) {
  h5::Handle g = ensure_group(file_.id(), RunLayout::kStatistics);
  h5::set_attribute(g.id(), StatisticsLayout::kRealizations, static_cast<double>(metric_samples.size()));
  const std::size_t nf = frame_times.size();
  std::vector<double> mean(nf, 0.0), sd(nf, 0.0), mx(nf, 0.0), lo(nf), hi(nf);
  const double m = static_cast<double>(metric_samples.size());
  for (std::size_t f = 0; f < nf; ++f) {
    double s = 0.0, s2 = 0.0, best = 0.0;
    for (const auto& r : metric_samples) s += r[f], best = std::max(best, r[f]);
    const double mu = s / m;
    for (const auto& r : metric_samples) s2 += (r[f] - mu) * (r[f] - mu);
    mean[f] = mu, sd[f] = m > 1 ? std::sqrt(s2 / (m - 1)) : 0.0, mx[f] = best;
    // 95 % band of the mean: Student's t with M - 1 degrees of freedom (M = 8: 2.365, not 1.96).
    const double half = m > 1 ? student_t_975(static_cast<int>(m) - 1) * sd[f] / std::sqrt(m) : 0.0;
    lo[f] = mu - half, hi[f] = mu + half;
  }
  h5::write_doubles(g.id(), StatisticsLayout::kFrameTime, frame_times, nf, 1, "s");
  h5::write_doubles(g.id(), StatisticsLayout::kVolumeMetricMean, mean, nf, 1, "Pa");
  h5::write_doubles(g.id(), StatisticsLayout::kVolumeMetricStd, sd, nf, 1, "Pa");
  h5::write_doubles(g.id(), StatisticsLayout::kVolumeMetricMax, mx, nf, 1, "Pa");
  h5::write_doubles(g.id(), StatisticsLayout::kVolumeMetricCi95Low, lo, nf, 1, "Pa");
  h5::write_doubles(g.id(), StatisticsLayout::kVolumeMetricCi95High, hi, nf, 1, "Pa");
  for (std::size_t f = 0; f < set_mean.size(); ++f) {
    h5::Handle fg = ensure_group(file_.id(), statistics_frame_group(static_cast<int>(f)));
    h5::set_attribute(fg.id(), FrameLayout::kTime, frame_times[f]);
    for (std::size_t k = 0; k < sets_.size(); ++k) {
      h5::Handle sg = h5::create_group(fg.id(), sets_[k].name);
      const std::size_t n = set_mean[f][k].size();
      h5::write_doubles(sg.id(), StatisticsLayout::kDevNormMean, set_mean[f][k], n, 1, "Pa");
      h5::write_doubles(sg.id(), StatisticsLayout::kDevNormStd, set_std[f][k], n, 1, "Pa");
      h5::write_doubles(sg.id(), StatisticsLayout::kDevNormMax, set_max[f][k], n, 1, "Pa");
    }
  }
  flush();
}

namespace {

// One <DataItem> of an HDF5 dataset.
std::string hdf_item(const std::string& dims, const std::string& path) {
  return "<DataItem Dimensions=\"" + dims + "\" NumberType=\"Float\" Precision=\"8\" Format=\"HDF\">" + path +
         "</DataItem>";
}

}  // namespace

void RunWriter::write_xdmf(const std::string& xdmf_path) const {
  // Written beside and renamed over the last one: a write the system refuses leaves that one.
  const std::string tmp = xdmf_path + ".tmp";
  {
    std::ofstream x(tmp);
    if (!x) throw_output_error(tmp, errno);
    write_xdmf_text(x);
    x.flush();
    if (!x) {
      const int err = errno;
      x.close();
      std::remove(tmp.c_str());
      throw_output_error(tmp, err);
    }
    x.close();
    if (x.fail()) {
      const int err = errno;
      std::remove(tmp.c_str());
      throw_output_error(tmp, err);
    }
  }
  if (std::rename(tmp.c_str(), xdmf_path.c_str()) != 0) {
    const int err = errno;
    std::remove(tmp.c_str());
    throw_output_error(xdmf_path, err);
  }
}

void RunWriter::write_xdmf_text(std::ostream& x) const {
  const std::string h5 = std::filesystem::path(h5_path_).filename().string();
  x << std::setprecision(17);
  x << "<?xml version=\"1.0\" ?>\n<Xdmf Version=\"3.0\">\n<Domain>\n";
  const auto attribute = [&](const std::string& name, const char* type, const std::string& item) {
    x << "  <Attribute Name=\"" << name << "\" AttributeType=\"" << type << "\" Center=\"Node\">" << item
      << "</Attribute>\n";
  };
  const auto open_grid = [&](const std::string& name, double time) {
    x << " <Grid Name=\"" << name << "\" GridType=\"Uniform\">\n  <Time Value=\"" << time << "\"/>\n";
  };
  if (write_particles_) {
    x << "<Grid Name=\"particles\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
    for (const FrameInfo& f : frames0_) {
      const std::string fp = h5 + ":" + particles_path(0, f.frame) + "/";
      const std::string n = std::to_string(f.n_particles);
      open_grid("particles_" + std::to_string(f.frame), f.time);
      x << "  <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"" << n << "\"/>\n"
        << "  <Geometry GeometryType=\"XYZ\">" << hdf_item(n + " 3", fp + ParticleColumns::kPosition) << "</Geometry>\n";
      attribute("radius", "Scalar", hdf_item(n, fp + ParticleColumns::kRadius));
      attribute("velocity", "Vector", hdf_item(n + " 3", fp + ParticleColumns::kVelocity));
      attribute("angular_velocity", "Vector", hdf_item(n + " 3", fp + ParticleColumns::kAngularVelocity));
      x << " </Grid>\n";
    }
    x << "</Grid>\n";
  }
  // The contact loads of each frame that has any (an empty grid confuses readers).
  x << "<Grid Name=\"contact_loads\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
  for (const FrameInfo& f : frames0_) {
    if (f.n_loads == 0) continue;
    const std::string cp = h5 + ":/" + frame_group(f.frame) + "/" + ContactLoadColumns::kGroup + "/";
    const std::string n = std::to_string(f.n_loads);
    open_grid("contact_loads_" + std::to_string(f.frame), f.time);
    x << "  <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"" << n << "\"/>\n"
      << "  <Geometry GeometryType=\"XYZ\">" << hdf_item(n + " 3", cp + ContactLoadColumns::kDisplayPosition) << "</Geometry>\n";
    attribute("force", "Vector", hdf_item(n + " 3", cp + ContactLoadColumns::kDisplayForce));
    attribute("contact_radius", "Scalar", hdf_item(n, cp + ContactLoadColumns::kContactRadius));
    x << " </Grid>\n";
  }
  x << "</Grid>\n";
  for (const EvaluationSet& s : sets_) {
    const std::size_t m = s.points.size();
    const std::string ms = std::to_string(m);
    x << "<Grid Name=\"" << s.name << "\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
    for (const FrameInfo& f : frames0_) {
      if (!f.stress) continue;
      const std::string sp = h5 + ":/" + set_stress_group(f.frame, s.name) + "/";
      open_grid(s.name + "_" + std::to_string(f.frame), f.time);
      if (s.kind == SetKind::Plane) {
        x << "  <Topology TopologyType=\"3DSMesh\" Dimensions=\"1 " << s.ny << " " << s.nx << "\"/>\n";
      } else if (s.kind == SetKind::Line) {
        x << "  <Topology TopologyType=\"Polyline\" NumberOfElements=\"1\" NodesPerElement=\"" << m << "\">"
          << "<DataItem Dimensions=\"1 " << m << "\" NumberType=\"Int\" Format=\"XML\">";
        for (std::size_t k = 0; k < m; ++k) x << (k ? " " : "") << k;
        x << "</DataItem></Topology>\n";
      } else {
        x << "  <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"" << m << "\"/>\n";
      }
      x << "  <Geometry GeometryType=\"XYZ\">" << hdf_item(ms + " 3", h5 + ":" + set_display_points_path(s.name))
        << "</Geometry>\n";
      attribute("dev_norm", "Scalar", hdf_item(ms, sp + SetLayout::kDevNorm));
      attribute("von_mises", "Scalar", hdf_item(ms, sp + SetLayout::kVonMises));
      // Substrate frame (z = depth), in the order xx, yy, zz, xy, yz, zx: VTK's symmetric-tensor
      // order, so ParaView names the components XX, YY, ZZ, XY, YZ, XZ.
      attribute("stress", "Tensor6", hdf_item(ms + " 6", sp + SetLayout::kTensor));
      x << " </Grid>\n";
    }
    x << "</Grid>\n";
  }
  x << "</Domain>\n</Xdmf>\n";
}

}  // namespace depostress
