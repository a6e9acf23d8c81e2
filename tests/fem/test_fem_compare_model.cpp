// The FEM checks the run's own model (issue 22, section 3): `depostress-fem compare` against the
// substrate model the run used (its /load_model and /scene through core's SubstrateModel) and,
// for reference, the half-space. Runs depostress and depostress-fem as a user would (this binary
// does not initialize MPI). ctest: CompareModel.<case> (tests/CMakeLists.txt gives each its label).
//  * PaperFramesOnALayer: the paper scene's frames (0.4 s simulated) on substrate.model = "layer"
//    (a 0.5 m layer on a bonded rigid base) against the 0.5 m FEM block with a bonded (clamped)
//    base: at the base the layer model agrees with the FEM to the FEM's own estimate, where the
//    half-space is 18-26 % off. Label integration (about 30 s on the 2-core VM).
//  * FilmOnSubstrate: one uniform patch on a stiff film over a thicker substrate on a bonded rigid
//    base (a stack the FEM block represents exactly but for its finite width): the layered model's
//    axis stresses within 1 % of q of the FEM, the FEM's estimate printed beside them. Label study
//    (three meshes up to 446 457 DoFs: 2-7 min on the 2-core VM).
#include "../integration/command_runner.h"
#include "../temp_dir.h"
#include "common/types.h"
#include "io/hdf5_file.h"
#include "io/run_reader.h"
#include "io/run_writer.h"
#include "particles/particle_set.h"
#include "pipeline/frame_stress.h"
#include "scene/scene_parser.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace ds = depostress;
namespace fs = std::filesystem;

namespace {

// summary.csv of compare: one row per (frame, set), text cells kept as text.
struct Rows {
  std::vector<std::map<std::string, std::string>> rows;
  double num(std::size_t r, const std::string& c) const { return std::stod(rows.at(r).at(c)); }
};

Rows read_summary(const fs::path& path) {
  std::ifstream in(path);
  std::string line, cell;
  std::getline(in, line);
  std::vector<std::string> names;
  std::stringstream hs(line);
  while (std::getline(hs, cell, ',')) names.push_back(cell);
  Rows t;
  while (std::getline(in, line)) {
    std::stringstream ss(line);
    std::map<std::string, std::string> row;
    for (std::size_t c = 0; c < names.size() && std::getline(ss, cell, ','); ++c) row[names[c]] = cell;
    t.rows.push_back(row);
  }
  return t;
}

// `depostress-fem compare RUN_H5 ARGS -o OUT`: its exit status, its output in *log.
int compare(const fs::path& run_h5, const std::string& args, const fs::path& out, std::string* log) {
  return ds::testing::run_command(std::string(DEPOSTRESS_FEM_EXE) + " compare " + run_h5.string() + " " + args + " -o " + out.string(), log);
}

}  // namespace

TEST(CompareModel, PaperFramesOnALayerAgreeWithTheFemToItsEstimateWhereTheHalfSpaceIsOff) {
  const depostress::testing::ScratchFolder s("depostress_cmp_model_paper");
  const std::string scene = std::string(DEPOSTRESS_SOURCE_DIR) + "/paper_figures/scenes/zohdi2016.toml";
  // The paper scene for 0.4 s on its own block as a layer model. Sets: `bottom` at the base over the
  // stream's footprint (+-0.6 m, 25 x 25), `wide` 2 x 2 points at the base +-1.5 m (they make the
  // FEM block 3 m wide: the layer model is laterally infinite, the block's sides are free), the
  // axis from 0.25 m; no volume metric.
  std::string sets;
  for (const auto& [k, v] : std::vector<std::pair<std::string, std::string>>{
           {"planes[0].name", "wide"}, {"planes[0].depth", "0.5"}, {"planes[0].x_min", "-1.5"}, {"planes[0].x_max", "1.5"},
           {"planes[0].y_min", "-1.5"}, {"planes[0].y_max", "1.5"}, {"planes[0].nx", "2"}, {"planes[0].ny", "2"},
           {"planes[1].x_min", "-0.6"}, {"planes[1].x_max", "0.6"}, {"planes[1].y_min", "-0.6"}, {"planes[1].y_max", "0.6"},
           {"planes[1].nx", "25"}, {"planes[1].ny", "25"}, {"lines[0].start", "[0.0,0.0,0.25]"}, {"lines[0].n", "6"}})
    sets += " --set output." + k + "=" + v;
  const fs::path run = s.path() / "run";
  std::string run_log;
  ASSERT_EQ(ds::testing::run_command(std::string(DEPOSTRESS_EXE) + " run " + scene + " -o " + run.string() +
                                         " --quiet --set simulation.duration=0.4 --set substrate.model=layer --set output.particles=false"
                                         " --set output.volume.enabled=false" + sets,
                                     &run_log),
            0)
      << run_log;
  const std::vector<int> frames = ds::RunReader((run / "run.h5").string()).frames();
  ASSERT_GE(frames.size(), 3u);
  const int mid = frames[frames.size() / 2], last = frames.back();
  // Cells of H/4 near the loads on the first mesh: the base sees each load's resultant (as
  // verification/validity's study_paper_frames `base` meshes).
  const fs::path cmp = s.path() / "cmp";
  std::string log;
  const int status = compare(run / "run.h5", "--frames " + std::to_string(mid) + " " + std::to_string(last) +
                                                 " --cell-size 0.125 --max-dofs 300000",
                             cmp, &log);
  ASSERT_EQ(status, 0) << log;
  std::cout << log;
  EXPECT_NE(log.find("run's model: layer (layer)"), std::string::npos) << log;
  EXPECT_NE(log.find("the run's own"), std::string::npos) << log;  // the block is the run's stack
  const Rows t = read_summary(cmp / "summary.csv");
  int bottoms = 0;
  for (std::size_t r = 0; r < t.rows.size(); ++r) {
    if (t.rows[r].at("set") != "bottom") continue;
    ++bottoms;
    const double fem = t.num(r, "peak_fem"), model = t.num(r, "peak_model"), patch = t.num(r, "peak_patch");
    const double fe = t.num(r, "fe_error"), off_model = t.num(r, "model_vs_fem_peak");
    const double hs_off = patch / fem - 1.0;
    std::printf("frame %s bottom: peak |s'| FEM %.4e, layer model %.4e, half-space %.4e: half-space %+.1f %% off, layer "
                "model %.2f %% of the FEM peak off at worst (FE estimate %.2f %%), %s of %s points beyond the estimate\n",
                t.rows[r].at("frame").c_str(), fem, model, patch, 100 * hs_off, 100 * off_model, 100 * fe,
                t.rows[r].at("n_model_beyond_estimate").c_str(), t.rows[r].at("n_points").c_str());
    // The half-space is 18-26 % off at the base of this block (issue 22; verification/validity's
    // paper frames on a clamped base): that band, widened by 4 points.
    EXPECT_GT(hs_off, 0.14) << r;
    EXPECT_LT(hs_off, 0.30) << r;
    // The layer model comes down to the FEM's own error estimate: everywhere on the base plane,
    // and at the peak.
    EXPECT_LE(off_model, fe) << r;
    EXPECT_LE(std::abs(model - fem), t.num(r, "peak_fem") * fe) << r;
    // ... and that estimate is well below the half-space's error: the check can tell them apart.
    EXPECT_LT(fe, hs_off / 3) << r;
    // Measured (frames 10 and 20, 111 876 DoFs, two meshes): the layer model 0.87 % and 0.36 % of
    // the FEM peak off at worst, FE estimate 6.2 % and 3.2 %, the half-space +22.5 % and +23.6 %.
  }
  EXPECT_EQ(bottoms, 2);
}

TEST(CompareModel, FilmOnSubstrateSinglePatchAxisStressesWithinOnePercentOfTheFem) {
  const depostress::testing::ScratchFolder s("depostress_cmp_model_film");
  // A 20 mm film ten times stiffer than the 100 mm substrate under it, on a bonded rigid base.
  const std::string scene_text = R"([[sources]]
count = 1
[substrate]
model = "layered"
base = "bonded"
[[substrate.layers]]
thickness = 0.02
youngs = 200e9
poisson = 0.25
[[substrate.layers]]
thickness = 0.1
youngs = 20e9
poisson = 0.3
[output]
kernel = "patch"
load_components = "normal"
)";
  const ds::Scene scene = ds::parse_scene(scene_text, "film.toml");
  const double a = 0.01, force = 100.0, q = force / (M_PI * a * a);
  // The axis, off the interface (sigma_rr jumps there), down to the base; two probes make the
  // block 1 m wide (8 depths: the free sides' effect on the axis is below the estimate).
  ds::EvaluationSet axis{"axis", ds::SetKind::Probes, {}, 0, 1, 0.0};
  for (double z : {0.005, 0.01, 0.015, 0.025, 0.04, 0.06, 0.09, 0.12}) axis.points.emplace_back(0.0, 0.0, z);
  axis.nx = static_cast<int>(axis.points.size());
  ds::EvaluationSet wide{"wide", ds::SetKind::Probes, {ds::Vec3(-0.5, -0.5, 0.06), ds::Vec3(0.5, 0.5, 0.06)}, 2, 1, 0.0};
  ds::ContactLoads loads(1);
  loads[0].force = ds::Vec3(0.0, 0.0, force), loads[0].contact_radius = a;
  {
    ds::RunWriter w((s.path() / "run.h5").string(), scene.resolved_toml, "film.toml", {axis, wide}, false);
    w.write_load_model(ds::load_model_of(scene.output, scene.substrate));
    const ds::FrameStress fs_ = ds::evaluator_for(scene, {axis, wide})->evaluate(loads);
    w.write_frame(0, 0, 0.0, ds::ParticleSet{}, loads, &fs_);
  }
  const fs::path cmp = s.path() / "cmp";
  std::string log;
  const int status = compare(s.path() / "run.h5", "--cell-size 0.005 --target-error 0.005 --max-dofs 450000", cmp, &log);
  ASSERT_EQ(status, 0) << log;
  std::cout << log;
  EXPECT_NE(log.find("run's model: layered (layered)"), std::string::npos) << log;
  ds::h5::Handle f = ds::h5::open_file((cmp / "compare.h5").string());
  const auto fem = ds::h5::read_doubles(f.id(), "frames/000000/axis/fem_tensor");
  const auto err = ds::h5::read_doubles(f.id(), "frames/000000/axis/fem_error_tensor");
  const auto model = ds::h5::read_doubles(f.id(), "frames/000000/axis/model_tensor");
  const auto stored = ds::h5::read_doubles(f.id(), "frames/000000/axis/analytic_tensor");
  const auto patch = ds::h5::read_doubles(f.id(), "frames/000000/axis/patch_tensor");
  ASSERT_EQ(fem.size(), 6 * axis.points.size());
  ASSERT_EQ(model.size(), fem.size());
  double worst = 0.0, worst_estimate = 0.0, halfspace_worst = 0.0;
  for (std::size_t i = 0; i < axis.points.size(); ++i) {
    const double z = axis.points[i].z();
    const double d_rr = std::abs(fem[6 * i] - model[6 * i]) / q, d_zz = std::abs(fem[6 * i + 2] - model[6 * i + 2]) / q;
    const double e_rr = err[6 * i] / q, e_zz = err[6 * i + 2] / q;
    std::printf("z = %5.3f m: szz/q FEM %+.4f +- %.4f, layered %+.4f, half-space %+.4f; srr/q FEM %+.4f +- %.4f, layered "
                "%+.4f, half-space %+.4f\n",
                z, fem[6 * i + 2] / q, e_zz, model[6 * i + 2] / q, patch[6 * i + 2] / q, fem[6 * i] / q, e_rr,
                model[6 * i] / q, patch[6 * i] / q);
    EXPECT_LE(d_zz, 0.01) << "szz at z = " << z;
    EXPECT_LE(d_rr, 0.01) << "srr at z = " << z;
    worst = std::max({worst, d_zz, d_rr}), worst_estimate = std::max({worst_estimate, e_zz, e_rr});
    // The model column is the run's model at the FEM's points by its reference method
    // (SubstrateModel::at_points: each patch's Hankel quadrature); the stored map took the run's
    // method for probes (the stack's table averaged over each patch: within 1e-5 q of the
    // quadrature, asserted in test_stack_fft_plane). Measured here: 4.7e-8 q apart.
    for (int c = 0; c < 6; ++c) EXPECT_NEAR(model[6 * i + c], stored[6 * i + c], 1e-5 * q) << i << "," << c;
    halfspace_worst = std::max(halfspace_worst, std::abs(patch[6 * i + 2] - fem[6 * i + 2]) / q);
  }
  std::printf("layered model vs FEM on the axis: max %.4f of q; FE estimate max %.4f of q; half-space szz up to %.3f of q off\n",
              worst, worst_estimate, halfspace_worst);
  // The FEM resolves the axis to 1 % of q itself (three meshes, observed order), so the 1 % says
  // something. Measured: 0.45 % of q at worst (srr at z = 15 mm, in the film above the
  // interface), estimate 0.82 % of q there, 446 457 DoFs; the half-space is 17 % of q off.
  EXPECT_LT(worst_estimate, 0.01);
  // The half-space misses the stiff film: far beyond 1 % of q below it.
  EXPECT_GT(halfspace_worst, 0.05);
}
