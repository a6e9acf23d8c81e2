// DEM engine against closed forms and conservation laws (issue 3, tests 1-8, 11, 12).
#include "contact/normal_laws.h"
#include "contact/thermal_softening.h"
#include "common/parallel.h"
#include "dynamics/simulation.h"
#include "test_util.h"

#include <gtest/gtest.h>
#include <omp.h>

#include <cmath>

namespace ds = depostress;
using ds::testing::small_scene;

namespace {

const std::string kNoDissipation =
    "[contact]\nc_cd = 0.0\n[contact.friction]\nenabled = false\n[damping]\nc_e = 0.0\n";

// Runs to time t with accepted steps (no frames), calling `each` after every step.
template <class F>
void run_until(ds::Simulation& sim, double t, F each) {
  while (sim.time() < t) {
    const ds::StepResult r = sim.advance(t);
    each(r);
  }
}
void run_until(ds::Simulation& sim, double t) {
  run_until(sim, t, [](const ds::StepResult&) {});
}

void place(ds::Simulation& sim, std::vector<ds::Vec3> x, std::vector<ds::Vec3> v) {
  auto& p = sim.particles_mutable();
  for (std::size_t i = 0; i < x.size(); ++i) p.position[i] = x[i], p.velocity[i] = v[i];
  sim.refresh();
}

double total_energy(const ds::Simulation& sim, const ds::OverlapPowerLaw<ds::SquarePower>& law, double g) {
  const auto& p = sim.particles();
  double e = p.kinetic_energy();
  for (std::size_t i = 0; i < p.size(); ++i)
    e += p.mass[i] * g * p.position[i].z() + law.wall_energy(p.radius[i], p.radius[i] - p.position[i].z());
  return e;
}

}  // namespace

namespace {
struct BounceEnergy {
  int bounces = 0;
  double worst_in_flight = 0.0;  // relative |E - E0| between contacts: the drift
  double worst_in_contact = 0.0; // relative |E - E0| during contacts: the O(dt^2) transient
};
BounceEnergy bounce_energy(double dt) {
  const ds::Scene scene =
      small_scene(1, kNoDissipation + "[integrator]\ndt0 = " + std::to_string(dt) + "\ndt_lim = " + std::to_string(dt) + "\n");
  ds::Simulation sim(scene, 1);
  place(sim, {ds::Vec3(0, 0, 0.5)}, {ds::Vec3::Zero()});
  const ds::OverlapPowerLaw<ds::SquarePower> law{{}, scene.substrate.kw};
  const double e0 = total_energy(sim, law, 9.81);
  BounceEnergy out;
  bool touching = false;
  run_until(sim, 7.0, [&](const ds::StepResult&) {
    const double err = std::abs(total_energy(sim, law, 9.81) - e0) / e0;
    const bool now = sim.forces().n_wall_contacts > 0;
    (now ? out.worst_in_contact : out.worst_in_flight) = std::max(now ? out.worst_in_contact : out.worst_in_flight, err);
    if (now && !touching) ++out.bounces;
    touching = now;
  });
  return out;
}
}  // namespace

TEST(DemSingleSphere, EnergyIsConservedOverTenBouncesWithoutDissipation) {
  // phi = 0.5, the paper's TOL and dt: after each bounce the energy returns to E0 within 2e-4
  // (no drift over 10 bounces); inside a contact the trapezoidal transient is O(dt^2).
  const BounceEnergy coarse = bounce_energy(2.5e-4), fine = bounce_energy(1.0e-4);
  EXPECT_GE(coarse.bounces, 10);
  EXPECT_LT(coarse.worst_in_flight, 2e-4) << coarse.bounces << " bounces";
  EXPECT_LT(fine.worst_in_flight, 2e-4);
  EXPECT_LT(coarse.worst_in_contact, 0.05);
  EXPECT_NEAR(coarse.worst_in_contact / fine.worst_in_contact, 6.25, 1.0);  // (2.5)^2
}

TEST(DemSingleSphere, ContactDissipationLowersEveryRebound) {
  const ds::Scene scene = small_scene(1, "[contact]\nc_cd = 1.0e5\n[damping]\nc_e = 0.0\n");
  ds::Simulation sim(scene, 1);
  place(sim, {ds::Vec3(0, 0, 0.5)}, {ds::Vec3::Zero()});
  std::vector<double> apex;
  double prev_vz = 0.0;
  run_until(sim, 2.0, [&](const ds::StepResult&) {
    const double vz = sim.particles().velocity[0].z();
    if (prev_vz > 0.0 && vz <= 0.0) apex.push_back(sim.particles().position[0].z());
    prev_vz = vz;
  });
  ASSERT_GE(apex.size(), 3u);
  for (std::size_t k = 1; k < apex.size(); ++k) EXPECT_LT(apex[k], apex[k - 1]);
  EXPECT_LT(apex[0], 0.5);
}

TEST(DemPair, HeadOnCollisionConservesMomentumAndIsSymmetric) {
  const ds::Scene scene = small_scene(2, "[simulation]\ngravity = [0.0, 0.0, 0.0]\n[damping]\nc_e = 0.0\n");
  {
    ds::Simulation sim(scene, 1);
    place(sim, {ds::Vec3(-0.1, 0, 1), ds::Vec3(0.1, 0, 1)}, {ds::Vec3(1.5, 0, 0), ds::Vec3(-0.5, 0, 0)});
    const auto& p = sim.particles();
    const ds::Vec3 p0 = p.mass[0] * p.velocity[0] + p.mass[1] * p.velocity[1];
    int contact_steps = 0;
    run_until(sim, 0.3, [&](const ds::StepResult&) { contact_steps += sim.forces().n_pair_contacts; });
    EXPECT_GT(contact_steps, 5);
    const ds::Vec3 p1 = p.mass[0] * p.velocity[0] + p.mass[1] * p.velocity[1];
    EXPECT_LT((p1 - p0).norm(), 1e-12 * p0.norm());
    EXPECT_LT(p.velocity[0].x(), 0.5);  // momentum was exchanged
  }
  {
    ds::Simulation sim(scene, 1);
    place(sim, {ds::Vec3(-0.1, 0, 1), ds::Vec3(0.1, 0, 1)}, {ds::Vec3(1, 0, 0), ds::Vec3(-1, 0, 0)});
    run_until(sim, 0.3);
    const auto& p = sim.particles();
    EXPECT_NEAR(p.position[0].x(), -p.position[1].x(), 1e-14);
    EXPECT_NEAR(p.velocity[0].x(), -p.velocity[1].x(), 1e-13);
    EXPECT_LT(p.velocity[0].x(), 0.0);  // bounced back
  }
}

TEST(DemPile, SubstrateForceBalancesTheWeight) {
  const ds::Scene scene = ds::parse_scene(
      "[[sources]]\ncount = 300\ncylinder_radius = 0.4\nz_min = 0.1\nz_max = 1.2\n"
      "[damping]\nc_e = 5.0\n[contact.friction]\nmu_s = 0.6\nmu_d = 0.5\n",
      "pile.toml");
  ds::Simulation sim(scene, 7);
  run_until(sim, 3.5);
  double weight = 0.0, v_max = 0.0;
  for (double m : sim.particles().mass) weight += m * 9.81;
  for (const auto& v : sim.particles().velocity) v_max = std::max(v_max, v.norm());
  const ds::StepRecord rec = sim.record(nullptr);
  EXPECT_LT(v_max, 0.01);  // at rest
  EXPECT_NEAR(rec.substrate_force.z(), weight, 5e-3 * weight);
  EXPECT_GT(rec.n_wall_contacts, 50);
}

namespace {
// A sphere at its static overlap on a substrate moving at speed v (x direction).
ds::Vec3 initial_friction_force(double speed, ds::Simulation*& out, std::unique_ptr<ds::Scene>& keep) {
  keep = std::make_unique<ds::Scene>(small_scene(
      1, "[substrate]\nvelocity = [" + std::to_string(speed) +
             ", 0.0, 0.0]\n[contact]\nc_cd = 0.0\n[contact.friction]\nmu_s = 0.04\nmu_d = 0.03\n[damping]\nc_e = 0.0\n"));
  static std::unique_ptr<ds::Simulation> sim;
  sim = std::make_unique<ds::Simulation>(*keep, 1);
  const ds::OverlapPowerLaw<ds::SquarePower> law{{}, keep->substrate.kw};
  const double w = sim->particles().mass[0] * 9.81;
  double lo = 0.0, hi = 0.01;  // bisection for the static overlap
  for (int k = 0; k < 200; ++k) (law.wall(0.05, 0.5 * (lo + hi)).force < w ? lo : hi) = 0.5 * (lo + hi);
  place(*sim, {ds::Vec3(0, 0, 0.05 - 0.5 * (lo + hi))}, {ds::Vec3::Zero()});
  out = sim.get();
  return sim->forces().force[0];
}
}  // namespace

TEST(DemMovingSubstrate, SticksBelowTheStaticThresholdAndSlipsAbove) {
  ds::Simulation* sim = nullptr;
  std::unique_ptr<ds::Scene> scene;
  const double dt = 2.5e-4, kf = 1e7;
  // Stick: K_f V A dt < mu_s N -> the regularized stick force, dragging the sphere along +x.
  const ds::Vec3 f_stick = initial_friction_force(0.5, sim, scene);
  const double n = sim->forces().force[0].z() + sim->particles().mass[0] * 9.81;  // wall normal force
  const double area = M_PI * sim->forces().wall_contact_radius[0] * sim->forces().wall_contact_radius[0];
  EXPECT_NEAR(f_stick.x(), kf * 0.5 * area * dt, 1e-9);
  EXPECT_LT(f_stick.x(), 0.04 * n);
  // Slip: the trial force exceeds mu_s N -> mu_d N.
  const ds::Vec3 f_slip = initial_friction_force(3.0, sim, scene);
  EXPECT_NEAR(f_slip.x(), 0.03 * n, 1e-9 * n);
  // While slipping the sphere accelerates at mu_d g (rotation does not change the linear part).
  const double t0 = sim->time();
  const double v0 = sim->particles().velocity[0].x();
  while (sim->time() < t0 + 0.05) sim->advance(t0 + 0.05);
  const double accel = (sim->particles().velocity[0].x() - v0) / 0.05;
  EXPECT_NEAR(accel, 0.03 * 9.81, 0.02 * 0.03 * 9.81);
  EXPECT_GT(sim->particles().angular_velocity[0].norm(), 0.0);  // the moment spins it up
}

TEST(DemIntegrator, AClippedStepUsesItsOwnStepInTheFrictionOfBothEnds) {
  // Friction's stick force (12) scales with Dt. A step clipped from 2e-4 s to 1e-4 s (a frame
  // boundary) re-evaluates Psi(t) with 1e-4 s, so it equals an unclipped 1e-4 s step bit for bit;
  // with the proposed 2e-4 s in Psi(t) the stick force at t would be twice too large.
  auto state_after = [](double dt0) {
    const ds::Scene scene = small_scene(
        1, "[substrate]\nvelocity = [0.5, 0.0, 0.0]\n[contact]\nc_cd = 0.0\n[contact.friction]\nmu_s = 0.04\n"
           "mu_d = 0.03\n[damping]\nc_e = 0.0\n[integrator]\ndt0 = " + std::to_string(dt0) + "\ndt_lim = " +
           std::to_string(dt0) + "\n");
    ds::Simulation sim(scene, 1);
    place(sim, {ds::Vec3(0, 0, 0.0496)}, {ds::Vec3::Zero()});  // resting in contact, stick regime
    const ds::StepResult r = sim.advance(1e-4);
    EXPECT_EQ(r.dt_used, 1e-4);
    return sim.particles().velocity[0];
  };
  const ds::Vec3 clipped = state_after(2e-4), plain = state_after(1e-4);
  EXPECT_GT(plain.x(), 0.0);  // dragged along by the substrate
  EXPECT_EQ(clipped.x(), plain.x());
  EXPECT_EQ(clipped.z(), plain.z());
}

TEST(DemBonding, ActivatesAtCriticalStrainPersistsInContactBreaksOnSeparation) {
  const ds::Scene scene = small_scene(
      2, "[simulation]\ngravity = [0.0, 0.0, 0.0]\n[contact.bonding]\nenabled = true\ne_star = 0.02\nknb = 4.0e6\n");
  ds::Simulation sim(scene, 1);
  const double rs = 0.1, kp = 1e7, knb = 4e6;
  auto set_strain = [&](double e) {
    const double d = rs * (1.0 - e);
    place(sim, {ds::Vec3(0, 0, 1), ds::Vec3(d, 0, 1)}, {ds::Vec3::Zero(), ds::Vec3::Zero()});
    const double area = M_PI * ds::pair_contact_radius_sq(0.05, 0.05, d);
    return std::pair<double, double>{kp * e * e * area, knb * e * e * area};
  };
  auto bonded = [&] { return sim.contact_history().pair_bonded.at(0) != 0; };
  auto fx0 = [&] { return sim.forces().force[0].x(); };

  auto [rep, att] = set_strain(0.019);
  EXPECT_FALSE(bonded());
  EXPECT_NEAR(fx0(), -rep, 1e-9 * rep);  // repulsion only
  std::tie(rep, att) = set_strain(0.021);
  EXPECT_TRUE(bonded());
  EXPECT_NEAR(fx0(), -rep + att, 1e-9 * rep);
  std::tie(rep, att) = set_strain(0.01);  // below E* but still in contact: the bond persists
  EXPECT_TRUE(bonded());
  EXPECT_NEAR(fx0(), -rep + att, 1e-9 * rep);
  set_strain(-0.01);  // separated: broken
  EXPECT_FALSE(bonded());
  std::tie(rep, att) = set_strain(0.01);  // back in contact below E*: no bond
  EXPECT_FALSE(bonded());
  EXPECT_NEAR(fx0(), -rep, 1e-9 * rep);
}

TEST(DemStokes, TerminalVelocityMatchesStokesLaw) {
  const ds::Scene scene = small_scene(1, "[damping]\nc_e = 10.0\n");
  ds::Simulation sim(scene, 1);
  place(sim, {ds::Vec3(0, 0, 50)}, {ds::Vec3::Zero()});
  run_until(sim, 2.0);
  const auto& p = sim.particles();
  const double v_term = p.mass[0] * 9.81 / (6.0 * M_PI * 10.0 * 0.05);
  EXPECT_NEAR(-p.velocity[0].z(), v_term, 1e-3 * v_term);
}

namespace {
double stokes_position_error(double phi, double dt) {
  const std::string extra = "[simulation]\ngravity = [0.0, 0.0, 0.0]\n[damping]\nc_e = 1.0\n[integrator]\nphi = " +
                            std::to_string(phi) + "\ndt0 = " + std::to_string(dt) + "\ndt_lim = " + std::to_string(dt) +
                            "\ntol = 1e-13\nkd = 200\nmax_travel = 10.0\n[neighbors]\nskin = 2.0\n";
  const ds::Scene scene = small_scene(1, extra);
  ds::Simulation sim(scene, 1);
  place(sim, {ds::Vec3(0, 0, 10)}, {ds::Vec3(1, 0, 0)});
  run_until(sim, 1.0);
  const auto& p = sim.particles();
  const double tau = p.mass[0] / (6.0 * M_PI * 0.05);
  const double exact = tau * (1.0 - std::exp(-1.0 / tau));
  return std::abs(p.position[0].x() - exact);
}
}  // namespace

TEST(DemIntegrator, ConvergenceOrderIsTwoForTrapezoidalAndOneForBackwardEuler) {
  for (const auto& [phi, order] : {std::pair{0.5, 2.0}, std::pair{1.0, 1.0}}) {
    const double e1 = stokes_position_error(phi, 0.1), e2 = stokes_position_error(phi, 0.05),
                 e3 = stokes_position_error(phi, 0.025);
    EXPECT_NEAR(std::log2(e1 / e2), order, 0.1) << "phi " << phi;
    EXPECT_NEAR(std::log2(e2 / e3), order, 0.1) << "phi " << phi;
  }
}

TEST(DemIntegrator, StepShrinksAtAStiffImpactAndGrowsBack) {
  const ds::Scene scene = small_scene(1, "[integrator]\ndt0 = 1.0e-3\ndt_lim = 1.0e-3\n[damping]\nc_e = 0.0\n");
  ds::Simulation sim(scene, 1);
  place(sim, {ds::Vec3(0, 0, 1.0)}, {ds::Vec3::Zero()});
  double dt_max = 0.0, dt_min_contact = 1.0, dt_after = 0.0;
  bool had_contact = false;
  run_until(sim, 0.9, [&](const ds::StepResult& r) {
    dt_max = std::max(dt_max, r.dt_used);
    if (sim.forces().n_wall_contacts > 0) had_contact = true, dt_min_contact = std::min(dt_min_contact, r.dt_used);
    if (had_contact && sim.forces().n_wall_contacts == 0) dt_after = std::max(dt_after, r.dt_used);
  });
  EXPECT_TRUE(had_contact);
  EXPECT_LE(dt_max, 1.0e-3);
  EXPECT_LT(dt_min_contact, 0.7e-3);   // shrank at the impact
  EXPECT_DOUBLE_EQ(dt_after, 1.0e-3);  // back at the limit in free flight
}

TEST(DemIntegrator, NonConvergenceStopsWithADiagnosis) {
  // An absurdly stiff wall with a floor on dt the scheme cannot reach.
  const ds::Scene scene = small_scene(
      1, "[substrate]\nkw = 1.0e16\n[integrator]\ndt0 = 1.0e-3\ndt_lim = 1.0e-3\ndt_min = 5.0e-4\n");
  ds::Simulation sim(scene, 1);
  place(sim, {ds::Vec3(0, 0, 0.049)}, {ds::Vec3(0, 0, -5)});
  try {
    run_until(sim, 0.1);
    FAIL() << "expected a NumericalError";
  } catch (const ds::NumericalError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("dt_min"), std::string::npos) << what;
    EXPECT_NE(what.find("particle 0"), std::string::npos) << what;
  }
}

TEST(Rsa, PlacesTheCountWithoutOverlapReproducibly) {
  const ds::Scene scene = ds::parse_scene("[[sources]]\ncount = 800\ncylinder_radius = 0.45\nz_min = 0.1\nz_max = 2.0\n", "rsa.toml");
  ds::Simulation a(scene, 3), b(scene, 3), c(scene, 4);
  const auto& p = a.particles();
  ASSERT_EQ(p.size(), 800u);
  for (std::size_t i = 0; i < p.size(); ++i) {
    EXPECT_LE(std::hypot(p.position[i].x(), p.position[i].y()), 0.45 + 1e-12);
    EXPECT_GE(p.position[i].z(), 0.1);
    EXPECT_LE(p.position[i].z(), 2.0);
    for (std::size_t j = i + 1; j < p.size(); ++j) ASSERT_GE((p.position[i] - p.position[j]).norm(), 0.1);
  }
  EXPECT_EQ(p.position, b.particles().position);
  EXPECT_NE(p.position, c.particles().position);
}

TEST(Rsa, ImpossibleCountIsABadInputNamingTheKey) {
  const ds::Scene scene = ds::parse_scene(
      "[[sources]]\ncount = 200\ncylinder_radius = 0.3\nz_min = 0.1\nz_max = 1.0\nmax_attempts = 210\n", "dense.toml");
  try {
    ds::Simulation sim(scene, 1);
    FAIL() << "expected an InputError";
  } catch (const ds::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("sources[0].count"), std::string::npos) << e.what();
  }
}

TEST(DemDeterminism, OneTwoAndThreeThreadsGiveBitIdenticalResults) {
  const ds::Scene scene = ds::parse_scene(
      "[[sources]]\ncount = 300\ncylinder_radius = 0.3\nz_min = 0.1\nz_max = 1.5\n[contact.bonding]\nenabled = true\n",
      "threads.toml");
  const long saved = ds::parallel_threshold();
  ds::parallel_threshold() = 0;  // fork threads even for this small scene
  auto run = [&](int threads) {
    omp_set_num_threads(threads);
    ds::Simulation sim(scene, 11);
    run_until(sim, 0.6);
    return std::pair{sim.particles().position, sim.particles().angular_velocity};
  };
  const auto one = run(1);
  const auto two = run(2);
  const auto three = run(3);  // other cuts of the particles and of the list
  omp_set_num_threads(omp_get_num_procs());
  ds::parallel_threshold() = saved;
  EXPECT_EQ(one.first, two.first);
  EXPECT_EQ(one.second, two.second);
  EXPECT_EQ(one.first, three.first);
  EXPECT_EQ(one.second, three.second);
}

// The listed, SIMD pair passes and the per-particle sums against a plain double loop over every
// pair (no neighbour list) with the same laws, at a pile with bonds, friction and damping: catches
// a contact missed by the touching test, a stale entry of the list, or a sign in the sums.
void expect_listed_pair_passes_match_a_plain_loop() {
  const ds::Scene scene = ds::parse_scene(
      "[[sources]]\ncount = 300\ncylinder_radius = 0.3\nz_min = 0.1\nz_max = 1.5\n[contact.bonding]\nenabled = true\n",
      "reference.toml");
  ds::Simulation sim(scene, 5);
  const ds::ParticleSet& p = sim.particles();
  const ds::ForceLoads& buf = sim.forces();
  const ds::ContactHistory& history = sim.contact_history();
  const ds::NeighborList& nl = sim.neighbors();
  const int n = static_cast<int>(p.size());
  const ds::ContactParams& c = scene.contact;
  const ds::OverlapPowerLaw<ds::SquarePower> normal{{}, scene.substrate.kw};
  const ds::ContactDashpot damping{c.c_cd};
  const ds::RegularizedFriction friction{c.friction.kf, c.friction.mu_s, c.friction.mu_d};
  const ds::AdhesiveBond<ds::SquarePower> bond{c.bonding.e_star, c.bonding.knb, {}, c.bonding.krb};
  auto bonded_in = [&](int i, int j) {
    for (int k = nl.row_begin(i); k < nl.row_end(i); ++k)
      if (nl.col(k) == j) return history.pair_bonded[k] != 0;
    return false;
  };

  // At the current state: how many pairs touch and how many of them are bonded.
  auto check = [&] {
    std::vector<ds::Vec3> force(n), moment(n, ds::Vec3::Zero());
    for (int i = 0; i < n; ++i)
      force[i] = p.mass[i] * scene.simulation.gravity + (scene.damping.c_e * 6.0 * M_PI * p.radius[i]) * -p.velocity[i];
    for (std::size_t m = 0; m < nl.wall_candidates().size(); ++m) {
      force[nl.wall_candidates()[m]] += buf.wall_force[m];
      moment[nl.wall_candidates()[m]] += buf.wall_moment[m];
    }
    int touching = 0, bonds = 0;
    for (int i = 0; i < n; ++i)
      for (int j = i + 1; j < n; ++j) {
        const ds::Vec3 dx = p.position[j] - p.position[i];
        const double d = dx.norm(), ri = p.radius[i], rj = p.radius[j];
        if (d >= ri + rj) continue;
        ++touching;
        const ds::Vec3 nij = dx / d;
        const double overlap = ri + rj - d;
        const ds::NormalContact nc = normal.pair(ri, rj, d, overlap, ds::pair_stiffness(p.stiffness[i], p.stiffness[j]));
        ds::Vec3 f = -nc.force * nij + damping(ds::Vec3(p.velocity[j] - p.velocity[i]), nij, nc.area);
        const ds::Vec3 vci = p.velocity[i] + p.angular_velocity[i].cross(ri * nij);
        const ds::Vec3 vcj = p.velocity[j] - p.angular_velocity[j].cross(rj * nij);
        const ds::Vec3 vt = ds::tangential_part(ds::Vec3(vcj - vci), nij);
        ds::Vec3 ft = friction(vt, nc.area, sim.dt(), nc.force);
        const double strain = overlap / (ri + rj);
        if (bonded_in(i, j) || bond.activates(strain)) {
          ++bonds;
          f += bond.normal(strain, nc.area) * nij;
          ft += bond.rotational(vt, nc.area, sim.dt());
        }
        f += ft;
        force[i] += f, force[j] -= f;
        moment[i] += ri * nij.cross(ft), moment[j] += rj * nij.cross(ft);
      }
    EXPECT_EQ(buf.n_pair_contacts, touching);
    double f_scale = 0.0, m_scale = 0.0;
    for (int i = 0; i < n; ++i) f_scale = std::max(f_scale, force[i].norm()), m_scale = std::max(m_scale, moment[i].norm());
    for (int i = 0; i < n; ++i) {
      EXPECT_LT((buf.force[i] - force[i]).norm(), 1e-12 * f_scale) << "particle " << i;
      EXPECT_LT((buf.moment[i] - moment[i]).norm(), 1e-12 * m_scale) << "particle " << i;
    }
    return std::pair{touching, bonds};
  };
  // While the stream lands (the lists are rebuilt and kept between), and at the pile.
  for (const double t : {0.3, 0.4, 0.5, 0.6}) {
    run_until(sim, t);
    check();
  }
  run_until(sim, 0.7);
  const auto [touching, bonds] = check();
  EXPECT_GT(touching, 200);
  EXPECT_GT(bonds, 0);
}

TEST(DemForces, ListedPairPassesMatchAPlainLoopOverEveryPair) { expect_listed_pair_passes_match_a_plain_loop(); }

// The same on three threads: the list and the particles cut in three, loads on partners owned by
// a later thread handed over (ForceModel::add_contact_loads).
TEST(DemForces, ListedPairPassesOnThreeThreadsMatchAPlainLoop) {
  const long saved = ds::parallel_threshold();
  ds::parallel_threshold() = 0;
  omp_set_num_threads(3);
  expect_listed_pair_passes_match_a_plain_loop();
  omp_set_num_threads(omp_get_num_procs());
  ds::parallel_threshold() = saved;
}

// The recorded kinetic energy and the rebuild margin's largest speed come from the integrator's
// last iterate (measured per block while in cache): they must be those of the accepted state,
// also on threads and across restarts of a step.
TEST(DemRecord, KineticEnergyIsTheAcceptedStates) {
  const ds::Scene scene = ds::parse_scene(
      "[[sources]]\ncount = 300\ncylinder_radius = 0.3\nz_min = 0.1\nz_max = 1.5\n", "energy.toml");
  for (const int threads : {1, 3}) {
    const long saved = ds::parallel_threshold();
    ds::parallel_threshold() = threads > 1 ? 0 : saved;
    omp_set_num_threads(threads);
    ds::Simulation sim(scene, 3);
    EXPECT_EQ(sim.record(nullptr).kinetic_energy, sim.particles().kinetic_energy());
    int checked = 0;
    run_until(sim, 0.5, [&](const ds::StepResult& r) {
      const ds::StepRecord rec = sim.record(&r);
      ASSERT_EQ(rec.kinetic_energy, sim.particles().kinetic_energy()) << "t = " << sim.time();
      ++checked;
    });
    omp_set_num_threads(omp_get_num_procs());
    ds::parallel_threshold() = saved;
    EXPECT_GT(checked, 100);
    EXPECT_GT(sim.particles().kinetic_energy(), 1.0);  // the stream is moving
  }
}

// The DEM's arrays (Simulation::memory_account) while a stream lands: one neighbour list (no
// second set kept for the bond carry) and no more bytes than the budget of
// verification/benchmarks/RESULTS.md "Memory per particle": 156 B of particle state, 120 of the
// phi-scheme, 48 of loads, ~80 of the list and its builder per particle, ~90 per pair candidate
// (list 16, bond flags 8, the builder's pair buffers 10, the evaluation's scratch 56).
TEST(DemMemory, ArraysHoldOneNeighbourListWithinTheirBudget) {
  const ds::Scene scene = ds::parse_scene(
      "[[sources]]\ncount = 3000\ncylinder_radius = 1.0\nz_min = 0.1\nz_max = 2.5\n[contact.bonding]\nenabled = true\n",
      "memory.toml");
  ds::Simulation sim(scene, 2);
  run_until(sim, 0.5);
  const ds::MemoryAccount a = sim.memory_account();
  int lists = 0;
  for (const ds::ArrayBytes& b : a.arrays) lists += b.name.find(".x_build") != std::string::npos ? 1 : 0;
  EXPECT_EQ(lists, 1);
  const double n = static_cast<double>(sim.particles().size()), pairs = static_cast<double>(sim.neighbors().n_pairs());
  ASSERT_GT(pairs, 1.5 * n);  // the pile has formed: candidates weigh
  const double used = static_cast<double>(a.used()), reserved = static_cast<double>(a.reserved());
  std::printf("arrays: %.0f B used, %.0f B reserved; per particle %.1f / %.1f at %.2f candidates per particle\n", used,
              reserved, used / n, reserved / n, pairs / n);
  EXPECT_LT(used, 470.0 * n + 95.0 * pairs + 65536.0);
  EXPECT_LT(reserved, 1.3 * used);  // regrowth room of a quarter, not doubling
}
