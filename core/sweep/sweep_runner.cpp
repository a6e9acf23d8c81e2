#include "sweep/sweep_runner.h"

#include "common/types.h"
#include "io/hdf5_file.h"
#include "io/output_error.h"
#include "io/output_path.h"
#include "pipeline/evaluation_sets.h"
#include "pipeline/run.h"
#include "scene/scene_parser.h"
#include "substrate/statistics.h"

#include <mpi.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <sstream>

namespace depostress {

namespace fs = std::filesystem;

namespace {

// The sweep's plot script, found beside the executable (no source path is baked in): a build
// tree keeps a copy in <build>/share/depostress/ (core/CMakeLists.txt), an install in
// <prefix>/share/depostress/; both are ../share/depostress/ of the executable's folder.
std::string plot_script_path() {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (ec) return {};
  return (exe.parent_path().parent_path() / "share" / "depostress" / "plot_sweep.py").string();
}

struct Comm {
  int rank = 0, size = 1;
  bool mpi = false;
};

Comm world() {
  Comm c;
  int initialized = 0;
  MPI_Initialized(&initialized);
  if (initialized) {
    c.mpi = true;
    MPI_Comm_rank(MPI_COMM_WORLD, &c.rank);
    MPI_Comm_size(MPI_COMM_WORLD, &c.size);
  }
  return c;
}

std::string task_dir(const std::string& root, int point, int realization) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "point_%04d/realization_%04d", point, realization);
  return (fs::path(root) / buf).string();
}

TaskRecord run_task(const SweepSpec& spec, const SweepPoint& point, int task, int p, int r, std::uint64_t seed,
                    const std::string& dir, std::size_t n_sets, int rank) {
  TaskRecord rec;
  rec.task = task, rec.point = p, rec.realization = r, rec.rank = rank, rec.seed = static_cast<double>(seed);
  rec.peak_dev_norm.assign(n_sets, 0.0);
  std::vector<std::string> overrides = point.overrides;
  // Realization r of the point's scene, alone: the seed it has in a standalone run with M realizations.
  overrides.push_back("simulation.seed=" + std::to_string(seed));
  overrides.push_back("realizations.count=1");
  overrides.push_back("realizations.seeds=[]");
  const auto t0 = std::chrono::steady_clock::now();
  try {
    const Scene scene = parse_scene(spec.scene_text, spec.scene_path, overrides);
    // The sweep folder passed prepare_output_dir: its task folders are this sweep's to replace.
    const RunSummary s = run_scene(scene, RunOptions{dir, true, true, true});
    rec.steps = static_cast<double>(s.steps);
    rec.peak_volume_metric = s.peak_volume_metric;
    for (std::size_t k = 0; k < n_sets && k < s.peak_dev_norm.size(); ++k) rec.peak_dev_norm[k] = s.peak_dev_norm[k].second;
  } catch (const InputError& e) {
    rec.status = kExitBadInput, rec.message = e.what();
  } catch (const NumericalError& e) {
    rec.status = kExitNumerical, rec.message = e.what();
  } catch (const OutputError& e) {  // this task's folder is full or gone: the others go on
    rec.status = kExitOutput, rec.message = e.what();
  } catch (const std::exception& e) {
    rec.status = kExitInternal, rec.message = e.what();
  }
  rec.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return rec;
}

// Fixed-width doubles per record plus the messages, gathered to rank 0.
std::vector<TaskRecord> gather(const Comm& c, const std::vector<TaskRecord>& mine, std::size_t n_sets) {
  if (!c.mpi || c.size == 1) return mine;
  const std::size_t width = 10 + n_sets;
  std::vector<double> flat;
  std::string text;
  for (const TaskRecord& t : mine) {
    flat.insert(flat.end(), {double(t.task), double(t.point), double(t.realization), double(t.rank), double(t.status),
                             t.seed, t.wall_seconds, t.steps, t.peak_volume_metric, double(t.message.size())});
    flat.insert(flat.end(), t.peak_dev_norm.begin(), t.peak_dev_norm.end());
    text += t.message;
  }
  int n_flat = static_cast<int>(flat.size()), n_text = static_cast<int>(text.size());
  std::vector<int> flat_counts(c.size), text_counts(c.size), flat_at(c.size, 0), text_at(c.size, 0);
  MPI_Gather(&n_flat, 1, MPI_INT, flat_counts.data(), 1, MPI_INT, 0, MPI_COMM_WORLD);
  MPI_Gather(&n_text, 1, MPI_INT, text_counts.data(), 1, MPI_INT, 0, MPI_COMM_WORLD);
  for (int i = 1; i < c.size; ++i)
    flat_at[i] = flat_at[i - 1] + flat_counts[i - 1], text_at[i] = text_at[i - 1] + text_counts[i - 1];
  std::vector<double> all_flat(c.rank == 0 ? flat_at.back() + flat_counts.back() : 0);
  std::string all_text(c.rank == 0 ? text_at.back() + text_counts.back() : 0, '\0');
  MPI_Gatherv(flat.data(), n_flat, MPI_DOUBLE, all_flat.data(), flat_counts.data(), flat_at.data(), MPI_DOUBLE, 0,
              MPI_COMM_WORLD);
  MPI_Gatherv(text.data(), n_text, MPI_CHAR, all_text.data(), text_counts.data(), text_at.data(), MPI_CHAR, 0,
              MPI_COMM_WORLD);
  std::vector<TaskRecord> out;
  if (c.rank != 0) return out;
  std::size_t text_pos = 0;
  for (std::size_t i = 0; i + width <= all_flat.size(); i += width) {
    const double* f = &all_flat[i];
    TaskRecord t;
    t.task = int(f[0]), t.point = int(f[1]), t.realization = int(f[2]), t.rank = int(f[3]), t.status = int(f[4]);
    t.seed = f[5], t.wall_seconds = f[6], t.steps = f[7], t.peak_volume_metric = f[8];
    const auto len = static_cast<std::size_t>(f[9]);
    t.peak_dev_norm.assign(f + 10, f + width);
    t.message = all_text.substr(text_pos, len);
    text_pos += len;
    out.push_back(t);
  }
  std::sort(out.begin(), out.end(), [](const TaskRecord& a, const TaskRecord& b) { return a.task < b.task; });
  return out;
}

std::string csv_quote(const std::string& s) {
  std::string out = "\"";
  for (char ch : s) out += ch == '"' ? std::string("\"\"") : std::string(1, ch == '\n' ? ' ' : ch);
  return out + "\"";
}

void write_outputs(const SweepSpec& spec, const std::vector<SweepPoint>& points, const std::vector<std::string>& sets,
                   bool volume, const std::vector<TaskRecord>& tasks, const std::string& root, const std::string& csv_path) {
  // Per point: statistics over its successful realizations.
  struct Stats {
    FieldStatistics metric, peaks;
    int failed = 0;
    double wall = 0;
  };
  std::vector<Stats> per(points.size());
  for (const TaskRecord& t : tasks) {
    Stats& s = per[t.point];
    s.wall += t.wall_seconds;
    if (t.status != 0) {
      ++s.failed;
      continue;
    }
    s.metric.add({t.peak_volume_metric});
    s.peaks.add(t.peak_dev_norm);
  }
  std::ofstream csv(csv_path);
  csv << std::setprecision(17) << "point";
  for (const SweepParameter& p : spec.parameters) csv << ',' << csv_quote(p.key);
  csv << ",realizations_ok,realizations_failed";
  if (volume) csv << ",volume_metric_mean,volume_metric_std,volume_metric_max";
  for (const std::string& n : sets) csv << ",peak_dev_" << n << "_mean,peak_dev_" << n << "_std,peak_dev_" << n << "_max";
  csv << ",wall_seconds\n";
  const std::size_t ns = sets.size();
  std::vector<double> metric_table, peak_table, ok_count;
  for (std::size_t p = 0; p < points.size(); ++p) {
    const Stats& s = per[p];
    csv << p;
    for (const std::string& l : points[p].labels) csv << ',' << csv_quote(l);
    const std::size_t ok = s.metric.count();
    csv << ',' << ok << ',' << s.failed;
    ok_count.push_back(double(ok));
    // A point with no successful realization has no statistics: empty cells, not zeros or NaN.
    const auto cell = [ok](double v) {
      std::ostringstream o;
      if (ok) o << std::setprecision(17) << v;
      return o.str();
    };
    const double m_mean = ok ? s.metric.mean()[0] : 0, m_sd = ok ? s.metric.stddev()[0] : 0, m_max = ok ? s.metric.max()[0] : 0;
    if (volume) csv << ',' << cell(m_mean) << ',' << cell(m_sd) << ',' << cell(m_max);
    metric_table.insert(metric_table.end(), {m_mean, m_sd, m_max});
    for (std::size_t k = 0; k < ns; ++k) {
      const double a = ok ? s.peaks.mean()[k] : 0, b = ok ? s.peaks.stddev()[k] : 0, c = ok ? s.peaks.max()[k] : 0;
      csv << ',' << cell(a) << ',' << cell(b) << ',' << cell(c);
      peak_table.insert(peak_table.end(), {a, b, c});
    }
    csv << ',' << s.wall << '\n';
  }
  csv.close();
  if (csv.fail()) throw_output_error(csv_path, errno);

  std::ofstream tcsv(fs::path(root) / "tasks.csv");
  tcsv << std::setprecision(17) << "task,point,realization,seed,rank,status,wall_seconds,steps,volume_metric";
  for (const std::string& n : sets) tcsv << ",peak_dev_" << n;
  tcsv << ",run,message\n";
  for (const TaskRecord& t : tasks) {
    tcsv << t.task << ',' << t.point << ',' << t.realization << ',' << std::uint64_t(t.seed) << ',' << t.rank << ','
         << t.status << ',' << t.wall_seconds << ',' << t.steps << ',' << t.peak_volume_metric;
    for (double v : t.peak_dev_norm) tcsv << ',' << v;
    tcsv << ',' << csv_quote(fs::relative(fs::path(task_dir(root, t.point, t.realization)) / "run.h5", root).string()) << ','
         << csv_quote(t.message) << '\n';
  }
  tcsv.close();
  if (tcsv.fail()) throw_output_error((fs::path(root) / "tasks.csv").string(), errno);

  h5::Handle f = h5::create_file((fs::path(root) / "summary.h5").string());
  h5::write_string(f.id(), "sweep", spec.text);
  h5::write_string(f.id(), "scene", spec.scene_text);
  h5::set_attribute(f.id(), "scene_path", spec.scene_path);
  h5::set_attribute(f.id(), "combine", spec.grid ? "grid" : "zip");
  {
    h5::Handle g = h5::create_group(f.id(), "parameters");
    for (std::size_t k = 0; k < spec.parameters.size(); ++k) {
      std::string labels;
      for (const SweepPoint& pt : points) labels += pt.labels[k] + "\n";
      h5::Handle pg = h5::create_group(g.id(), "p" + std::to_string(k));
      h5::set_attribute(pg.id(), "key", spec.parameters[k].key);
      h5::write_string(pg.id(), "values", labels);  // one line per point
    }
  }
  h5::write_doubles(f.id(), "realizations_ok", ok_count, ok_count.size(), 1, "1");
  if (volume) h5::write_doubles(f.id(), "volume_metric", metric_table, points.size(), 3, "Pa");  // mean, std, max
  {
    h5::Handle g = h5::create_group(f.id(), "peak_dev_norm");
    for (std::size_t k = 0; k < ns; ++k) {
      std::vector<double> col;
      for (std::size_t p = 0; p < points.size(); ++p) col.insert(col.end(), &peak_table[(p * ns + k) * 3], &peak_table[(p * ns + k) * 3] + 3);
      h5::write_doubles(g.id(), sets[k], col, points.size(), 3, "Pa");  // mean, std, max over realizations
    }
  }
  std::vector<std::int64_t> status;
  for (const TaskRecord& t : tasks) status.push_back(t.status);
  h5::write_int64(f.id(), "task_status", status);
}

}  // namespace

SweepResult run_sweep(const SweepSpec& spec, const SweepOptions& options) {
  const Comm c = world();
  const std::string root = options.output_dir.empty() ? spec.output_dir : options.output_dir;
  const std::vector<SweepPoint> points = expand_sweep(spec);

  // Every point's scene is checked before any work, on every rank alike (same input, same verdict).
  std::vector<Scene> scenes;
  for (std::size_t p = 0; p < points.size(); ++p) {
    try {
      scenes.push_back(parse_scene(spec.scene_text, spec.scene_path, points[p].overrides));
    } catch (const InputError& e) {
      std::string where = "error: " + spec.file + ": point " + std::to_string(p) + " (";
      for (std::size_t k = 0; k < spec.parameters.size(); ++k)
        where += (k ? ", " : "") + spec.parameters[k].key + " = " + points[p].labels[k];
      throw InputError(std::vector<std::string>{where + ") makes a bad scene:", e.what()});
    }
  }
  SweepResult result;
  // The first point's sets name the summary columns; a parameter that changes them is refused.
  const auto names_of = [](const Scene& s) {
    std::vector<std::string> n;
    for (const EvaluationSet& x : build_evaluation_sets(s.output)) n.push_back(x.name);
    return n;
  };
  result.set_names = names_of(scenes[0]);
  for (std::size_t p = 1; p < scenes.size(); ++p)
    if (names_of(scenes[p]) != result.set_names || scenes[p].output.volume.enabled != scenes[0].output.volume.enabled)
      throw InputError("error: " + spec.file + ": point " + std::to_string(p) +
                       ": the swept keys change the evaluation sets or the volume metric (every point must report the same columns)");
  const bool volume = scenes[0].output.volume.enabled;

  struct Task { int point, realization; std::uint64_t seed; };
  std::vector<Task> tasks;
  for (std::size_t p = 0; p < points.size(); ++p) {
    const int m = spec.realizations > 0 ? spec.realizations : scenes[p].realizations.count;
    for (int r = 0; r < m; ++r)
      tasks.push_back({int(p), r, scenes[p].realizations.seed_of(r, scenes[p].simulation.seed)});
  }
  // Every rank reaches the same verdict on the same folder (no rank waits for a refused one).
  prepare_output_dir(root, {"summary.csv", "summary.h5", "tasks.csv"}, options.overwrite);
  if (c.rank == 0) {
    std::cout << "depostress sweep: " << spec.file << " -> " << root << "\n  " << points.size() << " point(s) x realizations = "
              << tasks.size() << " task(s) on " << c.size << " rank(s)\n" << std::flush;
  }
  if (c.mpi) MPI_Barrier(MPI_COMM_WORLD);

  std::vector<TaskRecord> mine;
  for (std::size_t i = c.rank; i < tasks.size(); i += c.size) {
    const Task& t = tasks[i];
    mine.push_back(run_task(spec, points[t.point], int(i), t.point, t.realization, t.seed,
                            task_dir(root, t.point, t.realization), result.set_names.size(), c.rank));
    const TaskRecord& rec = mine.back();
    std::ostringstream line;
    line << "  [rank " << c.rank << "] task " << i + 1 << "/" << tasks.size() << " point " << t.point << " realization "
         << t.realization << ": " << (rec.status == 0 ? "ok" : "FAILED (exit " + std::to_string(rec.status) + ")")
         << std::setprecision(3) << ", " << rec.wall_seconds << " s";
    if (rec.status != 0) line << "\n    " << rec.message;
    std::cout << line.str() + "\n" << std::flush;
  }
  result.tasks = gather(c, mine, result.set_names.size());
  if (c.rank == 0) {
    for (const TaskRecord& t : result.tasks) result.n_failed += t.status != 0;
    result.summary_csv = (fs::path(root) / "summary.csv").string();
    write_outputs(spec, points, result.set_names, volume, result.tasks, root, result.summary_csv);
    std::cout << "  summary: " << result.summary_csv << ", " << (fs::path(root) / "summary.h5").string() << ", "
              << (fs::path(root) / "tasks.csv").string() << "\n";
    if (result.n_failed) std::cout << "  " << result.n_failed << " task(s) failed: see tasks.csv (the others finished)\n";
    const std::string script = plot_script_path();
    if (options.plot && !script.empty() && fs::exists(script) && fs::exists("/usr/bin/python3")) {
      const std::string cmd = "/usr/bin/python3 '" + script + "' '" + root + "' > '" + root + "/plot.log' 2>&1";
      if (std::system(cmd.c_str()) == 0)
        std::cout << "  plot: " << (fs::path(root) / "summary.png").string() << "\n";
      else
        std::cout << "  plot: skipped (see " << root << "/plot.log)\n";
    }
  }
  // Every rank returns the same verdict.
  if (c.mpi) MPI_Bcast(&result.n_failed, 1, MPI_INT, 0, MPI_COMM_WORLD);
  return result;
}

}  // namespace depostress
