// The scene key table (scene/scene_keys.h) against the parser that reads through it: the
// defaults it states are the ones the parser resolves, every key in it is read somewhere, the
// ranges it states are the ones enforced, and a read of a key outside it is a programming error.
#include "scene/scene_keys.h"
#include "scene/scene_parser.h"
#include "scene/toml_reader.h"

#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace ds = depostress;

namespace {

// Scenes that between them reach every key: an RSA source with a normal radius distribution and
// one set of each kind (patch kernel, normal loads: a line's default start lies on the surface),
// a nozzle, a layered substrate, and the keys mirrored only when given.
const std::vector<std::string>& contexts() {
  static const std::vector<std::string> c = {
      "[[sources]]\ncount = 1\nradius_distribution = \"normal\"\n"
      "[output]\nkernel = \"patch\"\nload_components = \"normal\"\n"
      "[[output.planes]]\ndepth = 0.1\n[[output.lines]]\n[[output.probes]]\npoints = [[0.0, 0.0, 0.1]]\n",
      "[[sources]]\ntype = \"nozzle\"\n[[output.planes]]\ndepth = 0.1\n",
      "[[sources]]\ncount = 1\n[substrate]\nmodel = \"layered\"\nbase_youngs = 1e9\n"
      "[[substrate.layers]]\nthickness = 0.1\nyoungs = 1e9\n[[substrate.layers]]\nthickness = 0.2\nyoungs = 2e9\n",
      "[[sources]]\ncount = 1\n[substrate]\nvelocity_table = [[0.0, 0.0, 0.0, 0.0], [1.0, 0.0, 0.0, 0.0]]\n"
      "[fields]\nmagnetic_gradient = [[0.0, 0.0, 0.0], [0.0, 0.0, 0.0], [0.0, 0.0, 0.0]]\n",
  };
  return c;
}

// "sources[].radius" -> "sources[0].radius" (toml++'s at_path syntax).
std::string first_entry(const std::string& pattern) {
  std::string out;
  for (std::size_t i = 0; i < pattern.size(); ++i) {
    out += pattern[i];
    if (pattern[i] == '[' && i + 1 < pattern.size() && pattern[i + 1] == ']') out += '0';
  }
  return out;
}

bool is_section(const ds::SceneKey& k) { return k.type == ds::KeyType::Table || k.type == ds::KeyType::TableArray; }

// One value as a one-entry table, so that two values compare with their TOML types.
toml::table as_entry(const toml::node& n) {
  toml::table t;
  t.insert("v", n);
  return t;
}

struct Resolved {
  toml::table input, resolved;
};

std::vector<Resolved> resolve_contexts() {
  std::vector<Resolved> out;
  for (const std::string& text : contexts()) {
    const ds::Scene s = ds::parse_scene(text, "context.toml");
    out.push_back({toml::parse(text), toml::parse(s.resolved_toml)});
  }
  return out;
}

}  // namespace

TEST(SceneKeys, EveryPathIsUniqueAndUnderASection) {
  std::set<std::string> paths, sections;
  for (const ds::SceneKey& k : ds::scene_keys()) {
    EXPECT_TRUE(paths.insert(k.path).second) << "duplicate " << k.path;
    EXPECT_FALSE(k.meaning.empty()) << k.path;
    const auto dot = k.path.rfind('.');
    if (dot != std::string::npos) {
      std::string parent = k.path.substr(0, dot);
      if (parent.size() > 2 && parent.compare(parent.size() - 2, 2, "[]") == 0) parent.resize(parent.size() - 2);
      EXPECT_TRUE(sections.count(parent)) << k.path << " comes before its section " << parent;
    } else {
      EXPECT_TRUE(is_section(k)) << k.path << " is a top-level key that is not a section";
    }
    if (is_section(k)) sections.insert(k.path);
  }
  EXPECT_GT(paths.size(), 100u);
}

TEST(SceneKeys, LiteralDefaultsAreTheOnesTheParserResolves) {
  const std::vector<Resolved> scenes = resolve_contexts();
  int checked = 0;
  for (const ds::SceneKey& k : ds::scene_keys()) {
    if (k.default_kind != ds::DefaultKind::Literal) continue;
    const std::string path = first_entry(k.path);
    const toml::table expected = as_entry(*toml::parse("v = " + k.default_text).get("v"));
    bool seen = false;
    for (const Resolved& r : scenes) {
      if (r.input.at_path(path).node()) continue;  // given in this context: not a default
      const toml::node* got = r.resolved.at_path(path).node();
      if (!got) continue;
      seen = true;
      std::ostringstream g;
      g << as_entry(*got);
      EXPECT_TRUE(as_entry(*got) == expected) << k.path << ": the table says " << k.default_text << ", the parser resolves "
                                              << g.str();
    }
    EXPECT_TRUE(seen) << k.path << ": no context resolves its default";
    checked += seen;
  }
  EXPECT_GT(checked, 90);
}

TEST(SceneKeys, EveryKeyIsReadByTheParser) {
  const std::vector<Resolved> scenes = resolve_contexts();
  for (const ds::SceneKey& k : ds::scene_keys()) {
    if (is_section(k)) continue;
    bool seen = false;
    for (const Resolved& r : scenes) seen = seen || r.resolved.at_path(first_entry(k.path)).node() != nullptr;
    EXPECT_TRUE(seen) << k.path << " is in the table but no context scene resolves it";
  }
}

// Each number and integer just outside the table's range, through --set on a context that reads
// the key: the parser refuses it naming the key and the table's range.
TEST(SceneKeys, TheTablesRangesAreTheOnesEnforced) {
  const std::vector<Resolved> scenes = resolve_contexts();
  int probed = 0;
  for (const ds::SceneKey& k : ds::scene_keys()) {
    if (k.type != ds::KeyType::Number && k.type != ds::KeyType::Integer) continue;
    std::string outside, expected;
    if (k.type == ds::KeyType::Number) {
      if (std::isfinite(k.range.lo)) outside = std::to_string(k.range.lo_open ? k.range.lo : k.range.lo - 1.0);
      else if (std::isfinite(k.range.hi)) outside = std::to_string(k.range.hi_open ? k.range.hi : k.range.hi + 1.0);
      else continue;
      expected = "(expected a number in " + k.range.describe() + ")";
    } else {
      outside = std::to_string(k.int_lo - 1);
      expected = "(expected an integer in [" + std::to_string(k.int_lo) + ", " + std::to_string(k.int_hi) + "])";
    }
    const std::string path = first_entry(k.path);
    std::size_t c = 0;
    while (c < scenes.size() && !scenes[c].resolved.at_path(path).node()) ++c;
    ASSERT_LT(c, scenes.size()) << k.path;
    const std::string set = path + "=" + outside;
    try {
      ds::parse_scene(contexts()[c], "context.toml", {set});
      ADD_FAILURE() << "--set " << set << " was accepted";
    } catch (const ds::InputError& e) {
      bool named = false;
      for (const std::string& line : e.lines())
        named = named || (line.find(" " + path + ": value ") != std::string::npos && line.find(expected) != std::string::npos);
      EXPECT_TRUE(named) << "--set " << set << ": no line names the key with " << expected << "\n" << e.what();
    }
    ++probed;
  }
  EXPECT_GT(probed, 60);
}

TEST(SceneKeys, ChoicesOutsideTheTableAreRefused) {
  const std::vector<Resolved> scenes = resolve_contexts();
  for (const ds::SceneKey& k : ds::scene_keys()) {
    if (k.type != ds::KeyType::Choice) continue;
    const std::string path = first_entry(k.path);
    std::size_t c = 0;
    while (c < scenes.size() && !scenes[c].resolved.at_path(path).node()) ++c;
    ASSERT_LT(c, scenes.size()) << k.path;
    try {
      ds::parse_scene(contexts()[c], "context.toml", {path + "=\"no_such_choice\""});
      ADD_FAILURE() << k.path << " accepted \"no_such_choice\"";
    } catch (const ds::InputError& e) {
      EXPECT_NE(std::string(e.what()).find(path + ": unknown choice \"no_such_choice\""), std::string::npos) << e.what();
    }
  }
}

// The parser's side of "one source of truth": reading a key the table lacks, or with another
// range, bound or option than the table's, throws before any input is judged.
TEST(SceneKeys, AReadOutsideTheTableIsAProgrammingError) {
  const toml::table in = toml::parse("duration = 1.0\n");
  toml::table out;
  ds::ErrorSink errors("t.toml");
  ds::TableReader r(&in, &out, "simulation", errors, ds::find_scene_key);
  EXPECT_DOUBLE_EQ(r.number("duration", 2.0), 1.0);
  EXPECT_THROW(r.number("not_in_the_table", 1.0), std::logic_error);
  EXPECT_THROW(r.number("duration", 2.0, ds::Range::any()), std::logic_error);
  EXPECT_THROW(r.integer("seed", 1, 0, 10), std::logic_error);
  EXPECT_THROW(r.boolean("duration", true), std::logic_error);  // a number in the table
  ds::TableReader o(nullptr, &out, "output", errors, ds::find_scene_key);
  EXPECT_THROW(o.choice("kernel", "point", {"point", "wedge"}), std::logic_error);
  EXPECT_EQ(o.choice("kernel", "point", {"point"}), "point");  // a context may narrow the options
  // Without a table the reader stays the generic one (sweep files, the FEM's substrate file).
  ds::TableReader plain(&in, &out, "simulation", errors);
  EXPECT_DOUBLE_EQ(plain.number("anything", 3.0, ds::Range::any()), 3.0);
  EXPECT_THROW(plain.number("duration", 2.0), std::logic_error);
  EXPECT_TRUE(errors.empty());
}

TEST(SceneKeys, TheReferenceListsEveryKeyWithItsDefault) {
  const std::string md = ds::scene_reference_markdown();
  for (const ds::SceneKey& k : ds::scene_keys()) {
    if (is_section(k)) {
      const std::string heading = k.type == ds::KeyType::TableArray ? "## `[[" + k.path + "]]`" : "## `[" + k.path + "]`";
      EXPECT_NE(md.find(heading), std::string::npos) << heading;
    } else {
      EXPECT_NE(md.find("| `" + k.path + "` |"), std::string::npos) << k.path;
    }
  }
  EXPECT_NE(md.find("| `simulation.duration` | number | s | 2.0 | > 0 | simulated time |"), std::string::npos);
}
