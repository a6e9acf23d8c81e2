// Statistics over M realizations (Fig. 4, step 5): running mean, standard deviation and max of a
// scalar or of a field, by Welford's update (stable, one pass, realizations added one by one).
#pragma once

#include <cmath>
#include <cstddef>
#include <limits>
#include <vector>

namespace depostress {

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

 private:
  std::size_t count_ = 0;
  std::vector<double> mean_, m2_, max_;
};

}  // namespace depostress
