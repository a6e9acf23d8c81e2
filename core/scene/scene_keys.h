// The scene file's keys in one table: path, type, unit, default, allowed values and meaning.
// The parser reads through it (scene_parser.cpp gives a TableReader this table: a lookup of a key
// the table lacks is a programming error, ranges and choices come from the table, and a key the
// parser did not read is refused), and docs/scene-reference.md is printed from it
// (`depostress scene-reference`; a unit test fails when the two differ).
#pragma once

#include "scene/toml_reader.h"

#include <string>
#include <string_view>
#include <vector>

namespace depostress {

enum class KeyType { Number, Integer, Boolean, Choice, Text, Vector2, Vector3, Matrix3, Rows, Vec3List, IntegerList, Table, TableArray };

// Literal: `default_text` is the TOML value the parser resolves when the key is absent (checked
// by tests/unit/test_scene_keys.cpp). Required: the key must be given where it is read.
// Computed: the default depends on other keys; `default_text` says how, in words.
enum class DefaultKind { Literal, Required, Computed, None };

struct SceneKey {
  std::string path;  // "sources[].radius": [] stands for any entry of an array of tables
  KeyType type = KeyType::Number;
  std::string unit;  // "" for dimensionless
  DefaultKind default_kind = DefaultKind::None;
  std::string default_text;
  Range range;                                 // Number: accepted values
  long long int_lo = 0, int_hi = 0;            // Integer, IntegerList: accepted values
  std::vector<std::string> choices;            // Choice: accepted strings
  std::string meaning;
};

// Every key, in the order of the reference (sections first, then their keys).
const std::vector<SceneKey>& scene_keys();

// "output.planes[2].depth" -> "output.planes[].depth".
std::string key_pattern(std::string_view full_path);

// The entry for `full_path` (indices allowed), or nullptr.
const SceneKey* find_scene_key(std::string_view full_path);

// docs/scene-reference.md, byte for byte.
std::string scene_reference_markdown();

}  // namespace depostress
