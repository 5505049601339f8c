"""The value types of the command-line options, and the rewriting of ``argv``.

Every option value is checked here, once, with a one-line :class:`UsageError` (or argparse's
own one-line message) naming the option: strict integers (:func:`int_option`), positive
numbers (:func:`positive_float`), seconds (:func:`seconds`), exact triples
(:func:`parse_triple`), exact numbers (:func:`exact_option`) and lists of floats
(:func:`float_list`).
"""

from __future__ import annotations

import argparse
import math

from exactgeo import Q
from exactgeo.errors import ExactGeoError

from .. import limits
from .exits import UsageError

__all__ = ["preview", "int_option", "positive_float", "seconds", "parse_triple",
           "exact_option", "float_list", "add_parallel_options", "glue_value_options",
           "split_debug", "VALUE_OPTIONS"]

#: Options whose value may start with '-' (a negative number): ``--at -2,1,0`` is glued to
#: ``--at=-2,1,0`` so that argparse does not read the value as an option.
VALUE_OPTIONS = ("--at", "--velocity", "--goal", "--start", "--bounds")


def preview(text: str, limit: int = 60) -> str:
    """``text`` as a short ASCII literal for an error message."""
    r = ascii(text[: 2 * limit])
    return r if len(r) <= limit else r[: limit - 4] + "...'"


def int_option(option: str, minimum: int = 1):
    """An argparse type: ASCII digits only (int() would take any Unicode digit), at most
    18 of them, at least ``minimum``."""
    what = "a positive integer" if minimum == 1 else f"an integer >= {minimum}"

    def parse(text: str) -> int:
        t = text.strip(" \t")
        if not (t.isascii() and t.isdigit()) or len(t) > 18 or int(t) < minimum:
            raise argparse.ArgumentTypeError(
                f"expected {what} of at most 18 digits, got {preview(text)}")
        return int(t)
    parse.__name__ = option
    return parse


def positive_float(option: str):
    """An argparse type: a finite float > 0."""

    def parse(text):
        try:
            x = float(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"expected a positive number, got {text[:40]!r}")
        if not (math.isfinite(x) and x > 0):
            raise argparse.ArgumentTypeError(f"expected a positive number, got {text[:40]!r}")
        return x
    parse.__name__ = option
    return parse


def seconds(text):
    """An argparse type: seconds in (0, 86400]."""
    try:
        x = float(text)
    except ValueError:
        x = math.nan
    if not (math.isfinite(x) and 0 < x <= 86400):
        raise argparse.ArgumentTypeError(f"expected seconds in (0, 86400], got {text[:40]!r}")
    return x


def parse_triple(text: str, option: str, names: str) -> tuple:
    """Parse ``"a,b,c"`` into three exact rationals with :func:`exactgeo.Q` (so ``0.1``
    means 1/10 and ``1/3`` works). Raises :class:`UsageError` naming the option."""
    if len(text) > 3 * (limits.MAX_NUMBER_DIGITS + 20):
        raise UsageError(f"{option}: the value has {len(text)} characters, more than three "
                         f"numbers of at most {limits.MAX_NUMBER_DIGITS} digits need")
    parts = [p.strip(" \t") for p in text.split(",")]
    if len(parts) != 3 or any(p == "" for p in parts):
        raise UsageError(f"{option}: expected {names} (three numbers separated by commas), "
                         f"got {preview(text)}")
    out = []
    for name, p in zip(names.split(","), parts):
        try:
            out.append(Q(p))
        except ExactGeoError as e:
            raise UsageError(f"{option}: {name}: {e}") from None
    return tuple(out)


def exact_option(text, option):
    """One exact number (:func:`exactgeo.Q`), or :class:`UsageError` naming the option."""
    try:
        return Q(text)
    except ExactGeoError as e:
        raise UsageError(f"{option}: {e}") from None


def float_list(text, option, n):
    """``n`` finite floats separated by commas, or :class:`UsageError` naming the option."""
    parts = text.split(",")
    try:
        vals = [float(x) for x in parts]
    except ValueError:
        vals = []
    if len(vals) != n or not all(math.isfinite(v) for v in vals):
        raise UsageError(f"{option}: expected {n} numbers separated by commas, got {text[:60]!r}")
    return vals


def glue_value_options(argv: list[str]) -> list[str]:
    """``--at -2,1,0`` -> ``--at=-2,1,0`` (:data:`VALUE_OPTIONS`): argparse would read a
    value starting with '-' as an option."""
    out = []
    i = 0
    while i < len(argv):
        a = argv[i]
        if a in VALUE_OPTIONS and i + 1 < len(argv):
            out.append(f"{a}={argv[i + 1]}")
            i += 2
            continue
        out.append(a)
        i += 1
    return out


def split_debug(argv: list[str]) -> tuple[list[str], bool]:
    """Remove every ``--debug`` before a ``--`` (it is accepted anywhere)."""
    out, debug, rest = [], False, False
    for a in argv:
        if a == "--":
            rest = True
        if a == "--debug" and not rest:
            debug = True
            continue
        out.append(a)
    return out, debug


def add_parallel_options(p, note: str = "") -> None:
    """``--jobs`` and ``--scheduler`` (:func:`pathval.parallel.open_runner`) on parser ``p``."""
    p.add_argument("--jobs", type=int, default=None, metavar="N",
                   help="worker processes of the local Dask cluster (default: the number "
                        f"of cores; 1: no cluster, in this process){note}")
    p.add_argument("--scheduler", metavar="ADDRESS",
                   help="run on the existing Dask cluster at ADDRESS (tcp://host:port)"
                        f"{note}")
