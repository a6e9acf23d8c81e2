// The substrate of the FEM block: `--substrate-file S.toml` (a [substrate] table with the scene's
// keys) or a run's own scene, read by core's one reader (scene_parser.h: load_substrate_file, the
// same keys, defaults, checks and messages as a scene's [substrate]) and turned into core's
// LayerStack by stack_of (pipeline/frame_stress.h), as `depostress stress --substrate-file` does.
// What is left here is the block's side: the stack into BlockParameters, and the command line's
// --depth / --bottom against it.
#pragma once

#include "parameters.h"
#include "scene/scene.h"
#include "substrate/layer_stack.h"

#include <string>

namespace depostress::fem {

struct SubstrateStack {
  std::string file;  // where it was read from (messages)
  LayerStack stack;  // core's: "halfspace" no layers over the base; "layer" one layer on a rigid base; "layered"
  // [m] substrate.thickness: the block's depth over a half-space base (the scene's meaning, with its
  // default); a rigid base fixes the depth to the layers' total instead.
  double block_depth = 0.0;
  double total_thickness() const { return stack.depth(); }
  bool rigid_base() const { return stack.rigid_base(); }
};

// A --substrate-file (InputError naming the file, line and key: core's reader).
SubstrateStack read_substrate_file(const std::string& path);
// The [substrate] of a parsed scene (a run's /scene), `file` for messages.
SubstrateStack substrate_of(const SubstrateParams& s, const std::string& file);

// The stack into a block's parameters (an InputError naming the file and key for what the FEM does
// not have: a frictionless interface other than a smooth rigid base): its layers, and either the
// base material below them (a half-space base: the block must be deeper than the stack) or the
// bottom support (a rigid base: the block's depth is the stack's, bottom clamped = bonded or
// rollers = smooth with side rollers). No layers: the homogeneous block of the base's material.
void apply_substrate(const SubstrateStack& stack, BlockParameters& p);

// Command-line choices against the stack, before the block is built: a rigid base fixes the depth
// and the bottom support (a given --depth / --bottom must agree); a half-space base needs a depth
// (given, else substrate.thickness) deeper than the stack. InputError naming the option and the file.
void check_stack_options(const SubstrateStack& stack, bool depth_given, double depth, bool bottom_given,
                         BottomSupport bottom);
// The built block's depth [m] (a gmsh mesh's own) against the stack, likewise.
void check_stack_depth(const SubstrateStack& stack, double depth, const std::string& mesh_file);

}  // namespace depostress::fem
