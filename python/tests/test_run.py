"""depostress.run against `depostress run`: run.h5 bit for bit, the summary, the error paths, the
progress callback and the GIL."""

import threading
import time

import numpy as np
import pytest

import depostress
from conftest import SMALL_SCENE, h5_compare


def test_run_h5_is_the_cli_run_h5_bit_for_bit(cli, workdir):
    scene_path = str(SMALL_SCENE)
    cli("run", scene_path, "-o", workdir / "cli", "-q", "--threads", 2)
    run = depostress.run(depostress.load_scene(scene_path), output=workdir / "py", threads=2)
    ok, report = h5_compare(workdir / "cli" / "run.h5", workdir / "py" / "run.h5")
    assert ok, report
    assert (workdir / "cli" / "run.xdmf").read_text() == (workdir / "py" / "run.xdmf").read_text()
    assert isinstance(run, depostress.Run) and run.path == str(workdir / "py" / "run.h5")
    s = run.summary
    assert s["realizations"] == 1 and s["n_particles"] == 40 and s["steps"] > 0
    assert set(s["peak_dev_norm"]) == {"top", "axis"}
    assert s["peak_dev_norm"]["top"] == run.sets["top"].peak_dev_norm().max()
    assert s["peak_dev_norm"]["top"] >= max(run.sets["top"].dev_norm(f).max() for f in run.frames)
    assert [v["name"] for v in s["validity"]] == ["top", "axis", "volume(24)"]  # sets, then (24)
    assert s["validity"][0]["halfspace_error"] == run.sets["top"].validity["halfspace_error"]
    run.close()


def test_overrides_threads_and_realizations_bit_for_bit(cli, workdir):
    sets = {"simulation.duration": 0.15, "realizations.count": 2}
    cli("run", SMALL_SCENE, "-o", workdir / "cli", "-q", "--threads", 1,
        "--set", "simulation.duration=0.15", "--set", "realizations.count=2")
    scene = depostress.load_scene(SMALL_SCENE, sets)
    with depostress.run(scene, output=workdir / "py", threads=1) as run:
        assert run.realizations == 2
        stats = run.statistics()
        assert len(stats["volume_metric_mean"]) == len(run.frames) == 4
        top = run.sets["top"]
        last = run.frames[-1]
        st = top.statistics(last)
        assert set(st) == {"dev_norm_mean", "dev_norm_std", "dev_norm_max"} and st["dev_norm_mean"].shape == (289,)
        assert np.all(st["dev_norm_max"] >= top.dev_norm(last))  # realization 0 is one of the two
        assert len(run.timeseries(1)["frame_time"]) == 4 and run.particles(last, realization=1)["position"].shape == (40, 3)
        with pytest.raises(IndexError, match="realization 2"):
            run.particles(0, realization=2)
    ok, report = h5_compare(workdir / "cli" / "run.h5", workdir / "py" / "run.h5")
    assert ok, report


def test_only_the_scene_path_records_the_invocation(cli, workdir):
    # The same scene named by another path: every object equal but the root's scene_file.
    import os
    rel = os.path.relpath(SMALL_SCENE, os.getcwd())
    cli("run", SMALL_SCENE, "-o", workdir / "cli", "-q", "--no-stress", "--set", "simulation.duration=0.1")
    depostress.run(depostress.load_scene(rel, {"simulation.duration": 0.1}), output=workdir / "py", stress=False)
    ok, report = h5_compare(workdir / "cli" / "run.h5", workdir / "py" / "run.h5")
    assert not ok and report.strip().splitlines() == [
        f"/: attribute scene_file differs ({str(SMALL_SCENE).encode()!r} vs {rel.encode()!r})"]
    ok, report = h5_compare(workdir / "cli" / "run.h5", workdir / "py" / "run.h5", "scene_file")
    assert ok, report


def short_scene(duration=0.05):
    return depostress.load_scene(SMALL_SCENE, {"simulation.duration": duration})


def test_an_output_with_results_needs_overwrite(cli, workdir):
    depostress.run(short_scene(), output=workdir).close()
    with pytest.raises(depostress.InputError) as e:
        depostress.run(short_scene(), output=workdir)
    r = cli("run", SMALL_SCENE, "-o", workdir, "-q", "--set", "simulation.duration=0.05", check=False)
    assert r.returncode == 2 and e.value.message == r.stderr.strip()
    assert not isinstance(e.value, depostress.SceneError)
    depostress.run(short_scene(), output=workdir, overwrite=True).close()


def test_an_output_that_cannot_be_made(workdir):
    (workdir / "file").write_text("x")
    with pytest.raises(depostress.InputError, match="file"):
        depostress.run(short_scene(), output=workdir / "file" / "out")


def test_bad_arguments(workdir):
    with pytest.raises(TypeError, match="scene: a str"):
        depostress.run(str(SMALL_SCENE), output=workdir)
    with pytest.raises(ValueError, match=r"threads: 0 \(expected >= 1"):
        depostress.run(short_scene(), output=workdir, threads=0)
    with pytest.raises(TypeError, match="threads: a str"):
        depostress.run(short_scene(), output=workdir, threads="2")
    with pytest.raises(TypeError, match="progress: a int"):
        depostress.run(short_scene(), output=workdir, progress=3)
    assert not (workdir / "run.h5").exists()


def test_sources_that_cannot_be_placed(cli, workdir):
    scene = depostress.load_scene(SMALL_SCENE, {"sources[0].max_attempts": 10})
    with pytest.raises(depostress.InputError) as e:
        depostress.run(scene, output=workdir / "out")
    r = cli("run", SMALL_SCENE, "-o", workdir / "out", "-q", "--set", "sources[0].max_attempts=10",
            check=False)
    assert r.returncode == 2 and e.value.message == r.stderr.strip()
    assert not (workdir / "out").exists()


def test_a_numerical_failure(cli, workdir):
    sets = {"integrator.max_steps": 20}
    with pytest.raises(depostress.NumericalError) as e:
        depostress.run(depostress.load_scene(SMALL_SCENE, sets), output=workdir / "py")
    assert isinstance(e.value, ArithmeticError)
    r = cli("run", SMALL_SCENE, "-o", workdir / "cli", "-q", "--set", "integrator.max_steps=20", check=False)
    assert r.returncode == 3 and r.stderr.strip() == f"error: numerical failure: {e.value}"
    with depostress.open_run(workdir / "py" / "run.h5") as run:  # what was computed stays readable
        assert run.frames[0] == 0


def test_progress_is_called_and_its_exception_stops_the_run(workdir):
    calls = []

    class Stop(Exception):
        pass

    def progress(info):
        calls.append(info["elapsed"])
        if len(calls) == 2:
            raise Stop("enough")

    with pytest.raises(Stop, match="enough"):
        depostress.run(short_scene(200.0), output=workdir, progress=progress)
    assert len(calls) == 2 and 0.2 <= calls[0] < calls[1]
    with depostress.open_run(workdir / "run.h5") as run:  # closed as on SIGINT: frames and series readable
        assert len(run.frames) >= 1
        assert len(run.timeseries()["frame_time"]) == len(run.frames)
    # The next run starts afresh (the stop request does not linger).
    depostress.run(short_scene(), output=workdir, overwrite=True).close()


def test_the_gil_is_released_during_a_run(workdir):
    window, ticks = [], []

    def go():
        t0 = time.perf_counter()
        depostress.run(short_scene(0.3), output=workdir).close()
        window.extend([t0, time.perf_counter()])

    t = threading.Thread(target=go)
    t.start()
    while t.is_alive():
        ticks.append(time.perf_counter())
        time.sleep(0.002)
    t.join()
    assert len(window) == 2
    inside = [x for x in ticks if window[0] < x < window[1]]
    assert window[1] - window[0] > 0.05 and len(inside) >= 10, (len(inside), window)


def test_a_progress_callback_may_not_read_a_run_file(workdir):
    from conftest import GOLDEN_RUN

    def progress(info):
        depostress.open_run(GOLDEN_RUN)

    with pytest.raises(RuntimeError, match="cannot be read while a run is going"):
        depostress.run(short_scene(200.0), output=workdir, progress=progress)


def test_a_progress_callback_may_not_start_a_run(workdir):
    def progress(info):
        depostress.run(short_scene(), output=workdir / "inner")

    with pytest.raises(RuntimeError, match="called from a run's progress callback"):
        depostress.run(short_scene(200.0), output=workdir / "outer", progress=progress)
    assert not (workdir / "inner").exists()
