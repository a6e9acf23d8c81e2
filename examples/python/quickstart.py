#!/usr/bin/env python3
"""Quick start of the Python module: the paper's scene (Zohdi 2016) for its first 0.5 s, the peak
stresses, the validity verdict and the map of ||s'|| on the top plane.

    PYTHONPATH=build/python /usr/bin/python3 examples/python/quickstart.py OUT_DIR

writes OUT_DIR/run.h5 (+ run.xdmf) and OUT_DIR/top_map.png (ctest python_quickstart runs it).
"""

import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

import depostress  # noqa: E402

out = Path(sys.argv[1] if len(sys.argv) > 1 else "results/quickstart")
scene_file = Path(__file__).resolve().parents[2] / "paper_figures" / "scenes" / "zohdi2016.toml"

scene = depostress.load_scene(scene_file, {"simulation.duration": 0.5})
print(scene.validate())
def progress(p):  # on a terminal: one updating line
    print(f"\r  running ... {p['elapsed']:.0f} s", end="", file=sys.stderr, flush=True)


run = depostress.run(scene, output=out, overwrite=True, progress=progress if sys.stderr.isatty() else None)
if sys.stderr.isatty():
    print(file=sys.stderr)

s = run.summary
print(f"{s['n_particles']} particles, {s['steps']} steps, {s['wall_seconds']:.1f} s wall")
for name, peak in s["peak_dev_norm"].items():
    print(f"peak ||s'|| {name:8s}: {peak:.4g} Pa")
print(f"peak volume metric (24): {s['peak_volume_metric']:.4g} Pa")

# How far to trust each map (README "Where the fast model holds"): errors above 5 % are flagged.
for name, v in run.validity.items():
    flag = "  <- outside the 5 % region" if max(v.values()) > 0.05 else ""
    print(f"validity {name:8s}: point kernel {100 * v['point_kernel_error']:.2g} %, "
          f"half-space {100 * v['halfspace_error']:.2g} %{flag}")
outside = run.outside_validity(0.05)
print("verdict: " + ("every set inside the 5 % region" if not outside else "outside the 5 % region: " + ", ".join(outside)))

top = run.sets["top"]
last = run.frames[-1]
x, y = top.grid(top.points[:, 0]), top.grid(top.points[:, 1])
fig, ax = plt.subplots(figsize=(5.5, 4.5))
mesh = ax.pcolormesh(x, y, top.grid(top.dev_norm(last)), shading="auto", cmap="jet")
fig.colorbar(mesh, ax=ax, label="||s'|| [Pa]")
ax.set(xlabel="x [m]", ylabel="y [m]", aspect="equal",
       title=f"top map (depth {top.points[0, 2]} m), t = {run.times[-1]:.2f} s")
png = out / "top_map.png"
fig.savefig(png, dpi=100, bbox_inches="tight")
run.close()

assert all(p > 0 for p in s["peak_dev_norm"].values()), "no stress on a map: nothing landed?"
assert png.stat().st_size > 10000, f"{png} looks empty"
print(f"map: {png}")
