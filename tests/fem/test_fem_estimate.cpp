// FEM reference (label fem): `depostress-fem single-patch` with its error estimate, run as a user
// would (the executable; this binary does not initialize MPI). The estimate must bound the true
// error against closed forms (half-space, H/a = 40) and against the layer solution (H/a = 2,
// bonded and smooth base), and the defaults must meet 1 % on 0.25a <= z <= 5a.
#include "../temp_dir.h"
#include "csv_table.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;

namespace {

using Table = depostress::testing::CsvTable;
using depostress::testing::read_csv_table;

std::string slurp(const fs::path& path) {
  std::ifstream in(path);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

struct SinglePatchRun {
  int status = -1;
  std::string log;
  Table table;
};

SinglePatchRun run_single_patch(const std::string& tag, const std::string& args) {
  const depostress::testing::ScratchFolder scratch("depostress_fem_est_" + tag);
  const fs::path& dir = scratch.path();
  const std::string cmd = std::string(DEPOSTRESS_FEM_EXE) + " single-patch " + args + " -o " + (dir / "out.csv").string() +
                          " > " + (dir / "log.txt").string() + " 2>&1";
  SinglePatchRun r;
  const int s = std::system(cmd.c_str());
  r.status = WIFEXITED(s) ? WEXITSTATUS(s) : -1;
  r.log = slurp(dir / "log.txt");
  if (fs::exists(dir / "out.csv")) r.table = read_csv_table(dir / "out.csv");
  return r;
}

// Largest |FEM - reference| and largest estimate (szz, sxx = srr on the axis), relative to `scale`,
// over z in [z_lo, z_hi]; `misses` counts points whose error exceeds their own estimate plus a
// floor of 10 % of the set's largest estimate.
struct Check {
  double true_error = 0, estimate = 0;
  int misses = 0, points = 0;
};

Check check(const Table& t, const std::string& ref_zz, const std::string& ref_rr, double scale, double z_lo, double z_hi) {
  Check c;
  const auto& z = t.col.at("z");
  for (std::size_t i = 0; i < t.rows; ++i)
    if (z[i] >= z_lo * (1 - 1e-9) && z[i] <= z_hi * (1 + 1e-9))
      c.estimate = std::max({c.estimate, t.col.at("err_szz")[i] / scale, t.col.at("err_sxx")[i] / scale});
  for (std::size_t i = 0; i < t.rows; ++i) {
    if (z[i] < z_lo * (1 - 1e-9) || z[i] > z_hi * (1 + 1e-9)) continue;
    const double ez = std::abs(t.col.at("szz")[i] - t.col.at(ref_zz)[i]) / scale;
    const double er = std::abs(t.col.at("sxx")[i] - t.col.at(ref_rr)[i]) / scale;
    c.true_error = std::max({c.true_error, ez, er});
    c.misses += ez > t.col.at("err_szz")[i] / scale + 0.1 * c.estimate;
    c.misses += er > t.col.at("err_sxx")[i] / scale + 0.1 * c.estimate;
    ++c.points;
  }
  return c;
}

constexpr double kA = 0.05;
const double kP = 1.0 / (M_PI * kA * kA);  // mean pressure of 1 N on a = 0.05 m

}  // namespace

TEST(FemEstimate, DefaultsMeetOnePercentAtH40AndTheEstimateBoundsTheError) {
  // The command of issue 13, no mesh option: 21 % off before, now refined until the estimate says 1 %.
  const SinglePatchRun r = run_single_patch("h40", "--radius 0.05 --force 1 --profile uniform --depth 2 --width 4 --nu 0.3");
  ASSERT_EQ(r.status, 0) << r.log;
  EXPECT_NE(r.log.find("stopped: target error reached"), std::string::npos) << r.log;
  EXPECT_NE(r.log.find("FE error est."), std::string::npos) << r.log;
  const Check c = check(r.table, "halfspace_szz", "halfspace_srr", kP, 0.25 * kA, 5 * kA);
  EXPECT_EQ(c.points, 20);
  // Measured: true 0.17 %, estimate 0.55 % (148 203 DoFs, 18 s on the 2-core VM).
  EXPECT_LT(c.true_error, 0.01);
  EXPECT_LE(c.estimate, 0.01);
  EXPECT_GE(c.estimate, c.true_error);
  EXPECT_EQ(c.misses, 0);
}

TEST(FemEstimate, HertzPatchAtH40TheEstimateBoundsTheError) {
  const SinglePatchRun r = run_single_patch("hertz", "--radius 0.05 --force 1 --profile hertz --depth 2 --width 4 --nu 0.3");
  ASSERT_EQ(r.status, 0) << r.log;
  const Check c = check(r.table, "halfspace_szz", "halfspace_srr", 1.5 * kP, 0.25 * kA, 5 * kA);
  EXPECT_LT(c.true_error, 0.01);
  EXPECT_GE(c.estimate, c.true_error);
  EXPECT_EQ(c.misses, 0);
}

TEST(FemEstimate, LayerTwoRadiiThickOnBondedAndSmoothBasesMatchesTheLayerSolution) {
  // h = 2a: the base carries -szz/q = 0.400 (bonded) / 0.471 (smooth) against 0.284 for the
  // half-space (test_fem_layer). Block 20a wide; sides free (clamped) or on rollers (rollers).
  for (const std::string bottom : {"clamped", "rollers"}) {
    const SinglePatchRun r = run_single_patch("h2" + bottom, "--radius 0.05 --force 1 --depth 0.1 --nu 0.3 --max-dofs 200000 --bottom " + bottom);
    ASSERT_EQ(r.status, 0) << r.log;
    ASSERT_GT(r.table.rows, 0u);
    const double z_base = r.table.col.at("z").back();
    EXPECT_NEAR(z_base, 0.1, 1e-12);  // the base itself is evaluated
    const double fem_base = r.table.col.at("szz").back() / kP, layer_base = r.table.col.at("layer_szz").back() / kP;
    EXPECT_NEAR(layer_base, bottom == "clamped" ? -0.400 : -0.471, 0.001);
    // Measured: -0.4034 (bonded) and -0.4674 (smooth); the rest is the block's finite width (20a).
    EXPECT_NEAR(fem_base, layer_base, 0.01) << bottom;
    const Check c = check(r.table, "layer_szz", "layer_srr", kP, 0.0, 0.1);
    EXPECT_LT(c.true_error, 0.015) << bottom;
    EXPECT_GE(c.estimate, c.true_error) << bottom;
    // And the half-space is far off there: the point of the layer reference.
    EXPECT_GT(std::abs(r.table.col.at("halfspace_szz").back() / kP - fem_base), 0.1);
  }
}

TEST(FemEstimate, OutOfRangeDepthsAndPatchesOffTheBlockAreOneClearErrorAndExitTwo) {
  for (const std::string args : {"--radius 0.05 --depth 0.005", "--radius 0.05 --depth 20", "--radius 0.05 --width 0.09",
                                  "--radius -1", "--bottom soft"}) {
    const SinglePatchRun r = run_single_patch("bad", args);
    EXPECT_EQ(r.status, 2) << args << "\n" << r.log;
    EXPECT_EQ(r.log.rfind("error: ", 0), 0u) << r.log;
    EXPECT_EQ(std::count(r.log.begin(), r.log.end(), '\n'), 1) << r.log;
  }
}
