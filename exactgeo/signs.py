"""Signs and three-valued results.

* :class:`Sign` -- NEGATIVE (-1), ZERO (0), POSITIVE (+1): the answer of an exact predicate.
* :data:`UNDETERMINED` -- the explicit "cannot be determined" of a certified test on
  uncertain input. Forcing it into a bool, an int or a sign raises
  :class:`~exactgeo.errors.UndeterminedError` (as CGAL's ``Uncertain<T>`` does).
* :class:`Truth` -- TRUE / FALSE / UNDETERMINED for certified yes/no questions.
* :class:`Membership` -- INSIDE / BOUNDARY / OUTSIDE / UNDETERMINED for region membership.

``Truth`` and ``Membership`` values refuse ``bool()`` unless the answer is certain
(and, for Membership, always: compare with a member explicitly).
"""

from __future__ import annotations

import enum

from .errors import UndeterminedError

__all__ = [
    "Sign",
    "Undetermined",
    "UNDETERMINED",
    "Truth",
    "Membership",
    "sign_of",
]


class Sign(enum.IntEnum):
    """The sign of an exactly known quantity."""

    NEGATIVE = -1
    ZERO = 0
    POSITIVE = 1

    def __neg__(self) -> "Sign":
        return Sign(-int(self))

    def __mul__(self, other):
        if isinstance(other, Sign):
            return Sign(int(self) * int(other))
        return int(self) * other

    __rmul__ = __mul__


class Undetermined:
    """The type of :data:`UNDETERMINED` (a singleton)."""

    _instance = None

    def __new__(cls):
        if cls._instance is None:
            cls._instance = super().__new__(cls)
        return cls._instance

    def __repr__(self) -> str:
        return "UNDETERMINED"

    def __bool__(self):
        raise UndeterminedError("an undetermined result cannot be used as a bool")

    def __int__(self):
        raise UndeterminedError("an undetermined result cannot be used as an int")

    __index__ = __int__

    def __neg__(self):
        return self

    def __mul__(self, other):
        if isinstance(other, Sign) and other == Sign.ZERO:
            return Sign.ZERO
        return self

    __rmul__ = __mul__

    def __reduce__(self):
        return (Undetermined, ())


UNDETERMINED = Undetermined()


class Truth(enum.Enum):
    """A certified yes/no answer: TRUE and FALSE are proven, UNDETERMINED is not."""

    TRUE = True
    FALSE = False
    UNDETERMINED = None

    def __bool__(self) -> bool:
        if self is Truth.UNDETERMINED:
            raise UndeterminedError("an undetermined Truth cannot be used as a bool")
        return bool(self.value)

    @classmethod
    def of(cls, value: bool) -> "Truth":
        """The certain Truth of a plain bool."""
        return cls.TRUE if value else cls.FALSE

    def __and__(self, other: "Truth") -> "Truth":
        if self is Truth.FALSE or other is Truth.FALSE:
            return Truth.FALSE
        if self is Truth.TRUE and other is Truth.TRUE:
            return Truth.TRUE
        return Truth.UNDETERMINED

    def __or__(self, other: "Truth") -> "Truth":
        if self is Truth.TRUE or other is Truth.TRUE:
            return Truth.TRUE
        if self is Truth.FALSE and other is Truth.FALSE:
            return Truth.FALSE
        return Truth.UNDETERMINED

    def __invert__(self) -> "Truth":
        if self is Truth.UNDETERMINED:
            return self
        return Truth.of(not self.value)

    @property
    def code(self) -> int:
        """The Kleene code of the array form (:mod:`exactgeo.floatintervals`): TRUE 1,
        UNDETERMINED 0, FALSE −1 (AND is min, OR is max, NOT is negation)."""
        return 1 if self is Truth.TRUE else (-1 if self is Truth.FALSE else 0)

    @classmethod
    def from_code(cls, code) -> "Truth":
        """The Truth of a Kleene code (any number: its sign)."""
        v = int(code)
        return cls.TRUE if v > 0 else (cls.FALSE if v < 0 else cls.UNDETERMINED)


class Membership(enum.Enum):
    """Where a point (or a set) lies with respect to a closed region.

    INSIDE: in the interior (every point, for a set); BOUNDARY: on the boundary (a point),
    or within the closed region touching its boundary (a set); OUTSIDE: not in the closed
    region (every point); UNDETERMINED: the set really meets both sides, or the bound
    could not be resolved (the docstring of the test says which).
    """

    INSIDE = "inside"
    BOUNDARY = "boundary"
    OUTSIDE = "outside"
    UNDETERMINED = "undetermined"

    def __bool__(self):
        raise UndeterminedError(
            "a Membership is not a bool: compare it with Membership.INSIDE etc. explicitly"
        )


def sign_of(x) -> Sign:
    """The exact sign of an exact number (int, fmpq, Fraction, ...). Exact."""
    if x > 0:
        return Sign.POSITIVE
    if x < 0:
        return Sign.NEGATIVE
    return Sign.ZERO
