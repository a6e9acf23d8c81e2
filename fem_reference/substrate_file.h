// `--substrate-file S.toml`: the elastic stack of a layered substrate, read from the file's
// [substrate] table with the scene's key names (issue 22):
//   model = "layered", base = "halfspace" (with base_youngs, base_poisson) | "bonded" | "smooth",
//   thickness (optional: the block depth H, the FEM block's default depth over a half-space base),
//   [[substrate.layers]] top down: thickness [m], youngs [Pa], poisson, interface = "bonded" |
//   "frictionless" (default bonded; the contact at the layer's bottom face; not on the last layer
//   over a rigid base, whose contact the base says);
// or model = "layer" (the one-layer shorthand: thickness, youngs, poisson, base = "bonded" |
// "smooth"). Keys, defaults and checks are those of the scene parser (core/scene/scene_parser.cpp,
// read_substrate), which reads the same table in a scene. The scene's wall keys (surface_z, kw, velocity, velocity_table, friction, bonding) are
// accepted and ignored; other tables of the file are not read. Every error names the file, the
// line and the key; all of them are reported together (InputError).
// A reader of its own until the scene parser reads the same keys (core/scene).
#pragma once

#include "parameters.h"

#include <string>
#include <vector>

namespace depostress::fem {

enum class SubstrateBase { HalfSpace, RigidBonded, RigidSmooth };

struct SubstrateStack {
  std::string file;  // where it was read from (messages)
  SubstrateBase base = SubstrateBase::HalfSpace;
  double base_youngs = 0.0, base_poisson = 0.0;  // [Pa], [-]: base = HalfSpace only
  std::vector<Layer> layers;                     // top down, at least one
  std::vector<int> layer_lines;                  // where each [[substrate.layers]] table is written
  double block_depth = 0.0;  // [m] substrate.thickness if written (base = HalfSpace: the block's depth)
  double total_thickness() const;
};

SubstrateStack read_substrate_file(const std::string& path);
SubstrateStack parse_substrate_text(const std::string& text, const std::string& file);

// The stack into a block's parameters (an InputError naming the file, line and key for what the
// FEM does not have: a frictionless interface other than a smooth rigid base): its layers, and either the base material below them (a
// half-space base: the block must be deeper than the stack) or the bottom support (a rigid base:
// the block's depth is the stack's, bottom clamped = bonded or rollers = smooth with side rollers).
void apply_substrate(const SubstrateStack& stack, BlockParameters& p);

// Command-line choices against the stack, before the block is built: a rigid base fixes the depth
// and the bottom support (a given --depth / --bottom must agree); a half-space base needs a given
// depth deeper than the stack. InputError naming the option and the file.
void check_stack_options(const SubstrateStack& stack, bool depth_given, double depth, bool bottom_given,
                         BottomSupport bottom);
// The built block's depth [m] (a gmsh mesh's own) against the stack, likewise.
void check_stack_depth(const SubstrateStack& stack, double depth, const std::string& mesh_file);

}  // namespace depostress::fem
