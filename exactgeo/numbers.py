"""Exact rational numbers: the single entry point :func:`Q`.

Every number that enters exactgeo passes through :func:`Q`, which returns a
python-flint ``fmpq`` equal to the value given, exactly:

* ``int`` and ``flint.fmpz``: the integer;
* ``fractions.Fraction`` and ``fmpq``: the fraction;
* ``float``: its exact binary value (``Q(0.1) != Q("0.1")``);
* ``str``: a decimal (``"0.1"``, ``"-2.5e-3"``) or a fraction (``"1/3"``), parsed exactly.

NaN, infinities, ``bool`` and every other type are refused with
:class:`~exactgeo.errors.InvalidNumberError`; nothing is ever rounded.
"""

from __future__ import annotations

import math
import re
from fractions import Fraction
from numbers import Integral

from flint import fmpq, fmpz

from .errors import InvalidNumberError

__all__ = ["Q", "is_exact_number", "to_fraction", "fmpq"]

_DECIMAL = re.compile(r"^\s*([+-]?)(\d+)?(?:\.(\d*))?(?:[eE]([+-]?\d+))?\s*$")
_FRACTION = re.compile(r"^\s*([+-]?\d+)\s*/\s*([+-]?\d+)\s*$")
# A decimal exponent beyond this is refused: 10**10**6 would exhaust memory, and no
# geometric input needs it.
_MAX_EXPONENT = 4000


def _from_str(s: str) -> fmpq:
    m = _FRACTION.match(s)
    if m:
        num, den = int(m.group(1)), int(m.group(2))
        if den == 0:
            raise InvalidNumberError(f"expected a number, got {s!r}: zero denominator")
        return fmpq(num, den)
    m = _DECIMAL.match(s)
    if not m or (m.group(2) is None and not m.group(3)):
        raise InvalidNumberError(
            f"expected an exact decimal or fraction such as '0.05' or '1/3', got {s!r}"
        )
    sign, whole, frac, exp = m.groups()
    frac = frac or ""
    digits = int((whole or "0") + frac)
    e = (int(exp) if exp else 0) - len(frac)
    if abs(e) > _MAX_EXPONENT:
        raise InvalidNumberError(f"exponent out of range in {s!r}")
    value = fmpq(digits * 10**e) if e >= 0 else fmpq(digits, 10 ** (-e))
    return -value if sign == "-" else value


def Q(x) -> fmpq:
    """Return ``x`` as an exact ``fmpq``.

    Guarantee: the result equals the value of ``x`` exactly (a float gives its binary
    value). Raises :class:`InvalidNumberError` for NaN, infinities, bools, malformed
    strings and unsupported types.

    >>> Q("1/3") + Q("2/3") == 1
    True
    >>> Q(0.5), Q("-2.5e-3")
    (1/2, -1/400)
    """
    if isinstance(x, fmpq):
        return x
    if isinstance(x, bool):
        raise InvalidNumberError("expected a number, got a bool")
    if isinstance(x, (int, fmpz)):
        return fmpq(x)
    if isinstance(x, float):
        if not math.isfinite(x):
            raise InvalidNumberError(f"expected a finite number, got {x!r}")
        n, d = x.as_integer_ratio()
        return fmpq(n, d)
    if isinstance(x, Fraction):
        return fmpq(x.numerator, x.denominator)
    if isinstance(x, str):
        return _from_str(x)
    # numpy scalars and other exact integral types
    if isinstance(x, Integral):
        return fmpq(int(x))
    try:
        import numpy as np

        if isinstance(x, np.floating):
            return Q(float(x))
    except ImportError:  # pragma: no cover
        pass
    raise InvalidNumberError(f"expected int, Fraction, fmpq, float or str, got {type(x).__name__}")


def is_exact_number(x) -> bool:
    """True when :func:`Q` would accept ``x`` (always a certain answer)."""
    try:
        Q(x)
    except InvalidNumberError:
        return False
    return True


def to_fraction(x) -> Fraction:
    """``Q(x)`` as a :class:`fractions.Fraction` (for JSON output and printing)."""
    q = Q(x)
    return Fraction(int(q.p), int(q.q))
