"""The argument parser of ``pathval``: one sub-parser per command module.

:data:`COMMANDS` maps each command to its module (``cmd_verify``, ``cmd_margin``,
``cmd_explain``, ``cmd_simulate``, ``cmd_plan``); each module has ``add_parser(sub)`` and
``run(args, out, err, ctx)``. :class:`Parser` exits with code 2 and one line on a usage
error.
"""

from __future__ import annotations

import argparse
from importlib import metadata

from .. import __version__
from . import cmd_explain, cmd_margin, cmd_plan, cmd_simulate, cmd_verify
from .exits import EXIT_USAGE

__all__ = ["COMMANDS", "Parser", "build_parser", "version"]

#: The commands, in the order of ``pathval --help``.
COMMANDS = {"verify": cmd_verify, "margin": cmd_margin, "explain": cmd_explain,
            "simulate": cmd_simulate, "plan": cmd_plan}


class Parser(argparse.ArgumentParser):
    """argparse with exit code 2 on usage errors (its default) and a one-line message (the
    usage is one ``--help`` away: bad input gives exactly one line on stderr)."""

    def error(self, message):
        msg = " ".join(message.split())
        self.exit(EXIT_USAGE, f"pathval: error: {msg} (see '{self.prog} --help')\n")


def version() -> str:
    """The installed distribution's version, else the package's ``__version__``."""
    try:
        return metadata.version("pathval")
    except Exception:  # not installed: fall back to the package attribute
        return __version__


def build_parser() -> argparse.ArgumentParser:
    """The parser of ``pathval`` with every command of :data:`COMMANDS`."""
    p = Parser(
        prog="pathval",
        description="Certified validation of planar compliant-motion paths under "
                    "uncertainty (Rosell, Suarez, Basanez).",
    )
    p.add_argument("--version", action="version", version=f"pathval {version()}")
    p.add_argument("--debug", action="store_true",
                   help="on an internal failure (exit code 3), also print the traceback "
                        "(accepted anywhere on the command line)")
    sub = p.add_subparsers(dest="command", metavar="COMMAND", parser_class=Parser)
    for module in COMMANDS.values():
        module.add_parser(sub)
    return p
