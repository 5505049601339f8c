"""The error-corrective margin of constrained motion: the deviation from the nominal
motion *as constrained by the contact* (``docs/model.md``, "Error-corrective test").

The paper's test (:mod:`pathval.motion.corrective`) compares a contact configuration
``c_A`` with the nominal configuration ``c`` moving freely with the command. When the
nominal path presses into the surface, ``c`` moves beyond it and no contact configuration
can follow, so that test fails by construction. Here the reference is the **nominal
constrained configuration** ``c_P``: ``c`` moved along the contact normal onto the
contact's C-surface (realized shapes, orientation of ``c`` kept),

    c_P = c + s,   s = −φ(c) ν_P / |ν_P|²,

``φ(c)`` the (unnormalized) gap at ``c`` and ``ν_P`` the contact normal at ``c_P`` (the
gap is affine along ``ν_P``, so ``c_P`` is exactly on the surface of the feature pair,
the edge's line extended), moving with the nominal compliant velocity
``v_P = v + B⁻¹ w_R(c_P)`` of the same contact, command and realization. With
``Δ' = c_A − c_P`` and ``D = w_R(c_A) − w_R(c_P)`` the deviation moves with
``dΔ'/dt = B⁻¹ D`` and (``proofs/constrained_corrective.py``)

    b · d/dt |Δ'|²_M = 2 Δ'·D                          (T = 0, continuous)
    (b/T)(|Δ' + T B⁻¹D|²_M − |Δ'|²_M) = 2 Δ'·D + T DᵀB⁻¹D   (T = 1, one step)

i.e. :func:`pathval.contacts.reactions.margin_formula` of ``(Δ'·D, DᵀB⁻¹D)``.

The difference ``D`` is computed in :class:`Differences` arithmetic: every quantity is
carried as (value at ``c_P``, difference ``c_A − c_P``), so that the enclosure of ``D``
shrinks with the deviation of the reaction's inputs instead of being the difference of two
wide enclosures; a difference that is structurally zero is carried as ``None`` (exact 0
in every arithmetic). For an object vertex on an obstacle edge whose relative rotation
error is zero (no rotation uncertainty of the object nor of the obstacle's placement) the
contact point relative to r and the normal are the same at ``c_A`` and ``c_P``, so
``D = 0`` and the margin is exactly 0 (the deviation does not grow) *while both have the
same orientation*. Otherwise ``D`` is first order in the rotation error (vertex-edge) or in
the slip along the object's edge (edge-vertex), ``Δ'`` takes both signs along the surface,
and the margin is not proven: undetermined (``docs/model.md`` gives a realization where
the deviation does grow).

The margin certifies nothing where the compliant motion **turns** (the rotation of the
reaction at ``c_A`` or ``c_P`` is not certainly 0): realizations reach the surface at
different times (a translation error along the normal), the one in contact turns while
the other still moves freely, and when both are in contact their orientations differ, so
the deviation can grow although no rotation error was stated (``docs/model.md``; a
physics rollout shows it). A face flush on a wall, two vertices on one edge, does not turn
(:func:`rigid_vertex_edge_set`).

Written once over interval arrays (any arithmetic of :mod:`exactgeo.arithmetics`).

May use: :mod:`exactgeo`, :mod:`pathval.contacts.features`, :mod:`pathval.contacts.mechanics`,
:mod:`pathval.contacts.reactions`, :mod:`pathval.contacts.planar`.
"""

from __future__ import annotations

import numpy as np

from ..contacts.features import VERTEX_EDGE, realized_as_nominal
from ..contacts.mechanics import BREAK, MODE_BREAK, MODE_NONE, ContactForms, contact_forms, dot3, \
    modes_and_labels
from ..contacts.reactions import margin_formula, mode_reactions, quadratic_term, wrench
from ..contacts.planar import inverse, rotate, rotation

__all__ = ["Differences", "reference_shift", "constrained_margins", "rigid_vertex_edge_set"]

def _add(a, b):
    if a is None:
        return b
    if b is None:
        return a
    return a + b


def _neg(a):
    return None if a is None else -a


class Differences:
    """A quantity as ``(p, d)``: its value at the reference and the difference
    ``actual − reference`` (``d`` None: exactly zero). Sums, products, quotients and
    squares propagate ``d`` exactly as the algebra says
    (``a₁a₂ − p₁p₂ = p₁d₂ + d₁a₂``, ``a₁/a₂ − p₁/p₂ = (d₁p₂ − p₁d₂)/(a₂p₂)``, with
    ``a = p + d``), so for interval ``p`` and ``d`` every enclosure is sound. Other
    operands (numbers, interval arrays) are constants (``d = 0``)."""

    __slots__ = ("p", "d")

    def __init__(self, p, d=None):
        self.p, self.d = p, d

    @staticmethod
    def lift(x) -> Differences:
        return x if isinstance(x, Differences) else Differences(x, None)

    def actual(self):
        return self.p if self.d is None else self.p + self.d

    def __add__(self, o):
        o = Differences.lift(o)
        return Differences(self.p + o.p, _add(self.d, o.d))

    __radd__ = __add__

    def __sub__(self, o):
        o = Differences.lift(o)
        return Differences(self.p - o.p, _add(self.d, _neg(o.d)))

    def __rsub__(self, o):
        return Differences.lift(o) - self

    def __neg__(self):
        return Differences(-self.p, _neg(self.d))

    def __mul__(self, o):
        o = Differences.lift(o)
        d = None
        if self.d is not None:
            d = self.d * o.actual()
        if o.d is not None:
            d = _add(d, self.p * o.d)
        return Differences(self.p * o.p, d)

    __rmul__ = __mul__

    def __truediv__(self, o):
        o = Differences.lift(o)
        num = _add(None if self.d is None else self.d * o.p,
                   None if o.d is None else -(self.p * o.d))
        return Differences(self.p / o.p, None if num is None else num / (o.actual() * o.p))

    def __rtruediv__(self, o):
        return Differences.lift(o) / self

    def square(self):
        d = None if self.d is None else self.d * (self.p * 2 + self.d)
        return Differences(self.p.square() if hasattr(self.p, "square") else self.p * self.p, d)

    def _scale(self, f):
        return Differences(self.p._scale(f), None if self.d is None else self.d._scale(f))

    def rounded(self, bits):
        return Differences(_round(self.p, bits), None if self.d is None else _round(self.d, bits))

    def __getitem__(self, idx):
        return Differences(self.p[idx], None if self.d is None else self.d[idx])


def _round(x, bits):
    return x.rounded(bits) if hasattr(x, "rounded") else x


def reference_shift(gap, nu):
    """``s = −φ ν / |ν|²``: the translation that takes a configuration of gap ``φ`` onto
    the contact's C-surface along the normal ``ν`` (the gap grows by ``|ν|²`` per unit of
    translation along ν for both contact kinds; ``proofs/constrained_corrective.py``)."""
    nx, ny = nu
    nn = (nx.square() + ny.square()).rounded(80)
    k = (gap / nn).rounded(80)
    return (-(k * nx)).rounded(80), (-(k * ny)).rounded(80)


def constrained_margins(td, G, v_rel, mode_A, act, kinds, rigid, step):
    """Enclosures of the constrained margin ``E' = 2 Δ'·D + T DᵀB⁻¹D`` (T = ``step``) of
    the active items ``act`` (indices into the batch of ``G``, their certain mode at ``c_A`` in ``mode_A``):
    ``(margin, has, scale, still)``. ``kinds``: 0 vertex-edge, 1 edge-vertex (per active
    item); ``rigid``: the item's relative rotation error is exactly zero (its parameter box
    has zero object and obstacle rotations). ``has`` is False where the mode at ``c_P`` is
    not certainly the mode at ``c_A`` (then ``E'`` means nothing). ``still``: the compliant
    motion turns at neither ``c_A`` nor ``c_P`` (the rotation component of both reactions
    is certainly exactly 0); where it may turn, ``E'`` certifies nothing, because
    realizations that reach the surface at different times turn apart in between and the
    deviation then grows (``docs/model.md``, proofs/constrained_corrective.py claim 8), so
    :func:`pathval.motion.corrective.margins` uses ``E'`` only where ``has & still``.
    ``scale``: magnitudes of the terms (floats) for the escalation's thin test, or None.
    The reaction in each mode and the margin's terms are those of the one-contact test
    (:mod:`pathval.contacts.reactions`), here in :class:`Differences`. Certified."""
    arith = td.cls
    n = act.size
    margin = arith.zeros(n)
    has = np.ones(n, dtype=bool)
    still = np.zeros(n, dtype=bool)
    scale = np.zeros(n) if not arith.exact else None
    if not n:
        return margin, has, scale, still
    zero = (kinds == 0) & rigid  # vertex on edge, no relative rotation: D = 0 exactly
    I = act
    vrx, vry, w = (x[I] for x in v_rel)
    gap = G.gap_c[I]
    nA = (G.nrx[I], G.nry[I])
    dA = (G.drx[I], G.dry[I])
    dth = G.dth[I]
    ev = kinds == 1
    rinv = inverse(rotation(dth))
    # the normal at c_P: vertex-edge the obstacle edge's (the same); edge-vertex the object
    # edge's at the orientation of c, R(−Δθ) ν_A
    nPx, nPy = rotate(rinv, nA[0], nA[1])
    nPx, nPy = arith.where(ev, nPx, nA[0]), arith.where(ev, nPy, nA[1])
    sx, sy = reference_shift(gap, (nPx, nPy))
    ddx, ddy = (G.dtx[I] - sx).rounded(80), (G.dty[I] - sy).rounded(80)  # Δ' = c_A − c_P
    # contact point at c_P relative to r: vertex-edge R(−Δθ) d_A (the same body vertex at
    # the orientation of c), edge-vertex d_A + Δ'_xy (the same obstacle vertex W)
    rPx, rPy = rotate(rinv, dA[0], dA[1])
    dPx = arith.where(ev, dA[0] + ddx, rPx).rounded(80)
    dPy = arith.where(ev, dA[1] + ddy, rPy).rounded(80)
    dDx, dDy = (dA[0] - dPx).rounded(80), (dA[1] - dPy).rounded(80)
    nDx = arith.where(ev, (nA[0] - nPx).rounded(80), arith.zeros(n))
    nDy = arith.where(ev, (nA[1] - nPy).rounded(80), arith.zeros(n))
    D = Differences
    f = contact_forms((D(dPx, dDx), D(dPy, dDy)), (D(nPx, nDx), D(nPy, nDy)),
                      (D(vrx), D(vry), D(w)), D(td.b), D(td.bt), D(td.inv_L2))
    fP = ContactForms(*(getattr(f, k).p for k in ("a", "beta", "gamma", "n_c", "t_c", "P",
                                                   "Q", "r")), tuple(x.p for x in f.N),
                      tuple(x.p for x in f.T))
    mu = G.mu[I]
    _, mode_P, _, _, _ = modes_and_labels(fP, mu)
    mA = mode_A[I]
    same = (mode_P == mA) & (mA > MODE_BREAK)
    has[:] = same
    mode = np.where(same, mA, MODE_NONE)
    for idx, fn, ft in mode_reactions(f, mode, mu, td.b, td.inv_L2):
        w_R = wrench(fn, ft, [x[idx] for x in f.N], [x[idx] for x in f.T])
        turn = w_R[2]  # the rotation component of w_R (times b_θ)
        still[idx] = _certainly_zero(turn.p) & _certainly_zero(turn.actual())
        Dw = [arith.zeros(idx.size) if x.d is None else x.d.rounded(80) for x in w_R]
        pairing = dot3((ddx[idx], ddy[idx], dth[idx]), Dw)
        quad = quadratic_term(Dw, td.b, td.bt)
        margin[idx] = margin_formula(pairing, quad, step).rounded(80)
        if scale is not None:
            scale[idx] = 2.0 * (ddx[idx].mag() * Dw[0].mag() + ddy[idx].mag() * Dw[1].mag()
                                + dth[idx].mag() * Dw[2].mag()) + quad.mag()
    Z = np.flatnonzero(zero & same)
    if Z.size:  # D = 0 exactly (claim 4): the margin is exactly 0
        margin[Z] = arith.zeros(Z.size)
        if scale is not None:
            scale[Z] = 0.0
    return margin, has, scale, still


def _certainly_zero(x) -> np.ndarray:
    """True where the enclosure is exactly ``[0, 0]``."""
    return np.asarray(x.mag() == 0, dtype=bool)


def rigid_vertex_edge_set(task, contacts, modes) -> bool:
    """The constrained test of a contact *set* that slides together (``docs/model.md``):
    True when the set is at least two object vertices on **one** obstacle edge (kind
    vertex-edge, the same obstacle and edge: a face flush on a wall), every contact is kept
    by the certain joint motion (no mode is "break"), and every realization has the nominal
    shapes and relative orientation
    (:func:`pathval.contacts.features.realized_as_nominal`: no shape tolerance, no
    orientation error of the object nor of the obstacle's placement).

    Then two kept contacts with the same normal ν at distinct points of the edge's line
    give ``ν·v + (d_i × ν) ω = 0`` for both, so ``((d₁ − d₂) × ν) ω = 0`` with
    ``d₁ − d₂`` along the edge, non-zero: ω = 0, and the orientation is the one that puts
    both vertices on the line, the same at c_A and at c_P whatever happened before (both
    vertices touch at once). The translations at that orientation where the set holds form
    an affine set containing c_A's; c_P is its point nearest to c, and at c_P every contact
    point relative to r and every normal is the one at c_A. The joint damping law has the
    same data at both, so a certain joint motion is the same at both: D = 0, E' = 0, the
    deviation does not grow (proofs/constrained_corrective.py, claim 9). A set on two
    edges (a peg on both walls of a hole) is not covered: its contacts need not engage at
    once, and a single contact in between turns the realizations apart (claim 8). Exact (a
    structural rule on the task, the contacts and their modes)."""
    return len(contacts) >= 2 and all(c.kind == VERTEX_EDGE for c in contacts) and \
        len({(c.obstacle, c.obstacle_feature) for c in contacts}) == 1 and \
        len({c.object_feature for c in contacts}) == len(contacts) and \
        all(m != BREAK for m in modes) and \
        realized_as_nominal(task, task.obstacle(contacts[0].obstacle))
