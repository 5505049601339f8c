"""The adaptive stage of orient2d: error-free transformations, exact without ``fmpq``.

Stage C (the rounded differences' exact products with first-order tails, a proven bound
:data:`~.constants.ORIENT2D_ERRBOUND_C`) and stage D (the exact sign of a nonoverlapping
expansion), on rows whose coordinates are 0 or in
:data:`~.constants.ORIENT2D_ADAPTIVE_RANGE` (or that an exact power-of-two scaling brings
into it). The operations and their order are the ones proved in
``proofs/adaptive_orient2d.py``.
"""

from __future__ import annotations

import numpy as np

from ..expansions import expansion_sign, expansion_sum, split, two_diff, two_product
from .constants import _ADAPT_CHUNK, ORIENT2D_ADAPTIVE_RANGE, ORIENT2D_ERRBOUND_C

__all__: list[str] = []

def _o2d_stage_c(px, py, qx, qy, rx, ry):
    """Adaptive stage C on floats or arrays in ORIENT2D_ADAPTIVE_RANGE: ``(det_C, T)``.

    The sign of ``det_C`` is the exact sign when ``|det_C| > T`` (proofs/adaptive_orient2d.py,
    "stage C"; the operations below, in this order, are the ones proved). Exact steps:
    the differences with their tails (two_diff), the products of the rounded differences
    (two_product), their difference (two_diff). Float steps: the tail products of first
    order; the second-order products ``at*bt``, ``ct*dt`` are left out (bounded).
    """
    a, at = two_diff(qx, px)
    b, bt = two_diff(ry, py)
    c, ct = two_diff(qy, py)
    d, dt = two_diff(rx, px)
    L, Lt = two_product(a, b)
    R, Rt = two_product(c, d)
    s1, s0 = two_diff(L, R)
    h1 = Lt - Rt
    h2 = a * bt + at * b
    h3 = c * dt + ct * d
    f = h2 - h3
    g = (s0 + h1) + f
    det = s1 + g
    T = ORIENT2D_ERRBOUND_C * (abs(L) + abs(R))
    return det, T


def _o2d_expansion_sign(px, py, qx, qy, rx, ry) -> np.ndarray:
    """Adaptive stage D: the exact sign (int8 array) from a nonoverlapping expansion.

    Arrays in ORIENT2D_ADAPTIVE_RANGE. With x - y = s + t exactly for each difference,
    det = (a + at)(b + bt) - (c + ct)(d + dt) is the sum of eight exact products
    (two_product: two components each), summed by expansion_sum into 16 components; rows
    whose four tails are 0 only need the first four (``ab - cd``). Exact.
    """
    a, at = two_diff(qx, px)
    b, bt = two_diff(ry, py)
    c, ct = two_diff(qy, py)
    d, dt = two_diff(rx, px)
    sa, sb, sc, sd = split(a), split(b), split(c), split(d)
    L, Lt = two_product(a, b, sa, sb)
    R, Rt = two_product(c, d, sc, sd)
    B = expansion_sum([Lt, L], [-Rt, -R])
    sign = expansion_sign(B)
    tails = (at != 0.0) | (bt != 0.0) | (ct != 0.0) | (dt != 0.0)
    if tails.any():
        k = np.flatnonzero(tails)
        a, b, c, d, at, bt, ct, dt = (x[k] for x in (a, b, c, d, at, bt, ct, dt))
        sa, sb, sc, sd = ((h[k], lo[k]) for h, lo in (sa, sb, sc, sd))
        sat, sbt, sct, sdt = split(at), split(bt), split(ct), split(dt)

        def prod(x, y, sx, sy, neg):
            p, e = two_product(x, y, sx, sy)
            return [-e, -p] if neg else [e, p]

        C1 = expansion_sum(prod(a, bt, sa, sbt, False), prod(c, dt, sc, sdt, True))
        C2 = expansion_sum(prod(at, b, sat, sb, False), prod(ct, d, sct, sd, True))
        D1 = expansion_sum(prod(at, bt, sat, sbt, False), prod(ct, dt, sct, sdt, True))
        Bk = [x[k] for x in B]
        total = expansion_sum(expansion_sum(Bk, C1), expansion_sum(C2, D1))
        sign[k] = expansion_sign(total)
    return sign


def _adaptive_in_range(*cols) -> np.ndarray:
    """Rows (bool array) whose coordinates are all 0 or in ORIENT2D_ADAPTIVE_RANGE."""
    lo, hi = ORIENT2D_ADAPTIVE_RANGE
    # fast check by reductions: every column's largest |x| <= hi, smallest non-zero >= lo
    fine = True
    for x in cols:
        ax = np.abs(x)
        if not (ax.max(initial=0.0) <= hi and ax.min(initial=np.inf, where=ax != 0.0) >= lo):
            fine = False
            break
    if fine:
        return np.ones(len(cols[0]), dtype=bool)
    ok = None
    for x in cols:
        ax = np.abs(x)
        r = (ax == 0.0) | ((ax >= lo) & (ax <= hi))
        ok = r if ok is None else (ok & r)
    return ok


#: Rows out of ORIENT2D_ADAPTIVE_RANGE are scaled by a power of two (one per row) so that
#: their largest coordinate magnitude lies in [2^389, 2^390): orient2d is homogeneous of
#: degree 2, so the sign is unchanged, and the scaled row is used only if it is in range
#: and no non-zero coordinate became 0 (then no scaled value is subnormal or was flushed,
#: so the scaling was exact).
_RESCALE_TOP = 390


def _rescale_rows(cols):
    """Each row of the six columns times 2^k(row) (exact where used, see _RESCALE_TOP)."""
    m = np.abs(cols[0])
    for x in cols[1:]:
        m = np.maximum(m, np.abs(x))
    _, e = np.frexp(m)  # m = f 2^e, 0.5 <= f < 1 (e = 0 for m = 0)
    k = _RESCALE_TOP - e
    return [np.ldexp(x, k) for x in cols]


def _o2d_adaptive(cols, out_signs: np.ndarray) -> np.ndarray:
    """The adaptive stage on gathered float columns (six 1-D arrays of one length k).

    Writes the exact sign of every row it answers into ``out_signs`` (int8, length k) and
    returns the bool mask of those rows: the rows in ORIENT2D_ADAPTIVE_RANGE, and the
    rows that a power-of-two scaling brings into it.
    """
    with np.errstate(all="ignore"):
        ok = _adaptive_in_range(*cols)
        if not ok.all():
            out_idx = np.flatnonzero(~ok)
            orig = [x[out_idx] for x in cols]
            scaled = _rescale_rows(orig)
            fixed = _adaptive_in_range(*scaled)
            for x, y in zip(orig, scaled):
                fixed &= (x == 0.0) == (y == 0.0)  # a non-zero flushed to 0 was not exact
            if fixed.any():
                cols = [x.copy() for x in cols]
                for x, y in zip(cols, scaled):
                    x[out_idx[fixed]] = y[fixed]
                ok[out_idx[fixed]] = True
        sel = None if ok.all() else np.flatnonzero(ok)
        c = cols if sel is None else [x[sel] for x in cols]
        k = len(c[0])
        if k == 0:
            return ok
        sgn = np.empty(k, dtype=np.int8)
        hard = []
        for s in range(0, k, _ADAPT_CHUNK):  # chunks: the ~80 temporaries stay in cache
            e = min(k, s + _ADAPT_CHUNK)
            det, T = _o2d_stage_c(*[x[s:e] for x in c])
            sgn[s:e] = np.sign(det)
            h = ~(np.abs(det) > T)
            if h.any():
                hard.append(np.flatnonzero(h) + s)
        if hard:
            h = np.concatenate(hard)
            sgn[h] = _o2d_expansion_sign(*[x[h] for x in c])
    if sel is None:
        out_signs[:] = sgn
    else:
        out_signs[sel] = sgn
    return ok


def _o2d_adaptive_scalar(vals):
    """Scalar stage C on six Python floats: a sign, or None (out of range / undecided)."""
    lo, hi = ORIENT2D_ADAPTIVE_RANGE
    for v in vals:
        av = abs(v)
        if not (av == 0.0 or lo <= av <= hi):
            return None
    det, T = _o2d_stage_c(*vals)
    if det > T:
        return 1
    if -det > T:
        return -1
    return None
