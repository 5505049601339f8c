"""Filtered predicates: exact signs, answered by the cheapest stage that can prove them.

Every predicate here is **exact**: the returned sign is the sign of the exact rational
value of the expression for the numbers given (floats count with their binary value,
as :func:`~exactgeo.numbers.Q` reads them). Each runs three stages (the CGAL / Shewchuk
filtered-predicate pattern, see ``docs/conventions.md`` for the signs):

1. **float** -- binary64 evaluation with a proven forward error bound
   (``proofs/float_bounds.py``). It runs only when every coordinate is exactly a binary64
   number: a float, or an int / Fraction / fmpq / string whose value a float represents
   exactly (it is converted without rounding); other exact input (``1/3``, ``"0.1"``)
   skips it. It answers only when the bound proves the
   sign, and refuses (hands the entry on) otherwise -- including every input on which an
   intermediate overflows or underflows beyond what the proof allows.
2. **ball** -- python-flint ``arb`` balls at :data:`BALL_PRECISION_BITS` bits; answers
   when the ball excludes 0, or is exactly 0 (radius 0).
3. **exact** -- ``fmpq`` arithmetic; always answers.

Batch versions (``*_many``) run stage 1 vectorised over numpy arrays in cache-sized
chunks and send only the undecided entries to stages 2 and 3, one Python call each.

Predicates (``Sign`` results, ``int8`` arrays of -1/0/+1 for the batch versions):

* :func:`orient2d` / :func:`orient2d_many`: ``sign((q - p) x (r - p))``, POSITIVE when
  p, q, r turn counter-clockwise.
* :func:`det3_sign` / :func:`det3_sign_many`: sign of a 3x3 determinant.
* :func:`side_of_line` / :func:`side_of_line_many`: ``sign(a x + b y + c)``, POSITIVE on
  the side the normal ``(a, b)`` points to.

The float stages alone (for tests): :func:`orient2d_float_stage`,
:func:`det3_float_stage`, :func:`side_of_line_float_stage` -- certified: they answer a
``Sign`` or :data:`~exactgeo.signs.UNDETERMINED`, never a wrong sign, and raise
:class:`~exactgeo.errors.FilterRangeError` outside their range.

Instrumentation: :class:`StageCounts` (pass ``stats=``), :func:`float_filter_disabled`
and :func:`ball_filter_disabled` (context managers; with both, the exact stage decides
everything).

The float stages assume IEEE 754 binary64 with round-to-nearest, gradual underflow and
no fused multiply-add between the separate numpy / Python operations (numpy and CPython
never fuse separate operations). The module checks rounding and subnormals at every call
(a few operations) and skips the float stage if the process runs in another mode (for
instance flush-to-zero set by a foreign library).

Modules: :mod:`.constants` (the error bounds and ranges, each traced to ``proofs/``),
:mod:`.parsing` (input checked once), :mod:`.stages` (switches, counters, environment
checks, the ball and exact stages, the batch driver), :mod:`.orientation` and
:mod:`.adaptive` (orient2d and its expansion stage), :mod:`.line_side` (side_of_line),
:mod:`.determinant` (det3_sign). This package re-exports every public name.
"""

from .constants import (
    BALL_PRECISION_BITS,
    DET3_ENTRY_RANGE,
    DET3_ERRBOUND_A,
    FLOAT_STAGE_TINY,
    ORIENT2D_ADAPTIVE_RANGE,
    ORIENT2D_ERRBOUND_A,
    ORIENT2D_ERRBOUND_C,
    ORIENT2D_SAFE_RANGE,
    SIDE_OF_LINE_ERRBOUND_A,
    SIDE_OF_LINE_SAFE_RANGE,
    UNIT_ROUNDOFF,
)
from .determinant import det3_float_stage, det3_sign, det3_sign_many
from .line_side import side_of_line, side_of_line_float_stage, side_of_line_many
from .orientation import orient2d, orient2d_float_stage, orient2d_many
from .stages import (
    StageCounts,
    adaptive_stage_disabled,
    ball_filter_disabled,
    float_filter_disabled,
)

__all__ = [
    "orient2d",
    "orient2d_many",
    "orient2d_float_stage",
    "det3_sign",
    "det3_sign_many",
    "det3_float_stage",
    "side_of_line",
    "side_of_line_many",
    "side_of_line_float_stage",
    "StageCounts",
    "float_filter_disabled",
    "adaptive_stage_disabled",
    "ball_filter_disabled",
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
