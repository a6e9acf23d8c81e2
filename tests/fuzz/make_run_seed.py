#!/usr/bin/python3
"""Writes tests/fuzz/corpus/run_reader/tiny_run (an HDF5 file; no .h5 suffix, which .gitignore
keeps out): the smallest run file holding everything core/io/run_reader.cpp reads (the scene,
/load_model, two frames with their time and contact loads, a set with its points and one frame's
stress), laid out as core/io/run_writer.cpp writes it (fixed-length strings, HDF5's default
file format). Run from the repository root: /usr/bin/python3 tests/fuzz/make_run_seed.py"""
import h5py
import numpy as np

scene = """[[sources]]
count = 2
[output]
frame_interval = 0.01
[[output.planes]]
name = "top"
depth = 0.05
nx = 2
ny = 2
"""
with h5py.File("tests/fuzz/corpus/run_reader/tiny_run", "w") as f:
    f.create_dataset("scene", data=np.bytes_(scene))
    m = f.create_group("load_model")
    for k, v in (("kernel", "point"), ("profile", "uniform"), ("components", "all")):
        m.attrs[k] = np.bytes_(v)
    points = np.array([[-1, -1, 0.05], [1, -1, 0.05], [-1, 1, 0.05], [1, 1, 0.05]], dtype="<f8")
    s = f.create_group("sets/top")
    s.attrs["kind"] = np.bytes_("plane")
    s.attrs["nx"] = 2.0
    s.attrs["ny"] = 2.0
    s.create_dataset("points", data=points)
    for frame, n in ((0, 0), (1, 2)):
        g = f.create_group("frames/%06d" % frame)
        g.attrs["time"] = 0.01 * frame
        c = g.create_group("contact_loads")
        c.create_dataset("particle_id", data=np.arange(n, dtype="<i8"))
        c.create_dataset("position", data=np.zeros((n, 2)) + 0.01 * np.arange(n)[:, None], shape=(n, 2))
        c.create_dataset("force", data=np.tile([0.0, 0.1, 5.0], (n, 1)), shape=(n, 3))
        c.create_dataset("contact_radius", data=np.full(n, 0.004), shape=(n,))
        if n:
            g.create_dataset("stress/top/tensor", data=np.ones((4, 6)))
