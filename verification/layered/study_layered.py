#!/usr/bin/python3
"""study_layered (label study): the paper stream on a coating, at the film's base interface, from the
layered substrate model against the FEM and against the half-space.

  /usr/bin/python3 verification/layered/study_layered.py PATH/TO/depostress-fem
  (DEPOSTRESS_EXE: the depostress executable; ctest passes both)

The paper scene (paper_figures/scenes/zohdi2016.toml: 2000 spheres, normal loads) is run for a short
time (DURATION s simulated) with the patch kernel (uniform discs of the contact radii: the loads as the
FEM carries them) on two coatings of the paper's 0.5 m block, each a 20 mm film over a 0.48 m substrate
(E_s = 20 GPa, nu 0.3) on a bonded rigid base:
  stiff      film E = 200 GPa (ten times the substrate), nu 0.25;
  compliant  film E = 2 GPa (a tenth), nu 0.35.
The stack is one the FEM block represents exactly (layers to a clamped base) but for its finite width,
so the FEM checks the model, not a modelling choice. Sets: `interface`, a 41 x 41 grid of probes at the
film's base (z = 20 mm; a point on an interface reads the layer above, the film) over the stream's
footprint (+-0.5 m), `base` (5 x 5 at the rigid base), the axis, and two `wide` probes that make the FEM
block 4 depths wide. Probes, not planes: the patch kernel on a stack evaluates the layers' correction
point by point (Hankel integrals), which core offers for lines and probes only. `depostress-fem compare`
solves the block under the first frame with substrate contacts (first impacts: three contacts of
12-14 mm radius, resolvable on two cores) and reports, per set, the run's layered model and the
half-space (same patches, the film's nu) against the FEM, with the FEM's own estimate.

Writes $DEPOSTRESS_RESULTS/verification/layered/ (default results/ in the source tree): summary.csv,
interface_<coating>.png (the three maps and their differences), profiles.png (a cut through the
interface maps) and asserts the bands listed in verification/layered/README.md.
"""
import csv
import os
import re
import shutil
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "common"))
import h5py  # noqa: E402
import numpy as np  # noqa: E402
import study  # noqa: E402

DURATION = 0.07      # [s] simulated: frames 0-3, the first impacts at 0.06 s (three contacts)
FILM = 0.02          # [m] film thickness
DEPTH = 0.5          # [m] the paper's block
SUBSTRATE_E = 20e9   # [Pa]
COATINGS = {"stiff": (200e9, 0.25), "compliant": (2e9, 0.35)}
N = 41               # interface plane nodes per side
HALF = 0.5           # [m] interface plane half width (the stream's footprint: centres within 0.45 m)
MAX_DOFS = 450000     # three meshes (about 48 k, 139 k, 390 k DoFs): an observed order, the finest 26 mm cells at the contacts

SUMMARY_COLUMNS = ["coating", "film_youngs", "frame", "time", "n_loads", "set", "n_points", "peak_fem", "peak_fem_error",
                   "fe_error", "peak_model", "peak_halfspace", "model_over_fem", "halfspace_over_fem",
                   "model_vs_fem_peak", "model_vs_fem_mean", "n_model_beyond_estimate", "halfspace_vs_fem_peak",
                   "halfspace_vs_fem_mean", "model_agree_fraction", "halfspace_agree_fraction", "n_dofs", "meshes", "stopped_by", "compare_seconds"]


def probes(name, xs, ys, z):
    pts = ", ".join(f"[{x:.6g}, {y:.6g}, {z:.6g}]" for y in ys for x in xs)  # x fastest, as a plane
    return f'[[output.probes]]\nname = "{name}"\npoints = [{pts}]\n\n'


def coated_scene(text, youngs, poisson):
    """The paper scene with its [substrate] material replaced by the coating's stack, and its two
    planes by probe grids: the patch kernel on a stack evaluates the layers' correction point by
    point (scene_parser.cpp refuses it for planes), which lines and probes take."""
    text = re.sub(r"(?m)^poisson = 0\.3 .*\n", "", text, count=1)
    text = re.sub(r"(?m)^youngs = 70\.0e9 .*\n", "", text, count=1)
    layers = (f'model = "layered"\nbase = "bonded"\n\n[[substrate.layers]]\nthickness = {FILM}\nyoungs = {youngs:.6e}\n'
              f"poisson = {poisson}\n\n[[substrate.layers]]\nthickness = {DEPTH - FILM}\nyoungs = {SUBSTRATE_E:.6e}\n"
              "poisson = 0.3\n\n[damping]")
    assert "\n[damping]" in text
    text = text.replace("[damping]", layers, 1)
    grid = np.linspace(-HALF, HALF, N)
    sets = (probes("interface", grid, grid, FILM) + probes("base", np.linspace(-HALF, HALF, 5), np.linspace(-HALF, HALF, 5), DEPTH)
            # two probes that make the FEM block 2 m = 4 depths wide (the model is laterally infinite)
            + '[[output.probes]]\nname = "wide"\npoints = [[-1.0, -1.0, 0.25], [1.0, 1.0, 0.25]]\n\n')
    i, j = text.index("[[output.planes]]"), text.index("[[output.lines]]")
    return text[:i] + sets + text[j:]


def sets_args():
    return ["--set", "output.lines[0].start=[0.0,0.0,0.005]", "--set", "output.lines[0].n=20"]


def first_impacts(run_h5):
    with h5py.File(run_h5, "r") as f:
        nl = f["timeseries/frame_n_loads"][()]
        t = f["timeseries/frame_time"][()]
        frames = sorted(int(k) for k in f["frames"].keys())
    i = next(i for i, n in enumerate(nl) if n > 0)
    return frames[i], float(t[i]), int(nl[i])


def set_row(g):
    fem = g["fem_dev_norm"][()].ravel()
    err = g["fem_error_dev_norm"][()].ravel()
    model = g["model_dev_norm"][()].ravel()
    hs = g["patch_dev_norm"][()].ravel()
    ip = int(np.argmax(fem))
    peak = float(fem.max())
    return dict(n_points=len(fem), peak_fem=peak, peak_fem_error=float(err[ip]), fe_error=float(err.max() / peak),
                peak_model=float(model.max()), peak_halfspace=float(hs.max()), model_over_fem=float(model.max() / peak),
                halfspace_over_fem=float(hs.max() / peak), model_vs_fem_peak=float(np.abs(model - fem).max() / peak),
                model_vs_fem_mean=float(np.abs(model - fem).mean() / peak),
                n_model_beyond_estimate=int((np.abs(model - fem) > err).sum()),
                halfspace_vs_fem_peak=float(np.abs(hs - fem).max() / peak),
                halfspace_vs_fem_mean=float(np.abs(hs - fem).mean() / peak),
                # where each agrees with the FEM to its estimate plus 2 % of the FEM peak
                model_agree_fraction=float(np.mean(np.abs(model - fem) <= err + 0.02 * peak)),
                halfspace_agree_fraction=float(np.mean(np.abs(hs - fem) <= err + 0.02 * peak)))


def plot_interface(out, coating, g):
    import matplotlib.pyplot as plt
    pts = g["points"][()]
    fem = g["fem_dev_norm"][()].ravel()
    model = g["model_dev_norm"][()].ravel()
    hs = g["patch_dev_norm"][()].ravel()
    err = g["fem_error_dev_norm"][()].ravel()
    if len(fem) != N * N:
        return
    ext = [pts[:, 0].min(), pts[:, 0].max(), pts[:, 1].min(), pts[:, 1].max()]
    grid = lambda v: v.reshape(N, N)  # noqa: E731  x fastest, as the run stores planes
    peak = fem.max()
    fig, ax = plt.subplots(2, 3, figsize=(13, 8))
    for a, (title, v) in zip(ax[0], (("FEM", fem), ("layered model", model), ("half-space (same patches)", hs))):
        im = a.imshow(grid(v), origin="lower", extent=ext, vmin=0, vmax=peak)
        a.set_title(f"|s'| [Pa] at z = {FILM * 1e3:.0f} mm: {title}")
        fig.colorbar(im, ax=a, shrink=0.8)
    for a, (title, v) in zip(ax[1], (("FEM estimate / FEM peak", err / peak),
                                     ("|layered - FEM| / FEM peak", np.abs(model - fem) / peak),
                                     ("|half-space - FEM| / FEM peak", np.abs(hs - fem) / peak))):
        im = a.imshow(grid(v), origin="lower", extent=ext, vmin=0, vmax=max(0.05, float(np.abs(hs - fem).max() / peak)))
        a.set_title(title)
        fig.colorbar(im, ax=a, shrink=0.8)
    for a in ax.ravel():
        a.set_xlabel("x [m]")
        a.set_ylabel("y [m]")
    fig.suptitle(f"{coating} film: paper stream, first impacts, film base interface")
    fig.tight_layout()
    fig.savefig(os.path.join(out, f"interface_{coating}.png"), dpi=90)
    plt.close(fig)


def plot_profiles(out, cuts):
    import matplotlib.pyplot as plt
    fig, axes = plt.subplots(1, len(cuts), figsize=(6 * len(cuts), 4.2), squeeze=False)
    for a, (coating, (x, fem, err, model, hs)) in zip(axes[0], cuts.items()):
        a.fill_between(x, fem - err, fem + err, color="0.8", label="FEM +- estimate")
        a.plot(x, fem, "k-", label="FEM")
        a.plot(x, model, "C0--", label="layered model")
        a.plot(x, hs, "C3:", label="half-space")
        a.set_title(f"{coating} film: |s'| at the film base, row through the FEM peak")
        a.set_xlabel("x [m]")
        a.set_ylabel("|s'| [Pa]")
        a.legend()
    fig.tight_layout()
    fig.savefig(os.path.join(out, "profiles.png"), dpi=90)
    plt.close(fig)


def main():
    fem_exe = sys.argv[1]
    out = study.results_dir("layered")
    bands = study.Bands("layered")
    t_start = time.monotonic()
    paper = open(study.paper_scene()).read()
    rows, cuts = [], {}
    for coating, (youngs, poisson) in COATINGS.items():
        scene = os.path.join(out, f"scene_{coating}.toml")
        with open(scene, "w") as f:
            f.write(coated_scene(paper, youngs, poisson))
        rdir = os.path.join(out, f"run_{coating}")
        shutil.rmtree(rdir, ignore_errors=True)
        code, secs, log = study.run(["run", scene, "-o", rdir, "--quiet", "--set", f"simulation.duration={DURATION}",
                                     "--set", "output.kernel=patch", "--set", "output.particles=false",
                                     "--set", "output.volume.enabled=false"] + sets_args(), 1800)
        if code != 0:
            print(log)
            raise SystemExit(f"study_layered: depostress run ({coating}) failed (exit {code})")
        frame, t, n_loads = first_impacts(os.path.join(rdir, "run.h5"))
        print(f"{coating}: run {secs:.1f} s; first impacts frame {frame} (t = {t:.3f} s, {n_loads} contacts)", flush=True)
        cdir = os.path.join(out, f"compare_{coating}")
        shutil.rmtree(cdir, ignore_errors=True)
        t0 = time.monotonic()
        p = subprocess.run([fem_exe, "compare", os.path.join(rdir, "run.h5"), "--frames", str(frame), "--max-dofs",
                            str(MAX_DOFS), "-o", cdir], capture_output=True, text=True,
                           env=dict(os.environ, OMP_NUM_THREADS="1"), timeout=3600)
        csecs = time.monotonic() - t0
        with open(cdir + ".log", "w") as f:
            f.write(p.stdout + p.stderr)
        if p.returncode != 0:
            print(p.stdout + p.stderr)
            bands.check(False, f"{coating}: depostress-fem compare exit {p.returncode}")
            continue
        print(p.stdout, flush=True)
        summ = {r["set"]: r for r in csv.DictReader(open(os.path.join(cdir, "summary.csv")))}
        with h5py.File(os.path.join(cdir, "compare.h5"), "r") as c:
            for s in ("interface", "axis", "base"):
                key = f"frames/{frame:06d}/{s}"
                if key not in c:
                    continue
                r = dict(coating=coating, film_youngs=youngs, frame=frame, time=t, n_loads=n_loads, set=s,
                         n_dofs=summ[s]["n_dofs"], meshes=summ[s]["meshes"], stopped_by=summ[s]["stopped_by"],
                         compare_seconds=round(csecs, 1), **set_row(c[key]))
                rows.append(r)
            g = c[f"frames/{frame:06d}/interface"]
            plot_interface(out, coating, g)
            fem = g["fem_dev_norm"][()].ravel()
            if len(fem) == N * N:
                j = int(np.argmax(fem)) // N
                sl = slice(j * N, (j + 1) * N)
                cuts[coating] = (g["points"][()][sl, 0], fem[sl], g["fem_error_dev_norm"][()].ravel()[sl],
                                 g["model_dev_norm"][()].ravel()[sl], g["patch_dev_norm"][()].ravel()[sl])
        shutil.rmtree(rdir, ignore_errors=True)  # the DEM re-runs in seconds
    study.write_csv(os.path.join(out, "summary.csv"), rows, SUMMARY_COLUMNS)
    if cuts:
        plot_profiles(out, cuts)
    for r in rows:
        print(f"  {r['coating']:9s} {r['set']:9s}: peak |s'| FEM {r['peak_fem']:.3e} +- {r['peak_fem_error']:.1e} (FE est. "
              f"{r['fe_error']:.3f}), layered {r['peak_model']:.3e} ({r['model_over_fem']:.3f}), half-space "
              f"{r['peak_halfspace']:.3e} ({r['halfspace_over_fem']:.3f}) | worst |layered - FEM| "
              f"{r['model_vs_fem_peak']:.3f}, |half-space - FEM| {r['halfspace_vs_fem_peak']:.3f} of the FEM peak", flush=True)

    # Bands (verification/layered/README.md gives their reasons and the measured values).
    for r in rows:
        if r["set"] != "interface":
            continue
        tag = f"{r['coating']} film, interface"
        # The layered model agrees with the FEM to the FEM's own estimate + 2 % of its peak nearly
        # everywhere on the interface...
        bands.check(r["model_agree_fraction"] >= 0.98,
                    f"{tag}: layered = FEM within estimate + 2 % of the peak at {r['model_agree_fraction']:.3f} >= 0.98 of points")
        # ... and is the closer of the two models: on average 3 times closer than the half-space.
        bands.check(r["model_vs_fem_mean"] <= r["halfspace_vs_fem_mean"] / 3,
                    f"{tag}: mean |layered - FEM| {r['model_vs_fem_mean']:.4f} <= mean |half-space - FEM| / 3 = "
                    f"{r['halfspace_vs_fem_mean'] / 3:.4f} (of the FEM peak)")
        # The half-space misses the film's bending at its base: its peak is off by more than the
        # layered model's, by a factor (both against the FEM).
        bands.check(abs(r["halfspace_over_fem"] - 1) >= 2 * abs(r["model_over_fem"] - 1),
                    f"{tag}: peak half-space / FEM {r['halfspace_over_fem']:.3f} is off 1 by at least twice the layered "
                    f"model's {r['model_over_fem']:.3f}")
    for r in rows:
        if r["set"] != "base":
            continue
        tag = f"{r['coating']} film, rigid base"
        # At the base the FEM resolves the field (cells of H/4 see each load's resultant): there the
        # layered model's peak is the FEM's to the estimate, and the half-space is off by 3 estimates.
        bands.check(abs(r["model_over_fem"] - 1) <= r["fe_error"],
                    f"{tag}: peak layered / FEM {r['model_over_fem']:.4f} within 1 +- FE estimate {r['fe_error']:.4f}")
        bands.check(abs(r["halfspace_over_fem"] - 1) >= 3 * r["fe_error"],
                    f"{tag}: peak half-space / FEM {r['halfspace_over_fem']:.3f} off 1 by >= 3 FE estimates ({r['fe_error']:.4f})")
    total = time.monotonic() - t_start
    print(f"study_layered: {total:.0f} s in all", flush=True)
    with open(os.path.join(out, "time.txt"), "w") as f:
        f.write(f"{total:.0f} s\n")
    bands.finish(out)


if __name__ == "__main__":
    main()
