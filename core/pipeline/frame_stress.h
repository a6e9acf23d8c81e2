// Stress of one frame on every evaluation set, plus the volume metric (24) and peak values.
#pragma once

#include "common/contact_load.h"
#include "pipeline/evaluation_sets.h"
#include "scene/scene.h"
#include "substrate/fft_plane.h"
#include "substrate/layer_kernels.h"
#include "substrate/set_stress.h"
#include "substrate/superposition.h"

#include <memory>

#include <optional>
#include <vector>

namespace depostress {

enum class PlaneMethod { Auto, Direct, Fft };

// Evaluates the declared sets frame after frame; planes may use the FFT path, whose plans and
// kernel transforms are made on first use and reused for every later frame.
// The stress-path choices of a scene's [output] section, shared by `run` and `stress --from`.
PlaneMethod plane_method_of(const OutputParams& o);
LoadModel load_model_of(const OutputParams& o, const SubstrateParams& s);
// The layer of substrate.model = "layer", else none (the half-space).
std::optional<LayerSpec> layer_of(const SubstrateParams& s);

class LayerFftPlane;
class LayerCorrectionGrid;
class LayerCorrectionTable;
std::optional<PatchKernelOptions> patch_options_of(const OutputParams& o);

class StressEvaluator {
 public:
  // `patch`: distributed-load kernels (contact radius of each load); null: point kernels.
  // `components`: Normal drops the tangential part of every load before the superposition.
  StressEvaluator(std::vector<EvaluationSet> sets, std::optional<BoxZone> volume, double nu, PlaneMethod method,
                  double fft_correction_radius, std::optional<PatchKernelOptions> patch = std::nullopt,
                  LoadComponents components = LoadComponents::All);
  ~StressEvaluator();
  FrameStress evaluate(const ContactLoads& loads);
  // Superpose on an elastic layer instead of the half-space: planes and the volume metric as the
  // half-space path plus the (layer - half-space) correction. Point kernel: the correction from
  // one LayerCorrectionTable per run (substrate/layer_kernels.h, built on first use), by
  // LayerCorrectionGrid convolutions on planes and volume layers and by table look-ups on lines
  // and probes (docs/layer_model.md, "Tabulated correction"). Patch kernel: correction planes by
  // LayerFftPlane, lines, probes and the volume by the Hankel integrals (~100 us per load and point).
  void use_layer(const LayerSpec& layer);
  // Seconds spent building the layer table (0 before its first use or off the layer).
  double layer_table_seconds() const;
  // Which path a plane of `n_points` takes for `n_loads` loads under Auto.
  static bool auto_uses_fft(std::size_t n_loads, std::size_t n_points);

 private:
  std::vector<EvaluationSet> sets_;
  std::optional<BoxZone> volume_;
  double nu_;
  PlaneMethod method_;
  double correction_radius_;
  std::optional<PatchKernelOptions> patch_;
  LoadComponents components_;
  FrameStress evaluate_loads(const ContactLoads& loads);
  std::vector<Stress> direct(const ContactLoads& loads, const std::vector<Vec3>& points) const;
  double peak_under_loads(const EvaluationSet& set, const ContactLoads& loads, const std::vector<Stress>& correction) const;
  static PlaneGrid grid_of(const EvaluationSet& set);
  std::vector<std::unique_ptr<FftPlane>> fft_;  // per set, created lazily
  std::optional<LayerSpec> layer_;
  std::vector<std::unique_ptr<LayerFftPlane>> layer_correction_;  // per set (planes), lazily
  std::vector<std::unique_ptr<LayerFftPlane>> volume_corrections_;  // per volume layer
  // Point kernel on the layer: the shared table, and correction grids per set / volume layer.
  std::unique_ptr<LayerCorrectionTable> layer_table_;
  std::vector<std::unique_ptr<LayerCorrectionGrid>> layer_grids_, volume_grids_;
  const LayerCorrectionTable& layer_table();
  std::vector<Stress> layer_grid_correction(std::unique_ptr<LayerCorrectionGrid>& slot, const PlaneGrid& grid,
                                            const ContactLoads& loads);
  // The volume box's cell midpoints of layer k as a plane grid.
  PlaneGrid volume_grid(int k) const;
  // The correction plane in `slot` (made on first use) evaluated for `loads`.
  std::vector<Stress> layer_correction(std::unique_ptr<LayerFftPlane>& slot, const PlaneGrid& grid,
                                       const ContactLoads& loads);
  std::vector<Stress> layer_direct(const ContactLoads& loads, const std::vector<Vec3>& points);
  // The volume metric by FFT, one plane per layer of cell midpoints, each grid extended (same
  // spacing) over the planes' extent so that the loads there are gridded, not summed directly.
  std::vector<std::unique_ptr<FftPlane>> volume_layers_;
  int volume_offset_x_ = 0, volume_offset_y_ = 0;
  double volume_metric_fft(const ContactLoads& loads);
};


// The evaluator of a scene's [output] and [substrate] sections for `sets`: the one construction
// shared by `run` and `stress --from`.
std::unique_ptr<StressEvaluator> evaluator_for(const Scene& scene, std::vector<EvaluationSet> sets);

}  // namespace depostress
