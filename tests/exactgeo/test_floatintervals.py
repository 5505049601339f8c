"""Certified float interval arithmetic (exactgeo.floatintervals) against exact oracles.

The oracle is exact rational interval arithmetic (exactgeo.Interval, fmpq) and, for sin /
cos, arb balls at 200 bits. Every float enclosure must contain the exact result (its
float bounds, read as exact dyadic rationals, must bracket the exact bounds); a missing
outward rounding, a wrong product case, a NaN turned into a certain answer or a wrong
quadrant in the sine would make these fail.
"""

import math
import warnings
from fractions import Fraction

import numpy as np
import pytest
from flint import arb, ctx, fmpq
from hypothesis import example, given
from hypothesis import strategies as st

import exactgeo
from exactgeo import Interval, Q, Truth
from exactgeo.errors import DegenerateError, InvalidNumberError
from exactgeo.floatintervals import (
    SIGN_UNDETERMINED,
    TRUTH_FALSE,
    TRUTH_TRUE,
    TRUTH_UNDETERMINED,
    as_truth,
    fmpq_to_float_down,
    fmpq_to_float_up,
    l1_norm,
    sin_cos,
    truth_and,
    truth_not,
    truth_or,
)
from exactgeo.floatintervals import FloatIntervalArray as F


# --------------------------------------------------------------------------- strategies
@st.composite
def rationals(draw, max_exp=60):
    """Rationals over a wide range of magnitudes, many of them not floats."""
    num = draw(st.integers(-(10**12), 10**12))
    den = draw(st.integers(1, 10**6))
    e = draw(st.integers(-max_exp, max_exp))
    q = fmpq(num, den)
    return q * fmpq(2) ** e if e >= 0 else q / fmpq(2) ** (-e)


@st.composite
def intervals(draw, max_exp=60):
    kind = draw(st.sampled_from(["point", "wide", "thin", "around0", "floats", "floats"]))
    if kind == "floats":  # exact float bounds: every rounding of a result shows
        lim = 2.0 ** min(max_exp, 1000)
        xs = sorted(draw(st.floats(-lim, lim, allow_nan=False, allow_infinity=False))
                    for _ in range(2))
        return Interval(Q(xs[0]), Q(xs[1]))
    a = draw(rationals(max_exp))
    if kind == "point":
        return Interval(a, a)
    if kind == "around0":
        w = abs(draw(rationals(max_exp))) + fmpq(1, 10**9)
        return Interval(-w * fmpq(1, 3), w)
    b = draw(rationals(max_exp))
    if kind == "thin":  # near-cancellation material: width ~ 1e-12 relative
        b = a + a * fmpq(draw(st.integers(-1000, 1000)), 10**15)
    lo, hi = min(a, b), max(a, b)
    return Interval(lo, hi)


def f_of(iv: Interval) -> F:
    return F.from_interval(iv)


def encloses(f: F, iv: Interval) -> bool:
    """Do the float bounds (exact dyadics; ±inf allowed) bracket the exact interval?"""
    lo, hi = float(f.lo), float(f.hi)
    if math.isnan(lo) or math.isnan(hi):
        return True  # NaN is checked separately: it must make predicates undetermined
    ok_lo = lo == -math.inf or (lo != math.inf and Q(lo) <= iv.lo)
    ok_hi = hi == math.inf or (hi != -math.inf and iv.hi <= Q(hi))
    return ok_lo and ok_hi


def check_predicates(f: F, iv: Interval):
    """Certain float answers must agree with the exact interval's (which are sound)."""
    s = int(f.sign())
    if s != SIGN_UNDETERMINED:
        assert s == int(iv.sign()), (f, iv)
    for fl, ex in ((f.is_positive(), iv.is_positive()), (f.is_nonnegative(), iv.is_nonnegative())):
        t = as_truth(fl)
        if t is not Truth.UNDETERMINED:
            assert t is ex, (f, iv)
    if not (np.isfinite(f.lo) and np.isfinite(f.hi)):
        assert int(f.sign()) == SIGN_UNDETERMINED
        assert int(f.is_positive()) == TRUTH_UNDETERMINED


OPS = {
    "add": (lambda a, b: a + b, lambda a, b: a + b),
    "sub": (lambda a, b: a - b, lambda a, b: a - b),
    "mul": (lambda a, b: a * b, lambda a, b: a * b),
}


# --------------------------------------------------------------------------- conversions
@given(rationals(max_exp=1100))
@example(fmpq(1, 10))
@example(fmpq(1, 3))
@example(fmpq(2) ** 1100)
@example(-fmpq(2) ** 1100)
@example(fmpq(1, 2**1080))
def test_from_fmpq_is_the_tightest_outward_pair(q):
    """[down(q), up(q)] contains q and no float lies strictly between a bound and q."""
    lo, hi = fmpq_to_float_down(q), fmpq_to_float_up(q)
    assert lo == -math.inf or Q(lo) <= q
    assert hi == math.inf or q <= Q(hi)
    if math.isfinite(lo):
        nxt = math.nextafter(lo, math.inf)
        assert nxt == math.inf or Q(nxt) > q or Q(lo) == q
    if math.isfinite(hi):
        prv = math.nextafter(hi, -math.inf)
        assert prv == -math.inf or Q(prv) < q or Q(hi) == q
    f = F.from_fmpq(q)
    assert float(f.lo) == lo and float(f.hi) == hi


def test_conversions_of_exact_floats_and_strings():
    f = F.from_fmpq(["0.5", 3, Fraction(1, 4), 0.1, "1/10"])
    assert list(f.lo[:4]) == [0.5, 3.0, 0.25, 0.1] and list(f.hi[:4]) == [0.5, 3.0, 0.25, 0.1]
    # 1/10 is not a float: the enclosure has width one ulp and contains it
    assert f.lo[4] < f.hi[4] and Q(float(f.lo[4])) < Q("1/10") < Q(float(f.hi[4]))
    iv = F.from_fmpq("1/3").to_interval()
    assert iv.lo < Q("1/3") < iv.hi
    assert F.point(0.25).to_interval() == Interval("1/4")


def test_bad_input_is_refused():
    with pytest.raises(DegenerateError):
        F([1.0], [0.0])
    with pytest.raises(InvalidNumberError):
        F([math.nan])
    with pytest.raises(InvalidNumberError):
        F.from_fmpq([True])
    with pytest.raises(InvalidNumberError):
        F.point(1.0) + object()
    with pytest.raises(InvalidNumberError):
        F(np.array([math.inf]), np.array([math.inf])).to_interval()


# --------------------------------------------------------------------------- arithmetic
@given(intervals(), intervals(), st.sampled_from(sorted(OPS)))
@example(Interval("1/10"), Interval("1/10"), "sub")  # exact cancellation of a non-float
@example(Interval("1/3"), Interval("-1/3"), "add")
@example(Interval(-1, 2), Interval(-3, "1/7"), "mul")
def test_binary_ops_enclose_the_exact_result(a, b, op):
    """The float result's rational bounds bracket the exact interval result."""
    fop, eop = OPS[op]
    fr = fop(f_of(a), f_of(b))
    ex = eop(a, b)
    assert encloses(fr, ex), (op, a, b, fr, ex)
    check_predicates(fr, ex)


@pytest.mark.slow
@given(st.lists(st.tuples(intervals(), intervals()), min_size=1, max_size=5),
       st.sampled_from(sorted(OPS) + ["div", "square"]), st.sampled_from([1, 120]))
def test_array_ops_enclose_the_exact_results(pairs, op, reps):
    """The same on arrays: small ones (rounded with nextafter) and, tiled 120 times,
    large ones (rounded with the |x|·2^-52 + 2^-1074 offset)."""
    A = F.from_interval([a for a, _ in pairs] * reps)
    B = F.from_interval([b for _, b in pairs] * reps)
    if op == "div":
        fr = A / B
    elif op == "square":
        fr = A.square()
    else:
        fr = OPS[op][0](A, B)
    for k in range(len(pairs) * reps):
        a, b = pairs[k % len(pairs)]
        if op == "div":
            if b.lo <= 0 <= b.hi:
                assert fr.lo[k] == -math.inf and fr.hi[k] == math.inf
                continue
            ex = a / b
        elif op == "square":
            ex = a.square()
        else:
            ex = OPS[op][1](a, b)
        assert encloses(fr[k], ex), (op, a, b)
        check_predicates(fr[k], ex)


@given(intervals(max_exp=600), intervals(max_exp=600), st.sampled_from(["mul", "add", "sub"]))
def test_huge_and_tiny_magnitudes_never_give_wrong_answers(a, b, op):
    """Products of 2^±600 overflow to inf or underflow to subnormals: still enclosures,
    and an overflowed entry is UNDETERMINED."""
    fop, eop = OPS[op]
    fr = fop(f_of(a), f_of(b))
    ex = eop(a, b)
    assert encloses(fr, ex)
    check_predicates(fr, ex)


@given(intervals(), intervals())
def test_division_encloses_or_gives_everything(a, b):
    fr = f_of(a) / f_of(b)
    if b.lo <= 0 <= b.hi:
        assert float(fr.lo) == -math.inf and float(fr.hi) == math.inf
        assert int(fr.sign()) == SIGN_UNDETERMINED
        return
    ex = a / b
    assert encloses(fr, ex)
    check_predicates(fr, ex)


@given(intervals())
def test_square_abs_neg_reciprocal(a):
    fa = f_of(a)
    assert encloses(fa.square(), a.square())
    assert float(fa.square().lo) >= 0  # tight: a square is never below 0
    if a.lo <= 0 <= a.hi:
        assert float(fa.square().lo) == 0.0
    assert encloses(abs(fa), abs(a))
    assert encloses(-fa, -a)
    if not (a.lo <= 0 <= a.hi):
        assert encloses(fa.reciprocal(), a.reciprocal())


@given(intervals(), intervals(), intervals())
def test_compound_expression_with_cancellation(a, b, c):
    """(a − b)·c + a·b − b·a: repeated rounding along an expression stays sound."""
    fr = (f_of(a) - f_of(b)) * f_of(c) + f_of(a) * f_of(b) - f_of(b) * f_of(a)
    ex = (a - b) * c + a * b - b * a
    assert encloses(fr, ex)
    check_predicates(fr, ex)


def test_mixed_operands_and_broadcasting():
    x = F.from_fmpq([["1/3", "2/3"], ["-1/7", 5]])
    y = F.from_fmpq(["1/10", "-1/10"])  # broadcasts along rows
    for fr, ex in (
        (x * y + Fraction(1, 5), lambda i, j: Q(["1/3", "2/3", "-1/7", 5][2 * i + j]) *
         Q(["1/10", "-1/10"][j]) + Q("1/5")),
        (2 - x / 3, lambda i, j: 2 - Q(["1/3", "2/3", "-1/7", 5][2 * i + j]) / 3),
        (x * Interval("1/3", "1/2"), None),
    ):
        assert fr.shape == (2, 2)
        if ex is None:
            continue
        for i in range(2):
            for j in range(2):
                assert fr[i, j].to_interval().contains(ex(i, j))


def test_nan_and_infinity_are_undetermined():
    """inf − inf and 0·inf give NaN; every predicate answers UNDETERMINED there."""
    big = F.point(np.array([1e308, 1e308]))
    over = big * big  # +inf upper bound, finite lower bound >= max float
    assert float(over.hi[0]) == math.inf
    assert (over.sign() == SIGN_UNDETERMINED).all()
    nan = over - over
    assert np.isnan(nan.lo).any() or np.isnan(nan.hi).any() or not nan.finite.any()
    assert (nan.sign() == SIGN_UNDETERMINED).all()
    assert (nan.is_positive() == TRUTH_UNDETERMINED).all()
    assert (nan.is_nonnegative() == TRUTH_UNDETERMINED).all()
    z = F.point(np.array([0.0])) * over[:1]
    assert (z.is_zero() == TRUTH_UNDETERMINED).all()


def test_predicates_on_exact_zero_and_signs():
    x = F(np.array([0.0, 0.0, 1.0, -2.0, -1.0]), np.array([0.0, 1.0, 2.0, -1.0, 1.0]))
    assert list(x.sign()) == [0, SIGN_UNDETERMINED, 1, -1, SIGN_UNDETERMINED]
    assert list(x.is_positive()) == [TRUTH_FALSE, TRUTH_UNDETERMINED, TRUTH_TRUE, TRUTH_FALSE,
                                     TRUTH_UNDETERMINED]
    assert list(x.is_nonnegative()) == [TRUTH_TRUE, TRUTH_TRUE, TRUTH_TRUE, TRUTH_FALSE,
                                        TRUTH_UNDETERMINED]
    assert list(x.is_zero()) == [TRUTH_TRUE, TRUTH_UNDETERMINED, TRUTH_FALSE, TRUTH_FALSE,
                                 TRUTH_UNDETERMINED]
    n = l1_norm(x, -x)  # |x| + |x|: [0,0], [0,2], [2,4], [2,4], [0,2], rounded outward
    for k, (lo, hi) in enumerate([(0, 0), (0, 2), (2, 4), (2, 4), (0, 2)]):
        assert encloses(n[k], Interval(lo, hi))
        assert float(n.hi[k]) - float(n.lo[k]) < (hi - lo) + 1e-14


def test_kleene_logic_matches_exactgeo_truth():
    vals = [TRUTH_TRUE, TRUTH_FALSE, TRUTH_UNDETERMINED]
    for a in vals:
        assert as_truth(truth_not(np.array([a]))[0]) is ~as_truth(a)
        for b in vals:
            A, B = np.array([a], np.int8), np.array([b], np.int8)
            assert as_truth(truth_and(A, B)[0]) is (as_truth(a) & as_truth(b))
            assert as_truth(truth_or(A, B)[0]) is (as_truth(a) | as_truth(b))


# --------------------------------------------------------------------------- sin / cos
def _arb_q(b):
    """Exact rational bounds of an arb ball."""
    out = []
    for e in (b.lower(), b.upper()):
        m, x = e.man_exp()
        m, x = int(m), int(x)
        out.append(fmpq(m * 2**x) if x >= 0 else fmpq(m, 2 ** (-x)))
    return out


def _contains_ball(f: F, k: int, ball) -> bool:
    lo, hi = _arb_q(ball)
    return Q(float(f.lo.reshape(-1)[k])) <= lo and hi <= Q(float(f.hi.reshape(-1)[k]))


@st.composite
def angle_intervals(draw):
    a = fmpq(draw(st.integers(-(10**9), 10**9)), draw(st.integers(1, 10**6)))
    w = draw(st.sampled_from([0, 1, 3, 10**3, 10**5, 10**6, 7 * 10**6]))
    return Interval(a, a + fmpq(w, 10**6))


@given(st.lists(angle_intervals(), min_size=1, max_size=6), st.sampled_from(["taylor", "arb"]))
@example([Interval(0)], "taylor")
@example([Interval("-1/1000", "1/1000")], "taylor")
@example([Interval("1.5707963267948966")], "taylor")  # just below pi/2
@example([Interval(3, 4)], "taylor")  # contains pi: cos reaches -1
@example([Interval(-7, -6)], "taylor")
def test_sin_cos_contain_arb_values(ivs, method):
    """At both ends, the midpoint and quarter points of every angle interval, sin and
    cos evaluated by arb at 200 bits lie in the enclosure; over an interval containing a
    maximum the upper bound is 1."""
    s, c = sin_cos(ivs, method=method)
    with ctx.workprec(200):
        for k, iv in enumerate(ivs):
            for t in (iv.lo, iv.hi, iv.mid, (3 * iv.lo + iv.hi) / 4, (iv.lo + 3 * iv.hi) / 4):
                assert _contains_ball(s, k, arb(t).sin()), (iv, t, "sin")
                assert _contains_ball(c, k, arb(t).cos()), (iv, t, "cos")
            assert -1 <= float(s.lo[k]) <= float(s.hi[k]) <= 1


def test_sin_cos_reach_the_extrema_inside():
    s, c = sin_cos([Interval(1, 2), Interval(3, 4), Interval(-2, -1), Interval(-1, 1)])
    assert float(s.hi[0]) == 1.0 and float(c.lo[1]) == -1.0
    assert float(s.lo[2]) == -1.0 and float(c.hi[3]) == 1.0
    # and are tight elsewhere (within a few ulps of the true range)
    assert abs(float(s.lo[0]) - math.sin(1)) < 1e-14
    assert abs(float(c.hi[1]) - math.cos(4)) < 1e-14


def test_sin_cos_of_zero_is_exact_and_huge_angles_are_loose():
    s, c = sin_cos(F.point(np.array([0.0, 2.0**40])))
    assert float(s.lo[0]) == float(s.hi[0]) == 0.0 and float(c.lo[0]) == float(c.hi[0]) == 1.0
    assert float(s.lo[1]) == -1.0 and float(s.hi[1]) == 1.0  # beyond 2^20: [-1, 1]


@given(st.integers(-2000, 2000))
def test_taylor_is_as_tight_as_a_few_ulps(n):
    """Usefulness: at a point angle of magnitude < 300 the enclosure is narrower than
    1e-13 (tens of ulps: interval Horner and the enclosure of pi/2)."""
    x = n / 7.0
    s, c = sin_cos(F.point(np.array([x])))
    assert float(s.hi[0] - s.lo[0]) < 1e-13 and float(c.hi[0] - c.lo[0]) < 1e-13


@pytest.fixture(autouse=True)
def _quiet_overflow():
    """numpy warns on 0·inf and inf − inf; those entries are checked to be undetermined."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)
        yield


# --------------------------------------------------------------------------- closed zero ends
def test_predicates_on_intervals_closed_at_zero():
    """[-1, 0] holds 0 and negatives, [0, 0] only 0: sign undetermined / zero,
    is_nonnegative undetermined / TRUE, is_positive FALSE for both (exact bounds, so the
    answers must be the exact interval's)."""
    x = F(np.array([-1.0, 0.0, -0.5]), np.array([0.0, 0.0, 0.0]))
    ivs = [Interval(-1, 0), Interval(0, 0), Interval("-1/2", 0)]
    for k, iv in enumerate(ivs):
        assert int(x.sign()[k]) == (SIGN_UNDETERMINED if iv.sign() is UNDETERMINED_SIGN else int(iv.sign()))
        assert as_truth(x.is_nonnegative()[k]) is iv.is_nonnegative()
        assert as_truth(x.is_positive()[k]) is iv.is_positive()


UNDETERMINED_SIGN = Interval(-1, 1).sign()


@pytest.mark.parametrize("f", [-2.0, -0.1, -1e-300, 3.0, 0.1, -1.0, 1.0])
@pytest.mark.parametrize("shape", ["scalar", "small", "large"])
def test_scaling_by_a_float_encloses_the_exact_product(f, shape):
    """x * f and x / f for a Python float f (the _scale / exact-float division shortcut),
    negative and positive, on 0-d, small and large arrays: the exact product of each
    interval with f lies in the result."""
    ivs = [Interval(-3, "1/7"), Interval("1/3", "5/2"), Interval("-7/3", "-1/9"), Interval(0)]
    n = {"scalar": 1, "small": 4, "large": 4 * 120}[shape]
    use = (ivs * 120)[:n]
    X = F.from_interval(use[0]) if shape == "scalar" else F.from_interval(use)
    for res, scale in ((X * f, Q(f)), (f * X, Q(f)), (X / f, 1 / Q(f))):
        for k, iv in enumerate(use):
            r = res if shape == "scalar" else res[k]
            assert encloses(r, iv * Interval(scale)), (f, shape, k)


@pytest.mark.parametrize("op", ["mul", "add", "sub", "square"])
def test_subnormal_results_on_zero_dimensional_intervals(op):
    """0-d intervals take the scalar rounding path (|x|·2^-52 + 2^-1074): results in the
    subnormal range, where |x|·2^-52 underflows to 0, must still be rounded outward."""
    tiny = [Interval(Q(3 * 2.0**-1074)), Interval(Q(2.0**-1074), Q(5 * 2.0**-1074)),
            Interval(Q(-7 * 2.0**-1074), Q(2.0**-1073))]
    others = [Interval(Q(0.5)), Interval(Q(0.75)), Interval(Q(-0.625), Q(0.375)), Interval(Q(2.0**-1070))]
    for a in tiny:
        for b in others:
            A, B = F.from_interval(a), F.from_interval(b)
            assert A.shape == ()
            if op == "mul":
                fr, ex = A * B, a * b
            elif op == "add":
                fr, ex = A + B * 2.0**-1060, a + b * Q(2.0**-1060)
            elif op == "sub":
                fr, ex = A - B * 2.0**-1060, a - b * Q(2.0**-1060)
            else:
                fr, ex = (A * B).square(), (a * b).square()
            assert encloses(fr, ex), (op, a, b)


def test_truth_codes_cross_reference_the_scalar_truth():
    """The array codes are the scalar Truth's codes, both ways, and exported from exactgeo."""
    pairs = [(Truth.TRUE, TRUTH_TRUE), (Truth.UNDETERMINED, TRUTH_UNDETERMINED),
             (Truth.FALSE, TRUTH_FALSE)]
    for scalar, code in pairs:
        assert code.dtype == np.int8
        assert scalar.code == int(code)
        assert as_truth(code) is scalar
    assert int(TRUTH_UNDETERMINED) == 0
    for name in ("TRUTH_TRUE", "TRUTH_UNDETERMINED", "TRUTH_FALSE", "SIGN_UNDETERMINED"):
        assert name in exactgeo.__all__ and getattr(exactgeo, name) is not None
