"""Cones of rays in R^3: signed cones, signed hulls of dual points, cones of wrenches.

A :class:`SignedCone` (alias :data:`WrenchCone`) is the cone ``{sum lambda_i v_i,
lambda_i >= 0}`` of non-zero homogeneous 3-vectors, held exactly as
``{x : E x = 0, H x >= 0}`` (Property 3 of the paper done right, ``proofs/signed_hulls.py``).
Exact.
"""

from __future__ import annotations

import enum

from ..duality import as_wrench
from ..errors import DegenerateError, InvalidShapeError
from ..numbers import fmpq
from ..primitives import (
    HPoint,
    _cross3,
    _dot3,
    _is_zero3,
    _normalize_positive,
    as_point,
    as_vector3,
)
from ..signs import Membership

__all__ = ["ConeKind", "SignedCone", "WrenchCone", "signed_hull", "cone_of_wrenches"]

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
    return SignedCone([as_wrench(w) for w in wrenches])
