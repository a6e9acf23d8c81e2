// libFuzzer target: the CSV reader of `depostress stress` (core/io/csv.cpp), with the loads
// (x,y,fx,fy,fz[,a]) and the points (x,y,z) schemas of core/cli/main.cpp. The bytes are written to
// a file, as the reader takes a path. Every input must give a table whose rows all have the
// header's width and finite cells, or throw InputError.
#include "common/types.h"
#include "io/csv.h"

#include <unistd.h>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <string>

namespace {
void check(const depostress::CsvTable& t, const std::vector<std::string>& required) {
  for (const std::string& r : required)
    if (t.column(r) < 0) __builtin_trap();
  for (const auto& row : t.rows) {
    if (row.size() != t.header.size()) __builtin_trap();
    for (double v : row)
      if (!std::isfinite(v)) __builtin_trap();
  }
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::string path = "/tmp/depostress_fuzz_csv_" + std::to_string(::getpid()) + ".csv";
  if (std::FILE* f = std::fopen(path.c_str(), "wb")) {
    std::fwrite(data, 1, size, f);
    std::fclose(f);
  } else {
    __builtin_trap();
  }
  const std::vector<std::string> loads{"x", "y", "fx", "fy", "fz"}, points{"x", "y", "z"};
  try {
    check(depostress::read_csv(path, loads, {"a"}), loads);
  } catch (const depostress::InputError&) {
  }
  try {
    check(depostress::read_csv(path, points, {}), points);
  } catch (const depostress::InputError&) {
  }
  return 0;
}
