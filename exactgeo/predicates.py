"""(placeholder: exact-only orient2d until the filtered predicates land)"""
from .numbers import Q
from .signs import sign_of

__all__ = ["orient2d"]


def orient2d(p, q, r):
    """Exact sign of (q - p) x (r - p): POSITIVE when p, q, r turn counter-clockwise."""
    px, py = Q(p[0]), Q(p[1])
    return sign_of((Q(q[0]) - px) * (Q(r[1]) - py) - (Q(q[1]) - py) * (Q(r[0]) - px))
