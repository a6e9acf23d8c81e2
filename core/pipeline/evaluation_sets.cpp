#include "pipeline/evaluation_sets.h"

namespace depostress {

std::vector<EvaluationSet> build_evaluation_sets(const OutputParams& o) {
  std::vector<EvaluationSet> sets;
  for (const PlaneSet& p : o.planes) {
    EvaluationSet s{p.name, SetKind::Plane, {}, p.nx, p.ny, p.depth};
    // Node-centred grid including the edges (a single node sits at the centre).
    for (int j = 0; j < p.ny; ++j)
      for (int i = 0; i < p.nx; ++i) {
        const double x = p.nx == 1 ? 0.5 * (p.x_min + p.x_max) : p.x_min + (p.x_max - p.x_min) * i / (p.nx - 1);
        const double y = p.ny == 1 ? 0.5 * (p.y_min + p.y_max) : p.y_min + (p.y_max - p.y_min) * j / (p.ny - 1);
        s.points.emplace_back(x, y, p.depth);
      }
    sets.push_back(std::move(s));
  }
  for (const LineSet& l : o.lines) {
    EvaluationSet s{l.name, SetKind::Line, {}, l.n, 1, 0.0};
    for (int i = 0; i < l.n; ++i) s.points.push_back(l.start + (l.end - l.start) * (double(i) / (l.n - 1)));
    sets.push_back(std::move(s));
  }
  for (const ProbeSet& p : o.probes) sets.push_back({p.name, SetKind::Probes, p.points, static_cast<int>(p.points.size()), 1, 0.0});
  return sets;
}

BoxZone volume_zone(const VolumeBox& v) {
  return {v.x_min, v.x_max, v.y_min, v.y_max, v.depth_min, v.depth_max, v.nx, v.ny, v.nz};
}

}  // namespace depostress
