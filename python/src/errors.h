// How the core's errors reach Python: InputError as depostress.InputError (or the subclass a
// binding names: SceneError for scenes, RunFileError for run files), NumericalError as
// depostress.NumericalError, Interrupted as KeyboardInterrupt. The classes live in
// depostress/_errors.py, which parses "error: FILE:LINE: key: what" into fields.
#pragma once

#include "common/types.h"

#include <pybind11/pybind11.h>

#include <string>

namespace depostress::python {

// Sets the Python error `cls` (a class of depostress._errors) with `message` and throws
// pybind11::error_already_set, which pybind11 hands to Python as it is.
[[noreturn]] void raise_error(const char* cls, const std::string& message);

// Calls f(); an InputError becomes the Python error `cls` (the others go to the translator).
template <class F>
auto translating_input_errors(const char* cls, F&& f) -> decltype(f()) {
  try {
    return f();
  } catch (const InputError& e) {
    raise_error(cls, e.what());
  }
}

void register_error_translator();

}  // namespace depostress::python
