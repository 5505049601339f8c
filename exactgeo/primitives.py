"""Exact primitive objects: affine points, oriented lines, signed homogeneous points.

* Affine points are plain pairs ``(fmpq, fmpq)``; :func:`as_point` makes one.
* :class:`Line` ``(a, b, c)`` is the oriented line ``a x + b y + c = 0`` with positive side
  ``a x + b y + c > 0`` (``docs/conventions.md``, "Lines"). ``(0, 0, c)`` is the line at
  infinity.
* :class:`HPoint` ``(X, Y, W)`` is a signed point of the oriented projective plane
  (Stolfi): a ray up to *positive* scale. ``W > 0`` is the "+" point at ``(X/W, Y/W)``,
  ``W < 0`` the "-" point there, ``W = 0`` a point at infinity (a direction).

Everything here is exact: coefficients are ``fmpq`` (through :func:`exactgeo.numbers.Q`)
and every answer is a proven fact, never an approximation. ``==`` on lines and on signed
points means "equal up to a positive scale" (the same oriented object), and ``hash`` is
consistent with it; ``same_line`` / ``same_point`` compare up to any non-zero scale.
"""

from __future__ import annotations

from .errors import DegenerateError, InvalidNumberError, InvalidShapeError
from .numbers import Q, fmpq
from .signs import Sign, sign_of

__all__ = ["Line", "HPoint", "as_point", "as_vector3"]


# ----------------------------------------------------------------------------------------
# conversions


def _is_sequence_like(x) -> bool:
    if isinstance(x, (str, bytes, dict, set, frozenset)):
        return False
    try:
        len(x)
    except TypeError:
        return False
    return hasattr(x, "__getitem__")


def as_point(p) -> tuple[fmpq, fmpq]:
    """Return ``p`` as an exact affine point ``(fmpq, fmpq)``. Exact.

    ``p`` is any pair of numbers accepted by :func:`~exactgeo.numbers.Q` (tuple, list,
    numpy array of length 2). Raises :class:`InvalidShapeError` when ``p`` is not a pair
    (an :class:`HPoint` is not an affine pair: use :meth:`HPoint.affine`) and
    :class:`InvalidNumberError` when a coordinate is not an exact number.
    """
    if isinstance(p, (HPoint, Line)) or not _is_sequence_like(p):
        raise InvalidShapeError(
            f"expected an affine point: a pair (x, y) of numbers, got {type(p).__name__}"
        )
    if len(p) != 2:
        raise InvalidShapeError(
            f"expected an affine point: a pair (x, y) of numbers, got a sequence of length {len(p)}"
        )
    return (Q(p[0]), Q(p[1]))


def as_vector3(v) -> tuple[fmpq, fmpq, fmpq]:
    """Return ``v`` as an exact 3-vector ``(fmpq, fmpq, fmpq)``. Exact.

    Accepts a :class:`HPoint` (its ``(X, Y, W)``), a :class:`Line` (its ``(a, b, c)``) or
    any sequence of three numbers (a wrench ``(f_x, f_y, tau)``, a normal, ...). The zero
    vector is allowed here; callers that need a non-zero vector check it. Raises
    :class:`InvalidShapeError` for other shapes.
    """
    if isinstance(v, HPoint):
        return v.coordinates
    if isinstance(v, Line):
        return v.coefficients
    if not _is_sequence_like(v):
        raise InvalidShapeError(f"expected a 3-vector of numbers, got {type(v).__name__}")
    if len(v) != 3:
        raise InvalidShapeError(
            f"expected a 3-vector of numbers, got a sequence of length {len(v)}"
        )
    return (Q(v[0]), Q(v[1]), Q(v[2]))


# ----------------------------------------------------------------------------------------
# small exact vector helpers shared by constructions, duality and hulls (private)


def _dot3(u, v) -> fmpq:
    return u[0] * v[0] + u[1] * v[1] + u[2] * v[2]


def _cross3(u, v) -> tuple[fmpq, fmpq, fmpq]:
    return (
        u[1] * v[2] - u[2] * v[1],
        u[2] * v[0] - u[0] * v[2],
        u[0] * v[1] - u[1] * v[0],
    )


def _det3(u, v, w) -> fmpq:
    return _dot3(_cross3(u, v), w)


def _is_zero3(u) -> bool:
    return u[0] == 0 and u[1] == 0 and u[2] == 0


def _orient(p, q, r) -> fmpq:
    """(q - p) x (r - p) for exact affine points (the value, not the sign)."""
    return (q[0] - p[0]) * (r[1] - p[1]) - (q[1] - p[1]) * (r[0] - p[0])


def _normalize_positive(v) -> tuple:
    """Representative of the ray of ``v`` under positive scaling: divide by |first non-zero|."""
    for x in v:
        if x != 0:
            s = abs(x)
            return tuple(y / s for y in v)
    raise DegenerateError("the zero vector has no direction")  # pragma: no cover


def _proportional(u, v) -> int:
    """+1 if v = k u with k > 0, -1 if k < 0, 0 if not proportional (u, v non-zero)."""
    if not _is_zero3(_cross3(u, v)):
        return 0
    d = _dot3(u, v)
    return 1 if d > 0 else -1


# ----------------------------------------------------------------------------------------
# lines


class Line:
    """The oriented line ``a x + b y + c = 0`` with exact ``fmpq`` coefficients.

    Positive side: ``a x + b y + c > 0``; the normal ``(a, b)`` points to it. Direction:
    ``(b, -a)``, the normal rotated by -90 degrees, so the positive side is on the *left*
    of the direction and ``line_through(p, q).direction`` is a positive multiple of
    ``q - p`` (``proofs/lines.py``). ``(0, 0, c)`` with ``c != 0`` is the line at infinity
    (allowed; it has no normal or direction). ``(0, 0, 0)`` is refused with
    :class:`DegenerateError`.

    Immutable. ``l1 == l2`` iff the coefficient vectors differ by a positive factor (same
    oriented line); ``-l`` is the same line with the opposite orientation.
    """

    __slots__ = ("_a", "_b", "_c")

    def __init__(self, a, b, c):
        a, b, c = Q(a), Q(b), Q(c)
        if a == 0 and b == 0 and c == 0:
            raise DegenerateError("Line(0, 0, 0) is not a line: expected (a, b, c) != (0, 0, 0)")
        object.__setattr__(self, "_a", a)
        object.__setattr__(self, "_b", b)
        object.__setattr__(self, "_c", c)

    def __setattr__(self, name, value):
        raise AttributeError("Line is immutable")

    @classmethod
    def _raw(cls, a: fmpq, b: fmpq, c: fmpq) -> "Line":
        # trusted constructor (already fmpq and non-zero); skips conversions
        obj = object.__new__(cls)
        object.__setattr__(obj, "_a", a)
        object.__setattr__(obj, "_b", b)
        object.__setattr__(obj, "_c", c)
        return obj

    @property
    def a(self) -> fmpq:
        """The x coefficient."""
        return self._a

    @property
    def b(self) -> fmpq:
        """The y coefficient."""
        return self._b

    @property
    def c(self) -> fmpq:
        """The constant term."""
        return self._c

    @property
    def coefficients(self) -> tuple[fmpq, fmpq, fmpq]:
        """``(a, b, c)``."""
        return (self._a, self._b, self._c)

    @property
    def is_at_infinity(self) -> bool:
        """True for the line at infinity ``(0, 0, c)``. Exact."""
        return self._a == 0 and self._b == 0

    @property
    def normal(self) -> tuple[fmpq, fmpq]:
        """``(a, b)``, pointing to the positive side. Exact.

        Raises :class:`DegenerateError` for the line at infinity (no normal)."""
        if self.is_at_infinity:
            raise DegenerateError("the line at infinity has no normal")
        return (self._a, self._b)

    @property
    def direction(self) -> tuple[fmpq, fmpq]:
        """``(b, -a)``: the normal rotated by -90 degrees; the positive side is on its left.

        For ``line_through(p, q)`` it equals ``q - p`` exactly. Raises
        :class:`DegenerateError` for the line at infinity."""
        if self.is_at_infinity:
            raise DegenerateError("the line at infinity has no direction")
        return (self._b, -self._a)

    def evaluate(self, p) -> fmpq:
        """The exact value ``a x + b y + c`` at an affine point, or ``a X + b Y + c W`` at a
        :class:`HPoint`. Exact."""
        if isinstance(p, HPoint):
            return self._a * p.X + self._b * p.Y + self._c * p.W
        x, y = as_point(p)
        return self._a * x + self._b * y + self._c

    def side(self, p) -> Sign:
        """The exact sign of :meth:`evaluate`: POSITIVE on the positive side (the left of
        :attr:`direction`), ZERO on the line, NEGATIVE otherwise. For a signed point this is
        the side of the signed point (an antipode has the opposite side). Exact."""
        return sign_of(self.evaluate(p))

    def same_oriented_line(self, other: "Line") -> bool:
        """True iff ``other`` has coefficients ``k (a, b, c)`` with ``k > 0``. Exact."""
        _check_line(other)
        return _proportional(self.coefficients, other.coefficients) == 1

    def same_line(self, other: "Line") -> bool:
        """True iff ``other`` has coefficients ``k (a, b, c)`` with ``k != 0`` (the same set
        of points, either orientation). Exact."""
        _check_line(other)
        return _proportional(self.coefficients, other.coefficients) != 0

    def __neg__(self) -> "Line":
        return Line._raw(-self._a, -self._b, -self._c)

    def __eq__(self, other):
        if not isinstance(other, Line):
            return NotImplemented
        return self.same_oriented_line(other)

    def __hash__(self):
        return hash(("Line", _normalize_positive(self.coefficients)))

    def __repr__(self) -> str:
        return f"Line({self._a}, {self._b}, {self._c})"

    def __reduce__(self):
        return (Line, self.coefficients)


def _check_line(x) -> None:
    if not isinstance(x, Line):
        raise InvalidShapeError(f"expected a Line, got {type(x).__name__}")


# ----------------------------------------------------------------------------------------
# signed homogeneous points


class HPoint:
    """A signed point ``(X, Y, W)`` of the oriented projective plane, exact ``fmpq``.

    ``W > 0``: the "+" point at ``(X/W, Y/W)``; ``W < 0``: the "-" point there (the antipode
    of the "+" point); ``W = 0``: the point at infinity in direction ``(X, Y)``.
    ``(0, 0, 0)`` is refused with :class:`DegenerateError`.

    Immutable. ``P == Q`` iff the coordinates differ by a positive factor (the same signed
    point); :meth:`same_point` ignores the sign (projective equality). ``-P`` is the
    antipode.
    """

    __slots__ = ("_X", "_Y", "_W")

    def __init__(self, X, Y, W):
        X, Y, W = Q(X), Q(Y), Q(W)
        if X == 0 and Y == 0 and W == 0:
            raise DegenerateError(
                "HPoint(0, 0, 0) is not a point: expected (X, Y, W) != (0, 0, 0)"
            )
        object.__setattr__(self, "_X", X)
        object.__setattr__(self, "_Y", Y)
        object.__setattr__(self, "_W", W)

    def __setattr__(self, name, value):
        raise AttributeError("HPoint is immutable")

    @classmethod
    def _raw(cls, X: fmpq, Y: fmpq, W: fmpq) -> "HPoint":
        obj = object.__new__(cls)
        object.__setattr__(obj, "_X", X)
        object.__setattr__(obj, "_Y", Y)
        object.__setattr__(obj, "_W", W)
        return obj

    @classmethod
    def from_affine(cls, x, y, sign=1) -> "HPoint":
        """The signed point at the affine point ``(x, y)``: ``(x, y, 1)`` for ``sign = +1``
        (the "+" point), ``(-x, -y, -1)`` for ``sign = -1`` (the "-" point). Exact.

        ``sign`` must be ``+1``/``-1`` or ``Sign.POSITIVE``/``Sign.NEGATIVE``; anything else
        raises :class:`InvalidNumberError`."""
        if isinstance(sign, bool) or sign not in (1, -1):
            raise InvalidNumberError(f"expected sign +1 or -1, got {sign!r}")
        x, y = Q(x), Q(y)
        if int(sign) == 1:
            return cls._raw(x, y, fmpq(1))
        return cls._raw(-x, -y, fmpq(-1))

    @property
    def X(self) -> fmpq:
        """The first homogeneous coordinate."""
        return self._X

    @property
    def Y(self) -> fmpq:
        """The second homogeneous coordinate."""
        return self._Y

    @property
    def W(self) -> fmpq:
        """The weight (its sign is the point's sign)."""
        return self._W

    @property
    def coordinates(self) -> tuple[fmpq, fmpq, fmpq]:
        """``(X, Y, W)``."""
        return (self._X, self._Y, self._W)

    @property
    def sign(self) -> Sign:
        """The sign of ``W``: POSITIVE for a "+" point, NEGATIVE for a "-" point, ZERO at
        infinity. Exact."""
        return sign_of(self._W)

    @property
    def is_at_infinity(self) -> bool:
        """True iff ``W = 0``. Exact."""
        return self._W == 0

    def affine(self) -> tuple[fmpq, fmpq]:
        """The affine point ``(X/W, Y/W)`` (the sign is dropped). Exact.

        Raises :class:`DegenerateError` for a point at infinity."""
        if self._W == 0:
            raise DegenerateError(
                f"{self!r} is a point at infinity (W = 0) and has no affine coordinates"
            )
        return (self._X / self._W, self._Y / self._W)

    def antipode(self) -> "HPoint":
        """``(-X, -Y, -W)``: the same projective point with the opposite sign. Exact."""
        return HPoint._raw(-self._X, -self._Y, -self._W)

    __neg__ = antipode

    def same_signed_point(self, other: "HPoint") -> bool:
        """True iff ``other = k self`` with ``k > 0``. Exact."""
        _check_hpoint(other)
        return _proportional(self.coordinates, other.coordinates) == 1

    def same_point(self, other: "HPoint") -> bool:
        """True iff ``other = k self`` with ``k != 0`` (projective equality). Exact."""
        _check_hpoint(other)
        return _proportional(self.coordinates, other.coordinates) != 0

    def __eq__(self, other):
        if not isinstance(other, HPoint):
            return NotImplemented
        return self.same_signed_point(other)

    def __hash__(self):
        return hash(("HPoint", _normalize_positive(self.coordinates)))

    def __repr__(self) -> str:
        return f"HPoint({self._X}, {self._Y}, {self._W})"

    def __reduce__(self):
        return (HPoint, self.coordinates)


def _check_hpoint(x) -> None:
    if not isinstance(x, HPoint):
        raise InvalidShapeError(f"expected an HPoint, got {type(x).__name__}")


def _as_hpoint(p) -> HPoint:
    """An HPoint as is, an affine pair as its "+" point (private)."""
    if isinstance(p, HPoint):
        return p
    x, y = as_point(p)
    return HPoint._raw(x, y, fmpq(1))
