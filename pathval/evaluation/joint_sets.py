"""Sets of contacts that may act together, and what their joint motions allow.

Which contacts act together (sound, over-approximating): none when d is TRUE (with two or
more contacts that proves every pair apart: :func:`pathval.contacts.identification.distinguishable_samples`);
otherwise every subset of S with at least
two contacts is analysed (a larger one only when each of its smaller subsets occurs with a
certain joint motion: otherwise that subset already decides the class, or the larger one
cannot occur) unless the joint analysis proves that its contacts never occur at once (in every sub-box of the shared parameters some contact of the set is proven not to
occur; :func:`pathval.motion.joint.joint_batch`). Sets larger than
:data:`pathval.motion.joint.MAX_JOINT_SET`, and configurations with more than
:data:`MAX_CONTACTS_FOR_SETS` compatible contacts, are not analysed: their joint motion is
undetermined (so such a configuration is never certified compliant).

:func:`joint_groups` runs the analysis for a block of samples (in the certified mode the
sets the floats leave undetermined are re-run in exact rational intervals, through the
same code); :func:`joint_verdict` is the part of Configuration-Evaluation
(:func:`pathval.evaluation.evaluate.classify_configuration`) that reads the joint motions:

* a set that occurs allows FREE only when its certain modes are all break;
* it allows COMPLIANT only when its joint motion is certain and not jammed (the object
  certainly moves), and either it is carried by one contact, every other contact
  breaking (then the joint reaction is that contact's own reaction and that contact's
  error-corrective answer, whose configuration domain contains these realizations,
  applies), or the error-corrective test of the joint reaction is TRUE
  (:func:`pathval.motion.joint.joint_corrective`);
* it allows GUARDED only when it is certainly jammed (v = 0: the motion is blocked).

May use: :mod:`pathval.motion`, :mod:`pathval.contacts`, :mod:`pathval.evaluation.escalation`,
:mod:`exactgeo`.
"""

from __future__ import annotations

import itertools

from exactgeo import Truth

from ..contacts.mechanics import BREAK
from ..contacts.scene import Item
from ..motion.joint import DEFAULT_JOINT_BUDGET, JointResult, joint_batch
from .escalation import joint_needs_exact, rerun_exact

__all__ = ["MAX_CONTACTS_FOR_SETS", "joint_groups", "joint_verdict", "occurring"]

#: With more compatible contacts than this, the subsets are not enumerated.
MAX_CONTACTS_FOR_SETS = 4


def joint_groups(td, ch, items_of_sample, *, refine_exact: bool, T=1,
                 budget: int = DEFAULT_JOINT_BUDGET) -> list[tuple]:
    """For each sample s of the block, the tuple of :class:`JointResult` of every subset
    (>= 2 contacts) of its items ``items_of_sample[s]``. ``refine_exact``: re-run the
    undetermined sets in exact rational intervals. ``T``: the time of the joint
    error-corrective test (1 at a sample, 0 on a piece)."""
    out: list[list] = [[] for _ in items_of_sample]
    sizes: dict = {}
    for s, items in enumerate(items_of_sample):
        if len(items) < 2:
            continue
        if len(items) > MAX_CONTACTS_FOR_SETS:
            contacts = tuple(td.contact_of(it) for it in items)
            out[s].append(JointResult(contacts, True, None, None, None, None,
                                      f"{len(items)} compatible contacts: sets of more than "
                                      f"{MAX_CONTACTS_FOR_SETS} are not analysed", 0))
            continue
        for n in range(2, len(items) + 1):
            sizes.setdefault(n, []).extend((s, list(sub)) for sub in itertools.combinations(items, n))
    done: dict = {}  # (sample, frozenset of item ids) -> JointResult
    for n in sorted(sizes):
        groups = []
        for s, sub in sizes[n]:
            # a set can act together only if each of its smaller sets can; analyse it only
            # when every one of them occurs with a certain joint motion (otherwise the class
            # is already decided by that smaller set, or the set cannot occur at all)
            smaller = [done.get((s, frozenset(map(id, x)))) for x in itertools.combinations(sub, n - 1)]
            if n > 2 and not all(r is not None and r.occurs and r.certain for r in smaller):
                continue
            groups.append((s, sub))
        if not groups:
            continue
        res = _run(td, ch, groups, refine_exact, T, budget)
        for (s, sub), r in zip(groups, res):
            done[(s, frozenset(map(id, sub)))] = r
            out[s].append(r)
    return [tuple(x) for x in out]


def _run(td, ch, groups, refine_exact, T, budget):
    res = joint_batch(td, ch, groups, budget, T)
    if refine_exact and not td.cls.exact:
        redo = [k for k, r in enumerate(res) if joint_needs_exact(r)]

        def again(tdx, chx, pos):
            fresh = [(pos[groups[k][0]], [Item(pos[groups[k][0]], it.kind, it.f_obj, it.obs,
                                               it.g) for it in groups[k][1]]) for k in redo]
            for k, r in zip(redo, joint_batch(tdx, chx, fresh, budget, T)):
                res[k] = r

        rerun_exact(td, ch, [groups[k][0] for k in redo], again)
    return res


def occurring(joint) -> list[JointResult]:
    """The sets not proven unable to act together."""
    return [j for j in joint if j.occurs]


def joint_verdict(results, joint) -> dict:
    """What the joint motions of the sets that may occur allow: ``free``, ``compliant``,
    ``blocked`` (bools) and ``why`` (the first reason compliance fails, or None).
    ``results``: the per-contact :class:`~pathval.evaluation.evaluate.ContactResult`."""
    sets = occurring(joint)
    region = {r.contact: r.region.label for r in results}
    free = compliant = blocked = True
    why = None
    for j in sets:
        names = ", ".join(c.describe() for c in j.contacts)
        if j.modes is None:
            free = compliant = blocked = False
            why = why or f"joint motion of the contacts acting together ({names}) undetermined: {j.reason}"
            continue
        carrying = [c for c, m in zip(j.contacts, j.modes) if m != BREAK]
        if carrying:
            free = False
        if j.jammed is not True:
            blocked = False
        if j.jammed is True:
            compliant = False
            why = why or f"the contacts {names} jam together (joint motion v = 0, modes {list(j.modes)})"
        elif j.jammed is None and carrying:
            # Reached with certain modes only. With two or more carrying contacts the next
            # rule would refuse compliance too (the joint error-corrective test is not run
            # unless jammed is False). With one carrying contact the twist is never 0 in
            # fact: were it 0 in a realization, a breaking contact of the set could stick
            # there with zero force, so that assignment would not be proven inconsistent
            # and the modes would not be certain; jammed is then None only because the
            # twist's enclosure did not exclude 0 componentwise (precision), and this rule
            # keeps such a set from compliance, conservatively (test_joint_certified.py,
            # test_a_joint_motion_not_proven_nonzero_is_not_compliant).
            compliant = False
            why = why or f"the joint motion of {names} may be zero (jamming not excluded)"
        elif len(carrying) > 1 and j.corrective is not Truth.TRUE:
            compliant = False
            why = why or (f"the joint motion of {names} (modes {list(j.modes)}) is not "
                          f"error-corrective: {j.corrective_reason or 'not evaluated'}")
        elif carrying and region.get(carrying[0], 0) <= 0:
            compliant = False
            why = why or (f"the joint motion of {names} is carried by {carrying[0].describe()}, "
                          "which alone has no certain contact motion")
    return {"free": free, "compliant": compliant, "blocked": blocked, "why": why,
            "sets": len(sets)}
