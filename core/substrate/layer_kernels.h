// Green's functions of a homogeneous isotropic elastic layer (thickness H, Poisson nu) on a rigid
// base under surface tractions, in 2D Fourier space, and their evaluation at arbitrary points by
// Hankel-type integrals (docs/layer_model.md has the derivation and the error statements).
//
// Substrate frame: x, y in the surface, z = depth in [0, H]; a load ON the substrate (Fz > 0
// presses, Fx, Fy along +x, +y); compression negative. Base at z = H:
//   Bonded: u = 0;   Smooth: u_z = 0 and sigma_zx = sigma_yz = 0.
// Transform convention: f^(k) = int f(x) e^{-i k.x} dA, f(x) = (2 pi)^-2 int f^(k) e^{+i k.x} d^2k.
//
// For a wavevector k = kappa (cos a, sin a) the problem splits, in the frame (xi along k, eta
// across it), into plane strain (xi, z) and antiplane shear (eta). Every transfer function is a
// function of s = kappa z and t = kappa H only, built from e^{-s}, e^{-(t - s)} and e^{-t}
// (never e^{+kappa H}); t = infinity gives the half-space (Boussinesq, Cerruti) exactly.
#pragma once

#include "common/contact_load.h"
#include "substrate/patch_kernels.h"
#include "substrate/stress_tensor.h"

#include <complex>
#include <limits>
#include <vector>

namespace depostress {

struct LayerSpec {
  enum class Base { Bonded, Smooth };
  double thickness = std::numeric_limits<double>::infinity();  // [m] H > 0; infinity: half-space
  double nu = 0.3;
  Base base = Base::Bonded;
};

// The transfer functions along k (per unit load spectrum), at s = kappa z, t = kappa H, in the
// (xi, eta, z) frame. Stresses are dimensionless (per unit traction); displacements are in units
// of 1 / (G kappa) (G the shear modulus). Which factor i each carries is fixed:
//   normal load p^ = 1:         s_xixi = nxi, s_etaeta = neta, s_zz = nzz, s_xiz = i nt,
//                               u_xi = i nu_xi, u_z = nu_z
//   tangential q^_xi = 1:       s_xixi = i txi, s_etaeta = i teta, s_zz = i tzz, s_xiz = -tt,
//                               u_xi = -tu_xi, u_z = i tu_z
//   tangential q^_eta = 1:      s_xieta = i hs, s_etaz = -ht, u_eta = hu
// (s_xieta = s_etaz = 0 for the first two, all others 0 for the third).
// At z = 0: s_zz = -p^, s_zx = -q^_x, s_yz = -q^_y (the load acts on the solid).
struct LayerRadial {
  double nxi = 0, neta = 0, nzz = 0, nt = 0, nu_xi = 0, nu_z = 0;
  double txi = 0, teta = 0, tzz = 0, tt = 0, tu_xi = 0, tu_z = 0;
  double hs = 0, ht = 0, hu = 0;
};

// t = +infinity: the half-space. Requires 0 <= s <= t, t > 0 (t = 0 only for the bonded base,
// whose k -> 0 limit is regular; the smooth base has a 1/t membrane term under tangential loads).
LayerRadial layer_radial(double s, double t, const LayerSpec::Base base, double nu);

// The 18 Cartesian transfer functions at wavevector (kx, ky) and depth z: stress component c
// (storage order xx, yy, zz, xy, yz, zx) per unit spectrum of force component f (x, y, z):
//   sigma^_c(k, z) = sum_f T[c][f](k, z) F^_f(k).
// Each is purely real or purely imaginary. k = 0 takes the limit (its direction average where
// the limit depends on the direction; the smooth base's singular tangential membrane terms, odd in
// k, are 0 there).
struct LayerTransfer {
  std::complex<double> t[6][3];
};
LayerTransfer layer_transfer(double kx, double ky, double z, const LayerSpec& layer);

// Transform of a unit force spread over a disc of radius a (a <= 0: a point, 1):
//   uniform 2 J1(x)/x, Hertz 3 (sin x - x cos x)/x^3, x = kappa a.
double profile_spectrum(double kappa, double a, PatchProfile profile);

struct LayerPointOptions {
  // Half-space part of the split evaluation (patch loads): the existing patch kernels.
  PatchKernelOptions patch{PatchProfile::Uniform, kMapPatchTolerance};
  // Gauss-Legendre nodes per panel of the (layer - half-space) correction integral.
  int nodes_per_panel = 16;
  // Panel width in kappa: min(1 / H, pi / (r + a)) times this factor (tests: halving it with 24
  // nodes changes the result by < 1e-11 of F / H^2; measured 2e-15).
  double panel_scale = 1.0;
};

// Stress at (x, y, z) (offsets from the load centre, 0 <= z <= H) of force f spread over radius
// a (a <= 0: a point load) with the given profile:
//   half-space closed form (point_load / patch_load) + (layer - half-space) by Hankel integrals
// of J0..J3 (kappa r) over kappa. The correction's integrand has no singularity at the load and
// decays like e^{-kappa (2H - z)}. Cost ~80-160 us (point) / 115-320 us (patch) per load and point
// for r < pi H, growing like r / H beyond. Throws std::invalid_argument for z < 0 or z > H, and
// (from patch_load) for a patch with a tangential part at z = 0.
Stress layer_point_load(const Vec3& f, double a, PatchProfile profile, double x, double y, double z,
                        const LayerSpec& layer, const LayerPointOptions& o = {});

// The whole field by one Hankel integral (no split): the reference of the tests (z > 0 needed;
// cost grows like 1/z). Against the half-space closed forms: 2e-15 of the peak (point loads),
// 2e-9 (patches, z >= a / 4).
Stress layer_point_load_direct(const Vec3& f, double a, PatchProfile profile, double x, double y, double z,
                               const LayerSpec& layer);

// Superposition over loads at points (x, y, depth): layer_point_load per load and point
// (contact_radius <= 0: point loads). OpenMP over points.
std::vector<Stress> superpose_layer_loads(const ContactLoads& loads, const std::vector<Vec3>& points,
                                          PatchProfile profile, const LayerSpec& layer,
                                          const LayerPointOptions& o = {});

// The (layer - half-space) correction of a POINT load, tabulated once per layer on a uniform
// (r, z) grid and read back by bicubic (4 x 4 Lagrange) interpolation: ~30-60 ns per load and
// point instead of the ~100 us of the Hankel quadrature (docs/layer_model.md, "Tabulated
// correction"). The table depends only on H, nu, the base and the options, not on the loads, so
// one table serves every frame, plane, line, probe and volume layer of a run.
//  * The 13 Hankel sums of layer_point_load's correction (4 for normal loads only) at
//    r_i = i dr (0 <= r <= r_max), z_j = j dz (0 <= z <= H), by one Gauss-Legendre rule in kappa
//    shared by all nodes (16 nodes per panel of width panel_scale min(1/H, pi/r_max), up to
//    46 / ((2 - z/H) H)); the correction is smooth at any depth (spectrum ~e^{-kappa (2H - z)}).
//  * Beyond r_max: bonded base, the layer field itself is below e^{-0.91 r_max / H}
//    (layer_decay_rate), so the correction is minus the half-space's (the point_load closed form);
//    smooth base (1/r^2 membrane tail), the Hankel quadrature (layer_point_load).
//  * Measured (tests/unit/test_layer_kernels.cpp): 1e-5 F/H^2 bonded, 1.3e-6 smooth.
// The (substrate - half-space) correction of a POINT load, as LayerCorrectionGrid samples it:
// the one-layer table below or a stack's per-depth table (stack_kernels.h).
class PointLoadCorrection {
 public:
  virtual ~PointLoadCorrection() = default;
  // (substrate - half-space) of point force f at offset (x, y), depth z.
  virtual Stress correction(const Vec3& f, double x, double y, double z) const = 0;
  // Tabulated for tangential loads too (else normal loads only).
  virtual bool tangential() const = 0;
  // [m] the length on which the correction varies at depth z (a grid resolves it at 0.2 of it).
  virtual double smoothing_length(double z) const = 0;
  // The correction of n NORMAL loads (positions px, py, forces fz) at (x, y), depth z: one
  // correction() per load here; a table may sum them faster (StackDepthTable: SIMD).
  virtual Stress normal_loads_correction(double x, double y, double z, long n, const double* px, const double* py,
                                         const double* fz) const;
  // The correction of ONE normal load fz at the n offsets (dx[k], dy), depth z, times mask[k]
  // (0 or 1), added to out[c * stride + k] for the components c = xx, yy, zz, xy, yz, zx
  // (FftPlane's near field, a row of nodes at a time): correction() node by node here; a table
  // may take the row in SIMD (StackDepthTable).
  virtual void add_normal_row(double fz, int n, const double* dx, double dy, double z, const double* mask, double* out,
                              std::size_t stride) const;
  // (substrate - half-space) of force f spread over a disc of radius a (the profile's pressure):
  // the point correction averaged over the disc (four points for a <= smoothing_length / 10;
  // else a product rule of 4 Gauss nodes in the radius with the profile's weight and 8 angles,
  // 8 and 16 for a > smoothing_length / 2), the correction being smooth on smoothing_length(z);
  // a <= 0: correction(). Error against the Hankel quadrature of the patch: see
  // tests/unit/test_stack_fft_plane.cpp (PatchPlanes*).
  Stress patch_correction(const Vec3& f, double a, PatchProfile profile, double x, double y, double z) const;
};

struct LayerTableOptions {
  double r_max = 16.0;         // in units of H
  double dr = 1.0 / 32.0;      // in units of H
  double dz = 1.0 / 32.0;      // in units of H
  double panel_scale = 2.0;    // kappa panel width factor (see above)
};

class LayerCorrectionTable final : public PointLoadCorrection {
 public:
  // tangential = false tabulates the normal-load sums only (4 instead of 13; a load with a
  // tangential part is then refused by the callers).
  LayerCorrectionTable(const LayerSpec& layer, bool tangential, const LayerTableOptions& o = {});
  // (layer - half-space) of point force f at offset (x, y), depth z in [0, H].
  Stress correction(const Vec3& f, double x, double y, double z) const override;
  double smoothing_length(double) const override { return layer_.thickness; }
  // The layer's point-load stress: point_load (Boussinesq + Cerruti) + correction.
  Stress stress(const Vec3& f, double x, double y, double z) const;
  const LayerSpec& layer() const { return layer_; }
  bool tangential() const override { return ns_ == 13; }
  double r_max() const { return r_max_; }  // [m]
  double build_seconds() const { return build_seconds_; }
  std::size_t memory_bytes() const { return v_.size() * sizeof(double); }

 private:
  LayerSpec layer_;
  int ns_ = 4, nr_ = 0, nz_ = 0;
  double dr_ = 0, dz_ = 0, r_max_ = 0, build_seconds_ = 0;
  std::vector<double> v_;  // [z node][r node][sum]
};

// Point loads on the layer at points (x, y, depth) by the table: point_load + correction (contact
// radii ignored: the point kernel). Throws std::invalid_argument for a depth outside [0, H], or a
// tangential load on a normal-only table. OpenMP over points.
std::vector<Stress> superpose_layer_loads_tabulated(const ContactLoads& loads, const std::vector<Vec3>& points,
                                                    const LayerCorrectionTable& table);

// Decay rate gamma (in 1/H) of the layer kernels' far field, sigma ~ e^{-gamma r / H}: the
// smallest |Im t| of the zeros of the denominator, bonded (3 - 4 nu) cosh 2t + 5 - 12 nu + 8 nu^2
// + 2 t^2 (purely imaginary t, 0.913 i at nu = 0.3), smooth sinh 2t + 2t (t = 1.125 + 2.106 i;
// its root t = 0 is the membrane term of tangential loads, which decays only like 1/r).
double layer_decay_rate(const LayerSpec& layer);

}  // namespace depostress
