"""Vectorised certified interval arithmetic on numpy float64, without rounding modes.

A :class:`FloatIntervalArray` holds two float64 arrays ``lo`` and ``hi`` of one shape: entry
``k`` stands for the closed interval ``[lo[k], hi[k]]``. Every operation returns an array
whose entries **contain** the exact result of the operation applied to every choice of
points in the operands' entries (the inclusion property), although numpy computes in
round-to-nearest only:

* each computed bound is a basic operation rounded to nearest, so it lies within half a
  unit in the last place (ulp) of the exact value; the lower bound is then moved down and
  the upper bound up by ``|x|·2⁻⁵² + 2⁻¹⁰⁷⁴``, which is at least one ulp of ``x`` (one
  spacing of the subnormals near 0). The moved bound is a float on the far side of the
  exact value: outward rounding without switching the FPU mode
  (``/work/shared/notes/kernel.md``, "Vectorised certified arithmetic without rounding
  modes"; the argument is in :func:`_down`).
* inputs that are not floats (``fmpq``, ``Fraction``, decimal strings, :class:`Interval`)
  are converted **outward**: 1/10 becomes the two floats that bracket it
  (:meth:`FloatIntervalArray.from_fmpq`, :meth:`FloatIntervalArray.from_interval`).
* sines and cosines come from :func:`sin_cos`: a Taylor polynomial evaluated in this
  interval arithmetic with its Lagrange remainder added (all derivatives of sin and cos
  are bounded by 1), or, with ``method="arb"``, from the arb enclosures of
  :func:`exactgeo.intervals.sin_interval` / :func:`~exactgeo.intervals.cos_interval`,
  converted outward. numpy's own ``sin``/``cos`` carry no accuracy guarantee and are not
  used.

Overflow and NaN. A bound that overflows becomes ±inf (still a valid extended-real bound)
and ``0·inf`` or ``inf − inf`` produce NaN; NaN propagates (``np.minimum``/``np.maximum``
keep it) in at least one bound of the entry. Every predicate (:meth:`~FloatIntervalArray.sign`,
:meth:`~FloatIntervalArray.is_positive`, ...) answers UNDETERMINED for an entry with a
non-finite bound: never a wrong certain answer. Division by an entry that contains 0
gives ``[-inf, inf]`` for that entry (hence UNDETERMINED downstream), it does not raise.

Three-valued results are int8 arrays in Kleene order, so that AND is ``np.minimum``, OR is
``np.maximum`` and NOT is negation (:func:`truth_and`, :func:`truth_or`, :func:`truth_not`).
Each array code is the :attr:`~exactgeo.signs.Truth.code` of one scalar
:class:`exactgeo.Truth` value, and :func:`as_truth` (:meth:`Truth.from_code`) maps back:

========================  ==========  =============================
scalar (``exactgeo``)      array code  named constant (this module)
========================  ==========  =============================
``Truth.TRUE``             1           :data:`TRUTH_TRUE`
``Truth.UNDETERMINED``     0           :data:`TRUTH_UNDETERMINED`
``Truth.FALSE``            −1          :data:`TRUTH_FALSE`
========================  ==========  =============================

Write the named constants, never the bare literals. Signs are int8 −1/0/+1 (the values of
:class:`exactgeo.Sign`) with :data:`SIGN_UNDETERMINED` = 2 standing for
:data:`exactgeo.UNDETERMINED`.

Guarantee of every function here: certified (may answer undetermined or give a wider
interval than the exact one, never exclude a true value). Shapes broadcast as numpy does.

Modules: :mod:`.truths` (the Kleene codes and their logic), :mod:`.rounding` (outward
rounding and outward conversion of exact numbers), :mod:`.array` (the
:class:`FloatIntervalArray` and :func:`sin_cos`), :mod:`.trig` (the certified sine and
cosine enclosures). This package re-exports every public name.
"""

from .array import FloatIntervalArray, l1_norm, sin_cos
from .rounding import fmpq_to_float_down, fmpq_to_float_up
from .truths import (
    SIGN_UNDETERMINED,
    TRUTH_FALSE,
    TRUTH_TRUE,
    TRUTH_UNDETERMINED,
    as_truth,
    truth_and,
    truth_not,
    truth_or,
)

__all__ = [
    "SIGN_UNDETERMINED",
    "TRUTH_FALSE",
    "TRUTH_TRUE",
    "TRUTH_UNDETERMINED",
    "FloatIntervalArray",
    "as_truth",
    "fmpq_to_float_down",
    "fmpq_to_float_up",
    "l1_norm",
    "sin_cos",
    "truth_and",
    "truth_not",
    "truth_or",
]
