// The scene's [substrate] and [output] sections as the substrate model's typed options
// (substrate/substrate_model.h): the one conversion shared by `run`, `stress` and `stress --from`.
#pragma once

#include "common/contact_load.h"
#include "pipeline/evaluation_sets.h"
#include "scene/scene.h"
#include "substrate/layer_kernels.h"
#include "substrate/substrate_model.h"

#include <memory>
#include <optional>
#include <vector>

namespace depostress {

PlaneMethod plane_method_of(const OutputParams& o);
std::optional<PatchKernelOptions> patch_options_of(const OutputParams& o);
// The substrate as a stack: "halfspace" no layers over a half-space of (youngs, poisson); "layer"
// one layer on a rigid base; "layered" the scene's layers over its base.
LayerStack stack_of(const SubstrateParams& s);
SubstrateOptions substrate_options_of(const Scene& scene);
// The same from a substrate table and the output's kernel keys (`stress` on CSV points builds its
// OutputParams from its flags): the one conversion of substrate parameters into the model's options.
SubstrateOptions substrate_options_of(const SubstrateParams& substrate, const OutputParams& output);
// What run.h5's /load_model records of the model.
LoadModel load_model_of(const OutputParams& o, const SubstrateParams& s);

// The model of a scene's [output] and [substrate] sections for `sets` (and its volume box).
std::unique_ptr<SubstrateModel> evaluator_for(const Scene& scene, std::vector<EvaluationSet> sets);

// The substrate model under its earlier name and constructor (a half-space of Poisson ratio nu,
// or, after use_layer, one layer on a rigid base): kept for the tests written against it.
class StressEvaluator {
 public:
  StressEvaluator(std::vector<EvaluationSet> sets, std::optional<BoxZone> volume, double nu, PlaneMethod method,
                  double fft_correction_radius, std::optional<PatchKernelOptions> patch = std::nullopt,
                  LoadComponents components = LoadComponents::All);
  FrameStress evaluate(const ContactLoads& loads) { return model_->evaluate(loads); }
  void use_layer(const LayerSpec& layer);
  double layer_table_seconds() const { return model_->layer_table_seconds(); }
  static bool auto_uses_fft(std::size_t n_loads, std::size_t n_points) {
    return SubstrateModel::auto_uses_fft(n_loads, n_points);
  }

 private:
  SubstrateOptions options_;
  std::vector<EvaluationSet> sets_;
  std::optional<BoxZone> volume_;
  std::unique_ptr<SubstrateModel> model_;
};

}  // namespace depostress
