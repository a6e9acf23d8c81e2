// The one parameter struct of the FEM reference (block_elasticity.h): the block, its material and
// supports, the elements, the mesh and its refinement, the solver, and the nested-mesh loop that
// gives every answer its error estimate (estimate.h). Plain data: no deal.II here.
#pragma once

#include "substrate/patch_kernels.h"

#include <cstddef>
#include <string>
#include <vector>

namespace depostress::fem {

// The load profile is core's (the patch kernels of the superposition use the same two profiles).
using PatchProfile = depostress::PatchProfile;
enum class BottomSupport { Clamped, Rollers };
enum class SideSupport { Free, Rollers };

// The contact at a layer's bottom face. Only Bonded is in the FEM: a frictionless interface needs
// the two sides' tangential displacements to be separate unknowns (double nodes tied in the normal
// direction, or contact constraints), which one continuous FE space on one conforming mesh does not
// have; BlockElasticity refuses such a stack (block_elasticity.h) rather than bonding it silently.
enum class InterfaceContact { Bonded, Frictionless };

// One isotropic layer of a layered block, top down (BlockParameters::layers).
struct Layer {
  double thickness = 0.0;  // [m]
  double youngs = 0.0;     // [Pa]
  double poisson = 0.0;
  InterfaceContact interface = InterfaceContact::Bonded;  // at this layer's bottom face
};

// The nested-mesh loop of BlockElasticity::run (the GCI estimate: estimate.h).
struct EstimateOptions {
  double target_error = 1e-2;     // relative to each query's scale
  std::size_t max_dofs = 600000;  // the next mesh is not solved if it would have more DoFs
  unsigned int min_levels = 3;    // meshes always solved (3: an observed order)
  unsigned int max_levels = 7;
  // [m] cell size near the loads on the first mesh of the loop (0: BlockParameters::refine_target,
  // or the smallest contact radius when that is 0 too)
  double load_target = 0.0;
  bool verbose = false;           // one line per mesh on rank 0
};

struct BlockParameters {
  // Block
  double width = 1.0;       // [m] L (the block spans [-L/2, L/2]^2 around `center`)
  double depth = 1.0;       // [m] H
  double center_x = 0.0, center_y = 0.0;  // [m] block axis in the surface
  BottomSupport bottom = BottomSupport::Clamped;
  SideSupport sides = SideSupport::Free;
  // Material: `layers` top down, then youngs/poisson from the last layer's bottom down to the
  // depth H (a half-space base modelled by a deep block). Layers that reach H (their thicknesses
  // sum to H) sit on the block's bottom support: a rigid base, bonded (Clamped) or smooth (Rollers),
  // and youngs/poisson are then unused. No layers: one homogeneous block.
  double youngs = 70e9;     // [Pa]
  double poisson = 0.3;
  std::vector<Layer> layers;
  // Loads: every contact load is a patch of its contact radius with this profile
  PatchProfile profile = PatchProfile::Uniform;
  // Elements
  unsigned int degree = 2;
  // Mesh
  unsigned int base_cells = 4;         // cells per side on the coarsest mesh (depth scaled to keep cubes)
  // Coarse cells: width s0 = min(L / base_cells, H / 2) at the block axis, growing by this factor
  // per cell toward the sides (1: uniform); n_z = max(2, round(H / s0)) uniform layers in depth.
  // With `layers`: every interface is a z-plane of cell faces, each layer i gets
  // max(2, round(t_i / s0)) uniform cells through its thickness and the base below the last
  // layer max(1, round(t_base / s0)); refinement only splits cells, so every later mesh keeps the
  // interfaces on faces and at least two cells through each layer.
  // > 1 keeps thin layers (H << L) from starting with flat cells everywhere.
  double coarse_grading = 1.0;
  double refine_depth = 4.0;           // the refined zone reaches this many patch radii deep
  // Zone cells whose top lies d > a deep only need to be below target * d / a (the field under a
  // patch varies on the scale of the depth); false: the same target all the way down.
  bool depth_grading = false;
  unsigned int local_refinements = 3;  // geometric refinement toward every patch
  double refine_target = 0.0;          // [m] stop refining a cell near a patch below this size (0: patch radius/2)
  // A gmsh mesh (.msh) of the block instead of the generated one: its top face must be z = 0 and its
  // faces carry physical tags 0..5 = x-, x+, y-, y+, bottom, top (meshes/block.geo writes them).
  // width/depth/center are then taken from the mesh. With layers its cells must not cross an
  // interface depth (each cell's material is the layer of its centre's depth; its physical volume
  // tags are not read), else an InputError names the interface.
  std::string mesh_file;
  // Kelly-estimator refinement cycles after the geometric ones: solve with the mesh loads, refine
  // the `kelly_fraction` of cells with the largest indicator, rebuild (0: geometric only).
  unsigned int kelly_cycles = 0;
  double kelly_fraction = 0.3;
  // Solver
  double solver_tolerance = 1e-10;  // relative residual
  bool rigid_body_modes = true;     // hand ML the rotations too (not only translations)
  // Nested meshes and the error estimate (BlockElasticity::run)
  EstimateOptions refinement;
};

struct SolveInfo {
  std::size_t n_dofs = 0, n_cells = 0;
  unsigned int n_ranks = 1;
  unsigned int cg_iterations = 0;
  double matrix_seconds = 0.0;  // mesh, DoFs and matrix (part of setup)
  double setup_seconds = 0.0, assemble_seconds = 0.0, solve_seconds = 0.0;
  double applied_force[3] = {0, 0, 0};  // [N] integrated patch tractions, substrate frame
  // Patches that missed every quadrature point of the top faces (smaller than their spacing) and
  // were applied as point forces at their centres (block_elasticity.cpp, assemble_rhs).
  unsigned int point_loads = 0;
};

}  // namespace depostress::fem
