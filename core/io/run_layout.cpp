#include "io/run_layout.h"

#include <cstdio>

namespace depostress {

std::string frame_name(int frame) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "%06d", frame);
  return buf;
}

std::string frame_group(int frame) { return std::string(RunLayout::kFrames) + "/" + frame_name(frame); }

std::string realization_base(int realization) {
  if (realization == 0) return "";
  char buf[32];
  std::snprintf(buf, sizeof buf, "/%s/%04d", RunLayout::kRealizations, realization);
  return buf;
}

std::string frame_path(int realization, int frame) { return realization_base(realization) + "/" + frame_group(frame); }

std::string particles_path(int realization, int frame) {
  return frame_path(realization, frame) + "/" + RunLayout::kParticles;
}

std::string stress_group(int frame) { return frame_group(frame) + "/" + RunLayout::kStress; }

std::string set_stress_group(int frame, const std::string& set) { return stress_group(frame) + "/" + set; }

std::string set_group(const std::string& set) { return std::string(RunLayout::kSets) + "/" + set; }

std::string set_points_path(const std::string& set) { return "/" + set_group(set) + "/" + SetLayout::kPoints; }

std::string set_display_points_path(const std::string& set) { return "/" + set_group(set) + "/" + SetLayout::kDisplayPoints; }

std::string timeseries_group(int realization) {
  if (realization == 0) return RunLayout::kTimeseries;
  return realization_base(realization) + "/" + RunLayout::kTimeseries;
}

std::string volume_metric_series() { return timeseries_group(0) + "/" + TimeseriesLayout::kVolumeMetric; }

std::string statistics_frame_group(int frame) {
  return std::string(RunLayout::kStatistics) + "/" + RunLayout::kFrames + "/" + frame_name(frame);
}

std::string statistics_set_group(int frame, const std::string& set) {
  return statistics_frame_group(frame) + "/" + set;
}

ContactLoadColumns ContactLoadColumns::of(const ContactLoads& loads) {
  ContactLoadColumns c;
  c.particle_id.reserve(loads.size()), c.position.reserve(2 * loads.size());
  c.force.reserve(3 * loads.size()), c.contact_radius.reserve(loads.size());
  for (const ContactLoad& l : loads) {
    c.particle_id.push_back(l.particle_id);
    c.position.insert(c.position.end(), {l.position.x(), l.position.y()});
    c.force.insert(c.force.end(), {l.force.x(), l.force.y(), l.force.z()});
    c.contact_radius.push_back(l.contact_radius);
  }
  return c;
}

ContactLoads ContactLoadColumns::loads() const {
  ContactLoads out(size());
  for (std::size_t k = 0; k < out.size(); ++k) {
    out[k].particle_id = particle_id[k];
    out[k].position = Vec2(position[2 * k], position[2 * k + 1]);
    out[k].force = Vec3(force[3 * k], force[3 * k + 1], force[3 * k + 2]);
    out[k].contact_radius = contact_radius[k];
  }
  return out;
}

void write_contact_loads(hid_t frame_group_id, const ContactLoads& loads) {
  const ContactLoadColumns c = ContactLoadColumns::of(loads);
  h5::Handle g = h5::create_group(frame_group_id, ContactLoadColumns::kGroup);
  h5::set_attribute(g.id(), "frame", std::string("substrate frame; force is the load ON the substrate, fz > 0 presses"));
  h5::write_int64(g.id(), ContactLoadColumns::kParticleId, c.particle_id);
  h5::write_doubles(g.id(), ContactLoadColumns::kPosition, c.position, c.size(), 2, "m");
  h5::write_doubles(g.id(), ContactLoadColumns::kForce, c.force, c.size(), 3, "N");
  h5::write_doubles(g.id(), ContactLoadColumns::kContactRadius, c.contact_radius, c.size(), 1, "m");
  // For display, as /sets/*/display_points: world-like axes with the surface at z = 0, so the
  // glyph of a load that presses points down.
  std::vector<double> display_position, display_force;
  for (const ContactLoad& l : loads) {
    const Vec3 shown = display_vector_of_load(l.force);
    display_position.insert(display_position.end(), {l.position.x(), l.position.y(), 0.0});
    display_force.insert(display_force.end(), {shown.x(), shown.y(), shown.z()});
  }
  h5::write_doubles(g.id(), ContactLoadColumns::kDisplayPosition, display_position, c.size(), 3, "m");
  h5::write_doubles(g.id(), ContactLoadColumns::kDisplayForce, display_force, c.size(), 3, "N");
}

}  // namespace depostress
