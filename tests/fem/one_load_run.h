// A synthetic run.h5 for the FEM comparison tests: one 10 N normal load of contact radius
// a = 1 cm at the origin, a 5 x 5 plane "mid" 5a deep (2 cm spacing) and two probes "frame" that
// make the FEM block 0.4 m wide (a narrow column would carry the load differently), its frame 0
// stored with the half-space point-kernel stresses (nu = 0.3) of a scene with
// substrate.thickness = 0.4 m and no /load_model (the scene says the point kernel).
#pragma once

#include "io/run_writer.h"
#include "particles/particle_set.h"
#include "scene/scene_parser.h"
#include "substrate/stress_tensor.h"
#include "substrate/superposition.h"

#include <filesystem>
#include <string>

namespace depostress::testing {

inline void write_one_load_run(const std::filesystem::path& h5) {
  const std::string scene_text = "[[sources]]\ncount = 1\n[substrate]\nthickness = 0.4\npoisson = 0.3\n";
  const Scene scene = parse_scene(scene_text, "cmp.toml");
  EvaluationSet plane{"mid", SetKind::Plane, {}, 5, 5, 0.05};
  for (int j = 0; j < 5; ++j)
    for (int i = 0; i < 5; ++i) plane.points.emplace_back(-0.04 + 0.02 * i, -0.04 + 0.02 * j, 0.05);
  EvaluationSet wide{"frame", SetKind::Probes, {Vec3(-0.2, -0.2, 0.1), Vec3(0.2, 0.2, 0.1)}, 2, 1, 0.0};
  ContactLoads loads(1);
  loads[0].force = Vec3(0.0, 0.0, 10.0), loads[0].contact_radius = 0.01;
  RunWriter w(h5.string(), scene.resolved_toml, "cmp.toml", {plane, wide}, false);
  FrameStress frame;
  for (const EvaluationSet* set : {&plane, &wide}) {
    SetStress s;
    s.tensor = superpose_point_loads(loads, set->points, 0.3);
    s.derived = derive_fields(s.tensor);
    frame.sets.push_back(s);
  }
  w.write_frame(0, 0, 0.0, ParticleSet{}, loads, &frame);
}

}  // namespace depostress::testing
