#include "io/checkpoint_file.h"

#include "common/types.h"
#include "io/hdf5_file.h"
#include "io/output_error.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <filesystem>
#include <vector>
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

// A copy the system refuses (no space, a size limit, the folder gone) is removed again: the file
// it was to replace stays as it was.
// A plain read/write loop: std::filesystem::copy_file reports a short copy as an I/O error,
// where the system said "No space left on device" or "File too large".
void copy_over(const fs::path& from, const fs::path& to) {
  const int in = ::open(from.c_str(), O_RDONLY | O_CLOEXEC);
  if (in < 0) throw_output_error(from.string(), errno);
  const int out = ::open(to.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (out < 0) {
    const int err = errno;
    ::close(in);
    throw_output_error(to.string(), err);
  }
  int err = 0;
  std::vector<char> buffer(1 << 20);
  for (;;) {
    const ssize_t n = ::read(in, buffer.data(), buffer.size());
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      if (n < 0) err = errno;
      break;
    }
    for (ssize_t done = 0; done < n && err == 0;) {
      const ssize_t w = ::write(out, buffer.data() + done, static_cast<std::size_t>(n - done));
      if (w < 0 && errno == EINTR) continue;
      if (w < 0) err = errno;
      else done += w;
    }
    if (err) break;
  }
  ::close(in);
  if (::close(out) != 0 && err == 0) err = errno;
  if (err) {
    std::error_code ignored;
    fs::remove(to, ignored);
    throw_output_error(to.string(), err);
  }
}

void rename_into_place(const fs::path& tmp, const fs::path& final_path) {
  sync_path(tmp);
  std::error_code ec;
  fs::rename(tmp, final_path, ec);
  if (ec) {
    std::error_code ignored;
    fs::remove(tmp, ignored);
    throw OutputError(final_path.string(), ec.message());
  }
  sync_path(final_path.parent_path().empty() ? fs::path(".") : final_path.parent_path());
}

// Runs `write` on the copy at `tmp`; a failure removes the copy.
template <class Write>
void edit_copy(const fs::path& tmp, Write write) {
  try {
    h5::Handle f = h5::open_file_rw(tmp.string());
    write(f);
    h5::close_file(f);
  } catch (...) {
    std::error_code ignored;
    fs::remove(tmp, ignored);
    throw;
  }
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
  edit_copy(tmp, [&](h5::Handle& f) {
    h5::Handle g = h5::create_group(f.id(), "checkpoint");
    h5::set_attribute(g.id(), "time", info.time);
    h5::set_attribute(g.id(), "realization", static_cast<double>(info.realization));
    h5::set_attribute(g.id(), "frame", static_cast<double>(info.frame));
    h5::set_attribute(g.id(), "about", std::string("state to continue this run: depostress run --resume DIR"));
    h5::write_bytes(g.id(), "state", state);
  });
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
  edit_copy(tmp, [](h5::Handle& f) { h5::remove(f.id(), "checkpoint"); });
  rename_into_place(tmp, fs::path(dir) / "run.h5");
}

}  // namespace depostress
