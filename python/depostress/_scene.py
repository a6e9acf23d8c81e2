"""Scenes: read and validated by the core's parser, overrides as the CLI's ``--set``."""

import json
import math
import numbers
import os
from typing import Any, Dict, Iterable, List, Mapping, Optional, Union

from . import _core

Overrides = Union[Mapping[str, Any], Iterable[str], None]


def _toml_value(key: str, value: Any) -> str:
    """A Python value as the TOML text ``--set key=...`` takes (a str stays a string)."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, numbers.Integral):
        return str(int(value))
    if isinstance(value, numbers.Real):
        v = float(value)
        if math.isnan(v):
            return "nan"
        return repr(v) if math.isfinite(v) else ("inf" if v > 0 else "-inf")
    if isinstance(value, str):
        return json.dumps(value)  # a TOML basic string (same escapes)
    if hasattr(value, "tolist"):  # numpy arrays and scalars
        return _toml_value(key, value.tolist())
    if isinstance(value, (list, tuple)):
        return "[" + ", ".join(_toml_value(key, v) for v in value) + "]"
    raise TypeError(f"overrides[{key!r}]: a {type(value).__name__} (expected a bool, number, string or list of them)")


def _override_strings(overrides: Overrides) -> List[str]:
    if overrides is None:
        return []
    if isinstance(overrides, str):
        raise TypeError("overrides: a str (expected a dict {key: value} or a list of 'section.key=value' strings)")
    if isinstance(overrides, Mapping):
        out = []
        for key, value in overrides.items():
            if not isinstance(key, str):
                raise TypeError(f"overrides: key {key!r} (expected a str such as 'integrator.phi')")
            out.append(f"{key}={_toml_value(key, value)}")
        return out
    out = list(overrides)
    for o in out:
        if not isinstance(o, str):
            raise TypeError(f"overrides: {o!r} (expected 'section.key=value' strings, or a dict)")
    return out


class Scene:
    """A validated scene: what ``depostress run`` would run.

    Made by :func:`load_scene`; immutable (:meth:`with_overrides` makes a changed copy). Pass it to
    :func:`depostress.run`.
    """

    def __init__(self, handle: "_core.Scene"):
        self._handle = handle

    @property
    def file(self) -> str:
        """The scene file's path as given (stored in run.h5 as the root attribute ``scene_file``)."""
        return self._handle.file

    @property
    def text(self) -> str:
        """The scene file's text as read."""
        return self._handle.text

    @property
    def overrides(self) -> List[str]:
        """The overrides applied, as ``section.key=value`` strings (the CLI's ``--set``)."""
        return list(self._handle.overrides)

    @property
    def resolved_toml(self) -> str:
        """Every key with its resolved value, defaults included (what run.h5 stores as ``/scene``)."""
        return self._handle.resolved_toml

    @property
    def duration(self) -> float:
        """``simulation.duration`` [s]."""
        return self._handle.duration

    @property
    def frame_interval(self) -> float:
        """``output.frame_interval`` [s]."""
        return self._handle.frame_interval

    @property
    def realizations(self) -> int:
        """``realizations.count``."""
        return self._handle.realizations

    @property
    def set_names(self) -> List[str]:
        """The evaluation sets (planes, then lines, then probe sets), by name."""
        return list(self._handle.set_names)

    @property
    def substrate(self) -> Dict[str, Any]:
        """The stress model of ``[substrate]`` as :func:`depostress.stress` takes it.

        ``model``, and with ``"halfspace"`` or ``"layer"`` ``poisson``, ``youngs``, ``thickness``,
        ``base``; with ``"layered"`` ``thickness``, ``base``, ``base_youngs`` and ``base_poisson``
        (over a half-space base) and ``layers``, a list of dicts (thickness, youngs, poisson, and
        interface except on a last layer on a rigid base). Fresh copies: editing them leaves the
        scene alone.
        """
        return dict(self._handle.substrate)

    @property
    def kernel(self) -> str:
        """``output.kernel``: ``"point"`` or ``"patch"``."""
        return self._handle.kernel

    def validate(self) -> str:
        """Checks the scene again with the CLI's checks; returns the line ``depostress validate`` prints.

        Raises :class:`depostress.SceneError` with the CLI's messages if it does not validate.
        """
        return self._handle.validate()

    def with_overrides(self, overrides: Overrides) -> "Scene":
        """A copy with more overrides (applied after this scene's own), validated.

        ``overrides``: as for :func:`load_scene`. Raises :class:`depostress.SceneError`.
        """
        return Scene(self._handle.with_overrides(_override_strings(overrides)))

    def __repr__(self) -> str:
        extra = f", overrides={self.overrides!r}" if self.overrides else ""
        return f"depostress.Scene({self.file!r}{extra})"


def load_scene(path: Union[str, "os.PathLike[str]"], overrides: Overrides = None) -> Scene:
    """Reads and validates a scene file (TOML), with the CLI's parser, checks and messages.

    ``overrides``: a dict ``{"integrator.phi": 1.0, "sources[0].count": 500}`` (Python values: a
    str is a TOML string, lists become arrays) or a list of ``"section.key=value"`` strings, the
    CLI's ``--set`` with TOML values. They are applied before validation, as ``--set``.

    Raises :class:`depostress.SceneError` (``message``, ``file``, ``line``, ``key``, ``errors``)
    for a scene that does not validate, an override that does not apply, or a file that cannot be
    read; ``TypeError`` for overrides that are not of the types above.
    """
    return Scene(_core.load_scene(os.fspath(path), _override_strings(overrides)))
