#include "pipeline/run_lock.h"

#include "common/types.h"

#include <fcntl.h>
#include <cerrno>
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <string>
#include <system_error>

namespace depostress {

namespace {

// The whole file, exclusively, without waiting.
flock whole_file(short type) {
  flock l{};
  l.l_type = type;
  l.l_whence = SEEK_SET;
  l.l_start = 0;
  l.l_len = 0;
  return l;
}

}  // namespace

RunLock RunLock::acquire(const std::string& dir, const std::string& option) {
  RunLock lock;
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) return lock;  // prepare_output_dir says why
  const std::string path = (std::filesystem::path(dir) / kRunLockFile).string();
  // A lock file removed by the run that held it (see ~RunLock) between our open and our lock is
  // not the folder's lock any more: try again on the new one.
  for (int attempt = 0; attempt < 100; ++attempt) {
    const int fd = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (fd < 0) return lock;  // not writable: prepare_output_dir says so
    flock l = whole_file(F_WRLCK);
    if (::fcntl(fd, F_SETLK, &l) != 0) {
      const int err = errno;
      flock holder = whole_file(F_WRLCK);
      const bool known = ::fcntl(fd, F_GETLK, &holder) == 0 && holder.l_type != F_UNLCK;
      ::close(fd);
      if (err != EACCES && err != EAGAIN) return lock;  // a file system without locks: run unlocked
      if (known || attempt == 99) {
        const std::string pid = known ? std::to_string(holder.l_pid) : std::string("unknown");
        throw InputError("error: " + dir + ":0: " + option + ": another depostress run (pid " + pid +
                         ") is writing this folder; wait for it to end, stop it (kill " + pid +
                         ": it writes a checkpoint for --resume), or choose another folder");
      }
      continue;  // released between the two calls: try again
    }
    struct stat by_fd {}, by_name {};
    if (::fstat(fd, &by_fd) == 0 && ::stat(path.c_str(), &by_name) == 0 && by_fd.st_ino == by_name.st_ino &&
        by_fd.st_dev == by_name.st_dev) {
      // For a person looking: the holder's process id (the lock itself is what counts).
      const std::string text = std::to_string(::getpid()) + "\n";
      if (::ftruncate(fd, 0) == 0) (void)!::write(fd, text.data(), text.size());
      lock.fd_ = fd;
      lock.path_ = path;
      return lock;
    }
    ::close(fd);
  }
  return lock;
}

RunLock::~RunLock() {
  if (fd_ < 0) return;
  ::unlink(path_.c_str());  // while still locked: no other run holds a lock on this file
  ::close(fd_);
}

}  // namespace depostress
