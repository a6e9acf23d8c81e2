// A stack of isotropic elastic layers over an elastic half-space or a rigid base, and its Green's
// functions in 2D Fourier space (docs/layer_model.md, "Stacks of layers").
//
// Substrate frame as in layer_kernels.h: x, y in the surface, z = depth (the top face z = 0),
// loads ON the substrate, compression negative. Layer i (top down) spans
// [depth_i, depth_i + thickness_i]; below the last layer lies the base:
//   HalfSpace:   an elastic half-space of its own E, nu (bonded or frictionless to the last layer,
//                as that layer's `bottom` interface says);
//   RigidBonded: u = 0 at the last layer's bottom face;  RigidSmooth: u_z = 0, sigma_zx = sigma_yz = 0.
// Interfaces between layers: Bonded (u and the tractions continuous) or Frictionless (u_z and
// sigma_zz continuous, no shear on either face: the horizontal displacements may jump).
//
// For one wavenumber kappa every layer carries the bounded solution of layer_kernels.cpp,
//   U = (a + b s) e^{-s} + (A + B zeta) e^{-zeta},  s = kappa (z - depth_i), zeta = kappa h_i - s,
// (and V = alpha e^{-s} + beta e^{-zeta} in antiplane shear), the half-space base its decaying half.
// The constants are found by a null-space recursion from the base upwards: the solutions that meet
// every condition below a layer's top face form a 2D space (1D in antiplane shear), whose
// orthonormal basis is carried up interface by interface (Householder QR of each interface's 4 x 6
// conditions); the two top conditions pick the solution. No e^{+kappa h} ever appears, so the
// recursion is stable for any kappa h (tests: 100 graded layers, thicknesses 1e-3 a to 1e3 a).
#pragma once

#include <limits>
#include <string>
#include <vector>

namespace depostress {

struct LayerRadial;  // layer_kernels.h

enum class LayerInterface { Bonded, Frictionless };
enum class StackBase { HalfSpace, RigidBonded, RigidSmooth };

struct StackLayer {
  double thickness = 0.0;  // [m] > 0
  double youngs = 0.0;     // [Pa] > 0
  double poisson = 0.3;    // (-1, 0.5)
  // The contact at this layer's bottom face with the next layer or with a half-space base (for the
  // last layer on a rigid base the base decides: RigidBonded / RigidSmooth).
  LayerInterface bottom = LayerInterface::Bonded;
};

struct LayerStack {
  std::vector<StackLayer> layers;  // top down; empty: the homogeneous half-space of the base
  StackBase base = StackBase::RigidBonded;
  double base_youngs = 0.0;    // [Pa] HalfSpace only
  double base_poisson = 0.3;   // HalfSpace only

  // Throws std::invalid_argument naming the layer and the quantity for a stack that is not one.
  void validate() const;
  // [m] depth of the base's top face (the sum of the thicknesses).
  double depth() const;
  bool rigid_base() const { return base != StackBase::HalfSpace; }
  // The layer a depth z belongs to: i for depth_i < z <= depth_i + h_i (a point on an interface
  // belongs to the layer ABOVE it; z = 0 to the top layer), layers.size() for the half-space base.
  // Throws std::invalid_argument for z < 0 or (rigid base) z below the base.
  std::size_t layer_at(double z) const;
  // [m] depth of layer i's top face (layers.size(): the base's).
  double top_of(std::size_t i) const;
  // Poisson ratio of the material at the surface (the top layer, or the base without layers).
  double surface_poisson() const;
  double surface_youngs() const;
  // A net tangential load needs a horizontal reaction below the loaded layer: a frictionless face
  // passes no shear, so the layers above it would slide (their equilibrium would need membrane
  // forces reaching to infinity). Returns the index i of the first layer whose bottom face carries
  // no shear (a frictionless interface, or the last layer on RigidSmooth), or -1 when every face
  // down to a base that holds shear is bonded.
  int first_shear_free_face() const;
  bool holds_tangential_loads() const { return first_shear_free_face() < 0; }
  // One line: "3 layers (0.02 m E=1e+10 nu=0.25 bonded, ...) on a half-space E=1e+09 nu=0.3".
  std::string describe() const;

  // The one-layer-on-a-rigid-base stack (substrate.model = "layer").
  static LayerStack single_layer(double thickness, double youngs, double poisson, bool smooth_base);
  // True for the case layer_kernels.cpp solves in closed form.
  bool is_single_layer_on_rigid_base() const { return layers.size() == 1 && rigid_base(); }
};

// The stack's transfer functions at wavenumber kappa [1/m] > 0, for every depth asked: the same
// radial functions as layer_radial (layer_kernels.h; per unit surface traction; displacements in
// units of 1 / (G_surface kappa)), found once per kappa and read at any depth.
class StackSolution {
 public:
  StackSolution(const LayerStack& stack, double kappa);
  // z >= 0 [m]; a point on an interface reads the layer above (LayerStack::layer_at).
  LayerRadial at(double z) const;
  double kappa() const { return kappa_; }

 private:
  const LayerStack* stack_;
  double kappa_;
  // Per layer (and the base last): the constants of the normal and the tangential (xi) solution
  // and of the antiplane one.
  struct Constants {
    double n[4], q[4], h[2];
  };
  std::vector<Constants> c_;
};

}  // namespace depostress
