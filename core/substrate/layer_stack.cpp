#include "substrate/layer_stack.h"

#include "substrate/layer_kernels.h"

#include <Eigen/Dense>

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace depostress {

namespace {

std::string layer_name(std::size_t i) { return "layer " + std::to_string(i + 1); }

void check_material(const std::string& who, double youngs, double poisson) {
  if (!(youngs > 0.0) || !std::isfinite(youngs))
    throw std::invalid_argument(who + ": Young's modulus must be > 0 (got " + std::to_string(youngs) + ")");
  if (!(poisson > -1.0 && poisson < 0.5))
    throw std::invalid_argument(who + ": Poisson ratio must lie in (-1, 0.5) (got " + std::to_string(poisson) + ")");
}

double shear_modulus(double youngs, double poisson) { return youngs / (2.0 * (1.0 + poisson)); }

// Rows of the plane-strain fields of one layer (G = kappa = 1, docs/layer_model.md) on its
// constants (a, b, A, B), at its top face (s = 0) and bottom face (s = t); E = e^{-t}. U and W are
// the displacements, S = g sigma_zz and T = g tau the tractions (g = G / G_surface).
using Row4 = Eigen::RowVector4d;
struct FaceRows {
  Row4 U, W, S, T;
};
FaceRows top_rows(double t, double E, double nu, double g) {
  FaceRows r;
  r.U << 1.0, 0.0, E, E * t;
  r.W << -1.0, 4.0 * nu - 3.0, E, E * (t - 4.0 * nu + 3.0);
  r.S << 2.0 * g, g * (4.0 - 4.0 * nu), 2.0 * g * E, g * E * (2.0 * t + 4.0 - 4.0 * nu);
  r.T << -2.0 * g, g * (4.0 * nu - 2.0), 2.0 * g * E, g * E * (2.0 * t + 2.0 - 4.0 * nu);
  return r;
}
FaceRows bottom_rows(double t, double E, double nu, double g) {
  FaceRows r;
  r.U << E, E * t, 1.0, 0.0;
  r.W << -E, E * (4.0 * nu - 3.0 - t), 1.0, 3.0 - 4.0 * nu;
  r.S << 2.0 * g * E, g * E * (2.0 * t + 4.0 - 4.0 * nu), 2.0 * g, g * (4.0 - 4.0 * nu);
  r.T << -2.0 * g * E, g * E * (4.0 * nu - 2.0 - 2.0 * t), 2.0 * g, g * (2.0 - 4.0 * nu);
  return r;
}
// The half-space base's top face (constants a, b of its decaying solution) as 4-rows with A = B = 0.
FaceRows base_rows(double nu, double g) {
  FaceRows r;
  r.U << 1.0, 0.0, 0.0, 0.0;
  r.W << -1.0, 4.0 * nu - 3.0, 0.0, 0.0;
  r.S << 2.0 * g, g * (4.0 - 4.0 * nu), 0.0, 0.0;
  r.T << -2.0 * g, g * (4.0 * nu - 2.0), 0.0, 0.0;
  return r;
}

// Orthonormal basis of the null space of A (rows independent): the last columns of Q in A^T = QR.
template <int M, int N>
Eigen::Matrix<double, N, N - M> null_space(const Eigen::Matrix<double, M, N>& A) {
  const Eigen::HouseholderQR<Eigen::Matrix<double, N, M>> qr(A.transpose());
  const Eigen::Matrix<double, N, N> Q = qr.householderQ();
  return Q.template rightCols<N - M>();
}

struct Fields {
  double U, W, sxx, szz, syy, tau;
};
Fields fields(const double c[4], double s, double e1, double zeta, double e2, double nu, double g) {
  const double p1 = c[0] + c[1] * s, p2 = c[2] + c[3] * zeta;
  Fields f;
  f.U = p1 * e1 + p2 * e2;
  f.W = (-c[0] + c[1] * (4.0 * nu - 3.0 - s)) * e1 + (c[2] + c[3] * (zeta - 4.0 * nu + 3.0)) * e2;
  f.sxx = g * ((-2.0 * p1 + 4.0 * nu * c[1]) * e1 + (-2.0 * p2 + 4.0 * nu * c[3]) * e2);
  f.szz = g * ((2.0 * p1 + c[1] * (4.0 - 4.0 * nu)) * e1 + (2.0 * p2 + c[3] * (4.0 - 4.0 * nu)) * e2);
  f.syy = g * 4.0 * nu * (c[1] * e1 + c[3] * e2);
  f.tau = g * ((-2.0 * p1 + c[1] * (4.0 * nu - 2.0)) * e1 + (2.0 * p2 + c[3] * (2.0 - 4.0 * nu)) * e2);
  return f;
}

}  // namespace

void LayerStack::validate() const {
  for (std::size_t i = 0; i < layers.size(); ++i) {
    const StackLayer& l = layers[i];
    if (!(l.thickness > 0.0) || !std::isfinite(l.thickness))
      throw std::invalid_argument(layer_name(i) + ": thickness must be > 0 (got " + std::to_string(l.thickness) + ")");
    check_material(layer_name(i), l.youngs, l.poisson);
  }
  if (base == StackBase::HalfSpace) check_material("the half-space base", base_youngs, base_poisson);
  else if (layers.empty()) throw std::invalid_argument("a rigid base needs at least one layer above it");
}

double LayerStack::depth() const {
  double d = 0.0;
  for (const StackLayer& l : layers) d += l.thickness;
  return d;
}

double LayerStack::top_of(std::size_t i) const {
  double d = 0.0;
  for (std::size_t k = 0; k < i && k < layers.size(); ++k) d += layers[k].thickness;
  return d;
}

std::size_t LayerStack::layer_at(double z) const {
  if (!(z >= 0.0)) throw std::invalid_argument("depth must be >= 0 (got " + std::to_string(z) + ")");
  double bottom = 0.0;
  for (std::size_t i = 0; i < layers.size(); ++i) {
    bottom += layers[i].thickness;
    if (z <= bottom) return i;
  }
  if (rigid_base()) {
    if (z <= bottom * (1.0 + 1e-12)) return layers.size() - 1;
    throw std::invalid_argument("depth " + std::to_string(z) + " m lies below the rigid base at " + std::to_string(bottom) +
                                " m");
  }
  return layers.size();
}

double LayerStack::surface_poisson() const { return layers.empty() ? base_poisson : layers.front().poisson; }
double LayerStack::surface_youngs() const { return layers.empty() ? base_youngs : layers.front().youngs; }

int LayerStack::first_shear_free_face() const {
  for (std::size_t i = 0; i < layers.size(); ++i) {
    const bool last = i + 1 == layers.size();
    if (last && base == StackBase::RigidSmooth) return static_cast<int>(i);
    if (last && base == StackBase::RigidBonded) return -1;
    if (layers[i].bottom == LayerInterface::Frictionless) return static_cast<int>(i);
  }
  return -1;
}

std::string LayerStack::describe() const {
  std::ostringstream o;
  o << layers.size() << (layers.size() == 1 ? " layer (" : " layers (");
  for (std::size_t i = 0; i < layers.size(); ++i) {
    const StackLayer& l = layers[i];
    o << (i ? ", " : "") << l.thickness << " m E=" << l.youngs << " nu=" << l.poisson;
    if (i + 1 < layers.size() || base == StackBase::HalfSpace)
      o << (l.bottom == LayerInterface::Bonded ? " bonded" : " frictionless");
  }
  o << ") on ";
  if (base == StackBase::HalfSpace) o << "a half-space E=" << base_youngs << " nu=" << base_poisson;
  else o << (base == StackBase::RigidBonded ? "a bonded rigid base" : "a smooth rigid base");
  return o.str();
}

LayerStack LayerStack::single_layer(double thickness, double youngs, double poisson, bool smooth_base) {
  LayerStack s;
  s.layers.push_back(StackLayer{thickness, youngs, poisson, LayerInterface::Bonded});
  s.base = smooth_base ? StackBase::RigidSmooth : StackBase::RigidBonded;
  return s;
}

StackSolution::StackSolution(const LayerStack& stack, double kappa) : stack_(&stack), kappa_(kappa) {
  if (!(kappa > 0.0)) throw std::invalid_argument("StackSolution: wavenumber must be > 0");
  const std::size_t n = stack.layers.size();
  c_.assign(n + 1, Constants{});
  if (stack.is_single_layer_on_rigid_base()) return;  // layer_radial's closed form (at())
  const double g_surface = shear_modulus(stack.surface_youngs(), stack.surface_poisson());
  auto g_of = [&](std::size_t i) {
    return i < n ? shear_modulus(stack.layers[i].youngs, stack.layers[i].poisson) / g_surface
                 : shear_modulus(stack.base_youngs, stack.base_poisson) / g_surface;
  };
  const bool half_space = stack.base == StackBase::HalfSpace;
  const double nu_b = stack.base_poisson, g_b = half_space ? g_of(n) : 0.0;

  // Plane strain: P[i] (4 x 2) spans layer i's constants meeting every condition below its top;
  // Y[i] (2 x 2) carries y_i to y_{i+1}; Pb (2 x 2) the base's constants from y_{n-1}.
  std::vector<Eigen::Matrix<double, 4, 2>> P(n);
  std::vector<Eigen::Matrix2d> Y(n);
  Eigen::Matrix2d Pb = Eigen::Matrix2d::Zero();
  // Antiplane: p[i] spans layer i's (alpha, beta); y[i] the scalar map to the next layer.
  std::vector<Eigen::Vector2d> p(n);
  std::vector<double> ya(n, 0.0);
  double pb = 0.0;

  for (std::size_t k = n; k-- > 0;) {
    const StackLayer& L = stack.layers[k];
    const double t = kappa * L.thickness, E = std::exp(-t), g = g_of(k);
    const FaceRows bot = bottom_rows(t, E, L.poisson, g);
    // Antiplane rows at the bottom face: V = [E, 1], g V' = g [-E, 1].
    const Eigen::RowVector2d Vb(E, 1.0), dVb(-g * E, g);
    const bool last = k + 1 == n;
    const bool frictionless = L.bottom == LayerInterface::Frictionless;
    if (last && !half_space) {
      Eigen::Matrix<double, 2, 4> A;
      if (stack.base == StackBase::RigidBonded) A << bot.U, bot.W;
      else A << bot.W, bot.T / g;
      P[k] = null_space<2, 4>(A);
      Eigen::Matrix<double, 1, 2> a1 = stack.base == StackBase::RigidBonded ? Vb : Eigen::RowVector2d(dVb / g);
      p[k] = null_space<1, 2>(a1);
      continue;
    }
    // The face below this layer: the next layer's top (through its P), or the base's top.
    FaceRows next;
    Eigen::Matrix<double, 4, 2> Pn;
    Eigen::RowVector2d Vn, dVn;
    Eigen::Vector2d pn;
    double scale;
    if (last) {
      next = base_rows(nu_b, g_b);
      Pn = Eigen::Matrix<double, 4, 2>::Zero();
      Pn(0, 0) = Pn(1, 1) = 1.0;  // the base's (a, b)
      Vn << 1.0, 0.0;  // base V = gamma e^{-s}
      dVn << -g_b, 0.0;
      pn << 1.0, 0.0;
      scale = std::max(g, g_b);
    } else {
      const StackLayer& M = stack.layers[k + 1];
      const double tn = kappa * M.thickness, En = std::exp(-tn), gn = g_of(k + 1);
      next = top_rows(tn, En, M.poisson, gn);
      Pn = P[k + 1];
      Vn << 1.0, En;
      dVn << -gn, gn * En;
      pn = p[k + 1];
      scale = std::max(g, gn);
    }
    Eigen::Matrix<double, 4, 6> A = Eigen::Matrix<double, 4, 6>::Zero();
    const Eigen::RowVector2d nU = next.U * Pn, nW = next.W * Pn, nS = next.S * Pn / scale, nT = next.T * Pn / scale;
    A.block<1, 4>(0, 0) = bot.W;
    A.block<1, 2>(0, 4) = -nW;
    A.block<1, 4>(1, 0) = bot.S / scale;
    A.block<1, 2>(1, 4) = -nS;
    if (frictionless) {
      A.block<1, 4>(2, 0) = bot.T / scale;  // no shear on the upper face
      A.block<1, 2>(3, 4) = nT;             // nor on the lower one
    } else {
      A.block<1, 4>(2, 0) = bot.U;
      A.block<1, 2>(2, 4) = -nU;
      A.block<1, 4>(3, 0) = bot.T / scale;
      A.block<1, 2>(3, 4) = -nT;
    }
    const Eigen::Matrix<double, 6, 2> Z = null_space<4, 6>(A);
    P[k] = Z.topRows<4>();
    Eigen::Matrix<double, 2, 3> B = Eigen::Matrix<double, 2, 3>::Zero();
    const double nV = Vn.dot(pn), ndV = dVn.dot(pn) / scale;
    if (frictionless) {
      B.block<1, 2>(0, 0) = dVb / scale;
      B(1, 2) = ndV;
    } else {
      B.block<1, 2>(0, 0) = Vb;
      B(0, 2) = -nV;
      B.block<1, 2>(1, 0) = dVb / scale;
      B(1, 2) = -ndV;
    }
    const Eigen::Vector3d z = null_space<2, 3>(B);
    p[k] = z.head<2>();
    if (last) {
      Pb = Z.bottomRows<2>();
      pb = z(2);
    } else {
      Y[k] = Z.bottomRows<2>();
      ya[k] = z(2);
    }
  }

  // The top conditions pick the solution: normal sigma_zz(0) = -1, tau(0) = 0; tangential
  // sigma_zz(0) = 0, tau(0) = 1; antiplane g V'(0) = -1.
  Eigen::Vector2d yn, yq;
  double yh;
  if (n == 0) {
    const FaceRows b = base_rows(nu_b, 1.0);
    Eigen::Matrix2d T;
    T << b.S.head<2>(), b.T.head<2>();
    const Eigen::PartialPivLU<Eigen::Matrix2d> lu(T);
    yn = lu.solve(Eigen::Vector2d(-1.0, 0.0)), yq = lu.solve(Eigen::Vector2d(0.0, 1.0));
    c_[0].n[0] = yn(0), c_[0].n[1] = yn(1), c_[0].q[0] = yq(0), c_[0].q[1] = yq(1);
    c_[0].h[0] = 1.0;  // g V'(0) = -gamma = -1
    return;
  }
  {
    const StackLayer& L = stack.layers[0];
    const double t = kappa * L.thickness, E = std::exp(-t);
    const FaceRows top = top_rows(t, E, L.poisson, 1.0);
    Eigen::Matrix2d T;
    T << top.S * P[0], top.T * P[0];
    const Eigen::PartialPivLU<Eigen::Matrix2d> lu(T);
    yn = lu.solve(Eigen::Vector2d(-1.0, 0.0)), yq = lu.solve(Eigen::Vector2d(0.0, 1.0));
    yh = -1.0 / Eigen::RowVector2d(-1.0, E).dot(p[0]);
  }
  for (std::size_t k = 0; k < n; ++k) {
    const Eigen::Vector4d cn = P[k] * yn, cq = P[k] * yq;
    const Eigen::Vector2d ch = p[k] * yh;
    for (int m = 0; m < 4; ++m) c_[k].n[m] = cn(m), c_[k].q[m] = cq(m);
    c_[k].h[0] = ch(0), c_[k].h[1] = ch(1);
    if (k + 1 < n) {
      yn = Y[k] * yn, yq = Y[k] * yq, yh = ya[k] * yh;
    } else if (half_space) {
      const Eigen::Vector2d bn = Pb * yn, bq = Pb * yq;
      c_[n].n[0] = bn(0), c_[n].n[1] = bn(1), c_[n].q[0] = bq(0), c_[n].q[1] = bq(1);
      c_[n].h[0] = pb * yh;
    }
  }
}

LayerRadial StackSolution::at(double z) const {
  const LayerStack& stack = *stack_;
  const std::size_t i = stack.layer_at(z);
  if (stack.is_single_layer_on_rigid_base()) {
    const StackLayer& L = stack.layers[0];
    const LayerSpec::Base b = stack.base == StackBase::RigidSmooth ? LayerSpec::Base::Smooth : LayerSpec::Base::Bonded;
    return layer_radial(kappa_ * std::min(z, L.thickness), kappa_ * L.thickness, b, L.poisson);
  }
  const std::size_t n = stack.layers.size();
  const bool base = i == n;
  const double nu = base ? stack.base_poisson : stack.layers[i].poisson;
  const double g_surface = shear_modulus(stack.surface_youngs(), stack.surface_poisson());
  const double g = (base ? shear_modulus(stack.base_youngs, stack.base_poisson)
                         : shear_modulus(stack.layers[i].youngs, stack.layers[i].poisson)) / g_surface;
  const double s = kappa_ * (z - stack.top_of(i));
  const double e1 = std::exp(-s);
  double zeta = 0.0, e2 = 0.0;
  if (!base) {
    zeta = std::max(kappa_ * stack.layers[i].thickness - s, 0.0);
    e2 = std::exp(-zeta);
  }
  const Constants& c = c_[i];
  const Fields fn = fields(c.n, s, e1, zeta, e2, nu, g), fq = fields(c.q, s, e1, zeta, e2, nu, g);
  LayerRadial r;
  r.nxi = fn.sxx, r.neta = fn.syy, r.nzz = fn.szz, r.nt = fn.tau, r.nu_xi = fn.U, r.nu_z = fn.W;
  r.txi = fq.sxx, r.teta = fq.syy, r.tzz = fq.szz, r.tt = fq.tau, r.tu_xi = fq.U, r.tu_z = fq.W;
  // Antiplane: V = alpha e^{-s} + beta e^{-zeta}; s_xieta = i g V, s_etaz = g V' = -ht.
  const double V = c.h[0] * e1 + c.h[1] * e2, dV = -c.h[0] * e1 + c.h[1] * e2;
  r.hs = g * V, r.ht = -g * dV, r.hu = V;
  return r;
}

}  // namespace depostress
