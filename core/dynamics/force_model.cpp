#include "dynamics/force_model.h"

#include "common/lane_vec3.h"
#include "common/parallel.h"
#include "contact/contact_response.h"
#include "dynamics/contact_loops.h"
#include "dynamics/piece_queue.h"

#include "contact/thermal_softening.h"

#include <algorithm>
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
                      const NeighborList& nl, ContactWorkspace& work) {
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
      work.list_force[k] += (law.along_normal(d, scale) / d) * dx;  // every candidate is listed: entry k is k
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
                          double dt, ContactHistory& history, ContactWorkspace& work, ForceLoads& out) const {
  // Block by block: each block's forces stay in L1 across the body terms.
  for_blocks(static_cast<long>(p.size()), [&](int, int begin, int end) {
    body_loads(p, s, begin, end, out);
    return 0;
  });
  add_contact_loads(p, s, nl, wall, dt, history, work, out);
}

void ForceModel::body_loads(const ParticleSet& p, const StateRef& s, int begin, int end, ForceLoads& out) const {
  std::fill(out.force.begin() + begin, out.force.begin() + end, Vec3::Zero());
  if (rotation_) std::fill(out.moment.begin() + begin, out.moment.begin() + end, Vec3::Zero());
  for (const BodyTerm& term : body_terms_)
    std::visit([&](const auto& law) { add_body_term(law, p, s, begin, end, out.force.data()); }, term);
}

void ForceModel::add_contact_loads(const ParticleSet& p, const StateRef& s, const NeighborList& nl,
                                   const WallState& wall, double dt, ContactHistory& history, ContactWorkspace& work,
                                   ForceLoads& out) const {
  const int n = static_cast<int>(p.size());
  const contact_loops::StateView view{raw(s.x), raw(s.v), raw(s.w), p.radius.data(), p.stiffness.data()};
  // One std::visit per loop picks the instantiation with only the enabled laws (force_model.h).
  auto laws = [](const auto& normal, const auto& damping, const auto& friction, const auto& bond) {
    return ContactLaws<std::decay_t<decltype(normal)>, std::decay_t<decltype(damping)>,
                       std::decay_t<decltype(friction)>, std::decay_t<decltype(bond)>>{normal, damping, friction, bond};
  };

  // Pair contacts: the touching candidates listed, then the laws over the list (flat SIMD passes,
  // see dynamics/contact_loops.h). The near field also acts on candidates that do not touch, so
  // with it on every candidate is listed.
  const int n_pairs = static_cast<int>(nl.n_pairs());
  const bool pair_tangential =
      !std::holds_alternative<NoFriction>(friction_) || !std::holds_alternative<NoBonding>(bonding_);
  const bool pair_bonding = !std::holds_alternative<NoBonding>(bonding_);
  BondFlag* const pair_proposed = pair_bonding ? history.pair_proposed.data() : nullptr;
  const bool every = near_field_.has_value();
  const bool prefetch = contact_loops::prefetch_partners(n);
  // The candidates in pieces claimed by the threads in turn (piece_queue.h): each piece listed,
  // then the laws run over its listed entries while they and the piece's particles are in cache.
  const int max_threads = std::max(1, omp_get_max_threads());
  PieceQueue pieces(n_pairs, n_pairs >= parallel_threshold() ? std::max(4 * max_threads, n_pairs / kPairPiece) : 1);
  work.list_chunks.resize(static_cast<std::size_t>(pieces.pieces()));
  out.n_pair_contacts = std::visit(
      [&](const auto&... law) {
        const auto pair_laws = laws(law...);
        return in_parallel(n_pairs, [&](int, int) {
          int touching = 0;
          pieces.drain([&](int c, int begin, int end) {
            const int listed = contact_loops::list_touching(view.x, nl.rows(), nl.cols(), nl.touch_distance_sq(),
                                                            begin, end, every, prefetch,
                                                            work.pair_list.data() + begin, pair_proposed);
            work.list_chunks[c] = {begin, listed};
            touching += contact_loops::pair_contacts(
                pair_laws, view, nl.rows(), nl.cols(), work.pair_list.data(), begin, begin + listed, dt,
                raw(work.list_force), pair_tangential ? raw(work.list_moment) : nullptr, history.pair_bonded.data(),
                work.list_bonded.data());
            if (pair_bonding)
              contact_loops::scatter_bonds(work.pair_list.data(), begin, begin + listed, work.list_bonded.data(),
                                           pair_proposed);
          });
          return touching;
        });
      },
      normal_, damping_, friction_, bonding_);
  // Every candidate not listed has a zero proposal (see list_touching), and every listed one its
  // new state: the whole proposal is rewritten by each evaluation, so accept_bonds can swap it in.
  if (near_field_) near_field_pairs(*near_field_, near_field_scaling_, p, s, nl, work);

  // Wall contacts, the same way over the wall candidates.
  const auto& cand = nl.wall_candidates();
  const int n_wall = static_cast<int>(cand.size());
  // Threaded whenever the particles are (a wall contact costs as much as a pair contact).
  out.n_wall_contacts = std::visit(
      [&](const auto&... law) {
        const auto wall_laws = laws(law...);
        return in_parallel(n, [&](int t, int nt) {
          const int begin = static_cast<int>(static_cast<long>(n_wall) * t / nt);
          const int end = static_cast<int>(static_cast<long>(n_wall) * (t + 1) / nt);
          return contact_loops::wall_contacts(wall_laws, view, cand.data(), begin, end, wall.surface_z, wall.velocity,
                                              dt, raw(out.wall_force), raw(out.wall_moment),
                                              out.wall_contact_radius.data(), history.wall_bonded.data(),
                                              history.wall_proposed.data());
        });
      },
      normal_, damping_, wall_friction_, wall_bonding_);

  // Per particle, after the body forces: the wall loads, then the pair loads in list order, the
  // same sums for any thread count (dynamics/deterministic_reduction.h).
  const DeterministicReduction::BodyEntries wall_entries{cand.data(), n_wall, raw(out.wall_force),
                                                         raw(out.wall_moment)};
  const DeterministicReduction::PairEntries pair_entries{
      nl.rows(), nl.cols(), ChunkedList{work.pair_list.data(), work.list_chunks.data(), pieces.pieces()},
      raw(work.list_force), rotation_ && pair_tangential ? raw(work.list_moment) : nullptr};
  work.reduction.add(wall_entries, pair_entries, p.radius.data(), n, raw(out.force),
                     rotation_ ? raw(out.moment) : nullptr);
}

int ForceModel::add_contact_loads_then(const ParticleSet& p, const StateRef& s, const NeighborList& nl,
                                       const WallState& wall, double dt, ContactHistory& history,
                                       ContactWorkspace& work, ForceLoads& out, const BlockPass& after) const {
  const int n = static_cast<int>(p.size());
  // Threads keep the two passes (their pieces are claimed in any order); the near field adds to
  // every candidate after the listing.
  if (!fused_sweep() || near_field_ || (n >= parallel_threshold() && omp_get_max_threads() > 1)) {
    add_contact_loads(p, s, nl, wall, dt, history, work, out);
    return for_blocks(n, after);
  }
  const contact_loops::StateView view{raw(s.x), raw(s.v), raw(s.w), p.radius.data(), p.stiffness.data()};
  auto laws = [](const auto& normal, const auto& damping, const auto& friction, const auto& bond) {
    return ContactLaws<std::decay_t<decltype(normal)>, std::decay_t<decltype(damping)>,
                       std::decay_t<decltype(friction)>, std::decay_t<decltype(bond)>>{normal, damping, friction, bond};
  };
  double* const force = raw(out.force);
  double* const moment = rotation_ ? raw(out.moment) : nullptr;

  // The wall first: its loads come first in every particle's sum (deterministic_reduction.h).
  const auto& cand = nl.wall_candidates();
  const int n_wall = static_cast<int>(cand.size());
  out.n_wall_contacts = std::visit(
      [&](const auto&... law) {
        return contact_loops::wall_contacts(laws(law...), view, cand.data(), 0, n_wall, wall.surface_z, wall.velocity,
                                            dt, raw(out.wall_force), raw(out.wall_moment),
                                            out.wall_contact_radius.data(), history.wall_bonded.data(),
                                            history.wall_proposed.data());
      },
      normal_, damping_, wall_friction_, wall_bonding_);
  DeterministicReduction::add_body({cand.data(), n_wall, raw(out.wall_force), raw(out.wall_moment)}, force, moment);

  // Then the rows of each block of particles: listed, the laws, their sums, the block handed on.
  const bool pair_tangential =
      !std::holds_alternative<NoFriction>(friction_) || !std::holds_alternative<NoBonding>(bonding_);
  const bool pair_bonding = !std::holds_alternative<NoBonding>(bonding_);
  BondFlag* const pair_proposed = pair_bonding ? history.pair_proposed.data() : nullptr;
  const bool prefetch = contact_loops::prefetch_partners(n);
  const long nb = n_blocks(n);
  work.list_chunks.resize(static_cast<std::size_t>(nb));
  int handed = 0;
  out.n_pair_contacts = std::visit(
      [&](const auto&... law) {
        const auto pair_laws = laws(law...);
        int touching = 0;
        // Each block's touching candidates are listed right after the previous block's, so the
        // list and its per-entry loads fill [0, touching) of their arrays: the rest of the arrays
        // (sized for every candidate, which the threaded pieces need) is never written, and
        // never made resident (ContactWorkspace). The entries and their order are the same.
        int first = 0;
        for (long b = 0; b < nb; ++b) {
          const int begin = static_cast<int>(b * kBlock), end = static_cast<int>(std::min<long>(n, (b + 1) * kBlock));
          const int k_begin = nl.row_begin(begin), k_end = nl.row_begin(end);
          const int listed = contact_loops::list_touching(view.x, nl.rows(), nl.cols(), nl.touch_distance_sq(), k_begin,
                                                          k_end, false, prefetch, work.pair_list.data() + first,
                                                          pair_proposed);
          work.list_chunks[b] = {first, listed};
          touching += contact_loops::pair_contacts(
              pair_laws, view, nl.rows(), nl.cols(), work.pair_list.data(), first, first + listed, dt,
              raw(work.list_force), pair_tangential ? raw(work.list_moment) : nullptr, history.pair_bonded.data(),
              work.list_bonded.data());
          if (pair_bonding)
            contact_loops::scatter_bonds(work.pair_list.data(), first, first + listed, work.list_bonded.data(),
                                         pair_proposed);
          DeterministicReduction::add_rows(work.pair_list.data(), nl.rows(), nl.cols(), raw(work.list_force),
                                           rotation_ && pair_tangential ? raw(work.list_moment) : nullptr,
                                           p.radius.data(), first, first + listed, force,
                                           rotation_ ? moment : nullptr);
          first += listed;
          handed += after(static_cast<int>(b), begin, end);
        }
        return touching;
      },
      normal_, damping_, friction_, bonding_);
  return handed;
}

void ForceModel::accept_bonds(const NeighborList& nl, ContactHistory& history) const {
  if (!std::holds_alternative<NoBonding>(bonding_)) history.accept_pairs();
  if (!std::holds_alternative<NoBonding>(wall_bonding_)) history.accept_wall(nl.wall_candidates());
}

void ForceModel::prepare_rebuild(const NeighborList& nl, ContactHistory& history) const {
  if (!std::holds_alternative<NoBonding>(bonding_)) history.note_bonded_pairs(nl);
  else history.noted_pairs.clear();
}

void ForceModel::resize_after_rebuild(const NeighborList& new_nl, std::size_t n_particles, ContactHistory& history,
                                      ContactWorkspace& work, ForceLoads& out) const {
  history.rebuild(new_nl, n_particles);
  size_workspace(new_nl, work);
  out.force.resize(n_particles);
  out.moment.assign(n_particles, Vec3::Zero());
  out.wall_force.assign(new_nl.wall_candidates().size(), Vec3::Zero());
  out.wall_moment.assign(new_nl.wall_candidates().size(), Vec3::Zero());
  out.wall_contact_radius.assign(new_nl.wall_candidates().size(), 0.0);
}

void ForceModel::size_workspace(const NeighborList& nl, ContactWorkspace& work) const {
  const std::size_t n_pairs = nl.n_pairs();
  size_scratch(work.pair_list, n_pairs);
  size_scratch(work.list_force, n_pairs);
  if (rotation_) size_scratch(work.list_moment, n_pairs);
  size_scratch(work.list_bonded, n_pairs);
}

ContactLoads ForceModel::contact_loads(const ParticleSet& p, const NeighborList& nl, const ForceLoads& buf) const {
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

void save_state(const ForceLoads& b, ArchiveWriter& a) {
  a.section("force_loads");
  a.put_vector(b.force), a.put_vector(b.moment), a.put_vector(b.wall_force), a.put_vector(b.wall_moment);
  a.put_vector(b.wall_contact_radius), a.put(b.n_pair_contacts), a.put(b.n_wall_contacts);
}

void account_memory(const ForceLoads& b, MemoryAccount& a) {
  a.add("loads.force", b.force), a.add("loads.moment", b.moment), a.add("loads.wall_force", b.wall_force);
  a.add("loads.wall_moment", b.wall_moment), a.add("loads.wall_contact_radius", b.wall_contact_radius);
}

void load_state(ForceLoads& b, ArchiveReader& a) {
  a.section("force_loads");
  a.get_vector(b.force), a.get_vector(b.moment), a.get_vector(b.wall_force), a.get_vector(b.wall_moment);
  a.get_vector(b.wall_contact_radius), a.get(b.n_pair_contacts), a.get(b.n_wall_contacts);
}

}  // namespace depostress
