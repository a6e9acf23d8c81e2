// FEM reference (label fem): `mpirun -np 2 depostress-fem` gives the serial stresses to the solver
// tolerance and writes one .vtu per rank. This binary does not initialize MPI itself: an
// MPI-initialized parent cannot launch mpirun (OpenMPI refuses nested launches).
#include "../temp_dir.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;

namespace {

constexpr double kRadius = 0.01, kForce = 10.0;

std::vector<std::vector<double>> read_csv(const fs::path& path) {
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);  // header
  std::vector<std::vector<double>> rows;
  while (std::getline(in, line)) {
    std::vector<double> row;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) row.push_back(std::stod(cell));
    rows.push_back(row);
  }
  return rows;
}

std::string slurp(const fs::path& path) {
  std::ifstream in(path);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

}  // namespace

TEST(FemMpi, TwoRanksGiveTheSerialStressesAndOneVtuPerRank) {
  const depostress::testing::ScratchFolder scratch("depostress_fem_mpi");
  const fs::path& dir = scratch.path();
  const std::string args = " single-patch --radius 0.01 --force 10 --tangential 1.5 --cell-size 0.01 --points 30 --min-meshes 2 --max-dofs 100000";
  const std::string serial = std::string(DEPOSTRESS_FEM_EXE) + args + " -o " + (dir / "np1.csv").string() + " > " +
                             (dir / "np1.log").string() + " 2>&1";
  const std::string parallel = std::string(DEPOSTRESS_MPIEXEC) + " " + DEPOSTRESS_MPIEXEC_FLAGS + " -np 2 " +
                               DEPOSTRESS_FEM_EXE + args + " --vtu " + (dir / "vtu").string() + " -o " +
                               (dir / "np2.csv").string() + " > " + (dir / "np2.log").string() + " 2>&1";
  ASSERT_EQ(std::system(serial.c_str()), 0) << serial;
  ASSERT_EQ(std::system(parallel.c_str()), 0) << parallel << "\n" << slurp(dir / "np2.log");
  const auto one = read_csv(dir / "np1.csv"), two = read_csv(dir / "np2.csv");
  ASSERT_EQ(one.size(), 40u);  // 30 down to 5a, 10 more down to the base (H = 10a)
  ASSERT_EQ(two.size(), one.size());
  // CG stops at a relative residual of 1e-10; the partitions differ, so do the AMG hierarchies:
  // agreement to 1e-7 of the mean pressure is the solver tolerance with room for conditioning.
  const double p_mean = kForce / (M_PI * kRadius * kRadius);
  double worst = 0.0;
  for (std::size_t r = 0; r < one.size(); ++r)
    for (std::size_t c = 0; c < one[r].size(); ++c) worst = std::max(worst, std::abs(one[r][c] - two[r][c]));
  EXPECT_LT(worst / p_mean, 1e-7);
  const std::string text = slurp(dir / "np2.log");
  EXPECT_NE(text.find("2 MPI rank(s)"), std::string::npos) << text;
  EXPECT_TRUE(fs::exists(dir / "vtu" / "single_patch_0000.pvtu"));
  EXPECT_TRUE(fs::exists(dir / "vtu" / "single_patch_0000.0.vtu"));
  EXPECT_TRUE(fs::exists(dir / "vtu" / "single_patch_0000.1.vtu"));
  const std::string record = slurp(dir / "vtu" / "single_patch_0000.pvtu");
  EXPECT_NE(record.find("von_mises"), std::string::npos);
  EXPECT_NE(record.find("single_patch_0000.1.vtu"), std::string::npos);
}

