// Fast superposition (23) on a plane grid at fixed depth: zero-padded (linear, not periodic) FFT
// convolution of gridded loads with the point kernels, plus an exact near-field correction.
//
//  1. Each load is spread onto the 4x4 grid nodes around it with tensor cubic-Lagrange weights:
//     the gridded field is then the cubic interpolant of the exact field in the load position,
//     exact for loads on nodes and O((h/rho)^4) away from them.
//  2. The 18 kernel transforms (6 stress components x 3 force components; 6 on a plane planned
//     for normal loads) are computed once per plane; each frame costs one forward FFT per force
//     component the loads carry and 6 inverse FFTs (FFTW plans made once; both pruned to the
//     rows they read or write, real_fft2d.h).
//  3. Where the kernel varies on the grid scale (rho = sqrt(r^2 + depth^2) < correction_radius h)
//     the gridded contribution is replaced by the exact one, from a small table of kernel samples.
//  4. The load grid reaches `load_margin` nodes beyond the plane's edges (the substrate model
//     widens it as the deposit spreads); loads whose stencil leaves it are added directly (exact).
// On a laterally uniform substrate other than the half-space (a stack of layers) the kernel is the
// half-space's plus the substrate's point-load correction (layer_kernels.h, PointLoadCorrection):
// the same convolution, near field and direct loads, with the correction added to every sample
// (docs/layer_model.md, "FFT planes on a stack").
// Evaluation points are the plane's nodes: x0 + i hx, y0 + j hy, i < nx, j < ny (x fastest).
#pragma once

#include "common/contact_load.h"
#include "common/lagrange.h"  // cubic_lagrange_weights (load spreading)
#include "substrate/patch_kernels.h"
#include "substrate/stress_tensor.h"

#include <memory>
#include <vector>

namespace depostress {

class PointLoadCorrection;

struct PlaneGrid {
  double x0 = 0, y0 = 0;   // [m] node (0, 0)
  double hx = 1, hy = 1;   // [m] spacing
  int nx = 1, ny = 1;
  double depth = 1;        // [m] > 0
  // The nodes (x, y, depth), row after row (i fastest).
  std::vector<Vec3> nodes() const {
    std::vector<Vec3> out;
    out.reserve(static_cast<std::size_t>(nx) * ny);
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) out.emplace_back(x0 + i * hx, y0 + j * hy, depth);
    return out;
  }
};

class FftPlane {
 public:
  // correction_radius in units of the larger spacing (6 keeps the far-field error near 1e-4 of
  // the peak; see tests/unit/test_fft_plane.cpp).
  // With `patch`, the exact near field (and loads off the grid) use the patch kernel of each
  // load's contact radius; beyond the correction radius the point kernel stands in for it.
  // With `correction` (must outlive the plane; its depth is the grid's), the kernel is the
  // half-space's plus the correction; a normal-load correction makes a plane of normal loads
  // (evaluate() refuses tangential ones). With both, a patch's exact near field is the half-space
  // patch plus the correction averaged over the patch (PointLoadCorrection::patch_correction).
  // `load_margin`: the load grid reaches this many nodes beyond each edge of the plane (loads up
  // to margin - 2 spacings outside are gridded; farther ones are summed at every node directly);
  // its FFTs have 2 (n + margin) - 1 points or more per direction.
  // `normal_only`: the plane is planned for normal loads (load_components = "normal"): the kernel
  // transforms of the tangential forces, two thirds of the construction, are not made, and
  // evaluate() refuses a tangential load.
  FftPlane(const PlaneGrid& grid, double nu, double correction_radius = 6.0, const PatchKernelOptions* patch = nullptr,
           const PointLoadCorrection* correction = nullptr, int load_margin = 4, bool normal_only = false);
  // The load margin [nodes] that grids every load of `loads` on `grid` (at least 4).
  static int margin_for(const PlaneGrid& grid, const ContactLoads& loads);
  // The largest margin >= `margin` whose FFTs have the sizes of `margin`'s (the period is
  // rounded up to a fast size: the room it leaves grids more loads at no cost).
  static int filled_margin(const PlaneGrid& grid, int margin);
  ~FftPlane();
  FftPlane(const FftPlane&) = delete;
  FftPlane& operator=(const FftPlane&) = delete;

  std::vector<Stress> evaluate(const ContactLoads& loads);
  const PlaneGrid& grid() const { return grid_; }
  const PointLoadCorrection* correction() const { return correction_; }
  bool normal_only() const { return normal_only_; }
  int load_margin() const;
  std::size_t memory_bytes() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  PlaneGrid grid_;
  bool patch_ = false;
  bool normal_only_ = false;  // tangential loads refused (their kernels not made)
  PatchKernelOptions patch_options_;
  const PointLoadCorrection* correction_ = nullptr;
  Stress exact(const ContactLoad& l, double dx, double dy) const;
};


}  // namespace depostress
