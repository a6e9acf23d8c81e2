// pipeline/validity.h: the point kernel's expected near-field error of a set, the finite-depth
// error of the run's substrate model, each the worst over the depths a set covers.
#include "io/hdf5_file.h"
#include "io/run_reader.h"
#include "pipeline/evaluation_sets.h"
#include "pipeline/frame_stress.h"
#include "pipeline/run.h"
#include "pipeline/validity.h"
#include "scene/scene_parser.h"
#include "substrate/patch_closed_forms.h"
#include "substrate/point_kernels.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <filesystem>

namespace ds = depostress;

TEST(Validity, PointKernelErrorFallsWithDepthLikeTheNearField) {
  const double a = 0.01, nu = 0.3;
  EXPECT_EQ(ds::point_kernel_error(0.05, 0.0, nu), 0.0);  // no contact seen
  EXPECT_EQ(ds::point_kernel_error(0.0, a, nu), 1.0);     // singular at the surface: no estimate holds
  double last = 1e300;
  for (double zeta : {0.25, 0.5, 1.0, 2.0, 5.0, 10.0, 20.0}) {
    const double e = ds::point_kernel_error(zeta * a, a, nu);
    EXPECT_LT(e, last) << zeta;
    last = e;
  }
  // Far field: (a/z)^2 decay, the error at 20 a a quarter of that at 10 a within 10 %.
  EXPECT_NEAR(ds::point_kernel_error(20 * a, a, nu) / ds::point_kernel_error(10 * a, a, nu), 0.25, 0.025);
  // It is at least the on-axis error, which the closed forms give: at z = 5a.
  const double z = 5 * a, p = 1.0 / (M_PI * a * a);
  const ds::AxisStress disc = ds::uniform_disc_on_axis(p, a, z, nu);
  const ds::Stress point = ds::point_load(ds::Vec3(0, 0, 1), 0, 0, z, nu);
  const double dev_disc = std::sqrt(2.0 / 3.0) * std::abs(disc.vertical - disc.radial);
  const double axis = std::abs(ds::deviatoric_norm(point) - dev_disc) / dev_disc;
  EXPECT_GE(ds::point_kernel_error(z, a, nu), 0.99 * axis);
  EXPECT_LT(ds::point_kernel_error(6 * a, a, nu), 0.05);  // 5 % near z = 5-6 a (verification/validity)
  EXPECT_GT(ds::point_kernel_error(2 * a, a, nu), 0.05);
}

TEST(Validity, HalfspaceErrorOfABondedBlock) {
  const double nu = 0.3;
  ds::ContactLoads loads(3);
  loads[0].position = ds::Vec2(0.0, 0.0), loads[0].force = ds::Vec3(0, 0, 10.0);
  loads[1].position = ds::Vec2(0.1, 0.05), loads[1].force = ds::Vec3(0, 0, 5.0);
  loads[2].position = ds::Vec2(-0.08, 0.1), loads[2].force = ds::Vec3(0, 0, 8.0);
  EXPECT_EQ(ds::halfspace_error({}, 0.05, 0.5, nu, std::nullopt), 0.0);
  EXPECT_EQ(ds::halfspace_error(loads, 0.6, 0.5, nu, std::nullopt), 1.0);  // below the block
  // A map 5 cm deep in a block 100 m thick is the half-space's to 1e-3.
  EXPECT_LT(ds::halfspace_error(loads, 0.05, 100.0, nu, std::nullopt), 1e-3);
  // Within a block the error grows with depth, small just below the surface (the near field rules).
  const double e1 = ds::halfspace_error(loads, 0.02, 0.5, nu, std::nullopt);
  const double e2 = ds::halfspace_error(loads, 0.1, 0.5, nu, std::nullopt);
  const double e3 = ds::halfspace_error(loads, 0.5, 0.5, nu, std::nullopt);
  EXPECT_LT(e1, 0.01);
  EXPECT_LT(e1, e2);
  EXPECT_LT(e2, e3);
  // On the base, under loads compact against H, the field is self-similar (point loads: both
  // fields scale like F / H^2), so the error hardly depends on H: ~27 % for a bonded base.
  const double b2 = ds::halfspace_error(loads, 2.0, 2.0, nu, std::nullopt);
  EXPECT_GT(e3, 0.2);
  EXPECT_LT(e3, 0.35);
  EXPECT_NEAR(b2, e3, 0.02);
}

TEST(Validity, SampleDepthsCoverTheSetsRange) {
  const double h = 0.5;
  // A line from 0.01 to 0.5 m: both ends and the depths k H / 4 between.
  const std::vector<double> line = ds::sample_depths({0.01, 0.2, 0.5, 0.3}, h, true);
  ASSERT_EQ(line.size(), 5u);
  const double want[] = {0.01, 0.125, 0.25, 0.375, 0.5};
  for (std::size_t k = 0; k < 5; ++k) EXPECT_DOUBLE_EQ(line[k], want[k]);
  // A short range with no k H / 4 inside: its ends and middle.
  const std::vector<double> shallow = ds::sample_depths({0.1, 0.01}, h, true);
  ASSERT_EQ(shallow.size(), 3u);
  EXPECT_DOUBLE_EQ(shallow[1], 0.055);
  // Probes: each point's depth, once.
  EXPECT_EQ(ds::sample_depths({0.3, 0.1, 0.1}, h, false), (std::vector<double>{0.1, 0.3}));
  // More than 8 depths: as a range.
  std::vector<double> many;
  for (int k = 1; k <= 9; ++k) many.push_back(0.05 * k);
  EXPECT_EQ(ds::sample_depths(many, h, false).size(), 5u);
  // One depth (a plane, a horizontal line): that depth.
  EXPECT_EQ(ds::sample_depths({0.2, 0.2}, h, true), (std::vector<double>{0.2}));
}

TEST(Validity, BlockOfAStackCutsItsBaseAtTheThickness) {
  ds::LayerStack film;
  film.layers.push_back({0.02, 7e10, 0.25, ds::LayerInterface::Bonded});
  film.base = ds::StackBase::HalfSpace, film.base_youngs = 7e9, film.base_poisson = 0.35;
  const ds::LayerStack b = ds::block_of(film, 0.5);
  ASSERT_EQ(b.layers.size(), 2u);
  EXPECT_EQ(b.base, ds::StackBase::RigidBonded);
  EXPECT_EQ(b.layers[0].thickness, 0.02);
  EXPECT_DOUBLE_EQ(b.layers[1].thickness, 0.48);
  EXPECT_EQ(b.layers[1].youngs, 7e9);
  EXPECT_EQ(b.layers[1].poisson, 0.35);
  EXPECT_DOUBLE_EQ(b.depth(), 0.5);
  // A block thinner than the film: the film, cut.
  const ds::LayerStack thin = ds::block_of(film, 0.01);
  ASSERT_EQ(thin.layers.size(), 1u);
  EXPECT_DOUBLE_EQ(thin.layers[0].thickness, 0.01);
  // The homogeneous half-space: one layer of its material.
  const ds::LayerStack hs = ds::block_of(ds::SubstrateOptions::half_space(0.3, 7e10).stack, 0.5);
  ASSERT_EQ(hs.layers.size(), 1u);
  EXPECT_TRUE(hs.is_single_layer_on_rigid_base());
  EXPECT_EQ(hs.layers[0].poisson, 0.3);
  EXPECT_EQ(ds::finite_depth_of(film), ds::FiniteDepth::Estimated);
  EXPECT_EQ(ds::finite_depth_of(b), ds::FiniteDepth::Modelled);
}

namespace {
// The paper scene (paper_figures/scenes/zohdi2016.toml), run for its first 0.4 s (small maps: the
// validity estimate does not depend on their nodes), once for the tests below; its run.h5 is read
// and removed at once.
struct PaperRun {
  ds::Scene scene;
  ds::RunSummary summary;
  ds::ContactLoads heaviest;  // the frame of the largest total load, as read back from run.h5
  double axis_halfspace_error = -1, volume_halfspace_error = -1, volume_point_kernel_error = -1;
  std::string axis_finite_depth, volume_finite_depth;
};

const PaperRun& paper_run() {
  static const PaperRun run = [] {
    PaperRun r;
    r.scene = ds::load_scene(DEPOSTRESS_SOURCE_DIR "/paper_figures/scenes/zohdi2016.toml",
                             {"simulation.duration=0.4", "output.frame_interval=0.2", "output.particles=false",
                              "output.planes[0].nx=11", "output.planes[0].ny=11", "output.planes[1].nx=11",
                              "output.planes[1].ny=11"});
    const std::filesystem::path dir =
        std::filesystem::temp_directory_path() / ("depostress_test_validity_" + std::to_string(::getpid()));
    std::filesystem::remove_all(dir);
    ds::RunOptions o;
    o.output_dir = dir.string(), o.quiet = true;
    r.summary = ds::run_scene(r.scene, o);
    {
      const ds::RunReader reader(r.summary.h5_path);
      double heaviest = 0.0;
      for (int f : reader.frames()) {
        const ds::ContactLoads l = reader.contact_loads(f);
        double total = 0.0;
        for (const ds::ContactLoad& c : l) total += c.force.z();
        if (total > heaviest) heaviest = total, r.heaviest = l;
      }
      ds::h5::Handle file = ds::h5::open_file(r.summary.h5_path);
      ds::h5::Handle axis = ds::h5::open_group(file.id(), "sets/axis");
      r.axis_halfspace_error = ds::h5::read_attribute_double(axis.id(), "validity_halfspace_error");
      r.axis_finite_depth = ds::h5::read_attribute_string(axis.id(), "validity_finite_depth");
      ds::h5::Handle metric(H5Dopen2(file.id(), "timeseries/volume_metric", H5P_DEFAULT), H5Dclose);
      r.volume_halfspace_error = ds::h5::read_attribute_double(metric.id(), "validity_halfspace_error");
      r.volume_point_kernel_error = ds::h5::read_attribute_double(metric.id(), "validity_point_kernel_error");
      r.volume_finite_depth = ds::h5::read_attribute_string(metric.id(), "validity_finite_depth");
    }
    std::filesystem::remove_all(dir);
    return r;
  }();
  return run;
}

const ds::SetValidity& entry(const std::vector<ds::SetValidity>& v, const std::string& name) {
  for (const ds::SetValidity& e : v)
    if (e.name == name) return e;
  throw std::runtime_error("no validity entry " + name);
}
}  // namespace

TEST(Validity, PaperSceneAxisLineReportsAtLeastTheBottomPlanesFiniteDepthError) {
  const PaperRun& r = paper_run();
  ASSERT_GT(r.heaviest.size(), 20u);  // a real frame: the stream has landed
  const std::vector<ds::SetValidity>& v = r.summary.validity;
  ASSERT_EQ(v.size(), 4u);  // top, bottom, axis, the volume metric
  const ds::SetValidity &top = entry(v, "top"), &bottom = entry(v, "bottom"), &axis = entry(v, "axis");
  EXPECT_EQ(bottom.finite_depth, ds::FiniteDepth::Estimated);
  // The bottom plane lies on the block's base: the half-space is ~20-30 % off there.
  EXPECT_GT(bottom.halfspace_error, 0.15);
  EXPECT_LT(bottom.halfspace_error, 0.4);
  // The axis line runs from 0.01 m down to the base: it reports the base's error (it read 0.5 %
  // at its shallowest depth before), found at its deepest point.
  EXPECT_DOUBLE_EQ(axis.depth, 0.01);
  EXPECT_DOUBLE_EQ(axis.depth_max, 0.5);
  EXPECT_GE(axis.halfspace_error, bottom.halfspace_error);
  EXPECT_DOUBLE_EQ(axis.halfspace_depth, 0.5);
  EXPECT_GT(axis.halfspace_error, 20 * top.halfspace_error);
  // ... and its point-kernel error at its shallowest point, above the top plane's.
  const double nu = r.scene.substrate.poisson, a = r.summary.max_contact_radius;
  EXPECT_DOUBLE_EQ(axis.point_kernel_error, ds::point_kernel_error(0.01, a, nu));
  EXPECT_DOUBLE_EQ(axis.point_kernel_depth, 0.01);
  EXPECT_GT(axis.point_kernel_error, top.point_kernel_error);
  // Stored on the set as printed.
  EXPECT_EQ(r.axis_halfspace_error, axis.halfspace_error);
  EXPECT_EQ(r.axis_finite_depth, "estimated");
  // Recomputed from the frame stored in run.h5: the same number.
  // (the paper's normal load components).
  EXPECT_EQ(axis.halfspace_error, ds::halfspace_error(ds::normal_part(r.heaviest), 0.5, 0.5, nu, std::nullopt));
}

TEST(Validity, VolumeMetricGetsItsOwnEntryTheWorstOverItsDepths) {
  const PaperRun& r = paper_run();
  const ds::SetValidity& vol = entry(r.summary.validity, ds::kVolumeValidityName);
  EXPECT_TRUE(vol.volume);
  EXPECT_DOUBLE_EQ(vol.depth, r.scene.output.volume.depth_min);
  EXPECT_DOUBLE_EQ(vol.depth_max, r.scene.output.volume.depth_max);
  // The worst over a finer sweep of the box's depth range (0.05-0.5 m), within 1e-9 (the errors
  // are monotonic in depth on this block, the sampled ends hold the extremes).
  const double nu = r.scene.substrate.poisson, a = r.summary.max_contact_radius, h = r.scene.substrate.thickness;
  double worst_depth = 0.0, worst_point = 0.0;
  for (int k = 0; k <= 9; ++k) {
    const double z = vol.depth + (vol.depth_max - vol.depth) * k / 9.0;
    worst_depth = std::max(worst_depth, ds::halfspace_error(ds::normal_part(r.heaviest), z, h, nu, std::nullopt));
    worst_point = std::max(worst_point, ds::point_kernel_error(z, a, nu));
  }
  EXPECT_NEAR(vol.halfspace_error, worst_depth, 1e-9);
  EXPECT_NEAR(vol.point_kernel_error, worst_point, 1e-9);
  EXPECT_GT(vol.halfspace_error, 0.15);  // the box reaches the base
  // Stored on /timeseries/volume_metric as printed.
  EXPECT_EQ(r.volume_halfspace_error, vol.halfspace_error);
  EXPECT_EQ(r.volume_point_kernel_error, vol.point_kernel_error);
  EXPECT_EQ(r.volume_finite_depth, "estimated");
}

TEST(Validity, LayerModelReportsItsFiniteDepthAsModelled) {
  const PaperRun& r = paper_run();
  ds::Scene layer = r.scene;
  layer.substrate.model = "layer";
  const ds::SubstrateOptions options = ds::substrate_options_of(layer);
  ASSERT_EQ(ds::substrate_kind(options.stack), ds::SubstrateKind::Layer);
  const std::vector<ds::EvaluationSet> sets = ds::build_evaluation_sets(layer.output);
  const ds::BoxZone box = ds::volume_zone(layer.output.volume);
  const double a = r.summary.max_contact_radius;
  const std::vector<ds::SetValidity> v = ds::assess_sets(sets, box, options, 0.5, a, r.heaviest);
  ASSERT_EQ(v.size(), 4u);
  for (const ds::SetValidity& e : v) {
    EXPECT_EQ(e.finite_depth, ds::FiniteDepth::Modelled) << e.name;
    EXPECT_EQ(e.halfspace_error, 0.0) << e.name;
    // What is left: the point kernel's near field, as on the half-space.
    EXPECT_EQ(e.point_kernel_error, entry(r.summary.validity, e.name).point_kernel_error) << e.name;
  }
  EXPECT_GT(entry(v, "top").point_kernel_error, 0.05);
  EXPECT_NE(ds::describe_finite_depth(options.stack, 0.5).find("modelled"), std::string::npos);
  // A stack on a rigid base models it too.
  ds::SubstrateOptions stack = options;
  stack.stack.layers.insert(stack.stack.layers.begin(), {0.02, 7e11, 0.25, ds::LayerInterface::Bonded});
  stack.stack.layers.back().thickness = 0.48;
  for (const ds::SetValidity& e : ds::assess_sets(sets, box, stack, 0.5, a, r.heaviest))
    EXPECT_EQ(e.finite_depth, ds::FiniteDepth::Modelled) << e.name;
}

TEST(Validity, StackOverAHalfSpaceIsMeasuredAgainstItsBaseCutAtTheThickness) {
  const PaperRun& r = paper_run();
  const double nu = r.scene.substrate.poisson, h = 0.5;
  const ds::ContactLoads loads = ds::normal_part(r.heaviest);
  // A "stack" of the base's own material over the same half-space is the half-space: the stack
  // path (SubstrateModel, point-load tables against the cut block) gives the half-space's
  // estimate (layer correction planes by FFT), up to the two methods' resolution.
  ds::SubstrateOptions same = ds::SubstrateOptions::half_space(nu, 7e10);
  same.normal_only = true;
  same.stack.layers.push_back({0.1, 7e10, nu, ds::LayerInterface::Bonded});
  const std::vector<double> depths{0.05, 0.25, 0.5, 0.6};
  const std::vector<ds::DepthError> e = ds::stack_finite_depth_errors(same, loads, depths, h, 0.01, 0.25 * h);
  ASSERT_EQ(e.size(), 4u);
  for (std::size_t k = 0; k < 3; ++k) {
    EXPECT_EQ(e[k].depth, depths[k]);  // correction length 0.15 m and more: no bound needed
    const double want = ds::halfspace_error(loads, depths[k], h, nu, std::nullopt);
    EXPECT_NEAR(e[k].error, want, 0.002 + 0.1 * want) << depths[k];
  }
  EXPECT_EQ(e[3].error, 1.0);  // below the block
  // A stiff film (20 mm, 10x the base's modulus) through assess_sets: the base still has no
  // bottom in the model, so every entry is estimated, the error grows with depth to the order of
  // the half-space's at the block's base, the axis line reports the bottom plane's, and the top
  // plane (0.05 m, just under the film: correction length < H / 4) is bounded from H / 4.
  ds::SubstrateOptions film = ds::SubstrateOptions::half_space(nu, 7e9);
  film.normal_only = true;
  film.stack.layers.push_back({0.02, 7e10, nu, ds::LayerInterface::Bonded});
  const std::vector<ds::EvaluationSet> sets = ds::build_evaluation_sets(r.scene.output);
  const auto t0 = std::chrono::steady_clock::now();
  const std::vector<ds::SetValidity> v =
      ds::assess_sets(sets, ds::volume_zone(r.scene.output.volume), film, h, r.summary.max_contact_radius, r.heaviest);
  std::printf("assess_sets, film over a half-space, %zu loads: %.2f s\n", loads.size(),
              std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  const ds::SetValidity &top = entry(v, "top"), &bottom = entry(v, "bottom"), &axis = entry(v, "axis");
  for (const ds::SetValidity& x : v) EXPECT_EQ(x.finite_depth, ds::FiniteDepth::Estimated) << x.name;
  EXPECT_GT(bottom.halfspace_error, 0.1);
  EXPECT_LT(bottom.halfspace_error, 0.5);
  EXPECT_EQ(bottom.halfspace_depth, 0.5);
  EXPECT_GE(axis.halfspace_error, bottom.halfspace_error);
  EXPECT_EQ(axis.halfspace_depth, 0.5);
  EXPECT_EQ(top.halfspace_depth, 0.125);
  EXPECT_GT(top.halfspace_error, 0.0);
  EXPECT_LT(top.halfspace_error, 0.5 * bottom.halfspace_error);
  EXPECT_GE(entry(v, ds::kVolumeValidityName).halfspace_error, bottom.halfspace_error);
  // The point kernel's near field is the film's (its Poisson ratio), as on a half-space of it.
  EXPECT_DOUBLE_EQ(top.point_kernel_error, ds::point_kernel_error(0.05, r.summary.max_contact_radius, nu));
  EXPECT_NE(ds::describe_finite_depth(film.stack, h).find("estimated"), std::string::npos);
}

TEST(Validity, StackFiniteDepthErrorGrowsWithDepthThroughAFilm) {
  // The premise of the bound above, checked without it (compact loads keep the tables cheap):
  // in the film, just under it and deeper, the error grows with depth.
  ds::ContactLoads loads(3);
  loads[0].position = ds::Vec2(0.0, 0.0), loads[0].force = ds::Vec3(0, 0, 10.0);
  loads[1].position = ds::Vec2(0.1, 0.05), loads[1].force = ds::Vec3(0, 0, 5.0);
  loads[2].position = ds::Vec2(-0.08, 0.1), loads[2].force = ds::Vec3(0, 0, 8.0);
  for (double ratio : {10.0, 0.1}) {  // a stiff film and a compliant one
    ds::SubstrateOptions film = ds::SubstrateOptions::half_space(0.3, 7e9);
    film.stack.layers.push_back({0.02, 7e9 * ratio, 0.25, ds::LayerInterface::Bonded});
    const std::vector<double> depths{0.005, 0.04, 0.125, 0.3};
    const std::vector<ds::DepthError> e = ds::stack_finite_depth_errors(film, loads, depths, 0.3, 0.01, 0.0);
    for (std::size_t k = 0; k < depths.size(); ++k) EXPECT_EQ(e[k].depth, depths[k]);
    for (std::size_t k = 1; k < depths.size(); ++k) EXPECT_LT(e[k - 1].error, e[k].error) << ratio << " " << depths[k];
    EXPECT_GT(e.back().error, 0.1) << ratio;
  }
}
