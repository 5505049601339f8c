"""orient2d's and side_of_line's float stages on inputs whose products underflow.

The error bound of the float stage, ``|D| > E * (|L| + |R|)``, covers relative rounding
only. When the products ``L = a b`` and ``R = c d`` are subnormal, each carries an
*absolute* rounding error of up to 2^-1075 and ``E * (|L| + |R|)`` itself rounds to 0;
``FLOAT_STAGE_TINY`` (2^-1000) is the term that keeps the stage from deciding there.

The triples below are built (not found by chance) so that the bound without that term
certifies the *wrong* sign:

* ``a = fl(qx - px)`` is rounded up (``px = P ~ 2^-470``, ``qx = -Q``, the exact
  difference needs more than 53 bits), so the true product ``A b`` is below ``a b``;
* ``b = ry`` is chosen so that ``a b`` lies just above a midpoint ``m`` of the subnormal
  grid (it rounds up, to ``m + 2^-1075``), and ``c = qy`` so that ``c d`` lies just below
  the same midpoint (it rounds down, to ``m - 2^-1075``);
* ``d = rx - px`` is exact (Sterbenz), ``py = 0``.

Then the float expression gives ``D = 2^-1074``, one sign, while the exact value
``A b - c d = (a b - m) + (m - c d) - (a - A) b`` has the other sign whenever the rounding
error of ``a`` outweighs the two offsets (the construction keeps only those triples).
Each triple's trap is checked here with exact rationals (``fractions.Fraction``), so a
triple that is not a trap cannot make the tests pass vacuously. The oracle is the exact
orientation, written here.

For side_of_line (``a x + b y + c``, no differences) with every term subnormal, the sums
are exact and each product is off by at most 2^-1075, so a non-zero D (a multiple of
2^-1074) can be wrong only when both products are exact ties rounded the same way; those
are the traps of ``side_ties``.
"""

from __future__ import annotations

import math
import random
from fractions import Fraction

import numpy as np
import pytest

from exactgeo.errors import FilterRangeError
from exactgeo.predicates import (
    FLOAT_STAGE_TINY,
    ORIENT2D_ERRBOUND_A,
    SIDE_OF_LINE_ERRBOUND_A,
    StageCounts,
    orient2d,
    orient2d_float_stage,
    orient2d_many,
    side_of_line,
    side_of_line_float_stage,
    side_of_line_many,
)
from exactgeo.signs import UNDETERMINED

SUBNORMAL_STEP = Fraction(1, 2**1074)


def exact_orientation(px, py, qx, qy, rx, ry) -> int:
    """Sign of (q - p) x (r - p) on the exact binary values (the oracle)."""
    X = [Fraction(v) for v in (px, py, qx, qy, rx, ry)]
    v = (X[2] - X[0]) * (X[5] - X[1]) - (X[3] - X[1]) * (X[4] - X[0])
    return (v > 0) - (v < 0)


def float_sign_without_underflow_term(px, py, qx, qy, rx, ry) -> int | None:
    """The float stage's test with FLOAT_STAGE_TINY left out: the sign it would certify."""
    a, b, c, d = qx - px, ry - py, qy - py, rx - px
    L, R = a * b, c * d
    D = L - R
    T = ORIENT2D_ERRBOUND_A * (abs(L) + abs(R))
    if D > T:
        return 1
    if -D > T:
        return -1
    return None


def underflow_traps(n: int, seed: int = 8) -> list[tuple[float, ...]]:
    """n triples (px, py, qx, qy, rx, ry) on which the bound without the underflow term
    certifies a sign opposite to the exact one (construction in the module docstring)."""
    rng = random.Random(seed)
    traps = []
    while len(traps) < n:
        P = math.ldexp(rng.uniform(1, 2), -470)
        qx = -math.ldexp(rng.uniform(1, 2), -471)
        a = qx - P
        rx = P * rng.uniform(0.6, 1.9)
        d = rx - P
        m = (rng.randrange(8, 64) + Fraction(1, 2)) * SUBNORMAL_STEP  # a subnormal midpoint
        b0, c0 = float(m / Fraction(a)), float(m / Fraction(d))
        for i in range(-3, 4):
            b = b0 + i * math.ulp(b0)
            hit = next((t for t in ((P, 0.0, qx, c0 + j * math.ulp(c0), rx, b) for j in range(-3, 4))
                        if float_sign_without_underflow_term(*t) not in (None, exact_orientation(*t))),
                       None)
            if hit is not None:
                traps.append(hit)
                break
    return traps


TRAPS = underflow_traps(24)


def test_the_traps_are_traps():
    """Each triple: subnormal products, an inexact difference, an exact orientation that
    the bound without FLOAT_STAGE_TINY gets wrong (fails if the construction no longer
    produces traps, which would make the tests below vacuous)."""
    assert len(TRAPS) == 24
    for t in TRAPS:
        px, py, qx, qy, rx, ry = t
        a, b, c, d = qx - px, ry - py, qy - py, rx - px
        assert 0 < abs(a * b) < 2.0**-1022 and 0 < abs(c * d) < 2.0**-1022
        assert Fraction(a) != Fraction(qx) - Fraction(px)  # the difference was rounded
        assert ORIENT2D_ERRBOUND_A * (abs(a * b) + abs(c * d)) < FLOAT_STAGE_TINY
        naive = float_sign_without_underflow_term(*t)
        assert naive is not None and naive == -exact_orientation(*t) != 0
    assert {exact_orientation(*t) for t in TRAPS} == {-1, 1}  # both signs occur


@pytest.mark.parametrize("t", TRAPS, ids=lambda t: t[3].hex())
def test_scalar_float_stage_does_not_certify_an_underflowed_trap(t):
    """orient2d_float_stage (the scalar stage ``_o2d_float``) must refuse (FilterRangeError:
    products below the range) or answer the exact sign. Fails if the underflow term
    ``T + FLOAT_STAGE_TINY`` is dropped: the stage then certifies the wrong sign."""
    p, q, r = t[0:2], t[2:4], t[4:6]
    try:
        s = orient2d_float_stage(p, q, r)
    except FilterRangeError:
        s = UNDETERMINED
    assert s is UNDETERMINED or int(s) == exact_orientation(*t)


@pytest.mark.parametrize("t", TRAPS, ids=lambda t: t[3].hex())
def test_orient2d_is_exact_on_an_underflowed_trap(t):
    """orient2d on tuples of floats (the inlined float stage), on numpy points (the
    scalar stage ``_o2d_float``) and on lists: the exact sign, never from the float
    stage. Fails if the underflow term is dropped from either stage."""
    p, q, r = t[0:2], t[2:4], t[4:6]
    want = exact_orientation(*t)
    for args in ((tuple(p), tuple(q), tuple(r)), (np.array(p), np.array(q), np.array(r))):
        c = StageCounts()
        assert int(orient2d(*args, stats=c)) == want
        assert c.float == 0


def test_orient2d_many_is_exact_on_underflowed_traps():
    """The batch float stage (``_o2d_float_batch_points``): every trap row gets the exact
    sign, alone, in one chunk with ordinary rows (whose magnitude makes the chunk's
    semi-static bound large) and in one chunk of traps only. Fails if the per-row
    underflow term ``T' = T + TINY`` is dropped (the per-row test then certifies the wrong
    sign) or if the batch differs from the oracle in any row."""
    A = np.array(TRAPS)
    want = [exact_orientation(*t) for t in TRAPS]
    c = StageCounts()
    got = orient2d_many(A[:, 0:2], A[:, 2:4], A[:, 4:6], stats=c)
    assert got.tolist() == want and c.float == 0
    ordinary = np.array([[0.0, 0.0, 1.0, 0.0, 0.0, 1.0], [0.0, 0.0, 1.0, 0.0, 0.0, -1.0]])
    mixed = np.concatenate([ordinary, A, ordinary])
    c = StageCounts()
    got = orient2d_many(mixed[:, 0:2], mixed[:, 2:4], mixed[:, 4:6], stats=c)
    assert got.tolist() == [1, -1] + want + [1, -1] and c.float == 4
    for t, w in zip(TRAPS[:4], want):
        one = np.array([t])
        assert orient2d_many(one[:, 0:2], one[:, 2:4], one[:, 4:6]).tolist() == [w]


# ----------------------------------------------------------------------------- side_of_line


def exact_side(a, b, c, x, y) -> int:
    """Sign of a x + b y + c on the exact binary values (the oracle)."""
    v = Fraction(a) * Fraction(x) + Fraction(b) * Fraction(y) + Fraction(c)
    return (v > 0) - (v < 0)


def side_ties(k_values=((1, 3), (5, 7), (2, 4), (6, 8), (9, 11), (10, 12))):
    """Lines and points where both products are exact ties of the subnormal grid,
    ``a x = (k + 1/2) 2^-1074`` (``a = (2k + 1) 2^-538``, ``x = 2^-537``), rounded the same
    way by ties-to-even (both up for odd k, j, both down for even ones), and
    ``c = -(k + j + 1) 2^-1074``: the exact value is 0, the float sum is ±2^-1074."""
    out = []
    for k, j in k_values:
        a, b = (2 * k + 1) * 2.0**-538, (2 * j + 1) * 2.0**-538
        x = y = 2.0**-537
        c = -(k + j + 1) * 2.0**-1074
        out.append(((a, b, c), (x, y)))
    return out


SIDE_TIES = side_ties()


def test_the_side_of_line_ties_are_traps():
    """Each case: exact value 0, float expression ±2^-1074 and a relative bound that
    rounds to 0, so the stage without FLOAT_STAGE_TINY would certify a non-zero sign
    (fails if a case is not such a trap)."""
    for (a, b, c), (x, y) in SIDE_TIES:
        assert exact_side(a, b, c, x, y) == 0
        P1, P2 = a * x, b * y
        D = (P1 + P2) + c
        assert abs(D) == 2.0**-1074
        assert SIDE_OF_LINE_ERRBOUND_A * ((abs(P1) + abs(P2)) + abs(c)) == 0.0


def test_side_of_line_is_exact_on_subnormal_ties():
    """side_of_line (scalar float stage ``_sol_float``), side_of_line_float_stage and
    side_of_line_many (``_sol_float_rows``) give ZERO, never a float-stage sign. Fails if
    the underflow term ``T + FLOAT_STAGE_TINY`` is dropped from the scalar or the batch
    stage (both then certify ±1 for an exact 0)."""
    for line, pt in SIDE_TIES:
        c = StageCounts()
        assert int(side_of_line(line, pt, stats=c)) == 0 and c.float == 0
        try:
            s = side_of_line_float_stage(line, pt)
        except FilterRangeError:
            s = UNDETERMINED
        assert s is UNDETERMINED
    lines = np.array([ln for ln, _ in SIDE_TIES] + [(1.0, 0.0, 0.0)])
    pts = np.array([pt for _, pt in SIDE_TIES] + [(2.0, 0.0)])
    c = StageCounts()
    assert side_of_line_many(lines, pts, stats=c).tolist() == [0] * len(SIDE_TIES) + [1]
    assert c.float == 1
