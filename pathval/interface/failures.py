"""How the command line tells bad input from a defect of pathval.

Two kinds of failure leave the command line, and they never share an exit code:

* **bad input** (exit :data:`EXIT_BAD_INPUT` = 2): an :class:`~pathval.errors.InputError`
  -- a task file or an argument that breaks the documented format, an input beyond a
  documented limit (:mod:`pathval.limits`), a file named on the command line that cannot be
  read or written (the loader and :mod:`pathval.interface.files` turn that ``OSError`` into
  an InputError where the file is opened). One line ``pathval: error: <message>`` naming
  the field and what is wrong.
* **internal failure** (exit :data:`EXIT_INTERNAL` = 3): anything else raised while a valid
  task is evaluated (an :class:`~pathval.errors.InternalError`, or any unexpected
  exception). One line saying it is a defect of pathval, how to report it, and the task
  and configuration that triggered it; the traceback follows only with ``--debug``.

:func:`classify_failure` holds the rule (:data:`BAD_INPUT_ERRORS`), for a single task, for
every task of ``pathval verify A B ...`` (:mod:`pathval.batch`) and for every probe of
``pathval margin``; :func:`internal_failure_line` builds the line.
"""

from __future__ import annotations

import time
import traceback

from exactgeo.errors import ExactGeoError
from exactgeo.numbers import format_number

from ..errors import InputError, InternalError
from ..evaluation.evaluate import discretize_path, evaluate_configuration
from .exits import EXIT_BAD_INPUT, EXIT_INTERNAL

__all__ = [
    "EXIT_BAD_INPUT",
    "EXIT_INTERNAL",
    "BAD_INPUT_ERRORS",
    "REPORT_HINT",
    "classify_failure",
    "internal_failure_line",
    "format_traceback",
    "locate_failure",
]

#: What counts as bad input (exit code 2); anything else is a defect of pathval (3).
BAD_INPUT_ERRORS = (InputError,)

#: How to report a defect (part of the internal-failure line).
REPORT_HINT = ("please report it to the pathval maintainers with the task file, the command "
               "line and the output of the same command with --debug")


def classify_failure(exc: BaseException) -> int:
    """The exit code of an exception that reached the command line: 2 for bad input
    (:class:`~pathval.errors.InputError` only), 3 for everything else. An exactgeo error
    is internal too: the loader turns every bad number into a TaskError, so an exactgeo
    error during an evaluation is a defect, never the user's input."""
    if isinstance(exc, BAD_INPUT_ERRORS):
        return EXIT_BAD_INPUT
    return EXIT_INTERNAL


def _describe(exc: BaseException) -> str:
    msg = " ".join(str(exc).split())
    if len(msg) > 300:
        msg = msg[:297] + "..."
    kind = type(exc).__name__
    if isinstance(exc, (InternalError, ExactGeoError)):
        kind = f"{type(exc).__module__.split('.')[0]}.{kind}"
    return f"{kind}: {msg}" if msg else kind


def _triple(values) -> str:
    """Exact ``x,y,z`` (as ``--at`` takes it) unless a number is very long (then ``~`` and
    scientific text)."""

    return ",".join(str(x) if len(str(x)) <= 60 else format_number(x) for x in values)


def internal_failure_line(exc: BaseException, *, command: str, task: str | None,
                          configuration=None, velocity=None) -> str:
    """The one line printed for an internal failure (without the ``pathval:`` prefix):
    what failed, that it is a defect of pathval, the task and configuration, and how to
    report it."""
    where = f"task {task!r}" if task else "no task"
    cfg = configuration if configuration is not None else getattr(exc, "configuration", None)
    vel = velocity if velocity is not None else getattr(exc, "velocity", None)
    if cfg is not None:
        where += f", configuration {_triple(cfg)}"
    if vel is not None:
        where += f", velocity {_triple(vel)}"
    return (f"internal error (a defect of pathval, not of your input) in `pathval {command}` "
            f"on {where}: {_describe(exc)}; {REPORT_HINT}")


def format_traceback(exc: BaseException) -> str:
    """The full traceback of ``exc`` (shown with ``--debug`` only)."""
    return "".join(traceback.format_exception(type(exc), exc, exc.__traceback__))


def locate_failure(task, start: int = 0, *, seconds: float = 10.0):
    """The first sample, from index ``start`` on, at which the exact evaluation
    (:func:`pathval.evaluation.evaluate.evaluate_configuration`) raises something that is not bad
    input: ``(configuration, velocity)``, or None when none does within ``seconds`` of
    work. Used after a failure of the fast path to name the configuration that triggered
    it; the samples are those of :func:`~pathval.evaluation.evaluate.discretize_path`."""

    t_end = time.monotonic() + seconds
    samples = discretize_path(task)
    for c, v in samples[max(0, start):]:
        if time.monotonic() > t_end:
            return None
        try:
            evaluate_configuration(task, c, v)
        except InputError:
            return None
        except Exception:  # noqa: BLE001 -- any failure here is the one we look for
            return c, v
    return None
