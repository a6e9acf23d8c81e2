// libFuzzer target: the scene parser + validator (core/scene). Any input must either give a valid
// scene or throw InputError (exit 2 in the CLI); anything else (another exception, a crash, a
// sanitizer report, a hang) is a finding. Lines starting with "#set " (TOML comments, so the rest
// stays one TOML text) are passed as --set overrides, so the override path is fuzzed too.
#include "common/types.h"
#include "scene/scene_parser.h"

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  std::vector<std::string> overrides;
  for (std::size_t pos = 0; pos < text.size();) {
    const std::size_t end = std::min(text.find('\n', pos), text.size());
    const std::string_view line = text.substr(pos, end - pos);
    if (line.substr(0, 5) == "#set ") overrides.emplace_back(line.substr(5));
    pos = end + 1;
  }
  depostress::Scene scene;
  try {
    scene = depostress::parse_scene(text, "fuzz.toml", overrides);
  } catch (const depostress::InputError&) {
    return 0;  // rejected with a message: the expected outcome for most inputs
  }
  // A valid scene's resolved TOML is what run.h5 stores and `stress --from` parses again
  // (core/cli/main.cpp): it must be accepted and resolve to itself.
  try {
    const depostress::Scene again = depostress::parse_scene(scene.resolved_toml, "fuzz.toml:/scene");
    if (again.resolved_toml != scene.resolved_toml) __builtin_trap();
  } catch (const depostress::InputError&) {
    __builtin_trap();  // a valid scene whose stored form is refused
  }
  return 0;
}
