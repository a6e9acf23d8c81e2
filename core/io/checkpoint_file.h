// The checkpoint file of a run (docs/user-guide.md "Checkpoints and resume"): DIR/checkpoint.h5 is a copy of
// DIR/run.h5 as it was at a frame boundary, plus /checkpoint/state (the bytes of the run's
// state, common/archive.h) and its time, realization and frame as attributes. It is written to
// checkpoint.h5.tmp and renamed over the last one, so a kill at any moment leaves either the old
// or the new checkpoint, whole. Frames that run.h5 gained after the checkpoint are discarded on
// resume: the copy replaces run.h5, and the run computes them again, identically.
#pragma once

#include <string>

namespace depostress {

inline constexpr const char* kCheckpointFile = "checkpoint.h5";

struct CheckpointInfo {
  double time = 0.0;  // [s] simulated, of the realization in progress
  int realization = 0;
  int frame = 0;       // the last frame the checkpoint holds
};

// Copies the closed run file `run_h5` to DIR/checkpoint.h5 with `state` added (atomically, synced
// to disk). The caller closes run.h5 before and reopens it after.
void write_checkpoint_file(const std::string& run_h5, const std::string& dir, const std::string& state,
                           const CheckpointInfo& info);

// DIR/checkpoint.h5 as written above; throws InputError naming the folder when there is none or
// it cannot be read.
struct StoredCheckpoint {
  std::string path;
  std::string scene_text, scene_file;  // the run's resolved scene (/scene) and its origin
  std::string state;
  CheckpointInfo info;
};
StoredCheckpoint read_checkpoint_file(const std::string& dir);

// Replaces DIR/run.h5 by the checkpoint's copy without its /checkpoint group (atomically).
void restore_run_file(const std::string& dir);

}  // namespace depostress
