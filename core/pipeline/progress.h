// Progress of a long run: one updating line on a terminal, one line every few seconds otherwise.
#pragma once

#include <chrono>
#include <cstdio>
#include <string>

namespace depostress {

class Progress {
 public:
  Progress(bool enabled, double t_end, std::string label);
  void update(double t, double dt, int iterations, long long steps);
  void finish();

 private:
  bool enabled_, tty_;
  double t_end_;
  std::string label_;
  std::chrono::steady_clock::time_point start_, last_;
  bool printed_ = false;
};

}  // namespace depostress
