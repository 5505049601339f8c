"""The affine pieces of a signed hull in the dual plane, for drawing and point tests.

The "+" piece ``{x : (x, 1) in C}`` and the "-" piece ``{x : -(x, 1) in C}`` of a
:class:`~.cones.SignedCone` C, each an exact (possibly unbounded) convex region
(``proofs/signed_hulls.py``). Exact.
"""

from __future__ import annotations

from ..errors import InvalidShapeError
from ..numbers import Q, fmpq
from ..primitives import Line, as_point, as_vector3
from ..signs import Membership, Sign
from .cones import SignedCone, _neg3, signed_hull
from .planar import convex_hull

__all__ = ["DualPlanePiece", "DualPlaneHull", "signed_hull_in_dual_plane"]

def _J(v):
    return (-v[1], v[0])


class DualPlanePiece:
    """A closed convex region ``{x : a_i x + b_i y + c_i >= 0}`` of the dual plane. Exact.

    Attributes: ``sign`` (POSITIVE for the "+" piece of a signed hull, NEGATIVE for the
    "-" piece), ``halfplanes`` (the :class:`Line` s whose closed non-negative sides define
    the region; a line at infinity ``(0, 0, c)`` is the constant condition ``c >= 0``),
    ``is_empty``, ``dimension`` (-1 when empty, else 0, 1 or 2), ``contains_line``,
    and for a non-empty region without a line:

    * ``vertices``: its vertices in counter-clockwise boundary order (for a bounded
      region: the convex polygon from :func:`convex_hull`, starting at the lexicographic
      minimum; a segment gives 2 points, a point 1);
    * ``rays``: ``()`` when bounded, else ``(r_start, r_end)``: the region's boundary comes
      in from infinity along ``vertices[0] + t r_start`` (t from +inf down to 0) and leaves
      along ``vertices[-1] + t r_end``; the two are equal when the recession cone is a
      single ray. Then ``region = conv(vertices) + cone(rays)``.

    A region containing a line (strip, half-plane, line, plane) has ``vertices = ()`` and
    ``rays = ()``: draw it with :meth:`clip`.
    """

    __slots__ = (
        "sign",
        "halfplanes",
        "is_empty",
        "dimension",
        "contains_line",
        "vertices",
        "rays",
        "_rows",
    )

    def __init__(self, halfplanes, sign: Sign = Sign.POSITIVE):
        lines = []
        for h in halfplanes:
            if not isinstance(h, Line):
                h = Line(*as_vector3(h))
            lines.append(h)
        self.sign = sign
        self.halfplanes = tuple(lines)
        self.vertices = ()
        self.rays = ()
        rows = []
        empty = False
        for ln in lines:
            a, b, c = ln.coefficients
            if a == 0 and b == 0:
                if c < 0:
                    empty = True
                continue
            rows.append((a, b, c))
        self._rows = tuple(rows)
        if empty:
            self._set_empty()
            return
        self._analyse()

    def _set_empty(self):
        self.is_empty = True
        self.dimension = -1
        self.contains_line = False
        self.vertices = ()
        self.rays = ()

    def _analyse(self):
        rows = self._rows
        normals = [(a, b) for (a, b, _c) in rows]
        rank = _rank2(normals)
        if rank < 2:
            self.contains_line = True
            self.is_empty = False
            if rank == 0:
                self.dimension = 2
                return
            n0 = next(n for n in normals if n != (0, 0))
            # every normal is k_i n0 (k_i != 0): n0 . x >= -c_i / k_i or <= -c_i / k_i
            lo = hi = None
            for a, b, c in rows:
                k = a / n0[0] if n0[0] != 0 else b / n0[1]
                bound = -c / k
                if k > 0:
                    lo = bound if lo is None or bound > lo else lo
                else:
                    hi = bound if hi is None or bound < hi else hi
            if lo is not None and hi is not None and lo > hi:
                self._set_empty()
            elif lo is not None and hi is not None and lo == hi:
                self.dimension = 1
            else:
                self.dimension = 2
            return
        # line-free: vertices are intersections of two non-parallel boundary lines
        self.contains_line = False
        verts = set()
        k = len(rows)
        for i in range(k):
            a1, b1, c1 = rows[i]
            for j in range(i + 1, k):
                a2, b2, c2 = rows[j]
                det = a1 * b2 - a2 * b1
                if det == 0:
                    continue
                x = (b1 * c2 - b2 * c1) / det
                y = (c1 * a2 - c2 * a1) / det
                if all(a * x + b * y + c >= 0 for (a, b, c) in rows):
                    verts.add((x, y))
        if not verts:
            self._set_empty()
            return
        self.is_empty = False
        rays = []
        for n in normals:
            for d in (_J(n), (-_J(n)[0], -_J(n)[1])):
                if all(m[0] * d[0] + m[1] * d[1] >= 0 for m in normals):
                    rays.append(d)
        rays = _dedup_rays2(rays)
        if not rays:
            self.vertices = tuple(convex_hull(verts))
            self.rays = ()
            self.dimension = min(len(self.vertices) - 1, 2)
            return
        if len(rays) == 1:
            r_start = r_end = rays[0]
        else:
            r1, r2 = rays
            if r1[0] * r2[1] - r1[1] * r2[0] < 0:
                r1, r2 = r2, r1
            r_end, r_start = r1, r2
        # boundary vertices are strictly increasing along u = -J(r_start + r_end)
        s = (r_start[0] + r_end[0], r_start[1] + r_end[1])
        u = (s[1], -s[0])
        self.vertices = tuple(sorted(verts, key=lambda v: u[0] * v[0] + u[1] * v[1]))
        self.rays = (r_start, r_end)
        self.dimension = 1 if (len(rays) == 1 and len(verts) == 1) else 2

    def contains(self, p) -> Membership:
        """Where the affine point p lies: INSIDE (interior), BOUNDARY (in the region but
        not interior; every point of a region of dimension < 2), OUTSIDE. Exact."""
        x, y = as_point(p)
        if self.is_empty:
            return Membership.OUTSIDE
        tight = False
        for a, b, c in self._rows:
            s = a * x + b * y + c
            if s < 0:
                return Membership.OUTSIDE
            if s == 0:
                tight = True
        if tight or self.dimension < 2:
            return Membership.BOUNDARY
        return Membership.INSIDE

    def clip(self, xmin, ymin, xmax, ymax) -> list[tuple[fmpq, fmpq]]:
        """The region intersected with the box ``[xmin, xmax] x [ymin, ymax]``, as the
        vertex list of :func:`convex_hull` (CCW from the lexicographic minimum; a segment
        gives 2 points, a point 1, an empty intersection ``[]``). Exact (Sutherland-Hodgman
        clipping in ``fmpq``). Raises :class:`InvalidShapeError` unless xmin < xmax and
        ymin < ymax."""
        xmin, ymin, xmax, ymax = Q(xmin), Q(ymin), Q(xmax), Q(ymax)
        if not (xmin < xmax and ymin < ymax):
            raise InvalidShapeError(
                f"clip: expected xmin < xmax and ymin < ymax, got ({xmin}, {ymin}, {xmax}, {ymax})"
            )
        if self.is_empty:
            return []
        poly = [(xmin, ymin), (xmax, ymin), (xmax, ymax), (xmin, ymax)]
        for a, b, c in self._rows:
            out = []
            n = len(poly)
            for i in range(n):
                P = poly[i]
                R = poly[(i + 1) % n]
                fp = a * P[0] + b * P[1] + c
                fr = a * R[0] + b * R[1] + c
                if fp >= 0:
                    out.append(P)
                if (fp > 0 and fr < 0) or (fp < 0 and fr > 0):
                    t = fp / (fp - fr)
                    out.append((P[0] + t * (R[0] - P[0]), P[1] + t * (R[1] - P[1])))
            poly = out
            if not poly:
                return []
        return convex_hull(poly)

    def __repr__(self) -> str:
        if self.is_empty:
            return f"DualPlanePiece(sign={self.sign.name}, empty)"
        return (
            f"DualPlanePiece(sign={self.sign.name}, dimension={self.dimension}, "
            f"vertices={len(self.vertices)}, rays={len(self.rays)}, "
            f"contains_line={self.contains_line})"
        )


def _rank2(vectors) -> int:
    nz = [v for v in vectors if v != (0, 0)]
    if not nz:
        return 0
    v0 = nz[0]
    for v in nz[1:]:
        if v0[0] * v[1] - v0[1] * v[0] != 0:
            return 2
    return 1


def _dedup_rays2(vectors) -> list:
    seen = set()
    out = []
    for v in vectors:
        s = abs(v[0]) if v[0] != 0 else abs(v[1])
        key = (v[0] / s, v[1] / s)
        if key not in seen:
            seen.add(key)
            out.append(v)
    return out


class DualPlaneHull:
    """The affine picture of a signed hull: ``cone`` (the :class:`SignedCone`), ``plus``
    (the "+" piece ``{x : (x, 1) in cone}``) and ``minus`` (the "-" piece
    ``{x : -(x, 1) in cone}``), both :class:`DualPlanePiece`. The points at infinity of
    the hull are ``{(X, Y) : (X, Y, 0) in cone}`` (test them with ``cone.contains``)."""

    __slots__ = ("cone", "plus", "minus")

    def __init__(self, cone: SignedCone):
        self.cone = cone
        rows = cone.halfspaces()
        self.plus = DualPlanePiece([Line(*h) for h in rows], Sign.POSITIVE)
        self.minus = DualPlanePiece([Line(*_neg3(h)) for h in rows], Sign.NEGATIVE)

    def __repr__(self) -> str:
        return f"DualPlaneHull(cone={self.cone!r}, plus={self.plus!r}, minus={self.minus!r})"


def signed_hull_in_dual_plane(points) -> DualPlaneHull:
    """The "+" and "-" affine pieces of the signed hull of ``points`` (as for
    :func:`signed_hull`). Exact.

    Same-sign "+" points: ``plus`` is their convex polygon (Property 3) and ``minus`` is
    empty. ``A+, B-``: ``plus`` is the ray from A away from B, ``minus`` the ray from B away
    from A. ``A+, B+, C-`` (paper Fig. 4b): ``plus`` is the wedge at C beyond AB
    (vertices A, B; rays A - C and B - C) and ``minus`` its vertical angle at C (vertex C;
    rays C - A, C - B). ``proofs/signed_hulls.py`` derives these."""
    return DualPlaneHull(signed_hull(points))
