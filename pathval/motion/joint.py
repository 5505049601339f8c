"""The joint motion of several simultaneous contacts, certified under uncertainty.

The exact joint solution of one realization is the tests' oracle
``tests/pathval/oracles/joint_exact.py`` (its docstring states the modes and the assignment
systems; it shares no code with this module). Here the same
conditions are written once over interval arrays (:mod:`exactgeo.arithmetics`), on the
enclosures of each contact's ``d`` and ``ν``, the friction interval and the command
(:func:`pathval.motion.joint_modes.joint_rule`). For each mode assignment α it answers, for
every realization in the
box, "consistent" (TRUE), "inconsistent" (FALSE) or undetermined:

* every contact breaks (no unknowns): ``N_i·v_c >= 0`` for each i;
* v = 0 forced: when some 3×3 minor of the constrained rows R is certainly non-zero (two
  sticking contacts at different points, a stick with a slide, ...), ``v = 0``; then a
  slide is inconsistent (``σ T·v > 0`` fails) and the sticks are consistent iff the target
  ``u = −M⁻¹ v_c`` lies in the sum of their friction cones: proven inside by a triple of
  cone generators with non-negative Cramer coefficients, proven outside by a separating
  plane through two generators (Farkas);
* otherwise, when the system ``G x = −h`` (at most 3 unknowns) has a determinant of
  certain sign, Cramer's rule: every condition of the module above multiplied by that
  sign and by ``det`` (``x_j det = det_j``, ``v det = det v_c + M W (det_j)``);
* anything else: undetermined.

The joint motion is **certain** only when exactly one assignment is TRUE and every other
is FALSE over the whole box (then each realization has exactly that solution, unique
twist, and no reaction of a non-breaking contact vanishes). ``jammed`` is TRUE when the
certain assignment forces v = 0 and the command is non-zero, FALSE when the certain
twist's enclosure excludes 0, undetermined otherwise.

:func:`joint_batch` evaluates sets of contacts of a block of samples over sub-boxes of the
shared parameters (the object's rotation error and the friction coefficient; the
obstacles' rotation errors stay whole): a sub-box where some contact of the set is proven
not to occur is discarded; a set discarded in every sub-box **cannot act together**
(proven). The answer holds when every other sub-box gives the same certain motion.
:func:`certified_joint_motion` is the scalar form (one configuration, exact intervals).

May use: :mod:`exactgeo`, :mod:`pathval.contacts`, :mod:`pathval.motion.joint_modes`,
:mod:`pathval.motion.corrective`, :mod:`pathval.motion.constrained`.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from exactgeo import ExactIntervals, Interval, Q, Truth
from exactgeo.floatintervals import TRUTH_FALSE, TRUTH_TRUE, TRUTH_UNDETERMINED

from ..contacts.enclosures import enclosures_at, parameter_box
from ..contacts.features import ParameterBox
from ..contacts.mechanics import BREAK, SLIDE_POS, STICK, contact_wrenches, dot3
from ..contacts.planar import inverse, rotate
from ..contacts.reactions import margin_formula, normal_pairing, quadratic_term, wrench
from ..contacts.refinement import joint_level_fits, level_fits, refine
from ..contacts.scene import BisectionTree, Item, Samples, box_bounds, scene_data
from .constrained import rigid_vertex_edge_set
from .corrective import JOINT_CONTACT, corrective_verdict
from .joint_modes import assignment_code, assignment_rows, cone_membership, cramer, joint_rule

__all__ = ["JointResult", "joint_rule", "assignment_code", "cone_membership", "joint_batch",
           "joint_corrective", "certified_joint_motion", "DEFAULT_JOINT_BUDGET", "MAX_JOINT_SET"]

#: Sub-boxes of the shared parameters a set of contacts may use.
DEFAULT_JOINT_BUDGET = 16
#: The largest set of contacts analysed jointly (4^k assignments).
MAX_JOINT_SET = 3


# --------------------------------------------------------------------------- over parameter boxes
@dataclass(frozen=True)
class JointResult:
    """The certified joint motion of a set of contacts at one configuration.

    ``occurs``: False when the contacts are proven never to act together (then nothing
    else matters); ``modes``: one mode name per contact when certain (else None);
    ``velocity``: the exact twist when it is the same for every realization (0 when
    jammed), else None; ``velocity_bounds``: ((lo, hi) × 3) enclosing the twist when the
    modes are certain; ``jammed``: True/False/None; ``reason`` why it is not certain;
    ``boxes``: sub-boxes evaluated."""

    contacts: tuple
    occurs: bool
    modes: tuple | None
    velocity: tuple | None
    velocity_bounds: tuple | None
    jammed: bool | None
    reason: str | None = None
    boxes: int = 0
    corrective: object = None  # Truth of the joint error-corrective test, None: not run
    corrective_reason: str | None = None

    @property
    def certain(self) -> bool:
        return self.occurs and self.modes is not None


def _split(box):
    """The halving rule of the shared sub-boxes ``(object rotation, μ)``: the rotation
    while it is at least a hundredth of the friction interval's width, else μ."""
    ob, mu = box
    if ob.width * 100 >= mu.width and ob.width > 0:
        m = ob.mid
        return [(Interval(ob.lo, m), mu), (Interval(m, ob.hi), mu)]
    if mu.width > 0:
        m = mu.mid
        return [(ob, Interval(mu.lo, m)), (ob, Interval(m, mu.hi))]
    return None


class _Group:
    """One set of contacts of one sample in the refinement driver
    (:func:`pathval.contacts.refinement.refine`): its tree of shared sub-boxes and what
    the sub-boxes showed."""

    __slots__ = ("smp", "items", "roots", "tree", "level", "evaluated", "undecided", "leaves",
                 "answers", "jams", "vel", "saw_t", "saw_f")

    def __init__(self, td, smp, items):
        task = td.task
        self.smp, self.items = smp, items
        self.roots = [parameter_box(task, task.obstacle(td.contact_of(it).obstacle))
                      for it in items]
        self.tree = BisectionTree((self.roots[0].obj_rot, self.roots[0].mu), None, _split)
        self.level, self.evaluated, self.undecided, self.leaves = [1], 0, [], []
        self.answers, self.jams, self.vel = set(), set(), []
        self.saw_t = self.saw_f = False


def _run_groups(groups, budget, evaluate_level, settle, stop, fits, exhausted):
    """The driver over groups: ``evaluate_level(group, boxes)`` gives one record per box
    (one batched call per group and level: a set's k contacts share each sub-box)."""

    def evaluate(flat, nodes):
        by = {}
        for g, nd in zip(flat, nodes):
            by.setdefault(id(g), (g, []))[1].append(nd)
        recs = {}
        for g, nds in by.values():
            for nd, rec in zip(nds, evaluate_level(g, [g.tree.box(nd) for nd in nds])):
                recs[(id(g), nd)] = rec
        return [recs[(id(g), nd)] for g, nd in zip(flat, nodes)]

    refine(groups, budget, evaluate, settle, tree_of=lambda g: g.tree, stop=stop,
           fits=fits, exhausted=exhausted)


def joint_batch(td, ch, groups, budget=DEFAULT_JOINT_BUDGET, T=None):
    """The certified joint motion of each group ``(sample index, [Item, ...])`` of the
    samples ``ch``, in ``td``'s arithmetic: a list of :class:`JointResult` (module
    docstring). Groups larger than :data:`MAX_JOINT_SET` are not analysed (undetermined,
    assumed to occur). ``T`` (1: one step, 0: continuous; None: not run): the joint
    error-corrective test (:func:`joint_corrective`) of a certain motion that moves and is
    carried by several contacts."""
    run = [_Group(td, smp, items) for smp, items in groups if len(items) <= MAX_JOINT_SET]

    def evaluate_level(g, level):
        k, L = len(g.items), len(level)
        G, smps = _level_enclosures(td, ch, g.smp, g.items, g.roots, level, "motion")
        comp = G.compatible()
        sel = lambda x: [x[np.arange(L) * k + i] for i in range(k)]  # noqa: E731
        dx, dy, nx, ny = (sel(getattr(G, nm)) for nm in ("dx", "dy", "nux", "nuy"))
        vv = tuple(x[np.arange(L) * k] for x in ch.velocities(smps))
        _, modes, jammed, vel, _ = joint_rule(
            [(dx[i], dy[i], nx[i], ny[i]) for i in range(k)], vv, td.b, td.bt,
            G.mu[np.arange(L) * k], td.inv_L2)
        # some contact of the set cannot occur in the sub-box: discarded
        return [(any(comp[j * k + i] == TRUTH_FALSE for i in range(k)), modes[j],
                 int(jammed[j]), vel, j) for j in range(L)]

    def settle(g, nd, rec):
        excluded, modes, jam, vel, j = rec
        if excluded:
            return False
        if modes is None:
            return True
        g.answers.add(modes)
        g.jams.add(jam)
        _hull_into(g.vel, [vel[c].interval_at(j) for c in range(3)])
        return False

    _run_groups(run, budget, evaluate_level, settle, lambda g: len(g.answers) > 1,
                joint_level_fits, lambda g, pending: g.answers.add(None))
    done = iter(run)
    out = []
    for smp, items in groups:
        contacts = tuple(td.contact_of(it) for it in items)
        if len(items) > MAX_JOINT_SET:
            out.append(JointResult(contacts, True, None, None, None, None,
                                   f"{len(items)} contacts at once: more than {MAX_JOINT_SET} "
                                   "are not analysed jointly", 0))
            continue
        g = next(done)
        out.append(_result(contacts, g.answers, g.jams, g.vel, g.evaluated, ch.v_exact[smp]))
    if T is not None:
        _with_corrective(td, ch, groups, out, T, budget)
    return out


def _with_corrective(td, ch, groups, out, T, budget):
    """Add the joint error-corrective answer to every certain result that moves and is
    carried by several contacts (in place)."""
    for k, ((smp, items), r) in enumerate(zip(groups, out)):
        if r.certain and r.jammed is False and sum(m != BREAK for m in r.modes) > 1:
            value, why = joint_corrective(td, ch, smp, items, r.modes, T, budget)
            out[k] = JointResult(*[getattr(r, f) for f in (
                "contacts", "occurs", "modes", "velocity", "velocity_bounds", "jammed",
                "reason", "boxes")], value, why)


def _hull_into(acc, ivs):
    if not acc:
        acc.extend(ivs)
    else:
        for c in range(3):
            acc[c] = acc[c].hull(ivs[c]) if acc[c] is not None and ivs[c] is not None else None


def _result(contacts, answers, jams, vel_hull, evaluated, v_c):
    if not answers:
        return JointResult(contacts, False, None, None, None, None,
                           "the contacts cannot act together (proven)", evaluated)
    if None in answers:
        return JointResult(contacts, True, None, None, None, None,
                           "the joint motion could not be determined within "
                           f"{evaluated} sub-boxes (several modes may hold, or the bound "
                           "could not be tightened)", evaluated)
    if len(answers) > 1:
        return JointResult(contacts, True, None, None, None, None,
                           "different parts of the uncertainty give different joint motions",
                           evaluated)
    (modes,) = answers
    # jammed only when every sub-box says so (likewise not jammed)
    jammed = {TRUTH_TRUE: True, TRUTH_FALSE: False}.get(jams.pop()) if len(jams) == 1 else None
    if all(m == BREAK for m in modes):
        velocity = tuple(v_c)
    elif jammed:
        velocity = (Q(0), Q(0), Q(0))
    else:
        velocity = None
    bounds = tuple((iv.lo, iv.hi) for iv in vel_hull) if vel_hull and None not in vel_hull else None
    return JointResult(contacts, True, tuple(modes), velocity, bounds, jammed, None, evaluated)


def joint_corrective(td, ch, smp, items, modes, T, budget=DEFAULT_JOINT_BUDGET):
    """The error-corrective test of the paper (§3.3) on a joint reaction:
    ``E = 2 Δ·w_R + T w_Rᵀ B⁻¹ w_R`` (:func:`pathval.contacts.reactions.margin_formula`)
    with ``w_R = Σ w_i`` the reactions of the certain modes ``modes`` (Cramer's solution
    of their assignment system, in the obstacle's frame) and ``Δ·w_i = f_n (N_i·Δ) +
    f_t (T_i·Δ)`` from each contact's enclosures of ``N_i·Δ`` and ``T_i·Δ``, as the
    one-contact test does. Run only when every contact is on the same obstacle or no
    obstacle has a placement error (one configuration error Δ for all). ``(Truth, reason)``:
    TRUE when E <= 0 is proven in every sub-box where the set may occur
    (:func:`pathval.motion.corrective.corrective_verdict`); with the test of
    constrained motion, also by :func:`pathval.motion.constrained.rigid_vertex_edge_set`."""
    task = td.task
    contacts = [td.contact_of(it) for it in items]
    if getattr(task, "corrective", "paper") == "constrained" and \
            rigid_vertex_edge_set(task, contacts, modes):
        return Truth.TRUE, None  # the constrained test: D = 0 exactly
    obs = {it.obs for it in items}
    if len(obs) > 1 and any(ob.placement.x or ob.placement.y or ob.placement.theta
                            for ob in task.obstacles):
        return Truth.UNDETERMINED, ("the error-corrective test of a joint reaction on several "
                                    "obstacles with placement errors is not implemented")
    g = _Group(td, smp, items)

    def evaluate_level(g, level):
        k, L = len(items), len(level)
        G, smps = _level_enclosures(td, ch, smp, items, g.roots, level, "corrective")
        comp = G.compatible()
        pos = _joint_margin(td, G, ch.velocities(smps), modes, k, L, T).is_positive()
        return [(any(comp[j * k + i] == TRUTH_FALSE for i in range(k)), pos[j], None, j)
                for j in range(L)]

    def settle(g, nd, rec):
        excluded, pos, _, _ = rec
        if excluded:
            return False
        g.saw_t = g.saw_t or pos == TRUTH_FALSE
        g.saw_f = g.saw_f or pos == TRUTH_TRUE
        return pos == TRUTH_UNDETERMINED

    _run_groups([g], budget, evaluate_level, settle, lambda g: g.saw_t and g.saw_f,
                level_fits, None)
    r = corrective_verdict(g.saw_t, g.saw_f, bool(g.undecided), None, JOINT_CONTACT)
    return r.value, r.reason


def _joint_margin(td, G, v, modes, k, L, step):
    """E of the joint reaction for L sub-boxes (items ordered box-major, k per box)."""
    idx = [np.arange(L) * k + i for i in range(k)]
    vx, vy, w = (x[idx[0]] for x in v)
    C, dl = [], []
    for i in range(k):
        I = idx[i]
        rot = (G.rot_obs[0][I], G.rot_obs[1][I])
        vrx, vry = rotate(inverse(rot), vx, vy)
        C.append(contact_wrenches(G.drx[I], G.dry[I], G.nrx[I], G.nry[I]))
        dl.append((normal_pairing(G.gap_c[I], G.curv[I]),
                   dot3(C[-1][1], (G.dtx[I], G.dty[I], G.dth[I]))))
    mu = G.mu[idx[0]]
    W, R, owners = assignment_rows(C, modes, mu)
    _, det, Dj = cramer(W, R, (vrx, vry, w), td.inv_L2)
    b = td.b
    zero = vx * 0
    pairing = zero
    wr = [zero, zero, zero]
    for i, (N, Tt) in enumerate(C):
        if modes[i] == BREAK:
            continue
        fn, ft = _det_forces(Dj, owners, modes, mu, i)
        fn, ft = (b * fn / det).rounded(80), (b * ft / det).rounded(80)
        pairing = pairing + fn * dl[i][0] + ft * dl[i][1]
        wr = [a + x for a, x in zip(wr, wrench(fn, ft, N, Tt))]
    return margin_formula(pairing, quadratic_term(wr, b, td.bt), step).rounded(80)


def _det_forces(Dj, owners, modes, mu, i):
    """``(det·F_n, det·F_t)`` of contact i of the Cramer solution (F = w/b; a slide's
    F_t = −σμF_n)."""
    fn = Dj[owners.index((i, "n"))]
    if modes[i] == STICK:
        return fn, Dj[owners.index((i, "t"))]
    s = 1 if modes[i] == SLIDE_POS else -1
    return fn, -(mu * fn)._scale(s)


def _level_enclosures(td, ch, smp, items, roots, level, need):
    """The enclosures of every contact of ``items`` (sample ``smp``) over each shared
    sub-box ``(object rotation, μ)`` of a bisection ``level``, flattened level-major
    (sub-box l, contact i at row ``l·k + i``), with their samples."""
    flat, bounds = [], []
    for ob, mu in level:
        for it, root in zip(items, roots):
            flat.append(Item(smp, it.kind, it.f_obj, it.obs, it.g))
            bounds.append(box_bounds(td.cls, ParameterBox(ob, root.obs_rot, mu)))
    return enclosures_at(td, ch, flat, bounds, need=need)


def certified_joint_motion(task, c, contacts, v, *, budget: int = DEFAULT_JOINT_BUDGET,
                           T=1) -> JointResult:
    """The certified joint motion of the basic contacts ``contacts`` (acting together) at
    measured configuration ``c`` for command ``v`` (:func:`joint_batch` for one group,
    exact rational intervals; ``T``: the error-corrective test's time, None: not run)."""
    v = tuple(Q(x) for x in v)
    td = scene_data(task, ExactIntervals)
    ch = Samples(ExactIntervals, [(c, v)])
    items = []
    for ct in contacts:
        kind, f_obj, o, g = td.item_of(ct)
        td.check_edges(np.array([kind]), np.array([f_obj]), np.array([g]))
        items.append(Item(0, kind, f_obj, o, g))
    (r,) = joint_batch(td, ch, [(0, items)], budget, T)
    return r

