"""The reachable tube (pathval.tube) against independent oracles: closed-form motions,
exact linear algebra, shapely's polygon overlap and pymunk rollouts."""

from __future__ import annotations

import math
import random
from pathlib import Path

import pytest
from flint import fmpq, fmpq_mat

from exactgeo import Interval, Q
from pathval import load_task
from pathval.contacts.features import body_pose_error_bound
from pathval.report.path_report import evaluate_path
from pathval.task.loader import parse_task
from pathval.tube import reachable_tube
from pathval.tube.effective import world_box_of_body
from pathval.tube.shave import shave
from pathval.tube.velocity import solve_linear

EXAMPLES = Path(__file__).resolve().parents[3] / "examples"


def _wall_task(*, tol="0", gripper=("0", "0"), mu="0.3", goal=None, push="-0.05", start="0"):
    d = {
        "name": "wall-slide",
        "object": {"vertices": [[-5, -5], [5, -5], [5, 5], [-5, 5]], "tolerance": tol},
        "obstacle": [{"name": "wall", "vertices": [[-40, -20], [-5, -20], [-5, 60], [-40, 60]],
                      "tolerance": tol}],
        "uncertainty": {"gripper": {"x": gripper[0], "y": gripper[1], "theta": "0"}},
        "control": {"damping": {"b": "1", "b_theta": "400"}, "friction": mu},
        "path": {"configurations": [[start, 0, 0], [push, "41.5", 0]], "step": "0.5"},
    }
    if goal is not None:
        d["goal"] = {"tolerance": {"x": goal, "y": goal, "theta": "0.01"}}
    return parse_task(d)


def test_free_path_tube_is_the_initial_domain():
    """In free space the gripper and grasp errors are carried unchanged (body frame): every
    piece's box is the initial domain at the piece's angles, the end is inside the goal
    and the path is certified free. Fails if free space moved the box, if a contact were
    wrongly found, or if the goal logic rejected a tube equal to the initial domain."""
    task = load_task(EXAMPLES / "free_cluttered.toml")
    tube = reachable_tube(task)
    assert tube.complete and tube.reaches_goal and not tube.touches
    bound = body_pose_error_bound(task)
    for p in tube.pieces:
        assert all(d.lo < 0 < d.hi for d in p.deviation)
        X = max(bound[0], bound[1])
        assert all(d.hi - d.lo <= 2 * (bound[0] + bound[1]) + Q("1e-6") for d in p.deviation[:2])
        assert p.deviation[0].hi >= min(bound[0], bound[1]) - X * Q("1e-6")
    rep = evaluate_path(task, tube=True)
    assert rep.path_class == "free" and rep.tube_certified
    assert rep.as_dict()["tube_summary"]["reaches_goal"] is True


@pytest.mark.slow
def test_zero_uncertainty_wall_slide_matches_the_closed_form():
    """A flush block slid up a wall while commanded 0.05 into it, μ = 0.3, no uncertainty:
    the wall holds it (x deviation +0.05 at the end) and the friction of the pressing force
    f_n = b·0.05 holds it back by μ·0.05 = 0.015 (u_y = −μ f_n / b over unit time), with
    no rotation. The tube's end must contain (0.05, −0.015, 0) and be thin. Fails if the
    face slide's joint velocity, the C-surface contraction or the lag were wrong."""
    tube = reachable_tube(_wall_task())
    assert tube.complete and tube.end is not None
    ex, ey, et = tube.end
    assert ex.lo <= Q("0.05") <= ex.hi and ey.lo <= Q("-0.015") <= ey.hi and et.lo <= 0 <= et.hi
    assert ex.hi - ex.lo < Q("0.003") and et.hi - et.lo < Q("0.001")
    # the lag's enclosure: tight at its far end; its near end is held at the start by
    # the pieces where the touched set is not proven to stay in contact (0 in F): a known
    # weakness (docs/model.md), bounded here so that a wider loss fails
    assert ey.lo > Q("-0.0152") and ey.hi - ey.lo < Q("0.0152")


def test_solve_linear_encloses_every_exact_solution():
    """solve_linear's box holds A⁻¹b for matrices and vectors drawn inside the interval
    data (exact flint solves). Fails if the Krawczyk bound or its rounding were wrong."""
    rng = random.Random(7)
    for _ in range(60):
        m = rng.choice((2, 3))
        M = [[fmpq(rng.randint(-20, 20), 7) + (5 if i == j else 0) for j in range(m)]
             for i in range(m)]
        r = fmpq(1, rng.choice((50, 500, 5000)))
        A = [[Interval(x - r, x + r) for x in row] for row in M]
        b0 = fmpq(rng.randint(-9, 9), 4)
        b = [Interval(b0 - r, b0 + r)] + [Interval(fmpq(rng.randint(-9, 9), 3))
                                          for _ in range(m - 1)]
        X = solve_linear(A, b)
        if X is None:
            continue
        for _ in range(8):
            Ms = fmpq_mat(m, m, [a.lo + (a.hi - a.lo) * fmpq(rng.randint(0, 8), 8)
                                 for row in A for a in row])
            bs = fmpq_mat(m, 1, [x.lo + (x.hi - x.lo) * fmpq(rng.randint(0, 8), 8) for x in b])
            sol = Ms.solve(bs)
            assert all(X[i].lo <= sol[i, 0] <= X[i].hi for i in range(m))


def test_shave_keeps_every_non_penetrating_configuration():
    """Shaving a box that straddles the wall keeps every deviation at which the (nominal,
    exactly known) block does not overlap the wall, by shapely's polygon intersection.
    Fails if a slice holding a possible configuration were cut away."""
    shapely = pytest.importorskip("shapely.geometry")
    task = _wall_task()
    q = (Q(0), Q(0), Q(0))
    box = (Interval(Q("-0.3"), Q("0.2")), Interval(Q("-0.1"), Q("0.1")),
           Interval(Q("-0.02"), Q("0.02")))
    out = shave(task, box, q)
    assert out is not None and out[0].lo > box[0].lo  # the deep part is cut
    wall = shapely.Polygon([(-40, -20), (-5, -20), (-5, 60), (-40, 60)])
    rng = random.Random(3)
    for _ in range(300):
        dx, dy, dt = (rng.uniform(float(b.lo), float(b.hi)) for b in box)
        c, s = math.cos(dt), math.sin(dt)
        poly = shapely.Polygon([(dx + c * x - s * y, dy + s * x + c * y)
                                for x, y in ((-5, -5), (5, -5), (5, 5), (-5, 5))])
        if poly.intersection(wall).area < 1e-9:  # a possible configuration
            assert float(out[0].lo) <= dx <= float(out[0].hi)
            assert float(out[2].lo) <= dt <= float(out[2].hi)


@pytest.mark.slow
def test_rollouts_stay_inside_the_tube():
    """examples/wall_slide_certified.toml (vertex tolerances, gripper errors; every
    realization starts clear of the wall): the tube reaches the goal, and pymunk rollouts
    never leave it at any recorded sample. Fails if the tube were narrower than the
    motion it encloses (a DEFECT of a certified path) or the slide stopped being
    certified."""
    from pathval.simulation import rollout, sample_realization
    from pathval.simulation.realization import realization_rng
    from pathval.simulation.tube_check import TubeChecker

    task = load_task(EXAMPLES / "wall_slide_certified.toml")
    tube = reachable_tube(task)
    assert tube.complete and tube.reaches_goal
    checker = TubeChecker(task, tube)
    for i in range(8):
        real = sample_realization(task, realization_rng(5, i), seed=5, index=i)
        res = checker.check(rollout(task, real))
        assert res.inside, res.first_outside
