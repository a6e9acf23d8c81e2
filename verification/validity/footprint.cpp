// study_footprint (label study; the footprint case of issue 13's study_finite_depth): many patches
// spread over a footprint of width W, like the paper's stream, on blocks H/W in [0.05, 10].
// 24 uniform patches (a = W/50, 1 N each) on a sunflower pattern (uniform density) inside a disc of
// diameter W = 1 m; block L = max(3W, 8H), bottom clamped (sides free) or on rollers (sides on
// rollers), nu = 0.3. FEM (estimate.h; first mesh fitted to a quarter of 300 000 DoFs) against the
// half-space patch superposition on the footprint axis at z/H = 0.1 .. 1 (the base).
// Writes $DEPOSTRESS_RESULTS/verification/footprint/{summary.csv, thresholds.csv, runs.csv, *.png}.
#include "estimate.h"
#include "single_patch.h"
#include "substrate/patch_kernels.h"

#include <deal.II/base/mpi.h>
#include <deal.II/base/timer.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

namespace ds = depostress;
namespace fem = depostress::fem;
namespace fs = std::filesystem;

namespace {
constexpr double kW = 1.0, kA = kW / 50.0, kNu = 0.3;
constexpr int kPatches = 24;

fs::path results_dir() {
  const char* env = std::getenv("DEPOSTRESS_RESULTS");
  const fs::path base = env && *env ? fs::path(env) : fs::path(DEPOSTRESS_SOURCE_DIR) / "results";
  return base / "verification" / "footprint";
}
}  // namespace

int main(int argc, char** argv) {
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  const fs::path dir = results_dir();
  fs::create_directories(dir);
  ds::ContactLoads loads(kPatches);
  for (int k = 0; k < kPatches; ++k) {
    const double r = (0.5 * kW - kA) * std::sqrt((k + 0.5) / kPatches), t = 2.399963229728653 * k;
    loads[k].position = ds::Vec2(r * std::cos(t), r * std::sin(t));
    loads[k].force = ds::Vec3(0, 0, 1.0), loads[k].contact_radius = kA;
  }
  const double q_mean = kPatches / (M_PI * 0.25 * kW * kW);  // footprint-average pressure [Pa]
  std::ofstream csv(dir / "summary.csv"), runs(dir / "runs.csv");
  csv << std::setprecision(8) << "H_over_W,bottom,nu,quantity,location,z_over_H,fem,fem_error,halfspace,rel_diff,fe_error,resolved\n";
  runs << "H_over_W,bottom,nu,n_dofs,meshes,stopped_by,first_cell,seconds\n";
  std::vector<std::string> violations;
  struct Base { double h_over_w; std::string bottom; double rel; bool resolved; };
  std::vector<Base> bases;
  for (const std::string bottom : {"clamped", "rollers"})
    for (double hw : {0.05, 0.1, 0.2, 0.5, 1.0, 2.0, 5.0, 10.0}) {
      dealii::Timer timer;
      const double h = hw * kW;
      const fem::BottomSupport support = bottom == "rollers" ? fem::BottomSupport::Rollers : fem::BottomSupport::Clamped;
      fem::BlockParameters bp = fem::single_patch_parameters(kA, h, std::max(3 * kW, 8 * h), kNu, support,
                                                             fem::PatchProfile::Uniform, std::max(kA, h / 8));
      bp.refinement.max_dofs = 300000;
      fem::EstimateQuery q;
      for (int k = 1; k <= 10; ++k) q.points.emplace_back(0, 0, 0.1 * k * h);
      q.scale = q_mean;
      std::vector<double> base_targets;
      for (const ds::Vec3& x : q.points) {
        double d2 = 1e300;
        for (const auto& l : loads)
          d2 = std::min(d2, l.position.squaredNorm() + x.z() * x.z());
        // Half the distance to the nearest patch, but at most a quarter of the depth: in a thin
        // block the field varies on the scale of H, however far the nearest patch is.
        base_targets.push_back(std::min(std::max(bp.refine_target, 0.5 * std::sqrt(d2)), 0.25 * h));
      }
      std::unique_ptr<fem::BlockElasticity> block;
      for (int attempt = 0;; ++attempt) {
        block = std::make_unique<fem::BlockElasticity>(bp, loads);
        q.point_targets = base_targets;
        for (double& t : q.point_targets) t = std::max(t, std::min(bp.refine_target, 0.25 * h));
        const std::size_t dofs = block->refine_grid(bp.refine_target, q.points, q.point_targets);
        if (dofs <= 75000 || attempt == 8) break;
        bp.refine_target *= 2.0;
      }
      const fem::EstimateResult r = block->run({loads}, {q});
      ds::PatchKernelOptions ko;
      const std::vector<ds::Stress> hs = ds::superpose_patch_loads(loads, q.points, kNu, ko);
      const fem::EstimatedSet& e = r.sets[0];
      for (std::size_t i = 0; i < q.points.size(); ++i) {
        const double zh = q.points[i].z() / h;
        const double rz = std::abs(hs[i].zz - e.value[i].zz) / std::abs(e.value[i].zz), fz = e.error[i].zz / std::abs(e.value[i].zz);
        const double dh = ds::deviatoric_norm(hs[i]);
        const double rd = std::abs(dh - e.dev_value[i]) / e.dev_value[i], fd = e.dev_error[i] / e.dev_value[i];
        const std::string loc = i + 1 == q.points.size() ? "base" : "axis";
        csv << hw << ',' << bottom << ',' << kNu << ",szz," << loc << ',' << zh << ',' << e.value[i].zz << ',' << e.error[i].zz
            << ',' << hs[i].zz << ',' << rz << ',' << fz << ',' << (fz <= rz / 3) << '\n';
        csv << hw << ',' << bottom << ',' << kNu << ",dev_norm," << loc << ',' << zh << ',' << e.dev_value[i] << ','
            << e.dev_error[i] << ',' << dh << ',' << rd << ',' << fd << ',' << (fd <= rd / 3) << '\n';
        if (loc == "base") bases.push_back({hw, bottom, rz, fz <= rz / 3});
      }
      runs << hw << ',' << bottom << ',' << kNu << ',' << r.last_info.n_dofs << ',' << r.levels.size() << ',' << r.stopped_by
           << ',' << bp.refine_target << ',' << timer.wall_time() << '\n' << std::flush;
      std::cout << "H/W = " << hw << " " << bottom << ": " << r.last_info.n_dofs << " DoFs, " << r.levels.size() << " meshes ("
                << r.stopped_by << "), base szz FEM " << e.value.back().zz << " +- " << e.error.back().zz << " Pa, half-space "
                << hs.back().zz << " Pa; " << timer.wall_time() << " s" << std::endl;
    }
  csv.close();
  // BANDS: (1) every base value is resolved (FE estimate at most a third of the difference), so
  // the reported base differences are the model's, not the mesh's; (2) a block as deep as the
  // footprint is wide or deeper (H/W >= 1) has the point-like base error of study_finite_depth
  // (> 20 %, clamped and rollers alike). (A first guess, "a thin covered layer carries the
  // footprint pressure like a half-space", was wrong: on the footprint axis between patches a thin
  // bonded layer spreads less than the half-space and carries a third of its szz at H/W = 0.05.)
  for (const Base& b : bases) {
    if (!b.resolved)
      violations.push_back("H/W=" + std::to_string(b.h_over_w) + " " + b.bottom + ": base value unresolved");
    if (b.h_over_w >= 1.0 && b.rel < 0.20)
      violations.push_back("H/W=" + std::to_string(b.h_over_w) + " " + b.bottom + ": base only off by " + std::to_string(b.rel));
  }
  const std::string plot = "/usr/bin/python3 " + std::string(DEPOSTRESS_SOURCE_DIR) + "/verification/validity/plot_footprint.py " +
                           dir.string();
  if (std::system(plot.c_str()) != 0) violations.push_back("plotting failed: " + plot);
  std::cout << "study_footprint: written " << dir.string() << "\n";
  for (const std::string& v : violations) std::cout << "BAND VIOLATED: " << v << "\n";
  return violations.empty() ? 0 : 1;
}
