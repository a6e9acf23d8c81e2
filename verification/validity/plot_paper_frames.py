"""Plots of study_paper_frames. Usage: DIR MEDIAN_A LARGEST_A.
  numbers.png      the three numbers per set and frame against H / T, both bottoms
  peaks.png        peak |s'| of FEM (with its estimate), same-patch half-space and point loads
  bottom_maps.png  the base of the T block at the peak of (24): FEM, half-space, their ratio
  near_maps.png    the near plane at first impacts (fine mesh): FEM, (ii) at resolved points, (iii)
  axis.png         |s'| on the axis line at the peak of (24), FEM vs patch vs point, each block
The base numbers come from the `base` meshes (cells from H/4), the near plane's from the `near` mesh
(first impacts only); the near plane of the base meshes is unresolved and not drawn."""
import csv
import os
import sys

import h5py
import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

d, a_med, a_max = sys.argv[1], float(sys.argv[2]), float(sys.argv[3])
rows = list(csv.DictReader(open(f"{d}/summary.csv")))
for r in rows:
    for k in ("H", "H_over_T", "fe_error", "finite_depth_max", "finite_depth_median", "near_field_max", "peak_fem",
              "peak_fem_error", "peak_patch", "peak_point"):
        r[k] = float(r[k])
frames = sorted({(int(r["frame"]), r["frame_kind"], float(r["time"])) for r in rows})
bottoms = ["clamped", "rollers"]
style = {"clamped": "-", "rollers": "--"}

fig, axes = plt.subplots(2, len(frames), figsize=(4.6 * len(frames), 7.5), squeeze=False)
for i, s in enumerate(["near", "bottom"]):
    for j, (f, kind, t) in enumerate(frames):
        ax = axes[i][j]
        for b in bottoms:
            pts = sorted([r for r in rows if r["set"] == s and int(r["frame"]) == f and r["bottom"] == b
                          and r["mesh"] == ("near" if s == "near" else "base")], key=lambda r: r["H_over_T"])
            if not pts:
                continue
            h = [r["H_over_T"] for r in pts]
            ax.loglog(h, [max(r["fe_error"], 1e-5) for r in pts], "k" + style[b] + "o", ms=3, label=f"(i) FE estimate, {b}")
            ax.loglog(h, [max(r["finite_depth_max"], 1e-5) for r in pts], "C3" + style[b] + "s", ms=3,
                      label=f"(ii) half-space vs FEM max, {b}")
            ax.loglog(h, [max(r["finite_depth_median"], 1e-5) for r in pts], "C1" + style[b] + "^", ms=3,
                      label=f"(ii) median, {b}")
            ax.loglog(h, [max(r["near_field_max"], 1e-5) for r in pts], "C0" + style[b] + "v", ms=3,
                      label=f"(iii) point vs patch max, {b}")
            ax.loglog(h, [abs(r["peak_patch"] / r["peak_fem"] - 1) for r in pts], "C2" + style[b] + "D", ms=3,
                      label=f"|peak half-space / FEM - 1|, {b}")
        if not ax.lines:
            ax.text(0.5, 0.5, "no near mesh for this frame\n(its contacts do not fit the DoF budget)", ha="center",
                    va="center", transform=ax.transAxes, fontsize=8)
        for lvl in (0.01, 0.05, 0.10):
            ax.axhline(lvl, color="0.6", lw=0.6, ls=":")
        ax.set_title(f"{s} set, frame {f} ({kind}, t = {t:.2f} s)", fontsize=9)
        ax.set_xlabel("H / T (T = substrate.thickness)")
        ax.set_ylabel("relative (to the set's peak / local value)")
        ax.set_yscale("log"), ax.set_ylim(1e-5, 3)
        if i == 0 and j == 0:
            ax.legend(fontsize=6)
fig.tight_layout()
fig.savefig(f"{d}/numbers.png", dpi=110)

fig, axes = plt.subplots(1, 2, figsize=(11, 4))
for i, s in enumerate(["near", "bottom"]):
    ax = axes[i]
    for b in bottoms:
        for c, (f, kind, t) in enumerate(frames):
            pts = sorted([r for r in rows if r["set"] == s and int(r["frame"]) == f and r["bottom"] == b
                          and r["mesh"] == ("near" if s == "near" else "base")], key=lambda r: r["H_over_T"])
            if not pts:
                continue
            h = [r["H_over_T"] * (1 + 0.04 * c) for r in pts]
            ax.errorbar(h, [r["peak_fem"] for r in pts], yerr=[r["peak_fem_error"] for r in pts], fmt="o" + style[b],
                        color=f"C{c}", ms=4, label=f"FEM, {b}, {kind}")
            ax.plot(h, [r["peak_patch"] for r in pts], "x:", color=f"C{c}")
            ax.plot(h, [r["peak_point"] for r in pts], "+", color=f"C{c}", ms=8)
    ax.set_xscale("log"), ax.set_yscale("log")
    ax.set_xlabel("H / T")
    ax.set_ylabel("peak |s'| [Pa]  (x: half-space patches, +: point loads)")
    ax.set_title(f"{s} set")
    if i == 1:
        ax.legend(fontsize=6)
fig.tight_layout()
fig.savefig(f"{d}/peaks.png", dpi=110)


def grid(g, name):
    p = g["points"][()]
    xs, ys = np.unique(p[:, 0]), np.unique(p[:, 1])
    v = g[name][()].ravel()
    out = np.full((len(ys), len(xs)), np.nan)
    out[np.searchsorted(ys, p[:, 1]), np.searchsorted(xs, p[:, 0])] = v
    return xs, ys, out


def maps(fname, set_name, frame_kind, mesh, panels):
    fsel = [f for f in frames if f[1] == frame_kind]
    if not fsel:
        return
    f = fsel[0][0]
    fig, axes = plt.subplots(len(bottoms), len(panels), figsize=(4.2 * len(panels), 3.8 * len(bottoms)), squeeze=False)
    for i, b in enumerate(bottoms):
        path = f"{d}/compare_H{min(r['H'] for r in rows):g}_{b}_{mesh}/compare.h5"
        if not os.path.exists(path):
            continue
        with h5py.File(path, "r") as c:
            g = c[f"frames/{f:06d}/{set_name}"]
            for j, (title, fn, kw) in enumerate(panels):
                xs, ys, v = fn(g)
                pc = axes[i][j].pcolormesh(xs, ys, v, shading="auto", **kw)
                fig.colorbar(pc, ax=axes[i][j])
                axes[i][j].set_title(f"{title}, {b}", fontsize=9)
                axes[i][j].set_aspect("equal")
    fig.suptitle(f"{set_name} set, frame {f} ({frame_kind}), H = T, {mesh} mesh", fontsize=10)
    fig.tight_layout()
    fig.savefig(f"{d}/{fname}", dpi=100)


maps("bottom_maps.png", "bottom", "peak_24", "base", [
    ("FEM |s'| [Pa]", lambda g: grid(g, "fem_dev_norm"), {}),
    ("half-space patches |s'| [Pa]", lambda g: grid(g, "patch_dev_norm"), {}),
    ("half-space / FEM", lambda g: (grid(g, "patch_dev_norm")[0], grid(g, "patch_dev_norm")[1],
                                    grid(g, "patch_dev_norm")[2] / grid(g, "fem_dev_norm")[2]),
     dict(cmap="RdBu_r", vmin=0, vmax=2)),
])
maps("near_maps.png", "near", "first_impacts", "near", [
    ("FEM |s'| [Pa]", lambda g: grid(g, "fem_dev_norm"), {}),
    ("(ii) |FEM - patch| / patch, resolved", lambda g: grid(g, "rel_finite_depth"), dict(vmin=0, vmax=0.1)),
    ("(iii) |point - patch| / patch", lambda g: grid(g, "rel_near_field"), dict(vmin=0, vmax=0.5)),
])

fig, axes = plt.subplots(1, len(bottoms), figsize=(11, 4.2), squeeze=False)
for i, b in enumerate(bottoms):
    ax = axes[0][i]
    for c, h in enumerate(sorted({r["H"] for r in rows})):
        fsel = [f for f in frames if f[1] == "peak_24"]
        if not fsel:
            continue
        path = f"{d}/compare_H{h:g}_{b}_base/compare.h5"
        if not os.path.exists(path):
            continue
        with h5py.File(path, "r") as cf:
            key = f"frames/{fsel[0][0]:06d}/axis"
            if key not in cf:
                continue
            g = cf[key]
            z = g["points"][()][:, 2]
            ax.errorbar(z / h, g["fem_dev_norm"][()].ravel(), yerr=g["fem_error_dev_norm"][()].ravel(), fmt="o", ms=3,
                        color=f"C{c}", label=f"FEM, H = {h:g} m")
            ax.plot(z / h, g["patch_dev_norm"][()].ravel(), "-", color=f"C{c}", lw=1, label="half-space patches")
            ax.plot(z / h, g["point_dev_norm"][()].ravel(), ":", color=f"C{c}", lw=1, label="point loads")
    ax.set_yscale("log")
    ax.set_xlabel("z / H on the axis (0, 0)")
    ax.set_ylabel("|s'| [Pa]")
    ax.set_title(f"axis at the peak of (24), bottom {b}")
    ax.legend(fontsize=6)
fig.tight_layout()
fig.savefig(f"{d}/axis.png", dpi=110)
print("plots written to", d, f"(median contact radius {a_med * 1e3:.2f} mm, largest {a_max * 1e3:.2f} mm)")
