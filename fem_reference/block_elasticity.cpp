#include "block_elasticity.h"

#include <deal.II/base/quadrature_lib.h>
#include <deal.II/base/timer.h>
#include <deal.II/dofs/dof_handler.h>
#include <deal.II/dofs/dof_tools.h>
#include <deal.II/fe/fe_q.h>
#include <deal.II/fe/fe_system.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/fe/mapping_q1.h>
#include <deal.II/grid/grid_generator.h>
#include <deal.II/grid/tria.h>
#include <deal.II/lac/affine_constraints.h>
#include <deal.II/lac/dynamic_sparsity_pattern.h>
#include <deal.II/lac/solver_cg.h>
#include <deal.II/lac/solver_control.h>
#include <deal.II/lac/trilinos_precondition.h>
#include <deal.II/lac/trilinos_sparse_matrix.h>
#include <deal.II/lac/trilinos_vector.h>
#include <deal.II/lac/vector.h>
#include <deal.II/numerics/vector_tools.h>

#include <Epetra_MultiVector.h>

#include <cmath>
#include <stdexcept>

namespace depostress::fem {

using namespace dealii;

namespace {
constexpr types::boundary_id kSideXMin = 0, kSideXMax = 1, kSideYMin = 2, kSideYMax = 3, kBottom = 4, kTop = 5;
}

class BlockElasticity::Impl {
 public:
  Impl(const BlockParameters& p, const ContactLoads& mesh_loads)
      : params_(p), fe_(FE_Q<3>(p.degree), 3), dof_handler_(triangulation_) {
    if (p.bottom == BottomSupport::Rollers && p.sides == SideSupport::Free)
      throw std::invalid_argument("bottom rollers need side rollers (else the block can slide and spin)");
    lambda_ = p.youngs * p.poisson / ((1.0 + p.poisson) * (1.0 - 2.0 * p.poisson));
    mu_ = p.youngs / (2.0 * (1.0 + p.poisson));
    Timer timer;
    make_grid(mesh_loads);
    setup_system();
    assemble_matrix();
    info_.matrix_seconds = timer.wall_time();
    build_preconditioner();
    info_.setup_seconds = timer.wall_time();
  }

  SolveInfo solve(const ContactLoads& loads) {
    Timer timer;
    assemble_rhs(loads);
    info_.assemble_seconds = timer.wall_time();
    timer.restart();
    // CG to a relative residual; the preconditioner is reused from the constructor.
    SolverControl control(20000, params_.solver_tolerance * rhs_.l2_norm());
    SolverCG<TrilinosWrappers::MPI::Vector> cg(control);
    solution_ = 0.0;
    if (rhs_.l2_norm() > 0.0) cg.solve(matrix_, solution_, rhs_, amg_);
    constraints_.distribute(solution_);
    info_.cg_iterations = control.last_step();
    info_.solve_seconds = timer.wall_time();
    local_solution_.reinit(dof_handler_.n_dofs());
    for (types::global_dof_index i = 0; i < dof_handler_.n_dofs(); ++i) local_solution_[i] = solution_[i];
    return info_;
  }

  std::vector<Stress> stress_at(const std::vector<Vec3>& points) const {
    std::vector<Stress> out;
    out.reserve(points.size());
    std::vector<Tensor<1, 3>> grad(3);
    for (const Vec3& q : points) {
      const Point<3> x(q.x(), q.y(), -q.z());
      VectorTools::point_gradient(dof_handler_, local_solution_, x, grad);
      // eps = sym(grad u); sigma = lambda tr(eps) 1 + 2 mu eps (world frame, z up).
      double e[3][3];
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) e[i][j] = 0.5 * (grad[i][j] + grad[j][i]);
      const double tr = e[0][0] + e[1][1] + e[2][2];
      Stress s;
      s.xx = lambda_ * tr + 2 * mu_ * e[0][0];
      s.yy = lambda_ * tr + 2 * mu_ * e[1][1];
      s.zz = lambda_ * tr + 2 * mu_ * e[2][2];
      s.xy = 2 * mu_ * e[0][1];
      // Substrate frame: depth = -z flips the sign of the shear components with one z index.
      s.yz = -2 * mu_ * e[1][2];
      s.zx = -2 * mu_ * e[2][0];
      out.push_back(s);
    }
    return out;
  }

  const SolveInfo& info() const { return info_; }

 private:
  // Coarse block of near-cubic cells, refined toward every patch until cells are below the target.
  void make_grid(const ContactLoads& loads) {
    const double l = params_.width, h = params_.depth;
    const unsigned int n_xy = params_.base_cells;
    const unsigned int n_z = std::max(1u, static_cast<unsigned int>(std::lround(n_xy * h / l)));
    const Point<3> lo(params_.center_x - l / 2, params_.center_y - l / 2, -h);
    const Point<3> hi(params_.center_x + l / 2, params_.center_y + l / 2, 0.0);
    GridGenerator::subdivided_hyper_rectangle(triangulation_, {n_xy, n_xy, n_z}, lo, hi, /*colorize=*/true);
    double smallest_patch = 1e300;
    for (const ContactLoad& c : loads) smallest_patch = std::min(smallest_patch, c.contact_radius);
    const double target = params_.refine_target > 0 ? params_.refine_target : 0.5 * smallest_patch;
    for (unsigned int cycle = 0; cycle < params_.local_refinements; ++cycle) {
      bool any = false;
      for (const auto& cell : triangulation_.active_cell_iterators()) {
        const double cell_h = cell->extent_in_direction(0);
        if (cell_h <= target) continue;
        const Point<3> c = cell->center();
        for (const ContactLoad& load : loads) {
          const double dx = c[0] - load.position.x(), dy = c[1] - load.position.y();
          const double reach = 1.5 * cell_h + load.contact_radius;
          // The refined zone reaches 4 a deep: the axis closed forms are compared down to 3 a.
          if (dx * dx + dy * dy < reach * reach && -c[2] < 1.5 * cell_h + 4.0 * load.contact_radius) {
            cell->set_refine_flag();
            any = true;
            break;
          }
        }
      }
      if (!any) break;
      triangulation_.execute_coarsening_and_refinement();
    }
    info_.n_cells = triangulation_.n_active_cells();
  }

  void setup_system() {
    dof_handler_.distribute_dofs(fe_);
    info_.n_dofs = dof_handler_.n_dofs();
    constraints_.clear();
    DoFTools::make_hanging_node_constraints(dof_handler_, constraints_);
    const Functions::ZeroFunction<3> zero(3);
    if (params_.bottom == BottomSupport::Clamped) {
      VectorTools::interpolate_boundary_values(dof_handler_, kBottom, zero, constraints_);
    } else {
      VectorTools::interpolate_boundary_values(dof_handler_, kBottom, zero, constraints_, ComponentMask({false, false, true}));
    }
    if (params_.sides == SideSupport::Rollers) {
      for (auto id : {kSideXMin, kSideXMax})
        VectorTools::interpolate_boundary_values(dof_handler_, id, zero, constraints_, ComponentMask({true, false, false}));
      for (auto id : {kSideYMin, kSideYMax})
        VectorTools::interpolate_boundary_values(dof_handler_, id, zero, constraints_, ComponentMask({false, true, false}));
    }
    constraints_.close();
    DynamicSparsityPattern dsp(dof_handler_.n_dofs());
    DoFTools::make_sparsity_pattern(dof_handler_, dsp, constraints_, /*keep_constrained_dofs=*/false);
    matrix_.reinit(dsp);
    const IndexSet all = complete_index_set(dof_handler_.n_dofs());
    solution_.reinit(all, MPI_COMM_WORLD);
    rhs_.reinit(all, MPI_COMM_WORLD);
  }

  void assemble_matrix() {
    const QGauss<3> quadrature(params_.degree + 1);
    FEValues<3> fe_values(fe_, quadrature, update_gradients | update_JxW_values);
    const FEValuesExtractors::Vector u(0);
    const unsigned int n = fe_.n_dofs_per_cell();
    FullMatrix<double> cell_matrix(n, n);
    std::vector<types::global_dof_index> dofs(n);
    std::vector<SymmetricTensor<2, 3>> eps(n);
    std::vector<double> div(n);
    for (const auto& cell : dof_handler_.active_cell_iterators()) {
      fe_values.reinit(cell);
      cell_matrix = 0;
      for (unsigned int q = 0; q < quadrature.size(); ++q) {
        for (unsigned int i = 0; i < n; ++i) eps[i] = fe_values[u].symmetric_gradient(i, q), div[i] = fe_values[u].divergence(i, q);
        const double jxw = fe_values.JxW(q);
        for (unsigned int i = 0; i < n; ++i)
          for (unsigned int j = 0; j <= i; ++j)
            // (lambda div u, div v) + (2 mu eps(u), eps(v)); symmetric, lower half first
            cell_matrix(i, j) += (lambda_ * div[i] * div[j] + 2 * mu_ * (eps[i] * eps[j])) * jxw;
      }
      for (unsigned int i = 0; i < n; ++i)
        for (unsigned int j = i + 1; j < n; ++j) cell_matrix(i, j) = cell_matrix(j, i);
      cell->get_dof_indices(dofs);
      constraints_.distribute_local_to_global(cell_matrix, dofs, matrix_);
    }
    matrix_.compress(VectorOperation::add);
  }

  // ML smoothed aggregation; the near-null space is the six rigid-body modes built from the
  // support points (deal.II 9.4 has no DoFTools::extract_rigid_body_modes).
  void build_preconditioner() {
    TrilinosWrappers::PreconditionAMG::AdditionalData data;
    data.elliptic = true;
    data.higher_order_elements = params_.degree > 1;
    data.smoother_sweeps = 2;
    // ML's default threshold: 0.02 halved the CG iterations' cost but tripled the setup (measured).
    data.aggregation_threshold = 1e-4;
    DoFTools::extract_constant_modes(dof_handler_, ComponentMask(3, true), data.constant_modes);
    data.set_parameters(ml_parameters_, constant_modes_, matrix_);
    if (params_.rigid_body_modes) {
      std::vector<Point<3>> support(dof_handler_.n_dofs());
      DoFTools::map_dofs_to_support_points(MappingQ1<3>(), dof_handler_, support);
      std::vector<unsigned int> component(dof_handler_.n_dofs());
      std::vector<types::global_dof_index> dofs(fe_.n_dofs_per_cell());
      for (const auto& cell : dof_handler_.active_cell_iterators()) {
        cell->get_dof_indices(dofs);
        for (unsigned int i = 0; i < dofs.size(); ++i) component[dofs[i]] = fe_.system_to_component_index(i).first;
      }
      rigid_modes_ = std::make_unique<Epetra_MultiVector>(matrix_.trilinos_matrix().DomainMap(), 6);
      for (types::global_dof_index i = 0; i < dof_handler_.n_dofs(); ++i) {
        const unsigned int c = component[i];
        const Point<3>& x = support[i];
        (*rigid_modes_)[c][i] = 1.0;  // translations
        // rotations omega x x about the x, y, z axes: (0,-z,y), (z,0,-x), (-y,x,0)
        const double rot[3][3] = {{0.0, -x[2], x[1]}, {x[2], 0.0, -x[0]}, {-x[1], x[0], 0.0}};
        for (int r = 0; r < 3; ++r) (*rigid_modes_)[3 + r][i] = rot[r][c];
      }
      ml_parameters_.set("null space: type", "pre-computed");
      ml_parameters_.set("null space: dimension", 6);
      ml_parameters_.set("null space: vectors", rigid_modes_->Values());
    }
    amg_.initialize(matrix_, ml_parameters_);
  }

  // Patch tractions on the top face. Each patch's profile is integrated with the same
  // sub-face quadrature that assembles it and normalized by that integral, so the total applied
  // force equals the DEM force to round-off whatever the mesh.
  void assemble_rhs(const ContactLoads& loads) {
    rhs_ = 0.0;
    const QIterated<2> quadrature(QGauss<1>(params_.degree + 1), 8);
    FEFaceValues<3> fv(fe_, quadrature, update_values | update_quadrature_points | update_JxW_values);
    const unsigned int n = fe_.n_dofs_per_cell();
    Vector<double> cell_rhs(n);
    std::vector<types::global_dof_index> dofs(n);
    auto weight = [&](const ContactLoad& l, const Point<3>& x) {
      const double dx = x[0] - l.position.x(), dy = x[1] - l.position.y();
      const double r2 = (dx * dx + dy * dy) / (l.contact_radius * l.contact_radius);
      if (r2 >= 1.0) return 0.0;
      return params_.profile == PatchProfile::Hertz ? std::sqrt(1.0 - r2) : 1.0;
    };
    auto touches = [&](const ContactLoad& l, const Point<3>& c, double face_h) {
      const double dx = c[0] - l.position.x(), dy = c[1] - l.position.y();
      const double reach = l.contact_radius + face_h;
      return dx * dx + dy * dy < reach * reach;
    };
    std::vector<double> integral(loads.size(), 0.0);
    for (int pass = 0; pass < 2; ++pass) {
      double applied[3] = {0, 0, 0};
      for (const auto& cell : dof_handler_.active_cell_iterators())
        for (const unsigned int f : cell->face_indices()) {
          if (!cell->face(f)->at_boundary() || cell->face(f)->boundary_id() != kTop) continue;
          const Point<3> fc = cell->face(f)->center();
          const double face_h = cell->face(f)->diameter();
          std::vector<std::size_t> near;
          for (std::size_t k = 0; k < loads.size(); ++k)
            if (loads[k].contact_radius > 0 && touches(loads[k], fc, face_h)) near.push_back(k);
          if (near.empty()) continue;
          fv.reinit(cell, f);
          if (pass == 0) {
            for (std::size_t k : near)
              for (unsigned int q = 0; q < quadrature.size(); ++q)
                integral[k] += weight(loads[k], fv.quadrature_point(q)) * fv.JxW(q);
            continue;
          }
          cell_rhs = 0;
          for (unsigned int q = 0; q < quadrature.size(); ++q) {
            // World-frame traction: the load presses down (-z), tangential parts along x, y.
            Tensor<1, 3> t;
            for (std::size_t k : near) {
              if (integral[k] <= 0) continue;
              const double w = weight(loads[k], fv.quadrature_point(q)) / integral[k];
              t[0] += w * loads[k].force.x(), t[1] += w * loads[k].force.y(), t[2] -= w * loads[k].force.z();
            }
            for (int c = 0; c < 3; ++c) applied[c] += t[c] * fv.JxW(q);
            for (unsigned int i = 0; i < n; ++i)
              cell_rhs(i) += fv.shape_value(i, q) * t[fe_.system_to_component_index(i).first] * fv.JxW(q);
          }
          cell->get_dof_indices(dofs);
          constraints_.distribute_local_to_global(cell_rhs, dofs, rhs_);
        }
      if (pass == 1) info_.applied_force[0] = applied[0], info_.applied_force[1] = applied[1], info_.applied_force[2] = -applied[2];
    }
    rhs_.compress(VectorOperation::add);
  }

  BlockParameters params_;
  double lambda_ = 0, mu_ = 0;
  Triangulation<3> triangulation_;
  FESystem<3> fe_;
  DoFHandler<3> dof_handler_;
  AffineConstraints<double> constraints_;
  TrilinosWrappers::SparseMatrix matrix_;
  TrilinosWrappers::MPI::Vector solution_, rhs_;
  Vector<double> local_solution_;
  TrilinosWrappers::PreconditionAMG amg_;
  Teuchos::ParameterList ml_parameters_;
  std::unique_ptr<Epetra_MultiVector> constant_modes_, rigid_modes_;
  SolveInfo info_;
};

BlockElasticity::BlockElasticity(const BlockParameters& params, const ContactLoads& mesh_loads)
    : impl_(std::make_unique<Impl>(params, mesh_loads)) {}
BlockElasticity::~BlockElasticity() = default;
SolveInfo BlockElasticity::solve(const ContactLoads& loads) { return impl_->solve(loads); }
std::vector<Stress> BlockElasticity::stress_at(const std::vector<Vec3>& points) const { return impl_->stress_at(points); }
const SolveInfo& BlockElasticity::info() const { return impl_->info(); }

}  // namespace depostress::fem
