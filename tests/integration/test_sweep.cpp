// `depostress sweep`: a 2x2 grid x 2 realizations run by one process and by `mpirun -np 2` gives
// the same summary; the summary statistics are those of the task records; bad sweep files exit 2
// and create nothing; a failing task is reported while the others finish.
#include "command_runner.h"
#include "io/hdf5_file.h"
#include "temp_dir.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

namespace ds = depostress;
namespace fs = std::filesystem;
using ds::testing::run_command;
using ds::testing::write_temp;

namespace {

const char* kScene =
    "[[sources]]\ncount = 30\ncylinder_radius = 0.2\nz_min = 0.06\nz_max = 0.4\n"
    "[simulation]\nduration = 0.3\nseed = 11\n[output]\nframe_interval = 0.1\nparticles = false\n"
    "[[output.planes]]\nname = \"top\"\ndepth = 0.05\nnx = 6\nny = 6\n"
    "[[output.lines]]\nname = \"axis\"\nstart = [0.0, 0.0, 0.01]\nend = [0.0, 0.0, 0.3]\nn = 5\n"
    "[output.volume]\nenabled = true\nnx = 3\nny = 3\nnz = 2\n";

std::string sweep_text(const std::string& scene, const std::string& extra = "") {
  return "scene = \"" + scene + "\"\nrealizations = 2\n[fixed]\n\"simulation.duration\" = 0.25\n" +
         "[[parameter]]\nkey = \"substrate.poisson\"\nvalues = [0.2, 0.35]\n"
         "[[parameter]]\nkey = \"sources[0].cylinder_radius\"\nvalues = [0.2, 0.25]\n" + extra;
}

// CSV rows as maps column -> text.
std::vector<std::map<std::string, std::string>> read_csv(const fs::path& path) {
  std::ifstream in(path);
  std::string line;
  std::vector<std::string> header;
  std::vector<std::map<std::string, std::string>> rows;
  auto split = [](const std::string& l) {
    std::vector<std::string> out;
    std::string cell;
    bool quoted = false;
    for (char c : l) {
      if (c == '"') quoted = !quoted;
      else if (c == ',' && !quoted) out.push_back(cell), cell.clear();
      else cell += c;
    }
    out.push_back(cell);
    return out;
  };
  std::getline(in, line);
  header = split(line);
  while (std::getline(in, line)) {
    const auto cells = split(line);
    std::map<std::string, std::string> row;
    for (std::size_t k = 0; k < header.size() && k < cells.size(); ++k) row[header[k]] = cells[k];
    rows.push_back(row);
  }
  return rows;
}

fs::path fresh_dir(const std::string& tag) {
  const fs::path d = depostress::testing::scratch_dir() / ("depostress_sweep_" + tag + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  return d;
}

}  // namespace

TEST(Sweep, TwoRanksGiveTheSerialSummary) {
  const fs::path scene = write_temp("sweep_scene.toml", kScene);
  const fs::path sweep = write_temp("sweep_2x2.toml", sweep_text(scene.string()));
  const fs::path one = fresh_dir("np1"), two = fresh_dir("np2");
  std::string msg;
  ASSERT_EQ(run_command(std::string(DEPOSTRESS_EXE) + " sweep " + sweep.string() + " --no-plot -o " + one.string(), &msg), 0)
      << msg;
  EXPECT_NE(msg.find("8 task(s) on 1 rank(s)"), std::string::npos) << msg;
  ASSERT_EQ(run_command(std::string(DEPOSTRESS_MPIEXEC) + " " + DEPOSTRESS_MPIEXEC_FLAGS + " -np 2 " + DEPOSTRESS_EXE +
                            " sweep " + sweep.string() + " --no-plot -o " + two.string(),
                        &msg),
            0)
      << msg;
  EXPECT_NE(msg.find("8 task(s) on 2 rank(s)"), std::string::npos) << msg;

  const auto a = read_csv(one / "summary.csv"), b = read_csv(two / "summary.csv");
  ASSERT_EQ(a.size(), 4u);
  ASSERT_EQ(b.size(), 4u);
  // Grid order: the last parameter varies fastest.
  EXPECT_EQ(a[1].at("substrate.poisson"), "0.2");
  EXPECT_EQ(a[1].at("sources[0].cylinder_radius"), "0.25");
  EXPECT_EQ(a[2].at("substrate.poisson"), "0.35");
  for (std::size_t p = 0; p < 4; ++p)
    for (const char* col : {"volume_metric_mean", "volume_metric_std", "volume_metric_max", "peak_dev_top_mean",
                            "peak_dev_top_max", "peak_dev_axis_std", "realizations_ok"}) {
      const double x = std::stod(a[p].at(col)), y = std::stod(b[p].at(col));
      EXPECT_NEAR(x, y, 1e-12 * std::abs(x)) << "point " << p << " " << col;
    }
  // Both ranks did work; every task wrote its own run.h5.
  const auto tasks = read_csv(two / "tasks.csv");
  ASSERT_EQ(tasks.size(), 8u);
  int on_rank1 = 0;
  for (const auto& t : tasks) {
    on_rank1 += t.at("rank") == "1";
    EXPECT_EQ(t.at("status"), "0");
    EXPECT_TRUE(fs::exists(two / t.at("run"))) << t.at("run");
  }
  EXPECT_EQ(on_rank1, 4);
  EXPECT_TRUE(fs::exists(two / "summary.h5"));
  fs::remove_all(one), fs::remove_all(two);
}

TEST(Sweep, SummaryIsTheStatisticsOfTheTasksAndTaskSeedsMatchAStandaloneRun) {
  const fs::path scene = write_temp("sweep_scene_s.toml", kScene);
  const fs::path sweep = write_temp("sweep_stats.toml", sweep_text(scene.string()));
  const fs::path out = fresh_dir("stats");
  std::string msg;
  ASSERT_EQ(run_command(std::string(DEPOSTRESS_EXE) + " sweep " + sweep.string() + " --no-plot -o " + out.string(), &msg), 0)
      << msg;
  // The same command again is refused (the summary stays), --overwrite replaces it.
  const auto stamp = fs::last_write_time(out / "summary.csv");
  EXPECT_EQ(run_command(std::string(DEPOSTRESS_EXE) + " sweep " + sweep.string() + " --no-plot -o " + out.string(), &msg), 2);
  EXPECT_NE(msg.find(":0: -o: holds the results of an earlier run (summary.csv, summary.h5, tasks.csv)"), std::string::npos)
      << msg;
  EXPECT_EQ(fs::last_write_time(out / "summary.csv"), stamp);
  ASSERT_EQ(run_command(std::string(DEPOSTRESS_EXE) + " sweep " + sweep.string() + " --no-plot --overwrite -o " +
                            out.string(), &msg),
            0)
      << msg;
  const auto summary = read_csv(out / "summary.csv");
  const auto tasks = read_csv(out / "tasks.csv");
  for (std::size_t p = 0; p < summary.size(); ++p) {
    std::vector<double> m;
    for (const auto& t : tasks)
      if (std::stoul(t.at("point")) == p) m.push_back(std::stod(t.at("volume_metric")));
    ASSERT_EQ(m.size(), 2u);
    const double mean = 0.5 * (m[0] + m[1]), sd = std::abs(m[0] - m[1]) / std::sqrt(2.0);
    EXPECT_NEAR(std::stod(summary[p].at("volume_metric_mean")), mean, 1e-9 * mean);
    EXPECT_NEAR(std::stod(summary[p].at("volume_metric_std")), sd, 1e-9 * mean);
    EXPECT_DOUBLE_EQ(std::stod(summary[p].at("volume_metric_max")), std::max(m[0], m[1]));
    EXPECT_NE(m[0], m[1]);  // two seeds, two streams
  }
  // Task (point 3, realization 1) is realization 1 of the standalone run of point 3's scene.
  const fs::path alone = fresh_dir("alone");
  ASSERT_EQ(run_command(std::string(DEPOSTRESS_EXE) + " run " + scene.string() +
                            " -q --set simulation.duration=0.25 --set substrate.poisson=0.35"
                            " --set sources[0].cylinder_radius=0.25 --set realizations.count=2 -o " + alone.string(),
                        &msg),
            0)
      << msg;
  ds::h5::Handle f = ds::h5::open_file((alone / "run.h5").string());
  const auto metric = ds::h5::read_doubles(f.id(), "realizations/0001/timeseries/volume_metric");
  double peak = 0;
  for (double v : metric) peak = std::max(peak, v);
  for (const auto& t : tasks)
    if (t.at("point") == "3" && t.at("realization") == "1") {
      EXPECT_EQ(t.at("seed"), "12");
      EXPECT_NEAR(std::stod(t.at("volume_metric")), peak, 1e-12 * peak);
    }
  fs::remove_all(out), fs::remove_all(alone);
}

TEST(Sweep, BadSweepFilesExitWithTwoAndCreateNothing) {
  const fs::path scene = write_temp("sweep_scene_b.toml", kScene);
  const std::vector<std::pair<std::string, std::string>> cases{
      {"realisations = 3\n" + sweep_text(scene.string()), "realisations: unknown key (did you mean 'realizations'?)"},
      {"scene = \"/nonexistent/scene.toml\"\n[[parameter]]\nkey = \"substrate.poisson\"\nvalues = [0.2]\n", "scene: cannot open"},
      {"scene = \"" + scene.string() + "\"\n[[parameter]]\nkey = \"substrate.poisson\"\nvalues = []\n",
       "parameter[0].values: expected a non-empty array"},
      {"scene = \"" + scene.string() + "\"\ncombine = \"zip\"\n[[parameter]]\nkey = \"substrate.poisson\"\nvalues = [0.2, 0.3]\n"
       "[[parameter]]\nkey = \"substrate.youngs\"\nvalues = [1e9]\n", "needs lists of one length"},
      {"scene = \"" + scene.string() + "\"\n[[parameter]]\nkey = \"substrate.poisson\"\nvalues = [0.2, 0.7]\n",
       "point 1 (substrate.poisson = 0.7) makes a bad scene"},
      {"scene = \"" + scene.string() + "\"\n[[parameter]]\nkey = \"substrate.poison\"\nvalues = [0.2]\n", "substrate.poison"},
  };
  int k = 0;
  for (const auto& [text, expected] : cases) {
    const fs::path sweep = write_temp("bad_sweep_" + std::to_string(k++) + ".toml", text);
    const fs::path out = fresh_dir("bad");
    std::string msg;
    EXPECT_EQ(run_command(std::string(DEPOSTRESS_EXE) + " sweep " + sweep.string() + " --no-plot -o " + out.string(), &msg), 2)
        << text;
    EXPECT_NE(msg.find(expected), std::string::npos) << "expected '" << expected << "' in:\n" << msg;
    EXPECT_NE(msg.find(sweep.filename().string()), std::string::npos) << msg;
    EXPECT_FALSE(fs::exists(out)) << text;
  }
}

TEST(Sweep, AFailingTaskIsReportedAndTheOthersFinish) {
  // One particle dropped on a wall; at kw = 1e16 no step above dt_min converges (exit 3).
  const fs::path scene = write_temp("sweep_stiff.toml",
                                    "[[sources]]\ncount = 1\ncylinder_radius = 0.0\nz_min = 0.2\nz_max = 0.2\n"
                                    "velocity = [0.0, 0.0, -5.0]\n"
                                    "[integrator]\ndt0 = 1.0e-3\ndt_lim = 1.0e-3\ndt_min = 5.0e-4\n"
                                    "[simulation]\nduration = 0.2\n[output]\nframe_interval = 0.05\n"
                                    "[[output.probes]]\nname = \"p\"\npoints = [[0.0, 0.0, 0.1]]\n");
  const fs::path sweep = write_temp("sweep_fail.toml", "scene = \"" + scene.string() +
                                                           "\"\n[[parameter]]\nkey = \"substrate.kw\"\nvalues = [1.0e16, 1.0e5]\n");
  const fs::path out = fresh_dir("fail");
  std::string msg;
  EXPECT_EQ(run_command(std::string(DEPOSTRESS_EXE) + " sweep " + sweep.string() + " --no-plot -o " + out.string(), &msg), 3)
      << msg;
  EXPECT_NE(msg.find("1 task(s) failed"), std::string::npos) << msg;
  const auto tasks = read_csv(out / "tasks.csv");
  ASSERT_EQ(tasks.size(), 2u);
  EXPECT_EQ(tasks[0].at("status"), "3");
  EXPECT_NE(tasks[0].at("message").find("dt_min"), std::string::npos) << tasks[0].at("message");
  EXPECT_EQ(tasks[1].at("status"), "0");
  const auto summary = read_csv(out / "summary.csv");
  ASSERT_EQ(summary.size(), 2u);
  EXPECT_EQ(summary[0].at("realizations_failed"), "1");
  EXPECT_EQ(summary[0].at("peak_dev_p_mean"), "");  // no statistics without a successful realization
  EXPECT_GT(std::stod(summary[1].at("peak_dev_p_mean")), 0.0);
  fs::remove_all(out);
}
