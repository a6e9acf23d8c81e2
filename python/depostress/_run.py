"""Runs: ``depostress.run`` (the pipeline of ``depostress run``) and ``depostress.open_run`` (a run.h5, read-only)."""

import os
from pathlib import Path
from typing import Any, Callable, Dict, List, Optional, Union

import numpy as np

from . import _core
from ._scene import Scene

PathLike = Union[str, "os.PathLike[str]"]


def _read_only(a: np.ndarray) -> np.ndarray:
    a.flags.writeable = False
    return a


class StressSet:
    """One evaluation set of a run (a plane, a line or probe points) and its stored stresses."""

    def __init__(self, run: "Run", info: Dict[str, Any]):
        self._run = run
        self.name: str = info["name"]
        """The set's name in the scene."""
        self.kind: str = info["kind"]
        """``"plane"``, ``"line"`` or ``"probes"``."""
        self.nx: int = info["nx"]
        """Points along x (planes; the point count otherwise)."""
        self.ny: int = info["ny"]
        """Points along y (planes; 1 otherwise)."""
        self.points: np.ndarray = _read_only(info["points"])
        """(n, 3): x, y, depth [m]; planes row by row, x fastest (``grid`` reshapes to (ny, nx))."""
        self.validity: Dict[str, float] = dict(info["validity"])
        """The run's validity estimates for this set (fractions): ``point_kernel_error``,
        ``halfspace_error`` (README "Where the fast model holds"); empty if the run stored none."""

    def stress(self, frame: int) -> np.ndarray:
        """(n, 6) stress tensors [Pa] (xx, yy, zz, xy, yz, zx) at ``frame``."""
        return self._run._file.stress(frame, self.name)

    def dev_norm(self, frame: int) -> np.ndarray:
        """(n,) deviator norm ||s'|| [Pa] at ``frame``, as stored."""
        return self._run._file.set_field(frame, self.name, "dev_norm")

    def von_mises(self, frame: int) -> np.ndarray:
        """(n,) von Mises stress [Pa] at ``frame``, as stored."""
        return self._run._file.set_field(frame, self.name, "von_mises")

    def peak_dev_norm(self, realization: int = 0) -> np.ndarray:
        """The peak of ||s'|| [Pa] per frame (time series ``peak_dev_norm_<set>``)."""
        return self._run.timeseries(realization)["peak_dev_norm_" + self.name]

    def statistics(self, frame: int) -> Dict[str, np.ndarray]:
        """Across-realization statistics of ||s'|| at ``frame``: ``dev_norm_mean``, ``_std``, ``_max`` (runs with M > 1)."""
        if not self._run._file.has_statistics():
            raise LookupError(f"{self._run.path}: no statistics (the run has one realization)")
        return self._run._file.set_statistics(frame, self.name)

    def grid(self, values: np.ndarray) -> np.ndarray:
        """Per-point values of a plane as a (ny, nx) grid (rows along y)."""
        if self.kind != "plane":
            raise ValueError(f"set {self.name!r} is a {self.kind}, not a plane")
        return np.asarray(values).reshape(self.ny, self.nx)

    def __repr__(self) -> str:
        return f"<StressSet {self.name!r} ({self.kind}, {len(self.points)} points)>"


class Run:
    """A run.h5 opened read-only (:func:`open_run`; :func:`run` returns one).

    Frames are those of realization 0. Arrays are numpy arrays of the values HDF5 read (float64,
    int64 for ids). Use as a context manager, or call :meth:`close`, to release the file.
    """

    def __init__(self, path: PathLike, summary: Optional[Dict[str, Any]] = None):
        self._file = _core.RunFile(os.fspath(path))
        self.path: str = os.fspath(path)
        """The run file's path."""
        self.summary: Optional[Dict[str, Any]] = summary
        """What the run reported (peaks, validity, steps, timings) when :func:`run` made it; else None."""
        self.frames: List[int] = list(self._file.frames())
        """Frame numbers (0, 1, ...)."""
        self.times: np.ndarray = _read_only(self._file.frame_times())
        """Frame times [s], one per frame."""
        self.sets: Dict[str, StressSet] = {s["name"]: StressSet(self, s) for s in self._file.sets()}
        """The stress sets by name (empty for runs without stresses)."""

    @property
    def scene_text(self) -> str:
        """The resolved scene stored with the run (TOML)."""
        return self._file.scene_text()

    @property
    def load_model(self) -> Dict[str, Any]:
        """How the stored maps were computed: kernel, profile, components, substrate, thickness, base."""
        return self._file.load_model()

    @property
    def realizations(self) -> int:
        """The number of realizations stored."""
        return self._file.realizations()

    def particles(self, frame: int, realization: int = 0) -> Dict[str, np.ndarray]:
        """The particles at ``frame``: ``id``, ``position`` (N, 3), ``velocity``, ``angular_velocity``, ``radius``, ``mass``."""
        return self._file.particles(frame, realization)

    def loads(self, frame: int) -> Dict[str, np.ndarray]:
        """The contact loads at ``frame``: ``particle_id``, ``position`` (m, 2), ``force`` (m, 3, ON the substrate, fz > 0
        presses), ``contact_radius`` (m,)."""
        return self._file.loads(frame)

    def load_array(self, frame: int) -> np.ndarray:
        """The contact loads at ``frame`` as the (m, 6) array :func:`depostress.stress` takes (x, y, fx, fy, fz, a)."""
        d = self.loads(frame)
        return np.column_stack([d["position"], d["force"], d["contact_radius"]]).reshape(-1, 6)

    def volume_metric(self, frame: int) -> Optional[float]:
        """The volume metric (24) [Pa] at ``frame``; None if the run did not compute it."""
        return self._file.volume_metric(frame)

    def timeseries(self, realization: int = 0) -> Dict[str, np.ndarray]:
        """The time series: per step ``time``, ``dt``, ``iterations``, ``kinetic_energy``, ``substrate_force`` (k, 3), ...;
        per frame ``frame_time``, ``volume_metric``, ``frame_n_loads``, ``peak_dev_norm_<set>``."""
        return self._file.timeseries(realization)

    def statistics(self) -> Optional[Dict[str, np.ndarray]]:
        """Across-realization statistics (M > 1): ``frame_time``, ``volume_metric_{mean,std,max,ci95_low,ci95_high}``;
        None for a single realization. Per set and frame: :meth:`StressSet.statistics`."""
        return self._file.statistics() if self._file.has_statistics() else None

    @property
    def validity(self) -> Dict[str, Dict[str, float]]:
        """The validity estimates by set (see :attr:`StressSet.validity`)."""
        return {name: s.validity for name, s in self.sets.items() if s.validity}

    def outside_validity(self, limit: float = 0.05) -> List[str]:
        """The sets whose estimated error (point kernel or half-space) exceeds ``limit`` (the CLI flags 5 %)."""
        return [n for n, v in self.validity.items() if max(v.values()) > limit]

    def close(self) -> None:
        """Releases the file; the arrays already read stay valid."""
        self._file.close()

    def __enter__(self) -> "Run":
        return self

    def __exit__(self, *exc: Any) -> None:
        self.close()

    def __repr__(self) -> str:
        return f"<depostress.Run {self.path!r}: {len(self.frames)} frames, sets {list(self.sets)}>"


def open_run(path: PathLike) -> Run:
    """Opens a run.h5 read-only (the layout of README "Output: run.h5").

    Raises :class:`depostress.RunFileError` for a file that is not a readable depostress run file,
    naming the file and the object that is wrong.
    """
    return Run(path)


def run(scene: Scene, output: Optional[PathLike] = None, threads: Optional[int] = None, overwrite: bool = False,
        progress: Optional[Callable[[Dict[str, float]], Any]] = None, stress: bool = True) -> Run:
    """Runs ``scene`` as ``depostress run`` does and returns the opened run.

    The same pipeline (DEM, contact loads, stresses at every frame, statistics, validity
    estimates) writes ``output/run.h5`` and ``run.xdmf``; the run.h5 is bit-identical to the CLI's
    for the same scene path and overrides (the root attribute ``scene_file`` records the path as
    given, ``/scene`` the resolved scene).

    Parameters
    ----------
    scene : Scene
        From :func:`load_scene`.
    output : path, optional
        The output folder (default ``results/<scene name>``, as the CLI). One that already holds
        results is refused unless ``overwrite``.
    threads : int, optional
        OpenMP threads (the CLI's ``--threads``); default all cores.
    overwrite : bool
        Replace the results of an earlier run in ``output``.
    progress : callable, optional
        Called about every 0.25 s with a dict ``{"elapsed": wall seconds}``. If it raises, the run
        stops as on Ctrl-C and the exception propagates.
    stress : bool
        False skips the stress evaluation (the CLI's ``--no-stress``).

    The GIL is released while the run computes. Ctrl-C stops the run between two steps as the
    CLI's SIGINT does (every completed frame and the time series stay readable in run.h5) and
    raises KeyboardInterrupt. One run at a time per process (others wait).

    Raises
    ------
    depostress.InputError
        An output folder that holds results or cannot be created, sources that cannot be placed.
    depostress.NumericalError
        The run failed numerically (with the core's diagnosis; run.h5 keeps what was computed).
    KeyboardInterrupt
        Ctrl-C.
    """
    if not isinstance(scene, Scene):
        raise TypeError(f"scene: a {type(scene).__name__} (expected a depostress.Scene from load_scene)")
    if output is None:
        output = Path("results") / Path(scene.file).stem
    if threads is not None and (isinstance(threads, bool) or not isinstance(threads, int)):
        raise TypeError(f"threads: a {type(threads).__name__} (expected an int >= 1 or None)")
    if progress is not None and not callable(progress):
        raise TypeError(f"progress: a {type(progress).__name__} (expected a callable or None)")
    summary = _core.run(scene._handle, os.fspath(output), threads, bool(overwrite), bool(stress), progress)
    return Run(summary["h5_path"], summary)
