// A frame's contact loads in a checkpoint, as run.h5 stores them (io/run_layout.h): ContactLoad
// itself has padding (Vec2 is 16-byte aligned), so it is archived column by column.
#pragma once

#include "common/archive.h"
#include "io/run_layout.h"

namespace depostress {

inline void put_loads(ArchiveWriter& a, const ContactLoads& loads) {
  const ContactLoadColumns c = ContactLoadColumns::of(loads);
  a.put_vector(c.particle_id), a.put_vector(c.position), a.put_vector(c.force), a.put_vector(c.contact_radius);
}

inline void get_loads(ArchiveReader& a, ContactLoads& loads) {
  ContactLoadColumns c;
  a.get_vector(c.particle_id), a.get_vector(c.position), a.get_vector(c.force), a.get_vector(c.contact_radius);
  if (c.position.size() != 2 * c.size() || c.force.size() != 3 * c.size() || c.contact_radius.size() != c.size())
    a.fail("contact-load columns of different lengths");
  loads = c.loads();
}

}  // namespace depostress
