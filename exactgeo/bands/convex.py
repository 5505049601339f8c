"""Exact convex-polygon machinery of the bands: input checks, clipping, covering.

Points of the dual plane are pairs of ``fmpq``; a constraint ``(a, b, c, strict)`` is
``a X1 + b X2 + c >= 0`` (``> 0`` when strict). Sutherland-Hodgman clipping, the
"centroid lemma" test of whether a convex set meets a convex piece
(``proofs/bands.py``), and the exact test of whether a point or a segment is covered by
convex polygons. Every comparison is exact.
"""

from __future__ import annotations

from typing import Optional

from ..errors import DegenerateError, InvalidShapeError
from ..intervals import Interval, as_interval
from ..numbers import Q, fmpq

__all__: list[str] = []

_ZERO = fmpq(0)
_ONE = fmpq(1)

Point = tuple  # (fmpq, fmpq)


# --------------------------------------------------------------------------------------
# input checking (private; the shared primitives are written elsewhere)


def _is_sequence_like(v) -> bool:
    if isinstance(v, (str, bytes, Interval)):
        return False
    try:
        len(v)
    except TypeError:
        return False
    return hasattr(v, "__getitem__")


def _as_pair(v, what: str) -> Point:
    if not _is_sequence_like(v) or len(v) != 2:
        got = f"length {len(v)}" if _is_sequence_like(v) else type(v).__name__
        raise InvalidShapeError(f"{what}: expected a pair of numbers (x, y), got {got}")
    return (Q(v[0]), Q(v[1]))


def _cross(a: Point, b: Point) -> fmpq:
    return a[0] * b[1] - a[1] * b[0]


def _dot(a: Point, b: Point) -> fmpq:
    return a[0] * b[0] + a[1] * b[1]


def _half(e: Point) -> int:
    """0 for directions with angle in [0, pi), 1 for [pi, 2 pi)."""
    return 0 if (e[1] > 0 or (e[1] == 0 and e[0] > 0)) else 1


def _as_polygon(vertices, what: str) -> tuple:
    """Check and normalise a convex polygon: 1 vertex (a point), 2 (a segment) or >= 3
    vertices in CCW order forming a convex polygon of positive area. Repeated consecutive
    vertices (also last == first) and vertices in the middle of an edge are dropped."""
    if not _is_sequence_like(vertices):
        raise InvalidShapeError(
            f"{what}: expected a sequence of (x, y) vertices, got {type(vertices).__name__}"
        )
    items = list(vertices)
    if not items:
        raise DegenerateError(f"{what}: empty polygon, expected at least one vertex")
    pts = [_as_pair(v, f"{what}: vertex {k}") for k, v in enumerate(items)]
    out: list = []
    for p in pts:
        if not out or out[-1] != p:
            out.append(p)
    while len(out) > 1 and out[-1] == out[0]:
        out.pop()
    n = len(out)
    if n <= 2:
        return tuple(out)
    edges = [(out[(k + 1) % n][0] - out[k][0], out[(k + 1) % n][1] - out[k][1]) for k in range(n)]
    winding = 0
    keep = []
    for k in range(n):
        e, f = edges[k], edges[(k + 1) % n]
        cr = _cross(e, f)
        if cr < 0 or (cr == 0 and _dot(e, f) <= 0):
            raise InvalidShapeError(
                f"{what}: expected a convex polygon with vertices in CCW order, but the "
                f"turn at vertex {(k + 1) % n} is clockwise or a reversal"
            )
        if _half(e) == 1 and _half(f) == 0:
            winding += 1
        if cr > 0:
            keep.append((k + 1) % n)
    if winding != 1:
        raise InvalidShapeError(
            f"{what}: expected a simple convex polygon, but its boundary winds {winding} times"
        )
    keep.sort()
    return tuple(out[k] for k in keep)


def _as_direction(v, what: str) -> Point:
    u = _as_pair(v, what)
    if u[0] == 0 and u[1] == 0:
        raise DegenerateError(f"{what}: zero direction vector")
    return u


def _check_cone(u0: Point, u1: Point) -> bool:
    """Raise unless the CCW angle from u0 to u1 is in [0, pi). Return True when the cone
    is a single direction (u1 a positive multiple of u0)."""
    cr = _cross(u0, u1)
    if cr > 0:
        return False
    if cr == 0 and _dot(u0, u1) > 0:
        return True
    raise DegenerateError(
        "direction cone: expected u1 at a CCW angle in [0, pi) from u0; got an angle of pi "
        "or more (every line direction would be in a cone of angle >= pi, up to sign)"
    )


# --------------------------------------------------------------------------------------
# exact convex clipping

# A constraint (a, b, c, strict): a X1 + b X2 + c >= 0, or > 0 when strict.


def _dedupe(poly: list) -> list:
    out: list = []
    for p in poly:
        if not out or out[-1] != p:
            out.append(p)
    while len(out) > 1 and out[-1] == out[0]:
        out.pop()
    return out


def _clip(poly: list, a, b, c) -> list:
    """Sutherland-Hodgman: the convex polygon ``poly`` (vertex list, possibly a segment or a
    point) intersected with the closed half-plane ``a x + b y + c >= 0``. Exact. The
    result is a vertex list whose convex hull is the intersection."""
    n = len(poly)
    if n == 0:
        return poly
    vals = [a * p[0] + b * p[1] + c for p in poly]
    if all(v >= 0 for v in vals):
        return poly
    if all(v < 0 for v in vals):
        return []
    out = []
    for k in range(n):
        p, vp = poly[k], vals[k]
        q, vq = poly[(k + 1) % n], vals[(k + 1) % n]
        if vp >= 0:
            out.append(p)
        if (vp > 0 and vq < 0) or (vp < 0 and vq > 0):
            t = vp / (vp - vq)
            out.append((p[0] + t * (q[0] - p[0]), p[1] + t * (q[1] - p[1])))
    return _dedupe(out)


def _clip_all(poly: list, constraints) -> list:
    for a, b, c, _strict in constraints:
        poly = _clip(poly, a, b, c)
        if not poly:
            return poly
    return poly


def _centroid(poly: list) -> Point:
    n = len(poly)
    return (sum((p[0] for p in poly), _ZERO) / n, sum((p[1] for p in poly), _ZERO) / n)


def _meet_piece(poly: list, constraints) -> Optional[Point]:
    """A point of ``hull(poly) ∩ piece`` or None when that set is empty. Exact.

    Clip by the closures of all constraints; the centroid of the clipped vertices lies in
    the relative interior of the clipped polygon C, so a strict constraint (>= 0 on C)
    holds there unless it vanishes on all of C (centroid lemma, proofs/bands.py)."""
    C = _clip_all(poly, constraints)
    if not C:
        return None
    m = _centroid(C)
    for a, b, c, strict in constraints:
        if strict and not (a * m[0] + b * m[1] + c > 0):
            return None
    return m


def _meet_factors(poly: list, factors) -> Optional[Point]:
    """A point of ``hull(poly) ∩ (∩_k ∪_j piece_kj)`` (closed pieces only) or None."""

    def rec(k: int, C: list):
        if k == len(factors):
            return C
        for piece in factors[k]:
            D = _clip_all(C, piece)
            if D:
                r = rec(k + 1, D)
                if r:
                    return r
        return None

    C = rec(0, poly)
    return _centroid(C) if C else None


def _box_polygon(xs, ys) -> list:
    xs, ys = as_interval(xs), as_interval(ys)
    return _dedupe([(xs.lo, ys.lo), (xs.hi, ys.lo), (xs.hi, ys.hi), (xs.lo, ys.hi)])


def _neg(con):
    a, b, c, s = con
    return (-a, -b, -c, s)


def _strict(con):
    a, b, c, _ = con
    return (a, b, c, True)


def _twice_area(poly: list) -> fmpq:
    n = len(poly)
    return sum((_cross(poly[k], poly[(k + 1) % n]) for k in range(n)), _ZERO)


def _strip_collinear(poly: list) -> list:
    """Drop vertices in the middle of an edge of a convex polygon of positive area."""
    n = len(poly)
    out = []
    for k in range(n):
        a, b, c = poly[k - 1], poly[k], poly[(k + 1) % n]
        if _cross((b[0] - a[0], b[1] - a[1]), (c[0] - b[0], c[1] - b[1])) != 0:
            out.append(b)
    return out


def _extreme_points_of_flat(poly: list) -> list:
    """The 1 or 2 extreme points of a zero-area convex vertex list (a point or a segment)."""
    pts = sorted(set(poly))
    return [pts[0]] if len(pts) == 1 else [pts[0], pts[-1]]


def _covered(flat: list, polygons: list) -> bool:
    """Exact: is the point or segment ``flat`` contained in the union of the convex
    polygons (CCW, positive area)?"""
    a = flat[0]
    b = flat[-1]
    d = (b[0] - a[0], b[1] - a[1])
    spans = []
    for poly in polygons:
        lo, hi = _ZERO, _ONE
        n = len(poly)
        for k in range(n):
            v, w = poly[k], poly[(k + 1) % n]
            e = (w[0] - v[0], w[1] - v[1])
            # cross(e, a + t d - v) >= 0  <=>  c0 + t c1 >= 0
            c0 = _cross(e, (a[0] - v[0], a[1] - v[1]))
            c1 = _cross(e, d)
            if c1 == 0:
                if c0 < 0:
                    lo, hi = _ONE, _ZERO
                    break
            elif c1 > 0:
                lo = max(lo, -c0 / c1)
            else:
                hi = min(hi, -c0 / c1)
        if lo <= hi:
            spans.append((lo, hi))
    spans.sort()
    reach = _ZERO
    started = False
    for lo, hi in spans:
        if (not started and lo > 0) or lo > reach:
            return False
        started = True
        reach = max(reach, hi)
        if reach >= 1:
            return True
    return False


def _sub(p, q):
    return (p[0] - q[0], p[1] - q[1], p[2] - q[2], False)
