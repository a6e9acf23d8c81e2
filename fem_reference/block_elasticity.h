// The FEM reference: quasi-static isotropic linear elasticity of a finite block L x L x H whose top
// face z = 0 carries traction patches (the contact loads of a frame), the solid below it.
//   -div(sigma(u)) = 0,  sigma = lambda tr(eps) 1 + 2 mu eps
//   top: t = patch tractions (zero elsewhere); sides: traction-free or rollers; bottom: clamped or rollers.
// Q2 elements by default, Trilinos CG preconditioned by ML's AMG with the six rigid-body modes as
// near-null space. The matrix and the preconditioner are built once per mesh; every frame is one
// more right-hand side. Stresses are returned in the substrate frame (x, y, depth = -z).
//
// One problem class in the shape of deal.II's step-40 tutorial: make_grid, setup_system,
// assemble_system, solve, refine_grid, output_results and run (the cycle of nested meshes that
// gives every answer its error estimate, estimate.h), a TimerOutput with one section per step, a
// ConditionalOStream that prints on rank 0 only, and one parameter struct (parameters.h).
// Layered blocks (BlockParameters::layers, issue 22): isotropic layers top down over the block's
// own material (a half-space base modelled by a deep block) or reaching the bottom (a rigid base:
// clamped = bonded, rollers = smooth). Every cell's material_id is the layer of its centre's depth
// (the base below the last layer: id = number of layers) and assembly takes lambda, mu per cell;
// the coarse mesh has cell faces on every interface depth and at least two cells through each
// layer, which refinement keeps (parameters.h). Interfaces are bonded: the FE space is continuous
// across them. A frictionless interface between two materials is not in the FEM (it needs double
// nodes or contact constraints, parameters.h) and is refused with an InputError; a frictionless
// contact of the last layer with a rigid base is the rollers bottom. Limits: refinement is
// isotropic, so a layer much thinner than the coarse cells keeps flat cells (width s0 against
// t/2; CG iterations grow, test_fem_layered); Kelly cycles see the physical jump of the gradient
// at an interface and refine there too. A gmsh mesh's cells must not cross an interface (refused).
// MPI: the mesh is a p4est distributed triangulation over MPI_COMM_WORLD; every public member
// function is collective (all ranks call it with the same arguments) and returns the same answer
// on every rank.
#pragma once

#include "common/contact_load.h"
#include "estimate.h"
#include "parameters.h"
#include "substrate/stress_tensor.h"

#include <deal.II/base/conditional_ostream.h>
#include <deal.II/base/index_set.h>
#include <deal.II/base/point.h>
#include <deal.II/base/timer.h>
#include <deal.II/distributed/tria.h>
#include <deal.II/dofs/dof_handler.h>
#include <deal.II/fe/fe_system.h>
#include <deal.II/fe/mapping_q1.h>
#include <deal.II/lac/affine_constraints.h>
#include <deal.II/lac/trilinos_precondition.h>
#include <deal.II/lac/trilinos_sparse_matrix.h>
#include <deal.II/lac/trilinos_vector.h>

#include <memory>
#include <string>
#include <vector>

class Epetra_MultiVector;

namespace depostress::fem {

class BlockElasticity {
 public:
  // make_grid: the coarse block (or the gmsh mesh), refined geometrically toward the patches of
  // `mesh_loads` (usually every frame's), then `kelly_cycles` Kelly cycles. A patch that does not
  // lie wholly on the block's top face is an InputError.
  BlockElasticity(const BlockParameters& params, const ContactLoads& mesh_loads);
  ~BlockElasticity();

  // The cycle of nested meshes (parameters().refinement): on mesh k the cells near the loads are
  // refined to load_target / 2^k and those holding a query point to its point_target / 2^k
  // (refine_grid), the system is set up and assembled, every load case solved and every query
  // evaluated, and the GCI estimate (estimate.h) updated; it stops when the estimate of the queries
  // that drive the refinement is below target_error (after min_levels meshes), the next mesh would
  // exceed max_dofs, or max_levels meshes are solved. The block keeps the finest mesh and the
  // solution of the last load case.
  EstimateResult run(const std::vector<ContactLoads>& load_cases, const std::vector<EstimateQuery>& queries);

  // One more geometric refinement: the zone near every mesh load down to cells of `load_target` [m]
  // (the criterion of make_grid), and every cell holding one of `points` (substrate frame) down to
  // that point's `point_targets[i]` [m]. Never coarsens, so the meshes are nested. Distributes the
  // DoFs and returns their number (a caller can check a DoF budget before paying for the matrix);
  // the next solve() sets up and assembles the system for the new mesh.
  std::size_t refine_grid(double load_target, const std::vector<Vec3>& points, const std::vector<double>& point_targets);
  // setup_system + assemble_system (matrix and AMG) for the current mesh, unless already done.
  void assemble_system();
  // Solves for one frame's loads (each a patch of its contact_radius), plus a uniform pressure
  // `top_pressure` [Pa] (> 0 presses) over the whole top face, and keeps the solution.
  SolveInfo solve(const ContactLoads& loads, double top_pressure = 0.0);
  // Stress of the last solution at points (x, y, depth) in the substrate frame. Points on the
  // block's boundary (the top face, the base z = H, the sides) are moved inward by 1e-9 of the
  // block's size so that they fall inside a cell (the stress there is the one-sided limit);
  // points further outside than 1e-6 of the size are an InputError naming the first of them.
  // A point on a layer interface (within 1e-7 of the largest cell's height) is moved that far up:
  // its stress is the upper layer's one-sided limit (sigma_zz, sigma_xz, sigma_yz are continuous
  // across a bonded interface, sigma_xx, sigma_yy, sigma_xy jump).
  std::vector<Stress> stress_at(const std::vector<Vec3>& points) const;
  // Displacement of the last solution [m] at the same points, substrate frame (ux, uy, u_depth:
  // positive downward).
  std::vector<Vec3> displacement_at(const std::vector<Vec3>& points) const;
  // ParaView output of the last solution: DIR/BASENAME_NNNN.pvtu (+ one .vtu per rank) with the
  // displacement, the substrate-frame stress components, |s'| and von Mises, and the MPI rank.
  void output_results(const std::string& directory, const std::string& basename, unsigned int counter) const;

  const SolveInfo& info() const { return info_; }
  const BlockParameters& parameters() const { return params_; }
  // The wall time of every section so far (make grid, refine grid, setup, assemble, solve, ...).
  void print_timing_summary() const;
  // The material (layer index top down; the base = number of layers) at a depth [m]; a depth on an
  // interface belongs to the layer above.
  unsigned int material_at_depth(double depth) const;
  // The block's bounding box in the substrate frame (x, y, depth): from the parameters or the mesh.
  Vec3 lower_corner() const;
  Vec3 upper_corner() const;

 private:
  void make_grid();
  void make_coarse_mesh();
  void check_mesh_tags() const;
  void check_layers() const;
  // Material ids of the coarse cells by depth, a check that none crosses an interface, and (gmsh
  // meshes) refinement until every layer has at least two cells through its thickness.
  void assign_materials();
  // Points (substrate frame) to world points inside the block: boundary and interface nudges.
  std::vector<dealii::Point<3>> world_points(const std::vector<Vec3>& points) const;
  // Geometric cycles toward the mesh loads and the points (see refine_grid), at most `max_cycles`.
  void refine_grid_geometric(double load_target, const std::vector<Vec3>& points,
                             const std::vector<double>& point_targets, unsigned int max_cycles);
  // One Kelly cycle: solve with the mesh loads, refine the kelly_fraction of cells with the largest
  // jump of the stress across their faces.
  void refine_grid_kelly();
  void setup_system();
  void assemble_matrix();
  void build_preconditioner();
  void assemble_rhs(const ContactLoads& loads, double top_pressure);

  BlockParameters params_;
  MPI_Comm mpi_communicator_;
  dealii::ConditionalOStream pcout_;
  mutable dealii::TimerOutput computing_timer_;
  // Lame constants [Pa] per material id (layers top down, then the block's own material) and the
  // depths [m] of the layers' bottom faces.
  std::vector<double> lambda_, mu_;
  std::vector<double> layer_bottoms_;
  dealii::parallel::distributed::Triangulation<3> triangulation_;
  dealii::MappingQ1<3> mapping_;
  dealii::FESystem<3> fe_;
  dealii::DoFHandler<3> dof_handler_;
  dealii::IndexSet locally_owned_dofs_, locally_relevant_dofs_;
  dealii::AffineConstraints<double> constraints_;
  dealii::TrilinosWrappers::SparseMatrix system_matrix_;
  dealii::TrilinosWrappers::MPI::Vector locally_relevant_solution_, solution_, system_rhs_;
  dealii::TrilinosWrappers::PreconditionAMG amg_;
  Teuchos::ParameterList ml_parameters_;
  std::unique_ptr<Epetra_MultiVector> constant_modes_, rigid_modes_;
  dealii::Point<3> box_lo_, box_hi_;
  SolveInfo info_;
  ContactLoads mesh_loads_;
  bool system_assembled_ = false;
};

}  // namespace depostress::fem
