"""Ctrl-C during depostress.run: KeyboardInterrupt within a second, the output closed as the
CLI closes it on SIGINT (every completed frame and the time series up to the last one)."""

import os
import signal
import subprocess
import sys
import time

import depostress
from conftest import SMALL_SCENE

CHILD = r"""
import sys, time
import depostress
scene = depostress.load_scene(sys.argv[1], {"simulation.duration": 500.0})
out = sys.argv[2]
def progress(info):
    if not getattr(progress, "said", False):
        print("running", flush=True)
        progress.said = True
try:
    depostress.run(scene, output=out, progress=progress)
    print("finished", flush=True)
except KeyboardInterrupt as e:
    print("interrupted:", e, flush=True)
"""


def test_ctrl_c_raises_keyboard_interrupt_within_a_second(workdir):
    child = subprocess.Popen([sys.executable, "-c", CHILD, str(SMALL_SCENE), str(workdir / "out")],
                             stdout=subprocess.PIPE, text=True, env=os.environ)
    try:
        assert child.stdout.readline().strip() == "running"
        time.sleep(1.0)  # frames are on disk by now (one per 0.05 s simulated)
        t0 = time.monotonic()
        child.send_signal(signal.SIGINT)
        line = child.stdout.readline().strip()
        answered = time.monotonic() - t0
        assert child.wait(timeout=30) == 0
    finally:
        if child.poll() is None:
            child.kill()
    assert line.startswith("interrupted: interrupted by signal 2 at t = "), line
    assert "are kept" in line
    print(f"KeyboardInterrupt {answered:.3f} s after SIGINT")
    assert answered < 1.0, f"KeyboardInterrupt {answered:.3f} s after SIGINT"
    with depostress.open_run(workdir / "out" / "run.h5") as run:
        assert len(run.frames) >= 2
        series = run.timeseries()
        assert len(series["frame_time"]) == len(run.frames)
        assert series["time"][-1] >= run.times[-1]
        top = run.sets["top"]
        assert top.stress(run.frames[-1]).shape == (289, 6)
    assert (workdir / "out" / "run.xdmf").exists()
