"""Directions of the bands: rational cones from angle intervals, pencils of lines.

:func:`direction_cone_from_angles` encloses the directions of an angle interval in a
rational cone (certified outward); :func:`pencil_dual_segment` is the dual picture of the
lines through a point with directions in a cone.
"""

from __future__ import annotations

from ..errors import DegenerateError
from ..intervals import Interval, as_interval, cos_interval, sin_interval
from ..numbers import fmpq
from .convex import _as_direction, _as_pair, _check_cone, _cross, _dot

__all__ = ["direction_cone_from_angles", "pencil_dual_segment", "PI_LOWER_BOUND"]

#: A rational lower bound of pi (3.14159 < pi). An angle interval at least this wide is
#: refused by :func:`direction_cone_from_angles`: its directions need not fit in a cone of
#: angle < pi.
PI_LOWER_BOUND = fmpq(314159, 100000)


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
