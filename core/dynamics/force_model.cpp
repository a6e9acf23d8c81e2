#include "dynamics/force_model.h"

#include "common/parallel.h"

#include "contact/thermal_softening.h"

#include <algorithm>
#include <sstream>

namespace depostress {

namespace {

const Vec3 kWallNormal(0.0, 0.0, -1.0);  // from a particle toward the substrate below it

// ---- the pair loop, written once and instantiated per law combination -------------------------
// Each candidate k of row i is written by exactly one iteration, so the loop is deterministic
// for any thread count; forces are gathered per particle afterwards.
template <class Normal, class Damping, class Friction, class Bond>
void pair_contacts(const Normal& normal, const Damping& damping, const Friction& friction, const Bond& bond,
                   const ParticleSet& p, const StateRef& s, const NeighborList& nl, double dt, bool update_bonds,
                   ForceBuffers& out) {
  constexpr bool kTangential = Friction::active || Bond::active;
  const int n = static_cast<int>(p.size());
  int contacts = 0;
#pragma omp parallel for schedule(static) reduction(+ : contacts) if(n >= parallel_threshold())
  for (int i = 0; i < n; ++i) {
    const Vec3 xi = s.x[i];
    const double ri = p.radius[i];
    for (int k = nl.row_begin(i); k < nl.row_end(i); ++k) {
      const int j = nl.col(k);
      const Vec3 dx = s.x[j] - xi;
      const double d2 = dx.squaredNorm();
      const double rsum = ri + p.radius[j];
      if (d2 >= rsum * rsum) {  // (5): not in contact
        out.pair_force[k].setZero();
        if constexpr (kTangential) out.pair_moment[k].setZero();
        if constexpr (Bond::active)
          if (update_bonds) out.pair_bonded[k] = 0;
        continue;
      }
      ++contacts;
      const double d = std::sqrt(d2);
      const Vec3 nij = dx / d;                 // (9)
      const double overlap = rsum - d;         // (6)
      const double strain = overlap / rsum;    // (8)
      const NormalContact c = normal.pair(ri, p.radius[j], d, overlap, pair_stiffness(p.stiffness[i], p.stiffness[j]));
      Vec3 f = -c.force * nij;                 // (7): pushes i away from j
      if constexpr (Damping::active) f += damping(s.v[j] - s.v[i], nij, c.area);  // (10)
      if constexpr (kTangential) {
        // (3): contact-point velocities; (13)-(14): relative tangential velocity j - i.
        const Vec3 vci = s.v[i] + s.w[i].cross(ri * nij);
        const Vec3 vcj = s.v[j] - s.w[j].cross(p.radius[j] * nij);
        const Vec3 vt = tangential_part(vcj - vci, nij);
        Vec3 ft = Vec3::Zero();
        if constexpr (Friction::active) ft += friction(vt, c.area, dt, c.force);  // (11)-(15)
        if constexpr (Bond::active) {
          const bool bonded = out.pair_bonded[k] || bond.activates(strain);
          if (bonded) {
            f += bond.normal(strain, c.area) * nij;  // (16): toward j
            ft += bond.rotational(vt, c.area, dt);   // (17)
          }
          if (update_bonds) out.pair_bonded[k] = bonded;
        }
        f += ft;
        // Moments: R_i n x F on i and (-R_j n) x (-F) = R_j n x F on j; the gather scales n x F.
        out.pair_moment[k] = nij.cross(ft);
      }
      out.pair_force[k] = f;
    }
  }
  out.n_pair_contacts = contacts;
}

// Particle-substrate contact (MODEL.md section 3): the same laws with the wall as the second body.
template <class Normal, class Damping, class Friction, class Bond>
void wall_contacts(const Normal& normal, const Damping& damping, const Friction& friction, const Bond& bond,
                   const ParticleSet& p, const StateRef& s, const NeighborList& nl, const WallState& wall,
                   double dt, bool update_bonds, ForceBuffers& out) {
  constexpr bool kTangential = Friction::active || Bond::active;
  const auto& cand = nl.wall_candidates();
  const int n = static_cast<int>(cand.size());
  int contacts = 0;
#pragma omp parallel for schedule(static) reduction(+ : contacts) if(n >= parallel_threshold())
  for (int m = 0; m < n; ++m) {
    const int i = cand[m];
    const double r = p.radius[i];
    const double overlap = r - (s.x[i].z() - wall.surface_z);
    if (overlap <= 0.0) {
      out.wall_force[m].setZero();
      out.wall_contact_radius[m] = 0.0;
      if constexpr (Bond::active)
        if (update_bonds) out.wall_bonded[i] = 0;
      continue;
    }
    ++contacts;
    const double strain = overlap / r;  // [choice] E_iw = delta/R_i
    const NormalContact c = normal.wall(r, overlap);
    Vec3 f = -c.force * kWallNormal;
    if constexpr (Damping::active) f += damping(wall.velocity - s.v[i], kWallNormal, c.area);
    if constexpr (kTangential) {
      const Vec3 vci = s.v[i] + s.w[i].cross(r * kWallNormal);
      const Vec3 vt = tangential_part(wall.velocity - vci, kWallNormal);
      Vec3 ft = Vec3::Zero();
      if constexpr (Friction::active) ft += friction(vt, c.area, dt, c.force);
      if constexpr (Bond::active) {
        const bool bonded = out.wall_bonded[i] || bond.activates(strain);
        if (bonded) {
          f += bond.normal(strain, c.area) * kWallNormal;
          ft += bond.rotational(vt, c.area, dt);
        }
        if (update_bonds) out.wall_bonded[i] = bonded;
      }
      f += ft;
      out.moment[i] += (r * kWallNormal).cross(ft);  // each wall candidate is a distinct particle
    }
    out.wall_force[m] = f;
    out.wall_contact_radius[m] = c.contact_radius;
  }
  out.n_wall_contacts = contacts;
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
    normal_ = OverlapPowerLaw{c.pp, scene.substrate.kw};
  }
  if (c.c_cd > 0.0) damping_ = ContactDashpot{c.c_cd};
  if (c.friction.enabled && (c.friction.kf > 0.0 || c.friction.mu_d > 0.0)) {
    const RegularizedFriction f{c.friction.kf, c.friction.mu_s, c.friction.mu_d};
    friction_ = f;
    if (scene.substrate.friction) wall_friction_ = f;
  }
  if (c.bonding.enabled) {
    const AdhesiveBond b{c.bonding.e_star, c.bonding.knb, c.bonding.pb, c.bonding.krb};
    bonding_ = b;
    if (scene.substrate.bonding) wall_bonding_ = b;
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

  // Body forces: one tight loop per enabled term.
#pragma omp parallel for schedule(static) if(n >= parallel_threshold())
  for (int i = 0; i < n; ++i) out.force[i].setZero();
  for (const BodyTerm& term : body_terms_) {
    std::visit(
        [&](const auto& law) {
#pragma omp parallel for schedule(static) if(n >= parallel_threshold())
          for (int i = 0; i < n; ++i)
            out.force[i] += law(BodyInput{s.x[i], s.v[i], p.mass[i], p.radius[i], p.charge[i], p.magnetic_gamma[i]});
        },
        term);
  }

  std::visit([&](const auto& nl_law, const auto& d, const auto& f,
                 const auto& b) { pair_contacts(nl_law, d, f, b, p, s, nl, dt, update_bonds, out); },
             normal_, damping_, friction_, bonding_);
  if (near_field_) near_field_pairs(*near_field_, near_field_scaling_, p, s, nl, out);

  // Gather: row contributions minus transposed ones, in a fixed order.
#pragma omp parallel for schedule(static) if(n >= parallel_threshold())
  for (int i = 0; i < n; ++i) {
    Vec3 f = out.force[i];
    for (int k = nl.row_begin(i); k < nl.row_end(i); ++k) f += out.pair_force[k];
    for (int m = nl.tcol_begin(i); m < nl.tcol_end(i); ++m) f -= out.pair_force[nl.tpair(m)];
    out.force[i] = f;
  }
  if (rotation_) {
    const bool pair_tangential =
        !std::holds_alternative<NoFriction>(friction_) || !std::holds_alternative<NoBonding>(bonding_);
#pragma omp parallel for schedule(static) if(n >= parallel_threshold())
    for (int i = 0; i < n; ++i) {
      Vec3 mo = Vec3::Zero();
      if (pair_tangential) {
        for (int k = nl.row_begin(i); k < nl.row_end(i); ++k) mo += out.pair_moment[k];
        for (int m = nl.tcol_begin(i); m < nl.tcol_end(i); ++m) mo += out.pair_moment[nl.tpair(m)];
      }
      out.moment[i] = p.radius[i] * mo;
    }
  }

  std::visit([&](const auto& nl_law, const auto& d, const auto& f,
                 const auto& b) { wall_contacts(nl_law, d, f, b, p, s, nl, wall, dt, update_bonds, out); },
             normal_, damping_, wall_friction_, wall_bonding_);
  const auto& cand = nl.wall_candidates();
  for (std::size_t m = 0; m < cand.size(); ++m) out.force[cand[m]] += out.wall_force[m];
}

void ForceModel::resize_after_rebuild(const NeighborList& old_nl, const NeighborList& new_nl,
                                      std::size_t n_particles, ForceBuffers& buf) const {
  const std::size_t n_pairs = new_nl.n_pairs();
  std::vector<std::uint8_t> bonded(n_pairs, 0);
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
  buf.pair_force.resize(n_pairs);
  if (rotation_) buf.pair_moment.resize(n_pairs);
  buf.force.resize(n_particles);
  buf.moment.assign(n_particles, Vec3::Zero());
  buf.wall_bonded.resize(n_particles, 0);
  buf.wall_force.assign(new_nl.wall_candidates().size(), Vec3::Zero());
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
