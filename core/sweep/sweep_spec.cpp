#include "sweep/sweep_spec.h"

#include "common/types.h"
#include "scene/toml_reader.h"

#include <toml++/toml.h>

#include <charconv>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

namespace depostress {

namespace {

std::string at(const std::string& file, const toml::source_region& where, const std::string& key, const std::string& what) {
  return "error: " + file + ":" + std::to_string(where.begin.line) + ": " + key + ": " + what;
}

// TOML text of a value; floats in their shortest round-trip form (0.7, not 0.69999999999999996).
std::string value_text(const toml::node& n) {
  if (const auto* f = n.as_floating_point()) {
    char buf[64];
    const auto end = std::to_chars(buf, buf + sizeof buf, f->get()).ptr;
    std::string t(buf, end);
    if (t.find_first_of(".eEn") == std::string::npos) t += ".0";  // stays a TOML float
    return t;
  }
  if (const auto* a = n.as_array()) {
    std::string t = "[";
    for (std::size_t k = 0; k < a->size(); ++k) t += (k ? ", " : "") + value_text(*a->get(k));
    return t + "]";
  }
  std::ostringstream s;
  n.visit([&s](const auto& v) { s << v; });
  return s.str();
}

std::string value_label(const toml::node& n) {
  if (const auto* str = n.as_string()) return str->get();
  return value_text(n);
}

// Unknown keys are errors with the nearest valid name, as in scene files.
void check_keys(const toml::table& t, const std::vector<std::string>& known, const std::string& prefix,
                const std::string& file, std::vector<std::string>& errors) {
  for (const auto& [k, v] : t) {
    const std::string key(k.str());
    bool ok = false;
    std::string nearest;
    std::size_t best = 1000;
    for (const auto& name : known) {
      if (name == key) ok = true;
      const std::size_t d = edit_distance(name, key);
      if (d < best) best = d, nearest = name;
    }
    if (!ok)
      errors.push_back(at(file, v.source(), prefix + key,
                          "unknown key" + (best <= 3 ? " (did you mean '" + nearest + "'?)" : std::string())));
  }
}

}  // namespace

SweepSpec load_sweep(const std::string& path) {
  SweepSpec spec;
  spec.file = path;
  {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw InputError("error: " + path + ":0: (file): cannot open the sweep file");
    std::stringstream buf;
    buf << in.rdbuf();
    spec.text = buf.str();
  }
  toml::table root;
  try {
    root = toml::parse(spec.text, std::string_view(path));
  } catch (const toml::parse_error& e) {
    throw InputError("error: " + path + ":" + std::to_string(e.source().begin.line) + ": (syntax): " +
                     std::string(e.description()) + " (expected valid TOML)");
  }
  std::vector<std::string> errors;
  check_keys(root, {"scene", "combine", "realizations", "output", "fixed", "parameter"}, "", path, errors);

  const toml::node* scene = root.get("scene");
  if (!scene || !scene->is_string()) {
    errors.push_back(at(path, scene ? scene->source() : root.source(), "scene",
                        scene ? "expected a string (the scene file)" : "missing (expected the scene file to sweep)"));
  } else {
    const std::filesystem::path p(scene->as_string()->get());
    spec.scene_path = (p.is_absolute() ? p : std::filesystem::path(path).parent_path() / p).lexically_normal().string();
    std::ifstream in(spec.scene_path, std::ios::binary);
    if (!in) {
      errors.push_back(at(path, scene->source(), "scene", "cannot open '" + spec.scene_path + "'"));
    } else {
      std::stringstream buf;
      buf << in.rdbuf();
      spec.scene_text = buf.str();
    }
  }
  if (const toml::node* c = root.get("combine")) {
    const auto* s = c->as_string();
    if (!s || (s->get() != "grid" && s->get() != "zip"))
      errors.push_back(at(path, c->source(), "combine", "expected \"grid\" (every combination) or \"zip\" (lists side by side)"));
    else
      spec.grid = s->get() == "grid";
  }
  if (const toml::node* m = root.get("realizations")) {
    const auto* i = m->as_integer();
    if (!i || i->get() < 1 || i->get() > 100000)
      errors.push_back(at(path, m->source(), "realizations", "expected an integer in [1, 100000]"));
    else
      spec.realizations = static_cast<int>(i->get());
  }
  spec.output_dir = (std::filesystem::path("results") / std::filesystem::path(path).stem()).string();
  if (const toml::node* o = root.get("output")) {
    if (!o->is_string() || o->as_string()->get().empty())
      errors.push_back(at(path, o->source(), "output", "expected a non-empty string (the sweep folder)"));
    else
      spec.output_dir = o->as_string()->get();
  }
  if (const toml::node* f = root.get("fixed")) {
    if (!f->is_table()) {
      errors.push_back(at(path, f->source(), "fixed", "expected a table of scene keys (\"section.key\" = value)"));
    } else {
      for (const auto& [k, v] : *f->as_table()) spec.fixed.push_back(std::string(k.str()) + "=" + value_text(v));
    }
  }
  const toml::node* params = root.get("parameter");
  if (!params || !params->is_array_of_tables() || params->as_array()->empty()) {
    errors.push_back(at(path, params ? params->source() : root.source(), "parameter",
                        "missing (expected [[parameter]] tables with key = \"section.key\" and values = [...])"));
  } else {
    std::set<std::string> seen;
    int k = 0;
    for (const toml::node& node : *params->as_array()) {
      const toml::table& t = *node.as_table();
      const std::string prefix = "parameter[" + std::to_string(k++) + "].";
      check_keys(t, {"key", "values"}, prefix, path, errors);
      SweepParameter p;
      const toml::node* key = t.get("key");
      if (!key || !key->is_string() || key->as_string()->get().empty()) {
        errors.push_back(at(path, key ? key->source() : t.source(), prefix + "key", "expected a scene key path (e.g. \"substrate.poisson\")"));
      } else {
        p.key = key->as_string()->get();
        if (!seen.insert(p.key).second) errors.push_back(at(path, key->source(), prefix + "key", "'" + p.key + "' is swept twice"));
      }
      const toml::node* values = t.get("values");
      if (!values || !values->is_array() || values->as_array()->empty()) {
        errors.push_back(at(path, values ? values->source() : t.source(), prefix + "values", "expected a non-empty array of values"));
      } else {
        for (const toml::node& v : *values->as_array()) p.values.push_back(value_text(v)), p.labels.push_back(value_label(v));
      }
      spec.parameters.push_back(p);
    }
    if (!spec.grid && errors.empty())
      for (const SweepParameter& p : spec.parameters)
        if (p.values.size() != spec.parameters[0].values.size())
          errors.push_back(at(path, params->source(), "parameter",
                              "combine = \"zip\" needs lists of one length (" + spec.parameters[0].key + " has " +
                                  std::to_string(spec.parameters[0].values.size()) + ", " + p.key + " has " +
                                  std::to_string(p.values.size()) + ")"));
  }
  if (!errors.empty()) throw InputError(errors);
  return spec;
}

std::vector<SweepPoint> expand_sweep(const SweepSpec& spec) {
  std::vector<SweepPoint> points;
  const std::size_t np = spec.parameters.size();
  std::size_t n = spec.grid ? 1 : spec.parameters[0].values.size();
  if (spec.grid)
    for (const SweepParameter& p : spec.parameters) n *= p.values.size();
  for (std::size_t i = 0; i < n; ++i) {
    SweepPoint pt;
    pt.overrides = spec.fixed;
    std::size_t rest = i;
    std::vector<std::size_t> pick(np, i);
    if (spec.grid)
      for (std::size_t k = np; k-- > 0;) pick[k] = rest % spec.parameters[k].values.size(), rest /= spec.parameters[k].values.size();
    for (std::size_t k = 0; k < np; ++k) {
      pt.overrides.push_back(spec.parameters[k].key + "=" + spec.parameters[k].values[pick[k]]);
      pt.labels.push_back(spec.parameters[k].labels[pick[k]]);
    }
    points.push_back(pt);
  }
  return points;
}

}  // namespace depostress
