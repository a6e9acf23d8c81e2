// The parts of the extension depostress._core, each registered by its own file.
#pragma once

#include "scene/scene.h"

#include <pybind11/pybind11.h>

#include <string>
#include <vector>

namespace depostress::python {

// A validated scene with what it was made from: run() takes it, validate() re-checks it and
// with_overrides() derives another from the same text.
struct SceneHandle {
  Scene scene;
  std::string text;                    // the scene file's content as read
  std::vector<std::string> overrides;  // "section.key=value", as the CLI's --set
};

void register_scene(pybind11::module_& m);
void register_run(pybind11::module_& m);
void register_run_file(pybind11::module_& m);
void register_stress(pybind11::module_& m);

}  // namespace depostress::python
