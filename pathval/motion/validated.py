"""The validated integration step of a differential inclusion ``δ̇ ∈ F(t, δ)`` over boxes.

The mathematical foundation of the reachable tube (issue 23, ``/work/shared/notes/tube.md``),
independent of the contact mechanics: the caller supplies ``F``, an enclosure of the
velocity over a box of states and an interval of times; nothing else (no derivative, no
continuity: the dynamics may switch between contact modes) is assumed. Everything is exact
rational interval arithmetic (:class:`exactgeo.Interval`); a box is a tuple of intervals,
one per coordinate (``(x, y, θ)`` for the tube, any dimension here).

**The enclosure property of F** (the one hypothesis, the caller's proof): for every time
``t ∈ T`` and every state ``δ`` in the *interior* of the box ``E``, every velocity a solution
may have at ``(t, δ)`` lies in the box ``F(E, T)``. For Filippov solutions of a switched field
``f`` (contact modes), ``δ̇ ∈ K[f](δ) = ∩_{ε>0} ∩_{|N|=0} cl conv f(B(δ, ε) ∖ N)``, and for δ in
int E the small balls lie in E, so ``K[f](δ) ⊆ cl conv f(E)``: the property holds as soon as
the box ``F(E, T)`` contains the velocity of every mode possible in E (a box is closed and
convex, so it holds the sliding velocities, convex combinations of the modes'; a *union* of
per-mode boxes would have to be replaced by its hull).

**Theorem** (a priori enclosure; proved in ``proofs/validated_step.py``): if
``D0 + [0, h]·F(E, T) ⊆ int E`` (strict) with ``T = [t0, t0 + h]``, every absolutely
continuous ``δ`` with ``δ(t0) ∈ D0`` and ``δ̇`` admissible a.e. has
``δ(t) ∈ δ(t0) + (t − t0)·F(E, T) ⊆ E`` on T. Proof: up to the first exit τ from int E the
velocity lies in the closed convex box F(E, T), so ``δ(τ) − δ(t0) = ∫ δ̇ ∈ (τ − t0)·F(E, T)``
and ``δ(τ) ∈ int E``; by continuity τ cannot be < t0 + h. Strictness is needed without
regularity of F: ``f = 0`` on ``x ≥ 0``, ``−1`` on ``x < 0`` has the Carathéodory solution
``−t`` out of ``E = D0 = {0}``, although ``D0 + [0, h]·F(E) ⊆ E``.

May use: :mod:`exactgeo`, :mod:`pathval.errors`.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from exactgeo.errors import InvalidShapeError, SingularEnclosureError
from exactgeo.intervals import Interval, as_interval
from exactgeo.numbers import Q, fmpq
from exactgeo.signs import Truth

from ..errors import CertificationError

__all__ = [
    "as_box", "box_add", "box_scale", "box_within", "box_in_interior",
    "widen", "autonomous", "APriori", "NotClosed", "a_priori_enclosure", "step_end",
    "mean_value_end",
    "Piece", "Step", "step", "EMPTY", "Empty", "LinearConstraint", "contract",
    "dot", "certainly_moving", "DEFAULT_INFLATE", "DEFAULT_MAX_ITER", "DEFAULT_MAX_DEPTH",
    "DEFAULT_BITS"]

#: Relative and absolute widening of a candidate a priori box per side: ``rel·width + abs``.
DEFAULT_INFLATE = (fmpq(1, 16), fmpq(1, 2**40))
#: Candidate boxes tried before an a priori enclosure reports "not closed".
DEFAULT_MAX_ITER = 8
#: Halvings of a step before :func:`step` gives up on a piece.
DEFAULT_MAX_DEPTH = 12
#: Significant bits of the (outward-rounded) candidate boxes; they are verified exactly.
DEFAULT_BITS = 64


# ------------------------------------------------------------------------------ boxes
def as_box(x) -> tuple:
    """A box (tuple of :class:`Interval`) from intervals, numbers or ``(lo, hi)`` pairs, or
    from a 1-D :class:`~exactgeo.ExactIntervalArray` / :class:`~exactgeo.CertifiedFloats`
    array (float bounds are exact numbers: the same set). None if an entry is unbounded."""
    if hasattr(x, "lo") and hasattr(x, "hi") and isinstance(x.lo, np.ndarray):
        if x.lo.ndim != 1:
            raise InvalidShapeError(f"expected a 1-D interval array, got shape {x.lo.shape}")
        bounds = list(x.lo) + list(x.hi)
        if not bool(np.all(getattr(x, "ok", True))) or any(
                isinstance(v, float) and not np.isfinite(v) for v in bounds):
            return None
        q = [Q(float(v)) if isinstance(v, float) else Q(v) for v in bounds]
        return tuple(Interval(a, b) for a, b in zip(q[: len(x.lo)], q[len(x.lo):]))
    return tuple(Interval(v[0], v[1]) if isinstance(v, tuple) and len(v) == 2
                 else v if isinstance(v, Interval) else Interval(v) for v in x)


def _same_dim(a, b) -> None:
    if len(a) != len(b):
        raise InvalidShapeError(f"boxes of dimensions {len(a)} and {len(b)}")


def box_add(a, b) -> tuple:
    """The Minkowski sum ``a + b`` (exact)."""
    _same_dim(a, b)
    return tuple(x + y for x, y in zip(a, b))


def box_scale(s, b) -> tuple:
    """``s·b`` for an interval or number ``s``: encloses ``{σ v : σ ∈ s, v ∈ b}`` (exact)."""
    s = as_interval(s)
    return tuple(s * x for x in b)


def box_within(a, b) -> bool:
    """Exact: ``a ⊆ b``."""
    _same_dim(a, b)
    return all(y.lo <= x.lo and x.hi <= y.hi for x, y in zip(a, b))


def box_in_interior(a, b) -> bool:
    """Exact: ``a ⊆ int b`` (every coordinate strictly inside)."""
    _same_dim(a, b)
    return all(y.lo < x.lo and x.hi < y.hi for x, y in zip(a, b))


def widen(b, rel, abs_, bits=None) -> tuple:
    """Each coordinate widened by ``rel·width + abs_`` on both sides, then (``bits``) rounded
    outward to short dyadic bounds. Contains ``b``; strictly when ``abs_ > 0``."""
    e = [Q(rel) * x.width + Q(abs_) for x in b]
    out = (Interval(x.lo - ex, x.hi + ex) for x, ex in zip(b, e))
    return tuple(iv.rounded(bits) if bits else iv for iv in out)


def autonomous(f):
    """``F(E, T) = f(E)``: a time-independent enclosure in the signature the step calls."""
    return lambda box, times: f(box)


# ------------------------------------------------------------------- the a priori step
@dataclass(frozen=True)
class APriori:
    """A closed a priori enclosure over ``times = [t0, t0 + h]``: ``box`` is E with ``D0 + [0, h]·velocity ⊆ int E`` (verified exactly), ``velocity`` is
    ``F(E, times)``, ``tube`` is ``D0 + [0, h]·velocity ⊆ E``: every solution from ``D0``
    stays in ``tube`` on the whole interval (module docstring, the theorem)."""

    times: Interval
    box: tuple
    velocity: tuple
    tube: tuple
    iterations: int
    closed = True


@dataclass(frozen=True)
class NotClosed:
    """No a priori box was verified for step ``h``: no claim at all is made (the caller
    halves the step). ``reason`` says why; ``candidate`` is the last box tried."""

    times: Interval
    reason: str
    candidate: tuple
    iterations: int
    closed = False


def _velocity(F, box, times, n):
    try:
        v = F(box, times)
    except SingularEnclosureError as e:  # the box is too wide to decide: not a claim
        return None, f"velocity enclosure singular over the candidate box ({e})"
    v = as_box(v)
    if v is None:
        return None, "velocity enclosure unbounded over the candidate box"
    if len(v) != n:
        raise InvalidShapeError(f"F returned a box of dimension {len(v)}, expected {n}")
    return v, None


def a_priori_enclosure(D0, h, F, *, t0=0, inflate=DEFAULT_INFLATE,
                       max_iter=DEFAULT_MAX_ITER, bits=DEFAULT_BITS):
    """An a priori enclosure of ``δ̇ ∈ F`` from ``D0`` over ``[t0, t0 + h]``, or NotClosed.

    ``F(E, T)`` returns a box enclosing the admissible velocities at every state of the
    interior of ``E`` and every time of ``T`` (the enclosure property, module docstring);
    use :func:`autonomous` for ``F(E)``. Candidates (Nedialkov–Jackson–Corliss):
    ``E₁ = widen(D0 + [0, h]·F(D0))``, ``E_{k+1} = widen(E_k ∪ (D0 + [0, h]·F(E_k)))``, by
    ``inflate = (rel, abs)`` and rounded outward to ``bits`` (None: exact); the first ``E_k``
    with ``D0 + [0, h]·F(E_k) ⊆ int E_k`` (exact comparison) is returned as :class:`APriori`.

    Guarantee: for an :class:`APriori` ``A``, every solution with ``δ(t0) ∈ D0`` has
    ``δ(t) ∈ δ(t0) + (t − t0)·A.velocity ⊆ A.tube ⊆ A.box`` on ``[t0, t0 + h]``. A
    :class:`NotClosed` claims nothing (never a guess); so does ``F`` raising
    :class:`~exactgeo.errors.SingularEnclosureError`.
    """
    D0 = as_box(D0)
    h, t0, (rel, abs_) = Q(h), Q(t0), inflate
    if h <= 0:
        raise ValueError(f"the step must be positive, got {h}")
    if Q(abs_) <= 0 or Q(rel) < 0:
        raise ValueError("inflate = (rel >= 0, abs > 0): a strict enclosure needs abs > 0")
    times, span, n = Interval(t0, t0 + h), Interval(0, h), len(D0)
    v, why = _velocity(F, D0, times, n)
    if v is None:
        return NotClosed(times, why, D0, 0)
    E = widen(box_add(D0, box_scale(span, v)), rel, abs_, bits)
    for k in range(1, max_iter + 1):
        v, why = _velocity(F, E, times, n)
        if v is None:
            return NotClosed(times, why, E, k)
        tube = box_add(D0, box_scale(span, v))
        if box_in_interior(tube, E):
            return APriori(times, E, v, tube, k)
        E = widen(tuple(x.hull(y) for x, y in zip(tube, E)), rel, abs_, bits)
    return NotClosed(times, f"D0 + [0, h]·F(E) not inside E after {max_iter} candidates",
                     E, max_iter)


def step_end(D0, h, FE) -> tuple:
    """``D1 = D0 + h·FE``. Guarantee: if ``δ̇(s) ∈ FE`` for almost every ``s`` of the step (as
    for ``FE = A.velocity`` of a closed :class:`APriori`), then ``δ(t0 + h) ∈ D1``; more
    generally ``δ(t0 + s) ∈ D0 + s·FE`` for ``0 <= s <= h`` (the mean-value inclusion)."""
    return box_add(as_box(D0), box_scale(Q(h), as_box(FE)))


def mean_value_end(D0, h, F, J, A, **kw):
    """A tighter end enclosure for one smooth mode, or None (then use :func:`step_end`).

    Hypotheses (and F's enclosure property): on the piece the motion is an ODE
    ``δ̇ = f(t, δ)``, ``f`` continuous and C¹ in ``δ`` on a neighbourhood of ``A.box`` (one
    contact mode, no switch inside E), and ``J(E, T)`` is an interval matrix (rows) holding
    ``∂f/∂δ`` over ``T × E``; ``A`` is the closed :class:`APriori` of ``D0`` on this piece.
    Form: ``φ(c) + Y·(D0 − c)``, ``c`` the centre of D0, ``φ(c)`` a step's end from ``c``,
    ``Y ∋ ∂φ/∂δ0`` by the step on ``Ẏ = J Y``, ``Y(0) = I`` (J over A.box: every trajectory
    from D0 stays there). Guarantee: ``φ(x) − φ(c) = ∫₀¹ Dφ(c + s(x − c)) ds·(x − c)``, the
    mean of Dφ lies in the convex box Y, so the result (∩ ``step_end``) holds δ(t0 + h)."""
    D0, h, t0 = as_box(D0), Q(h), A.times.lo
    n, c = len(D0), tuple(Interval(x.mid) for x in D0)
    Ac = a_priori_enclosure(c, h, F, t0=t0, **kw)
    Jm = [as_box(row) for row in J(A.box, A.times)]
    eye = tuple(Interval(int(i == j)) for i in range(n) for j in range(n))
    fy = lambda Y, T: tuple(sum((Jm[i][m] * Y[m * n + k] for m in range(n)), Interval(0))  # noqa
                            for i in range(n) for k in range(n))  # J·Y, Y flat by rows
    AY = a_priori_enclosure(eye, h, fy, t0=t0, **kw)
    if not (Ac.closed and AY.closed):
        return None
    Y = step_end(eye, h, AY.velocity)
    d = tuple(x - m for x, m in zip(D0, c))
    mv = tuple(e + sum((Y[i * n + k] * d[k] for k in range(n)), Interval(0))
               for i, e in enumerate(step_end(c, h, Ac.velocity)))
    out = contract(step_end(D0, h, A.velocity), mv)
    if out is EMPTY:  # both hold δ(t0 + h): disjoint only if a hypothesis or the code is wrong
        raise CertificationError("mean-value and first-order end enclosures are disjoint")
    return out


@dataclass(frozen=True)
class Piece:
    """One validated sub-step: on ``times`` every solution stays in ``tube`` (⊆ ``box``, the
    a priori E) and ends in ``end`` at ``times.hi``; ``start`` encloses it at ``times.lo``."""

    times: Interval
    start: tuple
    box: tuple
    tube: tuple
    velocity: tuple
    end: tuple


@dataclass(frozen=True)
class Step:
    """The pieces of a step, in time order, tiling ``[t0, t0 + h]`` when ``complete``;
    otherwise they tile ``[t0, failure.times.lo]`` and ``failure`` is the piece (of the
    smallest step allowed) whose a priori enclosure did not close."""

    pieces: list
    failure: NotClosed | None

    @property
    def complete(self) -> bool:
        return self.failure is None

    @property
    def end(self):  # the enclosure at the end of the last piece (None without pieces)
        return self.pieces[-1].end if self.pieces else None


def step(D0, h, F, *, t0=0, inflate=DEFAULT_INFLATE, max_iter=DEFAULT_MAX_ITER,
         max_depth=DEFAULT_MAX_DEPTH, bits=DEFAULT_BITS, end_bits=None, J=None) -> Step:
    """Validated steps from ``D0`` over ``[t0, t0 + h]``, halving the step where the a priori
    enclosure does not close (at most ``max_depth`` times: pieces at least ``h/2^max_depth``)
    and doubling it back after a success when the time is aligned. Each piece starts from the
    previous piece's end ``D1 = D0 + h_k·F(E_k)`` (rounded outward to ``end_bits`` if given),
    or with ``J`` (one smooth mode, :func:`mean_value_end`'s hypotheses) the tighter form.

    Guarantee: every solution of ``δ̇ ∈ F`` with ``δ(t0) ∈ D0`` (enclosure property) lies, at
    every time of each piece, in that piece's ``tube`` and at its end in its ``end``.
    """
    D, h, t = as_box(D0), Q(h), Q(t0)
    t_end, cur, depth, pieces = t + h, h, 0, []
    while t < t_end:
        A = a_priori_enclosure(D, cur, F, t0=t, inflate=inflate, max_iter=max_iter, bits=bits)
        if not A.closed:
            if depth >= max_depth:
                return Step(pieces, A)
            cur, depth = cur / 2, depth + 1
            continue
        kw = dict(inflate=inflate, max_iter=max_iter, bits=bits)
        D1 = (J and mean_value_end(D, cur, F, J, A, **kw)) or step_end(D, cur, A.velocity)
        if end_bits:
            D1 = tuple(x.rounded(end_bits) for x in D1)
        pieces.append(Piece(A.times, D, A.box, A.tube, A.velocity, D1))
        D, t = D1, t + cur
        k = (t - Q(t0)) / cur  # an integer: the pieces so far tile [t0, t] in steps of cur
        if depth > 0 and k.q == 1 and int(k.p) % 2 == 0 and t + 2 * cur <= t_end:
            cur, depth = 2 * cur, depth - 1
    return Step(pieces, None)


# ----------------------------------------------------------------------- contraction
class Empty:
    """The type of :data:`EMPTY` (falsy): no point of the box satisfies the constraint."""

    def __bool__(self):
        return False

    def __repr__(self):
        return "EMPTY"


EMPTY = Empty()


@dataclass(frozen=True)
class LinearConstraint:
    """``a·δ ∈ [lo, hi]``; ``lo`` or ``hi`` None for a half-space (``a·δ <= hi``, ``>= lo``)."""

    a: tuple
    lo: object = None
    hi: object = None

    def __post_init__(self):
        object.__setattr__(self, "a", tuple(Q(c) for c in self.a))
        for name in ("lo", "hi"):
            v = getattr(self, name)
            object.__setattr__(self, name, None if v is None else Q(v))


def dot(a, box) -> Interval:
    """``Σ a_i·box_i``: the exact range of ``a·δ`` over the box (each coordinate occurs
    once, so interval arithmetic is exact here: ``proofs/validated_step.py``)."""
    _same_dim(a, box)
    return sum((as_interval(c) * x for c, x in zip(a, box)), Interval(0))


def contract(D, constraint):
    """The smallest box containing ``{δ ∈ D : δ satisfies constraint}``, or :data:`EMPTY`.

    ``constraint`` is a box (entries None: that coordinate unconstrained) — the result is
    the intersection — or a :class:`LinearConstraint` ``a·δ ∈ [lo, hi]``, contracted by one
    HC4-revise pass: ``S = [lo, hi] ∩ a·D`` (forward), then for every ``a_i ≠ 0``
    ``D_i ∩ (S − Σ_{j≠i} a_j D_j)/a_i`` (backward), with the original ``D_j``. For one linear
    constraint in which each coordinate occurs once this is exact: coordinate ``i`` of the
    result is the exact range of ``δ_i`` over the polytope ``D ∩ {a·δ ∈ [lo, hi]}``.

    Sound: no point of ``D`` satisfying the constraint is lost. Emptiness is *returned*,
    never raised: :data:`EMPTY` is an exact proof that no point of ``D`` satisfies it. For
    "can this contact occur in D?" that certifies it cannot; after "every realization is in
    contact" (the tube's contraction by a certain contact) it contradicts the caller's own
    proofs (the realizations exist): a defect (CertificationError), never a box to go on.
    """
    D = as_box(D)
    if isinstance(constraint, LinearConstraint):
        a, total = constraint.a, dot(constraint.a, D)
        terms = [as_interval(c) * x for c, x in zip(a, D)]
        lo = total.lo if constraint.lo is None else max(total.lo, constraint.lo)
        hi = total.hi if constraint.hi is None else min(total.hi, constraint.hi)
        if lo > hi:
            return EMPTY
        S = Interval(lo, hi)
        out = []
        for i, (c, x) in enumerate(zip(a, D)):
            if c == 0:
                out.append(x)
                continue
            # Σ_{j≠i} a_j D_j summed again (total − terms[i] would widen: no dependency tracking)
            rest = sum((terms[j] for j in range(len(D)) if j != i), Interval(0))
            cand = (S - rest) / c
            lo_i, hi_i = max(x.lo, cand.lo), min(x.hi, cand.hi)
            if lo_i > hi_i:
                return EMPTY
            out.append(Interval(lo_i, hi_i))
        return tuple(out)
    _same_dim(constraint, D)
    out = []
    for x, c in zip(D, constraint):
        if c is None:
            out.append(x)
            continue
        c = Interval(*c) if isinstance(c, tuple) else as_interval(c)
        if c.hi < x.lo or x.hi < c.lo:
            return EMPTY
        out.append(x.intersection(c))
    return tuple(out)


# ------------------------------------------------------------------------------- jam
def certainly_moving(V) -> Truth:
    """The jam predicate on ``V``, an enclosure of ``u·q̇_A = u·(v_c + B⁻¹w)`` (the actual
    velocity along the commanded direction ``u``) over every realization and time of a piece.

    TRUE iff ``V.lo > 0``: every realization moves along ``u`` at speed >= ``V.lo``
    throughout, so it advances by >= ``V.lo·h`` over a piece of length ``h``: no jam there.
    FALSE iff ``V.hi <= 0``: no realization advances (jammed or backing off). UNDETERMINED
    otherwise: a jam is possible (guarded if identified, ambiguous if not)."""
    V = as_interval(V)
    return Truth.TRUE if V.lo > 0 else Truth.FALSE if V.hi <= 0 else Truth.UNDETERMINED
