"""Outward rounding without rounding modes, and outward conversion of exact numbers.

:func:`_down` / :func:`_up` move a bound computed by one operation rounded to nearest to a
float on the far side of the exact value (the argument is in :func:`_down`);
:func:`fmpq_to_float_down` / :func:`fmpq_to_float_up` and the helpers below convert exact
numbers to the floats that bracket them. Exact conversions; certified rounding.
"""

from __future__ import annotations

import math

import numpy as np
from flint import fmpq

from ..errors import InvalidNumberError
from ..intervals import Interval
from ..numbers import Q

__all__ = ["fmpq_to_float_down", "fmpq_to_float_up"]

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


def _as_exact(x):
    if isinstance(x, bool):
        raise InvalidNumberError("expected a number, got a bool")
    return Q(x)
