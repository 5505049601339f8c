"""Tests for exactgeo.primitives and exactgeo.constructions.

Every oracle here is written independently with fractions.Fraction: a test fails when the
library's exact answer differs from the oracle's, when a degenerate input does not raise,
or when a sign convention (left = positive, CCW > 0) is flipped.
"""

from fractions import Fraction as F

import pytest
from hypothesis import assume, example, given
from hypothesis import strategies as st

from exactgeo import (
    DegenerateError,
    HPoint,
    InvalidNumberError,
    InvalidShapeError,
    Line,
    Q,
    SegmentIntersection,
    Sign,
    as_point,
    as_vector3,
    intersection_point,
    is_simple_polygon,
    join,
    line_through,
    meet,
    parallel_line_through,
    perpendicular_line_through,
    project_point_on_line,
    segment_intersection,
    signed_area2,
)

# ---------------------------------------------------------------------------------------
# strategies and oracles

small = st.integers(-4, 4)
rat = st.fractions(min_value=-20, max_value=20, max_denominator=9)
coord = st.one_of(small.map(F), rat)
point = st.tuples(coord, coord)
small_point = st.tuples(small.map(F), small.map(F))
vec3 = st.tuples(coord, coord, coord).filter(lambda v: any(x != 0 for x in v))


def fr(x):
    """fmpq -> Fraction (exact)."""
    q = Q(x)
    return F(int(q.p), int(q.q))


def orient_f(p, q, r):
    return (q[0] - p[0]) * (r[1] - p[1]) - (q[1] - p[1]) * (r[0] - p[0])


def sgn(x):
    return (x > 0) - (x < 0)


def dot3(u, v):
    return sum(fr(a) * fr(b) for a, b in zip(u, v))


def cross3(u, v):
    return (u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0])


def seg_oracle(p0, p1, q0, q1):
    """Classification by solving p0 + s (p1 - p0) = q0 + t (q1 - q0) in Fractions."""
    d = (p1[0] - p0[0], p1[1] - p0[1])
    e = (q1[0] - q0[0], q1[1] - q0[1])
    w = (q0[0] - p0[0], q0[1] - p0[1])
    den = d[0] * e[1] - d[1] * e[0]
    if den != 0:
        s = (w[0] * e[1] - w[1] * e[0]) / den
        t = (w[0] * d[1] - w[1] * d[0]) / den
        if not (0 <= s <= 1 and 0 <= t <= 1):
            return "none"
        return "proper" if (0 < s < 1 and 0 < t < 1) else "touching"
    if w[0] * d[1] - w[1] * d[0] != 0:
        return "none"  # parallel, distinct lines
    dd = d[0] * d[0] + d[1] * d[1]
    t0 = (w[0] * d[0] + w[1] * d[1]) / dd
    t1 = ((q1[0] - p0[0]) * d[0] + (q1[1] - p0[1]) * d[1]) / dd
    lo, hi = max(F(0), min(t0, t1)), min(F(1), max(t0, t1))
    if lo < hi:
        return "overlap"
    return "touching" if lo == hi else "none"


def simple_oracle(vs):
    n = len(vs)
    if len(set(vs)) != n:
        return False
    for i in range(n):
        for j in range(i + 1, n):
            a = (vs[i], vs[(i + 1) % n])
            b = (vs[j], vs[(j + 1) % n])
            r = seg_oracle(*a, *b)
            adjacent = j == i + 1 or (i == 0 and j == n - 1)
            if adjacent:
                if r != "touching":
                    return False
            elif r != "none":
                return False
    return True


# ---------------------------------------------------------------------------------------
# primitives


def test_line_refuses_zero_and_allows_line_at_infinity():
    """Fails if Line(0,0,0) is accepted or the line at infinity is refused/misdescribed."""
    with pytest.raises(DegenerateError):
        Line(0, 0, 0)
    inf = Line(0, 0, 3)
    assert inf.is_at_infinity and not Line(1, 0, 0).is_at_infinity
    with pytest.raises(DegenerateError):
        inf.normal
    with pytest.raises(DegenerateError):
        inf.direction
    assert inf.side((5, 7)) == Sign.POSITIVE and (-inf).side((5, 7)) == Sign.NEGATIVE


def test_line_equality_scale_and_orientation():
    """Fails if == is not 'same oriented line' or hash disagrees with ==."""
    l1 = Line(1, -2, 3)
    assert l1 == Line(2, -4, 6) and hash(l1) == hash(Line("1/2", -1, "3/2"))
    assert l1 != -l1 and l1.same_line(-l1) and not l1.same_oriented_line(-l1)
    assert l1.same_line(Line(-3, 6, -9)) and not l1.same_line(Line(1, -2, 4))
    assert (-l1).coefficients == (-1, 2, -3)
    assert all(type(x).__name__ == "fmpq" for x in l1.coefficients)
    with pytest.raises(AttributeError):
        l1.a = 5
    with pytest.raises(InvalidNumberError):
        Line(float("nan"), 0, 1)


def test_hpoint_basics():
    """Fails if signs, antipodes, affine coordinates or equality are wrong."""
    with pytest.raises(DegenerateError):
        HPoint(0, 0, 0)
    P = HPoint(2, 4, -2)
    assert P.sign == Sign.NEGATIVE and P.affine() == (-1, -2)
    assert P == HPoint(1, 2, -1) and P != HPoint(-1, -2, 1)
    assert P.same_point(HPoint(-1, -2, 1)) and (-P) == HPoint(-1, -2, 1)
    assert P.antipode().sign == Sign.POSITIVE
    assert hash(P) == hash(HPoint(3, 6, -3))
    inf = HPoint(1, 1, 0)
    assert inf.is_at_infinity and inf.sign == Sign.ZERO
    with pytest.raises(DegenerateError):
        inf.affine()
    assert HPoint.from_affine(1, 2) == HPoint(1, 2, 1)
    assert HPoint.from_affine(1, 2, sign=-1).coordinates == (-1, -2, -1)
    assert HPoint.from_affine(1, 2, Sign.NEGATIVE).sign == Sign.NEGATIVE
    for bad in (0, 2, "+", True):
        with pytest.raises(InvalidNumberError):
            HPoint.from_affine(1, 2, sign=bad)


@pytest.mark.parametrize(
    "bad", [(1, 2, 3), (1,), 5, "ab", HPoint(1, 2, 1), None, {"x": 1, "y": 2}]
)
def test_as_point_refuses_wrong_shapes(bad):
    """Fails if something that is not a pair of numbers is accepted as a point."""
    with pytest.raises(InvalidShapeError):
        as_point(bad)


def test_as_point_and_vector_exact():
    """Fails if conversion rounds (0.1 must be its binary value) or accepts NaN."""
    assert as_point((0.1, "1/3")) == (Q(0.1), Q("1/3"))
    with pytest.raises(InvalidNumberError):
        as_point((float("inf"), 0))
    assert as_vector3(HPoint(1, 2, 3)) == (1, 2, 3) and as_vector3(Line(1, 0, 0)) == (1, 0, 0)
    with pytest.raises(InvalidShapeError):
        as_vector3((1, 2))


# ---------------------------------------------------------------------------------------
# line_through, side, direction


@given(point, point, point)
@example((F(0), F(0)), (F(1), F(0)), (F(0), F(1)))
def test_line_through_side_is_orient2d(p, q, r):
    """side(line_through(p,q), r) must equal the oracle orientation sign; p and q lie on the
    line; the direction is exactly q - p and the normal is its left."""
    assume(p != q)
    ln = line_through(p, q)
    assert int(ln.side(r)) == sgn(orient_f(p, q, r))
    assert ln.evaluate(p) == 0 and ln.evaluate(q) == 0
    assert tuple(fr(x) for x in ln.direction) == (q[0] - p[0], q[1] - p[1])
    d, nrm = ln.direction, ln.normal
    assert (nrm[0], nrm[1]) == (-d[1], d[0])  # normal = J(direction)
    assert fr(ln.evaluate(r)) == orient_f(p, q, r)


def test_line_through_degenerate_and_concrete():
    """Fails on a sign flip of the conventions' example or if p == q does not raise."""
    with pytest.raises(DegenerateError):
        line_through((1, 2), ("2/2", 2))
    ln = line_through((0, 0), (1, 0))
    assert ln.coefficients == (0, 1, 0) and ln.side((0, 1)) == Sign.POSITIVE


# ---------------------------------------------------------------------------------------
# meet, join, intersection_point


@given(vec3, vec3, st.tuples(coord, coord, coord))
def test_meet_incidence_and_sign(l1, l2, R):
    """meet(l1, l2) must lie on both lines and satisfy det[l1; l2; R] = M . R (oracle
    determinant in Fractions); identical lines must raise."""
    assume(not all(x == 0 for x in (l1[0], l1[1], l1[2])))
    L1, L2 = Line(*l1), Line(*l2)
    if all(c == 0 for c in cross3(l1, l2)):
        with pytest.raises(DegenerateError):
            meet(L1, L2)
        return
    M = meet(L1, L2)
    assert L1.evaluate(M) == 0 and L2.evaluate(M) == 0
    det = (
        l1[0] * (l2[1] * R[2] - l2[2] * R[1])
        - l1[1] * (l2[0] * R[2] - l2[2] * R[0])
        + l1[2] * (l2[0] * R[1] - l2[1] * R[0])
    )
    assert dot3(M.coordinates, R) == det
    parallel = l1[0] * l2[1] - l1[1] * l2[0] == 0
    assert M.is_at_infinity == parallel
    if parallel:
        with pytest.raises(DegenerateError):
            intersection_point(L1, L2)
    else:
        x, y = intersection_point(L1, L2)
        assert L1.evaluate((x, y)) == 0 and L2.evaluate((x, y)) == 0


def test_meet_sign_convention_and_degenerate():
    """x-axis (direction +x) then y-axis line directed +y: CCW turn, so the '+' origin."""
    lx = line_through((0, 0), (1, 0))
    ly = line_through((0, 0), (0, 1))
    assert meet(lx, ly) == HPoint(0, 0, 1)
    assert meet(ly, lx) == HPoint(0, 0, -1)
    with pytest.raises(DegenerateError):
        meet(lx, Line(0, -2, 0))  # same line, reversed and scaled
    assert meet(lx, Line(0, 1, -5)).is_at_infinity
    assert meet(lx, Line(0, 0, 1)).is_at_infinity  # the line at infinity
    with pytest.raises(InvalidShapeError):
        meet(lx, (0, 1, 0))


@given(vec3, vec3, st.tuples(coord, coord, coord))
def test_join_incidence(P, Q_, R):
    """join(P, Q) must contain P and Q, and (P x Q) . R = det[P; Q; R]; same projective
    points must raise."""
    HP, HQ = HPoint(*P), HPoint(*Q_)
    if all(c == 0 for c in cross3(P, Q_)):
        with pytest.raises(DegenerateError):
            join(HP, HQ)
        return
    ln = join(HP, HQ)
    assert ln.evaluate(HP) == 0 and ln.evaluate(HQ) == 0
    assert fr(ln.evaluate(HPoint(*R)) if any(R) else 0) == (dot3(cross3(P, Q_), R))


@given(point, point)
def test_join_of_plus_points_is_line_through(p, q):
    """Fails if join of two '+' points is not the oriented line_through (same coefficients)."""
    assume(p != q)
    assert join(p, q).coefficients == line_through(p, q).coefficients
    assert join(HPoint.from_affine(*p), HPoint.from_affine(*q)) == line_through(p, q)
    # a '-' point reverses the orientation
    assert join(HPoint.from_affine(*p, sign=-1), q) == -line_through(p, q)
    with pytest.raises(DegenerateError):
        join(HPoint.from_affine(*p), HPoint.from_affine(*p, sign=-1))


# ---------------------------------------------------------------------------------------
# segments and polygons


@given(small_point, small_point, small_point, small_point)
@example((F(0), F(0)), (F(2), F(0)), (F(1), F(0)), (F(3), F(0)))  # overlap
@example((F(0), F(0)), (F(2), F(0)), (F(2), F(0)), (F(3), F(0)))  # collinear touch
@example((F(0), F(0)), (F(2), F(2)), (F(0), F(2)), (F(2), F(0)))  # proper
@example((F(0), F(0)), (F(2), F(0)), (F(1), F(0)), (F(1), F(3)))  # T touch
def test_segment_intersection_matches_parametric_oracle(p0, p1, q0, q1):
    """Fails if the exact classification differs from the parametric Fraction oracle."""
    if p0 == p1 or q0 == q1:
        with pytest.raises(DegenerateError):
            segment_intersection(p0, p1, q0, q1)
        return
    got = segment_intersection(p0, p1, q0, q1)
    assert got is SegmentIntersection(seg_oracle(p0, p1, q0, q1))
    # symmetric in the two segments and in each segment's endpoints
    assert segment_intersection(q1, q0, p0, p1) is got


polygon = st.lists(small_point, min_size=3, max_size=8)


@given(polygon)
def test_is_simple_polygon_matches_brute_force(vs):
    """Fails if the pruned exact test disagrees with the all-pairs Fraction oracle."""
    assert is_simple_polygon(vs) == simple_oracle(vs)


@pytest.mark.parametrize(
    "vs,expected",
    [
        ([(0, 0), (1, 0), (1, 1), (0, 1)], True),
        ([(0, 0), (1, 1), (1, 0), (0, 1)], False),  # bow tie
        ([(0, 0), (1, 0), (2, 0), (2, 2)], True),  # straight-on collinear vertex
        ([(0, 0), (2, 0), (1, 0), (1, 2)], False),  # fold back
        ([(0, 0), (1, 0), (2, 0)], False),  # zero-area triangle
        ([(0, 0), (2, 0), (2, 2), (0, 0), (-1, 1)], False),  # repeated vertex
        ([(0, 0), (4, 0), (4, 4), (2, 0), (0, 4)], False),  # vertex touches an edge
        ([(0, 0), (4, 0), (2, 2), (4, 4), (0, 4), (2, "1/1000000")], True),
    ],
)
def test_is_simple_polygon_examples(vs, expected):
    """Hand-checked cases; each would fail on a specific missing rule."""
    assert is_simple_polygon(vs) is expected
    assert simple_oracle([tuple(F(str(c)) for c in v) for v in vs]) is expected


def _star_polygon(n, seed):
    import random

    rnd = random.Random(seed)
    vs = []
    for k in range(n):
        t = F(k - n // 2, n // 10)
        radius = rnd.randint(50, 100)
        den = 1 + t * t
        vs.append((radius * (1 - t * t) / den, radius * 2 * t / den))
    return vs


def test_is_simple_polygon_1000_vertices():
    """A 1000-vertex star-shaped (hence simple) polygon, and the same with one vertex moved
    across the origin (its edges must cross the boundary). Fails if either answer is
    wrong. (Its speed is measured in bench/scaling.py, not asserted here: a wall-clock
    bound fails on a loaded machine.)"""
    vs = _star_polygon(1000, 1)
    assert is_simple_polygon(vs) is True
    bad = list(vs)
    x, y = bad[300]
    bad[300] = (-3 * x, -3 * y)
    assert is_simple_polygon(bad) is False


def test_is_simple_polygon_refuses_short_input():
    """Fewer than 3 vertices is not a polygon: both functions must raise."""
    with pytest.raises(InvalidShapeError):
        is_simple_polygon([(0, 0), (1, 1)])
    with pytest.raises(InvalidShapeError):
        signed_area2([(0, 0)])


@given(st.lists(point, min_size=3, max_size=10))
def test_signed_area2_matches_shoelace_oracle(vs):
    """Fails if the exact shoelace sum differs from the Fraction oracle or reversing the
    orientation does not negate it."""
    n = len(vs)
    expected = sum(vs[i][0] * vs[(i + 1) % n][1] - vs[(i + 1) % n][0] * vs[i][1] for i in range(n))
    assert fr(signed_area2(vs)) == expected
    assert fr(signed_area2(vs[::-1])) == -expected


def test_signed_area2_ccw_positive():
    """Fails if CCW is not positive (conventions: CCW > 0)."""
    assert signed_area2([(0, 0), (2, 0), (2, 1), (0, 1)]) == 4
    assert signed_area2([(0, 0), (0, 1), (2, 1), (2, 0)]) == -4


# ---------------------------------------------------------------------------------------
# parallel, perpendicular, projection


@given(point, point, point)
def test_parallel_perpendicular_projection(p, q, r):
    """Oracle checks: parallel keeps the normal and passes through r; perpendicular passes
    through r with direction = the normal of l; the projection is on l and r - proj is
    parallel to the normal."""
    assume(p != q)
    ln = line_through(p, q)
    a, b = (fr(x) for x in ln.normal)
    par = parallel_line_through(ln, r)
    assert par.evaluate(r) == 0 and par.normal == ln.normal
    perp = perpendicular_line_through(ln, r)
    assert perp.evaluate(r) == 0
    assert tuple(fr(x) for x in perp.direction) == (a, b)
    x, y = project_point_on_line(r, ln)
    assert ln.evaluate((x, y)) == 0
    dx, dy = r[0] - fr(x), r[1] - fr(y)
    assert dx * b - dy * a == 0
    # the perpendicular crosses l from the negative to the positive side
    assert ln.side((fr(x) + a, fr(y) + b)) == Sign.POSITIVE


def test_line_at_infinity_constructions_raise():
    """The line at infinity has no normal: these constructions must raise."""
    inf = Line(0, 0, 1)
    for f in (parallel_line_through, perpendicular_line_through):
        with pytest.raises(DegenerateError):
            f(inf, (0, 0))
    with pytest.raises(DegenerateError):
        project_point_on_line((0, 0), inf)
