// DEM micro-benchmarks on a realistic state: the paper scene (2000 particles) advanced to
// t = 1.2 s, when the stream is landing and the pile is densest. Each force-model variant
// evaluates the same state, so the ratios show what a switched-off law saves.
//   depostress_bench_dem [--benchmark_filter=...]
#include "dynamics/force_model.h"
#include "dynamics/simulation.h"
#include "scene/scene_parser.h"
#include "substrate/fft_plane.h"
#include "substrate/superposition.h"

#include <benchmark/benchmark.h>
#include <omp.h>

#include <map>
#include <memory>

namespace ds = depostress;

namespace {

const std::string kScene = DEPOSTRESS_SOURCE_DIR "/paper_figures/scenes/zohdi2016.toml";

struct Snapshot {
  std::unique_ptr<ds::Scene> scene;
  std::unique_ptr<ds::Simulation> sim;
};

const Snapshot& landing_state() {
  static Snapshot snap = [] {
    Snapshot s;
    s.scene = std::make_unique<ds::Scene>(ds::load_scene(kScene));
    s.sim = std::make_unique<ds::Simulation>(*s.scene, 1);
    while (s.sim->time() < 1.2) s.sim->advance(1.2);
    return s;
  }();
  return snap;
}

const std::map<std::string, std::vector<std::string>>& variants() {
  static const std::map<std::string, std::vector<std::string>> v{
      {"paper_all_laws", {}},
      {"no_bonding", {"contact.bonding.enabled=false"}},
      {"no_friction_no_bonding", {"contact.bonding.enabled=false", "contact.friction.enabled=false"}},
      {"normal_only", {"contact.bonding.enabled=false", "contact.friction.enabled=false", "contact.c_cd=0.0", "damping.c_e=0.0"}},
      {"paper_plus_em", {"sources[0].charge=1e-6", "fields.electric=[0.0, 0.0, 1.0e3]", "fields.magnetic=[0.0, 0.1, 0.0]",
                         "fields.near_field.enabled=true", "fields.near_field.alpha2=1e-6", "fields.near_field.cutoff=0.12"}},
  };
  return v;
}

void BM_ForceEvaluation(benchmark::State& state, const std::string& variant) {
  const Snapshot& snap = landing_state();
  const ds::Scene scene = ds::load_scene(kScene, variants().at(variant));
  const ds::ForceModel model(scene);
  ds::ParticleSet p = snap.sim->particles();
  model.initialize_particles(p, 0);
  ds::NeighborList nl;
  nl.build(p.position, p.radius, scene.neighbors.skin, model.pair_cutoff(), 0.0);
  ds::ContactHistory history;
  ds::ContactWorkspace work;
  ds::ForceLoads buf;
  model.resize_after_rebuild(nl, p.size(), history, work, buf);
  const ds::StateRef s{p.position, p.velocity, p.angular_velocity};
  for (auto _ : state) {
    model.evaluate(p, s, nl, ds::WallState{}, 2.5e-4, history, work, buf);
    benchmark::DoNotOptimize(buf.force.data());
  }
  state.counters["evals/s"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["pairs"] = static_cast<double>(nl.n_pairs());
  state.counters["contacts"] = buf.n_pair_contacts;
  state.counters["wall"] = buf.n_wall_contacts;
  state.SetLabel(model.describe());
}

// One accepted phi-scheme step of the landing state (a copy of the snapshot per batch): the
// counters give the fixed-point iterations per step and the time of one iteration (predictor
// update + one force evaluation + the convergence check).
void BM_PhiStep(benchmark::State& state) {
  const Snapshot& snap = landing_state();
  ds::Simulation sim = *snap.sim;
  long long iterations = 0, steps = 0;
  for (auto _ : state) {
    const ds::StepResult r = sim.advance(1e9);
    iterations += r.iterations, ++steps;
  }
  state.counters["iterations/step"] = static_cast<double>(iterations) / static_cast<double>(std::max(1LL, steps));
  state.counters["us/iteration"] = benchmark::Counter(static_cast<double>(iterations), benchmark::Counter::kIsRate |
                                                                                           benchmark::Counter::kInvert);
}

void BM_NeighborRebuild(benchmark::State& state) {
  const Snapshot& snap = landing_state();
  const auto& p = snap.sim->particles();
  ds::NeighborList nl;
  for (auto _ : state) nl.build(p.position, p.radius, snap.scene->neighbors.skin, 0.0, 0.0);
  state.counters["pairs"] = static_cast<double>(nl.n_pairs());
}

void BM_DirectKernel(benchmark::State& state) {
  // Point-kernel evaluations per second: 1000 loads on a 64x64 plane.
  ds::ContactLoads loads(1000);
  for (std::size_t k = 0; k < loads.size(); ++k)
    loads[k].position = ds::Vec2(std::sin(1.3 * k), std::cos(0.7 * k)), loads[k].force = ds::Vec3(0.1, -0.2, 10.0);
  std::vector<ds::Vec3> pts;
  for (int j = 0; j < 64; ++j)
    for (int i = 0; i < 64; ++i) pts.emplace_back(-1.5 + 3.0 * i / 63, -1.5 + 3.0 * j / 63, 0.05);
  for (auto _ : state) benchmark::DoNotOptimize(ds::superpose_point_loads(loads, pts, 0.3).data());
  state.counters["kernels/s"] =
      benchmark::Counter(static_cast<double>(state.iterations()) * loads.size() * pts.size(), benchmark::Counter::kIsRate);
}

ds::ContactLoads stream_loads(int n) {
  // Loads scattered like a landed stream: a disc of radius 1.2 m, random forces ~10 N.
  ds::ContactLoads loads(n);
  for (int k = 0; k < n; ++k) {
    const double r = 1.2 * std::sqrt((k + 0.5) / n), th = 2.399963 * k;  // golden-angle spiral
    loads[k].position = ds::Vec2(r * std::cos(th), r * std::sin(th));
    loads[k].force = ds::Vec3(0.3 * std::sin(7.0 * k), 0.3 * std::cos(5.0 * k), 10.0 + 3.0 * std::sin(3.0 * k));
  }
  return loads;
}

// FFT plane of n x n nodes over [-1.5, 1.5]^2 at `depth`, 2000 loads (plans made outside the loop).
void BM_FftPlane(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const double depth = state.range(1) / 1000.0;
  const double h = 3.0 / (n - 1);
  ds::FftPlane plane(ds::PlaneGrid{-1.5, -1.5, h, h, n, n, depth}, 0.3);
  const auto loads = stream_loads(2000);
  for (auto _ : state) benchmark::DoNotOptimize(plane.evaluate(loads).data());
  state.counters["MB"] = plane.memory_bytes() / 1e6;
  state.counters["h_over_depth"] = h / depth;
}

// The direct sum on the same plane and loads, for the speed-up ratio.
void BM_DirectPlane(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const double depth = state.range(1) / 1000.0;
  std::vector<ds::Vec3> pts;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) pts.emplace_back(-1.5 + 3.0 * i / (n - 1), -1.5 + 3.0 * j / (n - 1), depth);
  const auto loads = stream_loads(2000);
  for (auto _ : state) benchmark::DoNotOptimize(ds::superpose_point_loads(loads, pts, 0.3).data());
}

const bool registered = [] {
  for (const auto& [name, sets] : variants())
    benchmark::RegisterBenchmark(("ForceEvaluation/" + name).c_str(), BM_ForceEvaluation, name)->Unit(benchmark::kMicrosecond);
  benchmark::RegisterBenchmark("NeighborRebuild", BM_NeighborRebuild)->Unit(benchmark::kMicrosecond);
  benchmark::RegisterBenchmark("PhiStep/landing", BM_PhiStep)->Unit(benchmark::kMicrosecond);
  benchmark::RegisterBenchmark("DirectKernel/1000loads_64x64", BM_DirectKernel)->Unit(benchmark::kMillisecond);
  // Args: nodes per side, depth in mm (50 = one particle radius, the paper's top map; 500 = bottom).
  benchmark::RegisterBenchmark("FftPlane/2000loads", BM_FftPlane)
      ->Args({256, 50})->Args({256, 500})->Args({1024, 50})->Args({1024, 500})->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("DirectPlane/2000loads", BM_DirectPlane)->Args({256, 50})->Iterations(1)->Unit(benchmark::kMillisecond);
  return true;
}();

}  // namespace

BENCHMARK_MAIN();
