// A parameter study over any scene keys: SWEEP.toml names a scene, the keys to vary and their
// values (a grid: every combination; or zip: the lists walked together), fixed overrides, and M
// realizations per parameter point. Expanded into points, each a list of --set overrides.
#pragma once

#include <string>
#include <vector>

namespace depostress {

struct SweepParameter {
  std::string key;                  // a scene key path, as --set takes it (e.g. sources[0].speed)
  std::vector<std::string> values;  // each a TOML value as text (1.5, 'hertz', [0, 0, -1])
  std::vector<std::string> labels;  // the same, for tables and plots (strings unquoted)
};

struct SweepSpec {
  std::string file;        // the sweep file
  std::string scene_path;  // resolved against the sweep file's folder
  std::string scene_text;
  std::string output_dir;  // default results/<sweep file stem>
  bool grid = true;        // false: zip
  int realizations = 0;    // M per point; 0: the scene's realizations.count
  std::vector<std::string> fixed;  // overrides applied to every point
  std::vector<SweepParameter> parameters;
  std::string text;        // the sweep file itself, stored with the summary
};

struct SweepPoint {
  std::vector<std::string> overrides;  // fixed + this point's values
  std::vector<std::string> labels;     // one per parameter
};

// Reads and checks SWEEP.toml; every error names the file, the line and the key (InputError).
SweepSpec load_sweep(const std::string& path);
// Points in order: grid = row-major over the parameters (the last varies fastest); zip = index k.
std::vector<SweepPoint> expand_sweep(const SweepSpec& spec);

}  // namespace depostress
