// Small shared vocabulary: vector types, the three error kinds and their exit codes.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <stdexcept>
#include <string>
#include <vector>

namespace depostress {

using Vec2 = Eigen::Vector2d;
using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;

// Exit codes of every depostress executable.
enum ExitCode : int { kExitOk = 0, kExitInternal = 1, kExitBadInput = 2, kExitNumerical = 3 };

// Bad user input (scene file, CSV, command line). `what()` holds one or more complete
// "error: FILE:LINE: key: message" lines.
class InputError : public std::runtime_error {
 public:
  explicit InputError(const std::string& message) : std::runtime_error(message) {}
  InputError(std::vector<std::string> lines);
  const std::vector<std::string>& lines() const { return lines_; }

 private:
  std::vector<std::string> lines_;
};

// The user asked the run to stop (SIGINT / SIGTERM, common/interrupt.h): what is on disk stays
// readable, the time series included; the exit code is 128 + signal, as shells report it.
class Interrupted : public std::runtime_error {
 public:
  Interrupted(int signal, const std::string& message) : std::runtime_error(message), signal_(signal) {}
  int signal() const { return signal_; }

 private:
  int signal_;
};

// A numerical failure (non-convergence, NaN/inf). `what()` is the diagnosis.
class NumericalError : public std::runtime_error {
 public:
  explicit NumericalError(const std::string& message) : std::runtime_error(message) {}
};

}  // namespace depostress
