// The evaluation sets a scene declares (planes, lines, probe points, the volume box), as point
// lists in the substrate frame (x, y, depth). Only these are evaluated, and only at frames.
#pragma once

#include "scene/scene.h"
#include "substrate/evaluation_set.h"
#include "substrate/volume_metric.h"

#include <string>
#include <vector>

namespace depostress {

std::vector<EvaluationSet> build_evaluation_sets(const OutputParams& output);
BoxZone volume_zone(const VolumeBox& v);

}  // namespace depostress
