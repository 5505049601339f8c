"""The two kinds of uncertainty band: :class:`PointBand` ``U_p`` and :class:`LineBand` ``U_l``.

``U_p`` is swept by the dual line of a point moving in a convex polygon; ``U_l`` by the
dual point of a line through a point of the polygon with its direction in a cone
(paper, Section 4.3; the characterisations are in :mod:`exactgeo.bands`). Exact.
"""

from __future__ import annotations

from ..errors import DegenerateError, InvalidShapeError
from ..intervals import Interval
from .base import _Band
from .convex import (
    _ONE,
    _ZERO,
    Point,
    _as_direction,
    _as_pair,
    _as_polygon,
    _check_cone,
    _is_sequence_like,
)
from .directions import direction_cone_from_angles

__all__ = ["PointBand", "LineBand"]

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
