"""The error hierarchy of pathval: one root class, small subclasses.

* :class:`PathvalError` -- root of everything pathval raises on purpose.
* :class:`InputError` -- the user's input is bad (a task file, a command-line argument, a
  resource limit exceeded by the input): the command line answers exit code 2. Every
  bad-input error is one of these, and nothing else is.
* :class:`TaskError` -- a task file (or task dict) is invalid (an :class:`InputError`). Its ``str()`` is exactly one
  line, ``"<source>: <field>: <reason>"``, so the command line can print it as is.
* :class:`TaskFileNotFound` -- the task file does not exist.
* :class:`UnsupportedError` -- valid input that the method cannot handle.
* :class:`UnsupportedTaskError` -- both: a well-formed task file asking for something the
  method does not support (anisotropic damping); caught by either clause.
* :class:`InternalError` -- a defect of pathval found while working on valid input (the
  command line answers exit code 3). It is **not** an :class:`InputError`, so code that
  catches bad input never mistakes a bug for the user's fault.
* :class:`CertificationError` -- an internal consistency check of a certified computation
  failed (a bug, never a property of the input; an :class:`InternalError`).
"""

from __future__ import annotations

__all__ = [
    "PathvalError",
    "InputError",
    "InternalError",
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


class InputError(PathvalError, ValueError):
    """Bad input: a task, an argument or a size beyond a documented limit. ``str()`` is one
    line saying what was expected, what arrived and where."""


class InternalError(PathvalError):
    """A defect of pathval, never a property of the input (see the module docstring).
    ``configuration`` and ``velocity``: where the evaluation failed, when known."""

    def __init__(self, message: str, *, configuration=None, velocity=None):
        super().__init__(_one_line(message))
        self.configuration = configuration
        self.velocity = velocity


class TaskError(InputError):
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


class CertificationError(InternalError):
    """A certified computation found an internal inconsistency (a bug, never the input's
    fault); no answer is given rather than a possibly wrong one."""
