#include "dynamics/phi_integrator.h"

#include "common/parallel.h"

#include <cmath>
#include <limits>
#include <sstream>

namespace depostress {

double step_size_factor(double tol, double eps0, double eps_k, int k, int kd, double p) {
  if (eps_k <= 0.0 || eps0 <= 0.0) return std::numeric_limits<double>::infinity();
  return std::pow(tol / eps0, 1.0 / (p * kd)) / std::pow(eps_k / eps0, 1.0 / (p * k));
}

PhiIntegrator::PhiIntegrator(const IntegratorParams& params, bool rotation) : params_(params), rotation_(rotation) {}

StepResult PhiIntegrator::step(ParticleSet& p, double t, double dt, double dt_cap, double travel_cap,
                               const ForceEvaluator& evaluate, ForceBuffers& buf) {
  const int n = static_cast<int>(p.size());
  const double phi = params_.phi;
  // The accepted state stays in `p` (read-only) until the step is accepted; Psi(t) moves into
  // f0_/m0_ by swapping, so no state is copied per step.
  const std::vector<Vec3>& x0 = p.position;
  const std::vector<Vec3>& v0 = p.velocity;
  const std::vector<Vec3>& w0 = p.angular_velocity;
  f0_.swap(buf.force);
  buf.force.resize(n);
  if (rotation_) m0_.swap(buf.moment), buf.moment.resize(n);
  xk_.resize(n), vk_.resize(n), wk_.resize(n);
  err_num_.resize(n), err_den_.resize(n), too_far_.resize(n);

  StepResult result;
  const bool clipped = dt_cap < dt;
  double h = std::min(dt, dt_cap);
  for (;;) {
    // Without moments the angular velocities never change: evaluate with the accepted ones.
    const std::vector<Vec3>& w_iter = rotation_ ? wk_ : w0;
    double eps0 = 0.0, eps = 0.0;
    int k = 1;
    bool converged = false;
    for (; k <= params_.kd; ++k) {
      // (30): forces at the previous iterate; K = 1 uses Psi(t) as the first guess of Psi(t+Dt).
      const std::vector<Vec3>* fk = &f0_;
      const std::vector<Vec3>* mk = &m0_;
      if (k > 1) {
        evaluate(StateRef{xk_, vk_, w_iter}, t + h, h, buf);
        ++result.evaluations;
        fk = &buf.force;
        mk = &buf.moment;
      }
#pragma omp parallel for schedule(static) if(n >= parallel_threshold())
      for (int i = 0; i < n; ++i) {
        const Vec3 v_new = v0[i] + (h * p.inv_mass[i]) * (phi * (*fk)[i] + (1.0 - phi) * f0_[i]);   // (26)
        const Vec3 x_new = x0[i] + h * (phi * v_new + (1.0 - phi) * v0[i]);                       // (27)
        err_num_[i] = (x_new - (k == 1 ? x0[i] : xk_[i])).norm();  // the 0th iterate is r(t)
        err_den_[i] = (x_new - x0[i]).norm();
        too_far_[i] = err_den_[i] > std::min(travel_cap, params_.max_travel * p.radius[i]);
        xk_[i] = x_new;
        vk_[i] = v_new;
      }
      if (rotation_) {
#pragma omp parallel for schedule(static) if(n >= parallel_threshold())
        for (int i = 0; i < n; ++i)
          wk_[i] = w0[i] + (h * p.inv_inertia[i]) * (phi * (*mk)[i] + (1.0 - phi) * m0_[i]);
      }
      // Serial sums: the error (and so every decision on Dt) is identical for any thread count.
      double num = 0.0, den = 0.0;
      bool jumped = false;
      for (int i = 0; i < n; ++i) num += err_num_[i], den += err_den_[i], jumped |= too_far_[i] != 0;
      eps = den > 0.0 ? num / den : (num > 0.0 ? 1.0 : 0.0);
      if (!std::isfinite(eps)) fail_non_finite(p, t, h, buf);
      if (k == 1) eps0 = eps;
      if (jumped) break;  // an iterate left the region the step can trust: restart smaller
      if (eps <= params_.tol) {
        converged = true;
        break;
      }
    }
    if (converged) {
      const double factor = step_size_factor(params_.tol, eps0, eps, k, params_.kd, params_.p);
      result.dt_used = h;
      result.iterations = k;
      result.error = eps;
      double next = std::isinf(factor) ? params_.dt_lim : factor * h;
      // A step shortened to land on an output frame should not shrink the next one.
      if (clipped) next = std::max(next, dt);
      result.dt_next = std::min(next, params_.dt_lim);
      break;
    }
    // Not converged within K_d: restart from t with Phi_Kd Dt (< 1 since eps > TOL); a jump
    // beyond the travel limit halves the step.
    const bool jumped = k <= params_.kd;
    const double factor = step_size_factor(params_.tol, eps0, eps, params_.kd, params_.kd, params_.p);
    h *= jumped ? 0.5 : std::min(factor, 0.9);
    ++result.restarts;
    if (h < params_.dt_min) {
      double f_max = 0.0;
      int i_max = 0;
      for (int i = 0; i < n; ++i)
        if (f0_[i].norm() > f_max) f_max = f0_[i].norm(), i_max = i;
      std::ostringstream m;
      m << "the phi-scheme did not converge: at t = " << t << " s the step size fell to " << h
        << " s (below integrator.dt_min = " << params_.dt_min << " s) after " << result.restarts
        << " restarts; last fixed-point error " << eps << " (tol " << params_.tol << ")"
        << (jumped ? ", an iterate moved a particle beyond the travel limit" : "") << "; largest force "
        << f_max << " N on particle " << p.id[i_max] << " at (" << x0[i_max].transpose()
        << ") m. Try a smaller dt_lim, a larger kd, or softer contact parameters.";
      throw NumericalError(m.str());
    }
  }
  p.position.swap(xk_);
  p.velocity.swap(vk_);
  if (rotation_) p.angular_velocity.swap(wk_);
  return result;
}

void PhiIntegrator::fail_non_finite(const ParticleSet& p, double t, double dt, const ForceBuffers& buf) const {
  std::ostringstream m;
  m << "non-finite state or force at t = " << t << " s, dt = " << dt << " s:";
  int shown = 0;
  for (std::size_t i = 0; i < p.size() && shown < 5; ++i) {
    const bool bad = !xk_[i].allFinite() || !vk_[i].allFinite() || !buf.force[i].allFinite() || !f0_[i].allFinite();
    if (!bad) continue;
    m << " particle " << p.id[i] << " (x = " << p.position[i].transpose() << ", force at step start = "
      << f0_[i].transpose() << ");";
    ++shown;
  }
  if (shown == 0) m << " the fixed-point error itself is not finite;";
  m << " check the scene's parameters (e.g. overlapping initial particles or extreme stiffness)";
  throw NumericalError(m.str());
}

}  // namespace depostress
