"""Verifying many tasks at once (``pathval verify A.toml B.toml DIR 'cell/*.toml'``).

:func:`expand_task_arguments` turns the command-line arguments into task files, in the
order given (a directory gives its ``*.toml`` and ``*.json`` files sorted by name, a glob
pattern its matches sorted by name). :func:`verify_many` loads each file here (reading it
once; bad input is found before any work is sent), evaluates the valid tasks on a runner
of :mod:`pathval.parallel` and returns a :class:`BatchResult` with one entry per task, in
the order given. Each entry of a valid task is exactly the single-task JSON report of
``pathval verify TASK --format json``; a task that is bad input gives an entry with its
one-line error instead, and the other tasks still run.

Exit codes (:func:`~pathval.interface.exits.worst_exit_code`): each task has the exit code
``pathval verify`` gives it alone (0 feasible, 1 not feasible, 2 bad input, as
:func:`pathval.interface.failures.classify_failure` sorts a failure); a task whose evaluation
fails in a way that is not the input's fault (a defect of pathval) gets
:data:`EXIT_INTERNAL`. The batch exits with the worst: internal failure > 2 (bad input) > 1
(not feasible) > 0 (feasible).
"""

from __future__ import annotations

import glob
import os
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Callable, Sequence

from .interface.exits import EXIT_BAD_INPUT, EXIT_INTERNAL, feasibility_code, worst_exit_code
from .interface.failures import BAD_INPUT_ERRORS
from .interface.files import TASK_SUFFIXES  # picked up from a directory argument
from .report.path_report import evaluate_path
from .task.loader import load_task

__all__ = [
    "TaskArgument",
    "BatchResult",
    "expand_task_arguments",
    "is_batch",
    "single_task_report",
    "verify_many",
    "without_timing",
]


@dataclass(frozen=True)
class TaskArgument:
    """One task file to verify: its path as it will be reported, and the argument it came
    from. ``error`` is set when the argument gave no file (an empty directory, a pattern
    that matches nothing): the entry is then bad input."""

    path: str
    argument: str
    error: str | None = None


def _is_pattern(arg: str) -> bool:
    return glob.has_magic(arg) and not os.path.exists(arg)


def is_batch(arguments: Sequence[str]) -> bool:
    """True when the arguments ask for the several-task mode: more than one argument, or a
    directory, or a glob pattern that is not itself a file name."""
    return len(arguments) > 1 or any(os.path.isdir(a) or _is_pattern(a) for a in arguments)


def expand_task_arguments(arguments: Sequence[str]) -> list[TaskArgument]:
    """The task files named by ``arguments``, in the order given: a file (or a name that
    does not exist: loading reports it) as is; a directory, its regular files ending in
    ``.toml`` or ``.json`` (not recursive), sorted by name; a glob pattern (``*``, ``?``,
    ``[...]``; ``**`` recursive), its matching regular files sorted by name. An empty
    directory or a pattern with no match gives one :class:`TaskArgument` with an error.
    Repeated files are kept (each is verified and reported)."""
    out: list[TaskArgument] = []
    for arg in arguments:
        if os.path.isdir(arg):
            files = sorted(str(p) for p in Path(arg).iterdir()
                           if p.is_file() and p.suffix.lower() in TASK_SUFFIXES)
            if not files:
                out.append(TaskArgument(arg, arg, f"{arg}: (file): the directory holds no "
                                                  f"{' or '.join(TASK_SUFFIXES)} task file"))
            out.extend(TaskArgument(f, arg) for f in files)
        elif _is_pattern(arg):
            files = sorted(f for f in glob.glob(arg, recursive=True) if os.path.isfile(f))
            if not files:
                out.append(TaskArgument(arg, arg, f"{arg}: (file): no file matches the pattern"))
            out.extend(TaskArgument(f, arg) for f in files)
        else:
            out.append(TaskArgument(arg, arg))
    return out


def single_task_report(report) -> dict:
    """The JSON object ``pathval verify TASK --format json`` prints for one task file:
    :meth:`~pathval.report.path_report.PathReport.as_dict` with ``example`` (null), ``plot`` (null)
    and ``exit_code``."""
    d = report.as_dict()
    d["example"] = None
    d["plot"] = None
    d["exit_code"] = feasibility_code(report.feasible)
    return d


def _error_entry(source: str, message: str, code: int) -> dict:
    return {"task": None, "source": source, "error": " ".join(message.split()),
            "exit_code": code}


def _evaluate_entry(item) -> dict:
    """Worker function: evaluate one loaded task and return its JSON entry. Never raises
    for a task's own reasons: a bad-input error (as ``pathval verify`` classes it) gives an
    entry with exit code 2, anything else one with :data:`EXIT_INTERNAL`."""
    task, stop = item
    try:
        report = evaluate_path(task, stop_at_first_ambiguous=stop)
        return single_task_report(report)
    except BAD_INPUT_ERRORS as e:
        return _error_entry(task.source, str(e) or type(e).__name__, EXIT_BAD_INPUT)
    except Exception as e:  # a defect of pathval: keep the other tasks' results
        entry = _error_entry(task.source, f"internal error (a defect of pathval, please "
                                          f"report it): {type(e).__name__}: {e}", EXIT_INTERNAL)
        entry["task"] = task.name
        entry["internal_error"] = True
        return entry


@dataclass(frozen=True)
class BatchResult:
    """The result of :func:`verify_many`: ``entries`` (one JSON-ready dict per task, in
    the order given), ``seconds`` (wall time, loading included) and ``runner`` (how it
    ran, in words)."""

    entries: tuple[dict, ...]
    seconds: float
    runner: str

    @property
    def exit_code(self) -> int:
        """The worst exit code of the tasks (:func:`worst_exit_code`)."""
        return worst_exit_code(e["exit_code"] for e in self.entries)

    @property
    def counts(self) -> dict[str, int]:
        """Tasks per path class, plus ``bad input`` and ``internal error``."""
        out = {"free": 0, "compliant": 0, "guarded": 0, "ambiguous": 0, "bad input": 0,
               "internal error": 0}
        for e in self.entries:
            out[_class_word(e)] += 1
        return out

    def as_dict(self) -> dict:
        """``{"tasks": [...entries...], "exit_code", "counts", "seconds", "runner"}``."""
        return {"tasks": list(self.entries), "exit_code": self.exit_code,
                "counts": self.counts, "seconds": self.seconds, "runner": self.runner}

    def table(self) -> str:
        """The summary table (task, class, exit code, evaluation time) and a totals line."""
        rows = [(e["source"], _class_word(e), str(e["exit_code"]),
                 f"{e['timing']['seconds']:.2f}" if "timing" in e else "-")
                for e in self.entries]
        head = ("task", "class", "exit", "time (s)")
        w0 = max([len(head[0])] + [len(r[0]) for r in rows])
        w1 = max([len(head[1])] + [len(r[1]) for r in rows])
        lines = [f"{head[0]:<{w0}}  {head[1]:<{w1}}  {head[2]:>4}  {head[3]:>8}"]
        for r in rows:
            lines.append(f"{r[0]:<{w0}}  {r[1]:<{w1}}  {r[2]:>4}  {r[3]:>8}")
        c = self.counts
        parts = [f"{k} {v}" for k, v in c.items() if v or k not in ("internal error",)]
        n = len(self.entries)
        lines.append(f"{n} task{'s' if n != 1 else ''}: " + ", ".join(parts)
                     + f"; exit code {self.exit_code} (the worst of the tasks)")
        lines.append(f"time: {self.seconds:.2f} s (loading and evaluation), {self.runner}")
        return "\n".join(lines)


def _class_word(entry: dict) -> str:
    if "path_class" in entry:
        return entry["path_class"]
    return "internal error" if entry.get("internal_error") else "bad input"


def without_timing(entry: dict) -> dict:
    """A copy of a task entry without its wall-clock figures (``timing``), which differ
    from run to run; what is left is what serial and parallel runs must agree on."""
    return {k: v for k, v in entry.items() if k != "timing"}


def verify_many(arguments: Sequence[str], runner, *, stop_at_first_ambiguous: bool = False,
                progress: Callable[[int, int], None] | None = None,
                corrective: str | None = None) -> BatchResult:
    """Verify every task named by ``arguments`` (:func:`expand_task_arguments`) on
    ``runner`` (:func:`pathval.parallel.open_runner`) and return the entries in the order
    given. Each file is loaded here, once; a file that is bad input becomes an error entry
    (exit code 2, its one-line message under ``"error"``); the others are evaluated on the
    runner. ``progress(done, total)`` counts evaluated tasks.
    ``corrective``: the error-corrective test for every task ("constrained" or "paper";
    None: each task's own ``[method] corrective``)."""
    t0 = time.perf_counter()
    entries: list[dict | None] = []
    work: list[tuple[int, tuple]] = []
    for ta in expand_task_arguments(arguments):
        if ta.error is not None:
            entries.append(_error_entry(ta.path, ta.error, EXIT_BAD_INPUT))
            continue
        try:
            task = load_task(ta.path)
            if corrective is not None:
                task = task.replace(corrective=corrective)
        except BAD_INPUT_ERRORS as e:
            entries.append(_error_entry(ta.path, str(e) or type(e).__name__, EXIT_BAD_INPUT))
            continue
        work.append((len(entries), (task, stop_at_first_ambiguous)))
        entries.append(None)
    results = runner.map(_evaluate_entry, [item for _, item in work], progress=progress)
    for (i, _), r in zip(work, results):
        entries[i] = r
    return BatchResult(tuple(entries), time.perf_counter() - t0, runner.describe())
