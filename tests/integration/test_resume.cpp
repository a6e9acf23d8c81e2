// Checkpoints and resume (docs/user-guide.md "Checkpoints and resume"): a run killed with SIGKILL at a random
// moment and continued with `depostress run --resume DIR` ends with a run.h5 identical, bit for
// bit in every dataset and attribute, to the run that was never stopped; for 1 and 2 threads and
// with the kill in the first or the second realization. Also the refusals around it.
#include "integration/command_runner.h"
#include "temp_dir.h"

#include <gtest/gtest.h>
#include <hdf5.h>
#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

namespace fs = std::filesystem;
using depostress::testing::run_command;

namespace {

const std::string kExe = DEPOSTRESS_EXE;
const std::string kScene = std::string(DEPOSTRESS_SOURCE_DIR) + "/tests/integration/scenes/resume.toml";

fs::path fresh_dir(const std::string& name) {
  const fs::path d = depostress::testing::scratch_dir() / ("depostress_resume_" + std::to_string(::getpid()) + "_" + name);
  fs::remove_all(d);
  return d;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// ---- run.h5 against run.h5: every object, dataset and attribute, byte for byte ---------------

struct Walk {
  std::vector<std::string> names;
};
herr_t collect(hid_t, const char* name, const H5O_info_t*, void* data) {
  static_cast<Walk*>(data)->names.emplace_back(name);
  return 0;
}

std::vector<std::string> object_names(hid_t file) {
  Walk w;
  H5Ovisit2(file, H5_INDEX_NAME, H5_ITER_INC, collect, &w, H5O_INFO_BASIC);
  return w.names;
}

// The raw bytes of a dataset or attribute in memory's native form of its file type.
std::string dataset_bytes(hid_t dset) {
  const hid_t ftype = H5Dget_type(dset), mtype = H5Tget_native_type(ftype, H5T_DIR_ASCEND), space = H5Dget_space(dset);
  std::string bytes(static_cast<std::size_t>(H5Sget_simple_extent_npoints(space)) * H5Tget_size(mtype), '\0');
  if (!bytes.empty()) H5Dread(dset, mtype, H5S_ALL, H5S_ALL, H5P_DEFAULT, bytes.data());
  H5Sclose(space), H5Tclose(mtype), H5Tclose(ftype);
  return bytes;
}
std::string attribute_bytes(hid_t attr) {
  const hid_t ftype = H5Aget_type(attr), mtype = H5Tget_native_type(ftype, H5T_DIR_ASCEND), space = H5Aget_space(attr);
  std::string bytes(static_cast<std::size_t>(H5Sget_simple_extent_npoints(space)) * H5Tget_size(mtype), '\0');
  if (!bytes.empty()) H5Aread(attr, mtype, bytes.data());
  H5Sclose(space), H5Tclose(mtype), H5Tclose(ftype);
  return bytes;
}

struct AttrWalk {
  hid_t other;
  std::string where;
  std::vector<std::string>* differences;
};
herr_t compare_attribute(hid_t object, const char* name, const H5A_info_t*, void* data) {
  auto* w = static_cast<AttrWalk*>(data);
  if (H5Aexists(w->other, name) <= 0) {
    w->differences->push_back(w->where + " @" + name + ": missing");
    return 0;
  }
  const hid_t a = H5Aopen(object, name, H5P_DEFAULT), b = H5Aopen(w->other, name, H5P_DEFAULT);
  if (attribute_bytes(a) != attribute_bytes(b)) w->differences->push_back(w->where + " @" + name + ": differs");
  H5Aclose(a), H5Aclose(b);
  return 0;
}

// Differences between two run.h5 files (empty: identical).
std::vector<std::string> compare_files(const fs::path& pa, const fs::path& pb) {
  std::vector<std::string> diff;
  const hid_t fa = H5Fopen(pa.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), fb = H5Fopen(pb.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (fa < 0 || fb < 0) return {"cannot open " + pa.string() + " or " + pb.string()};
  const std::vector<std::string> na = object_names(fa), nb = object_names(fb);
  if (na != nb) diff.push_back("the files hold different objects (" + std::to_string(na.size()) + " vs " +
                               std::to_string(nb.size()) + ")");
  for (const std::string& n : na) {
    if (H5Oexists_by_name(fb, n.c_str(), H5P_DEFAULT) <= 0) continue;
    const hid_t oa = H5Oopen(fa, n.c_str(), H5P_DEFAULT), ob = H5Oopen(fb, n.c_str(), H5P_DEFAULT);
    H5O_info_t ia;
    H5Oget_info2(oa, &ia, H5O_INFO_BASIC | H5O_INFO_NUM_ATTRS);
    if (ia.type == H5O_TYPE_DATASET && dataset_bytes(oa) != dataset_bytes(ob)) diff.push_back(n + ": differs");
    AttrWalk w{ob, n, &diff};
    H5Aiterate2(oa, H5_INDEX_NAME, H5_ITER_INC, nullptr, compare_attribute, &w);
    H5Oclose(oa), H5Oclose(ob);
  }
  H5Fclose(fa), H5Fclose(fb);
  return diff;
}

// ---- a run that gets killed ---------------------------------------------------------------

pid_t start_run(const fs::path& dir, int threads) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    const std::string t = std::to_string(threads), out = dir.string();
    ::setenv("OMP_NUM_THREADS", t.c_str(), 1);
    const int devnull = ::open("/dev/null", O_WRONLY);
    ::dup2(devnull, 1), ::dup2(devnull, 2);
    ::execl(kExe.c_str(), kExe.c_str(), "run", kScene.c_str(), "-o", out.c_str(), "-q", static_cast<char*>(nullptr));
    ::_exit(127);
  }
  return pid;
}

// The realization of the checkpoint in DIR (-1: none yet).
int checkpoint_realization(const fs::path& dir) {
  const fs::path p = dir / "checkpoint.h5";
  if (!fs::exists(p)) return -1;
  const hid_t f = H5Fopen(p.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (f < 0) return -1;
  double r = -1.0;
  const hid_t a = H5Aopen_by_name(f, "checkpoint", "realization", H5P_DEFAULT, H5P_DEFAULT);
  if (a >= 0) H5Aread(a, H5T_NATIVE_DOUBLE, &r), H5Aclose(a);
  H5Fclose(f);
  return static_cast<int>(r);
}

struct KillCase {
  int threads;
  int realization;  // kill after the first checkpoint of this realization
};

class Resume : public ::testing::TestWithParam<KillCase> {
 protected:
  static void SetUpTestSuite() { H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr); }
};

TEST_P(Resume, KilledRunResumedIsBitIdentical) {
  const KillCase c = GetParam();
  const std::string tag = std::to_string(c.threads) + "t_r" + std::to_string(c.realization);
  const fs::path whole = fresh_dir("whole_" + tag), killed = fresh_dir("killed_" + tag);
  ASSERT_EQ(run_command("OMP_NUM_THREADS=" + std::to_string(c.threads) + " " + kExe + " run " + kScene + " -o " +
                        whole.string() + " -q"),
            0);
  EXPECT_FALSE(fs::exists(whole / "checkpoint.h5")) << "a finished run leaves no checkpoint behind";

  // Kill at a random moment after the first checkpoint of the chosen realization; a run that
  // finished before the kill is started again with a shorter delay.
  std::random_device device;
  const unsigned seed = device();
  std::mt19937 rng(seed);
  SCOPED_TRACE("kill delay seed " + std::to_string(seed));
  bool killed_mid_run = false;
  for (int attempt = 0; attempt < 4 && !killed_mid_run; ++attempt) {
    fs::remove_all(killed);
    const pid_t pid = start_run(killed, c.threads);
    ASSERT_GT(pid, 0);
    int status = 0;
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
    while (checkpoint_realization(killed) < c.realization && std::chrono::steady_clock::now() < deadline &&
           ::waitpid(pid, &status, WNOHANG) == 0)
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    const int delay_ms = std::uniform_int_distribution<int>(0, 300 >> attempt)(rng);
    std::this_thread::sleep_for(std::chrono::milliseconds(delay_ms));
    ::kill(pid, SIGKILL);
    ::waitpid(pid, &status, 0);
    killed_mid_run = WIFSIGNALED(status) && fs::exists(killed / "checkpoint.h5");
    if (killed_mid_run) {
      SCOPED_TRACE("killed " + std::to_string(delay_ms) + " ms after a checkpoint of realization " +
                   std::to_string(checkpoint_realization(killed)));
    }
  }
  ASSERT_TRUE(killed_mid_run) << "the run always finished before the kill";
  ASSERT_GE(checkpoint_realization(killed), c.realization);

  // What a kill can leave behind: a half-written next checkpoint and a damaged run.h5. The
  // resume must not depend on either.
  std::ofstream(killed / "checkpoint.h5.tmp") << "half a checkpoint";
  if (fs::exists(killed / "run.h5")) fs::resize_file(killed / "run.h5", fs::file_size(killed / "run.h5") / 2);

  std::string out;
  ASSERT_EQ(run_command("OMP_NUM_THREADS=" + std::to_string(c.threads) + " " + kExe + " run --resume " +
                            killed.string() + " -q",
                        &out),
            0)
      << out;
  EXPECT_NE(out.find("resuming"), std::string::npos) << out;
  const std::vector<std::string> diff = compare_files(whole / "run.h5", killed / "run.h5");
  std::string listed;
  for (std::size_t k = 0; k < diff.size() && k < 20; ++k) listed += diff[k] + "\n";
  EXPECT_TRUE(diff.empty()) << diff.size() << " differences:\n" << listed;
  EXPECT_EQ(slurp(whole / "run.xdmf"), slurp(killed / "run.xdmf"));
  EXPECT_FALSE(fs::exists(killed / "checkpoint.h5"));
  fs::remove_all(whole), fs::remove_all(killed);
}

INSTANTIATE_TEST_SUITE_P(ThreadsAndRealizations, Resume,
                         ::testing::Values(KillCase{1, 0}, KillCase{1, 1}, KillCase{2, 0}, KillCase{2, 1}),
                         [](const auto& p) {
                           return std::to_string(p.param.threads) + "threads_realization" +
                                  std::to_string(p.param.realization);
                         });

TEST(ResumeRefusals, FolderWithoutCheckpoint) {
  const fs::path d = fresh_dir("none");
  fs::create_directories(d);
  std::string out;
  EXPECT_EQ(run_command(kExe + " run --resume " + d.string(), &out), 2);
  EXPECT_NE(out.find(d.string() + ":0: --resume: holds no checkpoint.h5"), std::string::npos) << out;
  EXPECT_EQ(run_command(kExe + " run --resume " + (d / "missing").string(), &out), 2);
  EXPECT_NE(out.find("no such folder"), std::string::npos) << out;
  fs::remove_all(d);
}

TEST(ResumeRefusals, DamagedCheckpointAndMixedOptions) {
  const fs::path d = fresh_dir("damaged");
  fs::create_directories(d);
  std::ofstream(d / "checkpoint.h5") << "not an HDF5 file";
  std::string out;
  EXPECT_EQ(run_command(kExe + " run --resume " + d.string(), &out), 2);
  EXPECT_NE(out.find((d / "checkpoint.h5").string()), std::string::npos) << out;
  EXPECT_EQ(run_command(kExe + " run --resume " + d.string() + " --set simulation.duration=1", &out), 2);
  EXPECT_NE(out.find("run --resume: the run continues with its own scene"), std::string::npos) << out;
  // A folder holding a checkpoint is not silently restarted from scratch either.
  EXPECT_EQ(run_command(kExe + " run " + kScene + " -o " + d.string() + " -q", &out), 2);
  EXPECT_NE(out.find("--resume"), std::string::npos) << out;
  fs::remove_all(d);
}

}  // namespace
