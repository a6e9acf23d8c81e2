// The pure per-set metrics of `compare` (compare.h): FEM against the half-space patch and point
// superpositions, and against the run's own model.
#include "compare.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace depostress::fem {

SetMetrics compare_metrics(const std::vector<double>& fem, const std::vector<double>& fem_err,
                           const std::vector<double>& patch, const std::vector<double>& point) {
  SetMetrics m;
  const std::size_t n = fem.size();
  for (std::size_t i = 0; i < n; ++i)
    m.peak_fem = std::max(m.peak_fem, fem[i]), m.peak_patch = std::max(m.peak_patch, patch[i]),
    m.peak_point = std::max(m.peak_point, point[i]);
  const double floor = std::max(0.01 * m.peak_patch, std::numeric_limits<double>::min());
  m.rel_finite_depth.resize(n), m.rel_near_field.resize(n), m.unresolved.resize(n);
  double sum_fd = 0, sum_nf = 0;
  int resolved = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double ref = std::max(patch[i], floor);
    const double diff = std::abs(fem[i] - patch[i]);
    m.fe_error = std::max(m.fe_error, m.peak_fem > 0 ? fem_err[i] / m.peak_fem : fem_err[i]);
    m.rel_near_field[i] = std::abs(point[i] - patch[i]) / ref;
    m.near_field_max = std::max(m.near_field_max, m.rel_near_field[i]);
    sum_nf += m.rel_near_field[i];
    m.unresolved[i] = fem_err[i] > diff / 3.0;
    if (m.unresolved[i]) {
      m.rel_finite_depth[i] = std::numeric_limits<double>::quiet_NaN();
      ++m.n_unresolved;
      continue;
    }
    m.rel_finite_depth[i] = diff / ref;
    m.finite_depth_max = std::max(m.finite_depth_max, m.rel_finite_depth[i]);
    sum_fd += m.rel_finite_depth[i];
    ++resolved;
  }
  m.finite_depth_mean = resolved ? sum_fd / resolved : std::numeric_limits<double>::quiet_NaN();
  if (!resolved) m.finite_depth_max = std::numeric_limits<double>::quiet_NaN();
  m.near_field_mean = n ? sum_nf / n : 0.0;
  return m;
}

ModelMetrics model_metrics(const std::vector<double>& fem, const std::vector<double>& fem_err,
                           const std::vector<double>& model) {
  ModelMetrics m;
  const std::size_t n = fem.size();
  double peak_fem = 0.0;
  for (std::size_t i = 0; i < n; ++i) m.peak_model = std::max(m.peak_model, model[i]), peak_fem = std::max(peak_fem, fem[i]);
  const double floor = std::max(0.01 * m.peak_model, std::numeric_limits<double>::min());
  m.rel_model.resize(n), m.beyond.resize(n);
  double sum = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const double diff = std::abs(fem[i] - model[i]);
    m.rel_model[i] = diff / std::max(model[i], floor);
    m.max = std::max(m.max, m.rel_model[i]);
    sum += m.rel_model[i];
    m.peak_relative = std::max(m.peak_relative, peak_fem > 0 ? diff / peak_fem : diff);
    m.beyond[i] = diff > fem_err[i];
    m.n_beyond += m.beyond[i];
  }
  m.mean = n ? sum / n : 0.0;
  return m;
}

}  // namespace depostress::fem
