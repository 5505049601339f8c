"""Tests of exactgeo.predicates: filtered orient2d, det3_sign, side_of_line.

The oracle is written here, independently of the module: plain ``fractions.Fraction``
arithmetic (and the Leibniz formula for 3x3 determinants), with integer scaling for the
large near-degenerate grids. Every predicate test runs in three modes: filtered (all
stages), float stage disabled, float and ball stages disabled (exact only).
"""

from __future__ import annotations

import contextlib
import itertools
import math
from collections import namedtuple
from fractions import Fraction

import numpy as np
import pytest
from flint import fmpq
from hypothesis import example, given
from hypothesis import strategies as st

from exactgeo.errors import ExactGeoError, FilterRangeError, InvalidNumberError, InvalidShapeError
from exactgeo.predicates import (
    DET3_ENTRY_RANGE,
    FLOAT_STAGE_TINY,
    ORIENT2D_ERRBOUND_A,
    StageCounts,
    ball_filter_disabled,
    det3_float_stage,
    det3_sign,
    det3_sign_many,
    float_filter_disabled,
    orient2d,
    orient2d_float_stage,
    orient2d_many,
    side_of_line,
    side_of_line_float_stage,
    side_of_line_many,
)
from exactgeo.signs import UNDETERMINED, Sign

# ----------------------------------------------------------------------------- oracle


def F(x) -> Fraction:
    """Exact value of a test input (independent of exactgeo.numbers.Q)."""
    if isinstance(x, fmpq):
        return Fraction(int(x.p), int(x.q))
    if isinstance(x, str):
        return Fraction(x)
    if isinstance(x, (np.floating, np.integer)):
        return Fraction(x.item())
    return Fraction(x)


def sgn(v) -> int:
    return (v > 0) - (v < 0)


def orient_oracle(p, q, r) -> int:
    px, py, qx, qy, rx, ry = (F(v) for v in (*p, *q, *r))
    return sgn((qx - px) * (ry - py) - (qy - py) * (rx - px))


def det3_oracle(m) -> int:
    """Leibniz formula: sum over permutations of sign(perm) * prod m[i][perm[i]]."""
    M = [[F(v) for v in row] for row in m]
    total = Fraction(0)
    for perm in itertools.permutations(range(3)):
        inv = sum(1 for i in range(3) for j in range(i + 1, 3) if perm[i] > perm[j])
        term = Fraction(-1 if inv % 2 else 1)
        for i in range(3):
            term *= M[i][perm[i]]
        total += term
    return sgn(total)


def side_oracle(line, pt) -> int:
    a, b, c = (F(v) for v in line)
    x, y = (F(v) for v in pt)
    return sgn(a * x + b * y + c)


# ----------------------------------------------------------------------------- modes


MODES = ["filtered", "no-float", "exact-only"]
#: parametrises a test over the three stage configurations (with ``in_mode`` in its body)
modes = pytest.mark.parametrize("mode", MODES)


@contextlib.contextmanager
def in_mode(mode):
    """All stages; without the float stage; exact only (float and ball disabled)."""
    with contextlib.ExitStack() as stack:
        if mode in ("no-float", "exact-only"):
            stack.enter_context(float_filter_disabled())
        if mode == "exact-only":
            stack.enter_context(ball_filter_disabled())
        yield


def check_mode_counts(mode, st_counts):
    """The stage counts must respect the mode (fails if a disabled stage answered)."""
    if mode != "filtered":
        assert st_counts.float == 0
    if mode == "exact-only":
        assert st_counts.ball == 0


# ----------------------------------------------------------------------------- strategies

any_float = st.floats(allow_nan=False, allow_infinity=False, width=64)
mod_float = st.floats(min_value=-1e3, max_value=1e3, allow_nan=False)
small_int = st.integers(min_value=-10**6, max_value=10**6)
fractions_ = st.fractions(max_denominator=10**9).filter(lambda f: abs(f) < 10**9)
exact_num = st.one_of(
    small_int,
    fractions_,
    mod_float,
    fractions_.map(lambda f: fmpq(f.numerator, f.denominator)),
    fractions_.map(lambda f: f"{f.numerator}/{f.denominator}"),
    st.decimals(min_value=-1000, max_value=1000, places=4, allow_nan=False, allow_infinity=False).map(str),
    st.integers(min_value=2**60, max_value=2**70),
)


def nudge(x: float, k: int) -> float:
    for _ in range(abs(k)):
        x = math.nextafter(x, math.inf if k > 0 else -math.inf)
    return x


@st.composite
def near_collinear(draw, coord=st.floats(min_value=-64, max_value=64, allow_nan=False)):
    """Three float points with p within a few ulps of the line through q and r."""
    qx, qy, rx, ry = (draw(coord) for _ in range(4))
    t = draw(st.floats(min_value=-2, max_value=3, allow_nan=False))
    px = nudge(qx + t * (rx - qx), draw(st.integers(-3, 3)))
    py = nudge(qy + t * (ry - qy), draw(st.integers(-3, 3)))
    pts = [(px, py), (qx, qy), (rx, ry)]
    order = draw(st.permutations(range(3)))
    return tuple(pts[i] for i in order)


float_point = st.tuples(any_float, any_float)
float_triple = st.one_of(near_collinear(), st.tuples(float_point, float_point, float_point))
exact_point = st.tuples(exact_num, exact_num)


# ============================================================================= float stages


@given(float_triple)
@example(((0.5, 0.5), (12.0, 12.0), (24.0, 24.0)))
@example(((0.0, 0.0), (1e300, 1e300), (-1e300, 1e300)))
@example(((0.0, 0.0), (5e-324, 0.0), (0.0, 5e-324)))
def test_orient2d_float_stage_never_wrong(tri):
    """The float stage alone: any Sign it returns equals the exact sign (fails on a wrong
    certificate); FilterRangeError and UNDETERMINED are allowed."""
    try:
        s = orient2d_float_stage(*tri)
    except FilterRangeError:
        return
    if s is not UNDETERMINED:
        assert int(s) == orient_oracle(*tri)


@given(st.lists(float_triple, min_size=1, max_size=40))
def test_orient2d_batch_float_stage_never_wrong_and_matches_scalar(tris):
    """The vectorised float stage decides exactly the rows the scalar float stage decides,
    with the exact sign (fails on a wrong batch certificate or a batch/scalar mismatch)."""
    from exactgeo.predicates import adaptive_stage_disabled
    from exactgeo.predicates.orientation import _o2d_batch

    A = np.array([[c for pt in t for c in pt] for t in tris], dtype=np.float64)
    out = np.full(len(A), 99, dtype=np.int8)
    with adaptive_stage_disabled():  # the float stage alone (filter + exact-zero shortcut)
        und, _ = _o2d_batch(A[:, 0:2], A[:, 2:4], A[:, 4:6], len(A), out)
    und = set(und.tolist())
    for i, t in enumerate(tris):
        try:
            s = orient2d_float_stage(*t)
        except FilterRangeError:
            s = UNDETERMINED
        if i in und:
            assert s is UNDETERMINED
        else:
            assert s is not UNDETERMINED and int(out[i]) == int(s) == orient_oracle(*t)


@given(st.tuples(any_float, any_float, any_float), float_point)
def test_side_of_line_float_stage_never_wrong(line, pt):
    """side_of_line's float stage never returns a wrong sign (full float range)."""
    try:
        s = side_of_line_float_stage(line, pt)
    except FilterRangeError:
        return
    if s is not UNDETERMINED:
        assert int(s) == side_oracle(line, pt)


@st.composite
def near_singular(draw):
    """3x3 float matrices whose last row is nearly a combination of the first two."""
    ent = st.floats(min_value=-100, max_value=100, allow_nan=False)
    r0 = [draw(ent) for _ in range(3)]
    r1 = [draw(ent) for _ in range(3)]
    s, t = draw(ent), draw(ent)
    r2 = [nudge(s * a + t * b, draw(st.integers(-2, 2))) for a, b in zip(r0, r1)]
    rows = [r0, r1, r2]
    return [rows[i] for i in draw(st.permutations(range(3)))]


float_matrix = st.one_of(
    near_singular(), st.lists(st.lists(any_float, min_size=3, max_size=3), min_size=3, max_size=3)
)


@given(float_matrix)
def test_det3_float_stage_never_wrong(m):
    """det3's float stage never returns a wrong sign; out of range it raises."""
    try:
        s = det3_float_stage(m)
    except FilterRangeError:
        lo, hi = DET3_ENTRY_RANGE
        assert any(not (v == 0 or lo <= abs(v) <= hi) for row in m for v in row)
        return
    if s is not UNDETERMINED:
        assert int(s) == det3_oracle(m)


def _near_line_cases(rng, n):
    """Lines through two random points and points within a few ulps of them: the float
    residual D is then of the order of the rounding errors, where a too small error
    bound decides and the proven one refuses."""
    out = []
    for _ in range(n):
        q = rng.uniform(-50, 50, 2)
        r = q + rng.uniform(-50, 50, 2)
        a, b = float(r[1] - q[1]), float(q[0] - r[0])
        c = float(-(a * q[0] + b * q[1])) * float(rng.choice([1.0, 1.0 + 2.0**-40]))
        t = rng.uniform(-2, 3)
        x, y = float(q[0] + t * (r[0] - q[0])), float(q[1] + t * (r[1] - q[1]))
        out.append((a, b, c, x, y))
    return out


def test_side_of_line_float_stage_decides_exactly_by_the_proven_rule():
    """The filter rule proven in proofs/float_bounds.py, recomputed here from its statement
    (exactgeo/predicates/constants.py, SIDE_OF_LINE_ERRBOUND_A): D = fl(fl(fl(a x) + fl(b y)) + c),
    S = fl(fl(|ax| + |by|) + |c|); the stage answers iff |D| > fl(fl(E S) + TINY). A stage
    that decides where this rule refuses is using a bound nobody proved."""
    from exactgeo.predicates import SIDE_OF_LINE_ERRBOUND_A as E

    rng = np.random.default_rng(11)
    decided = refused = 0
    for a, b, c, x, y in _near_line_cases(rng, 2500):
        P1, P2 = a * x, b * y
        D = (P1 + P2) + c
        S = (abs(P1) + abs(P2)) + abs(c)
        rule = abs(D) > E * S + FLOAT_STAGE_TINY
        got = side_of_line_float_stage((a, b, c), (x, y))
        assert (got is not UNDETERMINED) == rule, (a, b, c, x, y)
        if rule:
            assert int(got) == side_oracle((a, b, c), (x, y))
        decided += rule
        refused += not rule
    assert decided > 200 and refused > 200, (decided, refused)


def test_det3_float_stage_decides_exactly_by_the_proven_rule():
    """Likewise for det3 (DET3_ERRBOUND_A): D the cofactor expansion along the first row,
    S = fl(fl(w1 + w2) + w3) with w_i = |m0i| (|p| + |p'|) over the two products of the
    i-th 2x2 minor; the stage answers iff |D| > fl(E S) (or S == 0: det = 0)."""
    from exactgeo.predicates import DET3_ERRBOUND_A as E

    rng = np.random.default_rng(12)
    decided = refused = 0
    for _ in range(2000):
        r0, r1 = rng.uniform(-100, 100, 3), rng.uniform(-100, 100, 3)
        s_, t_ = rng.uniform(-3, 3, 2)
        r2 = (s_ * r0 + t_ * r1) * (1 + rng.uniform(-1, 1, 3) * 10.0 ** rng.uniform(-16, -13))
        rows = [list(map(float, r)) for r in (r0, r1, r2)]
        rng.shuffle(rows)
        (m00, m01, m02), (m10, m11, m12), (m20, m21, m22) = rows
        p1, p2, p3, p4, p5, p6 = m11 * m22, m12 * m21, m10 * m22, m12 * m20, m10 * m21, m11 * m20
        D = (m00 * (p1 - p2) - m01 * (p3 - p4)) + m02 * (p5 - p6)
        S = (abs(m00) * (abs(p1) + abs(p2)) + abs(m01) * (abs(p3) + abs(p4))) + \
            abs(m02) * (abs(p5) + abs(p6))
        rule = abs(D) > E * S or S == 0.0
        got = det3_float_stage(rows)
        assert (got is not UNDETERMINED) == rule, rows
        if rule:
            assert int(got) == det3_oracle(rows)
        decided += rule
        refused += not rule
    assert decided > 200 and refused > 200, (decided, refused)


def test_float_stages_are_useful_on_ordinary_input():
    """On well-separated random floats the float stage decides every row (fails if the
    bound or the range check were so conservative that the filter never answers)."""
    rng = np.random.default_rng(7)
    n = 5000
    st_ = StageCounts()
    orient2d_many(rng.random((n, 2)), rng.random((n, 2)), rng.random((n, 2)), stats=st_)
    assert st_.as_dict() == {"float": n, "adaptive": 0, "ball": 0, "exact": 0}
    st_.reset()
    det3_sign_many(rng.standard_normal((n, 3, 3)), stats=st_)
    assert st_.float == n
    st_.reset()
    side_of_line_many(rng.standard_normal((n, 3)), rng.standard_normal((n, 2)), stats=st_)
    assert st_.float == n


def test_errbound_constant_is_shewchuks():
    """ORIENT2D_ERRBOUND_A is (3 + 16u)u exactly (fails if the constant was edited)."""
    u = Fraction(1, 2**53)
    assert Fraction(ORIENT2D_ERRBOUND_A) == (3 + 16 * u) * u
    assert FLOAT_STAGE_TINY == 2.0**-1000


def test_float_environment_is_ieee():
    """The run-time environment checks pass here; otherwise the float stage never runs
    and the usefulness test above would be the one to fail."""
    from exactgeo.predicates.stages import _numpy_env_ok, _python_env_ok

    assert _python_env_ok() and _numpy_env_ok()


# ============================================================================= predicate properties


@modes
@given(st.tuples(exact_point, exact_point, exact_point))
def test_orient2d_matches_oracle(mode, tri):
    """orient2d equals the Fraction oracle on mixed exact inputs, in every mode."""
    with in_mode(mode):
        c = StageCounts()
        assert int(orient2d(*tri, stats=c)) == orient_oracle(*tri)
        assert c.total == 1
        check_mode_counts(mode, c)


@modes
@given(float_triple)
def test_orient2d_matches_oracle_floats(mode, tri):
    """orient2d on floats (near-degenerate and full range) equals the oracle."""
    with in_mode(mode):
        assert int(orient2d(*tri)) == orient_oracle(*tri)


@modes
@given(st.one_of(st.tuples(exact_point, exact_point, exact_point), float_triple))
def test_orient2d_antisymmetric_and_cyclic(mode, tri):
    """Swapping two points negates the sign; a cyclic shift keeps it."""
    with in_mode(mode):
        p, q, r = tri
        s = orient2d(p, q, r)
        assert orient2d(q, p, r) == -s
        assert orient2d(p, r, q) == -s
        assert orient2d(q, r, p) == s
        assert orient2d(r, p, q) == s


@modes
@given(st.tuples(exact_point, exact_point, exact_point), st.tuples(fractions_, fractions_))
def test_orient2d_translation_invariant(mode, tri, t):
    """Translating all three points by the same exact vector keeps the sign."""
    with in_mode(mode):
        moved = [(F(x) + t[0], F(y) + t[1]) for x, y in tri]
        assert orient2d(*moved) == orient2d(*tri)


@pytest.mark.slow
@modes
@given(st.lists(st.tuples(exact_point, exact_point, exact_point), min_size=0, max_size=12))
def test_orient2d_many_matches_scalar_object_arrays(mode, tris):
    """orient2d_many on object arrays of mixed exact numbers equals orient2d row by row."""
    with in_mode(mode):
        P = [t[0] for t in tris]
        Qs = [t[1] for t in tris]
        R = [t[2] for t in tris]
        c = StageCounts()
        if not tris:
            got = orient2d_many(np.empty((0, 2)), np.empty((0, 2)), np.empty((0, 2)), stats=c)
            assert got.shape == (0,) and c.total == 0
            return
        got = orient2d_many(P, Qs, R, stats=c)
        assert got.dtype == np.int8 and got.shape == (len(tris),)
        assert got.tolist() == [int(orient2d(*t)) for t in tris]
        assert got.tolist() == [orient_oracle(*t) for t in tris]
        assert c.total == len(tris)
        check_mode_counts(mode, c)


@modes
@given(st.lists(float_triple, min_size=1, max_size=30))
def test_orient2d_many_matches_scalar_float_arrays(mode, tris):
    """On float64 arrays the batch result equals the scalar one and the oracle; the stage
    counts add up to n."""
    with in_mode(mode):
        A = np.array([[c for pt in t for c in pt] for t in tris], dtype=np.float64)
        c = StageCounts()
        got = orient2d_many(A[:, 0:2], A[:, 2:4], A[:, 4:6], stats=c)
        assert got.tolist() == [int(orient2d(*t)) for t in tris] == [orient_oracle(*t) for t in tris]
        assert c.total == len(tris)
        check_mode_counts(mode, c)


@modes
def test_orient2d_many_broadcast_single_point(mode):
    """A single point of shape (2,) broadcasts against (n, 2) arrays like np.tile."""
    with in_mode(mode):
        rng = np.random.default_rng(3)
        P, R = rng.random((50, 2)), rng.random((50, 2))
        q = np.array([0.25, 0.75])
        expect = orient2d_many(P, np.tile(q, (50, 1)), R)
        assert orient2d_many(P, q, R).tolist() == expect.tolist()
        assert orient2d_many(P, [Fraction(1, 4), "0.75"], R).tolist() == expect.tolist()
        assert expect.tolist() == [orient_oracle(P[i], q, R[i]) for i in range(50)]


def test_non_float_rows_skip_the_float_stage():
    """Rows holding a Fraction / string skip the float stage; all-float rows use it
    (fails if a rational were rounded into the float stage, or floats were not filtered)."""
    P = np.array([[0.0, 0.0], [Fraction(1, 3), 0], [0.0, "1/7"], [1.0, 1.0]], dtype=object)
    Qs = np.array([[1.0, 0.0]] * 4, dtype=object)
    R = np.array([[0.0, 1.0]] * 4, dtype=object)
    c = StageCounts()
    got = orient2d_many(P, Qs, R, stats=c)
    assert got.tolist() == [orient_oracle(P[i], Qs[i], R[i]) for i in range(4)]
    assert c.float == 2 and c.total == 4
    c.reset()
    assert orient2d((0, 0), (Fraction(1, 3), 0), (0, 1), stats=c) == Sign.POSITIVE
    assert c.float == 0 and c.total == 1
    c.reset()  # dyadic rationals are converted exactly and do use the float stage
    tri = ((0, 0), (Fraction(1, 2), "0.25"), (fmpq(3), 1))
    assert int(orient2d(*tri, stats=c)) == orient_oracle(*tri) == -1
    assert c.float == 1


def test_exact_zero_shortcut():
    """Coincident points give an exact ZERO from the float stage (fails if the shortcut
    answered something else or the stage refused)."""
    assert orient2d_float_stage((1.5, 2.0), (1.5, 2.0), (7.0, -3.0)) == Sign.ZERO
    assert orient2d_float_stage((1e-320, 0.0), (1e-320, 0.0), (1e-310, 3.0)) == Sign.ZERO
    c = StageCounts()
    out = orient2d_many(np.array([[1.0, 1.0], [2.0, 2.0]]), np.array([[1.0, 1.0], [2.0, 5.0]]), (3.0, 3.0), stats=c)
    assert out.tolist() == [0, -1] and c.float == 2
    assert side_of_line_float_stage((0.0, 2.0, 0.0), (5.0, 0.0)) == Sign.ZERO
    assert det3_float_stage([[0.0] * 3, [1.0, 2.0, 3.0], [4.0, 5.0, 6.0]]) == Sign.ZERO


# ----------------------------------------------------------------------------- out of range


@pytest.mark.parametrize(
    "tri",
    [
        ((0.0, 0.0), (1e300, 0.0), (0.0, 1e300)),
        ((0.0, 0.0), (1e300, 1e300), (-1e300, 1e300)),
        ((0.0, 0.0), (1e-300, 0.0), (0.0, 1e-300)),
        ((5e-301, 2e-300), (2e-300, 5e-301), (3e-300, 3e-300)),
        ((0.0, 0.0), (3e-300, 1e-300), (6e-300, 2e-300)),
    ],
)
def test_out_of_range_floats_are_exact_via_later_stages(tri):
    """Overflowing (1e300) and underflowing (1e-300) differences: the float stage raises
    FilterRangeError, and orient2d / orient2d_many still return the exact sign from the
    ball or exact stage (fails on a wrong sign or if the float stage answered)."""
    with pytest.raises(FilterRangeError):
        orient2d_float_stage(*tri)
    c = StageCounts()
    assert int(orient2d(*tri, stats=c)) == orient_oracle(*tri)
    assert c.float == 0
    c.reset()
    got = orient2d_many(*(np.array([pt]) for pt in tri), stats=c)
    assert got.tolist() == [orient_oracle(*tri)] and c.float == 0


def test_out_of_range_side_and_det3():
    """The same for side_of_line and det3 (entries 1e300 and 1e-300)."""
    for line, pt in [((1e300, 1e300, 0.0), (1e300, -1e300)), ((1e-300, 0.0, 0.0), (1e-300, 2.0))]:
        with pytest.raises(FilterRangeError):
            side_of_line_float_stage(line, pt)
        c = StageCounts()
        assert int(side_of_line(line, pt, stats=c)) == side_oracle(line, pt) and c.float == 0
    for m in ([[1e300, 0, 0], [0, 1, 0], [0, 0, 1.0]], [[1e-300, 2, 0], [1, 1, 0], [0, 0, 1.0]]):
        with pytest.raises(FilterRangeError):
            det3_float_stage(m)
        c = StageCounts()
        assert int(det3_sign(m, stats=c)) == det3_oracle(m) and c.float == 0
        assert det3_sign_many(np.array([m]), stats=c).tolist() == [det3_oracle(m)]


# ============================================================================= near-degenerate grids


def _grid(p0, k):
    """Consecutive doubles p0 + (i, j) ulp, 0 <= i, j < k (both coordinates step by the
    ulp of the coordinate, computed with nextafter so it is exact across binades)."""
    xs = [p0[0]]
    ys = [p0[1]]
    for _ in range(k - 1):
        xs.append(math.nextafter(xs[-1], math.inf))
        ys.append(math.nextafter(ys[-1], math.inf))
    X, Y = np.meshgrid(np.array(xs), np.array(ys), indexing="ij")
    return np.column_stack([X.ravel(), Y.ravel()])


def _orient_oracle_grid(P, q, r):
    """Exact signs on a grid by integer arithmetic: every float is m * 2^e; scale by 2^1100."""
    def I(x):
        n, d = float(x).as_integer_ratio()
        return n * (2**1100 // d)

    qx, qy, rx, ry = I(q[0]), I(q[1]), I(r[0]), I(r[1])
    out = []
    for px, py in P.tolist():
        px, py = I(px), I(py)
        out.append(sgn((qx - px) * (ry - py) - (qy - py) * (rx - px)))
    return np.array(out, dtype=np.int8)


KETTNER = [
    # the brief's configuration: p near the line through q and r
    ((0.5, 0.5), (12.0, 12.0), (24.0, 24.0), 256),
    # q and r of Kettner et al. 2008 (Fig. 2, third example); p0 placed near their line
    (None, (17.300000000000001, 17.300000000000001), (24.00000000000005, 24.0000000000000053), 64),
]


@pytest.fixture(scope="module")
def kettner_cases():
    cases = []
    for p0, q, r, k in KETTNER:
        if p0 is None:  # start 20 ulps below the float point of the line at x = 0.5
            t = (0.5 - q[0]) / (r[0] - q[0])
            p0 = (nudge(q[0] + t * (r[0] - q[0]), -20), nudge(q[1] + t * (r[1] - q[1]), -20))
        P = _grid(p0, k)
        cases.append((P, q, r, _orient_oracle_grid(P, q, r)))
    return cases


@modes
def test_kettner_grid_orient2d(mode, kettner_cases):
    """Every answer on the 256x256 grid of consecutive doubles (and Kettner's 64x64
    grid) equals exact arithmetic; raw float64 gets many wrong (so the grid is hard)."""
    with in_mode(mode):
        for case, (P, q, r, ref) in enumerate(kettner_cases):
            c = StageCounts()
            got = orient2d_many(P, q, r, stats=c)
            assert (got == ref).all(), f"{int((got != ref).sum())} wrong signs"
            assert c.total == len(P)
            check_mode_counts(mode, c)
            if mode == "filtered" and case == 0:
                assert 0 < c.float < len(P)  # the float stage answers some, refuses the hard ones
        P, q, r, ref = kettner_cases[0]
        with np.errstate(all="ignore"):
            raw = np.sign((q[0] - P[:, 0]) * (r[1] - P[:, 1]) - (q[1] - P[:, 1]) * (r[0] - P[:, 0]))
        assert (raw != ref).sum() > 1000
        assert (ref == 0).sum() == 256  # the diagonal i == j is exactly collinear


def test_kettner_grid_scalar_agrees(kettner_cases):
    """The scalar orient2d agrees with the batch on a sample of the hard grid."""
    P, q, r, ref = kettner_cases[0]
    idx = range(0, len(P), 97)
    assert [int(orient2d(P[i], q, r)) for i in idx] == [int(ref[i]) for i in idx]


def test_kettner_grid_det3_homogeneous(kettner_cases):
    """det3 of rows (x, y, 1) of p, q, r equals orient2d (conventions: homogeneous
    points), on the hard grid (fails on a wrong det3 certificate)."""
    P, q, r, ref = kettner_cases[0]
    sub = slice(0, len(P), 4)
    Ps = P[sub]
    n = len(Ps)
    M = np.empty((n, 3, 3))
    M[:, 0, :2] = Ps
    M[:, 1, :2] = q
    M[:, 2, :2] = r
    M[:, :, 2] = 1.0
    c = StageCounts()
    assert (det3_sign_many(M, stats=c) == ref[sub]).all()
    assert c.total == n and c.float < n



def _det3_oracle_int(M):
    """Exact det signs of float matrices by integer scaling (Leibniz formula on ints)."""
    def I(x):
        n, d = float(x).as_integer_ratio()
        return n * (2**1100 // d)

    out = []
    for m in M.tolist():
        a = [[I(v) for v in row] for row in m]
        det = 0
        for perm in itertools.permutations(range(3)):
            inv = sum(1 for i in range(3) for j in range(i + 1, 3) if perm[i] > perm[j])
            det += (-1) ** inv * a[0][perm[0]] * a[1][perm[1]] * a[2][perm[2]]
        out.append(sgn(det))
    return np.array(out, dtype=np.int8)


def test_det3_near_singular_sweep():
    """6000 float matrices whose third row is a combination of the first two plus a tiny
    perturbation (1e-18 .. 1e-11, determinant down to rounding level), in every row order: det3_sign_many equals exact
    arithmetic (fails on any wrong certificate, e.g. a too small DET3_ERRBOUND_A)."""
    rng = np.random.default_rng(11)
    n = 1000
    r0 = rng.uniform(-10, 10, (n, 3))
    r1 = rng.uniform(-10, 10, (n, 3))
    s, t = rng.uniform(-3, 3, (n, 1)), rng.uniform(-3, 3, (n, 1))
    r2 = s * r0 + t * r1 + 10.0 ** rng.uniform(-18, -11, (n, 1)) * rng.standard_normal((n, 3))
    blocks = []
    for order in itertools.permutations(range(3)):
        rows = [(r0, r1, r2)[i] for i in order]
        blocks.append(np.stack(rows, axis=1))
    M = np.concatenate(blocks)
    ref = _det3_oracle_int(M)
    c = StageCounts()
    got = det3_sign_many(M, stats=c)
    assert (got == ref).all(), f"{int((got != ref).sum())} wrong signs"
    assert c.total == len(M) and 0 < c.float < len(M)
    with np.errstate(all="ignore"):
        raw = np.sign(np.linalg.det(M)).astype(np.int8)
    assert (raw != ref).sum() > 100  # the sweep is hard for plain floats

@modes
def test_near_degenerate_side_of_line_grid(mode):
    """side_of_line on a 64x64 grid of consecutive doubles around a point near the line
    0.3 x - 0.7 y + c = 0 equals exact arithmetic."""
    with in_mode(mode):
        a, b = 0.3, -0.7
        c0 = -(a * 0.1 + b * 0.2)
        P = _grid((0.1, 0.2), 64)
        counts = StageCounts()
        got = side_of_line_many((a, b, c0), P, stats=counts)
        A, B, C = Fraction(a), Fraction(b), Fraction(c0)
        ref = [sgn(A * Fraction(x) + B * Fraction(y) + C) for x, y in P.tolist()]
        assert got.tolist() == ref
        check_mode_counts(mode, counts)
        assert counts.total == len(P)


# ============================================================================= det3 and side_of_line

exact_row = st.lists(exact_num, min_size=3, max_size=3)
exact_matrix = st.lists(exact_row, min_size=3, max_size=3)


@modes
@given(st.one_of(exact_matrix, float_matrix))
def test_det3_matches_oracle_and_symmetries(mode, m):
    """det3_sign equals the Leibniz oracle; swapping rows negates; transposing keeps."""
    with in_mode(mode):
        s = det3_sign(m)
        assert int(s) == det3_oracle(m)
        assert det3_sign([m[1], m[0], m[2]]) == -s
        assert det3_sign([list(col) for col in zip(*m)]) == s


@pytest.mark.slow
@modes
@given(st.lists(st.one_of(exact_matrix, float_matrix), min_size=1, max_size=10))
def test_det3_many_matches_scalar(mode, ms):
    """det3_sign_many equals det3_sign entry by entry; counts add up to n."""
    with in_mode(mode):
        c = StageCounts()
        got = det3_sign_many(ms, stats=c)
        assert got.tolist() == [int(det3_sign(m)) for m in ms]
        assert c.total == len(ms)
        check_mode_counts(mode, c)


@modes
@given(st.tuples(exact_point, exact_point, exact_point))
def test_side_of_line_of_line_through_points_is_orient2d(mode, tri):
    """side(l(p, q), r) = orient2d(p, q, r) with l(p, q) = (py - qy, qx - px, px qy - py qx)
    built exactly (docs/conventions.md)."""
    with in_mode(mode):
        p, q, r = tri
        px, py, qx, qy = (F(v) for v in (*p, *q))
        line = (py - qy, qx - px, px * qy - py * qx)
        assert side_of_line(line, r) == orient2d(p, q, r)
        assert int(side_of_line(line, r)) == side_oracle(line, r)


Line = namedtuple("Line", "a b c")


class LineObj:
    def __init__(self, a, b, c):
        self.a, self.b, self.c = a, b, c


@pytest.mark.slow
@modes
@given(st.lists(st.tuples(st.tuples(exact_num, exact_num, exact_num), exact_point), min_size=1, max_size=6))
def test_side_of_line_many_matches_scalar(mode, rows):
    """side_of_line_many equals side_of_line row by row; lines may be objects with a, b, c;
    negating the line negates the sign."""
    with in_mode(mode):
        lines = [r[0] for r in rows]
        pts = [r[1] for r in rows]
        c = StageCounts()
        got = side_of_line_many(lines, pts, stats=c)
        assert got.tolist() == [side_oracle(ln, pt) for ln, pt in rows]
        assert got.tolist() == [int(side_of_line(LineObj(*ln), pt)) for ln, pt in rows]
        assert side_of_line_many([LineObj(*ln) for ln in lines], pts).tolist() == got.tolist()
        assert [int(side_of_line(Line(*(-F(v) for v in ln)), pt)) for ln, pt in rows] == (-got).tolist()
        assert c.total == len(rows)
        check_mode_counts(mode, c)


def test_line_at_infinity():
    """(0, 0, c) gives sign(c) everywhere."""
    assert side_of_line((0, 0, -2), (10**9, 3)) == Sign.NEGATIVE
    assert side_of_line_many((0.0, 0.0, 1.0), np.zeros((3, 2))).tolist() == [1, 1, 1]


# ============================================================================= bad input

BAD = [
    (lambda: orient2d((0, 0), (1, 0)), TypeError, None),
    (lambda: orient2d((0, 0, 0), (1, 0), (0, 1)), InvalidShapeError, "'p'"),
    (lambda: orient2d((0, 0), "ab", (0, 1)), InvalidShapeError, "'q'"),
    (lambda: orient2d((0, 0), (1, 0), (0, float("nan"))), InvalidNumberError, "r[1]"),
    (lambda: orient2d((0, 0), (1, math.inf), (0, 1)), InvalidNumberError, "q[1]"),
    (lambda: orient2d((True, 0), (1, 0), (0, 1)), InvalidNumberError, "bool"),
    (lambda: orient2d((0, 0), (1, "x"), (0, 1)), InvalidNumberError, "q[1]"),
    (lambda: orient2d((0, 0), (1, 0), 5), InvalidShapeError, "'r'"),
    (lambda: orient2d_many(np.zeros((3, 3)), np.zeros((3, 2)), np.zeros((3, 2))), InvalidShapeError, "'p'"),
    (lambda: orient2d_many(np.zeros((3, 2)), np.zeros((4, 2)), np.zeros((3, 2))), InvalidShapeError, "broadcast"),
    (lambda: orient2d_many([[0, 0], [1]], np.zeros((2, 2)), np.zeros((2, 2))), InvalidShapeError, "'p'"),
    (lambda: orient2d_many([[0, 0], [1, [2]]], np.zeros((2, 2)), np.zeros((2, 2))), InvalidShapeError, "p[1"),
    (lambda: orient2d_many(np.array([[0.0, 1.0], [np.nan, 0.0]]), np.ones((2, 2)), np.zeros((2, 2))),
     InvalidNumberError, "p[1]"),
    (lambda: orient2d_many(np.zeros((2, 2)), np.array([[0.0, 1.0], [np.inf, 0.0]]), np.zeros((2, 2))),
     InvalidNumberError, "q[1]"),
    (lambda: orient2d_many(np.zeros((2, 2)), [[0.0, 1.0], [0.5, "abc"]], np.zeros((2, 2))), InvalidNumberError, "q[1, 1]"),
    (lambda: orient2d_many(np.zeros((2, 2), dtype=bool), np.zeros((2, 2)), np.zeros((2, 2))), InvalidNumberError, "'p'"),
    (lambda: orient2d_many(np.zeros((2, 2), dtype=complex), np.zeros((2, 2)), np.zeros((2, 2))), InvalidNumberError, "'p'"),
    (lambda: orient2d_many("p", np.zeros((2, 2)), np.zeros((2, 2))), InvalidShapeError, "'p'"),
    (lambda: orient2d_many(np.zeros((2, 2)), np.zeros((2, 2)), np.zeros((2, 2)), stats={}), ExactGeoError, "stats"),
    (lambda: det3_sign([[1, 2, 3], [4, 5, 6]]), InvalidShapeError, "3 rows"),
    (lambda: det3_sign([[1, 2, 3], [4, 5], [7, 8, 9]]), InvalidShapeError, "m[1]"),
    (lambda: det3_sign_many(np.zeros((4, 3, 2))), InvalidShapeError, "'a'"),
    (lambda: det3_sign_many(np.full((2, 3, 3), np.nan)), InvalidNumberError, "a[0]"),
    (lambda: side_of_line((1, 2), (0, 0)), InvalidShapeError, "'line'"),
    (lambda: side_of_line((1, 2, 3), (0, float("nan"))), InvalidNumberError, "point[1]"),
    (lambda: side_of_line_many(np.zeros((3, 2)), np.zeros((3, 2))), InvalidShapeError, "'lines'"),
    (lambda: side_of_line_many(np.zeros((3, 3)), np.zeros((3, 3))), InvalidShapeError, "'points'"),
    (lambda: orient2d_float_stage((0, 0), (Fraction(1, 3), 0), (0, 1)), InvalidNumberError, "q[0]"),
]


@pytest.mark.parametrize("call, exc, text", BAD)
def test_bad_input_raises_typed_error(call, exc, text):
    """Each malformed input raises its typed error whose message names the argument."""
    with pytest.raises(exc) as info:
        call()
    if text is not None:
        assert text in str(info.value)


def test_nan_in_float_array_raises_with_filters_off():
    """Non-finite floats are refused with every stage configuration (fails if a NaN
    slipped through to an answer)."""
    P = np.array([[0.0, 0.0], [np.nan, 1.0]])
    for ctxs in ([], [float_filter_disabled()], [float_filter_disabled(), ball_filter_disabled()]):
        with pytest.raises(InvalidNumberError):
            if ctxs:
                with ctxs[0]:
                    if len(ctxs) > 1:
                        with ctxs[1]:
                            orient2d_many(P, (1.0, 0.0), (0.0, 1.0))
                    else:
                        orient2d_many(P, (1.0, 0.0), (0.0, 1.0))
            else:
                orient2d_many(P, (1.0, 0.0), (0.0, 1.0))


# ============================================================================= instrumentation


def test_stage_counts_and_switches():
    """StageCounts accumulates and resets; the switches restore the previous state, also
    after an exception (fails if a switch leaked)."""
    c = StageCounts()
    assert c.as_dict() == {"float": 0, "adaptive": 0, "ball": 0, "exact": 0}
    orient2d((0.0, 0.0), (1.0, 0.0), (0.0, 1.0), stats=c)
    orient2d((0, 0), (Fraction(1, 3), Fraction(1, 3)), (1, 1), stats=c)
    assert c.float == 1 and c.total == 2
    c.reset()
    assert c.total == 0
    with pytest.raises(RuntimeError):
        with float_filter_disabled():
            raise RuntimeError
    with pytest.raises(RuntimeError):
        with ball_filter_disabled():
            raise RuntimeError
    orient2d((0.0, 0.0), (1.0, 0.0), (0.0, 1.0), stats=c)
    assert c.float == 1
    c.reset()
    with ball_filter_disabled():
        orient2d((0, 0), (Fraction(1, 3), Fraction(1, 3)), (1, 1), stats=c)
    assert c.as_dict() == {"float": 0, "adaptive": 0, "ball": 0, "exact": 1}


def test_large_ints_are_exact():
    """Integers beyond 2^53 are not rounded (they would be collinear after rounding)."""
    big = 2**60
    assert orient2d((0, 0), (big, big + 1), (big + 1, big + 2)) == Sign.NEGATIVE
    arr = np.array([[big + 1, big + 2]], dtype=np.int64)
    assert orient2d_many((0, 0), np.array([[big, big + 1]], dtype=np.int64), arr).tolist() == [-1]
    assert orient_oracle((0, 0), (big, big + 1), (big + 1, big + 2)) == -1
