// Ctrl-C and `kill` (SIGINT, SIGTERM) end a run cleanly: the handler only records the signal;
// the step loop looks at it between steps and throws Interrupted, so the output file is closed
// with every completed frame and the time series up to the last frame.
#pragma once

#include <atomic>
#include <csignal>

namespace depostress {

inline std::atomic<int>& stop_signal() {
  static std::atomic<int> signal{0};
  return signal;
}

inline void install_stop_handlers() {
  stop_signal().store(0);  // construct the flag now: the handler must not run its initialization
  struct sigaction action {};
  action.sa_handler = [](int sig) { stop_signal().store(sig); };
  sigemptyset(&action.sa_mask);
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
}

}  // namespace depostress
