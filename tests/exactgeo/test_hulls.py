"""Tests for exactgeo.hulls: planar convex hulls, signed cones, dual-plane pieces.

Oracles (independent of the library's algorithms):
* hull vertices by brute force: a point is a vertex iff it is not in the convex hull of
  the other points (Caratheodory: some closed triangle or segment of them), in Fractions;
* cone membership by enumerating linearly independent subsets of at most 3 generators
  and solving for the coefficients exactly with fmpq_mat (Caratheodory), and interior /
  relative-interior by the "open direction" test described in `_open_direction`.
A test fails when the library disagrees with an oracle, when an output is not in the
documented order/form, or when a degenerate input does not raise.
"""

import itertools
import random
from fractions import Fraction as F

import pytest
from flint import fmpq, fmpq_mat
from hypothesis import example, given
from hypothesis import strategies as st

from exactgeo import (
    ConeKind,
    DegenerateError,
    HPoint,
    InvalidShapeError,
    Membership,
    Q,
    SignedCone,
    WrenchCone,
    cone_of_wrenches,
    convex_hull,
    signed_hull,
    signed_hull_in_dual_plane,
    wrench_dual,
)

small = st.integers(-4, 4).map(F)
rat = st.fractions(min_value=-10, max_value=10, max_denominator=5)
coord = st.one_of(small, small, rat)
point = st.tuples(coord, coord)
small_point = st.tuples(small, small)
ivec3 = st.tuples(st.integers(-2, 2), st.integers(-2, 2), st.integers(-2, 2)).filter(any)


def fr(x):
    q = Q(x)
    return F(int(q.p), int(q.q))


def orient_f(p, q, r):
    return (q[0] - p[0]) * (r[1] - p[1]) - (q[1] - p[1]) * (r[0] - p[0])


# ---------------------------------------------------------------------------------------
# planar hull oracle


def _on_segment(p, a, b):
    return (
        orient_f(a, b, p) == 0
        and min(a[0], b[0]) <= p[0] <= max(a[0], b[0])
        and min(a[1], b[1]) <= p[1] <= max(a[1], b[1])
    )


def _in_triangle(p, a, b, c):
    o1, o2, o3 = orient_f(a, b, p), orient_f(b, c, p), orient_f(c, a, p)
    return (o1 >= 0 and o2 >= 0 and o3 >= 0) or (o1 <= 0 and o2 <= 0 and o3 <= 0)


def _in_conv(p, others):
    if p in others:
        return True
    for a, b in itertools.combinations(others, 2):
        if _on_segment(p, a, b):
            return True
    for a, b, c in itertools.combinations(others, 3):
        if orient_f(a, b, c) != 0 and _in_triangle(p, a, b, c):
            return True
    return False


def hull_vertices_oracle(points):
    pts = sorted(set(points))
    return {p for p in pts if not _in_conv(p, [q for q in pts if q != p])}


pointsets = st.lists(st.one_of(small_point, point), min_size=1, max_size=9)


@given(pointsets, st.randoms(use_true_random=False))
@example([(F(0), F(0)), (F(1), F(0)), (F(2), F(0))], random.Random(0))  # collinear
@example([(F(1), F(1))] * 3, random.Random(0))  # one distinct point
def test_convex_hull_properties_and_brute_force(pts, rnd):
    """The hull must have exactly the extreme points of the oracle, be strictly convex and
    CCW, start at the lexicographic minimum, contain every input point, and not depend on
    the input order."""
    hull = [tuple(fr(c) for c in v) for v in convex_hull(pts)]
    assert set(hull) == hull_vertices_oracle(pts)
    assert len(hull) == len(set(hull))
    assert hull[0] == min(pts)
    n = len(hull)
    if n >= 3:
        for i in range(n):
            assert orient_f(hull[i], hull[(i + 1) % n], hull[(i + 2) % n]) > 0
        for p in pts:
            assert all(orient_f(hull[i], hull[(i + 1) % n], p) >= 0 for i in range(n))
    elif n == 2:
        assert all(_on_segment(p, hull[0], hull[1]) for p in pts)
        assert hull[0] < hull[1]
    else:
        assert all(p == hull[0] for p in pts)
    shuffled = list(pts)
    rnd.shuffle(shuffled)
    assert convex_hull(shuffled) == convex_hull(pts)


def test_convex_hull_degenerate_inputs():
    """Empty input must raise; malformed points must raise InvalidShapeError."""
    with pytest.raises(DegenerateError):
        convex_hull([])
    with pytest.raises(InvalidShapeError):
        convex_hull([(1, 2, 3)])
    with pytest.raises(InvalidShapeError):
        convex_hull(5)
    assert convex_hull([(2, 2), (0, 0), (1, 1)]) == [(0, 0), (2, 2)]


# ---------------------------------------------------------------------------------------
# cone oracle (fmpq_mat, Caratheodory)


def _col(v):
    return fmpq_mat(3, 1, [fmpq(int(x.numerator), int(x.denominator)) if isinstance(x, F) else fmpq(x) for x in v])


def _mat(vs):
    k = len(vs)
    M = fmpq_mat(3, k)
    for j, v in enumerate(vs):
        c = _col(v)
        for i in range(3):
            M[i, j] = c[i, 0]
    return M


def _independent_subsets(gens):
    out = []
    for k in (1, 2, 3):
        for S in itertools.combinations(gens, k):
            M = _mat(S)
            if M.rank() == k:
                out.append(M)
    return out


def _coeffs(M, v):
    """Exact coefficients lambda with M lambda = v, or None if v is not in the span."""
    Mt = M.transpose()
    lam = (Mt * M).solve(Mt * _col(v))
    return lam if M * lam == _col(v) else None


def oracle_in_cone(gens, v):
    if not any(v):
        return True
    for M in _independent_subsets(gens):
        lam = _coeffs(M, v)
        if lam is not None and all(lam[i, 0] >= 0 for i in range(lam.nrows())):
            return True
    return False


def _open_direction(subsets, v, u):
    """True iff v + eps u is in the cone for some eps > 0. The set of such eps >= 0 is an
    interval [0, e]; it is a finite union of the closed intervals of the simplicial subcones
    (Caratheodory), so e > 0 iff one subcone S with v, u in span(S) has lambda(v) + eps
    lambda(u) >= 0 for small eps > 0, i.e. per coordinate: lambda_j(v) > 0, or = 0 and
    lambda_j(u) >= 0."""
    for M in subsets:
        lv = _coeffs(M, v)
        lu = _coeffs(M, u)
        if lv is None or lu is None:
            continue
        if all(
            lv[j, 0] > 0 or (lv[j, 0] == 0 and lu[j, 0] >= 0) for j in range(lv.nrows())
        ):
            return True
    return False


_AXES = [(1, 0, 0), (-1, 0, 0), (0, 1, 0), (0, -1, 0), (0, 0, 1), (0, 0, -1)]


def oracle_membership(gens, v):
    """INSIDE iff a cross-polytope around v lies in the cone; BOUNDARY iff in the cone."""
    if not oracle_in_cone(gens, v):
        return Membership.OUTSIDE
    subsets = _independent_subsets(gens)
    if all(_open_direction(subsets, v, u) for u in _AXES):
        return Membership.INSIDE
    return Membership.BOUNDARY


def oracle_relative(gens, v):
    """Relative interior iff v - eps g stays in the cone for every generator g (then v is a
    combination with all coefficients > 0)."""
    if not oracle_in_cone(gens, v):
        return Membership.OUTSIDE
    subsets = _independent_subsets(gens)
    if all(_open_direction(subsets, v, tuple(-x for x in g)) for g in gens):
        return Membership.INSIDE
    return Membership.BOUNDARY


cone_gens = st.lists(ivec3, min_size=1, max_size=5)


@given(cone_gens, st.lists(st.tuples(*[st.integers(-3, 3)] * 3), min_size=1, max_size=4))
@example([(1, 0, 0), (0, 1, 0), (0, 0, 1)], [(1, 1, 1), (1, 0, 1), (0, 0, 0), (-1, 1, 1)])
@example([(1, 0, 0), (-1, 0, 0), (0, 1, 0)], [(5, 1, 0), (3, 0, 0), (0, -1, 0)])
@example([(1, 0, 0), (0, 1, 0), (0, 0, 1), (-1, -1, -1)], [(0, 0, 0), (1, 2, 3)])
def test_cone_membership_matches_oracle(gens, vs):
    """contains / contains_relative must agree with the subset-enumeration oracle, and the
    equations + facets must describe the same set (every generator satisfies them)."""
    cone = SignedCone(gens)
    for g in gens:
        assert cone.contains(g) is not Membership.OUTSIDE
    rank = _mat(gens).rank()
    assert cone.dimension == rank
    for v in vs + [tuple(-x for x in gens[0]), tuple(sum(c) for c in zip(*gens))]:
        assert cone.contains(v) is oracle_membership(gens, v), (gens, v)
        assert cone.contains_relative(v) is oracle_relative(gens, v), (gens, v)
    assert cone.is_pointed == (cone.lineality_dimension == 0)
    if cone.is_pointed:
        rays = cone.extreme_rays()
        # every extreme ray is a generator and the rays generate the same cone
        assert all(r in cone.generators for r in rays)
        for v in vs:
            assert oracle_in_cone([tuple(fr(c) for c in r) for r in rays], v) == oracle_in_cone(
                gens, v
            )
    else:
        with pytest.raises(DegenerateError):
            cone.extreme_rays()


@pytest.mark.parametrize(
    "gens,kind",
    [
        ([(1, 0, 0)], ConeKind.RAY),
        ([(1, 0, 0), (2, 0, 0)], ConeKind.RAY),
        ([(1, 0, 0), (-1, 0, 0)], ConeKind.LINE),
        ([(1, 0, 0), (0, 1, 0)], ConeKind.SECTOR),
        ([(1, 0, 0), (-1, 0, 0), (0, 1, 0)], ConeKind.HALF_PLANE),
        ([(1, 0, 0), (0, 1, 0), (-1, -1, 0)], ConeKind.PLANE),
        ([(1, 0, 0), (0, 1, 0), (0, 0, 1)], ConeKind.POINTED),
        ([(1, 0, 0), (-1, 0, 0), (0, 1, 0), (0, 0, 1)], ConeKind.WEDGE),
        ([(1, 0, 0), (-1, 0, 0), (0, 1, 0), (0, -1, 0), (0, 0, 1)], ConeKind.HALF_SPACE),
        ([(1, 0, 0), (0, 1, 0), (0, 0, 1), (-1, -1, -1)], ConeKind.SPACE),
    ],
)
def test_cone_kinds(gens, kind):
    """Each case of the brief, by construction; fails if the classification is wrong."""
    cone = SignedCone(gens)
    assert cone.kind is kind
    # the whole space has no boundary; every other cone has the apex on its boundary
    expected = Membership.INSIDE if kind is ConeKind.SPACE else Membership.BOUNDARY
    assert cone.contains((0, 0, 0)) is expected


def test_cone_degenerate_inputs():
    with pytest.raises(DegenerateError):
        SignedCone([])
    with pytest.raises(DegenerateError):
        SignedCone([(1, 0, 0), (0, 0, 0)])
    with pytest.raises(InvalidShapeError):
        SignedCone([(1, 0)])
    with pytest.raises(InvalidShapeError):
        SignedCone(3)


def test_pointed_cone_extreme_rays_cyclic_order():
    """A square pyramid: the 4 extreme rays in cyclic CCW order around the axis (the interior
    point (0,0,1) sees det[c, r_i, r_i+1] > 0); the redundant generator is not a ray."""
    gens = [(1, 1, 1), (-1, 1, 1), (1, -1, 1), (-1, -1, 1), (0, 0, 1)]
    rays = SignedCone(gens).extreme_rays()
    assert len(rays) == 4 and (0, 0, 1) not in rays
    c = (0, 0, 1)
    for i in range(4):
        r, s = rays[i], rays[(i + 1) % 4]
        det = c[0] * (r[1] * s[2] - r[2] * s[1]) - c[1] * (r[0] * s[2] - r[2] * s[0]) + c[2] * (
            r[0] * s[1] - r[1] * s[0]
        )
        assert det > 0


@given(st.lists(st.tuples(*[st.integers(-3, 3)] * 3).filter(any), min_size=1, max_size=4),
       st.lists(st.tuples(*[st.integers(-3, 3)] * 3), min_size=1, max_size=3))
def test_cone_of_wrenches_equals_signed_hull_through_H(ws, probes):
    """Membership must be the same in wrench space and after mapping by wrench_dual."""
    c_w = cone_of_wrenches(ws)
    c_d = signed_hull([wrench_dual(w) for w in ws])
    assert WrenchCone is SignedCone
    for w in probes:
        Hw = (-w[1], w[0], w[2])
        assert c_w.contains(w) is c_d.contains(Hw)
        assert c_w.contains(w) is oracle_membership(ws, w)


# ---------------------------------------------------------------------------------------
# dual-plane pieces


def _signed_points():
    return st.tuples(small_point, st.sampled_from([1, -1]))


@given(st.lists(_signed_points(), min_size=1, max_size=4), st.lists(small_point, min_size=3, max_size=8))
@example([((F(0), F(0)), 1), ((F(2), F(0)), -1)], [(F(1), F(0)), (F(3), F(0)), (F(-1), F(0))])
def test_dual_plane_pieces_match_cone_oracle(spts, probes):
    """plus.contains(x) is not OUTSIDE iff (x, 1) is in the cone (oracle) and INSIDE iff
    (x, 1) is interior; the same for minus with -(x, 1). Vertices lie in the piece, are in
    strictly convex CCW order and the rays are recession directions at the ends."""
    P = [HPoint.from_affine(*p, sign=s) for p, s in spts]
    gens = [tuple(fr(c) for c in h.coordinates) for h in P]
    hull = signed_hull_in_dual_plane(P)
    for piece, sgn_ in ((hull.plus, 1), (hull.minus, -1)):
        for x in probes + [p for p, _ in spts]:
            v = (sgn_ * x[0], sgn_ * x[1], sgn_)
            m = oracle_membership(gens, v)
            if m is Membership.OUTSIDE:
                assert piece.contains(x) is Membership.OUTSIDE
            else:
                assert piece.contains(x) is not Membership.OUTSIDE
                assert (piece.contains(x) is Membership.INSIDE) == (m is Membership.INSIDE)
        if piece.is_empty or piece.contains_line:
            continue
        V = [tuple(fr(c) for c in v) for v in piece.vertices]
        R = [tuple(fr(c) for c in r) for r in piece.rays]
        for v in V:
            assert piece.contains(v) is Membership.BOUNDARY
            for r in R:
                assert piece.contains((v[0] + 7 * r[0], v[1] + 7 * r[1])) is not Membership.OUTSIDE
        if not R:
            assert [tuple(fr(c) for c in v) for v in convex_hull(V)] == V
            continue
        # CCW chain: (v0 + r_start) -> v0 -> ... -> v_last -> (v_last + r_end) turns left
        chain = [(V[0][0] + R[0][0], V[0][1] + R[0][1])] + V + [
            (V[-1][0] + R[1][0], V[-1][1] + R[1][1])
        ]
        if piece.dimension == 2:
            for i in range(len(chain) - 2):
                assert orient_f(chain[i], chain[i + 1], chain[i + 2]) > 0
        else:  # a ray: one vertex, one direction
            assert len(V) == 1 and R[0] == R[1]


@given(st.lists(small_point, min_size=1, max_size=7))
def test_property_3_same_sign_is_convex_hull(pts):
    """Property 3: for '+' points the plus piece is exactly their convex polygon (brute-force
    oracle) and the minus piece is empty; for '-' points the roles swap."""
    h = signed_hull_in_dual_plane([HPoint.from_affine(*p) for p in pts])
    assert set(tuple(fr(c) for c in v) for v in h.plus.vertices) == hull_vertices_oracle(pts)
    assert list(h.plus.vertices) == convex_hull(pts) and h.plus.rays == ()
    assert h.minus.is_empty
    hm = signed_hull_in_dual_plane([HPoint.from_affine(*p, sign=-1) for p in pts])
    assert hm.plus.is_empty and list(hm.minus.vertices) == convex_hull(pts)


def test_fig_4b_wedge_and_vertical_angle():
    """A+, B+, C- (paper Fig. 4b): plus = wedge at C beyond AB, minus = its vertical angle."""
    A, B, C = (0, 0), (4, 0), (1, 3)
    h = signed_hull_in_dual_plane(
        [HPoint.from_affine(*A), HPoint.from_affine(*B), HPoint.from_affine(*C, sign=-1)]
    )
    assert h.cone.kind is ConeKind.POINTED
    assert set(h.plus.vertices) == {A, B} and h.plus.vertices[0] == B
    # entering along B + t (B - C), leaving along A + t (A - C)
    assert h.plus.rays == ((3, -3), (-1, -3))
    assert h.minus.vertices == (C,)
    assert {tuple(r) for r in h.minus.rays} == {(1, 3), (-3, 3)}
    assert h.plus.contains((2, -1)) is Membership.INSIDE
    assert h.plus.contains((2, 1)) is Membership.OUTSIDE  # inside triangle ABC: in neither
    assert h.minus.contains((2, 1)) is Membership.OUTSIDE
    assert h.minus.contains((1, 5)) is Membership.INSIDE
    assert h.plus.contains((2, 0)) is Membership.BOUNDARY


def test_mixed_pair_gives_two_rays():
    """A+ with B-: the '+' ray beyond A away from B and the '-' ray beyond B away from A."""
    h = signed_hull_in_dual_plane([HPoint.from_affine(0, 0), HPoint.from_affine(2, 1, sign=-1)])
    assert h.cone.kind is ConeKind.SECTOR
    assert h.plus.vertices == ((0, 0),) and h.plus.rays == ((-2, -1), (-2, -1))
    assert h.minus.vertices == ((2, 1),) and h.minus.rays == ((2, 1), (2, 1))
    assert h.plus.dimension == 1 and h.plus.contains((-4, -2)) is Membership.BOUNDARY
    assert h.plus.contains((1, Q("1/2"))) is Membership.OUTSIDE
    assert h.plus.clip(-4, -4, 4, 4) == [(-4, -2), (0, 0)]


@given(st.lists(_signed_points(), min_size=1, max_size=4))
def test_clip_matches_membership(spts):
    """Every grid point of the box is in the clipped polygon iff the piece contains it."""
    P = [HPoint.from_affine(*p, sign=s) for p, s in spts]
    h = signed_hull_in_dual_plane(P)
    for piece in (h.plus, h.minus):
        poly = [tuple(fr(c) for c in v) for v in piece.clip(-5, -5, 5, 5)]
        for x in range(-5, 6, 2):
            for y in range(-5, 6, 2):
                p = (F(x), F(y))
                if not poly:
                    inside = False
                elif len(poly) == 1:
                    inside = p == poly[0]
                elif len(poly) == 2:
                    inside = _on_segment(p, *poly)
                else:
                    n = len(poly)
                    inside = all(orient_f(poly[i], poly[(i + 1) % n], p) >= 0 for i in range(n))
                assert inside == (piece.contains(p) is not Membership.OUTSIDE), (spts, p)


def test_pieces_with_lines_and_constants():
    """A cone containing a line: pieces are strips/half-planes (no vertices), drawn by clip;
    all generators at infinity: both pieces empty."""
    # generators (1,0,0), (-1,0,0), (0,0,1), (0,1,1): the strip 0 <= y <= 1 ... in '+'
    h = signed_hull_in_dual_plane([HPoint(1, 0, 0), HPoint(-1, 0, 0), HPoint(0, 0, 1), HPoint(0, 1, 1)])
    assert h.cone.kind is ConeKind.WEDGE
    assert h.plus.contains_line and h.plus.vertices == () and h.plus.dimension == 2
    assert h.plus.contains((100, Q("1/2"))) is Membership.INSIDE
    assert h.plus.contains((100, 2)) is Membership.OUTSIDE
    assert h.plus.clip(-1, -1, 1, 1) == [(-1, 0), (1, 0), (1, 1), (-1, 1)]
    h2 = signed_hull_in_dual_plane([HPoint(1, 0, 0), HPoint(0, 1, 0)])
    assert h2.plus.is_empty and h2.minus.is_empty
    with pytest.raises(InvalidShapeError):
        h.plus.clip(1, 0, 0, 1)
