// A run.h5 opened read-only: the frames, loads, sets and stresses through the core's RunReader
// (io/run_reader.h, which checks what it reads), the particles, series and statistics by the
// layout of io/run_layout.h and README "Output: run.h5", each dataset checked before it is
// read. Arrays take the buffers HDF5 read into (no further copy). Defects raise RunFileError.
#include "arrays.h"
#include "bindings.h"
#include "errors.h"
#include "hdf5_lock.h"

#include "io/run_layout.h"
#include "io/run_reader.h"
#include "pipeline/evaluation_sets.h"
#include "scene/scene_parser.h"

#include <pybind11/stl.h>

#include <algorithm>
#include <memory>
#include <optional>

namespace py = pybind11;

namespace depostress::python {

namespace {

class RunFile {
 public:
  explicit RunFile(const std::string& path) {
    Hdf5Lock lock;
    translating_input_errors("RunFileError", [&] {
      reader_ = std::make_unique<RunReader>(path);
      file_ = h5::open_file(path);
      frames_ = reader_->frames();
      return 0;
    });
  }
  ~RunFile() {
    if (!reader_ && !file_) return;
    Hdf5Lock lock(Hdf5Lock::Mode::Close);
    reader_.reset(), file_.reset();
  }
  RunFile(const RunFile&) = delete;
  RunFile& operator=(const RunFile&) = delete;

  void close() {
    Hdf5Lock lock(Hdf5Lock::Mode::Close);
    reader_.reset(), file_.reset();
  }
  bool closed() const { return !reader_; }
  const std::vector<int>& frames() const { return frames_; }

  // f() under the HDF5 lock on an open file; an InputError (a defect of the file) as RunFileError.
  template <class F>
  auto read(F&& f) -> decltype(f()) {
    Hdf5Lock lock;
    if (!reader_) throw py::value_error("the run file is closed");
    return translating_input_errors("RunFileError", [&] {
      try {
        return f();
      } catch (const InputError&) {
        throw;
      } catch (const py::builtin_exception&) {  // IndexError and the like (runtime_errors too)
        throw;
      } catch (const std::runtime_error& e) {  // HDF5 failures the checks did not foresee
        throw InputError("error: " + reader_->path() + ":0: (input): not a readable depostress run file (" +
                         e.what() + ")");
      }
    });
  }

  [[noreturn]] void bad(const std::string& object, const std::string& what) const {
    throw InputError("error: " + reader_->path() + ":0: " + object + ": " + what);
  }

  void require_frame(int frame) const {
    if (std::find(frames_.begin(), frames_.end(), frame) == frames_.end())
      throw py::index_error("frame " + std::to_string(frame) + ": no such frame in " + reader_->path() + " (frames 0.." +
                            std::to_string(frames_.empty() ? -1 : frames_.back()) + ")");
  }

  bool has(const std::string& path) const { return h5::exists(file_.id(), path); }

  // One numeric dataset of at most two dimensions, as float64 (int64 for integer datasets
  // unless as_double), after checking that it is there and holds every value its shape says.
  py::array dataset(const std::string& path, bool as_double = false) const {
    if (!h5::exists(file_.id(), path)) bad(path, "missing");
    h5::Handle o(H5Oopen(file_.id(), path.c_str(), H5P_DEFAULT), H5Oclose);
    if (!o || H5Iget_type(o.id()) != H5I_DATASET) bad(path, "not a dataset");
    h5::Handle d(H5Dopen2(file_.id(), path.c_str(), H5P_DEFAULT), H5Dclose);
    h5::Handle type(H5Dget_type(d.id()), H5Tclose), space(H5Dget_space(d.id()), H5Sclose);
    if (!d || !type || !space) bad(path, "cannot open the dataset");
    const H5T_class_t cls = H5Tget_class(type.id());
    if (cls != H5T_FLOAT && cls != H5T_INTEGER) bad(path, "holds values of another type (expected numbers)");
    const int rank = H5Sget_simple_extent_ndims(space.id());
    if (rank < 1 || rank > 2) bad(path, "has " + std::to_string(rank) + " dimensions (expected 1 or 2)");
    hsize_t dims[2] = {0, 1};
    H5Sget_simple_extent_dims(space.id(), dims, nullptr);
    const std::size_t n = dims[0] * (rank == 2 ? dims[1] : 1);
    h5::Handle plist(H5Dget_create_plist(d.id()), H5Pclose);
    const std::size_t size = H5Tget_size(type.id());
    if (n > 0 && plist && H5Pget_nfilters(plist.id()) == 0 && (size == 0 || H5Dget_storage_size(d.id()) / size < n))
      bad(path, "holds fewer values than its shape says (a truncated or damaged file)");
    std::vector<py::ssize_t> shape{static_cast<py::ssize_t>(dims[0])};
    if (rank == 2) shape.push_back(static_cast<py::ssize_t>(dims[1]));
    if (cls == H5T_INTEGER && !as_double) {
      if (rank != 1) bad(path, "an integer dataset of 2 dimensions (expected 1)");
      return to_numpy(h5::read_int64(file_.id(), path), shape);
    }
    return to_numpy(h5::read_doubles(file_.id(), path), shape);
  }

  // Every dataset directly in group `path`, by name.
  py::dict group(const std::string& path) const {
    if (!h5::exists(file_.id(), path)) bad(path, "missing");
    h5::Handle g = h5::open_group(file_.id(), path);
    H5G_info_t info;
    if (H5Gget_info(g.id(), &info) < 0) bad(path, "cannot list the group");
    py::dict out;
    for (hsize_t k = 0; k < info.nlinks; ++k) {
      char name[256];
      if (H5Lget_name_by_idx(g.id(), ".", H5_INDEX_NAME, H5_ITER_INC, k, name, sizeof name, H5P_DEFAULT) < 0)
        bad(path, "cannot list the group");
      const std::string child = path + "/" + name;
      h5::Handle o(H5Oopen(file_.id(), child.c_str(), H5P_DEFAULT), H5Oclose);
      if (o && H5Iget_type(o.id()) == H5I_DATASET) out[py::str(name)] = dataset(child);
    }
    return out;
  }

  int realizations() const {
    if (!has(RunLayout::kRealizations)) return 1;
    h5::Handle g = h5::open_group(file_.id(), RunLayout::kRealizations);
    H5G_info_t info;
    if (H5Gget_info(g.id(), &info) < 0) bad(RunLayout::kRealizations, "cannot list the group");
    return 1 + static_cast<int>(info.nlinks);
  }

  void require_realization(int r) const {
    if (r < 0 || r >= realizations())
      throw py::index_error("realization " + std::to_string(r) + ": no such realization in " + reader_->path() +
                            " (0.." + std::to_string(realizations() - 1) + ")");
  }

  std::optional<double> attribute(const std::string& object, const std::string& name) const {
    h5::Handle o(H5Oopen(file_.id(), object.c_str(), H5P_DEFAULT), H5Oclose);
    if (!o || H5Aexists(o.id(), name.c_str()) <= 0) return std::nullopt;
    return h5::read_attribute_double(o.id(), name);
  }

  RunReader& reader() { return *reader_; }

 private:
  std::unique_ptr<RunReader> reader_;
  h5::Handle file_;
  std::vector<int> frames_;
};

py::dict loads_dict(ContactLoadColumns&& c) {
  const auto n = static_cast<py::ssize_t>(c.size());
  py::dict d;
  d["particle_id"] = to_numpy(std::move(c.particle_id), {n});
  d["position"] = to_numpy(std::move(c.position), {n, 2});
  d["force"] = to_numpy(std::move(c.force), {n, 3});
  d["contact_radius"] = to_numpy(std::move(c.contact_radius), {n});
  return d;
}

// The stored sets in the order of the run's scene (the file lists them by name); a stored scene
// that no longer parses (an older version's keys) keeps the file's order.
std::vector<StoredSet> sets_in_scene_order(RunReader& reader) {
  std::vector<StoredSet> sets = reader.sets();
  std::vector<std::string> order;
  try {
    for (const auto& e : build_evaluation_sets(parse_scene(reader.scene_text(), reader.path() + ":/scene").output))
      order.push_back(e.name);
  } catch (const InputError&) {
    return sets;
  }
  const auto rank = [&](const StoredSet& s) { return std::find(order.begin(), order.end(), s.name) - order.begin(); };
  std::stable_sort(sets.begin(), sets.end(), [&](const StoredSet& a, const StoredSet& b) { return rank(a) < rank(b); });
  return sets;
}

py::array_t<double> stress_array(std::vector<Stress>&& s) {
  const auto n = static_cast<py::ssize_t>(s.size());
  std::vector<double> flat(reinterpret_cast<const double*>(s.data()), reinterpret_cast<const double*>(s.data()) + 6 * s.size());
  return to_numpy(std::move(flat), {n, 6});
}

}  // namespace

void register_run_file(py::module_& m) {
  py::class_<RunFile>(m, "RunFile", "A run.h5 opened read-only (use depostress.open_run).")
      .def(py::init<const std::string&>(), py::arg("path"))
      .def("close", &RunFile::close)
      .def_property_readonly("closed", &RunFile::closed)
      .def("frames", &RunFile::frames)
      .def("path", [](RunFile& f) { return f.read([&] { return f.reader().path(); }); })
      .def("scene_text", [](RunFile& f) { return f.read([&] { return f.reader().scene_text(); }); })
      .def("load_model", [](RunFile& f) {
        return f.read([&] {
          bool stored = false;
          const LoadModel lm = f.reader().load_model(&stored);
          py::dict d;
          d["kernel"] = lm.kernel, d["profile"] = lm.profile, d["components"] = lm.components;
          d["substrate"] = lm.substrate, d["thickness"] = lm.thickness, d["base"] = lm.base, d["stored"] = stored;
          return d;
        });
      })
      .def("frame_times", [](RunFile& f) {
        return f.read([&] {
          std::vector<double> t;
          for (int k : f.frames()) t.push_back(f.reader().frame_time(k));
          return to_numpy(std::move(t), {static_cast<py::ssize_t>(f.frames().size())});
        });
      })
      .def("loads", [](RunFile& f, int frame) {
        return f.read([&] {
          f.require_frame(frame);
          return loads_dict(ContactLoadColumns::of(f.reader().contact_loads(frame)));
        });
      }, py::arg("frame"))
      .def("particles", [](RunFile& f, int frame, int realization) {
        return f.read([&] {
          f.require_realization(realization);
          if (realization == 0) f.require_frame(frame);
          const std::string g = particles_path(realization, frame);
          if (!f.has(frame_path(realization, frame))) f.bad(frame_path(realization, frame), "missing");
          if (!f.has(g)) f.bad(g, "missing (the run was made with output.particles = false)");
          return f.group(g);
        });
      }, py::arg("frame"), py::arg("realization") = 0)
      .def("sets", [](RunFile& f) {
        return f.read([&] {
          py::list out;
          for (StoredSet& s : sets_in_scene_order(f.reader())) {
            py::dict d;
            std::vector<double> p;
            for (const Vec3& v : s.points) p.insert(p.end(), {v.x(), v.y(), v.z()});
            d["name"] = s.name, d["kind"] = s.kind, d["nx"] = s.nx, d["ny"] = s.ny;
            d["points"] = to_numpy(std::move(p), {static_cast<py::ssize_t>(s.points.size()), 3});
            const std::string where = set_group(s.name);
            py::dict validity;
            if (auto e = f.attribute(where, SetLayout::kValidityPointKernelError)) validity["point_kernel_error"] = *e;
            if (auto e = f.attribute(where, SetLayout::kValidityHalfspaceError)) validity["halfspace_error"] = *e;
            d["validity"] = validity;
            out.append(d);
          }
          return out;
        });
      })
      .def("has_stress", [](RunFile& f, int frame, const std::string& set) {
        return f.read([&] { return f.reader().has_stress(frame, set); });
      })
      .def("stress", [](RunFile& f, int frame, const std::string& set) {
        return f.read([&] {
          f.require_frame(frame);
          return stress_array(f.reader().stress(frame, set));
        });
      }, py::arg("frame"), py::arg("set"))
      .def("set_field", [](RunFile& f, int frame, const std::string& set, const std::string& field) {
        return f.read([&] {
          f.require_frame(frame);
          return f.dataset(set_stress_group(frame, set) + "/" + field);
        });
      }, py::arg("frame"), py::arg("set"), py::arg("field"))
      .def("volume_metric", [](RunFile& f, int frame) {
        return f.read([&] {
          f.require_frame(frame);
          return f.attribute(stress_group(frame), SetLayout::kVolumeMetric);
        });
      }, py::arg("frame"))
      .def("realizations", [](RunFile& f) { return f.read([&] { return f.realizations(); }); })
      .def("timeseries", [](RunFile& f, int realization) {
        return f.read([&] {
          f.require_realization(realization);
          return f.group(timeseries_group(realization));
        });
      }, py::arg("realization") = 0)
      .def("has_statistics", [](RunFile& f) { return f.read([&] { return f.has(RunLayout::kStatistics); }); })
      .def("statistics", [](RunFile& f) { return f.read([&] { return f.group(RunLayout::kStatistics); }); })
      .def("set_statistics", [](RunFile& f, int frame, const std::string& set) {
        return f.read([&] {
          f.require_frame(frame);
          return f.group(statistics_set_group(frame, set));
        });
      }, py::arg("frame"), py::arg("set"));
}

}  // namespace depostress::python
