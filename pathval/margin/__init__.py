"""Tolerance margins: by how much can the uncertainty bounds grow before the path fails?

:func:`margin` searches for a factor ``s`` such that the task with the bounds of the
uncertainty sources (a)-(e) of ``docs/model.md`` multiplied by ``s`` (and, when asked, the
width of the friction interval, about its midpoint) is feasible, while a slightly larger
factor is not. Every probe is a full certified path evaluation
(:func:`pathval.evaluation.run.evaluate_path`) of the scaled task, re-validated by the loader
first (:func:`scale_task`). Scales are exact rationals (``fmpq``), probes are chosen as
short decimals so that the scaled bounds stay readable.

The search (:func:`~pathval.margin.search.search_scales`):

1. probe s = 1 (the task as given) and s = 0 (no uncertainty);
2. if s = 1 is feasible, probe 2, 4, 8, ... up to ``max_scale``; if it is not but s = 0
   is, probe 1/2, 1/4, ... down to ``min_scale``; that gives a bracket;
3. shrink the bracket by k-section: each round probes ``probes_per_round`` scales inside it
   at once (they run in parallel on the runner's workers), until
   ``s_above - s <= precision * s``.

The probes depend only on the task and the options, never on the number of workers, so a
run on a cluster gives exactly the serial result. ``probes_per_round`` (default 2, the
cores of the reference machine) is the k of the k-section; set it to the number of workers
for the shortest wall time.

At every step the bracket is (the last feasible probe, the first probe that is not
feasible) in increasing scale, above the anchor (1 when feasible, else 0).

**What the result guarantees** (certified, like every verdict of pathval): the task scaled
by ``scale`` was verified feasible (class ``class_at``), and the task scaled by
``scale_above`` was verified not feasible (class ``class_above``), or is not a valid task
(``limit = "invalid"``: a scaled tolerance may make a polygon non-simple, or the friction
interval would go below 0), with ``scale_above - scale <= precision * scale``. When the
search reached ``max_scale`` with every probe feasible, ``class_above`` is None (``limit =
"max_scale"``). **What it does not guarantee:** feasibility is not monotone in the scale in
general (the class may change back and forth: certified enclosures and the §3.1 rules do
not shrink in lockstep), so scales between the probes, and scales above ``scale_above``,
were not checked; ``monotone_in_probes`` says whether the probes that were made are
consistent with monotonicity, and :func:`scan` checks a grid. The bracket is the *first*
failure above the anchor among the probes, the conservative choice.

``per_source=True`` also searches each source alone, the others held at their bounds
(factor 1). Probes of all the searches of one round go to the runner together.

The package follows the steps: ``scaling`` (the sources and :func:`scale_task`), ``probes``
(one verification, :class:`Probe`, the choice of short decimal scales), ``search`` (one
search as a generator), ``results`` (:class:`MarginResult`, :class:`MarginReport`), ``driver``
(:func:`margin`, :func:`scan`), ``writing`` (``--write-scaled``) and ``plot`` (the figure;
matplotlib, optional). An interface-level package: it may use every stage of the pipeline and
:mod:`pathval.interface`'s exit codes, failure rule and file writing.
"""

from .scaling import SOURCES, FRICTION, SOURCE_NAMES, MarginError, has_source, scale_task
from .probes import FEASIBLE, INFEASIBLE, INVALID, ERROR, Probe, shortest_decimal_between
from .search import (DEFAULT_PRECISION, DEFAULT_MAX_SCALE, DEFAULT_PROBES_PER_ROUND, MIN_SCALE,
                     search_scales)
from .results import MarginResult, MarginReport
from .driver import check_margin_options, margin, scan
from .writing import check_write_target, write_scaled_task
from ..report.path_report import exact_text

__all__ = [
    "SOURCES",
    "FRICTION",
    "SOURCE_NAMES",
    "DEFAULT_PRECISION",
    "DEFAULT_MAX_SCALE",
    "DEFAULT_PROBES_PER_ROUND",
    "MIN_SCALE",
    "FEASIBLE",
    "INFEASIBLE",
    "INVALID",
    "ERROR",
    "MarginError",
    "Probe",
    "MarginResult",
    "MarginReport",
    "scale_task",
    "has_source",
    "shortest_decimal_between",
    "search_scales",
    "margin",
    "scan",
    "write_scaled_task",
    "check_write_target",
    "check_margin_options",
    "exact_text",
]
