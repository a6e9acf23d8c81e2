#include "pipeline/memory_estimate.h"

#include "common/parallel.h"
#include "common/types.h"
#include "substrate/real_fft2d.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>

namespace depostress {

namespace {

// One FftPlane of nx x ny nodes: real and complex work arrays, 18 real kernel spectra, three load
// spectra and grids (fft_plane.cpp, FftPlane::Impl), plus the six real kernel grids it holds
// while it builds them; planned for normal loads: 6 spectra, one load spectrum and grid, no
// transient grids.
std::uintmax_t fft_plane_bytes(int nx, int ny, bool normal_only) {
  const std::uintmax_t px = RealFft2d::fast_size(2 * nx - 1), py = RealFft2d::fast_size(2 * ny - 1);
  const std::uintmax_t n_real = px * py, n_spec = (px / 2 + 1) * py;
  const std::uintmax_t forces = normal_only ? 1 : 3, transient = normal_only ? 0 : 6;
  return 8 * n_real + 16 * n_spec + forces * (6 * 8 * n_spec + 16 * n_spec + 8 * n_real) + transient * 8 * n_real;
}

// A set's results per frame: the tensor (6 doubles) and ||s'||, von Mises (SetStress).
constexpr std::uintmax_t kResultBytesPerPoint = 8 * 8;
// Per point beyond one frame's results: the point in the scene's, the writer's and the
// evaluator's copy of the set (3 x 24 B; the writer writes the tensor in place).
constexpr std::uintmax_t kPointBytes = 3 * 24;

std::uintmax_t status_field(const char* key) {
  std::ifstream in("/proc/self/status");
  std::string line;
  while (std::getline(in, line))
    if (line.rfind(key, 0) == 0) return std::strtoull(line.c_str() + std::string(key).size(), nullptr, 10) * 1024;
  return 0;
}

}  // namespace

std::string format_bytes(std::uintmax_t b) {
  char buf[32];
  if (b >= 1000000000ull) std::snprintf(buf, sizeof buf, "%.2f GB", b / 1e9);
  else std::snprintf(buf, sizeof buf, "%.1f MB", b / 1e6);
  return buf;
}

std::string MemoryEstimate::breakdown() const {
  std::ostringstream o;
  o << "particles " << format_bytes(particles) << ", neighbour lists " << format_bytes(neighbors) << ", maps "
    << format_bytes(maps) << ", volume grid " << format_bytes(volume) << ", frames in flight " << format_bytes(in_flight)
    << ", frame history " << format_bytes(history) << ", the process itself " << format_bytes(baseline);
  return o.str();
}

MemoryEstimate estimate_memory(const Scene& scene, bool stress, bool worker) {
  MemoryEstimate e;
  e.baseline = resident_memory();
  std::uintmax_t n = 0;
  for (const SourceParams& s : scene.sources) n += static_cast<std::uintmax_t>(std::max(s.count, 0));
  // Per particle (Simulation::memory_account lists the arrays; verification/benchmarks/RESULTS.md
  // "Memory per particle"): ParticleSet (3 vectors, 9 scalars, id, source: 156 B; 164 counted),
  // the phi integrator's Psi(t), M(t) and three iterates (120 B), the loads (force, moment: 48 B;
  // a wall candidate's loads and bond flags: 8 counted), and the one neighbour list's build
  // positions, wall gap, row start and the builder's cell arrays (84 B).
  e.particles = n * (164 + 120 + 56 + 84);
  // Pair candidates (centres closer than r_i + r_j + skin), each: the list's row, column and touch
  // distance (16 B), bond flags and proposals (8 B), the builder's pair buffers (5/4 x 8 B: 10).
  // The evaluation's entries (index, force, moment, flag: 56 B each): on one thread one per
  // touching pair (the rest of that scratch is never written, so not resident; 3 per particle in
  // a settled pile, none counted in the RSA packing), on threads one per candidate (each piece
  // writes its own part of the arrays). Candidates per particle: half the neighbours within
  // 2 r + skin: at the RSA packing the scene starts from, or, when the run lasts long enough for
  // the stream to land (its top falling from rest or its initial velocity under gravity; nozzles
  // always), in the settled pile of volume fraction ~0.6: 0.3 (2 + skin / r)^3.
  double pairs = 0.0, contacts = 0.0;
  const double skin = scene.neighbors.skin, g = -scene.simulation.gravity.z();
  for (const SourceParams& s : scene.sources) {
    const double r = s.radius.distribution == RadiusDistribution::Uniform ? 0.5 * (s.radius.min + s.radius.max) : s.radius.value;
    if (!(r > 0.0) || s.count <= 0) continue;
    const double reach = 2.0 * r + skin;
    double per = 0.3 * std::pow(reach / r, 3);
    bool settles = true;
    if (s.type == SourceType::RsaCylinder && s.z_max > s.z_min && s.cylinder_radius > 0.0) {
      const double density = s.count / (M_PI * s.cylinder_radius * s.cylinder_radius * (s.z_max - s.z_min));  // [1/m^3]
      const double packed = 0.5 * density * 4.0 / 3.0 * M_PI * reach * reach * reach;
      const double h = s.z_max - scene.substrate.surface_z, v0 = std::max(0.0, -s.velocity.z());
      const double t_land = g > 0.0 ? (std::sqrt(v0 * v0 + 2.0 * g * std::max(h, 0.0)) - v0) / g
                                    : (v0 > 0.0 ? std::max(h, 0.0) / v0 : INFINITY);
      settles = scene.simulation.duration >= t_land;
      per = settles ? std::max(per, packed) : packed;
    }
    pairs += s.count * per;
    contacts += settles ? 3.0 * s.count : 0.0;
  }
  // The contact passes run on threads from parallel_threshold() particles on (ForceModel).
  const bool dem_threads = omp_get_max_threads() >= 2 && n >= static_cast<std::uintmax_t>(parallel_threshold());
  e.neighbors = static_cast<std::uintmax_t>(pairs * (16 + 8 + 10) + (dem_threads ? pairs : contacts) * 56);
  const OutputParams& o = scene.output;
  std::uintmax_t points = 0;  // every set's points
  const bool normal_only = o.load_components == LoadComponents::Normal;
  if (stress) {
    for (const PlaneSet& p : o.planes) {
      const std::uintmax_t m = std::uintmax_t(p.nx) * p.ny;
      points += m;
      // Auto and fft build an FFT plane for a grid of >= 1024 nodes (StressEvaluator::auto_uses_fft).
      const bool fft = p.nx >= 4 && p.ny >= 4 && p.depth > 0.0 && o.plane_method != "direct" &&
                       (o.plane_method == "fft" || m >= 1024);
      e.maps += m * (kResultBytesPerPoint + kPointBytes) + (fft ? fft_plane_bytes(p.nx, p.ny, normal_only) : 0);
    }
    // The validity estimate at the end (pipeline/validity.cpp): per set in turn, a half-space FFT
    // plane of up to 64 x 64 nodes and the layer's correction plane, whose period reaches ~40
    // depths (3.6 MB at most in heaptrack on tests/golden/small.toml; 4 MB counted).
    if (!o.planes.empty() || !o.lines.empty() || !o.probes.empty()) e.maps += fft_plane_bytes(64, 64, normal_only) + 4000000;
    for (const LineSet& l : o.lines) points += std::uintmax_t(l.n), e.maps += std::uintmax_t(l.n) * (kResultBytesPerPoint + kPointBytes);
    for (const ProbeSet& p : o.probes)
      points += p.points.size(), e.maps += p.points.size() * (kResultBytesPerPoint + kPointBytes);
    if (o.volume.enabled) {
      const std::uintmax_t layer = std::uintmax_t(o.volume.nx) * o.volume.ny, cells = layer * o.volume.nz;
      // Only plane_method = "fft" puts the volume on FFT planes (SubstrateModel::evaluate_loads).
      const bool fft = o.volume.nx >= 4 && o.volume.ny >= 4 && o.plane_method == "fft";
      // One FFT plane per cell layer, or the direct sums' midpoints, stresses and energies.
      e.volume = fft ? std::uintmax_t(o.volume.nz) * fft_plane_bytes(o.volume.nx, o.volume.ny, normal_only) : cells * (24 + 48 + 8);
    }
  }
  // Up to 8 frames queued for the worker (RealizationObserver::kMaxInFlight), each a copy of the
  // particles (164 B each) and loads (a load per settled particle at most: 64 B) and its results.
  const double duration = scene.simulation.duration, interval = o.frame_interval;
  const std::uintmax_t frames = interval > 0.0 ? static_cast<std::uintmax_t>(duration / interval) + 2 : 2;
  if (worker && stress) e.in_flight = std::min<std::uintmax_t>(8, frames) * (n * (164 + 64) + points * kResultBytesPerPoint);
  const std::uintmax_t m = static_cast<std::uintmax_t>(std::max(scene.realizations.count, 1));
  // With M > 1, ||s'|| of every point and frame, kept for the statistics, and their running mean,
  // spread and maximum (RealizationObserver::dev_norm_frames: nothing with one realization); one
  // step-series row (72 B) per step of at least dt_lim; HDF5's chunk caches (4 MB) and what its
  // metadata cache and free lists keep of every group and dataset the run writes: ~6 kB each up
  // to ~30 MB (the paper scene without stresses or particle output, 8 objects a frame: peak RSS
  // 27.9 MB at 101 frames, 42.5 MB at 401, 52.0 MB at 2 001). A frame writes its group, its
  // loads' group and 6 datasets; with particles a group and 6 more; with stresses a group, and a
  // group and 3 datasets per set.
  const std::uintmax_t steps = scene.integrator.dt_lim > 0.0 ? static_cast<std::uintmax_t>(duration / scene.integrator.dt_lim) : 0;
  const std::uintmax_t sets = o.planes.size() + o.lines.size() + o.probes.size();
  const std::uintmax_t objects = frames * m * (8 + (o.particles ? 7 : 0) + (stress ? 1 + 4 * sets : 0));
  e.history = (m > 1 ? frames * points * 8 * 4 : 0) + steps * 72 * 2 + 4000000 + std::min<std::uintmax_t>(objects * 6000, 32000000);
  return e;
}

std::uintmax_t available_memory() {
  std::ifstream in("/proc/meminfo");
  std::string line;
  while (std::getline(in, line))
    if (line.rfind("MemAvailable:", 0) == 0) return std::strtoull(line.c_str() + 13, nullptr, 10) * 1024;
  return 0;
}

std::uintmax_t resident_memory() { return status_field("VmRSS:"); }
std::uintmax_t peak_resident_memory() { return status_field("VmHWM:"); }

void refuse_if_it_cannot_fit(const Scene& scene, const MemoryEstimate& e) {
  const std::uintmax_t available = available_memory();
  if (available == 0 || e.total() <= available) return;
  throw InputError("error: " + scene.file + ":0: (memory): the run needs about " + format_bytes(e.total()) + " (" +
                   e.breakdown() + ") and this machine has " + format_bytes(available) +
                   " available (MemAvailable, /proc/meminfo); make the maps or the volume grid coarser, the particles "
                   "fewer, or run where there is more memory");
}

}  // namespace depostress
