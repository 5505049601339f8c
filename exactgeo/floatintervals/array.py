"""The :class:`FloatIntervalArray`: arrays of closed float intervals, certified arithmetic.

Every operation returns entries that contain the exact result (outward rounding from
:mod:`.rounding`); predicates answer int8 Kleene codes (:mod:`.truths`); sines and
cosines come from :mod:`.trig` through :func:`sin_cos`.
"""

from __future__ import annotations

import math
from fractions import Fraction
from numbers import Integral

import numpy as np
from flint import fmpq

from ..errors import DegenerateError, InvalidNumberError, InvalidShapeError
from ..intervals import Interval
from ..numbers import Q
from .rounding import (
    _INF,
    _as_exact,
    _down,
    _dyadic_floats,
    _exact_float,
    _fmpq_pair,
    _outward_pair,
    _up,
    fmpq_to_float_down,
    fmpq_to_float_up,
)
from .trig import _sin_cos_arb, _sin_cos_taylor
from .truths import SIGN_UNDETERMINED, TRUTH_FALSE, TRUTH_TRUE, TRUTH_UNDETERMINED

__all__ = ["FloatIntervalArray", "l1_norm", "sin_cos"]

class FloatIntervalArray:
    """An array of closed float intervals ``[lo, hi]`` with certified arithmetic.

    Build with ``FloatIntervalArray(lo, hi)`` from floats (taken as exact; ``lo <= hi``
    required, NaN refused), :meth:`point`, :meth:`from_fmpq` (exact numbers, outward),
    :meth:`from_interval` (:class:`~exactgeo.intervals.Interval`, outward) or
    :meth:`hull_of`. Operands of ``+ − × /`` may be another array, a float or int (exact
    point), an ``fmpq``/``Fraction`` (outward) or an :class:`Interval` (outward); shapes
    broadcast. Certified: every entry of a result contains every exact result.
    """

    __slots__ = ("hi", "lo")
    __array_ufunc__ = None  # ndarray (op) FloatIntervalArray -> our reflected operator

    def __init__(self, lo, hi=None):
        lo = np.asarray(lo, dtype=np.float64)
        hi = lo if hi is None else np.asarray(hi, dtype=np.float64)
        try:
            lo, hi = np.broadcast_arrays(lo, hi)
        except ValueError as e:
            raise InvalidShapeError(
                f"lower and upper bounds must have broadcastable shapes, got {lo.shape} and "
                f"{hi.shape}") from e
        if np.isnan(lo).any() or np.isnan(hi).any():
            raise InvalidNumberError("expected interval bounds, got NaN")
        if (lo > hi).any():
            k = int(np.argmax((lo > hi).ravel()))
            raise DegenerateError(
                f"empty interval: lower bound {lo.ravel()[k]!r} > upper bound {hi.ravel()[k]!r}")
        self.lo = np.array(lo, dtype=np.float64)
        self.hi = np.array(hi, dtype=np.float64)

    # ------------------------------------------------------------------ construction
    @classmethod
    def _make(cls, lo, hi) -> FloatIntervalArray:
        """Internal: no checks, no copies."""
        obj = object.__new__(cls)
        obj.lo = lo
        obj.hi = hi
        return obj

    @classmethod
    def point(cls, x) -> FloatIntervalArray:
        """Point intervals of floats (exact: a float is its own value)."""
        x = np.asarray(x, dtype=np.float64)
        if np.isnan(x).any():
            raise InvalidNumberError("expected numbers, got NaN")
        return cls._make(x.copy(), x.copy())

    @classmethod
    def from_fmpq(cls, x) -> FloatIntervalArray:
        """Outward enclosures of exact numbers: a scalar or a (nested) sequence of anything
        :func:`~exactgeo.numbers.Q` accepts (ints, fmpq, Fraction, floats, decimal
        strings). Entry k is ``[largest float <= x_k, smallest float >= x_k]``."""
        arr = np.asarray(x, dtype=object)
        flat = arr.reshape(-1)
        exact = _dyadic_floats(flat)
        if exact is not None:  # every entry is a float exactly: no rounding needed
            e = exact.reshape(arr.shape)
            return cls._make(e, e.copy())
        lo = np.empty(arr.shape, dtype=np.float64)
        hi = np.empty(arr.shape, dtype=np.float64)
        lf, hf = lo.reshape(-1), hi.reshape(-1)
        for k, v in enumerate(flat):
            lf[k], hf[k] = _fmpq_pair(v) if type(v) is fmpq else _outward_pair(v)
        return cls._make(lo, hi)

    @classmethod
    def from_interval(cls, iv) -> FloatIntervalArray:
        """Outward enclosures of :class:`~exactgeo.intervals.Interval` values (one, or a
        nested sequence of them)."""
        if isinstance(iv, Interval):
            a, b = fmpq_to_float_down(iv.lo), fmpq_to_float_up(iv.hi)
            return cls._make(np.array(a), np.array(b))
        arr = np.asarray(iv, dtype=object)
        lo = np.empty(arr.shape, dtype=np.float64)
        hi = np.empty(arr.shape, dtype=np.float64)
        for k, v in enumerate(arr.reshape(-1)):
            if not isinstance(v, Interval):
                raise InvalidNumberError(f"expected an Interval, got {type(v).__name__}")
            lo.reshape(-1)[k] = fmpq_to_float_down(v.lo)
            hi.reshape(-1)[k] = fmpq_to_float_up(v.hi)
        return cls._make(lo, hi)

    @classmethod
    def full(cls, shape, lo, hi) -> FloatIntervalArray:
        """Every entry ``[lo, hi]`` (floats, exact)."""
        return cls(np.full(shape, float(lo)), np.full(shape, float(hi)))

    @classmethod
    def empty_like_shape(cls, shape) -> FloatIntervalArray:
        """An array of the given shape filled with ``[-inf, inf]`` (to be assigned)."""
        return cls._make(np.full(shape, -_INF), np.full(shape, _INF))

    @classmethod
    def hull_of(cls, arrays) -> FloatIntervalArray:
        """The entrywise hull of several arrays of one shape."""
        arrays = [cls._coerce(a) for a in arrays]
        if not arrays:
            raise DegenerateError("hull of no arrays")
        lo = arrays[0].lo
        hi = arrays[0].hi
        for a in arrays[1:]:
            lo = np.minimum(lo, a.lo)
            hi = np.maximum(hi, a.hi)
        return cls._make(lo, hi)

    @classmethod
    def concatenate(cls, arrays, axis: int = 0) -> FloatIntervalArray:
        arrays = [cls._coerce(a) for a in arrays]
        return cls._make(np.concatenate([a.lo for a in arrays], axis),
                         np.concatenate([a.hi for a in arrays], axis))

    @classmethod
    def where(cls, cond, a, b) -> FloatIntervalArray:
        """Entry k from ``a`` where ``cond[k]`` else from ``b`` (no arithmetic)."""
        a, b = cls._coerce(a), cls._coerce(b)
        return cls._make(np.where(cond, a.lo, b.lo), np.where(cond, a.hi, b.hi))

    @classmethod
    def _coerce(cls, x) -> FloatIntervalArray:
        if isinstance(x, FloatIntervalArray):
            return x
        if isinstance(x, np.ndarray) and x.dtype.kind == "f":
            return cls._make(x, x)
        if isinstance(x, (float, int, np.floating, np.integer)) and not isinstance(x, bool):
            f = _exact_float(x)
            if f is not None:
                a = np.array(f)
                return cls._make(a, a)
        if isinstance(x, Interval):
            return cls.from_interval(x)
        if isinstance(x, (fmpq, Fraction, Integral, str)):
            a, b = _outward_pair(_as_exact(x))
            return cls._make(np.array(a), np.array(b))
        if isinstance(x, np.ndarray) and x.dtype.kind in "iu":
            if np.abs(x).max(initial=0) <= 2**53:
                f = x.astype(np.float64)
                return cls._make(f, f)
            return cls.from_fmpq(x.astype(object))
        raise InvalidNumberError(
            f"expected a FloatIntervalArray, float, int, fmpq, Fraction or Interval, got "
            f"{type(x).__name__}")

    @classmethod
    def from_bounds(cls, lo, hi) -> FloatIntervalArray:
        """Entries ``[lo_k, hi_k]`` from two sequences of floats taken as exact (already
        outward, e.g. from :meth:`bounds_of`)."""
        return cls._make(np.array(lo, dtype=np.float64), np.array(hi, dtype=np.float64))

    @staticmethod
    def bounds_of(iv: Interval) -> tuple[float, float]:
        """The float bounds this arithmetic stores for an exact interval (outward)."""
        return fmpq_to_float_down(iv.lo), fmpq_to_float_up(iv.hi)

    @classmethod
    def symmetric(cls, q) -> FloatIntervalArray:
        """``[-q, q]`` for exact q >= 0 (a number or a sequence), outward."""
        h = cls.from_fmpq(q)
        return cls._make(-h.hi, h.hi.copy())

    @classmethod
    def zeros(cls, shape) -> FloatIntervalArray:
        return cls._make(np.zeros(shape), np.zeros(shape))

    #: the bounds are floats (not exact rationals)
    exact = False

    # ------------------------------------------------------------------ rounding hooks
    @staticmethod
    def _dn(x):
        return _down(x)

    @staticmethod
    def _upr(x):
        return _up(x)

    # ------------------------------------------------------------------ array protocol
    @property
    def shape(self):
        return self.lo.shape

    @property
    def size(self) -> int:
        return self.lo.size

    def __len__(self) -> int:
        return len(self.lo)

    def __getitem__(self, idx) -> FloatIntervalArray:
        return self._make(self.lo[idx], self.hi[idx])

    def __setitem__(self, idx, value) -> None:
        v = self._coerce(value)
        self.lo[idx] = v.lo
        self.hi[idx] = v.hi

    def reshape(self, *shape) -> FloatIntervalArray:
        return self._make(self.lo.reshape(*shape), self.hi.reshape(*shape))

    def broadcast_to(self, shape) -> FloatIntervalArray:
        return self._make(np.broadcast_to(self.lo, shape), np.broadcast_to(self.hi, shape))

    def copy(self) -> FloatIntervalArray:
        return self._make(self.lo.copy(), self.hi.copy())

    def __repr__(self) -> str:
        return f"{type(self).__name__}(lo={self.lo!r}, hi={self.hi!r})"

    # ------------------------------------------------------------------ queries
    @property
    def finite(self) -> np.ndarray:
        """True where both bounds are finite (the only entries a predicate may decide)."""
        return np.isfinite(self.lo) & np.isfinite(self.hi)

    @property
    def width(self) -> np.ndarray:
        """``hi − lo`` rounded up (a float array >= the exact width)."""
        return self._upr(self.hi - self.lo)

    def mag(self) -> np.ndarray:
        """``max |x|`` over each entry (exact: a bound)."""
        return np.maximum(np.abs(self.lo), np.abs(self.hi))

    def contains(self, other) -> np.ndarray:
        """Entrywise: does this enclosure contain ``other`` (an array, float or Interval)?
        Exact comparison of floats; for an Interval the test is on its outward enclosure,
        so True is certain."""
        o = self._coerce(other)
        return (self.lo <= o.lo) & (o.hi <= self.hi)

    def to_interval(self) -> Interval:
        """The exact rational interval of a one-entry array (floats are dyadic
        rationals, so this is exact). Raises InvalidNumberError for a non-finite bound."""
        if self.size != 1:
            raise InvalidShapeError(f"expected a one-entry array, got shape {self.shape}")
        lo, hi = float(self.lo.reshape(-1)[0]), float(self.hi.reshape(-1)[0])
        if not (math.isfinite(lo) and math.isfinite(hi)):
            raise InvalidNumberError(f"cannot convert a non-finite bound to an Interval: [{lo}, {hi}]")
        return Interval(Q(lo), Q(hi))

    def interval_at(self, k) -> Interval | None:
        """Entry ``k`` as an exact :class:`Interval` (None for a non-finite bound)."""
        lo, hi = float(self.lo[k]), float(self.hi[k])
        if not (math.isfinite(lo) and math.isfinite(hi)):
            return None
        return Interval(Q(lo), Q(hi))

    def rounded(self, bits: int = 80) -> FloatIntervalArray:
        """The shared algorithms round exact bounds to short dyadics after compound
        expressions; float bounds are short already: unchanged."""
        return self

    def trig(self):
        """``(sin, cos)`` enclosures of each entry (:func:`sin_cos`, Taylor)."""
        return self._sin_cos("taylor")

    # ------------------------------------------------------------------ arithmetic
    def __neg__(self):
        return self._make(-self.hi, -self.lo)

    def __pos__(self):
        return self

    def __add__(self, other):
        o = self._coerce(other)
        return self._make(self._dn(self.lo + o.lo), self._upr(self.hi + o.hi))

    __radd__ = __add__

    def __sub__(self, other):
        o = self._coerce(other)
        return self._make(self._dn(self.lo - o.hi), self._upr(self.hi - o.lo))

    def __rsub__(self, other):
        return self._coerce(other) - self

    def __mul__(self, other):
        if isinstance(other, (float, int)) and not isinstance(other, bool):
            f = _exact_float(other)
            if f is not None:
                return self._scale(f)
        o = self._coerce(other)
        if o.lo.ndim == 0 and o.lo == o.hi:  # times one exact float: two products
            return self._scale(float(o.lo))
        if self.lo.ndim == 0 and self.lo == self.hi:
            return o._scale(float(self.lo))
        a, b, c, d = self.lo, self.hi, o.lo, o.hi
        p1, p2, p3, p4 = a * c, a * d, b * c, b * d
        lo = np.minimum(np.minimum(p1, p2), np.minimum(p3, p4))
        hi = np.maximum(np.maximum(p1, p2), np.maximum(p3, p4))
        return self._make(self._dn(lo), self._upr(hi))

    __rmul__ = __mul__

    def _scale(self, f: float):
        if f == 1.0:
            return self
        if f == -1.0:
            return -self
        if f >= 0:
            lo, hi = self.lo * f, self.hi * f
        else:
            lo, hi = self.hi * f, self.lo * f
        return self._make(self._dn(lo), self._upr(hi))

    def square(self):
        """``x²`` over each entry: ``[0, max]`` when the entry contains 0 (tighter than
        ``x*x``). Lower bounds are clamped at 0 (a square is >= 0)."""
        a2, b2 = self.lo * self.lo, self.hi * self.hi
        pos = self.lo >= 0
        neg = self.hi <= 0
        lo = np.where(pos, a2, np.where(neg, b2, 0.0))
        hi = np.where(pos, b2, np.where(neg, a2, np.maximum(a2, b2)))
        # NaN in either bound falls through to the last branch and keeps hi NaN
        lo = np.where(pos | neg, np.maximum(self._dn(lo), 0.0), 0.0)
        return self._make(lo, self._upr(hi))

    def reciprocal(self):
        """``1/x`` over each entry; ``[-inf, inf]`` where the entry contains 0 (or is NaN)."""
        ok = (self.lo > 0) | (self.hi < 0)
        with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
            lo = np.where(ok, self._dn(1.0 / self.hi), -_INF)
            hi = np.where(ok, self._upr(1.0 / self.lo), _INF)
        return self._make(lo, hi)

    def __truediv__(self, other):
        if isinstance(other, (float, int)) and not isinstance(other, bool):
            f = _exact_float(other)
            if f is not None and f != 0:
                if f > 0:
                    lo, hi = self.lo / f, self.hi / f
                else:
                    lo, hi = self.hi / f, self.lo / f
                return self._make(self._dn(lo), self._upr(hi))
        return self._div(self._coerce(other))

    def __rtruediv__(self, other):
        return self._coerce(other)._div(self)

    def _div(self, o):
        r = self * o.reciprocal()
        ok = (o.lo > 0) | (o.hi < 0)
        if ok.all():
            return r
        # a divisor entry containing 0 (or NaN) gives [-inf, inf], whatever the dividend
        return self._make(np.where(ok, r.lo, -_INF), np.where(ok, r.hi, _INF))

    def __abs__(self):
        pos = self.lo >= 0
        neg = self.hi <= 0
        lo = np.where(pos, self.lo, np.where(neg, -self.hi, 0.0))
        hi = np.where(pos, self.hi, np.where(neg, -self.lo, np.maximum(-self.lo, self.hi)))
        return self._make(lo, hi)

    def hull(self, other):
        o = self._coerce(other)
        return self._make(np.minimum(self.lo, o.lo), np.maximum(self.hi, o.hi))

    def clip(self, lo: float, hi: float):
        """Entrywise intersection with ``[lo, hi]``; an entry disjoint from it becomes
        ``[lo, hi]`` (callers use this only where the true value is known to lie in
        ``[lo, hi]``, e.g. sines)."""
        a = np.maximum(self.lo, lo)
        b = np.minimum(self.hi, hi)
        bad = ~(a <= b)
        return self._make(np.where(bad, lo, a), np.where(bad, hi, b))

    # ------------------------------------------------------------------ predicates
    def sign(self) -> np.ndarray:
        """int8: +1 every point > 0, −1 every point < 0, 0 for ``[0, 0]``, otherwise (and
        for non-finite bounds) :data:`SIGN_UNDETERMINED`. Certified."""
        f = self.finite
        out = np.full(self.shape, SIGN_UNDETERMINED, dtype=np.int8)
        out[f & (self.lo > 0)] = 1
        out[f & (self.hi < 0)] = -1
        out[f & (self.lo == 0) & (self.hi == 0)] = 0
        return out

    def is_positive(self) -> np.ndarray:
        """Kleene int8: TRUE if every point is > 0, FALSE if every point is <= 0."""
        f = self.finite
        return np.where(f & (self.lo > 0), TRUTH_TRUE,
                        np.where(f & (self.hi <= 0), TRUTH_FALSE, TRUTH_UNDETERMINED)).astype(np.int8)

    def is_nonnegative(self) -> np.ndarray:
        """Kleene int8: TRUE if every point is >= 0, FALSE if every point is < 0."""
        f = self.finite
        return np.where(f & (self.lo >= 0), TRUTH_TRUE,
                        np.where(f & (self.hi < 0), TRUTH_FALSE, TRUTH_UNDETERMINED)).astype(np.int8)

    def is_zero(self) -> np.ndarray:
        """Kleene int8: TRUE for ``[0, 0]``, FALSE when 0 is certainly excluded."""
        f = self.finite
        return np.where(f & ((self.lo > 0) | (self.hi < 0)), TRUTH_FALSE,
                        np.where(f & (self.lo == 0) & (self.hi == 0), TRUTH_TRUE,
                                 TRUTH_UNDETERMINED)).astype(np.int8)

    # ------------------------------------------------------------------ trigonometry
    def _sin_cos(self, method: str):
        if method == "arb":
            return _sin_cos_arb(self)
        if method != "taylor":
            raise InvalidNumberError(f"expected method 'taylor' or 'arb', got {method!r}")
        return _sin_cos_taylor(self)


def l1_norm(x: FloatIntervalArray, y: FloatIntervalArray) -> FloatIntervalArray:
    """``|x| + |y|`` (an upper bound of the Euclidean norm of (x, y)); certified."""
    return abs(x) + abs(y)


def sin_cos(angles, *, method: str = "taylor"):
    """Certified ``(sin, cos)`` enclosures over each entry of an array of angle intervals
    (radians): a :class:`FloatIntervalArray`, or an :class:`Interval` / exact number /
    sequence of them (converted outward first).

    ``method="taylor"`` (default, vectorised): at each float endpoint x, k = round(2x/π),
    r = x − k·[π/2] in interval arithmetic, then the degree-17/16 Taylor polynomials of
    sin r and cos r in interval Horner form plus the Lagrange remainder bound (valid for
    |r| <= 0.8; |x| > 2²⁰ gives [-1, 1]); the range over ``[a, b]`` is the hull of the
    endpoint enclosures, raised to 1 / lowered to −1 where the interval may contain a
    maximum / minimum (``±π/2 + 2πj`` for sin, ``0, π + 2πj`` for cos). ``method="arb"``:
    :func:`exactgeo.intervals.sin_interval` / :func:`~exactgeo.intervals.cos_interval` of
    each distinct entry's exact bounds, outward. Both: certified, and every value is
    clipped to [-1, 1].
    """
    if not isinstance(angles, FloatIntervalArray):
        if isinstance(angles, Interval):
            angles = FloatIntervalArray.from_interval(angles)
        else:
            arr = np.asarray(angles, dtype=object)
            if arr.size and all(isinstance(v, Interval) for v in arr.reshape(-1)):
                angles = FloatIntervalArray.from_interval(arr)
            else:
                angles = FloatIntervalArray.from_fmpq(arr)
    return angles._sin_cos(method)
