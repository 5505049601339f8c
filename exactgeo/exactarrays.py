"""Arrays of exact rational intervals with the interface of the float interval arrays.

An :class:`ExactIntervalArray` holds two numpy object arrays ``lo`` and ``hi`` of ``fmpq``
bounds and a boolean array ``ok`` (False: the entry is unbounded, e.g. a quotient by an
interval that contains 0). It offers the operations of
:class:`exactgeo.floatintervals.FloatIntervalArray` (``+ − × /``, ``square``, ``abs``,
``hull``, ``clip``, indexing, ``where``, ``concatenate``, the Kleene predicates
``sign`` / ``is_positive`` / ``is_nonnegative`` / ``is_zero``, ``trig``), so that one
algorithm written against that interface runs on either arithmetic: the float one for
speed, this one where the floats leave a decision open (the filter of CGAL's kernels).

Arithmetic is exact interval arithmetic (:class:`exactgeo.intervals.Interval` entry by
entry): every result contains every exact result (the inclusion property); sines and
cosines are the arb enclosures of :func:`~exactgeo.intervals.sin_interval` /
:func:`~exactgeo.intervals.cos_interval`. :meth:`~ExactIntervalArray.rounded` rounds the
bounds outward to short dyadics (sound: it only widens), as the scalar code does after a
compound expression. Predicates answer UNDETERMINED (code 0, or 2 for signs) on an
unbounded entry: never a wrong certain answer.
"""

from __future__ import annotations

import numpy as np
from flint import fmpq

from .errors import InvalidNumberError, InvalidShapeError
from .intervals import Interval, _round_dyadic, cos_interval, sin_interval
from .numbers import Q

__all__ = ["ExactIntervalArray"]

_T, _U, _F = np.int8(1), np.int8(0), np.int8(-1)
_SIGN_U = np.int8(2)
_ZERO = fmpq(0)
_ONE = fmpq(1)


def _obj(values, shape=None) -> np.ndarray:
    arr = np.empty(len(values), dtype=object)
    arr[:] = values
    return arr if shape is None else arr.reshape(shape)


def _exact(x) -> fmpq:
    if isinstance(x, bool):
        raise InvalidNumberError("expected a number, got a bool")
    if type(x) is fmpq:
        return x
    if isinstance(x, (float, np.floating)):
        return Q(float(x))
    if isinstance(x, np.integer):
        return fmpq(int(x))
    return Q(x)


class ExactIntervalArray:
    """An array of closed rational intervals ``[lo, hi]`` (exact ``fmpq`` bounds)."""

    __slots__ = ("hi", "lo", "ok", "pt")
    __array_ufunc__ = None

    #: the scalar type of the bounds
    exact = True

    # ------------------------------------------------------------------ construction
    @classmethod
    def _make(cls, lo, hi, ok=None, pt=False) -> ExactIntervalArray:
        """Internal: no checks. ``pt``: every entry is a point (then ``hi`` may be the
        very array ``lo``; :meth:`__setitem__` separates them first)."""
        obj = object.__new__(cls)
        obj.lo = lo
        obj.hi = hi
        obj.ok = np.ones(np.shape(lo), dtype=bool) if ok is None else ok
        obj.pt = pt
        return obj

    @classmethod
    def from_fmpq(cls, x) -> ExactIntervalArray:
        """Point intervals of exact numbers (a scalar or a nested sequence)."""
        arr = np.asarray(x, dtype=object)
        flat = [_exact(v) for v in arr.reshape(-1)]
        lo = _obj(flat, arr.shape)
        return cls._make(lo, lo, None, True)

    @classmethod
    def from_interval(cls, iv) -> ExactIntervalArray:
        """The intervals of :class:`Interval` values (one, or a sequence)."""
        if isinstance(iv, Interval):
            return cls._make(_obj([iv.lo], ()), _obj([iv.hi], ()))
        arr = np.asarray(iv, dtype=object)
        vals = list(arr.reshape(-1))
        if not all(isinstance(v, Interval) for v in vals):
            raise InvalidNumberError("expected Interval values")
        return cls._make(_obj([v.lo for v in vals], arr.shape),
                         _obj([v.hi for v in vals], arr.shape))

    @classmethod
    def from_bounds(cls, lo, hi) -> ExactIntervalArray:
        """Entries ``[lo_k, hi_k]`` from two sequences of exact bounds."""
        return cls._make(_obj([_exact(v) for v in lo]), _obj([_exact(v) for v in hi]))

    @staticmethod
    def bounds_of(iv: Interval) -> tuple:
        """The bounds this arithmetic stores for an exact interval (exact)."""
        return iv.lo, iv.hi

    @classmethod
    def point(cls, x) -> ExactIntervalArray:
        return cls.from_fmpq(x)

    @classmethod
    def symmetric(cls, q) -> ExactIntervalArray:
        """``[-q, q]`` for exact q >= 0 (a number or a sequence)."""
        h = cls.from_fmpq(q)
        return cls._make(-h.hi, h.hi.copy())

    @classmethod
    def zeros(cls, shape) -> ExactIntervalArray:
        z = np.full(shape, _ZERO, dtype=object)
        return cls._make(z, z.copy())

    @classmethod
    def empty_like_shape(cls, shape) -> ExactIntervalArray:
        """An array to be assigned: every entry unbounded until then."""
        z = np.full(shape, _ZERO, dtype=object)
        return cls._make(z, z.copy(), np.zeros(shape, dtype=bool))

    @classmethod
    def concatenate(cls, arrays, axis: int = 0) -> ExactIntervalArray:
        arrays = [cls._coerce(a) for a in arrays]
        return cls._make(np.concatenate([a.lo for a in arrays], axis),
                         np.concatenate([a.hi for a in arrays], axis),
                         np.concatenate([a.ok for a in arrays], axis))

    @classmethod
    def where(cls, cond, a, b) -> ExactIntervalArray:
        a, b = cls._coerce(a), cls._coerce(b)
        return cls._make(np.where(cond, a.lo, b.lo), np.where(cond, a.hi, b.hi),
                         np.where(cond, a.ok, b.ok))

    @classmethod
    def _coerce(cls, x) -> ExactIntervalArray:
        if isinstance(x, ExactIntervalArray):
            return x
        if isinstance(x, Interval):
            return cls.from_interval(x)
        if isinstance(x, np.ndarray):
            return cls.from_fmpq(x)
        q = _exact(x)
        a = _obj([q], ())
        return cls._make(a, a, None, True)

    # ------------------------------------------------------------------ array protocol
    @property
    def shape(self):
        return self.lo.shape

    @property
    def size(self) -> int:
        return self.lo.size

    def __len__(self) -> int:
        return len(self.lo)

    def __getitem__(self, idx) -> ExactIntervalArray:
        lo = self.lo[idx]
        return self._make(lo, lo if self.pt else self.hi[idx], self.ok[idx], self.pt)

    def __setitem__(self, idx, value) -> None:
        v = self._coerce(value)
        if self.hi is self.lo:
            self.hi = self.hi.copy()
        self.pt = False
        self.lo[idx] = v.lo
        self.hi[idx] = v.hi
        self.ok[idx] = v.ok

    def reshape(self, *shape) -> ExactIntervalArray:
        lo = self.lo.reshape(*shape)
        return self._make(lo, lo if self.pt else self.hi.reshape(*shape),
                          self.ok.reshape(*shape), self.pt)

    def broadcast_to(self, shape) -> ExactIntervalArray:
        return self._make(np.broadcast_to(self.lo, shape), np.broadcast_to(self.hi, shape),
                          np.broadcast_to(self.ok, shape))

    def copy(self) -> ExactIntervalArray:
        return self._make(self.lo.copy(), self.hi.copy(), self.ok.copy())

    def __repr__(self) -> str:
        return f"ExactIntervalArray(lo={self.lo!r}, hi={self.hi!r}, ok={self.ok!r})"

    # ------------------------------------------------------------------ queries
    @property
    def finite(self) -> np.ndarray:
        return self.ok.copy()

    def mag(self) -> np.ndarray:
        """``max |x|`` of each entry (object array of fmpq)."""
        return np.maximum(np.abs(self.lo), np.abs(self.hi))

    def interval_at(self, k) -> Interval | None:
        """Entry ``k`` as an :class:`Interval` (None when unbounded)."""
        if not self.ok[k]:
            return None
        return Interval(self.lo[k], self.hi[k])

    def to_interval(self) -> Interval:
        if self.size != 1:
            raise InvalidShapeError(f"expected a one-entry array, got shape {self.shape}")
        iv = self.reshape(-1).interval_at(0)
        if iv is None:
            raise InvalidNumberError("cannot convert an unbounded entry to an Interval")
        return iv

    # ------------------------------------------------------------------ arithmetic
    def __neg__(self):
        if self.pt:
            n = -self.lo
            return self._make(n, n, self.ok, True)
        return self._make(-self.hi, -self.lo, self.ok)

    def __pos__(self):
        return self

    def __add__(self, other):
        o = self._coerce(other)
        if self.pt and o.pt:
            r = self.lo + o.lo
            return self._make(r, r, self.ok & o.ok, True)
        return self._make(self.lo + o.lo, self.hi + o.hi, self.ok & o.ok)

    __radd__ = __add__

    def __sub__(self, other):
        o = self._coerce(other)
        if self.pt and o.pt:
            r = self.lo - o.lo
            return self._make(r, r, self.ok & o.ok, True)
        return self._make(self.lo - o.hi, self.hi - o.lo, self.ok & o.ok)

    def __rsub__(self, other):
        return self._coerce(other) - self

    def __mul__(self, other):
        o = self._coerce(other)
        if o.pt and not self.pt:
            self, o = o, self
        if self.pt:  # a point times an interval: two products
            if o.pt:
                r = self.lo * o.lo
                return self._make(r, r, self.ok & o.ok, True)
            p1, p2 = self.lo * o.lo, self.lo * o.hi
            return self._make(np.minimum(p1, p2), np.maximum(p1, p2), self.ok & o.ok)
        a, b, c, d = self.lo, self.hi, o.lo, o.hi
        p1, p2, p3, p4 = a * c, a * d, b * c, b * d
        lo = np.minimum(np.minimum(p1, p2), np.minimum(p3, p4))
        hi = np.maximum(np.maximum(p1, p2), np.maximum(p3, p4))
        return self._make(lo, hi, self.ok & o.ok)

    __rmul__ = __mul__

    def _scale(self, f):
        f = _exact(f)
        if f >= 0:
            return self._make(self.lo * f, self.hi * f, self.ok)
        return self._make(self.hi * f, self.lo * f, self.ok)

    def square(self):
        a2, b2 = self.lo * self.lo, self.hi * self.hi
        pos = self.lo >= 0
        neg = self.hi <= 0
        lo = np.where(pos, a2, np.where(neg, b2, _ZERO))
        hi = np.where(pos, b2, np.where(neg, a2, np.maximum(a2, b2)))
        return self._make(lo, hi, self.ok)

    def reciprocal(self):
        """``1/x``; an entry that contains 0 becomes unbounded."""
        good = (self.lo > 0) | (self.hi < 0)
        lo = np.where(good, self.hi, _ONE)
        hi = np.where(good, self.lo, _ONE)
        return self._make(_ONE / lo, _ONE / hi, self.ok & good)

    def __truediv__(self, other):
        return self * self._coerce(other).reciprocal()

    def __rtruediv__(self, other):
        return self._coerce(other) * self.reciprocal()

    def __abs__(self):
        pos = self.lo >= 0
        neg = self.hi <= 0
        lo = np.where(pos, self.lo, np.where(neg, -self.hi, _ZERO))
        hi = np.where(pos, self.hi, np.where(neg, -self.lo, np.maximum(-self.lo, self.hi)))
        return self._make(lo, hi, self.ok)

    def hull(self, other):
        o = self._coerce(other)
        return self._make(np.minimum(self.lo, o.lo), np.maximum(self.hi, o.hi), self.ok & o.ok)

    def clip(self, lo, hi):
        """Entrywise intersection with ``[lo, hi]``; an entry disjoint from it (or
        unbounded) becomes ``[lo, hi]`` (for values known to lie in ``[lo, hi]``)."""
        lo, hi = _exact(lo), _exact(hi)
        a = np.maximum(self.lo, lo)
        b = np.minimum(self.hi, hi)
        bad = ~((a <= b) & self.ok)
        return self._make(np.where(bad, lo, a), np.where(bad, hi, b), np.ones(self.shape, bool))

    def rounded(self, bits: int = 80):
        """Bounds rounded outward to dyadics of about ``bits`` bits (sound: widens)."""
        lo = _obj([_round_dyadic(x, bits, True) for x in self.lo.reshape(-1)], self.shape)
        hi = _obj([_round_dyadic(x, bits, False) for x in self.hi.reshape(-1)], self.shape)
        return self._make(lo, hi, self.ok)

    # ------------------------------------------------------------------ predicates
    def sign(self) -> np.ndarray:
        """int8: +1 / −1 / 0 (for [0, 0]) when certain, 2 otherwise."""
        ok = self.ok
        if self.pt:
            pos, neg = self.lo > 0, self.lo < 0
            out = pos.astype(np.int8) - neg.astype(np.int8)
            out[~ok] = _SIGN_U
            return out
        out = np.full(self.shape, _SIGN_U, dtype=np.int8)
        out[ok & (self.lo > 0)] = 1
        out[ok & (self.hi < 0)] = -1
        out[ok & (self.lo == 0) & (self.hi == 0)] = 0
        return out

    def _kleene(self, true, false) -> np.ndarray:
        ok = self.ok
        return np.where(ok & true, _T, np.where(ok & false, _F, _U)).astype(np.int8)

    def is_positive(self) -> np.ndarray:
        return self._kleene(self.lo > 0, self.hi <= 0)

    def is_nonnegative(self) -> np.ndarray:
        return self._kleene(self.lo >= 0, self.hi < 0)

    def is_zero(self) -> np.ndarray:
        return self._kleene((self.lo == 0) & (self.hi == 0), (self.lo > 0) | (self.hi < 0))

    # ------------------------------------------------------------------ trigonometry
    def trig(self):
        """``(sin, cos)`` enclosures of each entry (arb, exact rational bounds)."""
        lo, hi, ok = self.lo.reshape(-1), self.hi.reshape(-1), self.ok.reshape(-1)
        seen: dict = {}
        s_lo, s_hi, c_lo, c_hi = [], [], [], []
        for a, b, good in zip(lo, hi, ok):
            key = (a, b) if good else None
            hit = seen.get(key)
            if hit is None:
                if good:
                    iv = Interval(a, b)
                    s, c = sin_interval(iv), cos_interval(iv)
                    hit = (s.lo, s.hi, c.lo, c.hi)
                else:
                    hit = (-_ONE, _ONE, -_ONE, _ONE)
                seen[key] = hit
            s_lo.append(hit[0])
            s_hi.append(hit[1])
            c_lo.append(hit[2])
            c_hi.append(hit[3])
        sh = self.shape

        def make(lo, hi):
            if lo == hi:  # exact values (e.g. the angle 0): a point array
                a = _obj(lo, sh)
                return self._make(a, a, None, True)
            return self._make(_obj(lo, sh), _obj(hi, sh))

        return make(s_lo, s_hi), make(c_lo, c_hi)
