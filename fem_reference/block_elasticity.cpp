#include "block_elasticity.h"

#include "common/types.h"

#include <deal.II/base/mpi.h>
#include <deal.II/base/mpi_remote_point_evaluation.h>
#include <deal.II/base/quadrature_lib.h>
#include <deal.II/distributed/grid_refinement.h>
#include <deal.II/distributed/tria.h>
#include <deal.II/dofs/dof_handler.h>
#include <deal.II/dofs/dof_tools.h>
#include <deal.II/fe/fe_q.h>
#include <deal.II/fe/fe_system.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/fe/mapping_q1.h>
#include <deal.II/grid/grid_generator.h>
#include <deal.II/grid/grid_in.h>
#include <deal.II/grid/grid_tools.h>
#include <deal.II/lac/affine_constraints.h>
#include <deal.II/lac/solver_cg.h>
#include <deal.II/lac/solver_control.h>
#include <deal.II/lac/trilinos_precondition.h>
#include <deal.II/lac/trilinos_sparse_matrix.h>
#include <deal.II/lac/trilinos_sparsity_pattern.h>
#include <deal.II/lac/trilinos_vector.h>
#include <deal.II/lac/vector.h>
#include <deal.II/numerics/data_out.h>
#include <deal.II/numerics/data_postprocessor.h>
#include <deal.II/numerics/error_estimator.h>
#include <deal.II/numerics/vector_tools.h>
#include <deal.II/numerics/vector_tools_evaluate.h>

#include <Epetra_MultiVector.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <map>
#include <stdexcept>
#include <utility>

namespace depostress::fem {

using namespace dealii;

namespace {
constexpr types::boundary_id kSideXMin = 0, kSideXMax = 1, kSideYMin = 2, kSideYMax = 3, kBottom = 4, kTop = 5;

// eps = sym(grad u), sigma = lambda tr(eps) 1 + 2 mu eps in the world frame (z up), returned in the
// substrate frame: depth = -z flips the sign of the shear components with one z index.
Stress stress_from_gradient(const Tensor<2, 3>& grad, double lambda, double mu) {
  double e[3][3];
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) e[i][j] = 0.5 * (grad[i][j] + grad[j][i]);
  const double tr = e[0][0] + e[1][1] + e[2][2];
  Stress s;
  s.xx = lambda * tr + 2 * mu * e[0][0];
  s.yy = lambda * tr + 2 * mu * e[1][1];
  s.zz = lambda * tr + 2 * mu * e[2][2];
  s.xy = 2 * mu * e[0][1];
  s.yz = -2 * mu * e[1][2];
  s.zx = -2 * mu * e[2][0];
  return s;
}

// ParaView fields derived from the displacement gradient at every output point, with the
// material of the cell (layered blocks).
class StressPostprocessor : public DataPostprocessor<3> {
 public:
  StressPostprocessor(const std::vector<double>& lambda, const std::vector<double>& mu) : lambda_(lambda), mu_(mu) {}
  void evaluate_vector_field(const DataPostprocessorInputs::Vector<3>& in,
                             std::vector<Vector<double>>& out) const override {
    const unsigned int id = in.template get_cell<3>()->material_id();
    for (unsigned int q = 0; q < in.solution_gradients.size(); ++q) {
      Tensor<2, 3> grad;
      for (int i = 0; i < 3; ++i) grad[i] = in.solution_gradients[q][i];
      const Stress s = stress_from_gradient(grad, lambda_.at(id), mu_.at(id));
      const double v[8] = {s.xx, s.yy, s.zz, s.xy, s.yz, s.zx, deviatoric_norm(s), von_mises(s)};
      for (int k = 0; k < 8; ++k) out[q](k) = v[k];
    }
  }
  std::vector<std::string> get_names() const override {
    return {"sxx", "syy", "szz", "sxy", "syz", "szx", "dev_norm", "von_mises"};
  }
  UpdateFlags get_needed_update_flags() const override { return update_gradients; }

 private:
  const std::vector<double>& lambda_;
  const std::vector<double>& mu_;
};

double lame_lambda(double e, double nu) { return e * nu / ((1.0 + nu) * (1.0 - 2.0 * nu)); }
double lame_mu(double e, double nu) { return e / (2.0 * (1.0 + nu)); }

// [lowest, highest] depth (= -z) of a cell's vertices.
std::pair<double, double> depth_range(const Triangulation<3>::cell_iterator& cell) {
  double lo = 1e300, hi = -1e300;
  for (const unsigned int v : cell->vertex_indices()) lo = std::min(lo, -cell->vertex(v)[2]), hi = std::max(hi, -cell->vertex(v)[2]);
  return {lo, hi};
}

// Cell widths from the block axis to a side (half-width `half`): s0, s0 r, s0 r^2, ..., the last
// one taking the rest; mirrored into the full list.
std::vector<double> graded_steps(double half, double s0, double r) {
  std::vector<double> out;
  double sum = 0.0, s = s0;
  while (half - sum > 1.5 * s) out.push_back(s), sum += s, s *= r;
  out.push_back(half - sum);
  std::vector<double> full(out.rbegin(), out.rend());
  full.insert(full.end(), out.begin(), out.end());
  return full;
}

double cell_size(const Triangulation<3>::active_cell_iterator& cell) {
  return std::max({cell->extent_in_direction(0), cell->extent_in_direction(1), cell->extent_in_direction(2)});
}
}  // namespace

BlockElasticity::BlockElasticity(const BlockParameters& p, const ContactLoads& mesh_loads)
    : params_(p),
      mpi_communicator_(MPI_COMM_WORLD),
      pcout_(std::cout, Utilities::MPI::this_mpi_process(mpi_communicator_) == 0),
      computing_timer_(pcout_, TimerOutput::never, TimerOutput::wall_times),
      triangulation_(mpi_communicator_),
      fe_(FE_Q<3>(p.degree), 3),
      dof_handler_(triangulation_),
      mesh_loads_(mesh_loads) {
  if (p.bottom == BottomSupport::Rollers && p.sides == SideSupport::Free)
    throw std::invalid_argument("bottom rollers need side rollers (else the block can slide and spin)");
  check_layers();
  double bottom = 0.0;
  for (const Layer& layer : p.layers) {
    lambda_.push_back(lame_lambda(layer.youngs, layer.poisson)), mu_.push_back(lame_mu(layer.youngs, layer.poisson));
    layer_bottoms_.push_back(bottom += layer.thickness);
  }
  lambda_.push_back(lame_lambda(p.youngs, p.poisson)), mu_.push_back(lame_mu(p.youngs, p.poisson));  // the base
  info_.n_ranks = Utilities::MPI::n_mpi_processes(mpi_communicator_);
  Timer timer;
  make_grid();
  if (p.kelly_cycles == 0) {
    // The matrix and the preconditioner are built by the first solve (or assemble_system): a
    // caller can refine further, or check the DoFs against a budget, without paying for them.
    dof_handler_.distribute_dofs(fe_);
    info_.n_dofs = dof_handler_.n_dofs();
    info_.n_cells = triangulation_.n_global_active_cells();
    return;
  }
  for (unsigned int cycle = 0;; ++cycle) {
    setup_system();
    {
      TimerOutput::Scope t(computing_timer_, "assemble system");
      assemble_matrix();
      info_.matrix_seconds = timer.wall_time();
      build_preconditioner();
    }
    system_assembled_ = true;
    if (cycle == p.kelly_cycles) break;
    refine_grid_kelly();
  }
  info_.n_cells = triangulation_.n_global_active_cells();
  info_.setup_seconds = timer.wall_time();
}

BlockElasticity::~BlockElasticity() = default;

// Coarse block, refined toward every patch until cells are below the target.
void BlockElasticity::make_grid() {
  TimerOutput::Scope t(computing_timer_, "make grid");
  make_coarse_mesh();
  double smallest_patch = 1e300;
  for (const ContactLoad& c : mesh_loads_) smallest_patch = std::min(smallest_patch, c.contact_radius);
  const double target = params_.refine_target > 0 ? params_.refine_target : 0.5 * smallest_patch;
  refine_grid_geometric(target, {}, {}, params_.local_refinements);
}

std::size_t BlockElasticity::refine_grid(double load_target, const std::vector<Vec3>& points,
                                         const std::vector<double>& point_targets) {
  {
    TimerOutput::Scope t(computing_timer_, "refine grid");
    refine_grid_geometric(load_target, points, point_targets, 30);
  }
  dof_handler_.distribute_dofs(fe_);
  info_.n_dofs = dof_handler_.n_dofs();
  info_.n_cells = triangulation_.n_global_active_cells();
  system_assembled_ = false;
  return info_.n_dofs;
}

// Kelly: the jump of the stress across faces of the solution under every mesh load.
void BlockElasticity::refine_grid_kelly() {
  solve(mesh_loads_);
  TimerOutput::Scope t(computing_timer_, "refine grid");
  Vector<float> indicator(triangulation_.n_active_cells());
  const std::map<types::boundary_id, const Function<3>*> no_neumann_data;
  KellyErrorEstimator<3>::estimate(mapping_, dof_handler_, QGauss<2>(params_.degree + 1), no_neumann_data,
                                   locally_relevant_solution_, indicator);
  parallel::distributed::GridRefinement::refine_and_coarsen_fixed_number(triangulation_, indicator,
                                                                          params_.kelly_fraction, 0.0);
  triangulation_.execute_coarsening_and_refinement();
}

void BlockElasticity::assemble_system() {
  if (system_assembled_) return;
  Timer timer;
  setup_system();
  {
    TimerOutput::Scope t(computing_timer_, "assemble system");
    assemble_matrix();
    info_.matrix_seconds = timer.wall_time();
    build_preconditioner();
  }
  info_.setup_seconds = timer.wall_time();
  system_assembled_ = true;
}

SolveInfo BlockElasticity::solve(const ContactLoads& loads, double top_pressure) {
  assemble_system();
  Timer timer;
  assemble_rhs(loads, top_pressure);
  info_.assemble_seconds = timer.wall_time();
  timer.restart();
  TimerOutput::Scope t(computing_timer_, "solve");
  // CG to a relative residual; the preconditioner is reused for every load case of this mesh.
  const double rhs_norm = system_rhs_.l2_norm();
  SolverControl control(20000, params_.solver_tolerance * rhs_norm);
  SolverCG<TrilinosWrappers::MPI::Vector> cg(control);
  solution_ = 0.0;
  if (rhs_norm > 0.0) cg.solve(system_matrix_, solution_, system_rhs_, amg_);
  constraints_.distribute(solution_);
  locally_relevant_solution_ = solution_;
  info_.cg_iterations = control.last_step();
  info_.solve_seconds = timer.wall_time();
  return info_;
}

EstimateResult BlockElasticity::run(const std::vector<ContactLoads>& cases, const std::vector<EstimateQuery>& queries) {
  const EstimateOptions& o = params_.refinement;
  EstimateResult result;
  // values[q][level][point]
  std::vector<std::vector<std::vector<Stress>>> values(queries.size());
  double load_target = o.load_target > 0.0 ? o.load_target : params_.refine_target;
  if (load_target <= 0.0) {
    load_target = 1e300;
    for (const ContactLoads& c : cases)
      for (const ContactLoad& l : c)
        if (l.contact_radius > 0) load_target = std::min(load_target, l.contact_radius);
  }
  std::vector<Vec3> all_points;
  std::vector<double> all_targets;
  for (const EstimateQuery& q : queries)
    for (std::size_t i = 0; i < q.point_targets.size(); ++i) all_points.push_back(q.points[i]), all_targets.push_back(q.point_targets[i]);
  result.stopped_by = "level cap";
  for (unsigned int cycle = 0; cycle < o.max_levels; ++cycle) {
    const double f = std::ldexp(1.0, -static_cast<int>(cycle));
    std::vector<double> targets(all_targets);
    for (double& t : targets) t *= f;
    // Check the budget on the DoFs alone (no matrix) before assembling the next system; the first
    // mesh is always solved.
    const std::size_t dofs = refine_grid(load_target * f, all_points, targets);
    if (dofs > o.max_dofs && cycle > 0) {
      result.stopped_by = "DoF cap";
      if (o.verbose) pcout_ << "  mesh " << cycle << ": " << dofs << " DoFs > max-dofs " << o.max_dofs << ": not solved\n";
      break;
    }
    assemble_system();
    MeshLevel rec;
    for (std::size_t k = 0; k < cases.size(); ++k) {
      const SolveInfo solved = solve(cases[k]);
      rec.cg_iterations = std::max(rec.cg_iterations, solved.cg_iterations);
      rec.solve_seconds += solved.assemble_seconds + solved.solve_seconds;
      rec.setup_seconds = solved.setup_seconds;
      rec.n_dofs = solved.n_dofs, rec.n_cells = solved.n_cells;
      result.last_info = solved;
      for (std::size_t q = 0; q < queries.size(); ++q)
        if (queries[q].load_case == k) values[q].push_back(stress_at(queries[q].points));  // collective
    }
    result.sets.clear();
    rec.estimate = 0.0;
    for (std::size_t q = 0; q < queries.size(); ++q) {
      result.sets.push_back(richardson_estimate(values[q], queries[q].scale));
      if (queries[q].drives_refinement) rec.estimate = std::max(rec.estimate, result.sets.back().max_relative_error);
    }
    result.levels.push_back(rec);
    result.max_relative_error = rec.estimate;
    if (o.verbose)
      pcout_ << "  mesh " << cycle << ": " << rec.n_cells << " cells, " << rec.n_dofs << " DoFs, CG " << rec.cg_iterations
             << ", setup " << std::setprecision(3) << rec.setup_seconds << " s, solve " << rec.solve_seconds
             << " s, estimated error " << rec.estimate << "\n";
    if (cycle + 1 >= o.min_levels && rec.estimate <= o.target_error) {
      result.stopped_by = "target error reached";
      break;
    }
  }
  return result;
}

void BlockElasticity::print_timing_summary() const { computing_timer_.print_summary(); }

Vec3 BlockElasticity::lower_corner() const { return Vec3(box_lo_[0], box_lo_[1], 0.0 - box_hi_[2]); }  // 0.0 - : no "-0"
Vec3 BlockElasticity::upper_corner() const { return Vec3(box_hi_[0], box_hi_[1], -box_lo_[2]); }

void BlockElasticity::make_coarse_mesh() {
  if (params_.mesh_file.empty()) {
    const double l = params_.width, h = params_.depth;
    const double s0 = std::min(l / params_.base_cells, 0.5 * h);
    const std::vector<double> steps = graded_steps(0.5 * l, s0, std::max(1.0, params_.coarse_grading));
    std::vector<double> z_steps;  // bottom up, as subdivided_hyper_rectangle takes them
    if (layer_bottoms_.empty()) {
      const unsigned int n_z = std::max(2u, static_cast<unsigned int>(std::lround(h / s0)));
      z_steps.assign(n_z, h / n_z);
    } else {
      if (layer_bottoms_.back() > h * (1 + 1e-9))
        throw InputError("error: (fem): the layers are " + std::to_string(layer_bottoms_.back()) +
                         " m thick in all, more than the block's depth " + std::to_string(h) + " m");
      // Segments top down: the layers (at least two cells each), then the base if any (at least one).
      std::vector<std::pair<double, unsigned int>> segments;
      double top = 0.0;
      for (const double b : layer_bottoms_) {
        const double t = b - top;
        segments.emplace_back(t, std::max(2u, static_cast<unsigned int>(std::lround(t / s0))));
        top = b;
      }
      if (h - top > 1e-9 * h)
        segments.emplace_back(h - top, std::max(1u, static_cast<unsigned int>(std::lround((h - top) / s0))));
      for (auto it = segments.rbegin(); it != segments.rend(); ++it)
        for (unsigned int k = 0; k < it->second; ++k) z_steps.push_back(it->first / it->second);
    }
    const std::vector<std::vector<double>> spacing = {steps, steps, z_steps};
    const Point<3> lo(params_.center_x - l / 2, params_.center_y - l / 2, -h);
    const Point<3> hi(params_.center_x + l / 2, params_.center_y + l / 2, 0.0);
    GridGenerator::subdivided_hyper_rectangle(triangulation_, spacing, lo, hi, /*colorize=*/true);
  } else {
    std::ifstream in(params_.mesh_file);
    if (!in) throw InputError("error: " + params_.mesh_file + ":0: (mesh): cannot open the mesh file");
    GridIn<3> grid_in;
    grid_in.attach_triangulation(triangulation_);
    try {
      grid_in.read_msh(in);
    } catch (const std::exception& e) {
      throw InputError("error: " + params_.mesh_file + ":0: (mesh): not a readable gmsh hexahedral mesh: " +
                       std::string(e.what()).substr(0, 300));
    }
    check_mesh_tags();
  }
  const BoundingBox<3> box = GridTools::compute_bounding_box(triangulation_);
  box_lo_ = box.get_boundary_points().first, box_hi_ = box.get_boundary_points().second;
  if (!params_.mesh_file.empty() && std::abs(box_hi_[2]) > 1e-9 * (box_hi_[2] - box_lo_[2]))
    throw InputError("error: " + params_.mesh_file + ":0: (mesh): the top face must be z = 0 (found z_max = " +
                     std::to_string(box_hi_[2]) + ")");
  assign_materials();
  const double tol = 1e-9 * (box_hi_[0] - box_lo_[0]);
  for (const ContactLoad& c : mesh_loads_) {
    const double a = std::max(c.contact_radius, 0.0);
    if (c.position.x() - a < box_lo_[0] - tol || c.position.x() + a > box_hi_[0] + tol ||
        c.position.y() - a < box_lo_[1] - tol || c.position.y() + a > box_hi_[1] + tol)
      throw InputError("error: (fem): the contact patch at (" + std::to_string(c.position.x()) + ", " +
                       std::to_string(c.position.y()) + ") of radius " + std::to_string(a) +
                       " m does not lie on the block's top face [" + std::to_string(box_lo_[0]) + ", " +
                       std::to_string(box_hi_[0]) + "] x [" + std::to_string(box_lo_[1]) + ", " +
                       std::to_string(box_hi_[1]) + "] m");
  }
}

// A gmsh block must tag its six faces 0..5; an untagged or mis-tagged mesh would silently lose
// its supports or its loads.
void BlockElasticity::check_mesh_tags() const {
  std::map<types::boundary_id, double> area;
  for (const auto& cell : triangulation_.active_cell_iterators())
    for (const unsigned int f : cell->face_indices())
      if (cell->face(f)->at_boundary()) area[cell->face(f)->boundary_id()] += cell->face(f)->measure();
  for (types::boundary_id id : {kSideXMin, kSideXMax, kSideYMin, kSideYMax, kBottom, kTop})
    if (area.count(id) == 0)
      throw InputError("error: " + params_.mesh_file + ":0: (mesh): no boundary face carries physical tag " +
                       std::to_string(id) + " (tags 0..5 = x-, x+, y-, y+, bottom, top; see meshes/block.geo)");
  for (const auto& [id, a] : area)
    if (id > kTop)
      throw InputError("error: " + params_.mesh_file + ":0: (mesh): boundary tag " + std::to_string(id) +
                       " is not one of 0..5 (x-, x+, y-, y+, bottom, top)");
}

// The stack as BlockParameters holds it: every value in range, and only the contacts the FEM has.
void BlockElasticity::check_layers() const {
  const auto& layers = params_.layers;
  double total = 0.0;
  for (std::size_t i = 0; i < layers.size(); ++i) {
    const Layer& l = layers[i];
    const std::string name = "error: (fem): layer " + std::to_string(i + 1) + " of " + std::to_string(layers.size()) + ": ";
    if (!(l.thickness > 0.0) || !std::isfinite(l.thickness))
      throw InputError(name + "thickness must be > 0 m (got " + std::to_string(l.thickness) + ")");
    if (!(l.youngs > 0.0) || !std::isfinite(l.youngs))
      throw InputError(name + "Young's modulus must be > 0 Pa (got " + std::to_string(l.youngs) + ")");
    if (!(l.poisson > -1.0 && l.poisson < 0.5))
      throw InputError(name + "Poisson ratio must be in (-1, 0.5) (got " + std::to_string(l.poisson) + ")");
    total += l.thickness;
  }
  // Whether the last layer reaches the bottom is known once the mesh is (a gmsh block's depth);
  // here the parameters' depth decides, and assign_materials checks again against the mesh.
  const double h = params_.depth;
  for (std::size_t i = 0; i < layers.size(); ++i) {
    if (layers[i].interface != InterfaceContact::Frictionless) continue;
    if (i + 1 == layers.size() && !params_.mesh_file.empty()) continue;  // the mesh's depth decides: assign_materials
    const bool on_rigid_base = i + 1 == layers.size() && params_.mesh_file.empty() && std::abs(total - h) <= 1e-9 * h;
    if (on_rigid_base && params_.bottom == BottomSupport::Rollers) continue;  // the smooth base is the rollers
    throw InputError(
        "error: (fem): layer " + std::to_string(i + 1) + " of " + std::to_string(layers.size()) +
        ": a frictionless interface is not in the FEM (it needs double nodes or contact constraints on the interface; "
        "the FEM's interfaces are bonded)" +
        (on_rigid_base ? std::string("; on a rigid base a frictionless contact is the smooth base (bottom rollers)") : ""));
  }
}

unsigned int BlockElasticity::material_at_depth(double depth) const {
  for (unsigned int i = 0; i < layer_bottoms_.size(); ++i)
    if (depth <= layer_bottoms_[i]) return i;
  return static_cast<unsigned int>(layer_bottoms_.size());
}

void BlockElasticity::assign_materials() {
  const double h = box_hi_[2] - box_lo_[2];
  const std::string where = params_.mesh_file.empty() ? "error: (fem): " : "error: " + params_.mesh_file + ":0: (mesh): ";
  if (!layer_bottoms_.empty()) {
    const double total = layer_bottoms_.back();
    if (total > h * (1 + 1e-9))
      throw InputError(where + "the layers are " + std::to_string(total) + " m thick in all, more than the block's depth " +
                       std::to_string(h) + " m");
    if (!params_.mesh_file.empty() && params_.layers.back().interface == InterfaceContact::Frictionless &&
        (std::abs(total - h) > 1e-9 * h || params_.bottom != BottomSupport::Rollers))
      throw InputError(where + "the last layer's frictionless interface is not in the FEM (only as a smooth rigid base: "
                               "the layers reaching the mesh's bottom, bottom rollers)");
  }
  const double tol = 1e-9 * h;
  // Coarse cells are on every rank; their children inherit the id.
  for (const auto& cell : triangulation_.cell_iterators_on_level(0)) {
    const auto [lo, hi] = depth_range(cell);
    const unsigned int id = material_at_depth(-cell->center()[2]);
    const double top = id == 0 ? 0.0 : layer_bottoms_[id - 1];
    const double bottom = id < layer_bottoms_.size() ? layer_bottoms_[id] : h;
    if (lo < top - tol || hi > bottom + tol)
      throw InputError(where + "a cell spans depths " + std::to_string(lo) + " to " + std::to_string(hi) +
                       " m across the layer interface at depth " + std::to_string(lo < top - tol ? top : bottom) +
                       " m (a layered block needs cell faces on every interface)");
    cell->set_material_id(static_cast<types::material_id>(id));
  }
  if (layer_bottoms_.empty() || params_.mesh_file.empty()) return;  // the generated mesh has two cells per layer
  // A gmsh mesh: refine until every cell of layer i is at most half the layer thick.
  for (int cycle = 0; cycle < 30; ++cycle) {
    int any = 0;
    for (const auto& cell : triangulation_.active_cell_iterators()) {
      if (!cell->is_locally_owned() || cell->material_id() >= layer_bottoms_.size()) continue;
      const unsigned int id = cell->material_id();
      const double t = layer_bottoms_[id] - (id == 0 ? 0.0 : layer_bottoms_[id - 1]);
      const auto [lo, hi] = depth_range(cell);
      if (hi - lo > 0.5 * t * (1 + 1e-9)) cell->set_refine_flag(), any = 1;
    }
    if (Utilities::MPI::max(any, mpi_communicator_) == 0) break;
    triangulation_.execute_coarsening_and_refinement();
  }
}

// Geometric cycles: a cell is refined when it is wider than `load_target` and lies in the zone of a
// mesh load (within 1.5 cells + a of its centre horizontally, 1.5 cells + refine_depth a deep), or
// when it holds one of `points` and is wider than that point's target.
void BlockElasticity::refine_grid_geometric(double load_target, const std::vector<Vec3>& points,
                                            const std::vector<double>& point_targets, unsigned int max_cycles) {
  // Loads and points sorted by x: each cell tests only those within its reach in x (the same
  // criterion as testing them all; a frame has thousands of loads and a set thousands of points).
  std::vector<std::pair<double, std::size_t>> load_x, point_x;
  double largest_a = 0.0;
  for (std::size_t k = 0; k < mesh_loads_.size(); ++k)
    load_x.emplace_back(mesh_loads_[k].position.x(), k), largest_a = std::max(largest_a, mesh_loads_[k].contact_radius);
  for (std::size_t i = 0; i < points.size(); ++i) point_x.emplace_back(points[i].x(), i);
  std::sort(load_x.begin(), load_x.end());
  std::sort(point_x.begin(), point_x.end());
  auto first_at_least = [](const std::vector<std::pair<double, std::size_t>>& v, double x) {
    return std::lower_bound(v.begin(), v.end(), std::make_pair(x, std::size_t{0}));
  };
  for (unsigned int cycle = 0; cycle < max_cycles; ++cycle) {
    int any = 0;
    for (const auto& cell : triangulation_.active_cell_iterators()) {
      if (!cell->is_locally_owned()) continue;
      const double cell_h = cell_size(cell);
      const Point<3> c = cell->center();
      bool flag = false;
      if (cell_h > load_target) {
        // Graded in depth: below one patch radius the target grows with the depth of the cell's top.
        const double top = std::max(0.0, -c[2] - 0.5 * cell->extent_in_direction(2));
        const double reach_x = 1.5 * cell_h + largest_a;
        for (auto it = first_at_least(load_x, c[0] - reach_x); it != load_x.end() && it->first <= c[0] + reach_x; ++it) {
          const ContactLoad& load = mesh_loads_[it->second];
          const double dx = c[0] - load.position.x(), dy = c[1] - load.position.y();
          const double reach = 1.5 * cell_h + load.contact_radius;
          const double a = load.contact_radius;
          if (params_.depth_grading && cell_h <= load_target * std::max(1.0, top / a)) continue;
          if (dx * dx + dy * dy < reach * reach && -c[2] < 1.5 * cell_h + params_.refine_depth * a) {
            flag = true;
            break;
          }
        }
      }
      const double half_x = 0.5 * cell->extent_in_direction(0) * (1.0 + 1e-6);
      for (auto it = first_at_least(point_x, c[0] - half_x); !flag && it != point_x.end() && it->first <= c[0] + half_x;
           ++it) {
        const std::size_t i = it->second;
        if (cell_h <= point_targets[i]) continue;
        const Point<3> x(points[i].x(), points[i].y(), -points[i].z());
        bool inside = true;
        for (int d = 0; d < 3 && inside; ++d)
          inside = std::abs(x[d] - c[d]) <= 0.5 * cell->extent_in_direction(d) * (1.0 + 1e-6);
        flag = inside;
      }
      if (flag) cell->set_refine_flag(), any = 1;
    }
    if (Utilities::MPI::max(any, mpi_communicator_) == 0) break;
    triangulation_.execute_coarsening_and_refinement();
  }
}

void BlockElasticity::setup_system() {
  TimerOutput::Scope t(computing_timer_, "setup system");
  dof_handler_.distribute_dofs(fe_);
  info_.n_dofs = dof_handler_.n_dofs();
  locally_owned_dofs_ = dof_handler_.locally_owned_dofs();
  DoFTools::extract_locally_relevant_dofs(dof_handler_, locally_relevant_dofs_);
  constraints_.clear();
  constraints_.reinit(locally_relevant_dofs_);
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
  TrilinosWrappers::SparsityPattern sparsity(locally_owned_dofs_, locally_owned_dofs_, locally_relevant_dofs_, mpi_communicator_);
  DoFTools::make_sparsity_pattern(dof_handler_, sparsity, constraints_, /*keep_constrained_dofs=*/false,
                                  Utilities::MPI::this_mpi_process(mpi_communicator_));
  sparsity.compress();
  system_matrix_.reinit(sparsity);
  solution_.reinit(locally_owned_dofs_, mpi_communicator_);
  system_rhs_.reinit(locally_owned_dofs_, mpi_communicator_);
  locally_relevant_solution_.reinit(locally_owned_dofs_, locally_relevant_dofs_, mpi_communicator_);
}

void BlockElasticity::assemble_matrix() {
  const QGauss<3> quadrature(params_.degree + 1);
  FEValues<3> fe_values(mapping_, fe_, quadrature, update_gradients | update_JxW_values);
  const FEValuesExtractors::Vector u(0);
  const unsigned int n = fe_.n_dofs_per_cell();
  FullMatrix<double> cell_matrix(n, n);
  std::vector<types::global_dof_index> dofs(n);
  std::vector<SymmetricTensor<2, 3>> eps(n);
  std::vector<double> div(n);
  for (const auto& cell : dof_handler_.active_cell_iterators()) {
    if (!cell->is_locally_owned()) continue;
    fe_values.reinit(cell);
    cell_matrix = 0;
    const double lambda = lambda_[cell->material_id()], mu = mu_[cell->material_id()];
    for (unsigned int q = 0; q < quadrature.size(); ++q) {
      for (unsigned int i = 0; i < n; ++i) eps[i] = fe_values[u].symmetric_gradient(i, q), div[i] = fe_values[u].divergence(i, q);
      const double jxw = fe_values.JxW(q);
      for (unsigned int i = 0; i < n; ++i)
        for (unsigned int j = 0; j <= i; ++j)
          // (lambda div u, div v) + (2 mu eps(u), eps(v)); symmetric, lower half first
          cell_matrix(i, j) += (lambda * div[i] * div[j] + 2 * mu * (eps[i] * eps[j])) * jxw;
    }
    for (unsigned int i = 0; i < n; ++i)
      for (unsigned int j = i + 1; j < n; ++j) cell_matrix(i, j) = cell_matrix(j, i);
    cell->get_dof_indices(dofs);
    constraints_.distribute_local_to_global(cell_matrix, dofs, system_matrix_);
  }
  system_matrix_.compress(VectorOperation::add);
}

// ML smoothed aggregation; the near-null space is the six rigid-body modes built from the
// support points (deal.II 9.4 has no DoFTools::extract_rigid_body_modes).
void BlockElasticity::build_preconditioner() {
  TrilinosWrappers::PreconditionAMG::AdditionalData data;
  data.elliptic = true;
  data.higher_order_elements = params_.degree > 1;
  data.smoother_sweeps = 2;
  // ML's default threshold: 0.02 halved the CG iterations' cost but tripled the setup (measured).
  data.aggregation_threshold = 1e-4;
  DoFTools::extract_constant_modes(dof_handler_, ComponentMask(3, true), data.constant_modes);
  ml_parameters_ = Teuchos::ParameterList();
  data.set_parameters(ml_parameters_, constant_modes_, system_matrix_);
  if (params_.rigid_body_modes) {
    std::map<types::global_dof_index, Point<3>> support;
    DoFTools::map_dofs_to_support_points(mapping_, dof_handler_, support);
    std::vector<types::global_dof_index> dofs(fe_.n_dofs_per_cell());
    rigid_modes_ = std::make_unique<Epetra_MultiVector>(system_matrix_.trilinos_matrix().DomainMap(), 6);
    // Every locally owned DoF sits on a locally owned cell: one pass over them sets each row.
    for (const auto& cell : dof_handler_.active_cell_iterators()) {
      if (!cell->is_locally_owned()) continue;
      cell->get_dof_indices(dofs);
      for (unsigned int i = 0; i < dofs.size(); ++i) {
        if (!locally_owned_dofs_.is_element(dofs[i])) continue;
        const unsigned int c = fe_.system_to_component_index(i).first;
        const int row = static_cast<int>(locally_owned_dofs_.index_within_set(dofs[i]));
        const Point<3>& x = support.at(dofs[i]);
        (*rigid_modes_)[c][row] = 1.0;  // translations
        // rotations omega x x about the x, y, z axes: (0,-z,y), (z,0,-x), (-y,x,0)
        const double rot[3][3] = {{0.0, -x[2], x[1]}, {x[2], 0.0, -x[0]}, {-x[1], x[0], 0.0}};
        for (int r = 0; r < 3; ++r) (*rigid_modes_)[3 + r][row] = rot[r][c];
      }
    }
    ml_parameters_.set("null space: type", "pre-computed");
    ml_parameters_.set("null space: dimension", 6);
    ml_parameters_.set("null space: vectors", rigid_modes_->Values());
  }
  amg_.initialize(system_matrix_, ml_parameters_);
}

// Patch tractions on the top face. Each patch's profile is integrated with the same
// sub-face quadrature that assembles it and normalized by that integral (summed over the ranks),
// so the total applied force equals the DEM force to round-off whatever the mesh.
void BlockElasticity::assemble_rhs(const ContactLoads& loads, double top_pressure) {
  TimerOutput::Scope t(computing_timer_, "assemble rhs");
  system_rhs_ = 0.0;
  const QIterated<2> quadrature(QGauss<1>(params_.degree + 1), 8);
  FEFaceValues<3> fv(mapping_, fe_, quadrature, update_values | update_quadrature_points | update_JxW_values);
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
  double applied[3] = {0, 0, 0};
  for (int pass = 0; pass < 2; ++pass) {
    for (const auto& cell : dof_handler_.active_cell_iterators()) {
      if (!cell->is_locally_owned()) continue;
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
        constraints_.distribute_local_to_global(cell_rhs, dofs, system_rhs_);
      }
    }
    // A patch may straddle faces owned by different ranks: its integral is the sum over all.
    if (pass == 0)
      Utilities::MPI::sum(ArrayView<const double>(integral.data(), integral.size()), mpi_communicator_,
                          ArrayView<double>(integral.data(), integral.size()));
  }
  // A patch much smaller than the top faces' quadrature spacing (a few-mm contact on a coarse mesh)
  // can miss every quadrature point: its integral is zero and the loop above drops it. Such a
  // patch is applied as a point force at its centre, N_i(x_c) F, in the face holding the centre
  // (half-open in x and y, so that a centre on a shared edge is claimed once): the total stays the
  // DEM force, and away from the patch (many radii) the field is the patch's.
  std::vector<std::size_t> dropped;
  for (std::size_t k = 0; k < loads.size(); ++k)
    if (loads[k].contact_radius > 0 && integral[k] <= 0) dropped.push_back(k);
  if (!dropped.empty()) {
    for (const auto& cell : dof_handler_.active_cell_iterators()) {
      if (!cell->is_locally_owned()) continue;
      for (const unsigned int f : cell->face_indices()) {
        if (!cell->face(f)->at_boundary() || cell->face(f)->boundary_id() != kTop) continue;
        double lo[2] = {1e300, 1e300}, hi[2] = {-1e300, -1e300};
        for (const unsigned int v : cell->face(f)->vertex_indices())
          for (int d = 0; d < 2; ++d)
            lo[d] = std::min(lo[d], cell->face(f)->vertex(v)[d]), hi[d] = std::max(hi[d], cell->face(f)->vertex(v)[d]);
        for (std::size_t k : dropped) {
          const double x = loads[k].position.x(), y = loads[k].position.y();
          if (x < lo[0] || x >= hi[0] || y < lo[1] || y >= hi[1]) continue;
          const Point<3> unit = mapping_.transform_real_to_unit_cell(cell, Point<3>(x, y, cell->face(f)->center()[2]));
          FEValues<3> at_centre(mapping_, fe_, Quadrature<3>(unit), update_values);
          at_centre.reinit(cell);
          const double t[3] = {loads[k].force.x(), loads[k].force.y(), -loads[k].force.z()};
          for (int c = 0; c < 3; ++c) applied[c] += t[c];
          cell_rhs = 0;
          for (unsigned int i = 0; i < n; ++i) cell_rhs(i) = at_centre.shape_value(i, 0) * t[fe_.system_to_component_index(i).first];
          cell->get_dof_indices(dofs);
          constraints_.distribute_local_to_global(cell_rhs, dofs, system_rhs_);
        }
      }
    }
  }
  if (top_pressure != 0.0) {
    // A constant traction -p e_z on every top face: Gauss degree + 1 integrates it exactly.
    const QGauss<2> gauss(params_.degree + 1);
    FEFaceValues<3> pv(mapping_, fe_, gauss, update_values | update_JxW_values);
    for (const auto& cell : dof_handler_.active_cell_iterators()) {
      if (!cell->is_locally_owned()) continue;
      for (const unsigned int f : cell->face_indices()) {
        if (!cell->face(f)->at_boundary() || cell->face(f)->boundary_id() != kTop) continue;
        pv.reinit(cell, f);
        cell_rhs = 0;
        for (unsigned int q = 0; q < gauss.size(); ++q) {
          applied[2] -= top_pressure * pv.JxW(q);
          for (unsigned int i = 0; i < n; ++i)
            if (fe_.system_to_component_index(i).first == 2) cell_rhs(i) -= pv.shape_value(i, q) * top_pressure * pv.JxW(q);
        }
        cell->get_dof_indices(dofs);
        constraints_.distribute_local_to_global(cell_rhs, dofs, system_rhs_);
      }
    }
  }
  double total[3];
  Utilities::MPI::sum(ArrayView<const double>(applied, 3), mpi_communicator_, ArrayView<double>(total, 3));
  info_.applied_force[0] = total[0], info_.applied_force[1] = total[1], info_.applied_force[2] = -total[2];
  info_.point_loads = static_cast<unsigned int>(dropped.size());  // the same on every rank
  system_rhs_.compress(VectorOperation::add);
}

std::vector<Point<3>> BlockElasticity::world_points(const std::vector<Vec3>& points) const {
  std::vector<Point<3>> world;
  world.reserve(points.size());
  // Boundary points (the base z = -H, the top, the sides) are nudged 1e-9 of the block size inward:
  // the cell search then always finds an owner, and the value is the one-sided limit.
  const double size = std::max({box_hi_[0] - box_lo_[0], box_hi_[1] - box_lo_[1], box_hi_[2] - box_lo_[2]});
  const double nudge = 1e-9 * size, slack = 1e-6 * size;
  // Interface points are moved up by 1e-7 of the largest cell height: they are then further from
  // the interface than the point search's tolerance (1e-8 of a cell) in every cell, so only the
  // upper layer's cells answer (the search would otherwise average both sides' gradients).
  double tallest = 0.0;
  if (!layer_bottoms_.empty()) {
    for (const auto& cell : triangulation_.active_cell_iterators())
      if (cell->is_locally_owned()) {
        const auto [lo, hi] = depth_range(cell);
        tallest = std::max(tallest, hi - lo);
      }
    tallest = Utilities::MPI::max(tallest, mpi_communicator_);
  }
  const double lift = 1e-7 * tallest;
  for (const Vec3& q : points) {
    Point<3> x(q.x(), q.y(), -q.z());
    for (int d = 0; d < 3; ++d) {
      if (x[d] < box_lo_[d] - slack || x[d] > box_hi_[d] + slack)
        throw InputError("error: (fem): point (" + std::to_string(q.x()) + ", " + std::to_string(q.y()) + ", depth " +
                         std::to_string(q.z()) + ") is outside the FEM block");
      x[d] = std::clamp(x[d], box_lo_[d] + nudge, box_hi_[d] - nudge);
    }
    for (const double b : layer_bottoms_)
      if (std::abs(-x[2] - b) <= lift && b < -box_lo_[2] - nudge) x[2] = -(b - lift);
    world.push_back(x);
  }
  return world;
}

std::vector<Stress> BlockElasticity::stress_at(const std::vector<Vec3>& points) const {
  TimerOutput::Scope t(computing_timer_, "evaluate stresses");
  const std::vector<Point<3>> world = world_points(points);
  // Collective: every rank evaluates its own cells and sends the values to the asking rank; a
  // point on a face shared by several cells gets the average (the gradient jumps there; never
  // across an interface: world_points).
  Utilities::MPI::RemotePointEvaluation<3> evaluator(1e-8);
  evaluator.reinit(world, triangulation_, mapping_);
  if (!evaluator.all_points_found()) {
    for (std::size_t k = 0; k < points.size(); ++k) {
      const auto& ptr = evaluator.get_point_ptrs();
      if (ptr.size() == points.size() + 1 && ptr[k + 1] == ptr[k])
        throw InputError("error: (fem): point (" + std::to_string(points[k].x()) + ", " + std::to_string(points[k].y()) +
                         ", depth " + std::to_string(points[k].z()) + ") is outside the FEM block");
    }
    throw InputError("error: (fem): some evaluation points are outside the FEM block");
  }
  const auto grads = VectorTools::point_gradients<3>(evaluator, dof_handler_, locally_relevant_solution_);
  std::vector<Stress> out;
  out.reserve(points.size());
  for (std::size_t k = 0; k < grads.size(); ++k) {
    const unsigned int id = material_at_depth(-world[k][2]);
    out.push_back(stress_from_gradient(grads[k], lambda_[id], mu_[id]));
  }
  return out;
}

std::vector<Vec3> BlockElasticity::displacement_at(const std::vector<Vec3>& points) const {
  TimerOutput::Scope t(computing_timer_, "evaluate stresses");
  Utilities::MPI::RemotePointEvaluation<3> evaluator(1e-8);
  evaluator.reinit(world_points(points), triangulation_, mapping_);
  if (!evaluator.all_points_found()) throw InputError("error: (fem): some evaluation points are outside the FEM block");
  const auto values = VectorTools::point_values<3>(evaluator, dof_handler_, locally_relevant_solution_);
  std::vector<Vec3> out;
  out.reserve(points.size());
  for (const auto& u : values) out.emplace_back(u[0], u[1], -u[2]);
  return out;
}

void BlockElasticity::output_results(const std::string& directory, const std::string& basename,
                                     unsigned int counter) const {
  TimerOutput::Scope t(computing_timer_, "output results");
  const StressPostprocessor stress(lambda_, mu_);  // per cell material
  DataOut<3> out;
  out.attach_dof_handler(dof_handler_);
  const std::vector<DataComponentInterpretation::DataComponentInterpretation> vector(
      3, DataComponentInterpretation::component_is_part_of_vector);
  out.add_data_vector(locally_relevant_solution_, std::vector<std::string>(3, "displacement"), DataOut<3>::type_dof_data,
                      vector);
  out.add_data_vector(locally_relevant_solution_, stress);
  Vector<float> rank(triangulation_.n_active_cells());
  rank = static_cast<float>(triangulation_.locally_owned_subdomain());
  out.add_data_vector(rank, "rank");
  // Q2 fields drawn on 2x2x2 sub-cells: the stress varies inside a cell.
  out.build_patches(mapping_, params_.degree);
  out.write_vtu_with_pvtu_record(directory + "/", basename, counter, mpi_communicator_, 4);
}

}  // namespace depostress::fem
