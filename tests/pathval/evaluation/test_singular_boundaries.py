"""Issue 17: a valid task is never answered as bad input, and an internal failure is not
reported as the user's fault.

* the task of the issue (edge-vertex contact near the ill-posed border mu|N^T B^-1 T| ~
  N^T B^-1 N) exits 0 or 1 with a verdict, in verify and in explain;
* a deterministic slice of ``tools/singular_tasks.py`` (valid tasks near every singular
  boundary: ill-posed contacts, tangent commands, near-zero-length edges, mu = 0 and large
  mu, b_theta = b and b_theta >> b) exits 0 or 1 in verify and explain, and every certain
  region label at orientation 0 agrees with the exact nominal realization (oracle);
* an internal failure exits 3 with one line naming the task and the configuration and
  saying how to report it; the traceback only with --debug;
* the stick determinant's positive form equals ``a gamma - beta^2`` exactly.

Fails if a singular enclosure escapes as an exception (exit 2 or 3), if an internal error
is classified as bad input, or if a certified label contradicts the exact solution.
"""

from __future__ import annotations

import importlib.util
import json
import random
from fractions import Fraction
from pathlib import Path

import pytest
from flint import fmpq

from exactgeo import Interval
from exactgeo.errors import DegenerateError, SingularEnclosureError
from pathval.cli import EXIT_INTERNAL, main
from pathval.motion.corrective import stick_determinant
from pathval.errors import CertificationError, InputError, InternalError, TaskError
from pathval.interface.failures import classify_failure
from pathval.contacts.mechanics import contact_forms

ROOT = Path(__file__).resolve().parents[3]

ISSUE_TASK = """
name = "spike-big-step"
[object]
vertices = [["-4", "-3"], ["4", "-3"], ["4", "3"], ["-4", "3"]]
tolerance = "0.01"
[[obstacle]]
name = "spike"
vertices = [["-6", "-6"], ["6", "-6"], ["0", "0"]]
tolerance = "0.01"
placement = { x = "0.02", y = "0.02", theta = "0.001", origin = ["0", "0"] }
[uncertainty]
gripper = { x = "0.03", y = "0.03", theta = "0.003" }
object_in_gripper = { x = "0.02", y = "0.02", theta = "0.002" }
force_sensor = { force = "0.5", torque = "2" }
[control]
damping = { b = "1", b_theta = "1" }
friction = "1"
[path]
configurations = [["-3.25206", "4.617322", "0.05"], ["-2.649312", "2.92124", "0.05"]]
step = "0.15"
"""


def _tool():
    spec = importlib.util.spec_from_file_location("singular_tasks",
                                                  ROOT / "tools" / "singular_tasks.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def run(capsys, *argv):
    code = main([str(a) for a in argv])
    out, err = capsys.readouterr()
    return code, out, err


def test_issue_task_has_a_verdict(tmp_path, capsys):
    """The task of issue 17 made verify exit 2 (division by an interval containing 0)."""
    f = tmp_path / "spike.toml"
    f.write_text(ISSUE_TASK)
    code, out, err = run(capsys, "verify", f, "--format", "json")
    assert code in (0, 1), err
    d = json.loads(out)
    assert d["path_class"] in ("free", "compliant", "guarded", "ambiguous")
    assert d["exit_code"] == code
    # explain at every sample with a contact: a verdict too
    for c in d["configurations"]:
        if not c["contacts"]:
            continue
        code, out, err = run(capsys, "explain", f, "--at=" + ",".join(c["configuration_exact"]),
                             "--velocity=" + ",".join(c["velocity_exact"]), "--format", "json")
        assert code in (0, 1), err
        assert (code == 0) == (json.loads(out)["class"] in ("free", "compliant", "guarded"))


# cases 95 and 129 exited 2 before the fix (seed 17); the rest cover each template
SLICE = [95, 129, 143, 0, 1, 2, 3, 4, 5, 6, 7, 8, 10, 13, 23, 106]


@pytest.mark.slow
def test_generated_tasks_near_singular_boundaries(tmp_path):
    tool = _tool()
    results = [tool.run_case(17, i, tmp_path) for i in SLICE]
    bad = [(r["index"], r["problems"]) for r in results if not r["ok"]]
    assert not bad
    templates = {r["meta"]["template"] for r in results}
    assert templates == {"spike", "floor", "short-edge", "issue17"}
    assert sum(r.get("oracle_checks", 0) for r in results) > 0  # the oracle ran


def test_nominal_oracle_detects_a_wrong_label(tmp_path):
    """The oracle is not vacuous: a contact in the nominal realization whose label is
    deliberately mislabelled is caught (nominal_label returns the true label)."""
    tool = _tool()
    task = {"object": {"vertices": [["0", "-1"], ["2", "2"], ["-2", "2"]]},
            "obstacle": [{"name": "floor", "vertices": [["-50", "-5"], ["50", "-5"],
                                                          ["50", "0"], ["-50", "0"]]}],
            "control": {"damping": {"b": "1", "b_theta": "1"}, "friction": "0"}}
    c = {"kind": "vertex-edge", "object_feature": 0, "obstacle_feature": 2}
    at = (Fraction(3), Fraction(1), Fraction(0))
    assert tool.nominal_label(task, at, (Fraction(0), Fraction(1), Fraction(0)), c, "0") == 0
    k_press = tool.nominal_label(task, at, (Fraction(1), Fraction(-1), Fraction(0)), c, "0")
    assert k_press in (1, 2, 3, 4)  # frictionless: pressing slides
    assert tool.nominal_label(task, (3, 2, 0), (0, -1, 0), c, "0") is None  # a gap


# ------------------------------------------------------------------ internal failures


def test_internal_error_is_not_bad_input():
    assert not issubclass(InternalError, InputError)
    assert not issubclass(InternalError, TaskError)
    assert issubclass(CertificationError, InternalError)
    assert issubclass(SingularEnclosureError, DegenerateError)
    assert classify_failure(TaskError("f", "x", "bad")) == 2
    assert classify_failure(SingularEnclosureError("0 in divisor")) == EXIT_INTERNAL
    assert classify_failure(CertificationError("inconsistent")) == EXIT_INTERNAL
    assert classify_failure(ZeroDivisionError()) == EXIT_INTERNAL


@pytest.mark.parametrize("debug", [False, True])
def test_internal_failure_exit_3_one_line(tmp_path, capsys, monkeypatch, debug):
    """A defect during the evaluation: exit 3 (not 2), one line naming the task and the
    configuration (located by the exact evaluation) and how to report it; the traceback
    only with --debug."""
    import pathval.evaluation.evaluate as ev

    f = tmp_path / "spike.toml"
    f.write_text(ISSUE_TASK)

    def boom(*a, **kw):  # every evaluation of a block of samples (floats or exact)
        raise SingularEnclosureError("simulated defect")

    monkeypatch.setattr(ev, "_evaluate_block", boom)
    argv = ["verify", f, "--format", "json"] + (["--debug"] if debug else [])
    code, out, err = run(capsys, *argv)
    assert code == EXIT_INTERNAL
    lines = err.strip().splitlines()
    first = lines[0]
    assert first.startswith("pathval: internal error (a defect of pathval, not of your input)")
    assert str(f) in first and "configuration" in first and "report" in first
    assert "simulated defect" in first
    if debug:
        assert "Traceback" in err
    else:
        assert len(lines) == 1 and "Traceback" not in err

    code, out, err = run(capsys, "explain", f, "--at=0,3,0", "--velocity=0,-1,0")
    assert code == EXIT_INTERNAL
    assert "configuration 0,3,0" in err and "velocity 0,-1,0" in err
    assert len(err.strip().splitlines()) == 1


# ------------------------------------------------------------------ the stick determinant


def test_stick_determinant_identity_and_enclosure():
    """|nu|^2 (|nu|^2 + (N3^2 + T3^2) b / b_theta) == a gamma - beta^2 exactly, and on
    intervals it encloses every point value and stays > 0 when nu cannot be 0."""
    rng = random.Random(5)
    for _ in range(200):
        d = (fmpq(rng.randint(-50, 50), 7), fmpq(rng.randint(-50, 50), 3))
        nu = (fmpq(rng.randint(-9, 9), 5), fmpq(rng.randint(1, 9), 2))
        v = (fmpq(1), fmpq(-1), fmpq(0))
        b, bt = fmpq(rng.randint(1, 9)), fmpq(rng.randint(1, 10**6), rng.randint(1, 99))
        f = contact_forms(d, nu, v, b, bt)
        assert stick_determinant(f, b, bt) == f.a * f.gamma - f.beta * f.beta
        box = lambda x: Interval(x - fmpq(1, 1000), x + fmpq(1, 1000))  # noqa: E731
        fi = contact_forms(tuple(map(box, d)), tuple(map(box, nu)), v, Interval(b),
                           Interval(bt))
        det = stick_determinant(fi, Interval(b), Interval(bt))
        assert det.contains(stick_determinant(f, b, bt)) and det.lo > 0


@pytest.mark.parametrize("arith", ["exact", "floats"])
def test_stick_divisor_containing_zero_is_unbounded_in_both_arithmetics(arith):
    """The batch margins divide by the stick determinant in interval arrays: an enclosure of
    it that contains 0 (nu may be 0) must give an unbounded quotient (every predicate
    undetermined), never an exception; one that excludes 0 gives a certain sign. Fails if
    either arithmetic raises or returns a certain sign across the singular point."""
    from exactgeo import CertifiedFloats, ExactIntervals

    cls = ExactIntervals if arith == "exact" else CertifiedFloats
    e = fmpq(1, 1000)

    def box(x):
        return cls.from_interval([Interval(x - e, x + e)])

    v = tuple(cls.from_fmpq([q]) for q in (fmpq(1), fmpq(-1), fmpq(0)))
    b, bt = cls.from_fmpq([fmpq(2)]), cls.from_fmpq([fmpq(7, 3)])
    d = (box(fmpq(3, 7)), box(fmpq(-5, 3)))
    f = contact_forms(d, (box(fmpq(2, 5)), box(fmpq(3, 2))), v, b, bt)
    assert stick_determinant(f, b, bt).sign()[0] == 1
    f0 = contact_forms(d, (box(fmpq(0)), box(fmpq(0))), v, b, bt)
    q = f0.P / stick_determinant(f0, b, bt)
    assert q.interval_at(0) is None and q.sign()[0] not in (-1, 0, 1)
