#include "pipeline/frame_stress.h"

#include "pipeline/evaluation_sets.h"

#include <sstream>

namespace depostress {

PlaneMethod plane_method_of(const OutputParams& o) {
  return o.plane_method == "fft" ? PlaneMethod::Fft : o.plane_method == "direct" ? PlaneMethod::Direct : PlaneMethod::Auto;
}

std::optional<PatchKernelOptions> patch_options_of(const OutputParams& o) {
  if (o.kernel != KernelKind::Patch) return std::nullopt;
  PatchKernelOptions p;
  p.profile = o.patch_profile == "hertz" ? PatchProfile::Hertz : PatchProfile::Uniform;
  p.tolerance = kMapPatchTolerance;
  return p;
}

LayerStack stack_of(const SubstrateParams& s) {
  if (s.model == "layer") return LayerStack::single_layer(s.thickness, s.youngs, s.poisson, s.base == "smooth");
  LayerStack stack;
  if (s.model != "layered") {
    stack.base = StackBase::HalfSpace, stack.base_youngs = s.youngs, stack.base_poisson = s.poisson;
    return stack;
  }
  for (const SubstrateLayerParams& l : s.layers)
    stack.layers.push_back(
        {l.thickness, l.youngs, l.poisson, l.frictionless ? LayerInterface::Frictionless : LayerInterface::Bonded});
  stack.base = s.base == "halfspace" ? StackBase::HalfSpace : s.base == "smooth" ? StackBase::RigidSmooth : StackBase::RigidBonded;
  stack.base_youngs = s.base_youngs, stack.base_poisson = s.base_poisson;
  return stack;
}

SubstrateOptions substrate_options_of(const Scene& scene) { return substrate_options_of(scene.substrate, scene.output); }

SubstrateOptions substrate_options_of(const SubstrateParams& substrate, const OutputParams& o) {
  SubstrateOptions opt;
  opt.stack = stack_of(substrate);
  opt.patch = patch_options_of(o);
  opt.normal_only = o.load_components == LoadComponents::Normal;
  opt.plane_method = plane_method_of(o);
  opt.fft_correction_radius = o.fft_correction_radius;
  return opt;
}

LoadModel load_model_of(const OutputParams& o, const SubstrateParams& s) {
  const LayerStack stack = stack_of(s);
  LoadModel m{o.kernel == KernelKind::Patch ? "patch" : "point", o.patch_profile,
              o.load_components == LoadComponents::Normal ? "normal" : "all", s.model,
              s.model == "halfspace" ? 0.0 : s.model == "layer" ? s.thickness : stack.depth(), s.base, ""};
  if (s.model == "layered") m.stack = stack.describe();
  return m;
}

std::unique_ptr<SubstrateModel> evaluator_for(const Scene& scene, std::vector<EvaluationSet> sets) {
  const OutputParams& o = scene.output;
  return std::make_unique<SubstrateModel>(substrate_options_of(scene), std::move(sets),
                                          o.volume.enabled ? std::optional<BoxZone>(volume_zone(o.volume)) : std::nullopt);
}

StressEvaluator::StressEvaluator(std::vector<EvaluationSet> sets, std::optional<BoxZone> volume, double nu,
                                 PlaneMethod method, double fft_correction_radius, std::optional<PatchKernelOptions> patch,
                                 LoadComponents components)
    : options_(SubstrateOptions::half_space(nu)), sets_(std::move(sets)), volume_(volume) {
  options_.patch = patch;
  options_.normal_only = components == LoadComponents::Normal;
  options_.plane_method = method;
  options_.fft_correction_radius = fft_correction_radius;
  model_ = std::make_unique<SubstrateModel>(options_, sets_, volume_);
}

void StressEvaluator::use_layer(const LayerSpec& layer) {
  options_.stack = LayerStack::single_layer(layer.thickness, 70e9, layer.nu, layer.base == LayerSpec::Base::Smooth);
  model_ = std::make_unique<SubstrateModel>(options_, sets_, volume_);
}

}  // namespace depostress
