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
"""

from __future__ import annotations

import math
from fractions import Fraction
from numbers import Integral

import numpy as np
from flint import arb, ctx, fmpq

from .errors import DegenerateError, InvalidNumberError, InvalidShapeError
from .intervals import Interval, cos_interval, sin_interval
from .numbers import Q
from .signs import Truth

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

TRUTH_TRUE = np.int8(1)
TRUTH_UNDETERMINED = np.int8(0)
TRUTH_FALSE = np.int8(-1)
SIGN_UNDETERMINED = np.int8(2)

# One ulp of any finite x is at most |x|·2⁻⁵² (normal x) and 2⁻¹⁰⁷⁴ near 0.
_REL = 2.0**-52
_ETA = math.ulp(0.0)  # 2⁻¹⁰⁷⁴, the smallest subnormal
_INF = math.inf
#: Arrays up to this size are rounded with np.nextafter (one call, slower per entry);
#: larger ones with the |x|·2⁻⁵² + 2⁻¹⁰⁷⁴ offset (four cheap passes).
_SMALL = 400


def _down(x):
    """A float ``<=`` every real within half an ulp of ``x`` (x computed by one operation
    rounded to nearest).

    Small arrays use ``np.nextafter`` (the adjacent float, one ulp away, which is also
    beyond v). Proof for the offset. Let U be the spacing of the floats in x's binade (U = ETA for subnormal x), so
    the exact value v has |v − x| <= U/2. The offset t = fl(fl(|x|·2⁻⁵²) + ETA) is >= U:
    |x|·2⁻⁵² >= U, it is exact when normal and otherwise rounds to a multiple of ETA that
    is still >= U; adding ETA and rounding cannot go below a float already below. Then
    x − t <= x − U, and x − U is a float (also at a binade boundary), so by monotonicity of
    rounding fl(x − t) <= x − U <= v. Infinities and NaN stay non-finite.
    """
    if type(x) is np.ndarray and x.ndim:
        if x.size <= _SMALL:  # one call; nextafter is exactly one ulp down
            return np.nextafter(x, -_INF)
        t = np.abs(x)
        t *= _REL
        t += _ETA
        return np.subtract(x, t, out=t)
    return x - (np.abs(x) * _REL + _ETA)


def _up(x):
    """A float ``>=`` every real within half an ulp of ``x`` (mirror of :func:`_down`)."""
    if type(x) is np.ndarray and x.ndim:
        if x.size <= _SMALL:
            return np.nextafter(x, _INF)
        t = np.abs(x)
        t *= _REL
        t += _ETA
        return np.add(x, t, out=t)
    return x + (np.abs(x) * _REL + _ETA)


# --------------------------------------------------------------------------- conversions
def fmpq_to_float_down(q) -> float:
    """The largest float ``<= q`` for an exact number ``q`` (anything :func:`Q` accepts);
    ``-inf`` below the float range. Exact."""
    q = Q(q)
    p, d = int(q.p), int(q.q)
    try:
        f = p / d  # CPython's int true division is correctly rounded
    except OverflowError:
        return -_INF if p < 0 else float(np.finfo(np.float64).max)
    while _cmp_float(f, p, d) > 0:
        f = math.nextafter(f, -_INF)
    return f


def fmpq_to_float_up(q) -> float:
    """The smallest float ``>= q``; ``+inf`` above the float range. Exact."""
    q = Q(q)
    p, d = int(q.p), int(q.q)
    try:
        f = p / d
    except OverflowError:
        return _INF if p > 0 else -float(np.finfo(np.float64).max)
    while _cmp_float(f, p, d) < 0:
        f = math.nextafter(f, _INF)
    return f


_D_MAX = 2**1022


def _fmpq_pair(q: fmpq) -> tuple[float, float]:
    """(largest float <= q, smallest float >= q) with one division: p/d is correctly
    rounded (CPython), so q lies between it and its neighbour on the side of q."""
    p, d = int(q.p), int(q.q)
    try:
        f = p / d
    except OverflowError:
        return fmpq_to_float_down(q), fmpq_to_float_up(q)
    if d & (d - 1) == 0 and d <= _D_MAX and -(2**53) <= p <= 2**53:
        return f, f  # a dyadic with a short numerator and no underflow is a float
    c = _cmp_float(f, p, d)
    if c == 0:
        return f, f
    if c > 0:
        return math.nextafter(f, -_INF), f
    return f, math.nextafter(f, _INF)


def _dyadic_floats(values) -> np.ndarray | None:
    """The floats of a sequence of fmpq when every one is a float exactly (numerator of
    at most 53 bits, power-of-two denominator of at most 2^1022), else None. Exact: both
    parts convert exactly and the quotient by a power of two is exact (no underflow at
    these sizes)."""
    if not len(values) or not all(type(v) is fmpq for v in values):
        return None
    ps = [int(v.p) for v in values]
    qs = [int(v.q) for v in values]
    if any(q & (q - 1) or q > _D_MAX or not -(2**53) <= p <= 2**53 for p, q in zip(ps, qs)):
        return None
    return np.array(ps, dtype=np.float64) / np.array(qs, dtype=np.float64)


def _cmp_float(f: float, p: int, d: int) -> int:
    """sign(f − p/d) exactly (d > 0, f finite or infinite)."""
    if math.isinf(f):
        return 1 if f > 0 else -1
    n, m = f.as_integer_ratio()
    a, b = n * d, p * m
    return (a > b) - (a < b)


def _exact_float(x) -> float | None:
    """``x`` as a float when it is exactly one (float, small int, dyadic), else None."""
    if isinstance(x, bool):
        raise InvalidNumberError("expected a number, got a bool")
    if isinstance(x, (float, np.floating)):
        x = float(x)
        if math.isnan(x):
            raise InvalidNumberError("expected a number, got NaN")
        return x
    if isinstance(x, (int, np.integer)):
        if abs(int(x)) <= 2**53:
            return float(x)
        return None
    return None


def _outward_pair(x) -> tuple[float, float]:
    f = _exact_float(x)
    if f is not None:
        return f, f
    if isinstance(x, Interval):
        return fmpq_to_float_down(x.lo), fmpq_to_float_up(x.hi)
    q = _as_exact(x)
    return fmpq_to_float_down(q), fmpq_to_float_up(q)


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

    def mig(self) -> np.ndarray:
        """``min |x|`` over each entry (0 when the entry contains 0; exact)."""
        m = np.minimum(np.abs(self.lo), np.abs(self.hi))
        return np.where((self.lo <= 0) & (self.hi >= 0), 0.0, m)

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

    def to_intervals(self) -> list[Interval]:
        """Every entry (C order) as an exact :class:`Interval` (see :meth:`to_interval`)."""
        return [self[k].to_interval() for k in np.ndindex(self.shape)]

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


def _as_exact(x):
    if isinstance(x, bool):
        raise InvalidNumberError("expected a number, got a bool")
    return Q(x)


# --------------------------------------------------------------------------- truths
def truth_and(*ts) -> np.ndarray:
    """Kleene AND of int8 truth arrays (FALSE dominates)."""
    out = ts[0]
    for t in ts[1:]:
        out = np.minimum(out, t)
    return out


def truth_or(*ts) -> np.ndarray:
    """Kleene OR of int8 truth arrays (TRUE dominates)."""
    out = ts[0]
    for t in ts[1:]:
        out = np.maximum(out, t)
    return out


def truth_not(t) -> np.ndarray:
    """Kleene NOT (UNDETERMINED stays UNDETERMINED)."""
    return (-np.asarray(t)).astype(np.int8)


def as_truth(t) -> Truth:
    """One Kleene int8 value as an :class:`exactgeo.signs.Truth` (:meth:`Truth.from_code`)."""
    return Truth.from_code(t)


def l1_norm(x: FloatIntervalArray, y: FloatIntervalArray) -> FloatIntervalArray:
    """``|x| + |y|`` (an upper bound of the Euclidean norm of (x, y)); certified."""
    return abs(x) + abs(y)


# --------------------------------------------------------------------------- sin / cos
def _arb_interval_floats(fn, pair) -> tuple[float, float]:
    iv = fn(Interval(Q(pair[0]), Q(pair[1])))
    return fmpq_to_float_down(iv.lo), fmpq_to_float_up(iv.hi)


def _sin_cos_arb(x: FloatIntervalArray):
    """Per distinct entry: exactgeo's arb enclosures of sin and cos of the exact rational
    interval of the entry's float bounds, converted outward. Non-finite entries give
    [-1, 1]."""
    lo, hi = x.lo.reshape(-1), x.hi.reshape(-1)
    n = lo.size
    s_lo, s_hi = np.empty(n), np.empty(n)
    c_lo, c_hi = np.empty(n), np.empty(n)
    seen: dict = {}
    for k in range(n):
        key = (float(lo[k]), float(hi[k]))
        hit = seen.get(key)
        if hit is None:
            if not (math.isfinite(key[0]) and math.isfinite(key[1])):
                hit = (-1.0, 1.0, -1.0, 1.0)
            else:
                hit = _arb_interval_floats(sin_interval, key) + _arb_interval_floats(cos_interval, key)
            seen[key] = hit
        s_lo[k], s_hi[k], c_lo[k], c_hi[k] = hit
    cls = type(x)
    sh = x.shape
    return (cls._make(s_lo.reshape(sh), s_hi.reshape(sh)),
            cls._make(c_lo.reshape(sh), c_hi.reshape(sh)))


def _arb_const(expr) -> tuple[float, float]:
    with ctx.workprec(128):
        b = expr()
        lo, hi = b.lower(), b.upper()
        m, e = lo.man_exp()
        lo_q = fmpq(int(m) * 2 ** int(e)) if int(e) >= 0 else fmpq(int(m), 2 ** (-int(e)))
        m, e = hi.man_exp()
        hi_q = fmpq(int(m) * 2 ** int(e)) if int(e) >= 0 else fmpq(int(m), 2 ** (-int(e)))
    return fmpq_to_float_down(lo_q), fmpq_to_float_up(hi_q)


#: float enclosures of pi/2, pi, 2 pi and -pi/2 (from arb at 128 bits, outward)
_HALF_PI = _arb_const(lambda: arb.pi() / 2)
_PI = _arb_const(lambda: arb.pi())
_TWO_PI = _arb_const(lambda: 2 * arb.pi())

_INV_TWO_PI = _arb_const(lambda: 1 / (2 * arb.pi()))
#: the phases of the extrema: pi/2, -pi/2, 0, pi (rows), outward
_PHASES = FloatIntervalArray._make(
    np.array([[_HALF_PI[0]], [-_HALF_PI[1]], [0.0], [_PI[0]]]),
    np.array([[_HALF_PI[1]], [-_HALF_PI[0]], [0.0], [_PI[1]]]))

#: pi/2 = _C1 + _C2: _C1 has 32 significant bits, _C2 is enclosed (from arb, outward)
_C1 = math.floor(math.pi / 2 * 2.0**31) / 2.0**31
_C2 = _arb_const(lambda: arb.pi() / 2 - arb(_C1))

#: Taylor degree: sin r = sum_{j<=_K} (-1)^j r^(2j+1)/(2j+1)! + R, |R| <= |r|^(2K+3)/(2K+3)!;
#: cos r = sum_{j<=_K} (-1)^j r^(2j)/(2j)! + R, |R| <= |r|^(2K+2)/(2K+2)! (Lagrange form;
#: every derivative of sin and cos is bounded by 1). Valid for |r| <= _R_MAX.
_K = 8
_R_MAX = 0.8
#: Arguments beyond this magnitude get [-1, 1] (sound, only loose).
_X_MAX = 2.0**20


def _coef(q) -> tuple[float, float]:
    return fmpq_to_float_down(q), fmpq_to_float_up(q)


_SIN_COEF = [_coef(fmpq((-1) ** j, math.factorial(2 * j + 1))) for j in range(_K + 1)]
_COS_COEF = [_coef(fmpq((-1) ** j, math.factorial(2 * j))) for j in range(_K + 1)]
_R_SIN = fmpq_to_float_up(Q(_R_MAX) ** (2 * _K + 3) / math.factorial(2 * _K + 3))
_R_COS = fmpq_to_float_up(Q(_R_MAX) ** (2 * _K + 2) / math.factorial(2 * _K + 2))
_INV_FACT_SIN = fmpq_to_float_up(fmpq(1, math.factorial(2 * _K + 3)))
_INV_FACT_COS = fmpq_to_float_up(fmpq(1, math.factorial(2 * _K + 2)))


def _coef_rows(cls, j):
    return cls._make(np.array([[_SIN_COEF[j][0]], [_COS_COEF[j][0]]]),
                     np.array([[_SIN_COEF[j][1]], [_COS_COEF[j][1]]]))


def _const(cls, pair):
    return cls._make(np.array(pair[0]), np.array(pair[1]))


def _sin_cos_points(cls, x: np.ndarray):
    """Certified enclosures of sin x and cos x at exact float points x (1-D array)."""
    bad = ~(np.abs(x) <= _X_MAX)  # also NaN / inf
    xs = np.where(bad, 0.0, x)
    k = np.rint(xs * (2.0 / math.pi))  # any integer k is correct; this one keeps |r| small
    # Cody-Waite: pi/2 = C1 + C2 with C1 a float of 32 significant bits and C2 enclosed by
    # an interval. k*C1 is exact (|k| < 2^21: at most 53 bits), and x - k*C1 is exact too
    # (Sterbenz: for k != 0, x and k*C1 have one sign and are within a factor 2, since
    # |x - k pi/2| <= pi/4 (1 + 2^-50) and |k| >= 1; for k = 0 it is x). Only the k*C2 term
    # is rounded, outward.
    r1 = xs - k * _C1
    r = cls._make(r1, r1) - cls._make(k, k) * _const(cls, _C2)
    bad = bad | ~(r.mag() <= _R_MAX)
    s = r.square()
    # both polynomials in one Horner pass: row 0 sine, row 1 cosine coefficients
    p = _coef_rows(cls, _K)
    for j in range(_K - 1, -1, -1):
        p = p * s + _coef_rows(cls, j)
    ps, pc = p[0], p[1]
    # Lagrange remainders, scaled to |r|: s_hi^(K+1) |r| / (2K+3)!  and  s_hi^(K+1) / (2K+2)!
    # (every factor rounded up; s_hi >= r^2 >= 0)
    sp = np.where(bad, 0.0, s.hi)
    pw = sp
    for _ in range(_K):
        pw = cls._upr(pw * sp)
    rs = np.minimum(cls._upr(cls._upr(pw * r.mag()) * _INV_FACT_SIN), _R_SIN)
    rc = np.minimum(cls._upr(pw * _INV_FACT_COS), _R_COS)
    sin_r = ps * r + cls._make(-rs, rs)
    cos_r = pc + cls._make(-rc, rc)
    q = np.mod(k, 4).astype(np.int64)
    # sin(r + q pi/2) and cos(r + q pi/2)
    s_lo = np.choose(q, [sin_r.lo, cos_r.lo, -sin_r.hi, -cos_r.hi])
    s_hi = np.choose(q, [sin_r.hi, cos_r.hi, -sin_r.lo, -cos_r.lo])
    c_lo = np.choose(q, [cos_r.lo, -sin_r.hi, -cos_r.hi, sin_r.lo])
    c_hi = np.choose(q, [cos_r.hi, -sin_r.lo, -cos_r.lo, sin_r.hi])
    # sin 0 = 0 and cos 0 = 1 exactly (keeps exact zeros exact downstream)
    zero = x == 0
    s_lo, s_hi = np.where(zero, 0.0, s_lo), np.where(zero, 0.0, s_hi)
    c_lo, c_hi = np.where(zero, 1.0, c_lo), np.where(zero, 1.0, c_hi)
    s_lo = np.where(bad, -1.0, np.maximum(s_lo, -1.0))
    s_hi = np.where(bad, 1.0, np.minimum(s_hi, 1.0))
    c_lo = np.where(bad, -1.0, np.maximum(c_lo, -1.0))
    c_hi = np.where(bad, 1.0, np.minimum(c_hi, 1.0))
    return s_lo, s_hi, c_lo, c_hi


def _may_contain_phases(cls, a, b) -> np.ndarray:
    """Row r: could ``[a, b]`` contain ``phase_r + 2 pi j`` for an integer j, for the
    phases pi/2 (max of sin), -pi/2 (min of sin), 0 (max of cos), pi (min of cos)?  True
    whenever it does (and when the float bounds are too loose to exclude it): j >= (a -
    phase)/2pi >= ceil(lower bound) and j <= floor(upper bound of (b - phase)/2pi)."""
    ph = _PHASES if cls._upr is FloatIntervalArray._upr else cls._make(_PHASES.lo, _PHASES.hi)
    inv = cls._make(np.array(_INV_TWO_PI[0]), np.array(_INV_TWO_PI[1]))
    ta = (cls._make(a, a) - ph) * inv  # (4, N)
    tb = (cls._make(b, b) - ph) * inv
    with np.errstate(invalid="ignore"):
        return ~(np.ceil(ta.lo) > np.floor(tb.hi))


def _sin_cos_taylor(x: FloatIntervalArray):
    cls = type(x)
    sh = x.shape
    lo = np.asarray(x.lo, dtype=np.float64).reshape(-1)
    hi = np.asarray(x.hi, dtype=np.float64).reshape(-1)
    # distinct entries only (paths often repeat an angle)
    if lo.size > 4:
        key = lo + 1j * hi
        uniq, inv = np.unique(key, return_inverse=True)
        inv = inv.reshape(-1)
        ulo, uhi = uniq.real.copy(), uniq.imag.copy()
    else:
        ulo, uhi, inv = lo, hi, None
    npts = ulo.size
    pts = np.concatenate([ulo, uhi])
    s_lo, s_hi, c_lo, c_hi = _sin_cos_points(cls, pts)
    sl = np.minimum(s_lo[:npts], s_lo[npts:])
    sh_ = np.maximum(s_hi[:npts], s_hi[npts:])
    cl = np.minimum(c_lo[:npts], c_lo[npts:])
    ch = np.maximum(c_hi[:npts], c_hi[npts:])
    point = ulo == uhi
    if not point.all():
        wide = ~((cls._make(uhi, uhi) - cls._make(ulo, ulo)).hi < _TWO_PI[0])
        wide |= ~np.isfinite(ulo) | ~np.isfinite(uhi)
        crit = _may_contain_phases(cls, ulo, uhi) & ~point
        sh_ = np.where(crit[0], 1.0, sh_)
        sl = np.where(crit[1], -1.0, sl)
        ch = np.where(crit[2], 1.0, ch)
        cl = np.where(crit[3], -1.0, cl)
        sl, sh_ = np.where(wide, -1.0, sl), np.where(wide, 1.0, sh_)
        cl, ch = np.where(wide, -1.0, cl), np.where(wide, 1.0, ch)
    if inv is not None:
        sl, sh_, cl, ch = sl[inv], sh_[inv], cl[inv], ch[inv]
    return (cls._make(sl.reshape(sh), sh_.reshape(sh)), cls._make(cl.reshape(sh), ch.reshape(sh)))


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
