// What `run` will hold in memory, estimated from the scene before anything is allocated, so a
// scene that cannot fit is refused at once (exit 2) instead of being killed by the system hours
// later. Each part counts the arrays the code keeps (sizes from the data structures named in the
// .cpp); the run's summary prints the estimate beside the measured peak (VmHWM), and
// tests/integration/test_faults.cpp holds them within 30 % of each other.
#pragma once

#include "scene/scene.h"

#include <cstdint>
#include <string>

namespace depostress {

struct MemoryEstimate {
  std::uintmax_t baseline = 0;    // [bytes] the process before the run (libraries, the scene)
  std::uintmax_t particles = 0;   // state, integrator iterates, forces, per-particle list data
  std::uintmax_t neighbors = 0;   // pair lists, bond flags, per-pair forces (a settled pile's pairs)
  std::uintmax_t maps = 0;        // evaluation sets: FFT kernels and buffers, results
  std::uintmax_t volume = 0;      // the volume grid of the metric (24)
  std::uintmax_t in_flight = 0;   // frames queued for the stress worker (copies of particles, loads, results)
  std::uintmax_t history = 0;     // per-frame ||s'|| kept for the statistics, the step series, HDF5 caches
  std::uintmax_t total() const { return baseline + particles + neighbors + maps + volume + in_flight + history; }
  std::string breakdown() const;  // "particles 1.2 MB, neighbour lists ..."
};

// `worker`: the stress is evaluated on a second thread (frames in flight); `stress`: not --no-stress.
MemoryEstimate estimate_memory(const Scene& scene, bool stress, bool worker);

// MemAvailable of /proc/meminfo [bytes]; 0 when the system does not say.
std::uintmax_t available_memory();
// This process's resident set now (VmRSS) and its peak so far (VmHWM) [bytes]; 0 when unknown.
std::uintmax_t resident_memory();
std::uintmax_t peak_resident_memory();

// Throws InputError naming the scene file when the estimate exceeds the available memory.
void refuse_if_it_cannot_fit(const Scene& scene, const MemoryEstimate& e);

std::string format_bytes(std::uintmax_t bytes);  // "12.3 MB", "4.56 GB"

}  // namespace depostress
