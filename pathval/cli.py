"""The ``pathval`` command line: :func:`main`.

``pathval verify [TASK]`` evaluates a task's nominal path (paper §3.3) and prints a
summary or one JSON object; ``pathval explain TASK --at X,Y,THETA --velocity VX,VY,OMEGA``
shows, for one configuration and command, the compatible contacts, distinguishability,
and per contact the motion region and error-corrective answer with the reasons.
``pathval verify A.toml B.toml DIR ...`` verifies several tasks in parallel
(:mod:`pathval.batch`); ``pathval margin TASK`` finds how far the uncertainty bounds can be
scaled before the path fails (:mod:`pathval.margin`); ``pathval simulate`` and ``pathval
plan`` run the physics engine and the planner. Each command is one module of
:mod:`pathval.interface` (``cmd_verify``, ...), which also holds the parser, the options,
the exit codes, the progress line and the output files; this module only dispatches and
turns what escapes a command into one line and an exit code.

Exit codes (:mod:`pathval.interface.exits`): ``verify`` 0 when the path is feasible (free,
compliant or guarded), 1 when not (ambiguous or colliding), with several tasks the worst
of the tasks (3 internal failure > 2 > 1 > 0); ``explain`` 0 when the configuration is
feasible, 1 when not; ``margin`` the code ``verify`` gives the task as given; ``simulate``
0 every rollout succeeded, 1 some failed, 3 a DEFECT (a failed rollout of a path certified
free or compliant); ``plan`` 0 a certified path was written, 1 none found in time; 2 for
bad input or usage, including input beyond a documented limit (:mod:`pathval.limits`); 3
for an internal failure, a defect of pathval (:mod:`pathval.interface.failures`). Bad
input never gives a traceback: one line ``pathval: error: <message>`` on stderr. An
internal failure gives one line ``pathval: internal error ...`` naming the task and
configuration and how to report it; the traceback follows only with ``--debug``. Task
files are only read; a plot is never written over the task file.
"""

from __future__ import annotations

import os
import sys

from .interface.cmd_verify import BUNDLED_EXAMPLE
from .interface.exits import EXIT_BAD_INPUT, EXIT_INTERNAL, EXIT_INTERRUPTED, EXIT_USAGE
from .interface.exits import UsageError
from .interface.failures import classify_failure, format_traceback, internal_failure_line
from .interface.options import glue_value_options, parse_triple, split_debug
from .interface.parser import COMMANDS, build_parser

__all__ = ["main", "BUNDLED_EXAMPLE", "parse_triple", "UsageError", "EXIT_INTERNAL"]


def _write_line(stream, text: str) -> None:
    """One line on ``stream`` whatever the characters (lone surrogates, an ASCII-only
    stream): what cannot be encoded is written as a backslash escape."""
    enc = getattr(stream, "encoding", None) or "utf-8"
    try:
        text = text.encode(enc, "backslashreplace").decode(enc, "replace")
    except LookupError:
        text = text.encode("ascii", "backslashreplace").decode("ascii")
    stream.write(text + "\n")


def _silence_stdout() -> None:
    """The reader of our output went away (``pathval verify --format json | head``): send
    what is left to the null device."""
    try:
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
    except (OSError, ValueError):
        pass


def main(argv: list[str] | None = None) -> int:
    """Run the command line with ``argv`` (default ``sys.argv[1:]``); return the exit
    code: 0 feasible, 1 not feasible, 2 bad input or usage, 3 internal failure (a defect
    of pathval; see :mod:`pathval.interface.failures`)."""
    argv = list(sys.argv[1:] if argv is None else argv)
    argv, debug = split_debug(argv)
    parser = build_parser()
    out, err = sys.stdout, sys.stderr
    try:
        args = parser.parse_args(glue_value_options(argv))
    except SystemExit as e:  # argparse: --help/--version (0) or a usage error (2)
        return int(e.code) if isinstance(e.code, int) else EXIT_USAGE
    debug = debug or args.debug
    if args.command is None:
        err.write("pathval: error: a command is required (verify, margin, explain, simulate or plan; see "
                  "'pathval --help')\n")
        return EXIT_USAGE
    ctx: dict = {"task": getattr(args, "task", None)}
    try:
        return COMMANDS[args.command].run(args, out, err, ctx)
    except BrokenPipeError:
        _silence_stdout()
        return EXIT_USAGE
    except KeyboardInterrupt:
        err.write("pathval: interrupted\n")
        return EXIT_INTERRUPTED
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
