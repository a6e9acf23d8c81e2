#include "io/csv.h"

#include "common/types.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace depostress {

int CsvTable::column(const std::string& name) const {
  auto it = std::find(header.begin(), header.end(), name);
  return it == header.end() ? -1 : static_cast<int>(it - header.begin());
}

namespace {
std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return "";
  const auto e = s.find_last_not_of(" \t\r");
  return s.substr(b, e - b + 1);
}
std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> cells;
  std::stringstream ss(line);
  std::string c;
  while (std::getline(ss, c, ',')) cells.push_back(trim(c));
  if (!line.empty() && line.back() == ',') cells.emplace_back();
  return cells;
}
}  // namespace

CsvTable read_csv(const std::string& path, const std::vector<std::string>& required,
                  const std::vector<std::string>& optional) {
  std::ifstream in(path);
  if (!in) throw InputError("error: " + path + ":0: (file): cannot open the CSV file");
  // A folder opens like a file but reads as nothing: say so rather than "missing header line".
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    throw InputError("error: " + path + ":0: (file): cannot read the CSV file (it is a folder)");
  auto fail = [&](int line, const std::string& key, const std::string& what) {
    throw InputError("error: " + path + ":" + std::to_string(line) + ": " + key + ": " + what);
  };
  CsvTable t;
  std::string line;
  int n = 0;
  while (std::getline(in, line)) {
    ++n;
    if (trim(line).empty() || trim(line)[0] == '#') continue;
    t.header = split(line);
    break;
  }
  if (t.header.empty()) fail(n, "(header)", "missing header line (expected the columns " + [&] {
    std::string s;
    for (const auto& r : required) s += (s.empty() ? "" : ",") + r;
    return s;
  }() + ")");
  for (std::size_t c = 0; c < t.header.size(); ++c)  // a second fz would be read silently as the first
    if (std::find(t.header.begin(), t.header.begin() + static_cast<std::ptrdiff_t>(c), t.header[c]) !=
        t.header.begin() + static_cast<std::ptrdiff_t>(c))
      fail(n, t.header[c], "column named twice");
  for (const auto& name : t.header)
    if (std::find(required.begin(), required.end(), name) == required.end() &&
        std::find(optional.begin(), optional.end(), name) == optional.end())
      fail(n, name, "unknown column");
  for (const auto& r : required)
    if (t.column(r) < 0) fail(n, r, "missing required column");
  while (std::getline(in, line)) {
    ++n;
    if (trim(line).empty() || trim(line)[0] == '#') continue;
    const auto cells = split(line);
    if (cells.size() != t.header.size())
      fail(n, "(row)", "has " + std::to_string(cells.size()) + " cells (expected " + std::to_string(t.header.size()) + ")");
    std::vector<double> row(cells.size());
    for (std::size_t c = 0; c < cells.size(); ++c) {
      char* end = nullptr;
      row[c] = std::strtod(cells[c].c_str(), &end);
      if (cells[c].empty() || *end != '\0' || !std::isfinite(row[c]))
        fail(n, t.header[c], "\"" + cells[c] + "\" is not a finite number");
    }
    t.rows.push_back(std::move(row));
  }
  return t;
}

}  // namespace depostress
