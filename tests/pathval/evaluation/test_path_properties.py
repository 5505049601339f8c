"""Path-level properties on the example tasks.

* An exact rigid motion of the whole task (quarter turns, translations) and the mirror
  change nothing: every sample gets the same class, and the path the same verdict.
* Larger uncertainty never improves a verdict: with every bound (a)-(e) scaled by 2 the
  path class is the same or worse in the order free < compliant < guarded < ambiguous, and
  no sample gets a better class.
A fast path that depended on the frame, or a certification that was not monotone in its
uncertainty, makes these fail. The examples' own reports are the session's
(tests/shared_reports.py); the transformed and scaled tasks are evaluated here."""

import pytest

from pathval.evaluation.evaluate import AMBIGUOUS, COLLIDING, COMPLIANT, FREE, GUARDED
from pathval.report.path_report import evaluate_path
from pathval.task.transform import transform_task

RANK = {FREE: 0, COMPLIANT: 1, GUARDED: 2, AMBIGUOUS: 3, COLLIDING: 3}
FAST = ["guarded_wedge_on_floor.toml", "peg_in_hole_compliant.toml", "free_cluttered.toml"]


@pytest.mark.parametrize("name", FAST)
@pytest.mark.parametrize("turns,shift,mirror", [(1, ("7/2", -11), False), (2, (0, 0), True)])
def test_rigid_motion_changes_nothing(name, turns, shift, mirror, example_task, example_report):
    task = example_task(name)
    a = example_report(name)
    b = evaluate_path(transform_task(task, quarter_turns=turns, translation=shift, mirror=mirror).task)
    assert [r.cls for r in a.configurations] == [r.cls for r in b.configurations]
    assert a.path_class == b.path_class


@pytest.mark.slow
@pytest.mark.parametrize("name", FAST + ["peg_in_hole_ambiguous.toml"])
def test_larger_uncertainty_never_improves_the_verdict(name, example_task, example_report):
    task = example_task(name)
    a = example_report(name)
    b = evaluate_path(task.with_uncertainty_scaled(2))
    assert RANK[b.path_class] >= RANK[a.path_class]
    for ra, rb in zip(a.configurations, b.configurations):
        assert RANK[rb.cls] >= RANK[ra.cls], (ra.index, ra.cls, rb.cls)
