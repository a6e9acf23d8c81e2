#include "neighbors/neighbor_list.h"

#include "common/parallel.h"
#include "common/paged_vector.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <omp.h>

namespace depostress {

void NeighborList::build(const std::vector<Vec3>& x, const std::vector<double>& radius, double skin,
                         double extra_cutoff, double surface_z) {
  const std::size_t n = x.size();
  const std::size_t previous_pairs = col_.size();  // sizes the pair buffers below
  skin_ = skin;
  x_build_ = x;
  surface_build_ = surface_z;
  row_start_.assign(n + 1, 0);
  col_.clear();
  row_of_.clear();
  wall_.clear();
  touch2_.clear();
  if (n == 0) return;

  double r_max = 0.0;
  Vec3 lo = x[0], hi = x[0];
  for (std::size_t i = 0; i < n; ++i) {
    r_max = std::max(r_max, radius[i]);
    lo = lo.cwiseMin(x[i]);
    hi = hi.cwiseMax(x[i]);
  }
  // Cell edge >= the largest candidate distance, so the 27 surrounding cells hold every candidate.
  double h = std::max(2.0 * r_max, extra_cutoff) + skin;
  const Vec3 extent = (hi - lo).cwiseMax(Vec3::Constant(1e-12));
  // Keep the cell count O(N) even for a scattered cloud.
  const double max_cells = 8.0 * static_cast<double>(n) + 1000.0;
  while ((std::floor(extent.x() / h) + 1) * (std::floor(extent.y() / h) + 1) * (std::floor(extent.z() / h) + 1) >
         max_cells)
    h *= 1.26;
  const int nx = static_cast<int>(extent.x() / h) + 1;
  const int ny = static_cast<int>(extent.y() / h) + 1;
  const int nz = static_cast<int>(extent.z() / h) + 1;
  const std::size_t n_cells = static_cast<std::size_t>(nx) * ny * nz;

  const double inv_h = 1.0 / h;
  auto cell_coord = [&](const Vec3& p, int axis, int nmax) {
    return std::min(nmax - 1, static_cast<int>((p[axis] - lo[axis]) * inv_h));
  };
  cell_of_.resize(n);
  cell_start_.assign(n_cells + 1, 0);
  for (std::size_t i = 0; i < n; ++i) {
    const int c = (cell_coord(x[i], 2, nz) * ny + cell_coord(x[i], 1, ny)) * nx + cell_coord(x[i], 0, nx);
    cell_of_[i] = c;
    ++cell_start_[c + 1];
  }
  for (std::size_t c = 0; c < n_cells; ++c) cell_start_[c + 1] += cell_start_[c];
  cell_items_.resize(n);
  cell_pos_.resize(n);
  cell_rad_.resize(n);
  {
    std::vector<int> fill(cell_start_.begin(), cell_start_.end() - 1);
    for (std::size_t i = 0; i < n; ++i) {
      const int m = fill[cell_of_[i]]++;
      cell_items_[m] = static_cast<int>(i);
      cell_pos_[m] = x[i];  // contiguous copies: the distance checks stream through memory
      cell_rad_[m] = radius[i];
    }
  }

  // Half-shell stencil: each particle is tested against the particles after it in its own cell
  // and against the 13 neighbour cells that come after its cell in memory, so every pair is
  // tested once. The hits go to (lo, hi) buffers (branch-free append: write always, advance on
  // a hit; the distance test is a coin flip, so branches here mispredict constantly), then into
  // rows by a counting sort. Threads sweep slabs of z-layers with about equal particle counts,
  // each into its own buffers; the rows do not depend on the order the pairs were found in.
  const int n_threads = n >= static_cast<std::size_t>(parallel_threshold()) ? std::max(1, omp_get_max_threads()) : 1;
  if (static_cast<int>(pair_lo_.size()) < n_threads) pair_lo_.resize(n_threads), pair_hi_.resize(n_threads);
  std::vector<std::size_t> found(static_cast<std::size_t>(n_threads), 0);
  // Each thread's buffers start at its share of 5/4 of the previous build's pairs (at least 2 per
  // particle: the RSA packing's ~1.7) and grow in the sweep if a slab holds more: the worst case
  // of 8 per particle, held between builds, was 64 B per particle that a landed pile of ~2.4
  // candidates per particle never used.
  const std::size_t share = (std::max(previous_pairs, 2 * n) * 5 / 4) / static_cast<std::size_t>(n_threads) + 1024;
  const std::size_t layer = static_cast<std::size_t>(nx) * ny;
  auto sweep = [&](int t) {
    // Thread q's slab starts at the first z-layer whose particles start at or beyond q n / n_threads.
    auto first_layer = [&](int q) {
      if (q == n_threads) return nz;
      const std::size_t target = n * static_cast<std::size_t>(q) / n_threads;
      int z = 0;
      while (z < nz && static_cast<std::size_t>(cell_start_[z * layer]) < target) ++z;
      return z;
    };
    const int z_begin = first_layer(t), z_end = first_layer(t + 1);
    auto& lo_buf = pair_lo_[t];
    auto& hi_buf = pair_hi_[t];
    if (lo_buf.size() < share) lo_buf.resize(share), hi_buf.resize(share);
    std::size_t hits = 0;
    for (int z = z_begin; z < z_end; ++z)
      for (int y = 0; y < ny; ++y)
        for (int cx = 0; cx < nx; ++cx) {
          const int row = (z * ny + y) * nx;
          const int c = row + cx;
          if (cell_start_[c] == cell_start_[c + 1]) continue;
          // Forward ranges (contiguous along x): the rest of this cell and the next one along x
          // (filled in per particle below), the row y + 1 and the three rows of z + 1.
          int first[5], last[5], ranges = 1;
          last[0] = cell_start_[row + std::min(cx + 1, nx - 1) + 1];
          std::size_t span = static_cast<std::size_t>(last[0] - cell_start_[c]);
          auto add_row = [&](int zz, int yy) {
            const int r = (zz * ny + yy) * nx;
            first[ranges] = cell_start_[r + std::max(cx - 1, 0)];
            last[ranges] = cell_start_[r + std::min(cx + 1, nx - 1) + 1];
            span += static_cast<std::size_t>(last[ranges] - first[ranges]);
            ++ranges;
          };
          if (y + 1 < ny) add_row(z, y + 1);
          if (z + 1 < nz)
            for (int yy = std::max(y - 1, 0); yy <= std::min(y + 1, ny - 1); ++yy) add_row(z + 1, yy);
          const std::size_t in_cell = static_cast<std::size_t>(cell_start_[c + 1] - cell_start_[c]);
          if (hits + in_cell * span > lo_buf.size())
            lo_buf.resize(2 * (hits + in_cell * span)), hi_buf.resize(2 * (hits + in_cell * span));
          int* const lo_out = lo_buf.data();
          int* const hi_out = hi_buf.data();
          for (int ma = cell_start_[c]; ma < cell_start_[c + 1]; ++ma) {
            const int i = cell_items_[ma];
            const Vec3 xi = cell_pos_[ma];
            const double ri = cell_rad_[ma];
            first[0] = ma + 1;
            for (int r = 0; r < ranges; ++r)
              for (int m = first[r]; m < last[r]; ++m) {
                const int j = cell_items_[m];
                const double reach = std::max(ri + cell_rad_[m], extra_cutoff) + skin;
                const Vec3& xm = cell_pos_[m];
                const double dx = xm.x() - xi.x(), dy = xm.y() - xi.y(), dz = xm.z() - xi.z();
                lo_out[hits] = std::min(i, j);
                hi_out[hits] = std::max(i, j);
                hits += dx * dx + dy * dy + dz * dz < reach * reach;
              }
          }
        }
    found[t] = hits;
  };
  if (n_threads == 1) {
    sweep(0);
  } else {
    // Every slab is swept even if the runtime grants fewer threads than asked for.
#pragma omp parallel num_threads(n_threads)
    for (int t = omp_get_thread_num(); t < n_threads; t += omp_get_num_threads()) sweep(t);
  }

  // Rows by a counting sort on the lower index; partners sorted within each row (a layout
  // independent of the cell traversal; rows hold a few entries: insertion sort).
  std::size_t n_found = 0;
  for (int t = 0; t < n_threads; ++t) {
    n_found += found[t];
    for (std::size_t e = 0; e < found[t]; ++e) ++row_start_[pair_lo_[t][e] + 1];
  }
  for (std::size_t i = 0; i < n; ++i) row_start_[i + 1] += row_start_[i];
  size_scratch(col_, n_found);
  {
    std::vector<int> fill(row_start_.begin(), row_start_.end() - 1);
    for (int t = 0; t < n_threads; ++t)
      for (std::size_t e = 0; e < found[t]; ++e) col_[fill[pair_lo_[t][e]]++] = pair_hi_[t][e];
  }
  size_scratch(row_of_, col_.size());
  size_scratch(touch2_, col_.size());
  const long n_rows = static_cast<long>(n);
#pragma omp parallel for schedule(static) if (n_threads > 1)
  for (long i = 0; i < n_rows; ++i) {
    int* const row_out = col_.data() + row_start_[i];
    const int hits = row_start_[i + 1] - row_start_[i];
    for (int a = 1; a < hits; ++a) {
      const int v = row_out[a];
      int b = a;
      for (; b > 0 && row_out[b - 1] > v; --b) row_out[b] = row_out[b - 1];
      row_out[b] = v;
    }
    for (int k = row_start_[i]; k < row_start_[i + 1]; ++k) {
      row_of_[k] = static_cast<int>(i);
      const double rsum = radius[i] + radius[col_[k]];
      touch2_[k] = rsum * rsum;
    }
  }
  wall_gap_.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double gap = x[i].z() - radius[i] - surface_z;
    if (gap < skin) wall_.push_back(static_cast<int>(i));
    wall_gap_[i] = gap < skin ? std::numeric_limits<double>::infinity() : gap;
  }

}

NeighborList::DriftPart NeighborList::drift_part(const Vec3* x, long begin, long end) const {
  constexpr double kBig = std::numeric_limits<double>::max();
  double lo_x = kBig, lo_y = kBig, lo_z = kBig, hi_x = -kBig, hi_y = -kBig, hi_z = -kBig, max_sq = 0.0;
  double clearance = std::numeric_limits<double>::infinity();
  end = std::min(end, static_cast<long>(x_build_.size()));
  for (long i = begin; i < end; ++i) {
    const Vec3 d = x[i] - x_build_[i];
    lo_x = std::min(lo_x, d.x()), lo_y = std::min(lo_y, d.y()), lo_z = std::min(lo_z, d.z());
    hi_x = std::max(hi_x, d.x()), hi_y = std::max(hi_y, d.y()), hi_z = std::max(hi_z, d.z());
    max_sq = std::max(max_sq, d.squaredNorm());
    clearance = std::min(clearance, wall_gap_[i] + d.z());  // wall candidates: infinite
  }
  return {{lo_x, lo_y, lo_z}, {hi_x, hi_y, hi_z}, max_sq, clearance};
}

NeighborList::Drift NeighborList::drift_of(const DriftPart* parts, long n_parts) {
  if (n_parts == 0) return {};
  DriftPart all = parts[0];
  for (long b = 1; b < n_parts; ++b) {
    const DriftPart& p = parts[b];
    for (int c = 0; c < 3; ++c) all.lo[c] = std::min(all.lo[c], p.lo[c]), all.hi[c] = std::max(all.hi[c], p.hi[c]);
    all.max_sq = std::max(all.max_sq, p.max_sq);
    all.clearance = std::min(all.clearance, p.clearance);
  }
  const double dx = all.hi[0] - all.lo[0], dy = all.hi[1] - all.lo[1], dz = all.hi[2] - all.lo[2];
  const double box = std::sqrt(dx * dx + dy * dy + dz * dz);
  return {std::min(box, 2.0 * std::sqrt(all.max_sq)), all.clearance};
}

// Blocks in parallel (common/parallel.h), then their extremes.
NeighborList::Drift NeighborList::drift(const std::vector<Vec3>& x) const {
  const long n = static_cast<long>(std::min(x.size(), x_build_.size()));
  std::vector<DriftPart> parts(static_cast<std::size_t>(n_blocks(n)));
  for_blocks(n, [&](int b, int begin, int end) {
    parts[b] = drift_part(x.data(), begin, end);
    return 0;
  });
  return drift_of(parts.data(), static_cast<long>(parts.size()));
}

bool NeighborList::needs_rebuild(std::size_t n_particles, const Drift& d, double surface_z, double margin) const {
  if (n_particles != x_build_.size()) return true;
  return d.spread + 2.0 * margin >= skin_ || d.wall_clearance - std::abs(surface_z - surface_build_) <= 2.0 * margin;
}

double NeighborList::travel_allowance(const Drift& d, double surface_z, double wall_travel) const {
  return std::min(0.5 * (skin_ - d.spread), d.wall_clearance - std::abs(surface_z - surface_build_) - wall_travel);
}

void NeighborList::account_memory(MemoryAccount& a, const std::string& prefix) const {
  a.add(prefix + ".row_start", row_start_), a.add(prefix + ".col", col_), a.add(prefix + ".row_of", row_of_);
  a.add(prefix + ".touch2", touch2_), a.add(prefix + ".wall_gap", wall_gap_), a.add(prefix + ".wall", wall_);
  a.add(prefix + ".x_build", x_build_), a.add(prefix + ".cell_start", cell_start_);
  a.add(prefix + ".cell_items", cell_items_), a.add(prefix + ".cell_of", cell_of_);
  a.add(prefix + ".cell_pos", cell_pos_), a.add(prefix + ".cell_rad", cell_rad_);
  for (std::size_t t = 0; t < pair_lo_.size(); ++t)
    a.add(prefix + ".pair_lo[" + std::to_string(t) + "]", pair_lo_[t]),
        a.add(prefix + ".pair_hi[" + std::to_string(t) + "]", pair_hi_[t]);
}

void NeighborList::save_state(ArchiveWriter& a) const {
  a.section("neighbor_list");
  a.put_vector(row_start_), a.put_vector(col_), a.put_vector(row_of_), a.put_vector(touch2_);
  a.put_vector(wall_gap_), a.put_vector(wall_), a.put_vector(x_build_);
  a.put(surface_build_), a.put(skin_);
}

void NeighborList::load_state(ArchiveReader& a) {
  a.section("neighbor_list");
  a.get_vector(row_start_), a.get_vector(col_), a.get_vector(row_of_), a.get_vector(touch2_);
  a.get_vector(wall_gap_), a.get_vector(wall_), a.get_vector(x_build_);
  a.get(surface_build_), a.get(skin_);
  if (row_of_.size() != col_.size() || touch2_.size() != col_.size()) a.fail("neighbour lists of different lengths");
}

}  // namespace depostress
