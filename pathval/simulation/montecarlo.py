"""Monte-Carlo rollouts beside the certified verdict: :func:`simulate`.

Each rollout draws a realization (:func:`pathval.simulation.realization.sample_realization`,
rollout ``i`` from ``numpy.random.default_rng([seed, i])``) and runs the damping
controller in the engine (:func:`pathval.simulation.engine.rollout`). The certified
verdict of the same task (:func:`pathval.report.path_report.evaluate_path`) is set beside
the counts.

**Step convergence.** A rollout's *outcome* is success or the kind of its failure (jam,
penetration, goal missed). An outcome is only reported once two consecutive time steps
agree on it: every rollout that fails at the default step ``dt`` is run again at
``dt/2``, and whenever the outcome changes between ``dt/2^(k-1)`` and ``dt/2^k`` it is run
at ``dt/2^(k+1)``, up to ``max_halvings`` halvings (:data:`MAX_HALVINGS`, default 4:
the finest step is ``dt/16``). The outcome the two finest steps agree on is the rollout's
outcome (its statistics are those of the finest run); a rollout whose outcome still
changes at the last halving is *not converged*, counted apart (neither a failure nor a
success). A failure at ``dt`` that a smaller step turns into a success is an *artefact of
the step*, counted and listed, not reported as a failure. The outcome thresholds
(penetration, goal, jam) and the contact-correction rate per unit time stay those of
``dt`` at every step (:meth:`~pathval.simulation.engine.Tolerances.halved`). A success at
``dt`` is not re-run (that would double the cost of every run), except the ``step_check``
sample below: a failure that only a smaller step would reveal is not searched for, but
no failure that a smaller step removes is reported.

**Defects.** A (converged) failing rollout of a path certified *free* or *compliant*
contradicts the certificate (the motion is promised for every realization), and so does a
penetration on a *guarded* path; each is a defect, of pathval or of the simulator,
reported with the seed and index that reproduce it. A guarded path promises only that a
blocking contact is known with certainty, so a jam or a missed goal there is the blocking
contact, not a defect. An ambiguous path promises nothing: its failures are findings. A
not-converged rollout is never a defect.

**The reachable tube.** When a tube is given (or the certified verification provides one:
its evaluation's ``tube``), every rollout's converged run is held against it
(:func:`pathval.simulation.tube_check.check_rollout`: each recorded sample's deviation from
the nominal configuration in the box of the tube's pieces at its path point, within the
engine's slack). The report counts the rollouts inside and outside and lists each outside
one with its first outside sample. When the tube certifies the path (``reaches_goal``: it
is complete and every realization ends in the goal) a rollout outside it contradicts the
certificate: a defect (``"defect": "outside tube"``), except a not-converged rollout.

**Quasi-static check.** The ``step_check`` rollouts with the longest contact, and every
failing one, are compared with their run at half the time step; the report gives how
many agree on the outcome and the largest difference of their final configurations. A
sampled success whose outcome changes at ``dt/2`` is converged as above (its outcome may
then become a failure, or not converged).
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
from .tube_check import TubeChecker, outside_text

__all__ = ["SimulationReport", "simulate", "is_defect", "rollout_outcome", "MAX_HALVINGS",
           "HALVINGS_LIMIT", "NOT_CONVERGED"]

_CERTIFIED_MOTION = ("free", "compliant")

#: The default bound on the halvings of the time step a rollout's outcome may take to
#: converge (the finest step is ``dt / 2**MAX_HALVINGS``).
MAX_HALVINGS = 4

#: The largest ``max_halvings`` accepted (a rollout at ``dt / 2**10`` costs 1024 at ``dt``).
HALVINGS_LIMIT = 10

#: The outcome of a rollout whose outcome still changes at the last halving.
NOT_CONVERGED = "not converged"

SUCCESS = "success"


def rollout_outcome(r: Rollout) -> str:
    """``"success"`` or the kind of the failure of ``r`` (what two steps must agree on)."""
    return r.failure or SUCCESS


def _outcome_is_defect(path_class: str, outcome: str) -> bool:
    if outcome in (SUCCESS, NOT_CONVERGED):
        return False
    if path_class in _CERTIFIED_MOTION:
        return True
    return path_class == "guarded" and outcome == "penetration"


def is_defect(path_class: str, r: Rollout) -> bool:
    """Does the failed rollout ``r`` contradict the certified ``path_class``? (module
    docstring)."""
    return _outcome_is_defect(path_class, rollout_outcome(r))


def _converge(task, runs: list, halvings: int) -> tuple[list, bool]:
    """Extend ``runs`` (rollouts of one realization at ``dt``, ``dt/2``, …) with halved
    steps until the two finest agree on the outcome or ``halvings`` halvings are spent;
    the runs and whether they converged."""
    while True:
        if len(runs) >= 2 and rollout_outcome(runs[-1]) == rollout_outcome(runs[-2]):
            return runs, True
        if len(runs) > halvings:
            return runs, False
        last = runs[-1]
        runs.append(rollout(task, last.realization, tolerances=last.tolerances.halved()))


@dataclass
class SimulationReport:
    """What :func:`simulate` found. ``kept``: the rollouts kept for drawing (the first
    ones and every failure); ``step_check``: the halved-step comparison; ``artefacts``:
    the rollouts that failed at ``dt`` and succeed at a smaller step; ``not_converged``:
    the rollouts whose outcome did not settle within ``max_halvings``; ``steps_used``:
    how many rollouts settled at each time step. ``tube``: the reachable tube the
    rollouts were checked against (None: no check); ``tube_inside``: how many stayed in
    it; ``tube_outside``: the others, each with its first outside sample;
    ``tube_samples``, ``tube_uncovered``, ``tube_skipped``: the samples checked, beyond
    the tube's pieces, after a penetration (:class:`~pathval.simulation.tube_check.TubeCheck`)."""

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
    time_reruns: float = 0.0
    time_verification: float = 0.0
    kept: list = field(default_factory=list)
    engine: str = ""
    max_halvings: int = MAX_HALVINGS
    artefacts: list = field(default_factory=list)
    not_converged: list = field(default_factory=list)
    steps_used: dict = field(default_factory=dict)
    reruns: int = 0
    tube: object = None
    tube_inside: int = 0
    tube_outside: list = field(default_factory=list)
    tube_samples: int = 0
    tube_uncovered: int = 0
    tube_skipped: int = 0

    @property
    def exit_code(self) -> int:
        """0 every rollout succeeded, 1 some failed or did not converge, 3 a defect (a
        converged failure that contradicts the certified verdict)."""
        if self.defects:
            return EXIT_DEFECT
        return EXIT_OK if self.succeeded == self.rollouts else EXIT_NOT_FEASIBLE

    def convergence_dict(self) -> dict:
        dt = self.tolerances.dt
        return {"dt": dt, "max_halvings": self.max_halvings,
                "finest_dt": dt / 2 ** self.max_halvings,
                "converged_failures": len(self.failures),
                "artefacts_removed": len(self.artefacts), "artefacts": self.artefacts,
                "not_converged": len(self.not_converged),
                "not_converged_rollouts": self.not_converged,
                "reruns": self.reruns,
                "steps_used": [{"dt": d, "rollouts": n}
                               for d, n in sorted(self.steps_used.items(), reverse=True)]}

    def tube_dict(self) -> dict | None:
        """The JSON ``"tube_check"``: None without a tube; else the tube's ``complete``,
        ``reaches_goal``, ``pieces``, ``failure``, and the counts of the check."""
        tb = self.tube
        if tb is None:
            return None
        f = tb.failure
        return {"complete": tb.complete, "reaches_goal": tb.reaches_goal,
                "pieces": len(tb.pieces),
                "failure": {"at": f.at.as_str(), "kind": f.kind, "reason": f.reason} if f else None,
                "checked": self.tube_inside + len(self.tube_outside),
                "inside": self.tube_inside, "outside": len(self.tube_outside),
                "outside_rollouts": self.tube_outside, "samples": self.tube_samples,
                "uncovered_samples": self.tube_uncovered,
                "skipped_samples": self.tube_skipped}

    def as_dict(self) -> dict:
        return {
            "task": self.task.name,
            "source": self.task.source,
            "engine": self.engine,
            "seed": self.seed,
            "rollouts": self.rollouts,
            "succeeded": self.succeeded,
            "failed": len(self.failures),
            "not_converged": len(self.not_converged),
            "artefacts_removed": len(self.artefacts),
            "failures": self.failures,
            "failure_kinds": self.kinds,
            "max_deviation": self.max_deviation,
            "max_deviation_growth": self.max_growth,
            "rollouts_with_contact": self.with_contact,
            "path_class": self.path_class,
            "feasible": self.feasible,
            "defects": self.defects,
            "step_check": self.step_check,
            "convergence": self.convergence_dict(),
            "tube_check": self.tube_dict(),
            "tolerances": self.tolerances.as_dict(),
            "time": {"rollouts": self.time_rollouts, "verification": self.time_verification,
                     "reruns": self.time_reruns},
            "exit_code": self.exit_code,
        }

    def summary(self) -> str:
        t = self.task
        kinds = ", ".join(f"{k} {v}" for k, v in sorted(self.kinds.items())) or "none"
        nc = f", not converged {len(self.not_converged)}" if self.not_converged else ""
        lines = [f"task: {t.name}" + (f" ({t.source})" if t.source else ""),
                 f"certified verdict: {self.path_class} "
                 f"({'feasible' if self.feasible else 'not feasible'})",
                 f"rollouts: {self.rollouts} ({self.engine}, seed {self.seed}, dt "
                 f"{self.tolerances.dt:.3g}): succeeded {self.succeeded}, failed "
                 f"{len(self.failures)} ({kinds}){nc}; {self.with_contact} touched an obstacle",
                 f"worst deviation from the nominal path: {self.max_deviation:.4g}, largest "
                 f"growth beyond the start's grasp error: {self.max_growth:.3g} (goal "
                 f"tolerance {self.tolerances.goal:.3g}, penetration tolerance "
                 f"{self.tolerances.penetration:.3g})"]
        lines += self._convergence_lines()
        lines += self._step_check_lines()
        lines += self._tube_lines()
        for f in self.failures[:5]:
            lines.append(f"  failed rollout {f['index']} (seed {f['seed']}): {f['reason']}")
        if len(self.failures) > 5:
            lines.append(f"  ... {len(self.failures) - 5} more failed rollouts (--format json "
                         "lists them)")
        for d in self.defects:
            what = (f"the tube certifies the path but rollout {d['index']} leaves it"
                    if d.get("defect") == "outside tube" else
                    f"the path is certified {self.path_class} but rollout {d['index']} failed")
            lines.append(f"DEFECT: {what}: {d['reason']}; reproduce with: pathval "
                         f"simulate {t.source or 'TASK'} --seed {d['seed']} --index {d['index']}")
        lines.append(f"time: {self.time_rollouts:.2f} s for {self.rollouts} rollouts ("
                     f"{self.time_reruns:.2f} s of it re-running at smaller steps), "
                     f"{self.time_verification:.2f} s for the certified verification")
        return "\n".join(lines)

    def _convergence_lines(self) -> list:
        dt = self.tolerances.dt
        used = ", ".join(f"{d:.3g} ({n})" for d, n in sorted(self.steps_used.items(),
                                                            reverse=True))
        lines = [f"step convergence (each failure confirmed at a halved step, up to "
                 f"{self.max_halvings} halvings, dt/{2 ** self.max_halvings} = "
                 f"{dt / 2 ** self.max_halvings:.3g}): converged failures {len(self.failures)}, "
                 f"failures at dt removed by a smaller step {len(self.artefacts)}, not "
                 f"converged {len(self.not_converged)}; finest step run: {used or 'none'}"]
        for a in self.artefacts[:5]:
            lines.append(f"  artefact of the step: rollout {a['index']} gives {a['at_dt']} at "
                         f"dt and success from dt {a['converged_dt']:.3g}")
        for a in self.not_converged[:5]:
            lines.append(f"  not converged: rollout {a['index']} (seed {a['seed']}) gives "
                         + ", ".join(f"{o} at {d:.3g}" for d, o in a["steps"]))
        return lines

    def _tube_lines(self) -> list:
        tb = self.tube
        if tb is None:
            return []
        if tb.reaches_goal:
            what = "certifies the path: every realization ends in the goal"
        elif tb.complete:
            what = "complete, does not certify the goal"
        else:
            f = tb.failure
            what = "incomplete" + (f", stops at {f.at.as_str()} ({f.kind})" if f else "")
        out = len(self.tube_outside)
        lines = [f"reachable tube ({len(tb.pieces)} pieces, {what}): "
                 f"{self.tube_inside + out} rollouts checked, inside {self.tube_inside}, "
                 f"outside {out}; {self.tube_samples} samples checked, "
                 f"{self.tube_uncovered} beyond the tube's pieces, {self.tube_skipped} after "
                 "a penetration"]
        # the outside rollouts that are defects get their DEFECT line instead
        listed = [e for e in self.tube_outside
                  if not tb.reaches_goal or e["outcome"] == NOT_CONVERGED]
        for e in listed[:5]:
            lines.append(f"  outside the tube: rollout {e['index']} (seed {e['seed']}, "
                         f"{e['outcome']}) {e['reason']}")
        if len(listed) > 5:
            lines.append(f"  ... {len(listed) - 5} more rollouts outside the tube (--format "
                         "json lists them)")
        return lines

    def _step_check_lines(self) -> list:
        sc = self.step_check
        if not sc:
            return []
        lines = [f"quasi-static check (dt halved to {sc['dt']:.3g}): {sc['agree']} of "
                 f"{sc['checked']} rollouts ({sc['with_contact']} with contact) give "
                 "the same outcome; final "
                 f"configurations differ by at most {sc['max_final_difference']:.3g}"]
        for d in sc["disagreements"][:5]:
            lines.append(f"  NOT quasi-static: rollout {d['index']} gives {d['dt']} at dt and "
                         f"{d['dt/2']} at dt/2; converged outcome: {d['converged']}")
        return lines


def _metric_difference(a, b, L2) -> float:
    return math.sqrt((a[0] - b[0]) ** 2 + (a[1] - b[1]) ** 2 + L2 * (a[2] - b[2]) ** 2)


def _pair(i, runs, converged, L2) -> tuple:
    """What the quasi-static check keeps of rollout ``i``'s first two runs."""
    a, b = runs[0], runs[1]
    final = rollout_outcome(runs[-1]) if converged else NOT_CONVERGED
    return (i, rollout_outcome(a), rollout_outcome(b), a.contact_time > 0,
            _metric_difference(a.final_configuration, b.final_configuration, L2), final)


class _Tally:
    """The accounting of converged rollouts into a :class:`SimulationReport`."""

    def __init__(self, rep: SimulationReport, seed: int, checker: TubeChecker | None = None):
        self.rep, self.seed, self.checker = rep, seed, checker
        self.tube_checks: dict = {}  # index -> (TubeCheck, outcome, entry when outside)

    def stats(self, final: Rollout) -> None:
        rep = self.rep
        rep.max_deviation = max(rep.max_deviation, final.max_deviation)
        rep.max_growth = max(rep.max_growth, final.deviation_growth)

    def add(self, i: int, runs: list, converged: bool) -> str:
        """Count rollout ``i`` by its converged outcome (and check its final run against
        the tube); the outcome."""
        o = self._count(i, runs, converged)
        if self.checker is not None:
            self.tube_checks[i] = self._tube_check(i, runs[-1], o)
        return o

    def _tube_check(self, i: int, final: Rollout, o: str) -> tuple:
        check = self.checker.check(final)
        if check.inside:
            return check, o, None
        first = check.first_outside.as_dict()
        return check, o, {"index": i, "seed": self.seed, "outcome": o,
                          "failure": final.failure, "dt": final.tolerances.dt,
                          "samples": check.samples, "samples_outside": check.outside,
                          "first_outside": first, "reason": outside_text(first),
                          "realization": final.realization.as_dict()}

    def record_tube(self) -> None:
        """The tube checks into the report: counts, outside rollouts, and a defect for
        each (converged) rollout outside a tube that certifies the path."""
        rep = self.rep
        for i in sorted(self.tube_checks):
            check, o, entry = self.tube_checks[i]
            rep.tube_samples += check.samples
            rep.tube_uncovered += check.uncovered
            rep.tube_skipped += check.skipped
            if entry is None:
                rep.tube_inside += 1
                continue
            rep.tube_outside.append(entry)
            if rep.tube.reaches_goal and o != NOT_CONVERGED:
                rep.defects.append({**entry, "defect": "outside tube"})

    def _count(self, i: int, runs: list, converged: bool) -> str:
        rep = self.rep
        final = runs[-1]
        rep.reruns += len(runs) - 1
        d = final.tolerances.dt
        rep.steps_used[d] = rep.steps_used.get(d, 0) + 1
        steps = [(r.tolerances.dt, rollout_outcome(r)) for r in runs]
        o = rollout_outcome(final) if converged else NOT_CONVERGED
        if o == SUCCESS:
            rep.succeeded += 1
            if rollout_outcome(runs[0]) != SUCCESS:
                rep.artefacts.append({"index": i, "seed": self.seed, "at_dt": steps[0][1],
                                      "converged_dt": steps[-2][0], "steps": steps})
            return o
        entry = {"index": i, "seed": self.seed, "failure": final.failure,
                 "reason": final.reason, "realization": final.realization.as_dict(),
                 "dt": steps[-2][0] if converged else d, "steps": steps}
        if o == NOT_CONVERGED:
            rep.not_converged.append(entry)
            return o
        rep.kinds[o] = rep.kinds.get(o, 0) + 1
        rep.failures.append(entry)
        if rep.path_class is not None and _outcome_is_defect(rep.path_class, o):
            rep.defects.append({**entry, "defect": "failure"})
        return o

    def remove_success(self, i: int, dt: float) -> None:
        """Un-count the success of rollout ``i`` at ``dt`` (a sampled success that a
        halved step changed)."""
        rep = self.rep
        rep.succeeded -= 1
        rep.steps_used[dt] -= 1
        if not rep.steps_used[dt]:
            del rep.steps_used[dt]


def simulate(task, rollouts: int = 100, *, seed: int = 0, dt: float | None = None,
             index: int | None = None, step_check: int = 10, keep: int = 40,
             verify: bool = True, progress=None,
             max_halvings: int = MAX_HALVINGS, tube=None,
             with_tube: bool = False) -> SimulationReport:
    """Run ``rollouts`` Monte-Carlo rollouts of ``task`` (or only rollout ``index``) and
    set them beside the certified verdict (module docstring). ``dt``: the time step
    (default :func:`default_tolerances`); ``step_check``: how many rollouts (the longest
    in contact) are compared with half the step besides the failing ones; ``keep``: how
    many trajectories to keep for the figure; ``verify``: also run the certified
    verification (``path_class``); ``progress``: a callable ``progress(done, total)``;
    ``max_halvings``: the bound of the step convergence (at least 1); ``tube``: a
    :class:`~pathval.tube.model.Tube` of ``task`` to check every rollout against (module
    docstring; default: the certified verification's tube when it provides one);
    ``with_tube``: the verification also propagates the reachable tube (``verify --tube``)."""
    require_pymunk()
    import pymunk

    if isinstance(rollouts, bool) or not isinstance(rollouts, int) or rollouts < 1:
        raise InputError(f"rollouts: expected a positive integer, got {rollouts!r}")
    if (isinstance(max_halvings, bool) or not isinstance(max_halvings, int)
            or not 1 <= max_halvings <= HALVINGS_LIMIT):
        raise InputError(f"--max-halvings: expected an integer in 1..{HALVINGS_LIMIT}, got "
                         f"{max_halvings!r}")
    check_float_task(task, "simulate")
    tol = default_tolerances(task, dt)
    rep = SimulationReport(task, seed, tol, 0, 0, engine=f"pymunk {pymunk.version}",
                           max_halvings=max_halvings)
    if verify:
        t0 = time.perf_counter()
        pr = evaluate_path(task, tube=with_tube and tube is None)
        rep.time_verification = time.perf_counter() - t0
        rep.path_class, rep.feasible = pr.path_class, pr.feasible
        tube = tube if tube is not None else getattr(pr, "tube", None)
    rep.tube = tube
    L2 = float(task.control.b_theta / task.control.b)
    indices = [index] if index is not None else range(rollouts)
    tally = _Tally(rep, seed, TubeChecker(task, tube) if tube is not None else None)
    longest: list = []   # heap of the step_check rollouts with the longest contact
    pairs: dict = {}     # index -> the quasi-static check's record of a re-run rollout
    t0 = time.perf_counter()
    for k, i in enumerate(indices):
        real = sample_realization(task, realization_rng(seed, i), seed=seed, index=i)
        r = rollout(task, real, tolerances=tol)
        rep.rollouts += 1
        rep.with_contact += bool(r.contact_time > 0)
        runs, converged = [r], True
        if rollout_outcome(r) != SUCCESS:
            t1 = time.perf_counter()
            runs, converged = _converge(task, runs, max_halvings)
            rep.time_reruns += time.perf_counter() - t1
            pairs[i] = _pair(i, runs, converged, L2)
        elif step_check > 0:
            item = (r.contact_time, -i, i, r)
            if len(longest) < step_check:
                heapq.heappush(longest, item)
            elif item[:2] > longest[0][:2]:
                heapq.heapreplace(longest, item)
        tally.stats(runs[-1])
        o = tally.add(i, runs, converged)
        if len(rep.kept) < keep or o != SUCCESS:
            rep.kept.append(runs[-1])
        if progress is not None:
            progress(k + 1, len(indices))
    if step_check > 0:
        t1 = time.perf_counter()
        _check_sample(task, longest, pairs, tally, max_halvings, L2)
        rep.time_reruns += time.perf_counter() - t1
        rep.step_check = _step_check(tol, longest, pairs)
    tally.record_tube()
    for lst in (rep.failures, rep.defects, rep.not_converged):
        lst.sort(key=lambda e: e["index"])
    rep.time_rollouts = time.perf_counter() - t0
    return rep


def _check_sample(task, longest, pairs, tally, max_halvings, L2) -> None:
    """Run the sampled successes (the longest in contact) at half the step; converge and
    re-count the ones whose outcome changes."""
    rep = tally.rep
    for _, _, i, r in sorted(longest, key=lambda x: (-x[0], x[2])):
        r2 = rollout(task, r.realization, tolerances=r.tolerances.halved())
        runs, converged = [r, r2], True
        if rollout_outcome(r2) == SUCCESS:
            rep.reruns += 1
        else:
            runs, converged = _converge(task, runs, max_halvings)
            tally.remove_success(i, r.tolerances.dt)
            tally.stats(runs[-1])
            if tally.add(i, runs, converged) != SUCCESS:
                rep.kept.append(runs[-1])
        pairs[i] = _pair(i, runs, converged, L2)


def _step_check(tol, longest, pairs) -> dict:
    """The quasi-static check: the sampled rollouts with the most contact first (free
    flight trivially agrees), then the failing ones, each against its run at half the
    step; how many agree on the outcome, and the largest difference of the final
    configurations."""
    ranked = [i for _, _, i, _ in sorted(longest, key=lambda x: (-x[0], x[2]))]
    chosen = set(ranked)
    order = ranked + sorted(i for i in pairs if i not in chosen)
    agree, worst, contact = 0, 0.0, 0
    disagree = []
    for i in order:
        _, a, b, touched, diff, final = pairs[i]
        agree += a == b
        contact += touched
        if a != b:
            disagree.append({"index": i, "dt": a, "dt/2": b, "converged": final})
        worst = max(worst, diff)
    return {"dt": tol.dt / 2, "checked": len(order), "agree": agree,
            "with_contact": contact, "max_final_difference": worst,
            "disagreements": disagree}
