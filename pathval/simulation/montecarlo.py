"""Monte-Carlo rollouts beside the certified verdict: :func:`simulate`.

Each rollout draws a realization (:func:`pathval.simulation.realization.sample_realization`,
rollout ``i`` from ``numpy.random.default_rng([seed, i])``) and runs the damping
controller in the engine (:func:`pathval.simulation.engine.rollout`). The certified
verdict of the same task (:func:`pathval.report.path_report.evaluate_path`) is set beside
the counts.

**Defects.** A failing rollout of a path certified *free* or *compliant* contradicts the
certificate (the motion is promised for every realization), and so does a penetration on a
*guarded* path; each is a defect, of pathval or of the simulator, reported with the seed and
index that reproduce it. A guarded path promises only that a blocking contact is known
with certainty, so a jam or a missed goal there is the blocking contact, not a defect. An
ambiguous path promises nothing: its failures are findings.

**Quasi-static check.** The ``step_check`` rollouts with the longest contact, and every
failing one (up to 20), are run again with half the time step; the outcome (success or the kind of failure)
must be the same, and the report gives how many agree and the largest difference of their
final configurations.
"""

from __future__ import annotations

import heapq
import math
import time
from dataclasses import dataclass, field

from ..errors import InputError
from ..interface.exits import EXIT_DEFECT, EXIT_NOT_FEASIBLE, EXIT_OK
from ..report.path_report import evaluate_path
from .engine import (Rollout, Tolerances, check_float_task, default_tolerances,
                     require_pymunk, rollout)
from .realization import realization_rng, sample_realization

__all__ = ["SimulationReport", "simulate", "is_defect"]

_CERTIFIED_MOTION = ("free", "compliant")


def is_defect(path_class: str, r: Rollout) -> bool:
    """Does the failed rollout ``r`` contradict the certified ``path_class``? (module
    docstring)."""
    if r.succeeded:
        return False
    if path_class in _CERTIFIED_MOTION:
        return True
    return path_class == "guarded" and r.failure == "penetration"


@dataclass
class SimulationReport:
    """What :func:`simulate` found. ``kept``: the rollouts kept for drawing (the first
    ones and every failure); ``step_check``: the halved-step comparison."""

    task: object
    seed: int
    tolerances: Tolerances
    rollouts: int
    succeeded: int
    failures: list = field(default_factory=list)
    kinds: dict = field(default_factory=dict)
    max_deviation: float = 0.0
    max_growth: float = 0.0
    with_contact: int = 0
    path_class: str | None = None
    feasible: bool | None = None
    defects: list = field(default_factory=list)
    step_check: dict = field(default_factory=dict)
    time_rollouts: float = 0.0
    time_verification: float = 0.0
    kept: list = field(default_factory=list)
    engine: str = ""

    @property
    def exit_code(self) -> int:
        """0 every rollout succeeded, 1 some failed, 3 a defect (a failure that contradicts
        the certified verdict)."""
        if self.defects:
            return EXIT_DEFECT
        return EXIT_OK if self.succeeded == self.rollouts else EXIT_NOT_FEASIBLE

    def as_dict(self) -> dict:
        return {
            "task": self.task.name,
            "source": self.task.source,
            "engine": self.engine,
            "seed": self.seed,
            "rollouts": self.rollouts,
            "succeeded": self.succeeded,
            "failed": self.rollouts - self.succeeded,
            "failures": self.failures,
            "failure_kinds": self.kinds,
            "max_deviation": self.max_deviation,
            "max_deviation_growth": self.max_growth,
            "rollouts_with_contact": self.with_contact,
            "path_class": self.path_class,
            "feasible": self.feasible,
            "defects": self.defects,
            "step_check": self.step_check,
            "tolerances": self.tolerances.as_dict(),
            "time": {"rollouts": self.time_rollouts, "verification": self.time_verification},
            "exit_code": self.exit_code,
        }

    def summary(self) -> str:
        t = self.task
        failed = self.rollouts - self.succeeded
        kinds = ", ".join(f"{k} {v}" for k, v in sorted(self.kinds.items())) or "none"
        lines = [f"task: {t.name}" + (f" ({t.source})" if t.source else ""),
                 f"certified verdict: {self.path_class} "
                 f"({'feasible' if self.feasible else 'not feasible'})",
                 f"rollouts: {self.rollouts} ({self.engine}, seed {self.seed}, dt "
                 f"{self.tolerances.dt:.3g}): succeeded {self.succeeded}, failed {failed} "
                 f"({kinds}); {self.with_contact} touched an obstacle",
                 f"worst deviation from the nominal path: {self.max_deviation:.4g}, largest "
                 f"growth beyond the start's grasp error: {self.max_growth:.3g} (goal "
                 f"tolerance {self.tolerances.goal:.3g}, penetration tolerance "
                 f"{self.tolerances.penetration:.3g})"]
        sc = self.step_check
        if sc:
            lines.append(f"quasi-static check (dt halved to {sc['dt']:.3g}): {sc['agree']} of "
                         f"{sc['checked']} rollouts ({sc['with_contact']} with contact) give "
                         "the same outcome; final "
                         f"configurations differ by at most {sc['max_final_difference']:.3g}")
            for d in sc["disagreements"][:5]:
                lines.append(f"  NOT quasi-static: rollout {d['index']} gives {d['dt']} at dt and "
                             f"{d['dt/2']} at dt/2 (try a smaller --dt)")
        for f in self.failures[:5]:
            lines.append(f"  failed rollout {f['index']} (seed {f['seed']}): {f['reason']}")
        if len(self.failures) > 5:
            lines.append(f"  ... {len(self.failures) - 5} more failed rollouts (--format json "
                         "lists them)")
        for d in self.defects:
            lines.append(f"DEFECT: the path is certified {self.path_class} but rollout "
                         f"{d['index']} failed: {d['reason']}; reproduce with: pathval "
                         f"simulate {t.source or 'TASK'} --seed {d['seed']} --index {d['index']}")
        lines.append(f"time: {self.time_rollouts:.2f} s for {self.rollouts} rollouts, "
                     f"{self.time_verification:.2f} s for the certified verification")
        return "\n".join(lines)


def _metric_difference(a, b, L2) -> float:
    return math.sqrt((a[0] - b[0]) ** 2 + (a[1] - b[1]) ** 2 + L2 * (a[2] - b[2]) ** 2)


def simulate(task, rollouts: int = 100, *, seed: int = 0, dt: float | None = None,
             index: int | None = None, step_check: int = 10, keep: int = 40,
             verify: bool = True, progress=None) -> SimulationReport:
    """Run ``rollouts`` Monte-Carlo rollouts of ``task`` (or only rollout ``index``) and
    set them beside the certified verdict (module docstring). ``dt``: the time step
    (default :func:`default_tolerances`); ``step_check``: how many rollouts are re-run
    with half the step; ``keep``: how many trajectories to keep for the figure;
    ``verify``: also run the certified verification (``path_class``); ``progress``: a
    callable ``progress(done, total)``."""
    require_pymunk()
    import pymunk

    if isinstance(rollouts, bool) or not isinstance(rollouts, int) or rollouts < 1:
        raise InputError(f"rollouts: expected a positive integer, got {rollouts!r}")
    check_float_task(task, "simulate")
    tol = default_tolerances(task, dt)
    rep = SimulationReport(task, seed, tol, 0, 0, engine=f"pymunk {pymunk.version}")
    if verify:
        t0 = time.perf_counter()
        pr = evaluate_path(task)
        rep.time_verification = time.perf_counter() - t0
        rep.path_class, rep.feasible = pr.path_class, pr.feasible
    L2 = float(task.control.b_theta / task.control.b)
    indices = [index] if index is not None else range(rollouts)
    longest: list = []   # heap of the step_check rollouts with the longest contact
    failed: list = []    # the first 20 failed rollouts (for the step check)
    t0 = time.perf_counter()
    for k, i in enumerate(indices):
        real = sample_realization(task, realization_rng(seed, i), seed=seed, index=i)
        r = rollout(task, real, tolerances=tol)
        if step_check > 0:
            item = (r.contact_time, -i, i, r)
            if len(longest) < step_check:
                heapq.heappush(longest, item)
            elif item[:2] > longest[0][:2]:
                heapq.heapreplace(longest, item)
        if not r.succeeded and len(failed) < 20:
            failed.append((i, r))
        rep.rollouts += 1
        rep.max_deviation = max(rep.max_deviation, r.max_deviation)
        rep.max_growth = max(rep.max_growth, r.deviation_growth)
        rep.with_contact += bool(r.contact_time > 0)
        if r.succeeded:
            rep.succeeded += 1
        else:
            rep.kinds[r.failure] = rep.kinds.get(r.failure, 0) + 1
            entry = {"index": i, "seed": seed, "failure": r.failure, "reason": r.reason,
                     "realization": real.as_dict()}
            rep.failures.append(entry)
            if rep.path_class is not None and is_defect(rep.path_class, r):
                rep.defects.append(entry)
        if len(rep.kept) < keep or not r.succeeded:
            rep.kept.append(r)
        if progress is not None:
            progress(k + 1, len(indices))
    rep.time_rollouts = time.perf_counter() - t0
    if step_check > 0:
        rep.step_check = _step_check(task, tol, longest, failed, L2)
    return rep


def _step_check(task, tol, longest, failed, L2) -> dict:
    """The quasi-static check: the rollouts with the most contact first (free flight
    trivially agrees), then the failed ones (up to 20), re-run with half the step; how
    many agree on the outcome, and the largest difference of the final configurations."""
    ranked = [(i, r) for _, _, i, r in sorted(longest, key=lambda x: (-x[0], x[2]))]
    chosen = {i for i, _ in ranked}
    check = ranked + [x for x in failed if x[0] not in chosen]
    agree, worst = 0, 0.0
    disagree = []
    for i, r in check:
        r2 = rollout(task, r.realization, tolerances=tol.halved())
        same = r2.failure == r.failure
        agree += same
        if not same:
            disagree.append({"index": i, "dt": r.failure or "success",
                             "dt/2": r2.failure or "success"})
        worst = max(worst, _metric_difference(r.final_configuration,
                                              r2.final_configuration, L2))
    return {"dt": tol.dt / 2, "checked": len(check), "agree": agree,
            "with_contact": sum(r.contact_time > 0 for _, r in check),
            "max_final_difference": worst, "disagreements": disagree}
