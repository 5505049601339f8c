"""Error-free transformations and floating-point expansions, vectorised over numpy arrays.

These are the building blocks of the adaptive (exact) stage of the predicates in
:mod:`exactgeo.predicates`: every function here works element-wise on float64 arrays
(or Python floats) and is **exact** under the conditions stated in its docstring, for
binary64 with round-to-nearest and no fused multiply-add (numpy never fuses separate
operations). The conditions are range conditions (no overflow, and for products no
underflow); the caller checks them (``proofs/adaptive_orient2d.py`` proves the ranges
used by :mod:`exactgeo.predicates`, and checks every algorithm here exhaustively in a
small binary format).

* :func:`two_sum` / :func:`two_diff` -- ``x + y = s + e`` exactly (Knuth / Moller);
* :func:`split` -- Veltkamp's splitting of a float into two 26-bit halves;
* :func:`two_product` -- ``x * y = p + e`` exactly (Dekker), numpy having no fma;
* :func:`grow_expansion`, :func:`expansion_sum` -- sums of nonoverlapping expansions
  (Shewchuk 1997, Theorems 10 and 12), components kept at a fixed count (zeros allowed)
  so that whole arrays are processed without a per-row loop;
* :func:`expansion_sign` -- the exact sign of a nonoverlapping expansion: the sign of its
  most significant non-zero component.

An *expansion* is a list of arrays ``[e0, e1, ..., ek]`` whose element-wise sum is the
represented value; *nonoverlapping and increasing* means (per element) that the non-zero
components are in increasing magnitude and the lowest set bit of each is above the
highest set bit of the previous one (Shewchuk's definition). Zero components may appear
anywhere.

The algorithms are the published ones (Dekker 1971, Knuth TAOCP 4.2.2, Shewchuk 1997);
the code is written for numpy arrays here.
"""

from __future__ import annotations

import numpy as np

__all__ = [
    "SPLITTER",
    "two_sum",
    "two_diff",
    "split",
    "two_product",
    "grow_expansion",
    "expansion_sum",
    "expansion_sign",
]

#: Veltkamp's splitting constant for binary64: 2^ceil(53/2) + 1 = 2^27 + 1.
SPLITTER = 134217729.0


def two_sum(a, b):
    """``(s, e)`` with ``s = fl(a + b)`` and ``a + b = s + e`` exactly.

    Exact for all finite floats when no intermediate overflows (Knuth's branch-free
    algorithm; sums are exact in the subnormal range, so underflow never matters).
    ``|e| <= ulp(s)/2``: ``(e, s)`` is a nonoverlapping expansion.
    """
    s = a + b
    bv = s - a
    av = s - bv
    return s, (a - av) + (b - bv)


def two_diff(a, b):
    """``(s, e)`` with ``s = fl(a - b)`` and ``a - b = s + e`` exactly (as :func:`two_sum`)."""
    s = a - b
    bv = a - s
    av = s + bv
    return s, (a - av) + (bv - b)


def split(a):
    """Veltkamp's split: ``(hi, lo)`` with ``a = hi + lo`` exactly, each fitting in 26 bits.

    Exact when ``SPLITTER * a`` does not overflow and no operation underflows (both hold
    on the ranges used by the predicates: ``|a| <= 2^802`` and ``a`` a multiple of
    ``2^-904``).
    """
    c = SPLITTER * a
    big = c - a
    hi = c - big
    return hi, a - hi


def two_product(a, b, a_split=None, b_split=None):
    """``(p, e)`` with ``p = fl(a * b)`` and ``a * b = p + e`` exactly (Dekker).

    Exact when no operation overflows and ``a * b`` does not underflow in the sense of
    Boldo's condition (the exponents of the last bits of ``a`` and ``b`` sum to at least
    ``-1074 + 52``); the predicates call it on multiples of ``2^-452`` with magnitude at
    most ``2^401``, far inside that. Pre-computed splits may be passed to share them.
    """
    p = a * b
    ahi, alo = split(a) if a_split is None else a_split
    bhi, blo = split(b) if b_split is None else b_split
    err = p - ahi * bhi
    err = err - alo * bhi
    err = err - ahi * blo
    return p, alo * blo - err


def grow_expansion(e: list, b) -> list:
    """The expansion ``e + b`` with ``len(e) + 1`` components (Shewchuk's Grow-Expansion).

    If ``e`` is nonoverlapping and increasing (zeros allowed), so is the result
    (Shewchuk 1997, Theorem 10). Exact when no sum overflows.
    """
    out = []
    q = b
    for x in e:
        q, h = two_sum(q, x)
        out.append(h)
    out.append(q)
    return out


def expansion_sum(e: list, f: list) -> list:
    """The expansion ``e + f`` with ``len(e) + len(f)`` components (Shewchuk's Expansion-Sum).

    Each component of ``f`` is grown into the upper part of the running result. If ``e``
    and ``f`` are nonoverlapping and increasing (zeros allowed), so is the result
    (Shewchuk 1997, Theorem 12). Exact when no sum overflows.
    """
    h = list(e)
    m = len(e)
    for i, x in enumerate(f):
        h[i:] = grow_expansion(h[i : i + m], x)
    return h


def expansion_sign(e: list):
    """The exact sign (-1, 0, +1 as int8) of a nonoverlapping increasing expansion.

    For such an expansion the most significant non-zero component outweighs the sum of
    all others (they are below its last bit), so its sign is the sign of the sum.
    """
    sign = np.sign(e[-1]).astype(np.int8)
    for x in reversed(e[:-1]):
        z = sign == 0
        if not z.any():
            break
        sign[z] = np.sign(x[z]) if isinstance(x, np.ndarray) else np.sign(x)
    return sign
