// FEM reference (label fem): `--substrate-file S.toml` (fem_reference/substrate_file.h: core's
// scene reader and stack_of, then the block's side). The file on good and bad stacks, and
// depostress-fem single-patch run as a user would (this binary does not initialize MPI): a two-layer stack on a bonded rigid base against the one-layer solution where
// both layers are one material, and every bad input one clear message and exit 2.
#include "substrate_file.h"

#include "common/types.h"
#include "../temp_dir.h"
#include "csv_table.h"
#include "pipeline/frame_stress.h"
#include "scene/scene_parser.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace ds = depostress;
namespace fem = depostress::fem;
namespace fs = std::filesystem;

namespace {

// Writes `text` to a scratch S.toml and reads it as depostress-fem does (core's reader).
struct ScratchFile {
  depostress::testing::ScratchFolder dir{"depostress_fem_sfile"};
  std::filesystem::path file = dir / "S.toml";
  explicit ScratchFile(const std::string& text) { std::ofstream(file) << text; }
};

fem::SubstrateStack read(const std::string& text) {
  const ScratchFile f(text);
  return fem::read_substrate_file(f.file.string());
}

// The message of reading `text`, with the scratch path shown as S.toml.
std::string read_error(const std::string& text) {
  const ScratchFile f(text);
  try {
    fem::read_substrate_file(f.file.string());
  } catch (const ds::InputError& e) {
    std::string what = e.what();
    for (std::size_t at; (at = what.find(f.file.string())) != std::string::npos;) what.replace(at, f.file.string().size(), "S.toml");
    return what;
  }
  return "";
}

const char* kFilm = R"(
[substrate]
model = "layered"
base = "halfspace"
base_youngs = 1e9
base_poisson = 0.3
kw = 1e9              # the scene's wall keys are accepted
[[substrate.layers]]
thickness = 0.02
youngs = 10e9
poisson = 0.25
interface = "bonded"
[[substrate.layers]]
thickness = 0.005
youngs = 2e9
poisson = 0.4
)";

}  // namespace

TEST(SubstrateFile, ReadsALayeredStackTopDownAndItsBase) {
  const fem::SubstrateStack s = read(kFilm);
  EXPECT_EQ(s.stack.base, ds::StackBase::HalfSpace);
  EXPECT_DOUBLE_EQ(s.stack.base_youngs, 1e9);
  EXPECT_DOUBLE_EQ(s.stack.base_poisson, 0.3);
  ASSERT_EQ(s.stack.layers.size(), 2u);
  EXPECT_DOUBLE_EQ(s.stack.layers[0].thickness, 0.02);
  EXPECT_DOUBLE_EQ(s.stack.layers[0].youngs, 10e9);
  EXPECT_DOUBLE_EQ(s.stack.layers[0].poisson, 0.25);
  EXPECT_DOUBLE_EQ(s.stack.layers[1].poisson, 0.4);
  EXPECT_EQ(s.stack.layers[1].bottom, ds::LayerInterface::Bonded);  // the default
  EXPECT_NEAR(s.total_thickness(), 0.025, 1e-15);
  EXPECT_EQ(s.block_depth, 0.5);  // no substrate.thickness: the scene's default block depth
  // The same stack as the scene reader and `depostress stress --substrate-file` build.
  EXPECT_EQ(s.stack.describe(), ds::stack_of(ds::parse_substrate(kFilm, "S.toml")).describe());
  // Into a block: the layers over the base's material; depth and supports stay the caller's.
  fem::BlockParameters p;
  p.depth = 0.5;
  fem::apply_substrate(s, p);
  ASSERT_EQ(p.layers.size(), 2u);
  EXPECT_DOUBLE_EQ(p.layers[0].youngs, 10e9);
  EXPECT_EQ(p.layers[1].interface, fem::InterfaceContact::Bonded);
  EXPECT_DOUBLE_EQ(p.youngs, 1e9);
  EXPECT_DOUBLE_EQ(p.poisson, 0.3);
  EXPECT_DOUBLE_EQ(p.depth, 0.5);
  EXPECT_EQ(p.bottom, fem::BottomSupport::Clamped);
  // model = "halfspace" (the scene's default): the homogeneous block of youngs, poisson.
  const fem::SubstrateStack hs = read("[substrate]\nyoungs = 5e9\npoisson = 0.2\nthickness = 0.3\n");
  EXPECT_TRUE(hs.stack.layers.empty());
  EXPECT_FALSE(hs.rigid_base());
  EXPECT_DOUBLE_EQ(hs.block_depth, 0.3);
  fem::BlockParameters h;
  fem::apply_substrate(hs, h);
  EXPECT_TRUE(h.layers.empty());
  EXPECT_DOUBLE_EQ(h.youngs, 5e9);
  EXPECT_DOUBLE_EQ(h.poisson, 0.2);
}

TEST(SubstrateFile, RigidBasesSetTheDepthAndTheBottomSupport) {
  const std::string two = R"(
[substrate]
model = "layered"
base = "smooth"
[[substrate.layers]]
thickness = 0.05
youngs = 70e9
poisson = 0.3
[[substrate.layers]]
thickness = 0.15
youngs = 7e9
poisson = 0.2
)";
  const fem::SubstrateStack s = read(two);
  EXPECT_EQ(s.stack.base, ds::StackBase::RigidSmooth);
  fem::BlockParameters p;
  fem::apply_substrate(s, p);
  EXPECT_EQ(p.layers.back().interface, fem::InterfaceContact::Frictionless);  // the smooth base
  EXPECT_DOUBLE_EQ(p.depth, 0.2);
  EXPECT_EQ(p.bottom, fem::BottomSupport::Rollers);
  EXPECT_EQ(p.sides, fem::SideSupport::Rollers);
  // substrate.thickness over a half-space base is the block's depth; the scene's default poisson.
  const fem::SubstrateStack deep =
      read("[substrate]\nmodel = \"layered\"\nthickness = 0.4\nbase_youngs = 1e9\n[[substrate.layers]]\nthickness = 0.1\n"
           "youngs = 1e9\n");
  EXPECT_DOUBLE_EQ(deep.block_depth, 0.4);
  EXPECT_DOUBLE_EQ(deep.stack.base_poisson, 0.3);
  EXPECT_DOUBLE_EQ(deep.stack.layers[0].poisson, 0.3);
  // The one-layer shorthand of the scene.
  const fem::SubstrateStack one = read("[substrate]\nmodel = \"layer\"\nthickness = 0.1\nyoungs = 5e9\npoisson = 0.35\n");
  ASSERT_EQ(one.stack.layers.size(), 1u);
  EXPECT_EQ(one.stack.base, ds::StackBase::RigidBonded);
  fem::BlockParameters q;
  fem::apply_substrate(one, q);
  EXPECT_DOUBLE_EQ(q.depth, 0.1);
  EXPECT_DOUBLE_EQ(q.layers[0].youngs, 5e9);
  EXPECT_EQ(q.bottom, fem::BottomSupport::Clamped);
  // Command-line choices that contradict a rigid base, or leave no half-space base.
  EXPECT_THROW(fem::check_stack_options(s, true, 0.3, false, fem::BottomSupport::Rollers), ds::InputError);
  EXPECT_THROW(fem::check_stack_options(s, false, 0.0, true, fem::BottomSupport::Clamped), ds::InputError);
  EXPECT_NO_THROW(fem::check_stack_options(s, true, 0.2, true, fem::BottomSupport::Rollers));
  const fem::SubstrateStack film = read(kFilm);
  EXPECT_THROW(fem::check_stack_options(film, true, 0.025, false, fem::BottomSupport::Clamped), ds::InputError);
  EXPECT_NO_THROW(fem::check_stack_options(film, true, 0.5, false, fem::BottomSupport::Clamped));
  EXPECT_NO_THROW(fem::check_stack_options(film, false, 0.0, false, fem::BottomSupport::Clamped));  // 0.5 m default
  EXPECT_THROW(fem::check_stack_depth(film, 0.02, "block.msh"), ds::InputError);
  // A substrate.thickness not below the layers over a half-space base: named when no --depth is given.
  const fem::SubstrateStack shallow =
      read("[substrate]\nmodel = \"layered\"\nthickness = 0.1\nbase_youngs = 1e9\n[[substrate.layers]]\nthickness = 0.1\n"
           "youngs = 1e9\n");
  try {
    fem::check_stack_options(shallow, false, 0.0, false, fem::BottomSupport::Clamped);
    ADD_FAILURE() << "a block no deeper than its layers was accepted";
  } catch (const ds::InputError& e) {
    EXPECT_NE(std::string(e.what()).find(":0: substrate.thickness: the block depth 0.100000 m is not below the layers"),
              std::string::npos)
        << e.what();
  }
}

TEST(SubstrateFile, EveryBadInputNamesTheFileTheLineAndTheKey) {
  // Core's reader (scene_parser.h) reports them: the same messages as a scene's [substrate].
  const std::string head = "[substrate]\nmodel = \"layered\"\nbase = \"bonded\"\n";
  const std::string layer = "[[substrate.layers]]\nthickness = 0.1\nyoungs = 1e9\npoisson = 0.3\n";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"model = \"layered\"\n", "error: S.toml:1: model: unknown key"},
      {"[other]\nx = 1\n", "substrate: missing required section"},
      {"[substrate]\nmodel = \"stack\"\n", "error: S.toml:2: substrate.model: unknown choice \"stack\""},
      {head, "substrate.layers: model = \"layered\" needs at least one [[substrate.layers]] table"},
      {head + "[[substrate.layers]]\nthickness = 0\nyoungs = 1e9\npoisson = 0.3\n", "error: S.toml:5: substrate.layers[0].thickness:"},
      {head + "[[substrate.layers]]\nthickness = 0.1\nyoungs = -1e9\npoisson = 0.3\n", "error: S.toml:6: substrate.layers[0].youngs:"},
      {head + "[[substrate.layers]]\nthickness = 0.1\nyoungs = 1e9\npoisson = 0.5\n", "error: S.toml:7: substrate.layers[0].poisson:"},
      {head + "[[substrate.layers]]\nyoungs = 1e9\npoisson = 0.3\n", "substrate.layers[0].thickness: missing required key"},
      {head + layer + "interface = \"glued\"\n" + layer, "substrate.layers[0].interface: unknown choice \"glued\""},
      {head + layer + "thicknes = 0.2\n", "substrate.layers[0].thicknes: unknown key"},
      {head + "base_youngs = 1e9\n" + layer, "error: S.toml:4: substrate.base_youngs: unknown key"},
      {head + layer + "interface = \"bonded\"\n",
       "error: S.toml:8: substrate.layers[0].interface: the last layer's bottom face is the rigid base"},
      {"[substrate]\nmodel = \"layered\"\nbase = \"halfspace\"\nbase_poisson = 0.3\n" + layer,
       "substrate.base_youngs: missing required key"},
      {head + "youngs = 1e9\n" + layer, "error: S.toml:4: substrate.youngs: with model = \"layered\" each layer has its own"},
      {"[substrate]\nmodel = \"layered\"\nbase = \"soft\"\n" + layer, "error: S.toml:3: substrate.base: unknown choice \"soft\""},
      {"[substrate]\nmodel = \"layered\"\nlayers = 3\n", "substrate.layers:"},
      {"[substrate\nmodel = 1\n", "error: S.toml:1: (syntax):"},
  };
  for (const auto& [text, expected] : cases) {
    const std::string what = read_error(text);
    EXPECT_NE(what.find(expected), std::string::npos) << "input:\n" << text << "\nmessage: " << what;
    EXPECT_EQ(what.rfind("error: S.toml:", 0), 0u) << what;
  }
  // A frictionless interface between two layers is read, and refused where it becomes a block.
  const fem::SubstrateStack s = read("[substrate]\nmodel = \"layered\"\nbase = \"bonded\"\n" + layer +
                                     "interface = \"frictionless\"\n" + layer);
  fem::BlockParameters p;
  try {
    fem::apply_substrate(s, p);
    FAIL() << "a frictionless interface became a block";
  } catch (const ds::InputError& e) {
    const std::string what = e.what();
    EXPECT_EQ(what.rfind("error: " + s.file + ":0: substrate.layers[0].interface: \"frictionless\" is not in the FEM", 0), 0u)
        << what;
  }
  EXPECT_TRUE(p.layers.empty());  // nothing applied
}

namespace {

using Table = depostress::testing::CsvTable;
using depostress::testing::read_csv_table;

struct CliRun {
  int status = -1;
  std::string log;
  Table table;
  bool wrote_output = false;
};

// depostress-fem single-patch with the stack `toml` in a scratch folder the call removes.
CliRun run_single_patch(const std::string& tag, const std::string& toml, const std::string& args) {
  const depostress::testing::ScratchFolder scratch("depostress_fem_stack_" + tag);
  const fs::path& dir = scratch.path();
  const fs::path file = dir / "S.toml";
  std::ofstream(file) << toml;
  const std::string cmd = std::string(DEPOSTRESS_FEM_EXE) + " single-patch --substrate-file " + file.string() + " " + args +
                          " -o " + (dir / "out.csv").string() + " > " + (dir / "log.txt").string() + " 2>&1";
  CliRun r;
  const int s = std::system(cmd.c_str());
  r.status = WIFEXITED(s) ? WEXITSTATUS(s) : -1;
  std::ifstream in(dir / "log.txt");
  r.log.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  r.wrote_output = fs::exists(dir / "out.csv");
  if (r.wrote_output) r.table = read_csv_table(dir / "out.csv");
  return r;
}

const std::string kTwoOfOne = R"([substrate]
model = "layered"
base = "bonded"
[[substrate.layers]]
thickness = 0.05
youngs = 70e9
poisson = 0.3
[[substrate.layers]]
thickness = 0.05
youngs = 70e9
poisson = 0.3
)";

}  // namespace

TEST(SubstrateFile, SinglePatchOnTwoIdenticalLayersOnABondedBaseIsTheOneLayerSolution) {
  // a = 0.05 m, two 1a layers of one material on a clamped base: the one-layer solution of
  // h = 2a (fem_reference/layer_solution.h, -szz/q = 0.400 at the base), with the interface at
  // z = a on cell faces (a finer mesh in depth than the homogeneous block's).
  // Three meshes from cells of 2a near the patch: the stack's coarse mesh has two cells through
  // each layer, twice the homogeneous block's cells in depth, and cells of a would stop after two
  // meshes at the DoF cap.
  const CliRun r = run_single_patch("two", kTwoOfOne, "--radius 0.05 --force 1 --max-dofs 200000 --cell-size 0.1");
  ASSERT_EQ(r.status, 0) << r.log;
  EXPECT_NE(r.log.find("substrate      : 2 layer(s) from"), std::string::npos) << r.log;
  EXPECT_NE(r.log.find("on a rigid bonded (clamped) base"), std::string::npos) << r.log;
  ASSERT_GT(r.table.rows, 0u);
  const double q = 1.0 / (M_PI * 0.05 * 0.05);
  const auto& z = r.table.col.at("z");
  EXPECT_NEAR(z.back(), 0.1, 1e-12);
  double true_error = 0.0, estimate = 0.0;
  for (std::size_t i = 0; i < r.table.rows; ++i) {
    estimate = std::max({estimate, r.table.col.at("err_szz")[i] / q, r.table.col.at("err_sxx")[i] / q});
    true_error = std::max({true_error, std::abs(r.table.col.at("szz")[i] - r.table.col.at("layer_szz")[i]) / q,
                           std::abs(r.table.col.at("sxx")[i] - r.table.col.at("layer_srr")[i]) / q});
  }
  EXPECT_NEAR(r.table.col.at("layer_szz").back() / q, -0.400, 0.001);
  EXPECT_NEAR(r.table.col.at("szz").back() / q, -0.400, 0.01);  // the rest: the block's finite width (20a)
  // Measured: 0.0178 of q at z = a/4 (the patch edge's field on the finest of three meshes,
  // 88 710 DoFs), 0.007 mid-layer; the estimate is larger at every point.
  EXPECT_LT(true_error, 0.02);
  EXPECT_GE(estimate, true_error);
}

TEST(SubstrateFile, BadStacksAndContradictingOptionsAreOneClearErrorAndExitTwo) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      // (file, extra arguments) -> one line naming the file / the option
      {"[substrate]\nmodel = \"layered\"\nbase = \"bonded\"\n", ""},
      {"[substrate]\nmodel = \"layered\"\nbase = \"bonded\"\n[[substrate.layers]]\nthickness = 0.1\nyoungs = 1e9\npoisson = 0.7\n", ""},
      {"[substrate]\nmodel = \"layered\"\nbase = \"bonded\"\n[[substrate.layers]]\nthickness = 0.05\nyoungs = 1e9\npoisson = 0.3\n"
       "interface = \"frictionless\"\n[[substrate.layers]]\nthickness = 0.05\nyoungs = 1e9\npoisson = 0.3\n",
       ""},
      {kTwoOfOne, "--depth 0.3"},
      {kTwoOfOne, "--bottom rollers"},
      {kTwoOfOne, "--nu 0.2"},
      {"[substrate]\nmodel = \"layered\"\nbase_youngs = 1e9\nbase_poisson = 0.3\n[[substrate.layers]]\nthickness = 0.1\n"
       "youngs = 1e9\npoisson = 0.3\n",
       "--depth 0.1"},
  };
  const std::vector<std::string> expected = {"substrate.layers: model = \"layered\" needs at least one",
                                             "substrate.layers[0].poisson:",
                                             "substrate.layers[0].interface: \"frictionless\" is not in the FEM",
                                             "--depth 0.300000 m differs from",
                                             "--bottom rollers contradicts",
                                             "excludes --substrate-file",
                                             "the block must be deeper than"};
  for (std::size_t k = 0; k < cases.size(); ++k) {
    const CliRun r = run_single_patch("bad" + std::to_string(k), cases[k].first, "--radius 0.05 " + cases[k].second);
    EXPECT_EQ(r.status, 2) << k << "\n" << r.log;
    EXPECT_EQ(r.log.rfind("error: ", 0), 0u) << r.log;
    EXPECT_EQ(std::count(r.log.begin(), r.log.end(), '\n'), 1) << r.log;
    EXPECT_NE(r.log.find(expected[k]), std::string::npos) << k << ": " << r.log;
    EXPECT_FALSE(r.wrote_output) << k;
  }
}
