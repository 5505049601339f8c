"""The reachable tube must not certify a path that physics shows failing (issue 23's
must-show: "A jamming chamferless insertion (Whitney: friction above the threshold for
its command) is not certified compliant; a slot narrower than the uncertainty is not
certified").

Each test builds a task whose failure is known by construction, confirms it with real
pymunk rollouts (:mod:`pathval.simulation`, never a mock): some realization within the
stated bounds jams or ends outside the goal region, and then asserts that
``reachable_tube`` does not certify it (``not tube.reaches_goal``) and that
``evaluate_path(task, tube=True)`` does not call the path free or compliant. Where the
tube is complete, the failing rollouts are also held against it
(:func:`pathval.simulation.tube_check.check_rollout`): the tube must contain the motion it
refuses to certify.

The physical criterion is the tube's own: the goal region is the stated
``[goal] tolerance`` (:func:`pathval.contacts.features.goal_tolerance`) about where the
zero-error realization ends, and a rollout fails when its final object pose lies outside
it in some coordinate (for the jams: the engine's jam stop, far short of the commanded
end).

What would make these fail: a tube that certifies a realization set that physics shows
jamming, landing on a top face or ending outside the stated goal (a soundness defect of
:mod:`pathval.tube`, or of the upgrade in :func:`pathval.report.path_report.evaluate_path`);
or the physics no longer showing the failure the task was built for (then the task, not
the tube, must be revisited: never weaken the tube assertion).
"""

from __future__ import annotations

import copy
import dataclasses
import importlib.util
from pathlib import Path

import pytest

pytest.importorskip("pymunk")

from pathval.contacts.features import goal_tolerance  # noqa: E402
from pathval.report.path_report import evaluate_path  # noqa: E402
from pathval.simulation import Realization, rollout  # noqa: E402
from pathval.simulation.realization import compose_pose  # noqa: E402
from pathval.simulation.tube_check import check_rollout  # noqa: E402
from pathval.task.loader import parse_task, task_from_toml_string  # noqa: E402

ROOT = Path(__file__).resolve().parents[3]
EXAMPLES = ROOT / "examples"
_spec = importlib.util.spec_from_file_location("canonical_tasks", ROOT / "tools" / "canonical_tasks.py")
ct = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(ct)


# ------------------------------------------------------------------ helpers


def _object_end(r):
    """The final pose of the actual object of rollout ``r`` (measured configuration
    composed with the realization's grasp error)."""
    return compose_pose(r.final_configuration, r.realization.grasp)


def _outside_goal(task, r, zero):
    """The coordinates ``(name, deviation, tolerance)`` in which rollout ``r`` ends outside
    the goal region: farther than ``goal_tolerance(task)`` from where the zero-error
    rollout ``zero`` ends (the region the tube certifies)."""
    g = goal_tolerance(task)
    p, z = _object_end(r), _object_end(zero)
    return [(k, p[i] - z[i], float(t)) for i, (k, t) in
            enumerate((("x", g.x), ("y", g.y), ("theta", g.theta)))
            if abs(p[i] - z[i]) > float(t)]


def _with_grasp(task, gripper):
    """The zero-error realization of ``task`` with the gripper error ``gripper`` (a pose
    at the bounds, body frame)."""
    return dataclasses.replace(Realization.nominal(task), gripper=tuple(map(float, gripper)))


def _box(b):
    return None if b is None else [(float(i.lo), float(i.hi)) for i in b]


def _assert_not_certified(task, failing):
    """The tube and the report must not certify ``task``; ``failing``: rollouts physics
    shows failing (for the messages and the containment check). Returns the tube."""
    rep = evaluate_path(task, tube=True)
    tube = rep.tube
    assert tube is not None
    why = (f"UNSOUND: the tube certifies {task.name} although rollouts fail: end "
           f"{_box(tube.end)}, goal {_box(tube.goal)}, failing rollout ends "
           f"{[_object_end(r) for r in failing[:3]]}")
    assert not tube.reaches_goal, why
    assert not rep.tube_certified, why
    assert rep.path_class not in ("free", "compliant"), why
    if tube.complete:
        # the refusal must come from enclosing the failure, not from losing it
        for r in failing:
            chk = check_rollout(task, tube, r)
            assert chk.inside, (f"rollout outside the tube of {task.name}: "
                                f"{chk.first_outside}")
    return tube


# ------------------------------------------------------------------ (a) Whitney's jam


@pytest.fixture(scope="module")
def whitney():
    """``chamferless-1-1`` of the canonical generator: a tilted peg commanded to tilt
    further while it descends, friction 0.726 above Whitney's threshold mu* = F l / (2 M)
    = 0.326 for that command (two-point contact near depth 10.4 of 20.7)."""
    d, meta = ct.generate(1, "chamferless", 1)
    assert meta["whitney_jam_expected"] and float(d["control"]["friction"]) > meta["whitney_mu_star"]
    return d, meta


@pytest.mark.slow  # 4-20 s: the tube of a contact phase
def test_whitney_jam_is_not_certified(whitney):
    """The jamming chamferless insertion: the zero-error realization and the four first
    corner realizations of the judge (every pose bound at an end) stall in pymunk at
    the two-point depth, about half-way to the commanded end; the same peg with friction
    0.3 mu* (below the threshold) does not stall there, so the jam is Whitney's. The tube
    must not certify it and the report must not call it free or compliant.

    Fails if the tube certifies a realization set that physics shows jamming (or if the
    generator's task stopped jamming in the engine). Today the tube stops at the first
    possible contact ("motion undetermined": contacts under a rotating command are not
    supported), so this also guards the day that support is added."""
    d, meta = whitney
    task = parse_task(d)
    end_y = float(task.path.configurations[-1][1])
    jams = []
    for k in (-1, 0, 1, 2, 3):
        real = Realization.nominal(task) if k < 0 else ct.corner_realization(task, k, 1)
        r = rollout(task, real)
        assert r.failure == "jam", (k, r.failure, r.reason)
        # stalled near the two-point depth, far above the commanded end
        assert _object_end(r)[1] > end_y + 5, (k, _object_end(r))
        jams.append(r)
    # the control: the same task below Whitney's threshold does not jam there
    d_low = copy.deepcopy(d)
    d_low["control"]["friction"] = ct.dec(0.3 * meta["whitney_mu_star"], 3)
    low = parse_task(d_low)
    r_low = rollout(low, Realization.nominal(low))
    assert r_low.failure != "jam" and _object_end(r_low)[1] < _object_end(jams[0])[1] - 3, (
        r_low.failure, _object_end(r_low))
    _assert_not_certified(task, jams)


# ------------------------------------------------------------------ (b) narrower than the uncertainty

# A peg 10 wide lowered 0.12 into a chamferless hole 10.1 wide (clearance 0.05 per side)
# with a gripper error of 0.1 in x: twice the clearance, so the realizations near the
# bound land on the top face. The goal allows the whole x error and 0.05 in y (ten times
# the y error): only a landing misses it.
NARROW_HOLE = """
name = "hole-narrower-than-the-uncertainty"
[object]
vertices = [[-5, 0], [5, 0], [5, 10], [-5, 10]]
[[obstacle]]
name = "left"
vertices = [[-30, -20], ["-5.05", -20], ["-5.05", 0], [-30, 0]]
[[obstacle]]
name = "right"
vertices = [["5.05", -20], [30, -20], [30, 0], ["5.05", 0]]
[uncertainty]
gripper = { x = "0.1", y = "0.005", theta = "0" }
[control]
damping = { b = "1", b_theta = "100" }
friction = "0.3"
[path]
configurations = [[0, "0.02", 0], [0, "-0.1", 0]]
step = "0.05"
[goal]
tolerance = { x = "0.1", y = "0.05", theta = "0.02" }
"""


@pytest.mark.slow  # 4-20 s: the tube of a contact phase
def test_hole_narrower_than_the_uncertainty_is_not_certified():
    """The zero-error peg enters the hole (ends at the commanded depth); with the gripper
    0.1 to either side (the bound, twice the clearance) it lands on a top face and stays
    there, tipped over the edge, about 0.08 above where the zero-error peg ends (goal:
    0.05). The tube must not certify it; the landing rollouts must lie inside it.

    Fails if the tube certifies a hole narrower than the uncertainty (a realization set
    that physics shows landing on the top face), or loses a landing realization."""
    task = task_from_toml_string(NARROW_HOLE)
    zero = rollout(task, Realization.nominal(task))
    assert zero.failure is None and abs(_object_end(zero)[1] + 0.1) < 0.005
    landed = []
    for g in ((0.1, 0.005, 0), (-0.1, 0.005, 0), (0.1, -0.005, 0), (-0.1, -0.005, 0)):
        r = rollout(task, _with_grasp(task, g))
        assert r.failure != "penetration", r.reason
        out = _outside_goal(task, r, zero)
        dy = [v for k, v, _ in out if k == "y"]
        assert dy and dy[0] > 0.06, (g, out)
        assert _object_end(r)[1] > -0.05, (g, _object_end(r))  # on the face, not in the hole
        landed.append(r)
    _assert_not_certified(task, landed)


@pytest.mark.slow
def test_generated_straight_peg_with_three_times_the_clearance_is_not_certified():
    """``chamferless-6-2`` of the canonical generator: a straight peg into a chamferless
    hole, clearance 0.235 per side, the uncertainty budget 3.15 times it (gripper, grasp,
    placement, vertex and orientation errors). Corner realizations 0 and 3 of the judge
    land on the top face (ending near y = -0.8 and -0.3 instead of -10.3, tipped by about
    0.11 rad), far outside the stated goal. The tube must not certify it (about 30 s).

    Fails if the tube certifies a hole narrower than the uncertainty as the generator
    draws it (every uncertainty source at once), or loses a landing realization."""
    d, meta = ct.generate(6, "chamferless", 2)
    assert meta["ratio"] > 3
    task = parse_task(d)
    zero = rollout(task, Realization.nominal(task))
    end_y = float(task.path.configurations[-1][1])
    assert zero.failure is None and abs(_object_end(zero)[1] - end_y) < 0.05
    landed = []
    for k in (0, 3):
        r = rollout(task, ct.corner_realization(task, k, 6))
        assert r.failure != "penetration", r.reason
        assert _object_end(r)[1] > end_y + 5, (k, _object_end(r))
        assert any(c == "y" for c, _, _ in _outside_goal(task, r, zero)), k
        landed.append(r)
    _assert_not_certified(task, landed)


# ------------------------------------------------------------------ (c) a goal tighter than the uncertainty

# A block lowered onto a floor and pressed 0.02 into it. The floor corrects y, not x:
# with friction and a normal press the gripper's x error (0.1) is carried to the end, and
# the goal allows only 0.095 in x.
TIGHT_PRESS = """
name = "press-goal-tighter-than-the-uncertainty"
[object]
vertices = [[-5, 0], [5, 0], [5, 5], [-5, 5]]
[[obstacle]]
name = "floor"
vertices = [[-30, -10], [30, -10], [30, 0], [-30, 0]]
[uncertainty]
gripper = { x = "0.1", y = "0.005", theta = "0" }
[control]
damping = { b = "1", b_theta = "100" }
friction = "0.5"
[path]
configurations = [[0, "0.01", 0], [0, "-0.02", 0]]
step = "0.03"
[goal]
tolerance = { x = "0.095", y = "0.02", theta = "0.01" }
"""


@pytest.mark.slow  # 4-20 s: the tube of a contact phase
def test_press_with_a_goal_tighter_than_the_uncertainty_is_not_certified():
    """Every realization is held by the floor (y corrected), but one with the gripper at
    x = ±0.1 ends 0.1 from the zero-error end in x: outside the goal's 0.095. The tube
    must not certify it; those rollouts must lie inside it.

    Fails if the tube certifies a goal tighter than the uncertainty allows (its end box
    narrower in x than the x error the press leaves), or loses such a realization."""
    task = task_from_toml_string(TIGHT_PRESS)
    zero = rollout(task, Realization.nominal(task))
    assert zero.failure is None
    off = []
    for g in ((0.1, 0.005, 0), (-0.1, -0.005, 0)):
        r = rollout(task, _with_grasp(task, g))
        out = _outside_goal(task, r, zero)
        dx = [v for k, v, _ in out if k == "x"]
        assert dx and abs(dx[0]) > 0.099, (g, out)
        off.append(r)
    _assert_not_certified(task, off)


# A press whose only large error is the floor's placement (0.05 in y, gripper 0.005): the
# floor holds the block where it is, up to 0.05 above or below, and the goal allows 0.01.
PLACED_PRESS = """
name = "press-floor-placement-beyond-the-goal"
[object]
vertices = [[-5, 0], [5, 0], [5, 5], [-5, 5]]
[[obstacle]]
name = "floor"
vertices = [[-30, -10], [30, -10], [30, 0], [-30, 0]]
placement = { x = "0", y = "0.05", theta = "0", origin = [0, 0] }
[uncertainty]
gripper = { x = "0.005", y = "0.005", theta = "0" }
[control]
damping = { b = "1", b_theta = "100" }
friction = "0.5"
[path]
configurations = [[0, "0.06", 0], [0, "-0.03", 0]]
step = "0.03"
[goal]
tolerance = { x = "0.01", y = "0.01", theta = "0.01" }
"""


@pytest.mark.slow
def test_press_onto_a_misplaced_floor_is_not_certified():
    """The floor placed 0.05 high holds the block 0.05 above where the zero-error block
    ends (goal: 0.01); placed 0.05 low, the block never reaches it and ends where
    commanded, 0.03 below. The tube must not certify it (about 10 s: the placement error
    makes the contact pieces many); those rollouts must lie inside it.

    Fails if the tube certifies a press whose obstacle placement error exceeds the goal
    (e.g. contracting onto the nominal surface instead of every placed one), or loses
    such a realization."""
    task = task_from_toml_string(PLACED_PRESS)
    zero = rollout(task, Realization.nominal(task))
    assert zero.failure is None
    off = []
    for dy, sign in ((0.05, 1), (-0.05, -1)):
        real = _with_grasp(task, (0, 0, 0))
        name, verts = real.obstacles[0]
        real = dataclasses.replace(real, obstacles=((name, tuple((x, y + dy) for x, y in verts)),),
                                   placements=((0.0, dy, 0.0),))
        r = rollout(task, real)
        out = _outside_goal(task, r, zero)
        ys = [v for k, v, _ in out if k == "y"]
        assert ys and sign * ys[0] > 0.02, (dy, out)
        off.append(r)
    _assert_not_certified(task, off)


@pytest.mark.slow
def test_wall_slide_with_a_goal_tighter_than_the_uncertainty_is_not_certified():
    """examples/wall_slide_certified.toml (certified with its goal, 0.3) with the goal
    tightened to 0.05 in y: the slide along the wall does not correct the gripper's y
    error (0.05), and the x error changes the friction lag (pressed deeper, held back
    more), so the corners (±0.05, ±0.05) end about 0.065 from the zero-error end in y.
    The tube must not certify it (about 10 s); those rollouts must lie inside it.

    Fails if the tube certifies a slide whose goal is tighter than the y error and lag
    spread it carries, or loses such a realization."""
    text = (EXAMPLES / "wall_slide_certified.toml").read_text()
    old = 'tolerance = { x = "0.3", y = "0.3", theta = "0.01" }'
    assert old in text
    task = task_from_toml_string(text.replace(old, old.replace('y = "0.3"', 'y = "0.05"')))
    assert float(task.goal.y) == 0.05
    zero = rollout(task, Realization.nominal(task))
    assert zero.failure is None
    off = []
    for g in ((0.05, 0.05, 0), (-0.05, -0.05, 0)):
        r = rollout(task, _with_grasp(task, g))
        out = _outside_goal(task, r, zero)
        dy = [v for k, v, _ in out if k == "y"]
        assert dy and abs(dy[0]) > 0.06, (g, out)
        off.append(r)
    _assert_not_certified(task, off)
