// How far to trust a run's stress sets, printed by `run` and stored in run.h5 (README "Where the
// fast model holds", "Output"): per set, and for the volume metric (24), two expected errors of
// ||s'|| (fractions), each the WORST over the depths the set covers (planes: their depth; probes:
// each point's depth; lines and the volume box: both ends of their depth range and the depths
// k H / 4 inside it, or its middle):
//  - the point kernel's near-field error at depth d for the largest contact radius a seen in the
//    run: the largest |point - patch| of ||s'|| over 0 <= r <= 3a at depth d, relative to the patch
//    field's peak there (uniform patch: the paper's point loads against the same force spread over
//    its contact disc, on the half-space of the surface material; verification/validity/ maps it
//    against FEM). 0 with the patch kernel (not applicable);
//  - the finite-depth error at depth d: the run's loads at the frame of its largest total load,
//    superposed on the run's substrate model and on the same model on a block of thickness H
//    (substrate.thickness) with a bonded rigid base (the FEM reference's clamped bottom), on
//    <= 64^2 nodes over the loads at depth d: the largest |model - block| of ||s'|| relative to the
//    block field's peak there. The half-space: against one layer of thickness H (layer_plane.h,
//    correction planes by FFT). A stack over a half-space base: against the same stack whose base
//    is cut at H onto a bonded rigid base (SubstrateModel, point-load tables; in or just under a
//    thin top layer taken at depth H / 4, an upper bound). A layer or a stack on a rigid base
//    models its finite depth: 0, reported as "modelled".
#pragma once

#include "common/contact_load.h"
#include "substrate/evaluation_set.h"
#include "substrate/layer_stack.h"
#include "substrate/patch_kernels.h"
#include "substrate/substrate_model.h"
#include "substrate/volume_metric.h"

#include <optional>
#include <string>
#include <vector>

namespace depostress {

// Fraction; 0 when a <= 0 (no contact seen).
double point_kernel_error(double depth, double contact_radius, double nu);
// The half-space against a bonded block of `thickness`. Fraction; 0 without loads; 1 below the
// block (depth > thickness). `patch`: the run's patch kernel.
double halfspace_error(const ContactLoads& loads, double depth, double thickness, double nu,
                       const std::optional<PatchKernelOptions>& patch);

enum class FiniteDepth { Estimated, Modelled };
const char* finite_depth_name(FiniteDepth f);  // "estimated" | "modelled"
// Modelled for a rigid base (a layer, a stack on a rigid base); estimated for a half-space base.
FiniteDepth finite_depth_of(const LayerStack& stack);
// The block the finite-depth error is measured against: `stack` cut at depth `thickness` onto a
// bonded rigid base (the base's material fills the depth down to it; layers reaching below it
// end there). The homogeneous half-space gives one layer of its material.
LayerStack block_of(const LayerStack& stack, double thickness);
// The finite-depth error of a stack over a half-space base against block_of(stack, thickness) at
// each of `depths` (point loads through SubstrateModel's tables). A depth 0 (reachable only with
// the patch kernel) is taken at `surface_depth` > 0, and a depth where the stack's correction
// length (stack_kernels.h) is below `min_correction_length` at that length (assess_sets: H / 4;
// in or just under a thin top layer a table costs seconds, its cost growing like (extent /
// correction length)^2): an upper bound there, the error growing with depth (tests). `depth`:
// where each was evaluated. Fractions; 1 below the block.
struct DepthError {
  double error = 0.0;
  double depth = 0.0;  // [m]
};
std::vector<DepthError> stack_finite_depth_errors(const SubstrateOptions& model, const ContactLoads& loads,
                                                  const std::vector<double>& depths, double thickness,
                                                  double surface_depth, double min_correction_length);

// The depths a set is assessed at: the distinct depths of `point_depths` (up to 8 of them), or
// over the range [min, max] both ends, the depths k H / 4 strictly inside it and, if there is
// none, its middle (ascending).
std::vector<double> sample_depths(const std::vector<double>& point_depths, double thickness, bool as_range);

struct SetValidity {
  std::string name;
  double depth = 0.0;                 // [m] the set's shallowest depth
  double depth_max = 0.0;             // [m] its deepest
  double point_kernel_error = 0.0;    // fraction, worst over the set's depths (0 with the patch kernel)
  double point_kernel_depth = 0.0;    // [m] where
  // The finite-depth error (fraction, worst over the set's depths; 0 when modelled). Named after
  // the half-space, whose error it was first (the run.h5 attribute keeps that name).
  double halfspace_error = 0.0;
  // [m] where; on a stack it may lie below the set (an upper bound, stack_finite_depth_errors).
  double halfspace_depth = 0.0;
  FiniteDepth finite_depth = FiniteDepth::Estimated;
  bool volume = false;                // the volume metric's entry (name kVolumeValidityName)
};

// The name of the volume metric's entry.
inline constexpr const char* kVolumeValidityName = "volume(24)";

// Every set's entry, then (with `volume`) the volume metric's, named kVolumeValidityName.
// `model`: the run's substrate options (its kernel, its load components); `loads`: the frame's
// loads as the run has them (the model drops their tangential part if it does); `contact_radius`:
// the largest seen.
std::vector<SetValidity> assess_sets(const std::vector<EvaluationSet>& sets, const std::optional<BoxZone>& volume,
                                     const SubstrateOptions& model, double thickness, double contact_radius,
                                     const ContactLoads& loads);

// One line for the printout: what the finite-depth error measures on this substrate.
std::string describe_finite_depth(const LayerStack& stack, double thickness);

}  // namespace depostress
