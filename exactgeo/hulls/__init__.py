"""Exact hulls: planar convex hulls and signed hulls (cones of rays in R^3).

* :func:`convex_hull` / :func:`convex_hull_indices`: Andrew's monotone chain with exact
  orientation tests; float input is filtered (Akl-Toussaint box and fan discarding, vectorised
  chain rounds, the certified orient2d stages), other input runs in ``fmpq``.
* :class:`SignedCone` (alias :data:`WrenchCone`): the cone ``{sum lambda_i v_i,
  lambda_i >= 0}`` of non-zero homogeneous 3-vectors (signed points or wrenches), held
  exactly as ``{x : E x = 0, H x >= 0}``. This is Property 3 of the paper done right: the
  non-negative combinations of wrenches are a cone of rays, and its dual picture (the
  *signed hull* of the dual points) is the spherical hull, not a planar polygon; with
  mixed signs it is unbounded (paper Fig. 4b). See ``docs/conventions.md`` and
  ``proofs/signed_hulls.py``.
* :func:`signed_hull_in_dual_plane`: the affine pieces of a signed hull, for drawing and
  for point tests in the dual plane: the "+" piece ``{x : (x, 1) in C}`` and the "-" piece
  ``{x : -(x, 1) in C}``, each an exact (possibly unbounded) convex region.

Everything is exact (``fmpq``, or float input decided by exact predicates); nothing is
certified-with-undetermined here.

Modules: :mod:`.planar` (the convex hull), :mod:`.cones` (signed cones, signed hulls,
cones of wrenches), :mod:`.dual_plane` (the affine pieces of a signed hull). This package
re-exports every public name.
"""

from .cones import ConeKind, SignedCone, WrenchCone, cone_of_wrenches, signed_hull
from .dual_plane import DualPlaneHull, DualPlanePiece, signed_hull_in_dual_plane
from .planar import convex_hull, convex_hull_indices

__all__ = [
    "convex_hull",
    "convex_hull_indices",
    "ConeKind",
    "SignedCone",
    "WrenchCone",
    "signed_hull",
    "cone_of_wrenches",
    "DualPlanePiece",
    "DualPlaneHull",
    "signed_hull_in_dual_plane",
]
