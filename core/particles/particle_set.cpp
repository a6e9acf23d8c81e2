#include "particles/particle_set.h"

#include <numbers>

namespace depostress {

void ParticleSet::reserve(std::size_t n) {
  position.reserve(n), velocity.reserve(n), angular_velocity.reserve(n), id.reserve(n);
  radius.reserve(n), mass.reserve(n), inv_mass.reserve(n), inv_inertia.reserve(n);
  temperature.reserve(n), charge.reserve(n), magnetic_gamma.reserve(n), stiffness.reserve(n);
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
  stiffness.push_back(0.0);
  source.push_back(p.source);
  return position.size() - 1;
}

double ParticleSet::kinetic_energy() const {
  double e = 0.0;
  for (std::size_t i = 0; i < size(); ++i) {
    e += 0.5 * mass[i] * velocity[i].squaredNorm();
    e += 0.5 * angular_velocity[i].squaredNorm() / inv_inertia[i];
  }
  return e;
}

}  // namespace depostress
