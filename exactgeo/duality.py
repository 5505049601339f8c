"""The dual map (paper, Appendix A) and the signed dual points of wrenches. All exact.

Conventions (``docs/conventions.md``, "The dual map" and "Wrenches"; derivations in
``proofs/duality.py``):

* Property 1: the line ``(a, b, c)`` <-> the signed point with the same coefficient vector
  ``(a, b, c)`` (affine ``(a/c, b/c)``). An involution that preserves incidence and sides:
  ``dual_line(P).side(dual_point(l)) == l.side(P)`` because both are ``sign(l . P)``.
* A wrench is ``w = (f_x, f_y, tau)``, tau about the reference point r (the origin of the
  dual plane), CCW positive. Its signed dual point is ``H(w) = (-f_y, f_x, tau)``: H is the
  rotation by +90 degrees about the tau axis (orthogonal, det +1).
* The line of action of w is the oriented line ``(f_y, -f_x, -tau)``: the points x with
  ``x x f = tau``. Its direction ``(b, -a)`` is ``-f`` (its positive side is the right of
  the force), so Property 1 applied to it gives ``-H(w)``: the same projective point as
  ``H(w)``, whose sign is the sign of tau by definition. ``dual_point(-line_of_action(w))``
  is exactly ``H(w)``.
* A pure torque (``f = 0``, ``tau != 0``) has the line at infinity ``(0, 0, -tau)`` as its
  line of action; its dual point ``H(w) = (0, 0, tau)`` is the origin with the sign of tau.
  A force through r (``tau = 0``) has a dual point at infinity. ``w = 0`` is refused.
* Proposition 3: the wrench-space plane ``{w : n . w = 0}`` is the dual-plane line with
  coefficients ``H(n)``; ``{n . w > 0}`` is its positive side (``H`` is orthogonal), and
  its normal n is the dual point ``H(n)`` of that line.
"""

from __future__ import annotations

from .errors import DegenerateError, InvalidShapeError
from .numbers import Q, fmpq
from .primitives import (
    HPoint,
    Line,
    _as_hpoint,
    _det3,
    _is_sequence_like,
    _is_zero3,
    as_vector3,
)
from .signs import Sign, sign_of

__all__ = [
    "dual_point",
    "dual_line",
    "dual",
    "as_wrench",
    "wrench_dual",
    "wrench_from_dual",
    "line_of_action",
    "plane_dual_line",
    "plane_normal_dual_point",
    "signed_orientation",
    "paper_main_text_dual",
]


def dual_point(line: Line) -> HPoint:
    """Property 1: the signed point with the same coefficient vector as ``line``. Exact.

    ``(a, b, c)`` -> ``HPoint(a, b, c)``: affine ``(a/c, b/c)`` with the sign of c. A line
    through the origin (``c = 0``) gives a point at infinity; the line at infinity gives
    the origin."""
    if not isinstance(line, Line):
        raise InvalidShapeError(f"dual_point: expected a Line, got {type(line).__name__}")
    return HPoint._raw(*line.coefficients)


def dual_line(P) -> Line:
    """Property 1 backwards: the line with the same coefficient vector as the point. Exact.

    ``P`` is an :class:`HPoint` or an affine pair (its "+" point): the affine point p maps
    to the line ``p . x + 1 = 0`` (polarity in the unit circle). The origin maps to the
    line at infinity."""
    if isinstance(P, HPoint):
        return Line._raw(*P.coordinates)
    if isinstance(P, Line):
        raise InvalidShapeError("dual_line: expected a point (HPoint or (x, y)), got a Line")
    x, y = _as_pair(P, "dual_line")
    return Line._raw(x, y, fmpq(1))


def _as_pair(p, who):
    if not _is_sequence_like(p) or len(p) != 2:
        raise InvalidShapeError(f"{who}: expected an HPoint or an affine pair (x, y), got {p!r}")
    return Q(p[0]), Q(p[1])


def dual(x):
    """The dual map of Property 1: a :class:`Line` -> :class:`HPoint`, an :class:`HPoint`
    or affine pair -> :class:`Line`. Exact. ``dual(dual(l)) == l`` and
    ``dual(dual(P)) == P`` (same coefficients)."""
    if isinstance(x, Line):
        return dual_point(x)
    return dual_line(x)


def as_wrench(w) -> tuple[fmpq, fmpq, fmpq]:
    """``w`` as an exact wrench ``(f_x, f_y, tau)``. Exact. Raises
    :class:`InvalidShapeError` unless ``w`` is a sequence of three numbers (an
    :class:`HPoint` or :class:`Line` is refused: convert with :func:`wrench_from_dual`)."""
    if isinstance(w, (HPoint, Line)):
        raise InvalidShapeError(
            f"expected a wrench (f_x, f_y, tau), got a {type(w).__name__}; "
            "use wrench_from_dual for a dual point"
        )
    return as_vector3(w)


def _nonzero_wrench(w, who):
    v = as_wrench(w)
    if _is_zero3(v):
        raise DegenerateError(f"{who}: the zero wrench has no dual point or line of action")
    return v


def wrench_dual(w) -> HPoint:
    """The signed dual point ``H(w) = (-f_y, f_x, tau)`` of ``w = (f_x, f_y, tau)``. Exact.

    Affine point ``(-f_y/tau, f_x/tau)`` with the sign of tau; at infinity when tau = 0.
    Raises :class:`DegenerateError` for ``w = 0``."""
    fx, fy, tau = _nonzero_wrench(w, "wrench_dual")
    return HPoint._raw(-fy, fx, tau)


def wrench_from_dual(P) -> tuple[fmpq, fmpq, fmpq]:
    """The inverse of :func:`wrench_dual`: ``(X, Y, W) -> (f_x, f_y, tau) = (Y, -X, W)``.
    Exact. ``P`` is an :class:`HPoint` (an affine pair is taken as its "+" point)."""
    if not isinstance(P, HPoint):
        x, y = _as_pair(P, "wrench_from_dual")
        P = HPoint._raw(x, y, fmpq(1))
    return (P.Y, -P.X, P.W)


def line_of_action(w) -> Line:
    """The line of action ``{x : x x f = tau}`` of ``w``: ``Line(f_y, -f_x, -tau)``. Exact.

    Orientation: its direction is ``-f`` (see the module docstring); use
    ``-line_of_action(w)`` for the line directed along f. For a pure torque (f = 0) this is
    the line at infinity ``(0, 0, -tau)``. Raises :class:`DegenerateError` for ``w = 0``."""
    fx, fy, tau = _nonzero_wrench(w, "line_of_action")
    return Line._raw(fy, -fx, -tau)


def plane_dual_line(n) -> Line:
    """Proposition 3: the wrench-space plane ``{w : n . w = 0}`` as the dual-plane line
    with coefficients ``H(n) = (-n_y, n_x, n_tau)``. Exact.

    Guarantee: ``sign(n . w) == plane_dual_line(n).side(wrench_dual(w))`` for every wrench
    w (H is orthogonal), so the positive side is preserved. Raises
    :class:`DegenerateError` for ``n = 0``."""
    nx, ny, nt = _nonzero_wrench(n, "plane_dual_line")
    return Line._raw(-ny, nx, nt)


def plane_normal_dual_point(n) -> HPoint:
    """Proposition 3: the normal n of a wrench-space plane as the dual point ``H(n)`` (equal
    to ``wrench_dual(n)`` and to ``dual_point(plane_dual_line(n))``). Exact."""
    return wrench_dual(n)


def signed_orientation(P, Q_, R) -> Sign:
    """``sign det[P; Q; R]`` of three signed points (rows). Exact.

    Equals ``orient2d`` of the affine points times the product of the signs (for finite
    points; ``proofs/signed_hulls.py``). Affine pairs are taken as "+" points."""
    return sign_of(
        _det3(_as_hpoint(P).coordinates, _as_hpoint(Q_).coordinates, _as_hpoint(R).coordinates)
    )


def paper_main_text_dual(w) -> tuple[fmpq, fmpq]:
    """The formula printed in the paper's §3.2: ``F' = (f_y/|tau|, -f_x/|tau|)``. Exact.

    Kept only to exhibit the paper's slip: it equals the affine point of
    :func:`wrench_dual` when tau < 0 and its mirror image through the origin when tau > 0
    (``proofs/duality.py``). Do not use it for geometry. Raises :class:`DegenerateError`
    when tau = 0 (the formula divides by |tau|)."""
    fx, fy, tau = as_wrench(w)
    if tau == 0:
        raise DegenerateError("paper_main_text_dual: tau = 0, the formula divides by |tau|")
    t = abs(tau)
    return (fy / t, -fx / t)
