// `depostress-fem compare` as one class whose phases follow deal.II's step-40 (compare.h says what
// is compared and why): read the run, size the block, build the queries, solve, compare, output.
// Each phase is one method, called in that order by run(); each reads what the phases before it
// left in the members.
#pragma once

#include "block_elasticity.h"
#include "compare.h"
#include "estimate.h"
#include "substrate_file.h"

#include "io/run_reader.h"
#include "scene/scene.h"
#include "substrate/substrate_model.h"

#include <deal.II/base/conditional_ostream.h>

#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace depostress::fem {

class RunComparison {
 public:
  explicit RunComparison(const CompareOptions& options);
  ~RunComparison();
  void run();

 private:
  // The run: its scene, load model, frames, sets, loads, the model it used (a SubstrateModel) and
  // the FEM block's substrate (the run's own, or --substrate-file). Every input error is raised
  // here or in size_block, before the output folder is touched.
  void read_run();
  // The block around every point and every whole patch of the chosen frames, its material and
  // supports, the first mesh's cells; the output folder checked (no silent replacement).
  void size_block();
  // One query per (frame, set): the set's points inside the block, their cell targets and scale.
  void build_queries();
  // The first mesh fitted to the DoF budget, then the nested meshes and their estimate.
  void solve();
  // Per query: the run's model, the half-space patch and point superpositions and the stored maps
  // at the FEM's points, their metrics; written to compare.h5 and summary.csv and printed (rank 0).
  void compare_and_output();

  struct Query {
    std::size_t frame = 0, set = 0;   // indices into frames_, sets_
    std::vector<std::size_t> index;   // the query's points in the set
  };

  CompareOptions o_;
  bool root_;
  dealii::ConditionalOStream log_;

  std::unique_ptr<RunReader> run_;
  Scene scene_;
  LoadModel load_model_;
  bool stored_model_ = false;
  std::string fem_profile_name_;
  PatchProfile fem_profile_ = PatchProfile::Uniform;
  std::vector<int> frames_;
  std::vector<StoredSet> sets_;
  std::unique_ptr<SubstrateModel> run_model_;  // the model the run used, at any points
  double halfspace_nu_ = 0.3;                  // the half-space reference columns' (the surface material's)
  std::unique_ptr<SubstrateStack> stack_;      // the FEM block's substrate; null: the scene's homogeneous block
  bool stack_is_runs_ = false;                 // the block takes the run's own stack (not a --substrate-file)
  std::vector<ContactLoads> run_loads_;        // per frame, as stored (the run's model filters them itself)
  std::vector<ContactLoads> loads_;            // per frame, as the FEM and the patch columns take them
  ContactLoads mesh_loads_;                    // every frame's, for the mesh refinement
  double median_radius_ = 0.0;

  BlockParameters p_;
  std::unique_ptr<BlockElasticity> block_;
  std::vector<EstimateQuery> queries_;
  std::vector<Query> owners_;
  EstimateResult est_;
};

}  // namespace depostress::fem
