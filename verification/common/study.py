"""Shared plumbing of the studies (ctest tests `study_<name>`, label `study`).

A study writes $DEPOSTRESS_RESULTS/verification/<name>/ (default: results/ in the source tree):
summary.csv, PNG plots, and checks its bands; a band that fails makes the study fail (exit 1)
after everything is written, so the table shows what went wrong.
Runs with Debian's /usr/bin/python3 (matplotlib, numpy, h5py).
"""
import csv
import os
import subprocess
import sys
import time

import matplotlib

matplotlib.use("Agg")

SOURCE_DIR = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))


def exe():
    """The depostress executable (ctest passes it; else the default build)."""
    return os.environ.get("DEPOSTRESS_EXE", os.path.join(SOURCE_DIR, "build", "core", "depostress"))


def paper_scene():
    return os.path.join(SOURCE_DIR, "paper_figures", "scenes", "zohdi2016.toml")


def results_dir(name):
    root = os.environ.get("DEPOSTRESS_RESULTS", os.path.join(SOURCE_DIR, "results"))
    d = os.path.join(root, "verification", name)
    os.makedirs(d, exist_ok=True)
    return d


def run(args, timeout, env=None):
    """Runs depostress with `args`; returns (exit code, wall seconds, stdout + stderr).
    A run killed by the timeout returns code None: a hang, never an outcome."""
    t0 = time.monotonic()
    e = dict(os.environ)
    if env:
        e.update(env)
    try:
        p = subprocess.run([exe()] + args, capture_output=True, text=True, timeout=timeout, env=e)
        return p.returncode, time.monotonic() - t0, p.stdout + p.stderr
    except subprocess.TimeoutExpired as t:
        out = (t.stdout or b"").decode() if isinstance(t.stdout, bytes) else (t.stdout or "")
        return None, time.monotonic() - t0, out


def write_csv(path, rows, columns):
    with open(path, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=columns, extrasaction="ignore")
        w.writeheader()
        for r in rows:
            w.writerow(r)


class Bands:
    """Collects band checks: each prints one line; `finish` exits 1 if any failed."""

    def __init__(self, name):
        self.name = name
        self.failed = []
        self.count = 0

    def check(self, ok, what):
        self.count += 1
        print(("  ok    " if ok else "  FAIL  ") + what)
        if not ok:
            self.failed.append(what)
        return ok

    def finish(self, out_dir):
        print(f"study_{self.name}: {self.count - len(self.failed)}/{self.count} bands hold; results in {out_dir}")
        if self.failed:
            print(f"study_{self.name}: FAILED bands:\n  " + "\n  ".join(self.failed))
            sys.exit(1)


def dominates(a, b, wall_tol=0.15, error_tol=0.10):
    """(wall, error) a dominates b: at least `wall_tol` cheaper and no less accurate, or at least
    `error_tol` more accurate and no more than `wall_tol` dearer (see pareto)."""
    (wa, ea), (wb, eb) = a, b
    return (wa < (1 - wall_tol) * wb and ea <= eb) or (ea < (1 - error_tol) * eb and wa <= (1 + wall_tol) * wb)


def pareto(points, wall_tol=0.15, error_tol=0.10):
    """Indices of the (wall, error) pairs no other point dominates. Wall times on this 2-core VM
    move by ~15-30 % between identical runs, so a point dominates another only when it is at least
    `wall_tol` faster and no less accurate, or at least `error_tol` more accurate and no more than
    `wall_tol` slower: differences inside the noise do not push a configuration off the front."""
    def dominates(a, b):
        (wa, ea), (wb, eb) = a, b
        return (wa < (1 - wall_tol) * wb and ea <= eb) or (ea < (1 - error_tol) * eb and wa <= (1 + wall_tol) * wb)
    return [i for i, p in enumerate(points) if not any(dominates(q, p) for j, q in enumerate(points) if j != i)]
