# Opens a run.xdmf with ParaView's XDMF3 reader (pvpython, headless) and checks what a user sees:
# every grid of the sidecar is read at the last time step with the arrays docs/user-guide.md lists: the
# particles (radius, velocity, angular velocity), the contact loads (force vectors pointing down
# onto the surface z = 0, contact radius), and each evaluation set (||s'||, von Mises and the
# 6-component stress tensor, equal to the tensor stored in run.h5).
# Usage: xvfb-run -a pvpython check_xdmf.py RUN.xdmf KIND:POINTS[,KIND:POINTS...]
#   e.g. plane:1089,line:8 (the evaluation sets in the order of the scene).
import sys

import h5py
import numpy as np
from paraview import servermanager
from paraview.simple import Xdmf3ReaderS
from vtk.numpy_interface import dataset_adapter as dsa

path, expected = sys.argv[1], [tuple(e.split(":")) for e in sys.argv[2].split(",")]
reader = Xdmf3ReaderS(FileName=[path])
times = list(reader.TimestepValues)
reader.UpdatePipeline(times[-1])


def leaves(d):
    if d.IsA("vtkCompositeDataSet"):
        n = d.GetNumberOfBlocks() if d.IsA("vtkMultiBlockDataSet") else d.GetNumberOfPieces()
        for i in range(n):
            b = d.GetBlock(i) if d.IsA("vtkMultiBlockDataSet") else d.GetPiece(i)
            if b is not None:
                yield from leaves(b)
    else:
        yield d


grids = list(leaves(servermanager.Fetch(reader)))
failures = []


def need(cond, what):
    if not cond:
        failures.append(what)


def arrays(g):
    pd = g.GetPointData()
    return {pd.GetArrayName(k) for k in range(pd.GetNumberOfArrays())}


particles = [g for g in grids if "angular_velocity" in arrays(g)]
loads = [g for g in grids if "force" in arrays(g)]
sets = [g for g in grids if "dev_norm" in arrays(g)]
print(f"{len(times)} times; grids at t = {times[-1]}: " +
      ", ".join(f"{g.GetClassName()} {g.GetNumberOfPoints()} points {sorted(arrays(g))}" for g in grids))
need(len(particles) == 1 and {"radius", "velocity"} <= arrays(particles[0]), "particles grid with radius, velocity, angular_velocity")
need(len(loads) == 1, "one contact-load grid")
if loads:
    w = dsa.WrapDataObject(loads[0])
    f = np.asarray(w.PointData["force"])
    need("contact_radius" in arrays(loads[0]), "contact loads: contact_radius")
    # Bonds may pull on the substrate (glyphs up), but the deposit as a whole presses on it.
    need(f.ndim == 2 and f.shape[1] == 3 and np.sum(f[:, 2]) < 0.0, "load glyphs point down in sum")
    need(np.allclose(np.asarray(w.Points)[:, 2], 0.0), "loads on the surface z = 0")
need(len(sets) == len(expected), f"{len(sets)} set grids, expected {len(expected)}")
# The last frame's tensors as run.h5 stores them, to compare with what ParaView read.
with h5py.File(path.replace(".xdmf", ".h5"), "r") as h5:
    last = sorted(h5["frames"].keys())[-1]
    if loads:
        fz = h5[f"frames/{last}/contact_loads/force"][()][:, 2]
        need(np.array_equal(np.sort(f[:, 2]), np.sort(-fz)), "glyph z = -Fz of the stored loads (Fz > 0 presses)")
    stored = [h5[f"frames/{last}/stress/{name}/tensor"][()] for name in h5["sets"].keys()]
    names = list(h5["sets"].keys())
order = {n: i for i, n in enumerate(names)}
for (kind, n), g in zip(expected, sets):
    need(g.GetNumberOfPoints() == int(n), f"set of {n} points read with {g.GetNumberOfPoints()}")
    need((kind == "plane") == g.IsA("vtkStructuredGrid"), f"{kind} set as {g.GetClassName()}")
    need("von_mises" in arrays(g) and "stress" in arrays(g), f"{kind} set: von_mises and stress arrays")
    if "stress" in arrays(g):
        t = np.asarray(dsa.WrapDataObject(g).PointData["stress"])
        match = [np.array_equal(t, s) for s in stored]
        need(t.shape == (int(n), 6) and any(match), f"{kind} set: the tensor differs from run.h5")
if failures:
    print("FAILED:\n  " + "\n  ".join(failures))
    sys.exit(1)
print(f"ok: {len(grids)} grids")
