// The DEM's memory-locality work (issue 23): the fused contact sweep (ForceModel::
// add_contact_loads_then) and the rearrangement of the particles in Morton order (Reorder in
// dynamics/simulation.h). Neither may change what a run computes beyond the order of sums.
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

// The policy for the scope of a test.
struct PolicyScope {
  ds::Reorder saved = ds::reorder_policy();
  PolicyScope(long min_particles, int every) { ds::reorder_policy() = {min_particles, every}; }
  ~PolicyScope() { ds::reorder_policy() = saved; }
};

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

// Rearranging the particles every rebuild: the frames come in the order of a run that never
// rearranges them (the same ids in the same places), and the state differs only by the order of
// the per-particle sums (round-off, far below the physics: see the tolerance).
TEST(DemLocality, RearrangedRunMatchesTheRunInPlace) {
  const ds::Scene scene = ds::parse_scene(kPile, "reorder.toml");
  auto run = [&](long min_particles) {
    PolicyScope policy(min_particles, 1);
    auto sim = std::make_unique<ds::Simulation>(scene, 5);
    run_until(*sim, 0.8);
    return sim;
  };
  const auto in_place = run(1000000);
  const auto moved = run(0);
  const ds::ParticleSet a = in_place->frame_particles();
  const ds::ParticleSet b = moved->frame_particles();
  ASSERT_EQ(a.size(), b.size());
  EXPECT_EQ(a.id, b.id);                                  // frame order restored
  EXPECT_NE(moved->particles().id, b.id);                 // ... although the memory order moved
  EXPECT_EQ(in_place->frame_particles().id, in_place->particles().id);  // nothing moved in place
  EXPECT_GT(moved->neighbor_builds(), 10);
  double gap = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) gap = std::max(gap, (a.position[i] - b.position[i]).norm());
  // Round-off of a different summation order after 0.8 s of a bonded pile: measured 7e-13 m here;
  // 1e-6 m is 2e-5 of a radius (a change of K_p by 1e-6 moves the golden scene by 4.6e-6 m).
  EXPECT_LT(gap, 1e-6);
  std::printf("largest position difference after 0.8 s: %.3g m\n", gap);
  EXPECT_EQ(in_place->forces().n_pair_contacts, moved->forces().n_pair_contacts);
  EXPECT_EQ(in_place->forces().n_wall_contacts, moved->forces().n_wall_contacts);
  // The substrate loads in the same order, on the same particles.
  const ds::ContactLoads la = in_place->contact_loads(), lb = moved->contact_loads();
  ASSERT_EQ(la.size(), lb.size());
  for (std::size_t k = 0; k < la.size(); ++k) {
    EXPECT_EQ(la[k].particle_id, lb[k].particle_id);
    EXPECT_NEAR(la[k].force.z(), lb[k].force.z(), 1e-6 * std::abs(la[k].force.z()) + 1e-9);
  }
  // Bonds survive the renumbering: as many bonded pairs as in place.
  auto bonded = [](const ds::Simulation& s) {
    return std::count(s.contact_history().pair_bonded.begin(), s.contact_history().pair_bonded.end(), 1);
  };
  EXPECT_GT(bonded(*in_place), 20);
  EXPECT_EQ(bonded(*in_place), bonded(*moved));
}

// A rearranging run saved and loaded mid-way continues exactly as without the stop.
TEST(DemLocality, RearrangingRunResumesBitIdentically) {
  const ds::Scene scene = ds::parse_scene(kPile, "resume.toml");
  PolicyScope policy(0, 2);
  ds::Simulation whole(scene, 9);
  run_until(whole, 0.9);
  ds::Simulation first(scene, 9);
  run_until(first, 0.45);
  ds::ArchiveWriter w;
  first.save_state(w);
  ds::Simulation second(scene, 9);
  ds::ArchiveReader r(w.finish(), "memory");
  second.load_state(r);
  run_until(second, 0.9);
  EXPECT_EQ(whole.particles().id, second.particles().id);
  EXPECT_EQ(whole.particles().position, second.particles().position);
  EXPECT_EQ(whole.frame_particles().position, second.frame_particles().position);
  EXPECT_EQ(whole.steps(), second.steps());
}
