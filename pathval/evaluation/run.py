"""Path-Evaluation (paper §3.3): every sample of the nominal path and every piece of it.

:func:`evaluate_path` samples the nominal path (:func:`~pathval.evaluation.evaluate.discretize_path`),
classifies every sample (:func:`~pathval.evaluation.evaluate.evaluate_samples`, or one at a time with
:func:`~pathval.evaluation.evaluate.evaluate_configuration` in exact mode), the pieces of the
continuous motion between them (:func:`~pathval.evaluation.evaluate.evaluate_pieces`) and the path
with the table of §3.1 (:func:`~pathval.evaluation.evaluate.path_class_of`). It chooses the
arithmetic: float intervals first with exact re-runs of what they leave undecided (certified),
exact intervals only (exact, or a task with numbers floats cannot hold:
:func:`fits_float_path`), or uncertified floats (benchmarks). Unlike the paper's pseudo-code
it does not return at the first ambiguous configuration (unless asked to with
``stop_at_first_ambiguous=True``): the result lists every configuration that blocks the path.
The path class is the same either way, because "ambiguous" dominates the table.

Guarantee (certified, inherited from the configuration evaluation): a path classed ``free``
or ``compliant`` is so for every realization of the uncertainty at every sample;
``guarded`` means some sample needs a recovery motion and the contact there is identified
with certainty; ``ambiguous`` means the method could not certify the path (some sample is
ambiguous, possibly colliding, or colliding). The path is *feasible* when its class is
free, compliant or guarded and no sample is colliding.

The result is a :class:`PathEvaluation` (data and derived facts only); its JSON and text
forms are :class:`pathval.report.path_report.PathReport`'s.
"""

from __future__ import annotations

import time
from dataclasses import dataclass
from typing import Callable

from flint import fmpq

from .. import limits
from .evaluate import (
    AMBIGUOUS,
    COLLIDING,
    COMPLIANT,
    CONFIGURATION_CLASSES,
    FREE,
    GUARDED,
    ConfigurationResult,
    discretize_path,
    evaluate_configuration,
    evaluate_pieces,
    evaluate_samples,
    path_class_of,
)

__all__ = ["PathEvaluation", "evaluate_path", "fits_float_path", "FLOAT_PATH_MAGNITUDE",
           "FEASIBLE_PATH_CLASSES"]

#: Path classes that the paper calls feasible (§3.1).
FEASIBLE_PATH_CLASSES = (FREE, COMPLIANT, GUARDED)

#: Largest magnitude of a task number for which the float fast path is used (products of
#: two such numbers stay finite in float64); beyond it the evaluation is exact throughout.
FLOAT_PATH_MAGNITUDE = 10**150


def _task_numbers(task):
    yield from (x for p in task.object.vertices for x in p)
    yield task.object.tolerance
    for ob in task.obstacles:
        yield from (x for p in ob.vertices for x in p)
        yield from ob.origin
        yield ob.tolerance
        yield from (ob.placement.x, ob.placement.y, ob.placement.theta)
    u = task.uncertainty
    for pb in (u.gripper, u.object_in_gripper):
        yield from (pb.x, pb.y, pb.theta)
    yield from (u.force_sensor.force, u.force_sensor.torque)
    c = task.control
    yield from (c.b, c.b_theta, c.mu_lo, c.mu_hi, 1 / c.b, 1 / c.b_theta)
    yield from (x for p in task.path.configurations for x in p)
    yield task.path.step


def fits_float_path(task) -> bool:
    """Are all of ``task``'s numbers within :data:`FLOAT_PATH_MAGNITUDE` in magnitude
    (then :func:`evaluate_path` may use the float fast path; else it evaluates exactly)?"""
    return all(abs(x) <= FLOAT_PATH_MAGNITUDE for x in _task_numbers(task))



@dataclass(frozen=True)
class PathEvaluation:
    """The result of :func:`evaluate_path`.

    ``path_class``: "free", "compliant", "guarded" or "ambiguous" (§3.1 table);
    ``feasible``: class free/compliant/guarded and no colliding sample;
    ``configurations``: one :class:`~pathval.evaluation.evaluate.ConfigurationResult` per evaluated
    sample, in path order (all samples unless ``stopped_early``);
    ``total_samples``: the number of samples of the discretized path;
    ``seconds``: wall time of the evaluation.
    """

    task_name: str
    source: str | None
    path_class: str
    configurations: tuple[ConfigurationResult, ...]
    total_samples: int
    seconds: float
    stopped_early: bool = False
    step: fmpq | None = None
    segments: tuple = ()
    continuous: bool = False
    #: the reachable tube (:class:`pathval.tube.Tube`) when asked for, else None
    tube: object = None
    #: the class from the samples and pieces alone (the paper's question), before the
    #: tube's verdict; equal to ``path_class`` when no tube was run or it did not certify
    sampled_class: str | None = None

    # ---------------------------------------------------------------- derived facts
    @property
    def feasible(self) -> bool:
        """Free, compliant or guarded, and no sample or piece where every realization
        collides."""
        if self.tube_certified:
            return True
        return (self.path_class in FEASIBLE_PATH_CLASSES and not self.colliding
                and not any(p.result.collision == "colliding" for p in self.segments))

    @property
    def tube_certified(self) -> bool:
        """The reachable tube was run and proves that every realization ends in the goal
        region (``pathval.tube``)."""
        return self.tube is not None and self.tube.reaches_goal

    @property
    def segment_counts(self) -> dict[str, int]:
        """Number of pieces of path per class (every class present)."""
        out = {k: 0 for k in CONFIGURATION_CLASSES}
        for p in self.segments:
            out[p.cls] = out.get(p.cls, 0) + 1
        return out

    @property
    def counts(self) -> dict[str, int]:
        """Number of evaluated samples per configuration class (every class present)."""
        out = {k: 0 for k in CONFIGURATION_CLASSES}
        for r in self.configurations:
            out[r.cls] = out.get(r.cls, 0) + 1
        return out

    def _indices(self, *classes) -> tuple[int, ...]:
        return tuple(r.index for r in self.configurations if r.cls in classes)

    @property
    def guarded(self) -> tuple[int, ...]:
        """Indices of the guarded samples: a recovery motion is needed there."""
        return self._indices(GUARDED)

    @property
    def ambiguous(self) -> tuple[int, ...]:
        """Indices of the ambiguous samples (the method cannot certify them)."""
        return self._indices(AMBIGUOUS)

    @property
    def colliding(self) -> tuple[int, ...]:
        """Indices of samples whose collision status is "colliding": every realization
        penetrates an obstacle, the nominal path is not feasible there."""
        return tuple(r.index for r in self.configurations if r.collision == "colliding")

    @property
    def blocking(self) -> tuple[ConfigurationResult, ...]:
        """The samples that make the path guarded or ambiguous: the guarded, ambiguous
        and colliding ones when the path is ambiguous, the guarded ones when it is
        guarded, none otherwise."""
        if self.path_class == AMBIGUOUS:
            return tuple(r for r in self.configurations if r.cls in (AMBIGUOUS, COLLIDING))
        if self.path_class == GUARDED:
            return tuple(r for r in self.configurations if r.cls == GUARDED)
        return ()

    @property
    def configurations_per_second(self) -> float:
        n = len(self.configurations)
        return n / self.seconds if self.seconds > 0 else float("inf")


#: Samples per block when stopping at the first ambiguous sample.
_STOP_CHUNK = 64


def evaluate_path(task, *, progress: Callable[[int, int], None] | None = None,
                  stop_at_first_ambiguous: bool = False, mode: str = "certified",
                  continuous: bool = True,
                  max_samples: int = limits.MAX_SAMPLES) -> PathEvaluation:
    """Path-Evaluation of ``task``'s nominal path (paper §3.3), reporting every sample.

    Certified: the path class follows the §3.1 table from certified configuration
    classes (see :mod:`pathval.evaluation.evaluate`); a free or compliant verdict holds for every
    realization of the uncertainty. ``progress(done, total)`` is called after each sample.
    With ``stop_at_first_ambiguous`` the report stops at the first ambiguous or colliding
    sample, as the paper's pseudo-code does (the class is the same).

    ``mode="certified"`` (default) evaluates blocks of samples at once in float interval
    arithmetic and re-runs, through the same code, in exact rational intervals what the
    floats cannot settle (:func:`pathval.evaluation.evaluate.evaluate_samples`); a task with a
    number beyond :data:`FLOAT_PATH_MAGNITUDE`, outside what floats can hold, is
    evaluated in exact rational intervals only. ``mode="exact"`` runs the same code in
    exact rational interval arithmetic only (slower, same guarantees). ``mode="float"`` is
    the uncertified float arithmetic, for benchmarks only.

    ``continuous`` (default True): also classify the whole path piece by piece
    (:func:`pathval.evaluation.evaluate.evaluate_pieces`), so that the path class holds for every
    configuration of the continuous motion, not only at the samples; the path class is
    the table of §3.1 over the samples and the pieces. ``continuous=False`` gives the
    sampled verdict of the paper (it certifies the samples only). A report stopped early
    has no pieces.

    The reachable tube is added above this stage (:func:`pathval.report.path_report.evaluate_path`
    with ``tube=True``); here ``tube`` is None and ``sampled_class`` the path class.
    """
    t0 = time.perf_counter()
    if mode == "certified" and not fits_float_path(task):
        mode = "exact"  # the float fast path cannot hold these numbers: exact throughout
    samples = discretize_path(task, max_samples=max_samples)
    total = len(samples)
    results: list[ConfigurationResult] = []
    stopped = False
    if mode == "exact":  # one sample at a time, so that a stop skips the rest
        for i, (c, v) in enumerate(samples):
            r = evaluate_configuration(task, c, v, index=i)
            results.append(r)
            if progress is not None:
                progress(i + 1, total)
            if stop_at_first_ambiguous and r.cls in (AMBIGUOUS, COLLIDING) and i + 1 < total:
                stopped = True
                break
    elif stop_at_first_ambiguous:
        # blocks of 64 samples: the evaluation ends with the block of the first stop
        results = list(evaluate_samples(
            task, samples, mode=mode, progress=progress, chunk=_STOP_CHUNK,
            stop_when=lambda r: r.cls in (AMBIGUOUS, COLLIDING)))
        stopped = len(results) < total
    else:
        results = list(evaluate_samples(task, samples, mode=mode, progress=progress))
    segments: tuple = ()
    if continuous and not stopped:
        segments = tuple(evaluate_pieces(task, mode=mode, samples=samples,
                                         sample_results=results))
    sampled = path_class_of([r.cls for r in results] + [p.cls for p in segments])
    seconds = time.perf_counter() - t0
    return PathEvaluation(
        sampled_class=sampled,
        task_name=task.name,
        source=task.source,
        path_class=sampled,
        configurations=tuple(results),
        total_samples=total,
        seconds=seconds,
        stopped_early=stopped,
        step=task.path.step,
        segments=segments,
        continuous=continuous and not stopped,
    )
