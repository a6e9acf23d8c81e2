"""depostress.open_run on the stored golden run (tests/golden/small_run.h5): every accessor against
the datasets read by h5py (in its own process), read-only, and every error path."""

import hashlib
import subprocess
import sys

import numpy as np
import pytest

import depostress
from conftest import GOLDEN_RUN, SMALL_SCENE


def h5py_read(workdir, paths):
    """The datasets at `paths` of the golden run, read by h5py in another process."""
    out = workdir / "ref.npz"
    code = ("import sys, h5py, numpy as np\n"
            "f = h5py.File(sys.argv[1], 'r')\n"
            "np.savez(sys.argv[2], **{str(i): f[p][()] for i, p in enumerate(sys.argv[3:])})\n")
    subprocess.run([sys.executable, "-c", code, str(GOLDEN_RUN), str(out), *paths], check=True)
    with np.load(out) as z:
        return [z[str(i)] for i in range(len(paths))]


@pytest.fixture(scope="module")
def run():
    with depostress.open_run(GOLDEN_RUN) as r:
        yield r


def test_frames_and_times(run):
    assert run.frames == list(range(7))  # 0.3 s at 0.05 s
    assert np.allclose(run.times, np.arange(7) * 0.05, atol=1e-12)
    assert not run.times.flags.writeable
    assert run.realizations == 1 and run.statistics() is None
    assert run.load_model["kernel"] == "point" and run.load_model["components"] == "normal"
    assert "[simulation]" in run.scene_text or "duration" in run.scene_text


def test_particles_loads_and_stresses_are_the_stored_values(run, workdir):
    f = 6
    p = run.particles(f)
    assert set(p) == {"id", "position", "velocity", "angular_velocity", "radius", "mass"}
    assert p["position"].shape == (40, 3) and p["id"].dtype == np.int64
    L = run.loads(f)
    m = len(L["particle_id"])
    assert m > 0 and L["position"].shape == (m, 2) and L["force"].shape == (m, 3) and L["contact_radius"].shape == (m,)
    top = run.sets["top"]
    ref = h5py_read(workdir, [f"frames/000006/particles/position", f"frames/000006/contact_loads/force",
                              f"frames/000006/stress/top/tensor", f"frames/000006/stress/top/dev_norm",
                              f"frames/000006/stress/axis/von_mises", "sets/top/points", "timeseries/kinetic_energy",
                              "timeseries/peak_dev_norm_top"])
    assert np.array_equal(p["position"], ref[0])
    assert np.array_equal(L["force"], ref[1])
    assert np.array_equal(top.stress(f), ref[2]) and top.stress(f).shape == (289, 6)
    assert np.array_equal(top.dev_norm(f), ref[3])
    assert np.array_equal(run.sets["axis"].von_mises(f), ref[4])
    assert np.array_equal(top.points, ref[5]) and not top.points.flags.writeable
    ts = run.timeseries()
    assert np.array_equal(ts["kinetic_energy"], ref[6])
    assert np.array_equal(top.peak_dev_norm(), ref[7]) and len(ref[7]) == 7
    # The stored derived fields are the module's own of the stored tensors.
    assert np.array_equal(depostress.dev_norm(top.stress(f)), top.dev_norm(f))
    assert run.load_array(f).shape == (m, 6)


def test_sets_grids_and_validity(run):
    assert list(run.sets) == ["top", "axis"]
    top, axis = run.sets["top"], run.sets["axis"]
    assert (top.kind, top.nx, top.ny) == ("plane", 17, 17) and (axis.kind, len(axis.points)) == ("line", 8)
    g = top.grid(top.points[:, 0])
    assert g.shape == (17, 17) and g[0, 0] == -0.4 and g[0, -1] == 0.4
    with pytest.raises(ValueError, match="is a line, not a plane"):
        axis.grid(axis.points[:, 0])
    assert set(run.validity) == {"top", "axis"}
    assert set(top.validity) == {"point_kernel_error", "halfspace_error"}
    assert 0.0 <= top.validity["halfspace_error"] < 1.0
    assert run.outside_validity(limit=1.0) == []
    assert run.volume_metric(6) > 0.0
    with pytest.raises(LookupError, match="no statistics"):
        top.statistics(6)


def test_the_file_is_not_changed():
    digest = hashlib.sha256(GOLDEN_RUN.read_bytes()).hexdigest()
    with depostress.open_run(GOLDEN_RUN) as r:
        for f in r.frames:
            r.particles(f), r.loads(f), r.sets["top"].stress(f)
    assert hashlib.sha256(GOLDEN_RUN.read_bytes()).hexdigest() == digest


def test_missing_frames_sets_and_realizations(run):
    with pytest.raises(IndexError, match="frame 7: no such frame"):
        run.loads(7)
    with pytest.raises(IndexError, match="frame -1"):
        run.sets["top"].stress(-1)
    with pytest.raises(IndexError, match="realization 1: no such realization"):
        run.timeseries(1)
    with pytest.raises(depostress.RunFileError) as e:
        run._file.stress(2, "nothere")
    assert e.value.file == str(GOLDEN_RUN) and e.value.line == 0 and "nothere" in e.value.key


def test_not_a_run_file(workdir):
    (workdir / "text.h5").write_text("not hdf5")
    for path in (workdir / "missing.h5", workdir / "text.h5"):
        with pytest.raises(depostress.RunFileError) as e:
            depostress.open_run(path)
        assert e.value.file == str(path) and isinstance(e.value, ValueError)
    # An HDF5 file that is not a run (h5py writes it in its own process).
    other = workdir / "other.h5"
    subprocess.run([sys.executable, "-c", "import h5py, sys; h5py.File(sys.argv[1], 'w')['x'] = [1.0]", str(other)],
                   check=True)
    with pytest.raises(depostress.RunFileError, match="other.h5"):
        depostress.open_run(other)


def test_a_run_without_particles(cli, workdir):
    cli("run", SMALL_SCENE, "-o", workdir, "-q", "--set", "output.particles=false", "--set", "simulation.duration=0.05")
    with depostress.open_run(workdir / "run.h5") as r:
        with pytest.raises(depostress.RunFileError, match=r"particles: missing \(the run was made with output.particles"):
            r.particles(0)
        assert len(r.loads(1)["force"]) >= 0


def test_a_closed_run():
    r = depostress.open_run(GOLDEN_RUN)
    r.close()
    with pytest.raises(ValueError, match="the run file is closed"):
        r.loads(0)
    r.close()  # twice is fine


def test_a_truncated_run_file(workdir):
    data = GOLDEN_RUN.read_bytes()
    cut = workdir / "cut.h5"
    cut.write_bytes(data[: len(data) // 2])
    with pytest.raises(depostress.RunFileError) as e:
        depostress.open_run(cut)
    assert e.value.file == str(cut)
