"""The error hierarchy of pathval: one root class, small subclasses.

* :class:`PathvalError` -- root of everything pathval raises on purpose.
* :class:`TaskError` -- a task file (or task dict) is invalid. Its ``str()`` is exactly one
  line, ``"<source>: <field>: <reason>"``, so the command line can print it as is.
* :class:`TaskFileNotFound` -- the task file does not exist.
* :class:`UnsupportedError` -- valid input that the method cannot handle.
* :class:`UnsupportedTaskError` -- both: a well-formed task file asking for something the
  method does not support (anisotropic damping); caught by either clause.
* :class:`CertificationError` -- an internal consistency check of a certified computation
  failed (a bug, never a property of the input).
"""

from __future__ import annotations

__all__ = [
    "PathvalError",
    "TaskError",
    "TaskFileNotFound",
    "UnsupportedError",
    "UnsupportedTaskError",
    "CertificationError",
]


def _one_line(text: object) -> str:
    """``str(text)`` with every run of line breaks / tabs collapsed to one space."""
    return " ".join(str(text).split())


class PathvalError(Exception):
    """Root of every error raised by pathval."""


class TaskError(PathvalError, ValueError):
    """An invalid task: ``source`` (file name or ``"<dict>"``), ``field`` (a dotted path
    such as ``obstacle[1].vertices[3]`` or ``control.damping.b``) and ``reason``.

    ``str(error)`` is the single line ``"<source>: <field>: <reason>"`` (line breaks in
    any part are replaced by spaces).
    """

    def __init__(self, source: str, field: str, reason: str):
        self.source = _one_line(source)
        self.field = _one_line(field)
        self.reason = _one_line(reason)
        super().__init__(self.source, self.field, self.reason)

    def __str__(self) -> str:
        return f"{self.source}: {self.field}: {self.reason}"


class TaskFileNotFound(TaskError):
    """The task file does not exist (``field`` is ``"(file)"``)."""


class UnsupportedError(PathvalError):
    """Valid input that the method cannot handle (for example anisotropic damping)."""


class UnsupportedTaskError(TaskError, UnsupportedError):
    """A task field that is well formed but not supported by the method (for example
    ``b_x != b_y``); a :class:`TaskError` (one line) and an :class:`UnsupportedError`."""


class CertificationError(PathvalError):
    """A certified computation found an internal inconsistency (a bug, never the input's
    fault); no answer is given rather than a possibly wrong one."""
