// The evaluation sets a scene declares (planes, lines, probe points, the volume box), as point
// lists in the substrate frame (x, y, depth). Only these are evaluated, and only at frames.
#pragma once

#include "scene/scene.h"
#include "substrate/volume_metric.h"

#include <string>
#include <vector>

namespace depostress {

enum class SetKind { Plane, Line, Probes };

struct EvaluationSet {
  std::string name;
  SetKind kind = SetKind::Probes;
  std::vector<Vec3> points;  // (x, y, depth) [m]
  int nx = 0, ny = 0;        // plane shape, x fastest
  double depth = 0.0;        // plane depth [m]
};

std::vector<EvaluationSet> build_evaluation_sets(const OutputParams& output);
BoxZone volume_zone(const VolumeBox& v);
const char* kind_name(SetKind k);

}  // namespace depostress
