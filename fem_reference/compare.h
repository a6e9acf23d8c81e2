// `depostress-fem compare`: the FEM block loaded, frame by frame, with the contact loads stored in a
// run.h5, against the model the run used and, for reference, against half-space superpositions on
// every evaluation set. The block is the run's own substrate (its /scene: a half-space run's block
// of `thickness`, a layer or layered run's stack) unless --substrate-file gives another. Numbers
// per frame and set (compare like with like):
//   (i)   fe_error: the FEM's own discretisation estimate (estimate.h), relative to the set's peak
//         FEM |s'|;
//   (m)   model_vs_fem: the run's model (its /load_model and /scene, evaluated through core's
//         SubstrateModel at the FEM's points: the same as `depostress stress --from`) vs FEM, at
//         every point; n_model_beyond_estimate counts the points where the difference exceeds the
//         FEM's own estimate there;
//   (ii)  finite_depth: the half-space superposition with the SAME patches as the FEM (patch
//         kernel, the run's profile and contact radii, the surface material's nu) vs FEM: what the
//         half-space misses of this substrate (finite depth, supports, sides, layers); points whose
//         FE estimate exceeds a third of this difference are `unresolved` and left out of it;
//   (iii) near_field: point kernel vs patch kernel (both half-space): the error of point loads.
// The run's load model (kernel, profile, components) is read from /load_model, or, in files
// written before it existed, from the scene (output.kernel, output.patch_profile; components all).
// The comparison is the class RunComparison (run_comparison.h), in phases.
#pragma once

#include "block_elasticity.h"

#include <string>
#include <vector>

namespace depostress::fem {

struct CompareOptions {
  std::string run_path, output_dir;
  std::vector<int> frames;          // empty: the last frame
  double depth = 0.0;               // [m] block depth (0: the stack file's substrate.thickness, else the scene's)
  unsigned int base_cells = 0;      // 0: cells of about half the depth
  double cell_size = 0.0;           // [m] cells near the loads on the first mesh (0: 4 x median contact radius)
  unsigned int refinements = 30;    // most geometric cycles toward the loads on the first mesh
  BottomSupport bottom = BottomSupport::Clamped;
  std::string profile;              // uniform | hertz; empty: the run's
  unsigned int degree = 2;
  std::string mesh_file;            // gmsh block instead of the generated one
  unsigned int kelly_cycles = 0;
  double kelly_fraction = 0.3;
  bool write_vtu = false;           // OUTPUT_DIR/fem_FFFF.pvtu per frame (finest mesh)
  double target_error = 0.02;       // of each set's peak FEM |s'|
  std::size_t max_dofs = 600000;
  unsigned int min_levels = 2;
  bool overwrite = false;           // replace an earlier comparison's results in output_dir
  // Another substrate for the FEM block than the run's (substrate_file.h): its layers over the base
  // material (half-space base: the block of `depth`) or reaching a rigid base. The model column stays
  // the run's model, the patch and point columns the half-space's.
  std::string substrate_file;
  bool bottom_given = false;        // --bottom on the command line (must agree with a rigid base)
};

// Per-point metrics of one set (pure; tests/fem/test_fem_layer.cpp).
struct SetMetrics {
  std::vector<double> rel_finite_depth, rel_near_field;  // per point (NaN where unresolved, for (ii))
  std::vector<int> unresolved;                          // 1 where fe_error_i > |fem_i - patch_i| / 3
  double peak_fem = 0, peak_patch = 0, peak_point = 0;
  double fe_error = 0;                                  // max_i dev_error_i / peak_fem
  double finite_depth_max = 0, finite_depth_mean = 0;   // over resolved points
  double near_field_max = 0, near_field_mean = 0;       // over all points
  int n_unresolved = 0;
};
// |s'| of FEM (with its estimate), of the patch and of the point superposition at the same points.
// Relative differences are |x - patch| / max(patch, 1 % of the set's patch peak).
SetMetrics compare_metrics(const std::vector<double>& fem_dev, const std::vector<double>& fem_dev_error,
                           const std::vector<double>& patch_dev, const std::vector<double>& point_dev);

// The run's model against the FEM at every point of one set (pure): |fem - model| relative to
// max(model, 1 % of the set's model peak), its largest difference relative to the FEM's peak, and
// where the difference exceeds the FEM's own estimate (the model is then off by more than the FEM
// can tell).
struct ModelMetrics {
  std::vector<double> rel_model;  // per point
  std::vector<int> beyond;        // 1 where |fem_i - model_i| > fem_error_i
  double peak_model = 0;
  double max = 0, mean = 0;       // of rel_model
  double peak_relative = 0;       // max_i |fem_i - model_i| / peak_fem
  int n_beyond = 0;
};
ModelMetrics model_metrics(const std::vector<double>& fem_dev, const std::vector<double>& fem_dev_error,
                           const std::vector<double>& model_dev);

// RunComparison(options).run(): writes OUTPUT_DIR/compare.h5 and OUTPUT_DIR/summary.csv and
// prints the summary table. Collective under MPI: every rank builds and solves its part of the
// block; rank 0 writes and prints.
void compare_run(const CompareOptions& options);

}  // namespace depostress::fem
