#include "pipeline/frame_stress.h"

#include "substrate/volume_metric.h"

#include <algorithm>

namespace depostress {

namespace {
void finish_set(SetStress& s) {
  s.derived = derive_fields(s.tensor);
  for (double v : s.derived.dev_norm) s.peak_dev_norm = std::max(s.peak_dev_norm, v);
}
}  // namespace

StressEvaluator::StressEvaluator(std::vector<EvaluationSet> sets, std::optional<BoxZone> volume, double nu,
                                 PlaneMethod method, double fft_correction_radius)
    : sets_(std::move(sets)), volume_(volume), nu_(nu), method_(method), correction_radius_(fft_correction_radius) {
  fft_.resize(sets_.size());
}

StressEvaluator::~StressEvaluator() = default;

bool StressEvaluator::auto_uses_fft(std::size_t n_loads, std::size_t n_points) {
  // Below this much work the direct sum is already cheap (and exact).
  return n_loads >= 16 && n_points >= 1024;
}

FrameStress StressEvaluator::evaluate(const ContactLoads& loads) {
  FrameStress fs;
  fs.sets.reserve(sets_.size());
  for (std::size_t k = 0; k < sets_.size(); ++k) {
    const EvaluationSet& set = sets_[k];
    SetStress s;
    const bool plane = set.kind == SetKind::Plane && set.nx >= 4 && set.ny >= 4;
    const bool fft = plane && (method_ == PlaneMethod::Fft ||
                               (method_ == PlaneMethod::Auto && auto_uses_fft(loads.size(), set.points.size())));
    if (fft) {
      if (!fft_[k]) {
        const Vec3& p0 = set.points.front();
        const double hx = set.points[1].x() - p0.x();
        const double hy = set.points[static_cast<std::size_t>(set.nx)].y() - p0.y();
        fft_[k] = std::make_unique<FftPlane>(PlaneGrid{p0.x(), p0.y(), hx, hy, set.nx, set.ny, set.depth}, nu_,
                                             correction_radius_);
      }
      s.tensor = fft_[k]->evaluate(loads);
    } else {
      s.tensor = superpose_point_loads(loads, set.points, nu_);
    }
    finish_set(s);
    fs.sets.push_back(std::move(s));
  }
  if (volume_) fs.volume_metric = volume_metric(loads, *volume_, nu_);
  return fs;
}

FrameStress evaluate_frame_stress(const ContactLoads& loads, const std::vector<EvaluationSet>& sets,
                                  const std::optional<BoxZone>& volume, double nu) {
  FrameStress fs;
  fs.sets.reserve(sets.size());
  for (const EvaluationSet& set : sets) {
    SetStress s;
    s.tensor = superpose_point_loads(loads, set.points, nu);
    finish_set(s);
    fs.sets.push_back(std::move(s));
  }
  if (volume) fs.volume_metric = volume_metric(loads, *volume, nu);
  return fs;
}

}  // namespace depostress
