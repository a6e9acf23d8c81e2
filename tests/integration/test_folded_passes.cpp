// The per-step passes folded into others (issue 23, target 1): the accepted state's scans taken in
// the integrator's last update pass (ForceEvaluator::measure) may not change what a run computes,
// through restarts, clips to frame limits, list rebuilds and emission.
#include "dynamics/simulation.h"
#include "scene/scene_parser.h"

#include <gtest/gtest.h>

#include <cstring>
#include <vector>

namespace ds = depostress;

namespace {

// A settling pile (friction: rotation on) under a nozzle that keeps emitting into it; a tight
// tolerance and a small iteration budget make steps restart.
const char* kPileUnderNozzle =
    "[[sources]]\ncount = 200\ncylinder_radius = 0.4\nz_min = 0.06\nz_max = 0.6\n"
    "[[sources]]\ntype = \"nozzle\"\nposition = [0.0, 0.0, 1.0]\nrate = 400.0\nspeed = 2.0\n"
    "[integrator]\ntol = 1e-5\nkd = 2\n";

// The same without friction anywhere: no moments.
const char* kFrictionless =
    "[[sources]]\ncount = 200\ncylinder_radius = 0.4\nz_min = 0.06\nz_max = 0.6\n"
    "[[sources]]\ntype = \"nozzle\"\nposition = [0.0, 0.0, 1.0]\nrate = 400.0\nspeed = 2.0\n"
    "[contact.friction]\nenabled = false\n[substrate]\nfriction = false\n"
    "[integrator]\ntol = 1e-5\nkd = 2\n";

bool same_bits(const std::vector<ds::Vec3>& a, const std::vector<ds::Vec3>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(ds::Vec3)) == 0;
}

struct Trace {
  std::vector<double> time, dt, kinetic_energy;
  std::vector<int> iterations, restarts;
  int clipped = 0, restarted = 0, measured = 0;
};

// `steps` steps with the limit moved on every 0.0013 s (not a multiple of the step: clips).
Trace run(ds::Simulation& sim, int steps) {
  Trace tr;
  double limit = 0.0013;
  for (int s = 0; s < steps; ++s) {
    if (sim.time() >= limit) limit += 0.0013;
    const double before = sim.dt();
    const ds::StepResult r = sim.advance(limit);
    const ds::StepRecord rec = sim.record(&r);
    tr.time.push_back(rec.time), tr.dt.push_back(rec.dt), tr.kinetic_energy.push_back(rec.kinetic_energy);
    tr.iterations.push_back(rec.iterations), tr.restarts.push_back(rec.restarts);
    tr.clipped += r.restarts == 0 && r.dt_used < before ? 1 : 0;
    tr.restarted += r.restarts > 0 ? 1 : 0;
    tr.measured += r.measured ? 1 : 0;
  }
  return tr;
}

void expect_same_run(const char* scene_text) {
  const ds::Scene scene = ds::parse_scene(scene_text, "folded.toml");
  ds::fold_state_passes() = false;
  ds::Simulation plain(scene, 5);
  const Trace a = run(plain, 1500);
  ds::fold_state_passes() = true;
  ds::Simulation folded(scene, 5);
  const Trace b = run(folded, 1500);

  // The run exercised what the folding has to survive...
  EXPECT_GT(b.restarted, 5);
  EXPECT_GT(b.clipped, 5);
  EXPECT_GT(folded.neighbor_builds(), 5);
  EXPECT_GT(folded.particles().size(), 200u);  // the nozzle emitted
  // ...and took the scans in the integrator's pass (not in the reference run).
  EXPECT_EQ(a.measured, 0);
  EXPECT_GT(b.measured, 1400);

  EXPECT_EQ(a.time, b.time);
  EXPECT_EQ(a.dt, b.dt);
  EXPECT_EQ(a.kinetic_energy, b.kinetic_energy);
  EXPECT_EQ(a.iterations, b.iterations);
  EXPECT_EQ(a.restarts, b.restarts);
  EXPECT_EQ(plain.evaluations(), folded.evaluations());
  EXPECT_EQ(plain.neighbor_builds(), folded.neighbor_builds());
  const ds::ParticleSet &p = plain.particles(), &q = folded.particles();
  EXPECT_TRUE(same_bits(p.position, q.position));
  EXPECT_TRUE(same_bits(p.velocity, q.velocity));
  EXPECT_TRUE(same_bits(p.angular_velocity, q.angular_velocity));
  EXPECT_TRUE(same_bits(plain.forces().force, folded.forces().force));
  EXPECT_TRUE(same_bits(plain.forces().moment, folded.forces().moment));
}

}  // namespace

TEST(FoldedPasses, SameBitsWithRotation) { expect_same_run(kPileUnderNozzle); }

TEST(FoldedPasses, SameBitsWithoutRotation) { expect_same_run(kFrictionless); }
