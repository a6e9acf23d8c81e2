// Issue 14 speed targets, kernels: a 256^2 plane with 2000 loads on the layer (half-space FftPlane
// plus LayerCorrectionGrid, and the spectral LayerFftPlane) against the half-space FftPlane alone;
// the per-point cost of the layer by the table and by the Hankel quadrature. One thread; each
// time the minimum of 3 repetitions (the machine is shared). Prints a markdown table.
#include "substrate/fft_plane.h"
#include "substrate/layer_kernels.h"
#include "substrate/layer_plane.h"
#include "substrate/point_kernels.h"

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
}  // namespace

int main() {
  omp_set_num_threads(1);
  const double h = 0.01, H = 0.2;  // 256^2 nodes 1 cm apart, layer 20 h thick (bonded)
  const ds::LayerSpec layer{H, 0.3, ds::LayerSpec::Base::Bonded};
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(0.0, 255 * h), f(-1.0, 1.0);
  ds::ContactLoads loads(2000);
  for (auto& l : loads) l.position = ds::Vec2(u(rng), u(rng)), l.force = ds::Vec3(0.3 * f(rng), 0.3 * f(rng), 1.0 + 0.5 * f(rng));
  std::printf("| case (256^2 nodes, h = 1 cm, 2000 loads with tangential parts, H = 20 h bonded, 1 thread) | setup [ms] | evaluate [ms] | evaluate / half-space |\n|---|---|---|---|\n");
  for (const double depth : {0.02, 0.1, 0.2}) {
    const ds::PlaneGrid g{0, 0, h, h, 256, 256, depth};
    double t_hs = 0, s_hs = 0;
    {
      std::unique_ptr<ds::FftPlane> p;
      s_hs = seconds([&] { p = std::make_unique<ds::FftPlane>(g, 0.3, 6.0); });
      t_hs = seconds([&] { p->evaluate(loads); });
      std::printf("| half-space FftPlane, z = %.0f h | %.0f | %.0f | 1 |\n", depth / h, 1e3 * s_hs, 1e3 * t_hs);
    }
    std::unique_ptr<ds::LayerCorrectionTable> table;
    const double s_tab = seconds([&] { table = std::make_unique<ds::LayerCorrectionTable>(layer, true); });
    {
      std::unique_ptr<ds::FftPlane> p;
      std::unique_ptr<ds::LayerCorrectionGrid> c;
      const double s = seconds([&] {
        p = std::make_unique<ds::FftPlane>(g, 0.3, 6.0);
        c = std::make_unique<ds::LayerCorrectionGrid>(g, *table);
      });
      const double t = seconds([&] {
        auto a = p->evaluate(loads);
        auto b = c->evaluate(loads);
      });
      std::printf("| layer: FftPlane + LayerCorrectionGrid (m = %d, FFT %dx%d), z = %.0f h | %.0f (+ table %.0f, once per run) | %.0f | %.2f |\n",
                  c->coarsening_x(), c->fft_nx(), c->fft_ny(), depth / h, 1e3 * s, 1e3 * s_tab, 1e3 * t, t / t_hs);
    }
    if (depth >= 6 * h) {
      std::unique_ptr<ds::LayerFftPlane> p;
      const double s = seconds([&] { p = std::make_unique<ds::LayerFftPlane>(g, layer); });
      const double t = seconds([&] { p->evaluate(loads); });
      std::printf("| layer: spectral LayerFftPlane (FFT %dx%d), z = %.0f h | %.0f | %.0f | %.2f |\n", p->fft_nx(), p->fft_ny(),
                  depth / h, 1e3 * s, 1e3 * t, t / t_hs);
    }
  }
  // Per load and point.
  const ds::LayerCorrectionTable table(layer, true);
  std::vector<ds::Vec3> pts;
  for (int i = 0; i < 200; ++i) pts.emplace_back(u(rng) * 0.3, u(rng) * 0.3, H * (i + 0.5) / 200);
  ds::ContactLoads few(loads.begin(), loads.begin() + 200);
  const double t_tab = seconds([&] { ds::superpose_layer_loads_tabulated(few, pts, table); }) / (200.0 * 200.0);
  const double t_hs = seconds([&] {
    std::vector<ds::Stress> o(pts.size());
    for (std::size_t i = 0; i < pts.size(); ++i)
      for (const auto& l : few) o[i] += ds::point_load(l.force, pts[i].x() - l.position.x(), pts[i].y() - l.position.y(), pts[i].z(), 0.3);
  }) / (200.0 * 200.0);
  ds::ContactLoads ten(loads.begin(), loads.begin() + 10);
  std::vector<ds::Vec3> p10(pts.begin(), pts.begin() + 20);
  const double t_hk = seconds([&] { ds::superpose_layer_loads(ten, p10, ds::PatchProfile::Uniform, layer); }) / (10.0 * 20.0);
  std::printf("\n| per load and point (1 thread, loads with tangential parts, r < 0.77 m = 3.8 H) | time |\n|---|---|\n");
  std::printf("| half-space point_load (Boussinesq + Cerruti) | %.0f ns |\n| layer by the table (point_load + correction) | %.0f ns |\n", 1e9 * t_hs, 1e9 * t_tab);
  std::printf("| layer by the Hankel quadrature (layer_point_load) | %.0f us |\n| table build (13 sums, H/32 x H/32, r <= 16 H) | %.0f ms |\n", 1e6 * t_hk,
              1e3 * table.build_seconds());
  return 0;
}
