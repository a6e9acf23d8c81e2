#include "io/hdf5_file.h"

#include "common/types.h"
#include "io/output_error.h"

#include <cerrno>
#include <cstdlib>
#include <filesystem>

#include <stdexcept>

namespace depostress::h5 {

namespace {

// The system error under the HDF5 failure on the error stack now, if any: the file driver
// records "filename = '...'" and "errno = N" when write(), ftruncate() or an extension fails.
struct SystemFault {
  int err = 0;
  std::string file;
};
herr_t find_system_fault(unsigned, const H5E_error2_t* e, void* data) {
  auto* f = static_cast<SystemFault*>(data);
  if (f->err != 0 || e->desc == nullptr) return 0;
  const std::string d = e->desc;
  const std::size_t at = d.find("errno = ");
  if (at == std::string::npos) return 0;
  f->err = std::atoi(d.c_str() + at + 8);
  for (const std::string key : {"filename = '", "name = '"}) {  // writes; opening or creating
    const std::size_t name = d.find(key);
    if (name == std::string::npos) continue;
    const std::size_t from = name + key.size();
    f->file = d.substr(from, d.find('\'', from) - from);
    break;
  }
  return 0;
}

// An HDF5 call failed: an OutputError when the system refused a write (no space, quota, I/O
// error, file size limit), otherwise an internal error naming the operation.
[[noreturn]] void fail(const std::string& what) {
  SystemFault f;
  H5Ewalk2(H5E_DEFAULT, H5E_WALK_DOWNWARD, find_system_fault, &f);
  H5Eclear2(H5E_DEFAULT);
  if (f.err != 0) throw OutputError(f.file.empty() ? "(HDF5 file)" : f.file, system_reason(f.err));
  throw std::runtime_error("HDF5: " + what + " failed");
}
void check(herr_t status, const std::string& what) {
  if (status < 0) fail(what);
}
hid_t checked(hid_t id, const std::string& what) {
  if (id < 0) fail(what);
  return id;
}
Handle simple_space(std::size_t rows, std::size_t cols) {
  hsize_t dims[2] = {rows, cols};
  return Handle(checked(H5Screate_simple(cols == 1 ? 1 : 2, dims, nullptr), "dataspace"), H5Sclose);
}
void write_units(hid_t dset, const std::string& units) { set_attribute(dset, "units", units); }

struct Silence {  // HDF5 prints its own stack on errors; we report ours instead
  Silence() {
    // libhdf5 1.10 keeps a file whose close failed (the disk full, a size limit) half closed, and
    // closing it again at exit crashes (a segfault after the error was reported): the library is
    // not shut down at exit. Every file here is closed by its owner (h5::Handle) before.
    H5dont_atexit();
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  }
};
const Silence silence_once;
}  // namespace

Handle create_file(const std::string& path) {
  const hid_t id = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  if (id < 0) {
    SystemFault f;  // the folder checked by prepare_output_* went, or the disk is full
    H5Ewalk2(H5E_DEFAULT, H5E_WALK_DOWNWARD, find_system_fault, &f);
    H5Eclear2(H5E_DEFAULT);
    if (f.err != 0) throw OutputError(path, system_reason(f.err));
    throw InputError("error: " + path + ":0: (output): cannot create the HDF5 file");
  }
  return Handle(id, H5Fclose);
}

Handle open_file(const std::string& path) {
  const hid_t id = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (id < 0) throw InputError("error: " + path + ":0: (input): cannot open as an HDF5 file");
  return Handle(id, H5Fclose);
}

Handle open_file_rw(const std::string& path) {
  const hid_t id = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  if (id < 0) {
    H5Eclear2(H5E_DEFAULT);
    // Removed (with its folder) under a running run, which reopens run.h5 after each checkpoint:
    // an output error, exit 4. (The folder may still be there while it is being removed.)
    if (!std::filesystem::exists(path)) throw OutputError(path, system_reason(ENOENT));
    throw InputError("error: " + path + ":0: (input): cannot open as an HDF5 file for writing");
  }
  return Handle(id, H5Fclose);
}

Handle create_group(hid_t parent, const std::string& name) {
  return Handle(checked(H5Gcreate2(parent, name.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), "create group " + name),
                H5Gclose);
}

Handle open_group(hid_t parent, const std::string& name) {
  return Handle(checked(H5Gopen2(parent, name.c_str(), H5P_DEFAULT), "open group " + name), H5Gclose);
}

bool exists(hid_t parent, const std::string& path) {
  // Walk the path component by component (H5Lexists needs every parent to exist).
  std::size_t pos = 0;
  while (pos != std::string::npos) {
    pos = path.find('/', pos + 1);
    const std::string part = path.substr(0, pos);
    if (H5Lexists(parent, part.c_str(), H5P_DEFAULT) <= 0) return false;
  }
  return true;
}

void write_doubles(hid_t parent, const std::string& name, std::span<const double> data, std::size_t rows,
                   std::size_t cols, const std::string& units) {
  if (rows * cols != data.size()) throw std::logic_error("write_doubles: shape mismatch for " + name);
  Handle space = simple_space(rows, cols);
  Handle dset(checked(H5Dcreate2(parent, name.c_str(), H5T_IEEE_F64LE, space.id(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
                      "create dataset " + name),
              H5Dclose);
  if (!data.empty()) check(H5Dwrite(dset.id(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, data.data()), "write " + name);
  write_units(dset.id(), units);
}

void write_rows(hid_t parent, const std::string& name, const std::vector<double>& data, std::size_t cols,
                std::size_t first_row, const std::string& units) {
  if (cols == 0 || data.size() % cols != 0) throw std::logic_error("write_rows: shape mismatch for " + name);
  const int rank = cols == 1 ? 1 : 2;
  if (H5Lexists(parent, name.c_str(), H5P_DEFAULT) <= 0) {
    hsize_t dims[2] = {0, cols}, max_dims[2] = {H5S_UNLIMITED, cols}, chunk[2] = {1024, cols};
    Handle space(checked(H5Screate_simple(rank, dims, max_dims), "dataspace"), H5Sclose);
    Handle props(checked(H5Pcreate(H5P_DATASET_CREATE), "dataset properties"), H5Pclose);
    check(H5Pset_chunk(props.id(), rank, chunk), "chunk " + name);
    Handle dset(checked(H5Dcreate2(parent, name.c_str(), H5T_IEEE_F64LE, space.id(), H5P_DEFAULT, props.id(), H5P_DEFAULT),
                        "create dataset " + name),
                H5Dclose);
    write_units(dset.id(), units);
  }
  const hsize_t add = data.size() / cols;
  Handle dset(checked(H5Dopen2(parent, name.c_str(), H5P_DEFAULT), "open dataset " + name), H5Dclose);
  const hsize_t start[2] = {first_row, 0}, count[2] = {add, cols}, grown[2] = {first_row + add, cols};
  check(H5Dset_extent(dset.id(), grown), "extend " + name);
  if (add == 0) return;
  Handle file_space(checked(H5Dget_space(dset.id()), "dataspace of " + name), H5Sclose);
  check(H5Sselect_hyperslab(file_space.id(), H5S_SELECT_SET, start, nullptr, count, nullptr), "select rows of " + name);
  Handle mem_space(checked(H5Screate_simple(rank, count, nullptr), "dataspace"), H5Sclose);
  check(H5Dwrite(dset.id(), H5T_NATIVE_DOUBLE, mem_space.id(), file_space.id(), H5P_DEFAULT, data.data()), "append " + name);
}

void write_int64(hid_t parent, const std::string& name, const std::vector<std::int64_t>& data, const std::string& units) {
  Handle space = simple_space(data.size(), 1);
  Handle dset(checked(H5Dcreate2(parent, name.c_str(), H5T_STD_I64LE, space.id(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
                      "create dataset " + name),
              H5Dclose);
  if (!data.empty()) check(H5Dwrite(dset.id(), H5T_NATIVE_INT64, H5S_ALL, H5S_ALL, H5P_DEFAULT, data.data()), "write " + name);
  write_units(dset.id(), units);
}

namespace {
Handle string_type(std::size_t size) {
  Handle t(checked(H5Tcopy(H5T_C_S1), "string type"), H5Tclose);
  check(H5Tset_size(t.id(), size == 0 ? 1 : size), "string size");
  check(H5Tset_cset(t.id(), H5T_CSET_UTF8), "string cset");
  return t;
}
}  // namespace

void write_string(hid_t parent, const std::string& name, const std::string& text) {
  Handle type = string_type(text.size());
  Handle space(checked(H5Screate(H5S_SCALAR), "scalar space"), H5Sclose);
  Handle dset(checked(H5Dcreate2(parent, name.c_str(), type.id(), space.id(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
                      "create dataset " + name),
              H5Dclose);
  const std::string padded = text.empty() ? std::string(1, '\0') : text;
  check(H5Dwrite(dset.id(), type.id(), H5S_ALL, H5S_ALL, H5P_DEFAULT, padded.data()), "write " + name);
}

void write_bytes(hid_t parent, const std::string& name, const std::string& bytes) {
  const hsize_t dims[1] = {bytes.size()};
  Handle space(checked(H5Screate_simple(1, dims, nullptr), "dataspace"), H5Sclose);
  Handle dset(checked(H5Dcreate2(parent, name.c_str(), H5T_STD_U8LE, space.id(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
                      "create dataset " + name),
              H5Dclose);
  if (!bytes.empty())
    check(H5Dwrite(dset.id(), H5T_NATIVE_UCHAR, H5S_ALL, H5S_ALL, H5P_DEFAULT, bytes.data()), "write " + name);
}

std::string read_bytes(hid_t parent, const std::string& name) {
  Handle dset(checked(H5Dopen2(parent, name.c_str(), H5P_DEFAULT), "open dataset " + name), H5Dclose);
  Handle space(checked(H5Dget_space(dset.id()), "dataspace of " + name), H5Sclose);
  if (H5Sget_simple_extent_ndims(space.id()) != 1) throw std::runtime_error("HDF5: " + name + " is not a byte array");
  hsize_t n = 0;
  H5Sget_simple_extent_dims(space.id(), &n, nullptr);
  std::string bytes(n, '\0');
  if (n) check(H5Dread(dset.id(), H5T_NATIVE_UCHAR, H5S_ALL, H5S_ALL, H5P_DEFAULT, bytes.data()), "read " + name);
  return bytes;
}

void remove(hid_t parent, const std::string& path) { check(H5Ldelete(parent, path.c_str(), H5P_DEFAULT), "unlink " + path); }

void set_attribute(hid_t object, const std::string& name, double value) {
  Handle space(checked(H5Screate(H5S_SCALAR), "scalar space"), H5Sclose);
  Handle attr(checked(H5Acreate2(object, name.c_str(), H5T_IEEE_F64LE, space.id(), H5P_DEFAULT, H5P_DEFAULT),
                      "create attribute " + name),
              H5Aclose);
  check(H5Awrite(attr.id(), H5T_NATIVE_DOUBLE, &value), "write attribute " + name);
}

void set_attribute(hid_t object, const std::string& name, const std::string& value) {
  Handle type = string_type(value.size());
  Handle space(checked(H5Screate(H5S_SCALAR), "scalar space"), H5Sclose);
  Handle attr(checked(H5Acreate2(object, name.c_str(), type.id(), space.id(), H5P_DEFAULT, H5P_DEFAULT),
                      "create attribute " + name),
              H5Aclose);
  const std::string padded = value.empty() ? std::string(1, '\0') : value;
  check(H5Awrite(attr.id(), type.id(), padded.data()), "write attribute " + name);
}

std::vector<double> read_doubles(hid_t parent, const std::string& name, std::size_t* rows, std::size_t* cols) {
  Handle dset(checked(H5Dopen2(parent, name.c_str(), H5P_DEFAULT), "open dataset " + name), H5Dclose);
  Handle space(H5Dget_space(dset.id()), H5Sclose);
  hsize_t dims[2] = {0, 1};
  const int rank = H5Sget_simple_extent_ndims(space.id());
  // dims holds two: a dataset of higher rank (a damaged or foreign file) is refused before the
  // library writes past it.
  if (rank < 1 || rank > 2) throw std::runtime_error("HDF5: " + name + " is not a vector or a matrix of numbers");
  H5Sget_simple_extent_dims(space.id(), dims, nullptr);
  if (rank == 1) dims[1] = 1;
  std::vector<double> data(dims[0] * dims[1]);
  if (!data.empty()) check(H5Dread(dset.id(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, data.data()), "read " + name);
  if (rows) *rows = dims[0];
  if (cols) *cols = dims[1];
  return data;
}

std::vector<std::int64_t> read_int64(hid_t parent, const std::string& name) {
  Handle dset(checked(H5Dopen2(parent, name.c_str(), H5P_DEFAULT), "open dataset " + name), H5Dclose);
  Handle space(H5Dget_space(dset.id()), H5Sclose);
  const hssize_t n = H5Sget_simple_extent_npoints(space.id());
  std::vector<std::int64_t> data(static_cast<std::size_t>(n));
  if (n > 0) check(H5Dread(dset.id(), H5T_NATIVE_INT64, H5S_ALL, H5S_ALL, H5P_DEFAULT, data.data()), "read " + name);
  return data;
}

std::string read_string(hid_t parent, const std::string& name) {
  Handle dset(checked(H5Dopen2(parent, name.c_str(), H5P_DEFAULT), "open dataset " + name), H5Dclose);
  Handle type(H5Dget_type(dset.id()), H5Tclose);
  std::string s(H5Tget_size(type.id()), '\0');
  check(H5Dread(dset.id(), type.id(), H5S_ALL, H5S_ALL, H5P_DEFAULT, s.data()), "read " + name);
  while (!s.empty() && s.back() == '\0') s.pop_back();
  return s;
}

double read_attribute_double(hid_t object, const std::string& name) {
  Handle attr(checked(H5Aopen(object, name.c_str(), H5P_DEFAULT), "open attribute " + name), H5Aclose);
  double v = 0.0;
  check(H5Aread(attr.id(), H5T_NATIVE_DOUBLE, &v), "read attribute " + name);
  return v;
}

std::string read_attribute_string(hid_t object, const std::string& name) {
  Handle attr(checked(H5Aopen(object, name.c_str(), H5P_DEFAULT), "open attribute " + name), H5Aclose);
  Handle type(H5Aget_type(attr.id()), H5Tclose);
  std::string s(H5Tget_size(type.id()), '\0');
  check(H5Aread(attr.id(), type.id(), s.data()), "read attribute " + name);
  while (!s.empty() && s.back() == '\0') s.pop_back();
  return s;
}

void flush(hid_t file) { check(H5Fflush(file, H5F_SCOPE_GLOBAL), "flush"); }

std::uintmax_t file_size(hid_t file) {
  hsize_t size = 0;
  if (H5Fget_filesize(file, &size) < 0) H5Eclear2(H5E_DEFAULT);
  return size;
}

void close_file(Handle& file) {
  if (!file) return;
  const hid_t id = file.id();
  file.release();
  check(H5Fclose(id), "close");
}

}  // namespace depostress::h5
