#include "substrate_file.h"

#include "common/types.h"
#include "scene/scene.h"
#include "scene/toml_reader.h"

#include <cmath>
#include <fstream>
#include <sstream>

namespace depostress::fem {

double SubstrateStack::total_thickness() const {
  double t = 0.0;
  for (const Layer& l : layers) t += l.thickness;
  return t;
}

namespace {

// The wall keys of the scene's [substrate] table: valid there, nothing to do with the stack.
void skip_wall_keys(TableReader& r) {
  r.number("surface_z", 0.0, Range::any());
  r.number("kw", 1.0, Range::any());
  r.vec3("velocity", Vec3::Zero());
  r.rows("velocity_table", 4);
  r.boolean("friction", true);
  r.boolean("bonding", true);
}

// The scene's defaults (core/scene/scene.h), so that a file the scene accepts reads the same here.
const SubstrateParams kScene{};
const SubstrateLayerParams kSceneLayer{};

}  // namespace

SubstrateStack parse_substrate_text(const std::string& text, const std::string& file) {
  ErrorSink errors(file);
  toml::table root;
  try {
    root = toml::parse(text, std::string_view(file));
  } catch (const toml::parse_error& e) {
    std::ostringstream s;
    s << "error: " << file << ":" << e.source().begin.line << ": (toml): " << e.description();
    throw InputError(std::vector<std::string>{s.str()});
  }
  SubstrateStack stack;
  stack.file = file;
  toml::table resolved;
  TableReader top(&root, &resolved, "", errors);
  if (!top.has("substrate") || !root["substrate"].is_table())
    throw InputError(std::vector<std::string>{"error: " + file + ":1: substrate: missing required table [substrate]"});
  TableReader r = top.sub("substrate");
  const std::string model = r.choice("model", "", {"halfspace", "layer", "layered"});
  if (model.empty()) {  // missing or not a choice: the other keys would only add noise
    if (!r.has("model")) errors.add(r.where(), "substrate.model", "missing required key (expected \"layered\" or \"layer\")");
    throw InputError(errors.lines());
  }
  skip_wall_keys(r);
  if (model == "layered") {
    for (const char* key : {"youngs", "poisson"})
      if (r.has(key) && (r.number(key, 0.0, Range::any()), true))
        errors.add(r.where(key), "substrate." + std::string(key),
                   "with model = \"layered\" each layer has its own youngs and poisson (the top layer's are the "
                   "surface's); remove this key");
    // The block depth H of the scene (a half-space base: the FEM block's default depth; a rigid
    // base: the layers' total, as in the scene).
    if (r.has("thickness")) stack.block_depth = r.number("thickness", kScene.thickness, Range::positive());
    const std::string base = r.choice("base", "halfspace", {"halfspace", "bonded", "smooth"});
    stack.base = base == "halfspace" ? SubstrateBase::HalfSpace
                 : base == "bonded"  ? SubstrateBase::RigidBonded
                                     : SubstrateBase::RigidSmooth;
    if (stack.base == SubstrateBase::HalfSpace) {
      stack.base_youngs = r.required_number("base_youngs", Range::positive());
      stack.base_poisson = r.number("base_poisson", kScene.base_poisson, Range::open(-1.0, 0.5));
    } else {
      for (const char* key : {"base_youngs", "base_poisson"})
        if (r.has(key))
          errors.add(r.where(key), "substrate." + std::string(key),
                     "only with base = \"halfspace\" (base = \"" + base + "\" is rigid)");
      r.number("base_youngs", 0.0, Range::any()), r.number("base_poisson", 0.0, Range::any());  // reported above
    }
    std::vector<TableReader> rows = r.array_of_tables("layers");
    if (rows.empty() && r.has("layers")) {
      // not an array of tables: array_of_tables reported it
    } else if (rows.empty()) {
      errors.add(r.where(), "substrate.layers", "missing: model = \"layered\" needs at least one [[substrate.layers]] table");
    }
    for (std::size_t k = 0; k < rows.size(); ++k) {
      TableReader& row = rows[k];
      Layer l;
      l.thickness = row.required_number("thickness", Range::positive());
      l.youngs = row.required_number("youngs", Range::positive());
      l.poisson = row.number("poisson", kSceneLayer.poisson, Range::open(-1.0, 0.5));
      const bool last_on_rigid = k + 1 == rows.size() && stack.base != SubstrateBase::HalfSpace;
      if (last_on_rigid) {
        // The base says how the rigid base holds the last layer (as the scene: no interface key).
        if (row.has("interface") && (row.text("interface", ""), true))
          errors.add(row.where("interface"), row.path() + ".interface",
                     "the last layer's bottom face is the rigid base: substrate.base = \"bonded\" or \"smooth\" says "
                     "how it holds the layer; remove this key");
        if (stack.base == SubstrateBase::RigidSmooth) l.interface = InterfaceContact::Frictionless;
      } else if (row.choice("interface", "bonded", {"bonded", "frictionless"}) == "frictionless") {
        l.interface = InterfaceContact::Frictionless;
      }
      stack.layers.push_back(l);
      stack.layer_lines.push_back(static_cast<int>(row.where().begin.line));
      row.finish();
    }
    if (stack.base == SubstrateBase::HalfSpace && stack.block_depth > 0 && errors.empty() &&
        stack.block_depth <= stack.total_thickness() * (1 + 1e-9))
      errors.add(r.where("thickness"), "substrate.thickness",
                 "the block depth " + std::to_string(stack.block_depth) + " m is not below the layers (" +
                     std::to_string(stack.total_thickness()) + " m in all): no half-space base is left for the FEM block");
  } else if (model == "layer") {
    // The one-layer shorthand: a layer of `thickness` on a rigid base (the scene's defaults).
    Layer l;
    l.thickness = r.number("thickness", kScene.thickness, Range::positive());
    l.youngs = r.number("youngs", kScene.youngs, Range::positive());
    l.poisson = r.number("poisson", kScene.poisson, Range::open(-1.0, 0.5));
    const std::string base = r.choice("base", kScene.base, {"bonded", "smooth"});
    stack.base = base == "smooth" ? SubstrateBase::RigidSmooth : SubstrateBase::RigidBonded;
    if (stack.base == SubstrateBase::RigidSmooth) l.interface = InterfaceContact::Frictionless;
    stack.layers.push_back(l);
    stack.layer_lines.push_back(static_cast<int>(r.where().begin.line));
  } else if (model == "halfspace") {
    errors.add(r.where("model"), "substrate.model",
               "\"halfspace\" is the FEM's homogeneous block, not a stack (expected \"layered\" or \"layer\"; a half-space "
               "takes --youngs/--nu or the run's scene)");
  }
  r.finish();
  if (!errors.empty()) throw InputError(errors.lines());
  return stack;
}

SubstrateStack read_substrate_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(std::vector<std::string>{"error: " + path + ":0: (file): cannot open the substrate file"});
  std::stringstream buf;
  buf << in.rdbuf();
  if (in.bad()) throw InputError(std::vector<std::string>{"error: " + path + ":0: (file): cannot read the substrate file"});
  return parse_substrate_text(buf.str(), path);
}

void check_stack_options(const SubstrateStack& stack, bool depth_given, double depth, bool bottom_given,
                       BottomSupport bottom) {
  const double total = stack.total_thickness();
  const std::string file = stack.file;
  if (stack.base == SubstrateBase::HalfSpace) {
    if (depth_given && depth <= total * (1 + 1e-9))
      throw InputError("error: (command line): --depth " + std::to_string(depth) + " m: the block must be deeper than " +
                           file + "'s layers (" + std::to_string(total) +
                           " m in all) to model its half-space base (a rigid base is substrate.base = \"bonded\" or \"smooth\")");
    return;
  }
  const bool bonded = stack.base == SubstrateBase::RigidBonded;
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
  if (stack.base == SubstrateBase::HalfSpace && depth <= total * (1 + 1e-9))
    throw InputError(where + "the block is " + std::to_string(depth) + " m deep, not deeper than " + stack.file +
                     "'s layers (" + std::to_string(total) + " m in all): there is no half-space base below them");
  if (stack.base != SubstrateBase::HalfSpace && std::abs(depth - total) > 1e-9 * total)
    throw InputError(where + "the block is " + std::to_string(depth) + " m deep but " + stack.file + "'s layers (" +
                     std::to_string(total) + " m in all) reach a rigid base: the block's depth must be the stack's");
}

void apply_substrate(const SubstrateStack& stack, BlockParameters& p) {
  // What BlockElasticity would refuse, said here where the file and line are known.
  for (std::size_t i = 0; i < stack.layers.size(); ++i) {
    const bool last_on_rigid = i + 1 == stack.layers.size() && stack.base != SubstrateBase::HalfSpace;
    if (stack.layers[i].interface == InterfaceContact::Frictionless && !last_on_rigid)
      throw InputError("error: " + stack.file + ":" + std::to_string(i < stack.layer_lines.size() ? stack.layer_lines[i] : 0) +
                       ": substrate.layers[" + std::to_string(i) +
                       "].interface: \"frictionless\" is not in the FEM (the interface needs double nodes or contact "
                       "constraints; the FEM's interfaces are bonded, and a frictionless rigid base is base = \"smooth\")");
  }
  p.layers = stack.layers;
  if (stack.base == SubstrateBase::HalfSpace) {
    p.youngs = stack.base_youngs, p.poisson = stack.base_poisson;
    return;
  }
  // Rigid base: the stack is the block; the base's material is never used (the top layer's, for
  // anything that asks).
  p.depth = stack.total_thickness();
  p.youngs = stack.layers.back().youngs, p.poisson = stack.layers.back().poisson;
  p.bottom = stack.base == SubstrateBase::RigidBonded ? BottomSupport::Clamped : BottomSupport::Rollers;
  if (p.bottom == BottomSupport::Rollers) p.sides = SideSupport::Rollers;
}

}  // namespace depostress::fem
