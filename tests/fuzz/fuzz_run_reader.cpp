// libFuzzer target: the run.h5 reader (core/io/run_reader.cpp) as `depostress stress --from` uses
// it (core/cli/main.cpp cmd_stress_from): open, the stored scene parsed again, the frames, each
// frame's time and contact loads, the stored sets and stresses. The bytes are written to a file
// (HDF5 opens paths). Every input must be read or refused with InputError (exit 2).
#include "common/types.h"
#include "io/run_reader.h"
#include "scene/scene_parser.h"

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::string path = "/tmp/depostress_fuzz_run_" + std::to_string(::getpid()) + ".h5";
  if (std::FILE* f = std::fopen(path.c_str(), "wb")) {
    std::fwrite(data, 1, size, f);
    std::fclose(f);
  } else {
    __builtin_trap();
  }
  try {
    const depostress::RunReader run(path);
    try {
      (void)depostress::parse_scene(run.scene_text(), path + ":/scene");
    } catch (const depostress::InputError&) {
    }
    (void)run.load_model();
    int n = 0;
    for (int f : run.frames()) {
      if (n++ == 8) break;  // a few frames: each one reads the same kinds of data
      (void)run.frame_time(f);
      (void)run.contact_loads(f);
    }
    const auto frames = run.frames();
    for (const depostress::StoredSet& s : run.sets())
      if (!frames.empty() && run.has_stress(frames.front(), s.name)) (void)run.stress(frames.front(), s.name);
  } catch (const depostress::InputError&) {
  }
  return 0;
}
