// Every FEM answer with its discretisation error: a sequence of nested meshes, each refined once
// more near the loads and at the evaluation points (cell targets halved), solved until the estimated
// error is below a target or the next mesh would exceed a DoF budget (BlockElasticity::run,
// block_elasticity.h; its options are EstimateOptions in parameters.h). This header holds the
// queries, the results and the estimate itself, a pure function.
//
// The estimate is Richardson's, in the form of Roache's grid convergence index (GCI; Roache,
// "Quantification of uncertainty in computational fluid dynamics", Annu. Rev. Fluid Mech. 29 (1997)
// 123-160): for a quantity q on the last three meshes (refinement ratio 2),
//   p   = log2( max|q_{k-1} - q_{k-2}| / max|q_k - q_{k-1}| )   observed order, one per evaluated
//         set (max over its points and components, each scaled by the set's scale), clamped to
//         [0.5, 2]; with only two meshes, p = 1 is assumed (the uniform patch's pressure jump
//         limits every mesh-based method to about first order: verification/fem_convergence)
//   e_i = Fs * max(|q_k,i - q_{k-1},i|, |q_{k-1},i - q_{k-2},i| / 2^p) / (2^p - 1)
// with the safety factor Fs = 1.25 (three meshes) or 3 (two meshes), the error of the finest
// answer q_k at point i. The second term keeps a point where two meshes happen to agree from
// reporting zero. It is an estimate, not a proof: tests/fem/test_fem_estimate.cpp checks that it
// bounds the true error against closed forms and layer solutions.
#pragma once

#include "common/contact_load.h"
#include "parameters.h"
#include "substrate/stress_tensor.h"

#include <string>
#include <vector>

namespace depostress::fem {

// One evaluated set: the load case it belongs to, its points, and the scale [Pa] its errors are
// measured against (e.g. the peak pressure, or the set's peak |s'|).
struct EstimateQuery {
  std::size_t load_case = 0;
  std::vector<Vec3> points;
  double scale = 1.0;
  // Per-point cell target on the first mesh [m] (halved on every next one); empty: no point refinement.
  std::vector<double> point_targets;
  // false: estimated and reported, but the stopping test (target_error) ignores this set.
  bool drives_refinement = true;
};

struct MeshLevel {
  std::size_t n_dofs = 0, n_cells = 0;
  unsigned int cg_iterations = 0;  // largest over the load cases
  double setup_seconds = 0.0, solve_seconds = 0.0;
  double estimate = 0.0;           // max over queries of max_i e_i / scale (after this mesh; inf before 2)
};

struct EstimatedSet {
  std::vector<Stress> value, error;         // finest answer and its estimate, per point and component
  std::vector<double> dev_value, dev_error;  // |s'| and its estimate
  double order = 1.0;                        // p used
  bool order_observed = false;
  double max_relative_error = 0.0;           // max_i (max component e_i) / scale
};

struct EstimateResult {
  std::vector<EstimatedSet> sets;  // one per query
  std::vector<MeshLevel> levels;
  std::string stopped_by;          // "target error reached", "DoF cap", "level cap"
  double max_relative_error = 0.0;
  SolveInfo last_info;             // of the finest solved mesh (its applied force, ...)
};

// The GCI estimate for one set from its values on the last two or three meshes (pure function).
EstimatedSet richardson_estimate(const std::vector<std::vector<Stress>>& values_by_level, double scale);

}  // namespace depostress::fem
