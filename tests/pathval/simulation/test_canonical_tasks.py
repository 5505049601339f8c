"""The canonical-primitive generator and its physics judge (tools/canonical_tasks.py).

What would make these fail: a generated task the loader refuses, or whose TOML file does
not read back as the same task; a number that is not an exact decimal string; a task
that changes between two calls with the same (seed, family, index); a judge that counts a
rollout stopped short of the goal (a block caught on an edge) as a success, or one held
by the floor where the zero-error realization ends as a failure; a zero-error end that
misses the intended end not failing the task.
"""

from __future__ import annotations

import importlib.util
import re
from pathlib import Path

import pytest

pytest.importorskip("pymunk")

from pathval.task.loader import parse_task, task_from_toml_string  # noqa: E402

_PATH = Path(__file__).resolve().parents[3] / "tools" / "canonical_tasks.py"
_spec = importlib.util.spec_from_file_location("canonical_tasks", _PATH)
ct = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(ct)

DECIMAL = re.compile(r"^-?\d+(\.\d+)?$")


def _numbers(x):
    if isinstance(x, dict):
        for k, v in x.items():
            if k != "name":
                yield from _numbers(v)
    elif isinstance(x, list):
        for v in x:
            yield from _numbers(v)
    else:
        yield x


@pytest.mark.parametrize("family", ct.FAMILIES)
def test_generated_tasks_load_and_round_trip(family):
    for index in range(4):
        d, meta = ct.generate(3, family, index)
        task = parse_task(d)
        assert task_from_toml_string(ct.task_toml(d)) == parse_task(d, source="<string>")
        for v in _numbers({k: d[k] for k in ("object", "obstacle", "uncertainty", "control", "path")}):
            assert isinstance(v, str) and DECIMAL.match(v), (family, index, v)
        assert meta["family"] == family and meta["index"] == index
        goal = ct.goal_tolerance(task, ct.rollout_dt(task))
        assert all(goal[k] > 0 for k in ("x", "y", "theta"))


def test_generator_is_deterministic_per_seed():
    for family in ct.FAMILIES:
        assert ct.generate(5, family, 2) == ct.generate(5, family, 2)
        assert ct.generate(5, family, 2)[0] != ct.generate(6, family, 2)[0]
        assert ct.generate(5, family, 2)[0] != ct.generate(5, family, 3)[0]


def test_uncertainty_reaches_three_times_the_clearance():
    ratios = [ct.generate(1, f, i)[1]["ratio"] for f in ("chamfer", "chamferless", "slot")
              for i in range(6)]
    assert max(r for r in ratios if r is not None) >= 2.7


def _block_task(obstacle, configs, gripper_y="0.1"):
    return parse_task({
        "name": "hand-made",
        "object": {"vertices": [["-5", "0"], ["5", "0"], ["5", "5"], ["-5", "5"]]},
        "obstacle": [{"name": "obs", "vertices": obstacle}],
        "uncertainty": {"gripper": {"x": "0.1", "y": gripper_y, "theta": "0"}},
        "control": {"damping": {"b": "1", "b_theta": "100"}, "friction": "0.3"},
        "path": {"configurations": configs, "step": "0.5"},
    })


def _meta(intended):
    return {"intended": intended, "intended_slack": [0.0, 0.0, 0.0]}


def test_judge_counts_a_press_held_by_the_floor_as_success():
    # lowered onto a floor and pressed 0.3 into it: every realization is held at y = 0
    task = _block_task([["-30", "-10"], ["30", "-10"], ["30", "0"], ["-30", "0"]],
                       [["0", "2", "0"], ["0", "-0.3", "0"]])
    res = ct.judge(task, _meta([0.0, 0.0, 0.0]), rollouts=4, seed=0)
    assert res["intended_reached"]
    assert abs(res["zero_error_end"][1]) < 0.05
    assert res["succeeded"] == res["rollouts"] == 4 and res["all_succeed"]


def test_judge_counts_a_block_caught_on_an_edge_as_failure():
    # slid to the right 0.05 above a low box: the zero-error realization clears it,
    # realizations with the gripper 0.3 low (corner 2: gripper y at -0.3) are caught on
    # its left face and stall there, far outside the goal
    task = _block_task([["0", "-10"], ["10", "-10"], ["10", "-0.05"], ["0", "-0.05"]],
                       [["-8", "0", "0"], ["16", "0", "0"]], gripper_y="0.3")
    res = ct.judge(task, _meta([16.0, 0.0, 0.0]), rollouts=6, seed=0)
    assert res["intended_reached"]
    assert res["succeeded"] < res["rollouts"] and not res["all_succeed"]
    assert any(f["realization"] == "corner 2" for f in res["failures"])
    assert {f["kind"] for f in res["failures"]} <= {"jam", "goal missed", "penetration"}


def test_judge_fails_every_rollout_when_the_zero_error_end_is_not_the_intended_one():
    task = _block_task([["-30", "-10"], ["30", "-10"], ["30", "0"], ["-30", "0"]],
                       [["0", "2", "0"], ["0", "-0.3", "0"]])
    res = ct.judge(task, _meta([0.0, -0.3, 0.0]), rollouts=2, seed=0)
    assert not res["intended_reached"] and not res["all_succeed"]
