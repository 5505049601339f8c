"""Rollouts held against the reachable tube (:mod:`pathval.simulation.tube_check`) and
the tube check of ``pathval simulate`` (:func:`pathval.simulation.montecarlo.simulate`),
with real pymunk rollouts.

The reference tube is exact on a path that never touches: the grasp error box carried
unchanged, rotated by the nominal angle (tests/pathval/carried_tube.py). Every rollout
must lie in it; the same tube shrunk to a tenth must not hold them; a tube that
certifies the path and a rollout outside it make a DEFECT (exit code 3).
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import pytest
from flint import fmpq

from pathval.cli import main
from pathval.report.path_report import evaluate_path
from pathval.simulation import Realization, rollout, sample_realization
from pathval.simulation import montecarlo
from pathval.simulation.montecarlo import simulate
from pathval.simulation.realization import compose_pose, realization_rng
from pathval.simulation.tube_check import (FLOAT_RELATIVE, PathClock, TubeChecker, _PieceIndex,
                                           check_rollout, tube_slack, wrap_angle)
from pathval.task.loader import load_task, parse_task
from pathval.tube.model import PathPoint
from tests.pathval.carried_tube import carried_tube

EXAMPLES = Path(__file__).resolve().parents[3] / "examples"
FREE = EXAMPLES / "free_cluttered.toml"

HALF_PI = "1.5707963267948966"


def _turn_task():
    """Free space, X != Y: along x at θ = 0, a turn on the spot to π/2, along y."""
    return parse_task({
        "name": "turn",
        "object": {"vertices": [[-2, -1], [2, -1], [2, 1], [-2, 1]]},
        "uncertainty": {"gripper": {"x": "0.3", "y": "0.05", "theta": "0.01"},
                        "object_in_gripper": {"x": "0.02", "y": "0.1", "theta": "0.005"}},
        "control": {"damping": {"b": 1, "b_theta": 4}, "friction": "0.3"},
        "path": {"configurations": [[0, 0, 0], [6, 0, 0], [6, 0, HALF_PI], [6, 6, HALF_PI]],
                 "step": "0.1"}})


def _rollouts(task, n, seed=0):
    return [rollout(task, sample_realization(task, realization_rng(seed, i), seed=seed, index=i))
            for i in range(n)]


@pytest.fixture(scope="module")
def free_task():
    return load_task(FREE)


@pytest.mark.parametrize("which", ["turn", "free_cluttered"])
def test_free_rollouts_stay_in_the_carried_tube(which, free_task):
    # fails if the deviation is taken in the body frame instead of the world frame (on the
    # turn task's last segment, at θ = π/2, the box is [-Y, Y] x [-X, X] with X = 6 Y),
    # if the nominal configuration is taken at the wrong time or segment, if a sample is
    # left unchecked, or if the float slack is too small for the engine's rounding
    task = _turn_task() if which == "turn" else free_task
    tube = carried_tube(task)
    checker = TubeChecker(task, tube)
    for r in _rollouts(task, 10):
        assert r.succeeded and r.contact_time == 0
        c = checker.check(r)
        assert c.inside and c.first_outside is None and c.outside == 0
        assert c.samples == len(r.trajectory) and c.uncovered == 0 == c.skipped
        assert check_rollout(task, tube, r) == c


def test_a_tube_shrunk_to_a_tenth_reports_the_first_sample_outside():
    # fails if an outside sample is missed (a deviation of the measured configuration
    # instead of the actual object c ∘ δ is 0 on a free path: always inside), or if
    # first_outside is not the earliest outside sample with its piece's box
    task = _turn_task()
    small = carried_tube(task, scale=fmpq(1, 10))
    checker = TubeChecker(task, small)
    clock = PathClock(task)
    outside = 0
    for r in _rollouts(task, 10):
        c = checker.check(r)
        if c.inside:
            continue
        outside += 1
        first = c.first_outside
        assert c.outside >= 1 and first.excess() > 0
        assert first.time in set(r.trajectory[:, 0].tolist())
        point = clock.at(first.time)[1]
        assert first.point == point
        boxes = [tuple((float(d.lo), float(d.hi)) for d in p.deviation)
                 for p in small.pieces_at(point)]
        assert first.box in boxes
        # no earlier sample is outside: every earlier row lies in the shrunk box
        earlier = [row for row in r.trajectory if row[0] < first.time]
        assert all(_inside_by_hand(task, small, r, row) for row in earlier)
    assert outside >= 5


def _inside_by_hand(task, tube, r, row) -> bool:
    nominal, point = PathClock(task).at(float(row[0]))
    act = compose_pose(tuple(map(float, row[1:])), r.realization.grasp)
    dev = (act[0] - nominal[0], act[1] - nominal[1], wrap_angle(act[2] - nominal[2]))
    s = tube_slack(task, r.tolerances, touched=False)
    return any(all(float(d.lo) - e <= v <= float(d.hi) + e for d, v, e in zip(p.deviation, dev, s))
               for p in tube.pieces_at(point))


def test_an_incomplete_tube_checks_only_its_pieces():
    # fails if samples beyond the last piece are counted as checked (or as outside)
    task = _turn_task()
    tube = carried_tube(task, segments=1)
    assert not tube.complete
    clock = PathClock(task)
    T0 = clock.ends[0]
    for r in _rollouts(task, 3):
        c = check_rollout(task, tube, r)
        beyond = sum(1 for row in r.trajectory if row[0] > T0 * (1 + 1e-12))
        assert c.inside and c.uncovered == beyond > 0
        assert c.samples + c.uncovered == len(r.trajectory)


def test_samples_from_a_penetration_on_are_skipped():
    # a box starting 1 deep in the floor: the rollout fails at t = 0 (penetration); its
    # samples are not checked (the rigid contact the tube is about failed there)
    task = parse_task({"object": {"vertices": [[-1, 0], [1, 0], [1, 2], [-1, 2]]},
                       "obstacle": [{"name": "floor",
                                     "vertices": [[-50, -5], [50, -5], [50, 0], [-50, 0]]}],
                       "control": {"damping": {"b": 1, "b_theta": 4}, "friction": "0.3"},
                       "path": {"configurations": [[0, -1, 0], [4, -1, 0]], "step": "0.1"}})
    r = rollout(task, Realization.nominal(task))
    assert r.failure == "penetration"
    c = check_rollout(task, carried_tube(task, scale=0), r)
    assert c.inside and c.samples == 0 and c.skipped == len(r.trajectory)


def test_the_slack_is_float_error_then_the_penetration_tolerance(free_task):
    # fails if the slack before a contact is more than rounding, or if it does not grow by
    # the penetration tolerance (and p / L in θ) once the rollout touched
    tol = _rollouts(free_task, 1)[0].tolerances
    free = tube_slack(free_task, tol, touched=False)
    touched = tube_slack(free_task, tol, touched=True)
    assert max(free) <= FLOAT_RELATIVE * 100 and free[0] == free[1]
    L = math.sqrt(float(free_task.control.b_theta / free_task.control.b))
    assert touched[0] == pytest.approx(free[0] + tol.penetration)
    assert touched[2] == pytest.approx(free[2] + tol.penetration / L)
    # an explicit slack replaces it: a huge one holds the shrunk tube's rollouts
    r = _rollouts(free_task, 3)[2]
    small = carried_tube(free_task, scale=fmpq(1, 10))
    assert not check_rollout(free_task, small, r).inside
    assert check_rollout(free_task, small, r, slack=1.0).inside


def test_the_piece_index_finds_what_pieces_at_finds():
    # fails if the logarithmic look-up misses a piece (shared ends: two pieces)
    task = _turn_task()
    tube = carried_tube(task, per_segment=3, segments=2)
    index = _PieceIndex(tube)
    points = [PathPoint(k, fmpq(j, 12)) for k in range(4) for j in range(13)]
    for p in points:
        assert index.at(p) == tube.pieces_at(p), p


def test_wrap_angle():
    assert wrap_angle(math.pi) == math.pi and wrap_angle(-math.pi) == math.pi
    assert wrap_angle(2 * math.pi + 0.1) == pytest.approx(0.1)
    assert wrap_angle(-0.2) == -0.2


def test_simulate_counts_rollouts_in_and_outside_the_tube(free_task):
    # fails if simulate does not check every rollout, if an outside rollout is a defect of
    # a tube that does not certify the path, or if the JSON and text omit the check
    rep = simulate(free_task, 6, tube=carried_tube(free_task), step_check=0, verify=False)
    assert rep.tube_inside == 6 and rep.tube_outside == [] and rep.exit_code == 0
    d = json.loads(json.dumps(rep.as_dict()))["tube_check"]
    assert d["checked"] == 6 == d["inside"] and d["outside"] == 0 and d["complete"]
    assert "reachable tube (28 pieces, complete" in rep.summary()
    small = simulate(free_task, 6, tube=carried_tube(free_task, scale=fmpq(1, 10)),
                     step_check=0, verify=False)
    assert small.tube_inside + len(small.tube_outside) == 6 and small.tube_outside
    assert small.defects == [] and small.exit_code == 0
    e = small.tube_outside[0]
    assert e["first_outside"]["excess"] > 0 and e["outcome"] == "success"
    assert "outside the tube: rollout" in small.summary()


def test_a_rollout_outside_a_certifying_tube_is_a_defect(free_task):
    # fails if a tube with reaches_goal True and a rollout outside it is not a DEFECT
    # (exit code 3, in the text and in the JSON with the reproducing seed and index)
    tube = carried_tube(free_task, scale=fmpq(1, 10), certifies=True)
    assert tube.reaches_goal
    rep = simulate(free_task, 6, tube=tube, step_check=0)
    assert rep.path_class == "free" and rep.tube_outside
    assert [d["index"] for d in rep.defects] == [e["index"] for e in rep.tube_outside]
    assert all(d["defect"] == "outside tube" for d in rep.defects)
    assert rep.exit_code == 3
    text = rep.summary()
    assert "DEFECT: the tube certifies the path but rollout" in text
    assert f"--seed 0 --index {rep.defects[0]['index']}" in text
    assert json.loads(json.dumps(rep.as_dict()))["tube_check"]["reaches_goal"] is True


def test_simulate_takes_the_tube_of_the_evaluation(free_task, monkeypatch):
    # the command's path: simulate checks against the certified evaluation's ``tube``
    # when it has one, and does nothing otherwise. Fails if the evaluation's tube is
    # ignored, or if an evaluation without a tube changes the report
    assert simulate(free_task, 2, step_check=0).tube is getattr(evaluate_path(free_task),
                                                                "tube", None)
    tube = carried_tube(free_task, scale=fmpq(1, 10), certifies=True)

    def with_tube(task, **options):
        ev = evaluate_path(task, **options)
        object.__setattr__(ev, "tube", tube)
        return ev

    monkeypatch.setattr(montecarlo, "evaluate_path", with_tube)
    rep = simulate(free_task, 4, step_check=0)
    assert rep.tube is tube and rep.tube_inside + len(rep.tube_outside) == 4
    assert rep.defects and rep.exit_code == 3


def test_pathval_simulate_reports_the_evaluations_tube(free_task, monkeypatch, capsys,
                                                       tmp_path):
    # the command end to end, with the evaluation carrying a certifying tube that the
    # rollouts leave: exit code 3, the DEFECT on stderr beside the JSON, the tube check in
    # the JSON, the figure written. Fails if cmd_simulate drops the tube or the defect
    tube = carried_tube(free_task, scale=fmpq(1, 10), certifies=True)

    def with_tube(task, **options):
        ev = evaluate_path(task, **options)
        object.__setattr__(ev, "tube", tube)
        return ev

    monkeypatch.setattr(montecarlo, "evaluate_path", with_tube)
    png = tmp_path / "rollouts.png"
    code = main(["simulate", str(FREE), "--rollouts", "4", "--step-check", "0",
                 "--format", "json", "--plot", str(png)])
    out, err = capsys.readouterr()
    d = json.loads(out)
    assert code == 3 == d["exit_code"]
    assert d["tube_check"]["checked"] == 4 and d["tube_check"]["outside"] >= 1
    assert "pathval: DEFECT: the tube certifies the path but rollout" in err
    assert png.read_bytes()[:4] == b"\x89PNG"
    code = main(["simulate", str(FREE), "--rollouts", "4", "--step-check", "0"])
    out, _ = capsys.readouterr()
    assert code == 3 and "reachable tube (28 pieces, certifies the path" in out
