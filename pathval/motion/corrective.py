"""The Error-Corrective function of paper §3.3, certified.

For a contact configuration ``c_A`` in the configuration domain of a basic contact, with
``Δ = c_A − c``, the compliant velocity ``v_A = v + A w_R`` and ``T`` the time to the next
path sample, the paper asks whether ``dist(c + T v, c_A + T v_A) <= dist(c, c_A)`` in the
damping metric ``|q|² = x² + y² + L² θ²``. Expanding the squares (``proofs/corrective.py``)
this is

    E = 2 Δ·w_R + T w_Rᵀ A w_R <= 0          (Δ·w: configuration/wrench pairing)

and, writing ``w_R = f_n N + f_t T`` and using that ``c_A`` is on the contact's C-face,
``N·Δ = −φ(c) + ρ`` with φ(c) the gap at the measured configuration (realized shapes) and
``|ρ| <= K`` (second-order remainder, :class:`~pathval.contacts.enclosures.ContactGeometry`).

Choices (``docs/model.md``): ``c_A`` ranges over *every* contact configuration in the
configuration domain (all realizations of sources a-d); ``T = 1`` with the commanded
velocity equal to the displacement to the next sample, so ``c + T v`` is the next sample.

The paper claims the answer does not depend on the choice of ``c_A``. We check it: TRUE
only when ``E <= 0`` holds on the whole domain, FALSE only when ``E > 0`` on the whole
domain, UNDETERMINED otherwise (the claim fails there or the bound is not tight enough);
a caller must treat anything but TRUE as "not error-corrective".

Two tests (:data:`CORRECTIVE_METHODS`, the task's ``[method] corrective``): "paper" is the
test above; "constrained" (the default of a task) also accepts a contact motion whose
deviation from the nominal motion *as constrained by the contact* does not grow
(:mod:`pathval.motion.constrained`, ``docs/model.md``): the margin is then an enclosure of
min(E, E').

The margin E (:func:`margins`) and the bisection (:func:`corrective_batch`) are written
once, over batches of (sample, contact) items in any arithmetic of
:mod:`exactgeo.arithmetics`; :func:`error_corrective` is the scalar form in exact rational
intervals, and :func:`corrective_verdict` turns what the sub-boxes showed into the answer.

May use: :mod:`exactgeo`, :mod:`pathval.contacts.enclosures`, :mod:`pathval.contacts.mechanics`,
:mod:`pathval.contacts.scene`, :mod:`pathval.contacts.planar`, :mod:`pathval.motion.constrained`.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from exactgeo import ExactIntervals, Interval, Q, Truth
from exactgeo.floatintervals import TRUTH_FALSE, TRUTH_TRUE
from flint import fmpq

from ..contacts.enclosures import BasicContact, ParameterBox, enclosures_at, parameter_box
from ..contacts.mechanics import (
    MODES,
    STICK,
    SLIDE_POS,
    SLIDE_NEG,
    contact_forms,
    modes_and_labels,
)
from ..contacts.planar import inverse, rotate
from .constrained import constrained_margins
from ..contacts.scene import (
    BisectionTree,
    Item,
    LevelData,
    Samples,
    level_batch,
    next_level,
    scene_data,
)

__all__ = ["CORRECTIVE_METHODS", "CorrectiveResult", "error_corrective", "corrective_verdict", "corrective_batch",
           "margin_formula", "margins", "margins_at", "stick_determinant",
           "DEFAULT_CORRECTIVE_BUDGET"]

DEFAULT_CORRECTIVE_BUDGET = 16

#: The error-corrective tests (``[method] corrective`` of a task, ``--corrective``):
#: "constrained" (the default) accepts a contact motion whose deviation from the nominal
#: motion as constrained by the contact does not grow, or that passes the paper's test;
#: "paper" is the paper's test alone (docs/model.md, "Error-corrective test").
CORRECTIVE_METHODS = ("constrained", "paper")

_STICK, _SP, _SM = MODES.index(STICK), MODES.index(SLIDE_POS), MODES.index(SLIDE_NEG)


@dataclass(frozen=True)
class CorrectiveResult:
    """``value``: Truth; ``reason``: why it is not TRUE; ``margin``: the enclosure of E over
    the domain (its upper bound <= 0 proves TRUE)."""

    value: Truth
    reason: str | None = None
    margin: Interval | None = None

    def as_json(self):
        return None if self.value is Truth.UNDETERMINED else bool(self.value)


def stick_determinant(f, b, b_theta):
    """The Gram determinant ``a γ − β²`` of the stick solve, in the form
    ``|ν|² (|ν|² + (N₃² + T₃²) b / b_θ)`` (the same polynomial: the ``N₃² T₃²`` terms
    cancel), whose enclosure is > 0 whenever that of ``|ν|²`` is;
    ``a γ − β²`` evaluated as written can contain 0 near the ill-posed border through the
    dependency of its terms. Works on exact numbers, on :class:`~exactgeo.Interval` and on
    interval arrays (any arithmetic)."""
    return _stick_det(f.N[0], f.N[1], f.N[2], f.T[2], b / b_theta)


def _sq(x):
    return x.square() if hasattr(x, "square") else x * x


def _stick_det(nx, ny, N3, T3, inv_L2):
    nn = _sq(nx) + _sq(ny)
    return nn * (nn + (_sq(N3) + _sq(T3)) * inv_L2)


def margin_formula(pairing, quad, T):
    """The error-corrective margin from ``pairing = Δ·w_R`` and ``quad = w_Rᵀ B⁻¹ w_R``:
    ``E = 2·pairing + T·quad`` (any arithmetic, sympy too). ``T = 1``: the paper's
    one-step test (``(b/T)(|Δ + T B⁻¹w|²_M − |Δ|²_M)``); ``T = 0``: the continuous
    condition ``b·d/dt |Δ|²_M`` along the motion. ``proofs/continuous_corrective.py``
    derives both from this function."""
    if T == 0:
        return pairing * 2
    if T == 1:
        return pairing * 2 + quad
    return pairing * 2 + quad * (Q(T) if isinstance(T, (int, fmpq)) else T)


def margins(td, G, v, T=1, method="paper", kinds=None, rigid=None):
    """Enclosures of E = 2 Δ·w_R + T w_Rᵀ B⁻¹ w_R for a batch of items (one parameter box
    each): ``(margin, has, data)``. ``T = 1``: the paper's one-step test at a sample.
    ``T = 0``: the **continuous condition** of a piece of path, E₀ = 2 Δ·w_R <= 0, which
    is ``b · d/dt |c_A − c|²_M`` along the motion (the deviation from the nominal path
    does not grow; ``proofs/continuous_corrective.py``). E₀ <= E for every T >= 0, so the
    one-step test at a configuration implies the continuous one there. ``has`` is False
    where the contact mode is not certain (then the margin means nothing); ``data`` = (forms, decisions, (active indices, term scale),
    velocities) for the escalation test. Break gives E = 0. Certified.

    ``method="constrained"`` (with the items' ``kinds`` and ``rigid`` flags, see
    :func:`pathval.motion.constrained.constrained_margins`): the margin is an enclosure
    of min(E, E'), E' the margin against the nominal constrained configuration c_P: a box
    is error-corrective when the deviation from c_P does not grow (E' <= 0) or the paper's
    condition holds (E <= 0), and not when both fail (E > 0 and E' > 0); where the mode
    at c_P is not certainly that at c_A, or where the compliant motion may turn at c_A or
    c_P (the rotation of its reaction is not certainly 0: realizations that reach the
    surface at different times turn apart, ``docs/model.md``), E' is not used (the box has
    no margin unless E <= 0 is certain)."""
    cls = td.cls
    vx, vy, w = v
    # velocities in the obstacle's actual frame (rotation-invariant quantities)
    vrx, vry = rotate(inverse(G.rot_obs), vx, vy)
    f = contact_forms((G.drx, G.dry), (G.nrx, G.nry), (vrx, vry, w), td.b, td.bt, td.inv_L2)
    mu, b, bt = G.mu, td.b, td.bt
    _, mode, _, _, q = modes_and_labels(f, mu)
    K = mode.shape[0]
    margin, fn, ft = cls.zeros(K), cls.zeros(K), cls.zeros(K)
    st = np.flatnonzero(mode == _STICK)
    if st.size:
        # a divisor entry whose enclosure contains 0 gives an unbounded quotient in both
        # arithmetics (never an exception): that box stays undecided, never certain
        det = _stick_det(f.N[0][st], f.N[1][st], f.N[2][st], f.T[2][st], td.inv_L2)
        fn[st] = b * f.P[st] / det
        ft[st] = -(b * f.Q[st]) / det
    for code, sigma in ((_SP, 1), (_SM, -1)):
        sl = np.flatnonzero(mode == code)
        if sl.size:
            den = f.a[sl] - (mu[sl] * f.beta[sl])._scale(sigma)
            fni = -(b * f.n_c[sl]) / den
            fn[sl] = fni
            ft[sl] = (-(fni * mu[sl]))._scale(sigma)
    act = np.flatnonzero(mode > 0)
    scale = None
    if act.size:
        fa, fta = fn[act].rounded(80), ft[act].rounded(80)
        Nn = [x[act] for x in f.N]
        Tt = [x[act] for x in f.T]
        wv = [(fa * Nn[i] + fta * Tt[i]).rounded(80) for i in range(3)]
        cu = G.curv[act]
        n_delta = -G.gap_c[act] + (-cu).hull(cu)  # curv >= 0: [-K, K]
        t_delta = Tt[0] * G.dtx[act] + Tt[1] * G.dty[act] + Tt[2] * G.dth[act]
        pairing = fa * n_delta + fta * t_delta
        quad = (wv[0].square() + wv[1].square()) / b + wv[2].square() / bt
        margin[act] = margin_formula(pairing, quad, T).rounded(80)
        if not cls.exact:
            scale = 2.0 * (fa.mag() * n_delta.mag() + fta.mag() * t_delta.mag()) + quad.mag()
    has = mode >= 0
    if method not in CORRECTIVE_METHODS:
        raise ValueError(f"unknown error-corrective method {method!r}")
    if method == "constrained" and act.size:
        paper = margin[act]
        con, has_c, sc, still = constrained_margins(td, G, (vrx, vry, w), mode, act,
                                                    kinds[act], rigid[act], T, margin_formula)
        has_c = has_c & still  # E' certifies only a motion that does not turn
        pc, cc = paper.is_positive(), con.is_positive()
        # an enclosure of min(E, E') (E' only where the reference's mode is certain):
        # <= 0 certain when either is, > 0 certain when both are
        use_con = has_c & (((cc == TRUTH_FALSE) & (pc != TRUTH_FALSE))
                           | ((pc == TRUTH_TRUE) & (cc != TRUTH_TRUE)))
        margin[act] = cls.where(use_con, con, paper)
        has[act] &= has_c | (pc == TRUTH_FALSE)
        if scale is not None:
            scale = np.maximum(scale, sc)
    return margin, has, (f, q, (act, scale), (vrx, vry, w))


def margins_at(td, ch, items, bounds, T=1, method="paper"):
    """Compatibility and :func:`margins` of each item at the parameter box of the given
    bounds, with the enclosures."""
    G, smp = enclosures_at(td, ch, items, bounds, need="corrective")
    kinds = np.array([it.kind for it in items], dtype=np.int64)
    rigid = np.array([all(x == 0 for x in bd[:4]) for bd in bounds], dtype=bool)
    margin, has, data = margins(td, G, ch.velocities(smp), T, method, kinds, rigid)
    return G.compatible(), margin, has, data, G


def _hull_total(it, iv):
    if iv is not None:
        it.total = iv if it.total is None else it.total.hull(iv)


def _levels(td, ch, items, budget, T, method):
    """The level-by-level bisection (as in :mod:`pathval.motion.regions`), batched over all
    items: a box is decided when E <= 0 or E > 0 is certain there."""

    def evaluate(flat, nodes):
        bounds = [it.tree_in(td).bounds(nd) for it, nd in zip(flat, nodes)]
        comp, margin, has, data, G = margins_at(td, ch, flat, bounds, T, method)
        pos = margin.is_positive()
        t_ok = has & (pos == TRUTH_FALSE)  # E <= 0
        f_ok = has & (pos == 1)  # E > 0
        batch = LevelData((margin, data, G))
        return [(comp[k] != TRUTH_FALSE, bool(t_ok[k]), bool(f_ok[k]), bool(has[k]),
                 margin.interval_at(k) if has[k] else None, batch, k)
                for k in range(len(flat))]

    memo: dict = {}
    active = list(items)
    while active:
        level_batch(td, active, memo, budget, evaluate)
        nxt = []
        for it in active:
            pending = []
            for nd in it.level:
                it.evaluated += 1
                may, t_ok, f_ok, has, m, _, _ = memo[(id(it), nd)]
                if may:
                    if t_ok or f_ok:
                        it.saw_t = it.saw_t or t_ok
                        it.saw_f = it.saw_f or f_ok
                        _hull_total(it, m)
                    else:
                        pending.append((nd, m))
            if it.saw_t and it.saw_f:
                it.level = []
                continue
            lv = next_level(td, it, [nd for nd, _ in pending], budget)
            if pending and lv is None:
                it.und = True
                it.undecided = [nd for nd, _ in pending]
                it.leaves = [memo[(id(it), nd)][5:] for nd, _ in pending]
                for _, m in pending:
                    _hull_total(it, m)
                it.level = []
                continue
            it.level = lv or []
            if it.level:
                nxt.append(it)
        active = nxt


def corrective_batch(td, ch, items, budget=DEFAULT_CORRECTIVE_BUDGET, T=1,
                     method=None) -> None:
    """The certified error-corrective answer of every item (``it.result``, a
    :class:`CorrectiveResult`) in ``td``'s arithmetic. An item with ``it.und`` set ended
    with undecided boxes; a filter may re-run it in a finer arithmetic. ``method``: one
    of :data:`CORRECTIVE_METHODS`; None: the task's (``Task.corrective``)."""
    if method is None:
        method = getattr(td.task, "corrective", "paper")
    _levels(td, ch, items, budget, T, method)
    for it in items:
        it.result = corrective_verdict(it.saw_t, it.saw_f, it.und, it.total)


def error_corrective(task, c, contact: BasicContact, v, *, T=1,
                     budget: int = DEFAULT_CORRECTIVE_BUDGET,
                     params: ParameterBox | None = None,
                     method: str = "paper") -> CorrectiveResult:
    """Certified Error-Corrective answer for command ``v`` (displacement per unit time,
    world frame) at measured configuration ``c`` and basic contact ``contact``
    (:func:`corrective_batch` for one item, exact rational intervals).

    TRUE only when every contact configuration of the domain is error-corrective.
    ``method``: "paper" (default here: the paper's test) or "constrained"; None: the
    task's.
    """
    v = tuple(Q(x) for x in v)
    td = scene_data(task, ExactIntervals)
    ch = Samples(ExactIntervals, [(c, v)])
    kind, f_obj, o, g = td.item_of(contact)
    it = Item(0, kind, f_obj, o, g, BisectionTree(params, ExactIntervals) if params else None)
    td.check_edges(np.array([kind]), np.array([f_obj]), np.array([g]))
    corrective_batch(td, ch, [it], budget, T, method)
    return it.result


def corrective_verdict(saw_true: bool, saw_false: bool, undecided: bool, total) -> CorrectiveResult:
    """The answer from what the sub-boxes showed (shared by every backend): TRUE only when
    every sub-box where the contact may occur proved E <= 0, FALSE only when every one
    proved E > 0."""
    if not (saw_true or saw_false or undecided):
        return CorrectiveResult(Truth.TRUE, "the contact cannot occur here", total)
    if saw_true and not saw_false and not undecided:
        return CorrectiveResult(Truth.TRUE, None, total)
    if saw_false and not saw_true and not undecided:
        return CorrectiveResult(Truth.FALSE, "the contact motion moves the object away from "
                                "the nominal path for every contact configuration", total)
    if saw_true and saw_false:
        return CorrectiveResult(Truth.UNDETERMINED, "the answer depends on the contact "
                                "configuration c_A (the paper's independence claim fails here)",
                                total)
    return CorrectiveResult(Truth.UNDETERMINED, "could not prove the distance does not grow "
                            "for every contact configuration in the domain", total)
