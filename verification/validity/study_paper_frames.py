#!/usr/bin/python3
"""study_paper_frames (label study): the paper scene's own frames against the FEM of the real block.

  /usr/bin/python3 verification/validity/study_paper_frames.py PATH/TO/depostress-fem [--quick]
  (DEPOSTRESS_EXE: the depostress executable; ctest passes both)

The paper scene (paper_figures/scenes/zohdi2016.toml, unchanged: 2000 spheres, 2 s, normal loads,
point kernel) is run once; three of its frames are taken: the first with substrate contacts (first
impacts), the one with the largest volume metric (24), and the last. The scene is re-run (the DEM
does not depend on the substrate's depth, so the loads are the same; checked) with two evaluation
planes: `near`, two median contact radii below the surface over the stream's footprint, and
`bottom`, at the base z = H over the paper's 6 m x 6 m map widened to 3H for deep blocks, plus the
axis line. For H = substrate.thickness T, 4T and 16T, bottom clamped (sides free) and on rollers
(sides on rollers), `depostress-fem compare` runs twice per block: a `base` mesh with all three
frames whose cells near the loads start at H/4 (the base sees each load's resultant), and a `near`
mesh of the first-impacts frame alone with compare's default cells (the bottom plane shrunk to
2 x 2 points so that the DoF budget goes to the near plane; the later frames' hundreds of few-mm
contacts do not fit two cores at that resolution). Per frame and set it reports the three numbers
of README "Where the fast model holds" (fem_reference/compare.h):
  (i)   fe_error     the FEM's Richardson/GCI estimate, worst point, relative to the set's peak;
  (ii)  finite_depth half-space superposition with the same patches vs FEM at resolved points
                     (estimate <= a third of the difference);
  (iii) near_field   point kernel vs patch kernel (the paper's point loads);
and the peak |s'| of FEM (with the estimate there), half-space patches and point loads: their
ratio is the model error a reader of the paper's bottom map sees.

Writes $DEPOSTRESS_RESULTS/verification/paper_frames/ (default results/ in the source tree):
summary.csv, frames.csv (the chosen frames), runs.csv (DoFs, meshes, time per block), PNG plots
(plot_paper_frames.py), and asserts the bands listed in verification/validity/README.md.
--quick: the first-impacts frame only, on the T block, clamped, at a small DoF budget, for trying
the code (about 2 min: more than a `make test` subset may cost, so it is not registered).
"""
import csv
import math
import os
import shutil
import subprocess
import sys
import time
import tomllib

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "common"))
import h5py  # noqa: E402
import numpy as np  # noqa: E402
import study  # noqa: E402

SUMMARY_COLUMNS = ["H", "H_over_T", "bottom", "mesh", "frame", "time", "frame_kind", "n_loads", "H_over_W", "set", "depth_min",
                   "depth_max", "n_points", "n_unresolved", "resolved_fraction", "peak_fem", "peak_fem_error",
                   "peak_patch", "peak_point", "peak_ratio_patch_over_fem", "fe_error", "finite_depth_max",
                   "finite_depth_mean", "finite_depth_median", "near_field_max", "near_field_mean", "agree_fraction",
                   "n_decisive", "patch_side_fraction", "n_dofs",
                   "meshes", "stopped_by"]


def frame_name(f):
    return f"frames/{f:06d}"


def depostress(args, timeout=300):
    code, secs, out = study.run(args, timeout)
    if code != 0:
        print(out)
        raise SystemExit(f"study_paper_frames: depostress {' '.join(args[:2])} failed (exit {code})")
    return secs


def choose_frames(run_h5):
    """(first impacts, peak of (24), end) from the run's per-frame series."""
    with h5py.File(run_h5, "r") as f:
        t = f["timeseries/frame_time"][()]
        vm = f["timeseries/volume_metric"][()]
        nl = f["timeseries/frame_n_loads"][()]
        frames = sorted(int(k) for k in f["frames"].keys())
        radii, width = {}, {}
        for k in frames:
            g = f[frame_name(k)]
            radii[k] = g["contact_loads/contact_radius"][()] if "contact_loads/contact_radius" in g else np.zeros(0)
            xy = g["contact_loads/position"][()] if "contact_loads/position" in g else np.zeros((0, 2))
            # Footprint width W: the diameter of the smallest centred disc holding every contact.
            width[k] = 2 * float(np.sqrt(((xy - xy.mean(axis=0)) ** 2).sum(axis=1)).max()) if len(xy) else 0.0
    first = next(k for k, n in zip(frames, nl) if n > 0)
    peak = frames[int(np.argmax(vm))]
    chosen = [(first, "first_impacts"), (peak, "peak_24"), (frames[-1], "end")]
    info = {k: dict(time=float(t[frames.index(k)]), volume_metric=float(vm[frames.index(k)]),
                    n_loads=int(nl[frames.index(k)]), footprint_W=width[k]) for k, _ in chosen}
    return chosen, info, radii


def set_metrics(g):
    """The three numbers of one (frame, set) group of compare.h5, recomputed from its datasets (the
    same definitions as fem_reference/compare.h) plus medians and the error at the FEM peak."""
    fem = g["fem_dev_norm"][()].ravel()
    err = g["fem_error_dev_norm"][()].ravel()
    patch = g["patch_dev_norm"][()].ravel()
    point = g["point_dev_norm"][()].ravel()
    unres = g["unresolved"][()].ravel() > 0.5
    fd = g["rel_finite_depth"][()].ravel()
    nf = g["rel_near_field"][()].ravel()
    pts = g["points"][()]
    ip = int(np.argmax(fem))
    res = ~unres
    ref = np.maximum(patch, 0.01 * patch.max())
    # Agreement up to the FEM's own error: |FEM - patch| <= 5 % of the patch value + 3 estimates.
    agree = np.abs(fem - patch) <= 0.05 * ref + 3 * err
    # Where point and patch differ by more than 10 % and the FEM's estimate is below a third of
    # that difference, does the FEM side with the patch (the loads as the FEM sees them)?
    decisive = (nf > 0.10) & (err < np.abs(point - patch) / 3)
    sides = np.abs(fem - patch) < np.abs(fem - point)
    return dict(
        agree_fraction=float(agree.mean()), n_decisive=int(decisive.sum()),
        patch_side_fraction=float(sides[decisive].mean()) if decisive.any() else float("nan"),
        n_points=len(fem), n_unresolved=int(unres.sum()), resolved_fraction=float(res.mean()),
        peak_fem=float(fem.max()), peak_fem_error=float(err[ip]), peak_patch=float(patch.max()),
        peak_point=float(point.max()), peak_ratio_patch_over_fem=float(patch.max() / fem.max()),
        fe_error=float(np.max(err) / fem.max()),
        finite_depth_max=float(np.nanmax(fd)) if res.any() else float("nan"),
        finite_depth_mean=float(np.nanmean(fd)) if res.any() else float("nan"),
        finite_depth_median=float(np.nanmedian(fd)) if res.any() else float("nan"),
        near_field_max=float(nf.max()), near_field_mean=float(nf.mean()),
        depth_min=float(pts[:, 2].min()), depth_max=float(pts[:, 2].max()))


def main():
    fem_exe = sys.argv[1]
    quick = "--quick" in sys.argv[2:]
    name = "paper_frames_quick" if quick else "paper_frames"
    out = study.results_dir(name)
    bands = study.Bands(name)
    scene = study.paper_scene()
    t_start = time.monotonic()

    # 1. The paper scene as it is: frames, contact radii, the footprint.
    base = os.path.join(out, "run_paper")
    shutil.rmtree(base, ignore_errors=True)
    secs = depostress(["run", scene, "-o", base, "--quiet", "--set", "output.particles=false"])
    print(f"paper scene: {secs:.1f} s", flush=True)
    chosen, info, radii = choose_frames(os.path.join(base, "run.h5"))
    if quick:
        chosen = chosen[:1]
    frames = [k for k, _ in chosen]
    kinds = dict(chosen)
    all_a = np.concatenate([radii[k] for k in frames])
    a_med, a_max = float(np.median(all_a)), float(all_a.max())
    with h5py.File(os.path.join(base, "run.h5"), "r") as f:
        thickness = float(tomllib.loads(f["scene"][()].decode())["substrate"]["thickness"])
        scene_text = f["scene"][()].decode()
    # The stream's footprint (centres within cylinder_radius of the axis, plus a radius), rounded up
    # to 5 cm: where the pile stands; later frames spread contacts over the whole 6 m map.
    src = tomllib.loads(scene_text)["sources"][0]
    near_half = math.ceil((src["cylinder_radius"] + 2 * src["radius"]) / 0.05) * 0.05
    near_depth = 2.0 * a_med
    study.write_csv(os.path.join(out, "frames.csv"),
                    [dict(frame=k, kind=kinds[k], **info[k]) for k in frames],
                    ["frame", "kind", "time", "volume_metric", "n_loads", "footprint_W"])
    print(f"frames {frames} ({', '.join(kinds[k] for k in frames)}); contact radius median {a_med * 1e3:.2f} mm, "
          f"largest {a_max * 1e3:.2f} mm; near plane {near_depth * 1e3:.1f} mm deep over +-{near_half:.2f} m; "
          f"T = {thickness} m", flush=True)

    # 2. Per block depth H: the same DEM with the study's sets, then compare on both bottoms.
    depths = [thickness] if quick else [thickness, 4 * thickness, 16 * thickness]
    bottoms = ["clamped"] if quick else ["clamped", "rollers"]
    max_dofs = 120000 if quick else 400000   # base meshes
    near_dofs = 120000 if quick else 300000  # near meshes
    nn = 31 if quick else 61
    rows, runs = [], []
    for h in depths:
        half = max(3.0, 1.5 * h)
        near_plane = ["--set", "output.planes[0].name=near", "--set", f"output.planes[0].depth={near_depth}",
                      "--set", f"output.planes[0].x_min={-near_half}", "--set", f"output.planes[0].x_max={near_half}",
                      "--set", f"output.planes[0].y_min={-near_half}", "--set", f"output.planes[0].y_max={near_half}",
                      "--set", f"output.planes[0].nx={nn}", "--set", f"output.planes[0].ny={nn}"]
        axis = ["--set", f"output.lines[0].start=[0.0, 0.0, {near_depth}]", "--set", f"output.lines[0].end=[0.0, 0.0, {h}]",
                "--set", "output.lines[0].n=30"]
        common = ["--set", f"substrate.thickness={h}", "--set", "output.particles=false",
                  "--set", "output.volume.enabled=false"] + near_plane + axis

        def bottom_plane(lo, hi, n):
            return ["--set", f"output.planes[1].depth={h}", "--set", f"output.planes[1].x_min={lo}",
                    "--set", f"output.planes[1].x_max={hi}", "--set", f"output.planes[1].y_min={lo}",
                    "--set", f"output.planes[1].y_max={hi}", "--set", f"output.planes[1].nx={n}",
                    "--set", f"output.planes[1].ny={n}"]
        # base: the bottom plane over the paper's map (3H wide for deep blocks); near: the same but
        # the bottom plane shrunk to 2 x 2 points at the axis, so that the mesh budget goes to the
        # near plane (compare refines at every point of every set).
        rdirs = {}
        for mesh, bp in (("base", bottom_plane(-half, half, nn)), ("near", bottom_plane(-0.05, 0.05, 2))):
            rdir = os.path.join(out, f"run_H{h:g}_{mesh}")
            shutil.rmtree(rdir, ignore_errors=True)
            depostress(["run", scene, "-o", rdir, "--quiet"] + common + bp)
            # The DEM is the same run: its loads must be too.
            with h5py.File(os.path.join(base, "run.h5"), "r") as f0, h5py.File(os.path.join(rdir, "run.h5"), "r") as f1:
                same = all(np.array_equal(f0[frame_name(k)]["contact_loads/force"][()],
                                          f1[frame_name(k)]["contact_loads/force"][()]) for k in frames)
            bands.check(same, f"H = {h:g} m ({mesh} sets): the re-run has the paper run's contact loads (bit-identical)")
            rdirs[mesh] = rdir
        for bottom in bottoms:
            for mesh in ("base", "near"):
                # base: all three frames on one block whose cells near the loads start at H/4 (the
                #   field at the base sees each load's resultant, applied exactly on any mesh);
                # near: the first-impacts frame alone, cells near its loads from 4 median radii
                #   (compare's default), to resolve the near plane. The full later frames (hundreds
                #   of contacts of a few mm) do not fit the DoF budget at that resolution: compare
                #   marks those points unresolved.
                fr = frames if mesh == "base" else frames[:1]
                cdir = os.path.join(out, f"compare_H{h:g}_{bottom}_{mesh}")
                shutil.rmtree(cdir, ignore_errors=True)
                extra = ["--cell-size", str(h / 4)] if mesh == "base" else []
                t0 = time.monotonic()
                budget = max_dofs if mesh == "base" else near_dofs
                p = subprocess.run([fem_exe, "compare", os.path.join(rdirs[mesh], "run.h5"), "--frames"]
                                   + [str(k) for k in fr] + ["--bottom", bottom, "--max-dofs", str(budget), "-o", cdir]
                                   + extra,
                                   capture_output=True, text=True, env=dict(os.environ, OMP_NUM_THREADS="1"), timeout=3600)
                secs = time.monotonic() - t0
                with open(cdir + ".log", "w") as log:
                    log.write(p.stdout + p.stderr)
                if p.returncode != 0:
                    print(p.stdout + p.stderr)
                    bands.check(False, f"H = {h:g} m, {bottom}, {mesh} mesh: depostress-fem compare exit {p.returncode}")
                    continue
                summ = list(csv.DictReader(open(os.path.join(cdir, "summary.csv"))))
                runs.append(dict(H=h, bottom=bottom, mesh=mesh, frames=" ".join(map(str, fr)), n_dofs=summ[0]["n_dofs"],
                                 meshes=summ[0]["meshes"], stopped_by=summ[0]["stopped_by"], seconds=round(secs, 1)))
                print(f"H = {h:g} m {bottom} {mesh} mesh, frames {fr}: {summ[0]['n_dofs']} DoFs, {summ[0]['meshes']} "
                      f"meshes ({summ[0]['stopped_by']}), {secs:.0f} s", flush=True)
                with h5py.File(os.path.join(cdir, "compare.h5"), "r") as c:
                    for k in fr:
                        for s in (("near", "bottom", "axis") if mesh == "base" else ("near",)):
                            key = f"{frame_name(k)}/{s}"
                            if key not in c:
                                continue
                            m = set_metrics(c[key])
                            srow = next(r for r in summ if int(r["frame"]) == k and r["set"] == s)
                            rows.append(dict(H=h, H_over_T=h / thickness, bottom=bottom, mesh=mesh, frame=k,
                                             time=info[k]["time"], frame_kind=kinds[k], n_loads=info[k]["n_loads"],
                                             H_over_W=h / max(info[k]["footprint_W"], 1e-9), set=s,
                                             n_dofs=srow["n_dofs"], meshes=srow["meshes"], stopped_by=srow["stopped_by"],
                                             **m))
    study.write_csv(os.path.join(out, "summary.csv"), rows, SUMMARY_COLUMNS)
    study.write_csv(os.path.join(out, "runs.csv"), runs,
                    ["H", "bottom", "mesh", "frames", "n_dofs", "meshes", "stopped_by", "seconds"])
    for r in rows:
        if r["set"] != "axis":
            print(f"  H/T={r['H_over_T']:4g} {r['bottom']:7s} {r['mesh']:4s} frame {r['frame']:3d} {r['set']:6s}: peak FEM "
                  f"{r['peak_fem']:.3e} +- {r['peak_fem_error']:.1e}, patch {r['peak_patch']:.3e}, point "
                  f"{r['peak_point']:.3e} | (i) {r['fe_error']:.3f} (ii) max {r['finite_depth_max']:.3f} median "
                  f"{r['finite_depth_median']:.3f} [{r['n_unresolved']}/{r['n_points']} unres.] (iii) max "
                  f"{r['near_field_max']:.3f} | agree {r['agree_fraction']:.3f}")

    # 3. Bands (verification/validity/README.md "study_paper_frames" gives their reasons).
    def sel(**kw):
        return [r for r in rows if all(r[k] == v for k, v in kw.items())]

    for r in sel(set="near", mesh="near"):
        tag = f"H/T={r['H_over_T']:g} {r['bottom']} frame {r['frame']} near plane (fine mesh)"
        # (iii) two radii below the loads the point kernel is off by more than 10 % (study_near_field:
        # more than 10 % above z/a = 3.5).
        bands.check(r["near_field_max"] > 0.10, f"{tag}: point-vs-patch error {r['near_field_max']:.3f} > 0.10")
        # (ii) 2a below the surface of a block >= 35a deep the block is a half-space under the same
        # patches: FEM and patch superposition agree within 5 % + 3 FE estimates nearly everywhere...
        bands.check(r["agree_fraction"] >= 0.95,
                    f"{tag}: FEM = half-space patches within 5 % + 3 estimates at {r['agree_fraction']:.3f} >= 0.95 of points")
        # ... and the FEM sides with the patch kernel, not the point loads, where they differ.
        if r["n_decisive"] >= 5:
            bands.check(r["patch_side_fraction"] >= 0.9,
                        f"{tag}: FEM closer to patch than to point at {r['patch_side_fraction']:.2f} >= 0.9 of the "
                        f"{r['n_decisive']} points where they differ by > 10 % (resolved)")
    for r in sel(set="bottom", mesh="base"):
        tag = f"H/T={r['H_over_T']:g} {r['bottom']} frame {r['frame']} ({r['frame_kind']}) bottom"
        # (iii) at the base (z >= 30a) point and patch agree: Johnson's far field, error ~ 1.35 (a/z)^2
        # (study_near_field: 1 % at z/a = 11.6); twice that as the band.
        lim = 2 * 1.35 * (a_max / r["H"]) ** 2
        bands.check(r["near_field_max"] < lim, f"{tag}: point-vs-patch error {r['near_field_max']:.2e} < {lim:.2e}")
        # (i) the half-space error at the base peak is larger than the FE estimate there, and for the
        # deeper blocks (cells of H/4 and H/8 resolve their smooth base field) it is resolved in
        # compare's sense: the estimate is at most a third of it. The T block's 2 meshes (74 k and
        # 383 k DoFs; the next, 1.5 M, exceeds the 2-core budget) do not promise that at every peak.
        diff = abs(r["peak_patch"] - r["peak_fem"])
        bands.check(r["peak_fem_error"] < diff,
                    f"{tag}: FE estimate at the peak {r['peak_fem_error']:.2e} < |patch - FEM| = {diff:.2e}")
        if r["H_over_T"] >= 4:
            bands.check(r["peak_fem_error"] <= diff / 3,
                        f"{tag}: FE estimate at the peak {r['peak_fem_error']:.2e} <= |patch - FEM| / 3 = {diff / 3:.2e}")
        # (ii) the base is never half-space-like where the footprint is small against the depth
        # (study_finite_depth, one patch, every H/a >= 2: |s'| +28 % on a clamped base, -45 % on a
        # smooth one; study_footprint: that factor returns for H/W >= 0.5): the peaks of the frames.
        ratio = r["peak_ratio_patch_over_fem"]
        if r["H_over_W"] >= 0.5:
            if r["bottom"] == "clamped":
                bands.check(1.10 <= ratio <= 1.50, f"{tag} (H/W {r['H_over_W']:.2f}): peak half-space / FEM {ratio:.3f} "
                            "in [1.10, 1.50]")
            else:
                bands.check(0.35 <= ratio <= 0.80, f"{tag} (H/W {r['H_over_W']:.2f}): peak half-space / FEM {ratio:.3f} "
                            "in [0.35, 0.80]")
    total = time.monotonic() - t_start
    print(f"study_{name}: {total:.0f} s in all", flush=True)
    with open(os.path.join(out, "time.txt"), "w") as f:
        f.write(f"{total:.0f} s\n")
    if not quick:
        subprocess.run(["/usr/bin/python3", os.path.join(HERE, "plot_paper_frames.py"), out, str(a_med), str(a_max)])
    for d in os.listdir(out):
        if d.startswith("run_"):
            shutil.rmtree(os.path.join(out, d), ignore_errors=True)  # 10-40 MB each; the DEM re-runs in seconds
    bands.finish(out)


if __name__ == "__main__":
    main()
