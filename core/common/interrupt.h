// Ctrl-C and `kill` (SIGINT, SIGTERM: what batch schedulers send before the kill at the time
// limit) end a run cleanly: the handler only records the signal; the step loop looks at it
// between steps and throws Interrupted, and the run writes a checkpoint of that step before it
// closes its output (pipeline/run.cpp), so `run --resume` continues exactly. A second signal
// while it does so ends the process at once, as the signal's default does.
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
  action.sa_handler = [](int sig) {
    if (stop_signal().exchange(sig) != 0) {  // the second one: no more waiting
      std::signal(sig, SIG_DFL);
      std::raise(sig);
    }
  };
  sigemptyset(&action.sa_mask);
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
}

// A file size limit (ulimit -f) then makes write() fail with EFBIG, reported as an output error
// naming the file, instead of SIGXFSZ killing the process with nothing said.
inline void ignore_file_size_signal() { std::signal(SIGXFSZ, SIG_IGN); }

}  // namespace depostress
