// Issue 22 speed targets, kernels: a 256^2 plane with 2000 loads on a three-layer stack over a
// half-space (the FftPlane carrying the stack's tabulated correction in its kernel) against the
// half-space FftPlane alone, and the cost per load and point of lines and probes by the tables.
// One thread; each time the minimum of 3 repetitions (the machine is shared). Prints markdown.
#include "substrate/fft_plane.h"
#include "substrate/layer_stack.h"
#include "substrate/point_kernels.h"
#include "substrate/stack_kernels.h"

#include "bench_timing.h"

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <functional>
#include <random>

namespace ds = depostress;

namespace {
double seconds(const std::function<void()>& f) { return ds::bench::min_seconds_of_3(f); }

// The coated paper scene's stack (paper_figures/scenes/zohdi2016_coated.toml), lengths scaled by s.
ds::LayerStack coating(double s) {
  ds::LayerStack st;
  st.layers = {{0.02 * s, 200e9, 0.25, ds::LayerInterface::Bonded},
               {0.01 * s, 60e9, 0.3, ds::LayerInterface::Bonded},
               {0.03 * s, 30e9, 0.3, ds::LayerInterface::Bonded}};
  st.base = ds::StackBase::HalfSpace;
  st.base_youngs = 20e9;
  st.base_poisson = 0.3;
  return st;
}
}  // namespace

int main() {
  omp_set_num_threads(1);
  const double h = 0.01;  // 256^2 nodes 1 cm apart; the stack 6 h .. 60 h thick
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(0.0, 255 * h), f(-1.0, 1.0);
  ds::ContactLoads loads(2000);
  for (auto& l : loads) l.position = ds::Vec2(u(rng), u(rng)), l.force = ds::Vec3(0.0, 0.0, 1.0 + 0.5 * f(rng));
  std::printf("| case (256^2 nodes, h = 1 cm, 2000 normal loads, 3 layers over a half-space, 1 thread) | setup [ms] | evaluate [ms] | evaluate / half-space |\n|---|---|---|---|\n");
  for (const double scale : {0.1, 1.0}) {
    const ds::LayerStack stack = coating(scale);
    for (const double depth : {0.02 * scale, 0.06 * scale, 0.5}) {
      const ds::PlaneGrid g{0, 0, h, h, 256, 256, depth};
      std::unique_ptr<ds::FftPlane> p;
      const double s_hs = seconds([&] { p = std::make_unique<ds::FftPlane>(g, stack.surface_poisson(), 10.0); });
      const double t_hs = seconds([&] { p->evaluate(loads); });
      ds::StackTables tables(stack, false);
      const double reach = 2.0 * 256 * h;
      double s_tab = seconds([&] { ds::StackTables fresh(stack, false); fresh.at(depth, reach); });
      const ds::PointLoadCorrection& table = tables.at(depth, reach);
      std::unique_ptr<ds::FftPlane> q;
      const double s_st = seconds([&] { q = std::make_unique<ds::FftPlane>(g, stack.surface_poisson(), 10.0, nullptr, &table); });
      const double t_st = seconds([&] { q->evaluate(loads); });
      std::printf("| half-space FftPlane, z = %.1f h | %.0f | %.0f | 1 |\n", depth / h, 1e3 * s_hs, 1e3 * t_hs);
      std::printf("| stack (%.1f h / %.1f h / %.1f h) FftPlane with the table, z = %.1f h | %.0f (+ table %.0f, once per depth) | %.0f | %.2f |\n",
                  2 * scale, 1 * scale, 3 * scale, depth / h, 1e3 * s_st, 1e3 * s_tab, 1e3 * t_st, t_st / t_hs);
    }
  }
  // Per load and point (lines and probes): tables of 20 depths built first (as a run does).
  const ds::LayerStack stack = coating(1.0);
  std::vector<ds::Vec3> pts;
  for (int i = 0; i < 200; ++i) pts.emplace_back(u(rng) * 0.3, u(rng) * 0.3, 0.005 + 0.5 * (i % 20) / 20.0);
  ds::ContactLoads few(loads.begin(), loads.begin() + 500);
  ds::StackTables tables(stack, false);
  tables.superpose(few, pts);  // builds the tables
  const double t_tab = seconds([&] { tables.superpose(few, pts); }) / (500.0 * 200.0);
  const double t_hs = seconds([&] {
    std::vector<ds::Stress> o(pts.size());
    for (std::size_t i = 0; i < pts.size(); ++i)
      for (const auto& l : few) o[i] += ds::point_load(l.force, pts[i].x() - l.position.x(), pts[i].y() - l.position.y(), pts[i].z(), 0.25);
  }) / (500.0 * 200.0);
  std::printf("\n| per load and point (1 thread, normal loads, 20 depths 0.005-0.48 m, r < 2.6 m) | time |\n|---|---|\n");
  std::printf("| half-space point_load | %.0f ns |\n| stack by the tables (point_load + correction) | %.0f ns |\n", 1e9 * t_hs, 1e9 * t_tab);
  std::printf("| the 20 tables' build (normal sums) | %.0f ms |\n", 1e3 * tables.build_seconds());
  return 0;
}
