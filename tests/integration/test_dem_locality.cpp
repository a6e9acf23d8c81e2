// The DEM's memory-locality work (issue 23): the fused contact sweep (ForceModel::
// add_contact_loads_then) may not change what a run computes.
#include "common/archive.h"
#include "common/parallel.h"
#include "dynamics/simulation.h"
#include "scene/scene_parser.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>

namespace ds = depostress;

namespace {

// A pile with every pair law the paper scene has (friction, bonding, damping, thermal softening).
const char* kPile =
    "[[sources]]\ncount = 300\ncylinder_radius = 0.3\nz_min = 0.1\nz_max = 1.5\n"
    "[contact.thermal]\nenabled = true\n[contact.bonding]\nenabled = true\n";

void run_until(ds::Simulation& sim, double t) {
  while (sim.time() < t) sim.advance(t);
}

}  // namespace

// The sweep hands each block to `after` once its loads are complete: the loads it sees there
// are bit for bit those of the whole evaluation followed by a pass over the blocks.
TEST(DemLocality, FusedSweepHandsOverEachBlockWithItsFinalLoads) {
  const ds::Scene scene = ds::parse_scene(kPile, "fused.toml");
  ds::Simulation sim(scene, 3);
  run_until(sim, 0.8);  // landed and bonded
  ASSERT_GT(sim.forces().n_pair_contacts, 100);
  const ds::ParticleSet& p = sim.particles();
  const ds::StateRef s{p.position, p.velocity, p.angular_velocity};
  const int n = static_cast<int>(p.size());
  const ds::WallState wall{0.0, ds::Vec3::Zero()};
  auto evaluate = [&](bool fused, std::vector<ds::Vec3>& seen_force, std::vector<ds::Vec3>& seen_moment,
                      std::vector<int>& blocks) {
    ds::ContactHistory history = sim.contact_history();
    ds::ContactWorkspace work;
    sim.model().size_workspace(sim.neighbors(), work);
    ds::ForceLoads loads = sim.forces();
    for (int b = 0; b * ds::kBlock < n; ++b) sim.model().body_loads(p, s, b * ds::kBlock, std::min(n, (b + 1) * ds::kBlock), loads);
    seen_force.assign(n, ds::Vec3::Constant(NAN)), seen_moment.assign(n, ds::Vec3::Constant(NAN));
    const ds::ForceModel::BlockPass after = [&](int b, int begin, int end) {
      blocks.push_back(b);
      for (int i = begin; i < end; ++i) seen_force[i] = loads.force[i], seen_moment[i] = loads.moment[i];
      return end - begin;
    };
    const long saved = ds::parallel_threshold();
    // Unfused: the threaded path (more than one thread is not needed: the threshold decides).
    if (!fused) ds::parallel_threshold() = n + 1;
    int handed = 0;
    if (fused) {
      handed = sim.model().add_contact_loads_then(p, s, sim.neighbors(), wall, 2.5e-4, history, work, loads, after);
    } else {
      sim.model().add_contact_loads(p, s, sim.neighbors(), wall, 2.5e-4, history, work, loads);
      handed = ds::for_blocks(n, after);
    }
    ds::parallel_threshold() = saved;
    return std::pair{handed, history.pair_proposed};
  };
  std::vector<ds::Vec3> f_fused, m_fused, f_plain, m_plain;
  std::vector<int> b_fused, b_plain;
  const auto fused = evaluate(true, f_fused, m_fused, b_fused);
  const auto plain = evaluate(false, f_plain, m_plain, b_plain);
  EXPECT_EQ(fused.first, n);  // every particle handed over once
  EXPECT_EQ(plain.first, n);
  EXPECT_EQ(b_fused, b_plain);  // the same blocks in the same order
  EXPECT_EQ(f_fused, f_plain);  // bit for bit
  EXPECT_EQ(m_fused, m_plain);
  EXPECT_EQ(fused.second, plain.second);  // the same proposed bonds
}
