#include "pipeline/frame_stress.h"

#include "substrate/volume_metric.h"

#include <algorithm>

namespace depostress {

FrameStress evaluate_frame_stress(const ContactLoads& loads, const std::vector<EvaluationSet>& sets,
                                  const std::optional<BoxZone>& volume, double nu) {
  FrameStress fs;
  fs.sets.reserve(sets.size());
  for (const EvaluationSet& set : sets) {
    SetStress s;
    s.tensor = superpose_point_loads(loads, set.points, nu);
    s.derived = derive_fields(s.tensor);
    for (double v : s.derived.dev_norm) s.peak_dev_norm = std::max(s.peak_dev_norm, v);
    fs.sets.push_back(std::move(s));
  }
  if (volume) fs.volume_metric = volume_metric(loads, *volume, nu);
  return fs;
}

}  // namespace depostress
