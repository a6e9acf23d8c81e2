#include "estimate.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace depostress::fem {

namespace {
constexpr int kComponents = 6;
double component(const Stress& s, int c) { return (&s.xx)[c]; }
double& component(Stress& s, int c) { return (&s.xx)[c]; }
}  // namespace

EstimatedSet richardson_estimate(const std::vector<std::vector<Stress>>& v, double scale) {
  EstimatedSet out;
  const std::size_t levels = v.size(), n = v.empty() ? 0 : v.back().size();
  out.value = levels ? v.back() : std::vector<Stress>{};
  out.dev_value.resize(n);
  for (std::size_t i = 0; i < n; ++i) out.dev_value[i] = deviatoric_norm(out.value[i]);
  out.error.assign(n, Stress{});
  out.dev_error.assign(n, 0.0);
  if (levels < 2) {
    const double inf = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < n; ++i) {
      for (int c = 0; c < kComponents; ++c) component(out.error[i], c) = inf;
      out.dev_error[i] = inf;
    }
    out.max_relative_error = inf;
    return out;
  }
  const auto& fine = v[levels - 1];
  const auto& mid = v[levels - 2];
  auto dev = [](const Stress& s) { return deviatoric_norm(s); };
  double p = 1.0, fs = 3.0;
  if (levels >= 3) {
    const auto& coarse = v[levels - 3];
    double d1 = 0.0, d2 = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      for (int c = 0; c < kComponents; ++c) {
        d1 = std::max(d1, std::abs(component(mid[i], c) - component(coarse[i], c)));
        d2 = std::max(d2, std::abs(component(fine[i], c) - component(mid[i], c)));
      }
      d1 = std::max(d1, std::abs(dev(mid[i]) - dev(coarse[i])));
      d2 = std::max(d2, std::abs(dev(fine[i]) - dev(mid[i])));
    }
    p = d2 > 0.0 && d1 > 0.0 ? std::clamp(std::log2(d1 / d2), 0.5, 2.0) : 2.0;
    fs = 1.25;
    out.order_observed = true;
  }
  out.order = p;
  const double r_p = std::pow(2.0, p), factor = fs / (r_p - 1.0);
  auto estimate = [&](double q_fine, double q_mid, double q_coarse, bool have_coarse) {
    double e = std::abs(q_fine - q_mid);
    if (have_coarse) e = std::max(e, std::abs(q_mid - q_coarse) / r_p);
    return factor * e;
  };
  const bool three = levels >= 3;
  double worst = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    double point_worst = 0.0;
    for (int c = 0; c < kComponents; ++c) {
      const double e = estimate(component(fine[i], c), component(mid[i], c), three ? component(v[levels - 3][i], c) : 0.0, three);
      component(out.error[i], c) = e;
      point_worst = std::max(point_worst, e);
    }
    out.dev_error[i] = estimate(dev(fine[i]), dev(mid[i]), three ? dev(v[levels - 3][i]) : 0.0, three);
    point_worst = std::max(point_worst, out.dev_error[i]);
    worst = std::max(worst, point_worst);
  }
  out.max_relative_error = scale > 0 ? worst / scale : worst;
  return out;
}

}  // namespace depostress::fem
