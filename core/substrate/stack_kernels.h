// Stresses of point and patch loads on a LayerStack (layer_stack.h) at arbitrary points
// (docs/layer_model.md, "Stacks of layers"):
//   half-space closed form of the surface material (point_load / patch_load, Poisson ratio of the
//   top layer) + the (stack - half-space) correction by Hankel integrals of J0..J3 (kappa r), whose
//   integrand has no singularity at the load: in the top layer (thickness h0) it decays like
//   e^{-kappa (2 h0 - z)}, deeper like e^{-kappa z}. So the correction is smooth on the length
//   delta(z) = 2 h0 - z (z <= h0) or z (below), which sets both the quadrature and the table.
//  * stack_point_load: one load at one point, kappa panels growing geometrically from
//    min(1/D, pi/(r + a)) (D = the stack's depth), capped at pi/(r + a); the reference path
//    (`stress` on CSV points, patch loads, the accuracy tests).
//  * StackDepthTable: the correction of a POINT load at one depth, tabulated once on r in
//    [0, r_max] (nodes uniform in asinh(r / delta_nodes), 32 per unit, delta_nodes within a factor
//    2 below delta: delta/64..delta/32 apart near the load, r/32 far away; cubic Lagrange, by
//    parity through r = 0) by one kappa rule for every node, on a StackTableGrid shared with the
//    depths of the same octave of delta; the fast path of lines, probes, planes
//    (LayerCorrectionGrid) and the volume (24).
#pragma once

#include "common/contact_load.h"
#include "substrate/layer_kernels.h"
#include "substrate/layer_stack.h"

#include <map>
#include <memory>
#include <mutex>
#include <vector>

namespace depostress {

struct StackPointOptions {
  PatchKernelOptions patch{PatchProfile::Uniform, kMapPatchTolerance};
  int nodes_per_panel = 16;
  // Panel width at kappa: min(pi / (r + a), max(min(1/D, pi/(r + a)), growth kappa)).
  double growth = 0.25;
};

// [m] The length on which the (stack - half-space) correction varies at depth z (> 0).
double stack_correction_length(const LayerStack& stack, double z);

// Stress at offset (x, y), depth z of force f spread over radius a (a <= 0: a point) with the
// given profile. Throws std::invalid_argument for z < 0, z below a rigid base, or (patch_load) a
// tangential patch at z = 0.
Stress stack_point_load(const Vec3& f, double a, PatchProfile profile, double x, double y, double z,
                        const LayerStack& stack, const StackPointOptions& o = {});

// Superposition over loads at points (x, y, depth) by stack_point_load (contact_radius <= 0: point
// loads). OpenMP over points.
std::vector<Stress> superpose_stack_loads(const ContactLoads& loads, const std::vector<Vec3>& points,
                                          PatchProfile profile, const LayerStack& stack, const StackPointOptions& o = {});

// What the tables of many depths share: the r nodes (uniform in asinh(r / delta_nodes), 32 per
// unit) and the kappa rules. The Bessel functions at every (r, kappa) node pair and the stack's
// solution at every kappa node are most of a table's cost and depend on the depth only through
// its correction length: tables whose delta lies in one octave [delta_nodes, 2 delta_nodes) and
// that reach as far share one grid, and StackDepthTable::make builds all of them in one pass
// (a line's 50 depths: a few passes instead of 50 builds).
struct StackTableGrid {
  // delta_nodes [m]: the shortest correction length served; reach [m] (on a bonded rigid base
  // beyond 16 D the table gives minus the half-space, the stack's field being negligible).
  StackTableGrid(const LayerStack& stack, double delta_nodes, double reach);
  const LayerStack* stack;
  double delta_nodes, dr = 1.0 / 32.0, r_max = 0.0;
  int nr = 0;
  // The r nodes in octaves counted down from r_max, each with its own kappa rule: panels capped
  // at 1.5 periods of J(kappa r) at the octave's largest r (a rule fine enough for r_max at r = 0
  // would cost up to 2^b times more on the octave b below it).
  struct Band {
    int i_lo = 0, i_hi = 0;    // r nodes i_lo .. i_hi - 1
    std::vector<double> k, w;  // kappa nodes, weights (times kappa / 2 pi)
  };
  std::vector<Band> bands;
};

class StackDepthTable final : public PointLoadCorrection {
 public:
  // The tables of `depths` on `grid` (which must outlive them; delta(depth) >= grid.delta_nodes
  // for each), in one pass over the grid's (r, kappa) nodes.
  static std::vector<std::unique_ptr<StackDepthTable>> make(const StackTableGrid& grid, const std::vector<double>& depths,
                                                            bool tangential);
  // The zero correction of a stack without layers.
  StackDepthTable(const LayerStack& stack, double depth, bool tangential);
  // (stack - half-space) of point force f at offset (x, y); z must be the table's depth.
  Stress correction(const Vec3& f, double x, double y, double z) const override;
  bool tangential() const override { return ns_ == 13; }
  double smoothing_length(double) const override { return delta_; }
  double depth() const { return depth_; }
  double r_max() const { return r_max_; }
  double build_seconds() const { return build_seconds_; }
  // The correction of n NORMAL loads (positions px, py, forces fz) at (x, y) at the table's depth,
  // every load within r_max: the sum over loads runs 2-8 loads per SIMD instruction (no log, no
  // branch: the normal sums resampled on nodes uniform in sqrt(r / delta), see the .cpp).
  Stress normal_sum(double x, double y, long n, const double* px, const double* py, const double* fz) const;
  // normal_sum of several tables (depths) at one column (x, y), into out[0 .. n_tables - 1]: the
  // loads' radii and angles computed once for all depths (the volume box's layers).
  static void normal_sums(const StackDepthTable* const* tables, int n_tables, double x, double y, long n,
                          const double* px, const double* py, const double* fz, Stress* out);
  // normal_sum where every load lies within r_max of (x, y), else load by load (correction()).
  Stress normal_loads_correction(double x, double y, double z, long n, const double* px, const double* py,
                                 const double* fz) const override;
  // PointLoadCorrection::add_normal_row in SIMD over the row's nodes (rows of up to 64 nodes
  // within r_max; else node by node).
  void add_normal_row(double fz, int n, const double* dx, double dy, double z, const double* mask, double* out,
                      std::size_t stride) const override;

 private:
  const LayerStack* stack_;
  double depth_, delta_, delta_nodes_ = 0, dr_ = 0 /* in asinh(r / delta_nodes) */, r_max_ = 0, build_seconds_ = 0;
  int ns_ = 4, nr_ = 0;
  std::vector<double> v_;  // [r node][sum]
  double du_ = 0;          // node spacing in sqrt(r / delta)
  double u_per_sqrt_r_ = 0;  // 1 / (du sqrt(delta)): a look-up's node coordinate u = sqrt(r) u_per_sqrt_r_
  int nq_ = 0;             // nodes of q_, the first one the mirror image u = -du
  std::vector<double> q_;  // [sqrt node][normal sum]
  StackDepthTable(const StackTableGrid& grid, double depth, bool tangential, std::vector<double> sums, double seconds);
  Stress normal_one(double dx, double dy, double fz) const;
  void resample_normal_sums();
};

// Per-depth tables made on first use and kept (one per distinct depth; thread-safe look-up), and
// the superposition of point loads through them: point_load (surface material) + correction.
// A table reaches delta 2^k, the smallest such reach covering the request (so the answer depends
// on the request alone, not on earlier ones); every level made is kept.
class StackTables {
 public:
  StackTables(const LayerStack& stack, bool tangential);
  // The table of `depth` reaching at least `reach` [m].
  const StackDepthTable& at(double depth, double reach);
  // Makes the missing tables of these (depth, reach) requests, those sharing a grid in one pass.
  void prepare(const std::vector<std::pair<double, double>>& requests);
  const LayerStack& stack() const { return stack_; }
  double build_seconds() const;
  std::vector<Stress> superpose(const ContactLoads& loads, const std::vector<Vec3>& points);
  // The correction alone (no half-space part) at the points.
  std::vector<Stress> correction(const ContactLoads& loads, const std::vector<Vec3>& points);
  // The same at points in columns: points[d * n_columns + c] for depth d share column c's (x, y)
  // (the volume box's layers); normal loads go through StackDepthTable::normal_sums, the loads'
  // radii and angles once per column for every depth.
  std::vector<Stress> correction_in_columns(const ContactLoads& loads, const std::vector<Vec3>& points, std::size_t n_columns);
  // The correction of patch loads (radius contact_radius, the profile's pressure) at the points:
  // the tables averaged over each patch (PointLoadCorrection::patch_correction) where the radius
  // is at most the correction length, the Hankel quadrature of the patch beyond.
  std::vector<Stress> patch_correction(const ContactLoads& loads, const std::vector<Vec3>& points, PatchProfile profile);
  // Tables for superpose / correction reach at least over this box [m] (the maps' extent, where
  // the deposit will be), so that a spreading deposit does not rebuild them level by level.
  void reach_over(double x_min, double x_max, double y_min, double y_max) {
    has_reach_box_ = true, box_[0] = x_min, box_[1] = x_max, box_[2] = y_min, box_[3] = y_max;
  }

 private:
  std::vector<Stress> evaluate(const ContactLoads& loads, const std::vector<Vec3>& points, bool half_space);
  // Each point's table, reaching over the loads' bounding box (and the reach box) from it.
  std::vector<const StackDepthTable*> tables_for(const ContactLoads& loads, const std::vector<Vec3>& points);
  // (octave of delta, reach level) of a request, and the reach of that level [m].
  std::pair<int, int> key_of(double depth, double reach, double* r_max) const;
  LayerStack stack_;
  bool tangential_;
  bool has_reach_box_ = false;
  double box_[4] = {0, 0, 0, 0};
  std::mutex mutex_;
  static constexpr int kCappedLevel = 1 << 20;
  std::map<std::pair<int, int>, std::unique_ptr<StackTableGrid>> grids_;        // (octave of delta, reach level)
  std::map<std::pair<double, int>, std::unique_ptr<StackDepthTable>> tables_;  // (depth, reach level)
};

}  // namespace depostress
