"""Exact rational numbers: the single entry point :func:`Q`.

Every number that enters exactgeo passes through :func:`Q`, which returns a
python-flint ``fmpq`` equal to the value given, exactly:

* ``int`` and ``flint.fmpz``: the integer;
* ``fractions.Fraction`` and ``fmpq``: the fraction;
* ``float``: its exact binary value (``Q(0.1) != Q("0.1")``);
* ``str``: a decimal (``"0.1"``, ``"-2.5e-3"``) or a fraction (``"1/3"``), parsed exactly
  by the one grammar below (ASCII digits only; at most :data:`MAX_DIGITS` significant
  digits per integer part and an order of magnitude at most :data:`MAX_EXPONENT` in
  absolute value)::

      number   := ws sign? mantissa exponent? ws  |  ws sign? digits ws "/" ws sign? digits ws
      mantissa := digits ("." digits?)?  |  "." digits
      exponent := ("e" | "E") sign? digits
      digits   := [0-9]+        sign := "+" | "-"        ws := [ \t]*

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

__all__ = ["Q", "fmpq", "MAX_DIGITS", "MAX_EXPONENT", "GRAMMAR",
           "format_number", "to_float_or_none"]

#: Most significant digits (leading zeros do not count) in one integer of a number
#: string: the mantissa of a decimal (all its digits), the numerator or the denominator
#: of a fraction.
MAX_DIGITS = 1000
#: Largest order of magnitude m of a decimal (``10**m <= |value| < 10**(m+1)``;
#: ``"1e400"``: 400, ``"2.5e-3"``: -3), in absolute value: 10**(10**6) would exhaust
#: memory, and no geometric input needs it.
MAX_EXPONENT = 4000

# The grammar of a number string (``docs/model.md``, "Numbers"), ASCII only: \d and \s
# would accept every Unicode digit and space (Arabic-Indic, fullwidth, ...).
_WS = "[ \t]*"
_DECIMAL = re.compile(
    rf"{_WS}([+-]?)([0-9]+)?(?:\.([0-9]*))?(?:[eE]([+-]?)([0-9]+))?{_WS}", re.ASCII)
_FRACTION = re.compile(rf"{_WS}([+-]?)([0-9]+){_WS}/{_WS}([+-]?)([0-9]+){_WS}", re.ASCII)

GRAMMAR = (
    "a decimal such as '0.05', '-2.5e-3' or '12', or a fraction such as '1/3' "
    "(ASCII digits, an optional sign)"
)


def _digits(text: str, part: str, s: str) -> int:
    """int(text) for a run of ASCII digits, refusing more than MAX_DIGITS of them (before
    any conversion: Python's int() of a long run is quadratic and refuses > 4300)."""
    text = text.lstrip("0") or "0"  # leading zeros are not digits of the value
    if len(text) > MAX_DIGITS:
        raise InvalidNumberError(
            f"{part} has {len(text)} digits, more than the limit of {MAX_DIGITS} digits "
            f"(in {_preview(s)})")
    return int(text)


def _preview(s: str, limit: int = 40) -> str:
    r = repr(s)
    return r if len(r) <= limit else r[: limit - 4] + "...'"


def _from_str(s: str) -> fmpq:
    m = _FRACTION.fullmatch(s)
    if m:
        sn, num_t, sd, den_t = m.groups()
        num = _digits(num_t, "the numerator", s)
        den = _digits(den_t, "the denominator", s)
        if den == 0:
            raise InvalidNumberError(f"expected a number, got {_preview(s)}: zero denominator")
        sign = -1 if (sn == "-") != (sd == "-") else 1
        return fmpq(sign * num, den)
    m = _DECIMAL.fullmatch(s)
    if not m or (m.group(2) is None and not m.group(3)):
        raise InvalidNumberError(f"expected {GRAMMAR}, got {_preview(s)}")
    sign, whole, frac, esign, exp = m.groups()
    whole, frac = whole or "", frac or ""
    mant = (whole + frac).lstrip("0")
    digits = _digits(mant or "0", "the number", s)
    if exp is not None:
        exp = exp.lstrip("0") or "0"
        if len(exp) > 9:  # more than 10**9: certainly out of range, do not convert
            raise InvalidNumberError(f"the order of magnitude of {_preview(s)} exceeds the "
                                     f"limit of 10^±{MAX_EXPONENT}")
        e_given = int(exp) * (-1 if esign == "-" else 1)
    else:
        e_given = 0
    e = e_given - len(frac)
    if digits == 0:
        return fmpq(0)
    # the order of magnitude: 10**m <= |value| < 10**(m + 1)
    if abs(e + len(mant) - 1) > MAX_EXPONENT:
        raise InvalidNumberError(f"the order of magnitude of {_preview(s)} (10^{e + len(mant) - 1}) "
                                 f"exceeds the limit of 10^±{MAX_EXPONENT}")
    value = fmpq(digits * 10**e) if e >= 0 else fmpq(digits, 10 ** (-e))
    return -value if sign == "-" else value


def _type_word(x) -> str:
    """The kind of a value in the words of a task file (null, true, an array, ...)."""
    if x is None:
        return "null"
    if isinstance(x, bool):
        return "true" if x else "false"
    if isinstance(x, dict):
        return "a table"
    if isinstance(x, (list, tuple)):
        return f"an array of {len(x)}"
    name = type(x).__name__
    if name in ("datetime", "date", "time"):
        return f"a {name.replace('datetime', 'date-time')} ({x})"
    if isinstance(x, complex):
        return "a complex number"
    return f"a value of type {name}"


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
        raise InvalidNumberError(f"expected a number, got {_type_word(x)}")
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
    raise InvalidNumberError(f"expected a number, got {_type_word(x)}")


def to_float_or_none(x) -> float | None:
    """``float(Q(x))`` rounded to nearest, or None when the value is outside the float range
    (its magnitude would round to infinity). Tiny values round to 0.0 or a subnormal."""
    q = Q(x)
    try:
        f = float(q)
    except OverflowError:
        return None
    return f if math.isfinite(f) else None


def format_number(x, digits: int = 6, exact_up_to: int = 10) -> str:
    """A short human rendering of an exact rational: the exact form (``"-26/5"``) when it
    has at most ``exact_up_to`` characters, otherwise ``~`` and a decimal with ``digits``
    significant digits in scientific or plain notation (``"~3.33333e+400"``). Works for
    every rational, also far outside the float range (computed exactly on integers)."""
    q = Q(x)
    if q.q == 1 and q.p.bit_length() <= 40:
        s = str(q)
        if len(s) <= exact_up_to:
            return s
    elif q.p.bit_length() + q.q.bit_length() <= 4 * exact_up_to:
        s = str(q)
        if len(s) <= exact_up_to:
            return s
    f = to_float_or_none(q)
    if f is not None and (f == 0.0 or abs(f) >= 1e-300):
        if f != 0.0 or q == 0:
            return f"~{f:.{digits}g}"
    return "~" + _scientific(q, digits)


def _scientific(q: fmpq, digits: int) -> str:
    """``m.mmmmme±E`` for a non-zero rational, exact integer arithmetic."""
    if q == 0:
        return "0"
    sign = "-" if q < 0 else ""
    p, d = abs(int(q.p)), int(q.q)
    # estimate E = floor(log10(p/d)) from bit lengths, then correct exactly
    e = int((p.bit_length() - d.bit_length()) * 0.30102999566398120)

    def ge(k):  # p/d >= 10**k
        return p * 10 ** (-k) >= d if k < 0 else p >= d * 10**k

    while not ge(e):
        e -= 1
    while ge(e + 1):
        e += 1
    # mantissa: round(p / d / 10**(e - digits + 1))
    k = e - digits + 1
    num, den = (p, d * 10**k) if k >= 0 else (p * 10 ** (-k), d)
    m = (2 * num + den) // (2 * den)
    if m >= 10**digits:
        m //= 10
        e += 1
    ms = str(m)
    mant = ms[0] + ("." + ms[1:].rstrip("0") if ms[1:].rstrip("0") else "")
    return f"{sign}{mant}e{'+' if e >= 0 else '-'}{abs(e):02d}"
