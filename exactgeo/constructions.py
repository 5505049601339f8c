"""Exact constructions: lines through points, meets and joins, segments and polygons.

Every function is exact (``fmpq`` arithmetic, no rounding) and raises
:class:`~exactgeo.errors.DegenerateError` when the construction has no answer (coincident
points, parallel lines where a finite point is required); none returns ``None``.
Conventions (``docs/conventions.md``): y up, CCW positive, the line through p then q has
its positive side on the left of p->q; formulas checked in ``proofs/lines.py``.
"""

from __future__ import annotations

import enum
import math

import numpy as np

from .errors import DegenerateError, InvalidShapeError
from .numbers import Q, fmpq
from .primitives import (
    HPoint,
    Line,
    _as_hpoint,
    _check_line,
    _cross3,
    _is_zero3,
    _orient,
    as_point,
)

__all__ = [
    "line_through",
    "meet",
    "join",
    "intersection_point",
    "SegmentIntersection",
    "segment_intersection",
    "is_simple_polygon",
    "signed_area2",
    "parallel_line_through",
    "perpendicular_line_through",
    "project_point_on_line",
]


def line_through(p, q) -> Line:
    """The line through ``p`` then ``q``: ``(p_y - q_y, q_x - p_x, p_x q_y - p_y q_x)``.

    Exact. Oriented p->q: its direction is ``q - p`` and its positive side is the left of
    p->q, so ``line_through(p, q).side(r) == orient2d(p, q, r)`` (``proofs/lines.py``).
    Raises :class:`DegenerateError` if ``p == q``.
    """
    px, py = as_point(p)
    qx, qy = as_point(q)
    if px == qx and py == qy:
        raise DegenerateError(f"line_through: the two points coincide at ({px}, {py})")
    return Line._raw(py - qy, qx - px, px * qy - py * qx)


def meet(l1: Line, l2: Line) -> HPoint:
    """The intersection of two lines as the signed point ``M = l1 x l2`` (cross product of
    the coefficient vectors). Exact.

    Sign convention: for every homogeneous point R, ``det[l1; l2; R] = M . R``. When the
    lines cross at a finite point, ``W = a1 b2 - a2 b1 = normal1 x normal2``, so M is the
    "+" point iff the direction of ``l2`` is counter-clockwise from that of ``l1`` (by an
    angle in (0, pi)); swapping the lines or reversing one of them gives the antipode.
    Parallel lines give a point at infinity (``W = 0``); a finite line and the line at
    infinity give the line's point at infinity. Raises :class:`DegenerateError` when the
    lines are the same line (up to any scale, either orientation).
    """
    _check_line(l1)
    _check_line(l2)
    m = _cross3(l1.coefficients, l2.coefficients)
    if _is_zero3(m):
        raise DegenerateError(f"meet: {l1!r} and {l2!r} are the same line")
    return HPoint._raw(*m)


def join(P, Q_) -> Line:
    """The line through two points as ``P x Q`` (cross product). Exact.

    ``P`` and ``Q_`` are :class:`HPoint` or affine pairs (taken as "+" points). For two "+"
    points at p and q the result is exactly ``line_through(p, q)``; in general, for every
    homogeneous point R, ``(P x Q) . R = det[P; Q; R]``, so R is on the positive side iff
    P, Q, R have positive signed orientation. Raises :class:`DegenerateError` when P and Q
    are the same projective point (including antipodes).
    """
    P = _as_hpoint(P)
    Q_ = _as_hpoint(Q_)
    c = _cross3(P.coordinates, Q_.coordinates)
    if _is_zero3(c):
        raise DegenerateError(f"join: {P!r} and {Q_!r} are the same projective point")
    return Line._raw(*c)


def intersection_point(l1: Line, l2: Line) -> tuple[fmpq, fmpq]:
    """The affine intersection point of two lines. Exact.

    Raises :class:`DegenerateError` when the lines are parallel (or one is the line at
    infinity) or identical."""
    m = meet(l1, l2)
    if m.W == 0:
        raise DegenerateError(f"intersection_point: {l1!r} and {l2!r} are parallel")
    return m.affine()


class SegmentIntersection(enum.Enum):
    """How two closed segments meet (exact classification).

    NONE: no common point. PROPER: they cross at a single point interior to both.
    TOUCHING: exactly one common point, which is an endpoint of at least one segment
    (includes collinear segments sharing only an endpoint). OVERLAP: collinear with a
    common part of positive length.
    """

    NONE = "none"
    PROPER = "proper"
    TOUCHING = "touching"
    OVERLAP = "overlap"


def _sgn(x) -> int:
    return (x > 0) - (x < 0)


def _on_closed_segment_collinear(a, b, p) -> bool:
    # p collinear with a, b (a != b): p within the bounding box of [a, b]
    return min(a[0], b[0]) <= p[0] <= max(a[0], b[0]) and min(a[1], b[1]) <= p[1] <= max(
        a[1], b[1]
    )


def _segment_intersection(p0, p1, q0, q1) -> SegmentIntersection:
    d1 = _sgn(_orient(q0, q1, p0))
    d2 = _sgn(_orient(q0, q1, p1))
    d3 = _sgn(_orient(p0, p1, q0))
    d4 = _sgn(_orient(p0, p1, q1))
    if d1 * d2 < 0 and d3 * d4 < 0:
        return SegmentIntersection.PROPER
    if d1 == 0 and d2 == 0:  # then d3 == d4 == 0 too: all four collinear
        # compare along the line lexicographically (x, then y): a total order on it
        a0, a1 = sorted((p0, p1))
        b0, b1 = sorted((q0, q1))
        lo = max(a0, b0)
        hi = min(a1, b1)
        if lo < hi:
            return SegmentIntersection.OVERLAP
        if lo == hi:
            return SegmentIntersection.TOUCHING
        return SegmentIntersection.NONE
    if d1 * d2 > 0 or d3 * d4 > 0:
        return SegmentIntersection.NONE
    # at least one endpoint lies on the other segment's line and no strict separation
    if d1 == 0 and _on_closed_segment_collinear(q0, q1, p0):
        return SegmentIntersection.TOUCHING
    if d2 == 0 and _on_closed_segment_collinear(q0, q1, p1):
        return SegmentIntersection.TOUCHING
    if d3 == 0 and _on_closed_segment_collinear(p0, p1, q0):
        return SegmentIntersection.TOUCHING
    if d4 == 0 and _on_closed_segment_collinear(p0, p1, q1):
        return SegmentIntersection.TOUCHING
    return SegmentIntersection.NONE


def segment_intersection(p0, p1, q0, q1) -> SegmentIntersection:
    """Exact classification of how the closed segments [p0, p1] and [q0, q1] meet.

    Exact (orientation signs computed in ``fmpq``). Raises :class:`DegenerateError` for a
    segment of zero length."""
    p0, p1, q0, q1 = as_point(p0), as_point(p1), as_point(q0), as_point(q1)
    if p0 == p1:
        raise DegenerateError(f"segment_intersection: segment [p0, p1] has zero length at {p0}")
    if q0 == q1:
        raise DegenerateError(f"segment_intersection: segment [q0, q1] has zero length at {q0}")
    return _segment_intersection(p0, p1, q0, q1)


def _as_polygon(vertices, who: str) -> list[tuple[fmpq, fmpq]]:
    try:
        pts = [as_point(v) for v in vertices]
    except TypeError:
        raise InvalidShapeError(f"{who}: expected a sequence of (x, y) vertices") from None
    if len(pts) < 3:
        raise InvalidShapeError(f"{who}: a polygon needs at least 3 vertices, got {len(pts)}")
    return pts


def signed_area2(vertices) -> fmpq:
    """Twice the signed area of the polygon (shoelace formula). Exact.

    Positive for a counter-clockwise polygon, negative for clockwise; for a self-
    intersecting polygon it is the winding-number-weighted area. Raises
    :class:`InvalidShapeError` for fewer than 3 vertices."""
    pts = _as_polygon(vertices, "signed_area2")
    n = len(pts)
    s = fmpq(0)
    for i in range(n):
        x0, y0 = pts[i]
        x1, y1 = pts[(i + 1) % n]
        s += x0 * y1 - x1 * y0
    return s


def _float_enclosure(x: fmpq) -> tuple[float, float]:
    """Floats lo <= x <= hi, verified exactly (lo/hi may be infinite)."""
    try:
        f = float(x)
    except OverflowError:
        return (-math.inf, math.inf)
    lo = float(np.nextafter(f, -math.inf))
    hi = float(np.nextafter(f, math.inf))
    # verify the enclosure exactly (float(x) may round either way)
    if math.isfinite(lo) and not (Q(lo) <= x):
        lo = -math.inf
    if math.isfinite(hi) and not (x <= Q(hi)):
        hi = math.inf
    return (lo, hi)


def is_simple_polygon(vertices) -> bool:
    """True iff the closed polygon with these vertices is simple. Exact.

    Simple means: no repeated vertex (hence no zero-length edge), adjacent edges meet
    only at their shared vertex (no fold-back onto each other), and non-adjacent edges
    do not meet at all. Orientation is not checked (see :func:`signed_area2`). Collinear
    consecutive edges that continue straight on are allowed. The test is O(n^2) in the
    worst case but pairs of edges whose (outward-rounded, exactly verified) float
    bounding boxes are disjoint are skipped, which makes ordinary 1000-vertex polygons
    fast. Raises :class:`InvalidShapeError` for fewer than 3 vertices.
    """
    pts = _as_polygon(vertices, "is_simple_polygon")
    n = len(pts)
    if len(set(pts)) != n:
        return False
    # adjacent edges e_i = (v_i, v_i+1) and e_i+1 = (v_i+1, v_i+2): they share v_i+1 and
    # meet elsewhere iff collinear and folding back
    for i in range(n):
        a, b, c = pts[i], pts[(i + 1) % n], pts[(i + 2) % n]
        if _orient(a, b, c) == 0:
            if (a[0] - b[0]) * (c[0] - b[0]) + (a[1] - b[1]) * (c[1] - b[1]) > 0:
                return False
    if n == 3:
        return True
    # non-adjacent pairs: bounding-box pruning in floats, then the exact test
    enc = [(_float_enclosure(x), _float_enclosure(y)) for (x, y) in pts]
    xl = np.array([e[0][0] for e in enc])
    xh = np.array([e[0][1] for e in enc])
    yl = np.array([e[1][0] for e in enc])
    yh = np.array([e[1][1] for e in enc])
    nxt = np.roll(np.arange(n), -1)
    exl, exh = np.minimum(xl, xl[nxt]), np.maximum(xh, xh[nxt])
    eyl, eyh = np.minimum(yl, yl[nxt]), np.maximum(yh, yh[nxt])
    block = 512
    idx = np.arange(n)
    for start in range(0, n, block):
        rows = idx[start : start + block]
        ov = (
            (exl[rows, None] <= exh[None, :])
            & (exl[None, :] <= exh[rows, None])
            & (eyl[rows, None] <= eyh[None, :])
            & (eyl[None, :] <= eyh[rows, None])
        )
        # keep j >= i + 2, and drop the adjacent pair (0, n - 1)
        ov &= idx[None, :] >= rows[:, None] + 2
        if start == 0:
            ov[0, n - 1] = False
        ii, jj = np.nonzero(ov)
        for i, j in zip((rows[ii]).tolist(), jj.tolist()):
            r = _segment_intersection(pts[i], pts[(i + 1) % n], pts[j], pts[(j + 1) % n])
            if r is not SegmentIntersection.NONE:
                return False
    return True


def parallel_line_through(l: Line, p) -> Line:
    """The line through ``p`` parallel to ``l`` with the same orientation (same normal
    ``(a, b)``). Exact. Raises :class:`DegenerateError` for the line at infinity."""
    _check_line(l)
    a, b = l.normal
    x, y = as_point(p)
    return Line._raw(a, b, -(a * x + b * y))


def perpendicular_line_through(l: Line, p) -> Line:
    """The line through ``p`` perpendicular to ``l``, directed along the normal of ``l``
    (so it crosses ``l`` from its negative to its positive side): coefficients
    ``(-b, a, b x - a y)``. Exact. Raises :class:`DegenerateError` for the line at
    infinity."""
    _check_line(l)
    a, b = l.normal
    x, y = as_point(p)
    return Line._raw(-b, a, b * x - a * y)


def project_point_on_line(p, l: Line) -> tuple[fmpq, fmpq]:
    """The orthogonal projection of ``p`` on ``l``: ``p - (l(p) / (a^2 + b^2)) (a, b)``.
    Exact. Raises :class:`DegenerateError` for the line at infinity."""
    _check_line(l)
    a, b = l.normal
    x, y = as_point(p)
    t = (a * x + b * y + l.c) / (a * a + b * b)
    return (x - t * a, y - t * b)
