// The layout of run.h5 in one place (docs/user-guide.md "Outputs"): the names of the realization and
// frame groups, and the contact-load record of a frame: its datasets, their shapes and units.
// The writer, the reader (and through it `stress --from` and the FEM comparison) and the
// checkpoints go through these functions only.
#pragma once

#include "common/contact_load.h"
#include "io/hdf5_file.h"

#include <cstdint>
#include <string>
#include <vector>

namespace depostress {

std::string frame_name(int frame);                   // "000042"
std::string frame_group(int frame);                  // "frames/000042" (realization 0)
std::string realization_base(int realization);       // "" for 0, "/realizations/0003" otherwise
std::string frame_path(int realization, int frame);  // realization_base + "/frames/000042"

// The contact loads of a frame as stored: one array per quantity (substrate frame, the load ON
// the substrate, Fz > 0 presses; common/contact_load.h), plus the display copies for ParaView.
struct ContactLoadColumns {
  static constexpr const char* kGroup = "contact_loads";
  std::vector<std::int64_t> particle_id;
  std::vector<double> position;        // x, y per load [m]
  std::vector<double> force;           // fx, fy, fz per load [N]
  std::vector<double> contact_radius;  // a per load [m]

  static ContactLoadColumns of(const ContactLoads& loads);
  ContactLoads loads() const;
  std::size_t size() const { return particle_id.size(); }
};

// Writes frame_group/contact_loads (the record and its display copies).
void write_contact_loads(hid_t frame_group, const ContactLoads& loads);

}  // namespace depostress
