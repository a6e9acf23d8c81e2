// The stress of one frame on every evaluation set, and the volume metric (24): what the stress
// evaluator (pipeline/frame_stress.h) produces and the run file stores.
#pragma once

#include "substrate/stress_tensor.h"
#include "substrate/superposition.h"

#include <vector>

namespace depostress {

struct SetStress {
  std::vector<Stress> tensor;
  DerivedFields derived;
  double peak_dev_norm = 0.0;  // [Pa] over the nodes and, for planes, the points below the largest loads
};

struct FrameStress {
  std::vector<SetStress> sets;   // parallel to the evaluation sets
  double volume_metric = 0.0;    // [Pa] (24); 0 when no volume box is declared
};

}  // namespace depostress
