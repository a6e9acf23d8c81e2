// Reads back what studies need from a run.h5: the resolved scene, the frames, each frame's
// contact loads (core/common/contact_load.h) and its stored stress sets.
#pragma once

#include "common/contact_load.h"
#include "io/hdf5_file.h"
#include "io/run_layout.h"
#include "substrate/stress_tensor.h"

#include <string>
#include <vector>

namespace depostress {

struct StoredSet {
  std::string name, kind;
  int nx = 0, ny = 0;
  std::vector<Vec3> points;  // (x, y, depth)
};

class RunReader {
 public:
  explicit RunReader(const std::string& path);  // InputError if it is not a depostress run file
  std::string scene_text() const;
  // /load_model of the file; files written before it existed get the defaults with `stored` false.
  LoadModel load_model(bool* stored = nullptr) const;
  std::vector<int> frames() const;  // realization 0, ascending
  double frame_time(int frame) const;
  ContactLoads contact_loads(int frame) const;
  std::vector<StoredSet> sets() const;
  bool has_stress(int frame, const std::string& set) const;
  std::vector<Stress> stress(int frame, const std::string& set) const;
  const std::string& path() const { return path_; }

 private:
  std::size_t contact_load_count(int frame) const;  // InputError unless the frame's four datasets agree
  std::string path_;
  h5::Handle file_;
};


}  // namespace depostress
