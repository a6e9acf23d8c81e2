#include "dynamics/phi_integrator.h"

#include "common/lane_vec3.h"
#include "common/parallel.h"
#include "common/simd_clones.h"

#include <cmath>
#include <limits>
#include <sstream>

namespace depostress {

namespace {

// Raw views of one fixed-point update (Vec3 arrays as three doubles per particle).
struct UpdateView {
  const double *x0, *v0, *f0, *fk, *inv_mass, *radius;
  const double* x_prev;  // the previous iterate (x0 for the first)
  double *x_new, *v_new;
  double h, phi, travel_cap, max_travel;
};

// (26)-(27) for particles [begin, end), with each particle's share of eps_K (numerator and
// denominator, written to err_num/err_den[i - begin]: one block's scratch) and its travel check;
// returns how many moved beyond min(travel_cap, max_travel R).
// A flat SIMD loop (see dynamics/contact_loops.h for why LaneVec3 and not Eigen).
DEPOSTRESS_SIMD_CLONES int phi_update(const UpdateView u, int begin, int end, double* __restrict err_num,
                                      double* __restrict err_den) {
  const double* __restrict x0 = u.x0;
  const double* __restrict v0 = u.v0;
  const double* __restrict f0 = u.f0;
  const double* __restrict fk = u.fk;
  const double* __restrict inv_mass = u.inv_mass;
  const double* __restrict radius = u.radius;
  const double* x_prev = u.x_prev;  // may be x_new itself (updated in place, same index)
  double* x_new = u.x_new;
  double* __restrict v_new = u.v_new;
  const double h = u.h, phi = u.phi;
  int too_far = 0;
#pragma GCC ivdep
  for (int i = begin; i < end; ++i) {
    const double a = h * inv_mass[i];
    int c3 = 3 * i;
    const LaneVec3 v(v0[c3] + a * (phi * fk[c3] + (1.0 - phi) * f0[c3]),
                     v0[c3 + 1] + a * (phi * fk[c3 + 1] + (1.0 - phi) * f0[c3 + 1]),
                     v0[c3 + 2] + a * (phi * fk[c3 + 2] + (1.0 - phi) * f0[c3 + 2]));  // (26)
    const LaneVec3 x(x0[c3] + h * (phi * v.x() + (1.0 - phi) * v0[c3]),
                     x0[c3 + 1] + h * (phi * v.y() + (1.0 - phi) * v0[c3 + 1]),
                     x0[c3 + 2] + h * (phi * v.z() + (1.0 - phi) * v0[c3 + 2]));  // (27)
    const LaneVec3 prev(x_prev[c3], x_prev[c3 + 1], x_prev[c3 + 2]);
    const LaneVec3 start(x0[c3], x0[c3 + 1], x0[c3 + 2]);
    err_num[i - begin] = (x - prev).norm();
    const double moved = (x - start).norm();
    err_den[i - begin] = moved;
    too_far += moved > std::min(u.travel_cap, u.max_travel * radius[i]) ? 1 : 0;
    x_new[c3] = x.x(), x_new[c3 + 1] = x.y(), x_new[c3 + 2] = x.z();
    v_new[c3] = v.x(), v_new[c3 + 1] = v.y(), v_new[c3 + 2] = v.z();
  }
  return too_far;
}


// (26) for the angular velocities of particles [begin, end): w = w0 + h J^-1 (phi M_k + (1 - phi) M_0).
DEPOSTRESS_SIMD_CLONES void spin_update(const double* __restrict w0, const double* __restrict m0,
                                        const double* __restrict mk, const double* __restrict inv_inertia,
                                        double* __restrict w_new, double h, double phi, int begin, int end) {
#pragma GCC ivdep
  for (int i = begin; i < end; ++i) {
    const double a = h * inv_inertia[i];
    const int c = 3 * i;
    w_new[c] = w0[c] + a * (phi * mk[c] + (1.0 - phi) * m0[c]);
    w_new[c + 1] = w0[c + 1] + a * (phi * mk[c + 1] + (1.0 - phi) * m0[c + 1]);
    w_new[c + 2] = w0[c + 2] + a * (phi * mk[c + 2] + (1.0 - phi) * m0[c + 2]);
  }
}

}  // namespace

double step_size_factor(double tol, double eps0, double eps_k, int k, int kd, double p) {
  if (eps_k <= 0.0 || eps0 <= 0.0) return std::numeric_limits<double>::infinity();
  return std::pow(tol / eps0, 1.0 / (p * kd)) / std::pow(eps_k / eps0, 1.0 / (p * k));
}

PhiIntegrator::PhiIntegrator(const IntegratorParams& params, bool rotation) : params_(params), rotation_(rotation) {}

StepResult PhiIntegrator::step(ParticleSet& p, double t, double dt, double dt_cap, double travel_cap,
                               const ForceEvaluator& evaluate, ForceLoads& buf) {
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
  block_num_.resize(n_blocks(n)), block_den_.resize(n_blocks(n));

  StepResult result;
  const bool clipped = dt_cap < dt;
  double h = std::min(dt, dt_cap);
  // Psi(t) came with the proposed step dt, and friction (11)-(12) and the rotational bond (17)
  // scale with the step: when the step taken is another (clipped to a frame, or restarted), Psi(t)
  // is evaluated again with it, so that both ends of the trapezoidal rule use one Dt.
  double f0_dt = dt;
  const auto reevaluate_start = [&] {
    const StateRef start{x0, v0, w0};
    for_blocks(n, [&](int, int begin, int end) {
      evaluate.body(start, begin, end, buf);
      return 0;
    });
    evaluate.contacts(start, t, h, buf);
    ++result.evaluations;
    f0_.swap(buf.force);
    if (rotation_) m0_.swap(buf.moment);
    f0_dt = h;
  };
  for (;;) {
    if (rotation_ && h != f0_dt) reevaluate_start();
    // Without moments the angular velocities never change: evaluate with the accepted ones.
    const std::vector<Vec3>& w_iter = rotation_ ? wk_ : w0;
    double eps0 = 0.0, eps = 0.0;
    int k = 1;
    bool converged = false;
    for (; k <= params_.kd; ++k) {
      // (30): forces at the previous iterate; K = 1 uses Psi(t) as the first guess of Psi(t+Dt).
      const std::vector<Vec3>* fk = k > 1 ? &buf.force : &f0_;
      const std::vector<Vec3>* mk = k > 1 ? &buf.moment : &m0_;
      const UpdateView view{raw(x0), raw(v0), raw(f0_), raw(*fk), p.inv_mass.data(), p.radius.data(),
                            k == 1 ? raw(x0) : raw(xk_), raw(xk_), raw(vk_), h, phi, travel_cap, params_.max_travel};
      // One pass over blocks: the error terms of a block go to scratch in L1 and are summed at
      // once (fixed order within and across blocks: the error, and so every decision on Dt, is
      // identical for any thread count), then the block's spins, then the body forces at the new
      // iterate (fk of this block is consumed by then). For K > 1 the blocks follow the forces at
      // the previous iterate block by block (ForceEvaluator::contacts_then).
      const StateRef next{xk_, vk_, w_iter};
      const bool measuring = k > 1 && evaluate.measure;
      const ForceEvaluator::BlockPass update = [&](int b, int begin, int end) {
        double err_num[kBlock], err_den[kBlock];
        const int far = phi_update(view, begin, end, err_num, err_den);
        block_num_[b] = fixed_order_sum(err_num, end - begin);
        block_den_[b] = fixed_order_sum(err_den, end - begin);
        if (rotation_) spin_update(raw(w0), raw(m0_), raw(*mk), p.inv_inertia.data(), raw(wk_), h, phi, begin, end);
        if (measuring) evaluate.measure(next, b, begin, end);
        evaluate.body(next, begin, end, buf);
        return far;
      };
      int far = 0;
      if (k > 1) {
        far = evaluate.contacts_then(StateRef{xk_, vk_, w_iter}, t + h, h, buf, update);
        ++result.evaluations;
      } else {
        far = for_blocks(n, update);
      }
      const bool jumped = far > 0;
      const double num = fixed_order_sum(block_num_.data(), n_blocks(n));
      const double den = fixed_order_sum(block_den_.data(), n_blocks(n));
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
      result.measured = k > 1 && evaluate.measure;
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

void PhiIntegrator::account_memory(MemoryAccount& a) const {
  a.add("integrator.f0", f0_), a.add("integrator.m0", m0_), a.add("integrator.xk", xk_), a.add("integrator.vk", vk_);
  a.add("integrator.wk", wk_), a.add("integrator.block_num", block_num_), a.add("integrator.block_den", block_den_);
}

void PhiIntegrator::fail_non_finite(const ParticleSet& p, double t, double dt, const ForceLoads& buf) const {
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
