"""The results of the margin search: one search (:class:`MarginResult`) and the report of
:func:`pathval.margin.margin` (:class:`MarginReport`), with their JSON and text forms.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from exactgeo import Q
from flint import fmpq

from ..interface.exits import EXIT_BAD_INPUT, EXIT_NOT_FEASIBLE
from ..report.path_report import exact_text
from .probes import ERROR, INVALID, Probe
from .scaling import SOURCE_NAMES
from .search import MIN_SCALE

__all__ = ["MarginResult", "MarginReport"]

@dataclass
class MarginResult:
    """The margin of one search: ``keys`` (the sources scaled together), the verified
    feasible ``lo`` probe (None when not feasible even at scale 0), the ``hi`` probe just
    above (None when the search reached ``max_scale``), ``limit`` (None, "max_scale",
    "min_scale", "invalid", "error"), every probe made (``probes``, increasing scale) and
    ``absent`` (the task has no bound in these sources: scaling changes nothing)."""

    keys: tuple[str, ...]
    precision: fmpq
    max_scale: fmpq
    lo: Probe | None
    hi: Probe | None
    limit: str | None
    probes: tuple[Probe, ...]
    rounds: int
    absent: bool = False
    scan: tuple[Probe, ...] = ()

    @property
    def scale(self) -> fmpq | None:
        return None if self.lo is None else self.lo.scale

    @property
    def monotone_in_probes(self) -> bool:
        """Every probe below ``scale`` was feasible and every probe above ``scale_above``
        was not (what a monotone class would give; not a proof of monotonicity)."""
        return _consistent(self.probes, self.lo, self.hi)

    @property
    def monotone_in_scan(self) -> bool | None:
        """The same check on the scan (None when no scan was made)."""
        return _consistent(self.scan, self.lo, self.hi) if self.scan else None

    def as_dict(self) -> dict:
        lo, hi = self.lo, self.hi
        return {
            "sources": list(self.keys),
            "absent": self.absent,
            "scale": None if lo is None else exact_text(lo.scale),
            "scale_float": None if lo is None else float(lo.scale),
            "class_at": None if lo is None else lo.path_class,
            "scale_above": None if hi is None else exact_text(hi.scale),
            "class_above": None if hi is None else hi.path_class,
            "status_above": None if hi is None else hi.status,
            "reason_above": None if hi is None else hi.reason,
            "first_failure": None if hi is None else hi.first_blocking,
            "limit": self.limit,
            "precision": exact_text(self.precision),
            "max_scale": exact_text(self.max_scale),
            "monotone_in_probes": self.monotone_in_probes,
            "monotone_in_scan": self.monotone_in_scan,
            "rounds": self.rounds,
            "probes": [p.as_dict() for p in self.probes],
            "scan": [p.as_dict() for p in self.scan],
        }


def _consistent(probes, lo, hi) -> bool:
    for p in probes:
        if lo is not None and p.scale < lo.scale and not p.feasible:
            return False
        if hi is not None and p.scale > hi.scale and p.feasible:
            return False
    return True


@dataclass
class MarginReport:
    """:func:`margin`'s result: ``joint`` (all sources together), ``per_source`` (source
    key -> :class:`MarginResult`, empty unless asked), ``given`` (the probe at scale 1,
    i.e. the task as given), wall ``seconds``, the number of ``verifications`` and how it
    ``ran``."""

    task_name: str
    source: str | None
    joint: MarginResult
    per_source: dict = field(default_factory=dict)
    given: Probe | None = None
    seconds: float = 0.0
    verifications: int = 0
    rounds: int = 0
    ran: str = ""

    @property
    def exit_code(self) -> int:
        """What ``pathval verify`` gives the task as given: 0 feasible, 1 not, 2 bad input
        (the evaluation raised a bad-input error), 3 internal failure."""
        g = self.given
        if g is None:
            return EXIT_NOT_FEASIBLE
        return g.exit_code if g.exit_code is not None else EXIT_BAD_INPUT

    def as_dict(self) -> dict:
        d = {"task": self.task_name, "source": self.source}
        d.update(self.joint.as_dict())
        d["per_source"] = {k: r.as_dict() for k, r in self.per_source.items()}
        d["class_given"] = None if self.given is None else self.given.path_class
        d["verifications"] = self.verifications
        d["seconds"] = self.seconds
        d["runner"] = self.ran
        d["exit_code"] = self.exit_code
        return d

    def summary(self) -> str:
        lines = [f"task: {self.task_name}" + (f" ({self.source})" if self.source else "")]
        j = self.joint
        what = ", ".join(SOURCE_NAMES[k] for k in j.keys) or "no source"
        lines.append(f"margin of {what} scaled together (relative precision "
                     f"{_num(j.precision)}):")
        lines.extend("  " + x for x in _result_lines(j))
        if self.per_source:
            lines.append("per source (the others at their bounds):")
            w = max(len(SOURCE_NAMES[k]) for k in self.per_source)
            for k, r in self.per_source.items():
                lines.append(f"  {SOURCE_NAMES[k]:<{w}}  {_short_line(r)}")
        lines.append(f"{self.verifications} certified verifications in {self.rounds} "
                     f"rounds, {self.seconds:.2f} s, {self.ran}")
        return "\n".join(lines)


def _num(q) -> str:
    s = exact_text(q)
    return s if len(s) <= 14 else f"~{float(q):.8g}"


def _result_lines(r: MarginResult) -> list[str]:
    if r.absent:
        return ["the task has no bound in these sources: scaling changes nothing"
                + (f" (the path is {r.lo.path_class} at every scale)" if r.lo else "")]
    if r.lo is None:
        hi = r.hi
        return [f"not feasible even without uncertainty (scale 0): {hi.path_class or hi.status}"
                + _failure_text(hi)]
    out = [f"s = {_num(r.scale)}: {r.lo.path_class} (verified feasible)"]
    hi = r.hi
    if hi is None:
        out.append(f"every probe up to the limit --max-scale {_num(r.max_scale)} was feasible")
    elif hi.status == INVALID:
        out.append(f"at {_num(hi.scale)} the scaled task is not valid: {hi.reason}")
    elif hi.status == ERROR:
        out.append(f"at {_num(hi.scale)} the evaluation failed: {hi.reason}")
    else:
        out.append(f"at {_num(hi.scale)}: {hi.path_class} (verified not feasible)"
                   + _failure_text(hi))
    if r.limit == "min_scale":
        out.append(f"(every probe down to {_num(MIN_SCALE)} failed; the search stopped there)")
    if r.hi is not None:
        out.append("guarantee: feasible at s and not at the scale above, both verified; "
                   "scales in between were not probed")
    mono = r.monotone_in_probes
    out.append("probes: " + ", ".join(f"{_num(p.scale)} {p.path_class or p.status}"
                                      for p in r.probes))
    out.append("the probes are consistent with a monotone class" if mono else
               "NOT monotone: some probe below s failed or some probe above was feasible; "
               "s is the first failure above the anchor, the conservative choice")
    if r.scan:
        ms = r.monotone_in_scan
        out.append(f"scan of {len(r.scan)} scales: " + (
            "consistent with a monotone class" if ms else
            "NOT monotone (see the plot / the JSON scan)"))
    return out


def _failure_text(p: Probe) -> str:
    b = p.first_blocking
    if not b:
        return ""
    conf = ", ".join(_num(Q(x)) for x in b["configuration_exact"])
    why = "; ".join(b["reasons"]) or b["class"]
    return f"; first blocking sample #{b['index']} at ({conf}): {b['class']}: {why}"


def _short_line(r: MarginResult) -> str:
    if r.absent:
        return "absent (all its bounds are zero)"
    if r.lo is None:
        return f"no feasible scale (at 0: {r.hi.path_class or r.hi.status})"
    above = ("reached --max-scale" if r.hi is None else
             f"at {_num(r.hi.scale)}: {r.hi.path_class or r.hi.status}")
    flag = "" if r.monotone_in_probes else " (probes NOT monotone)"
    return f"s = {_num(r.scale)} ({r.lo.path_class}); {above}{flag}"
