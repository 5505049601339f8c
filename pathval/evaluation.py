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
   single contact is involved), and Error-Corrective is TRUE (certified) at each of them.
   Then COMPLIANT.
4. Otherwise GUARDED when d is TRUE, AMBIGUOUS when not.
A configuration whose collision status is "colliding" is COLLIDING whatever else holds;
one whose status is "possible" cannot be certified and is AMBIGUOUS.

:func:`classify_configuration` holds that rule. :func:`evaluate_samples` runs the whole
method on a block of samples at once, in one arithmetic (:mod:`exactgeo.arithmetics`):

* ``"certified"`` (default): :class:`~exactgeo.CertifiedFloats`; the items the floats
  leave undecided and thin (:mod:`pathval.escalation`) are re-run, through the same code,
  in :class:`~exactgeo.ExactIntervals`. Every float enclosure contains the exact one, so
  a certain float decision is the exact one; the class is the exact class or, where only
  exact arithmetic decides a tie and the thin test misses it, AMBIGUOUS.
* ``"exact"``: the same code in :class:`~exactgeo.ExactIntervals` only.
* ``"float"``: the same code in :class:`~exactgeo.NearestFloats`. **Uncertified**, for
  benchmarks only.

:func:`evaluate_configuration` is the scalar form (one sample, exact).

May use: :mod:`exactgeo` and every stage module below it (identification, motion,
corrective, escalation, scene).
"""

from __future__ import annotations

import enum
from collections.abc import Callable
from dataclasses import dataclass

from exactgeo import CertifiedFloats, ExactIntervals, NearestFloats, Q, Truth
from flint import fmpq

from .collision import COLLIDING as ST_COLLIDING
from .collision import POSSIBLY_COLLIDING
from .contacts import BasicContact
from .corrective import DEFAULT_CORRECTIVE_BUDGET, CorrectiveResult, corrective_batch
from .errors import PathvalError
from .escalation import robust_test, thin_corrective, thin_motion
from .identification import ContactIdentification, identify_block
from .motion import DEFAULT_SPLIT_BUDGET, MotionRegion, motion_batch
from .scene import Item, Samples, scene_data

__all__ = [
    "FREE",
    "COMPLIANT",
    "GUARDED",
    "AMBIGUOUS",
    "COLLIDING",
    "CONFIGURATION_CLASSES",
    "ConfigurationClass",
    "MODES",
    "EvaluationStats",
    "evaluate_samples",
    "identify_samples",
    "ContactResult",
    "ConfigurationResult",
    "evaluate_configuration",
    "classify_configuration",
    "discretize_path",
    "path_class_of",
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
        :meth:`pathval.motion.MotionRegion.as_dict`)."""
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

    @property
    def klass(self) -> str:
        return self.cls


def _feasible_reason(results: list[ContactResult]) -> tuple[bool, str | None]:
    active = [r for r in results if r.region.label != 0]
    if not active:
        return True, None
    labels = {r.region.label for r in active}
    if -1 in labels:
        bad = next(r for r in active if r.region.label == -1)
        return False, f"motion region undetermined at {bad.contact.describe()}: {bad.region.reason}"
    if len(labels) > 1:
        return False, ("the command gives different contact motions at different compatible "
                       f"contacts (regions {sorted(int(k) for k in labels)})")
    (k,) = labels
    if len(active) > 1 and k > 4:
        return False, (f"sticking (region {k}) at several possible contacts is not accepted as "
                       "compliant motion")
    for r in active:
        if r.corrective is None or r.corrective.value is not Truth.TRUE:
            why = r.corrective.reason if r.corrective else "not evaluated"
            return False, f"contact motion not error-corrective at {r.contact.describe()}: {why}"
    return True, None


def classify_configuration(c, v, ident, results, *, index: int | None = None) -> ConfigurationResult:
    """The class of a configuration from its identification and the per-contact motion
    regions and error-corrective answers (the reading in the module docstring). Shared by
    every evaluation backend so that they classify identically."""
    reasons = list(ident.notes)
    results = tuple(results)
    if ident.collision == ST_COLLIDING:
        return ConfigurationResult(c, v, COLLIDING, ident.distinguishable, ident.collision,
                                   (), tuple(reasons), index)
    if ident.collision == POSSIBLY_COLLIDING:
        return ConfigurationResult(c, v, AMBIGUOUS, ident.distinguishable, ident.collision,
                                   results, tuple(reasons), index)
    if not ident.contacts:
        return ConfigurationResult(c, v, FREE, True, ident.collision, (), tuple(reasons), index)
    feasible, why = _feasible_reason(list(results))
    if feasible:
        active = [r for r in results if r.region.label != 0]
        cls = COMPLIANT if active else FREE
        return ConfigurationResult(c, v, cls, ident.distinguishable, ident.collision,
                                   results, tuple(reasons), index)
    reasons.append(why)
    cls = GUARDED if ident.distinguishable else AMBIGUOUS
    return ConfigurationResult(c, v, cls, ident.distinguishable, ident.collision,
                               results, tuple(reasons), index)


def _segment_samples(a, b, step, L2) -> int:
    """Smallest n >= 1 with n * step >= |b - a| in the metric (x, y, Lθ). Exact."""
    dx, dy, dt = (b[0] - a[0]), (b[1] - a[1]), (b[2] - a[2])
    length2 = dx * dx + dy * dy + L2 * dt * dt
    n = 1
    # grow geometrically, then bisect: exact comparisons of squares
    while (n * step) ** 2 < length2:
        n *= 2
    lo = max(1, n // 2)
    hi = n
    while lo < hi:
        mid = (lo + hi) // 2
        if (mid * step) ** 2 >= length2:
            hi = mid
        else:
            lo = mid + 1
    return lo


def discretize_path(task) -> list[tuple[tuple, tuple]]:
    """Uniform samples of the nominal path at the task's step, with the commanded velocity
    at each (the displacement to the next sample). Exact rationals.

    Each segment between given configurations is cut into the fewest equal parts no longer
    than ``step`` in the damping metric; the final configuration is a sample too, with the
    velocity of the last part. A path of one configuration gives one sample with zero
    velocity."""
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
MODES = ("certified", "float", "exact")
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
        raise PathvalError(f"mode must be one of {', '.join(MODES)}, got {mode!r}")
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
                               r.collision, r.contacts, r.reasons, index)


def evaluate_samples(task, samples, *, mode: str = "certified",
                     progress: Callable[[int, int], None] | None = None,
                     stats: EvaluationStats | None = None,
                     motion_budget: int = DEFAULT_SPLIT_BUDGET,
                     corrective_budget: int = DEFAULT_CORRECTIVE_BUDGET,
                     chunk: int = _BLOCK,
                     stop_when: Callable[[ConfigurationResult], bool] | None = None,
                     ) -> list[ConfigurationResult]:
    """Classify every sample ``(c, v)`` of ``samples`` (the output of
    :func:`discretize_path`; exact numbers) and return one :class:`ConfigurationResult`
    per sample, in order, with ``index`` = its position.

    ``mode``: "certified" (default), "exact" or "float" (uncertified; module docstring).
    ``progress(done, total)`` is called after each sample's result is built. ``stats``
    (optional :class:`EvaluationStats`) receives counters. Budgets as in
    :func:`pathval.motion.motion_region` and :func:`pathval.corrective.error_corrective`.
    Samples are evaluated ``chunk`` at a time; with ``stop_when`` the results end at the
    first one for which ``stop_when(result)`` is true (the rest is not evaluated).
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
        ch = Samples(cls, part, start)
        done = len(out)
        out.extend(_evaluate_block(td, ch, mode == "certified", stats, motion_budget,
                                   corrective_budget, progress, total))
        stats.samples += len(part)
        if stop_when is not None:
            k = next((i for i in range(done, len(out)) if stop_when(out[i])), None)
            if k is not None:
                return out[:k + 1]
    return out


def identify_samples(task, samples, *, mode: str = "certified",
                     stats: EvaluationStats | None = None) -> list[ContactIdentification]:
    """The Contact Identification of every sample ``(c, v)`` (or bare configuration
    ``c``) in one pass: a :class:`~pathval.identification.ContactIdentification` per
    sample (with an empty ``geometry`` dict). ``mode="certified"``: S contains every
    contact that :func:`pathval.identification.identify_contacts` finds compatible."""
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
    """Re-run in exact arithmetic, through the same code (``run``), the items whose float
    answer is undecided and thin; their results replace the float ones."""
    th = thin_test(td, ch, items)
    redo = [it for it in items if th.get(id(it), False)]
    if redo:
        smps = sorted({it.smp for it in redo})
        pos = {s: k for k, s in enumerate(smps)}
        chx = Samples(ExactIntervals, [(ch.c_exact[s], ch.v_exact[s]) for s in smps])
        fresh = [Item(pos[it.smp], it.kind, it.f_obj, it.obs, it.g) for it in redo]
        run(td.exact(), chx, fresh)
        for it, f in zip(redo, fresh):
            it.result = f.result
    return len(redo)


def _evaluate_block(td, ch, certified, stats, motion_budget, corrective_budget, progress,
                    total):
    filtered = certified and not td.cls.exact
    idents = identify_block(td, ch, certified=certified,
                            robust=robust_test(td) if filtered else None, stats=stats)
    items = [Item(s, *item) for s, idf in enumerate(idents)
             if idf.ident.collision != ST_COLLIDING for _, item in idf.pairs]
    stats.motion_items += len(items)
    motion_batch(td, ch, items, motion_budget)
    if filtered:
        cand = [it for it in items
                if it.result.label == -1 and it.result.witness is None and it.undecided]
        stats.exact_motion += _escalate(td, ch, cand, thin_motion,
                                        lambda t, c, its: motion_batch(t, c, its, motion_budget))
    citems = []
    for it in items:
        if it.result.label > 0:
            it.corr = it.fresh()
            citems.append(it.corr)
    stats.corrective_items += len(citems)
    corrective_batch(td, ch, citems, corrective_budget)
    if filtered:
        cand = [it for it in citems if it.und and not (it.saw_t and it.saw_f)]
        stats.exact_corrective += _escalate(
            td, ch, cand, thin_corrective,
            lambda t, c, its: corrective_batch(t, c, its, corrective_budget))
    per = [[] for _ in range(ch.S)]
    for it in items:
        corr = it.corr.result if it.corr is not None else None
        per[it.smp].append(ContactResult(td.contact_of(it), it.result, corr))
    out = []
    for s, idf in enumerate(idents):
        out.append(classify_configuration(ch.c_exact[s], ch.v_exact[s], idf.ident, per[s],
                                          index=ch.start + s))
        if progress is not None:
            progress(ch.start + s + 1, total)
    return out
