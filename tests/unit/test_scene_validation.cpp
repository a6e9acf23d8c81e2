// The scene validator: every malformed scene yields "error: FILE:LINE: key: ..." naming the key.
#include "scene/scene_parser.h"
#include "scene/toml_reader.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace ds = depostress;

namespace {

struct BadScene {
  const char* label;
  std::string text;                // lines 1-2 are a valid source (unless the case replaces it)
  std::string expected_prefix;     // "error: FILE:LINE: key"
  std::string expected_fragment;   // part of the explanation
  std::vector<std::string> sets = {};
};

const std::string kSource = "[[sources]]\ncount = 10\n";

std::vector<BadScene> bad_scenes() {
  return {
      {"unknown key with suggestion", kSource + "[integrator]\nphii = 0.5\n", "error: bad.toml:4: integrator.phii",
       "did you mean \"phi\""},
      {"unknown section", kSource + "[integrater]\nphi = 0.5\n", "error: bad.toml:3: integrater", "did you mean \"integrator\""},
      {"wrong type", kSource + "[integrator]\nkd = \"ten\"\n", "error: bad.toml:4: integrator.kd", "expected an integer"},
      {"float for an integer", kSource + "[integrator]\nkd = 10.5\n", "error: bad.toml:4: integrator.kd", "expected an integer"},
      {"radius <= 0", "[[sources]]\ncount = 10\nradius = -0.05\n", "error: bad.toml:3: sources[0].radius", "(0, inf)"},
      {"radius = 0", "[[sources]]\ncount = 10\nradius = 0.0\n", "error: bad.toml:3: sources[0].radius", "out of range"},
      {"nu = 0.5", kSource + "[substrate]\npoisson = 0.5\n", "error: bad.toml:4: substrate.poisson", "(-1, 0.5)"},
      {"nu = -1", kSource + "[substrate]\npoisson = -1.0\n", "error: bad.toml:4: substrate.poisson", "(-1, 0.5)"},
      {"phi > 1", kSource + "[integrator]\nphi = 1.5\n", "error: bad.toml:4: integrator.phi", "[0, 1]"},
      {"tol = 0", kSource + "[integrator]\ntol = 0.0\n", "error: bad.toml:4: integrator.tol", "(0, inf)"},
      {"kd < 2", kSource + "[integrator]\nkd = 1\n", "error: bad.toml:4: integrator.kd", "[2, 1000]"},
      {"Np <= 0", "[[sources]]\ncount = 0\n", "error: bad.toml:2: sources[0].count", "out of range"},
      {"NaN", kSource + "[contact]\nkp0 = nan\n", "error: bad.toml:4: contact.kp0", "finite"},
      {"inf", kSource + "[simulation]\nduration = inf\n", "error: bad.toml:4: simulation.duration", "finite"},
      {"NaN in an array", kSource + "[simulation]\ngravity = [0.0, 0.0, nan]\n", "error: bad.toml:4: simulation.gravity", "finite"},
      {"missing count", "[[sources]]\nradius = 0.05\n", "error: bad.toml:1: sources[0].count", "missing required key"},
      {"syntax error", kSource + "[integrator\nphi = 0.5\n", "error: bad.toml:3: (syntax)", "expected valid TOML"},
      {"missing sources", "[integrator]\nphi = 0.5\n", "error: bad.toml:1: sources", "missing required section"},
      {"plane without depth", kSource + "[[output.planes]]\nname = \"top\"\n", "error: bad.toml:3: output.planes[0].depth",
       "missing required key"},
      {"plane depth 0 (point kernel)", kSource + "[[output.planes]]\ndepth = 0.0\n", "error: bad.toml:4: output.planes[0].depth",
       "depth 0 (the surface) needs output.kernel = \"patch\""},
      {"plane depth 0 (patch kernel, all components)",
       kSource + "[output]\nkernel = \"patch\"\n[[output.planes]]\ndepth = 0.0\n", "error: bad.toml:6: output.planes[0].depth",
       "output.load_components = \"normal\""},
      {"negative plane depth", kSource + "[[output.planes]]\ndepth = -0.1\n", "error: bad.toml:4: output.planes[0].depth",
       "[0, inf)"},
      {"probe depth 0 (point kernel)", kSource + "[[output.probes]]\npoints = [[0.0, 0.0, 0.0]]\n",
       "error: bad.toml:4: output.probes[0].points", "depth 0 (the surface) needs"},
      {"unknown load components", kSource + "[output]\nload_components = \"tangential\"\n",
       "error: bad.toml:4: output.load_components", "normal"},
      {"bond stronger than the repulsion", kSource + "[contact.bonding]\nenabled = true\nknb = 2.0e7\n",
       "error: bad.toml:5: contact.bonding.knb", "outweighs the contact repulsion"},
      {"bond stronger than the wall", kSource + "[contact]\nkp0 = 1.0e12\n[contact.bonding]\nenabled = true\nknb = 2.0e9\n",
       "error: bad.toml:7: contact.bonding.knb", "sink through the substrate"},
      {"layer: plane below the base", kSource + "[substrate]\nmodel = \"layer\"\nthickness = 0.2\n[[output.planes]]\ndepth = 0.3\n",
       "error: bad.toml:7: output.planes[0].depth", "lies below the layer's base"},
      {"layer: smooth base with tangential loads", kSource + "[substrate]\nmodel = \"layer\"\nbase = \"smooth\"\n",
       "error: bad.toml:5: substrate.base", "carries no shear"},
      {"layer: the volume metric with patch kernels",
       kSource + "[substrate]\nmodel = \"layer\"\n[output]\nkernel = \"patch\"\n[output.volume]\nenabled = true\n",
       "error: bad.toml:8: output.volume.enabled", "point kernel only"},
      {"unknown substrate model", kSource + "[substrate]\nmodel = \"plate\"\n", "error: bad.toml:4: substrate.model", "layer"},
      {"source identifier 0", kSource + "identifier = 0\n", "error: bad.toml:3: sources[0].identifier", "1 or -1"},
      {"near-field scaling", kSource + "[fields.near_field]\nscaling = \"density\"\n",
       "error: bad.toml:4: fields.near_field.scaling", "volume"},
      {"vector length", kSource + "[simulation]\ngravity = [0.0, -9.81]\n", "error: bad.toml:4: simulation.gravity",
       "expected 3 numbers"},
      {"unknown choice", kSource + "[contact]\nnormal_law = \"hooke\"\n", "error: bad.toml:4: contact.normal_law",
       "overlap_power|hertz"},
      {"dt0 > dt_lim", kSource + "[integrator]\ndt0 = 1e-3\ndt_lim = 1e-4\n", "error: bad.toml:3: integrator.dt0", "dt0 <= dt_lim"},
      {"z_max < z_min", "[[sources]]\ncount = 10\nz_min = 2.0\nz_max = 1.0\n", "error: bad.toml:1: sources[0].z_max", "z_min <= z_max"},
      {"duplicate set names", kSource + "[[output.planes]]\nname = \"a\"\ndepth = 0.1\n[[output.planes]]\nname = \"a\"\ndepth = 0.2\n",
       "error: bad.toml:6: output.planes[1].name", "duplicate"},
      {"boolean as integer", kSource + "[contact.friction]\nenabled = 1\n", "error: bad.toml:4: contact.friction.enabled",
       "true or false"},
      {"velocity table order", kSource + "[substrate]\nvelocity_table = [[0.0, 0, 0, 0], [0.0, 1, 0, 0]]\n",
       "error: bad.toml:3: substrate.velocity_table", "increase"},
      {"--set unknown key", kSource, "error: --set:1: integrator.phy", "did you mean \"phi\"", {"integrator.phy=0.4"}},
      {"--set out of range", kSource, "error: --set:1: integrator.phi", "[0, 1]", {"integrator.phi=2"}},
      {"--set malformed", kSource, "error: --set:1: integrator.phi", "expected section.key=value", {"integrator.phi"}},
      {"--set missing list entry", kSource, "error: --set:1: sources[3].count=5", "no entry sources[3]", {"sources[3].count=5"}},
      {"negative density", "[[sources]]\ncount = 10\ndensity = -1.0\n", "error: bad.toml:3: sources[0].density", "(0, inf)"},
  };
}

void PrintTo(const BadScene& c, std::ostream* os) { *os << c.label; }

class BadSceneTest : public ::testing::TestWithParam<BadScene> {};

}  // namespace

TEST_P(BadSceneTest, NamesFileLineAndKey) {
  const BadScene& c = GetParam();
  try {
    ds::parse_scene(c.text, "bad.toml", c.sets);
    FAIL() << c.label << ": accepted";
  } catch (const ds::InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(c.expected_prefix), std::string::npos) << c.label << "\n got: " << what;
    EXPECT_NE(what.find(c.expected_fragment), std::string::npos) << c.label << "\n got: " << what;
  }
}

INSTANTIATE_TEST_SUITE_P(Malformed, BadSceneTest, ::testing::ValuesIn(bad_scenes()),
                         [](const ::testing::TestParamInfo<BadScene>& param) { return "case" + std::to_string(param.index); });

TEST(SceneValidation, ReportsEveryErrorAtOnce) {
  try {
    ds::parse_scene(kSource + "[integrator]\nphi = 2.0\ntol = -1.0\n", "bad.toml");
    FAIL();
  } catch (const ds::InputError& e) {
    EXPECT_EQ(e.lines().size(), 2u) << e.what();
  }
}

TEST(SceneValidation, DefaultsAndOverridesResolve) {
  const ds::Scene s = ds::parse_scene(kSource, "ok.toml", {"integrator.phi=1.0", "sources[0].count=25", "output.kernel=point"});
  EXPECT_EQ(s.integrator.phi, 1.0);
  EXPECT_EQ(s.sources[0].count, 25);
  EXPECT_EQ(s.integrator.kd, 10);
  EXPECT_EQ(s.substrate.poisson, 0.3);
  // The resolved scene lists every key, defaults included, and parses again.
  EXPECT_NE(s.resolved_toml.find("dt_lim"), std::string::npos);
  const ds::Scene again = ds::parse_scene(s.resolved_toml, "resolved.toml");
  EXPECT_EQ(again.integrator.phi, 1.0);
  EXPECT_EQ(again.sources[0].count, 25);
}

TEST(SceneValidation, PaperSceneIsValid) {
  const ds::Scene s = ds::load_scene(DEPOSTRESS_SOURCE_DIR "/paper_figures/scenes/zohdi2016.toml");
  EXPECT_EQ(s.sources.at(0).count, 2000);
  EXPECT_EQ(s.sources[0].radius.value, 0.05);
  EXPECT_EQ(s.contact.kp0, 1e7);
  EXPECT_EQ(s.substrate.kw, 1e9);
  EXPECT_EQ(s.contact.c_cd, 1e5);
  EXPECT_EQ(s.contact.friction.kf, 1e7);
  EXPECT_EQ(s.contact.friction.mu_s, 0.4);
  EXPECT_EQ(s.contact.friction.mu_d, 0.3);
  EXPECT_EQ(s.contact.bonding.knb, 1e6);
  EXPECT_EQ(s.contact.bonding.krb, 1e3);
  EXPECT_EQ(s.damping.c_e, 1.0);
  EXPECT_EQ(s.integrator.kd, 10);
  EXPECT_EQ(s.integrator.phi, 0.5);
  EXPECT_EQ(s.simulation.duration, 2.0);
  EXPECT_EQ(s.integrator.dt0, 2.5e-4);
  EXPECT_EQ(s.integrator.dt_lim, 2.5e-4);
  EXPECT_EQ(s.integrator.tol, 5e-4);
}

TEST(EditDistance, SmallCases) {
  EXPECT_EQ(ds::edit_distance("phi", "phii"), 1u);
  EXPECT_EQ(ds::edit_distance("kitten", "sitting"), 3u);
  EXPECT_EQ(ds::edit_distance("", "abc"), 3u);
}

TEST(SceneValidation, SurfaceMapsNeedThePatchKernelAndNormalLoads) {
  const ds::Scene s = ds::parse_scene(
      "[[sources]]\ncount = 10\nidentifier = -1\n[output]\nkernel = \"patch\"\nload_components = \"normal\"\n"
      "[[output.planes]]\nname = \"surface\"\ndepth = 0.0\n[fields.near_field]\nscaling = \"area\"\n",
      "ok.toml");
  EXPECT_EQ(s.output.planes[0].depth, 0.0);
  EXPECT_EQ(s.output.load_components, ds::LoadComponents::Normal);
  EXPECT_EQ(s.sources[0].identifier, -1);
  EXPECT_EQ(s.fields.near_field.scaling, ds::NearFieldScaling::Area);
  EXPECT_EQ(ds::parse_scene("[[sources]]\ncount = 10\n", "d.toml").output.load_components, ds::LoadComponents::All);
}
