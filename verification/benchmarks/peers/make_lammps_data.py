#!/usr/bin/python3
"""Writes the initial stream of a depostress run (frame 0 of run.h5: the same RSA placement) as
a LAMMPS data file for atom_style sphere, so both codes start from identical particles.

  /usr/bin/python3 make_lammps_data.py results/demo/run.h5 stream.data
"""
import sys

import h5py
import numpy as np

run, out = sys.argv[1], sys.argv[2]
with h5py.File(run, "r") as f:
    p = f["frames/000000/particles"]
    x, r, m = p["position"][:], p["radius"][:], p["mass"][:]
density = m / (4.0 / 3.0 * np.pi * r**3)
with open(out, "w") as o:
    o.write(f"depostress stream from {run}\n\n{len(x)} atoms\n1 atom types\n\n")
    # Fixed walls 2 m beyond the stream (at least +-5 m, the paper stream's box): the pile's
    # spread stays inside over the runs benchmarked.
    half = max(5.0, float(np.abs(x[:, :2]).max()) + 2.0)
    o.write(f"{-half} {half} xlo xhi\n{-half} {half} ylo yhi\n-0.5 {max(8.0, float(x[:, 2].max()) + 2.0)} zlo zhi\n\n")
    o.write("Atoms # sphere\n\n")
    for k in range(len(x)):
        o.write(f"{k + 1} 1 {2 * r[k]:.10g} {density[k]:.10g} {x[k, 0]:.10g} {x[k, 1]:.10g} {x[k, 2]:.10g}\n")
print(f"{len(x)} particles written to {out}")
