"""Tests of the goal region, ``[goal] tolerance = {x, y, theta}`` (issue 23).

What would make these fail: a goal whose bounds are not read exactly (strings, integers,
floats at their binary value); a task without ``[goal]`` that gets anything but None, or a
default (:func:`pathval.contacts.features.goal_tolerance`) other than the composed
gripper/grasp error box; a goal lost or invented by ``task_to_dict`` (the round trip
through the dict writer, JSON and TOML); bad input (a missing component, a negative
bound, an unknown key, a value that is not a table) accepted, or refused with anything but
a one-line :class:`~pathval.errors.TaskError` (an ``InputError``) naming
``goal.tolerance``; the command line answering bad input with a traceback or an exit code
other than 2; a rigid transform that drops the goal or does not swap its x and y bounds
on an odd number of quarter turns.
"""

from __future__ import annotations

import importlib.util
import json
import tomllib
from fractions import Fraction as F
from pathlib import Path

import pytest

from pathval.cli import main
from pathval.contacts.features import body_pose_error_bound, goal_tolerance
from pathval.errors import InputError, TaskError
from pathval.task.loader import load_task, parse_task, task_from_toml_string, task_to_dict
from pathval.task.model import PoseBound
from pathval.task.transform import transform_task

DATA = Path(__file__).resolve().parents[1] / "data"
EXAMPLE_TEXT = (DATA / "peg_in_hole.toml").read_text()

# a tiny task (a free path far from its one obstacle), the goal table appended
SMALL = """
name = "small"
[object]
vertices = [[-1, -1], [1, -1], [1, 1], [-1, 1]]
[[obstacle]]
name = "wall"
vertices = [[20, 0], [30, 0], [30, 10], [20, 10]]
[uncertainty]
gripper = { x = "0.1", y = "0.2", theta = "0.01" }
[control]
damping = { b = 1, b_theta = 1 }
friction = "0.3"
[path]
configurations = [[0, 0, 0], [0, 5, 0]]
step = 1
"""


def fr(q) -> F:
    return F(int(q.p), int(q.q))


def with_goal(text: str) -> dict:
    """The small task as a dict, its ``[goal]`` given as TOML text."""
    return tomllib.loads(SMALL + text)


def refusal(data) -> TaskError:
    with pytest.raises(TaskError) as ei:
        parse_task(data, source="task.toml")
    e = ei.value
    assert isinstance(e, InputError)
    assert "\n" not in str(e) and str(e).startswith("task.toml: ")
    return e


# ------------------------------------------------------------------ parsing


def test_goal_is_parsed_exactly_from_strings():
    t = parse_task(with_goal('[goal]\ntolerance = { x = "0.3", y = "1/3", theta = "2.5e-3" }\n'))
    assert (fr(t.goal.x), fr(t.goal.y), fr(t.goal.theta)) == (F(3, 10), F(1, 3), F(1, 400))
    assert goal_tolerance(t) == t.goal


def test_goal_is_parsed_from_integers_and_floats():
    t = parse_task(with_goal("[goal]\ntolerance = { x = 1, y = 0, theta = 0.1 }\n"))
    assert (fr(t.goal.x), fr(t.goal.y)) == (1, 0)
    assert fr(t.goal.theta) == F(0.1)  # the float's binary value, not 1/10
    assert fr(t.goal.theta) != F(1, 10)


def test_goal_from_a_dict_and_json():
    d = with_goal("")
    d["goal"] = {"tolerance": {"x": "0.5", "y": 2, "theta": "0"}}
    t = parse_task(d)
    assert t.goal == PoseBound(F(1, 2), 2, 0)
    assert parse_task(json.loads(json.dumps(d))) == t


def test_a_stated_goal_makes_a_different_task():
    assert parse_task(with_goal("")) != parse_task(
        with_goal("[goal]\ntolerance = { x = 1, y = 1, theta = 0 }\n"))


# ------------------------------------------------------------------ the default


def test_default_goal_is_the_initial_domain():
    t = parse_task(with_goal(""))
    assert t.goal is None
    g = goal_tolerance(t)
    assert isinstance(g, PoseBound)
    assert (g.x, g.y, g.theta) == body_pose_error_bound(t)
    assert (fr(g.x), fr(g.y), fr(g.theta)) == (F(1, 10), F(1, 5), F(1, 100))


def test_default_goal_of_the_example_composes_gripper_and_grasp():
    t = task_from_toml_string(EXAMPLE_TEXT)
    assert t.goal is None
    g = goal_tolerance(t)
    # gripper (0.1, 0.1, 0.001) composed with the grasp (0.2, 0.2, 0.005)
    want = F(3, 10) + F(1, 5) * F(1, 1000)
    assert (fr(g.x), fr(g.y), fr(g.theta)) == (want, want, F(6, 1000))


# ------------------------------------------------------------------ round trips


def test_round_trip_through_the_dict_writer():
    t = parse_task(with_goal('[goal]\ntolerance = { x = "0.3", y = "1/3", theta = 0.1 }\n'))
    d = task_to_dict(t)
    assert d["goal"] == {"tolerance": {"x": "3/10", "y": "1/3", "theta": str(t.goal.theta)}}
    assert parse_task(d) == t
    assert parse_task(json.loads(json.dumps(d))) == t


def test_no_goal_is_written_when_none_is_stated():
    t = parse_task(with_goal(""))
    d = task_to_dict(t)
    assert "goal" not in d
    assert parse_task(d) == t and parse_task(d).goal is None


def test_goal_in_a_task_file(tmp_path):
    f = tmp_path / "g.toml"
    f.write_text(EXAMPLE_TEXT + '[goal]\ntolerance = { x = "0.4", y = "0.4", theta = "0.01" }\n')
    t = load_task(f)
    assert t.goal == PoseBound(F(2, 5), F(2, 5), F(1, 100))
    j = tmp_path / "g.json"
    j.write_text(json.dumps(task_to_dict(t)))
    assert load_task(j) == t


# ------------------------------------------------------------------ bad input


@pytest.mark.parametrize("goal, field, words", [
    ('tolerance = { x = 1, y = 1 }', "goal.tolerance.theta", "required key is missing"),
    ('tolerance = { y = 1, theta = 0 }', "goal.tolerance.x", "required key is missing"),
    ('tolerance = { x = 1, y = "-0.1", theta = 0 }', "goal.tolerance.y", "must be >= 0"),
    ('tolerance = { x = 1, y = 1, theta = -1 }', "goal.tolerance.theta", "must be >= 0"),
    ('tolerance = { x = 1, y = 1, theta = 0, z = 1 }', "goal.tolerance.z", "unknown key 'z'"),
    ('tolerance = { x = "a", y = 1, theta = 0 }', "goal.tolerance.x", "invalid number"),
    ('tolerance = { x = true, y = 1, theta = 0 }', "goal.tolerance.x", "expected a number"),
    ('tolerance = 1', "goal.tolerance", "expected a table, got the number 1"),
    ('tolerance = [1, 1, 0]', "goal.tolerance", "expected a table, got an array of 3"),
])
def test_bad_goal_tolerance_is_refused(goal, field, words):
    e = refusal(with_goal("[goal]\n" + goal + "\n"))
    assert e.field == field and words in e.reason
    assert "goal.tolerance" in str(e)


def test_unknown_key_in_the_goal_table():
    e = refusal(with_goal("[goal]\ntolerance = { x = 1, y = 1, theta = 0 }\nradius = 1\n"))
    assert e.field == "goal.radius"
    assert "unknown key 'radius' in table 'goal'" in e.reason and "tolerance" in e.reason


def test_goal_table_without_tolerance():
    e = refusal(with_goal("[goal]\n"))
    assert e.field == "goal.tolerance" and "required key is missing in table 'goal'" in e.reason


def test_goal_that_is_not_a_table():
    d = with_goal("")
    d["goal"] = [1, 2, 3]
    e = refusal(d)
    assert e.field == "goal" and "expected a table" in e.reason


def test_bad_goal_on_the_command_line(tmp_path, capsys):
    """``pathval verify bad.toml``: exit 2, one line naming the field, no traceback."""
    f = tmp_path / "bad.toml"
    f.write_text(SMALL + "[goal]\ntolerance = { x = 1, y = -1, theta = 0 }\n")
    code = main(["verify", str(f)])
    out, err = capsys.readouterr()
    assert code == 2 and out == ""
    assert "Traceback" not in err
    lines = err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("pathval: error: ")
    assert "bad.toml" in lines[0] and "goal.tolerance.y" in lines[0]


def test_good_goal_on_the_command_line(tmp_path, capsys):
    f = tmp_path / "good.toml"
    f.write_text(SMALL + "[goal]\ntolerance = { x = 1, y = 1, theta = 0 }\n")
    code = main(["verify", str(f), "--quiet"])
    out, err = capsys.readouterr()
    assert code == 0 and out.strip() == "free" and "Traceback" not in err


# ------------------------------------------------------------------ rigid transforms


GOAL = PoseBound(F(1, 10), F(3, 10), F(1, 50))


@pytest.mark.parametrize("k", range(4))
@pytest.mark.parametrize("mirror", [False, True])
def test_transform_carries_the_goal(k, mirror):
    t = parse_task(with_goal("")).replace(goal=GOAL)
    tr = transform_task(t, quarter_turns=k, translation=("7/2", -3), mirror=mirror)
    assert tr.task.goal == (GOAL.swapped_xy() if k % 2 else GOAL)
    assert tr.inverse().task == t
    assert parse_task(task_to_dict(tr.task)) == tr.task


@pytest.mark.parametrize("k", range(4))
def test_transform_keeps_the_default_goal_the_default(k):
    t = parse_task(with_goal(""))
    tr = transform_task(t, quarter_turns=k, mirror=k == 3)
    assert tr.task.goal is None
    g = goal_tolerance(t)
    assert goal_tolerance(tr.task) == (g.swapped_xy() if k % 2 else g)


# ------------------------------------------------------------------ the canonical tasks


def _canonical_tasks():
    path = Path(__file__).resolve().parents[3] / "tools" / "canonical_tasks.py"
    spec = importlib.util.spec_from_file_location("canonical_tasks_for_goal", path)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def test_canonical_tasks_state_their_goal():
    """tools/canonical_tasks.py writes ``[goal] tolerance`` into each task: plain decimal
    strings, read back from its TOML, never tighter than the goal its judge uses."""
    ct = _canonical_tasks()
    for family in ct.FAMILIES:
        d, _ = ct.generate(2, family, 1)
        tol = d["goal"]["tolerance"]
        assert set(tol) == {"x", "y", "theta"}
        assert all(isinstance(v, str) and v.replace(".", "", 1).isdigit() for v in tol.values())
        t = parse_task(d, source="<string>")
        assert task_from_toml_string(ct.task_toml(d)) == t and t.goal is not None
        judged = ct.goal_tolerance(t, ct.rollout_dt(t))
        assert all(float(getattr(t.goal, k)) >= judged[k] > 0 for k in ("x", "y", "theta"))
