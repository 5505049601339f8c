"""``pathval plan TASK --goal X,Y,THETA``: its parser and its handler (the planner is
:mod:`pathval.planning`'s).

Exit codes: 0 a path was planned, verified free or compliant and written (``-o``); 1 no
certified path was found in the time given (the best path found is reported with its
blocking pieces, and written with ``-o`` too, named as not certified); 2 bad input or
usage (also: OMPL missing); 3 an internal failure.
"""

from __future__ import annotations

import json

from ..planning.output import check_output_target, write_planned_task
from ..planning.planner import DEFAULT_PLANNER, PLANNERS, plan, require_ompl
from ..planning.plot import plot_plan
from ..task.loader import load_task
from .exits import UsageError
from .files import check_plot_target, write_plot
from .options import float_list, int_option, parse_triple, seconds

__all__ = ["add_parser", "run"]

#: Blocking pieces listed in the text output (``--format json`` lists them all).
SHOWN_BLOCKING = 6


def add_parser(sub) -> None:
    """Add ``plan`` to the sub-parsers ``sub``."""
    p = sub.add_parser(
        "plan",
        help="plan a nominal path with OMPL, every motion certified free or compliant",
        description="Plan a path of TASK's object from its first configuration (or --start) "
                    "to --goal with OMPL; a motion is accepted only when pathval certifies it "
                    "free or compliant. The path is simplified, verified and written as a new "
                    "task file (-o). Exit code 0 a certified path was found, 1 none in the "
                    "time given (the best path and its blocking pieces are reported), 2 bad "
                    "input, 3 internal failure.")
    p.add_argument("task", metavar="TASK", help="task file (its scene, uncertainty, control)")
    p.add_argument("--goal", required=True, metavar="X,Y,THETA", help="goal configuration")
    p.add_argument("--start", metavar="X,Y,THETA",
                   help="start configuration (default: the task path's first one)")
    p.add_argument("--planner", default=DEFAULT_PLANNER, choices=PLANNERS,
                   help=f"OMPL planner (default {DEFAULT_PLANNER})")
    p.add_argument("--time", type=seconds, default=30.0, metavar="SECONDS",
                   help="planning time limit (default 30)")
    p.add_argument("--seed", type=int_option("--seed", 0), default=0, metavar="S",
                   help="OMPL's random seed (default 0)")
    p.add_argument("--bounds", metavar="XMIN,XMAX,YMIN,YMAX",
                   help="box of the reference point (default: around the start and goal)")
    p.add_argument("--theta-range", default="0.5", metavar="R",
                   help="θ is sampled within R of the start's and goal's (default 0.5 rad)")
    p.add_argument("-o", "--output", metavar="PLANNED.toml",
                   help="write the task with the planned path to this new file")
    p.add_argument("--plot", metavar="FILE.png", help="draw the planner's tree and the path")
    p.add_argument("--format", choices=("text", "json"), default="text")


def run(args, out, err, ctx) -> int:
    """Handle ``pathval plan``."""
    ctx["task"] = args.task
    require_ompl()
    goal = parse_triple(args.goal, "--goal", "X,Y,THETA")
    start = parse_triple(args.start, "--start", "X,Y,THETA") if args.start else None
    bounds = float_list(args.bounds, "--bounds", 4) if args.bounds else None
    theta_range = float_list(args.theta_range, "--theta-range", 1)[0]
    if theta_range < 0:
        raise UsageError(f"--theta-range: expected a number >= 0, got {args.theta_range!r}")
    check_plot_target(args.plot, args.task)
    if args.output:
        check_output_target(args.output, args.task)
    task = load_task(args.task)
    r = plan(task, goal, start=start, planner=args.planner, time_limit=args.time,
             seed=args.seed, bounds=bounds, theta_range=theta_range)
    if args.output:
        note = (f"written by pathval plan ({r.planner}, seed {args.seed}) from {task.source}: "
                + ("the path is certified " + r.report.path_class if r.certified else
                   "NOT certified: the best path found, blocked at the pieces pathval reports"))
        write_planned_task(r.task, args.output, note)
    if args.plot:
        write_plot(plot_plan, args.plot, r, args.plot)
    if args.format == "json":
        json.dump(_as_dict(args, task, r), out, indent=1)
        out.write("\n")
    else:
        out.write("\n".join(_text_lines(args, task, r)) + "\n")
    return r.exit_code


def _as_dict(args, task, r) -> dict:
    return {"task": task.name, "source": task.source, "certified": r.certified,
            "message": r.message, "planner": r.planner, "seed": args.seed,
            "path_class": r.report.path_class, "feasible": r.report.feasible,
            "configurations": [[str(v) for v in c] for c in r.task.path.configurations],
            "time": r.time, "motions_checked": r.motions_checked,
            "motions_valid": r.motions_valid, "states_checked": r.states_checked,
            "tree_states": len(r.tree[0]), "blocking": r.blocking,
            "output": args.output, "plot": args.plot, "exit_code": r.exit_code}


def _fmt(c) -> str:
    return "(" + ", ".join(f"{v:.4g}" for v in c) + ")"


def _text_lines(args, task, r) -> list[str]:
    lines = [f"task: {task.name} ({task.source})",
             f"planner: {r.planner} (OMPL), seed {args.seed}: {len(r.tree[0])} tree states, "
             f"{r.motions_checked} motions certified-checked ({r.motions_valid} free or "
             f"compliant), {r.time:.2f} s",
             r.message]
    if r.certified:
        lines.append("path: " + " -> ".join(
            "(" + ", ".join(f"{float(v):.4g}" for v in c) + ")"
            for c in r.task.path.configurations))
        lines.append(r.report.summary().splitlines()[1])
    else:
        for b in r.blocking[:SHOWN_BLOCKING]:
            where = (f"piece {_fmt(b['start'])} -> {_fmt(b['end'])}" if b["kind"] == "piece"
                     else f"sample {_fmt(b['configuration'])}")
            why = "; ".join(b["reasons"][:1])
            lines.append(f"  blocking {b['class']} {where}" + (f": {why}" if why else ""))
        if len(r.blocking) > SHOWN_BLOCKING:
            lines.append(f"  ... {len(r.blocking) - SHOWN_BLOCKING} more (--format json "
                         "lists them)")
    if args.output:
        lines.append(f"planned task written to {args.output} (check it: pathval verify "
                     f"{args.output})")
    if args.plot:
        lines.append(f"plot written to {args.plot}")
    return lines
