// depostress._core: the C++ side of `import depostress` (python/depostress/ wraps it).
#include "bindings.h"
#include "errors.h"

#ifndef DEPOSTRESS_VERSION
#define DEPOSTRESS_VERSION "unknown"
#endif

PYBIND11_MODULE(_core, m) {
  m.doc() = "The C++ side of the depostress package (use `import depostress`).";
  m.attr("__version__") = DEPOSTRESS_VERSION;
  depostress::python::register_error_translator();
  depostress::python::register_scene(m);
  depostress::python::register_run(m);
  depostress::python::register_run_file(m);
  depostress::python::register_stress(m);
}
