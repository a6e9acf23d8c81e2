// stress(): contact loads and points from numpy arrays to the stress tensors, through the code
// path of `depostress stress --loads L.csv --points P.csv` (core/cli/main.cpp, cmd_stress): the
// same checks, the same substrate model (substrate/substrate_model.h), the same non-finite check.
// The substrate is read in ONE place, substrate_params() below: a path is a TOML file with a
// [substrate] table (`--substrate-file`), a dict is rendered as such a table's text; both go
// through the scene's own reader (scene/scene_parser.h), so keys, defaults and messages are the
// scene's.
#include "arrays.h"
#include "bindings.h"
#include "errors.h"

#include "pipeline/frame_stress.h"
#include "scene/scene_parser.h"
#include "substrate/patch_kernels.h"
#include "substrate/substrate_model.h"
#include "substrate/superposition.h"

#include <pybind11/stl.h>
#include <toml++/toml.h>

#include <cmath>
#include <cstdint>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <variant>

namespace py = pybind11;

namespace depostress::python {

namespace {

std::string number(double v) {
  std::ostringstream o;
  o << v;
  return o.str();
}

[[noreturn]] void bad_value(const std::string& what) { throw py::value_error(what); }

std::string choice(const std::string& arg, const std::string& value, const std::vector<std::string>& options) {
  for (const auto& o : options)
    if (o == value) return value;
  std::string list;
  for (const auto& o : options) list += (list.empty() ? "'" : " or '") + o + "'";
  bad_value(arg + ": '" + value + "' (expected " + list + ")");
}

std::string type_name(py::handle v) { return py::str(py::type::of(v).attr("__name__")); }

// ---- The substrate dict as the text of a [substrate] table -------------------------------------

// A Python value as a TOML value: bool, integer, float, string, array (of values or of tables)
// or table; `where` names it in the caller's terms (substrate['layers'][0]['youngs']).
using TomlValue = std::variant<bool, int64_t, double, std::string, toml::array, toml::table>;

TomlValue toml_value(py::handle v, const std::string& where);

toml::table toml_table(py::handle mapping, const std::string& where) {
  toml::table t;
  for (py::handle item : mapping.attr("items")()) {
    const py::tuple kv = py::reinterpret_borrow<py::tuple>(item);
    if (!py::isinstance<py::str>(kv[0]))
      bad_value(where + ": a key of type " + type_name(kv[0]) + " (expected the scene's key names, strings)");
    const std::string key = py::str(kv[0]);
    std::visit([&](auto&& x) { t.insert_or_assign(key, std::move(x)); }, toml_value(kv[1], where + "['" + key + "']"));
  }
  return t;
}

TomlValue toml_value(py::handle v, const std::string& where) {
  const py::object mapping = py::module_::import("collections.abc").attr("Mapping");
  const py::object numpy_scalar = py::module_::import("numpy").attr("generic");
  if (py::isinstance(v, numpy_scalar)) return toml_value(v.attr("item")(), where);  // numpy.float64(0.3), ...
  if (PyBool_Check(v.ptr())) return v.cast<bool>();
  if (PyLong_Check(v.ptr())) {
    int overflow = 0;
    const long long i = PyLong_AsLongLongAndOverflow(v.ptr(), &overflow);
    if (overflow != 0) bad_value(where + ": " + std::string(py::str(v)) + " (expected a number that fits in 64 bits)");
    return static_cast<int64_t>(i);
  }
  if (PyFloat_Check(v.ptr())) return v.cast<double>();
  if (py::isinstance<py::str>(v)) return v.cast<std::string>();
  if (py::isinstance(v, mapping)) return toml_table(v, where);
  if (py::isinstance<py::list>(v) || py::isinstance<py::tuple>(v)) {
    toml::array a;
    std::size_t k = 0;
    for (py::handle e : v)
      std::visit([&](auto&& x) { a.push_back(std::move(x)); }, toml_value(e, where + "[" + std::to_string(k++) + "]"));
    return a;
  }
  bad_value(where + ": a " + type_name(v) + " (expected a number, a string, a bool, or for 'layers' a list of dicts)");
}

// The dict's [substrate] table as TOML text (toml++ writes every float so that it reads back
// bit for bit; a list of dicts becomes [[substrate.layers]] tables).
std::string substrate_toml(const py::dict& d) {
  toml::table root;
  root.insert("substrate", toml_table(d, "substrate"));
  std::ostringstream o;
  o << root << "\n";
  return o.str();
}

// The rendered text's line numbers mean nothing to the caller, who wrote a dict: the problems
// are reported at line 0 ("no line"), with the key path the scene's reader names.
InputError without_lines(const InputError& e) {
  const std::string prefix = "error: <substrate>:";
  std::vector<std::string> lines = e.lines().empty() ? std::vector<std::string>{e.what()} : e.lines();
  for (std::string& l : lines) {
    if (l.compare(0, prefix.size(), prefix) != 0) continue;
    const std::size_t end = l.find_first_not_of("0123456789", prefix.size());
    if (end != std::string::npos && end > prefix.size() && l[end] == ':') l.replace(prefix.size(), end - prefix.size(), "0");
  }
  return InputError(lines);
}

// `substrate` (a str: the path of a TOML file with a [substrate] table; a dict: that table's
// keys) as the scene's SubstrateParams. Bad keys or values raise depostress.SceneError, as
// load_scene does; a dict's entries of a type TOML has no value for raise ValueError.
SubstrateParams substrate_params(const py::object& substrate) {
  if (py::isinstance<py::str>(substrate)) {
    const std::string path = substrate.cast<std::string>();
    return translating_input_errors("SceneError", [&] { return load_substrate_file(path); });
  }
  const std::string text = substrate_toml(substrate.cast<py::dict>());
  return translating_input_errors("SceneError", [&] {
    try {
      return parse_substrate(text, "<substrate>");
    } catch (const InputError& e) {
      throw without_lines(e);
    }
  });
}

using Array = py::array_t<double, py::array::c_style>;

py::array_t<double> stress(const Array& loads_in, const Array& points_in, const py::object& substrate,
                           const std::string& kernel_in, const std::string& profile_in,
                           const std::string& components_in, double tolerance) {
  const std::string kernel = choice("kernel", kernel_in, {"point", "patch"});
  const std::string profile = choice("profile", profile_in, {"uniform", "hertz"});
  const std::string components = choice("components", components_in, {"all", "normal"});
  if (loads_in.ndim() != 2 || (loads_in.shape(1) != 5 && loads_in.shape(1) != 6))
    bad_value("loads: an array of " + std::to_string(loads_in.ndim()) + " dimensions" +
              (loads_in.ndim() == 2 ? " with " + std::to_string(loads_in.shape(1)) + " columns" : std::string()) +
              " (expected shape (m, 5): x, y, fx, fy, fz, or (m, 6) with the contact radius a)");
  if (points_in.ndim() != 2 || points_in.shape(1) != 3)
    bad_value("points: an array of " + std::to_string(points_in.ndim()) + " dimensions" +
              (points_in.ndim() == 2 ? " with " + std::to_string(points_in.shape(1)) + " columns" : std::string()) +
              " (expected shape (n, 3): x, y, depth)");
  // cmd_stress's checks, in its order, with the arguments' names: the substrate first.
  const SubstrateParams sub = substrate_params(substrate);
  if (!(tolerance >= 1e-14 && tolerance <= 1e-1))
    bad_value("tolerance: " + number(tolerance) + " (expected 1e-14 <= tolerance <= 0.1)");
  const bool has_radius = loads_in.shape(1) == 6;
  if (kernel == "patch" && !has_radius)
    bad_value("loads: shape (" + std::to_string(loads_in.shape(0)) + ", 5) has no contact radius (expected shape "
              "(m, 6) with column 5 the contact radius a for kernel='patch')");

  auto l = loads_in.unchecked<2>();
  ContactLoads loads;
  for (py::ssize_t i = 0; i < l.shape(0); ++i) {
    for (py::ssize_t j = 0; j < l.shape(1); ++j)
      if (!std::isfinite(l(i, j)))
        bad_value("loads[" + std::to_string(i) + ", " + std::to_string(j) + "]: " + number(l(i, j)) +
                  " (expected a finite number)");
    if (kernel == "patch" && l(i, 5) < 0)
      bad_value("loads[" + std::to_string(i) + ", 5]: contact radius " + number(l(i, 5)) + " (expected a >= 0)");
    ContactLoad c;
    c.position = Vec2(l(i, 0), l(i, 1));
    c.force = Vec3(l(i, 2), l(i, 3), l(i, 4));
    if (kernel == "patch") c.contact_radius = l(i, 5);  // the point kernel: point loads
    loads.push_back(c);
  }
  // The substrate model: the one of the CLI's `stress` and of a run's lines and probes.
  SubstrateOptions options;
  options.stack = stack_of(sub);
  if (kernel == "patch") {
    PatchKernelOptions patch;
    patch.profile = profile == "hertz" ? PatchProfile::Hertz : PatchProfile::Uniform;
    patch.tolerance = tolerance;
    options.patch = patch;
  }
  options.normal_only = components == "normal";
  std::unique_ptr<SubstrateModel> model;
  try {
    model = std::make_unique<SubstrateModel>(options, std::vector<EvaluationSet>{}, std::nullopt);
  } catch (const std::invalid_argument& e) {
    bad_value(std::string("substrate: ") + e.what());
  }
  auto p = points_in.unchecked<2>();
  std::vector<Vec3> points;
  const bool surface_ok = kernel == "patch" && components == "normal";
  for (py::ssize_t i = 0; i < p.shape(0); ++i) {
    for (py::ssize_t j = 0; j < 3; ++j)
      if (!std::isfinite(p(i, j)))
        bad_value("points[" + std::to_string(i) + ", " + std::to_string(j) + "]: " + number(p(i, j)) +
                  " (expected a finite number)");
    const Vec3 q(p(i, 0), p(i, 1), p(i, 2));
    if (q.z() < 0.0 || (q.z() == 0.0 && !surface_ok))
      bad_value("points[" + std::to_string(i) + ", 2]: depth " + number(q.z()) + " must be > 0 (the point field is "
                "singular at the surface; depth 0 needs kernel='patch', components='normal')");
    try {
      model->check_point(q);
    } catch (const std::invalid_argument& e) {
      bad_value("points[" + std::to_string(i) + ", 2]: " + e.what() + " (substrate model '" + sub.model + "')");
    }
    points.push_back(q);
  }
  if (!options.normal_only) {
    try {
      model->check_loads(loads);
    } catch (const std::invalid_argument& e) {
      bad_value(std::string("loads: ") + e.what() + " (components='normal')");
    }
  }

  std::vector<Stress> out;
  {
    py::gil_scoped_release nogil;  // the model is this call's own: other threads may run meanwhile
    out = model->at_points(loads, points);
  }
  const auto derived = derive_fields(out);
  for (double v : derived.dev_norm)
    if (!std::isfinite(v)) throw NumericalError("stress: a non-finite stress was computed");
  const auto n = static_cast<py::ssize_t>(out.size());
  std::vector<double> flat(reinterpret_cast<const double*>(out.data()),
                           reinterpret_cast<const double*>(out.data()) + 6 * out.size());
  return to_numpy(std::move(flat), {n, 6});
}

// ||s'|| and von Mises of (n, 6) tensors (substrate/superposition.h, derive_fields).
py::tuple derived(const Array& tensor) {
  if (tensor.ndim() != 2 || tensor.shape(1) != 6)
    bad_value("stress: an array of " + std::to_string(tensor.ndim()) + " dimensions" +
              (tensor.ndim() == 2 ? " with " + std::to_string(tensor.shape(1)) + " columns" : std::string()) +
              " (expected shape (n, 6): xx, yy, zz, xy, yz, zx)");
  auto t = tensor.unchecked<2>();
  std::vector<Stress> s(static_cast<std::size_t>(t.shape(0)));
  for (py::ssize_t i = 0; i < t.shape(0); ++i) s[i] = {t(i, 0), t(i, 1), t(i, 2), t(i, 3), t(i, 4), t(i, 5)};
  DerivedFields d = derive_fields(s);
  const auto n = static_cast<py::ssize_t>(s.size());
  return py::make_tuple(to_numpy(std::move(d.dev_norm), {n}), to_numpy(std::move(d.von_mises), {n}));
}

}  // namespace

void register_stress(py::module_& m) {
  m.def("stress", &stress, py::arg("loads"), py::arg("points"), py::arg("substrate"), py::arg("kernel"),
        py::arg("profile"), py::arg("components"), py::arg("tolerance"));
  m.def("derived", &derived, py::arg("stress"));
}

}  // namespace depostress::python
