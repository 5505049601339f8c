"""Tests of pathval.margin: the scaling of each source, the k-section search and its
guarantee (against threshold oracles, monotone and not), and the margin of real tasks
re-checked by independent verifications of the scaled tasks.

What would make them fail: a source scaled that should not be (or not scaled), a search
that returns a scale that was not verified feasible, a scale above that was not verified
infeasible, a bracket wider than the precision, a result that depends on the number of
workers, a --write-scaled file that overwrites the task or reads back differently.
"""

from __future__ import annotations

import hashlib
import json
from pathlib import Path

import pytest
from flint import fmpq
from hypothesis import given
from hypothesis import strategies as st

from exactgeo import Q
from pathval.cli import main
from pathval.errors import InputError, TaskError
from pathval.interface.failures import classify_failure
from pathval.margin import (
    FRICTION,
    SOURCES,
    Probe,
    exact_text,
    margin,
    scale_task,
    search_scales,
    shortest_decimal_between,
    write_scaled_task,
)
from pathval.report.path_report import evaluate_path
from pathval.task.loader import load_task, task_from_toml_string, task_to_dict

EXAMPLES = Path(__file__).resolve().parents[3] / "examples"
COMPLIANT = EXAMPLES / "peg_in_hole_compliant.toml"
AMBIGUOUS = EXAMPLES / "peg_in_hole_ambiguous.toml"

TWO_SOURCE_TASK = """
name = "box-above-floor"
[object]
vertices = [[-1, 0], [1, 0], [1, 1], [-1, 1]]
tolerance = "0.01"
[[obstacle]]
name = "floor"
vertices = [[-10, -5], [10, -5], [10, 0], [-10, 0]]
tolerance = "0.02"
placement = { x = "0.1", y = "0.2", theta = "0.003" }
[uncertainty]
gripper = { x = "0.1", y = "0.1", theta = "0.01" }
object_in_gripper = { x = "0.2", y = "0.3", theta = "0.02" }
force_sensor = { force = "0.5", torque = "2" }
[control]
damping = { b = 1, b_theta = 4 }
friction = ["0.2", "0.4"]
[path]
configurations = [[0, 3, 0], [0, 2, 0]]
step = "0.5"
"""


# ------------------------------------------------------------------ scaling


def _bounds(t):
    """Every bound of every source, by source (exact), from the task dict."""
    d = task_to_dict(t)
    return {
        "a": [d["object"]["tolerance"]] + [o["tolerance"] for o in d["obstacle"]],
        "b": [[o["placement"][k] for k in ("x", "y", "theta")] for o in d["obstacle"]],
        "c": [d["uncertainty"]["gripper"][k] for k in ("x", "y", "theta")],
        "d": [d["uncertainty"]["object_in_gripper"][k] for k in ("x", "y", "theta")],
        "e": [d["uncertainty"]["force_sensor"][k] for k in ("force", "torque")],
        FRICTION: d["control"]["friction"],
        "rest": (d["object"]["vertices"], [o["vertices"] for o in d["obstacle"]],
                 d["control"]["damping"], d["path"]),
    }


def _times(v, f):
    if isinstance(v, list):
        return [_times(x, f) for x in v]
    return str(Q(v) * f)


@pytest.mark.parametrize("key", SOURCES)
def test_scaling_one_source_multiplies_exactly_its_bounds(key):
    t = task_from_toml_string(TWO_SOURCE_TASK)
    before = _bounds(t)
    f = fmpq(7, 3)
    after = _bounds(scale_task(t, {key: f}))
    for k in before:
        want = _times(before[k], f) if k == key else before[k]
        assert after[k] == want, k
    assert _bounds(t) == before  # the input task is not changed


def test_all_sources_together_is_with_uncertainty_scaled():
    t = task_from_toml_string(TWO_SOURCE_TASK)
    f = fmpq(3, 2)
    assert scale_task(t, {k: f for k in SOURCES}) == t.with_uncertainty_scaled(f)
    mixed = scale_task(t, {"a": f, "b": f, "c": f, "d": f, "e": fmpq(1)})
    assert mixed != t.with_uncertainty_scaled(f)
    assert _bounds(mixed)["e"] == _bounds(t)["e"]


def test_friction_width_scales_about_the_midpoint_and_refuses_negative():
    t = task_from_toml_string(TWO_SOURCE_TASK)  # [0.2, 0.4]
    s = scale_task(t, {FRICTION: 2})
    assert (s.control.mu_lo, s.control.mu_hi) == (fmpq(1, 10), fmpq(1, 2))
    z = scale_task(t, {FRICTION: 0})
    assert z.control.mu_lo == z.control.mu_hi == fmpq(3, 10)
    assert scale_task(t, {FRICTION: 3}).control.mu_lo == 0  # exactly at 0 is allowed
    with pytest.raises(TaskError, match="below 0"):
        scale_task(t, {FRICTION: fmpq(31, 10)})


def test_a_scaled_tolerance_that_may_break_simplicity_is_refused_by_the_loader():
    t = task_from_toml_string(TWO_SOURCE_TASK)
    with pytest.raises(TaskError, match="can make the polygon non-simple"):
        scale_task(t, {"a": 100})  # object tolerance 1 on a box of height 1
    with pytest.raises(TaskError, match="non-negative"):
        scale_task(t, {"c": -1})


# ------------------------------------------------------------------ short decimals


@given(st.fractions(min_value=0, max_value=1000), st.fractions(min_value=0, max_value=10))
def test_shortest_decimal_is_inside_and_shortest(a, w):
    lo, hi = fmpq(a.numerator, a.denominator), fmpq(a.numerator, a.denominator) + fmpq(
        w.numerator, w.denominator)
    d = shortest_decimal_between(lo, hi)
    assert lo <= d <= hi
    text = exact_text(d)
    assert Q(text) == d
    digits = len(text.split(".")[1]) if "." in text else 0
    if lo == hi:
        assert d == lo
    elif digits:  # no decimal with fewer digits lies in [lo, hi]
        unit = fmpq(1, 10 ** (digits - 1))
        k = (lo / unit).ceil()
        assert fmpq(k) * unit > hi


# ------------------------------------------------------------------ the search on oracles


def _drive(oracle, precision=fmpq(1, 100), max_scale=fmpq(100), width=2):
    """Run the search generator against ``oracle(scale) -> feasible``; return the outcome
    and every probe made."""
    probes = {}
    gen = search_scales(precision, max_scale, width)
    try:
        scales = next(gen)
        while True:
            got = []
            for s in scales:
                assert s not in probes, "a scale probed twice"
                probes[s] = Probe(s, "feasible" if oracle(s) else "infeasible", "x")
                got.append(probes[s])
            scales = gen.send(got)
    except StopIteration as stop:
        return stop.value, probes


def _check_guarantee(out, probes, precision):
    assert out.lo is not None and probes[out.lo.scale].feasible
    if out.hi is not None:
        assert not probes[out.hi.scale].feasible
        assert out.lo.scale < out.hi.scale
        if out.limit != "min_scale":
            assert out.hi.scale - out.lo.scale <= precision * out.lo.scale


@given(st.fractions(min_value=0, max_value=150), st.integers(1, 4))
def test_search_brackets_a_monotone_threshold(t, width):
    thr = fmpq(t.numerator, t.denominator)
    p = fmpq(1, 100)
    out, probes = _drive(lambda s: s <= thr, p, fmpq(100), width)
    if thr >= 100:
        assert out.limit == "max_scale" and out.hi is None and out.lo.scale == 100
        return
    if thr < fmpq(1, 1024):
        assert out.limit == "min_scale" and out.lo.scale == 0
        return
    _check_guarantee(out, probes, p)
    assert out.lo.scale <= thr < out.hi.scale  # monotone: the true threshold is bracketed


@given(st.lists(st.fractions(min_value=0, max_value=20), min_size=2, max_size=8),
       st.integers(1, 3))
def test_search_guarantee_holds_for_non_monotone_feasibility(cuts, width):
    """Feasible on alternating intervals between sorted cut points (feasible at 0): the
    bracket is still a verified feasible scale and a verified infeasible one, the first
    failure above the anchor among the probes, within the precision."""
    cuts = sorted(fmpq(c.numerator, c.denominator) for c in cuts)

    def oracle(s):
        return sum(1 for c in cuts if c < s) % 2 == 0

    p = fmpq(1, 50)
    out, probes = _drive(oracle, p, fmpq(64), width)
    if out.lo is None:
        return
    if out.limit in ("max_scale", "min_scale"):
        assert probes[out.lo.scale].feasible
        return
    _check_guarantee(out, probes, p)
    anchor = 1 if probes[fmpq(1)].feasible else 0
    below = [s for s in probes if anchor <= s < out.hi.scale]
    assert all(probes[s].feasible for s in below)  # the first failure above the anchor


def test_search_reports_no_feasible_scale_when_zero_fails():
    out, probes = _drive(lambda s: False)
    assert out.lo is None and out.hi.scale == 0 and set(probes) == {0, 1}


def test_non_monotone_probes_are_flagged():
    # feasible up to 3, infeasible on (3, 5], feasible again above 5: the growth probe at
    # 8 is feasible but lies above the scale where the search found the first failure
    r = margin_from_oracle(lambda s: s <= 3 or s > 5)
    assert r.lo.scale <= 3 < r.hi.scale <= fmpq(303, 100)
    assert not r.monotone_in_probes
    # the documented limitation: a failing interval between two probes is not seen
    # (here (2, 3], between the growth probes 2 and 4): the search reaches --max-scale
    r = margin_from_oracle(lambda s: s <= 2 or s > 3)
    assert r.limit == "max_scale" and r.hi is None and r.monotone_in_probes


def margin_from_oracle(oracle):
    from pathval.margin import MarginResult

    out, probes = _drive(oracle, width=4)
    return MarginResult(("c",), fmpq(1, 100), fmpq(100), out.lo, out.hi, out.limit,
                        tuple(probes[s] for s in sorted(probes)), out.rounds)


# ------------------------------------------------------------------ real tasks


def _reverify(task, keys, scale):
    return evaluate_path(scale_task(task, {k: scale for k in keys}))


@pytest.mark.slow
@pytest.mark.parametrize("path", [COMPLIANT, AMBIGUOUS])
def test_margin_of_an_example_is_reverified_independently(path):
    task = load_task(path)
    r = margin(task, precision=fmpq(1, 20))
    j = r.joint
    at = _reverify(task, j.keys, j.scale)
    assert at.feasible and at.path_class == j.lo.path_class
    above = _reverify(task, j.keys, j.hi.scale)
    assert not above.feasible and above.path_class == j.hi.path_class
    assert j.hi.scale - j.scale <= fmpq(1, 20) * j.scale
    given_ = evaluate_path(task)
    assert r.exit_code == (0 if given_.feasible else 1)
    assert (j.scale >= 1) == given_.feasible
    first = j.hi.first_blocking
    assert first["index"] == above.blocking[0].index


@pytest.mark.slow
def test_per_source_margin_holds_the_other_sources_at_their_bounds():
    task = load_task(COMPLIANT)
    r = margin(task, precision=fmpq(1, 2), per_source=True, max_scale=4, probes_per_round=1)
    assert set(r.per_source) == set(SOURCES)
    for k, res in r.per_source.items():
        assert res.keys == (k,)
        at = evaluate_path(scale_task(task, {k: res.scale}))
        assert at.feasible and at.path_class == res.lo.path_class
        assert res.limit == "max_scale" and res.scale == 4  # alone, each source goes past 4
        if res.hi is not None and res.hi.status == "infeasible":
            assert not evaluate_path(scale_task(task, {k: res.hi.scale})).feasible
    # each source alone has at least the joint margin on this task (it is monotone here)
    assert all(res.scale >= r.joint.scale for res in r.per_source.values())


def test_an_absent_source_is_reported_not_searched():
    task = load_task(COMPLIANT)  # single friction value
    r = margin(task, friction=True, precision=fmpq(1, 2), max_scale=2)
    assert FRICTION not in r.joint.keys and r.joint.keys == SOURCES
    t = task_from_toml_string(TWO_SOURCE_TASK.replace('friction = ["0.2", "0.4"]',
                                                      'friction = "0.3"'))
    r = margin(t.without_uncertainty(), friction=True, per_source=True, max_scale=2)
    assert r.joint.absent and all(res.absent for res in r.per_source.values())
    assert r.verifications == 1  # only the task as given


# ------------------------------------------------------------------ command line


def run(capsys, *argv):
    code = main([str(a) for a in argv])
    out, err = capsys.readouterr()
    return code, out, err


def _digest(p: Path):
    return hashlib.sha256(p.read_bytes()).hexdigest(), p.stat().st_mtime_ns


@pytest.mark.slow
def test_cli_margin_json_write_scaled_and_reverify(tmp_path, capsys):
    before = _digest(COMPLIANT)
    out_file = tmp_path / "scaled.toml"
    code, out, err = run(capsys, "margin", COMPLIANT, "--jobs", "1", "--precision", "0.05",
                         "--format", "json", "--write-scaled", out_file)
    assert code == 0, err
    d = json.loads(out)
    for key in ("scale", "class_at", "class_above", "precision", "first_failure"):
        assert key in d
    assert d["precision"] == "0.05" and d["written"] == str(out_file)
    s = Q(d["scale"])
    assert Q(d["scale_above"]) - s <= s / 20
    # the written file is the task scaled by s: pathval verify gives class_at
    assert load_task(out_file) == scale_task(load_task(COMPLIANT), {k: s for k in SOURCES}
                                             ).replace(name=load_task(out_file).name)
    code, vout, _ = run(capsys, "verify", out_file, "--format", "json")
    assert code == 0 and json.loads(vout)["path_class"] == d["class_at"]
    assert _digest(COMPLIANT) == before


def test_cli_margin_refuses_to_overwrite_the_task(tmp_path, capsys):
    task = tmp_path / "t.toml"
    task.write_text(COMPLIANT.read_text())
    before = _digest(task)
    for target in (task, tmp_path / "." / "t.toml"):
        code, out, err = run(capsys, "margin", task, "--jobs", "1", "--write-scaled", target)
        assert code == 2 and out == ""
        assert "refusing to overwrite the task file" in err and "Traceback" not in err
    link = tmp_path / "link.toml"
    link.symlink_to(task)
    code, _, err = run(capsys, "margin", task, "--jobs", "1", "--write-scaled", link)
    assert code == 2 and "refusing" in err
    assert _digest(task) == before


def test_a_scaled_task_that_cannot_be_written_is_bad_input(tmp_path):
    """A --write-scaled file the system refuses (here: a name too long) is the user's to fix:
    a one-line InputError naming the option, exit code 2 by the one bad-input rule
    (pathval.interface.failures); it was an internal failure (exit 3) before issue 22."""
    target = tmp_path / ("x" * 300 + ".toml")
    with pytest.raises(InputError) as e:
        write_scaled_task(load_task(COMPLIANT), SOURCES, fmpq(1), target)
    assert str(e.value).startswith("--write-scaled: cannot write ")
    assert classify_failure(e.value) == 2


@pytest.mark.parametrize("argv, what", [
    (["--precision", "0"], "--precision"),
    (["--precision", "abc"], "--precision"),
    (["--max-scale", "0.5"], "--max-scale"),
    (["--write-scaled", "x.txt"], "--write-scaled"),
    (["--probes-per-round", "0"], "--probes-per-round"),
    (["--jobs", "0"], "--jobs"),
])
def test_cli_margin_bad_options_are_one_line_exit_2(capsys, argv, what):
    code, out, err = run(capsys, "margin", COMPLIANT, *argv)
    assert code == 2 and out == ""
    lines = [ln for ln in err.splitlines() if ln.strip()]
    assert len(lines) == 1 and lines[0].startswith("pathval: error: ") and what in lines[0]


@pytest.mark.slow
def test_cli_margin_text_and_quiet(capsys, tmp_path):
    code, out, _ = run(capsys, "margin", AMBIGUOUS, "--jobs", "1", "--precision", "0.1", "-q")
    assert code == 1  # the task as given is not feasible: verify's exit code
    s = Q(out.strip())
    assert 0 < s < 1
    png = tmp_path / "m.png"
    code, out, _ = run(capsys, "margin", AMBIGUOUS, "--jobs", "1", "--precision", "0.25",
                       "--plot", png, "--plot-points", "3")
    assert code == 1 and "s = " in out and "verified not feasible" in out
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


@pytest.mark.slow
def test_the_validity_of_the_scaled_task_limits_the_search():
    """The box stays free at every scale, so the friction interval [0.2, 0.4] can widen
    only until it reaches 0 (scale 3): above that the scaled task is invalid, which is
    reported as the limit with class_above null."""
    t = task_from_toml_string(TWO_SOURCE_TASK)
    r = margin(t, friction=True, per_source=True, precision=fmpq(1, 100), max_scale=64)
    assert FRICTION in r.joint.keys
    fr = r.per_source[FRICTION]
    assert fr.limit == "invalid" and fr.hi.status == "invalid" and "below 0" in fr.hi.reason
    assert fr.scale <= 3 < fr.hi.scale <= fr.scale * fmpq(101, 100)
    d = fr.as_dict()
    assert d["class_above"] is None and d["class_at"] == "free"
    # source (a): the object's tolerance may not reach half the box's height
    a = r.per_source["a"]
    assert a.limit == "invalid" and "non-simple" in a.hi.reason
