// Sweep files: grid and zip expansion order, value text that round-trips, fixed overrides, and
// the shipped example sweep expanding into valid scenes.
#include "common/types.h"
#include "scene/scene_parser.h"
#include "sweep/sweep_spec.h"
#include "temp_dir.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

namespace ds = depostress;
namespace fs = std::filesystem;

namespace {
fs::path write(const std::string& name, const std::string& text) {
  const fs::path p = depostress::testing::scratch_dir() / (std::to_string(::getpid()) + "_" + name);
  std::ofstream(p) << text;
  return p;
}
const std::string kScene = "[[sources]]\ncount = 10\n";
}  // namespace

TEST(SweepSpec, GridIsRowMajorWithTheLastKeyFastest) {
  const fs::path scene = write("s.toml", kScene);
  const fs::path sweep = write("g.toml", "scene = \"" + scene.filename().string() + "\"\n[fixed]\n\"simulation.duration\" = 0.5\n"
                                         "[[parameter]]\nkey = \"substrate.poisson\"\nvalues = [0.1, 0.2, 0.3]\n"
                                         "[[parameter]]\nkey = \"output.kernel\"\nvalues = [\"point\", \"patch\"]\n");
  const ds::SweepSpec spec = ds::load_sweep(sweep.string());
  EXPECT_EQ(spec.scene_path, scene.string());  // resolved against the sweep file's folder
  const auto points = ds::expand_sweep(spec);
  ASSERT_EQ(points.size(), 6u);
  EXPECT_EQ(points[0].overrides, (std::vector<std::string>{"simulation.duration=0.5", "substrate.poisson=0.1", "output.kernel='point'"}));
  EXPECT_EQ(points[1].labels, (std::vector<std::string>{"0.1", "patch"}));
  EXPECT_EQ(points[5].labels, (std::vector<std::string>{"0.3", "patch"}));
  EXPECT_EQ(points[4].overrides[1], "substrate.poisson=0.3");
}

TEST(SweepSpec, ZipWalksTheListsTogetherAndValuesRoundTrip) {
  const fs::path scene = write("s2.toml", kScene);
  const fs::path sweep = write("z.toml", "scene = \"" + scene.string() + "\"\ncombine = \"zip\"\n"
                                         "[[parameter]]\nkey = \"substrate.poisson\"\nvalues = [0.7e-1, 1, 0.3]\n"
                                         "[[parameter]]\nkey = \"sources[0].velocity\"\nvalues = [[0, 0, -1.5], [0, 0, -2.0], [1e-3, 0, 0]]\n");
  const auto points = ds::expand_sweep(ds::load_sweep(sweep.string()));
  ASSERT_EQ(points.size(), 3u);
  EXPECT_EQ(points[0].overrides[0], "substrate.poisson=0.07");  // shortest round-trip text
  EXPECT_EQ(points[1].overrides[0], "substrate.poisson=1");     // an integer stays an integer
  EXPECT_EQ(points[0].overrides[1], "sources[0].velocity=[0, 0, -1.5]");
  EXPECT_EQ(points[1].overrides[1], "sources[0].velocity=[0, 0, -2.0]");
  EXPECT_EQ(points[2].overrides[1], "sources[0].velocity=[0.001, 0, 0]");
  // The texts are TOML the scene parser takes back to the same numbers.
  const ds::Scene s = ds::parse_scene(kScene, "s.toml", points[0].overrides);
  EXPECT_DOUBLE_EQ(s.substrate.poisson, 0.07);
  EXPECT_DOUBLE_EQ(s.sources[0].velocity.z(), -1.5);
}

TEST(SweepSpec, ErrorsNameTheFileLineAndKey) {
  const fs::path sweep = write("e.toml", "scene = 3\ncombine = \"product\"\nrealizations = 0\n[[parameter]]\nvalues = [1]\nkeys = \"a\"\n");
  try {
    ds::load_sweep(sweep.string());
    FAIL() << "no error";
  } catch (const ds::InputError& e) {
    const std::string m = e.what();
    for (const char* want : {":1: scene: expected a string", ":2: combine: expected \"grid\"", ":3: realizations: expected an integer",
                             "parameter[0].keys: unknown key (did you mean 'key'?)", "parameter[0].key: expected a scene key path"})
      EXPECT_NE(m.find(want), std::string::npos) << want << " in\n" << m;
  }
}

TEST(SweepSpec, TheShippedExampleExpandsIntoValidScenes) {
  const ds::SweepSpec spec = ds::load_sweep(std::string(DEPOSTRESS_SOURCE_DIR) + "/paper_figures/sweeps/speed_radius.toml");
  EXPECT_EQ(spec.realizations, 2);
  const auto points = ds::expand_sweep(spec);
  ASSERT_EQ(points.size(), 4u);
  for (const auto& p : points) {
    const ds::Scene s = ds::parse_scene(spec.scene_text, spec.scene_path, p.overrides);
    EXPECT_DOUBLE_EQ(s.simulation.duration, 1.0);
  }
  EXPECT_DOUBLE_EQ(ds::parse_scene(spec.scene_text, spec.scene_path, points[2].overrides).sources[0].velocity.z(), -3.0);
}
