"""The files the commands write: the checks made before any work, and the writing.

Every command that writes a file checks its name first (:func:`check_plot_target` for
``--plot``, :func:`check_output_target` for a task file: ``margin --write-scaled``,
``plan -o``): never the task file (also through a link), not a directory, in a directory
that exists, with a known suffix. Writing is :func:`write_plot` (a figure) and
:func:`write_task_file` (a task file, read back and compared with the task it should
hold). A file that cannot be written is the user's to fix: one line, exit code 2 (the
``OSError`` becomes a :class:`~pathval.interface.exits.UsageError` here).
"""

from __future__ import annotations

import json
import os
from pathlib import Path

import tomli_w
from exactgeo import Q

from ..errors import CertificationError
from ..report.path_report import exact_text
from ..report.plot import require_matplotlib
from ..task.loader import load_task, task_to_dict
from .exits import UsageError

__all__ = ["PLOT_SUFFIXES", "TASK_SUFFIXES", "check_plot_target", "check_output_target",
           "write_plot", "decimal_strings", "write_task_file"]

PLOT_SUFFIXES = (".png", ".svg", ".pdf")
#: Suffixes of a task file the commands write (and read).
TASK_SUFFIXES = (".toml", ".json")


def _check_target(target, task_path, option: str, *, suffixes: str, ok_suffix: bool,
                  overwrite: str, error) -> None:
    t = Path(target)
    if task_path is not None:
        tp = Path(task_path)
        same = False
        try:
            same = t.exists() and tp.exists() and os.path.samefile(t, tp)
        except OSError:
            same = False
        if same or os.path.realpath(t) == os.path.realpath(tp):
            raise error(f"{option}: refusing to overwrite the task file "
                        f"{str(task_path)!r}{overwrite}")
    if not ok_suffix:
        raise error(f"{option}: expected a file name ending in {suffixes}, "
                    f"got {str(target)!r}")
    parent = t.parent if str(t.parent) else Path(".")
    if not parent.is_dir():
        raise error(f"{option}: directory {str(parent)!r} does not exist")
    if t.is_dir():
        raise error(f"{option}: {str(target)!r} is a directory")


def check_plot_target(plot: str | None, task_path) -> None:
    """Refuse a ``--plot`` path that is the task file, has an unsupported suffix or whose
    directory does not exist, and refuse a plot without matplotlib (before any work is
    done). Nothing to check for ``plot=None``."""
    if plot is None:
        return
    _check_target(plot, task_path, "--plot", suffixes=", ".join(PLOT_SUFFIXES),
                  ok_suffix=Path(plot).suffix.lower() in PLOT_SUFFIXES, overwrite="",
                  error=UsageError)
    require_matplotlib()


def check_output_target(target, task_path, option: str, error=UsageError) -> None:
    """Refuse (``error``, one line naming ``option``) an output task-file path that is the
    task file (also through a link), a directory, in a missing directory, or without a
    .toml/.json suffix: the one check of every command that writes a task file."""
    _check_target(target, task_path, option, suffixes=" or ".join(TASK_SUFFIXES),
                  ok_suffix=Path(target).suffix.lower() in TASK_SUFFIXES,
                  overwrite="; name a new file", error=error)


def write_plot(fn, target, *args, **kwargs):
    """Run a plotting function; a file that cannot be written is the user's to fix."""
    try:
        return fn(*args, **kwargs)
    except OSError as e:
        raise UsageError(f"--plot: cannot write {str(target)!r}: {e.strerror or e}") from None


def decimal_strings(d, key=None):
    """``task_to_dict``'s exact number strings rewritten as decimals where they have a finite
    expansion (``"231/5000"`` -> ``"0.0462"``); names and the test's name
    (``method.corrective``) are left alone."""
    if isinstance(d, dict):
        return {k: (v if k in ("name", "corrective") else decimal_strings(v, k)) for k, v in d.items()}
    if isinstance(d, list):
        return [decimal_strings(v, key) for v in d]
    if isinstance(d, str):
        return exact_text(Q(d))
    return d


def write_task_file(task, target, *, option: str, what: str, note: str = ""):
    """Write ``task`` to ``target`` (TOML or JSON by its suffix; every number an exact
    decimal string where it has one, else ``p/q``; ``note`` as comment lines at the top of
    a TOML file), read it back and compare it with ``task``: a difference raises
    :class:`~pathval.errors.CertificationError` (a defect, never expected), naming
    ``option`` and ``what`` the file should hold. A file that cannot be written raises
    :class:`~pathval.interface.exits.UsageError` (bad input)."""
    data = decimal_strings(task_to_dict(task))
    target = Path(target)
    if target.suffix.lower() == ".json":
        text = json.dumps(data, indent=1) + "\n"
    else:
        head = "".join(f"# {line}\n" for line in note.splitlines())
        text = head + tomli_w.dumps(data)
    try:
        target.write_text(text, encoding="utf-8")
    except OSError as e:
        raise UsageError(f"{option}: cannot write {str(target)!r}: {e.strerror or e}") from None
    if load_task(target) != task:
        raise CertificationError(f"{option}: {str(target)!r} does not read back as the "
                                 f"{what} (a defect of pathval)")
    return task
