// A set of points where the substrate's stress is evaluated (a plane, a line or probe points), in
// the substrate frame (x, y, depth). The scene declares them (pipeline/evaluation_sets.h builds
// them); the stress path, the run file and the FEM reference all speak of them.
#pragma once

#include "common/types.h"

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

inline const char* kind_name(SetKind k) {
  switch (k) {
    case SetKind::Plane: return "plane";
    case SetKind::Line: return "line";
    case SetKind::Probes: return "probes";
  }
  return "?";
}

}  // namespace depostress
