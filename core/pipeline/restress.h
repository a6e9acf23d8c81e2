// `depostress stress --from RUN.h5`: the stress sets of a finished run evaluated again from its
// stored contact loads (no DEM), e.g. with another kernel, profile, load components or substrate
// model, into a file of run.h5's layout (frames with contact loads and stresses, the frame series).
#pragma once

#include "io/run_reader.h"
#include "scene/scene.h"
#include "substrate/evaluation_set.h"

#include <string>
#include <vector>

namespace depostress {

struct RestressSummary {
  std::size_t frames = 0;
  LoadModel model;  // how the new maps were computed
};

// Every input has been checked before: `out_path` is created here. `sets`: the run's sets to
// evaluate (a subset of the scene's, in its order).
RestressSummary restress_run(const RunReader& run, const Scene& scene, const std::vector<EvaluationSet>& sets,
                             const std::string& out_path);

}  // namespace depostress
