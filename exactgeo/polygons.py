"""Certified polygon tests on interval arrays: point strictly inside, proper crossings.

Each test is written once over an interval-array arithmetic (:mod:`exactgeo.arithmetics`:
float or exact rational intervals, anything with ``+ − ×`` and ``sign()``) and answers in
Kleene int8 codes (1 TRUE, 0 UNDETERMINED, −1 FALSE; :mod:`exactgeo.floatintervals`).
Inputs broadcast as numpy arrays do, so one call tests many points against many polygons.
Guarantee: certified: a certain answer holds for every point of the input enclosures;
UNDETERMINED when the enclosures do not decide. Polygons are given by their vertex
coordinates along the last axis, in order (either orientation).

:func:`point_strictly_inside` is the scalar form over :class:`~exactgeo.intervals.Interval`
boxes, returning a :class:`~exactgeo.signs.Truth`.
"""

from __future__ import annotations

import numpy as np

from .exactarrays import ExactIntervalArray
from .signs import Truth

__all__ = [
    "points_strictly_inside",
    "segments_cross_properly",
    "point_strictly_inside",
]

_T, _U, _F = np.int8(1), np.int8(0), np.int8(-1)
_SU = 2  # undetermined sign code


def points_strictly_inside(ptx, pty, ax, ay, bx, by) -> np.ndarray:
    """Is each point strictly inside its polygon (even-odd rule, ray towards +x)?

    The polygon's edges run from ``(ax, ay)`` to ``(bx, by)`` along the last axis (edge k
    from vertex k to vertex k+1); the result drops that axis. The edges are examined in
    order: the first edge on which the point may lie, or whose test is undetermined,
    decides (FALSE on the boundary, UNDETERMINED when undecided); otherwise the crossing
    parity does. Kleene int8."""
    ex, ey = bx - ax, by - ay
    cr = ex * (pty - ay) - ey * (ptx - ax)
    scr = cr.sign()
    shape = scr.shape
    lo_ = (ptx - ax) * ex + (pty - ay) * ey
    hi_ = ex * ex + ey * ey
    s_lo = np.broadcast_to(lo_.sign(), shape)
    s_d = np.broadcast_to((lo_ - hi_).sign(), shape)
    zero = scr == 0
    col_und = zero & ((s_lo == _SU) | (s_d == _SU))
    col_bnd = zero & ~col_und & (s_lo >= 0) & (s_lo != _SU) & (s_d <= 0)
    ya = np.broadcast_to((ay - pty).sign(), shape)
    yb = np.broadcast_to((by - pty).sign(), shape)
    y_und = (ya == _SU) | (yb == _SU)
    ev_und = (scr == _SU) | col_und | (~col_bnd & y_und)
    ev = ev_und | col_bnd
    up = np.where(yb == 1, 1, -1)
    toggle = ((ya == 1) != (yb == 1)) & ((scr.astype(np.int16) * up) > 0) & ~ev
    first = np.argmax(ev, axis=-1)
    any_ev = ev.any(axis=-1)
    first_und = np.take_along_axis(ev_und, first[..., None], axis=-1)[..., 0]
    parity = (toggle.sum(axis=-1) % 2) == 1
    return np.where(any_ev, np.where(first_und, _U, _F),
                    np.where(parity, _T, _F)).astype(np.int8)


def segments_cross_properly(a0x, a0y, a1x, a1y, b0x, b0y, b1x, b1y) -> np.ndarray:
    """Do the open segments a0a1 and b0b1 cross at a single interior point (each strictly
    separates the other's endpoints)? Kleene int8, broadcast."""
    ux, uy = a1x - a0x, a1y - a0y
    wx, wy = b1x - b0x, b1y - b0y
    s0 = (ux * (b0y - a0y) - uy * (b0x - a0x)).sign()
    s1 = (ux * (b1y - a0y) - uy * (b1x - a0x)).sign()
    s2 = (wx * (a0y - b0y) - wy * (a0x - b0x)).sign()
    s3 = (wx * (a1y - b0y) - wy * (a1x - b0x)).sign()
    und = (s0 == _SU) | (s1 == _SU) | (s2 == _SU) | (s3 == _SU)
    cross = (s0.astype(np.int16) * s1 < 0) & (s2.astype(np.int16) * s3 < 0)
    return np.where(und, _U, np.where(cross, _T, _F)).astype(np.int8)


def _coords(boxes, k):
    return ExactIntervalArray.from_interval([b[k] for b in boxes])


def point_strictly_inside(pt, poly) -> Truth:
    """Scalar form of :func:`points_strictly_inside`: ``pt`` an (Interval, Interval) box,
    ``poly`` a sequence of such boxes. Certified, exact interval arithmetic."""
    px, py = _coords([pt], 0), _coords([pt], 1)
    vx, vy = _coords(poly, 0), _coords(poly, 1)
    n = len(poly)
    nxt = [(i + 1) % n for i in range(n)]
    r = points_strictly_inside(px, py, vx, vy, vx[nxt], vy[nxt])
    v = int(r)
    return Truth.TRUE if v > 0 else (Truth.FALSE if v < 0 else Truth.UNDETERMINED)
