// run(): the pipeline of `depostress run` (pipeline/run.h's run_scene) on a thread of its own,
// while the calling thread waits with the GIL released, looks for Ctrl-C (PyErr_CheckSignals)
// every 50 ms and calls the progress callback. Ctrl-C is answered as the CLI answers SIGINT
// (common/interrupt.h): the stop flag the step loop reads is set, the run closes its output with
// every completed frame and the time series, then KeyboardInterrupt is raised.
#include "bindings.h"
#include "errors.h"
#include "hdf5_lock.h"

#include "common/interrupt.h"
#include "pipeline/run.h"

#include <omp.h>
#include <pybind11/stl.h>

#include <chrono>
#include <condition_variable>
#include <csignal>
#include <exception>
#include <memory>
#include <optional>
#include <thread>

namespace py = pybind11;

namespace depostress::python {

namespace {

using Clock = std::chrono::steady_clock;
constexpr auto kSignalPoll = std::chrono::milliseconds(50);
constexpr double kProgressInterval = 0.25;  // [s] of wall time between progress calls

// One run at a time per process: the stop flag of the step loop is process-wide.
std::mutex& run_mutex() {
  static std::mutex m;
  return m;
}

struct RunThreadState {
  std::mutex mutex;
  std::condition_variable done_cv;
  bool done = false;
  std::exception_ptr error;
  RunSummary summary;
};

py::dict summary_dict(const RunSummary& s) {
  py::dict d;
  d["h5_path"] = s.h5_path, d["xdmf_path"] = s.xdmf_path, d["realizations"] = s.realizations;
  d["stress"] = s.stress, d["n_particles"] = s.n_particles, d["n_settled"] = s.n_settled;
  d["n_substrate_contacts"] = s.n_substrate_contacts;
  py::dict peaks;
  for (const auto& [name, v] : s.peak_dev_norm) peaks[py::str(name)] = v;
  d["peak_dev_norm"] = peaks, d["peak_volume_metric"] = s.peak_volume_metric;
  d["wall_seconds"] = s.wall_seconds, d["dem_seconds"] = s.dem_seconds, d["stress_seconds"] = s.stress_seconds;
  d["output_seconds"] = s.output_seconds, d["stress_wait_seconds"] = s.stress_wait_seconds;
  d["stress_on_worker"] = s.stress_on_worker, d["steps"] = s.steps, d["evaluations"] = s.evaluations;
  d["restarts"] = s.restarts, d["neighbor_builds"] = s.neighbor_builds, d["final_time"] = s.final_time;
  d["max_contact_radius"] = s.max_contact_radius;
  py::list validity;
  for (const SetValidity& v : s.validity) {
    py::dict e;
    e["name"] = v.name, e["depth"] = v.depth, e["point_kernel_error"] = v.point_kernel_error;
    e["halfspace_error"] = v.halfspace_error;
    validity.append(e);
  }
  d["validity"] = validity;
  return d;
}

py::dict run(const SceneHandle& handle, const std::string& output_dir, std::optional<int> threads, bool overwrite,
             bool stress, const py::object& progress) {
  if (threads && *threads < 1) throw py::value_error("threads: " + std::to_string(*threads) + " (expected >= 1 or None)");
  if (inside_run()) throw std::runtime_error("depostress.run: called from a run's progress callback (one run at a time)");
  std::unique_lock<std::mutex> one_run(run_mutex(), std::defer_lock);
  {
    py::gil_scoped_release nogil;
    one_run.lock();
  }
  stop_signal().store(0);
  RunOptions options{output_dir, /*quiet=*/true, stress, overwrite};
  auto state = std::make_shared<RunThreadState>();
  const Scene scene = handle.scene;
  std::thread worker([state, scene, options, threads] {
    if (threads) omp_set_num_threads(*threads);  // this thread's parallel regions, as --threads
    try {
      std::lock_guard<std::mutex> hdf5(hdf5_mutex());
      state->summary = run_scene(scene, options);
    } catch (...) {
      state->error = std::current_exception();
    }
    {
      std::lock_guard<std::mutex> lock(state->mutex);
      state->done = true;
    }
    state->done_cv.notify_all();
  });

  // Whatever leaves this function early (an exception of pybind11 itself, say) stops the run and
  // waits for it: a running std::thread must never be destroyed.
  struct StopAndJoin {
    std::thread& worker;
    ~StopAndJoin() {
      inside_run() = false;
      if (!worker.joinable()) return;
      stop_signal().store(SIGINT);
      py::gil_scoped_release nogil;
      worker.join();
    }
  } stop_and_join{worker};

  std::optional<py::error_already_set> python_error;  // Ctrl-C, or what the progress callback raised
  const auto t0 = Clock::now();
  double last_progress = 0.0;
  inside_run() = true;
  for (;;) {
    bool done = false;
    {
      py::gil_scoped_release nogil;
      std::unique_lock<std::mutex> lock(state->mutex);
      done = state->done_cv.wait_for(lock, kSignalPoll, [&] { return state->done; });
    }
    if (done) break;
    if (python_error) continue;  // stopping: wait for the run to close its output
    const double elapsed = std::chrono::duration<double>(Clock::now() - t0).count();
    try {
      if (PyErr_CheckSignals() != 0) throw py::error_already_set();
      if (!progress.is_none() && elapsed - last_progress >= kProgressInterval) {
        last_progress = elapsed;
        py::dict info;
        info["elapsed"] = elapsed;
        progress(info);
      }
    } catch (py::error_already_set& e) {
      python_error.emplace(std::move(e));
      stop_signal().store(SIGINT);  // the step loop stops between two steps, as on SIGINT
    }
  }
  inside_run() = false;
  {
    py::gil_scoped_release nogil;
    worker.join();
  }
  stop_signal().store(0);
  if (python_error) {
    // The run was stopped for it: Ctrl-C is reported with the run's own words (time, frames kept).
    if (python_error->matches(PyExc_KeyboardInterrupt) && state->error) {
      try {
        std::rethrow_exception(state->error);
      } catch (const Interrupted& e) {
        PyErr_SetString(PyExc_KeyboardInterrupt, e.what());
        throw py::error_already_set();
      } catch (...) {
      }
    }
    throw std::move(*python_error);
  }
  if (state->error) std::rethrow_exception(state->error);
  return summary_dict(state->summary);
}

}  // namespace

void register_run(py::module_& m) {
  m.def("run", &run, py::arg("scene"), py::arg("output"), py::arg("threads"), py::arg("overwrite"), py::arg("stress"),
        py::arg("progress"));
}

}  // namespace depostress::python
