// The contract between the DEM and both stress paths (analytic superposition, FEM reference):
// one particle-substrate contact of one frame, in the substrate frame of docs/MODEL.md section 9
// (x, y in the surface, depth = z_s - z >= 0 into the solid).
#pragma once

#include "common/types.h"

#include <cstdint>
#include <string>
#include <vector>

namespace depostress {

struct ContactLoad {
  std::int64_t particle_id = -1;
  Vec2 position{0.0, 0.0};        // [m] contact point (x_i, y_i) on the surface
  Vec3 force{0.0, 0.0, 0.0};      // [N] load ON the substrate: (Fx, Fy, Fz), Fz > 0 presses into it
  double contact_radius = 0.0;    // [m] a of the contact law (patch kernels)
};

using ContactLoads = std::vector<ContactLoad>;

// The one place the world frame meets the substrate frame (docs/MODEL.md section 9): the load ON
// the substrate from the wall force ON a particle (world axes, z up). The reaction is -f; depth
// runs along -z, so the normal component keeps its sign: Fz > 0 presses.
inline Vec3 substrate_load_from_wall_force(const Vec3& force_on_particle) {
  return {-force_on_particle.x(), -force_on_particle.y(), force_on_particle.z()};
}
// Back to the world frame for display (z up, the surface at z = 0): a pressing load points down.
inline Vec3 display_vector_of_load(const Vec3& substrate_load) {
  return {substrate_load.x(), substrate_load.y(), -substrate_load.z()};
}

// How a run turned its contact loads into stresses, stored with them in run.h5 (/load_model) so
// that a later reader (stress --from, the FEM comparison) knows what the stored maps contain.
struct LoadModel {
  std::string kernel = "point";      // point | patch
  std::string profile = "uniform";   // uniform | hertz (patch kernel)
  std::string components = "all";    // normal | all (tangential parts superposed or not)
  std::string substrate = "halfspace";  // halfspace | layer | layered
  double thickness = 0.0;            // [m] the layer's (layer), the layers' total (layered)
  std::string base = "bonded";       // bonded | smooth (layer); halfspace | bonded | smooth (layered)
  std::string stack;                 // layered: the stack in one line (LayerStack::describe); the
                                     // run's /scene holds its keys
};

}  // namespace depostress
