// One run per output folder: `run`, `run --resume` and `run --overwrite` take an advisory lock
// on DIR/run.lock (fcntl) for as long as they write DIR, and a second one on the same folder is
// refused with the first one's process id. The system drops the lock when its process ends, however
// it ends (a SIGKILL included), so a killed run never leaves the folder locked.
#pragma once

#include <string>
#include <utility>

namespace depostress {

inline constexpr const char* kRunLockFile = "run.lock";

class RunLock {
 public:
  // Creates DIR if needed and locks it. Throws InputError naming the process that holds the lock
  // (`option`: the command-line option that named DIR). A folder that cannot be created is left
  // for prepare_output_dir to report (the lock is then empty).
  static RunLock acquire(const std::string& dir, const std::string& option);

  RunLock() = default;
  RunLock(RunLock&& o) noexcept : fd_(o.fd_), path_(std::move(o.path_)) { o.fd_ = -1; }
  RunLock& operator=(RunLock&& o) noexcept {
    std::swap(fd_, o.fd_), std::swap(path_, o.path_);  // o's destructor releases what this held
    return *this;
  }
  RunLock(const RunLock&) = delete;
  ~RunLock();  // removes DIR/run.lock and releases the lock
  bool held() const { return fd_ >= 0; }

 private:
  int fd_ = -1;
  std::string path_;
};

}  // namespace depostress
