"""``pathval verify [TASK ...]``: its parser and its handler.

One task (or none: the bundled example) prints a summary, or one JSON object with
``--format json``; several tasks (files, directories, glob patterns) are verified in
parallel (:mod:`pathval.batch`) with a summary table. Exit code 0 when the path is feasible
(free, compliant or guarded), 1 when not; with several tasks the worst of the tasks
(:func:`pathval.interface.exits.worst_exit_code`).
"""

from __future__ import annotations

import contextlib
import json
from importlib import resources
from pathlib import Path

from .. import limits
from ..batch import is_batch, verify_many
from ..parallel import open_runner
from ..report.path_report import evaluate_path
from ..report.plot import plot_path
from ..task.loader import CORRECTIVE_CHOICES, load_task
from .exits import EXIT_INTERNAL, UsageError, feasibility_code
from .failures import classify_failure, locate_failure
from .files import check_plot_target, write_plot
from .options import add_parallel_options, int_option, seconds
from .progress import ProgressLine, progress_wanted

__all__ = ["BUNDLED_EXAMPLE", "add_parser", "run", "run_many"]

#: The example run by ``pathval verify`` without a task file (package data).
BUNDLED_EXAMPLE = "peg_in_hole.toml"


def add_parser(sub) -> None:
    """Add ``verify`` to the sub-parsers ``sub``."""
    v = sub.add_parser(
        "verify",
        help="classify a task's nominal path (free, compliant, guarded, ambiguous)",
        description="Evaluate the nominal path of TASK (a .toml or .json task file; "
                    f"without TASK the bundled example {BUNDLED_EXAMPLE} runs). Exit code 0 "
                    "when the path is feasible (free, compliant or guarded), 1 when not, 2 "
                    "on bad input, 3 on an internal failure (a defect of pathval).",
    )
    v.add_argument("task", nargs="*", metavar="TASK",
                   help="task file (default: bundled example); several files, a directory "
                        "(its *.toml and *.json files) or a quoted glob pattern verify every "
                        "task in parallel, with a summary table (exit code: the worst)")
    v.add_argument("--format", choices=("text", "json"), default="text",
                   help="output: a short summary (text, default) or one JSON object")
    v.add_argument("--plot", metavar="FILE.png",
                   help="draw the scene and the path coloured by class to this file")
    v.add_argument("-q", "--quiet", action="store_true",
                   help="text: print only the path class; no progress line")
    v.add_argument("--progress", action="store_true",
                   help="show a progress line on stderr even when it is not a terminal")
    v.add_argument("--stop-at-first-ambiguous", action="store_true",
                   help="stop at the first ambiguous or colliding configuration, as the "
                        "paper's pseudo-code does (the path class is the same)")
    v.add_argument("--max-samples", type=int_option("--max-samples"),
                   default=limits.MAX_SAMPLES, metavar="N",
                   help="refuse a path that needs more than N samples at its step, counted "
                        f"exactly before sampling (default {limits.MAX_SAMPLES})")
    v.add_argument("--corrective", choices=CORRECTIVE_CHOICES, help="the error-corrective test")
    v.add_argument("--tube", action="store_true",
                   help="also propagate the reachable tube: does every realization reach "
                        "the goal region? (certifies the motion, not only the samples)")
    v.add_argument("--tube-seconds", type=seconds, default=None, metavar="S",
                   help="stop the tube after S seconds of wall clock (checked between its "
                        "pieces; a stopped tube certifies nothing)")
    add_parallel_options(v, "; used only with several tasks")


@contextlib.contextmanager
def _bundled_example():
    """A filesystem path to the bundled example (works from a wheel or a zip too)."""
    ref = resources.files("pathval.data").joinpath(BUNDLED_EXAMPLE)
    with resources.as_file(ref) as path:
        yield path


def run(args, out, err, ctx) -> int:
    """Handle ``pathval verify``: one task (or the bundled example), or several
    (:func:`run_many`). ``ctx`` receives the task and, on an internal failure, the
    configuration that triggered it (for :func:`pathval.interface.failures.internal_failure_line`)."""
    if is_batch(args.task):
        return run_many(args, out, err)
    args.task = args.task[0] if args.task else None
    ctx["task"] = args.task
    bundled = args.task is None
    with contextlib.ExitStack() as stack:
        path = stack.enter_context(_bundled_example()) if bundled else Path(args.task)
        check_plot_target(args.plot, None if bundled else path)
        task = load_task(path)
        if bundled:
            task = task.replace(source=f"bundled example {BUNDLED_EXAMPLE}")
        task = task.replace(corrective=args.corrective or task.corrective)
        ctx["task"] = task.source
        limits.check_sample_count(task, args.max_samples)  # before any sampling
        report = _evaluate(task, args, err, ctx)
    if args.plot:
        write_plot(plot_path, args.plot, report, task, args.plot)
    code = feasibility_code(report.feasible)
    if args.format == "json":
        d = report.as_dict()
        d["example"] = BUNDLED_EXAMPLE if bundled else None
        d["plot"] = args.plot
        d["exit_code"] = code
        json.dump(d, out, indent=1)
        out.write("\n")
    elif args.quiet:
        out.write(f"{report.path_class}\n")
    else:
        if bundled:
            out.write(f"running the bundled example {BUNDLED_EXAMPLE} (pass a task file to "
                      "verify your own)\n")
        out.write(report.summary() + "\n")
        if args.plot:
            out.write(f"plot written to {args.plot}\n")
    return code


def _evaluate(task, args, err, ctx):
    """The path report, with a progress line; on an internal failure, name the first
    configuration from the last one reported that fails exactly (in ``ctx``)."""
    progress = ProgressLine(err, progress_wanted(args, err), "configurations")
    try:
        return evaluate_path(task, progress=progress,
                             stop_at_first_ambiguous=args.stop_at_first_ambiguous,
                             max_samples=args.max_samples, tube=args.tube,
                             tube_seconds=args.tube_seconds)
    except Exception as e:
        if classify_failure(e) == EXIT_INTERNAL:
            found = locate_failure(task, progress.done)
            if found is not None:
                ctx["configuration"], ctx["velocity"] = found
        raise
    finally:
        progress.close()


def run_many(args, out, err) -> int:
    """``pathval verify A.toml B.toml DIR ...``: verify every task, in parallel."""
    if args.plot:
        raise UsageError("--plot: draws a single task; give one TASK file to plot it")
    progress = ProgressLine(err, progress_wanted(args, err), "tasks")
    try:
        with open_runner(args.jobs, args.scheduler) as runner:
            result = verify_many(args.task, runner,
                                 stop_at_first_ambiguous=args.stop_at_first_ambiguous,
                                 progress=progress, corrective=args.corrective)
    finally:
        progress.close()
    for e in result.entries:
        if "error" in e:
            err.write(f"pathval: error: {e['error']}\n")
    if args.format == "json":
        json.dump(result.as_dict(), out, indent=1)
        out.write("\n")
    elif args.quiet:
        for e in result.entries:
            out.write(f"{e.get('path_class') or ('internal error' if e.get('internal_error') else 'bad input')}"
                      f"\t{e['source']}\n")
    else:
        out.write(result.table() + "\n")
    return result.exit_code
