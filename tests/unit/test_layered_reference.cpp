// The layered model (SubstrateModel on a LayerStack, patch kernel) against the independent
// extended-precision solution of verification/layered_reference/ (Burmister's Love functions, a
// global solve in mpmath): a uniform disc of radius a = 1 cm and pressure q = 1 on the six stacks
// of tests/reference/layered/, on and off the axis, in every layer, and on both sides of every
// interface (a point on an interface reads the layer above; "below" rows are taken 1e-13
// relatively deeper). Stated tolerance 1e-7 q (the issue asks 1e-6; measured 1.2e-8 q, the
// half-space patch rule's own error at tolerance 1e-10).
#include "../layered_reference.h"
#include "pipeline/frame_stress.h"
#include "scene/scene_parser.h"
#include "substrate/substrate_model.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>
#include <vector>

namespace ds = depostress;

namespace {

const char* kCases[] = {"homogeneous", "stiff_film", "compliant_film", "stiff_film_frictionless", "three_layers",
                        "two_layers_bonded_base"};

}  // namespace

class LayeredReference : public ::testing::TestWithParam<const char*> {};

TEST_P(LayeredReference, UniformDiscStressesMatchTheExtendedPrecisionSolution) {
  const std::string base = std::string(DEPOSTRESS_SOURCE_DIR) + "/tests/reference/layered/" + GetParam();
  const ds::SubstrateParams params = ds::load_substrate_file(base + ".toml");
  const std::vector<ds::testing::LayeredReferenceRow> rows = ds::testing::read_layered_reference(base + ".csv");
  ASSERT_GE(rows.size(), 20u);
  ds::SubstrateOptions o;
  o.stack = ds::stack_of(params);
  ds::PatchKernelOptions patch;
  patch.profile = ds::PatchProfile::Uniform;
  patch.tolerance = 1e-10;
  o.patch = patch;
  o.normal_only = true;
  ds::SubstrateModel model(o, {}, std::nullopt);
  const double a = 0.01;
  ds::ContactLoads loads(1);
  loads[0].position = ds::Vec2(0.0, 0.0), loads[0].force = ds::Vec3(0.0, 0.0, std::numbers::pi * a * a);
  loads[0].contact_radius = a;
  std::vector<ds::Vec3> points;
  for (const ds::testing::LayeredReferenceRow& r : rows)
    points.emplace_back(r.point.x(), r.point.y(), r.side == "below" ? r.point.z() * (1.0 + 1e-13) : r.point.z());
  const std::vector<ds::Stress> got = model.at_points(loads, points);
  double worst = 0.0;
  for (std::size_t i = 0; i < rows.size(); ++i)
    for (int c = 0; c < 6; ++c) {
      const double d = std::abs(got[i].data()[c] - rows[i].s.data()[c]);
      worst = std::max(worst, d);
      EXPECT_LT(d, 1e-7) << GetParam() << " row " << i << " (r " << rows[i].point.x() << ", z " << rows[i].point.z() << ", "
                         << rows[i].side << ") component " << c;
    }
  RecordProperty("worst_error_per_q", std::to_string(worst));
  // Across each interface: sigma_zz and sigma_rz continuous, sigma_rr jumping by the reference's jump.
  for (std::size_t i = 0; i + 1 < rows.size(); ++i)
    if (rows[i].side == "above" && rows[i + 1].side == "below" && rows[i].point.x() == rows[i + 1].point.x()) {
      EXPECT_NEAR(got[i].zz, got[i + 1].zz, 1e-7);
      EXPECT_NEAR(got[i].zx, got[i + 1].zx, 1e-7);
      EXPECT_NEAR(got[i].xx - got[i + 1].xx, rows[i].s.xx - rows[i + 1].s.xx, 2e-7);
    }
}

INSTANTIATE_TEST_SUITE_P(Stacks, LayeredReference, ::testing::ValuesIn(kCases));
