"""depostress: deposition-induced substrate stresses (Zohdi 2016), DEM + half-space superposition.

The C++ production path of the ``depostress`` command line as a Python module::

    import depostress
    scene = depostress.load_scene("paper_figures/scenes/zohdi2016.toml", {"simulation.duration": 0.5})
    run = depostress.run(scene, output="results/quick")
    print(run.sets["top"].dev_norm(run.frames[-1]).max())

* :func:`load_scene` reads and validates a scene (the CLI's checks; :class:`SceneError`).
* :func:`run` runs it as ``depostress run`` and returns the opened :class:`Run`.
* :func:`open_run` opens a run.h5 read-only: frames, particles, loads, stress sets, series.
* :func:`stress` superposes contact loads at points from numpy arrays (``depostress stress``).
"""

from ._core import __version__
from ._errors import Error, InputError, NumericalError, Problem, RunFileError, SceneError
from ._scene import Scene, load_scene
from ._run import Run, StressSet, open_run, run
from ._arrays import dev_norm, stress, von_mises

__all__ = [
    "__version__",
    "Error",
    "InputError",
    "NumericalError",
    "Problem",
    "Run",
    "RunFileError",
    "Scene",
    "SceneError",
    "StressSet",
    "dev_norm",
    "load_scene",
    "open_run",
    "run",
    "stress",
    "von_mises",
]
