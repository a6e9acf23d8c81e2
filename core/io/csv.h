// Minimal, strict CSV tables for the `stress` command: a header line of names, then rows of
// numbers. Errors name the file, the line and the column.
#pragma once

#include <map>
#include <string>
#include <vector>

namespace depostress {

struct CsvTable {
  std::vector<std::string> header;
  std::vector<std::vector<double>> rows;
  int column(const std::string& name) const;  // -1 when absent
};

// Reads `path`; every name in `required` must be in the header; every cell must be a finite
// number. Throws InputError.
CsvTable read_csv(const std::string& path, const std::vector<std::string>& required,
                  const std::vector<std::string>& optional);

}  // namespace depostress
