"""Issue 13: hostile and huge input gets one line and exit code 2, before any large
allocation; values beyond the float range are printed, not crashed on.

* the limits (:mod:`pathval.limits`): file size, nesting depth, token length, digits,
  vertices, samples counted exactly before sampling (``--max-samples``);
* the one number grammar (ASCII digits only) for TOML, JSON and the command line;
* messages in the task's words (``null``, ``true``, ``an array``), never Python's;
* formatting of values that do not fit a float (text and JSON);
* a seeded fuzz slice of ``tools/fuzz_inputs.py`` (in-process, plus three hostile cases
  as subprocesses under ``ulimit -v``): exit 0/1/2 only, one stderr line on exit 2, no
  traceback, malformed input never accepted, the input file unchanged.

Fails if a limit is checked after the allocation (the process would exhaust memory or
time), if a malformed number is accepted, or if a message uses a Python type name.
"""

from __future__ import annotations

import importlib.util
import json
import resource
import sys
import time
from pathlib import Path

import pytest

from exactgeo import Q
from exactgeo.errors import InvalidNumberError
from exactgeo.numbers import MAX_DIGITS, format_number, to_float_or_none
from pathval import limits
from pathval.cli import main
from pathval.errors import TaskError
from pathval.evaluation.evaluate import discretize_path
from pathval.task.loader import load_task, parse_task, task_from_toml_string

ROOT = Path(__file__).resolve().parents[3]
SMALL = ROOT / "examples" / "guarded_wedge_on_floor.toml"


def _tool():
    spec = importlib.util.spec_from_file_location("fuzz_inputs", ROOT / "tools" / "fuzz_inputs.py")
    mod = importlib.util.module_from_spec(spec)
    sys.modules.setdefault("fuzz_inputs", mod)  # dataclasses look their module up
    spec.loader.exec_module(mod)
    return mod


def run(capsys, *argv):
    code = main([str(a) for a in argv])
    out, err = capsys.readouterr()
    return code, out, err


def one_line(err: str) -> str:
    lines = [ln for ln in err.splitlines() if ln.strip()]
    assert len(lines) == 1 and "Traceback" not in err, err[-2000:]
    return lines[0]


# ------------------------------------------------------------------ number grammar


@pytest.mark.parametrize("text", ["\u0661", "\uff11", "1\u30000", "1_000", "0x10", "1,5",
                                  "\u00bd", "1e", ".", "1/0", "nan", "1e4001", "1" * (MAX_DIGITS + 1),
                                  "1/" + "3" * (MAX_DIGITS + 1)])
def test_number_grammar_refuses(text):
    with pytest.raises(InvalidNumberError):
        Q(text)


@pytest.mark.parametrize("text,value", [(" 1/3 ", Q(1) / 3), ("-1 / -3", Q(1) / 3), (".5", Q(1) / 2),
                                        ("5.", Q(5)), ("+2.5e-3", Q(1) / 400),
                                        ("1e4000", Q(10) ** 4000), ("0" * 5000 + "1", Q(1))])
def test_number_grammar_accepts(text, value):
    assert Q(text) == value


def test_type_words():
    for v, word in ((None, "null"), (True, "true"), ([1], "an array of 1"), ({}, "a table")):
        with pytest.raises(InvalidNumberError, match=f"got {word}"):
            Q(v)


def test_format_beyond_float_range():
    """Exact when short, scientific text otherwise; exact integer arithmetic, so it works
    far outside the float range (an oracle: the mantissa digits of 10**k/3)."""
    assert format_number(Q("1e400")) == "~1e+400"
    assert format_number(-Q(10) ** 4000 / 3) == "~-3.33333e+3999"
    assert format_number(Q("1e-400")) == "~1e-400"
    assert format_number(Q("2/7") * Q(10) ** -350) == "~2.85714e-351"
    assert format_number(Q("-26/5")) == "-26/5"
    assert to_float_or_none(Q("1e400")) is None and to_float_or_none(Q("1/4")) == 0.25


# ------------------------------------------------------------------ limits


def test_sample_count_is_exact_and_checked_before_sampling():
    t = load_task(SMALL)
    n = limits.path_sample_count(t)
    assert n == len(discretize_path(t))
    with pytest.raises(TaskError, match=f"would need {n} samples.*limit of {n - 1}"):
        discretize_path(t, max_samples=n - 1)
    assert len(discretize_path(t, max_samples=n)) == n
    # a step of 1e-300: the count (about 10^301) is computed, not sampled
    far = t.replace(path=t.path.__class__(t.path.configurations, Q("1e-300")))
    with pytest.raises(TaskError, match=r"about 10\^30[01] samples"):
        limits.check_sample_count(far)


@pytest.mark.parametrize("n,length2,step", [(1, 0, 1), (1, 1, 1), (2, 2, 1), (3, 4, Q(1) / 1),
                                            (10**40, Q(10) ** 80, 1)])
def test_segment_sample_count(n, length2, step):
    """Smallest n with (n step)^2 >= length^2 (brute-force oracle at the boundary)."""
    k = limits.segment_sample_count(Q(length2), Q(step))
    assert (k * Q(step)) ** 2 >= Q(length2) and (k == 1 or ((k - 1) * Q(step)) ** 2 < Q(length2))
    assert k == (n if n != 3 else 2)


@pytest.mark.parametrize("text,what", [
    ("a = " + "[" * 40 + "1" + "]" * 40, "nesting deeper"),
    ("a = " + "{b = " * 40 + "1" + "}" * 40, "nesting deeper"),
    (".".join(["a"] * 40) + " = 1", "nesting deeper"),
    ("[" + ".".join(["a"] * 40) + "]", "nesting deeper"),
    (".".join(["a"] * 100_000) + " = 1", "nesting deeper"),
    ("a" * 5000 + " = 1", "characters exceeds the limit"),
    ("a = 1" + "0" * 5000, "characters exceeds the limit"),
])
def test_toml_scanner_refuses_before_parsing(text, what):
    t0 = time.perf_counter()
    with pytest.raises(TaskError, match=what):
        task_from_toml_string(text)
    assert time.perf_counter() - t0 < 5


def test_toml_scanner_depth_of_a_real_task_is_small():
    # every example passes the scanner with a much smaller limit
    for p in sorted((ROOT / "examples").glob("*.toml")):
        limits.scan_text(p.read_text(), "toml", str(p), max_depth=6)
    limits.scan_text((ROOT / "tests/pathval/data/peg_in_hole.json").read_text(), "json", "j",
                     max_depth=6)


def test_file_size_limit(tmp_path):
    p = tmp_path / "big.toml"
    p.write_bytes(SMALL.read_bytes() + b"#" * (limits.MAX_FILE_BYTES + 1))
    with pytest.raises(TaskError, match=r"bytes, more than the limit of 8388608 bytes"):
        load_task(p)


def test_polygon_vertex_cap():
    d = json.loads((ROOT / "tests/pathval/data/peg_in_hole.json").read_text())
    d["object"]["vertices"] = [[0, 0]] * (limits.MAX_POLYGON_VERTICES + 1)
    with pytest.raises(TaskError, match="50001 vertices, more than the limit of 50000"):
        parse_task(d)


def test_lone_surrogate_name_refused_and_messages_in_task_words(tmp_path, capsys):
    d = json.loads((ROOT / "tests/pathval/data/peg_in_hole.json").read_text())
    d["name"] = "\ud800"
    p = tmp_path / "s.json"
    p.write_text(json.dumps(d))
    code, out, err = run(capsys, "verify", p)
    assert code == 2 and "lone surrogate" in one_line(err)
    d["name"] = "ok"
    d["path"]["step"] = None
    p.write_text(json.dumps(d))
    code, out, err = run(capsys, "verify", p)
    assert code == 2 and one_line(err).endswith("path.step: expected a number, got null")


def test_huge_values_are_printed(tmp_path, capsys):
    t = SMALL.read_text()
    import re

    t = re.sub(r"configurations = \[[^\n]*\]\]", 'configurations = [["1e400", 0, 0]]', t)
    p = tmp_path / "far.toml"
    p.write_text(t)
    code, out, err = run(capsys, "verify", p, "--format", "json")
    assert code == 0, err
    c = json.loads(out)["configurations"][0]
    assert c["configuration"][0] is None and c["configuration_exact"][0] == "1" + "0" * 400
    code, out, err = run(capsys, "explain", SMALL, "--at", "0,5,0", "--velocity", "1e400,0,0")
    assert code in (0, 1) and "~1e+400" in out
    t = re.sub(r'tolerance = "[^"]*"', 'tolerance = "1e400"', SMALL.read_text(), count=1)
    p.write_text(t)
    code, out, err = run(capsys, "verify", p)
    assert code == 2 and "~1e+400" in one_line(err)


def test_max_samples_option(capsys):
    code, out, err = run(capsys, "verify", SMALL, "--max-samples", "3")
    assert code == 2 and "--max-samples" in one_line(err) and "path.step" in err
    code, out, err = run(capsys, "verify", SMALL, "--max-samples", "\u0663")
    assert code == 2 and "positive integer" in one_line(err)


# ------------------------------------------------------------------ fuzz slice


def test_fuzz_slice_in_process(tmp_path):
    """Every kind of tools/fuzz_inputs.py, a seeded slice, in-process; each case must meet
    the properties and end within 30 s; the process's peak memory stays < 2 GB."""
    tool = _tool()
    skip = {"polygon", "file-size", "number-extreme"}  # slow kinds: run by the script
    cases = [c for c in tool.make_cases(2, 70) if c.kind not in skip][:45]
    assert len({c.kind for c in cases}) >= 11
    for k, case in enumerate(cases):
        o = tool.run_case(case, tmp_path / f"c{k}", subprocess_mode=False)
        assert not o.problems, (case.kind, case.note, o.code, o.problems)
        assert o.seconds < 30, (case.kind, case.note, o.seconds)
    assert resource.getrusage(resource.RUSAGE_SELF).ru_maxrss < 2 * 1024 * 1024  # KB


@pytest.mark.parametrize("form", ["nesting", "sampling", "json-digits"])
def test_fuzz_hostile_subprocess_under_memory_limit(tmp_path, form):
    """Three hostile kinds as real processes under ulimit -v 4000000 and a 60 s timeout."""
    tool = _tool()
    case = next(c for c in tool.make_cases(3, 200) if c.kind == form and
                ("100000" in c.note or form != "nesting"))
    o = tool.run_case(case, tmp_path, subprocess_mode=True, timeout=60)
    assert not o.problems and o.code == 2, (case.note, o.code, o.problems)
