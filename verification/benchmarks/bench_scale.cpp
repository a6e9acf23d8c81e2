// Per-core O(N) of the DEM (issue 23): the paper scene's stream widened to N particles at the
// same density, advanced to t_begin (the stream landing), then timed over [t_begin, t_end]: ns
// per particle-step by the process's CPU clock (what the machine's other load moves least) and
// by the wall clock. Particle placement and the stream's first fall are outside the window.
//   depostress_bench_scale N [threads] [t_begin t_end] [fused | plain]
// Under `valgrind --tool=callgrind --instr-atstart=no --cache-sim=yes` only the window is
// instrumented: its instruction and cache-miss counts are the bytes a particle-step moves.
// With BENCH_WINDOW_MARKS set, the window's CLOCK_MONOTONIC bounds go to stderr, for
// `perf record -k CLOCK_MONOTONIC` then `perf report --time BEGIN,END` (the window's samples only).
// Prints one markdown row; `verification/benchmarks/bench_scale.sh` runs the table. Beside the
// times, the work a particle-step holds (what differs between a small and a large pile): force
// evaluations (fixed-point iterations) per step, pair candidates and touching pairs per particle
// (means over the window's steps), and the CPU time per candidate evaluated (candidates x
// evaluations, each step at the list it started with: the cost the memory traffic shows in).
// With BENCH_MEMORY set, the DEM's arrays after the window go to stderr, array by array in bytes
// per particle (length and capacity, Simulation::memory_account), beside the heap's totals
// (mallinfo2) and VmRSS / VmHWM: the accounting of RESULTS.md's "Memory per particle".
// stderr also gets a hash of the final state's bits (positions, velocities, angular velocities,
// forces, moments): two builds whose hashes agree ran bit-identical DEMs.
#include "dynamics/force_model.h"
#include "dynamics/simulation.h"
#include "scene/scene_parser.h"

#include <malloc.h>
#include <omp.h>
#include <valgrind/callgrind.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdint>
#include <cstdlib>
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

double monotonic_seconds() {
  timespec t{};
  clock_gettime(CLOCK_MONOTONIC, &t);
  return t.tv_sec + 1e-9 * t.tv_nsec;
}

long status_kb(const char* field) {
  std::ifstream f("/proc/self/status");
  std::string key;
  long value = 0;
  while (f >> key) {
    if (key == field) {
      f >> value;
      return value;
    }
    std::getline(f, key);
  }
  return 0;
}

long peak_rss_kb() { return status_kb("VmHWM:"); }

// FNV-1a over the bytes of the arrays.
std::uint64_t state_hash(const ds::Simulation& sim) {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  auto mix = [&](const std::vector<ds::Vec3>& a) {
    const auto* b = reinterpret_cast<const unsigned char*>(a.data());
    for (std::size_t i = 0; i < a.size() * sizeof(ds::Vec3); ++i) h = (h ^ b[i]) * 0x100000001b3ULL;
  };
  const ds::ParticleSet& p = sim.particles();
  mix(p.position), mix(p.velocity), mix(p.angular_velocity), mix(sim.forces().force), mix(sim.forces().moment);
  return h;
}

// The heap's totals and the resident set now and at its peak so far, bytes per particle.
void print_heap(const char* when, long n) {
  const double per = 1.0 / static_cast<double>(n);
  const struct mallinfo2 m = mallinfo2();
  std::fprintf(stderr, "%s: heap: brk arena %.1f, in use %.1f, free in the arena %.1f, mmapped %.1f; VmRSS %.1f, VmHWM %.1f\n",
               when, m.arena * per, m.uordblks * per, m.fordblks * per, m.hblkhd * per,
               status_kb("VmRSS:") * 1024.0 * per, peak_rss_kb() * 1024.0 * per);
}

// The accounting to stderr, bytes per particle: every array of 0.5 B or more per particle, then
// the sums, the heap's own totals and the resident set.
void print_memory(const ds::Simulation& sim, long n) {
  const ds::MemoryAccount a = sim.memory_account();
  const double per = 1.0 / static_cast<double>(n);
  std::fprintf(stderr, "memory at t = %.4f s, %ld particles, %zu pair candidates (B per particle: length, capacity)\n",
               sim.time(), n, sim.neighbors().n_pairs());
  for (const ds::ArrayBytes& b : a.arrays)
    if (b.reserved * per >= 0.5) std::fprintf(stderr, "  %-32s %8.1f %8.1f\n", b.name.c_str(), b.used * per, b.reserved * per);
  std::fprintf(stderr, "  %-32s %8.1f %8.1f\n", "all arrays", a.used() * per, a.reserved() * per);
  print_heap("  at the end", n);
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
  const bool memory = std::getenv("BENCH_MEMORY") != nullptr;
  ds::Simulation sim(scene, 1);
  if (memory) print_heap("after the placement", n);
  while (sim.time() < t_begin) sim.advance(t_begin);
  if (memory) print_heap("at t_begin", n);
  const std::int64_t steps0 = sim.steps(), builds0 = sim.neighbor_builds();
  const bool marks = std::getenv("BENCH_WINDOW_MARKS") != nullptr;
  const double mono0 = monotonic_seconds();
  const double cpu0 = cpu_seconds();
  const auto wall0 = std::chrono::steady_clock::now();
  const std::int64_t evals0 = sim.evaluations();
  double candidate_evals = 0.0, candidates = 0.0, pair_contacts = 0.0, wall_contacts = 0.0;
  CALLGRIND_START_INSTRUMENTATION;
  while (sim.time() < t_end) {
    const double listed = static_cast<double>(sim.neighbors().n_pairs());
    const std::int64_t e = sim.evaluations();
    sim.advance(t_end);
    candidate_evals += listed * static_cast<double>(sim.evaluations() - e);
    candidates += listed;
    pair_contacts += sim.forces().n_pair_contacts;
    wall_contacts += sim.forces().n_wall_contacts;
  }
  CALLGRIND_STOP_INSTRUMENTATION;
  const double cpu = cpu_seconds() - cpu0;
  if (marks) std::fprintf(stderr, "window %.6f,%.6f\n", mono0, monotonic_seconds());
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  const double particle_steps = static_cast<double>(n) * static_cast<double>(sim.steps() - steps0);
  const double steps = static_cast<double>(sim.steps() - steps0);
  double load1 = 0.0;
  std::ifstream("/proc/loadavg") >> load1;
  std::printf("| %ld | %d | %.3f-%.3f s | %s%s | %lld | %lld | %.1f | %.1f | %.0f | %.0f | %.2f | %.2f | %.2f | %.3f | %.2f | %.1f |\n",
              n, threads, t_begin, t_end, argc > 5 ? argv[5] : "fused", "", static_cast<long long>(steps),
              static_cast<long long>(sim.neighbor_builds() - builds0), 1e9 * cpu / particle_steps,
              1e9 * wall / particle_steps, peak_rss_kb() / 1024.0, peak_rss_kb() * 1024.0 / static_cast<double>(n),
              static_cast<double>(sim.evaluations() - evals0) / steps, candidates / steps / static_cast<double>(n),
              pair_contacts / steps / static_cast<double>(n), wall_contacts / steps / static_cast<double>(n),
              1e9 * cpu / candidate_evals, load1);
  std::fprintf(stderr, "state hash %016llx after %lld steps\n", static_cast<unsigned long long>(state_hash(sim)),
               static_cast<long long>(sim.steps()));
  if (memory) print_memory(sim, n);
  return 0;
}
