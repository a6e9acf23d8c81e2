// depostress: the command-line face of the production path.
//   run SCENE       the deposition simulation with substrate stresses (run.h5 + run.xdmf)
//   validate SCENE  check a scene without doing any work
//   stress          superpose contact loads from a CSV onto points from a CSV
//   sweep SWEEP     a parameter study x M realizations, tasks spread over MPI ranks
// Exit codes: 0 ok, 2 bad input, 3 numerical failure, 4 output error (io/output_error.h), 1 internal error.
#include "common/interrupt.h"
#include "common/types.h"
#include "io/checkpoint_file.h"
#include "io/csv.h"
#include "io/output_error.h"
#include "io/output_path.h"
#include "io/run_reader.h"
#include "io/run_writer.h"
#include "pipeline/evaluation_sets.h"
#include "pipeline/frame_stress.h"
#include "pipeline/memory_estimate.h"
#include "pipeline/restress.h"
#include "pipeline/run.h"
#include "scene/scene_keys.h"
#include "scene/scene_parser.h"
#include "substrate/layer_kernels.h"
#include "substrate/patch_kernels.h"
#include "substrate/superposition.h"
#include "sweep/sweep_runner.h"

#include <CLI/CLI.hpp>
#include <mpi.h>
#include <omp.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <sstream>

#ifndef DEPOSTRESS_VERSION
#define DEPOSTRESS_VERSION "unknown"
#endif

namespace ds = depostress;

namespace {

int report(const ds::InputError& e) {
  std::cerr << e.what() << "\n";
  return ds::kExitBadInput;
}

int cmd_validate(const std::string& scene_path, const std::vector<std::string>& sets) {
  const ds::Scene scene = ds::load_scene(scene_path, sets);
  int n = 0;
  for (const auto& s : scene.sources) n += s.type == ds::SourceType::RsaCylinder ? s.count : 0;
  std::cout << scene_path << ": ok (" << scene.sources.size() << " source(s), " << n << " RSA particles, "
            << scene.output.planes.size() + scene.output.lines.size() + scene.output.probes.size()
            << " evaluation set(s), " << scene.realizations.count << " realization(s))\n";
  return ds::kExitOk;
}

std::string format_seconds(double s) {
  std::ostringstream o;
  o << std::setprecision(3) << s;
  return o.str();
}

// How far to trust each set (pipeline/validity.h; docs/results.md "Where the fast model holds").
void print_validity(const ds::Scene& scene, const ds::RunSummary& s) {
  if (s.validity.empty()) return;
  const double h = scene.substrate.thickness;
  const bool modelled = s.validity.front().finite_depth == ds::FiniteDepth::Modelled;
  std::cout << std::setprecision(2) << "  validity       : largest contact radius " << s.max_contact_radius * 1e3 << " mm, "
            << ds::describe_finite_depth(ds::stack_of(scene.substrate), h)
            << ", the frame of the largest load (expected errors of ||s'||, the worst over each set's depths, 5 % flagged)\n";
  bool reaches_base = false;
  for (const ds::SetValidity& v : s.validity) {
    std::ostringstream line;
    // Two significant digits, no exponent (a point kernel far above its region reads 580 %).
    const auto percent = [](double f) {
      std::ostringstream o;
      if (100.0 * f >= 100.0) o << std::fixed << std::setprecision(0);
      else o << std::setprecision(2);
      o << 100.0 * f;
      return o.str();
    };
    const bool range = v.depth_max > v.depth;
    line << std::setprecision(2) << "    " << std::left << std::setw(10) << v.name << std::right
         << (range ? " depths " : " depth ") << v.depth;
    if (range) line << "-" << v.depth_max;
    line << " m: point kernel ";
    // Over a range of depths: where the worst was found.
    const auto at = [&](double z) { return range ? " (at " + format_seconds(z) + " m)" : std::string(); };
    if (scene.output.kernel == ds::KernelKind::Patch) line << "n/a (patch kernel)";
    else line << percent(v.point_kernel_error) << " %" << at(v.point_kernel_depth);
    line << ", finite depth ";
    if (modelled) line << "modelled";
    else if (v.halfspace_depth > v.depth_max * (1.0 + 1e-12))  // a stack's bound (pipeline/validity.h)
      line << "<= " << percent(v.halfspace_error) << " % (taken at " << format_seconds(v.halfspace_depth) << " m)";
    else line << percent(v.halfspace_error) << " %" << at(v.halfspace_depth);
    if (v.point_kernel_error > 0.05 || v.halfspace_error > 0.05) line << "  <- outside the 5 % region";
    std::cout << line.str() << "\n";
    reaches_base = reaches_base || (!modelled && v.depth_max >= h * (1.0 - 1e-9));
  }
  if (reaches_base)
    std::cout << "      (at depth >= substrate.thickness the model has no bottom: a set there shows the field of an\n"
                 "       infinitely deep solid at that depth, not the stress on the bottom face of a block that\n"
                 "       thick, from which a bonded base makes it differ by the finite-depth error above)\n";
}

int print_run(const std::string& scene_path, const ds::Scene& scene, const ds::RunSummary& s);

int cmd_run(const std::string& scene_path, const std::vector<std::string>& sets, std::string out_dir, bool quiet,
            bool no_stress, bool overwrite) {
  const ds::Scene scene = ds::load_scene(scene_path, sets);  // validates before anything is created
  if (out_dir.empty()) out_dir = (std::filesystem::path("results") / std::filesystem::path(scene_path).stem()).string();
  ds::RunOptions opt{out_dir, quiet, !no_stress, overwrite};
  return print_run(scene_path, scene, ds::run_scene(scene, opt));
}

// Continues the run in `dir` from its checkpoint, with the scene stored there.
int cmd_resume(const std::string& dir, bool quiet) {
  const ds::StoredCheckpoint c = ds::read_checkpoint_file(dir);
  const ds::Scene scene = ds::parse_scene(c.scene_text, c.scene_file);
  ds::RunOptions opt{dir, quiet, true, false};
  opt.resume = true;
  std::cout << "depostress run: resuming " << dir << " from its checkpoint at t = " << c.info.time
              << " s (realization " << c.info.realization + 1 << ", frame " << c.info.frame << ")\n";
  const ds::RunSummary s = ds::run_scene(scene, opt);
  return print_run(c.scene_file, scene, s);
}

int print_run(const std::string& scene_path, const ds::Scene& scene, const ds::RunSummary& s) {
  std::cout << std::setprecision(4);
  std::cout << "depostress run: " << scene_path << "\n"
            << "  results        : " << s.h5_path << " (open " << s.xdmf_path << " in ParaView)\n"
            << "  realizations   : " << s.realizations << ", simulated " << s.final_time << " s each\n"
            << "  particles      : " << s.n_particles << " (" << s.n_settled << " settled, |v| < 0.05 m/s; "
            << s.n_substrate_contacts << " touching the substrate at the end)\n"
            << "  steps          : " << s.steps << " accepted, " << s.restarts << " restarts, " << s.evaluations
            << " force evaluations (" << std::setprecision(3)
            << (s.steps ? double(s.evaluations) / double(s.steps) : 0.0) << " per step), " << s.neighbor_builds
            << " neighbour rebuilds\n";
  for (const auto& [name, peak] : s.peak_dev_norm)
    std::cout << "  peak |s'| " << std::left << std::setw(8) << name << std::right << ": " << std::setprecision(4)
              << peak << " Pa (over all frames)\n";
  if (scene.output.volume.enabled && s.stress)
    std::cout << "  peak metric(24): " << s.peak_volume_metric << " Pa\n";
  print_validity(scene, s);
  std::cout << std::setprecision(3) << "  wall time      : " << s.wall_seconds << " s (DEM " << s.dem_seconds
            << " s, stress " << s.stress_seconds << " s"
            << (s.stress_on_worker
                    ? " on a second thread alongside the DEM, " + format_seconds(s.stress_wait_seconds) + " s waited for"
                    : std::string())
            << ", output " << s.output_seconds << " s)\n";
  std::cout << "  memory         : " << ds::format_bytes(s.memory_estimate) << " estimated before the run, "
            << ds::format_bytes(s.memory_peak) << " peak (VmHWM)\n";
  return ds::kExitOk;
}

// The whole text or nothing: a write the system refuses removes the part written (exit 4); a
// file that cannot even be created is a bad -o (exit 2).
void write_output_file(const std::string& path, const std::string& text) {
  std::ofstream f(path, std::ios::binary);
  if (!f) throw ds::InputError("error: " + path + ":0: -o: cannot create the output file (" + ds::system_reason(errno) + ")");
  f << text;
  f.close();
  if (f.fail()) {
    const int err = errno;
    std::remove(path.c_str());
    ds::throw_output_error(path, err);
  }
}

// The substrate of `stress` on CSV points: a --substrate-file's [substrate] table (the scene's keys),
// else --substrate / --nu / --thickness / --base.
ds::SubstrateParams stress_substrate(const std::string& substrate_file, const std::string& substrate, double nu,
                                     double thickness, const std::string& base) {
  if (!substrate_file.empty()) return ds::load_substrate_file(substrate_file);
  if (substrate == "layer" && !(thickness > 0.0 && std::isfinite(thickness)))
    throw ds::InputError("error: --thickness:0: thickness: " + std::to_string(thickness) +
                         " (expected the layer thickness H > 0 in m with --substrate layer)");
  if (!(nu > -1.0 && nu < 0.5))
    throw ds::InputError("error: --nu:0: nu: value " + std::to_string(nu) + " is out of range (expected (-1, 0.5))");
  ds::SubstrateParams s;
  s.model = substrate, s.poisson = nu, s.thickness = thickness, s.base = base;
  return s;
}

int cmd_stress(const std::string& loads_path, const std::string& points_path, const std::string& kernel,
               const std::string& profile, const std::string& components, double tolerance, const std::string& out_path,
               bool overwrite, const ds::SubstrateParams& substrate, const std::string& substrate_source) {
  const ds::CsvTable lt = ds::read_csv(loads_path, {"x", "y", "fx", "fy", "fz"}, {"a"});
  const ds::CsvTable pt = ds::read_csv(points_path, {"x", "y", "z"}, {});
  if (kernel == "patch" && lt.column("a") < 0)
    throw ds::InputError("error: " + loads_path + ":1: a: missing column (expected the contact radius a for --kernel patch)");
  ds::ContactLoads loads;
  int load_line = 1;
  for (const auto& r : lt.rows) {
    ++load_line;
    if (kernel == "patch" && r[lt.column("a")] < 0)
      throw ds::InputError("error: " + loads_path + ":" + std::to_string(load_line) + ": a: must be >= 0 (expected a contact radius)");
    ds::ContactLoad l;
    l.position = ds::Vec2(r[lt.column("x")], r[lt.column("y")]);
    l.force = ds::Vec3(r[lt.column("fx")], r[lt.column("fy")], r[lt.column("fz")]);
    if (lt.column("a") >= 0 && kernel == "patch") l.contact_radius = r[lt.column("a")];
    loads.push_back(l);
  }
  // The substrate model: the run's conversion of the substrate and kernel keys (the flags standing
  // for the scene's output keys), with the flag's quadrature tolerance.
  ds::OutputParams output;
  output.kernel = kernel == "patch" ? ds::KernelKind::Patch : ds::KernelKind::Point;
  output.patch_profile = profile == "hertz" ? "hertz" : "uniform";
  output.load_components = components == "normal" ? ds::LoadComponents::Normal : ds::LoadComponents::All;
  ds::SubstrateOptions options = ds::substrate_options_of(substrate, output);
  if (options.patch) options.patch->tolerance = tolerance;
  std::unique_ptr<ds::SubstrateModel> model;
  try {
    model = std::make_unique<ds::SubstrateModel>(options, std::vector<ds::EvaluationSet>{}, std::nullopt);
  } catch (const std::invalid_argument& e) {
    throw ds::InputError("error: " + substrate_source + ":0: substrate: " + e.what());
  }
  std::vector<ds::Vec3> points;
  int line = 1;
  for (const auto& r : pt.rows) {
    ++line;
    const bool surface_ok = kernel == "patch" && components == "normal";
    const ds::Vec3 p(r[pt.column("x")], r[pt.column("y")], r[pt.column("z")]);
    if (p.z() < 0.0 || (p.z() == 0.0 && !surface_ok))
      throw ds::InputError("error: " + points_path + ":" + std::to_string(line) +
                           ": z: depth must be > 0 (the point field is singular at the surface; depth 0 needs "
                           "--kernel patch --components normal)");
    try {
      model->check_point(p);
    } catch (const std::invalid_argument& e) {
      throw ds::InputError("error: " + points_path + ":" + std::to_string(line) + ": z: " + e.what() + " (" +
                           substrate_source + ")");
    }
    points.push_back(p);
  }
  if (!options.normal_only) {
    try {
      model->check_loads(loads);
    } catch (const std::invalid_argument& e) {
      throw ds::InputError("error: " + loads_path + ":0: fx, fy: " + e.what() + " (--components normal)");
    }
  }
  ds::prepare_output_file(out_path, overwrite);  // after the inputs: their errors come first
  const std::vector<ds::Stress> stress = model->at_points(loads, points);
  const auto derived = ds::derive_fields(stress);
  for (double v : derived.dev_norm)
    if (!std::isfinite(v)) throw ds::NumericalError("stress: a non-finite stress was computed");
  std::ostringstream out;
  out << std::setprecision(17) << "x,y,z,sxx,syy,szz,sxy,syz,szx,dev_norm,von_mises\n";
  for (std::size_t i = 0; i < points.size(); ++i) {
    const auto& s = stress[i];
    out << points[i].x() << ',' << points[i].y() << ',' << points[i].z() << ',' << s.xx << ',' << s.yy << ',' << s.zz
        << ',' << s.xy << ',' << s.yz << ',' << s.zx << ',' << derived.dev_norm[i] << ',' << derived.von_mises[i]
        << '\n';
  }
  write_output_file(out_path, out.str());
  return ds::kExitOk;
}

// Re-evaluates the stress sets of a finished run from its stored contact loads (no DEM).
int cmd_stress_from(const std::string& run_path, const std::vector<std::string>& sets, const std::vector<std::string>& only,
                    const std::string& kernel, const std::string& profile, const std::string& components,
                    const std::string& method, const std::string& out_path, bool overwrite) {
  const ds::RunReader run(run_path);
  // The run's own load model unless the command line names another (empty: not given).
  std::vector<std::string> overrides;
  if (!kernel.empty()) overrides.push_back("output.kernel=" + kernel);
  if (!profile.empty()) overrides.push_back("output.patch_profile=" + profile);
  if (!components.empty()) overrides.push_back("output.load_components=" + components);
  overrides.push_back("output.plane_method=" + method);
  overrides.insert(overrides.end(), sets.begin(), sets.end());
  const ds::Scene scene = ds::parse_scene(run.scene_text(), run_path + ":/scene", overrides);
  auto eval_sets = ds::build_evaluation_sets(scene.output);
  if (!only.empty()) {  // --sets: keep the named sets only, in the order of the run
    std::vector<ds::EvaluationSet> kept;
    std::string names;
    for (const auto& e : eval_sets) names += (names.empty() ? "" : ", ") + e.name;
    for (const std::string& n : only)
      if (std::none_of(eval_sets.begin(), eval_sets.end(), [&](const ds::EvaluationSet& e) { return e.name == n; }))
        throw ds::InputError("error: --sets:0: " + n + ": no such evaluation set in " + run_path + " (expected one of: " +
                             names + ")");
    for (auto& e : eval_sets)
      if (std::find(only.begin(), only.end(), e.name) != only.end()) kept.push_back(std::move(e));
    eval_sets = std::move(kept);
  }
  ds::prepare_output_file(out_path, overwrite);  // before the evaluation, after every input check
  const ds::RestressSummary r = ds::restress_run(run, scene, eval_sets, out_path);
  std::cout << "depostress stress: " << r.frames << " frames of " << run_path << " with the " << r.model.kernel
            << " kernel (" << r.model.components << " load components) -> " << out_path << "\n";
  return ds::kExitOk;
}

// MPI lives only as long as a sweep: the other commands never touch it.
class MpiSession {
 public:
  MpiSession(int& argc, char**& argv) { MPI_Init(&argc, &argv); }
  ~MpiSession() { MPI_Finalize(); }
  MpiSession(const MpiSession&) = delete;
  MpiSession& operator=(const MpiSession&) = delete;
  static int rank() {
    int r = 0;
    MPI_Comm_rank(MPI_COMM_WORLD, &r);
    return r;
  }
};

int cmd_sweep(const std::string& sweep_path, const std::string& out_dir, bool no_plot, bool threads_given,
              bool overwrite) {
  // Ranks sharing a node share its cores: one OpenMP team per rank of (cores / local ranks).
  if (!threads_given && std::getenv("OMP_NUM_THREADS") == nullptr)
    if (const char* local = std::getenv("OMPI_COMM_WORLD_LOCAL_SIZE"))
      omp_set_num_threads(std::max(1, omp_get_num_procs() / std::max(1, std::atoi(local))));
  const ds::SweepSpec spec = ds::load_sweep(sweep_path);
  ds::SweepOptions opt;
  opt.output_dir = out_dir, opt.plot = !no_plot, opt.overwrite = overwrite;
  const ds::SweepResult r = ds::run_sweep(spec, opt);
  return r.n_failed ? ds::kExitNumerical : ds::kExitOk;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"depostress: deposition-induced substrate stresses (Zohdi 2016) - DEM + half-space superposition"};
  app.set_version_flag("--version", std::string("depostress ") + DEPOSTRESS_VERSION);
  app.require_subcommand(1);
  int threads = 0;
  app.add_option("--threads", threads, "OpenMP threads (default: all cores)")->check(CLI::PositiveNumber);

  std::string scene_path, out_dir;
  std::vector<std::string> sets;
  bool quiet = false, no_stress = false, overwrite = false;
  CLI::App* run = app.add_subcommand("run", "Run a scene: DEM, contact loads, substrate stresses -> DIR/run.h5");
  std::string resume_dir;
  auto* scene_opt = run->add_option("scene", scene_path, "Scene file (TOML)");
  auto* resume_opt = run->add_option("--resume", resume_dir,
                                     "Continue the run in DIR from its checkpoint (DIR/checkpoint.h5), with the scene "
                                     "stored there; bit-identical to a run that never stopped");
  resume_opt->excludes(scene_opt);
  run->add_option("-o,--output", out_dir, "Output folder (default results/<scene name>)");
  run->add_option("--set", sets, "Override a scene key: section.key=value (repeatable)");
  run->add_option("--threads", threads, "OpenMP threads (default: all cores)")->check(CLI::PositiveNumber);
  run->add_flag("-q,--quiet", quiet, "No progress output");
  run->add_flag("--no-stress", no_stress, "Skip the stress evaluation (DEM and contact loads only)");
  run->add_flag("--overwrite", overwrite, "Replace the results of an earlier run in the output folder");

  CLI::App* validate = app.add_subcommand("validate", "Check a scene file and exit (0 ok, 2 errors)");
  validate->add_option("scene", scene_path, "Scene file (TOML)")->required();
  validate->add_option("--set", sets, "Override a scene key: section.key=value (repeatable)");

  std::string loads_path, points_path, out_path, kernel, profile, components, substrate = "halfspace", base = "bonded";
  double thickness = 0.0;
  double nu = 0.3;
  CLI::App* stress = app.add_subcommand("stress", "Superpose contact loads (CSV) at points (CSV) -> OUT.csv");
  std::string from_path, method = "auto";
  auto* loads_opt = stress->add_option("--loads", loads_path, "CSV with header x,y,fx,fy,fz[,a] (fz > 0 presses)");
  auto* points_opt = stress->add_option("--points", points_path, "CSV with header x,y,z (z = depth > 0)");
  auto* from_opt = stress->add_option("--from", from_path, "Re-evaluate the sets of a run.h5 from its stored contact loads "
                                                          "(-o is then an .h5 file)")
                       ->check(CLI::ExistingFile);
  from_opt->excludes(loads_opt)->excludes(points_opt);
  loads_opt->needs(points_opt);
  points_opt->needs(loads_opt);
  stress->add_option("--method", method, "Planes with --from: auto, direct or fft")->check(CLI::IsMember({"auto", "direct", "fft"}));
  stress->add_option("--set", sets, "With --from: override a key of the stored scene (e.g. output.planes[0].depth=0.1)");
  std::vector<std::string> only_sets;
  stress->add_option("--sets", only_sets, "With --from: evaluate only these sets (names, comma-separated)")->delimiter(',');
  auto* nu_opt = stress->add_option("--nu", nu, "Poisson ratio of the substrate");
  stress->add_option("--kernel", kernel,
                     "Load kernel: point, or patch (each load over its contact radius a); default point, with --from the run's")
      ->check(CLI::IsMember({"point", "patch"}));
  stress->add_option("--profile", profile, "Patch pressure profile (default uniform, with --from the run's)")
      ->check(CLI::IsMember({"uniform", "hertz"}));
  stress->add_option("--components", components,
                     "Load components superposed: all (Boussinesq + Cerruti) or normal (the paper's section 3.3); "
                     "default all, with --from the run's")
      ->check(CLI::IsMember({"normal", "all"}));
  double tolerance = 1e-9;
  stress->add_option("--tolerance", tolerance,
                     "Patch kernel: adaptive quadrature tolerance in units of the mean pressure F/(pi a^2)")
      ->check(CLI::Range(1e-14, 1e-1));
  stress->add_option("-o,--output", out_path, "Output CSV (or .h5 with --from)")->required();
  stress->add_flag("--overwrite", overwrite, "Replace an existing output file");
  auto* substrate_opt =
      stress->add_option("--substrate", substrate, "CSV: halfspace (default) or layer (an elastic layer on a rigid base)")
          ->check(CLI::IsMember({"halfspace", "layer"}));
  auto* thickness_opt =
      stress->add_option("--thickness", thickness, "CSV with --substrate layer: its thickness H [m] (points need z <= H)");
  auto* base_opt = stress->add_option("--base", base, "CSV with --substrate layer: bonded (u = 0) or smooth (no shear) base")
                       ->check(CLI::IsMember({"bonded", "smooth"}));
  std::string substrate_file;
  stress->add_option("--substrate-file", substrate_file,
                     "CSV: a TOML file with a [substrate] table in the scene's keys (e.g. model = \"layered\" and its "
                     "[[substrate.layers]]); replaces --substrate, --nu, --thickness and --base")
      ->excludes(substrate_opt)
      ->excludes(thickness_opt)
      ->excludes(base_opt)
      ->excludes(nu_opt);

  std::string sweep_path;
  bool no_plot = false;
  CLI::App* sweep = app.add_subcommand("sweep", "Parameter study: SWEEP.toml points x M realizations, tasks over MPI ranks "
                                                "(mpirun -np N depostress sweep ...; one process runs them all)");
  sweep->add_option("sweep", sweep_path, "Sweep file (TOML): scene, [[parameter]] key/values, [fixed], realizations")
      ->required();
  sweep->add_option("-o,--output", out_dir, "Sweep folder (default: the file's `output`, else results/<sweep name>)");
  sweep->add_option("--threads", threads, "OpenMP threads per rank (default: cores / ranks on the node)")
      ->check(CLI::PositiveNumber);
  sweep->add_flag("--no-plot", no_plot, "Do not draw summary.png");
  sweep->add_flag("--overwrite", overwrite, "Replace an earlier sweep's results in the sweep folder");

  // Hidden: prints docs/scene-reference.md from the parser's key table (scene/scene_keys.h).
  CLI::App* scene_reference = app.add_subcommand("scene-reference", "Print the scene key reference (markdown)");
  scene_reference->group("");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? ds::kExitOk : ds::kExitBadInput;
  }
  if (threads > 0) omp_set_num_threads(threads);

  if (*scene_reference) {
    std::cout << ds::scene_reference_markdown();
    return ds::kExitOk;
  }
  ds::ignore_file_size_signal();
  if (*sweep) {
    MpiSession mpi(argc, argv);
    const bool root = MpiSession::rank() == 0;  // same input, same verdict: rank 0 speaks
    try {
      return cmd_sweep(sweep_path, out_dir, no_plot, threads > 0, overwrite);
    } catch (const ds::InputError& e) {
      if (root) report(e);
      return ds::kExitBadInput;
    } catch (const ds::OutputError& e) {  // the sweep's own summary files
      std::cerr << e.what() << "\n";
      return ds::kExitOutput;
    } catch (const std::exception& e) {
      std::cerr << "error: internal: " << e.what() << "\n";
      MPI_Abort(MPI_COMM_WORLD, ds::kExitInternal);
      return ds::kExitInternal;
    }
  }
  try {
    if (*validate) return cmd_validate(scene_path, sets);
    if (*run) ds::install_stop_handlers();
    if (*run && !resume_dir.empty()) {
      if (!sets.empty() || !out_dir.empty() || no_stress || overwrite)
        throw ds::InputError("error: (command line):0: run --resume: the run continues with its own scene, folder and "
                             "options (expected no --set, -o, --no-stress or --overwrite with --resume)");
      return cmd_resume(resume_dir, quiet);
    }
    if (*run && scene_path.empty()) throw ds::InputError("error: (command line):0: run: give a scene file (or --resume DIR)");
    if (*run) return cmd_run(scene_path, sets, out_dir, quiet, no_stress, overwrite);
    if (*stress && !from_path.empty())
      return cmd_stress_from(from_path, sets, only_sets, kernel, profile, components, method, out_path, overwrite);
    if (*stress && loads_path.empty())
      throw ds::InputError("error: (command line):0: stress: give --loads and --points, or --from RUN.h5");
    if (*stress)
      return cmd_stress(loads_path, points_path, kernel.empty() ? "point" : kernel, profile.empty() ? "uniform" : profile,
                        components.empty() ? "all" : components, tolerance, out_path, overwrite,
                        stress_substrate(substrate_file, substrate, nu, thickness, base),
                        substrate_file.empty() ? "--substrate" : substrate_file);
  } catch (const ds::InputError& e) {
    return report(e);
  } catch (const ds::NumericalError& e) {
    std::cerr << "error: numerical failure: " << e.what() << "\n";
    return ds::kExitNumerical;
  } catch (const ds::Interrupted& e) {
    std::cerr << "depostress: " << e.what() << "\n";
    return 128 + e.signal();
  } catch (const ds::OutputError& e) {
    std::cerr << e.what() << "\n";
    return ds::kExitOutput;
  } catch (const std::exception& e) {
    std::cerr << "error: internal: " << e.what() << "\n";
    return ds::kExitInternal;
  }
  return ds::kExitInternal;
}
