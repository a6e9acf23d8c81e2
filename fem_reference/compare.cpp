#include "compare.h"

#include "io/hdf5_file.h"
#include "io/run_reader.h"
#include "scene/scene_parser.h"

#include <deal.II/base/mpi.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>

namespace depostress::fem {

namespace {

std::vector<double> flatten(const std::vector<Stress>& s) {
  std::vector<double> out;
  for (const Stress& x : s) out.insert(out.end(), {x.xx, x.yy, x.zz, x.xy, x.yz, x.zx});
  return out;
}

}  // namespace

void compare_run(const CompareOptions& o) {
  const RunReader run(o.run_path);
  const Scene scene = parse_scene(run.scene_text(), o.run_path + ":/scene");
  std::vector<int> frames = o.frames;
  const std::vector<int> all = run.frames();
  if (frames.empty()) frames.push_back(all.back());
  const std::vector<StoredSet> sets = run.sets();
  if (sets.empty()) throw InputError("error: " + o.run_path + ":0: /sets: the run declares no evaluation sets");

  // The block spans every evaluation point and every load of the chosen frames.
  std::vector<ContactLoads> loads;
  ContactLoads mesh_loads;
  double x_lo = 1e300, x_hi = -1e300, y_lo = 1e300, y_hi = -1e300;
  for (int f : frames) {
    loads.push_back(run.contact_loads(f));
    for (const ContactLoad& l : loads.back()) {
      mesh_loads.push_back(l);
      x_lo = std::min(x_lo, l.position.x()), x_hi = std::max(x_hi, l.position.x());
      y_lo = std::min(y_lo, l.position.y()), y_hi = std::max(y_hi, l.position.y());
    }
  }
  for (const StoredSet& s : sets)
    for (const Vec3& p : s.points)
      x_lo = std::min(x_lo, p.x()), x_hi = std::max(x_hi, p.x()), y_lo = std::min(y_lo, p.y()), y_hi = std::max(y_hi, p.y());

  BlockParameters p;
  p.depth = o.depth > 0 ? o.depth : scene.substrate.thickness;
  p.width = 1.02 * std::max(x_hi - x_lo, y_hi - y_lo);
  p.center_x = 0.5 * (x_lo + x_hi), p.center_y = 0.5 * (y_lo + y_hi);
  p.youngs = scene.substrate.youngs, p.poisson = scene.substrate.poisson;
  p.degree = o.degree, p.bottom = o.bottom, p.profile = o.profile;
  p.sides = o.bottom == BottomSupport::Rollers ? SideSupport::Rollers : SideSupport::Free;
  p.base_cells = o.base_cells > 0 ? o.base_cells : std::min(48u, static_cast<unsigned>(std::ceil(p.width / (0.5 * p.depth))));
  p.refine_target = o.cell_size > 0 ? o.cell_size : 0.25 * p.depth;
 p.local_refinements = o.refinements;
  p.mesh_file = o.mesh_file, p.kelly_cycles = o.kelly_cycles, p.kelly_fraction = o.kelly_fraction;
  for (ContactLoad& l : mesh_loads) l.contact_radius = std::max(l.contact_radius, 1e-9);
  const bool root = dealii::Utilities::MPI::this_mpi_process(MPI_COMM_WORLD) == 0;
  std::ofstream null_stream;  // never opened: writes to it are dropped (ranks other than 0)
  std::ostream& log = root ? std::cout : null_stream;

  BlockElasticity block(p, mesh_loads);
  const Vec3 lo = block.lower_corner(), hi = block.upper_corner();
  log << "depostress-fem compare: " << o.run_path << ", " << frames.size() << " frame(s), block " << p.width << " x "
            << p.width << " x " << p.depth << " m, bottom " << (o.bottom == BottomSupport::Clamped ? "clamped" : "rollers")
      << "\n";
  log << "  block: x " << lo.x() << ".." << hi.x() << ", y " << lo.y() << ".." << hi.y() << ", depth " << lo.z() << ".."
      << hi.z() << " m" << (o.mesh_file.empty() ? "" : " (" + o.mesh_file + ")") << "\n";
  log << "  mesh: " << block.info().n_cells << " cells, " << block.info().n_dofs << " DoFs on " << block.info().n_ranks
      << " MPI rank(s), setup " << block.info().setup_seconds << " s\n";

  std::filesystem::create_directories(o.output_dir);
  h5::Handle out;
  std::ofstream csv;
  if (root) {
    out = h5::create_file((std::filesystem::path(o.output_dir) / "compare.h5").string());
    h5::create_group(out.id(), "frames");
    csv.open(std::filesystem::path(o.output_dir) / "summary.csv");
  }
  csv << "frame,time,set,depth_min,depth_max,n_points,peak_analytic,peak_fem,max_rel_diff,mean_rel_diff,"
         "mean_rel_diff_near,mean_rel_diff_far,fem_solve_s,cg_iterations\n";
  log << std::setprecision(3) << "  frame  time[s]  set      depth[m]   peak|s'| analytic / FEM [Pa]   max / mean rel diff"
            << "   near / far\n";
  for (std::size_t k = 0; k < frames.size(); ++k) {
    const int f = frames[k];
    const SolveInfo info = block.solve(loads[k]);
    if (o.write_vtu) block.write_vtu(o.output_dir, "fem", static_cast<unsigned>(f));
    h5::Handle fg;
    if (root) {
      fg = h5::create_group(out.id(), frame_group(f));
      h5::set_attribute(fg.id(), "time", run.frame_time(f));
      h5::set_attribute(fg.id(), "cg_iterations", static_cast<double>(info.cg_iterations));
    }
    for (const StoredSet& s : sets) {
      // Only points inside the block are comparable.
      std::vector<Vec3> pts;
      std::vector<std::size_t> index;
      for (std::size_t i = 0; i < s.points.size(); ++i) {
        const Vec3& q = s.points[i];
        const double tol = 1e-12 * (hi.z() - lo.z());
        if (q.x() >= lo.x() - tol && q.x() <= hi.x() + tol && q.y() >= lo.y() - tol && q.y() <= hi.y() + tol &&
            q.z() >= lo.z() - tol && q.z() <= hi.z() + tol)
          pts.push_back(q), index.push_back(i);
      }
      if (pts.empty()) continue;
      // Every rank reads the file, so a missing map fails on all of them alike (no rank left waiting).
      if (!run.has_stress(f, s.name))
        throw InputError("error: " + o.run_path + ":0: " + frame_group(f) + "/stress/" + s.name +
                         ": missing (run without --no-stress; compute it with depostress stress --from)");
      const std::vector<Stress> fem = block.stress_at(pts);  // collective
      if (!root) continue;
      std::vector<Stress> analytic;
      const auto stored = run.stress(f, s.name);
      for (std::size_t i : index) analytic.push_back(stored[i]);
      std::vector<double> dev_fem(pts.size()), dev_an(pts.size()), rel(pts.size());
      double peak_an = 0, peak_fem = 0;
      for (std::size_t i = 0; i < pts.size(); ++i) {
        dev_fem[i] = deviatoric_norm(fem[i]), dev_an[i] = deviatoric_norm(analytic[i]);
        peak_an = std::max(peak_an, dev_an[i]), peak_fem = std::max(peak_fem, dev_fem[i]);
      }
      // Relative difference of |s'|, floored at 1 % of the peak so empty regions do not blow up.
      double max_rel = 0, sum = 0, sum_near = 0, sum_far = 0, d_lo = 1e300, d_hi = 0;
      int n_near = 0, n_far = 0;
      for (std::size_t i = 0; i < pts.size(); ++i) {
        rel[i] = std::abs(dev_fem[i] - dev_an[i]) / std::max(dev_an[i], 0.01 * peak_an);
        max_rel = std::max(max_rel, rel[i]), sum += rel[i];
        d_lo = std::min(d_lo, pts[i].z()), d_hi = std::max(d_hi, pts[i].z());
        // "Near the loads": within two depths (horizontally) of some contact.
        bool near = false;
        for (const ContactLoad& l : loads[k]) {
          const double dx = pts[i].x() - l.position.x(), dy = pts[i].y() - l.position.y();
          if (dx * dx + dy * dy < 4.0 * pts[i].z() * pts[i].z()) {
            near = true;
            break;
          }
        }
        (near ? sum_near : sum_far) += rel[i];
        (near ? n_near : n_far) += 1;
      }
      h5::Handle sg = h5::create_group(fg.id(), s.name);
      std::vector<double> flat_pts;
      for (const Vec3& q : pts) flat_pts.insert(flat_pts.end(), {q.x(), q.y(), q.z()});
      h5::write_doubles(sg.id(), "points", flat_pts, pts.size(), 3, "m");
      h5::write_doubles(sg.id(), "fem_tensor", flatten(fem), pts.size(), 6, "Pa");
      h5::write_doubles(sg.id(), "analytic_tensor", flatten(analytic), pts.size(), 6, "Pa");
      h5::write_doubles(sg.id(), "fem_dev_norm", dev_fem, pts.size(), 1, "Pa");
      h5::write_doubles(sg.id(), "analytic_dev_norm", dev_an, pts.size(), 1, "Pa");
      std::vector<double> diff(pts.size());
      for (std::size_t i = 0; i < pts.size(); ++i) diff[i] = dev_fem[i] - dev_an[i];
      h5::write_doubles(sg.id(), "diff_dev_norm", diff, pts.size(), 1, "Pa");
      h5::write_doubles(sg.id(), "rel_diff_dev_norm", rel, pts.size(), 1, "1");
      // Per component: fem - analytic, and |fem - analytic| relative to the analytic value floored
      // at 1 % of that component's largest magnitude on the set (as for |s'|).
      const std::vector<double> fem_flat = flatten(fem), an_flat = flatten(analytic);
      std::vector<double> diff_t(fem_flat.size()), rel_t(fem_flat.size());
      double comp_peak[6] = {0, 0, 0, 0, 0, 0};
      for (std::size_t q = 0; q < an_flat.size(); ++q) comp_peak[q % 6] = std::max(comp_peak[q % 6], std::abs(an_flat[q]));
      for (std::size_t q = 0; q < an_flat.size(); ++q) {
        diff_t[q] = fem_flat[q] - an_flat[q];
        const double floor = std::max(0.01 * comp_peak[q % 6], 1e-300);
        rel_t[q] = std::abs(diff_t[q]) / std::max(std::abs(an_flat[q]), floor);
      }
      h5::write_doubles(sg.id(), "diff_tensor", diff_t, pts.size(), 6, "Pa");
      h5::write_doubles(sg.id(), "rel_diff_tensor", rel_t, pts.size(), 6, "1");
      const double mean_near = n_near ? sum_near / n_near : 0.0, mean_far = n_far ? sum_far / n_far : 0.0;
      csv << f << ',' << run.frame_time(f) << ',' << s.name << ',' << d_lo << ',' << d_hi << ',' << pts.size() << ','
          << peak_an << ',' << peak_fem << ',' << max_rel << ',' << sum / pts.size() << ',' << mean_near << ',' << mean_far
          << ',' << info.solve_seconds << ',' << info.cg_iterations << '\n';
      log << "  " << std::setw(5) << f << "  " << std::setw(7) << run.frame_time(f) << "  " << std::left << std::setw(8)
                << s.name << std::right << " " << std::setw(4) << d_lo << "-" << std::setw(4) << d_hi << "   " << std::setw(9)
                << peak_an << " / " << std::setw(9) << peak_fem << "          " << std::setw(6) << max_rel << " / "
                << std::setw(6) << sum / pts.size() << "       " << mean_near << " / " << mean_far << "\n";
    }
 if (root) h5::flush(out.id());
  }
  log << "  written: " << o.output_dir << "/compare.h5, " << o.output_dir << "/summary.csv\n";
}

}  // namespace depostress::fem
