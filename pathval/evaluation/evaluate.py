"""Configuration-Evaluation and Path-Evaluation (paper §3.1, §3.3).

Reading of the pseudo-code (``docs/model.md``, "Configuration evaluation"), independent of
the order of S:

1. S empty: FREE when the collision status is "free", COLLIDING when every realization
   overlaps an obstacle, AMBIGUOUS when an overlap can neither be excluded nor proven.
2. Contacts that the command breaks (region 0) impose nothing. Let M be the others.
   M empty: FREE (the literal text says FREE only for k = 1; with every compatible contact
   broken the command never moves in contact, the §3.1 intent).
3. Motion-feasible: either M has one contact with region 1..6, or M has several contacts
   all with the same region 1..4 (the pseudo-code admits sticking regions 5, 6 only when a
   single contact is involved), and Error-Corrective is TRUE (certified) at each of them
   that can act alone (:mod:`pathval.evaluation.partners`),
   **and** every set of two or more contacts that may act together has a certain joint
   motion that allows it (:mod:`pathval.evaluation.joint_sets`: not jammed, carried by at
   most one contact). Then COMPLIANT (FREE when M is empty and every such set breaks).
4. Otherwise GUARDED when every set of contacts that may act together is certainly
   jammed (v = 0) and the contact situation is identified: d is TRUE, or the contact
   state is identified by the sensed force (:mod:`pathval.evaluation.contact_states`:
   every two states that may occur, each contact alone and each set that may act
   together, have sensed force domains widened by e certainly apart); AMBIGUOUS when not.
A configuration whose collision status is "colliding" is COLLIDING whatever else holds;
one whose status is "possible" cannot be certified and is AMBIGUOUS.

:func:`classify_configuration` holds that rule. :func:`evaluate_samples` runs the whole
method on a block of samples at once, in one arithmetic (:mod:`exactgeo.arithmetics`):
``"certified"`` (default): :class:`~exactgeo.CertifiedFloats`, the items the floats leave
undecided and thin (:mod:`pathval.evaluation.escalation`) re-run through the same code in
:class:`~exactgeo.ExactIntervals` (a certain float decision is the exact one; where only
exact arithmetic decides a tie and the thin test misses it, AMBIGUOUS); ``"exact"``: the
same code in :class:`~exactgeo.ExactIntervals` only; ``"float"``: in
:class:`~exactgeo.NearestFloats`, **uncertified**, for benchmarks only.

:func:`evaluate_configuration` is the scalar form (one sample, exact).

May use: :mod:`exactgeo` and every stage module below it (identification, motion,
corrective, escalation, scene).
"""

from __future__ import annotations

import enum
import math
from collections.abc import Callable
from dataclasses import dataclass

from exactgeo import CertifiedFloats, ExactIntervals, NearestFloats, Truth
from flint import fmpq

from ..contacts.collision import COLLIDING as ST_COLLIDING
from ..contacts.collision import POSSIBLY_COLLIDING
from ..contacts.enclosures import BasicContact
from ..motion.corrective import DEFAULT_CORRECTIVE_BUDGET, CorrectiveResult, corrective_batch
from ..errors import PathvalError
from .escalation import rerun_exact, robust_test, thin_corrective, thin_motion
from .contact_states import identified_samples
from .joint_sets import joint_groups, joint_verdict
from .partners import paired_contacts
from ..contacts.features import body_pose_error_bound
from ..contacts.identification import ContactIdentification, identify_block
from ..limits import MAX_SAMPLES, check_sample_count, segment_sample_count
from ..contacts.mechanics import Region
from ..motion.regions import DEFAULT_SPLIT_BUDGET, MotionRegion, motion_batch
from ..contacts.scene import Item, Samples, scene_data

__all__ = [
    "FREE", "COMPLIANT", "GUARDED", "AMBIGUOUS", "COLLIDING", "CONFIGURATION_CLASSES",
    "ConfigurationClass", "ARITHMETIC_MODES", "EvaluationStats", "evaluate_samples", "identify_samples",
    "ContactResult", "ConfigurationResult", "evaluate_configuration",
    "classify_configuration", "discretize_path", "path_class_of", "Piece", "PieceResult",
    "DEFAULT_PIECE_DEPTH", "object_reach", "motion_bound", "path_pieces", "evaluate_pieces"
]

class ConfigurationClass(enum.StrEnum):
    """The class of a configuration (equal to its string value)."""

    FREE = "free"
    COMPLIANT = "compliant"
    GUARDED = "guarded"
    AMBIGUOUS = "ambiguous"
    COLLIDING = "colliding"


FREE, COMPLIANT, GUARDED, AMBIGUOUS, COLLIDING = ConfigurationClass
CONFIGURATION_CLASSES = tuple(ConfigurationClass)


@dataclass(frozen=True)
class ContactResult:
    """One compatible basic contact at a configuration: its motion region and, when the
    region is > 0, the error-corrective answer."""

    contact: BasicContact
    region: MotionRegion
    corrective: CorrectiveResult | None

    def as_dict(self, prove: bool = True) -> dict:
        """JSON-ready; ``prove``: attempt the witness proof of a −1 (see
        :meth:`pathval.motion.regions.MotionRegion.as_dict`)."""
        out = self.contact.as_dict()
        out.update(self.region.as_dict(prove))
        out["error_corrective"] = None if self.corrective is None else self.corrective.as_json()
        if self.corrective is not None and self.corrective.reason and \
                self.corrective.value is not Truth.TRUE:
            out["error_corrective_reason"] = self.corrective.reason
        return out


@dataclass(frozen=True)
class ConfigurationResult:
    """The class of one configuration with everything that led to it."""

    configuration: tuple
    velocity: tuple
    cls: str
    distinguishable: bool
    collision: str
    contacts: tuple[ContactResult, ...]
    reasons: tuple[str, ...] = ()
    index: int | None = None
    joint: tuple = ()  # JointResult of every set of >= 2 contacts analysed
    #: the contact state identified by the sensed force (pathval.evaluation.contact_states):
    #: True/False when asked (S with several contacts, d FALSE), else None
    identified: bool | None = None


def _feasible_reason(results: list[ContactResult], paired=frozenset()) -> tuple[bool, str | None]:
    active = [r for r in results if r.region.label != Region.BREAK]
    if not active:
        return True, None
    labels = {r.region.label for r in active}
    if Region.UNDETERMINED in labels:
        bad = next(r for r in active if r.region.label == Region.UNDETERMINED)
        return False, f"motion region undetermined at {bad.contact.describe()}: {bad.region.reason}"
    if len(labels) > 1:
        return False, ("the command gives different contact motions at different compatible "
                       f"contacts (regions {sorted(int(k) for k in labels)})")
    (k,) = labels
    if len(active) > 1 and k > 4:
        return False, (f"sticking (region {k}) at several possible contacts is not accepted as "
                       "compliant motion")
    for r in active:  # a contact that cannot act alone needs no lone motion (partners.py)
        if r.contact not in paired and (r.corrective is None or r.corrective.value is not Truth.TRUE):
            why = r.corrective.reason if r.corrective else "not evaluated"
            return False, f"contact motion not error-corrective at {r.contact.describe()}: {why}"
    return True, None


def classify_configuration(c, v, ident, results, *, index: int | None = None,
                           joint=(), identified=None, paired=frozenset()) -> ConfigurationResult:
    """The class of a configuration from its identification, the per-contact motion
    regions and error-corrective answers, and the joint motions ``joint``
    (:class:`pathval.motion.joint.JointResult`) of the sets of contacts that may act
    together (the reading in the module docstring; the default, no sets, is the caller's
    claim that no two contacts of S can occur at once). ``identified``: None, or
    ``(bool, why)`` of :func:`pathval.evaluation.contact_states.states_identified` (is the
    contact state identified by the sensed force?). ``paired``: the contacts that cannot
    act alone (:func:`pathval.evaluation.partners.lone_impossible`). Shared by every evaluation backend so
    that they classify identically."""
    reasons = list(ident.notes)
    results, joint = tuple(results), tuple(joint)

    known = None if identified is None else bool(identified[0])

    def out(cls, contacts=results):
        return ConfigurationResult(c, v, cls, ident.distinguishable, ident.collision,
                                   contacts, tuple(reasons), index, joint, known)

    if ident.collision == ST_COLLIDING:
        return out(COLLIDING, ())
    if ident.collision == POSSIBLY_COLLIDING:
        return out(AMBIGUOUS)
    if not ident.contacts:
        return ConfigurationResult(c, v, FREE, True, ident.collision, (), tuple(reasons), index)
    feasible, why = _feasible_reason(list(results), paired)
    jv = joint_verdict(results, joint)
    if feasible:
        active = [r for r in results if r.region.label != Region.BREAK]
        if jv["compliant"] if active else jv["free"]:
            return out(COMPLIANT if active else FREE)
        why = jv["why"]
    reasons.append(why)
    named = ident.distinguishable or known is True
    if jv["blocked"] and not named and identified is not None and identified[1]:
        reasons.append(f"contact state not identified: {identified[1]}")
    return out(GUARDED if named and jv["blocked"] else AMBIGUOUS)


def _segment_samples(a, b, step, L2) -> int:
    """Smallest n >= 1 with n * step >= |b - a| in the metric (x, y, Lθ). Exact."""
    dx, dy, dt = (b[0] - a[0]), (b[1] - a[1]), (b[2] - a[2])
    return segment_sample_count(dx * dx + dy * dy + L2 * dt * dt, step)


def discretize_path(task, *, max_samples: int = MAX_SAMPLES) -> list[tuple[tuple, tuple]]:
    """Uniform samples of the nominal path at the task's step, with the commanded velocity
    at each (the displacement to the next sample). Exact rationals.

    Each segment between given configurations is cut into the fewest equal parts no longer
    than ``step`` in the damping metric; the final configuration is a sample too, with the
    velocity of the last part. A path of one configuration gives one sample with zero
    velocity. A path that needs more than ``max_samples`` samples is refused
    (:func:`pathval.limits.check_sample_count`, a TaskError) before any is made."""
    check_sample_count(task, max_samples)
    cs = [tuple(p) for p in task.path.configurations]
    step = task.path.step
    L2 = task.control.b_theta / task.control.b
    out = []
    last_v = (fmpq(0), fmpq(0), fmpq(0))
    for a, b in zip(cs, cs[1:]):
        n = _segment_samples(a, b, step, L2)
        dv = tuple((b[i] - a[i]) / n for i in range(3))
        for k in range(n):
            out.append((tuple(a[i] + dv[i] * k for i in range(3)), dv))
        last_v = dv
    out.append((cs[-1], last_v))
    return out


def path_class_of(classes) -> str:
    """The table of §3.1: ambiguous if any configuration is ambiguous (or colliding), else
    guarded if any is guarded, else compliant if any is compliant, else free."""
    s = set(classes)
    if AMBIGUOUS in s or COLLIDING in s:
        return AMBIGUOUS
    if GUARDED in s:
        return GUARDED
    if COMPLIANT in s:
        return COMPLIANT
    return FREE


# =========================================================================== the driver
#: The arithmetics of :func:`evaluate_samples`.
ARITHMETIC_MODES = ("certified", "float", "exact")
_ARITHMETIC = {"certified": CertifiedFloats, "float": NearestFloats, "exact": ExactIntervals}

#: Samples per block.
_BLOCK = 512


class EvaluationStats:
    """Counters of one :func:`evaluate_samples` call (for benchmarks and tests): pairs
    examined, items, and the items or configurations re-run in exact arithmetic."""

    def __init__(self):
        self.samples = 0
        self.pairs = 0
        self.motion_items = 0
        self.corrective_items = 0
        self.exact_motion = 0
        self.exact_corrective = 0
        self.exact_overlap = 0
        self.exact_identify = 0

    def as_dict(self) -> dict:
        return dict(vars(self))


def _arithmetic(mode):
    if mode not in _ARITHMETIC:
        raise PathvalError(f"mode must be one of {', '.join(ARITHMETIC_MODES)}, got {mode!r}")
    return _ARITHMETIC[mode]


def evaluate_configuration(task, c, v, *, index: int | None = None) -> ConfigurationResult:
    """Classify configuration ``c = (x, y, θ)`` for command ``v = (v_x, v_y, ω)``
    (displacement to the next sample; see ``docs/model.md``), in exact rational intervals.

    Certified: FREE and COMPLIANT hold for every realization of the uncertainty; GUARDED
    also requires d TRUE, which is proven. AMBIGUOUS is returned whenever one of the
    certified tools cannot decide.
    """
    (r,) = evaluate_samples(task, [(c, v)], mode="exact")
    return ConfigurationResult(r.configuration, r.velocity, r.cls, r.distinguishable,
                               r.collision, r.contacts, r.reasons, index, r.joint,
                               r.identified)


def evaluate_samples(task, samples, *, mode: str = "certified",
                     progress: Callable[[int, int], None] | None = None,
                     stats: EvaluationStats | None = None,
                     motion_budget: int = DEFAULT_SPLIT_BUDGET,
                     corrective_budget: int = DEFAULT_CORRECTIVE_BUDGET,
                     chunk: int = _BLOCK,
                     stop_when: Callable[[ConfigurationResult], bool] | None = None,
                     ends=None, T=1,
                     ) -> list[ConfigurationResult]:
    """Classify every sample ``(c, v)`` of ``samples`` (the output of
    :func:`discretize_path`; exact numbers) and return one :class:`ConfigurationResult`
    per sample, in order, with ``index`` = its position.

    ``mode``: "certified" (default), "exact" or "float" (uncertified; module docstring).
    ``progress(done, total)`` is called after each sample's result is built. ``stats``
    (optional :class:`EvaluationStats`) receives counters. Budgets as in
    :func:`pathval.motion.regions.motion_region` and :func:`pathval.motion.corrective.error_corrective`.
    Samples are evaluated ``chunk`` at a time; with ``stop_when`` the results end at the
    first one for which ``stop_when(result)`` is true (the rest is not evaluated).

    ``ends`` (one end configuration per sample, or None): sample k is the piece of path
    from its configuration to ``ends[k]`` (:class:`pathval.contacts.scene.Samples`), and its class
    holds for every configuration of the piece. ``T``: the time of the error-corrective
    test (1: the paper's one-step test; 0: the continuous condition of a piece,
    :func:`pathval.motion.corrective.margins`). Pieces are not re-run in exact arithmetic
    (their float answers are certified; thinness is a point-sample policy).
    """
    cls = _arithmetic(mode)
    samples = list(samples)
    total = len(samples)
    stats = stats if stats is not None else EvaluationStats()
    td = scene_data(task, cls)
    out: list[ConfigurationResult] = []
    step = max(1, int(chunk))
    for start in range(0, total, step):
        part = samples[start:start + step]
        ch = Samples(cls, part, start, None if ends is None else ends[start:start + step])
        done = len(out)
        out.extend(_evaluate_block(td, ch, mode == "certified", stats, motion_budget,
                                   corrective_budget, progress, total, T,
                                   escalate=ends is None))
        stats.samples += len(part)
        if stop_when is not None:
            k = next((i for i in range(done, len(out)) if stop_when(out[i])), None)
            if k is not None:
                return out[:k + 1]
    return out


def identify_samples(task, samples, *, mode: str = "certified",
                     stats: EvaluationStats | None = None) -> list[ContactIdentification]:
    """The Contact Identification of every sample ``(c, v)`` (or bare configuration
    ``c``) in one pass: a :class:`~pathval.contacts.identification.ContactIdentification` per
    sample (with an empty ``geometry`` dict). ``mode="certified"``: S contains every
    contact that :func:`pathval.contacts.identification.identify_contacts` finds compatible."""
    cls = _arithmetic(mode)
    td = scene_data(task, cls)
    certified = mode == "certified"
    robust = robust_test(td) if certified else None
    samples = [s if len(s) == 2 and len(s[0]) == 3 else (s, (0, 0, 0)) for s in samples]
    out = []
    for start in range(0, len(samples), _BLOCK):
        ch = Samples(cls, samples[start:start + _BLOCK], start)
        out.extend(r.ident for r in identify_block(td, ch, certified=certified, robust=robust,
                                                   stats=stats))
    return out


def _escalate(td, ch, items, thin_test, run) -> int:
    """Re-run exactly (:func:`pathval.evaluation.escalation.rerun_exact`), through the same
    code (``run``), the items whose float answer is undecided and thin; their results
    replace the float ones."""
    th = thin_test(td, items)
    redo = [it for it in items if th.get(id(it), False)]

    def again(tdx, chx, pos):
        fresh = [Item(pos[it.smp], it.kind, it.f_obj, it.obs, it.g) for it in redo]
        run(tdx, chx, fresh)
        for it, f in zip(redo, fresh):
            it.result = f.result

    rerun_exact(td, ch, [it.smp for it in redo], again)
    return len(redo)


def _evaluate_block(td, ch, certified, stats, motion_budget, corrective_budget, progress,
                    total, T=1, escalate=True):
    filtered = certified and not td.cls.exact
    idents = identify_block(td, ch, certified=certified,
                            robust=robust_test(td) if filtered else None, stats=stats)
    items = [Item(s, *item) for s, idf in enumerate(idents)
             if idf.ident.collision != ST_COLLIDING for _, item in idf.pairs]
    stats.motion_items += len(items)
    motion_batch(td, ch, items, motion_budget)
    if filtered and escalate:
        cand = [it for it in items
                if it.result.label == Region.UNDETERMINED and it.result.witness is None and it.undecided]
        stats.exact_motion += _escalate(td, ch, cand, thin_motion,
                                        lambda t, c, its: motion_batch(t, c, its, motion_budget))
    citems = []
    for it in items:
        if it.result.label > Region.BREAK:  # a contact motion
            it.corr = it.fresh()
            citems.append(it.corr)
    stats.corrective_items += len(citems)
    corrective_batch(td, ch, citems, corrective_budget, T)
    if filtered and escalate:
        cand = [it for it in citems if it.undecided and not (it.saw_t and it.saw_f)]
        stats.exact_corrective += _escalate(
            td, ch, cand, thin_corrective,
            lambda t, c, its: corrective_batch(t, c, its, corrective_budget, T))
    per = [[] for _ in range(ch.S)]
    by_sample = [[] for _ in range(ch.S)]
    for it in items:
        corr = it.corr.result if it.corr is not None else None
        per[it.smp].append(ContactResult(td.contact_of(it), it.result, corr))
        idn = idents[it.smp].ident
        # d TRUE with two or more contacts proves that no two of them occur together
        # (pathval.contacts.identification.distinguishable_samples): no set to analyse
        if idn.collision != POSSIBLY_COLLIDING and not idn.distinguishable:
            by_sample[it.smp].append(it)
    joint = joint_groups(td, ch, by_sample, refine_exact=filtered and escalate, T=T)
    named = identified_samples(td, ch, by_sample, per, joint)
    out = []
    for s, idf in enumerate(idents):
        out.append(classify_configuration(ch.c_exact[s], ch.v_exact[s], idf.ident, per[s],
                                          index=ch.start + s, joint=joint[s],
                                          identified=named[s], paired=paired_contacts(
                                              td.task, per[s], joint[s], ch.c_exact[s],
                                              ch.c_end[s])))
        if progress is not None:
            progress(ch.start + s + 1, total)
    return out


# =========================================================================== pieces of path
#: Largest number of halvings of a piece of the initial subdivision (the budget of the
#: adaptive refinement: pieces end no shorter than 2**-DEFAULT_PIECE_DEPTH of it).
DEFAULT_PIECE_DEPTH = 6

_RANK = {FREE: 0, COMPLIANT: 1, GUARDED: 2, AMBIGUOUS: 3, COLLIDING: 3}


@dataclass(frozen=True)
class Piece:
    """A piece of the path: parameters ``t0 <= t1`` in [0, 1] of segment ``segment``
    (from configuration ``segment`` to ``segment + 1``), its end configurations (exact)
    and its command (the segment's sample command, constant along the segment)."""

    segment: int
    t0: fmpq
    t1: fmpq
    start: tuple
    end: tuple
    velocity: tuple
    depth: int = 0

    def halves(self) -> tuple[Piece, Piece]:
        """The two halves (split at the parameter midpoint)."""
        tm = (self.t0 + self.t1) / 2
        mid = tuple((a + b) / 2 for a, b in zip(self.start, self.end))
        return (Piece(self.segment, self.t0, tm, self.start, mid, self.velocity, self.depth + 1),
                Piece(self.segment, tm, self.t1, mid, self.end, self.velocity, self.depth + 1))


@dataclass(frozen=True)
class PieceResult:
    """The class of a piece of path, holding for every configuration of it and every
    realization of the uncertainty at each (``result`` as for a sample, at the piece's
    start, with the contacts that may occur anywhere on the piece). ``resolution``: the
    bound on how far any point of the object moves over the piece
    (:func:`motion_bound`)."""

    piece: Piece
    result: ConfigurationResult
    resolution: float

    @property
    def cls(self) -> str:
        return self.result.cls

    @property
    def start(self) -> tuple:
        return self.piece.start

    @property
    def end(self) -> tuple:
        return self.piece.end


def object_reach(task) -> float:
    """An upper bound on the distance from the reference point r to any point of the
    object, over every realization of sources (a), (c), (d): max |vertex| + √2·tolerance
    + |(X, Y)| (the body-frame pose error bound). Float, rounded up generously."""
    X, Y, _ = body_pose_error_bound(task)
    far = max(math.hypot(float(v[0]), float(v[1])) for v in task.object.vertices)
    tol = float(task.object.tolerance)
    return (far + math.sqrt(2.0) * tol + math.hypot(float(X), float(Y))) * (1 + 1e-9)


def motion_bound(d, reach) -> float:
    """How far any point of the object at distance <= ``reach`` from r can move along the
    straight motion by ``d = (dx, dy, dθ)``: ``√(dx² + dy²) + reach·|dθ|`` (the chord of a
    rotation by dθ at radius ρ is at most ρ|dθ|; the translation adds). Float, rounded up."""
    return (math.hypot(float(d[0]), float(d[1])) + reach * abs(float(d[2]))) * (1 + 1e-9)


def path_pieces(task) -> list[Piece]:
    """The initial pieces of the path: each segment is cut into equal pieces, as many as
    its samples (:func:`discretize_path`) times the smallest k >= 1 for which
    :func:`motion_bound` of a piece is at most the task's ``step`` (up to a relative 1e-6); every sample is thus
    a piece end. A path of one configuration is one piece of zero length."""
    cs = [tuple(p) for p in task.path.configurations]
    step = task.path.step
    L2 = task.control.b_theta / task.control.b
    reach = object_reach(task)
    if len(cs) == 1:
        z = (fmpq(0), fmpq(0), fmpq(0))
        return [Piece(0, fmpq(0), fmpq(1), cs[0], cs[0], z)]
    out = []
    for si, (a, b) in enumerate(zip(cs, cs[1:])):
        n = _segment_samples(a, b, step, L2)
        dv = tuple((b[i] - a[i]) / n for i in range(3))
        # (a relative slack of 1e-6 absorbs the float rounding of the bound: the pieces
        # only steer the refinement, the enclosures certify)
        k = max(1, math.ceil(motion_bound(dv, reach) / float(step) - 1e-6))
        N = n * k
        pts = [tuple(a[i] + (b[i] - a[i]) * fmpq(j, N) for i in range(3)) for j in range(N + 1)]
        for j in range(N):
            out.append(Piece(si, fmpq(j, N), fmpq(j + 1, N), pts[j], pts[j + 1], dv))
    return out


def _sample_keys(task):
    """(segment, t as (p, q)) of every sample of :func:`discretize_path`, in order; the
    final configuration is t = 1 of the last segment."""
    cs = [tuple(p) for p in task.path.configurations]
    if len(cs) == 1:
        return [(0, 0, 1)]
    L2 = task.control.b_theta / task.control.b
    keys = []
    for si, (a, b) in enumerate(zip(cs, cs[1:])):
        n = _segment_samples(a, b, task.path.step, L2)
        keys.extend((si, int(fmpq(k, n).p), int(fmpq(k, n).q)) for k in range(n))
    keys.append((len(cs) - 2, 1, 1))
    return keys


def _unresolved(r: ConfigurationResult, resolution: float) -> ConfigurationResult:
    why = (f"piece could not be certified at resolution {resolution:.3g} (the largest "
           "motion of a point of the object over the piece)")
    return ConfigurationResult(r.configuration, r.velocity, AMBIGUOUS if r.cls != GUARDED
                               else r.cls, r.distinguishable, r.collision, r.contacts,
                               tuple(r.reasons) + (why,), r.index, r.joint, r.identified)


def evaluate_pieces(task, *, mode: str = "certified", samples=None, sample_results=None,
                    depth: int = DEFAULT_PIECE_DEPTH, stats: EvaluationStats | None = None,
                    progress: Callable[[int, int], None] | None = None) -> list[PieceResult]:
    """Classify the whole path, piece by piece, in path order, covering it without gaps.

    Each piece of :func:`path_pieces` is evaluated as one more interval dimension of the
    method (:func:`evaluate_samples` with ``ends``; error-corrective: the continuous
    condition, ``T = 0``): its class holds for every configuration of the piece. A piece
    that is guarded or ambiguous (not colliding) while the configurations at both its ends
    are better is halved, and the halves evaluated again, up to ``depth`` halvings; a
    piece still ambiguous there gets the reason "piece could not be certified at
    resolution …". ``samples``/``sample_results``: the path's samples and their results
    (piece ends at samples reuse them; others are evaluated)."""
    reach = object_reach(task)
    stats = stats if stats is not None else EvaluationStats()
    point: dict = {}  # (segment, t as (p, q)) -> rank of the class at that configuration
    if samples is not None and sample_results is not None:
        for key, r in zip(_sample_keys(task), sample_results):
            point.setdefault(key, _RANK[r.cls])
            if key[1] == 0 and key[0] > 0:  # t = 0 of a segment is t = 1 of the one
                # before (a hint for the refinement only: the command differs)
                point.setdefault((key[0] - 1, 1, 1), _RANK[r.cls])
    pending = path_pieces(task)
    done: list[PieceResult] = []
    total = len(pending)
    while pending:
        res = evaluate_samples(task, [(p.start, p.velocity) for p in pending], mode=mode,
                               stats=stats, ends=[p.end for p in pending], T=0)
        # the configurations at the ends of the pieces that may be split (lazily: a
        # free, compliant or colliding piece is kept whatever its ends)
        need: dict = {}
        for p, r in zip(pending, res):
            if r.cls in (GUARDED, AMBIGUOUS):
                for t, c in ((p.t0, p.start), (p.t1, p.end)):
                    key = (p.segment, int(t.p), int(t.q))
                    if key not in point and key not in need:
                        need[key] = (c, p.velocity)
        if need:
            pres = evaluate_samples(task, list(need.values()), mode=mode, stats=stats)
            for key, r in zip(need, pres):
                point[key] = _RANK[r.cls]
        nxt = []
        for p, r in zip(pending, res):
            worse = False
            if r.cls in (GUARDED, AMBIGUOUS):
                ends = max(point[(p.segment, int(p.t0.p), int(p.t0.q))],
                           point[(p.segment, int(p.t1.p), int(p.t1.q))])
                worse = _RANK[r.cls] > ends
            resolution = motion_bound(tuple(e - s for s, e in zip(p.start, p.end)), reach)
            if worse and p.depth < depth and p.start != p.end:
                nxt.extend(p.halves())
                total += 1
                continue
            if worse and r.cls == AMBIGUOUS:
                r = _unresolved(r, resolution)
            done.append(PieceResult(p, r, resolution))
            if progress is not None:
                progress(len(done), total)
        pending = nxt
    done.sort(key=lambda pr: (pr.piece.segment, pr.piece.t0))
    return done
