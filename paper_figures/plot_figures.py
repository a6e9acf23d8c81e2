#!/usr/bin/python3
"""Figures 5-8 of Zohdi (2016) from a depostress run.

  /usr/bin/python3 paper_figures/plot_figures.py results/demo/run.h5 -o results/figures

Fig. 5: the initial stream (side and top views). Figs 6-8: the norm of the deviatoric stress
|s'| on the "top" and "bottom" planes at three times, as in the paper (top left, bottom right),
with the particles in contact drawn over the top map. Also the time series of the volume
metric (24) and of the peak |s'| per plane.
"""
import argparse
import os

import h5py
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def frame_names(f):
    return sorted(f["frames"].keys())


def plane_grid(f, name):
    s = f["sets"][name]
    nx, ny = int(s.attrs["nx"]), int(s.attrs["ny"])
    pts = s["points"][:]
    return nx, ny, pts[:, 0].reshape(ny, nx), pts[:, 1].reshape(ny, nx)


def fig5(f, out):
    p = f["frames"][frame_names(f)[0]]["particles"]["position"][:]
    fig, ax = plt.subplots(1, 2, figsize=(9, 5), gridspec_kw={"width_ratios": [1, 1.4]})
    ax[0].scatter(p[:, 0], p[:, 2], s=2)
    ax[0].set_xlabel("x [m]"), ax[0].set_ylabel("z [m]"), ax[0].set_aspect("equal")
    ax[0].set_title("stream, side view")
    ax[1].scatter(p[:, 0], p[:, 1], s=2)
    ax[1].set_xlabel("x [m]"), ax[1].set_ylabel("y [m]"), ax[1].set_aspect("equal")
    ax[1].set_title(f"top view, {len(p)} particles (RSA)")
    fig.suptitle("Fig. 5: the deposition scenario")
    fig.tight_layout()
    fig.savefig(os.path.join(out, "fig5_stream.png"), dpi=120)
    plt.close(fig)


def maps(f, out, number, frame, planes):
    g = f["frames"][frame]
    t = g.attrs["time"]
    fig, axes = plt.subplots(1, len(planes), figsize=(5.5 * len(planes), 5))
    for ax, name in zip(np.atleast_1d(axes), planes):
        nx, ny, x, y = plane_grid(f, name)
        dev = g["stress"][name]["dev_norm"][:].reshape(ny, nx)
        # Log colours: the surface map is dominated by a few impacts (three decades shown).
        top = max(dev.max(), 1e-12)
        im = ax.pcolormesh(x, y, np.maximum(dev, top * 1e-3), shading="auto", cmap="jet",
                           norm=matplotlib.colors.LogNorm(vmin=top * 1e-3, vmax=top))
        fig.colorbar(im, ax=ax, label="|s'| [Pa]")
        depth = f["sets"][name]["points"][0, 2]
        ax.set_title(f"{name}: depth {depth:g} m")
        ax.set_xlabel("x [m]"), ax.set_ylabel("y [m]"), ax.set_aspect("equal")
        if name == planes[0] and "contact_loads" in g:
            c = g["contact_loads"]["position"][:]
            if len(c):
                ax.scatter(c[:, 0], c[:, 1], s=0.5, c="k", alpha=0.3)
    fig.suptitle(f"Fig. {number}: deposition onto a surface, t = {t:.2f} s")
    fig.tight_layout()
    fig.savefig(os.path.join(out, f"fig{number}_t{t:.2f}.png"), dpi=120)
    plt.close(fig)


def series(f, out, planes):
    ts = f["timeseries"]
    fig, ax = plt.subplots(1, 2, figsize=(11, 4))
    ax[0].plot(ts["frame_time"][:], ts["volume_metric"][:])
    ax[0].set_xlabel("t [s]"), ax[0].set_ylabel("<s':s'> (24) [Pa]"), ax[0].set_title("volume metric")
    for name in planes:
        ax[1].semilogy(ts["frame_time"][:], np.maximum(ts["peak_dev_norm_" + name][:], 1e-3), label=name)
    ax[1].set_xlabel("t [s]"), ax[1].set_ylabel("peak |s'| [Pa]"), ax[1].legend()
    fig.tight_layout()
    fig.savefig(os.path.join(out, "timeseries.png"), dpi=120)
    plt.close(fig)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("run", help="run.h5 of the paper scene")
    ap.add_argument("-o", "--output", default="results/figures")
    ap.add_argument("--times", default="0.8,1.2,2.0", help="times of Figs 6, 7, 8 [s]")
    args = ap.parse_args()
    os.makedirs(args.output, exist_ok=True)
    with h5py.File(args.run, "r") as f:
        kind = lambda n: f["sets"][n].attrs["kind"]  # noqa: E731
        planes = [n for n in f["sets"] if (kind(n).decode() if isinstance(kind(n), bytes) else kind(n)) == "plane"]
        planes.sort(key=lambda n: f["sets"][n]["points"][0, 2])  # shallowest ("top") first, as in the paper
        names = frame_names(f)
        times = np.array([f["frames"][n].attrs["time"] for n in names])
        fig5(f, args.output)
        for number, t in zip((6, 7, 8), [float(x) for x in args.times.split(",")]):
            maps(f, args.output, number, names[int(np.argmin(np.abs(times - t)))], planes)
        series(f, args.output, planes)
    print(f"figures written to {args.output}/")


if __name__ == "__main__":
    main()
