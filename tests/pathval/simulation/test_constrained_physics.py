"""The physics check of the constrained error-corrective test, a small deterministic slice
of tools/check_constrained_physics.py (which runs 500+ rollouts; docs/testing.md).

Generated sliding tasks (a peg pushed along a face while pressing into it) that the test
certifies COMPLIANT and the paper's test does not; for sampled realizations the damping
controller is rolled out in pymunk (pathval.simulation, the i15 engine) for the actual
object and for the nominal constrained motion of the same realization (its pose error set
to zero), with the damping law about the object's reference point (pathval's model). The
deviation between the two, once both are in their maintained contact, must not grow by
more than the simulation's own error (twice the deeper penetration, plus the difference
of the growth between the pair rolled out at the time step and at half of it).

What makes it fail: a certified path whose realizations drift apart from the constrained
nominal motion. The first test takes two flush slides (the face on the wall: what the test
certifies). The second breaks the test on purpose (every contact treated as free of
rotation error, ``--break rigid`` of the tool): it then certifies a task with a 0.024 rad
orientation error, and the rollouts catch it. The third removes the rotation gate
(``--break turn``): a tilted slide with no orientation error is then certified, and the
realization the tool found drifts.
"""

import importlib.util
import sys
from pathlib import Path

import numpy as np
import pytest

pytest.importorskip("pymunk")
pytestmark = pytest.mark.slow  # pymunk rollouts

from pathval.report.path_report import evaluate_path  # noqa: E402
from pathval.simulation import default_tolerances, realization_rng, sample_realization  # noqa: E402
from pathval.task.loader import parse_task  # noqa: E402

_TOOL = Path(__file__).resolve().parents[3] / "tools" / "check_constrained_physics.py"
_spec = importlib.util.spec_from_file_location("check_constrained_physics", _TOOL)
check = importlib.util.module_from_spec(_spec)
sys.modules.setdefault("check_constrained_physics", check)
_spec.loader.exec_module(check)


def _task(i):
    return parse_task(check._vertices_ccw(check.generate(1, i)), f"<generated {i}>")


def _growths(task, indices):
    """(growth, allowed) per realization index that settles in contact."""
    tol = default_tolerances(task, float(task.path.step) / 40)
    L2 = float(task.control.b_theta / task.control.b)
    out, halving = [], None
    for j in indices:
        real = sample_realization(task, realization_rng(7, j))
        ra, rp = check.pair(task, real, tol)
        g = check.growth(task, ra, rp, L2, tol.dt)
        if g is None:
            continue
        gr, t0, e = g
        if halving is None:  # the integration error of the growth, from the first pair
            ha, hp = check.pair(task, real, tol.halved())
            halving = abs(check.growth(task, ha, hp, L2, tol.dt / 2)[0] - gr)
        pen = max(ra.max_penetration, rp.max_penetration)
        out.append((gr, pen))
    return [(gr, 2 * pen + halving) for gr, pen in out]


@pytest.mark.parametrize("i", [4, 6])
def test_certified_slides_do_not_drift_from_the_constrained_motion(i):
    task = _task(i)
    assert task.uncertainty.gripper.theta == 0
    assert evaluate_path(task).path_class == "compliant"
    assert evaluate_path(task.replace(corrective="paper"), continuous=False).path_class != "compliant"
    res = _growths(task, range(6))
    assert len(res) >= 3, res  # most realizations reach the face
    assert all(gr <= allowed for gr, allowed in res), res


def test_the_check_catches_a_test_that_ignores_rotation_errors(monkeypatch):
    task = _task(27)
    assert task.uncertainty.gripper.theta > 0
    assert evaluate_path(task).path_class != "compliant"
    import pathval.motion.corrective as corrective
    orig = corrective.constrained_margins

    def broken(td, G, v_rel, mode_A, act, kinds, rigid, step):
        m, h, s, still = orig(td, G, v_rel, mode_A, act, np.zeros_like(kinds),
                              np.ones_like(rigid), step)
        return m, h, s, np.ones_like(still)

    monkeypatch.setattr(corrective, "constrained_margins", broken)
    assert evaluate_path(task).path_class == "compliant"  # the broken test certifies it
    monkeypatch.undo()
    res = _growths(task, range(12))
    assert any(gr > allowed for gr, allowed in res), res


def test_a_turning_slide_drifts_and_is_not_certified(monkeypatch):
    """The generated tilted slide slide-1-9 (one corner on the face, no orientation error,
    b_θ = 25): without the rotation gate (``--break turn`` of the tool, E' used where the
    compliant motion turns) the test certified it, and the physics check found the
    realization below, whose deviation from the constrained motion grows beyond the
    simulation's error: the actual object reaches the face after the reference, which has
    turned meanwhile (proofs/constrained_corrective.py, claim 8). With the gate the path
    is not certified. Fails if the gate is removed (the first assertion) or if this
    realization stopped drifting (then the demonstration is gone)."""
    from pathval.simulation import realization_rng as rr

    task = _task(9)
    assert task.uncertainty.gripper.theta == 0
    assert evaluate_path(task).path_class != "compliant"
    import pathval.motion.corrective as corrective
    orig = corrective.constrained_margins

    def no_gate(td, G, v_rel, mode_A, act, kinds, rigid, step):
        m, h, s, still = orig(td, G, v_rel, mode_A, act, kinds, rigid, step)
        return m, h, s, np.ones_like(still)

    monkeypatch.setattr(corrective, "constrained_margins", no_gate)
    assert evaluate_path(task).path_class == "compliant"  # certified without the gate
    monkeypatch.undo()
    tol = default_tolerances(task, float(task.path.step) / 40)
    L2 = float(task.control.b_theta / task.control.b)
    real = sample_realization(task, rr(1, 3024))  # the tool's realization key
    ra, rp = check.pair(task, real, tol)
    gr = check.growth(task, ra, rp, L2, tol.dt)[0]
    ha, hp = check.pair(task, real, tol.halved())
    halving = abs(check.growth(task, ha, hp, L2, tol.dt / 2)[0] - gr)
    allowed = 2 * max(ra.max_penetration, rp.max_penetration) + halving
    assert gr > allowed, (gr, allowed)
