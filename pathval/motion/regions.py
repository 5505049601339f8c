"""The Contact Motion Analysis Tool (paper §3.2.2, §4): certified motion regions.

:func:`motion_region` labels a commanded velocity at a configuration compatible with a
basic contact: 1 = S⁺R⁻, 2 = S⁺R⁺, 3 = S⁻R⁺, 4 = S⁻R⁻, 5 = S⁰R⁻, 6 = S⁰R⁺, 0 = the
command breaks the contact, −1 = cannot be determined.

Guarantee (certified): a label k >= 0 is returned only when *every* realization of the
uncertainty (sources a-d, friction interval) gives k under the exact one-contact damping
solution; otherwise −1, with a reason. The enclosure of the contact geometry
(:mod:`pathval.contacts.enclosures`) is evaluated on the whole parameter box, and the box is bisected
(object rotation, obstacle rotation, friction) up to a budget while the label is
undetermined. When two sub-boxes of the parameters give different certain labels, the −1
carries them as a witness: each witness box gives its label for every realization inside
it. :attr:`MotionRegion.occurs` (computed on first access, by
:func:`pathval.motion.witness.prove_occurrence`) looks in each of the two boxes for a realization
at which the contact really occurs; when both are found the ambiguity is proven real: two
realizations of the stated uncertainty, each with the contact, give different motions.
Otherwise the witness only shows that the contact is not excluded in the two boxes.

The bisection is written once, over batches of (sample, contact) items in any arithmetic
of :mod:`exactgeo.arithmetics` (:func:`motion_batch`); :func:`motion_region` is its scalar
form in exact rational intervals. The rule of the labels is
:func:`pathval.contacts.mechanics.modes_and_labels`.

May use: :mod:`exactgeo`, :mod:`pathval.contacts.features`, :mod:`pathval.contacts.enclosures`,
:mod:`pathval.contacts.mechanics`, :mod:`pathval.contacts.scene`, :mod:`pathval.motion.witness`.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import cached_property

import numpy as np

from exactgeo import ExactIntervals, Q
from exactgeo.floatintervals import TRUTH_FALSE, TRUTH_TRUE

from ..contacts.enclosures import (
    BasicContact,
    ParameterBox,
    enclosures_at,
    parameter_box,
)
from ..contacts.mechanics import (
    REGION_NAMES,
    Region,
    contact_forms,
    modes_and_labels,
)
from ..contacts.refinement import LevelData, refine
from ..contacts.scene import BisectionTree, Item, Samples, scene_data
from .witness import prove_occurrence

__all__ = ["MotionRegion", "motion_region", "witnessed_region",
           "witness_reason", "undecided_reason", "motion_batch", "labels_at", "NOT_OCCURRING",
           "DEFAULT_SPLIT_BUDGET"]

#: How many sub-boxes :func:`motion_region` may evaluate before it gives up on a −1.
DEFAULT_SPLIT_BUDGET = 32


@dataclass(frozen=True)
class MotionRegion:
    """The result of :func:`motion_region`. ``label`` is the region number (−1..6);
    ``reason`` explains a −1; ``witness`` holds two parameter sub-boxes, each with one
    certain label, when two different labels were found (``None`` otherwise);
    :attr:`occurs` proves (on first access) that the contact occurs in both witness
    boxes."""

    label: int
    reason: str | None = None
    witness: tuple | None = None
    boxes_evaluated: int = 1
    _prover: object = field(default=None, compare=False, repr=False)

    @cached_property
    def occurs(self):
        """For a witness: one :class:`pathval.motion.witness.ContactRealization` per witness box,
        each proving a realization in that box at which the contact occurs, so the two
        different certain labels are outcomes of real contacts and the ambiguity is real.
        None when there is no witness or no proof was found (computed on first access,
        a few milliseconds of exact arithmetic per box)."""
        if self.witness is None or self._prover is None:
            return None
        return self._prover()

    def __int__(self) -> int:
        return self.label

    def __eq__(self, other):
        if isinstance(other, int):
            return self.label == other
        if isinstance(other, MotionRegion):
            return (self.label, self.reason, self.witness) == (other.label, other.reason, other.witness)
        return NotImplemented

    def __hash__(self):
        return hash(self.label)

    @property
    def name(self) -> str:
        return REGION_NAMES[self.label]

    def as_dict(self, prove: bool = True) -> dict:
        """JSON-ready: ``region``, ``region_name``, ``reason``; for a witness, ``witness``
        (each box with its ``region`` and ``contact_occurs``, the proven realization or
        null) and ``witness_proven`` (true/false; null when ``prove`` is False: the proof
        was not attempted)."""
        out = {"region": self.label, "region_name": self.name}
        if self.reason:
            out["reason"] = self.reason
        if self.witness:
            occ = self.occurs if prove else None
            out["witness"] = [
                {"parameters": p.as_dict(), "region": k,
                 "contact_occurs": r.as_dict() if r is not None else None}
                for (p, k), r in zip(self.witness, occ or (None, None))
            ]
            out["witness_proven"] = (occ is not None) if prove else None
        return out


def _velocity(v):
    if len(v) != 3:
        raise ValueError(f"expected a velocity (vx, vy, omega), got {v!r}")
    return tuple(Q(x) for x in v)


def labels_at(td, ch, items, bounds, tolerances=True):
    """Compatibility, label and well-posedness (Kleene int8) of each item at the parameter
    box of the given bounds, with the data of the escalation test (enclosures, forms,
    decisions, velocities)."""
    G, smp = enclosures_at(td, ch, items, bounds, tolerances=tolerances, need="motion")
    v = ch.velocities(smp)
    f = contact_forms((G.dx, G.dy), (G.nux, G.nuy), v, td.b, td.bt, td.inv_L2)
    label, _mode, wp, _valid, q = modes_and_labels(f, G.mu)
    return G.compatible(), label, wp, (G, f, q, v)


def _levels(td, ch, items, budget):
    """The refinement (:func:`pathval.contacts.refinement.refine`), batched over all
    items: a node is decided by a certain label (or discarded where the contact cannot
    occur), and an item is known once two different certain labels have been seen."""

    def evaluate(flat, nodes):
        bounds = [it.tree_in(td).bounds(nd) for it, nd in zip(flat, nodes)]
        comp, label, wp, data = labels_at(td, ch, flat, bounds)
        batch = LevelData(data)
        return [(c, lab, w, batch, k)
                for k, (c, lab, w) in enumerate(zip(comp.tolist(), label.tolist(), wp.tolist()))]

    def settle(it, nd, rec):
        comp, lab, wp, _, _ = rec
        if comp == TRUTH_FALSE:  # the contact cannot occur in this box
            return False
        if lab != Region.UNDETERMINED:
            it.labels.setdefault(lab, nd)
            return False
        it.ill = it.ill or wp != TRUTH_TRUE
        return True

    refine(items, budget, evaluate, settle, tree_of=lambda it: it.tree_in(td),
           stop=lambda it: len(it.labels) > 1, speculate=not td.cls.exact)


def _corner_witnesses(td, ch, items):
    """Parameter corners (point rotations and friction, zero manufacturing error) of the
    root and the first undecided boxes; two different certain labels make a witness.
    The translations stay boxes, so each corner label holds for all of them."""
    flat, corners, owner = [], [], []
    for idx, it in enumerate(items):
        tree = it.tree_in(td)
        for node in ([1] + it.undecided)[:4]:
            for pt in tree.corners(node):
                flat.append(it)
                corners.append(pt)
                owner.append(idx)
    if not flat:
        return
    comp, label, _, _ = labels_at(td, ch, flat, [b for _, b in corners], tolerances=False)
    found = [None] * len(items)
    for k, idx in enumerate(owner):
        it = items[idx]
        if it.result is not None:
            continue
        if found[idx] is None:
            tree = it.tree_in(td)
            found[idx] = {lab: tree.box(nd) for lab, nd in it.labels.items()}
        lab = int(label[k])
        if comp[k] == TRUTH_FALSE or lab == Region.UNDETERMINED:
            continue
        found[idx].setdefault(lab, corners[k][0])
        if len(found[idx]) > 1:
            (k1, b1), (k2, b2) = list(found[idx].items())[:2]
            it.result = witnessed_region(td.task, ch.c_exact[it.smp], td.contact_of(it),
                                         (b1, k1), (b2, k2), it.evaluated)


def motion_batch(td, ch, items, budget=DEFAULT_SPLIT_BUDGET) -> None:
    """The certified motion region of every item (``it.result``, a
    :class:`MotionRegion`), in ``td``'s arithmetic. An item left with ``it.undecided``
    boxes and no witness gets the −1 of :func:`undecided_reason`; a filter may re-run it
    in a finer arithmetic (a fresh item, same code)."""
    _levels(td, ch, items, budget)
    need = [it for it in items if len(it.labels) <= 1 and it.undecided]
    if need:
        _corner_witnesses(td, ch, need)
    for it in items:
        if it.result is not None:
            continue
        tree = it.tree_in(td)
        if len(it.labels) > 1:
            (k1, n1), (k2, n2) = list(it.labels.items())[:2]
            it.result = witnessed_region(td.task, ch.c_exact[it.smp], td.contact_of(it),
                                         (tree.box(n1), k1), (tree.box(n2), k2), it.evaluated)
        elif it.undecided:
            it.result = MotionRegion(Region.UNDETERMINED, undecided_reason(it.ill, it.evaluated),
                                     None, it.evaluated)
        elif not it.labels:
            # no sub-box admits the contact: the caller asked about an incompatible contact
            it.result = MotionRegion(Region.BREAK, NOT_OCCURRING, None, it.evaluated)
        else:
            (k,) = it.labels
            it.result = MotionRegion(Region(k), None, None, it.evaluated)


def motion_region(task, c, contact: BasicContact, v, *, budget: int = DEFAULT_SPLIT_BUDGET,
                  params: ParameterBox | None = None) -> MotionRegion:
    """Certified motion region of command ``v = (v_x, v_y, ω)`` (world frame, at the
    object's reference point) at measured configuration ``c = (x, y, θ)`` for ``contact``
    (:func:`motion_batch` for one item, exact rational intervals).

    Returns a :class:`MotionRegion`; see the module docstring for the guarantee.
    """
    v = _velocity(v)
    td = scene_data(task, ExactIntervals)
    ch = Samples(ExactIntervals, [(c, v)])
    kind, f_obj, o, g = td.item_of(contact)
    root = params or parameter_box(task, task.obstacle(contact.obstacle))
    it = Item(0, kind, f_obj, o, g, BisectionTree(root, ExactIntervals) if params else None)
    td.check_edges(np.array([kind]), np.array([f_obj]), np.array([g]))
    motion_batch(td, ch, [it], budget)
    return it.result


#: The reason of a 0 label for a contact that no sub-box admits.
NOT_OCCURRING = "the contact cannot occur at this configuration"


def witness_reason(k1: int, k2: int) -> str:
    """The reason of a −1 with a witness (shared by every backend)."""
    return (f"different parts of the uncertainty give different outcomes: {REGION_NAMES[k1]} "
            f"and {REGION_NAMES[k2]}")


def undecided_reason(ill_posed: bool, evaluated: int) -> str:
    """The reason of a −1 without a witness (shared by every backend)."""
    if ill_posed:
        return ("the contact may be ill-posed (mu |<N,T>| >= <N,N>): several contact modes "
                "can hold at once, or the bound could not be tightened")
    return (f"the bound could not be tightened within {evaluated} sub-boxes: the command "
            "lies on or near a region border under the uncertainty")


class _OccurrenceProof:
    """The deferred proof of :attr:`MotionRegion.occurs` (run on first access)."""

    __slots__ = ("task", "c", "contact", "boxes")

    def __init__(self, task, c, contact, boxes):
        self.task, self.c, self.contact, self.boxes = task, c, contact, boxes

    def __call__(self):
        found = []
        for box in self.boxes:
            r = prove_occurrence(self.task, self.c, self.contact, box)
            if r is None:
                return None
            found.append(r)
        return tuple(found)


def witnessed_region(task, c, contact, w1, w2, evaluated: int) -> MotionRegion:
    """The −1 for two witness boxes ``w1 = (box, k1)``, ``w2 = (box, k2)`` with certain
    labels k1 != k2 (shared by every backend). The proof that the contact occurs in both
    boxes (:attr:`MotionRegion.occurs`) runs when it is first asked for."""
    (b1, k1), (b2, k2) = w1, w2
    return MotionRegion(Region.UNDETERMINED, witness_reason(k1, k2), (w1, w2), evaluated,
                        _OccurrenceProof(task, c, contact, (b1, b2)))


