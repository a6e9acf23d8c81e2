"""The exceptions of depostress, raised by its C++ core with the core's own messages.

Bad input is reported by the core as one line per problem, ``error: FILE:LINE: key: what is wrong
(expected ...)``; the exceptions keep the whole text as ``message`` and the fields of the first
problem as ``file``, ``line`` and ``key`` (every problem in ``errors``).
"""

import re
from typing import List, NamedTuple, Optional

_LINE = re.compile(r"^error: (?P<file>.*?):(?P<line>\d+): (?P<key>[^:]*?): (?P<what>.*)$")


class Problem(NamedTuple):
    """One problem of an input: where it is and what is wrong."""

    message: str
    file: Optional[str]
    line: Optional[int]
    key: Optional[str]


def _problems(text: str) -> List[Problem]:
    out = []
    for line in text.splitlines():
        m = _LINE.match(line)
        if m:
            out.append(Problem(line, m["file"], int(m["line"]), m["key"]))
        elif out and line.startswith(" "):  # a continuation of the line before
            p = out[-1]
            out[-1] = p._replace(message=p.message + "\n" + line)
        else:
            out.append(Problem(line, None, None, None))
    return out


class Error(Exception):
    """Base class of the errors depostress raises."""


class InputError(Error, ValueError):
    """Bad input (a scene, a run file, an output folder), with the message the CLI prints.

    Attributes: ``message`` (every line), ``errors`` (one :class:`Problem` per line), and ``file``,
    ``line`` (0 when the problem has no line) and ``key`` of the first problem.
    """

    def __init__(self, message: str):
        super().__init__(message)
        self.message = message
        self.errors = _problems(message)
        first = self.errors[0] if self.errors else Problem(message, None, None, None)
        self.file, self.line, self.key = first.file, first.line, first.key


class SceneError(InputError):
    """A scene that does not validate (or an override that does not apply), as ``depostress validate`` reports it."""


class RunFileError(InputError):
    """A file that is not a readable depostress run file, or a damaged one."""


class NumericalError(Error, ArithmeticError):
    """A numerical failure (non-convergence, a non-finite value), with the core's diagnosis."""
