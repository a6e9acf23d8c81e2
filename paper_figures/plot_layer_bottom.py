#!/usr/bin/python3
"""Bottom map (depth = substrate.thickness = 0.5 m) of the paper scene's last frame, under the
half-space and the bonded elastic layer (issue 14), side by side: ||s'|| [Pa].
  paper_figures/plot_layer_bottom.py HALFSPACE_RUN.h5 LAYER_RUN.h5 [OUT.png]
(runs: build/core/depostress run paper_figures/scenes/zohdi2016.toml -o DIR
 --set substrate.model=halfspace|layer)"""
import sys

import h5py
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np


def bottom(path):
    with h5py.File(path, "r") as f:
        frame = sorted(f["frames"].keys())[-1]
        s = f["frames"][frame]["stress"]["bottom"]
        p, d = s["points"][:], s["dev_norm"][:]
    n = int(round(np.sqrt(len(d))))
    return p[:, 0].reshape(n, n), p[:, 1].reshape(n, n), d.reshape(n, n)


hs, layer = sys.argv[1], sys.argv[2]
out = sys.argv[3] if len(sys.argv) > 3 else "docs/figures/bottom_halfspace_vs_layer.png"
maps = [("half-space", bottom(hs)), ("layer H = 0.5 m, bonded base", bottom(layer))]
vmax = max(m[2].max() for _, m in maps)
fig, axes = plt.subplots(1, 3, figsize=(13, 4), constrained_layout=True)
for ax, (title, (x, y, d)) in zip(axes, maps):
    im = ax.pcolormesh(x, y, d, shading="auto", vmin=0, vmax=vmax, cmap="viridis")
    ax.set_title(f"{title}: ||s'|| at z = 0.5 m")
    ax.set_aspect("equal")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
fig.colorbar(im, ax=axes[:2], label="||s'|| [Pa]")
x, y, d0 = maps[0][1]
d1 = maps[1][1][2]
im = axes[2].pcolormesh(x, y, d1 - d0, shading="auto", cmap="RdBu_r",
                        vmin=-np.abs(d1 - d0).max(), vmax=np.abs(d1 - d0).max())
axes[2].set_title("layer - half-space [Pa]")
axes[2].set_aspect("equal")
axes[2].set_xlabel("x [m]")
fig.colorbar(im, ax=axes[2])
fig.savefig(out, dpi=110)
print(out, "peak half-space %.4g Pa, layer %.4g Pa" % (d0.max(), d1.max()))
