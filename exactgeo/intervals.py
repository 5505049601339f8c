"""Closed rational intervals with exact arithmetic, and certified trigonometric enclosures.

An :class:`Interval` ``[lo, hi]`` holds two exact ``fmpq`` bounds (``lo <= hi``).
Arithmetic is exact interval arithmetic: the result of ``x op y`` contains ``a op b`` for
every ``a`` in ``x`` and ``b`` in ``y`` (the inclusion property) and is the tightest
interval that does, for +, -, *, / and powers. Correlations between operands are not
tracked (the dependency problem): an expression that repeats a variable gets a sound but
wider enclosure.

:func:`sin_interval` and :func:`cos_interval` enclose the range of sin / cos over an
interval of angles (radians); :func:`arb_to_interval` turns an arb ball into a rational
interval, outward. These are sound: the true range is always contained.
"""

from __future__ import annotations

from flint import arb, ctx, fmpq

from .errors import DegenerateError, InvalidNumberError, SingularEnclosureError
from .numbers import Q
from .signs import UNDETERMINED, Sign, Truth

__all__ = [
    "Interval",
    "as_interval",
    "arb_to_interval",
    "sin_interval",
    "cos_interval",
    "TRIG_PRECISION_BITS",
]

#: Working precision (bits) of the arb evaluations behind the trigonometric enclosures.
TRIG_PRECISION_BITS = 96


def _arb_bound(b: arb) -> fmpq:
    """An exact arb (radius 0) as fmpq."""
    m, e = b.man_exp()
    m, e = int(m), int(e)
    return fmpq(m * 2**e) if e >= 0 else fmpq(m, 2 ** (-e))


class Interval:
    """A closed interval ``[lo, hi]`` of rationals, ``lo <= hi``.

    Build one with ``Interval(lo, hi)`` (any numbers :func:`~exactgeo.numbers.Q` accepts)
    or ``Interval.point(x)``. Raises :class:`DegenerateError` when ``lo > hi``.
    """

    __slots__ = ("lo", "hi")

    def __init__(self, lo, hi=None):
        lo = Q(lo)
        hi = lo if hi is None else Q(hi)
        if lo > hi:
            raise DegenerateError(f"empty interval: lower bound {lo} > upper bound {hi}")
        self.lo = lo
        self.hi = hi

    @classmethod
    def point(cls, x) -> "Interval":
        return cls(x, x)

    @classmethod
    def around(cls, x, radius) -> "Interval":
        """``[x - radius, x + radius]``; radius must be >= 0."""
        x, r = Q(x), Q(radius)
        if r < 0:
            raise DegenerateError(f"negative radius {r}")
        return cls(x - r, x + r)

    @classmethod
    def hull_of(cls, *values) -> "Interval":
        """The smallest interval containing every given number or interval."""
        los, his = [], []
        for v in values:
            v = as_interval(v)
            los.append(v.lo)
            his.append(v.hi)
        if not los:
            raise DegenerateError("hull of no values")
        return cls(min(los), max(his))

    # -- queries -------------------------------------------------------------------
    @property
    def width(self) -> fmpq:
        return self.hi - self.lo

    @property
    def mid(self) -> fmpq:
        return (self.lo + self.hi) / 2

    @property
    def mag(self) -> fmpq:
        """max |x| over the interval."""
        return max(-self.lo, self.hi)

    @property
    def is_point(self) -> bool:
        return self.lo == self.hi

    def contains(self, x) -> bool:
        """Exact: is the number (or every point of the interval) ``x`` in this interval?"""
        if isinstance(x, Interval):
            return self.lo <= x.lo and x.hi <= self.hi
        x = Q(x)
        return self.lo <= x <= self.hi

    __contains__ = contains

    def overlaps(self, other) -> bool:
        other = as_interval(other)
        return self.lo <= other.hi and other.lo <= self.hi

    def intersection(self, other) -> "Interval":
        """The common part; raises DegenerateError when disjoint."""
        other = as_interval(other)
        return Interval(max(self.lo, other.lo), min(self.hi, other.hi))

    def hull(self, other) -> "Interval":
        other = as_interval(other)
        return Interval(min(self.lo, other.lo), max(self.hi, other.hi))

    def rounded(self, bits: int = 64) -> "Interval":
        """An enclosing interval whose bounds are dyadic rationals with about ``bits``
        significant bits (lower bound rounded down, upper up). Sound: contains ``self``.
        Keeps long interval computations from growing huge numerators."""
        return Interval(_round_dyadic(self.lo, bits, down=True), _round_dyadic(self.hi, bits, down=False))

    def sign(self):
        """Sign of every point, or UNDETERMINED when the interval holds points of two signs.

        The point interval [0, 0] gives ZERO; [0, 1] is UNDETERMINED (0 and positive).
        """
        if self.lo > 0:
            return Sign.POSITIVE
        if self.hi < 0:
            return Sign.NEGATIVE
        if self.lo == 0 and self.hi == 0:
            return Sign.ZERO
        return UNDETERMINED

    def is_positive(self) -> Truth:
        """TRUE if every point is > 0, FALSE if every point is <= 0."""
        if self.lo > 0:
            return Truth.TRUE
        if self.hi <= 0:
            return Truth.FALSE
        return Truth.UNDETERMINED

    def is_nonnegative(self) -> Truth:
        """TRUE if every point is >= 0, FALSE if every point is < 0."""
        if self.lo >= 0:
            return Truth.TRUE
        if self.hi < 0:
            return Truth.FALSE
        return Truth.UNDETERMINED

    # -- arithmetic ----------------------------------------------------------------
    def __add__(self, other):
        other = as_interval(other)
        return Interval(self.lo + other.lo, self.hi + other.hi)

    __radd__ = __add__

    def __neg__(self):
        return Interval(-self.hi, -self.lo)

    def __sub__(self, other):
        other = as_interval(other)
        return Interval(self.lo - other.hi, self.hi - other.lo)

    def __rsub__(self, other):
        return as_interval(other) - self

    def __mul__(self, other):
        other = as_interval(other)
        a, b, c, d = self.lo, self.hi, other.lo, other.hi
        if a >= 0 and c >= 0:
            return Interval(a * c, b * d)
        p = (a * c, a * d, b * c, b * d)
        return Interval(min(p), max(p))

    __rmul__ = __mul__

    def reciprocal(self) -> "Interval":
        """1/x over the interval; raises :class:`~exactgeo.errors.SingularEnclosureError`
        (a DegenerateError) when the interval contains 0."""
        if self.lo <= 0 <= self.hi:
            raise SingularEnclosureError(f"division by an interval containing zero: {self}")
        return Interval(1 / self.hi, 1 / self.lo)

    def __truediv__(self, other):
        return self * as_interval(other).reciprocal()

    def __rtruediv__(self, other):
        return as_interval(other) * self.reciprocal()

    def square(self) -> "Interval":
        """x*x over the interval (tighter than self*self when it contains 0)."""
        if self.lo >= 0:
            return Interval(self.lo * self.lo, self.hi * self.hi)
        if self.hi <= 0:
            return Interval(self.hi * self.hi, self.lo * self.lo)
        return Interval(0, max(self.lo * self.lo, self.hi * self.hi))

    def __pow__(self, n: int):
        if not isinstance(n, int) or isinstance(n, bool) or n < 0:
            raise InvalidNumberError(f"expected a non-negative integer exponent, got {n!r}")
        if n == 0:
            return Interval(1)
        if n % 2 == 0:
            return self.square() ** (n // 2) if n > 2 else self.square()
        r = self
        for _ in range(n - 1):
            r = r * self
        return r

    def __abs__(self):
        if self.lo >= 0:
            return self
        if self.hi <= 0:
            return -self
        return Interval(0, self.mag)

    # -- comparison and printing ----------------------------------------------------
    def __eq__(self, other):
        if isinstance(other, Interval):
            return self.lo == other.lo and self.hi == other.hi
        return NotImplemented

    def __hash__(self):
        return hash((self.lo, self.hi))

    def __repr__(self):
        return f"Interval({self.lo}, {self.hi})"

    def __str__(self):
        return f"[{self.lo}, {self.hi}]"


def _round_dyadic(x: fmpq, bits: int, down: bool) -> fmpq:
    if x == 0:
        return x
    p, q = int(x.p), int(x.q)
    if q & (q - 1) == 0 and abs(p).bit_length() <= bits:
        return x  # already a short dyadic
    e = abs(p).bit_length() - q.bit_length()  # |x| is within a factor 2 of 2**e
    shift = bits - e
    scaled = x * (fmpq(2) ** shift) if shift >= 0 else x / (fmpq(2) ** (-shift))
    n = scaled.floor() if down else scaled.ceil()
    return fmpq(n) / (fmpq(2) ** shift) if shift >= 0 else fmpq(n) * (fmpq(2) ** (-shift))


def as_interval(x) -> Interval:
    """An Interval unchanged, or the point interval of a number."""
    if isinstance(x, Interval):
        return x
    return Interval.point(x)


def arb_to_interval(b: arb) -> Interval:
    """The rational interval ``[lower, upper]`` of a finite ball, outward (exact bounds)."""
    if not b.is_finite():
        raise InvalidNumberError(f"expected a finite ball, got {b}")
    return Interval(_arb_bound(b.lower()), _arb_bound(b.upper()))


def _contains_critical(x: Interval, phase: arb, two_pi: arb) -> bool:
    """Could ``[x.lo, x.hi]`` contain ``phase + 2 k pi`` for some integer k?  Sound: answers
    True when it does, and also when the balls are too wide to prove that it does not."""
    k_lo = ((arb(x.lo) - phase) / two_pi).ceil()   # smallest k with phase+2k pi >= lo
    k_hi = ((arb(x.hi) - phase) / two_pi).floor()  # largest k with phase+2k pi <= hi
    # k_lo <= k_hi certainly or possibly -> possibly contains a critical point
    return not (k_lo > k_hi)


def _trig_range(x: Interval, fn) -> Interval:
    x = as_interval(x)
    with ctx.workprec(TRIG_PRECISION_BITS):
        pi = arb.pi()
        two_pi = 2 * pi
        if arb(x.width) >= two_pi or not (arb(x.width) < two_pi):
            return Interval(-1, 1)
        ends = [fn(arb(x.lo)), fn(arb(x.hi))]
        lo_ball = ends[0].union(ends[1])
        rng = arb_to_interval(lo_ball)
        lo, hi = rng.lo, rng.hi
        if fn is arb.sin:
            max_phase, min_phase = pi / 2, -pi / 2
        else:
            max_phase, min_phase = arb(0), pi
        if _contains_critical(x, max_phase, two_pi):
            hi = fmpq(1)
        if _contains_critical(x, min_phase, two_pi):
            lo = fmpq(-1)
    return Interval(max(lo, fmpq(-1)), min(hi, fmpq(1)))


def sin_interval(x) -> Interval:
    """A rational interval containing ``{sin t : t in x}`` (x in radians). Sound."""
    return _trig_range(x, arb.sin)


def cos_interval(x) -> Interval:
    """A rational interval containing ``{cos t : t in x}`` (x in radians). Sound."""
    return _trig_range(x, arb.cos)
