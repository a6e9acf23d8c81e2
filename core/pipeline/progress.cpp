#include "pipeline/progress.h"

#include <unistd.h>

#include <algorithm>

namespace depostress {

Progress::Progress(bool enabled, double t_end, std::string label)
    : enabled_(enabled), tty_(isatty(fileno(stderr)) != 0), t_end_(t_end), label_(std::move(label)),
      start_(std::chrono::steady_clock::now()), last_(start_) {}

void Progress::update(double t, double dt, int iterations, long long steps) {
  if (!enabled_) return;
  const auto now = std::chrono::steady_clock::now();
  const double since = std::chrono::duration<double>(now - last_).count();
  if (since < (tty_ ? 0.25 : 5.0)) return;
  last_ = now;
  const double wall = std::chrono::duration<double>(now - start_).count();
  const double frac = t_end_ > 0 ? t / t_end_ : 1.0;
  const double eta = frac > 0 ? wall * (1.0 - frac) / frac : 0.0;
  std::fprintf(stderr, "%s%s t = %.4f s (%5.1f %%)  %.0f steps/s  ETA %.0f s  dt = %.3g s  K = %d%s",
               tty_ ? "\r" : "", label_.c_str(), t, 100.0 * frac, steps / std::max(wall, 1e-9), eta, dt, iterations,
               tty_ ? "   " : "\n");
  std::fflush(stderr);
  printed_ = true;
}

void Progress::finish() {
  if (enabled_ && printed_ && tty_) std::fprintf(stderr, "\n");
}

}  // namespace depostress
