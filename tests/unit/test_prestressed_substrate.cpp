// The prestressed substrate (recipe check of docs/developer.md "Add a substrate model"): the
// half-space plus a uniform equibiaxial residual stress s_r, against Boussinesq's closed form on
// the axis of a point load, and the property that the model differs from the half-space by s_r
// exactly, on planes (direct and FFT), lines, probes and in the scene.
#include "pipeline/evaluation_sets.h"
#include "pipeline/frame_stress.h"
#include "scene/scene_parser.h"
#include "substrate/substrate_model.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace ds = depostress;

namespace {
ds::SubstrateOptions prestressed(double s_r, double nu) {
  ds::SubstrateOptions o = ds::SubstrateOptions::half_space(nu);
  o.residual_stress = s_r;
  return o;
}
ds::ContactLoads some_loads() {
  ds::ContactLoads loads;
  for (int k = 0; k < 40; ++k) {
    ds::ContactLoad l;
    l.particle_id = k;
    l.position = ds::Vec2(-0.3 + 0.015 * k, 0.2 * std::sin(k));
    l.force = ds::Vec3(0.1 * std::cos(k), 0.05, 1.0 + 0.1 * k);
    loads.push_back(l);
  }
  return loads;
}
}  // namespace

TEST(PrestressedSubstrate, KindAndName) {
  EXPECT_EQ(ds::substrate_kind(prestressed(1e6, 0.3)), ds::SubstrateKind::Prestressed);
  EXPECT_EQ(ds::substrate_kind(prestressed(0.0, 0.3)), ds::SubstrateKind::HalfSpace);
  EXPECT_STREQ(ds::substrate_kind_name(ds::SubstrateKind::Prestressed), "prestressed");
}

// Hand-worked: F = 1000 N pressing at the origin, the point (0, 0, 0.1 m), nu = 0.25. On the axis
// Boussinesq gives sigma_zz = -3F/(2 pi z^2) = -47746.48 Pa and sigma_xx = sigma_yy =
// (1 - 2 nu) F / (4 pi z^2) = +3978.87 Pa (tension); s_r = 2e6 Pa adds to the horizontal ones.
TEST(PrestressedSubstrate, OnTheAxisOfAPointLoad) {
  ds::SubstrateModel model(prestressed(2e6, 0.25), {}, std::nullopt);
  ds::ContactLoad l;
  l.force = ds::Vec3(0.0, 0.0, 1000.0);
  const auto s = model.at_points({l}, {ds::Vec3(0.0, 0.0, 0.1)});
  ASSERT_EQ(s.size(), 1u);
  EXPECT_NEAR(s[0].zz, -47746.48293, 1e-4);
  EXPECT_NEAR(s[0].xx, 2e6 + 3978.873577, 1e-4);
  EXPECT_NEAR(s[0].yy, 2e6 + 3978.873577, 1e-4);
  EXPECT_NEAR(s[0].xy, 0.0, 1e-9);
}

// No loads: s_r alone, whose deviatoric norm is sqrt(6)/3 |s_r| (deviator (1, 1, -2) s_r / 3).
TEST(PrestressedSubstrate, UnloadedItIsTheResidualStress) {
  ds::OutputParams out;
  ds::PlaneSet plane;
  plane.name = "p", plane.depth = 0.1, plane.x_min = plane.y_min = -0.5, plane.x_max = plane.y_max = 0.5;
  plane.nx = plane.ny = 9;
  out.planes.push_back(plane);
  ds::SubstrateModel model(prestressed(-3e5, 0.3), ds::build_evaluation_sets(out), std::nullopt);
  const ds::FrameStress fs = model.evaluate({});
  ASSERT_EQ(fs.sets.size(), 1u);
  for (const ds::Stress& s : fs.sets[0].tensor) {
    EXPECT_EQ(s.xx, -3e5);
    EXPECT_EQ(s.yy, -3e5);
    EXPECT_EQ(s.zz, 0.0);
  }
  EXPECT_NEAR(fs.sets[0].peak_dev_norm, std::sqrt(6.0) / 3.0 * 3e5, 1e-9 * 3e5);
}

// Property: the model minus the half-space is s_r on the xx and yy components and nothing else,
// on a direct plane, an FFT plane, a line and probes (superposition is linear).
TEST(PrestressedSubstrate, DiffersFromTheHalfSpaceByTheResidualStressOnEverySet) {
  ds::OutputParams out;
  ds::PlaneSet plane;
  plane.name = "p", plane.depth = 0.05, plane.x_min = plane.y_min = -0.5, plane.x_max = plane.y_max = 0.5;
  plane.nx = plane.ny = 33;
  out.planes.push_back(plane);
  ds::LineSet line;
  line.name = "l", line.start = ds::Vec3(0.0, 0.0, 0.01), line.end = ds::Vec3(0.0, 0.0, 0.4), line.n = 12;
  out.lines.push_back(line);
  const auto sets = ds::build_evaluation_sets(out);
  const auto loads = some_loads();
  for (const ds::PlaneMethod method : {ds::PlaneMethod::Direct, ds::PlaneMethod::Fft}) {
    ds::SubstrateOptions p = prestressed(1.5e5, 0.3), h = ds::SubstrateOptions::half_space(0.3);
    p.plane_method = h.plane_method = method;
    ds::SubstrateModel pre(p, sets, std::nullopt), half(h, sets, std::nullopt);
    const ds::FrameStress a = pre.evaluate(loads), b = half.evaluate(loads);
    for (std::size_t k = 0; k < sets.size(); ++k)
      for (std::size_t i = 0; i < a.sets[k].tensor.size(); ++i) {
        const ds::Stress &x = a.sets[k].tensor[i], &y = b.sets[k].tensor[i];
        EXPECT_NEAR(x.xx - y.xx, 1.5e5, 1e-9 * 1.5e5) << k << " " << i;
        EXPECT_NEAR(x.yy - y.yy, 1.5e5, 1e-9 * 1.5e5) << k << " " << i;
        EXPECT_EQ(x.zz, y.zz);
        EXPECT_EQ(x.zx, y.zx);
      }
  }
}

TEST(PrestressedSubstrate, SceneKeysReachTheModel) {
  const ds::Scene s = ds::parse_scene("[[sources]]\ncount = 1\n[substrate]\nmodel = \"prestressed\"\nresidual_stress = -2.5e6\n", "s.toml");
  EXPECT_EQ(ds::substrate_options_of(s).residual_stress, -2.5e6);
  EXPECT_EQ(ds::load_model_of(s.output, s.substrate).substrate, "prestressed");
  EXPECT_EQ(ds::load_model_of(s.output, s.substrate).residual_stress, -2.5e6);
  try {
    ds::parse_scene("[[sources]]\ncount = 1\n[substrate]\nresidual_stress = 1e6\n", "s.toml");
    FAIL() << "a residual stress on the plain half-space was accepted";
  } catch (const ds::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("substrate.residual_stress: a residual stress belongs to model = \"prestressed\""),
              std::string::npos)
        << e.what();
  }
}
