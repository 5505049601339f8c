"""The interval-array arithmetics one algorithm can run on.

An algorithm written against the interface of
:class:`~exactgeo.floatintervals.FloatIntervalArray` (``+ − × /``, ``square``, ``abs``,
``hull``, ``clip``, ``rounded``, ``trig``, indexing, ``where``, ``concatenate``, the Kleene
predicates) runs unchanged on each class below; the class *is* the arithmetic (as a number
type is in CGAL's kernels, or a context in mpmath):

* :class:`CertifiedFloats` — outward-rounded float64 intervals whose sine/cosine ranges
  are widened to contain exactgeo's arb ranges (below). Certified.
* :class:`ExactIntervals` — exact rational interval arrays
  (:class:`~exactgeo.exactarrays.ExactIntervalArray`). Certified; the reference.
* :class:`NearestFloats` — round-to-nearest float64, numpy ``sin``/``cos``.
  **Uncertified**: for benchmarks only (the speed limit of the float arithmetic).

Containment (what lets a filter re-run only the undecided elements exactly): for the same
expression on the same exact inputs, every :class:`CertifiedFloats` enclosure contains the
:class:`ExactIntervals` one. Outward rounding is at least one ulp per operation, more than
the exact arithmetic's :meth:`~ExactIntervals.rounded` widening (2⁻⁸⁰ relative), and the
trigonometric ranges are widened by 2⁻²⁷ of their width, more than the padding of the arb
union balls (30-bit radii, about 2⁻³⁰ of the width) of
:func:`exactgeo.intervals.sin_interval`. Interval operations are inclusion-monotone, so
the containment propagates: a decision the floats make certainly, the exact arithmetic
makes too, with the same answer.
"""

from __future__ import annotations

import math

import numpy as np

from .exactarrays import ExactIntervalArray
from .floatintervals import FloatIntervalArray
from .numbers import Q

__all__ = ["CertifiedFloats", "ExactIntervals", "NearestFloats", "TRIG_PAD"]

#: Relative widening of every float sine/cosine range (see the module docstring).
TRIG_PAD = 2.0**-27


class CertifiedFloats(FloatIntervalArray):
    """Outward float intervals with padded trigonometric ranges (certified)."""

    __slots__ = ()

    def trig(self):
        s, c = self._sin_cos("taylor")
        return _pad(s), _pad(c)


def _pad(x):
    w = (x.hi - x.lo) * TRIG_PAD
    return x._make(np.maximum(x.lo - w, -1.0), np.minimum(x.hi + w, 1.0))


class ExactIntervals(ExactIntervalArray):
    """Exact rational interval arrays (certified, the reference arithmetic)."""

    __slots__ = ()


class NearestFloats(FloatIntervalArray):
    """Round-to-nearest bounds and numpy sin/cos. **Uncertified** (benchmarks only)."""

    __slots__ = ()

    @staticmethod
    def _dn(x):
        return x

    @staticmethod
    def _upr(x):
        return x

    @staticmethod
    def bounds_of(iv):
        return float(iv.lo), float(iv.hi)

    @classmethod
    def from_fmpq(cls, x):
        arr = np.asarray(x, dtype=object)
        out = np.empty(arr.shape, dtype=np.float64)
        flat = out.reshape(-1)
        for k, v in enumerate(arr.reshape(-1)):
            q = Q(v)
            flat[k] = int(q.p) / int(q.q)
        return cls._make(out, out.copy())

    def trig(self):
        lo, hi = self.lo, self.hi
        sl, sh = np.minimum(np.sin(lo), np.sin(hi)), np.maximum(np.sin(lo), np.sin(hi))
        cl, ch = np.minimum(np.cos(lo), np.cos(hi)), np.maximum(np.cos(lo), np.cos(hi))
        tp = 2 * math.pi

        def has(ph):
            return np.ceil((lo - ph) / tp) <= np.floor((hi - ph) / tp)

        sh = np.where(has(math.pi / 2), 1.0, sh)
        sl = np.where(has(-math.pi / 2), -1.0, sl)
        ch = np.where(has(0.0), 1.0, ch)
        cl = np.where(has(math.pi), -1.0, cl)
        return self._make(sl, sh), self._make(cl, ch)
