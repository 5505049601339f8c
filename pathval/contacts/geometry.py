"""Certified planar geometry on interval vectors: rotations by uncertain angles, products.

A *box* is a pair ``(Interval, Interval)``. Every function here is sound: its result
contains the exact result for every choice of the inputs inside their enclosures.
Correlations between arguments are not tracked (interval arithmetic), so results may be
wider than the true range, never narrower.
"""

from __future__ import annotations

from exactgeo import Interval, Q, cos_interval, sin_interval

__all__ = [
    "Box",
    "box",
    "box_around",
    "add",
    "sub",
    "cross",
    "rotation",
    "rotate",
    "box_hull",
    "boxes_may_overlap",
]

Box = tuple[Interval, Interval]

#: Bounds of rotated enclosures are rounded outward to dyadics of this many bits, so that
#: exact rational bounds stay short (sound: rounding only widens).
PRECISION_BITS = 80


def box(p) -> Box:
    """The point box of an exact point (pair of numbers)."""
    return (Interval.point(Q(p[0])), Interval.point(Q(p[1])))


def box_around(p, rx, ry=None) -> Box:
    """``[p_x ± rx] × [p_y ± ry]`` (ry defaults to rx)."""
    ry = rx if ry is None else ry
    return (Interval.around(Q(p[0]), rx), Interval.around(Q(p[1]), ry))


def add(a: Box, b: Box) -> Box:
    return (a[0] + b[0], a[1] + b[1])


def sub(a: Box, b: Box) -> Box:
    return (a[0] - b[0], a[1] - b[1])


def cross(a: Box, b: Box) -> Interval:
    """``a × b = a_x b_y − a_y b_x`` (positive when b is CCW of a)."""
    return (a[0] * b[1] - a[1] * b[0]).rounded(PRECISION_BITS)


def rotation(angle) -> tuple[Interval, Interval]:
    """``(cos, sin)`` enclosures over an angle or an Interval of angles (radians)."""
    if not isinstance(angle, Interval):
        angle = Interval.point(Q(angle))
    return cos_interval(angle), sin_interval(angle)


def rotate(cs: tuple[Interval, Interval], a: Box) -> Box:
    """``R a`` for every rotation whose (cos, sin) lie in ``cs``."""
    c, s = cs
    return ((c * a[0] - s * a[1]).rounded(PRECISION_BITS), (s * a[0] + c * a[1]).rounded(PRECISION_BITS))


def box_hull(boxes) -> Box:
    boxes = list(boxes)
    return (
        Interval.hull_of(*[b[0] for b in boxes]),
        Interval.hull_of(*[b[1] for b in boxes]),
    )


def boxes_may_overlap(a: Box, b: Box, margin=0) -> bool:
    """False only when the boxes are certainly more than ``margin`` apart on some axis."""
    m = Q(margin)
    return not (
        a[0].hi + m < b[0].lo
        or b[0].hi + m < a[0].lo
        or a[1].hi + m < b[1].lo
        or b[1].hi + m < a[1].lo
    )
