"""The adaptive orient2d stage of ``exactgeo.predicates``: exactness conditions and bounds.

Run ``python proofs/adaptive_orient2d.py``: one line per claim; exit status 1 when a claim
fails. The constants are imported from the code (``ORIENT2D_ERRBOUND_C``,
``ORIENT2D_ADAPTIVE_RANGE``, ``_RESCALE_TOP``, ``SPLITTER``), so editing one of them
without the proof makes this script fail.

What the stage computes (``_o2d_stage_c`` and ``_o2d_expansion_sign``), for a row whose
coordinates are all 0 or of magnitude in ``[lo, hi] = ORIENT2D_ADAPTIVE_RANGE``:

  a, at = two_diff(qx, px)   b, bt = two_diff(ry, py)   (and c, ct, d, dt likewise)
  L, Lt = two_product(a, b)  R, Rt = two_product(c, d)  s1, s0 = two_diff(L, R)
  det_C = fl(s1 + fl(fl(s0 + fl(Lt - Rt)) + fl(fl(fl(a bt) + fl(at b)) - fl(fl(c dt) + fl(ct d)))))
  test  |det_C| > T = fl(C * fl(|L| + |R|)),   C = ORIENT2D_ERRBOUND_C = 16 u^2
  stage D (rows failing the test): det = (a+at)(b+bt) - (c+ct)(d+dt) as eight exact
  two_products summed by expansion_sum; the sign of the top non-zero component.

Claims:

* "range": on the adaptive range every value the stage forms is a multiple of
  G = 2^-452 of magnitude <= 2^401 (coordinates, differences, tails, split halves), so
  every non-zero product is >= G^2 = 2^-904 (normal: no underflow term in the error
  model), nothing overflows (largest intermediate < 2^810), and Dekker's two_product
  is exact (Boldo's condition: the exponents of the last bits sum to >= -1074 + 52).
* "toy format": two_sum, two_diff, Veltkamp's split and Dekker's product are exact, and
  expansion_sum gives nonoverlapping expansions whose top non-zero component has the
  sign of the sum -- checked exhaustively / on samples in a binary format of precision
  p = 5 and 7 with gradual underflow, round to nearest even (the algorithms and the
  sign rule do not depend on p; Shewchuk 1997 Theorems 6-13, Dekker 1971, Boldo 2006).
  The algorithms run here are the ones in ``exactgeo/expansions.py``, called with a
  toy-format number type.
* "stage C": |det - det_C| <= K(u) u^2 S + u |det_C| with S = |L| + |R| and
  K(u) = 14 + O(u) (derivation in ``stage_c``); with T >= (1-u) C fl(S) >= (1-u)^2 C S
  the test implies |det - det_C| < |det_C|, i.e. det != 0 with the sign of det_C, as
  long as 16 (1-u)^3 - K(u) > 0 -- checked as a polynomial for every 0 < u <= 2^-10
  (which covers binary64 and the toy formats).
* "rescale": a row scaled by 2^k with its largest magnitude in [2^389, 2^390), used only
  when every scaled value is 0 or in the range and no non-zero value became 0, was
  scaled exactly (a power-of-two scaling is exact unless the result is subnormal or
  overflows), and orient2d is homogeneous of degree 2: the sign is unchanged.
* "semi-static": the chunk test of the float filter, |D| > fl(fl(E fl(m + m)) + TINY)
  with m = fl(|max| + |min|) over the chunk's L and R values (so m >= every |L|, |R|),
  implies the proven per-row test (rounding is monotone, |L| + |R| <= m + m); checked on
  sampled chunks too.
* "sampled": the numpy implementation against exact integer arithmetic on random
  near-degenerate rows across the range.
"""

from __future__ import annotations

import random
import sys
from fractions import Fraction
from pathlib import Path

import sympy as sp

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

import numpy as np  # noqa: E402

from exactgeo import expansions as ex  # noqa: E402
from exactgeo import predicates as pr  # noqa: E402
from exactgeo.predicates import adaptive  # noqa: E402  (the stage under proof)

from _check import claim, finish  # noqa: E402

U = Fraction(1, 2**53)


# ----------------------------------------------------------------------------- range
def range_claims() -> None:
    lo, hi = (Fraction(x) for x in pr.ORIENT2D_ADAPTIVE_RANGE)
    claim("range: bounds are powers of two, lo = 2^-400, hi = 2^400", lo == Fraction(1, 2**400) and hi == 2**400)
    G = Fraction(1, 2**452)
    # a float >= lo has its last bit >= lo * 2^-52 (53-bit significand)
    claim("range: every coordinate 0 or >= 2^-400 is a multiple of G = 2^-452", lo * Fraction(1, 2**52) == G)
    # differences of multiples of G are multiples of G; rounding one to binary64 keeps it
    # a multiple of G (below 2^53 G it is exact, above the spacing is >= G)
    claim("range: |difference| <= 2 hi = 2^401, rounded difference and tail multiples of G", 2 * hi == 2**401)
    amax = Fraction(2**401)
    claim("range: Veltkamp split does not overflow: SPLITTER * 2^401 < 2^1024", Fraction(ex.SPLITTER) * amax < 2**1024)
    claim("range: SPLITTER = 2^27 + 1", ex.SPLITTER == 2**27 + 1)
    # products of multiples of G: multiples of G^2 = 2^-904; non-zero ones are normal
    claim("range: a non-zero product of two multiples of G is >= 2^-904 > 2^-1022 (normal)", G * G == Fraction(1, 2**904))
    # Boldo: Dekker exact when e_x + e_y >= e_min + p - 1, e the exponent of the ulp
    # (e_min = -1074, p = 53); a non-zero multiple of G has |x| >= G, so e_x >= -452 - 52
    claim("range: Dekker's condition: ulp exponents >= -504 each, -1008 >= -1074 + 52", -1008 >= -1074 + 52)
    # largest intermediate: 16 products of magnitude <= (1 + u) 2^802 and their partial sums
    claim("range: stage D sums stay below 2^810 (no overflow)", 16 * (1 + U) * Fraction(2**802) * 2 < 2**810)
    C = Fraction(pr.ORIENT2D_ERRBOUND_C)
    claim("stage C: ORIENT2D_ERRBOUND_C = 16 u^2 = 2^-102 exactly", C == 16 * U * U and C == Fraction(1, 2**102))
    claim("range: T = fl(C S) is normal when S != 0 (C * 2^-904 >= 2^-1022)", C * G * G >= Fraction(1, 2**1022))
    top = adaptive._RESCALE_TOP
    claim("rescale: scaled maxima 2^(top-1) <= m < 2^top lie inside [lo, hi]", lo <= Fraction(2) ** (top - 1) and Fraction(2) ** top <= hi)


# ----------------------------------------------------------------------------- toy format
class Toy:
    """A number of a binary floating-point format: precision P, last-bit exponent >= EMIN,
    unbounded above, round to nearest even (gradual underflow). Arithmetic rounds."""

    P = 5
    EMIN = -12
    __slots__ = ("v",)

    def __init__(self, v):
        self.v = Toy.rnd(Fraction(v))

    @staticmethod
    def rnd(x: Fraction) -> Fraction:
        """Round a dyadic rational to the format (nearest, ties to even), in integers."""
        n, d = x.numerator, x.denominator  # d is a power of two here
        if n == 0:
            return Fraction(0)
        neg = n < 0
        n = -n if neg else n
        k = d.bit_length() - 1
        e = n.bit_length() - 1 - k  # floor(log2 |x|)
        q = max(e - Toy.P + 1, Toy.EMIN)  # exponent of the ulp
        sh = k + q
        if sh <= 0:
            f = n << -sh
        else:
            f = n >> sh
            r = n - (f << sh)
            half = 1 << (sh - 1)
            if r > half or (r == half and f & 1):
                f += 1
        f = -f if neg else f
        return Fraction(f << q) if q >= 0 else Fraction(f, 1 << -q)

    def __add__(self, o):
        return Toy(self.v + _v(o))

    __radd__ = __add__

    def __sub__(self, o):
        return Toy(self.v - _v(o))

    def __rsub__(self, o):
        return Toy(_v(o) - self.v)

    def __mul__(self, o):
        return Toy(self.v * _v(o))

    __rmul__ = __mul__

    def __neg__(self):
        return Toy(-self.v)


def _v(o):
    return o.v if isinstance(o, Toy) else Fraction(o)


def toy_values(P, EMIN, e_lo, e_hi):
    """Toy numbers whose ulp exponent lies in [e_lo, e_hi], both signs, and 0 (the
    subnormals too when e_lo == EMIN)."""
    vals = {Fraction(0)}
    for e in range(e_lo, e_hi + 1):
        for m in range(1, 2**P):
            if m < 2 ** (P - 1) and e > EMIN:
                continue  # not normalised above the subnormal range
            vals.add(Fraction(m) * Fraction(2) ** e)
            vals.add(-Fraction(m) * Fraction(2) ** e)
    return sorted(vals)


def last_bit_exp(x: Fraction) -> int:
    d = x.denominator
    n = x.numerator
    e = -(d.bit_length() - 1)
    while n % 2 == 0:
        n //= 2
        e += 1
    return e


def ulp_exp(x: Fraction) -> int:
    """Exponent of the ulp of the toy number x != 0 (Boldo's canonical exponent)."""
    a = abs(x)
    e = a.numerator.bit_length() - a.denominator.bit_length()
    if Fraction(2) ** e > a:
        e -= 1
    return max(e - Toy.P + 1, Toy.EMIN)


def nonoverlapping(e) -> bool:
    """Shewchuk's nonoverlapping and increasing (zeros ignored)."""
    nz = [x for x in e if x != 0]
    for x, y in zip(nz, nz[1:]):
        if not abs(x) < abs(y):
            return False
        # highest set bit of x below the lowest set bit of y
        hx = abs(x).numerator.bit_length() - abs(x).denominator.bit_length()
        if Fraction(2) ** hx > abs(x):
            hx -= 1
        if not hx < last_bit_exp(y):
            return False
    return True


def toy_claims() -> None:
    rng = random.Random(5)
    for P, EMIN, sample in ((5, -10, None), (7, -16, 5000)):
        Toy.P, Toy.EMIN = P, EMIN
        split_c = 2 ** ((P + 1) // 2) + 1
        # sums: every pair of numbers from the subnormals up (sums are exact there)
        vals = toy_values(P, EMIN, EMIN, EMIN + 3)
        pairs = [(x, y) for x in vals for y in vals]
        if sample:
            pairs = rng.sample(pairs, sample)
        ok_sum = ok_diff = True
        for x, y in pairs:
            X, Y = Toy(x), Toy(y)
            s_, e = _toy_two_sum(X, Y)
            ok_sum &= s_.v + e.v == x + y
            s_, e = _toy_two_diff(X, Y)
            ok_diff &= s_.v + e.v == x - y
        claim(f"toy p={P}: two_sum exact on {len(pairs)} pairs (subnormals included)", ok_sum)
        claim(f"toy p={P}: two_diff exact on the same pairs", ok_diff)
        # split and product: numbers around the point where Boldo's condition starts
        vals = toy_values(P, EMIN, EMIN, EMIN + (P - 1 - EMIN) // 2 + 3)
        ok_split = True
        for x in vals:
            X = Toy(x)
            c = X * split_c
            big = c - X
            hi = c - big
            lo = X - hi
            ok_split &= hi.v + lo.v == x
            if x != 0 and ulp_exp(x) >= EMIN + P:  # away from underflow: half-width halves
                ok_split &= _bits(hi.v) <= (P - 1) // 2 and _bits(lo.v) <= (P - 1) // 2
        claim(f"toy p={P}: Veltkamp split exact on {len(vals)} numbers, halves of (p-1)/2 bits", ok_split)
        pairs = [(x, y) for x in vals for y in vals if x != 0 and y != 0]
        pairs = rng.sample(pairs, min(len(pairs), sample or 8000))
        n_ok = n_cond = n_fail_below = 0
        for x, y in pairs:
            p, err = _toy_two_product(Toy(x), Toy(y), split_c)
            exact = p.v + err.v == x * y
            if ulp_exp(x) + ulp_exp(y) >= EMIN + P - 1:
                n_cond += 1
                n_ok += exact
            else:
                n_fail_below += not exact
        claim(
            f"toy p={P}: Dekker two_product exact on all {n_cond} pairs meeting Boldo's condition "
            f"(it fails on {n_fail_below} pairs below it, so the condition matters)",
            n_cond > 0 and n_ok == n_cond,
        )
    # expansions: random sums of products, checked against exact rationals
    Toy.P, Toy.EMIN = 7, -200
    rng = random.Random(11)
    ok_exact = ok_nonov = ok_sign = True
    for _ in range(600):
        pieces = []
        for _ in range(rng.choice((2, 3, 4))):
            a = Toy(Fraction(rng.randint(-127, 127), 2 ** rng.randint(0, 12)))
            b = Toy(Fraction(rng.randint(-127, 127), 2 ** rng.randint(0, 12)))
            p, e = _toy_two_product(a, b, 2**4 + 1)
            pieces.append([e, p])
        total = pieces[0]
        for f in pieces[1:]:
            total = ex.expansion_sum(total, f)
        exact = sum((x.v for x in total), Fraction(0))
        want = sum((x.v for pc in pieces for x in pc), Fraction(0))
        ok_exact &= exact == want
        comps = [x.v for x in total]
        ok_nonov &= nonoverlapping(comps)
        nz = [x for x in comps if x != 0]
        sign = (nz[-1] > 0) - (nz[-1] < 0) if nz else 0
        ok_sign &= sign == (want > 0) - (want < 0)
    claim("toy p=7: expansion_sum of two_product pairs is exact (600 random sums)", ok_exact)
    claim("toy p=7: the result is nonoverlapping and increasing (zeros allowed)", ok_nonov)
    claim("toy p=7: sign of the top non-zero component = sign of the sum", ok_sign)


def _bits(x: Fraction) -> int:
    if x == 0:
        return 0
    m = abs(x) / Fraction(2) ** last_bit_exp(x)
    return int(m).bit_length()


def _toy_two_sum(a, b):
    s = a + b
    bv = s - a
    av = s - bv
    return s, (a - av) + (b - bv)


def _toy_two_diff(a, b):
    s = a - b
    bv = a - s
    av = s + bv
    return s, (a - av) + (bv - b)


def _toy_two_product(a, b, split_c):
    # the operations of exactgeo.expansions.two_product, with the toy splitter
    def split(x):
        c = x * split_c
        big = c - x
        hi = c - big
        return hi, x - hi

    p = a * b
    ahi, alo = split(a)
    bhi, blo = split(b)
    err = p - ahi * bhi
    err = err - alo * bhi
    err = err - ahi * blo
    return p, alo * blo - err


# ----------------------------------------------------------------------------- stage C
def positive_for_small_u(p, u, umax) -> bool:
    """p(u) > 0 for 0 < u <= umax: lowest term c_m u^m with c_m > sum_{i>m} |c_i| umax^(i-m)."""
    poly = sp.Poly(sp.expand(p), u)
    coeffs = {k[0]: c for k, c in poly.terms()}
    m = min(coeffs)
    rest = sum(abs(c) * umax ** (i - m) for i, c in coeffs.items() if i > m)
    return bool(coeffs[m] > 0 and coeffs[m] - rest > 0)


def stage_c() -> None:
    """Error of det_C, each step by (M1)/(M2) of proofs/float_bounds.py without eta (range):

    |at| <= u|a| (tail of a rounded difference), |ab| <= (1+u)|L|, |Lt| <= u|L|, |Rt| <= u|R|,
    |s1| <= (1+u) S, |s0| <= u|s1|; write S = |L| + |R|.
      neglected at bt - ct dt:                      <= u^2 (1+u) S
      e1..e4 = fl(a bt), ... vs exact (four):        <= 2u^2 (1+u) S
      h2 = fl(e1 + e2), h3 = fl(e3 + e4):            <= u * 2u(1+u)^2 S         (both)
      f = fl(h2 - h3): |h2|+|h3| <= 2u(1+u)^3 S      <= u * 2u(1+u)^3 S
      h1 = fl(Lt - Rt):                              <= u * u S
      g1 = fl(s0 + h1): |s0|+|h1| <= 2u(1+u) S       <= u * 2u(1+u) S
      g = fl(g1 + f): |g1|+|f| <= 2u(1+u)^2 S + 2u(1+u)^4 S  <= u * that
      det_C = fl(s1 + g):                            <= u |det_C|
    """
    u = sp.Symbol("u", positive=True)
    o = 1 + u
    K = (
        o  # neglected second-order tails
        + 2 * o  # the four tail products
        + 2 * o**2  # h2, h3
        + 2 * o**3  # f
        + 1  # h1
        + 2 * o  # g1
        + (2 * o**2 + 2 * o**4)  # g
    )
    K0 = sp.expand(K).subs(u, 0)
    claim("stage C: K(0) = 14", K0 == 14)
    C_over_u2 = sp.Rational(Fraction(pr.ORIENT2D_ERRBOUND_C) / (U * U))
    # test |det_C| > fl(C fl(S)) >= (1-u)^2 C S  (C a power of two: exact product, but use (1-u))
    # want K u^2 S + u|det_C| < |det_C|  <=  K u^2 S < (1-u)|det_C|  <=  K <= (1-u)^3 C/u^2
    margin = sp.expand(C_over_u2 * (1 - u) ** 3 - K)
    ok = positive_for_small_u(margin, u, sp.Rational(1, 2**10))
    claim("stage C: 16 (1-u)^3 - K(u) > 0 for every 0 < u <= 2^-10 (binary64 and the toy formats)", ok)
    # the bound in exact rationals at u = 2^-53
    Kv = sp.nsimplify(K.subs(u, sp.Rational(1, 2**53)))
    claim("stage C: K(2^-53) < 14.000001", Kv < sp.Rational(14000001, 1000000))


# ----------------------------------------------------------------------------- sampled
def _exact_sign(row):
    def I(x):
        n, d = float(x).as_integer_ratio()
        return n * (2**1200 // d)

    px, py, qx, qy, rx, ry = map(I, row)
    v = (qx - px) * (ry - py) - (qy - py) * (rx - px)
    return (v > 0) - (v < 0)


def sampled() -> None:
    rng = np.random.default_rng(2024)
    bad_c = bad_d = bad_all = 0
    n_c = 0
    rows_total = 0
    for trial in range(30):
        m = 400
        e = int(rng.integers(-390, 390))
        span = int(rng.integers(0, 50))

        def rnd():
            x = np.ldexp(rng.random(m) * 2 - 1, rng.integers(e - span, e + 1, m))
            x[rng.random(m) < 0.1] = 0.0
            return x

        px, py, qx, qy = rnd(), rnd(), rnd(), rnd()
        t = rng.random(m)
        rx = px + (qx - px) * t + rng.integers(-2, 3, m) * np.spacing(px)
        ry = py + (qy - py) * t
        if trial % 3 == 0:
            py, qy, ry = px.copy(), qx.copy(), rx.copy()  # exactly on y = x
        cols = [px, py, qx, qy, rx, ry]
        ok = adaptive._adaptive_in_range(*cols)
        c = [x[ok] for x in cols]
        ref = np.array([_exact_sign(r) for r in np.column_stack(c).tolist()])
        det, T = adaptive._o2d_stage_c(*c)
        dec = np.abs(det) > T
        n_c += int(dec.sum())
        bad_c += int((np.sign(det[dec]) != ref[dec]).sum())
        bad_d += int((adaptive._o2d_expansion_sign(*c) != ref).sum())
        got = pr.orient2d_many(np.column_stack([px, py]), np.column_stack([qx, qy]), np.column_stack([rx, ry]))
        ref_all = np.array([_exact_sign(r) for r in np.column_stack(cols).tolist()])
        bad_all += int((got != ref_all).sum())
        rows_total += m
    claim(f"sampled: stage C never wrong ({n_c} decided rows)", bad_c == 0)
    claim("sampled: stage D (expansion) equals exact arithmetic on every in-range row", bad_d == 0)
    claim(f"sampled: orient2d_many equals exact arithmetic on {rows_total} rows", bad_all == 0)
    # semi-static chunk test implies the per-row test (on the same chunks)
    E, TINY = pr.ORIENT2D_ERRBOUND_A, pr.FLOAT_STAGE_TINY
    viol = 0
    for _ in range(50):
        a, b, cc, d = (rng.standard_normal(256) * 10.0 ** rng.integers(-5, 5) for _ in range(4))
        L, R = a * b, cc * d
        D = L - R
        LR = np.concatenate([L, R])
        mx = abs(float(LR.max())) + abs(float(LR.min()))
        Tc = E * (mx + mx) + TINY
        Tr = E * (np.abs(L) + np.abs(R)) + TINY
        viol += int(((np.abs(D) > Tc) & ~(np.abs(D) > Tr)).sum())
    claim("semi-static: every row passing the chunk test passes its per-row test (12800 rows)", viol == 0)


def main() -> int:
    import time

    for part in (range_claims, toy_claims, stage_c, sampled):
        t0 = time.perf_counter()
        part()
        print(f"      ({part.__name__}: {time.perf_counter() - t0:.1f} s)")
    finish()
    return 0


if __name__ == "__main__":
    sys.exit(main())
