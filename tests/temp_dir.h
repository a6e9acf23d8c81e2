// Scratch folders for the tests: nothing a test writes may stay in the system temp folder
// (tests/CMakeLists.txt's tmpdir_left_empty check fails the suite when something does).
#pragma once

#include <sys/types.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <string>

namespace depostress::testing {

// A fresh folder under `parent` (default: the system temp folder, $TMPDIR), removed with
// everything in it when the object goes. Only the process that made it removes it: a forked child
// that exits leaves the parent's folder alone.
class TempDir {
 public:
  explicit TempDir(const std::string& prefix = "depostress_test",
                   const std::filesystem::path& parent = std::filesystem::temp_directory_path()) {
    std::string name = (parent / (prefix + "_XXXXXX")).string();
    if (::mkdtemp(name.data()) == nullptr)
      throw std::runtime_error("TempDir: mkdtemp " + name + ": " + std::strerror(errno));
    path_ = name;
  }
  ~TempDir() {
    if (::getpid() != owner_) return;
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;

  const std::filesystem::path& path() const { return path_; }
  std::filesystem::path operator/(const std::string& name) const { return path_ / name; }

 private:
  std::filesystem::path path_;
  pid_t owner_ = ::getpid();
};

// This test process's scratch folder, made at its first use and removed when the process exits
// normally (ctest runs every case in its own process). Tests name their files and output folders
// under it instead of under the system temp folder.
inline const std::filesystem::path& scratch_dir() {
  static const TempDir dir("depostress_test");
  return dir.path();
}

// A folder of its own for one test (or one call) under scratch_dir(), removed when it goes: also
// when an ASSERT leaves the test early.
class ScratchFolder : public TempDir {
 public:
  explicit ScratchFolder(const std::string& tag) : TempDir(tag, scratch_dir()) {}
};

}  // namespace depostress::testing
