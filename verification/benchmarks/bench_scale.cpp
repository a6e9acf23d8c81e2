// Per-core O(N) of the DEM (issue 23): the paper scene's stream widened to N particles at the
// same density, advanced to t_begin (the stream landing), then timed over [t_begin, t_end]: ns
// per particle-step by the process's CPU clock (what the machine's other load moves least) and
// by the wall clock. Particle placement and the stream's first fall are outside the window.
//   depostress_bench_scale N [threads] [t_begin t_end] [fused | plain]
// Under `valgrind --tool=callgrind --instr-atstart=no --cache-sim=yes` only the window is
// instrumented: its instruction and cache-miss counts are the bytes a particle-step moves.
// Prints one markdown row; `verification/benchmarks/bench_scale.sh` runs the table.
#include "dynamics/force_model.h"
#include "dynamics/simulation.h"
#include "scene/scene_parser.h"

#include <omp.h>
#include <valgrind/callgrind.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <string>

namespace ds = depostress;

namespace {

double cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return t.tv_sec + 1e-9 * t.tv_nsec;
}

long peak_rss_kb() {
  std::ifstream f("/proc/self/status");
  std::string key;
  long value = 0;
  while (f >> key) {
    if (key == "VmHWM:") {
      f >> value;
      return value;
    }
    std::getline(f, key);
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s N [threads] [t_begin t_end] [fused|plain]\n", argv[0]);
    return 2;
  }
  const long n = std::stol(argv[1]);
  const int threads = argc > 2 ? std::stoi(argv[2]) : 1;
  const double t_begin = argc > 4 ? std::stod(argv[3]) : 0.3, t_end = argc > 4 ? std::stod(argv[4]) : 0.6;
  if (argc > 5) ds::fused_sweep() = std::string(argv[5]) != "plain";
  omp_set_num_threads(threads);
  const double radius = 0.45 * std::sqrt(static_cast<double>(n) / 2000.0);
  const ds::Scene scene = ds::load_scene(DEPOSTRESS_SOURCE_DIR "/paper_figures/scenes/zohdi2016.toml",
                                         {"sources[0].count=" + std::to_string(n),
                                          "sources[0].cylinder_radius=" + std::to_string(radius),
                                          "sources[0].max_attempts=" + std::to_string(500 * n)});
  ds::Simulation sim(scene, 1);
  while (sim.time() < t_begin) sim.advance(t_begin);
  const std::int64_t steps0 = sim.steps(), builds0 = sim.neighbor_builds();
  const double cpu0 = cpu_seconds();
  const auto wall0 = std::chrono::steady_clock::now();
  CALLGRIND_START_INSTRUMENTATION;
  while (sim.time() < t_end) sim.advance(t_end);
  CALLGRIND_STOP_INSTRUMENTATION;
  const double cpu = cpu_seconds() - cpu0;
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  const double particle_steps = static_cast<double>(n) * static_cast<double>(sim.steps() - steps0);
  std::printf("| %ld | %d | %.3f-%.3f s | %s%s | %lld | %lld | %.1f | %.1f | %.0f | %.0f |\n", n, threads, t_begin, t_end,
              argc > 5 ? argv[5] : "fused", "", static_cast<long long>(sim.steps() - steps0),
              static_cast<long long>(sim.neighbor_builds() - builds0), 1e9 * cpu / particle_steps,
              1e9 * wall / particle_steps, peak_rss_kb() / 1024.0, peak_rss_kb() * 1024.0 / static_cast<double>(n));
  return 0;
}
