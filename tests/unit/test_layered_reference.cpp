// The layered model (SubstrateModel on a LayerStack, patch kernel) against the independent
// extended-precision solution of verification/layered_reference/ (Burmister's Love functions, a
// global solve in mpmath): a uniform disc of radius a = 1 cm and pressure q = 1 on the six stacks
// of tests/reference/layered/, on and off the axis, in every layer, and on both sides of every
// interface (a point on an interface reads the layer above; "below" rows are taken 1e-13
// relatively deeper). Stated tolerance 1e-7 q (the issue asks 1e-6; measured 1.2e-8 q, the
// half-space patch rule's own error at tolerance 1e-10).
#include "pipeline/frame_stress.h"
#include "scene/scene_parser.h"
#include "substrate/substrate_model.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

namespace ds = depostress;

namespace {

struct ReferenceRow {
  ds::Vec3 point;
  std::string side;
  double s[6];  // xx, yy, zz, xy, yz, zx per unit q
};

std::vector<ReferenceRow> read_reference(const std::string& path) {
  std::ifstream in(path);
  std::vector<ReferenceRow> rows;
  std::string line;
  bool header = false;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    if (!header) {
      EXPECT_EQ(line, "x,y,z,side,sxx,syy,szz,sxy,syz,szx");
      header = true;
      continue;
    }
    std::stringstream ss(line);
    std::string f[10];
    for (auto& v : f) std::getline(ss, v, ',');
    ReferenceRow r;
    r.point = ds::Vec3(std::stod(f[0]), std::stod(f[1]), std::stod(f[2]));
    r.side = f[3];
    for (int c = 0; c < 6; ++c) r.s[c] = std::stod(f[4 + c]);
    rows.push_back(r);
  }
  return rows;
}

const char* kCases[] = {"homogeneous", "stiff_film", "compliant_film", "stiff_film_frictionless", "three_layers",
                        "two_layers_bonded_base"};

}  // namespace

class LayeredReference : public ::testing::TestWithParam<const char*> {};

TEST_P(LayeredReference, UniformDiscStressesMatchTheExtendedPrecisionSolution) {
  const std::string base = std::string(DEPOSTRESS_SOURCE_DIR) + "/tests/reference/layered/" + GetParam();
  const ds::SubstrateParams params = ds::load_substrate_file(base + ".toml");
  const std::vector<ReferenceRow> rows = read_reference(base + ".csv");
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
  for (const ReferenceRow& r : rows)
    points.emplace_back(r.point.x(), r.point.y(), r.side == "below" ? r.point.z() * (1.0 + 1e-13) : r.point.z());
  const std::vector<ds::Stress> got = model.at_points(loads, points);
  double worst = 0.0;
  for (std::size_t i = 0; i < rows.size(); ++i)
    for (int c = 0; c < 6; ++c) {
      const double d = std::abs(got[i].data()[c] - rows[i].s[c]);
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
      EXPECT_NEAR(got[i].xx - got[i + 1].xx, rows[i].s[0] - rows[i + 1].s[0], 2e-7);
    }
}

INSTANTIATE_TEST_SUITE_P(Stacks, LayeredReference, ::testing::ValuesIn(kCases));
