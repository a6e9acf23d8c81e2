// Scenes: read and validated by the core's parser (scene/scene_parser.h), overrides applied by
// the same machinery as the CLI's --set, errors raised as depostress.SceneError.
#include "bindings.h"
#include "errors.h"

#include "scene/scene_parser.h"

#include <pybind11/stl.h>

#include <fstream>
#include <sstream>

namespace py = pybind11;

namespace depostress::python {

namespace {

SceneHandle load(const std::string& path, const std::vector<std::string>& overrides) {
  return translating_input_errors("SceneError", [&] {
    SceneHandle h;
    h.scene = load_scene(path, overrides);  // every check and message of the CLI's run / validate
    std::ifstream in(path, std::ios::binary);
    std::stringstream buf;
    buf << in.rdbuf();
    h.text = buf.str();
    h.overrides = overrides;
    return h;
  });
}

SceneHandle reparse(const SceneHandle& base, const std::vector<std::string>& more) {
  return translating_input_errors("SceneError", [&] {
    SceneHandle h;
    h.overrides = base.overrides;
    h.overrides.insert(h.overrides.end(), more.begin(), more.end());
    h.scene = parse_scene(base.text, base.scene.file, h.overrides);
    h.text = base.text;
    return h;
  });
}

// What `depostress validate` prints for a good scene (core/cli/main.cpp, cmd_validate).
std::string validate(const SceneHandle& h) {
  const Scene scene = reparse(h, {}).scene;
  int n = 0;
  for (const auto& s : scene.sources) n += s.type == SourceType::RsaCylinder ? s.count : 0;
  std::ostringstream o;
  o << scene.file << ": ok (" << scene.sources.size() << " source(s), " << n << " RSA particles, "
    << scene.output.planes.size() + scene.output.lines.size() + scene.output.probes.size() << " evaluation set(s), "
    << scene.realizations.count << " realization(s))";
  return o.str();
}

// The stress model's [substrate] keys, in the form the scene's reader takes back (a dict that
// depostress.stress accepts as `substrate`): with model "layered" no youngs / poisson (the
// layers' own), base_youngs / base_poisson only over a half-space base, and no interface on a
// last layer that sits on a rigid base.
py::dict substrate_of(const Scene& scene) {
  const SubstrateParams& s = scene.substrate;
  py::dict d;
  d["model"] = s.model;
  if (s.model != "layered") {
    d["poisson"] = s.poisson;
    d["youngs"] = s.youngs;
    d["thickness"] = s.thickness;
    d["base"] = s.base;
    return d;
  }
  d["thickness"] = s.thickness;
  d["base"] = s.base;
  if (s.base == "halfspace") d["base_youngs"] = s.base_youngs, d["base_poisson"] = s.base_poisson;
  py::list layers;
  for (std::size_t k = 0; k < s.layers.size(); ++k) {
    const SubstrateLayerParams& l = s.layers[k];
    py::dict ld;
    ld["thickness"] = l.thickness;
    ld["youngs"] = l.youngs;
    ld["poisson"] = l.poisson;
    if (k + 1 < s.layers.size() || s.base == "halfspace") ld["interface"] = l.frictionless ? "frictionless" : "bonded";
    layers.append(ld);
  }
  d["layers"] = layers;
  return d;
}

std::vector<std::string> set_names(const Scene& s) {
  std::vector<std::string> names;
  for (const auto& p : s.output.planes) names.push_back(p.name);
  for (const auto& l : s.output.lines) names.push_back(l.name);
  for (const auto& p : s.output.probes) names.push_back(p.name);
  return names;
}

}  // namespace

void register_scene(py::module_& m) {
  py::class_<SceneHandle>(m, "Scene", "A validated scene (use depostress.load_scene).")
      .def_property_readonly("file", [](const SceneHandle& h) { return h.scene.file; })
      .def_property_readonly("text", [](const SceneHandle& h) { return h.text; })
      .def_property_readonly("overrides", [](const SceneHandle& h) { return h.overrides; })
      .def_property_readonly("resolved_toml", [](const SceneHandle& h) { return h.scene.resolved_toml; })
      .def_property_readonly("duration", [](const SceneHandle& h) { return h.scene.simulation.duration; })
      .def_property_readonly("frame_interval", [](const SceneHandle& h) { return h.scene.output.frame_interval; })
      .def_property_readonly("realizations", [](const SceneHandle& h) { return h.scene.realizations.count; })
      .def_property_readonly("set_names", [](const SceneHandle& h) { return set_names(h.scene); })
      .def_property_readonly("substrate", [](const SceneHandle& h) { return substrate_of(h.scene); })
      .def_property_readonly("kernel",
                             [](const SceneHandle& h) { return h.scene.output.kernel == KernelKind::Patch ? "patch" : "point"; })
      .def("validate", &validate)
      .def("with_overrides", &reparse);
  m.def("load_scene", &load, py::arg("path"), py::arg("overrides"));
}

}  // namespace depostress::python
