// A run file's key numbers as text (tests/golden/README.md): per dataset its shape and min, max,
// mean and root mean square, per attribute its value, all to 8 significant digits, one line per
// object in name order. The golden replays store it beside their run.h5 so that a change to a
// golden file shows in review, and compare a fresh run with it number by number.
#pragma once

#include <hdf5.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

namespace depostress::testing {

// One line: what it is (path, kind, shape or text) and its numbers.
struct SummaryEntry {
  std::string key;
  std::vector<double> numbers;
  std::string text;  // a string's value (or its length and hash when long)
};

namespace run_summary_detail {

inline std::string number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.8g", v);
  return buf;
}

// FNV-1a: a long string's fingerprint.
inline std::string fingerprint(const std::string& s) {
  std::uint64_t h = 1469598103934665603ull;
  for (const unsigned char c : s) h = (h ^ c) * 1099511628211ull;
  char buf[64];
  std::snprintf(buf, sizeof buf, "<%zu chars, fnv1a %016llx>", s.size(), static_cast<unsigned long long>(h));
  return buf;
}

inline std::string shown(const std::string& s) {
  if (s.size() <= 100 && s.find('\n') == std::string::npos) return "\"" + s + "\"";
  return fingerprint(s);
}

inline std::string read_text(hid_t owner, bool dataset) {
  const hid_t type = dataset ? H5Dget_type(owner) : H5Aget_type(owner);
  std::string out;
  if (H5Tis_variable_str(type) > 0) {
    char* p = nullptr;
    const hid_t mem = H5Tcopy(H5T_C_S1);
    H5Tset_size(mem, H5T_VARIABLE);
    if ((dataset ? H5Dread(owner, mem, H5S_ALL, H5S_ALL, H5P_DEFAULT, &p) : H5Aread(owner, mem, &p)) >= 0 && p) {
      out = p;
      H5free_memory(p);
    }
    H5Tclose(mem);
  } else {
    std::string buf(H5Tget_size(type), '\0');
    if ((dataset ? H5Dread(owner, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, buf.data()) : H5Aread(owner, type, buf.data())) >= 0)
      out = buf.substr(0, buf.find('\0'));
  }
  H5Tclose(type);
  return out;
}

// The values as doubles (integers converted by HDF5) and the shape.
inline std::vector<double> read_numbers(hid_t owner, bool dataset, std::vector<hsize_t>& shape) {
  const hid_t space = dataset ? H5Dget_space(owner) : H5Aget_space(owner);
  const int rank = H5Sget_simple_extent_ndims(space);
  shape.assign(static_cast<std::size_t>(std::max(rank, 0)), 0);
  if (rank > 0) H5Sget_simple_extent_dims(space, shape.data(), nullptr);
  std::vector<double> v(static_cast<std::size_t>(H5Sget_simple_extent_npoints(space)));
  H5Sclose(space);
  if (!v.empty()) {
    const herr_t r = dataset ? H5Dread(owner, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data())
                             : H5Aread(owner, H5T_NATIVE_DOUBLE, v.data());
    if (r < 0) v.assign(v.size(), std::numeric_limits<double>::quiet_NaN());
  }
  return v;
}

inline bool is_string(hid_t owner, bool dataset) {
  const hid_t type = dataset ? H5Dget_type(owner) : H5Aget_type(owner);
  const bool s = H5Tget_class(type) == H5T_STRING;
  H5Tclose(type);
  return s;
}

inline std::string shape_text(const std::vector<hsize_t>& shape) {
  std::string s = "[";
  for (std::size_t k = 0; k < shape.size(); ++k) s += (k ? " x " : "") + std::to_string(shape[k]);
  return s + "]";
}

struct Walk {
  std::vector<SummaryEntry>* out;
  std::string where;
};

inline herr_t attribute(hid_t object, const char* name, const H5A_info_t*, void* data) {
  auto* w = static_cast<Walk*>(data);
  const hid_t a = H5Aopen(object, name, H5P_DEFAULT);
  SummaryEntry e{w->where + " @" + name, {}, {}};
  if (is_string(a, false)) {
    e.text = shown(read_text(a, false));
  } else {
    std::vector<hsize_t> shape;
    e.numbers = read_numbers(a, false, shape);
  }
  H5Aclose(a);
  w->out->push_back(std::move(e));
  return 0;
}

inline herr_t object(hid_t file, const char* name, const H5O_info_t* info, void* data) {
  auto* out = static_cast<std::vector<SummaryEntry>*>(data);
  const std::string path = std::string(name) == "." ? "/" : "/" + std::string(name);
  const hid_t o = H5Oopen(file, name, H5P_DEFAULT);
  if (info->type == H5O_TYPE_DATASET) {
    SummaryEntry e{path, {}, {}};
    if (is_string(o, true)) {
      e.text = shown(read_text(o, true));
    } else {
      std::vector<hsize_t> shape;
      const std::vector<double> v = read_numbers(o, true, shape);
      e.key += " " + shape_text(shape);
      if (!v.empty()) {
        double lo = v.front(), hi = v.front();
        long double sum = 0.0L, sq = 0.0L;
        for (const double x : v) lo = std::min(lo, x), hi = std::max(hi, x), sum += x, sq += static_cast<long double>(x) * x;
        const long double n = static_cast<long double>(v.size());
        e.numbers = {lo, hi, static_cast<double>(sum / n), static_cast<double>(std::sqrt(sq / n))};
      }
    }
    out->push_back(std::move(e));
  }
  Walk w{out, path};
  H5Aiterate2(o, H5_INDEX_NAME, H5_ITER_INC, nullptr, attribute, &w);
  H5Oclose(o);
  return 0;
}

}  // namespace run_summary_detail

// Every object of the file at `path` in name order (a hard-linked dataset once, under its first
// name); empty when the file cannot be opened.
inline std::vector<SummaryEntry> summarize_run_file(const std::string& path) {
  std::vector<SummaryEntry> out;
  const hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (f < 0) return out;
  H5Ovisit2(f, H5_INDEX_NAME, H5_ITER_INC, run_summary_detail::object, &out, H5O_INFO_BASIC);
  H5Fclose(f);
  return out;
}

// The text form: a header line, then "KEY: NUMBERS" or "KEY: TEXT" per entry (datasets: min max
// mean rms; attributes: their values).
inline std::string summary_text(const std::vector<SummaryEntry>& entries) {
  std::string s = "# run file summary (tests/golden/README.md): dataset [shape]: min max mean rms; @attribute: value\n";
  for (const SummaryEntry& e : entries) {
    s += e.key + ":";
    for (const double x : e.numbers) s += " " + run_summary_detail::number(x);
    if (!e.text.empty()) s += " " + e.text;
    s += "\n";
  }
  return s;
}

}  // namespace depostress::testing
