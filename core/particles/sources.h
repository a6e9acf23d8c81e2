// Particle sources (docs/MODEL.md section 10): Random Sequential Addition (RSA, Widom 1966) in a
// cylinder, and a continuous nozzle that emits during the run (beyond the paper).
#pragma once

#include "particles/particle_set.h"
#include "particles/random.h"
#include "scene/scene.h"

#include <string>

namespace depostress {

double sample_radius(const RadiusSpec& spec, Random& rng);

ParticleProperties properties_of(const SourceParams& s, int source_index, double radius);

// Places s.count non-overlapping spheres, centres uniform in the cylinder, each tested against
// every sphere already in `particles` (earlier sources included). Throws InputError naming
// `scene_file` and the source's count when the count does not fit in s.max_attempts tries.
void place_rsa_cylinder(const SourceParams& s, int source_index, Random& rng, ParticleSet& particles,
                        const std::string& scene_file);

// A nozzle that emits particles at a fixed rate on its exit disc, moving along a straight path.
// Each due emission is tried once; an emission whose spot is occupied is retried at the next
// call (the stream never overlaps what is already there).
class NozzleSource {
 public:
  NozzleSource(const SourceParams& s, int source_index, std::uint64_t seed);
  // Emits every particle due at times <= t. Returns how many were added.
  int emit_until(double t, ParticleSet& particles);
  int emitted() const { return emitted_; }
  // The random stream and the emission count (the rest comes from the scene), for checkpoints.
  void save_state(ArchiveWriter& a) const;
  void load_state(ArchiveReader& a);

 private:
  SourceParams s_;
  int index_;
  Random rng_;
  int emitted_ = 0;
  Vec3 e1_, e2_;  // basis of the exit disc
};

}  // namespace depostress
