// The FEM reference: quasi-static isotropic linear elasticity of a finite block L x L x H whose top
// face z = 0 carries traction patches (the contact loads of a frame), the solid below it.
//   -div(sigma(u)) = 0,  sigma = lambda tr(eps) 1 + 2 mu eps
//   top: t = patch tractions (zero elsewhere); sides: traction-free or rollers; bottom: clamped or rollers.
// Q2 elements by default, Trilinos CG preconditioned by ML's AMG with the six rigid-body modes as
// near-null space. The matrix and the preconditioner are built once per mesh; every frame is one
// more right-hand side. Stresses are returned in the substrate frame (x, y, depth = -z).
#pragma once

#include "common/contact_load.h"
#include "substrate/stress_tensor.h"

#include <memory>
#include <string>
#include <vector>

namespace depostress::fem {

enum class PatchProfile { Uniform, Hertz };
enum class BottomSupport { Clamped, Rollers };
enum class SideSupport { Free, Rollers };

struct BlockParameters {
  double width = 1.0;       // [m] L (the block spans [-L/2, L/2]^2 around `center`)
  double depth = 1.0;       // [m] H
  double center_x = 0.0, center_y = 0.0;  // [m] block axis in the surface
  double youngs = 70e9;     // [Pa]
  double poisson = 0.3;
  unsigned int degree = 2;
  unsigned int base_cells = 4;         // cells per side on the coarsest mesh (depth scaled to keep cubes)
  unsigned int local_refinements = 3;  // geometric refinement toward every patch
  double refine_target = 0.0;          // [m] stop refining a cell near a patch below this size (0: patch radius/2)
  BottomSupport bottom = BottomSupport::Clamped;
  SideSupport sides = SideSupport::Free;
  PatchProfile profile = PatchProfile::Uniform;
  double solver_tolerance = 1e-10;  // relative residual
  bool rigid_body_modes = true;     // hand ML the rotations too (not only translations)
};

struct SolveInfo {
  std::size_t n_dofs = 0, n_cells = 0;
  unsigned int cg_iterations = 0;
  double matrix_seconds = 0.0;  // mesh, DoFs and matrix (part of setup)
  double setup_seconds = 0.0, assemble_seconds = 0.0, solve_seconds = 0.0;
  double applied_force[3] = {0, 0, 0};  // [N] integrated patch tractions, substrate frame
};

class BlockElasticity {
 public:
  // `mesh_loads` are the loads whose patches the mesh is refined toward (usually every frame's).
  BlockElasticity(const BlockParameters& params, const ContactLoads& mesh_loads);
  ~BlockElasticity();

  // Solves for one frame's loads (each a patch of its contact_radius) and keeps the solution.
  SolveInfo solve(const ContactLoads& loads);
  // Stress of the last solution at points (x, y, depth) in the substrate frame.
  std::vector<Stress> stress_at(const std::vector<Vec3>& points) const;
  const SolveInfo& info() const;

 private:
  class Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace depostress::fem
