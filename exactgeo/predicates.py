"""Filtered predicates: exact signs, answered by the cheapest stage that can prove them.

Every predicate here is **exact**: the returned sign is the sign of the exact rational
value of the expression for the numbers given (floats count with their binary value,
as :func:`~exactgeo.numbers.Q` reads them). Each runs three stages (the CGAL / Shewchuk
filtered-predicate pattern, see ``docs/conventions.md`` for the signs):

1. **float** -- binary64 evaluation with a proven forward error bound
   (``proofs/float_bounds.py``). It runs only when every coordinate is exactly a binary64
   number: a float, or an int / Fraction / fmpq / string whose value a float represents
   exactly (it is converted without rounding); other exact input (``1/3``, ``"0.1"``)
   skips it. It answers only when the bound proves the
   sign, and refuses (hands the entry on) otherwise -- including every input on which an
   intermediate overflows or underflows beyond what the proof allows.
2. **ball** -- python-flint ``arb`` balls at :data:`BALL_PRECISION_BITS` bits; answers
   when the ball excludes 0, or is exactly 0 (radius 0).
3. **exact** -- ``fmpq`` arithmetic; always answers.

Batch versions (``*_many``) run stage 1 vectorised over numpy arrays in cache-sized
chunks and send only the undecided entries to stages 2 and 3, one Python call each.

Predicates (``Sign`` results, ``int8`` arrays of -1/0/+1 for the batch versions):

* :func:`orient2d` / :func:`orient2d_many`: ``sign((q - p) x (r - p))``, POSITIVE when
  p, q, r turn counter-clockwise.
* :func:`det3_sign` / :func:`det3_sign_many`: sign of a 3x3 determinant.
* :func:`side_of_line` / :func:`side_of_line_many`: ``sign(a x + b y + c)``, POSITIVE on
  the side the normal ``(a, b)`` points to.

The float stages alone (for tests): :func:`orient2d_float_stage`,
:func:`det3_float_stage`, :func:`side_of_line_float_stage` -- certified: they answer a
``Sign`` or :data:`~exactgeo.signs.UNDETERMINED`, never a wrong sign, and raise
:class:`~exactgeo.errors.FilterRangeError` outside their range.

Instrumentation: :class:`StageCounts` (pass ``stats=``), :func:`float_filter_disabled`
and :func:`ball_filter_disabled` (context managers; with both, the exact stage decides
everything).

The float stages assume IEEE 754 binary64 with round-to-nearest, gradual underflow and
no fused multiply-add between the separate numpy / Python operations (numpy and CPython
never fuse separate operations). The module checks rounding and subnormals at every call
(a few operations) and skips the float stage if the process runs in another mode (for
instance flush-to-zero set by a foreign library).
"""

from __future__ import annotations

import contextlib
import contextvars
import numbers as _numbers
from collections.abc import Sequence

import numpy as np
from flint import arb, ctx, fmpq, fmpq_mat, fmpz

from .errors import ExactGeoError, FilterRangeError, InvalidNumberError, InvalidShapeError
from .expansions import expansion_sign, expansion_sum, split, two_diff, two_product
from .numbers import Q
from .signs import UNDETERMINED, Sign

__all__ = [
    "orient2d",
    "orient2d_many",
    "orient2d_float_stage",
    "det3_sign",
    "det3_sign_many",
    "det3_float_stage",
    "side_of_line",
    "side_of_line_many",
    "side_of_line_float_stage",
    "StageCounts",
    "float_filter_disabled",
    "adaptive_stage_disabled",
    "ball_filter_disabled",
    "UNIT_ROUNDOFF",
    "ORIENT2D_ERRBOUND_A",
    "SIDE_OF_LINE_ERRBOUND_A",
    "DET3_ERRBOUND_A",
    "FLOAT_STAGE_TINY",
    "ORIENT2D_SAFE_RANGE",
    "SIDE_OF_LINE_SAFE_RANGE",
    "DET3_ENTRY_RANGE",
    "ORIENT2D_ADAPTIVE_RANGE",
    "ORIENT2D_ERRBOUND_C",
    "BALL_PRECISION_BITS",
]

# ----------------------------------------------------------------------------- constants

#: Unit roundoff of binary64 with round-to-nearest, u = 2^-53.
UNIT_ROUNDOFF = 2.0**-53

#: Shewchuk's orient2d stage-A constant (3 + 16u)u. With L = fl(ab), R = fl(cd) the
#: float products of coordinate differences, D = fl(L - R), S = fl(|L| + |R|), the sign
#: of D is the exact sign whenever |D| > fl(fl(E*S) + FLOAT_STAGE_TINY), for every finite
#: binary64 input. Proof: proofs/float_bounds.py, claims "orient2d: ...".
ORIENT2D_ERRBOUND_A = (3.0 + 16.0 * UNIT_ROUNDOFF) * UNIT_ROUNDOFF

#: (2 + 12u)u for fl(fl(fl(a*x) + fl(b*y)) + c) with S = fl(fl(|ax| + |by|) + |c|) and the
#: same test as orient2d. Proof: proofs/float_bounds.py, claims "side_of_line: ...".
SIDE_OF_LINE_ERRBOUND_A = (2.0 + 12.0 * UNIT_ROUNDOFF) * UNIT_ROUNDOFF

#: (4 + 32u)u for the cofactor expansion of a 3x3 determinant along its first row, S the
#: float permanent of |M| evaluated along the same tree, test |D| > fl(E*S); valid on
#: DET3_ENTRY_RANGE. Proof: proofs/float_bounds.py, claims "det3: ...".
DET3_ERRBOUND_A = (4.0 + 32.0 * UNIT_ROUNDOFF) * UNIT_ROUNDOFF

#: Added to the error bound of the orient2d and side_of_line float tests: it dominates
#: the absolute error of products that underflow (at most 2^-1075 each), so those stages
#: are sound for every finite input (proofs/float_bounds.py, "underflow terms absorbed").
#: A stage whose magnitude S is at most TINY (or not finite: overflow) is out of range.
FLOAT_STAGE_TINY = 2.0**-1000

#: Sufficient condition (not a check): when every non-zero float coordinate difference
#: has magnitude in this range, the orient2d float stage is in range (S finite and
#: S > TINY unless both products are 0, which its exact-zero shortcut answers).
#: proofs/float_bounds.py, "orient2d safe range".
ORIENT2D_SAFE_RANGE = (2.0**-495, 2.0**510)

#: The same for the entries a, b, c, x, y of side_of_line (proofs/float_bounds.py).
SIDE_OF_LINE_SAFE_RANGE = (2.0**-495, 2.0**510)

#: The det3 float stage runs only when every entry is 0 or has magnitude in this closed
#: range: then every intermediate result is 0 or normal and none overflows (checked in
#: proofs/float_bounds.py, "det3 range"); other matrices go to the ball stage.
DET3_ENTRY_RANGE = (2.0**-300, 2.0**300)

#: The orient2d adaptive stage (error-free transformations, exact without fmpq) runs on a
#: row only when every coordinate is 0 or has magnitude in this closed range. Then every
#: coordinate, difference, tail and split half is a multiple of 2^-452 of magnitude at
#: most 2^401, so no operation of the stage overflows, every non-zero product is normal
#: (>= 2^-904) and Dekker's two-product is exact (proofs/adaptive_orient2d.py, "range").
#: Rows outside it go to the ball and exact (fmpq) stages.
ORIENT2D_ADAPTIVE_RANGE = (2.0**-400, 2.0**400)

#: 16u^2 = 2^-102: the stage-C test of the adaptive orient2d. With the rounded
#: differences' exact products L + Lt = ab, R + Rt = cd, the first-order tail terms added
#: in float and the result det_C, the sign of det_C is exact whenever
#: |det_C| > fl(ERRBOUND_C * fl(|L| + |R|)) on ORIENT2D_ADAPTIVE_RANGE
#: (proofs/adaptive_orient2d.py, "stage C").
ORIENT2D_ERRBOUND_C = 16.0 * UNIT_ROUNDOFF * UNIT_ROUNDOFF

#: Working precision (bits) of the ball stage.
BALL_PRECISION_BITS = 128

# Chunk length of the vectorised orient2d float stage: the few work arrays of this many
# float64 stay in the L2 cache (the fastest of 2^11..2^16 in a scratch measurement on the
# development machine; 10^6 rows: 6.1 ms at 2^14 against 12.5 ms at 2^11).
_CHUNK = 16384

_TWO53 = 2**53

# Chunk length of the adaptive stage (its temporaries are many: smaller chunks).
_ADAPT_CHUNK = 8192

# ----------------------------------------------------------------------------- switches

_FLOAT_ON: contextvars.ContextVar[bool] = contextvars.ContextVar("exactgeo_float_filter", default=True)
_ADAPT_ON: contextvars.ContextVar[bool] = contextvars.ContextVar("exactgeo_adaptive_stage", default=True)
_BALL_ON: contextvars.ContextVar[bool] = contextvars.ContextVar("exactgeo_ball_filter", default=True)


@contextlib.contextmanager
def float_filter_disabled():
    """Within the block, the predicates skip their float stages: the float filter and
    the adaptive (expansion) stage; ball and exact decide.

    Used by tests to run one suite with and without the filter; results are identical
    (every stage is exact), only :class:`StageCounts` change.
    """
    token = _FLOAT_ON.set(False)
    try:
        yield
    finally:
        _FLOAT_ON.reset(token)


@contextlib.contextmanager
def adaptive_stage_disabled():
    """Within the block, orient2d skips its adaptive (expansion) stage only."""
    token = _ADAPT_ON.set(False)
    try:
        yield
    finally:
        _ADAPT_ON.reset(token)


@contextlib.contextmanager
def ball_filter_disabled():
    """Within the block, the predicates skip their arb ball stage."""
    token = _BALL_ON.set(False)
    try:
        yield
    finally:
        _BALL_ON.reset(token)


class StageCounts:
    """How many answers each stage gave; pass one as ``stats=`` to accumulate.

    Attributes ``float`` (float filter), ``adaptive`` (orient2d's expansion stage),
    ``ball``, ``exact`` (ints). ``reset()`` zeroes them, ``as_dict()`` returns
    ``{"float": ..., "adaptive": ..., "ball": ..., "exact": ...}``, ``total`` is their
    sum (the number of answers given).
    """

    __slots__ = ("float", "adaptive", "ball", "exact")

    def __init__(self) -> None:
        self.reset()

    def reset(self) -> None:
        self.float = 0
        self.adaptive = 0
        self.ball = 0
        self.exact = 0

    def as_dict(self) -> dict:
        return {"float": self.float, "adaptive": self.adaptive, "ball": self.ball, "exact": self.exact}

    @property
    def total(self) -> int:
        return self.float + self.adaptive + self.ball + self.exact

    def __repr__(self) -> str:
        return (
            f"StageCounts(float={self.float}, adaptive={self.adaptive}, ball={self.ball}, "
            f"exact={self.exact})"
        )


def _check_stats(stats, fname):
    if stats is not None and not isinstance(stats, StageCounts):
        raise ExactGeoError(f"{fname}: stats must be a StageCounts or None, got {type(stats).__name__}")


# ----------------------------------------------------------------------------- environment

_P_TINY = 2.0**-1073
_P_HALF = 0.5
_P_ONE = 1.0
_P_3U2 = 3.0 * 2.0**-54
_P_U2 = 2.0**-54
_P_1ULP = 1.0 + 2.0**-52
_P_M1ULP = -_P_1ULP
_NP_PROBE_A = np.array([2.0**-1073, 1.0, -1.0, 1.0])
_NP_PROBE_B = np.array([0.5, 3.0 * 2.0**-54, -3.0 * 2.0**-54, 2.0**-54])
_NP_EXPECT_MUL0 = 2.0**-1074


def _python_env_ok() -> bool:
    """Python floats: gradual underflow (no FTZ/DAZ) and round-to-nearest-even."""
    return (
        _P_TINY * _P_HALF == _NP_EXPECT_MUL0
        and _P_ONE + _P_3U2 == _P_1ULP
        and -_P_ONE - _P_3U2 == _P_M1ULP
        and _P_ONE + _P_U2 == _P_ONE
    )


def _numpy_env_ok() -> bool:
    """The same checks through numpy's vectorised loops."""
    m = _NP_PROBE_A * _NP_PROBE_B
    s = _NP_PROBE_A + _NP_PROBE_B
    return bool(
        m[0] == _NP_EXPECT_MUL0 and s[1] == _P_1ULP and s[2] == -_P_1ULP and s[3] == _P_ONE
    )


# ----------------------------------------------------------------------------- input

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


# ----------------------------------------------------------------------------- helpers

def _to_fmpq(v) -> fmpq:
    if type(v) is float:
        a, b = v.as_integer_ratio()
        return fmpq(a, b)
    return v


def _arb_sign(v: arb):
    """The sign of an arb ball when certain: +1, -1, 0 (exact zero ball), else None."""
    if v > 0:
        return 1
    if v < 0:
        return -1
    if v.is_zero():
        return 0
    return None


def _exact_sign(v: fmpq) -> int:
    return 1 if v > 0 else (-1 if v < 0 else 0)


def _later_stages(fname, idx, out, stats, ball_fn, exact_fn, *args: _Arg):
    """Run the ball then the exact stage on result rows ``idx`` (writes ``out``)."""
    if len(idx) == 0:
        return
    cols = [a.values(idx) for a in args]
    nball = nexact = 0
    use_ball = _BALL_ON.get()
    if use_ball:
        pending = []
        with ctx.workprec(BALL_PRECISION_BITS):
            for pos, vals in enumerate(zip(*cols)):
                s = ball_fn(*[arb(v) for t in vals for v in t])
                if s is None:
                    pending.append(pos)
                else:
                    out[idx[pos]] = s
                    nball += 1
    else:
        pending = range(len(idx))
    for pos in pending:
        vals = [_to_fmpq(v) for c in cols for v in c[pos]]
        out[idx[pos]] = exact_fn(*vals)
        nexact += 1
    if stats is not None:
        stats.ball += nball
        stats.exact += nexact


def _scalar_later(vals, stats, ball_fn, exact_fn) -> Sign:
    if _BALL_ON.get():
        with ctx.workprec(BALL_PRECISION_BITS):
            s = ball_fn(*[arb(v) for v in vals])
        if s is not None:
            if stats is not None:
                stats.ball += 1
            return Sign(s)
    if stats is not None:
        stats.exact += 1
    return Sign(exact_fn(*[_to_fmpq(v) for v in vals]))


def _all_float(vals) -> bool:
    return all(type(v) is float for v in vals)


# ============================================================================= orient2d

def _o2d_value(px, py, qx, qy, rx, ry):
    """The orient2d expression, written once: evaluated on arb balls (ball stage) and on
    fmpq (exact stage)."""
    return (qx - px) * (ry - py) - (qy - py) * (rx - px)


def _o2d_ball(*v):
    return _arb_sign(_o2d_value(*v))


def _o2d_exact(*v):
    return _exact_sign(_o2d_value(*v))


def _o2d_float(px, py, qx, qy, rx, ry):
    """Float stage on Python floats: (sign or None, in_range). Exact op order of the proof."""
    a = qx - px
    b = ry - py
    c = qy - py
    d = rx - px
    L = a * b
    R = c * d
    D = L - R
    S = abs(L) + abs(R)
    T = ORIENT2D_ERRBOUND_A * S
    T = T + FLOAT_STAGE_TINY
    if D > T:
        return 1, True
    if -D > T:
        return -1, True
    # Exact-zero shortcut: fl(x - y) == 0 iff x == y, so a zero factor in each product
    # means AB = CD = 0 exactly (S == 0 excludes inf * 0 = nan from overflowed differences).
    if (a == 0.0 or b == 0.0) and (c == 0.0 or d == 0.0) and S == 0.0:
        return 0, True
    return None, (S - S == 0.0 and S > FLOAT_STAGE_TINY)


def _o2d_stage_c(px, py, qx, qy, rx, ry):
    """Adaptive stage C on floats or arrays in ORIENT2D_ADAPTIVE_RANGE: ``(det_C, T)``.

    The sign of ``det_C`` is the exact sign when ``|det_C| > T`` (proofs/adaptive_orient2d.py,
    "stage C"; the operations below, in this order, are the ones proved). Exact steps:
    the differences with their tails (two_diff), the products of the rounded differences
    (two_product), their difference (two_diff). Float steps: the tail products of first
    order; the second-order products ``at*bt``, ``ct*dt`` are left out (bounded).
    """
    a, at = two_diff(qx, px)
    b, bt = two_diff(ry, py)
    c, ct = two_diff(qy, py)
    d, dt = two_diff(rx, px)
    L, Lt = two_product(a, b)
    R, Rt = two_product(c, d)
    s1, s0 = two_diff(L, R)
    h1 = Lt - Rt
    h2 = a * bt + at * b
    h3 = c * dt + ct * d
    f = h2 - h3
    g = (s0 + h1) + f
    det = s1 + g
    T = ORIENT2D_ERRBOUND_C * (abs(L) + abs(R))
    return det, T


def _o2d_expansion_sign(px, py, qx, qy, rx, ry) -> np.ndarray:
    """Adaptive stage D: the exact sign (int8 array) from a nonoverlapping expansion.

    Arrays in ORIENT2D_ADAPTIVE_RANGE. With x - y = s + t exactly for each difference,
    det = (a + at)(b + bt) - (c + ct)(d + dt) is the sum of eight exact products
    (two_product: two components each), summed by expansion_sum into 16 components; rows
    whose four tails are 0 only need the first four (``ab - cd``). Exact.
    """
    a, at = two_diff(qx, px)
    b, bt = two_diff(ry, py)
    c, ct = two_diff(qy, py)
    d, dt = two_diff(rx, px)
    sa, sb, sc, sd = split(a), split(b), split(c), split(d)
    L, Lt = two_product(a, b, sa, sb)
    R, Rt = two_product(c, d, sc, sd)
    B = expansion_sum([Lt, L], [-Rt, -R])
    sign = expansion_sign(B)
    tails = (at != 0.0) | (bt != 0.0) | (ct != 0.0) | (dt != 0.0)
    if tails.any():
        k = np.flatnonzero(tails)
        a, b, c, d, at, bt, ct, dt = (x[k] for x in (a, b, c, d, at, bt, ct, dt))
        sa, sb, sc, sd = ((h[k], lo[k]) for h, lo in (sa, sb, sc, sd))
        sat, sbt, sct, sdt = split(at), split(bt), split(ct), split(dt)

        def prod(x, y, sx, sy, neg):
            p, e = two_product(x, y, sx, sy)
            return [-e, -p] if neg else [e, p]

        C1 = expansion_sum(prod(a, bt, sa, sbt, False), prod(c, dt, sc, sdt, True))
        C2 = expansion_sum(prod(at, b, sat, sb, False), prod(ct, d, sct, sd, True))
        D1 = expansion_sum(prod(at, bt, sat, sbt, False), prod(ct, dt, sct, sdt, True))
        Bk = [x[k] for x in B]
        total = expansion_sum(expansion_sum(Bk, C1), expansion_sum(C2, D1))
        sign[k] = expansion_sign(total)
    return sign


def _adaptive_in_range(*cols) -> np.ndarray:
    """Rows (bool array) whose coordinates are all 0 or in ORIENT2D_ADAPTIVE_RANGE."""
    lo, hi = ORIENT2D_ADAPTIVE_RANGE
    # fast check by reductions: every column's largest |x| <= hi, smallest non-zero >= lo
    fine = True
    for x in cols:
        ax = np.abs(x)
        if not (ax.max(initial=0.0) <= hi and ax.min(initial=np.inf, where=ax != 0.0) >= lo):
            fine = False
            break
    if fine:
        return np.ones(len(cols[0]), dtype=bool)
    ok = None
    for x in cols:
        ax = np.abs(x)
        r = (ax == 0.0) | ((ax >= lo) & (ax <= hi))
        ok = r if ok is None else (ok & r)
    return ok


#: Rows out of ORIENT2D_ADAPTIVE_RANGE are scaled by a power of two (one per row) so that
#: their largest coordinate magnitude lies in [2^389, 2^390): orient2d is homogeneous of
#: degree 2, so the sign is unchanged, and the scaled row is used only if it is in range
#: and no non-zero coordinate became 0 (then no scaled value is subnormal or was flushed,
#: so the scaling was exact).
_RESCALE_TOP = 390


def _rescale_rows(cols):
    """Each row of the six columns times 2^k(row) (exact where used, see _RESCALE_TOP)."""
    m = np.abs(cols[0])
    for x in cols[1:]:
        m = np.maximum(m, np.abs(x))
    _, e = np.frexp(m)  # m = f 2^e, 0.5 <= f < 1 (e = 0 for m = 0)
    k = _RESCALE_TOP - e
    return [np.ldexp(x, k) for x in cols]


def _o2d_adaptive(cols, out_signs: np.ndarray) -> np.ndarray:
    """The adaptive stage on gathered float columns (six 1-D arrays of one length k).

    Writes the exact sign of every row it answers into ``out_signs`` (int8, length k) and
    returns the bool mask of those rows: the rows in ORIENT2D_ADAPTIVE_RANGE, and the
    rows that a power-of-two scaling brings into it.
    """
    with np.errstate(all="ignore"):
        ok = _adaptive_in_range(*cols)
        if not ok.all():
            out_idx = np.flatnonzero(~ok)
            orig = [x[out_idx] for x in cols]
            scaled = _rescale_rows(orig)
            fixed = _adaptive_in_range(*scaled)
            for x, y in zip(orig, scaled):
                fixed &= (x == 0.0) == (y == 0.0)  # a non-zero flushed to 0 was not exact
            if fixed.any():
                cols = [x.copy() for x in cols]
                for x, y in zip(cols, scaled):
                    x[out_idx[fixed]] = y[fixed]
                ok[out_idx[fixed]] = True
        sel = None if ok.all() else np.flatnonzero(ok)
        c = cols if sel is None else [x[sel] for x in cols]
        k = len(c[0])
        if k == 0:
            return ok
        sgn = np.empty(k, dtype=np.int8)
        hard = []
        for s in range(0, k, _ADAPT_CHUNK):  # chunks: the ~80 temporaries stay in cache
            e = min(k, s + _ADAPT_CHUNK)
            det, T = _o2d_stage_c(*[x[s:e] for x in c])
            sgn[s:e] = np.sign(det)
            h = ~(np.abs(det) > T)
            if h.any():
                hard.append(np.flatnonzero(h) + s)
        if hard:
            h = np.concatenate(hard)
            sgn[h] = _o2d_expansion_sign(*[x[h] for x in c])
    if sel is None:
        out_signs[:] = sgn
    else:
        out_signs[sel] = sgn
    return ok


def _o2d_adaptive_scalar(vals):
    """Scalar stage C on six Python floats: a sign, or None (out of range / undecided)."""
    lo, hi = ORIENT2D_ADAPTIVE_RANGE
    for v in vals:
        av = abs(v)
        if not (av == 0.0 or lo <= av <= hi):
            return None
    det, T = _o2d_stage_c(*vals)
    if det > T:
        return 1
    if -det > T:
        return -1
    return None


_SIGNS = (Sign.NEGATIVE, Sign.ZERO, Sign.POSITIVE)
_POS, _NEG = Sign.POSITIVE, Sign.NEGATIVE


_FAST_TYPES = frozenset((float, int))


def orient2d(p, q, r, *, stats: StageCounts | None = None) -> Sign:
    """Exact orientation of three points: ``sign((q - p) x (r - p))``.

    POSITIVE when p, q, r turn counter-clockwise (r left of the directed line p->q),
    NEGATIVE clockwise, ZERO collinear (``docs/conventions.md``). Guarantee: **exact**
    for the exact values of the inputs (floats by their binary value).

    Float and int coordinates take a fast path (the float filter on Python floats, no
    fmpq built); the adaptive stage C, the ball and the exact stage follow only when the
    filter cannot decide.

    Parameters
    ----------
    p, q, r : pairs of numbers accepted by :func:`~exactgeo.numbers.Q`
        (int, float, Fraction, fmpq, decimal or fraction string); tuples, lists or
        shape-(2,) arrays.
    stats : StageCounts, optional
        incremented by one in the stage that answered.

    Raises
    ------
    InvalidShapeError, InvalidNumberError
        for a point that is not a pair of finite numbers.

    Examples
    --------
    >>> orient2d((0, 0), (1, 0), (0, 1))
    <Sign.POSITIVE: 1>
    >>> orient2d((0, 0), ("1/3", "1/3"), (1, 1))
    <Sign.ZERO: 0>
    """
    tp, tq, tr = type(p), type(q), type(r)
    if (tp is tuple or tp is list) and (tq is tuple or tq is list) and (tr is tuple or tr is list):
        try:
            px, py = p
            qx, qy = q
            rx, ry = r
        except ValueError:  # not pairs: the general path reports it
            ok = False
        else:
            ok = (type(px) is float and type(py) is float and type(qx) is float
                  and type(qy) is float and type(rx) is float and type(ry) is float)
            if not ok:
                t = _FAST_TYPES
                if (type(px) in t and type(py) in t and type(qx) in t and type(qy) in t
                        and type(rx) in t and type(ry) in t):
                    try:
                        fx = (float(px), float(py), float(qx), float(qy), float(rx), float(ry))
                    except OverflowError:
                        pass
                    else:  # int == float comparisons are exact: same values, or refuse
                        if (fx[0] == px and fx[1] == py and fx[2] == qx and fx[3] == qy
                                and fx[4] == rx and fx[5] == ry):
                            px, py, qx, qy, rx, ry = fx
                            ok = True
        # the float stage of _o2d_float, inlined (same operations, same order); the
        # environment probes of _python_env_ok, inlined
        if (ok and _FLOAT_ON.get() and _P_TINY * _P_HALF == _NP_EXPECT_MUL0
                and _P_ONE + _P_3U2 == _P_1ULP and -_P_ONE - _P_3U2 == _P_M1ULP
                and _P_ONE + _P_U2 == _P_ONE):
            a = qx - px
            b = ry - py
            c = qy - py
            d = rx - px
            L = a * b
            R = c * d
            D = L - R
            T = ORIENT2D_ERRBOUND_A * (abs(L) + abs(R)) + FLOAT_STAGE_TINY
            if D > T or -D > T:
                if stats is not None:
                    _check_stats(stats, "orient2d")
                    stats.float += 1
                return _POS if D > 0.0 else _NEG
    fname = "orient2d"
    _check_stats(stats, fname)
    vals = (
        _scalar_tuple(p, 2, "p", fname) + _scalar_tuple(q, 2, "q", fname) + _scalar_tuple(r, 2, "r", fname)
    )
    if _FLOAT_ON.get() and _all_float(vals) and _python_env_ok():
        s, _ = _o2d_float(*vals)
        if s is not None:
            if stats is not None:
                stats.float += 1
            return Sign(s)
        if _ADAPT_ON.get():
            s = _o2d_adaptive_scalar(vals)
            if s is not None:
                if stats is not None:
                    stats.adaptive += 1
                return _SIGNS[s + 1]
    return _scalar_later(vals, stats, _o2d_ball, _o2d_exact)


def orient2d_float_stage(p, q, r):
    """The orient2d float stage alone. **Certified**: a Sign or UNDETERMINED, never wrong.

    Requires every coordinate to be exactly a binary64 number (a float, or an int a
    float represents), else raises InvalidNumberError. Raises
    :class:`~exactgeo.errors.FilterRangeError` when the input is outside the stage's
    range: an intermediate overflowed (the magnitude ``S = |L| + |R|`` is not finite) or
    ``S <= FLOAT_STAGE_TINY`` (products too small to separate from underflow), unless
    the exact-zero shortcut applies (a zero coordinate difference in each product).
    Returns UNDETERMINED when in range but the bound cannot prove the sign.
    """
    fname = "orient2d_float_stage"
    vals = (
        _scalar_tuple(p, 2, "p", fname) + _scalar_tuple(q, 2, "q", fname) + _scalar_tuple(r, 2, "r", fname)
    )
    _require_floats(vals, fname, ("p[0]", "p[1]", "q[0]", "q[1]", "r[0]", "r[1]"))
    s, in_range = _o2d_float(*vals)
    if s is not None:
        return Sign(s)
    if not in_range:
        raise FilterRangeError(
            f"{fname}: outside the float stage's range (overflow, or products too small: "
            f"|L| + |R| must be finite and > 2^-1000); the ball and exact stages decide"
        )
    return UNDETERMINED


def _require_floats(vals, fname, names):
    if not _python_env_ok():
        raise FilterRangeError(f"{fname}: the process is not in round-to-nearest with subnormals")
    for v, nm in zip(vals, names):
        if type(v) is not float:
            raise InvalidNumberError(
                f"{fname}: the float stage needs binary64 inputs; {nm} = {v} is not exactly a float"
            )


def _o2d_float_batch_points(P, Qp, R, n: int, out: np.ndarray):
    """Vectorised orient2d float stage over n rows of point arrays (each (n, 2) or (1, 2)).

    Writes the certain signs into ``out`` (int8) and returns the sorted indices of the
    rows it could not decide, and the rows with ``fl(|L| + |R|) == 0`` (the only ones
    the exact-zero shortcut can answer). Per chunk, first a semi-static test: with
    ``T_c = fl(fl(E * fl(m + m)) + TINY)``, ``m = |max| + |min|`` over the chunk's L and
    R values (so ``m >=`` every ``|L|``, ``|R|``), every row with ``|D| > T_c`` also passes its own test
    ``|D| > fl(fl(E * fl(|L| + |R|)) + TINY)`` (rounding is monotone and
    ``|L| + |R| <= m + m``), which is the proven one (proofs/float_bounds.py); the rows
    passing it are counted, and when some row of the chunk fails it (or a value is not
    finite, which fails every comparison), the per-row test decides the chunk. Same
    operations, in the same order, as the proof.
    """
    E, TINY = ORIENT2D_ERRBOUND_A, FLOAT_STAGE_TINY
    ch = min(_CHUNK, max(n, 1))
    u = np.empty((ch, 2))
    v = np.empty((ch, 2))
    LR = np.empty((2, ch))
    Db, Wb = np.empty(ch), np.empty(ch)
    pos = np.empty(ch, dtype=bool)
    neg = np.empty(ch, dtype=bool)
    bP, bQ, bR = P.shape[0] == 1, Qp.shape[0] == 1, R.shape[0] == 1
    undecided = []
    zeros = []
    u0, u1, v0, v1 = u[:, 0], u[:, 1], v[:, 0], v[:, 1]
    Lb, Rb = LR[0], LR[1]
    pos8, neg8 = pos.view(np.int8), neg.view(np.int8)
    mul, sub, gt, lt, cnz = np.multiply, np.subtract, np.greater, np.less, np.count_nonzero
    with np.errstate(all="ignore"):
        for s in range(0, n, ch):
            e = min(n, s + ch)
            m = e - s
            if m != ch:
                u, v, LR, Db, Wb, pos, neg = u[:m], v[:m], LR[:, :m], Db[:m], Wb[:m], pos[:m], neg[:m]
                u0, u1, v0, v1 = u[:, 0], u[:, 1], v[:, 0], v[:, 1]
                Lb, Rb = LR[0], LR[1]
                pos8, neg8 = pos.view(np.int8), neg.view(np.int8)
            Ps = P if bP else P[s:e]
            sub(Qp if bQ else Qp[s:e], Ps, out=u)  # (a, c) = (qx - px, qy - py)
            sub(R if bR else R[s:e], Ps, out=v)  # (d, b) = (rx - px, ry - py)
            mul(u0, v1, out=Lb)  # L = a b
            mul(u1, v0, out=Rb)  # R = c d
            sub(Lb, Rb, out=Db)  # D = L - R
            mx = abs(float(LR.max())) + abs(float(LR.min()))  # >= every |L|, |R| (nan stays nan)
            Tc = E * (mx + mx)
            Tc = Tc + TINY
            gt(Db, Tc, out=pos)
            lt(Db, -Tc, out=neg)
            o = out[s:e]
            sub(pos8, neg8, out=o)
            if cnz(o) == m:  # every row is +1 or -1: all passed (Tc > 0, nan fails both)
                continue
            # per-row test on this chunk
            np.greater(Db, 0.0, out=pos)
            np.less(Db, 0.0, out=neg)
            np.subtract(pos.view(np.int8), neg.view(np.int8), out=out[s:e])
            np.abs(Db, out=Wb)
            np.abs(Lb, out=Lb)
            np.abs(Rb, out=Rb)
            np.add(Lb, Rb, out=Lb)  # S = |L| + |R|
            np.equal(Lb, 0.0, out=neg)  # S == 0: candidates of the exact-zero shortcut
            if neg.any():
                zeros.append(np.flatnonzero(neg) + s)
            np.multiply(Lb, E, out=Lb)  # T = fl(E S)
            np.add(Lb, TINY, out=Lb)  # T' = fl(T + TINY)
            np.greater(Wb, Lb, out=pos)  # |D| > T'  (False for inf / nan)
            if not pos.all():
                undecided.append(np.flatnonzero(~pos) + s)
    if not undecided:
        return _NO_ROWS, _NO_ROWS
    return np.concatenate(undecided), (np.concatenate(zeros) if zeros else _NO_ROWS)


def _o2d_zero_shortcut(g) -> np.ndarray:
    """Exact-zero shortcut of the float stage on gathered columns: rows where a factor of
    each product is exactly 0 (fl(x - y) == 0 iff x == y), so the value is exactly 0."""
    with np.errstate(all="ignore"):
        a = g[2] - g[0]
        b = g[5] - g[1]
        c = g[3] - g[1]
        d = g[4] - g[0]
        return (((a == 0.0) | (b == 0.0)) & ((c == 0.0) | (d == 0.0))) & (np.abs(a * b) + np.abs(c * d) == 0.0)


def _gather_o2d(P, Qp, R, idx):
    """The six coordinate columns (px, py, qx, qy, rx, ry) of rows ``idx``, as arrays."""
    cols = []
    for A in (P, Qp, R):
        if A.shape[0] == 1:
            cols += [np.full(len(idx), A[0, 0]), np.full(len(idx), A[0, 1])]
        else:
            sub = A.take(idx, axis=0)  # much faster than A[idx] for (n, 2) arrays
            cols += [sub[:, 0], sub[:, 1]]
    return cols


def _o2d_batch(P, Qp, R, n, out):
    """Float filter then adaptive stage on float point arrays (each (n, 2) or (1, 2)).

    Returns ``(undecided, adaptive)``: the rows left for the ball and exact stages (out
    of the adaptive stage's range) and the rows the adaptive stage answered. The float
    filter's exact-zero shortcut counts as float stage.
    """
    und, zc = _o2d_float_batch_points(P, Qp, R, n, out)
    if len(und) == 0:
        return und, _NO_ROWS
    if len(zc):
        zc = np.intersect1d(zc, und, assume_unique=True)
        zc = zc[_o2d_zero_shortcut(_gather_o2d(P, Qp, R, zc))]
        if len(zc):
            out[zc] = 0
            und = np.setdiff1d(und, zc, assume_unique=True)
    if len(und) == 0:
        return und, _NO_ROWS
    cols = _gather_o2d(P, Qp, R, und)
    if len(und) == 0 or not _ADAPT_ON.get():
        return und, _NO_ROWS
    sg = np.empty(len(und), dtype=np.int8)
    done = _o2d_adaptive(cols, sg)
    ad = und[done]
    out[ad] = sg[done]
    return und[~done], ad


_NO_ROWS = np.empty(0, dtype=np.intp)


def _run_batch(fname, args, stats, float_batch, ball_fn, exact_fn):
    n = _common_n(fname, *args)
    out = np.zeros(n, dtype=np.int8)
    if n == 0:
        return out
    nonfloat = _nonfloat_rows(n, *args)
    if (
        _FLOAT_ON.get()
        and (nonfloat is None or not nonfloat.all())
        and _numpy_env_ok()
        and _python_env_ok()
    ):
        und, ad = float_batch(args, n, out)
        if nonfloat is not None:
            # rows with a non-binary64 entry ran on placeholders: their answers do not count
            und = np.union1d(und[~nonfloat[und]], np.flatnonzero(nonfloat))
            ad = ad[~nonfloat[ad]]
        if stats is not None:
            stats.adaptive += len(ad)
            stats.float += n - len(und) - len(ad)
    else:
        und = np.arange(n)
    _later_stages(fname, und, out, stats, ball_fn, exact_fn, *args)
    return out


def _o2d_batch_args(args, n, out):
    P, Qa, R = args
    return _o2d_batch(P.f, Qa.f, R.f, n, out)


def _orient2d_float_points(P, Qp, R) -> np.ndarray:
    """Exact orient2d signs (int8) for finite float64 point arrays (each (n, 2) or (1, 2)).

    Internal (used by :mod:`exactgeo.hulls`): no parsing; the same stages as
    :func:`orient2d_many`.
    """
    n = max(P.shape[0], Qp.shape[0], R.shape[0])
    out = np.zeros(n, dtype=np.int8)
    if _FLOAT_ON.get() and _numpy_env_ok() and _python_env_ok():
        und, _ = _o2d_batch(P, Qp, R, n, out)
    else:
        und = np.arange(n)
    if len(und):
        cols = _gather_o2d(P, Qp, R, und)
        rows = np.column_stack(cols).tolist()
        for pos, vals in zip(und.tolist(), rows):
            out[pos] = _scalar_later(tuple(vals), None, _o2d_ball, _o2d_exact)
    return out


def orient2d_many(p, q, r, *, stats: StageCounts | None = None) -> np.ndarray:
    """Exact :func:`orient2d` of many point triples, vectorised.

    ``p``, ``q``, ``r``: arrays of shape (n, 2) -- float64 (or another real dtype) or
    object arrays / nested lists of numbers :func:`~exactgeo.numbers.Q` accepts; any of
    them may be a single point of shape (2,) (or (1, 2)), broadcast against the others.
    Returns an ``int8`` array of shape (n,) with +1 (counter-clockwise), -1, 0.
    Guarantee: **exact**, entry by entry, as :func:`orient2d`.

    Stages, all vectorised over whole arrays (no Python loop per row): the float filter
    (in cache-sized chunks); for the rows it refuses, the adaptive stage (error-free
    transformations: stage C with a proven bound, then an exact expansion), which
    answers every row whose coordinates are 0 or in :data:`ORIENT2D_ADAPTIVE_RANGE`.
    Only the remaining rows (coordinates beyond that range, or numbers that are not
    exactly binary64 values) go to the ball and exact stages, one Python call each.
    ``stats`` is incremented by the number of answers of each stage (they add up to n).

    Raises InvalidShapeError (wrong or non-broadcastable shapes, ragged lists) and
    InvalidNumberError (NaN, infinities, bools, strings that are not numbers), naming
    the argument and the row.

    Examples
    --------
    >>> import numpy as np
    >>> orient2d_many(np.zeros((3, 2)), (1.0, 0.0), [[0, 1], [2, 0], [0, -1]]).tolist()
    [1, 0, -1]
    """
    fname = "orient2d_many"
    _check_stats(stats, fname)
    args = (
        _parse_array(p, (2,), "p", fname),
        _parse_array(q, (2,), "q", fname),
        _parse_array(r, (2,), "r", fname),
    )
    return _run_batch(fname, args, stats, _o2d_batch_args, _o2d_ball, _o2d_exact)


# ============================================================================= side_of_line

def _sol_float(a, b, c, x, y):
    """side_of_line float stage on Python floats: (sign or None, in_range)."""
    P1 = a * x
    P2 = b * y
    s = P1 + P2
    D = s + c
    S = abs(P1) + abs(P2)
    S = S + abs(c)
    T = SIDE_OF_LINE_ERRBOUND_A * S
    T = T + FLOAT_STAGE_TINY
    if D > T:
        return 1, True
    if -D > T:
        return -1, True
    if (a == 0.0 or x == 0.0) and (b == 0.0 or y == 0.0) and c == 0.0 and S == 0.0:
        return 0, True
    return None, (S - S == 0.0 and S > FLOAT_STAGE_TINY)


def _sol_value(a, b, c, x, y):
    """The side_of_line expression, written once for the ball and the exact stage."""
    return a * x + b * y + c


def _sol_ball(*v):
    return _arb_sign(_sol_value(*v))


def _sol_exact(*v):
    return _exact_sign(_sol_value(*v))


def _line_tuple(line, fname, name="line"):
    if not isinstance(line, (np.ndarray, Sequence)) or isinstance(line, (str, bytes)):
        if all(hasattr(line, at) for at in ("a", "b", "c")):
            line = (line.a, line.b, line.c)
    return _scalar_tuple(line, 3, name, fname)


def side_of_line(line, point, *, stats: StageCounts | None = None) -> Sign:
    """Exact side of a point with respect to a line: ``sign(a x + b y + c)``.

    ``line`` is ``(a, b, c)`` meaning ``a x + b y + c = 0`` (a triple, or any object with
    attributes ``a``, ``b``, ``c``); ``point`` is ``(x, y)``. POSITIVE on the positive
    side (the normal ``(a, b)`` points to it), ZERO on the line (``docs/conventions.md``);
    for the line through p then q, ``side_of_line(line(p, q), r) == orient2d(p, q, r)``.
    Guarantee: **exact**.

    >>> side_of_line((0, 1, -1), (5, 2))   # y - 1 at y = 2
    <Sign.POSITIVE: 1>
    """
    fname = "side_of_line"
    _check_stats(stats, fname)
    vals = _line_tuple(line, fname) + _scalar_tuple(point, 2, "point", fname)
    if _FLOAT_ON.get() and _all_float(vals) and _python_env_ok():
        s, _ = _sol_float(*vals)
        if s is not None:
            if stats is not None:
                stats.float += 1
            return Sign(s)
    return _scalar_later(vals, stats, _sol_ball, _sol_exact)


def side_of_line_float_stage(line, point):
    """The side_of_line float stage alone. **Certified**: a Sign or UNDETERMINED.

    Binary64 inputs only (else InvalidNumberError). Raises FilterRangeError when
    ``S = |ax| + |by| + |c|`` is not finite (overflow) or is at most FLOAT_STAGE_TINY,
    unless the value is exactly 0 by a zero factor in each product and ``c == 0``.
    """
    fname = "side_of_line_float_stage"
    vals = _line_tuple(line, fname) + _scalar_tuple(point, 2, "point", fname)
    _require_floats(vals, fname, ("line.a", "line.b", "line.c", "point[0]", "point[1]"))
    s, in_range = _sol_float(*vals)
    if s is not None:
        return Sign(s)
    if not in_range:
        raise FilterRangeError(
            f"{fname}: outside the float stage's range (overflow, or |ax| + |by| + |c| <= 2^-1000)"
        )
    return UNDETERMINED


def _sol_float_batch(args, n, out):
    return _sol_float_rows(args, n, out), _NO_ROWS


def _sol_float_rows(args, n, out):
    Lz, Pt = args
    cols = (Lz.col(0), Lz.col(1), Lz.col(2), Pt.col(0), Pt.col(1))
    arrs = [isinstance(x, np.ndarray) for x in cols]
    E, TINY = SIDE_OF_LINE_ERRBOUND_A, FLOAT_STAGE_TINY
    undecided = []
    with np.errstate(all="ignore"):
        for s in range(0, n, _CHUNK):
            e = min(n, s + _CHUNK)
            a, b, c, x, y = (v[s:e] if isa else v for v, isa in zip(cols, arrs))
            P1 = a * x
            P2 = b * y
            D = (P1 + P2) + c
            S = (np.abs(P1) + np.abs(P2)) + np.abs(c)
            T = E * S
            T = T + TINY
            ok = np.broadcast_to(np.abs(D) > T, (e - s,))
            out[s:e] = np.broadcast_to(np.sign(D), (e - s,)).astype(np.int8)
            zero = ((a == 0.0) | (x == 0.0)) & ((b == 0.0) | (y == 0.0)) & (c == 0.0) & (S == 0.0)
            zero = np.broadcast_to(zero, (e - s,))
            out[s:e][zero] = 0
            ok = ok | zero
            if not ok.all():
                undecided.append(np.flatnonzero(~ok) + s)
    return np.concatenate(undecided) if undecided else np.empty(0, dtype=np.intp)


def _parse_lines(lines, fname):
    if not isinstance(lines, (np.ndarray, Sequence)) or isinstance(lines, (str, bytes)):
        if all(hasattr(lines, at) for at in ("a", "b", "c")):
            lines = (lines.a, lines.b, lines.c)
    elif (
        not isinstance(lines, np.ndarray)
        and len(lines) > 0
        and all(hasattr(lines[0], at) for at in ("a", "b", "c"))
        and not isinstance(lines[0], (np.ndarray, Sequence))
    ):
        lines = [(ln.a, ln.b, ln.c) if hasattr(ln, "a") else ln for ln in lines]
    return _parse_array(lines, (3,), "lines", fname)


def side_of_line_many(lines, points, *, stats: StageCounts | None = None) -> np.ndarray:
    """Exact :func:`side_of_line` for arrays: ``lines`` (n, 3), ``points`` (n, 2).

    Either may be a single row ((3,) / (2,)) broadcast against the other; ``lines`` may
    also be a sequence of objects with attributes a, b, c. Returns ``int8`` signs of
    ``a x + b y + c`` (+1 on the positive side). Guarantee: **exact**; the float stage is
    vectorised, undecided rows go to the ball and exact stages (``stats`` counts them).
    """
    fname = "side_of_line_many"
    _check_stats(stats, fname)
    args = (_parse_lines(lines, fname), _parse_array(points, (2,), "points", fname))
    return _run_batch(fname, args, stats, _sol_float_batch, _sol_ball, _sol_exact)


# ============================================================================= det3

def _det3_in_range(m) -> bool:
    lo, hi = DET3_ENTRY_RANGE
    for v in m:
        av = abs(v)
        if not (av == 0.0 or (lo <= av <= hi)):
            return False
    return True


def _det3_float(m00, m01, m02, m10, m11, m12, m20, m21, m22):
    """det3 float stage on Python floats in DET3_ENTRY_RANGE: sign or None."""
    p1 = m11 * m22
    p2 = m12 * m21
    d1 = p1 - p2
    t1 = m00 * d1
    p3 = m10 * m22
    p4 = m12 * m20
    d2 = p3 - p4
    t2 = m01 * d2
    p5 = m10 * m21
    p6 = m11 * m20
    d3 = p5 - p6
    t3 = m02 * d3
    s = t1 - t2
    D = s + t3
    w1 = abs(m00) * (abs(p1) + abs(p2))
    w2 = abs(m01) * (abs(p3) + abs(p4))
    w3 = abs(m02) * (abs(p5) + abs(p6))
    S = w1 + w2
    S = S + w3
    T = DET3_ERRBOUND_A * S
    if D > T:
        return 1
    if -D > T:
        return -1
    if S == 0.0:  # no underflow in range: every term m0i * Mi is exactly 0
        return 0
    return None


def _det3_ball(*m):
    m00, m01, m02, m10, m11, m12, m20, m21, m22 = m
    v = m00 * (m11 * m22 - m12 * m21) - m01 * (m10 * m22 - m12 * m20) + m02 * (m10 * m21 - m11 * m20)
    return _arb_sign(v)


def _det3_exact(*m):
    return _exact_sign(fmpq_mat(3, 3, list(m)).det())


def _matrix_tuple(mtx, fname):
    if isinstance(mtx, np.ndarray):
        if mtx.shape != (3, 3):
            raise InvalidShapeError(f"{fname}: argument 'm' must have shape (3, 3), got shape {mtx.shape}")
        rows = list(mtx)
    elif isinstance(mtx, Sequence) and not isinstance(mtx, (str, bytes)):
        rows = list(mtx)
    else:
        raise InvalidShapeError(f"{fname}: argument 'm' must be a 3x3 matrix, got {type(mtx).__name__}")
    if len(rows) != 3:
        raise InvalidShapeError(f"{fname}: argument 'm' must have 3 rows, got {len(rows)}")
    vals = ()
    for i, row in enumerate(rows):
        vals += _scalar_tuple(row, 3, f"m[{i}]", fname)
    return vals


def det3_sign(m, *, stats: StageCounts | None = None) -> Sign:
    """Exact sign of the determinant of a 3x3 matrix.

    ``m``: 3 rows of 3 numbers (nested sequences or a (3, 3) array) accepted by
    :func:`~exactgeo.numbers.Q`. Guarantee: **exact**. With rows ``(x, y, 1)`` of three
    points it equals :func:`orient2d` (``docs/conventions.md``, homogeneous points).

    >>> det3_sign([[0, 0, 1], [1, 0, 1], [0, 1, 1]])
    <Sign.POSITIVE: 1>
    """
    fname = "det3_sign"
    _check_stats(stats, fname)
    vals = _matrix_tuple(m, fname)
    if _FLOAT_ON.get() and _all_float(vals) and _python_env_ok() and _det3_in_range(vals):
        s = _det3_float(*vals)
        if s is not None:
            if stats is not None:
                stats.float += 1
            return Sign(s)
    return _scalar_later(vals, stats, _det3_ball, _det3_exact)


def det3_float_stage(m):
    """The det3 float stage alone. **Certified**: a Sign or UNDETERMINED, never wrong.

    Binary64 entries only (else InvalidNumberError); raises FilterRangeError unless every
    entry is 0 or has magnitude in :data:`DET3_ENTRY_RANGE`.
    """
    fname = "det3_float_stage"
    vals = _matrix_tuple(m, fname)
    _require_floats(vals, fname, [f"m[{i}][{j}]" for i in range(3) for j in range(3)])
    if not _det3_in_range(vals):
        raise FilterRangeError(
            f"{fname}: every entry must be 0 or have magnitude in [2^-300, 2^300] for the float stage"
        )
    s = _det3_float(*vals)
    return UNDETERMINED if s is None else Sign(s)


def _det3_float_batch(args, n, out):
    return _det3_float_rows(args, n, out), _NO_ROWS


def _det3_float_rows(args, n, out):
    (A,) = args
    F = A.f
    lo, hi = DET3_ENTRY_RANGE
    with np.errstate(all="ignore"):
        absF = np.abs(F)
        in_range = (((absF >= lo) | (absF == 0.0)) & (absF <= hi)).all(axis=1)
        m00, m01, m02, m10, m11, m12, m20, m21, m22 = (F[:, j] for j in range(9))
        p1 = m11 * m22
        p2 = m12 * m21
        t1 = m00 * (p1 - p2)
        p3 = m10 * m22
        p4 = m12 * m20
        t2 = m01 * (p3 - p4)
        p5 = m10 * m21
        p6 = m11 * m20
        t3 = m02 * (p5 - p6)
        D = (t1 - t2) + t3
        w1 = np.abs(m00) * (np.abs(p1) + np.abs(p2))
        w2 = np.abs(m01) * (np.abs(p3) + np.abs(p4))
        w3 = np.abs(m02) * (np.abs(p5) + np.abs(p6))
        S = (w1 + w2) + w3
        T = DET3_ERRBOUND_A * S
        ok = (np.abs(D) > T) & in_range
        out[:] = np.sign(D).astype(np.int8)
        zero = in_range & (S == 0.0)
        out[zero] = 0
        ok |= zero
    return np.flatnonzero(~ok)


def det3_sign_many(a, *, stats: StageCounts | None = None) -> np.ndarray:
    """Exact :func:`det3_sign` of an array of shape (n, 3, 3) (or one (3, 3) matrix).

    Float64 arrays or object arrays / nested lists of exact numbers. Returns ``int8``
    signs. Guarantee: **exact**; the float stage (range check and bound) is vectorised,
    undecided matrices go to the ball and exact stages (``stats`` counts them).
    """
    fname = "det3_sign_many"
    _check_stats(stats, fname)
    if isinstance(a, np.ndarray) and a.shape == (3, 3):
        a = a.reshape(1, 3, 3)
    args = (_parse_array(a, (3, 3), "a", fname),)
    return _run_batch(fname, args, stats, _det3_float_batch, _det3_ball, _det3_exact)
