// The reference tables of tests/reference/layered/ (the independent extended-precision solution
// of verification/layered_reference/): one row per point, the stresses per unit disc pressure q.
// Read by the layered model's unit test and by the FEM's layered test.
#pragma once

#include "common/types.h"
#include "substrate/stress_tensor.h"

#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace depostress::testing {

struct LayeredReferenceRow {
  Vec3 point;        // x, y, depth [m]
  std::string side;  // above | below | inside (of an interface)
  Stress s;          // xx, yy, zz, xy, yz, zx per unit q
};

// Throws std::runtime_error naming the file and line for a missing file, another header or a row
// that is not ten fields, so that a damaged table fails its test instead of shrinking it.
inline std::vector<LayeredReferenceRow> read_layered_reference(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path.string() + ": cannot open the reference table");
  const auto fail = [&](int line, const std::string& what) {
    throw std::runtime_error(path.string() + ":" + std::to_string(line) + ": " + what);
  };
  std::vector<LayeredReferenceRow> rows;
  std::string line;
  bool header = false;
  for (int n = 1; std::getline(in, line); ++n) {
    if (line.empty() || line[0] == '#') continue;
    if (!header) {
      if (line != "x,y,z,side,sxx,syy,szz,sxy,syz,szx") fail(n, "header " + line + " (expected x,y,z,side,sxx,...,szx)");
      header = true;
      continue;
    }
    std::stringstream ss(line);
    std::vector<std::string> c;
    for (std::string cell; std::getline(ss, cell, ',');) c.push_back(cell);
    if (c.size() != 10) fail(n, std::to_string(c.size()) + " fields (expected 10)");
    LayeredReferenceRow r;
    r.point = Vec3(std::stod(c[0]), std::stod(c[1]), std::stod(c[2]));
    r.side = c[3];
    for (int k = 0; k < 6; ++k) r.s.data()[k] = std::stod(c[4 + k]);
    rows.push_back(r);
  }
  if (rows.empty()) fail(0, "no rows");
  return rows;
}

}  // namespace depostress::testing
