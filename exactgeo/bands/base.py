"""What every uncertainty band shares: half-planes, witnesses, exact set membership.

:class:`_Band` holds a band as finite unions of convex pieces (the closed band, its
complement, the complement of its interior) and answers the membership of points,
segments, boxes and convex polygons exactly, with witnesses; the subclasses in
:mod:`.point_and_line` supply the constraints.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import NamedTuple, Optional

from ..numbers import fmpq
from ..signs import Membership
from .convex import (
    _ZERO,
    Point,
    _as_pair,
    _box_polygon,
    _clip_all,
    _covered,
    _dedupe,
    _extreme_points_of_flat,
    _meet_factors,
    _meet_piece,
    _neg,
    _strict,
    _strip_collinear,
    _sub,
    _twice_area,
)

__all__ = ["HalfPlane", "BandWitness"]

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
