"""Input of the filtered predicates: numbers classified once, at the boundary.

A coordinate becomes a Python float when it is exactly a binary64 number (then the float
stages may run on it) and an ``fmpq`` otherwise; batch arguments become an :class:`_Arg`
(float64 rows plus the exact values of the entries that are not floats). Malformed input
raises :class:`~exactgeo.errors.InvalidNumberError` or
:class:`~exactgeo.errors.InvalidShapeError`, naming the argument and the row.
"""

from __future__ import annotations

import numbers as _numbers
from collections.abc import Sequence

import numpy as np
from flint import fmpq, fmpz

from ..errors import InvalidNumberError, InvalidShapeError
from ..numbers import Q
from .constants import _TWO53

__all__: list[str] = []

def _classify(x, where: str):
    """One coordinate: a Python float when it is exactly a binary64 number, else an fmpq.

    Raises InvalidNumberError (NaN, infinity, bool, unsupported type, malformed string)
    and InvalidShapeError (a nested sequence where a number belongs).
    """
    t = type(x)
    if t is float:
        if x - x == 0.0:  # finite
            return x
        raise InvalidNumberError(f"{where}: expected a finite number, got {x!r}")
    if t is int:
        if -_TWO53 <= x <= _TWO53:
            return float(x)
        try:
            fx = float(x)
        except OverflowError:
            return fmpq(x)
        return fx if fx == x else fmpq(x)
    if t is fmpq:
        return _exact_float_or_fmpq(x)
    if isinstance(x, (bool, np.bool_)):
        raise InvalidNumberError(f"{where}: expected a number, got a bool ({x!r})")
    if isinstance(x, np.floating):
        if x.dtype.itemsize > 8:
            raise InvalidNumberError(
                f"{where}: {x.dtype} values are not supported (convert to float64 or to exact numbers)"
            )
        return _classify(float(x), where)
    if isinstance(x, (np.integer, fmpz)) or (isinstance(x, _numbers.Integral) and not isinstance(x, bool)):
        return _classify(int(x), where)
    if isinstance(x, (list, tuple, np.ndarray)):
        raise InvalidShapeError(f"{where}: expected a number, got a nested {type(x).__name__} (ragged input?)")
    try:
        q = Q(x)
    except InvalidNumberError as e:
        raise InvalidNumberError(f"{where}: {e}") from None
    return _exact_float_or_fmpq(q)


def _exact_float_or_fmpq(q: fmpq):
    """``q`` as a Python float when a binary64 number equals it exactly, else ``q``.

    An exact conversion, not a rounding: ``Fraction(1, 2)``, ``"0.25"`` or ``fmpq(3)``
    take the float stage; ``1/3`` or ``"0.1"`` skip it.
    """
    d = int(q.q)
    if d & (d - 1):  # the denominator is not a power of two
        return q
    n = int(q.p)
    try:
        f = n / d  # correctly rounded
    except OverflowError:
        return q
    return f if f.as_integer_ratio() == (n, d) else q


def _scalar_tuple(v, k: int, name: str, fname: str):
    """A point (k=2), line (k=3) given as a length-k sequence or array: classified values."""
    if isinstance(v, np.ndarray):
        if v.shape != (k,):
            raise InvalidShapeError(f"{fname}: argument {name!r} must have shape ({k},), got shape {v.shape}")
        if v.dtype.kind == "f" and v.dtype.itemsize > 8:
            raise InvalidNumberError(f"{fname}: argument {name!r}: {v.dtype} arrays are not supported")
        v = v.tolist()
    elif isinstance(v, (str, bytes)) or not isinstance(v, Sequence):
        raise InvalidShapeError(
            f"{fname}: argument {name!r} must be a sequence of {k} numbers, got {type(v).__name__}"
        )
    if len(v) != k:
        raise InvalidShapeError(f"{fname}: argument {name!r} must have {k} coordinates, got {len(v)}")
    return tuple(_classify(x, f"{fname}: {name}[{j}]") for j, x in enumerate(v))


class _Arg:
    """A parsed batch argument: ``m`` rows of ``k`` numbers (``m == 1`` broadcasts).

    ``f`` is a float64 array (m, k). When every entry is exactly a binary64 number,
    ``q`` and ``nonfloat`` are None. Otherwise ``q`` holds fmpq values for the entries
    that are not (None elsewhere, the float there is a 0.0 placeholder) and ``nonfloat``
    marks the rows containing one. Float arrays are not scanned for NaN / inf up front:
    every float stage refuses a non-finite entry (proofs/float_bounds.py, IEEE facts),
    and :meth:`values` rejects it before the later stages see it.
    """

    __slots__ = ("name", "fname", "f", "q", "nonfloat")

    def __init__(self, name, fname, f, q=None, nonfloat=None):
        self.name, self.fname, self.f, self.q, self.nonfloat = name, fname, f, q, nonfloat

    @property
    def m(self) -> int:
        return self.f.shape[0]

    def col(self, j):
        """Column j: a 1-D float view, or a Python float for a broadcast single row."""
        if self.m == 1:
            return float(self.f[0, j])
        return self.f[:, j]

    def values(self, idx: np.ndarray) -> list:
        """Rows ``idx`` (of the broadcast result) as tuples of floats / fmpq."""
        single = self.m == 1
        rows_idx = np.zeros(len(idx), dtype=np.intp) if single else idx
        sub = self.f[0:1] if single else self.f[idx]
        if self.q is None and not np.isfinite(sub).all():
            bad = np.flatnonzero(~np.isfinite(sub).all(axis=1))[0]
            row = 0 if single else int(idx[bad])
            where = f"{self.name!r}" if single else f"{self.name}[{row}]"
            raise InvalidNumberError(
                f"{self.fname}: argument {where} must hold finite numbers, got {self.f[row].tolist()}"
            )
        if single:
            one = tuple(sub[0].tolist())
            if self.q is not None:
                one = tuple(self.q[0, j] if self.q[0, j] is not None else one[j] for j in range(len(one)))
            return [one] * len(idx)
        out = [tuple(r) for r in sub.tolist()]
        if self.q is not None:
            nf = self.nonfloat[rows_idx]
            for pos in np.flatnonzero(nf):
                row = int(rows_idx[pos])
                qr = self.q[row]
                out[pos] = tuple(qr[j] if qr[j] is not None else out[pos][j] for j in range(len(qr)))
        return out


def _parse_array(x, tail: tuple, name: str, fname: str) -> _Arg:
    """Parse an array argument of shape (n, *tail) or tail (one row, broadcast)."""
    k = int(np.prod(tail))
    tail_txt = ", ".join(str(t) for t in tail)
    if isinstance(x, np.ndarray):
        arr = x
    else:
        if isinstance(x, (str, bytes)) or not isinstance(x, (Sequence, np.ndarray)):
            raise InvalidShapeError(
                f"{fname}: argument {name!r} must be an array of shape (n, {tail_txt}) or ({tail_txt}), "
                f"got {type(x).__name__}"
            )
        try:
            arr = np.array(x, dtype=object)
        except (ValueError, TypeError) as e:
            raise InvalidShapeError(f"{fname}: argument {name!r} is ragged or not rectangular: {e}") from None
    if arr.shape == tail:
        arr = arr.reshape((1,) + tail)
    if arr.ndim != len(tail) + 1 or arr.shape[1:] != tail:
        raise InvalidShapeError(
            f"{fname}: argument {name!r} must have shape (n, {tail_txt}) or ({tail_txt}), got shape {arr.shape}"
        )
    m = arr.shape[0]
    arr = arr.reshape(m, k)
    kind = arr.dtype.kind
    if kind == "f":
        if arr.dtype.itemsize > 8:
            raise InvalidNumberError(
                f"{fname}: argument {name!r}: {arr.dtype} arrays are not supported "
                f"(convert to float64 or to an object array of exact numbers)"
            )
        return _Arg(name, fname, np.asarray(arr, dtype=np.float64))
    if kind in "iu":
        if arr.size == 0 or (int(arr.max()) <= _TWO53 and int(arr.min()) >= -_TWO53):
            return _Arg(name, fname, arr.astype(np.float64))
        arr = arr.astype(object)
        kind = "O"
    if kind == "b":
        raise InvalidNumberError(f"{fname}: argument {name!r}: expected numbers, got a bool array")
    if kind in "US":
        arr = arr.astype(object)
        kind = "O"
    if kind != "O":
        raise InvalidNumberError(f"{fname}: argument {name!r}: expected real numbers, got dtype {arr.dtype}")
    flat = arr.ravel()
    if set(map(type, flat)) <= {float, np.float64}:
        f = flat.astype(np.float64).reshape(m, k)
        if not np.isfinite(f).all():
            bad = int(np.flatnonzero(~np.isfinite(f.ravel()))[0])
            raise InvalidNumberError(
                f"{fname}: argument {name}[{bad // k}] must hold finite numbers, got {f[bad // k].tolist()}"
            )
        return _Arg(name, fname, f)
    fl = np.zeros(m * k)
    qs = np.empty(m * k, dtype=object)
    nfe = np.zeros(m * k, dtype=bool)
    for j, v in enumerate(flat):
        where = f"{fname}: argument {name!r} at {name}[{j // k}, {j % k}]"
        c = _classify(v, where)
        if type(c) is float:
            fl[j] = c
        else:
            qs[j] = c
            nfe[j] = True
    if not nfe.any():
        return _Arg(name, fname, fl.reshape(m, k))
    return _Arg(name, fname, fl.reshape(m, k), qs.reshape(m, k), nfe.reshape(m, k).any(axis=1))


def _common_n(fname: str, *args: _Arg) -> int:
    n = 1
    for a in args:
        if a.m != 1:
            if n != 1 and a.m != n:
                shapes = ", ".join(f"{b.name}: {b.m} rows" for b in args)
                raise InvalidShapeError(f"{fname}: row counts do not broadcast ({shapes})")
            n = a.m
    return n


def _nonfloat_rows(n: int, *args: _Arg):
    """Bool mask (n,) of result rows with a non-binary64 entry in some argument, or None."""
    mask = None
    for a in args:
        if a.nonfloat is None:
            continue
        nf = np.broadcast_to(a.nonfloat, (n,)) if a.m == 1 else a.nonfloat
        mask = nf.copy() if mask is None else (mask | nf)
    return mask
