"""Tests of pathval.task: loading, exact numbers, validation messages, round trips.

The oracles are independent of the loader: expected values are written with
fractions.Fraction, the simple-polygon oracle solves the segment equations parametrically
(the loader uses orientation signs), and bad files are made by editing the good example
text (each edit asserts that it changed something, so no test passes vacuously).
"""

from __future__ import annotations

import json
import os
import re
import stat
import time
import tomllib
from fractions import Fraction as F
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from exactgeo import Interval, Q
from pathval.errors import PathvalError, TaskError, TaskFileNotFound, UnsupportedError
from pathval.task.model import Control, ForceBound, Pose, PoseBound
from pathval.task.loader import load_task, parse_task, task_from_toml_string, task_to_dict

DATA = Path(__file__).resolve().parents[1] / "data"
EXAMPLE = DATA / "peg_in_hole.toml"
EXAMPLE_TEXT = EXAMPLE.read_text()


def edited(text: str, *edits: tuple[str, str]) -> str:
    """Apply literal replacements, failing the test if one of them matches nothing."""
    for old, new in edits:
        assert old in text, f"test bug: {old!r} not in the example"
        text = text.replace(old, new, 1)
    return text


def write(tmp_path: Path, text: str, name: str = "task.toml") -> Path:
    p = tmp_path / name
    p.write_text(text)
    return p


def fr(q) -> F:
    return F(int(q.p), int(q.q))


# --------------------------------------------------------------------------------------
# the example loads with exact values
# --------------------------------------------------------------------------------------


def test_example_loads_exactly():
    """Fails if any number is rounded or parsed as a float where a string was given, or if
    a float is not taken at its exact binary value."""
    t = load_task(EXAMPLE)
    assert t.name == "peg-in-hole"
    assert t.source == str(EXAMPLE)
    assert [tuple(map(fr, v)) for v in t.object.vertices] == [(-5, 0), (5, 0), (5, 40), (-5, 40)]
    assert t.object.tolerance == Q("0.05") and fr(t.object.tolerance) == F(1, 20)
    (left,) = t.obstacles
    assert left.name == "left" and t.obstacle("left") is left
    # -5.2 is a TOML float: its exact binary value, which is not -26/5
    assert fr(left.vertices[1][0]) == F(-5.2) and F(-5.2) != F(-26, 5)
    assert left.vertices[1][0] == Q(-5.2) and left.vertices[1][0] != Q("-5.2")
    assert fr(left.tolerance) == F(1, 20)
    assert (fr(left.placement.x), fr(left.placement.y), fr(left.placement.theta)) == (
        F(1, 10), F(1, 10), F(2, 1000))
    assert left.origin == (0, 0)
    u = t.uncertainty
    assert (fr(u.gripper.x), fr(u.gripper.y), fr(u.gripper.theta)) == (F(1, 10), F(1, 10), F(1, 1000))
    assert (fr(u.object_in_gripper.x), fr(u.object_in_gripper.theta)) == (F(1, 5), F(5, 1000))
    assert (fr(u.force_sensor.force), fr(u.force_sensor.torque)) == (F(1, 2), F(5))
    c = t.control
    assert (fr(c.b), fr(c.b_theta), fr(c.mu_lo), fr(c.mu_hi)) == (1, 400, F(3, 10), F(3, 10))
    assert c.mu == Interval("0.3", "0.3")
    assert [tuple(map(fr, p)) for p in t.path.configurations] == [(0, 60, 0), (0, 30, 0), (0, 5, 0)]
    assert fr(t.path.step) == F(1, 2)
    assert t.has_uncertainty()
    x, y, th = t.path.configurations[1]  # tuple-like unpacking
    assert (x, y, th) == (0, 30, 0)


def test_json_equivalent_loads_equal(tmp_path):
    """Fails if the JSON reader gives other values than the TOML reader for the same data
    (the hand-written JSON file and a JSON dump of the parsed TOML)."""
    t = load_task(EXAMPLE)
    assert load_task(DATA / "peg_in_hole.json") == t
    dumped = write(tmp_path, json.dumps(tomllib.loads(EXAMPLE_TEXT)), "dump.json")
    assert load_task(dumped) == t


def test_unknown_suffix_tries_toml_then_json(tmp_path):
    """Fails if a file without .toml/.json is not parsed, or a file that is neither format
    is not rejected naming both."""
    t = load_task(EXAMPLE)
    assert load_task(write(tmp_path, EXAMPLE_TEXT, "task.txt")) == t
    assert load_task(write(tmp_path, (DATA / "peg_in_hole.json").read_text(), "task.cfg")) == t
    with pytest.raises(TaskError) as ei:
        load_task(write(tmp_path, "this is [not either", "task.dat"))
    assert "TOML" in ei.value.reason and "JSON" in ei.value.reason


def test_omitted_uncertainty_is_zero():
    """Fails if a missing [uncertainty], tolerance or placement is not exactly zero, or if
    the name does not default to the source's stem."""
    text = edited(
        EXAMPLE_TEXT,
        ('name = "peg-in-hole"\n', ""),
        ('tolerance = "0.05"            # (a) manufacturing', "#"),
        ('tolerance = "0.05"            # (a)\n', ""),
        ('placement = { x = "0.1", y = "0.1", theta = "0.002" }', ""),
        ("[uncertainty]\n", ""),
        ('gripper = { x = "0.1", y = "0.1", theta = "0.001" }', ""),
        ('object_in_gripper = { x = "0.2", y = "0.2", theta = "0.005" }', ""),
        ('force_sensor = { force = "0.5", torque = "5" }', ""),
    )
    t = task_from_toml_string(text)
    assert t.name == "task"
    assert t.object.tolerance == 0 and t.obstacles[0].tolerance == 0
    assert t.obstacles[0].placement == PoseBound(0, 0, 0) and t.obstacles[0].origin == (0, 0)
    assert t.uncertainty.gripper == PoseBound(0, 0, 0)
    assert t.uncertainty.object_in_gripper == PoseBound(0, 0, 0)
    assert t.uncertainty.force_sensor == ForceBound(0, 0)
    assert not t.has_uncertainty()
    assert t == load_task(EXAMPLE).without_uncertainty().replace(name="task")


def test_default_name_is_file_stem(tmp_path):
    text = edited(EXAMPLE_TEXT, ('name = "peg-in-hole"\n', ""))
    assert load_task(write(tmp_path, text, "my_insertion.toml")).name == "my_insertion"


def test_no_obstacles_is_a_free_path():
    """Fails if a task without [[obstacle]] is refused."""
    start = EXAMPLE_TEXT.index("[[obstacle]]")
    end = EXAMPLE_TEXT.index("[uncertainty]")
    t = task_from_toml_string(EXAMPLE_TEXT[:start] + EXAMPLE_TEXT[end:])
    assert t.obstacles == ()


def test_friction_interval_and_isotropic_bx_by():
    """Fails if [lo, hi] friction or b_x = b_y damping is not read as documented."""
    t = task_from_toml_string(
        edited(
            EXAMPLE_TEXT,
            ('friction = "0.3"', 'friction = ["0.2", "0.4"]'),
            ('damping = { b = "1", b_theta = "400" }', 'damping = { b_x = "1", b_y = 1.0, b_theta = 400 }'),
        )
    )
    assert t.control == Control(1, 400, Q("0.2"), Q("0.4"))
    assert t.control.mu == Interval("0.2", "0.4")


# --------------------------------------------------------------------------------------
# every bad input: one line naming the file, the field and the reason
# --------------------------------------------------------------------------------------

OBST_V = "vertices = [[-50, -20], [-5.2, -20], [-5.2, 0], [-50, 0]]"
OBJ_V = "vertices = [[-5, 0], [5, 0], [5, 40], [-5, 40]]"
DAMP = 'damping = { b = "1", b_theta = "400" }'
PLACE = 'placement = { x = "0.1", y = "0.1", theta = "0.002" }'
CONFIGS = "configurations = [[0, 60, 0], [0, 30, 0], [0, 5, 0]]"

SECOND_OBSTACLE = '''
[[obstacle]]
name = "left"
vertices = [[50, -20], [60, -20], [60, 0]]
'''

BAD = [
    # (id, edits, expected field, keyword of the reason)
    ("non-simple", [(OBST_V, "vertices = [[-50, -20], [-5.2, 0], [-5.2, -20], [-50, 0]]")],
     "obstacle[0].vertices", "not simple: edge 0 crosses edge 2"),
    ("bow-tie-object", [(OBJ_V, "vertices = [[0, 0], [4, 0], [0, 4], [4, 4]]")],
     "object.vertices", "not simple"),
    ("touching", [(OBJ_V, "vertices = [[0, 0], [4, 0], [4, 4], [2, 0], [0, 4]]")],
     "object.vertices", "edge 0 touches edge 2"),
    ("touching-at-vertex-0", [(OBJ_V, "vertices = [[2, 0], [0, 4], [0, 0], [4, 0], [4, 4]]")],
     "object.vertices", "edge 0 touches edge 2"),
    ("touching-at-vertex-1", [(OBJ_V, "vertices = [[4, 4], [2, 0], [0, 4], [0, 0], [4, 0]]")],
     "object.vertices", "edge 0 touches edge 3"),
    ("collinear-overlap", [(OBJ_V, "vertices = [[0, 0], [6, 0], [6, 2], [8, 2], [8, 0], [3, 0], [0, 3]]")],
     "object.vertices", "edge 0 overlaps edge 4"),
    ("folded-back", [(OBJ_V, "vertices = [[0, 0], [4, 0], [2, 0], [2, 3]]")],
     "object.vertices", "edge 0 overlaps edge 1"),
    ("collinear-triangle", [(OBJ_V, "vertices = [[0, 0], [1, 1], [3, 3]]")],
     "object.vertices", "not simple"),
    ("clockwise", [(OBJ_V, "vertices = [[-5, 0], [-5, 40], [5, 40], [5, 0]]")],
     "object.vertices", "clockwise"),
    ("clockwise-obstacle", [(OBST_V, "vertices = [[-50, 0], [-5.2, 0], [-5.2, -20], [-50, -20]]")],
     "obstacle[0].vertices", "counter-clockwise"),
    ("repeated-vertex", [(OBJ_V, "vertices = [[-5, 0], [5, 0], [0, 9], [5, 40], [-5, 40], [0, 9]]")],
     "object.vertices[5]", "repeated vertex: vertex 5 equals vertex 2"),
    ("zero-length-edge", [(OBJ_V, "vertices = [[-5, 0], [5, 0], [5, 0], [5, 40], [-5, 40]]")],
     "object.vertices[2]", "zero-length edge 1"),
    ("zero-length-closing-edge", [(OBJ_V, "vertices = [[-5, 0], [5, 0], [5, 40], [-5, 40], [-5, 0]]")],
     "object.vertices[4]", "zero-length edge 4"),
    ("two-vertices", [(OBJ_V, "vertices = [[-5, 0], [5, 0]]")], "object.vertices", "at least 3 vertices"),
    ("negative-tolerance", [('tolerance = "0.05"            # (a) m', 'tolerance = "-0.05"  # m')],
     "object.tolerance", "negative"),
    ("negative-placement", [(PLACE, 'placement = { x = "0.1", y = -0.1, theta = "0.002" }')],
     "obstacle[0].placement.y", "negative"),
    ("negative-gripper", [('gripper = { x = "0.1", y = "0.1", theta = "0.001" }',
                           'gripper = { x = "0.1", y = "0.1", theta = "-1/1000" }')],
     "uncertainty.gripper.theta", "negative"),
    ("negative-force", [('force = "0.5"', 'force = "-0.5"')], "uncertainty.force_sensor.force", "negative"),
    ("negative-mu", [('friction = "0.3"', 'friction = "-0.3"')], "control.friction", ">= 0"),
    ("negative-mu-lo", [('friction = "0.3"', 'friction = ["-0.1", "0.3"]')], "control.friction[0]", ">= 0"),
    ("mu-lo-gt-hi", [('friction = "0.3"', 'friction = ["0.4", "0.2"]')], "control.friction", "lower bound"),
    ("mu-three", [('friction = "0.3"', 'friction = ["0.1", "0.2", "0.3"]')], "control.friction", "interval"),
    ("zero-damping", [(DAMP, 'damping = { b = 0, b_theta = "400" }')], "control.damping.b", "> 0"),
    ("negative-b-theta", [(DAMP, 'damping = { b = 1, b_theta = "-4" }')], "control.damping.b_theta", "> 0"),
    ("anisotropic", [(DAMP, 'damping = { b_x = 1, b_y = 2, b_theta = 400 }')],
     "control.damping.b_y", "anisotropic translational damping b_x != b_y is not supported"),
    ("b-and-bx", [(DAMP, 'damping = { b = 1, b_x = 1, b_y = 1, b_theta = 400 }')],
     "control.damping.b_x", "either b or"),
    ("bx-without-by", [(DAMP, 'damping = { b_x = 1, b_theta = 400 }')], "control.damping.b_y", "missing"),
    ("no-damping", [(DAMP, "")], "control.damping", "missing"),
    ("no-configurations", [(CONFIGS, "configurations = []")], "path.configurations", "at least one"),
    ("short-configuration", [(CONFIGS, "configurations = [[0, 60, 0], [0, 30]]")],
     "path.configurations[1]", "3 numbers"),
    ("duplicate-names", [("[uncertainty]", SECOND_OBSTACLE + "[uncertainty]")],
     "obstacle[1].name", "duplicate obstacle name 'left'"),
    ("empty-name", [('name = "left"', 'name = " "')], "obstacle[0].name", "non-empty"),
    ("missing-obstacle-name", [('name = "left"\n', "")], "obstacle[0].name", "missing"),
    ("unknown-top-key", [('name = "peg-in-hole"', 'name = "peg-in-hole"\nnmae = "x"')], "nmae", "unknown key"),
    ("unknown-key-uncertainty", [('force_sensor = {', 'force_sensr = {')],
     "uncertainty.force_sensr", "unknown key 'force_sensr' in table 'uncertainty'"),
    ("unknown-key-pose", [('theta = "0.001" }', 'theta = "0.001", z = 1 }')],
     "uncertainty.gripper.z", "unknown key 'z'"),
    ("unknown-key-obstacle", [('name = "left"', 'name = "left"\ncolour = "red"')],
     "obstacle[0].colour", "unknown key"),
    ("missing-theta", [('theta = "0.001" }', '}'), ('y = "0.1", }', 'y = "0.1" }')],
     "uncertainty.gripper.theta", "missing"),
    ("wrong-type-vertex", [(OBJ_V, 'vertices = [[-5, 0], [5, 0], [5, [40]], [-5, 40]]')],
     "object.vertices[2][1]", "expected a number"),
    ("wrong-type-bool", [('step = "0.5"', "step = true")], "path.step", "got true"),
    ("wrong-type-date", [('step = "0.5"', "step = 1979-05-27")], "path.step", "got a date"),
    ("wrong-type-table", [(DAMP, "damping = 3")], "control.damping", "expected a table"),
    ("single-obstacle-table", [("[[obstacle]]", "[obstacle]")], "obstacle", "array of tables"),
    ("wrong-type-name", [('name = "peg-in-hole"', "name = 7")], "name", "expected a string"),
    ("point-arity", [(OBJ_V, 'vertices = [[-5, 0, 1], [5, 0], [5, 40], [-5, 40]]')],
     "object.vertices[0]", "2 numbers"),
    ("nan-string", [('tolerance = "0.05"            # (a) m', 'tolerance = "nan"  # m')],
     "object.tolerance", "invalid number"),
    ("inf-string", [('step = "0.5"', 'step = "inf"')], "path.step", "invalid number"),
    ("nan-float", [('step = "0.5"', "step = nan")], "path.step", "finite"),
    ("inf-float", [(CONFIGS, "configurations = [[0, inf, 0]]")], "path.configurations[0][1]", "finite"),
    ("bad-fraction", [('torque = "5"', 'torque = "1/0"')], "uncertainty.force_sensor.torque", "zero denominator"),
    ("bad-decimal", [('x = "0.2"', 'x = "0.2.1"')], "uncertainty.object_in_gripper.x", "invalid number"),
    ("zero-step", [('step = "0.5"', "step = 0")], "path.step", "> 0"),
    ("negative-step", [('step = "0.5"', 'step = "-1/2"')], "path.step", "> 0"),
    ("missing-path", [("[path]", ""), (CONFIGS, ""), ('step = "0.5"', "")], "path", "missing"),
    ("bad-origin", [(PLACE, 'placement = { x = 0, y = 0, theta = 0, origin = [1] }')],
     "obstacle[0].placement.origin", "2 numbers"),
]


def check_one_line(err: TaskError, source: str, field: str, keyword: str) -> None:
    s = str(err)
    assert "\n" not in s and "\r" not in s
    assert s == f"{err.source}: {err.field}: {err.reason}"
    assert err.source == source
    assert err.field == field, s
    assert keyword in err.reason, s
    assert source in s and field in s


@pytest.mark.parametrize("edits,field,keyword", [b[1:] for b in BAD], ids=[b[0] for b in BAD])
def test_bad_input(tmp_path, edits, field, keyword):
    """Fails if a bad file loads, or if its error is not one line naming the file, the
    expected field and the reason."""
    path = write(tmp_path, edited(EXAMPLE_TEXT, *edits), "bad.toml")
    with pytest.raises(TaskError) as ei:
        load_task(path)
    check_one_line(ei.value, str(path), field, keyword)
    assert isinstance(ei.value, PathvalError) and isinstance(ei.value, ValueError)


def test_anisotropic_damping_is_also_unsupported():
    with pytest.raises(UnsupportedError):
        task_from_toml_string(edited(EXAMPLE_TEXT, (DAMP, "damping = { b_x = 1, b_y = 2, b_theta = 4 }")))


def test_missing_file(tmp_path):
    p = tmp_path / "nowhere.toml"
    with pytest.raises(TaskFileNotFound) as ei:
        load_task(p)
    check_one_line(ei.value, str(p), "(file)", "no such file")
    with pytest.raises(TaskError):  # also a directory
        load_task(tmp_path)


def test_malformed_toml(tmp_path):
    p = write(tmp_path, edited(EXAMPLE_TEXT, ('step = "0.5"', 'step = "0.5')), "broken.toml")
    with pytest.raises(TaskError) as ei:
        load_task(p)
    check_one_line(ei.value, str(p), "(file)", "malformed TOML")
    assert "line" in ei.value.reason


def test_malformed_and_duplicate_json(tmp_path):
    """Fails if JSON syntax errors or duplicate keys (which json would silently resolve to
    the last value) are accepted."""
    good = (DATA / "peg_in_hole.json").read_text()
    p = write(tmp_path, good[:-5], "broken.json")
    with pytest.raises(TaskError) as ei:
        load_task(p)
    check_one_line(ei.value, str(p), "(file)", "malformed JSON")
    p = write(tmp_path, good.replace('"friction": "0.3"', '"friction": "0.3", "friction": "9"'), "dup.json")
    with pytest.raises(TaskError) as ei:
        load_task(p)
    check_one_line(ei.value, str(p), "(file)", "duplicate key 'friction'")
    p = write(tmp_path, "[1, 2]", "list.json")
    with pytest.raises(TaskError) as ei:
        load_task(p)
    check_one_line(ei.value, str(p), "(top level)", "expected a table")


def test_json_nan_is_refused(tmp_path):
    good = (DATA / "peg_in_hole.json").read_text()
    p = write(tmp_path, good.replace('"step": "0.5"', '"step": NaN'), "nan.json")
    with pytest.raises(TaskError) as ei:
        load_task(p)
    check_one_line(ei.value, str(p), "path.step", "finite")


def test_error_is_one_line_even_with_line_breaks_in_names():
    text = edited(EXAMPLE_TEXT, ("[uncertainty]", SECOND_OBSTACLE.replace('"left"', '"a\\nb"') + "[uncertainty]"),
                  ('name = "left"', 'name = "a\\nb"'))
    with pytest.raises(TaskError) as ei:
        task_from_toml_string(text, source="multi\nline")
    assert "\n" not in str(ei.value) and "duplicate obstacle name" in str(ei.value)


def test_load_never_modifies_the_file(tmp_path):
    """Fails if loading writes to the file or the directory (content, mtime, listing), or
    needs write permission."""
    p = write(tmp_path, EXAMPLE_TEXT, "ro.toml")
    old = os.stat(p).st_mtime_ns
    past = time.time_ns() - 10**10
    os.utime(p, ns=(past, past))
    before = (p.read_bytes(), os.stat(p).st_mtime_ns, sorted(os.listdir(tmp_path)))
    assert before[1] != old
    os.chmod(p, stat.S_IRUSR | stat.S_IRGRP | stat.S_IROTH)
    try:
        t = load_task(p)
        load_task(str(p))
    finally:
        os.chmod(p, stat.S_IRUSR | stat.S_IWUSR)
    assert (p.read_bytes(), os.stat(p).st_mtime_ns, sorted(os.listdir(tmp_path))) == before
    assert t == load_task(EXAMPLE)


# --------------------------------------------------------------------------------------
# round trips and helpers
# --------------------------------------------------------------------------------------


@pytest.mark.parametrize("name", ["peg_in_hole.toml", "l_shape.toml"])
def test_task_to_dict_round_trips(tmp_path, name):
    """Fails if task_to_dict loses or rounds anything (through the dict and through JSON)."""
    t = load_task(DATA / name)
    d = task_to_dict(t)
    assert parse_task(d) == t
    p = write(tmp_path, json.dumps(d), "rt.json")
    assert load_task(p) == t
    assert all(isinstance(v[0], str) for v in d["object"]["vertices"])


def test_with_uncertainty_scaled():
    """Fails if some bound of (a)-(e) is not multiplied, or something else is changed."""
    t = load_task(DATA / "l_shape.toml")
    s = t.with_uncertainty_scaled("3/2")
    k = F(3, 2)
    assert fr(s.object.tolerance) == k * fr(t.object.tolerance)
    for a, b in zip(t.obstacles, s.obstacles):
        assert fr(b.tolerance) == k * fr(a.tolerance)
        for attr in ("x", "y", "theta"):
            assert fr(getattr(b.placement, attr)) == k * fr(getattr(a.placement, attr))
        assert (a.vertices, a.origin, a.name) == (b.vertices, b.origin, b.name)
    for src in ("gripper", "object_in_gripper"):
        for attr in ("x", "y", "theta"):
            assert fr(getattr(getattr(s.uncertainty, src), attr)) == k * fr(getattr(getattr(t.uncertainty, src), attr))
    assert fr(s.uncertainty.force_sensor.torque) == k * fr(t.uncertainty.force_sensor.torque)
    assert (s.control, s.path, s.object.vertices) == (t.control, t.path, t.object.vertices)
    assert s != t and t.with_uncertainty_scaled(1) == t
    assert not t.with_uncertainty_scaled(0).has_uncertainty()
    with pytest.raises(TaskError):
        t.with_uncertainty_scaled(-1)


def test_obstacle_lookup_and_pose():
    t = load_task(DATA / "l_shape.toml")
    assert t.obstacle("wedge").origin == (Q("12.5"), Q("-1/3"))
    with pytest.raises(KeyError):
        t.obstacle("nope")
    p = Pose(1, "1/2", 0.25)
    assert tuple(p) == (1, Q("1/2"), Q("1/4")) and p[2] == Q("1/4")


# --------------------------------------------------------------------------------------
# the exact simple-polygon test against an independent parametric oracle
# --------------------------------------------------------------------------------------


def _cross(a, b):
    return a[0] * b[1] - a[1] * b[0]


def _sub(a, b):
    return (a[0] - b[0], a[1] - b[1])


def _intersection(p, q, r, s):
    """The intersection of closed segments pq and rs, solved parametrically with Fractions:
    None, ("point", X) or ("segment", lo, hi) (parameters along pq)."""
    d1, d2 = _sub(q, p), _sub(s, r)
    den = _cross(d1, d2)
    rp = _sub(r, p)
    if den != 0:
        a = F(_cross(rp, d2), den)
        b = F(_cross(rp, d1), den)
        if 0 <= a <= 1 and 0 <= b <= 1:
            return ("point", (p[0] + a * d1[0], p[1] + a * d1[1]))
        return None
    if _cross(rp, d1) != 0:
        return None  # parallel, distinct lines
    dd = d1[0] ** 2 + d1[1] ** 2
    t0 = F(rp[0] * d1[0] + rp[1] * d1[1], dd)
    sp = _sub(s, p)
    t1 = F(sp[0] * d1[0] + sp[1] * d1[1], dd)
    lo, hi = max(0, min(t0, t1)), min(1, max(t0, t1))
    if lo > hi:
        return None
    return ("segment", lo, hi)


def oracle_bad_pairs(pts):
    """All pairs (i, j), i < j, of edges that violate simplicity (distinct vertices)."""
    n = len(pts)
    bad = []
    for i in range(n):
        for j in range(i + 1, n):
            p, q = pts[i], pts[(i + 1) % n]
            r, s = pts[j], pts[(j + 1) % n]
            x = _intersection(p, q, r, s)
            adjacent = j == i + 1 or (i == 0 and j == n - 1)
            if x is None:
                continue
            if not adjacent:
                bad.append((i, j))
            elif x[0] == "segment" and x[1] < x[2]:
                bad.append((i, j))  # adjacent edges sharing more than their common vertex
    return bad


def oracle_area2(pts):
    n = len(pts)
    return sum(_cross(pts[i], pts[(i + 1) % n]) for i in range(n))


def task_with_object(vertices) -> dict:
    """The example with the object replaced (and no object tolerance)."""
    d = tomllib.loads(EXAMPLE_TEXT)
    d["object"]["vertices"] = [list(v) for v in vertices]
    d["object"].pop("tolerance", None)
    return d


@settings(max_examples=300)
@given(st.lists(st.tuples(st.integers(-3, 3), st.integers(-3, 3)), min_size=3, max_size=7))
def test_polygon_validation_matches_oracle(vertices):
    """Fails if the loader accepts a polygon the parametric oracle finds non-simple,
    clockwise or with repeated vertices, rejects a valid one, or reports edges that do not
    form the first violating pair."""
    n = len(vertices)
    distinct = len(set(vertices)) == n
    try:
        t = parse_task(task_with_object(vertices), source="poly")
    except TaskError as e:
        assert str(e).startswith("poly: object.vertices")
        if not distinct:
            assert "zero-length edge" in e.reason or "repeated vertex" in e.reason
            return
        bad = oracle_bad_pairs(vertices)
        if bad:
            m = re.search(r"not simple: edge (\d+) \w+ edge (\d+)", e.reason)
            assert m, e.reason
            assert (int(m.group(1)), int(m.group(2))) == min(bad)
        else:
            assert "clockwise" in e.reason
            assert oracle_area2(vertices) < 0
            # reversed, it loads
            parse_task(task_with_object(vertices[::-1]))
        return
    assert distinct and not oracle_bad_pairs(vertices) and oracle_area2(vertices) > 0
    assert [tuple(map(fr, v)) for v in t.object.vertices] == [tuple(map(F, v)) for v in vertices]


small = st.tuples(st.integers(-3, 3), st.integers(-3, 3))


@settings(max_examples=400)
@given(small, small, small, small)
def test_segment_meeting_matches_oracle(a, b, c, d):
    """The private segment test alone: fails if it misses or invents a common point of two
    closed segments, or misnames a crossing / collinear overlap."""
    from exactgeo.polygons import segments_meet as _segments_meet

    if a == b or c == d:
        return
    Fa, Fb, Fc, Fd = (tuple(map(Q, p)) for p in (a, b, c, d))
    got = _segments_meet(Fa, Fb, Fc, Fd)
    x = _intersection(a, b, c, d)
    if x is None:
        assert got is None
        return
    assert got is not None
    if x[0] == "segment" and x[1] < x[2]:
        assert got == "overlaps"
    elif got == "crosses":
        # a proper crossing: the common point is interior to both segments
        assert x[0] == "point" and x[1] not in (a, b, c, d)
    else:
        assert got == "touches"


def test_flat_vertex_is_allowed():
    """A vertex in the middle of a straight run is a simple polygon (documented)."""
    t = parse_task(task_with_object([(0, 0), (2, 0), (4, 0), (4, 3), (0, 3)]))
    assert len(t.object.vertices) == 5


def test_simplicity_test_is_near_linear_on_a_large_polygon(monkeypatch):
    """A 404-vertex comb (non-convex, many edge pairs with overlapping boxes) loads with a
    near-linear amount of exact work: the edge pairs the box filter passes on
    (``_BoxPartners.after``) and the exact tests run on them (``_o``, ``segments_meet``)
    are counted, not timed. Fails if the check examines a quadratic number of pairs
    (n(n-1)/2 = 81,406 here; the bound is 4n) or runs exact tests on pairs the filter
    did not pass. Timing belongs to bench/, not to a test."""
    import exactgeo.polygons as polygons

    teeth = 100
    # CCW: bottom edge left to right, up the right side, then the teeth right to left
    pts = [(0, -5), (4 * teeth, -5), (4 * teeth, 0)]
    for k in reversed(range(teeth)):
        pts += [(4 * k + 3, 0), (4 * k + 3, 10), (4 * k + 1, 10), (4 * k + 1, 0)]
    pts.append((0, 0))
    n = len(pts)
    assert n == 404 and len(set(pts)) == 404
    assert oracle_area2(pts) > 0
    count = {"pairs": 0, "exact": 0}
    after, orient, meet = polygons._BoxPartners.after, polygons._o, polygons.segments_meet

    def counted_after(self, a):
        out = after(self, a)
        count["pairs"] += len(out)
        return out

    def counted(f):
        def g(*args):
            count["exact"] += 1
            return f(*args)
        return g

    monkeypatch.setattr(polygons._BoxPartners, "after", counted_after)
    monkeypatch.setattr(polygons, "_o", counted(orient))
    monkeypatch.setattr(polygons, "segments_meet", counted(meet))
    t = parse_task(task_with_object(pts))
    assert len(t.object.vertices) == n
    assert n <= count["pairs"] <= 4 * n, count  # every edge meets its neighbour's box
    assert count["exact"] <= count["pairs"], count


# --------------------------------------------------------------------------------------
# tolerances that could make a polygon non-simple are refused
# --------------------------------------------------------------------------------------


def _disc_point(rng, tol):
    """A rational displacement of length <= tol (on the circle half of the time)."""
    while True:
        a, b = rng.randint(-60, 60), rng.randint(-60, 60)
        if 0 < a * a + b * b <= 3600:
            break
    k = F(60 * 60, a * a + b * b) if rng.random() < 0.5 else F(1)
    # scale onto (or inside) the circle with a rational factor <= the exact one
    s = F(1, 60)
    if k > 1:
        import math
        s = F(math.isqrt(int(k * 10**12)), 10**6) / 60  # <= sqrt(k)/60
    return (a * s * tol, b * s * tol)


def _unit_towards(p, q):
    """A rational vector of length <= 1 pointing (about) from p to q."""
    dx, dy = float(q[0] - p[0]), float(q[1] - p[1])
    n = (dx * dx + dy * dy) ** 0.5 or 1.0
    u = (F(round(dx / n * 10**6), 10**6) * F(999, 1000), F(round(dy / n * 10**6), 10**6) * F(999, 1000))
    assert u[0] ** 2 + u[1] ** 2 <= 1
    return u


def _nearest_points(p, q, r, s):
    """The endpoints/projections realising the distance between segments pq and rs."""
    best = None
    for a, b, x, flip in ((p, q, r, False), (p, q, s, False), (r, s, p, True), (r, s, q, True)):
        d = (b[0] - a[0], b[1] - a[1])
        t = F((x[0] - a[0]) * d[0] + (x[1] - a[1]) * d[1], 1) / (d[0] ** 2 + d[1] ** 2)
        t = max(F(0), min(F(1), t))
        y = (a[0] + t * d[0], a[1] + t * d[1])
        dist = (y[0] - x[0]) ** 2 + (y[1] - x[1]) ** 2
        pair = (x, y) if flip else (y, x)
        if best is None or dist < best[0]:
            best = (dist, pair)
    return best[1]


def _perturbations(pts, tol, rng, k=20):
    """Random disc displacements; for each non-adjacent edge pair the displacement that
    pushes the two edges straight towards each other by tol each; for each corner the one
    that closes it (its two neighbours towards each other, the corner away from them)."""
    n = len(pts)
    for c in range(n):
        u, s_, w = pts[c - 1], pts[c], pts[(c + 1) % n]
        moved = list(pts)
        du, dw = _unit_towards(u, w), _unit_towards(w, u)
        m = ((u[0] + w[0]) / 2, (u[1] + w[1]) / 2)
        ds = _unit_towards(m, s_) if m != s_ else (F(0), F(0))
        moved[c - 1] = (u[0] + du[0] * tol, u[1] + du[1] * tol)
        moved[(c + 1) % n] = (w[0] + dw[0] * tol, w[1] + dw[1] * tol)
        moved[c] = (s_[0] + ds[0] * tol, s_[1] + ds[1] * tol)
        yield moved
    for _ in range(k):
        e = [_disc_point(rng, tol) for _ in pts]
        yield [(p[0] + d[0], p[1] + d[1]) for p, d in zip(pts, e)]
    for i in range(n):
        for j in range(i + 2, n):
            if i == 0 and j == n - 1:
                continue
            a, b = _nearest_points(pts[i], pts[(i + 1) % n], pts[j], pts[(j + 1) % n])
            u = _unit_towards(a, b)
            moved = list(pts)
            for v in (i, (i + 1) % n):
                moved[v] = (moved[v][0] + u[0] * tol, moved[v][1] + u[1] * tol)
            for v in (j, (j + 1) % n):
                moved[v] = (moved[v][0] - u[0] * tol, moved[v][1] - u[1] * tol)
            yield moved


def _star(ts, radii):
    """A star-shaped polygon about the origin: rational unit directions
    ((1 − t²)/(1 + t²), 2t/(1 + t²)) in increasing angle (increasing t), so it is simple
    and counter-clockwise whenever it is not degenerate."""
    pts = []
    for t, r in zip(ts, radii):
        c, s_ = (1 - t * t) / (1 + t * t), 2 * t / (1 + t * t)
        pts.append((r * c, r * s_))
    return pts


@pytest.mark.slow
@settings(max_examples=200, deadline=None, suppress_health_check=[HealthCheck.large_base_example])
@given(st.lists(st.integers(-32, 32), min_size=3, max_size=8, unique=True).map(sorted),
       st.lists(st.sampled_from([F(1, 2), F(1), F(3, 2), F(2)]), min_size=3, max_size=8),
       st.sampled_from([F(1, 50), F(1, 10), F(1, 5), F(1, 3)]), st.randoms(use_true_random=False))
def test_accepted_tolerance_keeps_polygons_simple(ks, radii, tol, rng):
    """Soundness of the tolerance check: when a polygon loads with its tolerance, every
    sampled realization of (a) (random displacements within the discs, and the pushes of
    each pair of edges towards each other) is simple by the independent parametric
    oracle. Fails if the loader accepts a tolerance under which the polygon can
    self-intersect. A refusal must name object.tolerance and two edges."""
    pts = _star([F(k, 4) for k in ks], radii)
    if len(pts) < 3:
        return
    d = task_with_object(pts)
    d["object"]["vertices"] = [[str(x), str(y)] for x, y in pts]
    try:
        parse_task(d, source="poly")  # nominal validity first (no tolerance)
    except TaskError:
        return
    d["object"]["tolerance"] = str(tol)
    try:
        parse_task(d, source="poly")
    except TaskError as e:
        assert e.field == "object.tolerance", str(e)
        assert re.search(r"edges \d+ and \d+", e.reason), str(e)
        return
    for moved in _perturbations(pts, tol, rng):
        assert len(set(moved)) == len(moved)
        assert oracle_bad_pairs(moved) == [], (pts, tol, moved)
        # a flipped realization would mean a degenerate one on the way (the area is
        # continuous over the convex set of displacements)
        assert oracle_area2(moved) > 0, (pts, tol, moved)


@pytest.mark.parametrize("h", [F(1, 1000), F(1, 100), F(1, 20), F(1, 10), F(1, 2)])
@pytest.mark.parametrize("tol", [F(1, 100), F(1, 20)])
def test_tolerance_on_thin_triangles(h, tol):
    """A triangle of base 2 and height h: accepted with tolerance tol only if no
    realization flattens it. The realization that moves the apex down by tol and the base
    up by tol has area sign (h − 2 tol); if the loader accepts while that is <= 0 the check
    is unsound (this is the case only the corner test guards: a triangle has no
    non-adjacent edges)."""
    pts = [(F(-1), F(0)), (F(1), F(0)), (F(0), h)]
    d = task_with_object(pts)
    d["object"]["vertices"] = [[str(x), str(y)] for x, y in pts]
    d["object"]["tolerance"] = str(tol)
    try:
        parse_task(d, source="thin")
    except TaskError as e:
        assert e.field == "object.tolerance" and "too sharp" in e.reason, str(e)
        return
    flat = [(F(-1), tol), (F(1), tol), (F(0), h - tol)]
    assert oracle_area2(flat) > 0 and oracle_bad_pairs(flat) == [], (h, tol)


def test_tolerance_closing_a_slot_is_refused():
    """A U-shaped obstacle with a 0.03-wide slot: tolerance 0.02 could close the slot (two
    vertices 0.016 towards each other make the oracle find a crossing), so it is refused
    with the two edges named; tolerance 0.01 is accepted."""
    u = [(0, 0), (3, 0), (3, 2), (F(303, 200), 2), (F(303, 200), F(1, 2)), (F(297, 200), F(1, 2)),
         (F(297, 200), 2), (0, 2)]
    d = tomllib.loads(EXAMPLE_TEXT)
    d["obstacle"] = [{"name": "u", "vertices": [[str(x), str(y)] for x, y in u], "tolerance": "0.02"}]
    with pytest.raises(TaskError) as ei:
        parse_task(d, source="slot")
    assert ei.value.field == "obstacle[0].tolerance"
    assert "edges 2 and 5 come within twice the tolerance" in ei.value.reason, ei.value.reason
    closed = list(u)
    closed[3] = (closed[3][0] - F(16, 1000), closed[3][1])
    closed[6] = (closed[6][0] + F(16, 1000), closed[6][1])
    assert oracle_bad_pairs(closed)  # the refusal is warranted
    d["obstacle"][0]["tolerance"] = "0.01"
    parse_task(d, source="slot")


def test_tolerance_on_a_sharp_spike_is_refused():
    """A spike whose tip angle is far smaller than the tolerance allows: refused."""
    d = tomllib.loads(EXAMPLE_TEXT)
    d["object"]["vertices"] = [[-1, 0], [1, 0], ["0.001", 5]]
    d["object"]["tolerance"] = "0.01"
    parse_task(d, source="spike")  # fine: the tip's edges cannot fold at 0.01
    d["object"]["vertices"] = [[0, 0], [5, "0.001"], [5, "0.002"]]  # a needle
    with pytest.raises(TaskError) as ei:
        parse_task(d, source="spike")
    assert ei.value.field == "object.tolerance" and "too sharp" in ei.value.reason


def _brute_tolerance_first_pair(pts, tol):
    """Every pair of edges, in order, with the documented per-pair conditions: the
    oracle of the candidate enumeration (exactgeo.polygons._BoxPartners)."""
    from exactgeo.polygons import _seg_dist2

    n = len(pts)
    e = [(pts[j], pts[(j + 1) % n]) for j in range(n)]
    for a in range(n):
        for b in range(a + 1, n):
            if b == a + 1 or (a == 0 and b == n - 1):
                s_i = b if b == a + 1 else 0
                s, u, w = pts[s_i], pts[s_i - 1], pts[(s_i + 1) % n]
                A = (u[0] - s[0], u[1] - s[1])
                B = (w[0] - s[0], w[1] - s[1])
                cross, dot = A[0] * B[1] - A[1] * B[0], A[0] * B[0] + A[1] * B[1]
                aa, bb = A[0] ** 2 + A[1] ** 2, B[0] ** 2 + B[1] ** 2

                def clear(x):
                    m = x - 4 * tol * tol
                    return m > 0 and m * m > 8 * tol * tol * (aa + bb)

                if not (clear(abs(cross)) or clear(-dot)):
                    return (a, b)
                for j in (a, b):
                    p, q = e[j]
                    if abs(q[0] - p[0]) <= 2 * tol and abs(q[1] - p[1]) <= 2 * tol:
                        return (a, b)
                continue
            (p, q), (r, t) = e[a], e[b]
            d2 = min(_seg_dist2(p, q, r), _seg_dist2(p, q, t), _seg_dist2(r, t, p),
                     _seg_dist2(r, t, q))
            if d2 <= 4 * tol * tol:
                return (a, b)
    return None


@settings(max_examples=150)
@given(st.lists(st.integers(2, 9), min_size=3, max_size=14),
       st.sampled_from(["1/1000", "1/50", "1/10", "1/3", "1", "3"]))
def test_tolerance_check_reports_the_first_pair(radii, tol):
    """The candidate pairs (float bounding-box prefilter, walked in order with early exit)
    give exactly the first pair that the brute-force scan of every pair finds. Fails if
    the prefilter loses a pair or the walk is out of order."""
    import math

    from exactgeo.polygons import simplicity_violation_under_tolerance as _tolerance_breaks_simplicity

    n = len(radii)
    pts = [(Q(round(radii[k] * math.cos(2 * math.pi * k / n), 3)),
            Q(round(radii[k] * math.sin(2 * math.pi * k / n), 3))) for k in range(n)]
    got = _tolerance_breaks_simplicity(tuple(pts), Q(tol))
    want = _brute_tolerance_first_pair(pts, Q(tol))
    assert (got[:2] if got else None) == want
