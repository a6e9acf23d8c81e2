#include "scene/toml_reader.h"

#include "scene/scene_keys.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace depostress {

bool Range::contains(double x) const {
  const bool above = lo_open ? x > lo : x >= lo;
  const bool below = hi_open ? x < hi : x <= hi;
  return above && below;
}

namespace {
std::string fmt_bound(double x) {
  if (std::isinf(x)) return x > 0 ? "inf" : "-inf";
  std::ostringstream s;
  s << x;
  return s.str();
}
}  // namespace

std::string Range::describe() const {
  return std::string(lo_open ? "(" : "[") + fmt_bound(lo) + ", " + fmt_bound(hi) + (hi_open ? ")" : "]");
}

void ErrorSink::add(const toml::source_region& where, const std::string& key, const std::string& what) {
  const std::string file = where.path ? *where.path : file_;
  std::ostringstream s;
  s << "error: " << file << ":" << where.begin.line << ": " << key << ": " << what;
  lines_.push_back(s.str());
}

std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> prev(b.size() + 1), cur(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) prev[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    cur[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t sub = prev[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1);
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, sub});
    }
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

TableReader::TableReader(const toml::table* in, toml::table* out, std::string path, ErrorSink& errors,
                         KeySchema schema)
    : in_(in), out_(out), path_(std::move(path)), errors_(&errors), schema_(schema) {}

const SceneKey* TableReader::expect(const std::string& key, KeyType type) const {
  if (!schema_) return nullptr;
  const SceneKey* k = schema_(full(key));
  if (!k || k->type != type)
    throw std::logic_error("the key table (core/scene/scene_keys.cpp) has no " + key_pattern(full(key)) +
                           (k ? " of the type the parser reads" : "") + ": add it there");
  return k;
}

const SceneKey* TableReader::need(const std::string& key, KeyType type) const {
  if (!schema_) throw std::logic_error("TableReader: reading " + full(key) + " without range needs a key table");
  return expect(key, type);
}

double TableReader::number(const std::string& key, double fallback) {
  return number(key, fallback, need(key, KeyType::Number)->range);
}

double TableReader::required_number(const std::string& key) {
  return required_number(key, need(key, KeyType::Number)->range);
}

long long TableReader::integer(const std::string& key, long long fallback) {
  const SceneKey* k = need(key, KeyType::Integer);
  return integer(key, fallback, k->int_lo, k->int_hi);
}

std::string TableReader::choice(const std::string& key, const std::string& fallback) {
  return choice(key, fallback, need(key, KeyType::Choice)->choices);
}

std::vector<long long> TableReader::integer_list(const std::string& key) {
  const SceneKey* k = need(key, KeyType::IntegerList);
  return integer_list(key, k->int_lo, k->int_hi);
}

toml::source_region TableReader::where() const {
  if (in_) return in_->source();
  toml::source_region r;
  r.begin.line = 1;
  return r;
}

toml::source_region TableReader::where(const std::string& key) const {
  if (in_)
    if (const toml::node* n = in_->get(key)) return n->source();
  return where();
}

bool TableReader::has(const std::string& key) const { return in_ && in_->contains(key); }

void TableReader::consume(const std::string& key) {
  if (schema_ && !schema_(full(key)))
    throw std::logic_error("the key table (core/scene/scene_keys.cpp) has no " + key_pattern(full(key)) + ": add it there");
  known_.insert(key);
}

const toml::node* TableReader::lookup(const std::string& key) {
  known_.insert(key);
  if (!in_) return nullptr;
  return in_->get(key);
}

void TableReader::mismatch(const toml::node& n, const std::string& key, const std::string& expected) {
  std::string got;
  switch (n.type()) {
    case toml::node_type::string: got = "a string"; break;
    case toml::node_type::integer: got = "an integer"; break;
    case toml::node_type::floating_point: got = "a float"; break;
    case toml::node_type::boolean: got = "a boolean"; break;
    case toml::node_type::array: got = "an array"; break;
    case toml::node_type::table: got = "a table"; break;
    default: got = "a date/time"; break;
  }
  errors_->add(n.source(), full(key), "wrong type: got " + got + " (expected " + expected + ")");
}

bool TableReader::finite_number(const toml::node& n, const std::string& key, double& value) {
  if (auto i = n.as_integer()) {
    value = static_cast<double>(i->get());
    return true;
  }
  if (auto f = n.as_floating_point()) {
    value = f->get();
    if (!std::isfinite(value)) {
      errors_->add(n.source(), full(key), "value is not finite (expected a finite number)");
      return false;
    }
    return true;
  }
  mismatch(n, key, "a number");
  return false;
}

double TableReader::number(const std::string& key, double fallback, Range range) {
  if (const SceneKey* k = expect(key, KeyType::Number); k && !(k->range == range))
    throw std::logic_error("the parser reads " + k->path + " with a range other than the key table's");
  double value = fallback;
  if (const toml::node* n = lookup(key)) {
    double v = 0.0;
    if (finite_number(*n, key, v)) {
      if (!range.contains(v)) {
        std::ostringstream s;
        s << "value " << v << " is out of range (expected a number in " << range.describe() << ")";
        errors_->add(n->source(), full(key), s.str());
      } else {
        value = v;
      }
    }
  }
  out_->insert_or_assign(key, value);
  return value;
}

double TableReader::required_number(const std::string& key, Range range) {
  if (const SceneKey* k = expect(key, KeyType::Number); k && !(k->range == range))
    throw std::logic_error("the parser reads " + k->path + " with a range other than the key table's");
  if (!has(key)) {
    known_.insert(key);
    errors_->add(where(), full(key), "missing required key (expected a number in " + range.describe() + ")");
    return std::numeric_limits<double>::quiet_NaN();
  }
  return number(key, 0.0, range);
}

long long TableReader::integer(const std::string& key, long long fallback, long long lo, long long hi) {
  if (const SceneKey* k = expect(key, KeyType::Integer); k && (k->int_lo != lo || k->int_hi != hi))
    throw std::logic_error("the parser reads " + k->path + " with bounds other than the key table's");
  long long value = fallback;
  if (const toml::node* n = lookup(key)) {
    if (auto i = n->as_integer()) {
      const long long v = i->get();
      if (v < lo || v > hi) {
        std::ostringstream s;
        s << "value " << v << " is out of range (expected an integer in [" << lo << ", " << hi << "])";
        errors_->add(n->source(), full(key), s.str());
      } else {
        value = v;
      }
    } else {
      mismatch(*n, key, "an integer");
    }
  }
  out_->insert_or_assign(key, static_cast<int64_t>(value));
  return value;
}

bool TableReader::boolean(const std::string& key, bool fallback) {
  expect(key, KeyType::Boolean);
  bool value = fallback;
  if (const toml::node* n = lookup(key)) {
    if (auto b = n->as_boolean()) value = b->get();
    else mismatch(*n, key, "true or false");
  }
  out_->insert_or_assign(key, value);
  return value;
}

std::string TableReader::text(const std::string& key, const std::string& fallback) {
  expect(key, KeyType::Text);
  std::string value = fallback;
  if (const toml::node* n = lookup(key)) {
    if (auto s = n->as_string()) value = s->get();
    else mismatch(*n, key, "a string");
  }
  out_->insert_or_assign(key, value);
  return value;
}

std::string TableReader::choice(const std::string& key, const std::string& fallback,
                                const std::vector<std::string>& options) {
  // A context may narrow the table's options (substrate.base without "layered"), never widen them.
  if (const SceneKey* k = expect(key, KeyType::Choice))
    for (const auto& o : options)
      if (std::find(k->choices.begin(), k->choices.end(), o) == k->choices.end())
        throw std::logic_error("the parser accepts \"" + o + "\" for " + k->path + ", which the key table lacks");
  std::string value = fallback;
  std::string listed;
  for (const auto& o : options) listed += (listed.empty() ? "" : "|") + o;
  if (const toml::node* n = lookup(key)) {
    if (auto s = n->as_string()) {
      if (std::find(options.begin(), options.end(), s->get()) == options.end()) {
        errors_->add(n->source(), full(key), "unknown choice \"" + s->get() + "\" (expected " + listed + ")");
      } else {
        value = s->get();
      }
    } else {
      mismatch(*n, key, "one of " + listed);
    }
  }
  out_->insert_or_assign(key, value);
  return value;
}

namespace {
toml::array to_array(const double* v, int n) {
  toml::array a;
  for (int i = 0; i < n; ++i) a.push_back(v[i]);
  return a;
}
}  // namespace

template <int N>
Eigen::Matrix<double, N, 1> TableReader::fixed_vector(const std::string& key, const Eigen::Matrix<double, N, 1>& fallback) {
  Eigen::Matrix<double, N, 1> value = fallback;
  if (const toml::node* n = lookup(key)) {
    const toml::array* a = n->as_array();
    if (!a || a->size() != N) {
      if (a)
        errors_->add(n->source(), full(key),
                     "wrong length " + std::to_string(a->size()) + " (expected " + std::to_string(N) + " numbers)");
      else
        mismatch(*n, key, "an array of " + std::to_string(N) + " numbers");
    } else {
      Eigen::Matrix<double, N, 1> v;
      bool ok = true;
      for (int i = 0; i < N; ++i) ok = finite_number(*a->get(i), key, v[i]) && ok;
      if (ok) value = v;
    }
  }
  out_->insert_or_assign(key, to_array(value.data(), N));
  return value;
}

Vec3 TableReader::vec3(const std::string& key, const Vec3& fallback) {
  expect(key, KeyType::Vector3);
  return fixed_vector<3>(key, fallback);
}
Vec2 TableReader::vec2(const std::string& key, const Vec2& fallback) {
  expect(key, KeyType::Vector2);
  return fixed_vector<2>(key, fallback);
}

std::vector<std::vector<double>> TableReader::rows(const std::string& key, std::size_t width) {
  expect(key, KeyType::Rows);
  return read_rows(key, width);
}

std::vector<std::vector<double>> TableReader::read_rows(const std::string& key, std::size_t width) {
  std::vector<std::vector<double>> value;
  if (const toml::node* n = lookup(key)) {
    const toml::array* a = n->as_array();
    if (!a) {
      mismatch(*n, key, "an array of arrays of " + std::to_string(width) + " numbers");
    } else {
      for (const toml::node& row_node : *a) {
        const toml::array* row = row_node.as_array();
        if (!row || row->size() != width) {
          errors_->add(row_node.source(), full(key),
                       "each row must hold " + std::to_string(width) + " numbers");
          continue;
        }
        std::vector<double> r(width);
        bool ok = true;
        for (std::size_t i = 0; i < width; ++i) ok = finite_number(*row->get(i), key, r[i]) && ok;
        if (ok) value.push_back(r);
      }
    }
  }
  if (!value.empty()) {
    toml::array out_rows;
    for (const auto& r : value) out_rows.push_back(to_array(r.data(), static_cast<int>(r.size())));
    out_->insert_or_assign(key, std::move(out_rows));
  }
  return value;
}

Mat3 TableReader::mat3(const std::string& key, const Mat3& fallback) {
  expect(key, KeyType::Matrix3);
  if (!has(key)) {
    known_.insert(key);
    return fallback;
  }
  auto r = read_rows(key, 3);
  if (r.size() != 3) {
    if (const toml::node* n = in_->get(key); n && n->is_array())
      errors_->add(n->source(), full(key), "expected a 3x3 matrix as [[a,b,c],[d,e,f],[g,h,i]]");
    return fallback;
  }
  Mat3 m;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) m(i, j) = r[i][j];
  return m;
}

std::vector<Vec3> TableReader::vec3_list(const std::string& key) {
  expect(key, KeyType::Vec3List);
  std::vector<Vec3> out;
  for (const auto& r : read_rows(key, 3)) out.emplace_back(r[0], r[1], r[2]);
  return out;
}

std::vector<long long> TableReader::integer_list(const std::string& key, long long lo, long long hi) {
  if (const SceneKey* k = expect(key, KeyType::IntegerList); k && (k->int_lo != lo || k->int_hi != hi))
    throw std::logic_error("the parser reads " + k->path + " with bounds other than the key table's");
  std::vector<long long> value;
  if (const toml::node* n = lookup(key)) {
    const toml::array* a = n->as_array();
    if (!a) {
      mismatch(*n, key, "an array of integers");
    } else {
      for (const toml::node& e : *a) {
        auto i = e.as_integer();
        if (!i || i->get() < lo || i->get() > hi) {
          errors_->add(e.source(), full(key),
                       "each entry must be an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
          continue;
        }
        value.push_back(i->get());
      }
    }
  }
  toml::array out_list;
  for (long long v : value) out_list.push_back(static_cast<int64_t>(v));
  out_->insert_or_assign(key, std::move(out_list));
  return value;
}

TableReader TableReader::sub(const std::string& key) {
  expect(key, KeyType::Table);
  const toml::table* child = nullptr;
  if (const toml::node* n = lookup(key)) {
    child = n->as_table();
    if (!child) mismatch(*n, key, "a table");
  }
  auto [it, inserted] = out_->insert_or_assign(key, toml::table{});
  (void)inserted;
  return TableReader(child, it->second.as_table(), full(key), *errors_, schema_);
}

std::vector<TableReader> TableReader::array_of_tables(const std::string& key) {
  expect(key, KeyType::TableArray);
  std::vector<TableReader> readers;
  const toml::array* arr = nullptr;
  if (const toml::node* n = lookup(key)) {
    arr = n->as_array();
    if (!arr || !arr->is_array_of_tables()) {
      mismatch(*n, key, "an array of tables [[" + full(key) + "]]");
      arr = nullptr;
    }
  }
  if (!arr) return readers;
  auto [it, inserted] = out_->insert_or_assign(key, toml::array{});
  (void)inserted;
  toml::array* out_arr = it->second.as_array();
  for (std::size_t k = 0; k < arr->size(); ++k) out_arr->push_back(toml::table{});
  for (std::size_t k = 0; k < arr->size(); ++k) {
    readers.emplace_back(arr->get(k)->as_table(), out_arr->get(k)->as_table(),
                         full(key) + "[" + std::to_string(k) + "]", *errors_, schema_);
  }
  return readers;
}

void TableReader::finish() {
  if (!in_) return;
  for (const auto& [k, node] : *in_) {
    const std::string key(k.str());
    if (known_.count(key)) continue;
    std::string best;
    std::size_t best_d = 1000;
    for (const auto& cand : known_) {
      const std::size_t d = edit_distance(key, cand);
      if (d < best_d) best_d = d, best = cand;
    }
    std::string msg = "unknown key";
    const std::size_t limit = std::max<std::size_t>(2, key.size() / 3);
    if (!best.empty() && best_d <= limit) msg += " (did you mean \"" + best + "\"?)";
    else {
      msg += " (expected one of:";
      for (const auto& cand : known_) msg += " " + cand;
      msg += ")";
    }
    // A key added by --set has no position of its own; its value knows where it came from.
    errors_->add(k.source().begin.line > 0 ? k.source() : node.source(), full(key), msg);
  }
}

}  // namespace depostress
