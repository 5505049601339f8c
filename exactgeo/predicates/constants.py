"""The named constants of the filtered predicates: error bounds, ranges, precisions.

Each error bound and range is traced to the ``proofs/`` script that derives it
(``proofs/float_bounds.py``, ``proofs/adaptive_orient2d.py``); the predicates in
:mod:`.orientation`, :mod:`.line_side` and :mod:`.determinant` use them unchanged.
"""

from __future__ import annotations

__all__ = [
    "UNIT_ROUNDOFF",
    "ORIENT2D_ERRBOUND_A",
    "SIDE_OF_LINE_ERRBOUND_A",
    "DET3_ERRBOUND_A",
    "FLOAT_STAGE_TINY",
    "ORIENT2D_SAFE_RANGE",
    "SIDE_OF_LINE_SAFE_RANGE",
    "DET3_ENTRY_RANGE",
    "ORIENT2D_ADAPTIVE_RANGE",
    "ORIENT2D_ERRBOUND_C",
    "BALL_PRECISION_BITS",
]

#: Unit roundoff of binary64 with round-to-nearest, u = 2^-53.
UNIT_ROUNDOFF = 2.0**-53

#: Shewchuk's orient2d stage-A constant (3 + 16u)u. With L = fl(ab), R = fl(cd) the
#: float products of coordinate differences, D = fl(L - R), S = fl(|L| + |R|), the sign
#: of D is the exact sign whenever |D| > fl(fl(E*S) + FLOAT_STAGE_TINY), for every finite
#: binary64 input. Proof: proofs/float_bounds.py, claims "orient2d: ...".
ORIENT2D_ERRBOUND_A = (3.0 + 16.0 * UNIT_ROUNDOFF) * UNIT_ROUNDOFF

#: (2 + 12u)u for fl(fl(fl(a*x) + fl(b*y)) + c) with S = fl(fl(|ax| + |by|) + |c|) and the
#: same test as orient2d. Proof: proofs/float_bounds.py, claims "side_of_line: ...".
SIDE_OF_LINE_ERRBOUND_A = (2.0 + 12.0 * UNIT_ROUNDOFF) * UNIT_ROUNDOFF

#: (4 + 32u)u for the cofactor expansion of a 3x3 determinant along its first row, S the
#: float permanent of |M| evaluated along the same tree, test |D| > fl(E*S); valid on
#: DET3_ENTRY_RANGE. Proof: proofs/float_bounds.py, claims "det3: ...".
DET3_ERRBOUND_A = (4.0 + 32.0 * UNIT_ROUNDOFF) * UNIT_ROUNDOFF

#: Added to the error bound of the orient2d and side_of_line float tests: it dominates
#: the absolute error of products that underflow (at most 2^-1075 each), so those stages
#: are sound for every finite input (proofs/float_bounds.py, "underflow terms absorbed").
#: A stage whose magnitude S is at most TINY (or not finite: overflow) is out of range.
FLOAT_STAGE_TINY = 2.0**-1000

#: Sufficient condition (not a check): when every non-zero float coordinate difference
#: has magnitude in this range, the orient2d float stage is in range (S finite and
#: S > TINY unless both products are 0, which its exact-zero shortcut answers).
#: proofs/float_bounds.py, "orient2d safe range".
ORIENT2D_SAFE_RANGE = (2.0**-495, 2.0**510)

#: The same for the entries a, b, c, x, y of side_of_line (proofs/float_bounds.py).
SIDE_OF_LINE_SAFE_RANGE = (2.0**-495, 2.0**510)

#: The det3 float stage runs only when every entry is 0 or has magnitude in this closed
#: range: then every intermediate result is 0 or normal and none overflows (checked in
#: proofs/float_bounds.py, "det3 range"); other matrices go to the ball stage.
DET3_ENTRY_RANGE = (2.0**-300, 2.0**300)

#: The orient2d adaptive stage (error-free transformations, exact without fmpq) runs on a
#: row only when every coordinate is 0 or has magnitude in this closed range. Then every
#: coordinate, difference, tail and split half is a multiple of 2^-452 of magnitude at
#: most 2^401, so no operation of the stage overflows, every non-zero product is normal
#: (>= 2^-904) and Dekker's two-product is exact (proofs/adaptive_orient2d.py, "range").
#: Rows outside it go to the ball and exact (fmpq) stages.
ORIENT2D_ADAPTIVE_RANGE = (2.0**-400, 2.0**400)

#: 16u^2 = 2^-102: the stage-C test of the adaptive orient2d. With the rounded
#: differences' exact products L + Lt = ab, R + Rt = cd, the first-order tail terms added
#: in float and the result det_C, the sign of det_C is exact whenever
#: |det_C| > fl(ERRBOUND_C * fl(|L| + |R|)) on ORIENT2D_ADAPTIVE_RANGE
#: (proofs/adaptive_orient2d.py, "stage C").
ORIENT2D_ERRBOUND_C = 16.0 * UNIT_ROUNDOFF * UNIT_ROUNDOFF

#: Working precision (bits) of the ball stage.
BALL_PRECISION_BITS = 128

# Chunk length of the vectorised orient2d float stage: the few work arrays of this many
# float64 stay in the L2 cache (the fastest of 2^11..2^16 in a scratch measurement on the
# development machine; 10^6 rows: 6.1 ms at 2^14 against 12.5 ms at 2^11).
_CHUNK = 16384

_TWO53 = 2**53

# Chunk length of the adaptive stage (its temporaries are many: smaller chunks).
_ADAPT_CHUNK = 8192
