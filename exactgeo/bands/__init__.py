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

Modules: :mod:`.convex` (input checks and the exact convex clipping), :mod:`.base` (the
membership machinery every band shares, :class:`HalfPlane`, :class:`BandWitness`),
:mod:`.point_and_line` (:class:`PointBand`, :class:`LineBand`), :mod:`.directions`
(direction cones from angle intervals, the dual segment of a pencil). This package
re-exports every public name.
"""

from .base import BandWitness, HalfPlane
from .directions import PI_LOWER_BOUND, direction_cone_from_angles, pencil_dual_segment
from .point_and_line import LineBand, PointBand

__all__ = [
    "HalfPlane",
    "BandWitness",
    "PointBand",
    "LineBand",
    "direction_cone_from_angles",
    "pencil_dual_segment",
    "PI_LOWER_BOUND",
]
