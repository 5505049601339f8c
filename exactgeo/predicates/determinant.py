"""det3_sign: the exact sign of a 3x3 determinant, scalar and vectorised.

Cofactor expansion along the first row; the float filter
(:data:`~.constants.DET3_ERRBOUND_A`, on :data:`~.constants.DET3_ENTRY_RANGE`), then the
ball stage and the exact stage (``fmpq_mat.det``).
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from flint import fmpq_mat

from ..errors import FilterRangeError, InvalidShapeError
from ..signs import UNDETERMINED, Sign
from .constants import DET3_ENTRY_RANGE, DET3_ERRBOUND_A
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

__all__ = ["det3_sign", "det3_sign_many", "det3_float_stage"]

def _det3_in_range(m) -> bool:
    lo, hi = DET3_ENTRY_RANGE
    for v in m:
        av = abs(v)
        if not (av == 0.0 or (lo <= av <= hi)):
            return False
    return True


def _det3_float(m00, m01, m02, m10, m11, m12, m20, m21, m22):
    """det3 float stage on Python floats in DET3_ENTRY_RANGE: sign or None."""
    p1 = m11 * m22
    p2 = m12 * m21
    d1 = p1 - p2
    t1 = m00 * d1
    p3 = m10 * m22
    p4 = m12 * m20
    d2 = p3 - p4
    t2 = m01 * d2
    p5 = m10 * m21
    p6 = m11 * m20
    d3 = p5 - p6
    t3 = m02 * d3
    s = t1 - t2
    D = s + t3
    w1 = abs(m00) * (abs(p1) + abs(p2))
    w2 = abs(m01) * (abs(p3) + abs(p4))
    w3 = abs(m02) * (abs(p5) + abs(p6))
    S = w1 + w2
    S = S + w3
    T = DET3_ERRBOUND_A * S
    if D > T:
        return 1
    if -D > T:
        return -1
    if S == 0.0:  # no underflow in range: every term m0i * Mi is exactly 0
        return 0
    return None


def _det3_ball(*m):
    m00, m01, m02, m10, m11, m12, m20, m21, m22 = m
    v = m00 * (m11 * m22 - m12 * m21) - m01 * (m10 * m22 - m12 * m20) + m02 * (m10 * m21 - m11 * m20)
    return _arb_sign(v)


def _det3_exact(*m):
    return _exact_sign(fmpq_mat(3, 3, list(m)).det())


def _matrix_tuple(mtx, fname):
    if isinstance(mtx, np.ndarray):
        if mtx.shape != (3, 3):
            raise InvalidShapeError(f"{fname}: argument 'm' must have shape (3, 3), got shape {mtx.shape}")
        rows = list(mtx)
    elif isinstance(mtx, Sequence) and not isinstance(mtx, (str, bytes)):
        rows = list(mtx)
    else:
        raise InvalidShapeError(f"{fname}: argument 'm' must be a 3x3 matrix, got {type(mtx).__name__}")
    if len(rows) != 3:
        raise InvalidShapeError(f"{fname}: argument 'm' must have 3 rows, got {len(rows)}")
    vals = ()
    for i, row in enumerate(rows):
        vals += _scalar_tuple(row, 3, f"m[{i}]", fname)
    return vals


def det3_sign(m, *, stats: StageCounts | None = None) -> Sign:
    """Exact sign of the determinant of a 3x3 matrix.

    ``m``: 3 rows of 3 numbers (nested sequences or a (3, 3) array) accepted by
    :func:`~exactgeo.numbers.Q`. Guarantee: **exact**. With rows ``(x, y, 1)`` of three
    points it equals :func:`orient2d` (``docs/conventions.md``, homogeneous points).

    >>> det3_sign([[0, 0, 1], [1, 0, 1], [0, 1, 1]])
    <Sign.POSITIVE: 1>
    """
    fname = "det3_sign"
    _check_stats(stats, fname)
    vals = _matrix_tuple(m, fname)
    if _FLOAT_ON.get() and _all_float(vals) and _python_env_ok() and _det3_in_range(vals):
        s = _det3_float(*vals)
        if s is not None:
            if stats is not None:
                stats.float += 1
            return Sign(s)
    return _scalar_later(vals, stats, _det3_ball, _det3_exact)


def det3_float_stage(m):
    """The det3 float stage alone. **Certified**: a Sign or UNDETERMINED, never wrong.

    Binary64 entries only (else InvalidNumberError); raises FilterRangeError unless every
    entry is 0 or has magnitude in :data:`DET3_ENTRY_RANGE`.
    """
    fname = "det3_float_stage"
    vals = _matrix_tuple(m, fname)
    _require_floats(vals, fname, [f"m[{i}][{j}]" for i in range(3) for j in range(3)])
    if not _det3_in_range(vals):
        raise FilterRangeError(
            f"{fname}: every entry must be 0 or have magnitude in [2^-300, 2^300] for the float stage"
        )
    s = _det3_float(*vals)
    return UNDETERMINED if s is None else Sign(s)


def _det3_float_batch(args, n, out):
    return _det3_float_rows(args, out), _NO_ROWS


def _det3_float_rows(args, out):
    (A,) = args
    F = A.f
    lo, hi = DET3_ENTRY_RANGE
    with np.errstate(all="ignore"):
        absF = np.abs(F)
        in_range = (((absF >= lo) | (absF == 0.0)) & (absF <= hi)).all(axis=1)
        m00, m01, m02, m10, m11, m12, m20, m21, m22 = (F[:, j] for j in range(9))
        p1 = m11 * m22
        p2 = m12 * m21
        t1 = m00 * (p1 - p2)
        p3 = m10 * m22
        p4 = m12 * m20
        t2 = m01 * (p3 - p4)
        p5 = m10 * m21
        p6 = m11 * m20
        t3 = m02 * (p5 - p6)
        D = (t1 - t2) + t3
        w1 = np.abs(m00) * (np.abs(p1) + np.abs(p2))
        w2 = np.abs(m01) * (np.abs(p3) + np.abs(p4))
        w3 = np.abs(m02) * (np.abs(p5) + np.abs(p6))
        S = (w1 + w2) + w3
        T = DET3_ERRBOUND_A * S
        ok = (np.abs(D) > T) & in_range
        out[:] = np.sign(D).astype(np.int8)
        zero = in_range & (S == 0.0)
        out[zero] = 0
        ok |= zero
    return np.flatnonzero(~ok)


def det3_sign_many(a, *, stats: StageCounts | None = None) -> np.ndarray:
    """Exact :func:`det3_sign` of an array of shape (n, 3, 3) (or one (3, 3) matrix).

    Float64 arrays or object arrays / nested lists of exact numbers. Returns ``int8``
    signs. Guarantee: **exact**; the float stage (range check and bound) is vectorised,
    undecided matrices go to the ball and exact stages (``stats`` counts them).
    """
    fname = "det3_sign_many"
    _check_stats(stats, fname)
    if isinstance(a, np.ndarray) and a.shape == (3, 3):
        a = a.reshape(1, 3, 3)
    args = (_parse_array(a, (3, 3), "a", fname),)
    return _run_batch(fname, args, stats, _det3_float_batch, _det3_ball, _det3_exact)
