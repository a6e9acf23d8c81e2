// Runs a shell command for the integration tests, capturing its stdout + stderr.
#pragma once

#include <sys/wait.h>
#include <unistd.h>

#include "../temp_dir.h"

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace depostress::testing {

// Exit status of `command` (-1 if it did not exit normally); its output goes to *output.
inline int run_command(const std::string& command, std::string* output = nullptr) {
  // ctest runs the cases of a suite in parallel processes: one log file per process and call.
  static int calls = 0;
  const std::filesystem::path log = depostress::testing::scratch_dir() /
                                    ("depostress_cmd_" + std::to_string(::getpid()) + "_" + std::to_string(calls++) + ".log");
  const std::string cmd = command + " > " + log.string() + " 2>&1";
  const int status = std::system(cmd.c_str());
  if (output) {
    std::ifstream in(log);
    std::stringstream s;
    s << in.rdbuf();
    *output = s.str();
  }
  std::filesystem::remove(log);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

// A file in this process's scratch folder (temp_dir.h).
inline std::filesystem::path write_temp(const std::string& name, const std::string& text) {
  const std::filesystem::path p = depostress::testing::scratch_dir() / (std::to_string(::getpid()) + "_" + name);
  std::ofstream(p) << text;
  return p;
}

}  // namespace depostress::testing
