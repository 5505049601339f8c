"""The joint motion of several simultaneous contacts, certified under uncertainty.

The exact joint solution of one realization is :func:`pathval.contacts.joint.joint_motion`
(its module docstring states the modes and the assignment systems). Here the same
conditions are written once over interval arrays (:mod:`exactgeo.arithmetics`), on the
enclosures of each contact's ``d`` and ``ν``, the friction interval and the command
(:func:`joint_rule`). For each mode assignment α it answers, for every realization in the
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

May use: :mod:`exactgeo`, :mod:`pathval.contacts`.
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass

import numpy as np

from exactgeo import ExactIntervals, Interval, Q, Truth
from exactgeo.floatintervals import (TRUTH_FALSE, TRUTH_TRUE, TRUTH_UNDETERMINED, truth_and,
                                     truth_or)

from ..contacts.enclosures import enclosures_at, parameter_box
from ..contacts.features import ParameterBox
from ..contacts.mechanics import BREAK, MODES, SLIDE_POS, STICK, contact_wrenches, dot3
from ..contacts.planar import inverse, rotate
from ..contacts.reactions import margin_formula, normal_pairing, quadratic_term, wrench
from ..contacts.refinement import joint_level_fits, level_fits, refine
from ..contacts.scene import BisectionTree, Item, Samples, box_bounds, scene_data
from .constrained import rigid_vertex_edge_set
from .corrective import JOINT_CONTACT, corrective_verdict

__all__ = ["JointResult", "joint_rule", "assignment_code", "cone_membership", "joint_batch",
           "joint_corrective", "certified_joint_motion", "DEFAULT_JOINT_BUDGET", "MAX_JOINT_SET"]

#: Sub-boxes of the shared parameters a set of contacts may use.
DEFAULT_JOINT_BUDGET = 16
#: The largest set of contacts analysed jointly (4^k assignments).
MAX_JOINT_SET = 3


def _det2(a, b, c, d):
    return a * d - b * c


def _det3(r0, r1, r2):
    return (r0[0] * _det2(r1[1], r1[2], r2[1], r2[2]) - r0[1] * _det2(r1[0], r1[2], r2[0], r2[2])
            + r0[2] * _det2(r1[0], r1[1], r2[0], r2[1]))


def _det(G):
    m = len(G)
    if m == 1:
        return G[0][0]
    if m == 2:
        return _det2(G[0][0], G[0][1], G[1][0], G[1][1])
    return _det3(G[0], G[1], G[2])


def _nonzero(x):
    return truth_or(x.is_positive(), (-x).is_positive())


def cone_membership(gens, u):
    """Kleene codes: ``u`` in the cone of the generators ``gens`` (3-tuples of interval
    arrays) for every realization (TRUE), for none (FALSE), or undetermined. TRUE is
    proven by a triple with certain non-negative Cramer coefficients, FALSE by a plane
    through two generators that certainly separates u from all the others."""
    K = u[0].shape[0]
    inside = np.full(K, TRUTH_FALSE, dtype=np.int8)
    outside = np.full(K, TRUTH_FALSE, dtype=np.int8)
    for a, b, c in itertools.combinations(range(len(gens)), 3):
        ea, eb, ec = gens[a], gens[b], gens[c]
        D = _det3(ea, eb, ec)
        lam = (_det3(u, eb, ec), _det3(ea, u, ec), _det3(ea, eb, u))
        for s in (1, -1):
            ok = (D._scale(s)).is_positive()
            for x in lam:
                ok = truth_and(ok, x._scale(s).is_nonnegative())
            inside = truth_or(inside, ok)
    # facets: a pair whose plane has every other generator strictly on one side; u is
    # inside when every pair is certainly a facet or certainly not one and u is on the
    # inner side of every facet (robust where u lies on a diagonal plane of the cone)
    facets_ok = np.full(K, TRUTH_TRUE, dtype=np.int8)
    for a, b in itertools.combinations(range(len(gens)), 2):
        side_u = _det3(gens[a], gens[b], u)
        others = [_det3(gens[a], gens[b], gens[c]) for c in range(len(gens)) if c not in (a, b)]
        pos = np.full(K, TRUTH_TRUE, dtype=np.int8)
        neg = np.full(K, TRUTH_TRUE, dtype=np.int8)
        mixed = np.full(K, TRUTH_FALSE, dtype=np.int8)
        anyp = np.full(K, TRUTH_FALSE, dtype=np.int8)
        anyn = np.full(K, TRUTH_FALSE, dtype=np.int8)
        for x in others:
            pos = truth_and(pos, x.is_positive())
            neg = truth_and(neg, (-x).is_positive())
            anyp = truth_or(anyp, x.is_positive())
            anyn = truth_or(anyn, (-x).is_positive())
        mixed = truth_and(anyp, anyn)
        ok = np.where(mixed == TRUTH_TRUE, TRUTH_TRUE,
                      np.where(pos == TRUTH_TRUE, side_u.is_nonnegative(),
                               np.where(neg == TRUTH_TRUE, (-side_u).is_nonnegative(),
                                        TRUTH_UNDETERMINED))).astype(np.int8)
        facets_ok = truth_and(facets_ok, np.where(ok == TRUTH_TRUE, TRUTH_TRUE,
                                                  TRUTH_UNDETERMINED).astype(np.int8))
        for s in (1, -1):
            sep = side_u._scale(-s).is_positive()  # y·u < 0
            for x in others:
                sep = truth_and(sep, x._scale(s).is_nonnegative())
            outside = truth_or(outside, sep)
    inside = truth_or(inside, facets_ok)
    return np.where(inside == TRUTH_TRUE, TRUTH_TRUE,
                    np.where(outside == TRUTH_TRUE, TRUTH_FALSE, TRUTH_UNDETERMINED)).astype(np.int8)


def assignment_code(C, v, il2, mu, alpha, zero):
    """The Kleene code of one mode assignment ``alpha`` (mode names) over interval arrays
    (module docstring), with ``(forced_zero, det, vdet)``: where v = 0 is forced, and
    otherwise the determinant and ``det·v`` of the Cramer solution (None when not used).
    ``C``: per contact ``(N, T)``; ``v``: the command; ``il2 = b/b_θ``; ``zero``: an array
    of zeros of the arithmetic (shape K)."""
    K = v[0].shape[0]
    W, R, owners = _assignment_rows(C, alpha, mu)
    m = len(W)
    if m == 0:
        code = np.full(K, TRUTH_TRUE, dtype=np.int8)
        for N, _ in C:
            code = truth_and(code, dot3(N, v).is_nonnegative())
        return code, np.zeros(K, dtype=bool), None, None
    forced = np.full(K, TRUTH_FALSE, dtype=np.int8)
    if m >= 3:
        for rows in itertools.combinations(R, 3):
            forced = truth_or(forced, _nonzero(_det3(*rows)))
    forced = forced == TRUTH_TRUE
    code = np.full(K, TRUTH_UNDETERMINED, dtype=np.int8)
    if forced.any():
        if any(md not in (BREAK, STICK) for md in alpha):
            c1 = np.full(K, TRUTH_FALSE, dtype=np.int8)
        else:
            gens = [tuple(n + (mu * t)._scale(s) for n, t in zip(N, T))
                    for (N, T), md in zip(C, alpha) if md == STICK for s in (1, -1)]
            u = (-v[0], -v[1], -(v[2] / il2))
            c1 = cone_membership(gens, u)
        code = np.where(forced, c1, code)
    det = vdet = None
    if m <= 3:
        MW, det, Dj = _cramer(W, R, v, il2)
        vdet = tuple((det * v[c] + _sum(MW[j][c] * Dj[j] for j in range(m))).rounded(80)
                     for c in range(3))
        per_sign = []
        for s in (1, -1):
            ok = np.full(K, TRUTH_TRUE, dtype=np.int8)
            for i, ((N, T), md) in enumerate(zip(C, alpha)):
                if md == BREAK:
                    ok = truth_and(ok, dot3(N, vdet)._scale(s).is_nonnegative())
                    continue
                dn = Dj[owners.index((i, "n"))]._scale(s)
                ok = truth_and(ok, dn.is_nonnegative())
                if md == STICK:
                    dt = Dj[owners.index((i, "t"))]._scale(s)
                    ok = truth_and(ok, (mu * dn - dt).is_nonnegative(), (mu * dn + dt).is_nonnegative())
                else:
                    sg = s if md == SLIDE_POS else -s
                    ok = truth_and(ok, dot3(T, vdet)._scale(sg).is_positive())
            per_sign.append(ok)
        pos, neg = det.is_positive() == TRUTH_TRUE, (-det).is_positive() == TRUTH_TRUE
        c2 = np.where(pos, per_sign[0], np.where(neg, per_sign[1], TRUTH_UNDETERMINED))
        c2 = np.where(_slides_contradict(C, alpha), TRUTH_FALSE, c2)
        code = np.where(forced, code, c2).astype(np.int8)
    return code, forced, det, vdet


def _assignment_rows(C, alpha, mu):
    """The reaction generators ``W``, the constrained rows ``R`` and their owners
    ``(contact, "n" | "t")`` of the mode assignment ``alpha``: a stick contributes N and T
    to both, a slide its friction cone's edge ``N − σμT`` (σ = +1 for slide+) to W and N
    to R, a break nothing (``C``: per contact ``(N, T)``; ``mu``: the friction array)."""
    W, R, owners = [], [], []
    for i, ((N, T), md) in enumerate(zip(C, alpha)):
        if md == BREAK:
            continue
        if md == STICK:
            W += [N, T]
            R += [N, T]
            owners += [(i, "n"), (i, "t")]
        else:
            mt = [mu * t for t in T]
            W.append(tuple(n - x for n, x in zip(N, mt)) if md == SLIDE_POS
                     else tuple(n + x for n, x in zip(N, mt)))
            R.append(N)
            owners.append((i, "n"))
    return W, R, owners


def _cramer(W, R, v, il2):
    """The system ``G x = −h`` of an assignment, ``G = R M W``, ``h = R v``,
    ``M = diag(1, 1, b/b_θ)``, solved by Cramer's rule: ``(M W, det G, [det G_j])`` (x_j
    det G = det G_j, G_j: column j replaced by −h)."""
    m = len(W)
    MW = [(w[0], w[1], w[2] * il2) for w in W]
    G = [[dot3(r, mw) for mw in MW] for r in R]
    h = [dot3(r, v) for r in R]
    det = _det(G).rounded(80)
    Dj = [_det([[(-h[r]) if c == j else G[r][c] for c in range(m)] for r in range(m)]).rounded(80)
          for j in range(m)]
    return MW, det, Dj


def _slides_contradict(C, alpha):
    """Two sliding contacts and nothing else: N_1·v = N_2·v = 0 and σ_i T_i·v > 0 are
    contradictory when the linear relation c_1 T_1 + c_2 T_2 + c_3 N_1 + c_4 N_2 = 0 of the
    four vectors of R³ (c_1 = det[T_2, N_1, N_2], c_2 = −det[T_1, N_1, N_2]) has σ_1 c_1
    and σ_2 c_2 certainly non-negative and one certainly positive (then
    σ_1 c_1 (σ_1 T_1·v) + σ_2 c_2 (σ_2 T_2·v) = 0 cannot hold with both rates > 0;
    proofs/joint_modes.py). Bool per item (True: proven inconsistent)."""
    sl = [i for i, m in enumerate(alpha) if m != BREAK]
    if len(alpha) != 2 or len(sl) != 2 or any(m == STICK for m in alpha):
        return False
    (N1, T1), (N2, T2) = C
    s1 = 1 if alpha[0] == SLIDE_POS else -1
    s2 = 1 if alpha[1] == SLIDE_POS else -1
    c1 = _det3(T2, N1, N2)._scale(s1)
    c2 = (-_det3(T1, N1, N2))._scale(s2)
    out = np.zeros(c1.shape[0], dtype=bool)
    for g in (1, -1):
        a, b = c1._scale(g), c2._scale(g)
        nn = truth_and(a.is_nonnegative(), b.is_nonnegative())
        p = truth_or(a.is_positive(), b.is_positive())
        out |= truth_and(nn, p) == TRUTH_TRUE
    return out


def _sum(terms):
    terms = list(terms)
    out = terms[0]
    for t in terms[1:]:
        out = out + t
    return out


def joint_rule(contacts, v, b, b_theta, mu, il2=None):
    """The certified joint motion of one set of k contacts over interval arrays (shape K):
    ``contacts`` one ``(dx, dy, nx, ny)`` per contact. Returns ``(which, modes, jammed,
    velocity, codes)``: the index of the certain assignment (−1 none), the mode names
    (None where not certain) per item, jammed Kleene codes, the twist enclosure of the
    certain assignment ((3,) arrays; meaningless where not certain) and the (4^k, K)
    assignment codes."""
    il2 = b / b_theta if il2 is None else il2
    C = [contact_wrenches(*c) for c in contacts]
    k = len(C)
    K = v[0].shape[0]
    zero = v[0] * 0
    alphas = list(itertools.product(MODES, repeat=k))
    codes, forced, vel = [], [], []
    open_ = np.zeros(K, dtype=np.int64)  # assignments not proven inconsistent, per item
    for alpha in alphas:
        if (open_ >= 2).all():  # no item can be certain any more: the rest is not needed
            codes.append(np.full(K, TRUTH_UNDETERMINED, dtype=np.int8))
            forced.append(np.zeros(K, dtype=bool))
            vel.append((zero, zero, zero))
            continue
        code, fz, det, vdet = assignment_code(C, v, il2, mu, alpha, zero)
        open_ += code != TRUTH_FALSE
        codes.append(code)
        forced.append(fz)
        if det is None:  # every contact breaks (v = v_c), or only the v = 0 branch applies
            vel.append(tuple(v) if all(m == BREAK for m in alpha) else (zero, zero, zero))
        else:
            vel.append(tuple(x / det for x in vdet))
    V = np.stack(codes)
    certain = ((V == TRUTH_TRUE).sum(axis=0) == 1) & ((V == TRUTH_FALSE).sum(axis=0) == len(alphas) - 1)
    which = np.where(certain, np.argmax(V == TRUTH_TRUE, axis=0), -1)
    modes = [alphas[w] if w >= 0 else None for w in which.tolist()]
    jammed = np.full(K, TRUTH_UNDETERMINED, dtype=np.int8)
    cls = type(v[0])
    vel_out = (zero, zero, zero)
    commanded = truth_or(*(_nonzero(x) for x in v))
    for w in sorted(set(which.tolist()) - {-1}):
        sel = which == w
        vw = tuple(cls.where(forced[w], zero, vel[w][c]) for c in range(3))
        vel_out = tuple(cls.where(sel, vw[c], vel_out[c]) for c in range(3))
        moving = truth_or(*(_nonzero(x) for x in vw))
        jam_w = np.where(forced[w], commanded,
                         np.where(moving == TRUTH_TRUE, TRUTH_FALSE, TRUTH_UNDETERMINED))
        jammed = np.where(sel, jam_w, jammed).astype(np.int8)
    return which, modes, jammed, vel_out, V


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


def _joint_margin(td, G, v, modes, k, L, T):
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
    W, R, owners = _assignment_rows(C, modes, mu)
    _, det, Dj = _cramer(W, R, (vrx, vry, w), td.inv_L2)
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
    return margin_formula(pairing, quadratic_term(wr, b, td.bt), T).rounded(80)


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

