#include "dynamics/force_model.h"

#include "common/lane_vec3.h"
#include "common/parallel.h"
#include "dynamics/contact_loops.h"

#include "contact/thermal_softening.h"

#include <algorithm>
#include <atomic>
#include <sstream>

#include <omp.h>

namespace depostress {

namespace {

// Pair candidates per piece of the threaded listing (a few dozen pieces at 100 000 particles).
constexpr int kPairPiece = 16384;

// One body-force term on particles [begin, end): a SIMD loop on raw arrays for the laws written
// over the vector type (Law::lanes), an Eigen loop for the others.
template <class Law>
DEPOSTRESS_SIMD_CLONES void add_body_lanes(const Law law, const double* __restrict x, const double* __restrict v,
                                           const double* __restrict mass, const double* __restrict radius,
                                           const double* __restrict charge, const double* __restrict gamma, int begin,
                                           int end, double* __restrict force) {
  using contact_loops::load3, contact_loops::store3;
#pragma GCC ivdep
  for (int i = begin; i < end; ++i)
    store3(force, i, load3(force, i) + law(BodyState<LaneVec3>{load3(x, i), load3(v, i), mass[i], radius[i], charge[i], gamma[i]}));
}

template <class Law>
void add_body_term(const Law& law, const ParticleSet& p, const StateRef& s, int begin, int end, Vec3* force) {
  if (begin >= end) return;
  if constexpr (Law::lanes) {
    add_body_lanes(law, raw(s.x), raw(s.v), p.mass.data(), p.radius.data(), p.charge.data(), p.magnetic_gamma.data(),
                   begin, end, force->data());
  } else {
    for (int i = begin; i < end; ++i)
      force[i] += law(BodyInput{s.x[i], s.v[i], p.mass[i], p.radius[i], p.charge[i], p.magnetic_gamma[i]});
  }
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
      const double scale = near_field_weight(scaling, p.identifier[i], p.mass[i], p.radius[i], p.charge[i]) *
                           near_field_weight(scaling, p.identifier[j], p.mass[j], p.radius[j], p.charge[j]);
      out.list_force[k] += (law.along_normal(d, scale) / d) * dx;  // every candidate is listed: entry k is k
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

bool ForceModel::has_field_terms() const {
  if (near_field_) return true;
  for (const auto& term : body_terms_)
    if (std::holds_alternative<LorentzForce>(term) || std::holds_alternative<MagneticGradientForce>(term)) return true;
  return false;
}

void ForceModel::initialize_particles(ParticleSet& p, std::size_t first) const {
  const ThermalParams& t = contact_.thermal;
  for (std::size_t i = first; i < p.size(); ++i)
    p.stiffness[i] = t.enabled ? softened_stiffness(contact_.kp0, t.a, p.temperature[i], t.theta_star, t.kp_lim)
                               : contact_.kp0;
}

void ForceModel::evaluate(const ParticleSet& p, const StateRef& s, const NeighborList& nl, const WallState& wall,
                          double dt, bool update_bonds, ForceBuffers& out) const {
  // Block by block: each block's forces stay in L1 across the body terms.
  for_blocks(static_cast<long>(p.size()), [&](int, int begin, int end) {
    body_loads(p, s, begin, end, out);
    return 0;
  });
  add_contact_loads(p, s, nl, wall, dt, update_bonds, out);
}

void ForceModel::body_loads(const ParticleSet& p, const StateRef& s, int begin, int end, ForceBuffers& out) const {
  std::fill(out.force.begin() + begin, out.force.begin() + end, Vec3::Zero());
  if (rotation_) std::fill(out.moment.begin() + begin, out.moment.begin() + end, Vec3::Zero());
  for (const BodyTerm& term : body_terms_)
    std::visit([&](const auto& law) { add_body_term(law, p, s, begin, end, out.force.data()); }, term);
}

void ForceModel::add_contact_loads(const ParticleSet& p, const StateRef& s, const NeighborList& nl,
                                   const WallState& wall, double dt, bool update_bonds, ForceBuffers& out) const {
  const int n = static_cast<int>(p.size());
  const contact_loops::StateView view{raw(s.x), raw(s.v), raw(s.w), p.radius.data(), p.stiffness.data()};

  // Pair contacts: the touching candidates listed, then the laws over the list (flat SIMD passes,
  // see dynamics/contact_loops.h). The near field also acts on candidates that do not touch, so
  // with it on every candidate is listed.
  const int n_pairs = static_cast<int>(nl.n_pairs());
  const bool pair_tangential =
      !std::holds_alternative<NoFriction>(friction_) || !std::holds_alternative<NoBonding>(bonding_);
  const bool pair_bonding = !std::holds_alternative<NoBonding>(bonding_);
  BondFlag* const pair_bonded_next = pair_bonding ? out.pair_bonded_next.data() : nullptr;
  const bool every = near_field_.has_value();
  // Positions beyond what L2 holds (1 MiB here; 24 B per particle): prefetch the partners'.
  const bool prefetch = n > 40000;
  // The candidates in pieces claimed by the threads in turn (the cost per candidate differs
  // between the falling stream and the pile): each piece listed, then the laws run over its
  // listed entries while they and the piece's particles are in cache. Which thread takes a
  // piece changes no number.
  const int max_threads = std::max(1, omp_get_max_threads());
  const int n_pieces = n_pairs >= parallel_threshold() ? std::max(4 * max_threads, n_pairs / kPairPiece) : 1;
  out.list_chunks.resize(static_cast<std::size_t>(n_pieces));
  std::atomic<int> next_piece{0};
  out.n_pair_contacts = std::visit(
      [&](const auto& normal, const auto& damping, const auto& friction, const auto& bond) {
        return in_parallel(n_pairs, [&](int, int) {
          int touching = 0;
          for (int c; (c = next_piece.fetch_add(1, std::memory_order_relaxed)) < n_pieces;) {
            const int begin = static_cast<int>(static_cast<long>(n_pairs) * c / n_pieces);
            const int end = static_cast<int>(static_cast<long>(n_pairs) * (c + 1) / n_pieces);
            const int listed = contact_loops::list_touching(view.x, nl.rows(), nl.cols(), nl.touch_distance_sq(),
                                                            begin, end, every, prefetch,
                                                            out.pair_list.data() + begin, pair_bonded_next);
            out.list_chunks[c] = {begin, listed};
            touching += contact_loops::pair_contacts(
                normal, damping, friction, bond, view, nl.rows(), nl.cols(), out.pair_list.data(), begin,
                begin + listed, dt, raw(out.list_force), pair_tangential ? raw(out.list_moment) : nullptr,
                out.pair_bonded.data(), out.list_bonded.data());
            if (pair_bonding)
              contact_loops::scatter_bonds(out.pair_list.data(), begin, begin + listed, out.list_bonded.data(),
                                           pair_bonded_next);
          }
          return touching;
        });
      },
      normal_, damping_, friction_, bonding_);
  // Every candidate not listed has a zero bond state in pair_bonded_next (see list_touching), and
  // every listed one its new state: the whole array is rewritten by each evaluation, so the
  // accepted state can be swapped in.
  if (update_bonds && pair_bonding) out.pair_bonded.swap(out.pair_bonded_next);
  if (near_field_) near_field_pairs(*near_field_, near_field_scaling_, p, s, nl, out);

  // Wall contacts, the same way over the wall candidates.
  const auto& cand = nl.wall_candidates();
  const int n_wall = static_cast<int>(cand.size());
  // Threaded whenever the particles are (a wall contact costs as much as a pair contact).
  out.n_wall_contacts = std::visit(
      [&](const auto& normal, const auto& damping, const auto& friction, const auto& bond) {
        return in_parallel(n, [&](int t, int nt) {
          const int begin = static_cast<int>(static_cast<long>(n_wall) * t / nt);
          const int end = static_cast<int>(static_cast<long>(n_wall) * (t + 1) / nt);
          return contact_loops::wall_contacts(normal, damping, friction, bond, view, cand.data(), begin, end,
                                              wall.surface_z, wall.velocity, dt, raw(out.wall_force),
                                              raw(out.wall_moment), out.wall_contact_radius.data(),
                                              out.wall_bonded.data(), out.wall_bonded_next.data());
        });
      },
      normal_, damping_, wall_friction_, wall_bonding_);
  if (update_bonds && !std::holds_alternative<NoBonding>(wall_bonding_))
    for (int m = 0; m < n_wall; ++m) out.wall_bonded[cand[m]] = out.wall_bonded_next[m];

  // Per particle, after the body forces: the wall loads, then the pair loads in list order. Each
  // thread owns a range of particles, so every sum has one order for any thread count; the
  // ranges are cut so each holds about as many listed entries (see add_pair_loads).
  const double* pair_moment_c = rotation_ && pair_tangential ? raw(out.list_moment) : nullptr;
  const contact_loops::ChunkedList l{out.pair_list.data(), out.list_chunks.data(), n_pieces};
  out.spills.resize(static_cast<std::size_t>(max_threads));
  in_parallel(n, [&](int t, int nt) {
    const int n_listed = l.size();
    // The particle range with about equal weight (listed entries + 1/4 per particle) per thread.
    auto cut = [&](int q) {
      if (q == 0 || q == nt) return q == 0 ? 0 : n;
      const double target = (n_listed + 0.25 * n) * q / nt;
      int lo = 0, hi = n;
      while (lo < hi) {
        const int mid = lo + (hi - lo) / 2;
        if (l.lower_bound(nl.row_begin(mid)) + 0.25 * mid < target) lo = mid + 1;
        else hi = mid;
      }
      return lo;
    };
    const int begin = cut(t), end = cut(t + 1);
    const int o_begin = l.lower_bound(nl.row_begin(begin)), o_end = l.lower_bound(nl.row_begin(end));
    for (int m = 0; m < n_wall; ++m) {
      const int i = cand[m];
      if (i < begin || i >= end) continue;
      out.force[i] += out.wall_force[m];
      if (rotation_) out.moment[i] += out.wall_moment[m];
    }
    out.spills[t].clear();
    if (t + 1 < nt) contact_loops::collect_spills(nl.cols(), l, o_begin, o_end, end, out.spills[t]);
    if (nt > 1) {
#pragma omp barrier
    }
    contact_loops::add_pair_loads(nl.rows(), nl.cols(), l, o_begin, o_end, out.spills.data(), t, raw(out.list_force),
                                  pair_moment_c, p.radius.data(), begin, end, n, raw(out.force),
                                  rotation_ ? raw(out.moment) : nullptr);
    return 0;
  });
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
  // The contact passes keep the bond state of every candidate not touching at zero (see
  // list_touching).
  buf.pair_bonded_next.assign(n_pairs, 0);
  buf.pair_list.resize(n_pairs);
  buf.list_force.resize(n_pairs);
  if (rotation_) buf.list_moment.resize(n_pairs);
  buf.list_bonded.resize(n_pairs);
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
    l.force = substrate_load_from_wall_force(f);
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

void save_state(const ForceBuffers& b, ArchiveWriter& a) {
  a.section("force_buffers");
  a.put_vector(b.force), a.put_vector(b.moment), a.put_vector(b.pair_bonded), a.put_vector(b.pair_bonded_next);
  a.put_vector(b.pair_list), a.put_vector(b.list_chunks), a.put_vector(b.list_force), a.put_vector(b.list_moment);
  a.put_vector(b.list_bonded), a.put_nested(b.spills), a.put_vector(b.wall_force), a.put_vector(b.wall_moment);
  a.put_vector(b.wall_contact_radius), a.put_vector(b.wall_bonded), a.put_vector(b.wall_bonded_next);
  a.put(b.n_pair_contacts), a.put(b.n_wall_contacts);
}

void load_state(ForceBuffers& b, ArchiveReader& a) {
  a.section("force_buffers");
  a.get_vector(b.force), a.get_vector(b.moment), a.get_vector(b.pair_bonded), a.get_vector(b.pair_bonded_next);
  a.get_vector(b.pair_list), a.get_vector(b.list_chunks), a.get_vector(b.list_force), a.get_vector(b.list_moment);
  a.get_vector(b.list_bonded), a.get_nested(b.spills), a.get_vector(b.wall_force), a.get_vector(b.wall_moment);
  a.get_vector(b.wall_contact_radius), a.get_vector(b.wall_bonded), a.get_vector(b.wall_bonded_next);
  a.get(b.n_pair_contacts), a.get(b.n_wall_contacts);
}

}  // namespace depostress
