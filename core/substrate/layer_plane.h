// Planes of layer stresses by FFT (issue 14): the analytic transfer functions of
// substrate/layer_kernels.h times the load spectrum, one inverse FFT per stress component.
//
//  * Load spectrum, exact in transform space up to a stated aliasing level: each load is spread
//    onto the periodic grid with a Gaussian exp(-dx^2/(4 tau_x) - dy^2/(4 tau_y)), tau = beta h^2,
//    truncated at +-W nodes, and the grid's DFT is divided by the Gaussian's transform
//    4 pi sqrt(tau_x tau_y) e^{-tau k^2} (the "Gaussian gridding" of non-uniform FFTs). That gives
//    sum_j F_j e^{-i k.x_j} for |k| inside the band (k_x h_x / pi)^2 + (k_y h_y / pi)^2 <= band^2,
//    to e^{-4 beta pi^2 (1 - band)} (aliasing) and e^{-W^2/(4 beta) + beta band^2 pi^2} (truncation):
//    beta = 2, band = 0.75, W = 16 put both near 1e-9. Patches multiply it by their profile's
//    transform (profile_spectrum): per group of equal radii, or by its Taylor series in
//    (kappa a)^2 when the radii are many (PatchSpectrum).
//  * Outside the band the transfer functions are dropped: the error is the kernel's spectral
//    content beyond it, ~(kc z)^2 e^{-kc z} / 2, kc = band pi / h: 1e-4 of the peak needs
//    z >~ 6 h for point loads. Shallower planes (depth < spectral_min_depth h) are the half-space
//    FftPlane (exact near field, linear convolution, no images) plus the spectral plane of the
//    correction (layer - half-space), whose spectrum decays like e^{-kappa (2H - z)}: the band
//    costs ~e^{-band pi H / h} there (H >~ 6 h). The correction's own far field is then minus the
//    half-space's (~1/r^2) and the period is chosen for it (R ~ 40 max(z, h)).
//  * Periodic images: the FFT period L >= (n - 1) h + load_margin + R, R the distance beyond which
//    the plane's kernel stays below image_tolerance of the plane's peak (3 F / (2 pi l^2),
//    l = max(z, h, min_contact_radius)),
//    found at construction by evaluating the layer kernel (layer_point_load) outwards (10-170 ms).
//    Bonded base: the kernel decays like e^{-0.91 r / H} (nu = 0.3), R ~ 8-10 H. Smooth base:
//    normal loads leave a 1/r^2 membrane tail (the layer's lateral Poisson expansion is not held by
//    the base), R ~ 25-70 H at 1e-4; tangential loads leave a 1/r tail (the base carries no shear,
//    so the force spreads through the layer as in a plate): no affordable period bounds their images,
//    and evaluate() refuses them (std::invalid_argument): use superpose_layer_loads.
#pragma once

#include "common/contact_load.h"
#include "substrate/fft_plane.h"
#include "substrate/layer_kernels.h"

#include <memory>
#include <vector>

namespace depostress {

struct LayerPlaneOptions {
  double image_tolerance = 1e-4;  // periodic images below this fraction of the plane's peak
  double load_margin = -1.0;      // [m] loads this far outside the grid are allowed; < 0: 4 max(hx, hy)
  double band = 0.75;             // kept fraction of the Nyquist wavenumber
  double beta = 2.0;              // Gaussian width tau = beta h^2
  int spread_half_width = 16;     // W: stencil of 2 W nodes per direction
  // Patches: radii within this relative width share one group (one forward FFT per force
  // component and group) and take the group's mean radius; 0 groups equal radii only.
  double radius_bin = 0.01;
  // Patches of many radii: groups (above), or the Taylor series of the profile transform in
  // (kappa a)^2 (one pass per term, M ~ 10-25 terms for kappa_band a_max of 2-6); Auto takes
  // whichever needs fewer passes (each pass: one forward FFT per force component).
  enum class PatchSpectrum { Auto, Groups, Moments };
  PatchSpectrum patch_spectrum = PatchSpectrum::Auto;
  bool tangential = true;         // plan for tangential loads too (smooth base: must be false)
  // Loads with contact_radius > 0 as patches of this profile (else all are point loads).
  bool patches = false;
  PatchProfile profile = PatchProfile::Uniform;
  // [m] smallest contact radius of the patch loads to come (0: unknown): the plane's peak, which
  // sets the image level, is taken as 3 F / (2 pi l^2), l = max(depth, h, min_contact_radius).
  double min_contact_radius = 0.0;
  // Planes shallower than this many max(hx, hy) are evaluated as the half-space FftPlane (exact
  // near field) plus the spectral (layer - half-space) correction, which is smooth at any depth.
  double spectral_min_depth = 6.0;
  // The half-space FftPlane's correction radius in the hybrid (10: its far field below 1e-4 of
  // the peak, verification/fft_accuracy; its patches use the point kernel beyond it).
  double halfspace_correction_radius = 10.0;
  // Return only the correction (layer - half-space) at every depth, depth 0 included: the caller
  // adds its own half-space plane (FftPlane, or the patch_surface closed forms at depth 0).
  bool correction_only = false;
};

class LayerFftPlane {
 public:
  // 0 <= grid.depth <= H (depth H: the plane on the base). Throws std::invalid_argument for a
  // depth outside the layer, a half-space layer (use FftPlane), or tangential on a smooth base.
  LayerFftPlane(const PlaneGrid& grid, const LayerSpec& layer, const LayerPlaneOptions& o = {});
  ~LayerFftPlane();
  LayerFftPlane(const LayerFftPlane&) = delete;
  LayerFftPlane& operator=(const LayerFftPlane&) = delete;

  // Stress at the plane's nodes (x fastest). Throws std::invalid_argument for a load beyond the
  // load margin or a tangential part the plane was not planned for.
  std::vector<Stress> evaluate(const ContactLoads& loads);

  const PlaneGrid& grid() const { return grid_; }
  int fft_nx() const;
  int fft_ny() const;
  double image_distance() const;  // [m] R above
  bool hybrid() const;            // half-space FftPlane + spectral correction (shallow planes)
  bool correction_only() const;
  int spreading_passes() const;  // of the last evaluate(): forward FFTs = passes x force components
  // Estimate of the band error relative to the peak: (kc d)^2 e^{-kc d} / 2, kc = band pi / h,
  // d = depth (spectral planes) or 2H - depth (the correction of hybrid / correction_only
  // planes). Above ~1e-4 the grid does not resolve the layer: refine it, or use the points.
  double band_error_estimate() const;
  std::size_t memory_bytes() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  PlaneGrid grid_;
};

// The (layer - half-space) correction of POINT loads on a plane grid by a zero-padded (linear, not
// periodic) FFT convolution with the correction kernel sampled from a LayerCorrectionTable
// (docs/layer_model.md, "Correction grids"). No periodic images (so no period set by the
// correction's ~1/r^2 tail, which is minus the half-space's: that tail made the correction_only
// LayerFftPlane of deep planes 480^2-960^2 FFTs on the paper scene), and no near-field
// correction (the correction is smooth: its spectrum decays like e^{-kappa (2H - z)}).
//  * The convolution runs on a grid m times coarser than the plane's (m = floor(coarse_spacing
//    H / h), at least 1) and is brought to the plane's nodes by tensor cubic Lagrange
//    interpolation; loads are spread onto the coarse load grid with cubic Lagrange weights
//    (fft_plane.h). Errors: tests/unit/test_layer_plane.cpp (LayerCorrectionGrid).
//  * Loads inside `load_region` (default: the plane's extent) are gridded; the others are added
//    by the table at each coarse node (exact, N_coarse per load).
//  * Per evaluation: one forward FFT per active force component, six inverse FFTs.
struct LayerCorrectionGridOptions {
  double coarse_spacing = 0.2;   // target spacing of the convolution grid, in units of H
  int order = 8;                 // Lagrange nodes per direction, spreading and interpolation (even)
  bool has_load_region = false;  // else the plane's extent
  double load_x_min = 0, load_x_max = 0, load_y_min = 0, load_y_max = 0;  // [m]
};

class LayerCorrectionGrid {
 public:
  // The correction (a LayerCorrectionTable, grid.depth in [0, H], or a stack's StackDepthTable of
  // the grid's depth) is shared (one per run) and must outlive the grid.
  LayerCorrectionGrid(const PlaneGrid& grid, const PointLoadCorrection& table, const LayerCorrectionGridOptions& o = {});
  ~LayerCorrectionGrid();
  LayerCorrectionGrid(const LayerCorrectionGrid&) = delete;
  LayerCorrectionGrid& operator=(const LayerCorrectionGrid&) = delete;
  // Correction at the plane's nodes (x fastest) for point loads (contact radii ignored).
  // Throws std::invalid_argument for a tangential load on a normal-load table.
  std::vector<Stress> evaluate(const ContactLoads& loads);
  const PlaneGrid& grid() const { return grid_; }
  int coarsening_x() const;
  int coarsening_y() const;
  int fft_nx() const;
  int fft_ny() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  PlaneGrid grid_;
};

// One-shot convenience: builds a LayerFftPlane and evaluates it once.
std::vector<Stress> layer_plane_fft(const ContactLoads& loads, const PlaneGrid& grid, const LayerSpec& layer,
                                    const LayerPlaneOptions& o = {});

}  // namespace depostress
