"""Shared helpers of the proof scripts: record claims, exit non-zero if any failed."""
import sys

import sympy as sp

FAILED: list[str] = []


def claim(name: str, ok) -> None:
    """Record one claim; ``ok`` is anything with a truth value (a sympy boolean too)."""
    ok = bool(ok)
    print(("ok    " if ok else "FAIL  ") + name)
    if not ok:
        FAILED.append(name)


def zero(e) -> bool:
    """Is the expression identically zero (after expansion and simplification)?"""
    return sp.simplify(sp.expand(e)) == 0


def vzero(v) -> bool:
    return all(zero(e) for e in v)


def finish() -> None:
    """Exit with status 1 when a claim failed (call once, at the end of a script)."""
    if FAILED:
        print(f"{len(FAILED)} claim(s) failed: {FAILED}")
        sys.exit(1)
    print("all claims hold")
