// study_finite_depth (label study): where does the half-space superposition hold on a finite block?
// One uniform patch (a = 0.05 m, 1 N) on an L x L x H block, L = max(20a, 8H), H/a in
// {0.5, 1, 2, 5, 10, 20, 50, 100, 200}, bottom clamped (sides free) or on rollers (sides on
// rollers), nu in {0.3, 0.45}. The FEM (single_patch.h, refined until its estimated error is below
// 1 % of p or 600 000 DoFs) against the half-space patch superposition of core on the axis (down to
// and including the base z = H), on the base plane and on the surface near the patch; on the axis
// also against the Burmister layer solution (layer_solution.h) of the laterally infinite layer.
// Writes $DEPOSTRESS_RESULTS/verification/finite_depth/{summary.csv, thresholds.csv, *.png}
// and fails if a band (below, "BANDS") is violated.
#include "estimate.h"
#include "layer_solution.h"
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
#include <sstream>
#include <string>
#include <vector>

namespace ds = depostress;
namespace fem = depostress::fem;
namespace fs = std::filesystem;

namespace {

constexpr double kA = 0.05, kForce = 1.0;

std::vector<double> axis_depths(double h) {
  std::vector<double> z;
  const double lo = std::min(0.25 * kA, 0.25 * h), hi = std::min(5.0 * kA, h);
  for (int k = 0; k < 20; ++k) z.push_back(lo + (hi - lo) * k / 19.0);
  if (h > hi * (1 + 1e-12))
    for (int k = 1; k <= 12; ++k) z.push_back(hi * std::pow(h / hi, k / 12.0));
  z.back() = h;
  return z;
}

struct Row {
  double h_over_a;
  std::string bottom;
  double nu;
  std::string quantity, location;
  double r_over_a, z_over_a, z_over_h, fem, fem_error, halfspace, layer, rel_diff, fe_error;
};

fs::path results_dir() {
  const char* env = std::getenv("DEPOSTRESS_RESULTS");
  const fs::path base = env && *env ? fs::path(env) : fs::path(DEPOSTRESS_SOURCE_DIR) / "results";
  return base / "verification" / "finite_depth";
}

}  // namespace

int main(int argc, char** argv) {
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  const bool quick = argc > 1 && std::string(argv[1]) == "--quick";  // one corner, for trying the code
  const std::vector<double> ratios = quick ? std::vector<double>{2.0, 20.0}
                                           : std::vector<double>{0.5, 1, 2, 5, 10, 20, 50, 100, 200};
  const std::vector<std::string> bottoms = {"clamped", "rollers"};
  const std::vector<double> nus = quick ? std::vector<double>{0.3} : std::vector<double>{0.3, 0.45};
  const fs::path dir = results_dir();
  fs::create_directories(dir);
  std::vector<Row> rows;
  std::ofstream runs(dir / "runs.csv");
  runs << "H_over_a,bottom,nu,n_dofs,meshes,stopped_by,fe_error_max_over_p,seconds\n";
  const double p = kForce / (M_PI * kA * kA);
  dealii::Timer total;
  for (const std::string& bottom : bottoms)
    for (double nu : nus)
      for (double ratio : ratios) {
        dealii::Timer t;
        const double h = ratio * kA;
        const fem::BottomSupport support = bottom == "rollers" ? fem::BottomSupport::Rollers : fem::BottomSupport::Clamped;
        fem::BlockParameters bp = fem::single_patch_parameters(kA, h, 0.0, nu, support, fem::PatchProfile::Uniform);
        bp.refinement.max_dofs = 300000;
        ds::ContactLoads loads(1);
        loads[0].force = ds::Vec3(0, 0, kForce), loads[0].contact_radius = kA;
        fem::BlockElasticity block(bp, loads);
        std::vector<fem::EstimateQuery> q(3);
        const char* names[3] = {"axis", "base_plane", "surface"};
        for (double z : axis_depths(h)) q[0].points.emplace_back(0, 0, z);
        for (double r : {0.0, 0.25, 0.5, 1.0, 1.5, 2.0}) q[1].points.emplace_back(r * h, 0, h);
        for (double r : {1.5, 2.0, 3.0, 5.0}) q[2].points.emplace_back(r * kA, 0, 0.0);
        for (auto& qq : q) {
          qq.scale = p;
          for (const ds::Vec3& x : qq.points)
            qq.point_targets.push_back(std::max(kA, 0.5 * std::sqrt(x.x() * x.x() + x.z() * x.z())));
        }
        // The axis drives the refinement (1 % of p, as single-patch); the base plane and the surface
        // near the patch's edge are estimated and reported (fe_error) but do not stop it.
        q[1].drives_refinement = q[2].drives_refinement = false;
        const fem::EstimateResult r = block.run({loads}, q);
        const fem::LayerBase base = bottom == "rollers" ? fem::LayerBase::Smooth : fem::LayerBase::Bonded;
        ds::PatchKernelOptions ko;
        ko.profile = ds::PatchProfile::Uniform;
        for (int s = 0; s < 3; ++s) {
          const std::vector<ds::Stress> hs = ds::superpose_patch_loads(loads, q[s].points, nu, ko);
          const fem::EstimatedSet& e = r.sets[s];
          for (std::size_t i = 0; i < q[s].points.size(); ++i) {
            const ds::Vec3& x = q[s].points[i];
            const double layer = s == 0 ? fem::layer_on_axis(fem::PatchProfile::Uniform, p, kA, h, x.z(), nu, base).vertical
                                        : std::nan("");
            if (s != 2)  // szz vanishes on the free surface off the patch: no relative difference there
              rows.push_back({ratio, bottom, nu, "szz", names[s], x.x() / kA, x.z() / kA, x.z() / h, e.value[i].zz,
                              e.error[i].zz, hs[i].zz, layer, std::abs(hs[i].zz - e.value[i].zz) / std::abs(e.value[i].zz),
                              e.error[i].zz / std::abs(e.value[i].zz)});
            const double dev_hs = ds::deviatoric_norm(hs[i]);
            rows.push_back({ratio, bottom, nu, "dev_norm", names[s], x.x() / kA, x.z() / kA, x.z() / h, e.dev_value[i],
                            e.dev_error[i], dev_hs, std::nan(""), std::abs(dev_hs - e.dev_value[i]) / e.dev_value[i],
                            e.dev_error[i] / e.dev_value[i]});
          }
        }
        runs << ratio << ',' << bottom << ',' << nu << ',' << r.last_info.n_dofs << ',' << r.levels.size() << ','
             << r.stopped_by << ',' << r.max_relative_error << ',' << t.wall_time() << '\n' << std::flush;
        std::cout << "H/a = " << std::setw(5) << ratio << "  " << bottom << "  nu = " << nu << ": " << r.last_info.n_dofs
                  << " DoFs, " << r.levels.size() << " meshes (" << r.stopped_by << "), FE est " << std::setprecision(3)
                  << r.max_relative_error << " of p; base szz/p FEM " << r.sets[0].value.back().zz / p << " +- "
                  << r.sets[0].error.back().zz / p << ", layer "
                  << fem::layer_on_axis(fem::PatchProfile::Uniform, 1.0, kA, h, h, nu, base).vertical << ", half-space "
                  << ds::superpose_patch_loads(loads, {ds::Vec3(0, 0, h)}, nu, ko)[0].zz / p << "; " << t.wall_time()
                  << " s" << std::endl;
      }
  std::ofstream csv(dir / "summary.csv");
  csv << std::setprecision(8)
      << "H_over_a,bottom,nu,quantity,location,r_over_a,z_over_a,z_over_H,fem,fem_error,halfspace,layer,rel_diff,fe_error,resolved\n";
  for (const Row& w : rows)
    csv << w.h_over_a << ',' << w.bottom << ',' << w.nu << ',' << w.quantity << ',' << w.location << ',' << w.r_over_a << ','
        << w.z_over_a << ',' << w.z_over_h << ',' << w.fem << ',' << w.fem_error << ',' << w.halfspace << ','
        << (std::isnan(w.layer) ? std::string() : std::to_string(w.layer)) << ',' << w.rel_diff << ',' << w.fe_error << ','
        << (w.fe_error <= w.rel_diff / 3.0 ? 1 : 0) << '\n';
  csv.close();

  // Thresholds on the axis: the first z/H (from the top) where the half-space is off by more than
  // 1 / 5 / 10 % at a resolved point (FE estimate at most a third of the difference; an unresolved
  // point cannot say the difference exceeds anything).
  std::ofstream th(dir / "thresholds.csv");
  th << "H_over_a,bottom,nu,quantity,threshold,z_over_H_first_exceeded,z_over_a_first_exceeded,rel_diff_at_base\n";
  for (const std::string& bottom : bottoms)
    for (double nu : nus)
      for (double ratio : ratios)
        for (const std::string quantity : {"szz", "dev_norm"}) {
          std::vector<const Row*> ax;
          for (const Row& w : rows)
            if (w.bottom == bottom && w.nu == nu && w.h_over_a == ratio && w.quantity == quantity && w.location == "axis")
              ax.push_back(&w);
          for (double level : {0.01, 0.05, 0.10}) {
            double first = std::nan("");
            for (const Row* w : ax)
              if (w->rel_diff > level && w->fe_error <= w->rel_diff / 3.0) {
                first = w->z_over_h;
                break;
              }
            th << ratio << ',' << bottom << ',' << nu << ',' << quantity << ',' << level << ','
               << (std::isnan(first) ? std::string("none") : std::to_string(first)) << ','
               << (std::isnan(first) ? std::string("none") : std::to_string(first * ratio)) << ',' << ax.back()->rel_diff
               << '\n';
          }
        }
  th.close();

  // BANDS. Each is a claim the README makes; the study fails when one does not hold.
  std::vector<std::string> violations;
  auto band = [&](bool ok, const std::string& what) {
    if (!ok) violations.push_back(what);
  };
  for (const Row& w : rows) {
    std::ostringstream id;
    id << "H/a=" << w.h_over_a << " " << w.bottom << " nu=" << w.nu << " " << w.quantity << " " << w.location
       << " z/a=" << w.z_over_a << " r/a=" << w.r_over_a;
    if (w.location == "axis" && w.quantity == "szz") {
      // (1) The FEM matches the laterally infinite layer (Burmister) within 3 % of p plus 3 estimates
      //     where the block is at least 8 H wide (every case here).
      band(std::abs(w.fem - w.layer) <= 0.03 * p + 3.0 * w.fem_error,
           id.str() + ": FEM vs layer solution " + std::to_string(std::abs(w.fem - w.layer) / p) + " of p");
      // (2) The FEM answer is resolved: estimate below 2 % of p on the axis for nu = 0.3; 5 % for
      //     nu = 0.45, where Q2 converges more slowly (near-incompressible) and the 300 000-DoF cap
      //     stops the refinement first (runs.csv says which).
      band(w.fem_error <= (w.nu > 0.4 ? 0.05 : 0.02) * p, id.str() + ": FE estimate " + std::to_string(w.fem_error / p) + " of p");
    }
    // (3) The half-space holds in the top tenth of a block at least 10 a deep: szz within 5 %.
    if (w.location == "axis" && w.quantity == "szz" && w.h_over_a >= 10 && w.z_over_h <= 0.1)
      band(w.rel_diff <= 0.05, id.str() + ": half-space off by " + std::to_string(w.rel_diff) + " at z/H <= 0.1");
    // (4) ... and never at the base: szz on the axis at z = H off by more than 20 % (both supports).
    if (w.location == "axis" && w.quantity == "szz" && std::abs(w.z_over_h - 1.0) < 1e-9 && w.h_over_a >= 1)
      band(w.rel_diff >= 0.2, id.str() + ": half-space only " + std::to_string(w.rel_diff) + " off at the base");
  }
  const std::string plot = "/usr/bin/python3 " + std::string(DEPOSTRESS_SOURCE_DIR) +
                           "/verification/validity/plot_finite_depth.py " + dir.string();
  const int plotted = std::system(plot.c_str());
  band(plotted == 0, "plotting failed: " + plot);
  std::cout << "study_finite_depth: " << rows.size() << " rows, " << total.wall_time() << " s; written " << dir.string()
            << "/{summary.csv, thresholds.csv, runs.csv, *.png}\n";
  for (const std::string& v : violations) std::cout << "BAND VIOLATED: " << v << "\n";
  return violations.empty() ? 0 : 1;
}
