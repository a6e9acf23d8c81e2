// Linked-cell neighbour lists with a Verlet skin. Half pair list in CSR form (j > i per row, rows
// sorted by partner) with the row of each candidate, for flat loops over the candidates;
// a wall candidate list holds the particles that can touch the substrate before the next rebuild.
// Rebuild rule: any particle moved more than skin/2 since the build, or the surface did.
#pragma once

#include "common/types.h"

#include <cstdint>
#include <vector>

namespace depostress {

class NeighborList {
 public:
  // `pair_range_extra`: candidates are pairs with d < R_i + R_j + skin, or d < extra_cutoff + skin
  // when a longer-ranged pair law (near field) is on (pass 0 otherwise).
  void build(const std::vector<Vec3>& x, const std::vector<double>& radius, double skin, double extra_cutoff,
             double surface_z);
  // Largest displacement of any particle since the build [m] (a max is exact, so any thread
  // split gives the same value).
  double max_displacement(const std::vector<Vec3>& x) const;

  // True when the lists may miss a contact within the coming step: `moved` = max_displacement,
  // `margin` [m] = how far a particle may still move before the next check (about
  // 1.5 |v|max dt), so the lists stay valid through every iterate of the coming step.
  bool needs_rebuild(std::size_t n_particles, double moved, double surface_z, double margin) const;

  // How far every particle may still move before the lists can miss a contact: skin/2 minus
  // the largest displacement since the build.
  double travel_allowance(double moved) const { return 0.5 * skin_ - moved; }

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

 private:
  std::vector<int> row_start_, col_, row_of_;
  std::vector<double> touch2_;
  std::vector<int> wall_;
  std::vector<Vec3> x_build_;
  double surface_build_ = 0.0;
  double skin_ = 0.0;
  // scratch reused across builds
  std::vector<int> cell_start_, cell_items_, cell_of_;
  std::vector<Vec3> cell_pos_;
  std::vector<double> cell_rad_;
};

}  // namespace depostress
