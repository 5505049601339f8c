"""The ``pathval`` command line.

``pathval verify [TASK]`` evaluates a task's nominal path (paper §3.3) and prints a
summary or one JSON object; ``pathval explain TASK --at X,Y,THETA --velocity VX,VY,OMEGA``
shows, for one configuration and command, the compatible contacts, distinguishability,
and per contact the motion region and error-corrective answer with the reasons.

``pathval verify A.toml B.toml DIR ...`` verifies several tasks in parallel
(:mod:`pathval.commands`, :mod:`pathval.batch`); ``pathval margin TASK`` finds how far the
uncertainty bounds can be scaled before the path fails (:mod:`pathval.margin`).

Exit codes: ``verify`` 0 when the path is feasible (free, compliant or guarded), 1 when
not (ambiguous or colliding), with several tasks the worst of the tasks (3 internal
failure > 2 > 1 > 0); ``explain`` 0 when the configuration is feasible, 1 when not;
``margin`` the code ``verify`` gives the task as given; ``simulate``
(:mod:`pathval.simulation.command`) 0 every rollout succeeded, 1 some failed, 3 a DEFECT
(a failed rollout of a path certified free or compliant); ``plan``
(:mod:`pathval.planning.command`) 0 a certified path was written, 1 none found in time;
2 for bad input or usage,
including input beyond a documented limit (:mod:`pathval.limits`); 3 for an internal
failure, a defect of pathval (:mod:`pathval.failures`). Bad input never gives a
traceback: one line ``pathval: error: <message>`` on stderr. An internal failure gives
one line ``pathval: internal error ...`` naming the task and configuration and how to
report it; the traceback follows only with ``--debug``. Task files are only read; a plot
is never written over the task file.
"""

from __future__ import annotations

import argparse
import contextlib
import json
import os
import sys
from importlib import resources
from pathlib import Path

from exactgeo import Q
from exactgeo.errors import ExactGeoError
from exactgeo.numbers import format_number

from . import limits
from .errors import InputError
from .failures import (EXIT_BAD_INPUT, EXIT_INTERNAL, classify_failure, format_traceback,
                       internal_failure_line, locate_failure)
from .task.loader import CORRECTIVE_CHOICES, load_task

__all__ = ["main", "BUNDLED_EXAMPLE", "parse_triple", "UsageError", "EXIT_INTERNAL"]

#: The example run by ``pathval verify`` without a task file (package data).
BUNDLED_EXAMPLE = "peg_in_hole.toml"

EXIT_OK, EXIT_NOT_FEASIBLE, EXIT_USAGE = 0, 1, EXIT_BAD_INPUT

_PLOT_SUFFIXES = (".png", ".svg", ".pdf")


class UsageError(InputError):
    """A command-line argument is malformed (exit code 2)."""


def _preview(text: str, limit: int = 60) -> str:
    r = ascii(text[: 2 * limit])
    return r if len(r) <= limit else r[: limit - 4] + "...'"


def _int_option(option: str, minimum: int = 1):
    """An argparse type: ASCII digits only (int() would take any Unicode digit), at most
    18 of them, at least ``minimum``."""
    what = "a positive integer" if minimum == 1 else f"an integer >= {minimum}"

    def parse(text: str) -> int:
        t = text.strip(" \t")
        if not (t.isascii() and t.isdigit()) or len(t) > 18 or int(t) < minimum:
            raise argparse.ArgumentTypeError(
                f"expected {what} of at most 18 digits, got {_preview(text)}")
        return int(t)
    parse.__name__ = option
    return parse


def _version() -> str:
    try:
        from importlib.metadata import version

        return version("pathval")
    except Exception:  # not installed: fall back to the package attribute
        from . import __version__

        return __version__


def parse_triple(text: str, option: str, names: str) -> tuple:
    """Parse ``"a,b,c"`` into three exact rationals with :func:`exactgeo.Q` (so ``0.1``
    means 1/10 and ``1/3`` works). Raises :class:`UsageError` naming the option."""
    if len(text) > 3 * (limits.MAX_NUMBER_DIGITS + 20):
        raise UsageError(f"{option}: the value has {len(text)} characters, more than three "
                         f"numbers of at most {limits.MAX_NUMBER_DIGITS} digits need")
    parts = [p.strip(" \t") for p in text.split(",")]
    if len(parts) != 3 or any(p == "" for p in parts):
        raise UsageError(f"{option}: expected {names} (three numbers separated by commas), "
                         f"got {_preview(text)}")
    out = []
    for name, p in zip(names.split(","), parts):
        try:
            out.append(Q(p))
        except ExactGeoError as e:
            raise UsageError(f"{option}: {name}: {e}") from None
    return tuple(out)


# ------------------------------------------------------------------ argument parser


class _Parser(argparse.ArgumentParser):
    """argparse with exit code 2 on usage errors (its default) and a one-line message (the
    usage is one ``--help`` away: bad input gives exactly one line on stderr)."""

    def error(self, message):
        msg = " ".join(message.split())
        self.exit(EXIT_USAGE, f"pathval: error: {msg} (see '{self.prog} --help')\n")


def _build_parser() -> argparse.ArgumentParser:
    p = _Parser(
        prog="pathval",
        description="Certified validation of planar compliant-motion paths under "
                    "uncertainty (Rosell, Suarez, Basanez).",
    )
    p.add_argument("--version", action="version", version=f"pathval {_version()}")
    p.add_argument("--debug", action="store_true",
                   help="on an internal failure (exit code 3), also print the traceback "
                        "(accepted anywhere on the command line)")
    sub = p.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)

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
    v.add_argument("--max-samples", type=_int_option("--max-samples"),
                   default=limits.MAX_SAMPLES, metavar="N",
                   help="refuse a path that needs more than N samples at its step, counted "
                        f"exactly before sampling (default {limits.MAX_SAMPLES})")
    v.add_argument("--corrective", choices=CORRECTIVE_CHOICES, help="the error-corrective test")
    _add_parallel_options(v, "; used only with several tasks")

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
    _add_parallel_options(m)

    e = sub.add_parser(
        "explain",
        help="explain the evaluation of one configuration and command",
        description="For configuration X,Y,THETA and command VX,VY,OMEGA (exact numbers: "
                    "'0.1' is 1/10, '1/3' works; negative values may be written "
                    "--at=-2,-1.1,0 or --at -2,-1.1,0): the compatible contacts, "
                    "distinguishability, and per contact the motion region and the "
                    "error-corrective answer with the reasons for any -1. Exit code 0 when "
                    "the configuration is feasible (free, compliant or guarded), 1 when not "
                    "(ambiguous or colliding), 2 on bad input, 3 on an internal failure.",
    )
    e.add_argument("task", metavar="TASK", help="task file")
    e.add_argument("--at", required=True, metavar="X,Y,THETA", help="configuration")
    e.add_argument("--velocity", required=True, metavar="VX,VY,OMEGA",
                   help="commanded velocity (displacement per unit time)")
    e.add_argument("--format", choices=("text", "json"), default="text")
    e.add_argument("--plot", metavar="FILE.png",
                   help="draw the chosen contact (world view and dual plane) to this file")
    e.add_argument("--corrective", choices=CORRECTIVE_CHOICES, help="the error-corrective test")
    e.add_argument("--contact", type=_int_option("--contact", 0), default=0, metavar="N",
                   help="index of the contact to draw with --plot (default 0)")
    from .simulation.command import add_simulate_parser

    add_simulate_parser(sub, _int_option)
    from .planning.command import add_plan_parser

    add_plan_parser(sub, _int_option)
    return p


def _add_parallel_options(p, note: str = "") -> None:
    p.add_argument("--jobs", type=int, default=None, metavar="N",
                   help="worker processes of the local Dask cluster (default: the number "
                        f"of cores; 1: no cluster, in this process){note}")
    p.add_argument("--scheduler", metavar="ADDRESS",
                   help="run on the existing Dask cluster at ADDRESS (tcp://host:port)"
                        f"{note}")


def _glue_value_options(argv: list[str]) -> list[str]:
    """``--at -2,1,0`` -> ``--at=-2,1,0``: argparse would read a value starting with '-'
    as an option."""
    out = []
    i = 0
    while i < len(argv):
        a = argv[i]
        if a in ("--at", "--velocity", "--goal", "--start", "--bounds") and i + 1 < len(argv):
            out.append(f"{a}={argv[i + 1]}")
            i += 2
            continue
        out.append(a)
        i += 1
    return out


# ------------------------------------------------------------------ helpers


@contextlib.contextmanager
def _bundled_example():
    """A filesystem path to the bundled example (works from a wheel or a zip too)."""
    ref = resources.files("pathval.data").joinpath(BUNDLED_EXAMPLE)
    with resources.as_file(ref) as path:
        yield path


def _check_plot_target(plot: str | None, task_path) -> None:
    """Refuse a plot path that is the task file, has an unsupported suffix or whose
    directory does not exist (before any work is done)."""
    if plot is None:
        return
    target = Path(plot)
    if task_path is not None:
        tp = Path(task_path)
        same = False
        try:
            same = target.exists() and tp.exists() and os.path.samefile(target, tp)
        except OSError:
            same = False
        if same or os.path.realpath(target) == os.path.realpath(tp):
            raise UsageError(f"--plot: refusing to overwrite the task file {str(task_path)!r}")
    if target.suffix.lower() not in _PLOT_SUFFIXES:
        raise UsageError(f"--plot: expected a file name ending in {', '.join(_PLOT_SUFFIXES)}, "
                         f"got {plot!r}")
    parent = target.parent if str(target.parent) else Path(".")
    if not parent.is_dir():
        raise UsageError(f"--plot: directory {str(parent)!r} does not exist")
    if target.is_dir():
        raise UsageError(f"--plot: {plot!r} is a directory")
    from .report.plot import require_matplotlib

    require_matplotlib()


class _Progress:
    """A simple updating line on stderr: ``\\r[pathval] 37/166 configurations (22%)``."""

    def __init__(self, stream, enabled: bool):
        self.stream = stream
        self.enabled = enabled
        self.shown = False
        self.last = -1
        self.done = 0

    def __call__(self, done: int, total: int) -> None:
        self.done = done
        if not self.enabled:
            return
        pct = int(100 * done / total) if total else 100
        if pct == self.last and done != total:
            return
        self.last = pct
        self.stream.write(f"\r[pathval] {done}/{total} configurations ({pct}%)")
        self.stream.flush()
        self.shown = True

    def close(self):
        if self.shown:
            self.stream.write("\n")
            self.stream.flush()


def _isatty(stream) -> bool:
    try:
        return stream.isatty()
    except (AttributeError, ValueError):
        return False


# ------------------------------------------------------------------ commands


def _cmd_verify(args, out, err, ctx) -> int:
    from .batch import is_batch
    from .report.path_report import evaluate_path

    if is_batch(args.task):
        from .commands import cmd_verify_many

        return cmd_verify_many(args, out, err)
    args.task = args.task[0] if args.task else None
    ctx["task"] = args.task

    bundled = args.task is None
    with contextlib.ExitStack() as stack:
        if bundled:
            path = stack.enter_context(_bundled_example())
        else:
            path = Path(args.task)
        _check_plot_target(args.plot, None if bundled else path)
        task = load_task(path)
        if bundled:
            task = task.replace(source=f"bundled example {BUNDLED_EXAMPLE}")
        task = task.replace(corrective=args.corrective or task.corrective)
        ctx["task"] = task.source
        limits.check_sample_count(task, args.max_samples)  # before any sampling
        show = (args.progress or _isatty(err)) and not args.quiet
        progress = _Progress(err, show)
        try:
            report = evaluate_path(task, progress=progress,
                                   stop_at_first_ambiguous=args.stop_at_first_ambiguous,
                                   max_samples=args.max_samples)
        except Exception as e:
            if classify_failure(e) == EXIT_INTERNAL:
                # name the configuration: the first one from here that fails exactly
                found = locate_failure(task, progress.done)
                if found is not None:
                    ctx["configuration"], ctx["velocity"] = found
            raise
        finally:
            progress.close()
    if args.plot:
        from .report.plot import plot_path

        _write_plot(plot_path, args.plot, report, task, args.plot)
    code = EXIT_OK if report.feasible else EXIT_NOT_FEASIBLE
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


def _explain_text(task, r, plot_note) -> str:
    from .report.path_report import format_tuple

    lines = [f"task: {task.name}" + (f" ({task.source})" if task.source else ""),
             f"configuration (x, y, theta) = {format_tuple(r.configuration)}",
             f"command (vx, vy, omega) = {format_tuple(r.velocity)}",
             f"class: {r.cls}; collision status: {r.collision}; "
             f"distinguishable: {'yes' if r.distinguishable else 'no'}"
             + ("" if r.identified is None else
                f"; contact state identified by the sensed force: {'yes' if r.identified else 'no'}")]
    if not r.contacts:
        lines.append("compatible basic contacts: none")
    else:
        lines.append(f"compatible basic contacts: {len(r.contacts)}")
        for i, cr in enumerate(r.contacts):
            m = cr.region
            lines.append(f"  [{i}] {cr.contact.describe()} ({cr.contact.kind})")
            lines.append(f"      motion region: {m.label} ({m.name})")
            if m.label == -1 and m.reason:
                lines.append(f"      why -1: {m.reason}")
            if m.witness:
                occ = m.occurs
                for j, (params, k) in enumerate(m.witness):
                    desc = ", ".join(f"{key} {val}" for key, val in params.as_dict().items())
                    lines.append(f"      witness: {desc} gives region {k}")
                    if occ is not None:
                        lines.append(f"        {occ[j]}")
                lines.append("      witness proven: the contact occurs in both parts (the "
                             "ambiguity is real)" if occ is not None else
                             "      witness not proven: the contact is not excluded in the two "
                             "parts, but no realization with it was found in both")
            if cr.corrective is None:
                lines.append("      error-corrective: not evaluated (the command is not in a "
                             "motion region)")
            else:
                ec = cr.corrective.as_json()
                word = {True: "yes", False: "no", None: "undetermined"}[ec]
                lines.append(f"      error-corrective: {word}")
                if ec is not True and cr.corrective.reason:
                    lines.append(f"      why: {cr.corrective.reason}")
    for j in (x for x in r.joint if x.occurs):
        names = ", ".join(f"[{_index_of(r, c)}]" for c in j.contacts)
        lines.append(f"joint motion of the contacts acting together {names}:")
        if j.modes is None:
            lines.append(f"      undetermined: {j.reason}")
        else:
            lines.append(f"      modes: {', '.join(j.modes)}")
            jam = {True: "yes (v = 0 although the command is not zero)", False: "no (it moves)",
                   None: "undetermined"}[j.jammed]
            lines.append(f"      jammed: {jam}")
            if j.velocity is not None:
                lines.append(f"      twist (vx, vy, omega) = {format_tuple(j.velocity)}")
    for why in r.reasons:
        lines.append(f"note: {why}")
    if plot_note:
        lines.append(plot_note)
    return "\n".join(lines)


def _index_of(r, contact) -> str:
    return next((str(i) for i, cr in enumerate(r.contacts) if cr.contact == contact), "?")


def _cmd_explain(args, out, err, ctx) -> int:
    from .evaluation.evaluate import evaluate_configuration
    from .report.path_report import FEASIBLE_CONFIGURATION_CLASSES, configuration_as_dict

    c = parse_triple(args.at, "--at", "X,Y,THETA")
    v = parse_triple(args.velocity, "--velocity", "VX,VY,OMEGA")
    _check_plot_target(args.plot, args.task)
    task = load_task(args.task)
    task = task.replace(corrective=args.corrective or task.corrective)
    ctx.update(task=task.source, configuration=c, velocity=v)
    r = evaluate_configuration(task, c, v)
    plot_note = None
    if args.plot:
        from .report.plot import plot_explain

        if r.contacts:
            if not 0 <= args.contact < len(r.contacts):
                raise UsageError(f"--contact: expected an index in 0..{len(r.contacts) - 1}, "
                                 f"got {args.contact}")
            contact = r.contacts[args.contact].contact
        else:
            contact = None
        title = f"{task.name}: {r.cls} at ({', '.join(format_number(x) for x in c)})"
        joint = [j for j in r.joint if j.occurs]
        panel = None
        if joint:  # the joint motion of the largest set acting together: title and panel
            j = max(joint, key=lambda x: len(x.contacts))
            note = "joint motion: " + (", ".join(j.modes) + {True: " (jammed)",
                                       False: " (moves)", None: ""}[j.jammed]
                                       if j.modes else "undetermined")
            title += "\n" + note
            panel = (j.contacts, note)
        _write_plot(plot_explain, args.plot, task, c, contact, v, args.plot, title=title,
                    joint=panel)
        plot_note = (f"plot of contact [{args.contact}] written to {args.plot}" if contact
                     else f"plot written to {args.plot} (no compatible contact)")
    if args.format == "json":
        d = configuration_as_dict(r)
        d["task"] = task.name
        d["source"] = task.source
        d["plot"] = args.plot
        json.dump(d, out, indent=1)
        out.write("\n")
    else:
        out.write(_explain_text(task, r, plot_note) + "\n")
    return EXIT_OK if r.cls in FEASIBLE_CONFIGURATION_CLASSES else EXIT_NOT_FEASIBLE


def _write_plot(fn, target, *args, **kwargs):
    """Run a plotting function; a file that cannot be written is the user's to fix."""
    try:
        fn(*args, **kwargs)
    except OSError as e:
        raise UsageError(f"--plot: cannot write {str(target)!r}: {e.strerror or e}") from None


def _split_debug(argv: list[str]) -> tuple[list[str], bool]:
    """Remove every ``--debug`` before a ``--`` (it is accepted anywhere)."""
    out, debug, rest = [], False, False
    for a in argv:
        if a == "--" :
            rest = True
        if a == "--debug" and not rest:
            debug = True
            continue
        out.append(a)
    return out, debug


def _write_line(stream, text: str) -> None:
    """One line on ``stream`` whatever the characters (lone surrogates, an ASCII-only
    stream): what cannot be encoded is written as a backslash escape."""
    enc = getattr(stream, "encoding", None) or "utf-8"
    try:
        text = text.encode(enc, "backslashreplace").decode(enc, "replace")
    except LookupError:
        text = text.encode("ascii", "backslashreplace").decode("ascii")
    stream.write(text + "\n")


def main(argv: list[str] | None = None) -> int:
    """Run the command line with ``argv`` (default ``sys.argv[1:]``); return the exit
    code: 0 feasible, 1 not feasible, 2 bad input or usage, 3 internal failure (a defect
    of pathval; see :mod:`pathval.failures`)."""
    argv = list(sys.argv[1:] if argv is None else argv)
    argv, debug = _split_debug(argv)
    parser = _build_parser()
    out, err = sys.stdout, sys.stderr
    try:
        args = parser.parse_args(_glue_value_options(argv))
    except SystemExit as e:  # argparse: --help/--version (0) or a usage error (2)
        return int(e.code) if isinstance(e.code, int) else EXIT_USAGE
    debug = debug or args.debug
    if args.command is None:
        err.write("pathval: error: a command is required (verify, margin, explain, simulate or plan; see "
                  "'pathval --help')\n")
        return EXIT_USAGE
    ctx: dict = {"task": getattr(args, "task", None)}
    try:
        if args.command == "verify":
            return _cmd_verify(args, out, err, ctx)
        if args.command == "margin":
            from .commands import cmd_margin

            return cmd_margin(args, out, err)
        if args.command == "simulate":
            from .simulation.command import cmd_simulate

            ctx["task"] = args.task
            return cmd_simulate(args, out, err, _check_plot_target, load_task, _write_plot)
        if args.command == "plan":
            from .planning.command import cmd_plan

            ctx["task"] = args.task
            return cmd_plan(args, out, err, _check_plot_target, load_task, _write_plot,
                            parse_triple)
        return _cmd_explain(args, out, err, ctx)
    except BrokenPipeError:
        # the reader of our output went away (e.g. `pathval verify --format json | head`)
        try:
            devnull = os.open(os.devnull, os.O_WRONLY)
            os.dup2(devnull, sys.stdout.fileno())
        except (OSError, ValueError):
            pass
        return EXIT_USAGE
    except KeyboardInterrupt:
        err.write("pathval: interrupted\n")
        return 130
    except Exception as e:  # noqa: BLE001 -- sorted into bad input / internal below
        if classify_failure(e) == EXIT_BAD_INPUT:
            msg = " ".join(str(e).split()) or type(e).__name__
            _write_line(err, f"pathval: error: {msg}")
            return EXIT_BAD_INPUT
        _write_line(err, "pathval: " + internal_failure_line(
            e, command=args.command, task=ctx.get("task"),
            configuration=ctx.get("configuration"), velocity=ctx.get("velocity")))
        if debug:
            _write_line(err, format_traceback(e).rstrip("\n"))
        return EXIT_INTERNAL


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
