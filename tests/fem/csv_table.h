// A CSV of numbers by column name (depostress-fem's single-patch output: a header, then one row
// per point), for the FEM tests that run the executable and read what it wrote.
#pragma once

#include <cstddef>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace depostress::testing {

struct CsvTable {
  std::map<std::string, std::vector<double>> col;
  std::size_t rows = 0;
};

inline CsvTable read_csv_table(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  std::vector<std::string> names;
  std::stringstream hs(line);
  std::string cell;
  while (std::getline(hs, cell, ',')) names.push_back(cell);
  CsvTable t;
  while (std::getline(in, line)) {
    std::stringstream ss(line);
    for (std::size_t c = 0; c < names.size() && std::getline(ss, cell, ','); ++c) t.col[names[c]].push_back(std::stod(cell));
    ++t.rows;
  }
  return t;
}

}  // namespace depostress::testing
