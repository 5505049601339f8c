"""Tests of exactgeo.bands against an independent exact oracle written here with
fractions.Fraction.

The oracle never uses the min/max characterisation of bands.py. A dual point X is in the
closed band when the oracle *constructs* a witness: a point p of P on the line
X.x + 1 = 0 (found on a vertex or an edge of P, since a line meeting a convex polygon meets
its boundary) and, for a LineBand, a direction u = +-J(X) written as l0 u0 + l1 u1 with
l0, l1 >= 0 (Cramer's rule). Interior versus boundary is decided by a local analysis: the
oracle's answer depends only on the signs of X.p_i + 1 and X.u_k (the quantities it
inspects), so near X it is constant on each sector and ray cut out by the lines where one
of them vanishes; the oracle probes one direction inside every sector and along every ray,
with a step small enough that no other sign changes. Set answers (segments, boxes) come
from a complete probe set: the vertices of the arrangement of the band lines and the box
edges, plus the local probes around them (every face of the arrangement within the box has
such a vertex on its closure and contains one of the probes).
"""

from fractions import Fraction as F
from itertools import combinations

import pytest
from flint import arb, ctx
from hypothesis import assume, example, given
from hypothesis import strategies as st

from exactgeo.bands import (
    PI_LOWER_BOUND,
    HalfPlane,
    LineBand,
    PointBand,
    direction_cone_from_angles,
    pencil_dual_segment,
)
from exactgeo.errors import DegenerateError, InvalidNumberError, InvalidShapeError
from exactgeo.intervals import Interval
from exactgeo.signs import Membership

IN, BD, OUT, UND = (
    Membership.INSIDE,
    Membership.BOUNDARY,
    Membership.OUTSIDE,
    Membership.UNDETERMINED,
)


def fr(x):
    """fmpq (or anything) -> Fraction, exactly."""
    from flint import fmpq

    if isinstance(x, fmpq):
        return F(int(x.p), int(x.q))
    return F(x)


def frp(p):
    return (fr(p[0]), fr(p[1]))


def cross(a, b):
    return a[0] * b[1] - a[1] * b[0]


def dot(a, b):
    return a[0] * b[0] + a[1] * b[1]


# ------------------------------------------------------------------------------------------
# the independent oracle


def oracle_witness(P, cone, X):
    """(p, u) with p in P on the line X.x+1 = 0 and u in the cone along it, or None."""
    X = frp(X)
    if X == (0, 0):
        return None
    h = [X[0] * p[0] + X[1] * p[1] + 1 for p in P]
    p = next((P[k] for k, v in enumerate(h) if v == 0), None)
    if p is None:
        m = len(P)
        edges = [(k, (k + 1) % m) for k in range(m)] if m > 2 else ([(0, 1)] if m == 2 else [])
        for i, j in edges:
            if (h[i] < 0) != (h[j] < 0):
                t = h[i] / (h[i] - h[j])
                p = (P[i][0] + t * (P[j][0] - P[i][0]), P[i][1] + t * (P[j][1] - P[i][1]))
                break
    if p is None:
        return None
    assert X[0] * p[0] + X[1] * p[1] + 1 == 0
    if cone is None:
        return (p, None)
    u0, u1 = cone
    d = (-X[1], X[0])
    det = cross(u0, u1)
    if det != 0:
        l0, l1 = cross(d, u1) / det, cross(u0, d) / det
        if l0 >= 0 and l1 >= 0:
            u = d
        elif l0 <= 0 and l1 <= 0:
            u = (-d[0], -d[1])
        else:
            return None
    else:
        if cross(d, u0) != 0:
            return None
        u = d if dot(d, u0) > 0 else (-d[0], -d[1])
    return (p, u)


def in_closed(P, cone, X):
    return oracle_witness(P, cone, X) is not None


def band_lines(P, cone):
    lines = [(p[0], p[1], F(1)) for p in P]
    if cone is not None:
        lines += [(u[0], u[1], F(0)) for u in cone]
    return lines


def local_probes(X, lines):
    """Points X + eps d, d in one direction per sector and ray of the lines through X,
    with eps so small that no line not through X changes sign."""
    X = frp(X)
    vals = [a * X[0] + b * X[1] + c for a, b, c in lines]
    rays = []
    for (a, b, c), v in zip(lines, vals):
        if v == 0 and (a, b) != (0, 0):
            rays += [(-b, a), (b, -a)]
    cands = list(rays) + [(-r[1], r[0]) for r in rays]
    for r, s in combinations(rays, 2):
        w = (r[0] + s[0], r[1] + s[1])
        if w != (0, 0):
            cands.append(w)
    if not cands:
        cands = [(F(1), F(0))]
    M = max(abs(a * d[0] + b * d[1]) for a, b, c in lines for d in cands) or F(1)
    nz = [abs(v) for v in vals if v != 0]
    m = min(nz) if nz else F(1)
    eps = m / (2 * M + 1)
    return [(X[0] + eps * d[0], X[1] + eps * d[1]) for d in cands]


def oracle_point(P, cone, X):
    if not in_closed(P, cone, X):
        return OUT
    if all(in_closed(P, cone, Y) for Y in local_probes(X, band_lines(P, cone))):
        return IN
    return BD


def _meaning(meets_closed, meets_out, meets_nonint):
    if not meets_closed:
        return OUT
    if not meets_nonint:
        return IN
    if not meets_out:
        return BD
    return UND


def oracle_box(P, cone, xs, ys):
    xlo, xhi, ylo, yhi = fr(xs[0]), fr(xs[1]), fr(ys[0]), fr(ys[1])
    lines = band_lines(P, cone) + [
        (F(1), F(0), -xlo),
        (F(1), F(0), -xhi),
        (F(0), F(1), -ylo),
        (F(0), F(1), -yhi),
    ]

    def in_box(Y):
        return xlo <= Y[0] <= xhi and ylo <= Y[1] <= yhi

    V = {(xlo, ylo), (xhi, ylo), (xhi, yhi), (xlo, yhi)}
    for (a, b, c), (d, e, f) in combinations(lines, 2):
        det = a * e - b * d
        if det != 0:
            Y = ((b * f - c * e) / det, (c * d - a * f) / det)
            if in_box(Y):
                V.add(Y)
    probes = set(V)
    for v in V:
        probes.update(Y for Y in local_probes(v, lines) if in_box(Y))
    memb = {Y: in_closed(P, cone, Y) for Y in probes}
    meets_closed = any(memb.values())
    meets_out = not all(memb.values())
    meets_nonint = any(oracle_point(P, cone, v) != IN for v in V)
    return _meaning(meets_closed, meets_out, meets_nonint)


def oracle_segment(P, cone, X0, X1):
    X0, X1 = frp(X0), frp(X1)
    ts = {F(0), F(1)}
    for a, b, c in band_lines(P, cone):
        h0 = a * X0[0] + b * X0[1] + c
        h1 = a * X1[0] + b * X1[1] + c
        if h0 != h1:
            t = h0 / (h0 - h1)
            if 0 <= t <= 1:
                ts.add(t)
    ts = sorted(ts)
    mids = [(s + t) / 2 for s, t in zip(ts, ts[1:])]

    def at(t):
        return (X0[0] + t * (X1[0] - X0[0]), X0[1] + t * (X1[1] - X0[1]))

    pts = [at(t) for t in ts + mids]
    memb = [in_closed(P, cone, Y) for Y in pts]
    nonint = any(oracle_point(P, cone, Y) != IN for Y in pts)
    return _meaning(any(memb), not all(memb), nonint)


def hull(points):
    """Andrew's monotone chain: strictly convex CCW hull (independent of bands.py)."""
    pts = sorted(set(points))
    if len(pts) <= 2:
        return pts

    def half(seq):
        out = []
        for p in seq:
            while len(out) >= 2 and cross(
                (out[-1][0] - out[-2][0], out[-1][1] - out[-2][1]),
                (p[0] - out[-1][0], p[1] - out[-1][1]),
            ) <= 0:
                out.pop()
            out.append(p)
        return out

    lower, upper = half(pts), half(reversed(pts))
    h = lower[:-1] + upper[:-1]
    return h


# ------------------------------------------------------------------------------------------
# strategies

small = st.builds(F, st.integers(-12, 12), st.integers(1, 4))
nonzero_small = small.filter(lambda x: x != 0)
pt = st.tuples(small, small)


@st.composite
def polygons(draw):
    k = draw(st.sampled_from([1, 2, 3, 3, 4, 5]))
    return hull(draw(st.lists(pt, min_size=k, max_size=k)))


@st.composite
def cones(draw):
    u0 = draw(pt.filter(lambda u: u != (0, 0)))
    if draw(st.integers(0, 4)) == 0:
        k = draw(st.builds(F, st.integers(1, 5), st.integers(1, 3)))
        return (u0, (k * u0[0], k * u0[1]))
    u1 = draw(pt.filter(lambda u: u != (0, 0)))
    c = cross(u0, u1)
    if c < 0:
        u0, u1 = u1, u0
    assume(c != 0)
    return (u0, u1)


def special_points(draw, P, cone):
    """A dual-plane point: generic, on a band line, or at a crossing of two band lines."""
    lines = [ln for ln in band_lines(P, cone) if (ln[0], ln[1]) != (0, 0)]
    kind = draw(st.integers(0, 2))
    if kind == 0 or not lines:
        return draw(pt)
    if kind == 1 or len(lines) < 2:
        a, b, c = draw(st.sampled_from(lines))
        s = draw(small)
        n2 = a * a + b * b
        return (-c * a / n2 - s * b, -c * b / n2 + s * a)
    (a, b, c), (d, e, f) = draw(st.sampled_from(list(combinations(lines, 2))))
    det = a * e - b * d
    assume(det != 0)
    return ((b * f - c * e) / det, (c * d - a * f) / det)


def make_band(P, cone):
    return PointBand(P) if cone is None else LineBand(P, cone)


maybe_cone = st.one_of(st.none(), cones())


# ------------------------------------------------------------------------------------------
# examples


def test_segment_point_band_is_double_wedge():
    """PointBand of the segment (1,0)-(2,0): lines x = -1/X1 for X1 in [-1, -1/2]: the strip
    -1 <= X1 <= -1/2 (the segment's line passes through the origin). The segment (0,1)-(1,1)
    gives the double wedge between the dual lines X2 + 1 = 0 and X1 + X2 + 1 = 0, apex
    (0, -1) (the dual of the line y = 1). Fails if the vertex values did not span the band."""
    b = PointBand([(1, 0), (2, 0)])
    assert b.contains_point(("-3/4", 5)) is IN
    assert b.contains_point((-1, 7)) is BD
    assert b.contains_point(("-1/2", -7)) is BD
    assert b.contains_point((0, 0)) is OUT
    assert b.contains_point((-2, 0)) is OUT
    w = PointBand([(0, 1), (1, 1)])
    assert w.contains_point((0, -1)) is BD  # apex
    assert w.contains_point(("-1/2", -1)) is BD  # on the dual line of (0, 1)
    assert w.contains_point(("-1/2", "-1/2")) is BD  # on the dual line of (1, 1)
    assert w.contains_point((1, "-3/2")) is IN  # the line x - 3y/2 + 1 = 0 crosses y = 1 at x = 1/2
    assert w.contains_point((0, -2)) is OUT  # the line y = 1/2 misses the segment


def test_point_band_of_point_is_its_dual_line():
    """A single point: the band is the dual line (no interior). Fails if a point on the line
    were INSIDE or a point off it not OUTSIDE."""
    b = PointBand([(2, 3)])
    assert b.contains_point(("-1/2", 0)) is BD
    assert b.contains_point((1, -1)) is BD
    assert b.contains_point((0, 0)) is OUT
    assert b.contains_box(Interval(-1, 1), Interval(-1, 1)) is UND
    assert b.contains_segment(("-1/2", 0), (1, -1)) is BD


def test_segment_through_origin_band_is_outside_of_strip():
    """p in [(-1,0), (1,0)]: the line X.x+1=0 meets it iff |X1| >= 1 (a line through a point
    near the origin is far away in the dual)."""
    b = PointBand([(-1, 0), (1, 0)])
    assert b.contains_point((2, 5)) is IN
    assert b.contains_point((-1, 5)) is BD
    assert b.contains_point(("1/2", 5)) is OUT
    assert b.contains_box(Interval(-1, 1), Interval(0, 1)) is UND
    assert b.contains_box(Interval("-1/2", "1/2"), Interval(0, 1)) is OUT
    assert b.contains_box(Interval(1, 2), Interval(0, 1)) is BD
    assert b.contains_box(Interval(2, 3), Interval(0, 1)) is IN


def test_nonconvex_union_not_judged_from_corners():
    """The band of the segment through the origin is two half-planes; a box with all four
    corners INSIDE (two in each half-plane) still contains the gap. Fails if the box test
    looked at corners only."""
    b = PointBand([(-1, 0), (1, 0)])
    for c in [(-2, 0), (2, 0), (-2, 1), (2, 1)]:
        assert b.contains_point(c) is IN
    assert b.contains_box(Interval(-2, 2), Interval(0, 1)) is UND
    assert b.contains_segment((-2, 0), (2, 0)) is UND


def test_polygon_containing_origin():
    """P = [-1, 1]^2 contains the origin: the line X.x + 1 = 0 meets P iff |X1| + |X2| >= 1,
    so the band is the outside of the polar diamond and has no bounded part near 0."""
    b = PointBand([(-1, -1), (1, -1), (1, 1), (-1, 1)])
    assert b.contains_point((0, 0)) is OUT
    assert b.contains_point(("1/4", "1/4")) is OUT
    assert b.contains_point(("1/2", "1/2")) is BD  # the line x + y = -2 touches (-1, -1)
    assert b.contains_point((5, 1)) is IN


def test_line_band_fixed_direction_has_no_interior():
    """Fixed direction u = (1, 0): horizontal lines y = -1/X2 through P; X1 = 0. Every point
    is BOUNDARY. Fails if the degenerate wedge were treated as a full one."""
    b = LineBand([(0, 1), (0, 2)], (1, 0))
    assert b.is_fixed_direction
    assert b.contains_point((0, "-3/4")) is BD
    assert b.contains_point((0, -2)) is OUT
    assert b.contains_point(("1/100", "-3/4")) is OUT
    assert b.contains_segment((0, -1), (0, "-1/2")) is BD
    assert b.contains_box(Interval(-1, 1), Interval(-1, 0)) is UND
    assert LineBand([(0, 1), (0, 2)], ((1, 0), (3, 0))).is_fixed_direction


def test_line_band_example_and_witness():
    """Square P = [1,2]^2, directions between (1,0) and (1,1). Fails on a wrong membership or
    a library witness (p, u) that does not check exactly."""
    P = [(1, 1), (2, 1), (2, 2), (1, 2)]
    b = LineBand(P, ((1, 0), (1, 1)))
    assert b.contains_point((0, "-2/3")) is BD  # y = 3/2: direction (1,0), an extreme of the cone
    Xg = (F(-1, 4), F(-1, 2))  # y = 2 - x/2 meets P, but its direction (2,-1) is not in the cone
    assert b.contains_point(Xg) is OUT
    Xin = (F(1, 12), F(-2, 3))  # y = x/8 + 3/2: y in [13/8, 7/4] on [1, 2]; direction (8, 1)
    assert b.contains_point(Xin) is IN
    p, u = b.witness(Xin)
    p, u = frp(p), frp(u)
    assert Xin[0] * p[0] + Xin[1] * p[1] + 1 == 0 and dot(Xin, u) == 0
    assert 1 <= p[0] <= 2 and 1 <= p[1] <= 2
    assert cross((1, 0), u) >= 0 and cross(u, (1, 1)) >= 0
    with pytest.raises(DegenerateError):
        b.witness(Xg)


def test_polygons_in_window_examples():
    """Drawing pieces: a single point gives one segment (its dual line in the window); a
    fixed-direction band gives segments on X1 = 0. Fails if a lower-dimensional band were
    dropped or full pieces duplicated."""
    w = (Interval(-3, 3), Interval(-3, 3))
    polys = PointBand([(1, 1)]).polygons_in_window(*w)
    assert [sorted(map(frp, p)) for p in polys] == [[(F(-3), F(2)), (F(2), F(-3))]]
    polys = LineBand([(1, 1), (2, 1), (2, 2), (1, 2)], ((1, 0), (2, 0))).polygons_in_window(*w)
    assert [sorted(map(frp, p)) for p in polys] == [[(F(0), F(-1)), (F(0), F(-1, 2))]]
    assert PointBand([(1, 1)]).polygons_in_window(Interval(5, 6), Interval(5, 6)) == []


# ------------------------------------------------------------------------------------------
# input checking


def test_errors():
    """Typed errors with the documented classes; each would fail if the input were accepted."""
    with pytest.raises(DegenerateError):
        PointBand([])
    with pytest.raises(InvalidShapeError):
        PointBand((1, 2))  # a pair, not a list of vertices
    with pytest.raises(InvalidShapeError):
        PointBand([(1, 2, 3)])
    with pytest.raises(InvalidShapeError):
        PointBand("abc")
    with pytest.raises(InvalidShapeError):  # clockwise
        PointBand([(0, 0), (0, 1), (1, 1), (1, 0)])
    with pytest.raises(InvalidShapeError):  # not convex
        PointBand([(0, 0), (2, 0), (1, "1/4"), (2, 2), (0, 2)])
    with pytest.raises(InvalidShapeError):  # collinear triple with a reversal
        PointBand([(0, 0), (1, 0), (2, 0)])
    with pytest.raises(InvalidShapeError):  # winds twice (pentagram)
        PointBand([(0, 2), (-1, -1), (2, 1), (-2, 1), (1, -1)])
    with pytest.raises(InvalidNumberError):
        PointBand([(True, 0)])
    with pytest.raises(DegenerateError):
        LineBand([(1, 1)], ((0, 0), (1, 0)))
    with pytest.raises(DegenerateError):  # angle pi
        LineBand([(1, 1)], ((1, 0), (-1, 0)))
    with pytest.raises(DegenerateError):  # CW: CCW angle > pi
        LineBand([(1, 1)], ((0, 1), (1, 0)))
    with pytest.raises(InvalidShapeError):
        LineBand([(1, 1)], 5)
    with pytest.raises(InvalidShapeError):
        PointBand([(1, 1)]).contains_point((1, 2, 3))
    with pytest.raises(DegenerateError):
        direction_cone_from_angles(Interval(0, PI_LOWER_BOUND))
    with pytest.raises(DegenerateError):
        pencil_dual_segment((1, 0), (1, 0), (0, 1))  # direction (1,0) passes through 0
    with pytest.raises(DegenerateError):
        pencil_dual_segment((0, 0), (1, 0), (1, 1))


def test_input_normalisation():
    """Floats, strings and Fractions are taken exactly; closing duplicates and mid-edge
    vertices are dropped without changing the band."""
    a = PointBand([(0.5, 1), ("1/2", "3"), (F(-1), 2), (0.5, 1)])
    assert len(a.vertices) == 3
    b = PointBand([(0, 0), (1, 0), (2, 0), (2, 2), (0, 2)])
    assert len(b.vertices) == 4


# ------------------------------------------------------------------------------------------
# soundness and exactness against the oracle


@given(polygons(), maybe_cone, st.data())
def test_dual_of_every_family_line_is_in_band(P, cone, data):
    """Soundness: the dual point of a line through a random rational p in P with a random
    direction of the cone is reported INSIDE or BOUNDARY. Fails if the band were too small."""
    k = len(P)
    w = data.draw(st.lists(st.integers(0, 9), min_size=k, max_size=k))
    assume(sum(w) > 0)
    p = (sum(wi * v[0] for wi, v in zip(w, P)) / sum(w), sum(wi * v[1] for wi, v in zip(w, P)) / sum(w))
    if cone is None:
        u = data.draw(pt.filter(lambda u: u != (0, 0)))
    else:
        l0, l1 = data.draw(st.integers(0, 6)), data.draw(st.integers(0, 6))
        assume(l0 + l1 > 0)
        sgn = data.draw(st.sampled_from([1, -1]))
        u = (sgn * (l0 * cone[0][0] + l1 * cone[1][0]), sgn * (l0 * cone[0][1] + l1 * cone[1][1]))
        assume(u != (0, 0))
    c = cross(u, p)  # the line through p with direction u has normal J(u), offset -c
    assume(c != 0)  # lines through the origin have no affine dual point
    X = (u[1] / c, -u[0] / c)
    assert dot(X, p) + 1 == 0 and dot(X, u) == 0
    assert make_band(P, cone).contains_point(X) in (IN, BD)


@given(polygons(), maybe_cone, st.data())
@example(P=[(F(-1), F(0)), (F(1), F(0))], cone=None, data=None)
def test_point_membership_equals_oracle(P, cone, data):
    """contains_point equals the oracle (witness construction + local probes) on generic
    points and on points of the band lines and their crossings. A point reported INSIDE or
    BOUNDARY gets an exact witness (p, u) from the oracle, so a band that is too large fails;
    one reported OUTSIDE has none, so a band too small fails."""
    if data is None:
        X = (F(1), F(3))
    else:
        X = special_points(data.draw, P, cone)
    band = make_band(P, cone)
    got = band.contains_point(X)
    assert got == oracle_point(P, cone, X)
    w = oracle_witness(P, cone, X)
    if got in (IN, BD):
        p, u = w
        assert dot(X, p) + 1 == 0
        if cone is not None:
            assert dot(X, u) == 0
            det = cross(cone[0], cone[1])
            if det:
                assert cross(u, cone[1]) / det >= 0 and cross(cone[0], u) / det >= 0
        # the library's own witness is also checked exactly
        lw = band.witness(X)
        lp = frp(lw[0] if cone is not None else lw)
        assert dot(X, lp) + 1 == 0 and in_hull(P, lp)
        if cone is not None:
            lu = frp(lw[1])
            assert dot(X, lu) == 0 and lu != (0, 0)
            assert oracle_witness(P, cone, X) is not None
    # consistency of the set tests on degenerate sets
    assert band.contains_segment(X, X) == got
    assert band.contains_box(Interval(X[0]), Interval(X[1])) == got


def in_hull(P, q):
    """q in the convex polygon P (CCW strictly convex, or a segment / point). Exact."""
    if len(P) == 1:
        return q == P[0]
    if len(P) == 2:
        a, b = P
        d = (b[0] - a[0], b[1] - a[1])
        r = (q[0] - a[0], q[1] - a[1])
        return cross(d, r) == 0 and 0 <= dot(d, r) <= dot(d, d)
    n = len(P)
    return all(
        cross((P[(k + 1) % n][0] - P[k][0], P[(k + 1) % n][1] - P[k][1]), (q[0] - P[k][0], q[1] - P[k][1])) >= 0
        for k in range(n)
    )


def family_point(draw, P, cone):
    """The dual point of a line through a random rational point of P with a random
    direction of the cone (any direction for a PointBand), or a random point if that line
    passes through the origin."""
    k = len(P)
    w = draw(st.lists(st.integers(1, 9), min_size=k, max_size=k))
    p = (sum(wi * v[0] for wi, v in zip(w, P)) / sum(w), sum(wi * v[1] for wi, v in zip(w, P)) / sum(w))
    if cone is None:
        u = draw(pt.filter(lambda u: u != (0, 0)))
    else:
        l0, l1 = draw(st.integers(1, 6)), draw(st.integers(1, 6))
        u = (l0 * cone[0][0] + l1 * cone[1][0], l0 * cone[0][1] + l1 * cone[1][1])
    c = cross(u, p)
    if c == 0 or u == (0, 0):
        return draw(pt)
    return (u[1] / c, -u[0] / c)


@st.composite
def boxes(draw, P, cone):
    """Boxes of every kind: between two points (generic, on band lines, at crossings), small
    boxes around the dual point of a line of the family (often INSIDE), boxes with a corner
    on a band line (often BOUNDARY), points and vertical segments."""
    kind = draw(st.integers(0, 3))
    if kind == 0:
        a = special_points(draw, P, cone) if draw(st.booleans()) else draw(pt)
        b = special_points(draw, P, cone) if draw(st.booleans()) else draw(pt)
    elif kind == 1:
        X = family_point(draw, P, cone)
        d = draw(st.sampled_from([F(0), F(1, 512), F(1, 64), F(1, 8)]))
        a, b = (X[0] - d, X[1] - d), (X[0] + d, X[1] + d)
    elif kind == 2:
        a = special_points(draw, P, cone)
        d = draw(st.sampled_from([F(1, 512), F(1, 64), F(1, 8)]))
        sx, sy = draw(st.sampled_from([1, -1])), draw(st.sampled_from([1, -1]))
        b = (a[0] + sx * d, a[1] + sy * d)
    else:
        a = special_points(draw, P, cone)
        b = a
    if draw(st.integers(0, 5)) == 0:
        b = (a[0], b[1])  # a degenerate box: a vertical segment (or a point)
    return (min(a[0], b[0]), max(a[0], b[0])), (min(a[1], b[1]), max(a[1], b[1]))


@pytest.mark.slow
@given(polygons(), maybe_cone, st.data())
def test_box_membership_equals_complete_oracle(P, cone, data):
    """contains_box equals the oracle's complete probe analysis, every witness returned is
    verified exactly, and sampled points agree: an INSIDE box has only INSIDE samples, an
    OUTSIDE box only OUTSIDE ones, a BOUNDARY box only samples in the closed band, and an
    UNDETERMINED box really holds a point in and a point out of the closed band."""
    xs, ys = data.draw(boxes(P, cone))
    band = make_band(P, cone)
    got = band.contains_box(Interval(*xs), Interval(*ys))
    assert got == oracle_box(P, cone, xs, ys)

    def in_box(Y):
        return xs[0] <= Y[0] <= xs[1] and ys[0] <= Y[1] <= ys[1]

    samples = [(x, y) for x in xs for y in ys]
    for _ in range(6):
        tx, ty = data.draw(st.integers(0, 16)), data.draw(st.integers(0, 16))
        samples.append((xs[0] + (xs[1] - xs[0]) * F(tx, 16), ys[0] + (ys[1] - ys[0]) * F(ty, 16)))
    cls = [oracle_point(P, cone, Y) for Y in samples]
    if got is IN:
        assert all(c is IN for c in cls)
    elif got is OUT:
        assert all(c is OUT for c in cls)
    elif got is BD:
        assert all(c in (IN, BD) for c in cls)
    wit = band.box_witnesses(Interval(*xs), Interval(*ys))
    assert wit.membership == got
    if wit.in_band is not None:
        Y = frp(wit.in_band)
        assert in_box(Y) and in_closed(P, cone, Y)
    if wit.outside is not None:
        Y = frp(wit.outside)
        assert in_box(Y) and not in_closed(P, cone, Y)
    if wit.not_interior is not None:
        Y = frp(wit.not_interior)
        assert in_box(Y) and oracle_point(P, cone, Y) is not IN
    if got is UND:
        # a point in and a point out: from the samples if they show it, else the witnesses
        has_in = any(c is not OUT for c in cls) or wit.in_band is not None
        has_out = any(c is OUT for c in cls) or wit.outside is not None
        assert has_in and has_out


@given(polygons(), maybe_cone, st.data())
def test_segment_membership_equals_oracle(P, cone, data):
    """contains_segment equals the exact 1-D oracle (breakpoints where a band line crosses
    the segment, and midpoints between them); witnesses are verified exactly."""
    X0 = special_points(data.draw, P, cone)
    X1 = special_points(data.draw, P, cone) if data.draw(st.booleans()) else data.draw(pt)
    band = make_band(P, cone)
    got = band.contains_segment(X0, X1)
    assert got == oracle_segment(P, cone, X0, X1)
    wit = band.segment_witnesses(X0, X1)
    assert wit.membership == got

    def on_seg(Y):
        d = (X1[0] - X0[0], X1[1] - X0[1])
        r = (Y[0] - X0[0], Y[1] - X0[1])
        return cross(d, r) == 0 and 0 <= dot(d, r) <= dot(d, d)

    if wit.in_band is not None:
        assert on_seg(frp(wit.in_band)) and in_closed(P, cone, frp(wit.in_band))
    if wit.outside is not None:
        assert on_seg(frp(wit.outside)) and not in_closed(P, cone, frp(wit.outside))
    if got is UND:
        assert wit.in_band is not None and wit.outside is not None


@pytest.mark.slow
@given(polygons(), maybe_cone, st.data())
def test_polygons_in_window_cover_band_exactly(P, cone, data):
    """The drawing polygons: a point of the window is in some polygon iff the oracle puts it
    in the closed band (probed at the arrangement vertices, local probes and random points),
    and no point is strictly inside two polygons of positive area."""
    band = make_band(P, cone)
    xs, ys = (F(-4), F(4)), (F(-4), F(4))
    polys = [[frp(v) for v in poly] for poly in band.polygons_in_window(Interval(*xs), Interval(*ys))]
    for poly in polys:
        if len(poly) >= 3:  # convex, CCW, positive area
            n = len(poly)
            assert all(
                cross(
                    (poly[(k + 1) % n][0] - poly[k][0], poly[(k + 1) % n][1] - poly[k][1]),
                    (poly[(k + 2) % n][0] - poly[(k + 1) % n][0], poly[(k + 2) % n][1] - poly[(k + 1) % n][1]),
                ) > 0
                for k in range(n)
            )
    lines = band_lines(P, cone) + [(F(1), F(0), F(4)), (F(1), F(0), F(-4)), (F(0), F(1), F(4)), (F(0), F(1), F(-4))]
    probes = set()
    for (a, b, c), (d, e, f) in combinations(lines, 2):
        det = a * e - b * d
        if det:
            Y = ((b * f - c * e) / det, (c * d - a * f) / det)
            if -4 <= Y[0] <= 4 and -4 <= Y[1] <= 4:
                probes.add(Y)
                probes.update(Z for Z in local_probes(Y, lines) if -4 <= Z[0] <= 4 and -4 <= Z[1] <= 4)
    for _ in range(10):
        probes.add((F(data.draw(st.integers(-32, 32)), 8), F(data.draw(st.integers(-32, 32)), 8)))
    for Y in probes:
        assert any(in_hull(poly, Y) for poly in polys) == in_closed(P, cone, Y), Y
        strictly = 0
        for poly in polys:
            if len(poly) >= 3:
                n = len(poly)
                if all(
                    cross((poly[(k + 1) % n][0] - poly[k][0], poly[(k + 1) % n][1] - poly[k][1]),
                          (Y[0] - poly[k][0], Y[1] - poly[k][1])) > 0
                    for k in range(n)
                ):
                    strictly += 1
        assert strictly <= 1


@given(polygons(), maybe_cone, st.data())
def test_pieces_are_halfplane_descriptions_of_the_band(P, cone, data):
    """pieces(): X is in the closed band iff it satisfies every half-plane of some piece."""
    band = make_band(P, cone)
    pcs = band.pieces()
    assert all(isinstance(h, HalfPlane) for pc in pcs for h in pc)
    for _ in range(5):
        X = special_points(data.draw, P, cone)
        assert any(all(h.contains(X) for h in pc) for pc in pcs) == in_closed(P, cone, X)


def test_boundary_lines():
    """The boundary lines are the vertex duals (p, 1) and the direction lines (u, 0); the
    vertex at the origin (dual: the line at infinity) is left out."""
    b = LineBand([(0, 0), (1, 0), (0, 1)], ((1, 0), (1, 1)))
    got = {tuple(map(fr, ln)) for ln in b.boundary_lines()}
    assert got == {(1, 0, 1), (0, 1, 1), (1, 0, 0), (1, 1, 0)}


# ------------------------------------------------------------------------------------------
# angles and Property 2


@given(
    st.builds(F, st.integers(-700, 700), st.integers(1, 100)),
    st.builds(F, st.integers(0, 314), st.just(100)),
    st.lists(st.integers(0, 1000), min_size=3, max_size=3),
)
def test_direction_cone_from_angles_contains_every_direction(lo, width, ts):
    """Every (cos t, sin t), t in the interval, is certified (arb at 300 bits) to lie in the
    closed cone; the cone is at most 1e-20 rad wider at each end. Fails if the enclosure
    were not outward, or too loose."""
    theta = Interval(lo, lo + width)
    u0, u1 = direction_cone_from_angles(theta)
    assert cross(frp(u0), frp(u1)) >= 0
    with ctx.workprec(300):
        a0 = (arb(u0[0]), arb(u0[1]))
        a1 = (arb(u1[0]), arb(u1[1]))
        for t in [lo, lo + width] + [lo + width * F(k, 1000) for k in ts]:
            t = arb(fr(t).numerator) / fr(t).denominator
            v = (t.cos(), t.sin())
            assert a0[0] * v[1] - a0[1] * v[0] >= 0
            assert v[0] * a1[1] - v[1] * a1[0] >= 0
        slack = arb(10) ** -20
        lo_a = arb(fr(theta.lo).numerator) / fr(theta.lo).denominator - slack
        hi_a = arb(fr(theta.hi).numerator) / fr(theta.hi).denominator + slack
        assert lo_a.cos() * a0[1] - lo_a.sin() * a0[0] > 0  # u0 is CCW of theta.lo - 1e-20
        assert a1[0] * hi_a.sin() - a1[1] * hi_a.cos() > 0  # u1 is CW of theta.hi + 1e-20


def test_line_band_from_angles_uses_the_outward_cone():
    theta = Interval("0.1", "0.5")
    b = LineBand([(1, 1)], theta)
    assert (b.u0, b.u1) == direction_cone_from_angles(theta)
    assert b.angles == theta


@given(pt, cones(), st.integers(0, 20))
def test_property2_pencil_segment(p, cone, k):
    """Property 2: A, B are the duals of the extreme lines of the pencil; every line of the
    pencil has its dual on [A, B]; the segment is the LineBand of the single point; a point
    of p's dual line beyond B is outside."""
    u0, u1 = cone
    c0, c1 = cross(u0, p), cross(u1, p)
    if c0 * c1 <= 0:
        with pytest.raises(DegenerateError):
            pencil_dual_segment(p, u0, u1)
        return
    A, B = map(frp, pencil_dual_segment(p, u0, u1))
    assert A == (u0[1] / c0, -u0[0] / c0) and B == (u1[1] / c1, -u1[0] / c1)
    u = (k * u0[0] + (20 - k) * u1[0], k * u0[1] + (20 - k) * u1[1])
    c = cross(u, p)
    X = (u[1] / c, -u[0] / c)
    d, r = (B[0] - A[0], B[1] - A[1]), (X[0] - A[0], X[1] - A[1])
    assert cross(d, r) == 0 and 0 <= dot(d, r) <= dot(d, d)
    band = LineBand([p], cone)
    assert band.contains_segment(A, B) is BD
    if A != B:
        beyond = (B[0] + d[0], B[1] + d[1])
        assert band.contains_point(beyond) is OUT
