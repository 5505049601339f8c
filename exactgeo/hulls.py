"""Exact hulls: planar convex hulls and signed hulls (cones of rays in R^3).

* :func:`convex_hull` / :func:`convex_hull_indices`: Andrew's monotone chain with exact
  orientation tests; float input is filtered (Akl-Toussaint box discarding, vectorised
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
"""

from __future__ import annotations

import enum

import numpy as np

from .errors import DegenerateError, InvalidNumberError, InvalidShapeError
from .numbers import Q, fmpq
from .primitives import (
    HPoint,
    Line,
    _cross3,
    _dot3,
    _is_zero3,
    _normalize_positive,
    _orient,
    as_point,
    as_vector3,
)
from .predicates import orient2d
from .predicates.orientation import _orient2d_float_points
from .signs import Membership, Sign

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


# ----------------------------------------------------------------------------------------
# planar convex hull

#: Inputs with at most this many points take the scalar monotone chain (Python floats and
#: the scalar filtered orient2d); larger float inputs the vectorised one.
_SMALL_HULL = 48

#: After this many vectorised rounds of the chain reduction, the rest of the chain is
#: scanned sequentially (a long cascade of removals would otherwise cost one round each).
_MAX_ROUNDS = 48

_TWO53 = 2**53

#: Above this many points left after the box, they are also tested against the edges of
#: the candidates' polygon (one vectorised exact orient2d pass per edge).
_EDGE_FILTER_MIN = 4096


def convex_hull(points) -> list[tuple[fmpq, fmpq]]:
    """The strictly convex hull of a finite set of affine points. Exact.

    Returns the hull vertices counter-clockwise, starting at the lexicographically
    smallest point (smallest x, then smallest y); duplicates and points on hull edges
    are dropped; the result does not depend on the input order. Degenerate input: one
    distinct point gives ``[p]``; collinear points give the two extreme points
    ``[min, max]``. Raises :class:`DegenerateError` for no points and
    :class:`InvalidShapeError` for malformed points.

    Input whose coordinates are all binary64 values (a float array, or floats and ints
    up to 2^53) takes the filtered path (:func:`convex_hull_indices`): Akl-Toussaint
    discarding and a vectorised monotone chain decided by the exact
    :func:`~exactgeo.predicates.orient2d` stages; other input (rationals, decimal
    strings, large ints) the exact ``fmpq`` monotone chain. Both are exact.
    """
    pts, X = _hull_input(points)
    if X is not None:
        idx = _hull_indices_float(X)
        return [(_q(x), _q(y)) for x, y in X[idx].tolist()]
    return [pts[i] for i in _hull_indices_exact(pts)]


def convex_hull_indices(points) -> np.ndarray:
    """Indices (int array) into ``points`` of the vertices of :func:`convex_hull`. Exact.

    Same order as :func:`convex_hull` (counter-clockwise from the lexicographically
    smallest vertex); among duplicate points the first occurrence is reported. Same
    input and errors as :func:`convex_hull`. For a float array of shape (n, 2) it works
    without building any ``fmpq`` unless a turn cannot be decided by the float filter
    and the adaptive stage.
    """
    pts, X = _hull_input(points)
    if X is not None:
        return _hull_indices_float(X)
    return np.asarray(_hull_indices_exact(pts), dtype=np.intp)


def _q(x: float) -> fmpq:
    n, d = x.as_integer_ratio()
    return fmpq(n, d)


def _hull_input(points):
    """``(pts, X)``: X a finite float64 array (n, 2) when every coordinate is exactly a
    binary64 number (pts is then None), else X None and pts the exact points."""
    if isinstance(points, np.ndarray):
        X = _float_array(points)
        if X is not None:
            if len(X) == 0:
                raise DegenerateError("convex_hull: no points given")
            return None, X
        seq = list(points)
    else:
        try:
            seq = list(points)
        except TypeError:
            raise InvalidShapeError("convex_hull: expected an iterable of (x, y) points") from None
        X = _float_list(seq)
        if X is not None:
            return None, X
    if not seq:
        raise DegenerateError("convex_hull: no points given")
    try:
        pts = [as_point(p) for p in seq]
    except TypeError:
        raise InvalidShapeError("convex_hull: expected an iterable of (x, y) points") from None
    return pts, None


def _float_array(a: np.ndarray):
    if a.ndim != 2 or a.shape[1] != 2:
        if a.size == 0:
            return np.empty((0, 2))
        return None
    k = a.dtype.kind
    if k == "f" and a.dtype.itemsize <= 8:
        X = np.ascontiguousarray(a, dtype=np.float64)
    elif k in "iu" and (a.size == 0 or (int(a.max()) <= _TWO53 and int(a.min()) >= -_TWO53)):
        X = a.astype(np.float64)
    else:
        return None
    if not np.isfinite(X).all():
        bad = int(np.flatnonzero(~np.isfinite(X).all(axis=1))[0])
        raise InvalidNumberError(f"convex_hull: point {bad} must have finite coordinates, got {X[bad].tolist()}")
    return X


def _float_list(seq):
    """A float64 array for a list of pairs of floats / ints up to 2^53, else None."""
    if not seq:
        return None
    try:
        types = {type(c) for p in seq for c in p}
    except TypeError:
        return None
    if not types <= {float, int, np.float64}:
        return None
    if int in types and not all(-_TWO53 <= c <= _TWO53 for p in seq for c in p if type(c) is int):
        return None
    try:
        X = np.array(seq, dtype=np.float64)
    except (ValueError, TypeError):
        return None
    if X.ndim != 2 or X.shape[1] != 2 or not np.isfinite(X).all():
        return None  # the exact path raises the precise error
    return X


def _hull_indices_exact(pts) -> list[int]:
    """Monotone chain on exact points (any numbers), with exact orientation values."""
    order = sorted(range(len(pts)), key=pts.__getitem__)
    uniq = [order[0]]
    for i in order[1:]:
        if pts[i] != pts[uniq[-1]]:
            uniq.append(i)
    if len(uniq) == 1:
        return uniq

    def chain(seq):
        out: list = []
        for i in seq:
            while len(out) >= 2 and _orient(pts[out[-2]], pts[out[-1]], pts[i]) <= 0:
                out.pop()
            out.append(i)
        return out

    return chain(uniq)[:-1] + chain(uniq[::-1])[:-1]


def _scalar_chain(X, seq) -> list[int]:
    """Sequential monotone chain over the rows ``seq`` of X (Python floats, exact turns)."""
    pts = X[seq].tolist()
    out: list = []
    for j, p in enumerate(pts):
        while len(out) >= 2 and orient2d(pts[out[-2]], pts[out[-1]], p) <= 0:
            out.pop()
        out.append(j)
    return [int(seq[j]) for j in out]


def _sorted_unique(X, idx) -> np.ndarray:
    """The rows ``idx`` (increasing) of X in lexicographic order, first occurrence of each
    point (ties in x ordered by y then by index; equal points keep the first)."""
    x = X[:, 0].take(idx)
    order = np.argsort(x)
    xs = x[order]
    eq = xs[1:] == xs[:-1]
    if eq.any():
        tied = np.zeros(len(idx), dtype=bool)
        tied[1:] |= eq
        tied[:-1] |= eq
        T = np.flatnonzero(tied)
        gid = np.cumsum(np.concatenate(([True], ~eq)))
        sub = order[T]
        order[T] = sub[np.lexsort((sub, X[:, 1].take(idx[sub]), gid[T]))]
    idx = idx[order]
    if len(idx) > 1:
        P = X.take(idx, axis=0)
        new = np.empty(len(idx), dtype=bool)
        new[0] = True
        np.not_equal(P[1:, 0], P[:-1, 0], out=new[1:])
        new[1:] |= P[1:, 1] != P[:-1, 1]
        idx = idx[new]
    return idx


def _vector_chain(Xs) -> np.ndarray:
    """One monotone chain over the rows of Xs (lexicographically increasing for the lower
    chain, decreasing for the upper), by rounds of simultaneous removals; returns the
    kept row positions.

    Invariant: the chain keeps its first and last point, and a point is removed only when
    its turn with its current neighbours is not strictly left (exact sign), so it is not a
    vertex of this chain (a run of such points is a convex arc above the chord joining the
    kept neighbours). Only the kept neighbours of removed points are re-tested. Stops when
    every turn is a strict left turn.
    """
    chain = np.arange(len(Xs))
    dirty = np.ones(len(chain), dtype=bool)
    dirty[0] = dirty[-1] = False
    for _ in range(_MAX_ROUNDS):
        pos = np.flatnonzero(dirty)
        if len(pos) == 0:
            return chain
        c = chain[pos]
        s = _orient2d_float_points(
            Xs.take(chain[pos - 1], axis=0), Xs.take(c, axis=0), Xs.take(chain[pos + 1], axis=0)
        )
        rem = pos[s <= 0]
        if len(rem) == 0:
            return chain
        keep = np.ones(len(chain), dtype=bool)
        keep[rem] = False
        left = np.cumsum(keep)[rem] - 1  # new index of the kept left neighbour
        chain = chain[keep]
        dirty = np.zeros(len(chain), dtype=bool)
        dirty[left] = True
        dirty[np.minimum(left + 1, len(chain) - 1)] = True
        dirty[0] = dirty[-1] = False
    return np.asarray(_scalar_chain(Xs, chain), dtype=np.intp)


def _candidate_polygon(X, cand):
    """The exact hull (CCW, a (k, 2) array) of the candidate extreme points, or None when
    it has fewer than 3 vertices."""
    seq = _sorted_unique(X, cand)
    if len(seq) < 3:
        return None
    H = _scalar_chain(X, seq)[:-1] + _scalar_chain(X, seq[::-1])[:-1]
    return X[H] if len(H) >= 3 else None


def _interior_box(V):
    """An axis-parallel box strictly inside the convex polygon V (CCW, strictly convex):
    a heuristic box whose four corners are checked with exact orient2d against every
    edge (the closed box is then inside the open polygon), or None."""
    # heuristic box from the diagonal extremes, shrunk about its centre
    x = np.sort(V[:, 0])
    y = np.sort(V[:, 1])
    xl, xh = float(x[1]), float(x[-2])
    yl, yh = float(y[1]), float(y[-2])
    if not (xl < xh and yl < yh):
        return None
    cx, cy = 0.5 * xl + 0.5 * xh, 0.5 * yl + 0.5 * yh
    for t in (1.0 - 2.0**-20, 1.0 - 2.0**-10, 0.99, 0.97, 0.93, 0.85, 0.7, 0.5):
        hx, hy = t * (0.5 * xh - 0.5 * xl), t * (0.5 * yh - 0.5 * yl)
        box = (cx - hx, cy - hy, cx + hx, cy + hy)
        corners = np.array([[box[0], box[1]], [box[2], box[1]], [box[2], box[3]], [box[0], box[3]]])
        if not np.isfinite(corners).all():
            return None
        k = len(V)
        E0 = np.repeat(V, 4, axis=0)
        E1 = np.repeat(np.roll(V, -1, axis=0), 4, axis=0)
        C = np.tile(corners, (k, 1))
        if (_orient2d_float_points(E0, E1, C) > 0).all():
            return box
    return None


def _hull_indices_float(X) -> np.ndarray:
    """Exact hull vertex indices of a finite float64 array (n, 2) (see convex_hull)."""
    n = len(X)
    if n <= _SMALL_HULL:
        seq = _sorted_unique(X, np.arange(n))
        if len(seq) == 1:
            return seq
        return np.asarray(_scalar_chain(X, seq)[:-1] + _scalar_chain(X, seq[::-1])[:-1], dtype=np.intp)
    x, y = X[:, 0], X[:, 1]
    with np.errstate(all="ignore"):
        s, d = x + y, x - y  # only to pick candidate extreme points (any choice is sound)
    cand = np.unique(
        np.array(
            [x.argmin(), x.argmax(), y.argmin(), y.argmax(), s.argmin(), s.argmax(), d.argmin(), d.argmax()]
        )
    )
    V = _candidate_polygon(X, cand)
    box = None if V is None else _interior_box(V)
    if box is None:
        keep = np.arange(n)
    else:
        # Akl-Toussaint: points in the closed box are interior points of the hull of the
        # candidates, so not vertices; exact comparisons of floats
        inside = (x >= box[0]) & (x <= box[2]) & (y >= box[1]) & (y <= box[3])
        keep = np.flatnonzero(~inside)
    if V is not None and len(keep) > _EDGE_FILTER_MIN:
        # then the polygon itself: strictly left of every edge (exact signs) = interior
        Xk = X.take(keep, axis=0)  # one gather; every edge test then reads it in order
        inside = np.ones(len(keep), dtype=bool)
        k = len(V)
        for i in range(k):
            j = (i + 1) % k
            inside &= _orient2d_float_points(V[i : i + 1], V[j : j + 1], Xk) > 0
        keep = keep[~inside]
    seq = _sorted_unique(X, keep)
    if len(seq) == 1:
        return seq
    Xs = X.take(seq, axis=0)  # sorted copy: the chain rounds then read it in increasing order
    m = len(seq)
    lower = _vector_chain(Xs)
    upper = (m - 1) - _vector_chain(Xs[::-1])
    return seq[np.concatenate([lower[:-1], upper[:-1]])]


# ----------------------------------------------------------------------------------------
# cones of rays in R^3


class ConeKind(enum.Enum):
    """The shape of a polyhedral cone in R^3 (dimension, lineality dimension).

    RAY (1, 0); LINE (1, 1); SECTOR (2, 0): a planar angle < pi; HALF_PLANE (2, 1): a
    half-plane of a plane through 0 (it contains a line); PLANE (2, 2); POINTED (3, 0);
    WEDGE (3, 1): a dihedral wedge, two half-spaces whose planes meet in a line;
    HALF_SPACE (3, 2); SPACE (3, 3): all of R^3.
    """

    RAY = "ray"
    LINE = "line"
    SECTOR = "sector"
    HALF_PLANE = "half-plane"
    PLANE = "plane"
    POINTED = "pointed"
    WEDGE = "wedge"
    HALF_SPACE = "half-space"
    SPACE = "space"


_KIND = {
    (1, 0): ConeKind.RAY,
    (1, 1): ConeKind.LINE,
    (2, 0): ConeKind.SECTOR,
    (2, 1): ConeKind.HALF_PLANE,
    (2, 2): ConeKind.PLANE,
    (3, 0): ConeKind.POINTED,
    (3, 1): ConeKind.WEDGE,
    (3, 2): ConeKind.HALF_SPACE,
    (3, 3): ConeKind.SPACE,
}


def _dedup_rays(vectors) -> list:
    """Keep the first vector of each positive-scale class, in order."""
    seen = set()
    out = []
    for v in vectors:
        key = _normalize_positive(v)
        if key not in seen:
            seen.add(key)
            out.append(v)
    return out


def _rank3(vectors) -> int:
    vs = [v for v in vectors if not _is_zero3(v)]
    if not vs:
        return 0
    g0 = vs[0]
    m = None
    for v in vs[1:]:
        c = _cross3(g0, v)
        if not _is_zero3(c):
            m = c
            break
    if m is None:
        return 1
    for v in vs:
        if _dot3(m, v) != 0:
            return 3
    return 2


def _neg3(v):
    return (-v[0], -v[1], -v[2])


class SignedCone:
    """The closed convex cone ``{sum_i lambda_i v_i : lambda_i >= 0}`` of non-zero 3-vectors.

    The generators are homogeneous vectors: :class:`HPoint` (signed points of the dual
    plane), wrenches ``(f_x, f_y, tau)``, or any exact 3-vectors; the cone does not
    interpret them. It is represented exactly by ``equations`` E and ``facets`` F:
    ``cone = {x : e . x = 0 for e in E, f . x >= 0 for f in F}``, where the facets are the
    relative facets inside the linear span of the generators. In dimension 3 the facet
    normals are cross products of pairs of generators (every such product with all
    generators on its non-negative side is a facet); in dimension 2 they are ``m x v_i``
    (m the span's normal); a ray has the single "facet" ``v`` (its apex).

    Membership (:meth:`contains`) is relative to R^3: INSIDE means in the interior. A cone
    of dimension < 3 has no interior, so its points are BOUNDARY (use
    :meth:`contains_relative` for the relative interior). Exact.
    """

    __slots__ = ("_generators", "_equations", "_facets", "_dimension", "_lineality", "_kind")

    def __init__(self, generators):
        try:
            gens = [as_vector3(g) for g in generators]
        except TypeError:
            raise InvalidShapeError(
                "SignedCone: expected an iterable of 3-vectors or HPoints"
            ) from None
        if not gens:
            raise DegenerateError("SignedCone: no generators (the cone {0} is not supported)")
        for g in gens:
            if _is_zero3(g):
                raise DegenerateError("SignedCone: a generator is the zero vector")
        self._generators = tuple(gens)
        d = _rank3(gens)
        self._dimension = d
        g0 = gens[0]
        if d == 1:
            # span = line through g0; equations: two independent normals of g0
            e = (fmpq(1), fmpq(0), fmpq(0))
            if _is_zero3(_cross3(g0, e)):
                e = (fmpq(0), fmpq(1), fmpq(0))
            e1 = _cross3(g0, e)
            e2 = _cross3(g0, e1)
            self._equations = (e1, e2)
            if all(_dot3(g0, g) > 0 for g in gens):
                self._facets = (g0,)
                self._lineality = 0
            else:
                self._facets = ()
                self._lineality = 1
        elif d == 2:
            m = None
            for g in gens[1:]:
                c = _cross3(g0, g)
                if not _is_zero3(c):
                    m = c
                    break
            self._equations = (m,)
            cands = []
            for g in gens:
                n = _cross3(m, g)
                for h in (n, _neg3(n)):
                    if all(_dot3(h, v) >= 0 for v in gens):
                        cands.append(h)
            self._facets = tuple(_dedup_rays(cands))
            self._lineality = 2 - len(self._facets)
        else:
            self._equations = ()
            cands = []
            k = len(gens)
            for i in range(k):
                for j in range(i + 1, k):
                    n = _cross3(gens[i], gens[j])
                    if _is_zero3(n):
                        continue
                    for h in (n, _neg3(n)):
                        if all(_dot3(h, v) >= 0 for v in gens):
                            cands.append(h)
            self._facets = tuple(_dedup_rays(cands))
            self._lineality = 3 - _rank3(self._facets)
        self._kind = _KIND[(self._dimension, self._lineality)]

    # -- description ------------------------------------------------------------------

    @property
    def generators(self) -> tuple:
        """The generators as given (exact 3-tuples), in input order."""
        return self._generators

    @property
    def equations(self) -> tuple:
        """Normals e with ``e . x = 0`` on the cone (they span the orthogonal complement of
        the generators' span): 0, 1 or 2 of them."""
        return self._equations

    @property
    def facets(self) -> tuple:
        """Inward normals of the relative facets (``f . x >= 0`` on the cone), without
        repetition up to positive scale."""
        return self._facets

    def halfspaces(self) -> tuple:
        """All rows h with ``cone = {x : h . x >= 0 for every h}``: the facets plus each
        equation with both signs. Exact."""
        rows = list(self._facets)
        for e in self._equations:
            rows.append(e)
            rows.append(_neg3(e))
        return tuple(rows)

    @property
    def dimension(self) -> int:
        """Dimension of the cone (= rank of the generators): 1, 2 or 3."""
        return self._dimension

    @property
    def lineality_dimension(self) -> int:
        """Dimension of the largest linear subspace contained in the cone."""
        return self._lineality

    @property
    def is_pointed(self) -> bool:
        """True iff the cone contains no line (lineality 0). Exact."""
        return self._lineality == 0

    @property
    def kind(self) -> ConeKind:
        """The :class:`ConeKind` (dimension, lineality)."""
        return self._kind

    def extreme_rays(self) -> tuple:
        """The extreme rays of a pointed cone, one generator per ray. Exact.

        RAY: the generator; SECTOR: the two boundary rays ``(r1, r2)`` ordered so that
        ``r1 x r2`` is a positive multiple of ``equations[0]``; POINTED: the rays in cyclic
        order, counter-clockwise seen from inside the cone (``det[c, r_i, r_i+1] > 0`` for c
        interior), each consecutive pair spanning a facet. Raises
        :class:`DegenerateError` when the cone is not pointed."""
        if not self.is_pointed:
            raise DegenerateError(f"a {self._kind.value} cone contains a line: no extreme rays")
        gens = self._generators
        if self._dimension == 1:
            return (gens[0],)
        if self._dimension == 2:
            rays = []
            for f in self._facets:
                tight = [g for g in gens if _dot3(f, g) == 0]
                rays.append(tight[0])
            r1, r2 = rays
            if _dot3(_cross3(r1, r2), self._equations[0]) < 0:
                r1, r2 = r2, r1
            return (r1, r2)
        # pointed, dimension 3: a generator is extreme iff tight on >= 2 facets
        tight_sets = []
        rays = []
        for g in _dedup_rays(gens):
            t = frozenset(i for i, f in enumerate(self._facets) if _dot3(f, g) == 0)
            if len(t) >= 2:
                rays.append(g)
                tight_sets.append(t)
        # walk the cycle: consecutive rays share a facet
        order = [0]
        used = {0}
        while len(order) < len(rays):
            cur = tight_sets[order[-1]]
            nxt = next(
                j for j in range(len(rays)) if j not in used and cur & tight_sets[j]
            )
            order.append(nxt)
            used.add(nxt)
        rays = [rays[i] for i in order]
        c = rays[0]
        for r in rays[1:]:
            c = tuple(c[i] + r[i] for i in range(3))
        if _dot3(_cross3(rays[0], rays[1]), c) < 0:
            rays = [rays[0]] + rays[:0:-1]
        return tuple(rays)

    # -- membership -------------------------------------------------------------------

    def contains(self, v) -> Membership:
        """Where the vector v lies with respect to the closed cone, in R^3. Exact.

        INSIDE: interior of the cone (only possible when :attr:`dimension` is 3; every
        vector for SPACE). BOUNDARY: in the cone but not interior; every vector of a cone
        of dimension < 3 (no interior in R^3); the apex 0 of a cone that is not SPACE.
        OUTSIDE: not in the cone. ``v`` is a 3-vector or an :class:`HPoint`."""
        x = as_vector3(v)
        for e in self._equations:
            if _dot3(e, x) != 0:
                return Membership.OUTSIDE
        tight = False
        for f in self._facets:
            s = _dot3(f, x)
            if s < 0:
                return Membership.OUTSIDE
            if s == 0:
                tight = True
        if self._dimension < 3 or tight:
            return Membership.BOUNDARY
        return Membership.INSIDE

    def contains_relative(self, v) -> Membership:
        """Like :meth:`contains` but relative to the linear span of the generators: INSIDE
        means in the relative interior (``sum lambda_i v_i`` with every ``lambda_i > 0``),
        BOUNDARY on a relative facet, OUTSIDE not in the cone. Exact."""
        x = as_vector3(v)
        for e in self._equations:
            if _dot3(e, x) != 0:
                return Membership.OUTSIDE
        tight = False
        for f in self._facets:
            s = _dot3(f, x)
            if s < 0:
                return Membership.OUTSIDE
            if s == 0:
                tight = True
        return Membership.BOUNDARY if tight else Membership.INSIDE

    def __repr__(self) -> str:
        return f"SignedCone(kind={self._kind.value}, generators={len(self._generators)})"


WrenchCone = SignedCone
"""Alias of :class:`SignedCone` for cones of wrenches (same class, same semantics)."""


def signed_hull(points) -> SignedCone:
    """The signed hull of signed points: the cone of their homogeneous vectors. Exact.

    ``points`` are :class:`HPoint` (an affine pair is taken as its "+" point). A signed point
    P is in the hull iff ``hull.contains(P)`` is not OUTSIDE; scaling P by a positive
    factor does not change the answer, taking the antipode usually does. Property 3: for
    points of one sign the "+" (or "-") affine part is the ordinary convex hull
    (``proofs/signed_hulls.py``)."""
    vs = []
    for p in points:
        if isinstance(p, HPoint):
            vs.append(p.coordinates)
        else:
            x, y = as_point(p)
            vs.append((x, y, fmpq(1)))
    return SignedCone(vs)


def cone_of_wrenches(wrenches) -> SignedCone:
    """The cone of non-negative combinations of wrenches, in *wrench space*. Exact.

    Its generators are the wrenches ``(f_x, f_y, tau)`` themselves and ``contains`` takes a
    wrench. The same cone in the dual plane is
    ``signed_hull([wrench_dual(w) for w in wrenches])``; since ``wrench_dual`` is linear
    and invertible (a rotation), ``cone_of_wrenches(ws).contains(w)`` equals
    ``signed_hull(map(wrench_dual, ws)).contains(wrench_dual(w))`` for every w."""
    from .duality import as_wrench

    return SignedCone([as_wrench(w) for w in wrenches])


# ----------------------------------------------------------------------------------------
# affine pieces of a signed hull in the dual plane


def _J(v):
    return (-v[1], v[0])


class DualPlanePiece:
    """A closed convex region ``{x : a_i x + b_i y + c_i >= 0}`` of the dual plane. Exact.

    Attributes: ``sign`` (POSITIVE for the "+" piece of a signed hull, NEGATIVE for the
    "-" piece), ``halfplanes`` (the :class:`Line` s whose closed non-negative sides define
    the region; a line at infinity ``(0, 0, c)`` is the constant condition ``c >= 0``),
    ``is_empty``, ``dimension`` (-1 when empty, else 0, 1 or 2), ``contains_line``,
    ``is_bounded``, and for a non-empty region without a line:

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

    @property
    def is_bounded(self) -> bool:
        """True iff the region is empty or bounded. Exact."""
        return self.is_empty or (not self.contains_line and not self.rays)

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
