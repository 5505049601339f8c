"""Certified sine and cosine enclosures over float intervals, without numpy's sin/cos.

Two methods, both certified and clipped to [-1, 1]: a Taylor polynomial in interval
Horner form with its Lagrange remainder after a Cody-Waite reduction (vectorised), and the
arb enclosures of :func:`exactgeo.intervals.sin_interval` / ``cos_interval``, converted
outward. The functions take an interval array ``x`` and build their results with
``type(x)._make``, so they run in the caller's arithmetic (a
:class:`~.array.FloatIntervalArray` or a subclass of it).
"""

from __future__ import annotations

import math

import numpy as np
from flint import arb, ctx, fmpq

from ..intervals import Interval, cos_interval, sin_interval
from ..numbers import Q
from .rounding import fmpq_to_float_down, fmpq_to_float_up

__all__: list[str] = []

def _arb_interval_floats(fn, pair) -> tuple[float, float]:
    iv = fn(Interval(Q(pair[0]), Q(pair[1])))
    return fmpq_to_float_down(iv.lo), fmpq_to_float_up(iv.hi)


def _sin_cos_arb(x):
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
_PHASES_LO = np.array([[_HALF_PI[0]], [-_HALF_PI[1]], [0.0], [_PI[0]]])
_PHASES_HI = np.array([[_HALF_PI[1]], [-_HALF_PI[0]], [0.0], [_PI[1]]])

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
    ph = cls._make(_PHASES_LO, _PHASES_HI)  # the same bounds in the caller's arithmetic
    inv = cls._make(np.array(_INV_TWO_PI[0]), np.array(_INV_TWO_PI[1]))
    ta = (cls._make(a, a) - ph) * inv  # (4, N)
    tb = (cls._make(b, b) - ph) * inv
    with np.errstate(invalid="ignore"):
        return ~(np.ceil(ta.lo) > np.floor(tb.hi))


def _sin_cos_taylor(x):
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
