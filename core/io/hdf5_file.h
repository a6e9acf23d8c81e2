// Thin RAII layer over HDF5's C API (the parallel flavour deal.II also links; see CMakeLists).
// Datasets carry a `units` attribute; frames are flushed as written. A write the system refuses
// (no space, quota, I/O error, file size limit) throws OutputError with the file and the reason.
#pragma once

#include <hdf5.h>

#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace depostress::h5 {

class Handle {
 public:
  Handle() = default;
  Handle(hid_t id, herr_t (*close)(hid_t)) : id_(id), close_(close) {}
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  Handle(Handle&& o) noexcept : id_(o.id_), close_(o.close_) { o.id_ = -1; }
  Handle& operator=(Handle&& o) noexcept {
    if (this != &o) reset(), id_ = o.id_, close_ = o.close_, o.id_ = -1;
    return *this;
  }
  ~Handle() { reset(); }
  void reset() {
    if (id_ >= 0 && close_) close_(id_);
    id_ = -1;
  }
  hid_t id() const { return id_; }
  void release() { id_ = -1; }  // the caller closes it (close_file, which reports a failure)
  explicit operator bool() const { return id_ >= 0; }

 private:
  hid_t id_ = -1;
  herr_t (*close_)(hid_t) = nullptr;
};

Handle create_file(const std::string& path);  // truncates
Handle open_file(const std::string& path);    // read-only
Handle open_file_rw(const std::string& path); // read-write (a run continued from a checkpoint)
Handle create_group(hid_t parent, const std::string& name);
Handle open_group(hid_t parent, const std::string& name);
bool exists(hid_t parent, const std::string& path);

// rows x cols doubles (cols = 1 for a vector), written from the caller's memory.
void write_doubles(hid_t parent, const std::string& name, std::span<const double> data, std::size_t rows,
                   std::size_t cols, const std::string& units);
inline void write_doubles(hid_t parent, const std::string& name, const std::vector<double>& data, std::size_t rows,
                          std::size_t cols, const std::string& units) {
  write_doubles(parent, name, std::span<const double>(data), rows, cols, units);
}
// A dataset that grows along its rows (chunked, unlimited): the first call creates it (1-D for
// cols = 1, as write_doubles), every call writes data.size() / cols rows from row `first_row` on
// and sets the length to their end (no rows: cuts it to `first_row`). For series written while a run goes, so a run that is killed
// keeps what it had written; a call repeated after a failed one writes the same rows again.
void write_rows(hid_t parent, const std::string& name, const std::vector<double>& data, std::size_t cols,
                std::size_t first_row, const std::string& units);
// The size of the open file on disk [bytes].
std::uintmax_t file_size(hid_t file);
void write_int64(hid_t parent, const std::string& name, const std::vector<std::int64_t>& data,
                 const std::string& units = "1");
void write_string(hid_t parent, const std::string& name, const std::string& text);
// Raw bytes as a 1-D uint8 dataset (a checkpoint's state).
void write_bytes(hid_t parent, const std::string& name, const std::string& bytes);
std::string read_bytes(hid_t parent, const std::string& name);
// Unlinks `path` (a group or dataset) from the file.
void remove(hid_t parent, const std::string& path);
void set_attribute(hid_t object, const std::string& name, double value);
void set_attribute(hid_t object, const std::string& name, const std::string& value);

std::vector<double> read_doubles(hid_t parent, const std::string& name, std::size_t* rows = nullptr,
                                 std::size_t* cols = nullptr);
std::vector<std::int64_t> read_int64(hid_t parent, const std::string& name);
std::string read_string(hid_t parent, const std::string& name);
double read_attribute_double(hid_t object, const std::string& name);
std::string read_attribute_string(hid_t object, const std::string& name);

// Both throw OutputError when the system refuses the write (io/output_error.h). close_file
// closes the handle whatever happens.
void flush(hid_t file);
void close_file(Handle& file);

}  // namespace depostress::h5
