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
"""

from __future__ import annotations

from dataclasses import dataclass

from exactgeo import Q, Truth
from flint import fmpq

from .contacts import BasicContact
from .limits import MAX_SAMPLES, check_sample_count, segment_sample_count
from .corrective import CorrectiveResult, error_corrective
from .identification import COLLIDING as ST_COLLIDING
from .identification import POSSIBLY_COLLIDING, identify_contacts
from .motion import MotionRegion, motion_region

__all__ = [
    "FREE",
    "COMPLIANT",
    "GUARDED",
    "AMBIGUOUS",
    "COLLIDING",
    "CONFIGURATION_CLASSES",
    "ContactResult",
    "ConfigurationResult",
    "evaluate_configuration",
    "classify_configuration",
    "discretize_path",
    "path_class_of",
]

FREE, COMPLIANT, GUARDED, AMBIGUOUS, COLLIDING = (
    "free", "compliant", "guarded", "ambiguous", "colliding")
CONFIGURATION_CLASSES = (FREE, COMPLIANT, GUARDED, AMBIGUOUS, COLLIDING)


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
                       f"contacts (regions {sorted(labels)})")
    (k,) = labels
    if len(active) > 1 and k > 4:
        return False, (f"sticking (region {k}) at several possible contacts is not accepted as "
                       "compliant motion")
    for r in active:
        if r.corrective is None or r.corrective.value is not Truth.TRUE:
            why = r.corrective.reason if r.corrective else "not evaluated"
            return False, f"contact motion not error-corrective at {r.contact.describe()}: {why}"
    return True, None


def evaluate_configuration(task, c, v, *, index: int | None = None) -> ConfigurationResult:
    """Classify configuration ``c = (x, y, θ)`` for command ``v = (v_x, v_y, ω)``
    (displacement to the next sample; see ``docs/model.md``).

    Certified: FREE and COMPLIANT hold for every realization of the uncertainty; GUARDED
    also requires d TRUE, which is proven. AMBIGUOUS is returned whenever one of the
    certified tools cannot decide.
    """
    c = tuple(Q(x) for x in c)
    v = tuple(Q(x) for x in v)
    ident = identify_contacts(task, c)
    results = []
    if ident.collision != ST_COLLIDING:
        for s in ident.contacts:
            m = motion_region(task, c, s, v)
            e = error_corrective(task, c, s, v) if m.label > 0 else None
            results.append(ContactResult(s, m, e))
    return classify_configuration(c, v, ident, results, index=index)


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
