"""orient2d: the exact orientation of three points, scalar and vectorised.

``sign((q - p) x (r - p))``, POSITIVE counter-clockwise (``docs/conventions.md``). Stages:
the float filter (Shewchuk's stage A, :data:`~.constants.ORIENT2D_ERRBOUND_A`), the
adaptive stage (:mod:`.adaptive`), the ball and the exact stage (:mod:`.stages`).
"""

from __future__ import annotations

import numpy as np

from ..errors import FilterRangeError
from ..signs import UNDETERMINED, Sign
from .adaptive import _o2d_adaptive, _o2d_adaptive_scalar
from .constants import _CHUNK, FLOAT_STAGE_TINY, ORIENT2D_ERRBOUND_A
from .parsing import _parse_array, _scalar_tuple
from .stages import (
    _ADAPT_ON,
    _FLOAT_ON,
    _NO_ROWS,
    _NP_EXPECT_MUL0,
    _P_1ULP,
    _P_3U2,
    _P_HALF,
    _P_M1ULP,
    _P_ONE,
    _P_TINY,
    _P_U2,
    StageCounts,
    _all_float,
    _arb_sign,
    _check_stats,
    _exact_sign,
    _numpy_env_ok,
    _python_env_ok,
    _require_floats,
    _run_batch,
    _scalar_later,
)

__all__ = ["orient2d", "orient2d_many", "orient2d_float_stage"]

def _o2d_value(px, py, qx, qy, rx, ry):
    """The orient2d expression, written once: evaluated on arb balls (ball stage) and on
    fmpq (exact stage)."""
    return (qx - px) * (ry - py) - (qy - py) * (rx - px)


def _o2d_ball(*v):
    return _arb_sign(_o2d_value(*v))


def _o2d_exact(*v):
    return _exact_sign(_o2d_value(*v))


def _o2d_float(px, py, qx, qy, rx, ry):
    """Float stage on Python floats: (sign or None, in_range). Exact op order of the proof."""
    a = qx - px
    b = ry - py
    c = qy - py
    d = rx - px
    L = a * b
    R = c * d
    D = L - R
    S = abs(L) + abs(R)
    T = ORIENT2D_ERRBOUND_A * S
    T = T + FLOAT_STAGE_TINY
    if D > T:
        return 1, True
    if -D > T:
        return -1, True
    # Exact-zero shortcut: fl(x - y) == 0 iff x == y, so a zero factor in each product
    # means AB = CD = 0 exactly (S == 0 excludes inf * 0 = nan from overflowed differences).
    if (a == 0.0 or b == 0.0) and (c == 0.0 or d == 0.0) and S == 0.0:
        return 0, True
    return None, (S - S == 0.0 and S > FLOAT_STAGE_TINY)


_SIGNS = (Sign.NEGATIVE, Sign.ZERO, Sign.POSITIVE)
_POS, _NEG = Sign.POSITIVE, Sign.NEGATIVE


_FAST_TYPES = frozenset((float, int))


def orient2d(p, q, r, *, stats: StageCounts | None = None) -> Sign:
    """Exact orientation of three points: ``sign((q - p) x (r - p))``.

    POSITIVE when p, q, r turn counter-clockwise (r left of the directed line p->q),
    NEGATIVE clockwise, ZERO collinear (``docs/conventions.md``). Guarantee: **exact**
    for the exact values of the inputs (floats by their binary value).

    Float and int coordinates take a fast path (the float filter on Python floats, no
    fmpq built); the adaptive stage C, the ball and the exact stage follow only when the
    filter cannot decide.

    Parameters
    ----------
    p, q, r : pairs of numbers accepted by :func:`~exactgeo.numbers.Q`
        (int, float, Fraction, fmpq, decimal or fraction string); tuples, lists or
        shape-(2,) arrays.
    stats : StageCounts, optional
        incremented by one in the stage that answered.

    Raises
    ------
    InvalidShapeError, InvalidNumberError
        for a point that is not a pair of finite numbers.

    Examples
    --------
    >>> orient2d((0, 0), (1, 0), (0, 1))
    <Sign.POSITIVE: 1>
    >>> orient2d((0, 0), ("1/3", "1/3"), (1, 1))
    <Sign.ZERO: 0>
    """
    coords = _float_coordinates(p, q, r)
    if coords is not None:
        s = _float_filter_fast(coords, stats)
        if s is not None:
            return s
    return _orient2d_staged(p, q, r, stats)


def _float_coordinates(p, q, r):
    """Fast-path step 1: the six coordinates as Python floats, or None.

    Only for tuples or lists of two floats, or of ints a float represents exactly (no
    fmpq built); any other input returns None and the general path parses and checks it.
    """
    tp, tq, tr = type(p), type(q), type(r)
    if not ((tp is tuple or tp is list) and (tq is tuple or tq is list) and (tr is tuple or tr is list)):
        return None
    try:
        px, py = p
        qx, qy = q
        rx, ry = r
    except ValueError:  # not pairs: the general path reports it
        return None
    if (type(px) is float and type(py) is float and type(qx) is float
            and type(qy) is float and type(rx) is float and type(ry) is float):
        return px, py, qx, qy, rx, ry
    t = _FAST_TYPES
    if not (type(px) in t and type(py) in t and type(qx) in t and type(qy) in t
            and type(rx) in t and type(ry) in t):
        return None
    try:
        fx = (float(px), float(py), float(qx), float(qy), float(rx), float(ry))
    except OverflowError:
        return None
    # int == float comparisons are exact: same values, or refuse
    if (fx[0] == px and fx[1] == py and fx[2] == qx and fx[3] == qy
            and fx[4] == rx and fx[5] == ry):
        return fx
    return None


def _float_filter_fast(coords, stats):
    """Fast-path step 2: the float stage of :func:`_o2d_float`, inlined (same operations,
    same order), behind the environment probes of :func:`~.stages._python_env_ok`, also
    inlined. POSITIVE or NEGATIVE when the bound proves the sign, else None (the general
    path then runs every stage from the start)."""
    if not (_FLOAT_ON.get() and _P_TINY * _P_HALF == _NP_EXPECT_MUL0
            and _P_ONE + _P_3U2 == _P_1ULP and -_P_ONE - _P_3U2 == _P_M1ULP
            and _P_ONE + _P_U2 == _P_ONE):
        return None
    px, py, qx, qy, rx, ry = coords
    a = qx - px
    b = ry - py
    c = qy - py
    d = rx - px
    L = a * b
    R = c * d
    D = L - R
    T = ORIENT2D_ERRBOUND_A * (abs(L) + abs(R)) + FLOAT_STAGE_TINY
    if D > T or -D > T:
        if stats is not None:
            _check_stats(stats, "orient2d")
            stats.float += 1
        return _POS if D > 0.0 else _NEG
    return None


def _orient2d_staged(p, q, r, stats) -> Sign:
    """The general path: parse and check the input, then the float stage with its
    exact-zero shortcut, the adaptive stage C, the ball and the exact stage, in order."""
    fname = "orient2d"
    _check_stats(stats, fname)
    vals = (
        _scalar_tuple(p, 2, "p", fname) + _scalar_tuple(q, 2, "q", fname) + _scalar_tuple(r, 2, "r", fname)
    )
    if _FLOAT_ON.get() and _all_float(vals) and _python_env_ok():
        s, _ = _o2d_float(*vals)
        if s is not None:
            if stats is not None:
                stats.float += 1
            return Sign(s)
        if _ADAPT_ON.get():
            s = _o2d_adaptive_scalar(vals)
            if s is not None:
                if stats is not None:
                    stats.adaptive += 1
                return _SIGNS[s + 1]
    return _scalar_later(vals, stats, _o2d_ball, _o2d_exact)

def orient2d_float_stage(p, q, r):
    """The orient2d float stage alone. **Certified**: a Sign or UNDETERMINED, never wrong.

    Requires every coordinate to be exactly a binary64 number (a float, or an int a
    float represents), else raises InvalidNumberError. Raises
    :class:`~exactgeo.errors.FilterRangeError` when the input is outside the stage's
    range: an intermediate overflowed (the magnitude ``S = |L| + |R|`` is not finite) or
    ``S <= FLOAT_STAGE_TINY`` (products too small to separate from underflow), unless
    the exact-zero shortcut applies (a zero coordinate difference in each product).
    Returns UNDETERMINED when in range but the bound cannot prove the sign.
    """
    fname = "orient2d_float_stage"
    vals = (
        _scalar_tuple(p, 2, "p", fname) + _scalar_tuple(q, 2, "q", fname) + _scalar_tuple(r, 2, "r", fname)
    )
    _require_floats(vals, fname, ("p[0]", "p[1]", "q[0]", "q[1]", "r[0]", "r[1]"))
    s, in_range = _o2d_float(*vals)
    if s is not None:
        return Sign(s)
    if not in_range:
        raise FilterRangeError(
            f"{fname}: outside the float stage's range (overflow, or products too small: "
            f"|L| + |R| must be finite and > 2^-1000); the ball and exact stages decide"
        )
    return UNDETERMINED


def _o2d_float_batch_points(P, Qp, R, n: int, out: np.ndarray):
    """Vectorised orient2d float stage over n rows of point arrays (each (n, 2) or (1, 2)).

    Writes the certain signs into ``out`` (int8) and returns the sorted indices of the
    rows it could not decide, and the rows with ``fl(|L| + |R|) == 0`` (the only ones
    the exact-zero shortcut can answer). Per chunk, first a semi-static test: with
    ``T_c = fl(fl(E * fl(m + m)) + TINY)``, ``m = |max| + |min|`` over the chunk's L and
    R values (so ``m >=`` every ``|L|``, ``|R|``), every row with ``|D| > T_c`` also passes its own test
    ``|D| > fl(fl(E * fl(|L| + |R|)) + TINY)`` (rounding is monotone and
    ``|L| + |R| <= m + m``), which is the proven one (proofs/float_bounds.py); the rows
    passing it are counted, and when some row of the chunk fails it (or a value is not
    finite, which fails every comparison), the per-row test decides the chunk. Same
    operations, in the same order, as the proof.
    """
    E, TINY = ORIENT2D_ERRBOUND_A, FLOAT_STAGE_TINY
    ch = min(_CHUNK, max(n, 1))
    u = np.empty((ch, 2))
    v = np.empty((ch, 2))
    LR = np.empty((2, ch))
    Db, Wb = np.empty(ch), np.empty(ch)
    pos = np.empty(ch, dtype=bool)
    neg = np.empty(ch, dtype=bool)
    bP, bQ, bR = P.shape[0] == 1, Qp.shape[0] == 1, R.shape[0] == 1
    undecided = []
    zeros = []
    u0, u1, v0, v1 = u[:, 0], u[:, 1], v[:, 0], v[:, 1]
    Lb, Rb = LR[0], LR[1]
    pos8, neg8 = pos.view(np.int8), neg.view(np.int8)
    mul, sub, gt, lt, cnz = np.multiply, np.subtract, np.greater, np.less, np.count_nonzero
    with np.errstate(all="ignore"):
        for s in range(0, n, ch):
            e = min(n, s + ch)
            m = e - s
            if m != ch:
                u, v, LR, Db, Wb, pos, neg = u[:m], v[:m], LR[:, :m], Db[:m], Wb[:m], pos[:m], neg[:m]
                u0, u1, v0, v1 = u[:, 0], u[:, 1], v[:, 0], v[:, 1]
                Lb, Rb = LR[0], LR[1]
                pos8, neg8 = pos.view(np.int8), neg.view(np.int8)
            Ps = P if bP else P[s:e]
            sub(Qp if bQ else Qp[s:e], Ps, out=u)  # (a, c) = (qx - px, qy - py)
            sub(R if bR else R[s:e], Ps, out=v)  # (d, b) = (rx - px, ry - py)
            mul(u0, v1, out=Lb)  # L = a b
            mul(u1, v0, out=Rb)  # R = c d
            sub(Lb, Rb, out=Db)  # D = L - R
            mx = abs(float(LR.max())) + abs(float(LR.min()))  # >= every |L|, |R| (nan stays nan)
            Tc = E * (mx + mx)
            Tc = Tc + TINY
            gt(Db, Tc, out=pos)
            lt(Db, -Tc, out=neg)
            o = out[s:e]
            sub(pos8, neg8, out=o)
            if cnz(o) == m:  # every row is +1 or -1: all passed (Tc > 0, nan fails both)
                continue
            # per-row test on this chunk
            np.greater(Db, 0.0, out=pos)
            np.less(Db, 0.0, out=neg)
            np.subtract(pos.view(np.int8), neg.view(np.int8), out=out[s:e])
            np.abs(Db, out=Wb)
            np.abs(Lb, out=Lb)
            np.abs(Rb, out=Rb)
            np.add(Lb, Rb, out=Lb)  # S = |L| + |R|
            np.equal(Lb, 0.0, out=neg)  # S == 0: candidates of the exact-zero shortcut
            if neg.any():
                zeros.append(np.flatnonzero(neg) + s)
            np.multiply(Lb, E, out=Lb)  # T = fl(E S)
            np.add(Lb, TINY, out=Lb)  # T' = fl(T + TINY)
            np.greater(Wb, Lb, out=pos)  # |D| > T'  (False for inf / nan)
            if not pos.all():
                undecided.append(np.flatnonzero(~pos) + s)
    if not undecided:
        return _NO_ROWS, _NO_ROWS
    return np.concatenate(undecided), (np.concatenate(zeros) if zeros else _NO_ROWS)


def _o2d_zero_shortcut(g) -> np.ndarray:
    """Exact-zero shortcut of the float stage on gathered columns: rows where a factor of
    each product is exactly 0 (fl(x - y) == 0 iff x == y), so the value is exactly 0."""
    with np.errstate(all="ignore"):
        a = g[2] - g[0]
        b = g[5] - g[1]
        c = g[3] - g[1]
        d = g[4] - g[0]
        return (((a == 0.0) | (b == 0.0)) & ((c == 0.0) | (d == 0.0))) & (np.abs(a * b) + np.abs(c * d) == 0.0)


def _gather_o2d(P, Qp, R, idx):
    """The six coordinate columns (px, py, qx, qy, rx, ry) of rows ``idx``, as arrays."""
    cols = []
    for A in (P, Qp, R):
        if A.shape[0] == 1:
            cols += [np.full(len(idx), A[0, 0]), np.full(len(idx), A[0, 1])]
        else:
            sub = A.take(idx, axis=0)  # much faster than A[idx] for (n, 2) arrays
            cols += [sub[:, 0], sub[:, 1]]
    return cols


def _o2d_batch(P, Qp, R, n, out):
    """Float filter then adaptive stage on float point arrays (each (n, 2) or (1, 2)).

    Returns ``(undecided, adaptive)``: the rows left for the ball and exact stages (out
    of the adaptive stage's range) and the rows the adaptive stage answered. The float
    filter's exact-zero shortcut counts as float stage.
    """
    und, zc = _o2d_float_batch_points(P, Qp, R, n, out)
    if len(und) == 0:
        return und, _NO_ROWS
    if len(zc):
        zc = np.intersect1d(zc, und, assume_unique=True)
        zc = zc[_o2d_zero_shortcut(_gather_o2d(P, Qp, R, zc))]
        if len(zc):
            out[zc] = 0
            und = np.setdiff1d(und, zc, assume_unique=True)
    if len(und) == 0:
        return und, _NO_ROWS
    cols = _gather_o2d(P, Qp, R, und)
    if len(und) == 0 or not _ADAPT_ON.get():
        return und, _NO_ROWS
    sg = np.empty(len(und), dtype=np.int8)
    done = _o2d_adaptive(cols, sg)
    ad = und[done]
    out[ad] = sg[done]
    return und[~done], ad


def _o2d_batch_args(args, n, out):
    P, Qa, R = args
    return _o2d_batch(P.f, Qa.f, R.f, n, out)


def _orient2d_float_points(P, Qp, R) -> np.ndarray:
    """Exact orient2d signs (int8) for finite float64 point arrays (each (n, 2) or (1, 2)).

    Internal (used by :mod:`exactgeo.hulls`): no parsing; the same stages as
    :func:`orient2d_many`.
    """
    n = max(P.shape[0], Qp.shape[0], R.shape[0])
    out = np.zeros(n, dtype=np.int8)
    if _FLOAT_ON.get() and _numpy_env_ok() and _python_env_ok():
        und, _ = _o2d_batch(P, Qp, R, n, out)
    else:
        und = np.arange(n)
    if len(und):
        cols = _gather_o2d(P, Qp, R, und)
        rows = np.column_stack(cols).tolist()
        for pos, vals in zip(und.tolist(), rows):
            out[pos] = _scalar_later(tuple(vals), None, _o2d_ball, _o2d_exact)
    return out


def orient2d_many(p, q, r, *, stats: StageCounts | None = None) -> np.ndarray:
    """Exact :func:`orient2d` of many point triples, vectorised.

    ``p``, ``q``, ``r``: arrays of shape (n, 2) -- float64 (or another real dtype) or
    object arrays / nested lists of numbers :func:`~exactgeo.numbers.Q` accepts; any of
    them may be a single point of shape (2,) (or (1, 2)), broadcast against the others.
    Returns an ``int8`` array of shape (n,) with +1 (counter-clockwise), -1, 0.
    Guarantee: **exact**, entry by entry, as :func:`orient2d`.

    Stages, all vectorised over whole arrays (no Python loop per row): the float filter
    (in cache-sized chunks); for the rows it refuses, the adaptive stage (error-free
    transformations: stage C with a proven bound, then an exact expansion), which
    answers every row whose coordinates are 0 or in :data:`ORIENT2D_ADAPTIVE_RANGE`.
    Only the remaining rows (coordinates beyond that range, or numbers that are not
    exactly binary64 values) go to the ball and exact stages, one Python call each.
    ``stats`` is incremented by the number of answers of each stage (they add up to n).

    Raises InvalidShapeError (wrong or non-broadcastable shapes, ragged lists) and
    InvalidNumberError (NaN, infinities, bools, strings that are not numbers), naming
    the argument and the row.

    Examples
    --------
    >>> import numpy as np
    >>> orient2d_many(np.zeros((3, 2)), (1.0, 0.0), [[0, 1], [2, 0], [0, -1]]).tolist()
    [1, 0, -1]
    """
    fname = "orient2d_many"
    _check_stats(stats, fname)
    args = (
        _parse_array(p, (2,), "p", fname),
        _parse_array(q, (2,), "q", fname),
        _parse_array(r, (2,), "r", fname),
    )
    return _run_batch(fname, args, stats, _o2d_batch_args, _o2d_ball, _o2d_exact)
