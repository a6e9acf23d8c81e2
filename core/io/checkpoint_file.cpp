#include "io/checkpoint_file.h"

#include "common/types.h"
#include "io/hdf5_file.h"

#include <fcntl.h>
#include <unistd.h>

#include <filesystem>
#include <system_error>

namespace depostress {

namespace fs = std::filesystem;

namespace {

[[noreturn]] void refuse(const std::string& path, const std::string& what) {
  throw InputError("error: " + path + ":0: --resume: " + what);
}

// Data and then the directory entry on disk, so the rename that follows cannot outrun them.
void sync_path(const fs::path& p) {
  const int fd = ::open(p.c_str(), O_RDONLY);
  if (fd < 0) return;
  (void)::fsync(fd);
  ::close(fd);
}

void copy_over(const fs::path& from, const fs::path& to) {
  std::error_code ec;
  fs::copy_file(from, to, fs::copy_options::overwrite_existing, ec);
  if (ec) throw InputError("error: " + to.string() + ":0: (output): cannot write the checkpoint (" + ec.message() + ")");
}

void rename_into_place(const fs::path& tmp, const fs::path& final_path) {
  sync_path(tmp);
  std::error_code ec;
  fs::rename(tmp, final_path, ec);
  if (ec) throw InputError("error: " + final_path.string() + ":0: (output): cannot rename " + tmp.string() + " (" + ec.message() + ")");
  sync_path(final_path.parent_path().empty() ? fs::path(".") : final_path.parent_path());
}

void read_stored(StoredCheckpoint& c) {
  h5::Handle f = h5::open_file(c.path);
  if (!h5::exists(f.id(), "checkpoint/state") || !h5::exists(f.id(), "scene"))
    refuse(c.path, "is not a depostress checkpoint (no /checkpoint/state)");
  h5::Handle g = h5::open_group(f.id(), "checkpoint");
  c.info.time = h5::read_attribute_double(g.id(), "time");
  c.info.realization = static_cast<int>(h5::read_attribute_double(g.id(), "realization"));
  c.info.frame = static_cast<int>(h5::read_attribute_double(g.id(), "frame"));
  c.state = h5::read_bytes(g.id(), "state");
  c.scene_text = h5::read_string(f.id(), "scene");
  h5::Handle root = h5::open_group(f.id(), "/");
  c.scene_file = h5::read_attribute_string(root.id(), "scene_file");
}

}  // namespace

void write_checkpoint_file(const std::string& run_h5, const std::string& dir, const std::string& state,
                           const CheckpointInfo& info) {
  const fs::path final_path = fs::path(dir) / kCheckpointFile;
  const fs::path tmp = fs::path(dir) / (std::string(kCheckpointFile) + ".tmp");
  copy_over(run_h5, tmp);
  {
    h5::Handle f = h5::open_file_rw(tmp.string());
    h5::Handle g = h5::create_group(f.id(), "checkpoint");
    h5::set_attribute(g.id(), "time", info.time);
    h5::set_attribute(g.id(), "realization", static_cast<double>(info.realization));
    h5::set_attribute(g.id(), "frame", static_cast<double>(info.frame));
    h5::set_attribute(g.id(), "about", std::string("state to continue this run: depostress run --resume DIR"));
    h5::write_bytes(g.id(), "state", state);
  }
  rename_into_place(tmp, final_path);
}

StoredCheckpoint read_checkpoint_file(const std::string& dir) {
  const fs::path path = fs::path(dir) / kCheckpointFile;
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) refuse(dir, "no such folder (expected the output folder of a run)");
  if (!fs::exists(path, ec))
    refuse(dir, std::string("holds no ") + kCheckpointFile +
                    " (the run wrote no checkpoint: it finished, or stopped before its first; see "
                    "output.checkpoint_interval)");
  StoredCheckpoint c;
  c.path = path.string();
  try {
    read_stored(c);
  } catch (const InputError&) {
    throw;
  } catch (const std::exception& e) {
    refuse(c.path, std::string("cannot be read (") + e.what() + ")");
  }
  return c;
}

void restore_run_file(const std::string& dir) {
  const fs::path tmp = fs::path(dir) / "run.h5.tmp";
  copy_over(fs::path(dir) / kCheckpointFile, tmp);
  {
    h5::Handle f = h5::open_file_rw(tmp.string());
    h5::remove(f.id(), "checkpoint");
  }
  rename_into_place(tmp, fs::path(dir) / "run.h5");
}

}  // namespace depostress
