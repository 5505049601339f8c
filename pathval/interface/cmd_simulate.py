"""``pathval simulate TASK``: its parser and its handler (the rollouts are
:mod:`pathval.simulation`'s).

Exit codes: 0 every rollout succeeded; 1 some rollout failed (jam, penetration, goal
missed; confirmed at a halved time step) or did not converge, and none contradicts the
certified verdict; 2 bad input or usage (also: pymunk
missing); 3 a DEFECT, a failed rollout of a path certified free or compliant (or a
penetration on a guarded one), or a rollout outside a reachable tube that certifies the
path, printed with the seed and index that reproduce it, or an internal failure.

The reachable tube: when the certified verification provides one (its evaluation's
``tube``), :func:`~pathval.simulation.montecarlo.simulate` checks every rollout against it
(counts in the text, ``"tube_check"`` in the JSON) and ``--plot`` draws it; without one,
nothing changes.
"""

from __future__ import annotations

import json

from ..errors import InputError
from ..simulation.engine import require_pymunk
from ..simulation.montecarlo import MAX_HALVINGS, simulate
from ..simulation.plot import plot_rollouts
from ..task.loader import load_task
from .files import check_plot_target, write_plot
from .options import int_option, positive_float
from .progress import ProgressBar, progress_wanted

__all__ = ["add_parser", "run"]

#: Fewer rollouts than this show no progress bar.
BAR_MIN_ROLLOUTS = 20


def add_parser(sub) -> None:
    """Add ``simulate`` to the sub-parsers ``sub``."""
    s = sub.add_parser(
        "simulate",
        help="Monte-Carlo rollouts of the damping controller in a physics engine (pymunk)",
        description="Run N rollouts of the damping controller along TASK's nominal path in "
                    "the pymunk engine, each in a realization of the uncertainty drawn within "
                    "the task's bounds, and set them beside the certified verdict. A rollout's "
                    "outcome counts once two consecutive time steps agree on it: every failure "
                    "is re-run at dt/2, and a changing outcome at ever halved steps (up to "
                    "--max-halvings). Exit code 0 every rollout succeeded, 1 some failed or "
                    "did not converge, 2 bad input, 3 a DEFECT (a failed rollout of a path "
                    "certified free or compliant, or a rollout outside a reachable tube that "
                    "certifies the path) or an internal failure.")
    s.add_argument("task", metavar="TASK", help="task file")
    s.add_argument("--rollouts", type=int_option("--rollouts"), default=100, metavar="N",
                   help="number of rollouts (default 100)")
    s.add_argument("--seed", type=int_option("--seed", 0), default=0, metavar="S",
                   help="rollout i uses numpy.random.default_rng([S, i]) (default 0)")
    s.add_argument("--index", type=int_option("--index", 0), default=None, metavar="I",
                   help="run only rollout I of seed S (to reproduce a failure)")
    s.add_argument("--dt", type=positive_float("--dt"), default=None, metavar="DT",
                   help="time step: the largest motion of a point of the object per engine "
                        "step, in the task's length unit (default: the path step / 10)")
    s.add_argument("--step-check", type=int_option("--step-check", 0), default=10, metavar="K",
                   help="also re-run the K successful rollouts with the longest contact with "
                        "dt/2 to check the quasi-static regime (default 10; 0: skip; failed "
                        "rollouts are always re-run)")
    s.add_argument("--max-halvings", type=int_option("--max-halvings", 1), default=MAX_HALVINGS,
                   metavar="H",
                   help="a rollout whose outcome changes when the step is halved is re-run at "
                        "dt/4, dt/8, ... until two consecutive steps agree, at most H halvings "
                        f"(default {MAX_HALVINGS}: down to dt/{2 ** MAX_HALVINGS}); beyond it the "
                        "rollout is reported 'not converged'")
    s.add_argument("--no-verify", action="store_true",
                   help="skip the certified verification (no path class, no defect check)")
    s.add_argument("--tube", action="store_true",
                   help="propagate the reachable tube too (as verify --tube) and check every "
                        "rollout against it")
    s.add_argument("--format", choices=("text", "json"), default="text")
    s.add_argument("--plot", metavar="FILE.png", help="draw the rollouts over the scene")
    s.add_argument("--progress", action="store_true",
                   help="show a progress bar on stderr even when it is not a terminal")
    s.add_argument("-q", "--quiet", action="store_true", help="text: only the counts")


def run(args, out, err, ctx) -> int:
    """Handle ``pathval simulate``."""
    ctx["task"] = args.task
    require_pymunk()
    check_plot_target(args.plot, args.task)
    task = load_task(args.task)
    if args.index is not None and args.index >= 10 ** 12:
        raise InputError(f"--index: expected an index below 10**12, got {args.index}")
    total = 1 if args.index is not None else args.rollouts
    bar = ProgressBar(err, progress_wanted(args, err) and total >= BAR_MIN_ROLLOUTS, total,
                      "rollout")
    try:
        rep = simulate(task, args.rollouts, seed=args.seed, dt=args.dt, index=args.index,
                       step_check=args.step_check, verify=not args.no_verify, progress=bar,
                       max_halvings=args.max_halvings, with_tube=args.tube)
    finally:
        bar.close()
    if args.plot:
        write_plot(plot_rollouts, args.plot, rep, args.plot)
    if args.format == "json":
        d = rep.as_dict()
        d["plot"] = args.plot
        json.dump(d, out, indent=1)
        out.write("\n")
    elif args.quiet:
        out.write(f"{rep.succeeded}/{rep.rollouts} succeeded\n")
    else:
        out.write(rep.summary() + "\n")
        if args.plot:
            out.write(f"plot written to {args.plot}\n")
    if rep.defects and args.format == "json":
        for d in rep.defects:
            if d.get("defect") == "outside tube":
                what, verb = "the tube certifies the path but rollout", "leaves it"
            else:
                what, verb = f"path certified {rep.path_class} but rollout", "failed"
            err.write(f"pathval: DEFECT: {what} {d['index']} (seed {d['seed']}) {verb}: "
                      f"{d['reason']}\n")
    return rep.exit_code
