#include "dynamics/force_model.h"

#include "common/lane_vec3.h"
#include "common/parallel.h"
#include "dynamics/contact_loops.h"

#include "contact/thermal_softening.h"

#include <algorithm>
#include <sstream>


namespace depostress {

namespace {

// Raw views of the per-particle gather.
struct GatherView {
  const int *row_start, *t_start, *t_pair;
  const double *pair_force, *pair_moment;  // pair_moment null: no pair moments
  const double* radius;
  double *force, *moment;  // moment null: rotation off
};

// force_i = sum over row i of F_k - sum over column i of F_k; moment_i = R_i (sum of both).
int gather_pairs(const GatherView g, int begin, int end) {
  for (int i = begin; i < end; ++i) {
    double f0 = 0.0, f1 = 0.0, f2 = 0.0, m0 = 0.0, m1 = 0.0, m2 = 0.0;
    for (int k = g.row_start[i]; k < g.row_start[i + 1]; ++k) {
      f0 += g.pair_force[3 * k], f1 += g.pair_force[3 * k + 1], f2 += g.pair_force[3 * k + 2];
      if (g.pair_moment)
        m0 += g.pair_moment[3 * k], m1 += g.pair_moment[3 * k + 1], m2 += g.pair_moment[3 * k + 2];
    }
    for (int t = g.t_start[i]; t < g.t_start[i + 1]; ++t) {
      const int k = g.t_pair[t];
      f0 -= g.pair_force[3 * k], f1 -= g.pair_force[3 * k + 1], f2 -= g.pair_force[3 * k + 2];
      if (g.pair_moment)
        m0 += g.pair_moment[3 * k], m1 += g.pair_moment[3 * k + 1], m2 += g.pair_moment[3 * k + 2];
    }
    g.force[3 * i] = f0, g.force[3 * i + 1] = f1, g.force[3 * i + 2] = f2;
    if (g.moment) {
      const double r = g.radius[i];
      g.moment[3 * i] = r * m0, g.moment[3 * i + 1] = r * m1, g.moment[3 * i + 2] = r * m2;
    }
  }
  return 0;
}


void near_field_pairs(const NearFieldLaw& law, NearFieldScaling scaling, const ParticleSet& p, const StateRef& s,
                      const NeighborList& nl, ForceBuffers& out) {
  const int n = static_cast<int>(p.size());
#pragma omp parallel for schedule(static) if(n >= parallel_threshold())
  for (int i = 0; i < n; ++i) {
    for (int k = nl.row_begin(i); k < nl.row_end(i); ++k) {
      const int j = nl.col(k);
      const Vec3 dx = s.x[j] - s.x[i];
      const double d = dx.norm();
      if (d >= law.cutoff || d == 0.0) continue;
      const double scale = scaling == NearFieldScaling::Mass     ? p.mass[i] * p.mass[j]
                           : scaling == NearFieldScaling::Charge ? p.charge[i] * p.charge[j]
                                                                  : 1.0;
      out.pair_force[k] += (law.along_normal(d, scale) / d) * dx;
    }
  }
}

}  // namespace

ForceModel::ForceModel(const Scene& scene) : contact_(scene.contact) {
  const ContactParams& c = scene.contact;
  if (c.normal_law == NormalLaw::Hertz) {
    HertzLaw h;
    h.e_star_pair = HertzLaw::effective_modulus(c.particle_youngs, c.particle_poisson, c.particle_youngs,
                                                c.particle_poisson);
    h.e_star_wall = HertzLaw::effective_modulus(c.particle_youngs, c.particle_poisson, scene.substrate.youngs,
                                                scene.substrate.poisson);
    normal_ = h;
  } else {
    if (c.pp == 2.0) normal_ = OverlapPowerLaw<SquarePower>{{}, scene.substrate.kw};
    else normal_ = OverlapPowerLaw<RealPower>{{c.pp}, scene.substrate.kw};
  }
  if (c.c_cd > 0.0) damping_ = ContactDashpot{c.c_cd};
  if (c.friction.enabled && (c.friction.kf > 0.0 || c.friction.mu_d > 0.0)) {
    const RegularizedFriction f{c.friction.kf, c.friction.mu_s, c.friction.mu_d};
    friction_ = f;
    if (scene.substrate.friction) wall_friction_ = f;
  }
  if (c.bonding.enabled) {
    if (c.bonding.pb == 2.0) {
      const AdhesiveBond<SquarePower> b{c.bonding.e_star, c.bonding.knb, {}, c.bonding.krb};
      bonding_ = b;
      if (scene.substrate.bonding) wall_bonding_ = b;
    } else {
      const AdhesiveBond<RealPower> b{c.bonding.e_star, c.bonding.knb, {c.bonding.pb}, c.bonding.krb};
      bonding_ = b;
      if (scene.substrate.bonding) wall_bonding_ = b;
    }
  }
  rotation_ = !std::holds_alternative<NoFriction>(friction_) || !std::holds_alternative<NoFriction>(wall_friction_) ||
              !std::holds_alternative<NoBonding>(bonding_) || !std::holds_alternative<NoBonding>(wall_bonding_);

  if (scene.simulation.gravity.squaredNorm() > 0.0) body_terms_.emplace_back(Gravity{scene.simulation.gravity});
  if (scene.damping.c_e > 0.0)
    body_terms_.emplace_back(StokesDamping{scene.damping.c_e, scene.damping.ambient_velocity});
  bool charged = false, magnetic = false;
  for (const auto& s : scene.sources) charged |= s.charge != 0.0, magnetic |= s.magnetic_gamma != 0.0;
  if (charged && (scene.fields.electric.squaredNorm() > 0.0 || scene.fields.magnetic.squaredNorm() > 0.0))
    body_terms_.emplace_back(LorentzForce{scene.fields.electric, scene.fields.magnetic});
  if (magnetic && scene.fields.magnetic_gradient.squaredNorm() > 0.0)
    body_terms_.emplace_back(MagneticGradientForce{scene.fields.magnetic, scene.fields.magnetic_gradient});
  const NearFieldParams& nf = scene.fields.near_field;
  if (nf.enabled && (nf.alpha1 > 0.0 || nf.alpha2 > 0.0)) {
    near_field_ = NearFieldLaw{nf.alpha1, nf.beta1, nf.alpha2, nf.beta2, nf.cutoff};
    near_field_scaling_ = nf.scaling;
  }
}

void ForceModel::initialize_particles(ParticleSet& p, std::size_t first) const {
  const ThermalParams& t = contact_.thermal;
  for (std::size_t i = first; i < p.size(); ++i)
    p.stiffness[i] = t.enabled ? softened_stiffness(contact_.kp0, t.a, p.temperature[i], t.theta_star, t.kp_lim)
                               : contact_.kp0;
}

void ForceModel::evaluate(const ParticleSet& p, const StateRef& s, const NeighborList& nl, const WallState& wall,
                          double dt, bool update_bonds, ForceBuffers& out) const {
  const int n = static_cast<int>(p.size());
  const contact_loops::StateView view{raw(s.x), raw(s.v), raw(s.w), p.radius.data(), p.stiffness.data()};

  // Pair contacts: one flat SIMD loop over the candidates.
  const int n_pairs = static_cast<int>(nl.n_pairs());
  out.n_pair_contacts = std::visit(
      [&](const auto& normal, const auto& damping, const auto& friction, const auto& bond) {
        return for_chunks(n_pairs, [&](int begin, int end) {
          return contact_loops::pair_contacts(normal, damping, friction, bond, view, nl.rows(), nl.cols(), begin, end,
                                              dt, raw(out.pair_force), raw(out.pair_moment), out.pair_bonded.data(),
                                              out.pair_bonded_next.data());
        });
      },
      normal_, damping_, friction_, bonding_);
  if (update_bonds && !std::holds_alternative<NoBonding>(bonding_)) out.pair_bonded.swap(out.pair_bonded_next);
  if (near_field_) near_field_pairs(*near_field_, near_field_scaling_, p, s, nl, out);

  // Wall contacts, the same way over the wall candidates.
  const auto& cand = nl.wall_candidates();
  const int n_wall = static_cast<int>(cand.size());
  out.n_wall_contacts = std::visit(
      [&](const auto& normal, const auto& damping, const auto& friction, const auto& bond) {
        return for_chunks(n_wall, [&](int begin, int end) {
          return contact_loops::wall_contacts(normal, damping, friction, bond, view, cand.data(), begin, end,
                                              wall.surface_z, wall.velocity, dt, raw(out.wall_force),
                                              raw(out.wall_moment), out.wall_contact_radius.data(),
                                              out.wall_bonded.data(), out.wall_bonded_next.data());
        });
      },
      normal_, damping_, wall_friction_, wall_bonding_);
  if (update_bonds && !std::holds_alternative<NoBonding>(wall_bonding_))
    for (int m = 0; m < n_wall; ++m) out.wall_bonded[cand[m]] = out.wall_bonded_next[m];

  // Gather per particle: row contributions minus transposed ones, in a fixed order.
  const bool pair_tangential =
      !std::holds_alternative<NoFriction>(friction_) || !std::holds_alternative<NoBonding>(bonding_);
  const GatherView g{nl.row_starts(), nl.tcol_starts(), nl.tpairs(), raw(out.pair_force),
                     rotation_ && pair_tangential ? raw(out.pair_moment) : nullptr, p.radius.data(),
                     raw(out.force), rotation_ ? raw(out.moment) : nullptr};
  for_chunks(n, [&](int begin, int end) { return gather_pairs(g, begin, end); });
  for (int m = 0; m < n_wall; ++m) out.force[cand[m]] += out.wall_force[m];
  if (rotation_)
    for (int m = 0; m < n_wall; ++m) out.moment[cand[m]] += out.wall_moment[m];

  // Body forces: one tight loop per enabled term.
  for (const BodyTerm& term : body_terms_) {
    std::visit(
        [&](const auto& law) {
          for_chunks(n, [&](int begin, int end) {
            for (int i = begin; i < end; ++i)
              out.force[i] += law(BodyInput{s.x[i], s.v[i], p.mass[i], p.radius[i], p.charge[i], p.magnetic_gamma[i]});
            return 0;
          });
        },
        term);
  }
}

void ForceModel::resize_after_rebuild(const NeighborList& old_nl, const NeighborList& new_nl,
                                      std::size_t n_particles, ForceBuffers& buf) const {
  const std::size_t n_pairs = new_nl.n_pairs();
  std::vector<BondFlag> bonded(n_pairs, 0);
  if (!std::holds_alternative<NoBonding>(bonding_) && !buf.pair_bonded.empty()) {
    // Carry each bonded pair (i, j) over to its new slot: rows are sorted by partner.
    for (std::size_t i = 0; i < old_nl.n_particles(); ++i)
      for (int k = old_nl.row_begin(i); k < old_nl.row_end(i); ++k) {
        if (!buf.pair_bonded[k] || i >= new_nl.n_particles()) continue;
        const int j = old_nl.col(k);
        int lo = new_nl.row_begin(i), hi = new_nl.row_end(i);
        while (lo < hi) {
          const int mid = (lo + hi) / 2;
          if (new_nl.col(mid) < j) lo = mid + 1;
          else hi = mid;
        }
        if (lo < new_nl.row_end(i) && new_nl.col(lo) == j) bonded[lo] = 1;
      }
  }
  buf.pair_bonded = std::move(bonded);
  buf.pair_bonded_next.assign(n_pairs, 0);
  buf.pair_force.resize(n_pairs);
  if (rotation_) buf.pair_moment.resize(n_pairs);
  buf.force.resize(n_particles);
  buf.moment.assign(n_particles, Vec3::Zero());
  buf.wall_bonded.resize(n_particles, 0);
  buf.wall_force.assign(new_nl.wall_candidates().size(), Vec3::Zero());
  buf.wall_moment.assign(new_nl.wall_candidates().size(), Vec3::Zero());
  buf.wall_bonded_next.assign(new_nl.wall_candidates().size(), 0);
  buf.wall_contact_radius.assign(new_nl.wall_candidates().size(), 0.0);
}

ContactLoads ForceModel::contact_loads(const ParticleSet& p, const NeighborList& nl, const ForceBuffers& buf) const {
  ContactLoads loads;
  const auto& cand = nl.wall_candidates();
  for (std::size_t m = 0; m < cand.size(); ++m) {
    if (buf.wall_contact_radius[m] <= 0.0) continue;
    const int i = cand[m];
    const Vec3& f = buf.wall_force[m];  // on the particle, world frame
    ContactLoad l;
    l.particle_id = p.id[i];
    l.position = Vec2(p.position[i].x(), p.position[i].y());
    // Reaction on the substrate is -f (world); in the substrate frame depth = -z, hence +f_z.
    l.force = Vec3(-f.x(), -f.y(), f.z());
    l.contact_radius = buf.wall_contact_radius[m];
    loads.push_back(l);
  }
  return loads;
}

std::string ForceModel::describe() const {
  std::ostringstream s;
  s << "normal=" << (std::holds_alternative<HertzLaw>(normal_) ? "hertz" : "overlap_power")
    << " damping=" << (std::holds_alternative<NoDamping>(damping_) ? "off" : "on")
    << " friction=" << (std::holds_alternative<NoFriction>(friction_) ? "off" : "on")
    << " wall_friction=" << (std::holds_alternative<NoFriction>(wall_friction_) ? "off" : "on")
    << " bonding=" << (std::holds_alternative<NoBonding>(bonding_) ? "off" : "on")
    << " near_field=" << (near_field_ ? "on" : "off") << " body_terms=" << body_terms_.size()
    << " rotation=" << (rotation_ ? "on" : "off");
  return s.str();
}

}  // namespace depostress
