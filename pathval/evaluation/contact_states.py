"""Is the contact state identified by the sensed force? (issue 11: guarded jams.)

With several contacts in S that may act together, d (:func:`pathval.contacts.identification.distinguishable_samples`)
is FALSE: it means "every two contacts of S are proven apart", which a jam contradicts. The
question the guarded class needs is different: can the sensed configuration and force tell
*which contact state* occurs? (``docs/model.md``, "Configuration evaluation".)

**States.** A realization at the sample is in one contact state: the set of contacts of S
that carry a reaction. The states that may occur are enumerated soundly from what the
evaluation already proved:

* each contact c of S alone (every other contact of S not touching): its one-contact
  solution, whose motion region is certain (label 0: c breaks, state ∅; labels 1..6: c
  carries, state {c}); its reaction lies in the sensed force domain of
  :func:`pathval.contacts.forces.reaction_enclosures` (0 when it breaks);
* each set J of two or more contacts not proven unable to act together (the sets of
  :func:`pathval.evaluation.joint_sets.joint_groups`) with a certain joint motion: the
  state is its non-breaking contacts; the total reaction is ``Σ w_i = B (v − v_c)``
  (the damping law), enclosed by the certain twist's bounds; for a jammed set (v = 0)
  it is the single wrench ``−B v_c``.

Any other realization is one of these (a set proven not to act together has no
realization; sets too large to analyse, and sets whose motion is not certain, make the
answer FALSE). A realization that touches nothing is not a hypothesis here, as for one
contact (the paper's identification concerns configurations in contact).

**Identified** (:func:`states_identified`): every two states that may occur with
*different* contact sets have sensed force domains, widened by the sensor bound e
(``|f_x|, |f_y| <= e_force``, ``|τ| <= e_torque``), certainly disjoint: some component of
their enclosures apart by more than twice its bound. Then a sensed wrench within e of the
actual reaction is within e of the reaction of one state only, so the sensed force names
the state. One exception: two *settled* states need not be told apart, a settled state
being a contact alone whose one-contact motion is certified by itself (region 0, it
breaks; or region 1..4 with Error-Corrective TRUE): whichever of them occurs, its motion is
certified, and every other state (a jam, a contact sticking alone, a motion not certified)
is still told apart from each of them. The configuration is no help between these states
(every contact of S is compatible with the sensed configuration, and a state "c alone"
cannot be excluded next to "{c, c'}": touching is an equality in the uncertainty). The
skips do not depend on e and a smaller e keeps every separation, so a better sensor can
only make the answer TRUE more often. Anything not proven: FALSE. A contact sticking alone
and a jammed set both sense ``−B v_c``: never identified apart.

Exact (fmpq) on the bounds: the sensed force domains of the lone contacts are computed in
the block's arithmetic (:func:`lone_reactions`, outward-rounded, converted exactly).

May use: :mod:`pathval.motion`, :mod:`pathval.contacts`, :mod:`exactgeo`.
"""

from __future__ import annotations

import itertools

import numpy as np
from exactgeo import Truth
from flint import fmpq

from ..contacts.enclosures import contact_enclosures
from ..contacts.forces import reaction_enclosures
from ..contacts.mechanics import BREAK, Region
from ..contacts.scene import item_arrays, params_of

__all__ = ["lone_reactions", "joint_reaction", "states_identified", "identified_samples"]


def lone_reactions(td, ch, items) -> list:
    """For each :class:`~pathval.contacts.scene.Item` (a contact of a sample of ``ch``):
    exact bounds ``((lo, hi) × 3)`` (fmpq, world axes, τ about the reference point) enclosing
    the reaction of its one-contact solution under the sample's command over every
    realization of its root parameter box, or None when the mode is not certain over the box.
    Certified in ``td``'s arithmetic."""
    if not items:
        return []
    smp = np.array([it.smp for it in items], dtype=np.int64)
    its = item_arrays(items)
    roots = [it.tree_in(td).bounds(1) for it in items]
    params = params_of(td.cls, roots)
    G = contact_enclosures(td, ch.poses(smp), its, params, need="motion")
    w, known = reaction_enclosures(td, G, ch.velocities(smp))
    out = []
    for k in range(len(items)):
        ivs = [w[i].interval_at(k) for i in range(3)] if known[k] else None
        out.append(None if ivs is None or None in ivs else
                   tuple((fmpq(iv.lo), fmpq(iv.hi)) for iv in ivs))
    return out


def joint_reaction(j, v_c, b, b_theta):
    """Exact bounds ``((lo, hi) × 3)`` of the total reaction ``B (v − v_c)`` of the
    certain joint motion of :class:`~pathval.motion.joint.JointResult` ``j`` (a point
    ``−B v_c`` when jammed), or None when its motion is not certain."""
    if not j.certain:
        return None
    B = (fmpq(b), fmpq(b), fmpq(b_theta))
    v_c = tuple(fmpq(x) for x in v_c)
    if j.jammed is True:
        return tuple((-B[i] * v_c[i], -B[i] * v_c[i]) for i in range(3))
    if j.velocity is not None:
        return tuple((B[i] * (fmpq(j.velocity[i]) - v_c[i]),) * 2 for i in range(3))
    if j.velocity_bounds is None:
        return None
    return tuple((B[i] * (fmpq(lo) - v_c[i]), B[i] * (fmpq(hi) - v_c[i]))
                 for i, (lo, hi) in enumerate(j.velocity_bounds))


def _apart(fa, fb, e) -> bool:
    return any(fa[i][0] - fb[i][1] > 2 * e[i] or fb[i][0] - fa[i][1] > 2 * e[i]
               for i in range(3))


def states_identified(results, lone, joint, v_c, b, b_theta, e_force, e_torque):
    """``(identified, why)``: is the contact state identified by the sensed force (module
    docstring)? ``results``: the per-contact
    :class:`~pathval.evaluation.evaluate.ContactResult` of S; ``lone``: {contact: bounds or
    None} (:func:`lone_reactions`); ``joint``: the :class:`~pathval.motion.joint.JointResult`
    of every analysed set; ``v_c`` the command; ``b``, ``b_theta`` the damping; ``e_force``,
    ``e_torque`` the sensor bound. ``why``: the first reason it is not, else None."""
    e = (fmpq(e_force), fmpq(e_force), fmpq(e_torque))
    states = []  # (contact set carrying, force bounds, settled, description)
    for r in results:
        c = r.contact
        f = lone.get(c)
        if r.region.label == Region.UNDETERMINED or f is None:
            return False, f"the sensed force of {c.describe()} alone is not certain"
        settled = r.region.label == Region.BREAK or (1 <= r.region.label <= 4 and r.corrective is not None
                                          and r.corrective.value is Truth.TRUE)
        states.append((frozenset() if r.region.label == Region.BREAK else frozenset([c]), f, settled,
                       f"{c.describe()} alone"))
    for j in joint:
        if not j.occurs:
            continue
        names = ", ".join(c.describe() for c in j.contacts)
        f = joint_reaction(j, v_c, b, b_theta)
        if f is None:
            return False, f"the joint motion of {names} is not certain"
        states.append((frozenset(c for c, m in zip(j.contacts, j.modes) if m != BREAK), f,
                       False, f"{names} together"))
    for (ka, fa, sa, na), (kb, fb, sb, nb) in itertools.combinations(states, 2):
        if ka != kb and not (sa and sb) and not _apart(fa, fb, e):
            return False, (f"the sensed forces of {na} and of {nb} are not certainly apart "
                           "by more than the sensor bound")
    return True, None


def identified_samples(td, ch, by_sample, per, joint) -> list:
    """Per sample of the block ``ch``: None when ``by_sample[s]`` (the items of S, listed
    only when S has several contacts and d is FALSE) is empty, else ``(bool, why)`` of
    :func:`states_identified` with ``per[s]`` (ContactResults) and ``joint[s]``."""
    flat = [it for its in by_sample for it in its]
    lone = [{} for _ in by_sample]
    for it, f in zip(flat, lone_reactions(td, ch, flat)):
        lone[it.smp][td.contact_of(it)] = f
    cf, fs = td.task.control, td.task.uncertainty.force_sensor
    return [states_identified(per[s], lone[s], joint[s], ch.v_exact[s], cf.b, cf.b_theta,
                              fs.force, fs.torque) if its else None
            for s, its in enumerate(by_sample)]
