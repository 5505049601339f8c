"""The command-line handlers of ``pathval verify`` with several tasks and of
``pathval margin`` (the parser and the dispatch live in :mod:`pathval.cli`).

Both print their report on stdout (a table / a summary, or one JSON object with
``--format json``) and nothing else there: the progress line and the one-line errors go
to stderr. Exit codes: ``verify`` with several tasks, the worst of the tasks
(:func:`pathval.batch.worst_exit_code`); ``margin``, what ``pathval verify`` gives the task
as given (0 feasible, 1 not feasible), 2 for bad input.
"""

from __future__ import annotations

import json
from pathlib import Path

from exactgeo import Q
from exactgeo.errors import ExactGeoError

from .parallel import ProgressLine, open_runner

__all__ = ["cmd_verify_many", "cmd_margin"]


def _isatty(stream) -> bool:
    try:
        return stream.isatty()
    except (AttributeError, ValueError):
        return False


def cmd_verify_many(args, out, err) -> int:
    """``pathval verify A.toml B.toml DIR ...``: verify every task, in parallel."""
    from .batch import verify_many
    from .cli import UsageError

    if args.plot:
        raise UsageError("--plot: draws a single task; give one TASK file to plot it")
    progress = ProgressLine(err, (args.progress or _isatty(err)) and not args.quiet, "tasks")

    def on_error(message):
        err.write(f"pathval: error: {message}\n")

    try:
        with open_runner(args.jobs, args.scheduler) as runner:
            result = verify_many(args.task, runner,
                                 stop_at_first_ambiguous=args.stop_at_first_ambiguous,
                                 progress=progress, on_error=None,
                                 corrective=getattr(args, "corrective", None))
    finally:
        progress.close()
    for e in result.entries:
        if "error" in e:
            on_error(e["error"])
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


def _exact_option(text, option):
    from .cli import UsageError

    try:
        return Q(text)
    except ExactGeoError as e:
        raise UsageError(f"{option}: {e}") from None


def cmd_margin(args, out, err) -> int:
    """``pathval margin TASK``: the tolerance margin (see :mod:`pathval.margin`)."""
    from .cli import UsageError, _check_plot_target
    from .margin import check_margin_options, check_write_target, margin, write_scaled_task
    from .task.loader import load_task

    precision = _exact_option(args.precision, "--precision")
    max_scale = _exact_option(args.max_scale, "--max-scale")
    check_margin_options(precision, max_scale, args.probes_per_round)
    if args.jobs is not None and args.jobs < 1:
        raise UsageError(f"--jobs: expected a number of workers >= 1, got {args.jobs}")
    if args.plot_points < 2:
        raise UsageError(f"--plot-points: expected at least 2 scales, got {args.plot_points}")
    _check_plot_target(args.plot, args.task)
    if args.write_scaled:
        check_write_target(args.write_scaled, args.task)
        if args.plot and Path(args.plot).resolve() == Path(args.write_scaled).resolve():
            raise UsageError("--plot and --write-scaled name the same file")
    task = load_task(args.task)
    show = (args.progress or _isatty(err)) and not args.quiet
    shown = [False]

    def progress(verifications, rounds):
        if show:
            err.write(f"\r[pathval] margin: {verifications} verifications in {rounds} rounds")
            err.flush()
            shown[0] = True

    try:
        with open_runner(args.jobs, args.scheduler) as runner:
            report = margin(task, precision=precision, max_scale=max_scale,
                            friction=args.friction, per_source=args.per_source,
                            runner=runner, probes_per_round=args.probes_per_round,
                            scan_points=args.plot_points if args.plot else 0,
                            progress=progress)
    finally:
        if shown[0]:
            err.write("\n")
            err.flush()
    written = None
    if args.write_scaled:
        if report.joint.lo is None:
            err.write("pathval: no feasible scale: --write-scaled wrote nothing\n")
        else:
            write_scaled_task(task, report.joint.keys, report.joint.scale, args.write_scaled)
            written = args.write_scaled
    if args.plot:
        from .margin_plot import plot_margin

        plot_margin(report, args.plot)
    if args.format == "json":
        d = report.as_dict()
        d["plot"] = args.plot
        d["written"] = written
        json.dump(d, out, indent=1)
        out.write("\n")
    elif args.quiet:
        j = report.joint
        out.write(f"{'none' if j.lo is None else j.as_dict()['scale']}\n")
    else:
        out.write(report.summary() + "\n")
        if written:
            out.write(f"scaled task written to {written} (check it: pathval verify {written})\n")
        if args.plot:
            out.write(f"plot written to {args.plot}\n")
    return report.exit_code
