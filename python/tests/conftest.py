"""Shared fixtures: the CLI, the source tree, and scratch folders under the build tree that are
removed after each test (nothing is left in the system temp folder)."""

import os
import subprocess
import tempfile
from pathlib import Path

import pytest

SOURCE_DIR = Path(os.environ.get("DEPOSTRESS_SOURCE_DIR", Path(__file__).resolve().parents[2]))
SMALL_SCENE = SOURCE_DIR / "tests" / "golden" / "small.toml"
GOLDEN_RUN = SOURCE_DIR / "tests" / "golden" / "small_run.h5"


@pytest.fixture
def cli():
    """Runs the depostress executable; returns the CompletedProcess (text)."""
    exe = os.environ.get("DEPOSTRESS_EXE")
    if not exe:
        pytest.fail("DEPOSTRESS_EXE is not set (run the tests through ctest)")

    def call(*args, check=True):
        r = subprocess.run([exe, *map(str, args)], capture_output=True, text=True)
        if check and r.returncode != 0:
            raise AssertionError(f"depostress {' '.join(map(str, args))} exited {r.returncode}:\n{r.stderr}")
        return r

    return call


@pytest.fixture
def workdir():
    """A scratch folder, removed after the test."""
    base = os.environ.get("DEPOSTRESS_TEST_TMP")
    if base:
        os.makedirs(base, exist_ok=True)
    with tempfile.TemporaryDirectory(dir=base, prefix="pytest_") as d:
        yield Path(d)


def h5_compare(a, b, *ignored_attributes):
    """Compares two run files in a separate process (tests/h5_compare.py); returns (ok, report)."""
    import sys
    script = Path(__file__).with_name("h5_compare.py")
    args = [a for name in ignored_attributes for a in ("--ignore-attribute", name)]
    r = subprocess.run([sys.executable, str(script), str(a), str(b), *args], capture_output=True, text=True)
    return r.returncode == 0, r.stdout + r.stderr
