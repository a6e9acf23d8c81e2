// The substrate model: the one place that knows the substrate. Built once from typed options, it
// answers the stress of a frame's contact loads on every evaluation set (planes, lines, probes),
// the volume metric (24) and at arbitrary points, and picks its own method inside (direct sums,
// FFT planes, tabulated corrections). `run`, `stress` (CSV points and --from), the sweep, the
// validity estimate and `depostress-fem compare` all go through it (docs/layer_model.md,
// "Substrate models").
//
// The registered models (SubstrateKind, chosen from the stack by substrate_kind):
//  * HalfSpace: the paper's superposition (23) of Boussinesq / Cerruti (or patch) solutions;
//  * Layer:     one layer on a rigid base: the half-space of its material plus the closed-form
//               (layer - half-space) correction (layer_kernels.h, layer_plane.h);
//  * Stack:     N layers over a half-space or a rigid base: the half-space of the surface material
//               plus the stack's correction (layer_stack.h, stack_kernels.h).
// Adding a model: a SubstrateKind, its branch in substrate_kind, and its correction in
// substrate_model.cpp's Correction classes (docs/layer_model.md says which files).
#pragma once

#include "common/contact_load.h"
#include "substrate/evaluation_set.h"
#include "substrate/fft_plane.h"
#include "substrate/layer_kernels.h"
#include "substrate/layer_stack.h"
#include "substrate/patch_kernels.h"
#include "substrate/set_stress.h"
#include "substrate/volume_metric.h"

#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace depostress {

enum class PlaneMethod { Auto, Direct, Fft };
enum class SubstrateKind { HalfSpace, Layer, Stack };

struct SubstrateOptions {
  // The substrate. No layers over a HalfSpace base: the homogeneous half-space of base_poisson.
  LayerStack stack;
  // Distributed-load kernels (contact radius of each load); none: point kernels.
  std::optional<PatchKernelOptions> patch;
  bool normal_only = false;  // drop the tangential part of every load before the superposition
  PlaneMethod plane_method = PlaneMethod::Auto;
  double fft_correction_radius = 10.0;  // half-space FFT planes' near-field radius, in spacings

  static SubstrateOptions half_space(double poisson, double youngs = 70e9);
};

SubstrateKind substrate_kind(const LayerStack& stack);
const char* substrate_kind_name(SubstrateKind k);  // "halfspace" | "layer" | "layered"

class SubstrateModel {
 public:
  // `sets` and `volume` (the box of (24)) are what evaluate() answers; at_points() takes any points.
  // Throws std::invalid_argument for a combination the model cannot evaluate (the message says why).
  SubstrateModel(const SubstrateOptions& options, std::vector<EvaluationSet> sets, std::optional<BoxZone> volume);
  virtual ~SubstrateModel();
  SubstrateModel(const SubstrateModel&) = delete;
  SubstrateModel& operator=(const SubstrateModel&) = delete;

  FrameStress evaluate(const ContactLoads& loads);
  // The stress at arbitrary points (x, y, depth) by the model's point method (the one of its
  // lines and probes), after the same load filtering as evaluate().
  std::vector<Stress> at_points(const ContactLoads& loads, const std::vector<Vec3>& points);

  SubstrateKind kind() const { return kind_; }
  const SubstrateOptions& options() const { return options_; }
  // Checks a point against the substrate (throws std::invalid_argument naming the depth and why).
  void check_point(const Vec3& p) const;
  // Checks loads against the substrate (a net tangential load where no horizontal reaction exists).
  void check_loads(const ContactLoads& loads) const;
  // Seconds spent building correction tables (0 off the layered models or before their first use).
  double layer_table_seconds() const;
  // Which path a plane of `n_points` takes for `n_loads` loads under Auto.
  static bool auto_uses_fft(std::size_t n_loads, std::size_t n_points);

 private:
  struct Correction;        // (substrate - half-space of the surface material), per model
  struct LayerCorrection;   // SubstrateKind::Layer
  struct StackCorrection;   // SubstrateKind::Stack

  SubstrateOptions options_;
  SubstrateKind kind_;
  std::vector<EvaluationSet> sets_;
  std::optional<BoxZone> volume_;
  double nu_;  // the surface material's (the half-space part)
  std::unique_ptr<Correction> correction_;  // null on the half-space

  FrameStress evaluate_loads(const ContactLoads& loads);
  std::vector<Stress> direct(const ContactLoads& loads, const std::vector<Vec3>& points) const;
  std::vector<Stress> points_stress(const ContactLoads& loads, const std::vector<Vec3>& points);
  double peak_under_loads(const EvaluationSet& set, const ContactLoads& loads, const std::vector<Stress>& correction) const;
  static PlaneGrid grid_of(const EvaluationSet& set);
  // The volume box's cell midpoints of layer k as a plane grid.
  PlaneGrid volume_grid(int k) const;
  std::vector<std::unique_ptr<FftPlane>> fft_;  // per set, created lazily
  FftPlane& fft_plane(std::unique_ptr<FftPlane>& slot, const PlaneGrid& grid, const ContactLoads& loads);
  // The volume metric by FFT, one plane per layer of cell midpoints, each grid extended (same
  // spacing) over the planes' extent so that the loads there are gridded, not summed directly.
  std::vector<std::unique_ptr<FftPlane>> volume_layers_;  // made on first use (and anew when a table grows)
  std::vector<PlaneGrid> volume_layer_grids_;
  int volume_offset_x_ = 0, volume_offset_y_ = 0;
  double volume_metric_fft(const ContactLoads& loads);
};

}  // namespace depostress
