"""exactgeo.numbers, exactgeo.signs, exactgeo.intervals.

Oracles: fractions.Fraction for exact values; for the interval inclusion property, exact
evaluation at sampled points of the operand intervals; for sin/cos enclosures, mpmath at
high precision at sampled angles (an enclosure that misses a sampled value is unsound)."""

from fractions import Fraction

import mpmath
import pytest
from flint import fmpq
from hypothesis import given
from hypothesis import strategies as st

from exactgeo import (
    UNDETERMINED,
    Interval,
    InvalidNumberError,
    Membership,
    Q,
    Sign,
    Truth,
    UndeterminedError,
    cos_interval,
    sin_interval,
)
from exactgeo.errors import DegenerateError

# -- Q -----------------------------------------------------------------------------------


@pytest.mark.parametrize(
    "text,value",
    [("0.1", Fraction(1, 10)), ("1/3", Fraction(1, 3)), ("-2.5e-3", Fraction(-1, 400)),
     ("7", Fraction(7)), (" -3/6 ", Fraction(-1, 2)), ("1e3", Fraction(1000)), (".5", Fraction(1, 2)),
     ("+2.", Fraction(2)), ("12.50E+1", Fraction(125))],
)
def test_strings_parse_exactly(text, value):
    assert Q(text) == fmpq(value.numerator, value.denominator)


@given(st.floats(allow_nan=False, allow_infinity=False))
def test_floats_are_their_binary_value(x):
    n, d = x.as_integer_ratio()
    assert Q(x) == fmpq(n, d)


@given(st.fractions())
def test_fractions_round_trip(f):
    q = Q(f)
    assert Fraction(int(q.p), int(q.q)) == f


@pytest.mark.parametrize("bad", [float("nan"), float("inf"), -float("inf"), True, False, None,
                                 "abc", "1/0", "1.2.3", "", "nan", "inf", [1], 1j, "1e99999"])
def test_bad_numbers_are_refused(bad):
    with pytest.raises(InvalidNumberError):
        Q(bad)


def test_float_and_decimal_differ():
    assert Q(0.1) != Q("0.1")


# -- signs -----------------------------------------------------------------------------


def test_undetermined_refuses_bool_and_int():
    with pytest.raises(UndeterminedError):
        bool(UNDETERMINED)
    with pytest.raises(UndeterminedError):
        int(UNDETERMINED)
    with pytest.raises(UndeterminedError):
        bool(Truth.UNDETERMINED)
    with pytest.raises(UndeterminedError):
        bool(Membership.INSIDE)  # compare explicitly


def test_truth_logic():
    T, F_, U = Truth.TRUE, Truth.FALSE, Truth.UNDETERMINED
    assert (T & U) is U and (F_ & U) is F_ and (T | U) is T and (F_ | U) is U
    assert ~U is U and ~T is F_ and bool(T) and not bool(F_)
    assert Sign.NEGATIVE * Sign.NEGATIVE == Sign.POSITIVE and -Sign.POSITIVE == Sign.NEGATIVE


# -- intervals ---------------------------------------------------------------------------

small = st.fractions(min_value=-100, max_value=100, max_denominator=1000)


@st.composite
def intervals(draw):
    a, b = draw(small), draw(small)
    return Interval(min(a, b), max(a, b))


def points_of(iv):
    lo, hi = Fraction(int(iv.lo.p), int(iv.lo.q)), Fraction(int(iv.hi.p), int(iv.hi.q))
    return [lo, hi, (lo + hi) / 2, lo + (hi - lo) / 3]


@given(intervals(), intervals())
def test_inclusion_property_and_tightness(x, y):
    """Every exact result at sampled points lies in the interval result; the endpoints of
    +, -, * are attained (tightness) at endpoint combinations."""
    for op in (lambda a, b: a + b, lambda a, b: a - b, lambda a, b: a * b):
        r = op(x, y)
        vals = [op(a, b) for a in points_of(x) for b in points_of(y)]
        for v in vals:
            assert r.contains(Q(v))
        ends = [op(a, b) for a in points_of(x)[:2] for b in points_of(y)[:2]]
        assert Q(min(ends)) == r.lo and Q(max(ends)) == r.hi
    if not y.contains(0):
        r = x / y
        for a in points_of(x):
            for b in points_of(y):
                assert r.contains(Q(a / b))
    else:
        with pytest.raises(DegenerateError):
            x / y


@given(intervals())
def test_square_and_abs(x):
    sq = x.square()
    for a in points_of(x):
        assert sq.contains(Q(a * a)) and abs(x).contains(Q(abs(a)))
    assert sq.lo >= 0


@given(intervals(), st.integers(min_value=4, max_value=90))
def test_rounded_encloses(x, bits):
    r = (x * Interval("1/3")).rounded(bits)
    assert r.contains(x * Interval("1/3"))


def test_sign_and_truths():
    assert Interval(1, 2).sign() == Sign.POSITIVE and Interval(-2, -1).sign() == Sign.NEGATIVE
    assert Interval(0).sign() == Sign.ZERO and Interval(0, 1).sign() is UNDETERMINED
    assert Interval(0, 1).is_nonnegative() is Truth.TRUE
    assert Interval(0, 1).is_positive() is Truth.UNDETERMINED
    assert Interval(-1, 0).is_positive() is Truth.FALSE
    with pytest.raises(DegenerateError):
        Interval(2, 1)


EDGE_INTERVALS = [(-2, -1), (-1, 0), (0, 0), (0, 1), (1, 2), (-1, 1), ("-1/2", "1/3"),
                  ("-1/2", "-1/4"), ("1/4", "1/2")]


@pytest.mark.parametrize("lo,hi", EDGE_INTERVALS)
def test_sign_predicates_are_sound_and_tight_at_the_endpoints(lo, hi):
    """Oracle: a monotone predicate (x > 0, x >= 0) holds on every point of [lo, hi] iff it
    holds at both ends. TRUE/FALSE must hold at every point (sound), and UNDETERMINED
    only when the two ends differ (tight: the interval arithmetic is exact here)."""
    iv = Interval(lo, hi)
    ends = (iv.lo, iv.hi)
    for method, pred in (("is_positive", lambda x: x > 0), ("is_nonnegative", lambda x: x >= 0)):
        got = getattr(iv, method)()
        want = [pred(x) for x in ends]
        expected = Truth.TRUE if all(want) else Truth.FALSE if not any(want) else Truth.UNDETERMINED
        assert got is expected, (method, lo, hi)
    signs = {(x > 0) - (x < 0) for x in ends} | ({0} if iv.lo < 0 < iv.hi else set())
    want_sign = {1: Sign.POSITIVE, -1: Sign.NEGATIVE, 0: Sign.ZERO}[signs.pop()] if len(signs) == 1 else UNDETERMINED
    assert iv.sign() == want_sign, (lo, hi)


@given(intervals(), intervals())
def test_overlaps_and_intersection_match_a_common_point(a, b):
    """Oracle: two closed intervals overlap iff max(lo) <= min(hi) (then that is a common
    point of both)."""
    common = max(a.lo, b.lo) <= min(a.hi, b.hi)
    assert a.overlaps(b) is common and b.overlaps(a) is common
    if common:
        x = max(a.lo, b.lo)
        assert a.contains(x) and b.contains(x)
        assert a.intersection(b) == Interval(max(a.lo, b.lo), min(a.hi, b.hi))
    else:
        with pytest.raises(DegenerateError):
            a.intersection(b)


# -- trigonometric enclosures --------------------------------------------------------------

mpmath.mp.prec = 200


def mp(q):
    return mpmath.mpf(int(q.p)) / int(q.q)


@given(st.fractions(min_value=-20, max_value=20, max_denominator=10**6),
       st.fractions(min_value=0, max_value=7, max_denominator=10**4))
def test_sin_cos_enclosures_contain_sampled_values(a, w):
    iv = Interval(a, a + w)
    s, c = sin_interval(iv), cos_interval(iv)
    for k in range(9):
        t = mp(iv.lo) + (mp(iv.hi) - mp(iv.lo)) * k / 8
        assert mp(s.lo) <= mpmath.sin(t) <= mp(s.hi)
        assert mp(c.lo) <= mpmath.cos(t) <= mp(c.hi)
    assert -1 <= s.lo and s.hi <= 1


def test_sin_enclosure_reaches_extrema():
    s = sin_interval(Interval(1, 2))  # contains pi/2
    assert s.hi == 1
    c = cos_interval(Interval(3, 4))  # contains pi
    assert c.lo == -1
    tight = sin_interval(Interval("1/3"))
    assert tight.width < Q("1e-25") and mp(tight.lo) <= mpmath.sin(mpmath.mpf(1) / 3) <= mp(tight.hi)
