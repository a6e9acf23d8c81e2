#include "substrate_file.h"

#include "common/types.h"
#include "pipeline/frame_stress.h"
#include "scene/scene_parser.h"

#include <cmath>

namespace depostress::fem {

SubstrateStack substrate_of(const SubstrateParams& s, const std::string& file) {
  SubstrateStack out;
  out.file = file;
  out.stack = stack_of(s);
  out.block_depth = s.thickness;
  return out;
}

SubstrateStack read_substrate_file(const std::string& path) { return substrate_of(load_substrate_file(path), path); }

void check_stack_options(const SubstrateStack& stack, bool depth_given, double depth, bool bottom_given,
                         BottomSupport bottom) {
  const double total = stack.total_thickness();
  const std::string& file = stack.file;
  if (!stack.rigid_base()) {
    if (depth_given && depth <= total * (1 + 1e-9))
      throw InputError("error: (command line): --depth " + std::to_string(depth) + " m: the block must be deeper than " +
                       file + "'s layers (" + std::to_string(total) +
                       " m in all) to model its half-space base (a rigid base is substrate.base = \"bonded\" or \"smooth\")");
    if (!depth_given && !stack.stack.layers.empty() && stack.block_depth <= total * (1 + 1e-9))
      throw InputError("error: " + file + ":0: substrate.thickness: the block depth " + std::to_string(stack.block_depth) +
                       " m is not below the layers (" + std::to_string(total) +
                       " m in all): no half-space base is left for the FEM block (set it, or give --depth)");
    return;
  }
  const bool bonded = stack.stack.base == StackBase::RigidBonded;
  if (depth_given && std::abs(depth - total) > 1e-9 * total)
    throw InputError("error: (command line): --depth " + std::to_string(depth) + " m differs from " + file +
                     "'s layers (" + std::to_string(total) + " m in all), which reach its rigid base (leave --depth out)");
  if (bottom_given && (bottom == BottomSupport::Clamped) != bonded)
    throw InputError(std::string("error: (command line): --bottom ") +
                     (bottom == BottomSupport::Clamped ? "clamped" : "rollers") + " contradicts " + file +
                     "'s substrate.base = \"" + (bonded ? "bonded" : "smooth") +
                     "\" (the rigid base is the bottom support: leave --bottom out)");
}

void check_stack_depth(const SubstrateStack& stack, double depth, const std::string& mesh_file) {
  const double total = stack.total_thickness();
  const std::string where = mesh_file.empty() ? "error: (fem): " : "error: " + mesh_file + ":0: (mesh): ";
  if (!stack.rigid_base() && depth <= total * (1 + 1e-9))
    throw InputError(where + "the block is " + std::to_string(depth) + " m deep, not deeper than " + stack.file +
                     "'s layers (" + std::to_string(total) + " m in all): there is no half-space base below them");
  if (stack.rigid_base() && std::abs(depth - total) > 1e-9 * total)
    throw InputError(where + "the block is " + std::to_string(depth) + " m deep but " + stack.file + "'s layers (" +
                     std::to_string(total) + " m in all) reach a rigid base: the block's depth must be the stack's");
}

void apply_substrate(const SubstrateStack& s, BlockParameters& p) {
  const LayerStack& stack = s.stack;
  // What BlockElasticity would refuse, said here where the file is known (core's reader keeps no
  // line numbers once the table is read: the key names the layer).
  std::vector<Layer> layers;
  for (std::size_t i = 0; i < stack.layers.size(); ++i) {
    const StackLayer& l = stack.layers[i];
    const bool last_on_rigid = i + 1 == stack.layers.size() && stack.rigid_base();
    if (l.bottom == LayerInterface::Frictionless && !last_on_rigid)
      throw InputError("error: " + s.file + ":0: substrate.layers[" + std::to_string(i) +
                       "].interface: \"frictionless\" is not in the FEM (the interface needs double nodes or contact "
                       "constraints; the FEM's interfaces are bonded, and a frictionless rigid base is base = \"smooth\")");
    // The last layer on a rigid base: the base is the bottom support (below), not an interface.
    layers.push_back(Layer{l.thickness, l.youngs, l.poisson,
                           last_on_rigid && stack.base == StackBase::RigidSmooth ? InterfaceContact::Frictionless
                                                                                  : InterfaceContact::Bonded});
  }
  p.layers = layers;
  if (!stack.rigid_base()) {
    p.youngs = stack.base_youngs, p.poisson = stack.base_poisson;
    return;
  }
  // Rigid base: the stack is the block; the base's material is never used (the bottom layer's, for
  // anything that asks).
  p.depth = stack.depth();
  p.youngs = stack.layers.back().youngs, p.poisson = stack.layers.back().poisson;
  p.bottom = stack.base == StackBase::RigidBonded ? BottomSupport::Clamped : BottomSupport::Rollers;
  if (p.bottom == BottomSupport::Rollers) p.sides = SideSupport::Rollers;
}

}  // namespace depostress::fem
