// Linked-cell neighbour lists with a Verlet skin. Half pair list in CSR form (j > i per row, rows
// sorted by partner) with the row of each candidate, for flat loops over the candidates;
// a wall candidate list holds the particles that can touch the substrate before the next rebuild.
// Rebuild rule: see Drift (relative displacements beyond the skin, or a particle or the surface
// coming a skin closer to the other).
#pragma once

#include "common/archive.h"
#include "common/memory_account.h"
#include "common/paged_vector.h"
#include "common/types.h"

#include <cstdint>
#include <limits>
#include <string>
#include <vector>

namespace depostress {

class NeighborList {
 public:
  // `pair_range_extra`: candidates are pairs with d < R_i + R_j + skin, or d < extra_cutoff + skin
  // when a longer-ranged pair law (near field) is on (pass 0 otherwise).
  void build(const std::vector<Vec3>& x, const std::vector<double>& radius, double skin, double extra_cutoff,
             double surface_z);
  // How the particles moved since the build, as far as the lists care. A pair not listed was at
  // least `skin` beyond touching, so it can only touch after the two moved by more than `skin`
  // relative to each other: `spread` bounds |dx_i - dx_j| over all pairs (the smaller of the
  // displacements' bounding-box diagonal and twice the largest displacement). A stream falling
  // as one body has a small spread however far it fell, so it does not force rebuilds the way
  // the classic max |dx| > skin/2 rule does. `wall_clearance` is the smallest gap to the
  // substrate (as it was at the build) of the particles not in the wall list: the list misses
  // none while that gap stays open, however far the particles high above the substrate fell.
  struct Drift {
    double spread = 0.0;                                              // [m]
    double wall_clearance = std::numeric_limits<double>::infinity();  // [m]
  };
  // Min/max reductions only: exact, so any thread split gives the same value.
  Drift drift(const std::vector<Vec3>& x) const;
  // The same scan in parts: the extremes of the displacements of particles [begin, end) (a block
  // of an integrator pass, taken while the block is in cache), then the Drift of all the parts.
  // Extremes are exact, so the parts give drift(x)'s value bit for bit, in any split.
  struct DriftPart {
    double lo[3], hi[3];  // [m] componentwise extremes of x - x_build
    double max_sq;        // [m^2] largest |x - x_build|^2
    double clearance;     // [m] smallest wall gap now (infinite for wall candidates)
  };
  DriftPart drift_part(const Vec3* x, long begin, long end) const;
  static Drift drift_of(const DriftPart* parts, long n_parts);

  // True when the lists may miss a contact within the coming step: `margin` [m] = how far a
  // particle (or the substrate) may still move before the next check (about 1.5 |v|max dt), so
  // the lists stay valid through every iterate of the coming step.
  bool needs_rebuild(std::size_t n_particles, const Drift& d, double surface_z, double margin) const;

  // How far every particle may still move from here before the lists can miss a contact, when
  // the substrate moves `wall_travel` [m] meanwhile.
  double travel_allowance(const Drift& d, double surface_z, double wall_travel) const;

  std::size_t n_pairs() const { return col_.size(); }
  std::size_t n_particles() const { return row_start_.empty() ? 0 : row_start_.size() - 1; }

  // Row i: pair indices k in [row_begin(i), row_end(i)), partner col(k) > i.
  int row_begin(std::size_t i) const { return row_start_[i]; }
  int row_end(std::size_t i) const { return row_start_[i + 1]; }
  int col(int k) const { return col_[k]; }
  // The flat arrays (row of each candidate, partner of each candidate) for the contact loops.
  const int* rows() const { return row_of_.data(); }
  const int* cols() const { return col_.data(); }
  // (R_i + R_j)^2 of each candidate: the touching test (5) reads one array, not two radii.
  const double* touch_distance_sq() const { return touch2_.data(); }

  const std::vector<int>& wall_candidates() const { return wall_; }

  // The lists and their build reference (not the scratch), bit for bit (checkpoints).
  void save_state(ArchiveWriter& a) const;
  void load_state(ArchiveReader& a);
  // Every array's bytes, the build's scratch included, named "<prefix>.<array>".
  void account_memory(MemoryAccount& a, const std::string& prefix) const;

 private:
  std::vector<int> row_start_;
  PagedVector<int> col_, row_of_;  // per candidate (common/paged_vector.h)
  PagedVector<double> touch2_;
  std::vector<double> wall_gap_;  // per particle at the build: gap to the substrate (infinite for wall candidates)
  std::vector<int> wall_;
  std::vector<Vec3> x_build_;
  double surface_build_ = 0.0;
  double skin_ = 0.0;
  // scratch reused across builds
  std::vector<int> cell_start_, cell_items_, cell_of_;
  std::vector<Vec3> cell_pos_;
  std::vector<double> cell_rad_;
  std::vector<PagedVector<int>> pair_lo_, pair_hi_;  // per sweeping thread
};

}  // namespace depostress
