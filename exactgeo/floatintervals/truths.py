"""Three-valued results in arrays: int8 Kleene codes and their logic.

:data:`TRUTH_TRUE` = 1, :data:`TRUTH_UNDETERMINED` = 0, :data:`TRUTH_FALSE` = −1 are the
:attr:`~exactgeo.signs.Truth.code` of ``Truth.TRUE``, ``Truth.UNDETERMINED`` and
``Truth.FALSE`` (the table is in :mod:`exactgeo.floatintervals`); in this order AND is
``np.minimum``, OR is ``np.maximum`` and NOT is negation. Signs are int8 −1/0/+1 with
:data:`SIGN_UNDETERMINED` = 2.
"""

from __future__ import annotations

import numpy as np

from ..signs import Truth

__all__ = [
    "SIGN_UNDETERMINED",
    "TRUTH_FALSE",
    "TRUTH_TRUE",
    "TRUTH_UNDETERMINED",
    "as_truth",
    "truth_and",
    "truth_not",
    "truth_or",
]

TRUTH_TRUE = np.int8(1)
TRUTH_UNDETERMINED = np.int8(0)
TRUTH_FALSE = np.int8(-1)
SIGN_UNDETERMINED = np.int8(2)


def truth_and(*ts) -> np.ndarray:
    """Kleene AND of int8 truth arrays (FALSE dominates)."""
    out = ts[0]
    for t in ts[1:]:
        out = np.minimum(out, t)
    return out


def truth_or(*ts) -> np.ndarray:
    """Kleene OR of int8 truth arrays (TRUE dominates)."""
    out = ts[0]
    for t in ts[1:]:
        out = np.maximum(out, t)
    return out


def truth_not(t) -> np.ndarray:
    """Kleene NOT (UNDETERMINED stays UNDETERMINED)."""
    return (-np.asarray(t)).astype(np.int8)


def as_truth(t) -> Truth:
    """One Kleene int8 value as an :class:`exactgeo.signs.Truth` (:meth:`Truth.from_code`)."""
    return Truth.from_code(t)
