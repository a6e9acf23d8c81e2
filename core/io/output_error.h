// An output the system refuses to take: no space left, a quota, an I/O error, a file size limit
// (ulimit -f), a folder removed under the run. Not bad input and not a bug of depostress: the
// command stops with one line naming the path and the system's own reason (strerror) and exit code
// 4 (README "When things go wrong"); what was on disk before stays readable.
#pragma once

#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <string>

namespace depostress {

inline constexpr int kExitOutput = 4;  // beside common/types.h's ExitCode values

class OutputError : public std::runtime_error {
 public:
  OutputError(const std::string& path, const std::string& reason)
      : std::runtime_error("error: " + path + ": cannot write: " + reason), path_(path), reason_(reason) {}
  const std::string& path() const { return path_; }
  const std::string& reason() const { return reason_; }

 private:
  std::string path_, reason_;
};

// The system's reason for error number `err` ("No space left on device").
inline std::string system_reason(int err) { return std::strerror(err); }

[[noreturn]] inline void throw_output_error(const std::string& path, int err) {
  throw OutputError(path, system_reason(err));
}

}  // namespace depostress
