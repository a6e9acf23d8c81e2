// Faults a long run meets (README "When things go wrong"), each made real: a full disk (a small
// tmpfs mounted here where the test runs as root), a file size limit (setrlimit RLIMIT_FSIZE in
// the child, as `ulimit -f`), the folder removed under the run, SIGTERM/SIGINT at seeded random
// moments, a second run on a folder in use, a scene too large for the machine's memory, and
// gravity that is not straight down. Nothing in the code under test is told that a fault is coming.
#include "dynamics/simulation.h"
#include "dynamics/stall_guard.h"
#include "integration/command_runner.h"
#include "integration/h5_compare.h"
#include "test_util.h"
#include "temp_dir.h"

#include <gtest/gtest.h>
#include <hdf5.h>
#include <fcntl.h>
#include <signal.h>
#include <sys/mount.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <optional>
#include <random>
#include <regex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

namespace fs = std::filesystem;
using depostress::testing::compare_run_files;
using depostress::testing::run_command;
using Clock = std::chrono::steady_clock;

namespace {

const std::string kExe = DEPOSTRESS_EXE;
const std::string kScene = std::string(DEPOSTRESS_SOURCE_DIR) + "/tests/integration/scenes/resume.toml";
const std::string kSmall = std::string(DEPOSTRESS_SOURCE_DIR) + "/tests/golden/small.toml";
const std::string kPaper = std::string(DEPOSTRESS_SOURCE_DIR) + "/paper_figures/scenes/zohdi2016.toml";

// A folder of this test in the process's scratch folder (temp_dir.h), removed by the destructor.
struct TestDir {
  fs::path path;
  explicit TestDir(const std::string& name)
      : path(depostress::testing::scratch_dir() / ("depostress_faults_" + std::to_string(::getpid()) + "_" + name)) {
    fs::remove_all(path);
    fs::create_directories(path);
  }
  ~TestDir() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
};

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

struct Child {
  pid_t pid = -1;
  fs::path log;
};

// The executable with `args`, its output in `log`; `fsize_limit` > 0 sets RLIMIT_FSIZE first.
Child spawn(const std::vector<std::string>& args, const fs::path& log, int threads = 1, rlim_t fsize_limit = 0,
            const std::vector<std::pair<std::string, std::string>>& env = {}) {
  Child c;
  c.log = log;
  c.pid = ::fork();
  if (c.pid == 0) {
    for (const auto& [key, value] : env) ::setenv(key.c_str(), value.c_str(), 1);
    if (fsize_limit > 0) {
      const rlimit r{fsize_limit, fsize_limit};
      ::setrlimit(RLIMIT_FSIZE, &r);
    }
    ::setenv("OMP_NUM_THREADS", std::to_string(threads).c_str(), 1);
    const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    ::dup2(fd, 1), ::dup2(fd, 2);
    std::vector<char*> argv{const_cast<char*>(kExe.c_str())};
    for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    ::execv(kExe.c_str(), argv.data());
    ::_exit(127);
  }
  return c;
}

// Exit code (128 + signal when killed by one); `usage` gets the child's resource use.
int wait_for(const Child& c, rusage* usage = nullptr) {
  int status = 0;
  rusage u{};
  ::wait4(c.pid, &status, 0, &u);
  if (usage) *usage = u;
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

bool wait_until(const std::function<bool()>& done, double seconds) {
  const auto end = Clock::now() + std::chrono::duration<double>(seconds);
  while (Clock::now() < end) {
    if (done()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  return done();
}

// What an interrupted run.h5 must still be: readable, every frame under /frames complete (contact
// loads and the stress of every set), and the frame series as long as the frames written.
struct RunFileCheck {
  bool opened = false;
  int frames = 0;
  long long series_frames = -1, steps = -1;
  std::vector<std::string> problems;
};
RunFileCheck check_run_file(const fs::path& p) {
  RunFileCheck c;
  const hid_t f = H5Fopen(p.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (f < 0) return c;
  c.opened = true;
  const auto rows = [&](const std::string& name) -> long long {
    if (H5Lexists(f, "timeseries", H5P_DEFAULT) <= 0 || H5Lexists(f, name.c_str(), H5P_DEFAULT) <= 0) return -1;
    const hid_t d = H5Dopen2(f, name.c_str(), H5P_DEFAULT), s = H5Dget_space(d);
    hsize_t dims[2] = {0, 0};
    H5Sget_simple_extent_dims(s, dims, nullptr);
    std::vector<double> data(dims[0] * (dims[1] ? dims[1] : 1));
    if (!data.empty() && H5Dread(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, data.data()) < 0)
      c.problems.push_back(name + " unreadable");
    H5Sclose(s), H5Dclose(d);
    return static_cast<long long>(dims[0]);
  };
  for (int k = 0;; ++k) {
    char name[32];
    std::snprintf(name, sizeof name, "frames/%06d", k);
    if (H5Lexists(f, "frames", H5P_DEFAULT) <= 0 || H5Lexists(f, name, H5P_DEFAULT) <= 0) break;
    for (const std::string part : {"/contact_loads/force", "/particles/position", "/stress/top/tensor", "/stress/axis/dev_norm"}) {
      const std::string ds = name + part;
      const hid_t d = H5Dopen2(f, ds.c_str(), H5P_DEFAULT);
      if (d < 0) {
        c.problems.push_back(ds + " missing");
        continue;
      }
      const hid_t s = H5Dget_space(d);
      std::vector<double> data(static_cast<std::size_t>(H5Sget_simple_extent_npoints(s)) + 1);
      if (H5Dread(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, data.data()) < 0) c.problems.push_back(ds + " unreadable");
      H5Sclose(s), H5Dclose(d);
    }
    c.frames = k + 1;
  }
  c.series_frames = rows("timeseries/frame_time");
  c.steps = rows("timeseries/time");
  H5Fclose(f);
  return c;
}

// A checkpoint that a resume can use: it opens and holds its state.
bool checkpoint_intact(const fs::path& dir) {
  const fs::path p = dir / "checkpoint.h5";
  if (!fs::exists(p)) return false;
  const hid_t f = H5Fopen(p.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (f < 0) return false;
  const bool ok = H5Lexists(f, "checkpoint", H5P_DEFAULT) > 0 && H5Lexists(f, "checkpoint/state", H5P_DEFAULT) > 0;
  H5Fclose(f);
  return ok;
}

std::string listed(const std::vector<std::string>& v) {
  std::string s;
  for (std::size_t k = 0; k < v.size() && k < 20; ++k) s += v[k] + "\n";
  return s;
}

// The uninterrupted run of the resume scene (its folder in `dir`).
fs::path whole_run(const fs::path& dir, int threads = 1) {
  const fs::path out = dir / ("whole_" + std::to_string(threads));
  EXPECT_EQ(wait_for(spawn({"run", kScene, "-o", out.string(), "-q"}, dir / "whole.log", threads)), 0) << slurp(dir / "whole.log");
  return out / "run.h5";
}

// After an output error: exit 4, one line naming a file in `out` and the system's reason, run.h5
// with complete frames and its series up to the last, the last checkpoint whole, no leftovers.
void expect_clean_output_error(int code, const std::string& log, const fs::path& out, const std::string& reason) {
  EXPECT_EQ(code, 4) << log;
  const std::regex line("error: " + out.string() + "/[a-z0-9_.]+: cannot write: " + reason);
  EXPECT_TRUE(std::regex_search(log, line)) << log;
  EXPECT_EQ(log.find("internal"), std::string::npos) << log;
  const RunFileCheck c = check_run_file(out / "run.h5");
  ASSERT_TRUE(c.opened) << "run.h5 does not open after the fault";
  EXPECT_TRUE(c.problems.empty()) << listed(c.problems);
  EXPECT_GE(c.frames, 1);
  EXPECT_EQ(c.series_frames, c.frames) << "the frame series must reach the last frame written";
  EXPECT_GE(c.steps, 1);
  EXPECT_TRUE(checkpoint_intact(out)) << "the last checkpoint must survive the fault";
  EXPECT_FALSE(fs::exists(out / "checkpoint.h5.tmp"));
  EXPECT_FALSE(fs::exists(out / "run.lock")) << "the run's lock is released";
}

// ---- a full disk ----------------------------------------------------------------------------------

// A tmpfs of `size` mounted at DIR/mnt while the test lasts (root only).
struct Tmpfs {
  fs::path at;
  bool mounted = false;
  std::string why_not;
  Tmpfs(const fs::path& dir, const std::string& size) : at(dir / "mnt") {
    if (::geteuid() != 0) {
      why_not = "mounting a tmpfs needs root (CI runs as root)";
      return;
    }
    fs::create_directories(at);
    if (::mount("tmpfs", at.c_str(), "tmpfs", 0, ("size=" + size).c_str()) != 0) {
      why_not = std::string("mount -t tmpfs failed: ") + std::strerror(errno);
      return;
    }
    mounted = true;
  }
  bool resize(const std::string& size) {
    return ::mount("tmpfs", at.c_str(), "tmpfs", MS_REMOUNT, ("size=" + size).c_str()) == 0;
  }
  ~Tmpfs() {
    if (mounted) ::umount2(at.c_str(), MNT_DETACH);
  }
};

TEST(FullDisk, RunStopsNamingTheFileAndReasonKeepsItsFramesAndResumesBitIdentical) {
  TestDir d("full_disk");
  Tmpfs disk(d.path, "3m");
  if (!disk.mounted) GTEST_SKIP() << disk.why_not;
  const fs::path whole = whole_run(d.path);
  const fs::path out = disk.at / "out";
  const int code = wait_for(spawn({"run", kScene, "-o", out.string(), "-q"}, d.path / "full.log"));
  expect_clean_output_error(code, slurp(d.path / "full.log"), out, "No space left on device");
  // Space freed: the run continues from its checkpoint to the result that never failed.
  ASSERT_TRUE(disk.resize("64m"));
  ASSERT_EQ(wait_for(spawn({"run", "--resume", out.string(), "-q"}, d.path / "resume.log")), 0) << slurp(d.path / "resume.log");
  const std::vector<std::string> diff = compare_run_files(whole.string(), (out / "run.h5").string());
  EXPECT_TRUE(diff.empty()) << diff.size() << " differences:\n" << listed(diff);
}

// The case of the issue: the paper scene into 2 MB, whose first frame does not fit.
TEST(FullDisk, PaperSceneIntoTwoMegabytesSaysSoAndLeavesAReadableFile) {
  TestDir d("paper_2m");
  Tmpfs disk(d.path, "2m");
  if (!disk.mounted) GTEST_SKIP() << disk.why_not;
  const fs::path out = disk.at / "out";
  const int code = wait_for(spawn({"run", kPaper, "-o", out.string(), "-q"}, d.path / "paper.log"));
  const std::string log = slurp(d.path / "paper.log");
  EXPECT_EQ(code, 4) << log;
  EXPECT_NE(log.find("error: " + (out / "run.h5").string() + ": cannot write: No space left on device"), std::string::npos) << log;
  EXPECT_EQ(log.find("internal"), std::string::npos) << log;
  const RunFileCheck c = check_run_file(out / "run.h5");
  EXPECT_TRUE(c.opened);
  EXPECT_TRUE(c.problems.empty()) << listed(c.problems);
  EXPECT_EQ(c.series_frames, c.frames) << "no half-written frame stays in the file";
}

// ---- a file size limit (ulimit -f) --------------------------------------------------------------

TEST(FileSizeLimit, RunStopsWithFileTooLargeAndResumesBitIdentical) {
  TestDir d("fsize");
  const fs::path whole = whole_run(d.path);
  const fs::path out = d.path / "limited";
  const int code = wait_for(spawn({"run", kScene, "-o", out.string(), "-q"}, d.path / "limited.log", 1, 1500 * 1024));
  expect_clean_output_error(code, slurp(d.path / "limited.log"), out, "File too large");
  ASSERT_EQ(wait_for(spawn({"run", "--resume", out.string(), "-q"}, d.path / "resume.log")), 0) << slurp(d.path / "resume.log");
  const std::vector<std::string> diff = compare_run_files(whole.string(), (out / "run.h5").string());
  EXPECT_TRUE(diff.empty()) << diff.size() << " differences:\n" << listed(diff);
}

TEST(FileSizeLimit, StressCsvIsWhollyWrittenOrNotAtAll) {
  TestDir d("fsize_csv");
  std::ofstream(d.path / "loads.csv") << "x,y,fx,fy,fz\n0.0,0.0,0.0,0.0,10.0\n";
  {
    std::ofstream points(d.path / "points.csv");
    points << "x,y,z\n";
    for (int i = 0; i < 5000; ++i) points << i * 1e-4 << ",0.0,0.1\n";
  }
  const fs::path out = d.path / "out.csv";
  const int code = wait_for(spawn({"stress", "--loads", (d.path / "loads.csv").string(), "--points", (d.path / "points.csv").string(),
                                   "-o", out.string()},
                                  d.path / "stress.log", 1, 64 * 1024));
  const std::string log = slurp(d.path / "stress.log");
  EXPECT_EQ(code, 4) << log;
  EXPECT_NE(log.find("error: " + out.string() + ": cannot write: File too large"), std::string::npos) << log;
  EXPECT_FALSE(fs::exists(out)) << "a partial CSV was left behind";
  EXPECT_EQ(wait_for(spawn({"stress", "--loads", (d.path / "loads.csv").string(), "--points", (d.path / "points.csv").string(),
                            "-o", out.string()},
                           d.path / "stress2.log")),
            0);
  EXPECT_GT(fs::file_size(out), 64u * 1024u);
}

// One task whose run.h5 cannot stay under the limit fails with exit 4 in tasks.csv; the other
// finishes and the sweep writes its summary.
TEST(FileSizeLimit, SweepReportsTheFailedTaskAndTheOthersGoOn) {
  TestDir d("fsize_sweep");
  std::ofstream(d.path / "scene.toml") << "[simulation]\nduration = 0.05\n[[sources]]\ncount = 10\n[[output.planes]]\nname = \"top\"\n"
                                          "depth = 0.05\nnx = 8\nny = 100\n";
  // 800 points fit; 100 000 do not: their coordinates alone (4.8 MB) pass the limit when run.h5 is created.
  std::ofstream(d.path / "sweep.toml") << "scene = \"scene.toml\"\n[[parameter]]\nkey = \"output.planes[0].nx\"\nvalues = [8, 1000]\n";
  const fs::path out = d.path / "sweep";
  // OpenMPI's PMIx keeps its data store in shared-memory files larger than the limit, which would
  // stop MPI_Init before the sweep begins: its in-memory store instead.
  const int code = wait_for(spawn({"sweep", (d.path / "sweep.toml").string(), "-o", out.string(), "--no-plot"}, d.path / "sweep.log",
                                  1, 2 * 1024 * 1024, {{"PMIX_MCA_gds", "hash"}}));
  const std::string log = slurp(d.path / "sweep.log");
  EXPECT_EQ(code, 3) << log;  // some task failed (README "Parameter sweeps")
  EXPECT_NE(log.find("point 0 realization 0: ok"), std::string::npos) << log;
  EXPECT_NE(log.find("point 1 realization 0: FAILED (exit 4)"), std::string::npos) << log;
  EXPECT_NE(log.find("cannot write: File too large"), std::string::npos) << log;
  const std::string tasks = slurp(out / "tasks.csv");
  EXPECT_NE(tasks.find("File too large"), std::string::npos) << tasks;
  EXPECT_TRUE(fs::exists(out / "summary.csv"));
}

// ---- the folder removed under the run ----------------------------------------------------------

TEST(FolderRemoved, RunStopsNamingThePathAndTheReason) {
  TestDir d("removed");
  const fs::path out = d.path / "out";
  const Child c = spawn({"run", kScene, "-o", out.string(), "-q"}, d.path / "removed.log");
  ASSERT_TRUE(wait_until([&] { return fs::exists(out / "checkpoint.h5"); }, 60)) << slurp(c.log);
  // Renamed away in one step, then removed once the run has stopped: a remove_all racing the run
  // would meet the files it creates meanwhile ("Directory not empty"). To the run both look alike:
  // every path under out/ it opens from now on is gone.
  const fs::path gone = d.path / "removed_out";
  fs::rename(out, gone);
  const int code = wait_for(c);
  fs::remove_all(gone);
  const std::string log = slurp(c.log);
  EXPECT_EQ(code, 4) << log;
  EXPECT_TRUE(std::regex_search(log, std::regex("error: " + out.string() + "/[a-z0-9_.]+: cannot write: No such file or directory")))
      << log;
  EXPECT_EQ(log.find("internal"), std::string::npos) << log;
}

// ---- SIGTERM and SIGINT ---------------------------------------------------------------------------

// Seeded moments (reproducible): each run is stopped, must be gone within two seconds with a
// checkpoint of the step it reached, and `run --resume` must end where the uninterrupted run did,
// dataset by dataset. Two threads put frames in flight on the stress worker.
void stop_and_resume(int sig, int threads, unsigned seed, int moments) {
  TestDir d("signal_" + std::to_string(sig) + "_" + std::to_string(threads));
  const auto w0 = Clock::now();
  const fs::path whole = whole_run(d.path, threads);
  // The moments as fractions of this machine's own run time (a fixed delay in ms finished the run
  // first on a quiet machine): from 10 % to 70 % of it, less the start-up before run.h5 appears.
  const double whole_ms = std::chrono::duration<double, std::milli>(Clock::now() - w0).count();
  std::mt19937 rng(seed);
  int stopped = 0;
  for (int k = 0; k < moments; ++k) {
    const fs::path out = d.path / ("stopped_" + std::to_string(k));
    const int delay_ms = static_cast<int>(std::uniform_real_distribution<double>(0.1, 0.7)(rng) * whole_ms);
    SCOPED_TRACE("signal " + std::to_string(sig) + " " + std::to_string(delay_ms) + " ms after the start (seed " +
                 std::to_string(seed) + ")");
    const Child c = spawn({"run", kScene, "-o", out.string(), "-q"}, d.path / ("stopped_" + std::to_string(k) + ".log"), threads);
    ASSERT_TRUE(wait_until([&] { return fs::exists(out / "run.h5"); }, 30));
    std::this_thread::sleep_for(std::chrono::milliseconds(delay_ms));
    ::kill(c.pid, sig);
    const auto t0 = Clock::now();
    const int code = wait_for(c);
    const double seconds = std::chrono::duration<double>(Clock::now() - t0).count();
    const std::string log = slurp(c.log);
    if (code == 0) continue;  // it finished first: nothing to resume
    ++stopped;
    EXPECT_EQ(code, 128 + sig) << log;
    EXPECT_LT(seconds, 2.0) << "the run took that long to stop";
    EXPECT_NE(log.find("continue with depostress run --resume " + out.string()), std::string::npos) << log;
    EXPECT_TRUE(checkpoint_intact(out));
    const RunFileCheck partial = check_run_file(out / "run.h5");
    EXPECT_TRUE(partial.opened && partial.problems.empty()) << listed(partial.problems);
    EXPECT_EQ(partial.series_frames, partial.frames) << "the frame series reaches the last frame";
    std::string resumed;
    ASSERT_EQ(wait_for(spawn({"run", "--resume", out.string(), "-q"}, d.path / "resume.log", threads)), 0)
        << slurp(d.path / "resume.log");
    const std::vector<std::string> diff = compare_run_files(whole.string(), (out / "run.h5").string());
    EXPECT_TRUE(diff.empty()) << diff.size() << " differences:\n" << listed(diff);
    EXPECT_FALSE(fs::exists(out / "checkpoint.h5"));
  }
  EXPECT_GE(stopped, 1) << "every run finished before its signal";
}

TEST(Signals, SigtermAtSeededMomentsResumesBitIdentical) { stop_and_resume(SIGTERM, 1, 25, 3); }
TEST(Signals, SigtermWithFramesInFlightResumesBitIdentical) { stop_and_resume(SIGTERM, 2, 2025, 2); }
TEST(Signals, SigintResumesBitIdentical) { stop_and_resume(SIGINT, 1, 7, 1); }

// ---- two runs on one folder ----------------------------------------------------------------------

TEST(RunLock, ASecondRunOnTheFolderIsRefusedNamingTheFirstAndAKilledOneLeavesNoLock) {
  TestDir d("lock");
  const fs::path out = d.path / "out";
  // Long enough (about 4 s) to be running through the refusals below.
  const Child first = spawn({"run", kScene, "-o", out.string(), "-q", "--set", "simulation.duration=2.0"}, d.path / "first.log");
  ASSERT_TRUE(wait_until([&] { return fs::exists(out / "checkpoint.h5"); }, 60)) << slurp(first.log);
  const std::string pid = "another depostress run (pid " + std::to_string(first.pid) + ") is writing this folder";
  std::string log;
  EXPECT_EQ(run_command(kExe + " run " + kScene + " -o " + out.string() + " -q --overwrite", &log), 2) << log;
  EXPECT_NE(log.find("error: " + out.string() + ":0: -o: " + pid), std::string::npos) << log;
  EXPECT_EQ(run_command(kExe + " run " + kSmall + " -o " + out.string() + " -q", &log), 2) << log;
  EXPECT_NE(log.find(pid), std::string::npos) << log;
  EXPECT_EQ(run_command(kExe + " run --resume " + out.string() + " -q", &log), 2) << log;
  EXPECT_NE(log.find("error: " + out.string() + ":0: --resume: " + pid), std::string::npos) << log;
  // The first run was not disturbed; killed hard, it leaves its lock file but no lock.
  ::kill(first.pid, SIGKILL);
  EXPECT_EQ(wait_for(first), 128 + SIGKILL);
  EXPECT_EQ(run_command(kExe + " run --resume " + out.string() + " -q", &log), 0) << log;
  EXPECT_TRUE(check_run_file(out / "run.h5").opened);
}

// ---- memory that is not there ----------------------------------------------------------------------

double estimate_mb(const std::string& log) {
  std::smatch m;
  if (!std::regex_search(log, m, std::regex("memory *: ([0-9.]+) (MB|GB) estimated"))) return -1;
  return std::stod(m[1]) * (m[2] == "GB" ? 1000.0 : 1.0);
}

// The estimate printed in the summary against the peak the system measured (ru_maxrss), for a
// scene dominated by its maps (an FFT plane of 300 x 300 nodes) and one by its particles.
TEST(Memory, EstimateIsWithinThirtyPercentOfTheMeasuredPeak) {
  TestDir d("memory");
  const std::string maps = "[simulation]\nduration = 0.1\nseed = 3\n[[sources]]\ncount = 40\nradius = 0.05\ncylinder_radius = 0.15\n"
                           "z_min = 0.06\nz_max = 0.8\nvelocity = [0.0, 0.0, -1.0]\n[output]\nframe_interval = 0.05\n"
                           "plane_method = \"fft\"\n[[output.planes]]\nname = \"top\"\ndepth = 0.05\nnx = 300\nny = 300\n";
  const std::string particles = "[simulation]\nduration = 0.004\nseed = 3\n[[sources]]\ncount = 30000\nradius = 0.01\n"
                                "cylinder_radius = 0.5\nz_min = 0.02\nz_max = 1.0\n[output]\nframe_interval = 0.002\n";
  for (const auto& [name, text] : {std::pair<std::string, std::string>{"maps", maps}, {"particles", particles}}) {
    SCOPED_TRACE(name);
    std::ofstream(d.path / (name + ".toml")) << text;
    rusage usage{};
    const Child c = spawn({"run", (d.path / (name + ".toml")).string(), "-o", (d.path / name).string()}, d.path / (name + ".log"));
    ASSERT_EQ(wait_for(c, &usage), 0) << slurp(c.log);
    const double estimated = estimate_mb(slurp(c.log)), measured = usage.ru_maxrss / 1000.0;  // ru_maxrss: kB
    EXPECT_GT(estimated, 0.0) << slurp(c.log);
    EXPECT_NEAR(estimated, measured, 0.3 * measured) << "estimated " << estimated << " MB, peak " << measured << " MB";
    EXPECT_GT(measured, 30.0) << "the scene is meant to dominate the process's own memory";
  }
}

TEST(Memory, ASceneThatCannotFitIsRefusedBeforeAnythingIsWritten) {
  TestDir d("memory_refused");
  std::ofstream(d.path / "huge.toml") << "[[sources]]\ncount = 10\n[output.volume]\nenabled = true\nnx = 4096\nny = 4096\nnz = 4096\n";
  std::string log;
  EXPECT_EQ(run_command(kExe + " run " + (d.path / "huge.toml").string() + " -o " + (d.path / "out").string(), &log), 2) << log;
  EXPECT_NE(log.find("error: " + (d.path / "huge.toml").string() + ":0: (memory): the run needs about "), std::string::npos) << log;
  EXPECT_NE(log.find("available (MemAvailable, /proc/meminfo)"), std::string::npos) << log;
  EXPECT_NE(log.find("volume grid"), std::string::npos) << log;
  EXPECT_FALSE(fs::exists(d.path / "out"));
}

// ---- gravity as given ----------------------------------------------------------------------------

std::string gravity_scene(const std::string& gravity, const std::string& integrator) {
  return "[simulation]\nduration = 0.5\ngravity = " + gravity +
         "\n[[sources]]\ncount = 30\nradius = 0.04\ncylinder_radius = 0.15\nz_min = 0.05\nz_max = 0.5\n"
         "[damping]\nc_e = 0.0\n[output]\nframe_interval = 0.1\n" + integrator;
}

// Tilted and upward gravity: no false "unstable" (upward gravity tripped it before), for the
// trapezoidal rule, backward Euler and phi < 0.5 in free flight; and an unstable integration with
// tilted gravity (stiff contacts, phi = 0.1) is still diagnosed.
TEST(EnergyGuard, TakesTheGravityVectorAsGiven) {
  TestDir d("gravity");
  for (const std::string g : {"[6.0, 0.0, -7.0]", "[0.0, 0.0, 9.81]", "[0.0, 3.0, 0.0]"})
    for (const std::string phi : {"0.5", "1.0", "0.2"}) {
      SCOPED_TRACE("gravity " + g + ", phi " + phi);
      std::ofstream(d.path / "g.toml") << gravity_scene(g, "[integrator]\nphi = " + phi + "\n");
      std::string log;
      EXPECT_EQ(run_command(kExe + " run " + (d.path / "g.toml").string() + " -o " + (d.path / "o").string() +
                                " -q --no-stress --overwrite",
                            &log),
                0)
          << log;
      EXPECT_EQ(log.find("unstable"), std::string::npos) << log;
    }
  for (const std::string g : {"[6.0, 0.0, -7.0]", "[0.0, 0.0, -9.81]"}) {
    SCOPED_TRACE("unstable, gravity " + g);
    std::ofstream(d.path / "u.toml") << gravity_scene(g, "[integrator]\nphi = 0.1\ndt_lim = 1e-3\ndt0 = 1e-3\n[contact]\nkp0 = 1e9\n");
    std::string log;
    EXPECT_EQ(run_command(kExe + " run " + (d.path / "u.toml").string() + " -o " + (d.path / "o").string() +
                              " -q --no-stress --overwrite",
                          &log),
              3)
        << log;
    EXPECT_NE(log.find("the time integration is unstable"), std::string::npos) << log;
  }
}

// The allowance the bound adds for phi < 1/2 is the phi-method's own excess in free flight, in
// closed form: after n steps of dt under constant g, KE - W = M |g|^2 dt t (1/2 - phi) (t = n dt);
// for phi >= 1/2 the kinetic energy never exceeds the work (trapezoidal: equal; backward Euler: less).
TEST(EnergyGuard, FreeFlightExcessOfThePhiMethodIsTheClosedForm) {
  const depostress::Vec3 g(3.0, 0.0, 4.0);  // |g| = 5 m/s^2, sideways and up
  for (const double phi : {0.0, 0.2, 0.5, 1.0}) {
    SCOPED_TRACE("phi " + std::to_string(phi));
    const depostress::Scene scene = depostress::testing::small_scene(
        1, "[simulation]\nduration = 1.0\ngravity = [3.0, 0.0, 4.0]\n[damping]\nc_e = 0.0\n[integrator]\nphi = " +
               std::to_string(phi) + "\ndt0 = 1e-3\ndt_lim = 1e-3\n");
    depostress::Simulation sim(scene, 1);
    const auto& p = sim.particles();
    const double w0 = depostress::gravity_potential_work(g, p.mass, p.position);
    std::vector<double> dts;
    while (sim.time() < 0.2) dts.push_back(sim.advance(0.2).dt_used);
    double mass = 0.0;
    const double work = depostress::gravity_potential_work(g, p.mass, p.position, &mass) - w0;
    for (const double dt : dts) ASSERT_NEAR(dt, 1e-3, 1e-15) << "the closed form is for a fixed step";
    const double excess = p.kinetic_energy() - work;
    const double expected = mass * g.squaredNorm() * 1e-3 * sim.time() * (0.5 - phi);
    EXPECT_NEAR(excess, expected, 1e-9 * mass * g.squaredNorm() * 0.04) << "KE " << p.kinetic_energy() << " J, W " << work << " J";
    EXPECT_NEAR(depostress::free_flight_energy_allowance(phi, mass, g, 1e-3, sim.time()), std::max(expected, 0.0), 1e-12);
  }
}

}  // namespace
