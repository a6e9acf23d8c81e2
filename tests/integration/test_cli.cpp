// The depostress executable: exit codes, no output on bad input, the stress CSV interface,
// and a short end-to-end run.
#include "command_runner.h"
#include "golden/run_summary.h"
#include "io/hdf5_file.h"
#include "substrate/superposition.h"

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <csignal>
#include <cstdio>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace ds = depostress;
namespace fs = std::filesystem;

namespace {

int run(const std::string& args, std::string* output = nullptr) {
  return depostress::testing::run_command(std::string(DEPOSTRESS_EXE) + " " + args, output);
}

fs::path write(const std::string& name, const std::string& text) { return depostress::testing::write_temp(name, text); }

// The numeric rows of a stress CSV (the header line returned in `header`).
std::vector<std::vector<double>> csv_rows(const fs::path& path, std::string* header = nullptr) {
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  if (header) *header = line;
  std::vector<std::vector<double>> rows;
  while (std::getline(in, line)) {
    std::vector<double> v;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) v.push_back(std::stod(cell));
    rows.push_back(v);
  }
  return rows;
}

}  // namespace

TEST(Cli, BadScenesExitWithTwoAndCreateNothing) {
  const std::vector<std::pair<std::string, std::string>> cases{
      {"[[sources]]\ncount = 10\n[integrator]\nphii = 0.5\n", "integrator.phii"},
      {"[[sources]]\ncount = 0\n", "sources[0].count"},
      {"[[sources]]\ncount = 10\n[substrate]\npoisson = 0.7\n", "substrate.poisson"},
      {"[[sources]]\ncount = 10\n[integrator\n", "(syntax)"},
      {"[[sources]]\ncount = 100000\ncylinder_radius = 0.1\nz_min = 0.1\nz_max = 0.2\n", "sources[0].count"},
  };
  for (const auto& [text, key] : cases) {
    const fs::path scene = write("depostress_bad.toml", text);
    const fs::path out = depostress::testing::scratch_dir() / ("depostress_bad_out_" + std::to_string(::getpid()));
    fs::remove_all(out);
    std::string msg;
    EXPECT_EQ(run("validate " + scene.string(), &msg), 2) << msg;
    EXPECT_NE(msg.find(key), std::string::npos) << msg;
    EXPECT_EQ(run("run " + scene.string() + " -q -o " + out.string(), &msg), 2) << msg;
    EXPECT_NE(msg.find(key), std::string::npos) << msg;
    EXPECT_FALSE(fs::exists(out)) << "output created for a bad scene: " << key;
  }
  std::string msg;
  EXPECT_EQ(run("run " + write("depostress_ok.toml", "[[sources]]\ncount = 1\n").string() +
                    " --set integrator.phi=3 -q -o " + (depostress::testing::scratch_dir() / "never").string(),
                &msg),
            2);
  EXPECT_NE(msg.find("error: --set:1: integrator.phi"), std::string::npos) << msg;
  EXPECT_FALSE(fs::exists(depostress::testing::scratch_dir() / "never"));
}

TEST(Cli, StressCsvMatchesTheLibrary) {
  const fs::path loads = write("depostress_loads.csv", "x,y,fx,fy,fz\n0.0,0.0,0.5,0.0,10.0\n0.2,-0.1,0.0,-1.0,5.0\n");
  const fs::path points = write("depostress_points.csv", "x,y,z\n0.0,0.0,0.1\n0.3,0.2,0.25\n");
  const fs::path out = depostress::testing::scratch_dir() / (std::to_string(::getpid()) + "_stress.csv");
  ASSERT_EQ(run("stress --loads " + loads.string() + " --points " + points.string() + " --nu 0.25 -o " + out.string()), 0);
  std::string header;
  const auto rows = csv_rows(out, &header);
  EXPECT_EQ(header, "x,y,z,sxx,syy,szz,sxy,syz,szx,dev_norm,von_mises");
  ds::ContactLoads l(2);
  l[0].force = ds::Vec3(0.5, 0, 10);
  l[1].position = ds::Vec2(0.2, -0.1), l[1].force = ds::Vec3(0, -1, 5);
  const auto ref = ds::superpose_point_loads(l, {ds::Vec3(0, 0, 0.1), ds::Vec3(0.3, 0.2, 0.25)}, 0.25);
  ASSERT_EQ(rows.size(), ref.size());
  for (std::size_t k = 0; k < ref.size(); ++k) {
    const auto& s = ref[k];
    const auto& v = rows[k];
    ASSERT_EQ(v.size(), 11u);
    EXPECT_NEAR(v[3], s.xx, 1e-12 * std::abs(s.xx));
    EXPECT_NEAR(v[5], s.zz, 1e-12 * std::abs(s.zz));
    EXPECT_NEAR(v[8], s.zx, 1e-12 * std::abs(s.zx) + 1e-14);
    EXPECT_NEAR(v[9], ds::deviatoric_norm(s), 1e-12 * ds::deviatoric_norm(s));
  }
  // Bad CSV: named file, line and column; exit 2; no output file.
  fs::remove(out);
  std::string msg;
  const fs::path bad = write("depostress_badloads.csv", "x,y,fx,fy,fz\n0,0,0,0,abc\n");
  EXPECT_EQ(run("stress --loads " + bad.string() + " --points " + points.string() + " -o " + out.string(), &msg), 2);
  EXPECT_NE(msg.find(bad.string() + ":2: fz"), std::string::npos) << msg;
  EXPECT_FALSE(fs::exists(out));
  EXPECT_EQ(run("stress --loads " + loads.string() + " --points " + points.string() + " --kernel magic -o " + out.string()), 2);
}

TEST(Cli, ShortRunWritesFramesLoadsAndStress) {
  const fs::path scene = write("depostress_short.toml",
                               "[[sources]]\ncount = 50\ncylinder_radius = 0.2\nz_min = 0.06\nz_max = 0.6\n"
                               "[simulation]\nduration = 0.4\n[output]\nframe_interval = 0.1\n"
                               "[[output.planes]]\nname = \"top\"\ndepth = 0.05\nnx = 8\nny = 8\n"
                               "[output.volume]\nenabled = true\nnx = 4\nny = 4\nnz = 2\n");
  const fs::path out = depostress::testing::scratch_dir() / ("depostress_short_out_" + std::to_string(::getpid()));
  fs::remove_all(out);
  std::string msg;
  ASSERT_EQ(run("run " + scene.string() + " -q -o " + out.string(), &msg), 0) << msg;
  EXPECT_TRUE(fs::exists(out / "run.xdmf"));
  ds::h5::Handle f = ds::h5::open_file((out / "run.h5").string());
  for (const char* frame : {"frames/000000", "frames/000004"}) EXPECT_TRUE(ds::h5::exists(f.id(), frame)) << frame;
  EXPECT_FALSE(ds::h5::exists(f.id(), "frames/000005"));
  const auto force = ds::h5::read_doubles(f.id(), "frames/000004/contact_loads/force");
  ASSERT_FALSE(force.empty());
  for (std::size_t k = 2; k < force.size(); k += 3) EXPECT_GT(force[k], 0.0);  // presses into the substrate
  EXPECT_EQ(ds::h5::read_doubles(f.id(), "frames/000004/stress/top/dev_norm").size(), 64u);
  const auto vm = ds::h5::read_doubles(f.id(), "timeseries/volume_metric");
  ASSERT_EQ(vm.size(), 5u);
  EXPECT_EQ(vm[0], 0.0);
  EXPECT_GT(vm[4], 0.0);
  EXPECT_NE(msg.find("peak |s'| top"), std::string::npos) << msg;
}

TEST(Cli, VersionAndHelp) {
  std::string msg;
  EXPECT_EQ(run("--version", &msg), 0);
  EXPECT_NE(msg.find("depostress"), std::string::npos);
  EXPECT_EQ(run("run --help", &msg), 0);
  EXPECT_NE(msg.find("--set"), std::string::npos);
}

TEST(Cli, RealizationsWriteStatistics) {
  const fs::path scene = write("depostress_m3.toml",
                               "[[sources]]\ncount = 40\ncylinder_radius = 0.2\nz_min = 0.06\nz_max = 0.5\n"
                               "[simulation]\nduration = 0.3\n[output]\nframe_interval = 0.1\n"
                               "[[output.planes]]\nname = \"top\"\ndepth = 0.05\nnx = 6\nny = 6\n"
                               "[output.volume]\nenabled = true\nnx = 3\nny = 3\nnz = 2\n[realizations]\ncount = 3\n");
  const fs::path out = depostress::testing::scratch_dir() / ("depostress_m3_" + std::to_string(::getpid()));
  fs::remove_all(out);
  std::string msg;
  ASSERT_EQ(run("run " + scene.string() + " -q -o " + out.string(), &msg), 0) << msg;
  ds::h5::Handle f = ds::h5::open_file((out / "run.h5").string());
  EXPECT_TRUE(ds::h5::exists(f.id(), "realizations/0001/frames/000003"));
  EXPECT_TRUE(ds::h5::exists(f.id(), "realizations/0002/timeseries/volume_metric"));
  // Statistics over the three realizations, frame by frame.
  std::vector<std::vector<double>> metric{ds::h5::read_doubles(f.id(), "timeseries/volume_metric"),
                                          ds::h5::read_doubles(f.id(), "realizations/0001/timeseries/volume_metric"),
                                          ds::h5::read_doubles(f.id(), "realizations/0002/timeseries/volume_metric")};
  const auto mean = ds::h5::read_doubles(f.id(), "statistics/volume_metric_mean");
  const auto mx = ds::h5::read_doubles(f.id(), "statistics/volume_metric_max");
  const auto sd = ds::h5::read_doubles(f.id(), "statistics/volume_metric_std");
  const auto lo = ds::h5::read_doubles(f.id(), "statistics/volume_metric_ci95_low");
  const auto hi = ds::h5::read_doubles(f.id(), "statistics/volume_metric_ci95_high");
  ASSERT_EQ(mean.size(), 4u);
  for (std::size_t k = 0; k < mean.size(); ++k) {
    const double m = (metric[0][k] + metric[1][k] + metric[2][k]) / 3.0;
    EXPECT_NEAR(mean[k], m, 1e-12 * std::max(1.0, m));
    EXPECT_DOUBLE_EQ(mx[k], std::max({metric[0][k], metric[1][k], metric[2][k]}));
    double v = 0;
    for (const auto& r : metric) v += (r[k] - m) * (r[k] - m);
    EXPECT_NEAR(sd[k], std::sqrt(v / 2.0), 1e-9 * std::max(1.0, sd[k]));
    // 95 % band of the mean with Student's t, 2 degrees of freedom: 4.3027 s / sqrt(3).
    EXPECT_NEAR(hi[k] - mean[k], 4.3027 * sd[k] / std::sqrt(3.0), 1e-9 * std::max(1.0, sd[k]));
    EXPECT_NEAR(mean[k] - lo[k], 4.3027 * sd[k] / std::sqrt(3.0), 1e-9 * std::max(1.0, sd[k]));
  }
  EXPECT_NE(metric[0][3], metric[1][3]);  // independent seeds give different streams
  EXPECT_EQ(ds::h5::read_doubles(f.id(), "statistics/frames/000003/top/dev_norm_mean").size(), 36u);
}

TEST(Cli, NumericalFailureExitsWithThreeAndKeepsTheFramesWritten) {
  // A wall so stiff that no step above dt_min converges at the first impact.
  const fs::path scene = write("depostress_stiff.toml",
                               "[[sources]]\ncount = 1\ncylinder_radius = 0.0\nz_min = 0.2\nz_max = 0.2\n"
                               "velocity = [0.0, 0.0, -5.0]\n[substrate]\nkw = 1.0e16\n"
                               "[integrator]\ndt0 = 1.0e-3\ndt_lim = 1.0e-3\ndt_min = 5.0e-4\n"
                               "[simulation]\nduration = 0.2\n[output]\nframe_interval = 0.01\n");
  const fs::path out = depostress::testing::scratch_dir() / ("depostress_stiff_" + std::to_string(::getpid()));
  fs::remove_all(out);
  std::string msg;
  EXPECT_EQ(run("run " + scene.string() + " -q -o " + out.string(), &msg), 3) << msg;
  EXPECT_NE(msg.find("numerical failure: step"), std::string::npos) << msg;
  EXPECT_NE(msg.find("dt_min"), std::string::npos) << msg;
  ds::h5::Handle f = ds::h5::open_file((out / "run.h5").string());
  EXPECT_TRUE(ds::h5::exists(f.id(), "frames/000000"));
  EXPECT_TRUE(ds::h5::exists(f.id(), "frames/000002"));  // free fall frames before the impact
  EXPECT_TRUE(ds::h5::exists(f.id(), "timeseries/time"));
}

#include "substrate/patch_kernels.h"

TEST(Cli, StressPatchKernelUsesTheContactRadius) {
  const fs::path loads = write("depostress_ploads.csv", "x,y,fx,fy,fz,a\n0.0,0.0,0.0,0.0,10.0,0.01\n0.05,0.0,1.0,0.0,5.0,0.0\n");
  const fs::path points = write("depostress_ppoints.csv", "x,y,z\n0.0,0.0,0.002\n0.02,0.01,0.01\n");
  const fs::path out = depostress::testing::scratch_dir() / (std::to_string(::getpid()) + "_pstress.csv");
  ASSERT_EQ(run("stress --kernel patch --profile hertz --loads " + loads.string() + " --points " + points.string() +
                " -o " + out.string()),
            0);
  ds::ContactLoads l(2);
  l[0].force = ds::Vec3(0, 0, 10), l[0].contact_radius = 0.01;
  l[1].position = ds::Vec2(0.05, 0.0), l[1].force = ds::Vec3(1, 0, 5);
  ds::PatchKernelOptions o;
  o.profile = ds::PatchProfile::Hertz;
  const auto ref = ds::superpose_patch_loads(l, {ds::Vec3(0, 0, 0.002), ds::Vec3(0.02, 0.01, 0.01)}, 0.3, o);
  const auto rows = csv_rows(out);
  ASSERT_EQ(rows.size(), ref.size());
  for (std::size_t k = 0; k < ref.size(); ++k) EXPECT_NEAR(rows[k][5], ref[k].zz, 1e-12 * std::abs(ref[k].zz));
  std::string msg;
  const fs::path no_a = write("depostress_noa.csv", "x,y,fx,fy,fz\n0,0,0,0,1\n");
  EXPECT_EQ(run("stress --kernel patch --loads " + no_a.string() + " --points " + points.string() + " -o " + out.string(), &msg), 2);
  EXPECT_NE(msg.find(":1: a: missing column"), std::string::npos) << msg;
}

TEST(Cli, StressFromARunReproducesItsMapsAndSwitchesKernel) {
  const fs::path scene = write("depostress_from.toml",
                               "[[sources]]\ncount = 60\ncylinder_radius = 0.2\nz_min = 0.06\nz_max = 0.6\n"
                               "[simulation]\nduration = 0.4\n[output]\nframe_interval = 0.2\n"
                               "[[output.planes]]\nname = \"top\"\ndepth = 0.05\nx_min = -0.5\nx_max = 0.5\n"
                               "y_min = -0.5\ny_max = 0.5\nnx = 11\nny = 11\n");
  const fs::path out = depostress::testing::scratch_dir() / ("depostress_from_" + std::to_string(::getpid()));
  fs::remove_all(out);
  ASSERT_EQ(run("run " + scene.string() + " -q -o " + out.string()), 0);
  const std::string h5 = (out / "run.h5").string(), again = (out / "again.h5").string(), patch = (out / "patch.h5").string();
  std::string msg;
  ASSERT_EQ(run("stress --from " + h5 + " -o " + again, &msg), 0) << msg;
  ASSERT_EQ(run("stress --from " + h5 + " --kernel patch -o " + patch, &msg), 0) << msg;
  ds::h5::Handle a = ds::h5::open_file(h5), b = ds::h5::open_file(again), c = ds::h5::open_file(patch);
  const auto d0 = ds::h5::read_doubles(a.id(), "frames/000002/stress/top/dev_norm");
  const auto d1 = ds::h5::read_doubles(b.id(), "frames/000002/stress/top/dev_norm");
  const auto d2 = ds::h5::read_doubles(c.id(), "frames/000002/stress/top/dev_norm");
  ASSERT_EQ(d0.size(), 121u);
  double peak = 0, diff_patch = 0;
  for (std::size_t i = 0; i < d0.size(); ++i) {
    EXPECT_NEAR(d1[i], d0[i], 1e-12 * std::max(1.0, d0[i]));
    peak = std::max(peak, d0[i]), diff_patch = std::max(diff_patch, std::abs(d2[i] - d0[i]));
  }
  EXPECT_GT(peak, 0.0);
  EXPECT_GT(diff_patch, 1e-6 * peak);  // the patch kernel changes the map...
  EXPECT_LT(diff_patch, 0.2 * peak);   // ...but not beyond what a=mm contacts at 5 cm depth can
  EXPECT_EQ(run("stress --from " + h5 + " --loads x.csv --points y.csv -o z.h5"), 2);  // exclusive options
  // --sets keeps the named sets only; an unknown name is bad input and creates nothing.
  const std::string only = (out / "only.h5").string(), bad = (out / "bad.h5").string();
  ASSERT_EQ(run("stress --from " + h5 + " --sets top -o " + only, &msg), 0) << msg;
  ds::h5::Handle o = ds::h5::open_file(only);
  EXPECT_TRUE(ds::h5::exists(o.id(), "frames/000002/stress/top/dev_norm"));
  EXPECT_EQ(run("stress --from " + h5 + " --sets top,nope -o " + bad, &msg), 2);
  EXPECT_NE(msg.find("nope: no such evaluation set"), std::string::npos) << msg;
  EXPECT_FALSE(fs::exists(bad));
}

TEST(Cli, AnInterruptedRunKeepsItsFramesAndTheTimeSeriesUpToTheLastFrame) {
  // A run far too long to finish, stopped by SIGTERM (as `kill` or a batch system would) once a
  // few frames are on disk: exit 128 + 15, the file closed cleanly.
  const fs::path scene = write("depostress_killed.toml",
                               "[[sources]]\ncount = 200\ncylinder_radius = 0.3\nz_min = 0.06\nz_max = 1.5\n"
                               "[simulation]\nduration = 1000.0\n[output]\nframe_interval = 0.02\n"
                               "[[output.probes]]\nname = \"p\"\npoints = [[0.0, 0.0, 0.1]]\n");
  const fs::path out = depostress::testing::scratch_dir() / ("depostress_killed_" + std::to_string(::getpid()));
  fs::remove_all(out);
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    ::execl(DEPOSTRESS_EXE, DEPOSTRESS_EXE, "run", scene.c_str(), "-q", "-o", out.c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  // Wait until a few frames are on disk (~45 kB each with 200 particles), at most 60 s.
  bool enough = false;
  for (int k = 0; k < 600 && !enough; ++k) {
    ::usleep(100000);
    std::error_code ec;
    enough = fs::file_size(out / "run.h5", ec) > 200000 && !ec;
  }
  ::kill(child, SIGTERM);
  int status = 0;
  ::waitpid(child, &status, 0);
  ASSERT_TRUE(enough) << "the run did not write enough in 60 s";
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 128 + SIGTERM);
  EXPECT_TRUE(fs::exists(out / "run.xdmf"));
  ds::h5::Handle f = ds::h5::open_file((out / "run.h5").string());
  const auto frame_time = ds::h5::read_doubles(f.id(), "timeseries/frame_time");
  const auto time = ds::h5::read_doubles(f.id(), "timeseries/time");
  ASSERT_GE(frame_time.size(), 2u);
  // Every frame of the series is a frame group on disk, and the step series reaches that frame.
  char last[32];
  std::snprintf(last, sizeof last, "frames/%06zu", frame_time.size() - 1);
  EXPECT_TRUE(ds::h5::exists(f.id(), last)) << last;
  ASSERT_FALSE(time.empty());
  EXPECT_NEAR(time.back(), frame_time.back(), 1e-12);
  EXPECT_EQ(ds::h5::read_doubles(f.id(), "timeseries/peak_dev_norm_p").size(), frame_time.size());
  fs::remove_all(out);
}

// With two or more threads the stress of each frame is evaluated on a worker thread while the
// DEM goes on (frames queue, written in order); with one it is evaluated inline. Same numbers.
TEST(Cli, StressOnAWorkerThreadGivesTheInlineResults) {
  const fs::path scene = write("depostress_worker.toml",
                               "[[sources]]\ncount = 80\ncylinder_radius = 0.2\nz_min = 0.06\nz_max = 0.8\n"
                               "[simulation]\nduration = 0.5\n[output]\nframe_interval = 0.05\n"
                               "[[output.planes]]\nname = \"top\"\ndepth = 0.05\nnx = 40\nny = 40\n"
                               "[[output.lines]]\nname = \"axis\"\nstart = [0.0, 0.0, 0.02]\nend = [0.0, 0.0, 0.4]\nn = 9\n"
                               "[output.volume]\nenabled = true\nnx = 4\nny = 4\nnz = 2\n");
  const std::string tag = std::to_string(::getpid());
  const fs::path inline_out = depostress::testing::scratch_dir() / ("depostress_inline_" + tag);
  const fs::path worker_out = depostress::testing::scratch_dir() / ("depostress_worker_" + tag);
  std::string msg;
  ASSERT_EQ(run("run " + scene.string() + " --threads 1 -o " + inline_out.string(), &msg), 0) << msg;
  EXPECT_EQ(msg.find("on a second thread"), std::string::npos) << msg;
  ASSERT_EQ(run("run " + scene.string() + " --threads 2 -o " + worker_out.string(), &msg), 0) << msg;
  EXPECT_NE(msg.find("on a second thread"), std::string::npos) << msg;
  ds::h5::Handle a = ds::h5::open_file((inline_out / "run.h5").string());
  ds::h5::Handle b = ds::h5::open_file((worker_out / "run.h5").string());
  EXPECT_EQ(ds::h5::read_doubles(a.id(), "timeseries/volume_metric"), ds::h5::read_doubles(b.id(), "timeseries/volume_metric"));
  EXPECT_EQ(ds::h5::read_doubles(a.id(), "timeseries/time"), ds::h5::read_doubles(b.id(), "timeseries/time"));
  double peak = 0.0;
  for (int f = 0; f <= 10; ++f) {
    char frame[32];
    std::snprintf(frame, sizeof frame, "frames/%06d", f);
    for (const char* set : {"top", "axis"}) {
      const std::string path = std::string(frame) + "/stress/" + set + "/dev_norm";
      ASSERT_TRUE(ds::h5::exists(b.id(), path)) << path;
      const auto da = ds::h5::read_doubles(a.id(), path), db = ds::h5::read_doubles(b.id(), path);
      EXPECT_EQ(da, db) << path;
      for (double v : da) peak = std::max(peak, v);
    }
  }
  EXPECT_GT(peak, 0.0);  // the frames carry stress, so the comparison means something
  fs::remove_all(inline_out), fs::remove_all(worker_out);
}

TEST(Cli, LoadModelIsStoredAndStressFromFollowsIt) {
  // The run stores /load_model; stress --from reuses it unless told otherwise: the normal-only
  // maps come back bit for bit, --components all adds the Cerruti fields, and a surface plane
  // (depth 0) is evaluated with the patch kernel's closed forms.
  const fs::path scene = write("depostress_model.toml",
                               "[[sources]]\ncount = 60\ncylinder_radius = 0.2\nz_min = 0.06\nz_max = 0.6\n"
                               "velocity = [0.3, 0.0, -1.0]\n"
                               "[simulation]\nduration = 0.4\n[output]\nframe_interval = 0.2\nload_components = \"normal\"\n"
                               "[[output.planes]]\nname = \"top\"\ndepth = 0.05\nx_min = -0.5\nx_max = 0.5\n"
                               "y_min = -0.5\ny_max = 0.5\nnx = 11\nny = 11\n");
  const fs::path out = depostress::testing::scratch_dir() / ("depostress_model_" + std::to_string(::getpid()));
  fs::remove_all(out);
  ASSERT_EQ(run("run " + scene.string() + " -q -o " + out.string()), 0);
  const std::string h5 = (out / "run.h5").string(), again = (out / "again.h5").string(), all = (out / "all.h5").string(),
                    surface = (out / "surface.h5").string();
  std::string msg;
  ASSERT_EQ(run("stress --from " + h5 + " -o " + again, &msg), 0) << msg;
  EXPECT_NE(msg.find("normal load components"), std::string::npos) << msg;
  ASSERT_EQ(run("stress --from " + h5 + " --components all -o " + all, &msg), 0) << msg;
  ASSERT_EQ(run("stress --from " + h5 + " --kernel patch --set output.planes[0].depth=0.0 -o " + surface, &msg), 0) << msg;
  ds::h5::Handle a = ds::h5::open_file(h5), b = ds::h5::open_file(again), c = ds::h5::open_file(all),
                 d = ds::h5::open_file(surface);
  ds::h5::Handle model = ds::h5::open_group(a.id(), "load_model");
  EXPECT_EQ(ds::h5::read_attribute_string(model.id(), "components"), "normal");
  EXPECT_EQ(ds::h5::read_attribute_string(model.id(), "kernel"), "point");
  // How far to trust the set: the point kernel's expected error at its depth, stored on the set.
  ds::h5::Handle top_set = ds::h5::open_group(a.id(), "sets/top");
  const double pk = ds::h5::read_attribute_double(top_set.id(), "validity_point_kernel_error");
  EXPECT_GT(pk, 0.0);
  EXPECT_LT(pk, 1.0);
  ds::h5::Handle all_model = ds::h5::open_group(c.id(), "load_model");
  EXPECT_EQ(ds::h5::read_attribute_string(all_model.id(), "components"), "all");
  const auto t0 = ds::h5::read_doubles(a.id(), "frames/000002/stress/top/tensor");
  const auto t1 = ds::h5::read_doubles(b.id(), "frames/000002/stress/top/tensor");
  const auto t2 = ds::h5::read_doubles(c.id(), "frames/000002/stress/top/tensor");
  ASSERT_EQ(t0.size(), 6u * 121u);
  double peak = 0, diff_all = 0;
  for (std::size_t i = 0; i < t0.size(); ++i) {
    EXPECT_EQ(t1[i], t0[i]);
    peak = std::max(peak, std::abs(t0[i])), diff_all = std::max(diff_all, std::abs(t2[i] - t0[i]));
  }
  EXPECT_GT(peak, 0.0);
  EXPECT_GT(diff_all, 1e-9 * peak);  // the sliding stream carries tangential loads
  // The surface map: sigma_zz is -p inside a contact disc and 0 outside every disc.
  const auto s = ds::h5::read_doubles(d.id(), "frames/000002/stress/top/tensor");
  const auto points = ds::h5::read_doubles(d.id(), "sets/top/points");
  EXPECT_EQ(points[2], 0.0);
  const auto loads = ds::h5::read_doubles(a.id(), "frames/000002/contact_loads/position");
  const auto radius = ds::h5::read_doubles(a.id(), "frames/000002/contact_loads/contact_radius");
  for (std::size_t k = 0; k < 121; ++k) {
    bool inside = false;
    for (std::size_t m = 0; m < radius.size(); ++m)
      inside |= std::hypot(points[3 * k] - loads[2 * m], points[3 * k + 1] - loads[2 * m + 1]) < radius[m];
    if (!inside) {
      EXPECT_EQ(s[6 * k + 2], 0.0) << k;
    }
    for (int c6 = 0; c6 < 6; ++c6) EXPECT_TRUE(std::isfinite(s[6 * k + c6]));
  }
  // Depth 0 with the point kernel or with tangential components is bad input, and creates nothing.
  const std::string bad = (out / "bad.h5").string();
  EXPECT_EQ(run("stress --from " + h5 + " --set output.planes[0].depth=0.0 -o " + bad, &msg), 2);
  EXPECT_NE(msg.find("output.planes[0].depth"), std::string::npos) << msg;
  EXPECT_EQ(run("stress --from " + h5 + " --kernel patch --components all --set output.planes[0].depth=0.0 -o " + bad), 2);
  EXPECT_FALSE(fs::exists(bad));
}

TEST(Cli, StressCsvNormalComponentsAndTheSurface) {
  const fs::path loads = write("depostress_loads_n.csv", "x,y,fx,fy,fz,a\n0.0,0.0,0.5,0.0,10.0,0.01\n");
  const fs::path points = write("depostress_points_n.csv", "x,y,z\n0.0,0.0,0.0\n0.02,0.0,0.0\n");
  const fs::path out = depostress::testing::scratch_dir() / (std::to_string(::getpid()) + "_surface.csv");
  std::string msg;
  ASSERT_EQ(run("stress --loads " + loads.string() + " --points " + points.string() +
                    " --kernel patch --components normal -o " + out.string(), &msg),
            0)
      << msg;
  const auto rows = csv_rows(out);
  ASSERT_EQ(rows.size(), 2u);
  const double p = 10.0 / (M_PI * 1e-4);
  EXPECT_NEAR(rows[0][5], -p, 1e-9 * p);                        // szz = -p at the centre
  EXPECT_NEAR(rows[1][3], 0.4 * p * 1e-4 / (2 * 4e-4), 1e-9 * p);  // sxx = (1 - 2 nu) p a^2 / (2 r^2) at r = 2a
  // Depth 0 without the patch kernel and normal components: exit 2 naming the file, line and column.
  fs::remove(out);
  EXPECT_EQ(run("stress --loads " + loads.string() + " --points " + points.string() + " --kernel patch -o " + out.string(), &msg), 2);
  EXPECT_NE(msg.find(points.string() + ":2: z"), std::string::npos) << msg;
  EXPECT_FALSE(fs::exists(out));
}

TEST(Cli, EarlierResultsAreNeverReplacedWithoutOverwrite) {
  const fs::path scene = write("depostress_again.toml",
                               "[[sources]]\ncount = 20\ncylinder_radius = 0.2\nz_min = 0.06\nz_max = 0.4\n"
                               "[simulation]\nduration = 0.1\n[output]\nframe_interval = 0.05\n");
  const fs::path out = depostress::testing::scratch_dir() / ("depostress_again_" + std::to_string(::getpid()));
  fs::remove_all(out);
  std::string msg;
  ASSERT_EQ(run("run " + scene.string() + " -q -o " + out.string(), &msg), 0) << msg;
  const auto stamp = fs::last_write_time(out / "run.h5");
  const auto size = fs::file_size(out / "run.h5");
  // A repeated command: refused, naming the folder and the way out; the earlier run untouched.
  EXPECT_EQ(run("run " + scene.string() + " -q -o " + out.string(), &msg), 2);
  EXPECT_NE(msg.find("error: " + out.string() + ":0: -o: holds the results of an earlier run (run.h5, run.xdmf); "
                     "give --overwrite"), std::string::npos) << msg;
  EXPECT_EQ(fs::last_write_time(out / "run.h5"), stamp);
  EXPECT_EQ(fs::file_size(out / "run.h5"), size);
  ASSERT_EQ(run("run " + scene.string() + " -q --overwrite -o " + out.string(), &msg), 0) << msg;
  // stress --from and stress CSV outputs: the same rule.
  const std::string h5 = (out / "run.h5").string(), again = (out / "again.h5").string();
  ASSERT_EQ(run("stress --from " + h5 + " -o " + again, &msg), 0) << msg;
  EXPECT_EQ(run("stress --from " + h5 + " -o " + again, &msg), 2);
  EXPECT_NE(msg.find(again + ":0: -o: exists; give --overwrite"), std::string::npos) << msg;
  EXPECT_EQ(run("stress --from " + h5 + " --overwrite -o " + again, &msg), 0) << msg;
  // Unwritable or impossible outputs are bad input naming the path (exit 2), and create nothing.
  EXPECT_EQ(run("run " + scene.string() + " -q -o /proc/depostress_x", &msg), 2);
  EXPECT_NE(msg.find("error: /proc/depostress_x:0: -o: cannot create the output folder"), std::string::npos) << msg;
  EXPECT_EQ(run("stress --from " + h5 + " -o /nonexistent_dir/x.h5", &msg), 2);
  EXPECT_NE(msg.find("/nonexistent_dir/x.h5:0: -o: its folder /nonexistent_dir does not exist"), std::string::npos) << msg;
  EXPECT_EQ(run("run " + scene.string() + " -q -o " + h5, &msg), 2);  // a file where a folder goes
  EXPECT_NE(msg.find("exists and is not a folder"), std::string::npos) << msg;
}

#include "substrate/layer_kernels.h"

TEST(Cli, StressCsvOnALayer) {
  const fs::path loads = write("depostress_lloads.csv", "x,y,fx,fy,fz,a\n0.0,0.0,0.0,0.0,10.0,0.01\n0.05,0.0,0.5,0.0,5.0,0.0\n");
  const fs::path points = write("depostress_lpoints.csv", "x,y,z\n0.0,0.0,0.05\n0.02,0.01,0.1\n");
  const fs::path out = depostress::testing::scratch_dir() / (std::to_string(::getpid()) + "_layer.csv");
  std::string msg;
  ASSERT_EQ(run("stress --loads " + loads.string() + " --points " + points.string() +
                    " --substrate layer --thickness 0.1 --base bonded -o " + out.string(), &msg),
            0)
      << msg;
  // The point kernel on CSV points takes the substrate model's point method, the one of a run's
  // lines and probes (the tabulated correction): equal to it to 1e-12, and to the Hankel
  // quadrature within the table's stated 1e-5 F / H^2.
  ds::ContactLoads l(2);
  l[0].force = ds::Vec3(0, 0, 10);
  l[1].position = ds::Vec2(0.05, 0.0), l[1].force = ds::Vec3(0.5, 0, 5);
  const ds::LayerSpec layer{0.1, 0.3, ds::LayerSpec::Base::Bonded};
  const std::vector<ds::Vec3> at{ds::Vec3(0, 0, 0.05), ds::Vec3(0.02, 0.01, 0.1)};
  const ds::LayerCorrectionTable table(layer, /*tangential =*/true);
  const auto ref = ds::superpose_layer_loads_tabulated(l, at, table);
  const auto hankel = ds::superpose_layer_loads(l, at, ds::PatchProfile::Uniform, layer);
  const auto rows = csv_rows(out);
  ASSERT_EQ(rows.size(), ref.size());
  for (std::size_t k = 0; k < ref.size(); ++k) {
    EXPECT_NEAR(rows[k][5], ref[k].zz, 1e-12 * std::abs(ref[k].zz));
    EXPECT_NEAR(rows[k][3], ref[k].xx, 1e-12 * std::abs(ref[k].xx));
    EXPECT_NEAR(rows[k][5], hankel[k].zz, 1e-5 * 15.0 / (0.1 * 0.1));
  }
  // A point below the base, a missing thickness, a smooth base with tangential loads: exit 2.
  const fs::path deep = write("depostress_ldeep.csv", "x,y,z\n0.0,0.0,0.2\n");
  fs::remove(out);
  EXPECT_EQ(run("stress --loads " + loads.string() + " --points " + deep.string() + " --substrate layer --thickness 0.1 -o " +
                out.string(), &msg), 2);
  EXPECT_NE(msg.find(deep.string() + ":2: z: depth"), std::string::npos) << msg;
  EXPECT_NE(msg.find("lies below the rigid base"), std::string::npos) << msg;
  EXPECT_EQ(run("stress --loads " + loads.string() + " --points " + points.string() + " --substrate layer -o " + out.string(), &msg), 2);
  EXPECT_NE(msg.find("--thickness"), std::string::npos) << msg;
  EXPECT_EQ(run("stress --loads " + loads.string() + " --points " + points.string() +
                " --substrate layer --thickness 0.1 --base smooth -o " + out.string(), &msg), 2);
  EXPECT_NE(msg.find("would slide"), std::string::npos) << msg;
  EXPECT_FALSE(fs::exists(out));
  // Tangential columns that are all zero are no tangential loads: a smooth base takes them.
  const fs::path normal = write("depostress_lnormal.csv", "x,y,fx,fy,fz,a\n0.0,0.0,0.0,0.0,10.0,0.01\n");
  EXPECT_EQ(run("stress --loads " + normal.string() + " --points " + points.string() +
                " --kernel patch --substrate layer --thickness 0.1 --base smooth -o " + out.string(), &msg), 0)
      << msg;
  fs::remove(out);
}

namespace {
// Largest |a - b| of two datasets relative to the largest |b| (0 for two zero datasets).
double relative_gap(const std::vector<double>& a, const std::vector<double>& b) {
  EXPECT_EQ(a.size(), b.size());
  double gap = 0.0, scale = 0.0;
  for (std::size_t i = 0; i < std::min(a.size(), b.size()); ++i)
    gap = std::max(gap, std::abs(a[i] - b[i])), scale = std::max(scale, std::abs(b[i]));
  return scale > 0.0 ? gap / scale : gap;
}
}  // namespace

namespace {
// A golden replay's text summary (tests/golden/README.md): the stored one is the summary of the
// stored run file (they are regenerated together, so a change to the file shows in review), and
// a fresh run's summary has the same lines with every number within 1e-6 of the line's largest
// |number| (the tolerance of Cli.GoldenReplay, for every dataset and attribute). String lines
// (the scene, the scene file's path) are compared for the stored file only.
void expect_golden_summary(const std::string& stem, const fs::path& fresh) {
  namespace dt = depostress::testing;
  const std::string golden = std::string(DEPOSTRESS_SOURCE_DIR) + "/tests/golden/";
  const std::vector<dt::SummaryEntry> stored = dt::summarize_run_file(golden + stem + "_run.h5");
  ASSERT_FALSE(stored.empty()) << golden + stem + "_run.h5";
  std::ifstream in(golden + stem + "_run.txt");
  ASSERT_TRUE(in) << golden + stem + "_run.txt";
  std::stringstream text;
  text << in.rdbuf();
  const std::string expected = dt::summary_text(stored);
  if (text.str() != expected) {
    std::istringstream a(text.str()), b(expected);
    std::string la, lb;
    int line = 0;
    while (std::getline(a, la) && std::getline(b, lb) && la == lb) ++line;
    ADD_FAILURE() << stem << "_run.txt is not the summary of " << stem << "_run.h5 (regenerate both: tests/golden/README.md); "
                  << "first difference at line " << line + 1 << ":\n  " << stem << "_run.txt: " << la << "\n  summary of "
                  << stem << "_run.h5: " << lb;
  }
  const std::vector<dt::SummaryEntry> now = dt::summarize_run_file(fresh.string());
  ASSERT_EQ(now.size(), stored.size()) << "the fresh run holds other objects than " << stem << "_run.h5";
  int numbers = 0;
  for (std::size_t k = 0; k < now.size(); ++k) {
    ASSERT_EQ(now[k].key, stored[k].key);
    ASSERT_EQ(now[k].numbers.size(), stored[k].numbers.size()) << now[k].key;
    double scale = 0.0;
    for (const double x : stored[k].numbers) scale = std::max(scale, std::abs(x));
    for (std::size_t i = 0; i < now[k].numbers.size(); ++i, ++numbers)
      EXPECT_LE(std::abs(now[k].numbers[i] - stored[k].numbers[i]), 1e-6 * scale)
          << now[k].key << " number " << i << ": " << now[k].numbers[i] << " vs stored " << stored[k].numbers[i];
  }
  EXPECT_GT(numbers, 100);
}
}  // namespace

TEST(Cli, GoldenReplay) {
  // tests/golden/small.toml run again and compared with its stored run.h5: particles, contact
  // loads, stresses and the series of every frame. On the toolchain that wrote it the run is
  // bit-identical; the tolerance 1e-6 of each dataset's largest value leaves room for another
  // CPU's SIMD path (FMA or not) over these 0.3 s (40 spheres, 1200 steps) and still catches a
  // change to the physics: K_p changed by 1e-6 moves the positions by 4.6e-6, the maps by 9.7e-5
  // and (24) by 1.6e-4 of their peaks. Regenerate as the scene file says.
  const std::string golden = std::string(DEPOSTRESS_SOURCE_DIR) + "/tests/golden/";
  const fs::path out = depostress::testing::scratch_dir() / ("depostress_golden_" + std::to_string(::getpid()));
  fs::remove_all(out);
  std::string msg;
  ASSERT_EQ(run("run " + golden + "small.toml -q -o " + out.string(), &msg), 0) << msg;
  ds::h5::Handle a = ds::h5::open_file((out / "run.h5").string()), b = ds::h5::open_file(golden + "small_run.h5");
  int compared = 0;
  for (int frame = 0; frame <= 6; ++frame) {
    char name[32];
    std::snprintf(name, sizeof name, "frames/%06d/", frame);
    for (const std::string d : {"particles/position", "particles/velocity", "particles/angular_velocity",
                                "contact_loads/force", "contact_loads/position", "contact_loads/contact_radius",
                                "stress/top/tensor", "stress/axis/tensor"}) {
      const std::string path = name + d;
      ASSERT_TRUE(ds::h5::exists(b.id(), path)) << path;
      EXPECT_LT(relative_gap(ds::h5::read_doubles(a.id(), path), ds::h5::read_doubles(b.id(), path)), 1e-6) << path;
      ++compared;
    }
  }
  for (const std::string d : {"timeseries/kinetic_energy", "timeseries/dt", "timeseries/volume_metric",
                              "timeseries/substrate_force", "timeseries/peak_dev_norm_top"}) {
    EXPECT_LT(relative_gap(ds::h5::read_doubles(a.id(), d), ds::h5::read_doubles(b.id(), d)), 1e-6) << d;
    ++compared;
  }
  EXPECT_EQ(compared, 61);
  EXPECT_GT(ds::h5::read_doubles(b.id(), "timeseries/n_pair_contacts").back(), 0.0);  // the replay has contacts
  expect_golden_summary("small", out / "run.h5");  // and every other dataset and attribute
}


// tests/golden/layer_fft.toml: a plane by FFT of patch loads (all three components) on the layer
// model, whose correction planes are FFTs too, and a line by the Hankel integrals.
TEST(Cli, GoldenReplayLayerFft) {
  const fs::path out = depostress::testing::scratch_dir() / "golden_layer_fft";
  std::string msg;
  ASSERT_EQ(run("run " + std::string(DEPOSTRESS_SOURCE_DIR) + "/tests/golden/layer_fft.toml -q -o " + out.string(), &msg),
            0)
      << msg;
  ds::h5::Handle f = ds::h5::open_file((out / "run.h5").string());
  ds::h5::Handle model = ds::h5::open_group(f.id(), "load_model");
  EXPECT_EQ(ds::h5::read_attribute_string(model.id(), "substrate"), "layer");
  EXPECT_EQ(ds::h5::read_attribute_string(model.id(), "kernel"), "patch");
  // Loads on the surface, and tangential ones among them (the "all" components reach the maps).
  const std::vector<double> force = ds::h5::read_doubles(f.id(), "frames/000002/contact_loads/force");
  ASSERT_GE(force.size(), 3u);
  double tangential = 0.0;
  for (std::size_t k = 0; k + 2 < force.size(); k += 3) tangential = std::max(tangential, std::abs(force[k]));
  EXPECT_GT(tangential, 0.0);
  expect_golden_summary("layer_fft", out / "run.h5");
}
