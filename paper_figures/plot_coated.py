#!/usr/bin/python3
"""The stress at the top coat's base interface of the coated paper scene under three substrate
models, from one run's contact loads: the half-space (the paper's model), the top coat alone as
one layer on a bonded rigid base, and the scene's whole stack (the layered model).
  paper_figures/plot_coated.py RUN.h5 -o OUT_DIR [--exe build/core/depostress] [--frame NAME]
RUN.h5 from: build/core/depostress run paper_figures/scenes/zohdi2016_coated.toml -o DIR
Writes OUT_DIR/coated_interface.png and OUT_DIR/coated_interface.csv (peaks per model); each model's
map is `depostress stress` on the plane's nodes (the substrate model the run itself uses on its
lines and probes), so the figure needs nothing but the run file and the executable."""
import argparse
import csv
import os
import subprocess
import sys
import tempfile

import h5py
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
from matplotlib.colors import LogNorm

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import run_data  # noqa: E402


def substrate_tables(sub):
    """[substrate] tables (TOML text) of the three models, from the run's resolved scene."""
    layers = sub["layers"]
    top = layers[0]
    stack = ['[substrate]', 'model = "layered"', f'base = "{sub["base"]}"']
    if sub["base"] == "halfspace":
        stack += [f'base_youngs = {sub["base_youngs"]!r}', f'base_poisson = {sub["base_poisson"]!r}']
    for k, layer in enumerate(layers):
        stack += ["[[substrate.layers]]", f'thickness = {layer["thickness"]!r}', f'youngs = {layer["youngs"]!r}',
                  f'poisson = {layer["poisson"]!r}']
        if "interface" in layer and not (k + 1 == len(layers) and sub["base"] != "halfspace"):
            stack.append(f'interface = "{layer["interface"]}"')
    return {
        "half-space": f'[substrate]\nmodel = "halfspace"\npoisson = {top["poisson"]!r}\nyoungs = {top["youngs"]!r}\n',
        "top coat on a rigid base": (f'[substrate]\nmodel = "layer"\nthickness = {top["thickness"]!r}\n'
                                     f'poisson = {top["poisson"]!r}\nyoungs = {top["youngs"]!r}\nbase = "bonded"\n'),
        "layered (the scene's stack)": "\n".join(stack) + "\n",
    }


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("run")
    ap.add_argument("-o", "--output", required=True)
    ap.add_argument("--exe", default="build/core/depostress")
    ap.add_argument("--plane", default="coat_base")
    ap.add_argument("--frame", default=None, help="frame name (default: the last)")
    args = ap.parse_args()
    with h5py.File(args.run, "r") as f:
        sc = run_data.scene(f)
        frame = args.frame or run_data.frame_names(f)[-1]
        g = f["frames"][frame]["contact_loads"]
        pos, force, radius = g["position"][:], g["force"][:], g["contact_radius"][:]
        x, y, depth = run_data.plane_grid(f, args.plane)
        run_map = run_data.plane_values(f, frame, args.plane)
        time = float(f["frames"][frame].attrs["time"])
    sub = sc["substrate"]
    if sub.get("model") != "layered":
        sys.exit(f"plot_coated.py: {args.run}: substrate.model is {sub.get('model')!r} (expected \"layered\")")
    components = sc["output"]["load_components"]
    os.makedirs(args.output, exist_ok=True)
    maps = {}
    with tempfile.TemporaryDirectory() as tmp:
        loads, points = os.path.join(tmp, "loads.csv"), os.path.join(tmp, "points.csv")
        with open(loads, "w") as out:
            out.write("x,y,fx,fy,fz,a\n")
            for p, fo, a in zip(pos.reshape(-1, 2), force.reshape(-1, 3), radius.reshape(-1)):
                out.write(f"{p[0]!r},{p[1]!r},{fo[0]!r},{fo[1]!r},{fo[2]!r},{a!r}\n")
        with open(points, "w") as out:
            out.write("x,y,z\n")
            for xi, yi in zip(x.ravel(), y.ravel()):
                out.write(f"{xi!r},{yi!r},{depth!r}\n")
        for name, table in substrate_tables(sub).items():
            sfile, ofile = os.path.join(tmp, "substrate.toml"), os.path.join(tmp, "stress.csv")
            with open(sfile, "w") as out:
                out.write(table)
            subprocess.run([args.exe, "stress", "--loads", loads, "--points", points, "--substrate-file", sfile,
                            "--components", components, "-o", ofile, "--overwrite"], check=True)
            with open(ofile) as res:
                maps[name] = np.array([float(r["dev_norm"]) for r in csv.DictReader(res)]).reshape(x.shape)
    layered = maps["layered (the scene's stack)"]
    # The run's own map and stress on CSV points through the same model: equal to the FFT and
    # correction-grid error of the run's plane (stated in docs/layer_model.md).
    run_gap = float(np.max(np.abs(run_map - layered)) / max(layered.max(), 1e-300))
    vmax = max(m.max() for m in maps.values())
    fig, axes = plt.subplots(1, 4, figsize=(18, 4.2), constrained_layout=True)
    ext = [x.min(), x.max(), y.min(), y.max()]
    for ax, (name, m) in zip(axes[:3], maps.items()):
        # Log colours: the hot spots under single contacts would hide everything else.
        im = ax.imshow(np.maximum(m, 1e-4 * vmax), origin="lower", extent=ext, cmap="viridis",
                       norm=LogNorm(vmin=1e-4 * vmax, vmax=vmax))
        ax.set_title(f"{name}\npeak {m.max():.3g} Pa")
        ax.set_xlabel("x [m]")
        ax.set_ylabel("y [m]")
    fig.colorbar(im, ax=axes[:3], label="||s'|| [Pa]", shrink=0.9)
    j = x.shape[0] // 2
    for name, m in maps.items():
        axes[3].plot(x[j], m[j], label=name)
    axes[3].set_xlabel("x [m] (y = 0)")
    axes[3].set_ylabel("||s'|| [Pa]")
    axes[3].set_yscale("log")
    axes[3].legend(fontsize=8)
    axes[3].set_title(f"profile at depth {depth} m")
    fig.suptitle(f"Coated paper scene, t = {time:.2f} s: ||s'|| at the top coat's base (depth {depth} m, coat side)")
    png = os.path.join(args.output, "coated_interface.png")
    fig.savefig(png, dpi=110)
    with open(os.path.join(args.output, "coated_interface.csv"), "w") as out:
        out.write("model,peak_dev_norm_Pa,mean_dev_norm_Pa\n")
        for name, m in maps.items():
            out.write(f"{name},{m.max()!r},{m.mean()!r}\n")
        out.write(f"run map vs layered CSV (max relative gap),{run_gap!r},\n")
    print(f"plot_coated.py: {png}; peaks " + ", ".join(f"{n}: {m.max():.4g} Pa" for n, m in maps.items()) +
          f"; the run's own map against the layered CSV evaluation: {run_gap:.2e} of the peak")


if __name__ == "__main__":
    main()
