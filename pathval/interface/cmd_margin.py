"""``pathval margin TASK``: its parser and its handler (the search is :mod:`pathval.margin`).

Prints the margin (a summary, only ``s`` with ``--quiet``, or one JSON object); the
progress line goes to stderr. Exit code: what ``pathval verify`` gives the task as given
(0 feasible, 1 not feasible), 2 for bad input.
"""

from __future__ import annotations

import json
from pathlib import Path

from ..margin import check_margin_options, check_write_target, margin, write_scaled_task
from ..margin.plot import plot_margin
from ..parallel import open_runner
from ..task.loader import load_task
from .exits import UsageError
from .files import check_plot_target, write_plot
from .options import add_parallel_options, exact_option
from .progress import ProgressLine, progress_wanted

__all__ = ["add_parser", "run"]


def add_parser(sub) -> None:
    """Add ``margin`` to the sub-parsers ``sub``."""
    m = sub.add_parser(
        "margin",
        help="how far can the uncertainty bounds grow before the path fails?",
        description="Find a scale factor s such that TASK with every bound of the "
                    "uncertainty sources (a)-(e) multiplied by s is feasible and with s "
                    "times (1 + precision) is not, both verified (certified evaluations; "
                    "see docs/model.md, 'Tolerance margins'). Exit code: as 'pathval "
                    "verify TASK' (0 feasible as given, 1 not), 2 on bad input.",
    )
    m.add_argument("task", metavar="TASK", help="task file")
    m.add_argument("--precision", default="0.01", metavar="P",
                   help="relative precision of s: the scale above is at most s*(1+P) "
                        "(exact number, default 0.01)")
    m.add_argument("--max-scale", default="100", metavar="S",
                   help="largest scale tried (default 100)")
    m.add_argument("--probes-per-round", type=int, default=2, metavar="K",
                   help="scales verified at once in each round (k-section; default 2); the "
                        "result depends on K but not on --jobs")
    m.add_argument("--friction", action="store_true",
                   help="also scale the width of the friction interval (about its midpoint)")
    m.add_argument("--per-source", action="store_true",
                   help="also the margin of each source alone, the others at their bounds")
    m.add_argument("--write-scaled", metavar="FILE.toml",
                   help="write the task with the bounds scaled by s to this new file "
                        "(.toml or .json; never the task file)")
    m.add_argument("--plot", metavar="FILE.png", help="draw the class against the scale")
    m.add_argument("--plot-points", type=int, default=21, metavar="N",
                   help="with --plot: also verify N evenly spaced scales (default 21)")
    m.add_argument("--format", choices=("text", "json"), default="text")
    m.add_argument("-q", "--quiet", action="store_true", help="print only s; no progress line")
    m.add_argument("--progress", action="store_true",
                   help="show a progress line on stderr even when it is not a terminal")
    add_parallel_options(m)


def _check_options(args):
    """The exact precision and maximum scale; every option and output path checked
    before any work (one line naming the option otherwise)."""
    precision = exact_option(args.precision, "--precision")
    max_scale = exact_option(args.max_scale, "--max-scale")
    check_margin_options(precision, max_scale, args.probes_per_round)
    if args.jobs is not None and args.jobs < 1:
        raise UsageError(f"--jobs: expected a number of workers >= 1, got {args.jobs}")
    if args.plot_points < 2:
        raise UsageError(f"--plot-points: expected at least 2 scales, got {args.plot_points}")
    check_plot_target(args.plot, args.task)
    if args.write_scaled:
        check_write_target(args.write_scaled, args.task)
        if args.plot and Path(args.plot).resolve() == Path(args.write_scaled).resolve():
            raise UsageError("--plot and --write-scaled name the same file")
    return precision, max_scale


def run(args, out, err, ctx) -> int:
    """Handle ``pathval margin``."""
    precision, max_scale = _check_options(args)
    task = load_task(args.task)
    progress = ProgressLine(err, progress_wanted(args, err),
                            text=lambda v, r: f"margin: {v} verifications in {r} rounds")
    try:
        with open_runner(args.jobs, args.scheduler) as runner:
            report = margin(task, precision=precision, max_scale=max_scale,
                            friction=args.friction, per_source=args.per_source,
                            runner=runner, probes_per_round=args.probes_per_round,
                            scan_points=args.plot_points if args.plot else 0,
                            progress=progress)
    finally:
        progress.close()
    written = None
    if args.write_scaled:
        if report.joint.lo is None:
            err.write("pathval: no feasible scale: --write-scaled wrote nothing\n")
        else:
            write_scaled_task(task, report.joint.keys, report.joint.scale, args.write_scaled)
            written = args.write_scaled
    if args.plot:
        write_plot(plot_margin, args.plot, report, args.plot)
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
