// Statistics over M realizations (Fig. 4, step 5): running mean, standard deviation and max of a
// scalar or of a field, by Welford's update (stable, one pass, realizations added one by one).
#pragma once

#include "common/archive.h"

#include <cmath>
#include <cstddef>
#include <limits>
#include <vector>

namespace depostress {

// The 97.5 % quantile of Student's t with `dof` degrees of freedom: the half-width of a 95 % band
// of a mean of M = dof + 1 samples is t * s / sqrt(M). Table for dof <= 30 (4 decimals), the
// Cornish-Fisher expansion beyond (error < 1e-4 there).
inline double student_t_975(int dof) {
  static constexpr double table[] = {12.7062, 4.3027, 3.1824, 2.7764, 2.5706, 2.4469, 2.3646, 2.3060, 2.2622, 2.2281,
                                     2.2010,  2.1788, 2.1604, 2.1448, 2.1314, 2.1199, 2.1098, 2.1009, 2.0930, 2.0860,
                                     2.0796,  2.0739, 2.0687, 2.0639, 2.0595, 2.0555, 2.0518, 2.0484, 2.0452, 2.0423};
  if (dof < 1) return std::numeric_limits<double>::infinity();
  if (dof <= 30) return table[dof - 1];
  const double z = 1.959963984540054, n = dof, z3 = z * z * z, z5 = z3 * z * z, z7 = z5 * z * z;
  return z + (z3 + z) / (4 * n) + (5 * z5 + 16 * z3 + 3 * z) / (96 * n * n) +
         (3 * z7 + 19 * z5 + 17 * z3 - 15 * z) / (384 * n * n * n);
}

class FieldStatistics {
 public:
  explicit FieldStatistics(std::size_t n = 0) { reset(n); }
  void reset(std::size_t n) {
    count_ = 0;
    mean_.assign(n, 0.0), m2_.assign(n, 0.0), max_.assign(n, -std::numeric_limits<double>::infinity());
  }
  void add(const std::vector<double>& sample) {
    if (mean_.empty()) reset(sample.size());
    ++count_;
    for (std::size_t i = 0; i < sample.size(); ++i) {
      const double delta = sample[i] - mean_[i];
      mean_[i] += delta / static_cast<double>(count_);
      m2_[i] += delta * (sample[i] - mean_[i]);
      if (sample[i] > max_[i]) max_[i] = sample[i];
    }
  }
  std::size_t count() const { return count_; }
  const std::vector<double>& mean() const { return mean_; }
  const std::vector<double>& max() const { return max_; }
  // Sample standard deviation (M - 1 in the denominator); 0 for a single realization.
  std::vector<double> stddev() const {
    std::vector<double> s(mean_.size(), 0.0);
    if (count_ < 2) return s;
    for (std::size_t i = 0; i < s.size(); ++i) s[i] = std::sqrt(m2_[i] / static_cast<double>(count_ - 1));
    return s;
  }

  // The running sums, bit for bit (checkpoints).
  void save_state(ArchiveWriter& a) const {
    a.put<std::uint64_t>(count_), a.put_vector(mean_), a.put_vector(m2_), a.put_vector(max_);
  }
  void load_state(ArchiveReader& a) {
    count_ = a.get<std::uint64_t>(), a.get_vector(mean_), a.get_vector(m2_), a.get_vector(max_);
  }

 private:
  std::size_t count_ = 0;
  std::vector<double> mean_, m2_, max_;
};

}  // namespace depostress
