"""Uncertainty bands of the dual plane (paper, Section 4.3 and Figure 3). All exact.

With uncertainty, the points and lines of the dual-plane partition become regions, the
paper's "U" regions. Two kinds are built here, from exact rational data only:

* :class:`PointBand` ``U_p``: the region swept by the dual line of a point p that moves in a
  convex polygon P (a segment, or a single point).
* :class:`LineBand` ``U_l``: the region swept by the dual point of a line that passes through
  a point of P and whose direction lies, up to sign, in a closed cone of directions.

Dual map (``docs/conventions.md``, Property 1): the affine point ``X = (X1, X2)`` of the dual
plane is the dual of the line ``{x : X.x + 1 = 0}``; the point p is the dual of the line
``{X : X.p + 1 = 0}`` (coefficient vector ``(p_x, p_y, 1)``). Lines through the origin
have no affine dual point (they map to points at infinity), so a band is the set of the
affine dual points only: lines of the family that pass through the origin contribute
nothing (and the band is unbounded near them: nearby lines have far-away dual points).

Characterisations (derived and checked in ``proofs/bands.py``). Write
``f_i(X) = X.p_i + 1`` for the vertices ``p_i`` of P and ``g_k(X) = X.u_k`` for the two
extreme directions ``u_0, u_1`` of the cone.

* ``PointBand(P) = {X : min_i f_i(X) <= 0 <= max_i f_i(X)}``: ``X.p + 1`` is affine in p,
  so its range over P is the interval spanned by the vertex values.
  Interior: ``min_i f_i < 0 < max_i f_i``.
* ``LineBand(P, u_0, u_1) = PointBand(P) ∩ {X : g_0(X) g_1(X) <= 0}``: the line
  ``X.x + 1 = 0`` has direction ``J(X)``, and ``X.((1-t) u_0 + t u_1) = 0`` for some
  ``t`` in ``[0, 1]`` exactly when ``g_0 g_1 <= 0``. Interior: the strict inequalities.
  For a fixed direction (``u_1`` a positive multiple of ``u_0``) the band lies on the line
  ``g_0 = 0`` and has no interior: each of its points is a BOUNDARY point.
* The boundary lies on the dual lines ``f_i = 0`` of the vertices of P and on the lines
  ``g_k = 0`` through the origin (the dual lines of the points at infinity of the extreme
  directions: every line of direction ``u_k`` has its dual point there).

Set membership (segments, boxes, convex polygons) is decided exactly, never by sampling:
the closed band, its complement and the complement of its interior are each written as a
finite union of convex pieces bounded by the lines above (closed pieces for the band and
the non-interior, open pieces for the complement). A convex set S meets a convex piece iff
S clipped (Sutherland-Hodgman, exact fmpq) by the closures of the piece's half-planes is
non-empty and the centroid of the clipped vertices satisfies the strict inequalities: that
centroid lies in the relative interior of the clipped polygon, where an affine function
that is >= 0 on the polygon is > 0 unless it vanishes on the whole polygon
(``proofs/bands.py``, "centroid lemma"). Every comparison is exact, so there is no
"could not resolve the bound" case: UNDETERMINED for a set means that the set really
contains a point of the closed band and a point of its complement, and the
``box_witnesses`` / ``segment_witnesses`` methods return such points.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import NamedTuple, Optional

from .errors import DegenerateError, InvalidShapeError
from .intervals import Interval, as_interval, cos_interval, sin_interval
from .numbers import Q, fmpq
from .signs import Membership

__all__ = [
    "HalfPlane",
    "BandWitness",
    "PointBand",
    "LineBand",
    "direction_cone_from_angles",
    "pencil_dual_segment",
    "PI_LOWER_BOUND",
]

#: A rational lower bound of pi (3.14159 < pi). An angle interval at least this wide is
#: refused by :func:`direction_cone_from_angles`: its directions need not fit in a cone of
#: angle < pi.
PI_LOWER_BOUND = fmpq(314159, 100000)

_ZERO = fmpq(0)
_ONE = fmpq(1)

Point = tuple  # (fmpq, fmpq)


@dataclass(frozen=True)
class HalfPlane:
    """The closed half-plane ``{X : a X1 + b X2 + c >= 0}`` of the dual plane.

    It is the closed positive side of the line ``(a, b, c)`` (``docs/conventions.md``).
    ``(a, b) = (0, 0)`` is allowed: the whole plane when ``c >= 0``, empty otherwise."""

    a: fmpq
    b: fmpq
    c: fmpq

    def value(self, X) -> fmpq:
        """``a X1 + b X2 + c``, exact."""
        x, y = _as_pair(X, "HalfPlane.value")
        return self.a * x + self.b * y + self.c

    def contains(self, X) -> bool:
        """Exact: is X in the closed half-plane?"""
        return self.value(X) >= 0


class BandWitness(NamedTuple):
    """The exact answer of a set-membership test with its witnesses.

    ``membership``: the :class:`~exactgeo.signs.Membership` of the set.
    ``in_band``: a point of the set in the closed band, or None when there is none.
    ``outside``: a point of the set outside the closed band, or None when there is none.
    ``not_interior``: a point of the set not in the interior of the band, or None.
    Every point is exact (fmpq pairs) and really has the property stated."""

    membership: Membership
    in_band: Optional[Point]
    outside: Optional[Point]
    not_interior: Optional[Point]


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


# --------------------------------------------------------------------------------------
# the bands


class _Band:
    """Common machinery: subclasses set ``_f`` (vertex constraints f_i >= 0 form),
    ``_g`` (direction constraints, may be empty) and ``_fixed``."""

    vertices: tuple
    _f: list
    _g: list
    _fixed: bool

    # -- the representation of the band as unions of convex pieces ----------------------
    def _build(self) -> None:
        f = self._f
        # closed band = (∪_i {f_i <= 0}) ∩ (∪_j {f_j >= 0}) [∩ D]
        factors = []
        if self._g:
            g0, g1 = self._g
            if self._fixed:
                factors.append([[g0, _neg(g0)]])  # the line g0 = 0 (g1 is a positive multiple)
            else:
                factors.append([[_neg(g0), g1], [g0, _neg(g1)]])
        factors.append([[_neg(fi)] for fi in f])
        factors.append([[fj] for fj in f])
        self._factors = factors
        # complement of the closed band: all f > 0, all f < 0, g0 g1 > 0 (open pieces)
        out = [[_strict(fi) for fi in f], [_strict(_neg(fi)) for fi in f]]
        # complement of the interior: all f >= 0, all f <= 0, g0 g1 >= 0 (closed pieces)
        nonint = [list(f), [_neg(fi) for fi in f]]
        if self._g:
            g0, g1 = self._g
            out += [[_strict(g0), _strict(g1)], [_strict(_neg(g0)), _strict(_neg(g1))]]
            nonint += [[g0, g1], [_neg(g0), _neg(g1)]]
        self._outside_pieces = out
        self._noninterior_pieces = nonint

    # -- points -------------------------------------------------------------------------
    def _values(self, X: Point):
        fv = [a * X[0] + b * X[1] + c for a, b, c, _ in self._f]
        gv = [a * X[0] + b * X[1] + c for a, b, c, _ in self._g]
        return fv, gv

    def contains_point(self, X) -> Membership:
        """Where the dual-plane point ``X = (X1, X2)`` lies: INSIDE (interior), BOUNDARY or
        OUTSIDE (not in the closed band). Exact; never UNDETERMINED."""
        X = _as_pair(X, f"{type(self).__name__}.contains_point")
        fv, gv = self._values(X)
        lo, hi = min(fv), max(fv)
        if lo > 0 or hi < 0:
            return Membership.OUTSIDE
        interior = lo < 0 < hi
        if gv:
            prod = gv[0] * gv[1]
            if prod > 0:
                return Membership.OUTSIDE
            interior = interior and prod < 0
        return Membership.INSIDE if interior else Membership.BOUNDARY

    # -- sets ---------------------------------------------------------------------------
    def _classify(self, poly: list) -> Membership:
        if _meet_factors(poly, self._factors) is None:
            return Membership.OUTSIDE
        if not any(_meet_piece(poly, pc) is not None for pc in self._noninterior_pieces):
            return Membership.INSIDE
        if not any(_meet_piece(poly, pc) is not None for pc in self._outside_pieces):
            return Membership.BOUNDARY
        return Membership.UNDETERMINED

    def _witnesses(self, poly: list) -> BandWitness:
        in_band = _meet_factors(poly, self._factors)
        outside = next(
            (m for m in (_meet_piece(poly, pc) for pc in self._outside_pieces) if m), None
        )
        nonint = next(
            (m for m in (_meet_piece(poly, pc) for pc in self._noninterior_pieces) if m), None
        )
        if in_band is None:
            mem = Membership.OUTSIDE
        elif nonint is None:
            mem = Membership.INSIDE
        elif outside is None:
            mem = Membership.BOUNDARY
        else:
            mem = Membership.UNDETERMINED
        return BandWitness(mem, in_band, outside, nonint)

    def contains_segment(self, X0, X1) -> Membership:
        """Membership of the closed segment [X0, X1] of the dual plane. Exact.

        INSIDE: every point in the interior; OUTSIDE: no point in the closed band;
        BOUNDARY: every point in the closed band and some point on its boundary;
        UNDETERMINED: the segment really contains a point of the closed band and a point
        outside it (never "could not decide": every step is exact)."""
        who = f"{type(self).__name__}.contains_segment"
        return self._classify(_dedupe([_as_pair(X0, who), _as_pair(X1, who)]))

    def contains_box(self, xs, ys) -> Membership:
        """Membership of the closed box ``xs x ys`` (Intervals or numbers) of the dual
        plane, with the meanings of :meth:`contains_segment`. Exact: the box is clipped
        against the convex pieces of the band, not judged from its corners."""
        return self._classify(_box_polygon(xs, ys))

    def contains_polygon(self, vertices) -> Membership:
        """Membership of a closed convex polygon (CCW vertices; 1 or 2 vertices for a point
        or a segment), with the meanings of :meth:`contains_segment`. Exact."""
        return self._classify(list(_as_polygon(vertices, f"{type(self).__name__}.contains_polygon")))

    def box_witnesses(self, xs, ys) -> BandWitness:
        """:meth:`contains_box` with exact witness points (see :class:`BandWitness`)."""
        return self._witnesses(_box_polygon(xs, ys))

    def segment_witnesses(self, X0, X1) -> BandWitness:
        """:meth:`contains_segment` with exact witness points (see :class:`BandWitness`)."""
        who = f"{type(self).__name__}.segment_witnesses"
        return self._witnesses(_dedupe([_as_pair(X0, who), _as_pair(X1, who)]))

    # -- drawing ------------------------------------------------------------------------
    def pieces(self) -> list:
        """Closed convex pieces whose union is the closed band, with pairwise disjoint
        interiors: a list of lists of :class:`HalfPlane` (each piece the intersection of
        its half-planes). Exact.

        For n >= 2 vertices the piece (i, j), i != j, is where f_i is the largest and f_j
        the smallest vertex value, with f_i >= 0 >= f_j; for one vertex it is the line
        f_0 = 0. A LineBand intersects each with the two closed wedges g_0 <= 0 <= g_1 and
        g_1 <= 0 <= g_0 (the single line g_0 = 0 for a fixed direction)."""
        return [[HalfPlane(a, b, c) for a, b, c, _ in pc] for pc in self._drawing_pieces()]

    def _drawing_pieces(self) -> list:
        f = self._f
        n = len(f)
        if n == 1:
            base = [[f[0], _neg(f[0])]]
        else:
            base = []
            for i in range(n):
                for j in range(n):
                    if i == j:
                        continue
                    cons = []
                    for k in range(n):
                        if k != i:  # f_i - f_k >= 0
                            cons.append(_sub(f[i], f[k]))
                        if k != j:  # f_k - f_j >= 0
                            cons.append(_sub(f[k], f[j]))
                    cons += [f[i], _neg(f[j])]
                    base.append(cons)
        if not self._g:
            return base
        g0, g1 = self._g
        wedges = [[g0, _neg(g0)]] if self._fixed else [[_neg(g0), g1], [g0, _neg(g1)]]
        return [b + w for b in base for w in wedges]

    def polygons_in_window(self, xs, ys) -> list:
        """The closed band clipped to the closed window ``xs x ys``, as a list of convex
        polygons, each a list of exact ``(fmpq, fmpq)`` vertices in CCW order, whose union
        is exactly the band within the window. Exact.

        The polygons are the pieces of :meth:`pieces` clipped to the window. Pieces of
        positive area have pairwise disjoint interiors. A piece of zero area (a 2-vertex
        segment or a 1-vertex point: the whole band of a single point or of a fixed
        direction, or a lower-dimensional part of the band) is kept only when it is not
        already covered by the pieces of positive area; exact duplicates are dropped."""
        window = _box_polygon(xs, ys)
        full, thin = [], []
        for pc in self._drawing_pieces():
            C = _clip_all(window, pc)
            if not C:
                continue
            if _twice_area(C) > 0:
                full.append(_strip_collinear(C))
            else:
                thin.append(C)
        out = list(full)
        seen = []
        for C in thin:
            C = _extreme_points_of_flat(C)
            key = frozenset(C)
            if key in seen or _covered(C, full):
                continue
            seen.append(key)
            out.append(C)
        return out

    def boundary_lines(self) -> list:
        """The lines ``(a, b, c)`` (``a X1 + b X2 + c = 0``) that carry the boundary of the
        band: the dual lines ``(p_x, p_y, 1)`` of the vertices of P (a vertex at the origin
        has the line at infinity as its dual and is left out) and, for a LineBand, the
        lines ``(u_x, u_y, 0)`` through the origin of the extreme directions. Exact."""
        lines = [(a, b, c) for a, b, c, _ in self._f if (a, b) != (_ZERO, _ZERO)]
        lines += [(a, b, c) for a, b, c, _ in self._g]
        return lines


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


class PointBand(_Band):
    """``U_p``: the dual-plane region swept by the dual line of a point p moving in a convex
    polygon P.

    ``PointBand(polygon)``: ``polygon`` is a list of vertices, CCW and convex (any numbers
    :func:`~exactgeo.numbers.Q` accepts); 2 vertices for a segment, 1 for a single point.

    The band is ``{X : X.p + 1 = 0 for some p in P} = {X : min_i f_i(X) <= 0 <=
    max_i f_i(X)}``, ``f_i(X) = X.p_i + 1`` (``proofs/bands.py``). For a segment it is the
    double wedge between the dual lines of its endpoints (apex: the dual point of the
    segment's supporting line; a strip or the outside of a strip when that line passes
    through the origin); for a single point it is the point's dual line. A point p = 0
    has the line at infinity as dual line and contributes no affine point.

    Raises DegenerateError for an empty polygon, InvalidShapeError for malformed input.
    """

    def __init__(self, polygon):
        self.vertices = _as_polygon(polygon, "PointBand")
        self._f = [(p[0], p[1], _ONE, False) for p in self.vertices]
        self._g = []
        self._fixed = False
        self._build()

    def witness(self, X) -> Point:
        """A point p of P with ``X.p + 1 = 0`` (the line dual to X passes through p).
        Exact. Raises DegenerateError when X is not in the closed band."""
        X = _as_pair(X, "PointBand.witness")
        return _point_witness(self.vertices, X)

    def __repr__(self):
        return f"PointBand({[(str(x), str(y)) for x, y in self.vertices]})"


def _point_witness(vertices, X) -> Point:
    fv = [X[0] * p[0] + X[1] * p[1] + 1 for p in vertices]
    i = min(range(len(fv)), key=lambda k: fv[k])
    j = max(range(len(fv)), key=lambda k: fv[k])
    if fv[i] > 0 or fv[j] < 0:
        raise DegenerateError("the dual line of X does not meet the polygon: X is not in the band")
    if fv[i] == fv[j]:  # both zero
        return vertices[i]
    # p = (f_j p_i - f_i p_j) / (f_j - f_i), a convex combination (proofs/bands.py)
    d = fv[j] - fv[i]
    pi, pj = vertices[i], vertices[j]
    return ((fv[j] * pi[0] - fv[i] * pj[0]) / d, (fv[j] * pi[1] - fv[i] * pj[1]) / d)


class LineBand(_Band):
    """``U_l``: the dual-plane region swept by the dual point of a line that passes through
    a point p of the convex polygon P and has direction ``+u`` or ``-u``, u in a closed
    cone of directions.

    ``LineBand(polygon, directions)``:

    * ``polygon``: as for :class:`PointBand`;
    * ``directions``: ``(u0, u1)``, two non-zero vectors with u1 at a CCW angle in
      ``[0, pi)`` from u0 (the cone is ``{l0 u0 + l1 u1 : l0, l1 >= 0}``; u1 a positive
      multiple of u0, or a single vector ``u``, gives a fixed direction); or an
      :class:`~exactgeo.intervals.Interval` of angles (radians, CCW from +x), which is
      replaced by a rational cone that contains every direction of the interval
      (:func:`direction_cone_from_angles`) -- the band is then a certified superset of the
      true band: OUTSIDE is certain for the true band, INSIDE/BOUNDARY are relative to
      the enlarged cone.

    The band is ``PointBand(P) ∩ {X : (X.u0)(X.u1) <= 0}``: X is in it iff the line
    ``X.x + 1 = 0`` meets P and its direction ``J(X)`` is, up to sign, in the cone
    (``proofs/bands.py``). Lines through the origin have no affine dual point and are not
    part of the band.

    Raises DegenerateError for an empty polygon, a zero direction, a cone of angle
    ``>= pi``; InvalidShapeError for malformed input.
    """

    def __init__(self, polygon, directions):
        self.vertices = _as_polygon(polygon, "LineBand")
        self.angles = None
        if isinstance(directions, Interval):
            self.angles = directions
            u0, u1 = direction_cone_from_angles(directions)
        elif _is_sequence_like(directions) and len(directions) == 2 and not _is_sequence_like(
            directions[0]
        ):
            u0 = u1 = _as_direction(directions, "LineBand: direction")
        elif _is_sequence_like(directions) and len(directions) == 2:
            u0 = _as_direction(directions[0], "LineBand: direction u0")
            u1 = _as_direction(directions[1], "LineBand: direction u1")
        else:
            raise InvalidShapeError(
                "LineBand: expected directions (u0, u1), a single direction (ux, uy) or an "
                f"Interval of angles, got {type(directions).__name__}"
            )
        self._fixed = _check_cone(u0, u1)
        self.u0, self.u1 = u0, u1
        self._f = [(p[0], p[1], _ONE, False) for p in self.vertices]
        self._g = [(u0[0], u0[1], _ZERO, False), (u1[0], u1[1], _ZERO, False)]
        self._build()

    @property
    def is_fixed_direction(self) -> bool:
        """True when the cone is a single direction (the band has no interior)."""
        return self._fixed

    def witness(self, X):
        """``(p, u)``: a point p of P and a direction u of the cone such that the line
        through p with direction u is the dual line ``X.x + 1 = 0`` of X. Exact. Raises
        DegenerateError when X is not in the closed band."""
        X = _as_pair(X, "LineBand.witness")
        a = X[0] * self.u0[0] + X[1] * self.u0[1]
        b = X[0] * self.u1[0] + X[1] * self.u1[1]
        if a * b > 0:
            raise DegenerateError("the direction of the dual line of X is not in the cone")
        p = _point_witness(self.vertices, X)
        if a == 0 and b == 0:
            u = self.u0  # only when u1 is a positive multiple of u0
        elif a <= 0 <= b:
            u = (b * self.u0[0] - a * self.u1[0], b * self.u0[1] - a * self.u1[1])
        else:
            u = (a * self.u1[0] - b * self.u0[0], a * self.u1[1] - b * self.u0[1])
        return p, u

    def __repr__(self):
        vs = [(str(x), str(y)) for x, y in self.vertices]
        return f"LineBand({vs}, ({self.u0}, {self.u1}))"


# --------------------------------------------------------------------------------------
# helpers


def direction_cone_from_angles(theta) -> tuple:
    """A rational cone ``(u0, u1)`` (CCW angle in ``[0, pi)`` from u0 to u1) that contains
    every direction ``(cos t, sin t)``, t in the closed interval ``theta`` (radians).
    Certified outward: the containment is proven, the cone is wider than the true one by
    about 1e-28 rad at each end.

    u0 is the clockwise-most corner of the rational box enclosing ``(cos theta.lo,
    sin theta.lo)`` (from :func:`~exactgeo.intervals.cos_interval` and ``sin_interval``),
    u1 the counter-clockwise-most corner of the box at ``theta.hi``. Each box lies within a
    quarter turn CCW of u0 (resp. CW of u1), checked exactly, and the width is < pi, so the
    CCW sweep from u0 to u1 is less than a full turn and covers the arc; it is then checked
    exactly to be < pi. Raises DegenerateError when the interval is at least
    ``PI_LOWER_BOUND`` wide or the enlarged cone reaches pi."""
    theta = as_interval(theta)
    if theta.width >= PI_LOWER_BOUND:
        raise DegenerateError(
            f"direction cone from angles: interval width {theta.width} is not certainly < pi"
        )

    def box_corners(t):
        c, s = cos_interval(Interval.point(t)), sin_interval(Interval.point(t))
        return [(c.lo, s.lo), (c.hi, s.lo), (c.hi, s.hi), (c.lo, s.hi)]

    def extreme(corners, ccw: bool):
        for u in corners:
            if all(
                (_cross(c, u) if ccw else _cross(u, c)) >= 0 and _dot(u, c) > 0 for c in corners
            ):
                return u
        raise DegenerateError("direction cone from angles: could not enclose a direction")

    u0 = extreme(box_corners(theta.lo), ccw=False)
    u1 = extreme(box_corners(theta.hi), ccw=True)
    _check_cone(u0, u1)
    return u0, u1


def pencil_dual_segment(p, u0, u1) -> tuple:
    """Property 2: the lines through the point p with directions in the cone ``(u0, u1)``
    (CCW angle in ``[0, pi)``, up to sign) have their dual points on the closed segment
    ``[A, B]`` of the dual line ``X.p + 1 = 0`` of p, ``A`` (resp. ``B``) the dual point of
    the line through p with direction u0 (resp. u1). Returns ``(A, B)``. Exact.

    Property 2 holds only when no line of the pencil passes through the origin; otherwise
    (p = 0, or the direction of p in the double cone) the dual set is unbounded (two rays
    of the dual line, or the whole line) and DegenerateError is raised. The segment equals
    ``LineBand([p], (u0, u1))`` (``proofs/bands.py``)."""
    p = _as_pair(p, "pencil_dual_segment: p")
    u0 = _as_direction(u0, "pencil_dual_segment: u0")
    u1 = _as_direction(u1, "pencil_dual_segment: u1")
    _check_cone(u0, u1)
    c0, c1 = _cross(u0, p), _cross(u1, p)  # J(u_k) . p
    if c0 * c1 <= 0:
        raise DegenerateError(
            "pencil_dual_segment: a line of the pencil passes through the origin, so its dual "
            "points do not form a bounded segment"
        )
    # line through p with direction u: normal J(u) = (-u_y, u_x), c = -J(u).p, X = J(u)/c
    A = (u0[1] / c0, -u0[0] / c0)
    B = (u1[1] / c1, -u1[0] / c1)
    return A, B
