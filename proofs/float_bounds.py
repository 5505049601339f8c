"""Forward error bounds of the float stages in ``exactgeo.predicates``.

Run ``python proofs/float_bounds.py``: one line per claim; exit status 1 when a claim fails.

Claims proved here (each used by a named constant in ``exactgeo/predicates/constants.py``):

* ``ORIENT2D_ERRBOUND_A = (3 + 16u)u`` (Shewchuk's stage-A constant) is a valid
  certificate for the float evaluation of ``(qx-px)(ry-py) - (qy-py)(rx-px)`` with the
  test ``|D| > fl(fl(E*S) + TINY)``, ``S = fl(|L| + |R|)``, for *every* finite binary64
  input: overflow makes the test fail, underflow is absorbed by ``TINY = 2^-1000``.
* ``SIDE_OF_LINE_ERRBOUND_A = (2 + 12u)u`` for ``fl(fl(fl(a*x) + fl(b*y)) + c)`` with
  ``S = fl(fl(|ax| + |by|) + |c|)`` and the same test.
* ``DET3_ERRBOUND_A = (4 + 32u)u`` for the cofactor expansion along the first row,
  ``S`` = the float-computed permanent of ``|M|`` (same expression tree), with the test
  ``|D| > fl(E*S)``, valid when every entry is 0 or has magnitude in
  ``[2^-300, 2^300]`` (the range check of the det3 float stage), which keeps every
  intermediate result normal.
* the documented "safe ranges" of coordinate differences / entries.

Error model (binary64, round to nearest, no FMA; u = 2^-53, eta = 2^-1075 is half the
spacing of subnormals; references: Higham, *Accuracy and Stability of Numerical
Algorithms*, 2nd ed., Thm 2.2 and §2.1; Hauser, *Handling floating-point exceptions in
numeric programs*, TOPLAS 1996, for exact subnormal sums):

  (M1) for floats x, y and op in {+, -}, when no overflow occurs:
       |fl(x op y) - (x op y)| <= u |fl(x op y)|  and  <= u |x op y|
       (a sum of two floats that lands in the subnormal range is exact, so there is no
       underflow term; fl(x - y) == 0 iff x == y).
  (M2) for a product, when no overflow occurs:
       |fl(xy) - xy| <= u |fl(xy)| + eta   (the eta term only when xy is subnormal);
       if |xy| >= 2^-1022 (normal) the eta term vanishes.
  (M3) rounding is monotone and odd: |x| <= |y| implies |fl(x)| <= |fl(y)|.

Every bound is built from these by the triangle inequality; the symbolic steps are
printed and the final inequalities are checked exactly (rationals) at u = 2^-53, and as
polynomials for every 0 < u <= 2^-53.
"""

from __future__ import annotations

import itertools
import math
import random
import sys
from fractions import Fraction

import os

import sympy as sp

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
from exactgeo import predicates as code  # noqa: E402  (the constants under proof)
from exactgeo.predicates import line_side, orientation  # noqa: E402  (the float stages)

u = sp.Symbol("u", positive=True)
U_VAL = sp.Rational(1, 2**53)
ETA = sp.Rational(1, 2**1075)
TINY = sp.Rational(1, 2**1000)
MIN_NORMAL = sp.Rational(1, 2**1022)
MAX_FLOAT = (2 - sp.Rational(1, 2**52)) * sp.Integer(2) ** 1023

FAILURES: list[str] = []


def claim(name: str, ok: bool, detail: str = "") -> None:
    status = "ok  " if ok else "FAIL"
    print(f"[{status}] {name}" + (f": {detail}" if detail else ""))
    if not ok:
        FAILURES.append(name)


def positive_for_small_u(p: sp.Expr, umax=U_VAL) -> bool:
    """True when the polynomial p(u) is > 0 for every 0 < u <= umax.

    Proof method: with c_m u^m the lowest non-zero term, c_m > 0 and
    c_m - sum_{i>m} |c_i| umax^(i-m) > 0 imply p(u) >= u^m (c_m - sum |c_i| u^(i-m)) > 0.
    """
    poly = sp.Poly(sp.expand(p), u)
    coeffs = dict((k[0], c) for k, c in poly.terms())
    if not coeffs:
        return False
    m = min(coeffs)
    cm = coeffs[m]
    rest = sum(abs(c) * umax ** (i - m) for i, c in coeffs.items() if i > m)
    return bool(cm > 0 and cm - rest > 0)


def nonpositive_for_small_u(p: sp.Expr, umax=U_VAL) -> bool:
    """p(u) <= 0 for every 0 < u <= umax (p = 0 identically counts)."""
    if sp.expand(p) == 0:
        return True
    return positive_for_small_u(-p, umax)


def vertex_bound(expr: sp.Expr, deltas, bound: sp.Expr) -> bool:
    """|expr| <= bound on the box |delta_i| <= u, for expr multilinear in the deltas.

    A multilinear function attains its extrema over a box at the vertices, so it is
    enough that bound -/+ expr >= 0 at each of the 2^k vertices, for all 0 < u <= 2^-53.
    """
    poly = sp.Poly(sp.expand(expr), *deltas)
    if any(e > 1 for mon in poly.monoms() for e in mon):
        raise ValueError("not multilinear")
    for signs in itertools.product((1, -1), repeat=len(deltas)):
        val = sp.expand(expr.subs({d: s * u for d, s in zip(deltas, signs)}))
        if not (nonpositive_for_small_u(val - bound) and nonpositive_for_small_u(-val - bound)):
            return False
    return True


def errbound_const(a: int, b: int):
    """(a + b u) u, and the same as an exact rational at u = 2^-53."""
    return (a + b * u) * u


def float_exact(x: float, value: sp.Rational) -> bool:
    f = Fraction(x)
    return sp.Rational(f.numerator, f.denominator) == value


# --------------------------------------------------------------------------- lemmas
d1, d2 = sp.symbols("delta1 delta2")
# Lemma P: if A = a(1+d1), B = b(1+d2), |d_i| <= u, then |ab - AB| <= ((1+u)^2 - 1)|ab|.
KP = (1 + u) ** 2 - 1
claim(
    "lemma P: |(1+d1)(1+d2) - 1| <= (1+u)^2 - 1 on |d_i| <= u",
    vertex_bound((1 + d1) * (1 + d2) - 1, [d1, d2], KP),
)


# --------------------------------------------------------------------------- orient2d
def orient2d() -> None:
    """D = fl(L - R), L = fl(a b), R = fl(c d), a = fl(qx - px), ... (Shewchuk order).

    (1) a = fl(A): A = a(1 + al), |al| <= u                       [M1, relative to computed]
    (2) |ab - AB| <= KP |ab|                                      [lemma P]
    (3) |L - ab| <= u|L| + eta  and  |ab| <= (1+u)|L| + eta       [M2]
    (4) |L - AB| <= cL |L| + hL eta, cL = u + KP(1+u), hL = 1 + KP
    (5) |D - det| <= u|D| + cL (|L| + |R|) + 2 hL eta            [M1 for D, (4) twice]
    (6) |L| + |R| <= (1+u) S;  E S <= (1+u) T + eta;  T + TINY <= (1+u) T'
        (T + TINY >= TINY is normal, so M1/M2 apply without eta there)
    (7) the test passes: T' < |D|.  Then
        |L| + |R| <= (1+u)/E ((1+u)T + eta) <= (1+u)/E ((1+u)((1+u)T' - TINY) + eta)
                   < (1+u)/E ((1+u)^2 |D| - (1+u) TINY + eta)
        |D - det| < coefD |D| + const,
        coefD = u + cL (1+u)^3 / E,  const = 2 hL eta + cL (1+u)/E (eta - (1+u) TINY).
    (8) coefD <= 1 and const <= 0 give |D - det| < |D|: det != 0 and sign(det) = sign(D).
    """
    E = errbound_const(3, 16)
    cL = sp.expand(u + KP * (1 + u))
    hL = sp.expand(1 + KP)
    claim("orient2d: cL = (1+u)^3 - 1", sp.expand(cL - ((1 + u) ** 3 - 1)) == 0, f"cL = {cL}")
    # coefD <= 1  <=>  E (1 - u) - cL (1+u)^3 >= 0   (E > 0)
    margin = sp.expand(E * (1 - u) - cL * (1 + u) ** 3)
    claim(
        "orient2d: u + cL(1+u)^3/E < 1 for all 0 < u <= 2^-53, E = (3+16u)u",
        positive_for_small_u(margin),
        f"E(1-u) - cL(1+u)^3 = {sp.Poly(margin, u).as_expr()}",
    )
    coefD = (u + cL * (1 + u) ** 3 / E).subs(u, U_VAL)
    claim("orient2d: coefD < 1 at u = 2^-53 (exact rational)", coefD < 1, f"1 - coefD = {float(1 - coefD):.3e}")
    const = (2 * hL * ETA + cL * (1 + u) / E * (ETA - (1 + u) * TINY)).subs(u, U_VAL)
    claim("orient2d: underflow terms absorbed by TINY = 2^-1000 (const <= 0)", const <= 0)
    # Shewchuk's constant without the TINY step needs one factor (1+u) fewer: also fine.
    claim("the code's unit roundoff exactgeo.predicates.UNIT_ROUNDOFF is 2^-53",
          float_exact(code.UNIT_ROUNDOFF, U_VAL))
    claim(
        "orient2d: the code's ORIENT2D_ERRBOUND_A equals the proven (3+16u)u exactly",
        float_exact(code.ORIENT2D_ERRBOUND_A, E.subs(u, U_VAL)),
        f"code: {code.ORIENT2D_ERRBOUND_A!r}",
    )
    claim("the code's FLOAT_STAGE_TINY is the proven TINY = 2^-1000 (exact, normal)",
          float_exact(code.FLOAT_STAGE_TINY, TINY) and TINY >= MIN_NORMAL)
    # Safe range (documentation): computed differences 0 or in [2^-495, 2^510]
    lo, hi = sp.Rational(1, 2**495), sp.Integer(2) ** 510
    # nonzero products lie in [lo^2, hi^2] (powers of two are floats, M3), S <= fl(2 hi^2)
    claim(
        "orient2d safe range [2^-495, 2^510]: a nonzero product exceeds TINY, S stays finite",
        lo**2 > TINY and 2 * hi**2 <= MAX_FLOAT and E.subs(u, U_VAL) * 2 * hi**2 + TINY <= MAX_FLOAT,
        "so the stage refuses in-range input only near degeneracy (or both products 0, "
        "which the exact-zero shortcut answers)",
    )


# --------------------------------------------------------------------------- side_of_line
def side_of_line() -> None:
    """D = fl(fl(P1 + P2) + c), P1 = fl(a x), P2 = fl(b y); S = fl(fl(|P1| + |P2|) + |c|).

    (1) |P_i - exact_i| <= u|P_i| + eta                          [M2]
    (2) s = fl(P1 + P2): |s - (P1 + P2)| <= u (|P1| + |P2|)      [M1]
    (3) |D - (s + c)| <= u |D|                                    [M1]
    (4) |D - v| <= u|D| + 2u(|P1| + |P2|) + 2 eta <= u|D| + 2u mu + 2 eta,
        mu = |P1| + |P2| + |c| <= (1+u)^2 S                       [M1 twice]
    (5) E S <= (1+u) T + eta;  T + TINY <= (1+u) T' < (1+u)|D|
        => mu < (1+u)^2/E ((1+u)^2 |D| - (1+u) TINY + eta)
    (6) coefD = u + 2u(1+u)^4/E <= 1, const = 2 eta + 2u(1+u)^2/E (eta - (1+u)TINY) <= 0.
    """
    E = errbound_const(2, 12)
    c2 = 2 * u
    margin = sp.expand(E * (1 - u) - c2 * (1 + u) ** 4)
    claim(
        "side_of_line: u + 2u(1+u)^4/E < 1 for all 0 < u <= 2^-53, E = (2+12u)u",
        positive_for_small_u(margin),
        f"E(1-u) - 2u(1+u)^4 = {sp.Poly(margin, u).as_expr()}",
    )
    const = (2 * ETA + c2 * (1 + u) ** 2 / E * (ETA - (1 + u) * TINY)).subs(u, U_VAL)
    claim("side_of_line: underflow terms absorbed by TINY (const <= 0)", const <= 0)
    claim("side_of_line: the code's SIDE_OF_LINE_ERRBOUND_A equals the proven (2+12u)u exactly",
          float_exact(code.SIDE_OF_LINE_ERRBOUND_A, E.subs(u, U_VAL)),
          f"code: {code.SIDE_OF_LINE_ERRBOUND_A!r}")
    # the smaller constant (2 + 8u)u would not be provable by this analysis:
    weaker = sp.expand(errbound_const(2, 8) * (1 - u) - c2 * (1 + u) ** 4)
    claim(
        "side_of_line: the 12u^2 term is needed: (2+8u)u would not satisfy the same inequality",
        not positive_for_small_u(weaker),
    )
    lo, hi = sp.Rational(1, 2**495), sp.Integer(2) ** 510
    claim(
        "side_of_line safe range [2^-495, 2^510] for a, b, c, x, y: nonzero S exceeds TINY, S finite",
        lo**2 > TINY and (2 * hi**2 + hi) * (1 + U_VAL) ** 2 <= MAX_FLOAT,
    )


# --------------------------------------------------------------------------- det3
def det3() -> None:
    """Cofactor expansion along the first row, all intermediates normal (range check).

    p1 = fl(m11 m22), p2 = fl(m12 m21), d1 = fl(p1 - p2), t1 = fl(m00 d1)   (and t2, t3)
    s = fl(t1 - t2), D = fl(s + t3).
    Magnitude: Q1 = fl(|p1| + |p2|), w1 = fl(|m00| Q1), ..., S = fl(fl(w1 + w2) + w3).

    (1) |p1 - m11 m22| <= u|p1|                         [M2, normal]
    (2) |d1 - M1| <= u|p1 - p2| + u|p1| + u|p2| <= 2u q1,  q1 = |p1| + |p2|;
        |d1| <= (1+u) q1
    (3) |t1 - m00 M1| <= u |m00 d1| + |m00| 2u q1 <= (u(1+u) + 2u) X1,  X1 = |m00| q1;
        |t1| <= (1+u)^2 X1
    (4) |s - (t1 - t2)| <= u(|t1| + |t2|) <= u(1+u)^2 (X1 + X2)
    (5) |D - (s + t3)| <= u|D|
    (6) |D - det| <= u|D| + K3 X, X = X1 + X2 + X3, K3 = u(1+u)^2 + u(1+u) + 2u
    (7) q_i <= (1+u) Q_i, |m0i| Q_i <= (1+u) w_i, w1 + w2 + w3 <= (1+u)^2 S  => X <= (1+u)^4 S
    (8) E S <= (1+u) T, T < |D|  => X < (1+u)^5 |D| / E
    (9) coefD = u + K3 (1+u)^5 / E < 1.
    """
    E = errbound_const(4, 32)
    K3 = sp.expand(u * (1 + u) ** 2 + u * (1 + u) + 2 * u)
    margin = sp.expand(E * (1 - u) - K3 * (1 + u) ** 5)
    claim("det3: K3 = 4u + 3u^2 + u^3", sp.expand(K3 - (4 * u + 3 * u**2 + u**3)) == 0)
    claim(
        "det3: u + K3(1+u)^5/E < 1 for all 0 < u <= 2^-53, E = (4+32u)u",
        positive_for_small_u(margin),
        f"E(1-u) - K3(1+u)^5 = {sp.Poly(margin, u).as_expr()}",
    )
    claim("det3: the code's DET3_ERRBOUND_A equals the proven (4+32u)u exactly",
          float_exact(code.DET3_ERRBOUND_A, E.subs(u, U_VAL)), f"code: {code.DET3_ERRBOUND_A!r}")

    # Range: every entry 0 or |m| in [2^-300, 2^300].
    lo, hi = sp.Rational(1, 2**300), sp.Integer(2) ** 300
    claim("det3: the code's DET3_ENTRY_RANGE is the proven [2^-300, 2^300]",
          tuple(code.DET3_ENTRY_RANGE) == (2.0**-300, 2.0**300), f"code: {code.DET3_ENTRY_RANGE!r}")
    Ev = E.subs(u, U_VAL)
    ok = True
    notes = []
    # products of two entries: 0 or in [lo^2, hi^2] (exact bounds are powers of 2, M3)
    p_lo, p_hi = lo**2, hi**2
    ok &= p_lo >= MIN_NORMAL and p_hi <= MAX_FLOAT
    # a float of magnitude >= 2^-600 is an integer multiple of its ulp >= 2^-652, so
    # p1 - p2 is 0 or a non-zero multiple of 2^-652; fl keeps |d1| >= 2^-652 (M3).
    d_lo, d_hi = p_lo * sp.Rational(1, 2**52), 2 * p_hi
    ok &= d_hi <= MAX_FLOAT
    t_lo, t_hi = lo * d_lo, hi * d_hi
    ok &= t_lo >= MIN_NORMAL and t_hi <= MAX_FLOAT
    notes.append(f"|t| in [2^{sp.log(t_lo, 2)}, 2^{sp.log(t_hi, 2)}]")
    ok &= 3 * t_hi * (1 + U_VAL) ** 2 <= MAX_FLOAT  # s and D (sums: no underflow issue)
    # magnitude: Q in {0} U [2^-600, 2^601], w in {0} U [2^-900, 2^901], S <= 3 2^901 (1+u)^2
    w_lo, w_hi = lo * p_lo, hi * 2 * p_hi
    ok &= w_lo >= MIN_NORMAL and 3 * w_hi * (1 + U_VAL) ** 2 <= MAX_FLOAT
    # T = fl(E S) with S >= w_lo when S != 0: E S normal
    ok &= Ev * w_lo >= MIN_NORMAL
    claim("det3 range [2^-300, 2^300]: every product, minor, term, magnitude and E*S is 0 or normal, none overflows",
          bool(ok), "; ".join(notes))
    # An exactly zero magnitude S (no underflow in range) means every term m0i*Mi is 0.
    claim("det3 range: S == 0 certifies det == 0 (no product underflows in range)", bool(w_lo > 0))


# --------------------------------------------------------------------------- IEEE facts
def ieee_facts() -> None:
    import numpy as np

    inf = np.float64(np.inf)
    nan = np.float64(np.nan)
    with np.errstate(all="ignore"):
        facts = [
            not (inf > inf),
            not (nan > inf),
            not (nan > np.float64(0.0)),
            not (np.float64(1.0) > nan),
            np.isnan(inf * np.float64(0.0)),
        ]
    claim(
        "IEEE (checked here): inf > inf and every comparison with nan are False, inf*0 is nan",
        all(facts),
        "so an overflow anywhere makes |D| > T' fail",
    )
    # M1's corollary used by the exact-zero shortcuts: fl(x - y) == 0 only when x == y
    # (gradual underflow: the difference of two distinct floats is at least 2^-1074).
    rnd = random.Random(7)
    ok = True
    for _ in range(2000):
        x = rnd.choice([rnd.uniform(-1, 1) * 2.0 ** rnd.randint(-1074, 1023), rnd.randint(-5, 5) * 2.0**-1074])
        y = math.nextafter(x, math.inf) if rnd.random() < 0.5 else x * (1 + 2.0**-52)
        if x != y and x - y == 0.0:
            ok = False
    claim("sampled: fl(x - y) != 0 for distinct floats x, y (incl. subnormals; exact-zero shortcuts)", ok)
    # Subnormal arithmetic and round-to-nearest in this process (what the module checks at run time)
    x = 2.0**-1073
    claim("this process keeps subnormals (no FTZ/DAZ) and rounds to nearest",
          x * 0.5 == 2.0**-1074 and 1.0 + 3 * 2.0**-54 == 1.0 + 2.0**-52 and 1.0 + 2.0**-54 == 1.0)


# --------------------------------------------------------------------------- sanity sweep
def empirical_sweep() -> None:
    """Not part of the proof: the code's own float stages (exactgeo.predicates) against
    exact Fractions on near-degenerate input."""
    rnd = random.Random(12345)
    F = Fraction
    bad = decided = 0
    bad_sol = decided_sol = 0
    for _ in range(3000):
        qx, qy = rnd.uniform(-20, 20), rnd.uniform(-20, 20)
        rx, ry = qx * rnd.uniform(1.5, 3), qy * rnd.uniform(1.5, 3)
        t = rnd.random()
        px = qx + t * (rx - qx) + rnd.randint(-8, 8) * 2.0**-52
        py = qy + t * (ry - qy) + rnd.randint(-8, 8) * 2.0**-52
        sgn, _ = orientation._o2d_float(px, py, qx, qy, rx, ry)
        if sgn is not None:
            decided += 1
            ex = (F(qx) - F(px)) * (F(ry) - F(py)) - (F(qy) - F(py)) * (F(rx) - F(px))
            if sgn != (ex > 0) - (ex < 0):
                bad += 1
        # side_of_line on the line through q, r (a x + b y + c with float coefficients)
        a, b = ry - qy, qx - rx
        c = -(a * qx + b * qy)
        sgn, _ = line_side._sol_float(a, b, c, px, py)
        if sgn is not None:
            decided_sol += 1
            ex = F(a) * F(px) + F(b) * F(py) + F(c)
            if sgn != (ex > 0) - (ex < 0):
                bad_sol += 1
    claim("sanity: the code's orient2d float stage never wrong on 3000 near-degenerate cases",
          bad == 0 and decided > 100, f"{decided} decided by the float test")
    claim("sanity: the code's side_of_line float stage never wrong on 3000 near-degenerate cases",
          bad_sol == 0 and decided_sol > 100, f"{decided_sol} decided by the float test")


def main() -> int:
    orient2d()
    side_of_line()
    det3()
    ieee_facts()
    empirical_sweep()
    if FAILURES:
        print(f"{len(FAILURES)} claim(s) FAILED: {FAILURES}")
        return 1
    print("all claims hold")
    return 0


if __name__ == "__main__":
    sys.exit(main())
