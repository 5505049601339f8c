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

Simplicity of exact polygons: :func:`simplicity_violation` gives None for a simple polygon,
else the reason (the first pair of edges that meet, and how: :func:`segments_meet`), and
:func:`simplicity_violation_under_tolerance` the first pair that could meet when every
vertex moves within a tolerance. Exact (``orient2d``).
"""

from __future__ import annotations

import math

import numpy as np
from flint import fmpq

from .exactarrays import ExactIntervalArray
from .floatintervals import fmpq_to_float_down, fmpq_to_float_up
from .predicates import orient2d
from .signs import Truth

__all__ = [
    "points_strictly_inside",
    "segments_cross_properly",
    "point_strictly_inside",
    "segments_meet",
    "simplicity_violation",
    "simplicity_violation_under_tolerance",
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


# --------------------------------------------------------------------------- simplicity
def _o(p, q, r) -> int:
    return int(orient2d(p, q, r))


def _in_box(p, q, r) -> bool:
    """r in the bounding box of segment pq (used only when p, q, r are collinear)."""
    return min(p[0], q[0]) <= r[0] <= max(p[0], q[0]) and min(p[1], q[1]) <= r[1] <= max(p[1], q[1])


def segments_meet(a, b, c, d) -> str | None:
    """How closed segments ab and cd meet, exactly: "crosses" (a proper crossing),
    "overlaps" (collinear, sharing more than a point), "touches" (any other common point)
    or None (disjoint)."""
    d1, d2 = _o(c, d, a), _o(c, d, b)
    d3, d4 = _o(a, b, c), _o(a, b, d)
    if d1 * d2 < 0 and d3 * d4 < 0:
        return "crosses"
    if d1 == d2 == d3 == d4 == 0:
        # collinear: compare the parameter ranges along the dominant axis
        ax = 0 if a[0] != b[0] else 1
        lo1, hi1 = sorted((a[ax], b[ax]))
        lo2, hi2 = sorted((c[ax], d[ax]))
        lo, hi = max(lo1, lo2), min(hi1, hi2)
        if lo < hi:
            return "overlaps"
        return "touches" if lo == hi else None
    if (
        (d1 == 0 and _in_box(c, d, a))
        or (d2 == 0 and _in_box(c, d, b))
        or (d3 == 0 and _in_box(a, b, c))
        or (d4 == 0 and _in_box(a, b, d))
    ):
        return "touches"
    return None


class _BoxPartners:
    """For closed boxes ``(x0, x1, y0, y1)`` (exact), the boxes that may overlap box a,
    found on outward-rounded float copies (a superset of the exact overlaps: a box left out
    certainly does not overlap). :meth:`after` gives those with index > a, ascending, so
    that a caller walking a = 0, 1, ... meets the pairs in lexicographic order and can stop
    at the first bad one.

    Cost: a sort, then per box a window of the x-sorted boxes no wider than the widest
    "short" box (numpy comparisons); boxes much wider than the median ("long" ones) are
    compared with all boxes once. Near-linear for polygons whose edges have comparable
    sizes; the worst case (many long edges) is quadratic in vectorised comparisons (the
    loader bounds the vertex count: ``pathval.limits.MAX_POLYGON_VERTICES``).
    """

    def __init__(self, boxes):
        n = len(boxes)
        self.x0 = np.array([fmpq_to_float_down(b[0]) for b in boxes], dtype=np.float64)
        self.x1 = np.array([fmpq_to_float_up(b[1]) for b in boxes], dtype=np.float64)
        self.y0 = np.array([fmpq_to_float_down(b[2]) for b in boxes], dtype=np.float64)
        self.y1 = np.array([fmpq_to_float_up(b[3]) for b in boxes], dtype=np.float64)
        with np.errstate(invalid="ignore", over="ignore"):
            w = self.x1 - self.x0
        med = float(np.median(w)) if n else 0.0
        thr = 4.0 * med if math.isfinite(med) and med > 0 else math.inf
        self.long = ~(w <= thr)  # NaN/inf widths count as long
        self.order = np.argsort(self.x0, kind="stable")
        self.sx0 = self.x0[self.order]
        short_w = w[~self.long]
        # padded: w is a rounded float difference; the window must not lose a box to it
        self.w_short = float(short_w.max()) * (1 + 2.0**-40) + 1e-300 if short_w.size else 0.0
        self.long_partners: dict[int, object] = {}
        self.long_of: dict[int, list[int]] = {}
        for lg in np.flatnonzero(self.long):
            lg = int(lg)
            js = np.flatnonzero(self._overlaps(lg, slice(None)))
            self.long_partners[lg] = js
            for j in js:
                self.long_of.setdefault(int(j), []).append(lg)

    def _overlaps(self, a, idx):
        return ((self.x0[idx] <= self.x1[a]) & (self.x1[idx] >= self.x0[a])
                & (self.y0[idx] <= self.y1[a]) & (self.y1[idx] >= self.y0[a]))

    def after(self, a: int) -> list[int]:
        if self.long[a]:
            js = self.long_partners[a]
        else:
            key = float(self.x0[a]) - self.w_short
            key -= abs(key) * 2.0**-40 + 1e-300  # rounded down, with room to spare
            lo = int(np.searchsorted(self.sx0, key, side="left"))
            hi = int(np.searchsorted(self.sx0, self.x1[a], side="right"))
            cand = self.order[lo:hi]
            cand = cand[~self.long[cand]]
            js = cand[self._overlaps(a, cand)]
            extra = self.long_of.get(a)
            if extra:
                js = np.concatenate([js, np.array(extra, dtype=js.dtype)])
        js = np.unique(js[js > a])
        return js.tolist()


def simplicity_violation(pts) -> tuple[int, int, str] | None:
    """The lexicographically first pair of edges (i < j) that violates simplicity, with how
    they meet, or None when the polygon is simple. Exact (orient2d) on the candidate pairs
    whose bounding boxes may overlap (:class:`_BoxPartners`), walked in lexicographic order
    so that the first bad pair ends the search. Assumes >= 3 pairwise distinct vertices.

    Adjacent edges (sharing vertex s) may only meet at s: they violate simplicity exactly
    when collinear and pointing the same way from s ("overlaps"). Other edge pairs must be
    disjoint.
    """
    n = len(pts)
    edges = [(pts[j], pts[(j + 1) % n]) for j in range(n)]
    boxes = [
        (min(p[0], q[0]), max(p[0], q[0]), min(p[1], q[1]), max(p[1], q[1])) for p, q in edges
    ]
    partners = _BoxPartners(boxes)
    for a in range(n):
        for b in partners.after(a):
            if b == a + 1 or (a == 0 and b == n - 1):
                # adjacent: shared vertex s, other ends u (of one edge) and w (of the other)
                if b == a + 1:
                    s, u, w = pts[b], pts[a], pts[(b + 1) % n]
                else:  # edges n-1 and 0 share vertex 0
                    s, u, w = pts[0], pts[n - 1], pts[1]
                if _o(u, s, w) == 0:
                    dot = (u[0] - s[0]) * (w[0] - s[0]) + (u[1] - s[1]) * (w[1] - s[1])
                    if dot > 0:
                        return (a, b, "overlaps")
                continue
            how = segments_meet(*edges[a], *edges[b])
            if how is not None:
                return (a, b, how)
    return None


def _seg_dist2(p, q, r) -> fmpq:
    """Squared distance from point r to segment pq (p != q), exact."""
    dx, dy = q[0] - p[0], q[1] - p[1]
    t = ((r[0] - p[0]) * dx + (r[1] - p[1]) * dy) / (dx * dx + dy * dy)
    t = max(fmpq(0), min(fmpq(1), t))
    ex, ey = p[0] + t * dx - r[0], p[1] + t * dy - r[1]
    return ex * ex + ey * ey


def simplicity_violation_under_tolerance(pts, tol) -> tuple[int, int, str] | None:
    """The first pair of edges (i < j) of a simple polygon that could touch or cross when
    every vertex moves anywhere within distance ``tol`` (source (a)), or None when every
    such realization stays simple. Exact, sufficient conditions:

    * non-adjacent edges at distance > 2·tol stay disjoint (each moved edge lies within
      tol of its nominal edge: a point λp' + (1−λ)q' differs from λp + (1−λ)q by at most
      λ|e_p| + (1−λ)|e_q| <= tol);
    * adjacent edges s→u, s→w can only meet away from s when u', s', w' become collinear
      with u', w' on the same side of s'. With A = u − s, B = w − s and |u' − s' − A|,
      |w' − s' − B| <= 2·tol, cross and dot move by at most
      2·tol·(|A| + |B|) + 4·tol² <= 2·tol·sqrt(2(|A|² + |B|²)) + 4·tol²; excluded when
      |cross(A, B)| or −dot(A, B) exceeds that bound (compared squared, exactly;
      ``proofs/tolerance_simplicity.py``).

    Also refused (reported as the pair of the edge with its neighbour): an edge whose
    extents in x and in y are both <= 2·tol, which the contact enclosures could not tell
    from a point.

    The pairs are walked in lexicographic order (:class:`_BoxPartners` on the boxes grown
    by tol), so that the first bad pair ends the search.
    """
    if tol == 0:
        return None
    n = len(pts)
    edges = [(pts[j], pts[(j + 1) % n]) for j in range(n)]
    lim = 4 * tol * tol
    boxes = [(min(p[0], q[0]) - tol, max(p[0], q[0]) + tol, min(p[1], q[1]) - tol,
              max(p[1], q[1]) + tol) for p, q in edges]
    two_tol = 2 * tol

    def clear(x, aa, bb):
        # x > 2 tol (|A| + |B|) + 4 tol^2 follows from x - 4 tol^2 > 0 and
        # (x - 4 tol^2)^2 > 8 tol^2 (|A|^2 + |B|^2)
        m = x - 4 * tol * tol
        return m > 0 and m * m > 8 * tol * tol * (aa + bb)

    def corner_bad(s_i) -> bool:  # edge s_i-1 (u -> s) and edge s_i (s -> w)
        s, u, w = pts[s_i], pts[s_i - 1], pts[(s_i + 1) % n]
        A = (u[0] - s[0], u[1] - s[1])
        B = (w[0] - s[0], w[1] - s[1])
        cross = A[0] * B[1] - A[1] * B[0]
        dot = A[0] * B[0] + A[1] * B[1]
        aa, bb = A[0] * A[0] + A[1] * A[1], B[0] * B[0] + B[1] * B[1]
        return not (clear(abs(cross), aa, bb) or clear(-dot, aa, bb))

    def too_short(j) -> bool:
        p, q = edges[j]
        return abs(q[0] - p[0]) <= two_tol and abs(q[1] - p[1]) <= two_tol

    corner_msg = "meet at a corner too sharp for it (they may fold onto each other)"
    short_msg = "meet at an edge too short for it (edge {} may shrink to a point)"
    partners = _BoxPartners(boxes)
    for a in range(n):
        for b in partners.after(a):
            if b == a + 1 or (a == 0 and b == n - 1):
                s_i = b if b == a + 1 else 0
                if corner_bad(s_i):
                    return (a, b, corner_msg)
                short = a if too_short(a) else (b if too_short(b) else None)
                if short is not None:
                    return (a, b, short_msg.format(short))
                continue
            (p, q), (r, t) = edges[a], edges[b]
            d2 = min(_seg_dist2(p, q, r), _seg_dist2(p, q, t), _seg_dist2(r, t, p),
                     _seg_dist2(r, t, q))
            if d2 <= lim:
                return (a, b, "come within twice the tolerance of each other")
    return None
