"""Planar vector helpers over interval arrays (any arithmetic of :mod:`exactgeo.arithmetics`).

A vector is a pair ``(x, y)`` of interval arrays; a rotation is the pair ``(cos, sin)``.
Compound results (rotations, cross and dot products) are passed through ``rounded()``,
which rounds exact rational bounds outward to short dyadics and leaves float bounds as
they are. Every function is certified: its result contains every exact result for
inputs within the enclosures.
"""

from __future__ import annotations

import numpy as np

__all__ = ["rotate", "inverse", "cross", "dot", "norm2", "with_tolerance", "rotation"]

_BITS = 80


def rotation(angles):
    """``(cos, sin)`` over an interval array of angles."""
    s, c = angles.trig()
    return c, s


def rotate(cs, ax, ay, bits=_BITS):
    """``R (a_x, a_y)`` for every rotation whose (cos, sin) lie in ``cs`` (``bits``: the
    outward rounding of exact bounds; None: exact)."""
    c, s = cs
    x, y = c * ax - s * ay, s * ax + c * ay
    return (x, y) if bits is None else (x.rounded(bits), y.rounded(bits))


def inverse(cs):
    """The inverse rotation ``(cos, −sin)``."""
    return cs[0], -cs[1]


def cross(ax, ay, bx, by):
    """``a × b = a_x b_y − a_y b_x``."""
    return (ax * by - ay * bx).rounded(_BITS)


def dot(ax, ay, bx, by):
    return (ax * bx + ay * by).rounded(_BITS)


def norm2(ax, ay):
    """``ax² + ay²`` with squares (not products of the enclosure with itself), so that the
    enclosure is > 0 unless both components may be 0 (an edge vector's squared length:
    the divisor of the position along the edge)."""
    return (ax.square() + ay.square()).rounded(_BITS)


def with_tolerance(cls, p, box, zero):
    """``p + box`` (a vertex coordinate within its tolerance), or ``p`` itself where the
    tolerance is 0 (``zero``: a bool or a bool array)."""
    if np.ndim(zero) == 0:
        return p if bool(zero) else p + box
    return cls.where(zero, p, p + box)
