"""The error hierarchy of exactgeo: one root class, small subclasses.

Every error exactgeo raises on bad input or on a construction without an answer is an
:class:`ExactGeoError`, so a caller can catch the family with one clause.
"""

__all__ = [
    "ExactGeoError",
    "InvalidNumberError",
    "InvalidShapeError",
    "DegenerateError",
    "SingularEnclosureError",
    "UndeterminedError",
    "FilterRangeError",
]


class ExactGeoError(Exception):
    """Root of every error raised by exactgeo."""


class InvalidNumberError(ExactGeoError, TypeError, ValueError):
    """A value cannot be turned into an exact rational (NaN, infinity, bool, wrong type)."""


class InvalidShapeError(ExactGeoError, ValueError):
    """An array or sequence argument has the wrong shape, dtype or length."""


class DegenerateError(ExactGeoError, ValueError):
    """An exact construction has no answer for this input (coincident points, parallel
    lines where a finite point is required, a cone that is not pointed, ...)."""


class SingularEnclosureError(DegenerateError):
    """An operation on an enclosure met its singular point: the enclosure of a divisor
    contains 0 (``1/x``). Not a property of the input: the enclosure is too wide to decide.
    Callers that evaluate on parameter boxes split the box or answer undetermined."""


class UndeterminedError(ExactGeoError):
    """A three-valued result that is undetermined was forced into a plain bool or sign."""


class FilterRangeError(ExactGeoError, ValueError):
    """Input lies outside the range where a float stage's proven error bound holds."""
