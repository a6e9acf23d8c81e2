#include "errors.h"

#include "common/types.h"

namespace py = pybind11;

namespace depostress::python {

namespace {

void set_error(const char* cls, const std::string& message) {
  py::object type = py::module_::import("depostress._errors").attr(cls);
  py::object value = type(message);
  PyErr_SetObject(type.ptr(), value.ptr());
}

}  // namespace

void raise_error(const char* cls, const std::string& message) {
  set_error(cls, message);
  throw py::error_already_set();
}


void register_error_translator() {
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const InputError& e) {
      set_error("InputError", e.what());
    } catch (const NumericalError& e) {
      set_error("NumericalError", e.what());
    } catch (const Interrupted& e) {
      PyErr_SetString(PyExc_KeyboardInterrupt, e.what());
    }
  });
}

}  // namespace depostress::python
