#include "particles/particle_set.h"

#include "common/lane_vec3.h"
#include "common/parallel.h"
#include "common/simd_clones.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <numeric>

namespace depostress {

void ParticleSet::reserve(std::size_t n) {
  position.reserve(n), velocity.reserve(n), angular_velocity.reserve(n), id.reserve(n);
  radius.reserve(n), mass.reserve(n), inv_mass.reserve(n), inv_inertia.reserve(n);
  temperature.reserve(n), charge.reserve(n), magnetic_gamma.reserve(n), identifier.reserve(n), stiffness.reserve(n);
  source.reserve(n);
}

std::size_t ParticleSet::add(const Vec3& x, const Vec3& v, const ParticleProperties& p) {
  const double m = p.density * 4.0 / 3.0 * std::numbers::pi * p.radius * p.radius * p.radius;
  const double inertia = 0.4 * m * p.radius * p.radius;
  position.push_back(x);
  velocity.push_back(v);
  angular_velocity.push_back(Vec3::Zero());
  id.push_back(static_cast<std::int64_t>(id.size()));
  radius.push_back(p.radius);
  mass.push_back(m);
  inv_mass.push_back(1.0 / m);
  inv_inertia.push_back(1.0 / inertia);
  temperature.push_back(p.temperature);
  charge.push_back(p.charge);
  magnetic_gamma.push_back(p.magnetic_gamma);
  identifier.push_back(p.identifier);
  stiffness.push_back(0.0);
  source.push_back(p.source);
  return position.size() - 1;
}

// Eight interleaved partial sums in a fixed order (as fixed_order_sum): vectorizes, and the
// value does not depend on the ISA clone.
DEPOSTRESS_SIMD_CLONES double ParticleSet::kinetic_energy(const Vec3* velocities, const Vec3* angular_velocities,
                                                          long begin, long end, double* max_speed_sq) const {
  const double* __restrict v = velocities->data();
  const double* __restrict w = angular_velocities->data();
  const double* __restrict m = mass.data();
  const double* __restrict inv_j = inv_inertia.data();
  auto energy = [&](long i) {
    const long c = 3 * i;
    return 0.5 * (m[i] * (v[c] * v[c] + v[c + 1] * v[c + 1] + v[c + 2] * v[c + 2]) +
                  (w[c] * w[c] + w[c + 1] * w[c + 1] + w[c + 2] * w[c + 2]) / inv_j[i]);
  };
  auto speed_sq = [&](long i) {
    const long c = 3 * i;
    return v[c] * v[c] + v[c + 1] * v[c + 1] + v[c + 2] * v[c + 2];
  };
  double acc[8] = {0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0};
  long i = begin;
  for (; i + 8 <= end; i += 8)
    for (int l = 0; l < 8; ++l) acc[l] += energy(i + l);
  for (int l = 0; i < end; ++i, ++l) acc[l] += energy(i);
  if (max_speed_sq) {
    double top[8] = {0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0};
    for (i = begin; i + 8 <= end; i += 8)
      for (int l = 0; l < 8; ++l) top[l] = std::max(top[l], speed_sq(i + l));
    for (int l = 0; i < end; ++i, ++l) top[l] = std::max(top[l], speed_sq(i));
    *max_speed_sq = *std::max_element(top, top + 8);
  }
  return ((acc[0] + acc[4]) + (acc[2] + acc[6])) + ((acc[1] + acc[5]) + (acc[3] + acc[7]));
}

// Block sums in parallel, then their fixed-order sum: the same value for any thread count.
double ParticleSet::kinetic_energy() const {
  const long n = static_cast<long>(size());
  std::vector<double> block(static_cast<std::size_t>(n_blocks(n)));
  for_blocks(n, [&](int b, int begin, int end) {
    block[b] = kinetic_energy(velocity.data(), angular_velocity.data(), begin, end);
    return 0;
  });
  return fixed_order_sum(block.data(), static_cast<long>(block.size()));
}

namespace {

// Spreads the low 21 bits of v so that two zero bits follow each one (3-D Morton interleave).
std::uint64_t spread_bits(std::uint64_t v) {
  v &= 0x1fffff;
  v = (v | v << 32) & 0x1f00000000ffffULL;
  v = (v | v << 16) & 0x1f0000ff0000ffULL;
  v = (v | v << 8) & 0x100f00f00f00f00fULL;
  v = (v | v << 4) & 0x10c30c30c30c30c3ULL;
  v = (v | v << 2) & 0x1249249249249249ULL;
  return v;
}

template <typename T>
void permute(std::vector<T>& a, const std::vector<std::size_t>& order) {
  std::vector<T> out;
  out.reserve(a.size());
  for (std::size_t k : order) out.push_back(a[k]);
  a.swap(out);
}

}  // namespace

void ParticleSet::sort_spatially(double cell) {
  if (size() < 2 || !(cell > 0.0)) return;
  Vec3 lo = position[0];
  for (const Vec3& x : position) lo = lo.cwiseMin(x);
  std::vector<std::uint64_t> key(size());
  for (std::size_t i = 0; i < size(); ++i) {
    const Vec3 c = (position[i] - lo) / cell;
    key[i] = spread_bits(static_cast<std::uint64_t>(c.x())) | spread_bits(static_cast<std::uint64_t>(c.y())) << 1 |
             spread_bits(static_cast<std::uint64_t>(c.z())) << 2;
  }
  std::vector<std::size_t> order(size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return key[a] < key[b]; });
  permute(position, order), permute(velocity, order), permute(angular_velocity, order), permute(id, order);
  permute(radius, order), permute(mass, order), permute(inv_mass, order), permute(inv_inertia, order);
  permute(temperature, order), permute(charge, order), permute(magnetic_gamma, order), permute(identifier, order), permute(stiffness, order);
  permute(source, order);
}

void ParticleSet::account_memory(MemoryAccount& a) const {
  a.add("particles.position", position), a.add("particles.velocity", velocity);
  a.add("particles.angular_velocity", angular_velocity), a.add("particles.id", id), a.add("particles.radius", radius);
  a.add("particles.mass", mass), a.add("particles.inv_mass", inv_mass), a.add("particles.inv_inertia", inv_inertia);
  a.add("particles.temperature", temperature), a.add("particles.charge", charge);
  a.add("particles.magnetic_gamma", magnetic_gamma), a.add("particles.identifier", identifier);
  a.add("particles.stiffness", stiffness), a.add("particles.source", source);
}

void ParticleSet::save_state(ArchiveWriter& a) const {
  a.section("particles");
  a.put_vector(position), a.put_vector(velocity), a.put_vector(angular_velocity), a.put_vector(id);
  a.put_vector(radius), a.put_vector(mass), a.put_vector(inv_mass), a.put_vector(inv_inertia);
  a.put_vector(temperature), a.put_vector(charge), a.put_vector(magnetic_gamma), a.put_vector(identifier);
  a.put_vector(stiffness), a.put_vector(source);
}

void ParticleSet::load_state(ArchiveReader& a) {
  a.section("particles");
  a.get_vector(position), a.get_vector(velocity), a.get_vector(angular_velocity), a.get_vector(id);
  a.get_vector(radius), a.get_vector(mass), a.get_vector(inv_mass), a.get_vector(inv_inertia);
  a.get_vector(temperature), a.get_vector(charge), a.get_vector(magnetic_gamma), a.get_vector(identifier);
  a.get_vector(stiffness), a.get_vector(source);
  const std::size_t n = position.size();
  for (const std::size_t m : {velocity.size(), angular_velocity.size(), id.size(), radius.size(), mass.size(),
                              inv_mass.size(), inv_inertia.size(), temperature.size(), charge.size(),
                              magnetic_gamma.size(), identifier.size(), stiffness.size(), source.size()})
    if (m != n) a.fail("particle arrays of different lengths");
}

}  // namespace depostress
