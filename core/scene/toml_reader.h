// Schema-checked reading of one TOML table: every lookup declares the key, its type, default and
// range; whatever the file holds beyond the declared keys is reported as unknown (with the
// nearest valid name). Errors are collected, not thrown, so one run reports all of them as
// "error: FILE:LINE: section.key: what is wrong (expected ...)".
#pragma once

#include "common/types.h"

#include <toml++/toml.h>

#include <limits>
#include <memory>
#include <set>
#include <string>
#include <string_view>
#include <vector>

namespace depostress {

struct SceneKey;
enum class KeyType;
// The key table a reader checks its lookups against (scene/scene_keys.h), or none.
using KeySchema = const SceneKey* (*)(std::string_view full_path);

struct Range {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  bool lo_open = false;
  bool hi_open = false;
  static Range positive() { return {0.0, std::numeric_limits<double>::infinity(), true, true}; }
  static Range non_negative() { return {0.0, std::numeric_limits<double>::infinity(), false, true}; }
  static Range closed(double a, double b) { return {a, b, false, false}; }
  static Range open(double a, double b) { return {a, b, true, true}; }
  static Range any() { return {}; }
  bool contains(double x) const;
  std::string describe() const;
  bool operator==(const Range& o) const {
    return lo == o.lo && hi == o.hi && lo_open == o.lo_open && hi_open == o.hi_open;
  }
};

class ErrorSink {
 public:
  explicit ErrorSink(std::string file) : file_(std::move(file)) {}
  void add(const toml::source_region& where, const std::string& key, const std::string& what);
  void add_line(std::string line) { lines_.push_back(std::move(line)); }
  bool empty() const { return lines_.empty(); }
  const std::vector<std::string>& lines() const { return lines_; }
  const std::string& file() const { return file_; }

 private:
  std::string file_;
  std::vector<std::string> lines_;
};

// Reads one table `in` (may be null: the section is absent and defaults apply) and mirrors every
// resolved value into `out`, which becomes the resolved scene written with the results.
// With a `schema`, every key read must be in it with the type read (else std::logic_error: a
// parser bug, not an input error), and the overloads without range, bounds or options take
// them from the schema; sub-readers inherit it.
class TableReader {
 public:
  TableReader(const toml::table* in, toml::table* out, std::string path, ErrorSink& errors,
              KeySchema schema = nullptr);

  // Range, bounds and options from the schema.
  double number(const std::string& key, double fallback);
  double required_number(const std::string& key);
  long long integer(const std::string& key, long long fallback);
  std::string choice(const std::string& key, const std::string& fallback);
  std::vector<long long> integer_list(const std::string& key);

  double number(const std::string& key, double fallback, Range range);
  double required_number(const std::string& key, Range range);
  long long integer(const std::string& key, long long fallback, long long lo, long long hi);
  bool boolean(const std::string& key, bool fallback);
  std::string choice(const std::string& key, const std::string& fallback,
                     const std::vector<std::string>& options);
  std::string text(const std::string& key, const std::string& fallback);
  Vec3 vec3(const std::string& key, const Vec3& fallback);
  Vec2 vec2(const std::string& key, const Vec2& fallback);
  Mat3 mat3(const std::string& key, const Mat3& fallback);
  std::vector<Vec3> vec3_list(const std::string& key);
  // Rows of fixed width (e.g. [[t, vx, vy, vz], ...]); empty when absent.
  std::vector<std::vector<double>> rows(const std::string& key, std::size_t width);
  std::vector<long long> integer_list(const std::string& key, long long lo, long long hi);

  bool has(const std::string& key) const;
  // Marks `key` as handled without reading it: the caller reports it (a key refused in context).
  void consume(const std::string& key);
  TableReader sub(const std::string& key);
  std::vector<TableReader> array_of_tables(const std::string& key);

  // Reports every key of `in` that no lookup asked for. Call after the last lookup.
  void finish();

  const std::string& path() const { return path_; }
  toml::source_region where() const;
  // Where `key` is written (the table's place when it is absent).
  toml::source_region where(const std::string& key) const;

 private:
  std::string full(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }
  // The schema's entry for `key` read as `type`; nullptr without a schema.
  const SceneKey* expect(const std::string& key, KeyType type) const;
  const SceneKey* need(const std::string& key, KeyType type) const;  // expect(), and a schema is required
  const toml::node* lookup(const std::string& key);
  bool finite_number(const toml::node& n, const std::string& key, double& value);
  std::vector<std::vector<double>> read_rows(const std::string& key, std::size_t width);
  void mismatch(const toml::node& n, const std::string& key, const std::string& expected);
  template <int N>
  Eigen::Matrix<double, N, 1> fixed_vector(const std::string& key, const Eigen::Matrix<double, N, 1>& fallback);

  const toml::table* in_;
  toml::table* out_;
  std::string path_;
  ErrorSink* errors_;
  KeySchema schema_ = nullptr;
  std::set<std::string> known_;
};

// Levenshtein distance, used to suggest the nearest valid key.
std::size_t edit_distance(const std::string& a, const std::string& b);

}  // namespace depostress
