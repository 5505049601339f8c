"""side_of_line: the exact side of a point with respect to a line ``a x + b y + c = 0``.

``sign(a x + b y + c)``, POSITIVE on the side the normal ``(a, b)`` points to
(``docs/conventions.md``). Stages: the float filter
(:data:`~.constants.SIDE_OF_LINE_ERRBOUND_A`), the ball and the exact stage.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from ..errors import FilterRangeError
from ..signs import UNDETERMINED, Sign
from .constants import _CHUNK, FLOAT_STAGE_TINY, SIDE_OF_LINE_ERRBOUND_A
from .parsing import _parse_array, _scalar_tuple
from .stages import (
    _FLOAT_ON,
    _NO_ROWS,
    StageCounts,
    _all_float,
    _arb_sign,
    _check_stats,
    _exact_sign,
    _python_env_ok,
    _require_floats,
    _run_batch,
    _scalar_later,
)

__all__ = ["side_of_line", "side_of_line_many", "side_of_line_float_stage"]

def _sol_float(a, b, c, x, y):
    """side_of_line float stage on Python floats: (sign or None, in_range)."""
    P1 = a * x
    P2 = b * y
    s = P1 + P2
    D = s + c
    S = abs(P1) + abs(P2)
    S = S + abs(c)
    T = SIDE_OF_LINE_ERRBOUND_A * S
    T = T + FLOAT_STAGE_TINY
    if D > T:
        return 1, True
    if -D > T:
        return -1, True
    if (a == 0.0 or x == 0.0) and (b == 0.0 or y == 0.0) and c == 0.0 and S == 0.0:
        return 0, True
    return None, (S - S == 0.0 and S > FLOAT_STAGE_TINY)


def _sol_value(a, b, c, x, y):
    """The side_of_line expression, written once for the ball and the exact stage."""
    return a * x + b * y + c


def _sol_ball(*v):
    return _arb_sign(_sol_value(*v))


def _sol_exact(*v):
    return _exact_sign(_sol_value(*v))


def _line_tuple(line, fname, name="line"):
    if not isinstance(line, (np.ndarray, Sequence)) or isinstance(line, (str, bytes)):
        if all(hasattr(line, at) for at in ("a", "b", "c")):
            line = (line.a, line.b, line.c)
    return _scalar_tuple(line, 3, name, fname)


def side_of_line(line, point, *, stats: StageCounts | None = None) -> Sign:
    """Exact side of a point with respect to a line: ``sign(a x + b y + c)``.

    ``line`` is ``(a, b, c)`` meaning ``a x + b y + c = 0`` (a triple, or any object with
    attributes ``a``, ``b``, ``c``); ``point`` is ``(x, y)``. POSITIVE on the positive
    side (the normal ``(a, b)`` points to it), ZERO on the line (``docs/conventions.md``);
    for the line through p then q, ``side_of_line(line(p, q), r) == orient2d(p, q, r)``.
    Guarantee: **exact**.

    >>> side_of_line((0, 1, -1), (5, 2))   # y - 1 at y = 2
    <Sign.POSITIVE: 1>
    """
    fname = "side_of_line"
    _check_stats(stats, fname)
    vals = _line_tuple(line, fname) + _scalar_tuple(point, 2, "point", fname)
    if _FLOAT_ON.get() and _all_float(vals) and _python_env_ok():
        s, _ = _sol_float(*vals)
        if s is not None:
            if stats is not None:
                stats.float += 1
            return Sign(s)
    return _scalar_later(vals, stats, _sol_ball, _sol_exact)


def side_of_line_float_stage(line, point):
    """The side_of_line float stage alone. **Certified**: a Sign or UNDETERMINED.

    Binary64 inputs only (else InvalidNumberError). Raises FilterRangeError when
    ``S = |ax| + |by| + |c|`` is not finite (overflow) or is at most FLOAT_STAGE_TINY,
    unless the value is exactly 0 by a zero factor in each product and ``c == 0``.
    """
    fname = "side_of_line_float_stage"
    vals = _line_tuple(line, fname) + _scalar_tuple(point, 2, "point", fname)
    _require_floats(vals, fname, ("line.a", "line.b", "line.c", "point[0]", "point[1]"))
    s, in_range = _sol_float(*vals)
    if s is not None:
        return Sign(s)
    if not in_range:
        raise FilterRangeError(
            f"{fname}: outside the float stage's range (overflow, or |ax| + |by| + |c| <= 2^-1000)"
        )
    return UNDETERMINED


def _sol_float_batch(args, n, out):
    return _sol_float_rows(args, n, out), _NO_ROWS


def _sol_float_rows(args, n, out):
    Lz, Pt = args
    cols = (Lz.col(0), Lz.col(1), Lz.col(2), Pt.col(0), Pt.col(1))
    arrs = [isinstance(x, np.ndarray) for x in cols]
    E, TINY = SIDE_OF_LINE_ERRBOUND_A, FLOAT_STAGE_TINY
    undecided = []
    with np.errstate(all="ignore"):
        for s in range(0, n, _CHUNK):
            e = min(n, s + _CHUNK)
            a, b, c, x, y = (v[s:e] if isa else v for v, isa in zip(cols, arrs))
            P1 = a * x
            P2 = b * y
            D = (P1 + P2) + c
            S = (np.abs(P1) + np.abs(P2)) + np.abs(c)
            T = E * S
            T = T + TINY
            ok = np.broadcast_to(np.abs(D) > T, (e - s,))
            out[s:e] = np.broadcast_to(np.sign(D), (e - s,)).astype(np.int8)
            zero = ((a == 0.0) | (x == 0.0)) & ((b == 0.0) | (y == 0.0)) & (c == 0.0) & (S == 0.0)
            zero = np.broadcast_to(zero, (e - s,))
            out[s:e][zero] = 0
            ok = ok | zero
            if not ok.all():
                undecided.append(np.flatnonzero(~ok) + s)
    return np.concatenate(undecided) if undecided else np.empty(0, dtype=np.intp)


def _parse_lines(lines, fname):
    if not isinstance(lines, (np.ndarray, Sequence)) or isinstance(lines, (str, bytes)):
        if all(hasattr(lines, at) for at in ("a", "b", "c")):
            lines = (lines.a, lines.b, lines.c)
    elif (
        not isinstance(lines, np.ndarray)
        and len(lines) > 0
        and all(hasattr(lines[0], at) for at in ("a", "b", "c"))
        and not isinstance(lines[0], (np.ndarray, Sequence))
    ):
        lines = [(ln.a, ln.b, ln.c) if hasattr(ln, "a") else ln for ln in lines]
    return _parse_array(lines, (3,), "lines", fname)


def side_of_line_many(lines, points, *, stats: StageCounts | None = None) -> np.ndarray:
    """Exact :func:`side_of_line` for arrays: ``lines`` (n, 3), ``points`` (n, 2).

    Either may be a single row ((3,) / (2,)) broadcast against the other; ``lines`` may
    also be a sequence of objects with attributes a, b, c. Returns ``int8`` signs of
    ``a x + b y + c`` (+1 on the positive side). Guarantee: **exact**; the float stage is
    vectorised, undecided rows go to the ball and exact stages (``stats`` counts them).
    """
    fname = "side_of_line_many"
    _check_stats(stats, fname)
    args = (_parse_lines(lines, fname), _parse_array(points, (2,), "points", fname))
    return _run_batch(fname, args, stats, _sol_float_batch, _sol_ball, _sol_exact)


# ============================================================================= det3
