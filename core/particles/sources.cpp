#include "particles/sources.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <sstream>
#include <unordered_map>

namespace depostress {

double sample_radius(const RadiusSpec& spec, Random& rng) {
  switch (spec.distribution) {
    case RadiusDistribution::Fixed: return spec.value;
    case RadiusDistribution::Uniform: return rng.uniform(spec.min, spec.max);
    case RadiusDistribution::Normal:
      // Truncated normal by rejection; the truncation [min, max] keeps radii positive.
      for (int k = 0; k < 10000; ++k) {
        const double r = spec.value + spec.std * rng.normal();
        if (r >= spec.min && r <= spec.max) return r;
      }
      return std::clamp(spec.value, spec.min, spec.max);
  }
  return spec.value;
}

ParticleProperties properties_of(const SourceParams& s, int source_index, double radius) {
  ParticleProperties p;
  p.radius = radius;
  p.density = s.density;
  p.temperature = s.temperature;
  p.charge = s.charge;
  p.magnetic_gamma = s.magnetic_gamma;
  p.identifier = s.identifier;
  p.source = source_index;
  return p;
}

namespace {

// Uniform hash grid for overlap queries during placement.
class PlacementGrid {
 public:
  explicit PlacementGrid(double cell) : h_(cell) {}
  void insert(const Vec3& x, int index) { cells_[key(cell_of(x))].push_back(index); }
  bool overlaps(const Vec3& x, double r, const ParticleSet& p) const {
    const auto c = cell_of(x);
    for (int dx = -1; dx <= 1; ++dx)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dz = -1; dz <= 1; ++dz) {
          auto it = cells_.find(key({c[0] + dx, c[1] + dy, c[2] + dz}));
          if (it == cells_.end()) continue;
          for (int j : it->second) {
            const double s = r + p.radius[j];
            if ((p.position[j] - x).squaredNorm() < s * s) return true;
          }
        }
    return false;
  }

 private:
  std::array<long long, 3> cell_of(const Vec3& x) const {
    return {static_cast<long long>(std::floor(x.x() / h_)), static_cast<long long>(std::floor(x.y() / h_)),
            static_cast<long long>(std::floor(x.z() / h_))};
  }
  static long long key(const std::array<long long, 3>& c) {
    return (c[0] & 0x1FFFFF) | ((c[1] & 0x1FFFFF) << 21) | ((c[2] & 0x1FFFFF) << 42);
  }
  double h_;
  std::unordered_map<long long, std::vector<int>> cells_;
};

}  // namespace

void place_rsa_cylinder(const SourceParams& s, int source_index, Random& rng, ParticleSet& particles,
                        const std::string& scene_file) {
  double r_max = s.radius.largest();
  for (double r : particles.radius) r_max = std::max(r_max, r);
  PlacementGrid grid(2.0 * r_max);
  for (std::size_t j = 0; j < particles.size(); ++j) grid.insert(particles.position[j], static_cast<int>(j));
  particles.reserve(particles.size() + static_cast<std::size_t>(s.count));

  int placed = 0;
  long long attempts = 0;
  double r = sample_radius(s.radius, rng);
  while (placed < s.count) {
    if (attempts++ >= s.max_attempts) {
      const double cyl_volume = std::numbers::pi * s.cylinder_radius * s.cylinder_radius * (s.z_max - s.z_min);
      const double rr = s.radius.value;
      const double fraction = s.count * 4.0 / 3.0 * std::numbers::pi * rr * rr * rr / std::max(cyl_volume, 1e-300);
      std::ostringstream m;
      m << "error: " << scene_file << ":0: sources[" << source_index << "].count: RSA placed only " << placed
        << " of " << s.count << " particles in " << s.max_attempts
        << " attempts (requested volume fraction of centres' cylinder ~" << fraction
        << "; expected a lower count, a larger cylinder or more max_attempts)";
      throw InputError(std::vector<std::string>{m.str()});
    }
    // Uniform in the disc: radius ~ sqrt(u).
    const double rho = s.cylinder_radius * std::sqrt(rng.uniform());
    const double theta = 2.0 * std::numbers::pi * rng.uniform();
    const Vec3 x(s.center.x() + rho * std::cos(theta), s.center.y() + rho * std::sin(theta),
                 rng.uniform(s.z_min, s.z_max));
    if (grid.overlaps(x, r, particles)) continue;
    const std::size_t i = particles.add(x, s.velocity, properties_of(s, source_index, r));
    grid.insert(x, static_cast<int>(i));
    ++placed;
    r = sample_radius(s.radius, rng);
  }
}

NozzleSource::NozzleSource(const SourceParams& s, int source_index, std::uint64_t seed)
    : s_(s), index_(source_index), rng_(seed) {
  const Vec3 d = s_.direction.normalized();
  const Vec3 helper = std::abs(d.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY();
  e1_ = d.cross(helper).normalized();
  e2_ = d.cross(e1_);
}

int NozzleSource::emit_until(double t, ParticleSet& particles) {
  int added = 0;
  while (emitted_ < s_.count) {
    const double t_emit = s_.start_time + emitted_ / s_.rate;
    if (t_emit > t || t_emit >= s_.stop_time) break;
    const double r = sample_radius(s_.radius, rng_);
    const double rho = s_.exit_radius * std::sqrt(rng_.uniform());
    const double theta = 2.0 * std::numbers::pi * rng_.uniform();
    const Vec3 centre = s_.position + s_.path_velocity * t_emit;
    const Vec3 x = centre + rho * (std::cos(theta) * e1_ + std::sin(theta) * e2_);
    // Direction within the spread cone (uniform in solid angle about the axis).
    const double cos_max = std::cos(s_.spread_deg * std::numbers::pi / 180.0);
    const double cos_a = 1.0 - rng_.uniform() * (1.0 - cos_max);
    const double sin_a = std::sqrt(std::max(0.0, 1.0 - cos_a * cos_a));
    const double phi = 2.0 * std::numbers::pi * rng_.uniform();
    const Vec3 dir = cos_a * s_.direction + sin_a * (std::cos(phi) * e1_ + std::sin(phi) * e2_);
    bool blocked = false;
    for (std::size_t j = 0; j < particles.size() && !blocked; ++j) {
      const double sr = r + particles.radius[j];
      blocked = (particles.position[j] - x).squaredNorm() < sr * sr;
    }
    if (blocked) break;  // the spot is occupied: try again at the next call
    particles.add(x, s_.speed * dir + s_.path_velocity, properties_of(s_, index_, r));
    ++emitted_;
    ++added;
  }
  return added;
}

void NozzleSource::save_state(ArchiveWriter& a) const {
  a.section("nozzle");
  a.put(index_), a.put(emitted_), a.put_string(rng_.state());
}

void NozzleSource::load_state(ArchiveReader& a) {
  a.section("nozzle");
  if (a.get<int>() != index_) a.fail("nozzle sources in another order than the scene's");
  a.get(emitted_);
  if (!rng_.restore(a.get_string())) a.fail("a nozzle's random state does not parse");
}

}  // namespace depostress
