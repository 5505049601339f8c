"""Tests for exactgeo.duality: Property 1, wrench duals, Proposition 3, signed orientation.

Oracles are independent Fraction formulas written here from docs/conventions.md; a test
fails when a sign, an orientation or an incidence differs from them, or when a degenerate
input does not raise.
"""

from fractions import Fraction as F

import pytest
from hypothesis import assume, example, given
from hypothesis import strategies as st

from exactgeo import (
    DegenerateError,
    HPoint,
    InvalidShapeError,
    Line,
    Q,
    Sign,
    as_wrench,
    dual,
    dual_line,
    dual_point,
    line_of_action,
    paper_main_text_dual,
    plane_dual_line,
    plane_normal_dual_point,
    signed_orientation,
    wrench_dual,
    wrench_from_dual,
)

small = st.integers(-5, 5).map(F)
rat = st.fractions(min_value=-30, max_value=30, max_denominator=11)
coord = st.one_of(small, rat)
vec3 = st.tuples(coord, coord, coord).filter(lambda v: any(x != 0 for x in v))
point = st.tuples(coord, coord)


def fr(x):
    q = Q(x)
    return F(int(q.p), int(q.q))


def sgn(x):
    return (x > 0) - (x < 0)


def dot(u, v):
    return sum(fr(a) * fr(b) for a, b in zip(u, v))


def det3(P, Q_, R):
    (a, b, c), (d, e, f), (g, h, i) = P, Q_, R
    return a * (e * i - f * h) - b * (d * i - f * g) + c * (d * h - e * g)


def orient_f(p, q, r):
    return (q[0] - p[0]) * (r[1] - p[1]) - (q[1] - p[1]) * (r[0] - p[0])


# ---------------------------------------------------------------------------------------
# Property 1


@given(vec3)
def test_dual_is_an_involution(v):
    """dual(dual(x)) must give back exactly the same coefficients, for lines and points."""
    ln = Line(*v)
    assert dual(dual(ln)).coefficients == ln.coefficients
    P = HPoint(*v)
    assert dual(dual(P)).coordinates == P.coordinates
    assert dual_point(ln).coordinates == ln.coefficients  # same coefficient vector


@given(vec3, vec3)
@example((F(1), F(1), F(-2)), (F(1), F(1), F(1)))  # (1, 1) on x + y - 2 = 0
def test_dual_preserves_incidence_and_sides(lv, pv):
    """P on l iff dual(l) on dual(P); sides agree: both must be sign(l . P) (oracle)."""
    ln, P = Line(*lv), HPoint(*pv)
    expected = sgn(dot(lv, pv))
    assert int(ln.side(P)) == expected
    assert int(dual_line(P).side(dual_point(ln))) == expected
    assert int(ln.side(-P)) == -expected


@given(point)
def test_affine_point_dual_line_is_polarity(p):
    """The '+' point p maps to the line p . x + 1 = 0; a line with c != 0 maps to (a/c, b/c)."""
    ln = dual_line(p)
    assert ln.coefficients == (Q(p[0]), Q(p[1]), 1)
    assume(p != (0, 0))
    back = dual_point(Line(p[0], p[1], 3))
    assert back.affine() == (Q(p[0]) / 3, Q(p[1]) / 3)


def test_dual_special_cases():
    """Lines through the origin map to points at infinity; the line at infinity to the
    origin; bad inputs raise."""
    assert dual_point(Line(1, 2, 0)).is_at_infinity
    assert dual_point(Line(0, 0, -2)).affine() == (0, 0)
    assert dual_point(Line(0, 0, -2)).sign == Sign.NEGATIVE
    assert dual_line(HPoint(0, 0, 1)).is_at_infinity
    with pytest.raises(InvalidShapeError):
        dual_point((1, 2, 3))
    with pytest.raises(InvalidShapeError):
        dual_line(Line(1, 2, 3))
    with pytest.raises(InvalidShapeError):
        dual_line((1, 2, 3))


# ---------------------------------------------------------------------------------------
# wrenches


@given(vec3)
def test_wrench_dual_formula_and_inverse(w):
    """H(w) = (-f_y, f_x, tau) and its inverse (Y, -X, W), exactly."""
    fx, fy, tau = w
    H = wrench_dual(w)
    assert tuple(fr(c) for c in H.coordinates) == (-fy, fx, tau)
    assert tuple(fr(c) for c in wrench_from_dual(H)) == (fx, fy, tau)
    assert int(H.sign) == sgn(tau)
    if tau != 0:
        assert tuple(fr(c) for c in H.affine()) == (-fy / tau, fx / tau)


@given(vec3, point)
def test_line_of_action(w, x):
    """The line (f_y, -f_x, -tau) is {x : x cross f = tau}; its direction is -f; Property 1
    on it gives -H(w) (same projective point); dual(-loa) is exactly H(w)."""
    fx, fy, tau = w
    loa = line_of_action(w)
    assert fr(loa.evaluate(x)) == (x[0] * fy - x[1] * fx) - tau
    if (fx, fy) != (0, 0):
        assert tuple(fr(c) for c in loa.direction) == (-fx, -fy)
    else:
        assert loa.is_at_infinity  # a pure torque
    assert dual_point(loa) == -wrench_dual(w)
    assert dual_point(loa).same_point(wrench_dual(w))
    assert dual_point(-loa) == wrench_dual(w)


def test_pure_torque_and_zero_wrench():
    """f = 0: line of action at infinity, dual point the origin with the sign of tau;
    w = 0 raises everywhere."""
    assert line_of_action((0, 0, 2)).coefficients == (0, 0, -2)
    H = wrench_dual((0, 0, -3))
    assert H.affine() == (0, 0) and H.sign == Sign.NEGATIVE
    for f in (wrench_dual, line_of_action, plane_dual_line, plane_normal_dual_point):
        with pytest.raises(DegenerateError):
            f((0, 0, 0))
    with pytest.raises(InvalidShapeError):
        as_wrench(HPoint(1, 2, 3))
    with pytest.raises(InvalidShapeError):
        wrench_dual((1, 2))


@given(vec3)
def test_paper_main_text_formula_is_mirrored_for_positive_tau(w):
    """The §3.2 formula agrees with Property 1 for tau < 0 and is its mirror for tau > 0."""
    fx, fy, tau = w
    if tau == 0:
        with pytest.raises(DegenerateError):
            paper_main_text_dual(w)
        return
    got = tuple(fr(c) for c in paper_main_text_dual(w))
    prop1 = (-fy / tau, fx / tau)
    if tau < 0:
        assert got == prop1
    else:
        assert got == (-prop1[0], -prop1[1])


# ---------------------------------------------------------------------------------------
# Proposition 3 and the partition steps


@given(vec3, vec3)
def test_proposition_3_preserves_planes_and_sides(n, w):
    """sign(n . w) (oracle) must equal the side of H(w) w.r.t. the dual line of the plane;
    the plane's dual line and its normal's dual point are Property-1 duals."""
    line = plane_dual_line(n)
    assert int(line.side(wrench_dual(w))) == sgn(dot(n, w))
    assert dual_point(line) == plane_normal_dual_point(n) == wrench_dual(n)


@given(point)
def test_step_1_dual_of_t_r_is_the_contact_point(d):
    """t_r = (d_y, -d_x, 1) must map to the '+' point at d (Property 1 reading); the §3.2
    formula gives -d instead."""
    tr = (d[1], -d[0], 1)
    assert wrench_dual(tr) == HPoint.from_affine(*d)
    assert tuple(fr(c) for c in paper_main_text_dual(tr)) == (-d[0], -d[1])
    # forces whose line of action passes through d lie on the dual line of d
    pi_f = plane_dual_line(tr)
    assert pi_f == dual_line(d)


@given(point, st.tuples(coord, coord).filter(lambda f: f != (0, 0)))
def test_forces_through_a_point_have_dual_points_on_its_dual_line(p, f):
    """A wrench with line of action through p (tau = p x f) has H(w) on dual_line(p)."""
    tau = p[0] * f[1] - p[1] * f[0]
    w = (f[0], f[1], tau)
    assert line_of_action(w).evaluate(p) == 0
    assert dual_line(p).evaluate(wrench_dual(w)) == 0


# ---------------------------------------------------------------------------------------
# signed orientation


@pytest.mark.slow  # 2-5 s in the quick selection
@given(vec3, vec3, vec3)
def test_signed_orientation_is_det(P, Q_, R):
    """sign det[P; Q; R] (oracle); for finite points it is orient2d x product of signs."""
    got = signed_orientation(HPoint(*P), HPoint(*Q_), HPoint(*R))
    assert int(got) == sgn(det3(P, Q_, R))
    if P[2] != 0 and Q_[2] != 0 and R[2] != 0:
        aff = [(v[0] / v[2], v[1] / v[2]) for v in (P, Q_, R)]
        assert int(got) == sgn(orient_f(*aff)) * sgn(P[2]) * sgn(Q_[2]) * sgn(R[2])


def test_signed_orientation_affine_pairs_are_plus_points():
    assert signed_orientation((0, 0), (1, 0), (0, 1)) == Sign.POSITIVE
    assert signed_orientation((0, 0), HPoint(-1, 0, -1), (0, 1)) == Sign.NEGATIVE
