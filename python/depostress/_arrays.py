"""Stresses from numpy arrays: ``depostress.stress`` and the derived fields."""

import os
from typing import Any, Mapping, Optional, Tuple, Union

import numpy as np

from . import _core


def _as_matrix(name: str, value: Any, columns: Tuple[int, ...], expected: str) -> np.ndarray:
    """``value`` as a C-contiguous float64 (rows, columns) array; ValueError naming ``name`` otherwise."""
    try:
        a = np.asarray(value)
    except Exception as e:  # ragged lists and the like
        raise ValueError(f"{name}: cannot be read as an array ({e}) (expected {expected})") from None
    if a.dtype.kind not in "fiu":
        raise ValueError(f"{name}: an array of dtype {a.dtype} (expected real numbers, {expected})")
    if a.ndim != 2 or a.shape[1] not in columns:
        raise ValueError(f"{name}: an array of shape {a.shape} (expected {expected})")
    return np.ascontiguousarray(a, dtype=np.float64)


def stress(loads: Any, points: Any, substrate: Union[Mapping[str, Any], str, "os.PathLike[str]", None] = None,
           kernel: str = "point",
           profile: str = "uniform", components: str = "all", tolerance: float = 1e-9) -> np.ndarray:
    """The stress tensors at ``points`` from the contact loads ``loads``, as ``depostress stress`` computes them.

    The same code path as ``depostress stress --loads L.csv --points P.csv`` (the same checks and
    the same substrate model as the CLI and a run's lines and probes), without the files: a
    direct sum over loads and points (the half-space's closed forms; on a layer or a stack plus
    its correction, from per-depth tables for point loads or by Hankel integrals for patch loads,
    ~1 ms per load and point), not the FFT planes of a run.

    Parameters
    ----------
    loads : array_like, shape (m, 5) or (m, 6)
        One row per load: ``x, y`` [m] of its contact point, ``fx, fy, fz`` [N] the load ON the
        substrate (``fz > 0`` presses), and optionally ``a`` [m] its contact radius (used by
        ``kernel="patch"``, which requires it; loads with ``a = 0`` stay point loads).
    points : array_like, shape (n, 3)
        ``x, y, depth`` [m] in the substrate frame; depth > 0 (0 only with ``kernel="patch"`` and
        ``components="normal"``; over a rigid base at most the substrate's depth). A point on an
        interface reads the layer above it.
    substrate : dict or str or os.PathLike, optional
        The substrate, as a scene's ``[substrate]`` table: a dict of its keys, or the path of a
        TOML file holding such a table (``depostress stress --substrate-file``). Read by the
        scene's own reader, with its defaults and checks: ``model`` ``"halfspace"`` (default),
        ``"layer"`` (one elastic layer of ``thickness`` [m] (default 0.5), ``youngs``, ``poisson``
        on a rigid ``base`` ``"bonded"`` (default) or ``"smooth"``) or ``"layered"``; ``poisson``
        (default 0.3) and ``youngs`` [Pa] of the half-space or the layer; with ``"layered"``,
        ``layers`` a list of dicts (top down) with ``thickness`` [m], ``youngs`` [Pa],
        ``poisson`` and ``interface`` ``"bonded"`` (default) or ``"frictionless"`` (the layer's
        bottom face), over ``base`` ``"halfspace"`` (default: then ``base_youngs`` [Pa] and
        ``base_poisson``), ``"bonded"`` or ``"smooth"`` (rigid). ``Scene.substrate`` is such a
        dict; keys that do not concern stresses (``kw``, ``velocity``, ...) are accepted and ignored.
    kernel : {"point", "patch"}
        Point loads (Boussinesq/Cerruti) or each load spread over its contact disc.
    profile : {"uniform", "hertz"}
        The pressure profile of the patch kernel.
    components : {"all", "normal"}
        Superpose the tangential loads too, or the normal loads only (the paper's section 3.3).
    tolerance : float
        Patch kernel: adaptive quadrature tolerance in units of the mean pressure F/(pi a^2).

    Returns
    -------
    numpy.ndarray, shape (n, 6)
        ``xx, yy, zz, xy, yz, zx`` [Pa] per point, in the substrate frame.

    Raises
    ------
    depostress.SceneError
        A substrate that does not validate (an unknown key, a value out of range, a missing
        ``base_youngs``, ...) or a substrate file that cannot be read, with the scene's message;
        for a dict the file is ``<substrate>`` and the line 0. SceneError is a ValueError.
    ValueError
        Arrays of the wrong shape or dtype (naming the argument and the shape expected), values out
        of range (naming the element, e.g. ``points[3, 2]``, also a depth below a rigid base),
        unknown choices, a substrate entry of a type TOML has no value for, or tangential loads
        that nothing holds horizontally (a frictionless interface or a smooth base: the layers
        above would slide; use ``components="normal"``). float32, integer and non-contiguous
        arrays are accepted (converted to float64).
    depostress.NumericalError
        A non-finite stress was computed.
    """
    L = _as_matrix("loads", loads, (5, 6), "shape (m, 5): x, y, fx, fy, fz, or (m, 6) with the contact radius a")
    P = _as_matrix("points", points, (3,), "shape (n, 3): x, y, depth")
    if substrate is None:
        substrate = {}
    if isinstance(substrate, (str, os.PathLike)):
        substrate = os.fsdecode(os.fspath(substrate))
    elif isinstance(substrate, Mapping):
        substrate = dict(substrate)
    else:
        raise ValueError(f"substrate: a {type(substrate).__name__} (expected a dict of the scene's [substrate] keys "
                         "such as {'model': 'halfspace', 'poisson': 0.3}, or the path of a TOML file with a "
                         "[substrate] table)")
    for name, value in (("kernel", kernel), ("profile", profile), ("components", components)):
        if not isinstance(value, str):
            raise ValueError(f"{name}: a {type(value).__name__} (expected a string)")
    return _core.stress(L, P, substrate, kernel, profile, components, float(tolerance))


def dev_norm(stress: Any) -> np.ndarray:
    """The deviator norm ``||s'|| = sqrt(s':s')`` [Pa] of (n, 6) stress tensors (xx, yy, zz, xy, yz, zx)."""
    return _core.derived(_as_matrix("stress", stress, (6,), "shape (n, 6): xx, yy, zz, xy, yz, zx"))[0]


def von_mises(stress: Any) -> np.ndarray:
    """The von Mises stress [Pa] of (n, 6) stress tensors (xx, yy, zz, xy, yz, zx)."""
    return _core.derived(_as_matrix("stress", stress, (6,), "shape (n, 6): xx, yy, zz, xy, yz, zx"))[1]
