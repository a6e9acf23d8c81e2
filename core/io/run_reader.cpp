#include "io/run_reader.h"

#include "io/run_layout.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>

namespace depostress {

namespace {

// A run.h5 is input: whatever it holds is checked before it is read, and every defect is an
// InputError naming the file and the object ("error: FILE:0: object: what is wrong").
[[noreturn]] void bad(const std::string& file, const std::string& object, const std::string& what) {
  throw InputError("error: " + file + ":0: " + object + ": " + what);
}

// HDF5 failures the checks below do not foresee (a damaged object header, say) are still bad
// input, not internal errors.
template <class F>
auto guarded(const std::string& file, F&& read) -> decltype(read()) {
  try {
    return read();
  } catch (const InputError&) {
    throw;
  } catch (const std::runtime_error& e) {
    bad(file, "(input)", std::string("not a readable depostress run file (") + e.what() + ")");
  }
}

std::vector<std::string> child_names(const std::string& file, hid_t group, const std::string& where) {
  hsize_t n = 0;
  if (H5Gget_num_objs(group, &n) < 0) bad(file, where, "cannot list the group");
  std::vector<std::string> names;
  for (hsize_t k = 0; k < n; ++k) {
    char name[256];
    if (H5Gget_objname_by_idx(group, k, name, sizeof name) < 0) bad(file, where, "cannot list the group");
    names.emplace_back(name);
  }
  return names;
}

bool is_dataset(hid_t root, const std::string& path) {
  h5::Handle o(H5Oopen(root, path.c_str(), H5P_DEFAULT), H5Oclose);
  return o && H5Iget_type(o.id()) == H5I_DATASET;
}

// The number of values of dataset `path` after checking that it is there, holds `cls` values in
// at most two dimensions (what h5::read_doubles / read_int64 can take), and that every value is
// stored: an unfiltered dataset with less storage than its shape would be read as fill values.
hsize_t dataset_values(const std::string& file, hid_t root, const std::string& path, H5T_class_t cls,
                       const std::string& expected) {
  if (!h5::exists(root, path)) bad(file, path, "missing (expected " + expected + ")");
  if (!is_dataset(root, path)) bad(file, path, "not a dataset (expected " + expected + ")");
  h5::Handle d(H5Dopen2(root, path.c_str(), H5P_DEFAULT), H5Dclose);
  if (!d) bad(file, path, "cannot open the dataset");
  h5::Handle type(H5Dget_type(d.id()), H5Tclose), space(H5Dget_space(d.id()), H5Sclose);
  if (!type || !space || H5Tget_class(type.id()) != cls) bad(file, path, "holds values of another type (expected " + expected + ")");
  const int rank = H5Sget_simple_extent_ndims(space.id());
  if (rank < 0 || rank > 2) bad(file, path, "has " + std::to_string(rank) + " dimensions (expected at most 2)");
  const hssize_t n = H5Sget_simple_extent_npoints(space.id());
  if (n < 0) bad(file, path, "has no readable shape");
  h5::Handle plist(H5Dget_create_plist(d.id()), H5Pclose);
  const std::size_t size = H5Tget_size(type.id());
  if (n > 0 && plist && H5Pget_nfilters(plist.id()) == 0 &&
      (size == 0 || H5Dget_storage_size(d.id()) / size < static_cast<hsize_t>(n)))
    bad(file, path, "holds fewer values than its shape says (a truncated or damaged file)");
  return static_cast<hsize_t>(n);
}

void require_count(const std::string& file, const std::string& path, hsize_t n, hsize_t expected, const std::string& per) {
  if (n != expected)
    bad(file, path, "holds " + std::to_string(n) + " values (expected " + std::to_string(expected) + " for " + per + ")");
}

// One fixed-length string (a scalar dataset or attribute of HDF5 class string): what
// h5::read_string / read_attribute_string read into a buffer of the type's size.
void require_text(const std::string& file, const std::string& what, hid_t type, hid_t space, const std::string& expected) {
  if (type < 0 || space < 0 || H5Tget_class(type) != H5T_STRING || H5Tis_variable_str(type) != 0 ||
      H5Sget_simple_extent_npoints(space) != 1)
    bad(file, what, "not a text dataset (expected " + expected + ")");
}

// Attribute `name` of `object` (written `where`) is one number (`number`) or one string.
void require_attribute(const std::string& file, hid_t object, const std::string& where, const std::string& name, bool number,
                       const std::string& expected) {
  if (H5Aexists(object, name.c_str()) <= 0) bad(file, where, name + ": missing attribute (expected " + expected + ")");
  h5::Handle a(H5Aopen(object, name.c_str(), H5P_DEFAULT), H5Aclose);
  if (!a) bad(file, where, name + ": cannot open the attribute");
  h5::Handle type(H5Aget_type(a.id()), H5Tclose), space(H5Aget_space(a.id()), H5Sclose);
  if (!number) return require_text(file, where + ": " + name, type.id(), space.id(), expected);
  const H5T_class_t cls = type ? H5Tget_class(type.id()) : H5T_NO_CLASS;
  if ((cls != H5T_FLOAT && cls != H5T_INTEGER) || !space || H5Sget_simple_extent_npoints(space.id()) != 1)
    bad(file, where, name + ": not a single number (expected " + expected + ")");
}

// A count stored as a double (run_writer.cpp writes nx, ny so): a whole number an int holds; the
// cast of anything else is undefined (found by fuzz_run_reader: nx = 4.6e18).
int count_attribute(const std::string& file, hid_t object, const std::string& where, const std::string& name) {
  const double v = h5::read_attribute_double(object, name);
  if (!(v >= 0.0 && v <= 2147483647.0) || v != std::floor(v))
    bad(file, where, name + ": not a count (expected a whole number >= 0)");
  return static_cast<int>(v);
}

// Frame names are frame_group's: the number in six digits (more past 999999).
int frame_number(const std::string& file, const std::string& name) {
  const bool digits = !name.empty() && name.size() <= 9 && std::all_of(name.begin(), name.end(), [](char c) { return c >= '0' && c <= '9'; });
  if (!digits || frame_group(std::atoi(name.c_str())) != std::string(RunLayout::kFrames) + "/" + name)
    bad(file, std::string(RunLayout::kFrames) + "/" + name,
        "not a frame number (expected the frame's number in six digits, e.g. frames/000042)");
  return std::atoi(name.c_str());
}

}  // namespace

RunReader::RunReader(const std::string& path) : path_(path), file_(h5::open_file(path)) {
  guarded(path_, [&] {
    if (!h5::exists(file_.id(), RunLayout::kScene) || !h5::exists(file_.id(), RunLayout::kFrames))
      throw InputError("error: " + path + ":0: (input): not a depostress run file (no /scene or /frames)");
    return 0;
  });
}

std::string RunReader::scene_text() const {
  return guarded(path_, [&] {
    if (!is_dataset(file_.id(), RunLayout::kScene))
      bad(path_, RunLayout::kScene, "not a text dataset (expected the scene TOML as a string)");
    h5::Handle d(H5Dopen2(file_.id(), RunLayout::kScene, H5P_DEFAULT), H5Dclose);
    h5::Handle type(d ? H5Dget_type(d.id()) : -1, H5Tclose), space(d ? H5Dget_space(d.id()) : -1, H5Sclose);
    require_text(path_, RunLayout::kScene, type.id(), space.id(), "the scene TOML as a string");
    return h5::read_string(file_.id(), RunLayout::kScene);
  });
}

LoadModel RunReader::load_model(bool* stored) const {
  return guarded(path_, [&] {
    LoadModel m;
    const bool here = h5::exists(file_.id(), RunLayout::kLoadModel);
    if (stored) *stored = here;
    if (!here) return m;
    h5::Handle g = h5::open_group(file_.id(), RunLayout::kLoadModel);
    using L = LoadModelLayout;
    for (const char* name : {L::kKernel, L::kProfile, L::kComponents})
      require_attribute(path_, g.id(), RunLayout::kLoadModel, name, false, "a name");
    m.kernel = h5::read_attribute_string(g.id(), L::kKernel);
    m.profile = h5::read_attribute_string(g.id(), L::kProfile);
    m.components = h5::read_attribute_string(g.id(), L::kComponents);
    if (H5Aexists(g.id(), L::kSubstrate) > 0) {
      require_attribute(path_, g.id(), RunLayout::kLoadModel, L::kSubstrate, false, "a name");
      require_attribute(path_, g.id(), RunLayout::kLoadModel, L::kThickness, true, "the layer thickness in m");
      require_attribute(path_, g.id(), RunLayout::kLoadModel, L::kBase, false, "a name");
      m.substrate = h5::read_attribute_string(g.id(), L::kSubstrate);
      m.thickness = h5::read_attribute_double(g.id(), L::kThickness);
      m.base = h5::read_attribute_string(g.id(), L::kBase);
      if (H5Aexists(g.id(), L::kStack) > 0) {
        require_attribute(path_, g.id(), RunLayout::kLoadModel, L::kStack, false, "the layer stack in one line");
        m.stack = h5::read_attribute_string(g.id(), L::kStack);
      }
    }
    return m;
  });
}

// Every frame is checked here for what frame_time and contact_loads read, so that a damaged
// frame is refused before a command (stress --from, depostress-fem compare) creates its output.
std::vector<int> RunReader::frames() const {
  return guarded(path_, [&] {
    std::vector<int> out;
    h5::Handle g = h5::open_group(file_.id(), RunLayout::kFrames);
    for (const std::string& name : child_names(path_, g.id(), RunLayout::kFrames)) out.push_back(frame_number(path_, name));
    std::sort(out.begin(), out.end());
    for (int f : out) {
      (void)frame_time(f);
      (void)contact_load_count(f);
    }
    return out;
  });
}

double RunReader::frame_time(int frame) const {
  return guarded(path_, [&] {
    h5::Handle g = h5::open_group(file_.id(), frame_group(frame));
    require_attribute(path_, g.id(), frame_group(frame), FrameLayout::kTime, true, "the frame's time in s");
    return h5::read_attribute_double(g.id(), FrameLayout::kTime);
  });
}

std::size_t RunReader::contact_load_count(int frame) const {
  using C = ContactLoadColumns;
  const std::string g = frame_group(frame) + "/" + C::kGroup + "/";
  const hsize_t n = dataset_values(path_, file_.id(), g + C::kParticleId, H5T_INTEGER, "the loaded particles' ids");
  const std::string per = std::to_string(n) + " loads";
  const auto column = [&](const char* name, const char* expected, hsize_t count) {
    require_count(path_, g + name, dataset_values(path_, file_.id(), g + name, H5T_FLOAT, expected), count, per);
  };
  column(C::kPosition, "x, y per load", 2 * n);
  column(C::kForce, "fx, fy, fz per load", 3 * n);
  column(C::kContactRadius, "a per load", n);
  return n;
}

ContactLoads RunReader::contact_loads(int frame) const {
  return guarded(path_, [&] {
    const std::string g = frame_group(frame) + "/" + ContactLoadColumns::kGroup + "/";
    if (!h5::exists(file_.id(), frame_group(frame)))
      throw InputError("error: " + path_ + ":0: --frames: no frame " + std::to_string(frame) + " in the run");
    (void)contact_load_count(frame);
    ContactLoadColumns c;
    c.particle_id = h5::read_int64(file_.id(), g + ContactLoadColumns::kParticleId);
    c.position = h5::read_doubles(file_.id(), g + ContactLoadColumns::kPosition);
    c.force = h5::read_doubles(file_.id(), g + ContactLoadColumns::kForce);
    c.contact_radius = h5::read_doubles(file_.id(), g + ContactLoadColumns::kContactRadius);
    return c.loads();
  });
}

std::vector<StoredSet> RunReader::sets() const {
  return guarded(path_, [&] {
    std::vector<StoredSet> out;
    h5::Handle g = h5::open_group(file_.id(), RunLayout::kSets);
    for (const std::string& name : child_names(path_, g.id(), RunLayout::kSets)) {
      StoredSet s;
      s.name = name;
      const std::string where = set_group(name);
      h5::Handle sg = h5::open_group(g.id(), s.name);
      require_attribute(path_, sg.id(), where, SetLayout::kKind, false, "plane, line or probes");
      require_attribute(path_, sg.id(), where, SetLayout::kNx, true, "the points along x");
      require_attribute(path_, sg.id(), where, SetLayout::kNy, true, "the points along y");
      s.kind = h5::read_attribute_string(sg.id(), SetLayout::kKind);
      s.nx = count_attribute(path_, sg.id(), where, SetLayout::kNx);
      s.ny = count_attribute(path_, sg.id(), where, SetLayout::kNy);
      const std::string points = where + "/" + SetLayout::kPoints;
      const hsize_t n = dataset_values(path_, file_.id(), points, H5T_FLOAT, "x, y, depth per point");
      if (n % 3 != 0) bad(path_, points, "holds " + std::to_string(n) + " values (expected 3 per point)");
      const auto p = h5::read_doubles(sg.id(), SetLayout::kPoints);
      for (std::size_t i = 0; i + 2 < p.size(); i += 3) s.points.emplace_back(p[i], p[i + 1], p[i + 2]);
      out.push_back(std::move(s));
    }
    return out;
  });
}

bool RunReader::has_stress(int frame, const std::string& set) const {
  return guarded(path_, [&] { return h5::exists(file_.id(), set_stress_group(frame, set) + "/" + SetLayout::kTensor); });
}

std::vector<Stress> RunReader::stress(int frame, const std::string& set) const {
  return guarded(path_, [&] {
    const std::string path = set_stress_group(frame, set) + "/" + SetLayout::kTensor;
    const hsize_t n = dataset_values(path_, file_.id(), path, H5T_FLOAT, "6 stress components per point");
    if (n % 6 != 0) bad(path_, path, "holds " + std::to_string(n) + " values (expected 6 per point)");
    const auto t = h5::read_doubles(file_.id(), path);
    std::vector<Stress> out(t.size() / 6);
    for (std::size_t i = 0; i < out.size(); ++i)
      out[i] = {t[6 * i], t[6 * i + 1], t[6 * i + 2], t[6 * i + 3], t[6 * i + 4], t[6 * i + 5]};
    return out;
  });
}

}  // namespace depostress
