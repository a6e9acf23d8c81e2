// Stress of one frame on every evaluation set, plus the volume metric (24) and peak values.
#pragma once

#include "common/contact_load.h"
#include "pipeline/evaluation_sets.h"
#include "substrate/superposition.h"

#include <optional>
#include <vector>

namespace depostress {

struct SetStress {
  std::vector<Stress> tensor;
  DerivedFields derived;
  double peak_dev_norm = 0.0;  // [Pa]
};

struct FrameStress {
  std::vector<SetStress> sets;   // parallel to the evaluation sets
  double volume_metric = 0.0;    // [Pa] (24); 0 when no volume box is declared
};

FrameStress evaluate_frame_stress(const ContactLoads& loads, const std::vector<EvaluationSet>& sets,
                                  const std::optional<BoxZone>& volume, double nu);

}  // namespace depostress
