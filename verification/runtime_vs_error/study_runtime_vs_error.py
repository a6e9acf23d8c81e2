#!/usr/bin/python3
"""study_runtime_vs_error: run time against error for the paper scene, DEM and stress path apart.

  /usr/bin/python3 verification/runtime_vs_error/study_runtime_vs_error.py [--quick]

DEM (group `dem`): TOL, Dt_lim, K_d and phi varied one at a time around the shipped defaults,
each run as M realizations (seeds 1..M, the same for every configuration), against a tight
reference (TOL 1e-7, Dt_lim / 8). A particle stream is chaotic: any change of the integration
decorrelates the trajectories within the first impacts, so frame-by-frame differences measure
the chaos, not the error. The error is measured on ensemble means instead:
  error        = sum over frames |mean_M (24)(t) - mean_ref (24)(t)| / sum over frames mean_ref (24)(t)
                 (the L1 distance of the two ensemble-mean series, relative)
  noise        = the same distance expected from sampling alone: sqrt(2/pi) sum_t SE(t) / sum_t mean_ref,
                 SE(t) = sqrt(s^2/M + s_ref^2/M_ref); error <= 2 noise is not resolved (`resolved`)
  error_peak   = |max_t mean_M (24) - max_t mean_ref (24)| / max_t mean_ref (24)
  error_top/bottom = max over three frames (0.5, 1, 2 s) |ensemble-mean ||s'|| map - reference| / peak
  error_force  = max over frames |mean sum F_z - reference| / weight of the stream
  error_spread = max over frames |mean load centroid radius - reference| / stream radius (0.5 m)
  error_early  = max_i |x_i - x_i,ref| / R at t = 0.2 s of realization 0 (the stream's first impacts,
                 before the trajectories decorrelate): the deterministic integration error
  wall_s       = wall time per realization (one thread).
Costs (issue 23): the DEM's as force evaluations x realizations relative to the default's (the
same cost per evaluation for every setting here: a count, not a clock); the stress path's as the
wall time over the default's measured in the same minute (default runs interleaved). Wall times
are kept for reference. Fronts: DEM at the full M over (cost, error); DEM across M (group
`dem_m`: each setting's first M' = 1, 2, 4, .. realizations) over (M' x cost, max(error, noise));
the stress path one front per quantity: maps (values at the nodes, bottom map between them),
peaks, (24). A default off a front is reported with what beats it; bands: see the end of main().
Stress path (group `stress`): the contact loads of one default run re-evaluated by `depostress
stress --from` with each plane method, near-field correction radius, map resolution, volume-metric
resolution and the patch kernel: deterministic, no statistics needed. Per row, relative to peaks:
  error_values_* = ||s'|| at the nodes shared with the 121^2 maps against direct sums there
  error_peak_*   = each frame's reported peak (nodes and the points below the 64 largest loads)
                   against the 481^2 map's (error_map_max_*: the nodes' maximum alone, what the
                   map image shows)
  error_interp_*  = the map as a field: bilinear between its nodes against the 481^2 map (at 1/4, 1/2, end)
  error_metric_grid = (24) against an 80 x 80 x 36 volume grid (the default is 20 x 20 x 9)
  error_path     = the plane path's own error (values and (24) against direct sums)
  error  = max(values, peaks, bottom-map interpolation, (24) grid); the top map (5 cm below
  point loads) is an image of features ~5 cm wide: its interpolation error is reported
  (error_interp_top) but kept out of `error`, as the README says. wall_s: all 101 frames.
  The patch kernel is another model, not a discretisation: reported, kept off the front.
summary.csv: group,config,wall_s,error,on_front + the parts; `default` is the shipped
configuration (on_front: on both groups' fronts). front_dem.png, front_stress.png.
"""
import argparse
import math
import os
import shutil
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "common"))
import h5py  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import study  # noqa: E402

DEM_CONFIGS = [
    ("default", []),
    ("tol_5e-3", ["integrator.tol=5e-3"]),
    ("tol_5e-5", ["integrator.tol=5e-5"]),
    ("tol_5e-6", ["integrator.tol=5e-6"]),
    ("dt_lim_5e-4", ["integrator.dt_lim=5e-4", "integrator.dt0=5e-4"]),
    ("dt_lim_1.25e-4", ["integrator.dt_lim=1.25e-4", "integrator.dt0=1.25e-4"]),
    ("dt_lim_6.25e-5", ["integrator.dt_lim=6.25e-5", "integrator.dt0=6.25e-5"]),
    ("kd_5", ["integrator.kd=5"]),
    ("kd_20", ["integrator.kd=20"]),
    ("phi_1", ["integrator.phi=1.0"]),
]
DEM_REFERENCE = ["integrator.tol=1e-7", "integrator.dt_lim=3.125e-5", "integrator.dt0=3.125e-5"]
QUICK_DEM = {"default", "tol_5e-3", "dt_lim_5e-4"}

PLANES = ["output.planes[0]", "output.planes[1]"]


def grid(n):
    return [f"{p}.{k}={n}" for p in PLANES for k in ("nx", "ny")]


def volume(nx, nz):
    return [f"output.volume.nx={nx}", f"output.volume.ny={nx}", f"output.volume.nz={nz}"]


STRESS_CONFIGS = [  # name, --from arguments, what its error is measured against
    ("default", [], "direct"),
    ("direct", ["--method", "direct"], "direct"),
    ("fft_rc_0", ["--method", "fft", "--set", "output.fft_correction_radius=0"], "direct"),
    ("fft_rc_3", ["--method", "fft", "--set", "output.fft_correction_radius=3"], "direct"),
    ("fft_rc_10", ["--method", "fft", "--set", "output.fft_correction_radius=10"], "direct"),
    ("maps_61", sum((["--set", s] for s in grid(61)), []), "fine"),
    ("maps_241", sum((["--set", s] for s in grid(241)), []), "fine"),
    ("volume_10x10x5", sum((["--set", s] for s in volume(10, 5)), []), "volume"),
    ("volume_40x40x18", sum((["--set", s] for s in volume(40, 18)), []), "volume"),
    ("kernel_patch", ["--kernel", "patch"], "direct"),
]
QUICK_STRESS = {"default", "direct", "fft_rc_3", "maps_61"}


def frame_groups(f, k):
    base = f if k == 0 else f["realizations"][f"{k:04d}"]
    return [base["frames"][n] for n in sorted(base["frames"].keys())]


def realization_series(path, m):
    """Per realization: frame times, (24), sum F_z and load centroid radius per frame."""
    out = []
    with h5py.File(path, "r") as f:
        for k in range(m):
            base = f if k == 0 else f["realizations"][f"{k:04d}"]
            ts = base["timeseries"]
            fz, cr = [], []
            for g in frame_groups(f, k):
                F = g["contact_loads"]["force"][:]
                x = g["contact_loads"]["position"][:]
                s = F[:, 2].sum() if len(F) else 0.0
                fz.append(s)
                cr.append((np.hypot(x[:, 0], x[:, 1]) * F[:, 2]).sum() / s if s > 0 else 0.0)
            out.append(dict(t=ts["frame_time"][:], metric=ts["volume_metric"][:], fz=np.array(fz), centroid=np.array(cr)))
        maps = {}
        if m > 1:
            st = f["statistics"]
            times = st["frame_time"][:]
            for tf in (0.5, 1.0, 2.0):
                i = int(np.argmin(np.abs(times - tf)))
                name = f"{i:06d}"
                for s in ("top", "bottom"):
                    maps[(tf, s)] = st["frames"][name][s]["dev_norm_mean"][:]
        else:
            g = frame_groups(f, 0)
            times = out[0]["t"]
            for tf in (0.5, 1.0, 2.0):
                i = int(np.argmin(np.abs(times - tf)))
                for s in ("top", "bottom"):
                    maps[(tf, s)] = g[i]["stress"][s]["dev_norm"][:]
    return out, maps


def dem_errors(cfg, ref, weight, m_sub=None):
    """The errors of the first m_sub realizations of `cfg` (all when None) against the reference."""
    (rc, mc), (rr, mr) = cfg, ref
    # The spread of one realization from all of them (a subset of one has none of its own).
    all_c = np.array([r["metric"] for r in rc])
    sd_c = all_c.std(axis=0, ddof=1) if len(rc) > 1 else 0 * all_c[0]
    if m_sub is not None:
        rc = rc[:m_sub]
    m = len(rc)
    a = np.array([r["metric"] for r in rc]), np.array([r["metric"] for r in rr])
    mean_c, mean_r = a[0].mean(axis=0), a[1].mean(axis=0)
    peak = mean_r.max()
    sd_r = a[1].std(axis=0, ddof=1) if len(rr) > 1 else 0 * mean_r
    scale = mean_r.sum()
    noise = math.sqrt(2.0 / math.pi) * np.sqrt(sd_c**2 / m + sd_r**2 / len(rr)).sum() / scale
    err = np.abs(mean_c - mean_r).sum() / scale
    err_peak = abs(mean_c.max() - peak) / peak
    fz = np.abs(np.mean([r["fz"] for r in rc], axis=0) - np.mean([r["fz"] for r in rr], axis=0)).max() / weight
    spread = np.abs(np.mean([r["centroid"] for r in rc], axis=0) - np.mean([r["centroid"] for r in rr], axis=0)).max() / 0.5
    e_map = {}
    for s in ("top", "bottom"):
        e_map[s] = (max(np.abs(mc[(tf, s)] - mr[(tf, s)]).max() / mr[(tf, s)].max() for tf in (0.5, 1.0, 2.0))
                    if m_sub is None else float("nan"))  # the stored maps are means over all realizations
    return dict(error=err, noise=noise, error_peak=err_peak, error_top=e_map["top"], error_bottom=e_map["bottom"], error_force=fz,
                error_spread=spread)


def iterations_per_realization(path, m):
    """Fixed-point iterations (force evaluations) of the accepted steps, mean over realizations: a
    cost measure that does not move with the machine's load (wall times here vary by ~30 %)."""
    with h5py.File(path, "r") as f:
        return float(np.mean([(f if k == 0 else f["realizations"][f"{k:04d}"])["timeseries"]["iterations"][:].sum()
                              for k in range(m)]))


def stored_maps(path):
    """Per plane: dev_norm per frame (frames x nodes) and the node keys; the (24) series."""
    with h5py.File(path, "r") as f:
        frames = [f["frames"][n] for n in sorted(f["frames"].keys())]
        maps = {s: np.array([g["stress"][s]["dev_norm"][:] for g in frames]) for s in ("top", "bottom")}
        keys = {s: [(round(x * 1e6), round(y * 1e6)) for x, y, _ in f["sets"][s]["points"][:]] for s in ("top", "bottom")}
        metric = f["timeseries"]["volume_metric"][:]
        # The peak the run reports per frame: over the nodes and below the largest loads.
        peaks = {s: f["timeseries"]["peak_dev_norm_" + s][:] for s in ("top", "bottom")}
    maps["peaks"] = peaks
    return maps, keys, metric


def bilinear(values, n, m):
    """A square n x n map (x fastest) on [-L, L]^2 sampled at m x m nodes of the same extent."""
    v = values.reshape(n, n)
    u = np.linspace(0.0, n - 1.0, m)
    i = np.minimum(np.floor(u).astype(int), n - 2)
    t = u - i
    rows = v[i, :] * (1 - t)[:, None] + v[i + 1, :] * t[:, None]  # along y
    return (rows[:, i] * (1 - t)[None, :] + rows[:, i + 1] * t[None, :]).ravel()


def common(keys_a, keys_b):
    """Column indices of the nodes two grids share (61^2 and 241^2 share every other node with 121^2)."""
    where = {k: i for i, k in enumerate(keys_b)}
    pairs = [(i, where[k]) for i, k in enumerate(keys_a) if k in where]
    return np.array([p[0] for p in pairs]), np.array([p[1] for p in pairs])


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--quick", action="store_true", help="the subset make test runs")
    ap.add_argument("--realizations", type=int, default=8)
    ap.add_argument("--keep", action="store_true", help="keep the runs (results/.../runs) for --reuse")
    ap.add_argument("--reuse", action="store_true", help="analyse the kept runs again instead of running them")
    args = ap.parse_args()
    name = "runtime_vs_error_quick" if args.quick else "runtime_vs_error"
    m = 2 if args.quick else args.realizations
    out = study.results_dir(name)
    work = os.path.join(out, "runs")
    if not args.reuse:
        shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work, exist_ok=True)
    bands = study.Bands(name)
    scene = study.paper_scene()
    one = {"OMP_NUM_THREADS": "1"}
    quick_dur = ["--set", "simulation.duration=0.6"] if args.quick else []

    def run_dem(tag, sets, mm, particles=False):
        stamp = os.path.join(work, tag + ".wall")
        if args.reuse and os.path.exists(stamp):  # re-analysis of the runs kept by --keep
            return os.path.join(work, tag, "run.h5"), float(open(stamp).read()) / mm
        cmd = ["run", scene, "-o", os.path.join(work, tag), "-q", "--set", f"realizations.count={mm}"] + quick_dur
        if not particles:
            cmd += ["--set", "output.particles=false"]
        for s in sets:
            cmd += ["--set", s]
        code, wall, log = study.run(cmd, 7200, env=one)
        if code != 0:
            raise RuntimeError(f"{tag}: exit {code}: {log[-400:]}")
        open(stamp, "w").write(repr(wall))
        return os.path.join(work, tag, "run.h5"), wall / mm

    # ---- DEM ---------------------------------------------------------------------------------
    rows, mrows = [], []
    ref_path, ref_wall = run_dem("dem_reference", DEM_REFERENCE, m)
    ref = realization_series(ref_path, m)
    weight = 2000 * 2000.0 * 4.0 / 3.0 * math.pi * 0.05**3 * 9.81
    for cfg, sets in DEM_CONFIGS:
        if args.quick and cfg not in QUICK_DEM:
            continue
        path, wall = run_dem("dem_" + cfg, sets, m)
        series = realization_series(path, m)
        e = dem_errors(series, ref, weight)
        its = iterations_per_realization(path, m)
        rows.append(dict(group="dem", config=cfg, wall_s=wall, iterations=its, **e, overrides=" ".join(sets)))
        # The same runs as ensembles of their first M' realizations: the trade of M x cost against noise.
        for mm in sorted({2**k for k in range(int(math.log2(m)) + 1)} | {m}):
            em = dem_errors(series, ref, weight, mm)
            mrows.append(dict(group="dem_m", config=f"{cfg}@M{mm}", setting=cfg, m=mm, iterations=its,
                              error=em["error"], noise=em["noise"], error_claim=max(em["error"], em["noise"])))
        print(f"dem    {cfg:18s} {wall:7.2f} s  error {e['error']:.3e}  noise {e['noise']:.3e}  peak {e['error_peak']:.2e}  "
              f"force {e['error_force']:.2e}", flush=True)
    rows.append(dict(group="dem", config="reference", wall_s=ref_wall, error=0.0, noise=0.0, overrides=" ".join(DEM_REFERENCE)))

    # Deterministic: the first 0.2 s of realization 0 with particle frames, against the reference.
    def early(tag, sets):
        cmd = ["run", scene, "-o", os.path.join(work, "early_" + tag), "-q", "--set", "simulation.duration=0.2",
               "--set", "output.frame_interval=0.2", "--set", "output.particles=true", "--no-stress"]
        for x in sets:
            cmd += ["--set", x]
        h5 = os.path.join(work, "early_" + tag, "run.h5")
        if not (args.reuse and os.path.exists(h5)):
            code, _, log = study.run(cmd, 3600, env=one)
            if code != 0:
                raise RuntimeError(f"early {tag}: exit {code}: {log[-400:]}")
        with h5py.File(h5, "r") as f:
            g = f["frames"][sorted(f["frames"].keys())[-1]]["particles"]
            return g["position"][:][np.argsort(g["id"][:])]
    x_ref = early("reference", DEM_REFERENCE)
    for r in rows:
        if r["config"] != "reference":
            sets = dict(DEM_CONFIGS)[r["config"]]
            r["error_early"] = np.abs(early(r["config"], sets) - x_ref).max() / 0.05
            print(f"early  {r['config']:18s} max |x - x_ref| / R at 0.2 s = {r['error_early']:.3e}", flush=True)

    # ---- stress path (one default realization, loads re-evaluated) ---------------------------
    base, _ = run_dem("stress_base", [], 1, particles=False)
    def stress_from(tag, extra):
        o = os.path.join(work, tag + ".h5")
        stamp = o + ".wall"
        if args.reuse and os.path.exists(stamp):
            return o, float(open(stamp).read())
        code, wall, log = study.run(["stress", "--from", base, "-o", o] + extra, 3600, env=one)
        if code != 0:
            raise RuntimeError(f"stress {tag}: exit {code}: {log[-400:]}")
        open(stamp, "w").write(repr(wall))
        return o, wall
    direct_path, _ = stress_from("ref_direct", ["--method", "direct"])
    fine_path, _ = stress_from("ref_fine", ["--method", "fft", "--set", "output.fft_correction_radius=10"] +
                               sum((["--set", s] for s in grid(481)), []))
    vol_path, _ = stress_from("ref_volume", sum((["--set", s] for s in volume(80, 36)), []))
    direct_maps, direct_keys, direct_metric = stored_maps(direct_path)
    fine_maps, _, _ = stored_maps(fine_path)
    _, _, vol_metric = stored_maps(vol_path)
    fine_peak = {s: np.maximum(fine_maps[s].max(axis=1), fine_maps["peaks"][s]) for s in ("top", "bottom")}
    srows = []
    # Cost as a ratio within this run: the default's loads re-evaluated with the default settings
    # before the first configuration and after each, every configuration's wall time divided by
    # the mean of the two default runs beside it (the machine's load drifts over minutes, not
    # within the ~10 s of a pair).
    default_walls = [stress_from("s_default_0", [])[1]]
    for cfg, extra, _ in STRESS_CONFIGS:
        if args.quick and cfg not in QUICK_STRESS:
            continue
        path, wall = stress_from("s_" + cfg, extra)
        default_walls.append(stress_from(f"s_default_{len(default_walls)}", [])[1])
        beside = 0.5 * (default_walls[-1] + default_walls[-2])
        maps, keys, metric = stored_maps(path)
        r = dict(group="stress", config="default" if cfg == "default" else "stress:" + cfg, wall_s=wall,
                 cost_ratio=wall / beside, overrides=" ".join(extra), model_change=cfg == "kernel_patch")
        # Every row, three errors, each relative to its reference's peak:
        #  values: ||s'|| at the nodes it shares with the 121^2 maps, against direct sums there;
        #  peaks: the map's peak per frame against the 481^2 map's (what a coarse map misses);
        #  (24): against the 80 x 80 x 36 volume grid.
        for s in ("top", "bottom"):
            a, b = common(keys[s], direct_keys[s])
            r["error_values_" + s] = (np.abs(maps[s][:, a] - direct_maps[s][:, b]).max(axis=1)).max() / direct_maps[s].max()
            r["error_peak_" + s] = (np.abs(maps["peaks"][s] - fine_peak[s])).max() / fine_peak[s].max()
            r["error_map_max_" + s] = (np.abs(maps[s].max(axis=1) - fine_peak[s])).max() / fine_peak[s].max()
            # The map as a field: bilinear between its nodes against the 481^2 map, at three frames.
            n = int(round(math.sqrt(maps[s].shape[1])))
            r["error_interp_" + s] = max(np.abs(bilinear(maps[s][f], n, 481) - fine_maps[s][f]).max() / fine_peak[s].max()
                                         for f in sorted({maps[s].shape[0] // 4, maps[s].shape[0] // 2, maps[s].shape[0] - 1}))
        r["error_metric"] = np.abs(metric - direct_metric).max() / direct_metric.max()
        r["error_metric_grid"] = np.abs(metric - vol_metric).max() / vol_metric.max()
        r["error_path"] = max(r["error_values_top"], r["error_values_bottom"], r["error_metric"])
        r["error"] = max(r["error_values_top"], r["error_values_bottom"], r["error_peak_top"], r["error_peak_bottom"],
                         r["error_interp_bottom"], r["error_metric_grid"])
        # Per quantity (each has its own front): the maps (values at the nodes, the bottom map
        # between them), the reported peaks, the volume metric (24).
        r["error_maps"] = max(r["error_values_top"], r["error_values_bottom"], r["error_interp_bottom"])
        r["error_peaks"] = max(r["error_peak_top"], r["error_peak_bottom"])
        r["error_volume"] = r["error_metric_grid"]
        srows.append(r)
        print(f"stress {cfg:18s} {wall:7.2f} s ({r['cost_ratio']:.2f} x default)  error {r['error']:.3e}  (interp {r['error_interp_top']:.1e}/"
              f"{r['error_interp_bottom']:.1e}, values {r['error_values_top']:.1e}/"
              f"{r['error_values_bottom']:.1e}, peaks {r['error_peak_top']:.1e}/{r['error_peak_bottom']:.1e}, "
              f"(24) grid {r['error_metric_grid']:.1e})", flush=True)

    # ---- fronts, bands, table, plots -----------------------------------------------------------
    # Costs that do not move with the machine's load: for the DEM the force evaluations (fixed-point
    # iterations) x realizations, relative to the default's M realizations (every configuration
    # here has the same cost per evaluation); for the stress path the wall time over the default's
    # in the same minute (cost_ratio above). Wall times are kept for reference.
    dem_rows = [r for r in rows if r["config"] != "reference"]
    d_dem = next(r for r in dem_rows if r["config"] == "default")
    for r in dem_rows:
        r["cost_ratio"] = r["iterations"] / d_dem["iterations"]
        r["resolved"] = r["error"] > 2.0 * r.get("noise", 0.0)
    for r in mrows:
        r["cost_ratio"] = r["m"] * r["iterations"] / (m * d_dem["iterations"])
    # DEM at a fixed M: (cost, error) per setting; across M: (M x cost, max(error, noise)), the
    # accuracy an ensemble can claim (a measured error below its own noise is luck).
    f_dem = study.pareto([(r["cost_ratio"], r["error"]) for r in dem_rows], wall_tol=0.02)
    for i, r in enumerate(dem_rows):
        r["on_front"] = i in f_dem
    f_m = study.pareto([(r["cost_ratio"], r["error_claim"]) for r in mrows], wall_tol=0.02)
    for i, r in enumerate(mrows):
        r["on_front"] = i in f_m
        r["dominated_by"] = " ".join(q["config"] for q in mrows if study.dominates((q["cost_ratio"], q["error_claim"]),
                                                                                   (r["cost_ratio"], r["error_claim"]), 0.02))
    f_early = study.pareto([(r["cost_ratio"], r["error_early"]) for r in dem_rows], wall_tol=0.02)
    for i, r in enumerate(dem_rows):
        r["on_front_early"] = i in f_early
    # Stress path: one front per quantity.
    quantities = ("maps", "peaks", "volume")
    cand = [r for r in srows if not r["model_change"]]
    for q in quantities:
        f_q = study.pareto([(r["cost_ratio"], r["error_" + q]) for r in cand], wall_tol=0.15)
        for i, r in enumerate(cand):
            r["on_front_" + q] = i in f_q
            r["dominated_by_" + q] = " ".join(o["config"] for o in cand if study.dominates(
                (o["cost_ratio"], o["error_" + q]), (r["cost_ratio"], r["error_" + q]), 0.15))
    for r in srows:
        r["on_front"] = all(r.get("on_front_" + q, False) for q in quantities)
    d_st = next(r for r in srows if r["config"] == "default")
    d_dem["on_front_stress"] = d_st["on_front"]
    d_dem["on_front_dem"] = d_dem["on_front"]
    d_dem["error_stress_path"] = d_st["error"]
    d_dem["wall_stress_s"] = d_st["wall_s"]
    d_st["config"] = "stress:default"  # the one row named `default` is the DEM group's (the whole pipeline)
    table = rows + mrows + srows
    cols = ["group", "config", "wall_s", "cost_ratio", "error", "on_front", "iterations", "m", "noise", "error_claim",
            "dominated_by", "resolved", "error_early", "on_front_early",
            "error_maps", "on_front_maps", "dominated_by_maps", "error_peaks", "on_front_peaks", "dominated_by_peaks",
            "error_volume", "on_front_volume", "dominated_by_volume",
            "error_peak", "error_top", "error_bottom", "error_values_top", "error_values_bottom", "error_peak_top",
            "error_peak_bottom", "error_map_max_top", "error_map_max_bottom", "error_interp_top", "error_interp_bottom",
            "error_path", "error_force", "error_spread", "error_metric", "error_metric_grid", "model_change",
            "on_front_dem", "on_front_stress", "error_stress_path", "wall_stress_s", "overrides"]
    study.write_csv(os.path.join(out, "summary.csv"), table, cols)

    # DEM: M x cost against the claimable error, one curve per setting.
    fig, ax = plt.subplots(figsize=(7.5, 5))
    for cfg in sorted({r["setting"] for r in mrows}):
        pts = sorted([r for r in mrows if r["setting"] == cfg], key=lambda r: r["m"])
        style = dict(color="k", lw=2, marker="*", ms=10) if cfg == "default" else dict(lw=0.8, marker="o", ms=4)
        ax.loglog([r["cost_ratio"] for r in pts], [r["error_claim"] for r in pts], label=cfg, **style)
    fr = sorted([r for r in mrows if r["on_front"]], key=lambda r: r["cost_ratio"])
    ax.loglog([r["cost_ratio"] for r in fr], [r["error_claim"] for r in fr], "r--", lw=1.2, label="Pareto front")
    ax.set_xlabel(f"cost: M x force evaluations per realization / the default's at M = {m}")
    ax.set_ylabel("ensemble-mean (24) error, max(error, noise)")
    ax.set_title(f"DEM: settings x realizations M (points at M = 1, 2, ..., {m})"), ax.legend(fontsize=7, ncol=2)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "front_dem.png"), dpi=110)
    fig, axes = plt.subplots(1, 3, figsize=(13, 4.5))
    for ax, q in zip(axes, quantities):
        for r in srows:
            mk = "*" if r["config"] == "stress:default" else ("s" if r.get("model_change") else "o")
            ax.loglog(r["cost_ratio"], max(r["error_" + q], 1e-9), mk, ms=9,
                      color="tab:red" if r.get("on_front_" + q) else "tab:blue")
            ax.annotate(r["config"].replace("stress:", ""), (r["cost_ratio"], max(r["error_" + q], 1e-9)), fontsize=7,
                        xytext=(4, 3), textcoords="offset points")
        ax.set_xlabel("wall time / the default's (same minute)"), ax.set_ylabel(f"error of the {q}")
        ax.set_title(f"stress path: {q}")
    fig.tight_layout()
    fig.savefig(os.path.join(out, "front_stress.png"), dpi=110)

    # Bands: the stress path's numerical error is far below the DEM's statistical spread, the
    # FFT near-field correction works, the defaults sit on the fronts or are there for a reason.
    path_error = d_st["error_path"]
    bands.check(path_error < 1e-3, f"default plane path (FFT, r_c = 6) against direct sums: {path_error:.2e} < 1e-3 of the peaks")
    for r in srows:
        if r["config"] == "stress:direct":
            bands.check(r["error_path"] < 1e-12, "direct sums = the reference")
        if r["config"] == "stress:fft_rc_10":
            e = max(r["error_values_top"], r["error_metric"])
            bands.check(e < 1e-4, f"FFT with correction radius 10, top map and (24): error {e:.1e} < 1e-4")
        if r["config"] == "stress:fft_rc_0":
            bands.check(r["error_values_top"] > 10 * path_error, "without the near-field correction the FFT error grows > 10x")
    for r in dem_rows:
        # Resolvable differences only: within 3 noise + 5 % of the reference's ensemble mean.
        lim = 3.0 * r["noise"] + 0.05
        bands.check(r["error"] < lim, f"dem {r['config']}: ensemble-mean (24) error {r['error']:.3f} < 3 noise + 0.05 = {lim:.3f}")
    # The noise of an ensemble mean falls as 1 / sqrt(M): what makes M the knob of the DEM's front.
    d1, dm = (next(r for r in mrows if r["setting"] == "default" and r["m"] == k) for k in (1, m))
    ratio = d1["noise"] / dm["noise"]
    bands.check(0.5 * math.sqrt(m) < ratio < 2.0 * math.sqrt(m),
                f"default: noise at M = 1 / at M = {m} = {ratio:.2f}, within a factor 2 of sqrt({m}) = {math.sqrt(m):.2f}")
    # At a fixed M no setting is both cheaper and resolvably more accurate than the default.
    worse = [r for r in dem_rows if r["cost_ratio"] < 0.98 and r["error"] < d_dem["error"] - 2 * d_dem["noise"]]
    bands.check(not worse, "no DEM setting is both cheaper and resolvably more accurate than the default at the same M"
                + (f" ({', '.join(r['config'] for r in worse)})" if worse else ""))
    # Across M: where the default is off the front, every point beating it is a setting whose own
    # bias is within its noise (it wins by affording more realizations): reported, and the
    # default kept as the paper's values (README "Speed against accuracy").
    for r in mrows:
        if r["setting"] == "default" and not r["on_front"]:
            print(f"  note  default at M = {r['m']} is off the M x cost front, beaten by {r['dominated_by']}: "
                  "a cheaper setting with more realizations (its bias is within the ensemble noise)")
    unresolved = all(not r["resolved"] for r in dem_rows if r["config"] in {q.split("@")[0] for q in
                                                                           sum((x["dominated_by"].split() for x in mrows
                                                                                if x["setting"] == "default"), [])})
    bands.check(unresolved, "every setting that beats the default on the M x cost front has an unresolved bias at M = "
                f"{m} (so the trade is realizations, not accuracy)")
    # Stress path, per quantity: the default on each front, or beaten there only by a
    # configuration at least 2x worse on another quantity (a trade, not a better default). The
    # quick subset's 0.6 s runs have too few loads for the FFT planes to pay (direct sums win
    # there): its front verdicts are printed, not banded.
    front_band = bands.check if not args.quick else (lambda ok, what: print(("  (ok)  " if ok else "  (no)  ") + what))
    for q in quantities:
        beaters = [o for o in cand if o["config"] in d_st["dominated_by_" + q].split()]
        trades = [o for o in beaters if any(o["error_" + x] > 2.0 * max(d_st["error_" + x], 1e-12)
                                            for x in quantities if x != q)]
        why = ("on the front" if not beaters else
               "off the front, beaten by " + ", ".join(f"{o['config']} ({o['cost_ratio']:.2f} x, " +
                                                        ", ".join(f"{x} {o['error_' + x]:.1e}" for x in quantities) + ")"
                                                        for o in beaters))
        print(f"  note  stress default, {q}: {why}")
        front_band(len(trades) == len(beaters), f"stress default on the {q} front or beaten only by trades "
                    f"(2x worse elsewhere): {len(beaters) - len(trades)} better configuration(s)")
    better_everywhere = [o for o in cand if o is not d_st and o["cost_ratio"] < 0.85 and all(
        o["error_" + x] <= d_st["error_" + x] * 1.1 for x in quantities)]
    front_band(not better_everywhere, "no stress configuration is cheaper and as accurate on maps, peaks and (24)"
                + (f" ({', '.join(o['config'] for o in better_everywhere)})" if better_everywhere else ""))
    if not (args.keep or args.reuse):
        shutil.rmtree(work, ignore_errors=True)
    bands.finish(out)


if __name__ == "__main__":
    main()
