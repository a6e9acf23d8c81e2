// libhdf5 (Debian's OpenMPI flavour) is not built thread-safe: one thread at a time may call it.
// A run's thread holds this lock for the whole run (its writer is then the only HDF5 user), and
// every read of a run file takes it, the GIL released while waiting, so no two threads of the
// interpreter are ever inside libhdf5 at once.
#pragma once

#include <pybind11/pybind11.h>

#include <mutex>
#include <stdexcept>

namespace depostress::python {

inline std::mutex& hdf5_mutex() {
  static std::mutex m;
  return m;
}

// True on the thread that called run() while the run goes (its progress callback runs there):
// a read from there would only wait for the run's end, with Ctrl-C unanswered meanwhile.
inline bool& inside_run() {
  thread_local bool inside = false;
  return inside;
}

// Holds hdf5_mutex(); constructed with the GIL held.
class Hdf5Lock {
 public:
  enum class Mode { Read, Close };  // Close: never refuses (a destructor), waits if it must
  explicit Hdf5Lock(Mode mode = Mode::Read) : lock_(hdf5_mutex(), std::try_to_lock) {
    if (lock_.owns_lock()) return;
    if (mode == Mode::Read && inside_run())
      throw std::runtime_error("depostress: a run file cannot be read while a run is going (from its progress "
                               "callback): libhdf5 is busy with the run and not thread-safe");
    pybind11::gil_scoped_release nogil;
    lock_.lock();
  }

 private:
  std::unique_lock<std::mutex> lock_;
};

}  // namespace depostress::python
