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

from ..contacts.enclosures import BasicContact, ParameterBox, enclosures_at
from ..contacts.mechanics import MODE_BREAK, MODE_NONE, contact_forms, dot3, modes_and_labels
from ..contacts.reactions import (
    margin_formula,
    normal_pairing,
    quadratic_term,
    reaction_forces,
    stick_determinant,
    wrench,
)
from ..contacts.planar import inverse, rotate
from .constrained import constrained_margins
from ..contacts.refinement import LevelData, refine
from ..contacts.scene import BisectionTree, Item, Samples, scene_data

__all__ = ["CORRECTIVE_METHODS", "CorrectiveResult", "VerdictReasons", "ONE_CONTACT", "JOINT_CONTACT",
           "error_corrective", "corrective_verdict", "corrective_batch",
           "margin_formula", "margins", "margins_at", "stick_determinant",
           "DEFAULT_CORRECTIVE_BUDGET"]

DEFAULT_CORRECTIVE_BUDGET = 16

#: The error-corrective tests (``[method] corrective`` of a task, ``--corrective``):
#: "constrained" (the default) accepts a contact motion whose deviation from the nominal
#: motion as constrained by the contact does not grow, or that passes the paper's test;
#: "paper" is the paper's test alone (docs/model.md, "Error-corrective test").
CORRECTIVE_METHODS = ("constrained", "paper")

@dataclass(frozen=True)
class CorrectiveResult:
    """``value``: Truth; ``reason``: why it is not TRUE; ``margin``: the enclosure of E over
    the domain (its upper bound <= 0 proves TRUE)."""

    value: Truth
    reason: str | None = None
    margin: Interval | None = None

    def as_json(self):
        return None if self.value is Truth.UNDETERMINED else bool(self.value)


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
    arith = td.cls
    vx, vy, w = v
    # velocities in the obstacle's actual frame (rotation-invariant quantities)
    vrx, vry = rotate(inverse(G.rot_obs), vx, vy)
    f = contact_forms((G.drx, G.dry), (G.nrx, G.nry), (vrx, vry, w), td.b, td.bt, td.inv_L2)
    mu, b, bt = G.mu, td.b, td.bt
    _, mode, _, _, q = modes_and_labels(f, mu)
    K = mode.shape[0]
    margin = arith.zeros(K)
    fn, ft = reaction_forces(arith, f, mode, mu, b, td.inv_L2)
    act = np.flatnonzero(mode > MODE_BREAK)  # stick or slide
    scale = None
    if act.size:
        fa, fta = fn[act].rounded(80), ft[act].rounded(80)
        Nn = [x[act] for x in f.N]
        Tt = [x[act] for x in f.T]
        wv = [x.rounded(80) for x in wrench(fa, fta, Nn, Tt)]
        n_delta = normal_pairing(G.gap_c[act], G.curv[act])
        t_delta = dot3(Tt, (G.dtx[act], G.dty[act], G.dth[act]))
        pairing = fa * n_delta + fta * t_delta
        quad = quadratic_term(wv, b, bt)
        margin[act] = margin_formula(pairing, quad, T).rounded(80)
        if not arith.exact:
            scale = 2.0 * (fa.mag() * n_delta.mag() + fta.mag() * t_delta.mag()) + quad.mag()
    has = mode != MODE_NONE
    if method not in CORRECTIVE_METHODS:
        raise ValueError(f"unknown error-corrective method {method!r}")
    if method == "constrained" and act.size:
        paper = margin[act]
        con, has_c, sc, still = constrained_margins(td, G, (vrx, vry, w), mode, act,
                                                    kinds[act], rigid[act], T)
        has_c = has_c & still  # E' certifies only a motion that does not turn
        pc, cc = paper.is_positive(), con.is_positive()
        # an enclosure of min(E, E') (E' only where the reference's mode is certain):
        # <= 0 certain when either is, > 0 certain when both are
        use_con = has_c & (((cc == TRUTH_FALSE) & (pc != TRUTH_FALSE))
                           | ((pc == TRUTH_TRUE) & (cc != TRUTH_TRUE)))
        margin[act] = arith.where(use_con, con, paper)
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
    """The refinement (:func:`pathval.contacts.refinement.refine`), batched over all
    items: a box is decided when E <= 0 or E > 0 is certain there (or discarded where the
    contact cannot occur), and an item is known once both have been seen."""

    def evaluate(flat, nodes):
        bounds = [it.tree_in(td).bounds(nd) for it, nd in zip(flat, nodes)]
        comp, margin, has, data, G = margins_at(td, ch, flat, bounds, T, method)
        pos = margin.is_positive()
        t_ok = has & (pos == TRUTH_FALSE)  # E <= 0
        f_ok = has & (pos == TRUTH_TRUE)  # E > 0
        batch = LevelData((margin, data, G))
        return [(comp[k] != TRUTH_FALSE, bool(t_ok[k]), bool(f_ok[k]), bool(has[k]),
                 margin.interval_at(k) if has[k] else None, batch, k)
                for k in range(len(flat))]

    def settle(it, nd, rec):
        may, t_ok, f_ok, _, m, _, _ = rec
        if not may:
            return False
        if t_ok or f_ok:
            it.saw_t = it.saw_t or t_ok
            it.saw_f = it.saw_f or f_ok
            _hull_total(it, m)
            return False
        return True

    def exhausted(it, pending):
        for _, rec in pending:
            _hull_total(it, rec[4])

    refine(items, budget, evaluate, settle, tree_of=lambda it: it.tree_in(td),
           stop=lambda it: it.saw_t and it.saw_f, speculate=not td.cls.exact,
           exhausted=exhausted)


def corrective_batch(td, ch, items, budget=DEFAULT_CORRECTIVE_BUDGET, T=1,
                     method=None) -> None:
    """The certified error-corrective answer of every item (``it.result``, a
    :class:`CorrectiveResult`) in ``td``'s arithmetic. An item with ``it.undecided`` boxes
    ended with boxes the budget left undecided; a filter may re-run it in a finer
    arithmetic. ``method``: one
    of :data:`CORRECTIVE_METHODS`; None: the task's (``Task.corrective``)."""
    if method is None:
        method = getattr(td.task, "corrective", "paper")
    _levels(td, ch, items, budget, T, method)
    for it in items:
        it.result = corrective_verdict(it.saw_t, it.saw_f, bool(it.undecided), it.total)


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


@dataclass(frozen=True)
class VerdictReasons:
    """The reasons :func:`corrective_verdict` gives, for one contact or for a set."""

    absent: str  # TRUE: no sub-box where the contact(s) may occur
    away: str  # FALSE
    depends: str  # UNDETERMINED: both answers seen
    unproven: str  # UNDETERMINED: sub-boxes left undecided


#: The reasons of the one-contact test.
ONE_CONTACT = VerdictReasons(
    "the contact cannot occur here",
    "the contact motion moves the object away from the nominal path for every contact "
    "configuration",
    "the answer depends on the contact configuration c_A (the paper's independence claim "
    "fails here)",
    "could not prove the distance does not grow for every contact configuration in the "
    "domain")

#: The reasons of the test of a joint reaction (:func:`pathval.motion.joint.joint_corrective`).
JOINT_CONTACT = VerdictReasons(
    "the contacts cannot act together here",
    "the joint contact motion moves the object away from the nominal path for every contact "
    "configuration",
    "the answer depends on the contact configuration c_A",
    "could not prove the distance does not grow for every contact configuration of the "
    "joint contact")


def corrective_verdict(saw_true: bool, saw_false: bool, undecided: bool, total,
                       reasons: VerdictReasons = ONE_CONTACT) -> CorrectiveResult:
    """The answer from what the sub-boxes showed (shared by every backend, one contact or
    a joint reaction): TRUE only when every sub-box where the contact may occur proved
    E <= 0, FALSE only when every one proved E > 0."""
    if not (saw_true or saw_false or undecided):
        return CorrectiveResult(Truth.TRUE, reasons.absent, total)
    if saw_true and not saw_false and not undecided:
        return CorrectiveResult(Truth.TRUE, None, total)
    if saw_false and not saw_true and not undecided:
        return CorrectiveResult(Truth.FALSE, reasons.away, total)
    if saw_true and saw_false:
        return CorrectiveResult(Truth.UNDETERMINED, reasons.depends, total)
    return CorrectiveResult(Truth.UNDETERMINED, reasons.unproven, total)
