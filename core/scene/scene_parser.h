// Reads and validates a scene file (TOML). Every problem is reported at once as
// "error: FILE:LINE: section.key: what is wrong (expected ...)" through an InputError; nothing
// is created on disk here, so a bad scene leaves no output behind.
#pragma once

#include "scene/scene.h"

#include <string>
#include <string_view>
#include <vector>

namespace depostress {

// `overrides` are "section.key=value" strings (the CLI's --set), applied before validation.
// Array-of-table entries are addressed as sources[0].count or output.planes[1].depth.
Scene load_scene(const std::string& path, const std::vector<std::string>& overrides = {});
Scene parse_scene(std::string_view text, const std::string& file,
                  const std::vector<std::string>& overrides = {});

// A file holding only a [substrate] table with the scene's keys (`stress --substrate-file`):
// read and validated by the same reader as a scene's, errors in the same form.
SubstrateParams load_substrate_file(const std::string& path);
SubstrateParams parse_substrate(std::string_view text, const std::string& file);

}  // namespace depostress
