// study_near_field (label study): how far below a contact do the paper's point loads hold?
// Point kernel (Boussinesq, core superpose_point_loads) vs patch kernel (the same force spread
// uniformly or Hertz-like over the contact radius a, core superpose_patch_loads) on a grid of
// r/a in [0, 5] and z/a in [0.1, 30], and the FEM (one patch on a block 40a deep, 80a wide, its
// estimate below 1 % of p) at a subset of the grid as the arbiter. Writes
// $DEPOSTRESS_RESULTS/verification/near_field/{summary.csv, thresholds.csv, fem_points.csv, *.png}
// and fails if a band ("BANDS") is violated. The paper scene's top map lies 0.05 m deep; its
// contacts have median radius 7.1 mm and largest 16 mm (results/demo, frames 10-100), i.e.
// z/a = 7.0 (typical) and 3.1 (largest): both marked on the map.
#include "estimate.h"
#include "single_patch.h"
#include "substrate/patch_closed_forms.h"
#include "substrate/patch_kernels.h"
#include "substrate/superposition.h"

#include <deal.II/base/mpi.h>
#include <deal.II/base/timer.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <string>
#include <vector>

namespace ds = depostress;
namespace fem = depostress::fem;
namespace fs = std::filesystem;

namespace {
constexpr double kA = 0.05, kForce = 1.0, kNu = 0.3;
constexpr double kPaperTopDepth = 0.05, kPaperMedianA = 0.0071, kPaperLargestA = 0.016;

fs::path results_dir() {
  const char* env = std::getenv("DEPOSTRESS_RESULTS");
  const fs::path base = env && *env ? fs::path(env) : fs::path(DEPOSTRESS_SOURCE_DIR) / "results";
  return base / "verification" / "near_field";
}

double rel(double x, double ref, double floor) { return std::abs(x - ref) / std::max(std::abs(ref), floor); }
}  // namespace

int main(int argc, char** argv) {
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  const fs::path dir = results_dir();
  fs::create_directories(dir);
  dealii::Timer total;
  const double p_mean = kForce / (M_PI * kA * kA);
  ds::ContactLoads loads(1);
  loads[0].force = ds::Vec3(0, 0, kForce), loads[0].contact_radius = kA;
  std::vector<double> rs, zs;
  for (double r = 0.0; r <= 5.0 + 1e-9; r += 0.25) rs.push_back(r);
  for (int k = 0; k <= 48; ++k) zs.push_back(0.1 * std::pow(300.0, k / 48.0));  // 0.1 .. 30
  std::vector<ds::Vec3> grid;
  for (double z : zs)
    for (double r : rs) grid.emplace_back(r * kA, 0.0, z * kA);
  const std::vector<ds::Stress> point = ds::superpose_point_loads(loads, grid, kNu);
  std::ofstream csv(dir / "summary.csv");
  csv << std::setprecision(8) << "profile,r_over_a,z_over_a,quantity,point,patch,rel_diff\n";
  std::ofstream th(dir / "thresholds.csv");
  th << "profile,r_over_a,quantity,threshold,z_over_a_below_which_exceeded\n";
  std::vector<std::string> violations;
  auto band = [&](bool ok, const std::string& what) {
    if (!ok) violations.push_back(what);
  };
  double axis_threshold[2][3] = {};
  for (int prof = 0; prof < 2; ++prof) {
    const std::string name = prof == 0 ? "uniform" : "hertz";
    ds::PatchKernelOptions ko;
    ko.profile = prof == 0 ? ds::PatchProfile::Uniform : ds::PatchProfile::Hertz;
    const std::vector<ds::Stress> patch = ds::superpose_patch_loads(loads, grid, kNu, ko);
    // Floors: 1 % of the largest magnitude at that depth (off-axis values cross zero).
    std::vector<double> rd_dev(grid.size()), rd_zz(grid.size());
    for (std::size_t iz = 0; iz < zs.size(); ++iz) {
      double peak_dev = 0, peak_zz = 0;
      for (std::size_t ir = 0; ir < rs.size(); ++ir) {
        const std::size_t i = iz * rs.size() + ir;
        peak_dev = std::max(peak_dev, ds::deviatoric_norm(patch[i]));
        peak_zz = std::max(peak_zz, std::abs(patch[i].zz));
      }
      for (std::size_t ir = 0; ir < rs.size(); ++ir) {
        const std::size_t i = iz * rs.size() + ir;
        rd_dev[i] = rel(ds::deviatoric_norm(point[i]), ds::deviatoric_norm(patch[i]), 0.01 * peak_dev);
        rd_zz[i] = rel(point[i].zz, patch[i].zz, 0.01 * peak_zz);
        csv << name << ',' << rs[ir] << ',' << zs[iz] << ",szz," << point[i].zz << ',' << patch[i].zz << ',' << rd_zz[i] << '\n';
        csv << name << ',' << rs[ir] << ',' << zs[iz] << ",dev_norm," << ds::deviatoric_norm(point[i]) << ','
            << ds::deviatoric_norm(patch[i]) << ',' << rd_dev[i] << '\n';
      }
    }
    // Threshold depth per r/a: the deepest z/a at which the difference exceeds the level.
    for (std::size_t ir = 0; ir < rs.size(); ++ir)
      for (int qn = 0; qn < 2; ++qn)
        for (int l = 0; l < 3; ++l) {
          const double level = l == 0 ? 0.01 : l == 1 ? 0.05 : 0.10;
          double deepest = 0.0;
          for (std::size_t iz = 0; iz < zs.size(); ++iz)
            if ((qn == 0 ? rd_zz : rd_dev)[iz * rs.size() + ir] > level) deepest = zs[iz];
          th << name << ',' << rs[ir] << ',' << (qn == 0 ? "szz" : "dev_norm") << ',' << level << ',' << deepest << '\n';
          if (ir == 0 && qn == 0) axis_threshold[prof][l] = deepest;
        }
  }
  csv.close();
  th.close();
  // BANDS (analytic): on the axis the point load's szz over the uniform disc's is
  // (3/(2x^2)) / (1 - (1 + 1/x^2)^{-3/2}), x = z/a, = 1 + 5/(4x^2) + O(x^-4): the depths where it
  // exceeds 1 / 5 / 10 % follow from Johnson's closed form (bisection); the tabulated grid (48 steps
  // per factor 300, 12.6 % apart) must find each within one grid step.
  for (int l = 0; l < 3; ++l) {
    const double level = l == 0 ? 0.01 : l == 1 ? 0.05 : 0.10;
    auto excess = [&](double x) {
      const double disc = ds::uniform_disc_on_axis(1.0, 1.0, x, kNu).vertical, pt = -1.5 / (x * x);
      return std::abs(pt - disc) / std::abs(disc) - level;
    };
    double lo = 0.5, hi = 100.0;
    for (int it = 0; it < 100; ++it) (excess(0.5 * (lo + hi)) > 0 ? lo : hi) = 0.5 * (lo + hi);
    band(axis_threshold[0][l] <= lo * (1 + 1e-9) && axis_threshold[0][l] >= lo / 1.13,
         "uniform axis threshold " + std::to_string(axis_threshold[0][l]) + " vs closed form " + std::to_string(lo));
    std::cout << "uniform disc, axis: the point load is off by more than " << level * 100 << " % above z/a = " << lo
              << " (closed form), grid " << axis_threshold[0][l] << "\n";
  }

  // FEM as the arbiter: which kernel is right near the patch?
  std::ofstream fcsv(dir / "fem_points.csv");
  fcsv << std::setprecision(8)
       << "profile,r_over_a,z_over_a,fem_dev_norm,fem_error,patch_dev_norm,point_dev_norm,fem_vs_patch,fem_vs_point\n";
  for (int prof = 0; prof < 2; ++prof) {
    const std::string name = prof == 0 ? "uniform" : "hertz";
    const fem::PatchProfile profile = prof == 0 ? fem::PatchProfile::Uniform : fem::PatchProfile::Hertz;
    fem::BlockParameters bp = fem::single_patch_parameters(kA, 40 * kA, 80 * kA, kNu, fem::BottomSupport::Clamped, profile);
    bp.refinement.max_dofs = 300000;
    fem::BlockElasticity block(bp, loads);
    fem::EstimateQuery q;
    for (double z : {0.25, 0.5, 1.0, 2.0, 3.0, 5.0})
      for (double r : {0.0, 0.5, 1.0, 1.5, 2.0}) q.points.emplace_back(r * kA, 0.0, z * kA), q.point_targets.push_back(kA);
    q.scale = prof == 0 ? p_mean : 1.5 * p_mean;
    const fem::EstimateResult r = block.run({loads}, {q});
    ds::PatchKernelOptions ko;
    ko.profile = prof == 0 ? ds::PatchProfile::Uniform : ds::PatchProfile::Hertz;
    const auto patch = ds::superpose_patch_loads(loads, q.points, kNu, ko);
    const auto pt = ds::superpose_point_loads(loads, q.points, kNu);
    for (std::size_t i = 0; i < q.points.size(); ++i) {
      const double f = r.sets[0].dev_value[i], e = r.sets[0].dev_error[i];
      const double dp = ds::deviatoric_norm(patch[i]), dq = ds::deviatoric_norm(pt[i]);
      fcsv << name << ',' << q.points[i].x() / kA << ',' << q.points[i].z() / kA << ',' << f << ',' << e << ',' << dp << ','
           << dq << ',' << std::abs(f - dp) / f << ',' << std::abs(f - dq) / f << '\n';
      const std::string id = name + " r/a=" + std::to_string(q.points[i].x() / kA) + " z/a=" + std::to_string(q.points[i].z() / kA);
      // (a) The FEM confirms the patch kernel: within 2 % of the set scale plus 3 estimates (the
      //     block's finite depth at z <= 5a of a 40a-deep block is below 0.5 %, study_finite_depth).
      band(std::abs(f - dp) <= 0.02 * q.scale + 3 * e, id + ": FEM vs patch " + std::to_string(std::abs(f - dp) / q.scale));
      // (b) Where point and patch differ by more than 5 %, the FEM is closer to the patch.
      if (std::abs(dq - dp) > 0.05 * dp) band(std::abs(f - dp) < std::abs(f - dq), id + ": FEM closer to the point load");
    }
    std::cout << name << ": FEM " << r.last_info.n_dofs << " DoFs, " << r.levels.size() << " meshes (" << r.stopped_by
              << "), estimate " << r.max_relative_error << " of the peak pressure" << std::endl;
  }
  fcsv.close();
  const std::string plot = "/usr/bin/python3 " + std::string(DEPOSTRESS_SOURCE_DIR) +
                           "/verification/validity/plot_near_field.py " + dir.string() + " " +
                           std::to_string(kPaperTopDepth) + " " + std::to_string(kPaperMedianA) + " " +
                           std::to_string(kPaperLargestA);
  band(std::system(plot.c_str()) == 0, "plotting failed: " + plot);
  std::cout << "study_near_field: uniform patch, axis: point load off by > 1 / 5 / 10 % above z/a = " << axis_threshold[0][0]
            << " / " << axis_threshold[0][1] << " / " << axis_threshold[0][2] << " (Hertz: " << axis_threshold[1][0] << " / "
            << axis_threshold[1][1] << " / " << axis_threshold[1][2] << "); paper top map z/a = "
            << kPaperTopDepth / kPaperMedianA << " (median a), " << kPaperTopDepth / kPaperLargestA << " (largest a); "
            << total.wall_time() << " s; written " << dir.string() << "\n";
  for (const std::string& v : violations) std::cout << "BAND VIOLATED: " << v << "\n";
  return violations.empty() ? 0 : 1;
}
