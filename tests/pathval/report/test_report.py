"""Tests of pathval.report.path_report and pathval.evaluation.run: the path class table of §3.1, PathReport's bookkeeping, JSON.

The table is checked against an oracle written here row by row from the paper (not from
``path_class_of``'s code); PathReport's counts and indices against plain Python counting
of the scripted classes.
"""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from hypothesis import given
from hypothesis import strategies as st

from exactgeo import Q
from pathval import load_task
from pathval.evaluation import run as run_mod
from pathval.evaluation.evaluate import ConfigurationResult, path_class_of
from pathval.report.path_report import configuration_as_dict, evaluate_path

EXAMPLES = Path(__file__).resolve().parents[3] / "examples"
CLASSES = ("free", "compliant", "guarded", "ambiguous", "colliding")


def table_oracle(classes) -> str:
    """The PATH CLASS table of §3.1, row by row ('-' = don't care). A colliding
    configuration is not feasible and cannot be certified: it counts as ambiguous."""
    has = {k: (k in classes) for k in CLASSES}
    amb = has["ambiguous"] or has["colliding"]
    rows = [
        ("free", has["free"] or not classes, not has["compliant"], not has["guarded"], not amb),
        ("compliant", has["compliant"], True, not has["guarded"], not amb),
        ("guarded", has["guarded"], True, True, not amb),
        ("ambiguous", amb, True, True, True),
    ]
    matches = [name for name, *conds in rows if all(conds)]
    # exactly one row of the table applies to any list (the table is a partition)
    assert len(matches) == 1, (classes, matches)
    return matches[0]


TABLE_CASES = [
    ([], "free"),
    (["free"], "free"),
    (["free", "free", "free"], "free"),
    (["compliant"], "compliant"),
    (["free", "compliant", "free"], "compliant"),
    (["guarded"], "guarded"),
    (["free", "guarded"], "guarded"),
    (["compliant", "guarded", "free"], "guarded"),
    (["ambiguous"], "ambiguous"),
    (["free", "compliant", "guarded", "ambiguous"], "ambiguous"),
    (["ambiguous", "free"], "ambiguous"),
    (["guarded", "ambiguous", "guarded"], "ambiguous"),
    (["colliding"], "ambiguous"),
    (["free", "colliding", "compliant"], "ambiguous"),
]


@pytest.mark.parametrize("classes,expected", TABLE_CASES)
def test_path_class_table(classes, expected):
    """Fails if path_class_of or the oracle disagrees with the §3.1 table."""
    assert table_oracle(classes) == expected
    assert path_class_of(classes) == expected


# ------------------------------------------------------------------ scripted evaluation


def _fake_result(c, v, cls, index):
    return ConfigurationResult(
        configuration=tuple(c), velocity=tuple(v), cls=cls, distinguishable=cls != "ambiguous",
        collision="colliding" if cls == "colliding" else "free", contacts=(),
        reasons=(f"scripted {cls}",) if cls not in ("free", "compliant") else (), index=index)


@pytest.fixture
def scripted(monkeypatch):
    """Replace sampling and configuration evaluation by a script of classes; returns a
    function that runs evaluate_path on the script and records the calls."""
    task = load_task(EXAMPLES / "guarded_wedge_on_floor.toml")

    def run(classes, **kw):
        calls = []
        samples = [((Q(i), Q(0), Q(0)), (Q(1), Q(0), Q(0))) for i in range(len(classes))]
        monkeypatch.setattr(run_mod, "discretize_path", lambda t, **kw: samples)

        def fake_eval(t, c, v, *, index=None):
            calls.append(index)
            return _fake_result(c, v, classes[index], index)

        monkeypatch.setattr(run_mod, "evaluate_configuration", fake_eval)
        return evaluate_path(task, mode="exact", continuous=False, **kw), calls

    return run


@given(st.lists(st.sampled_from(CLASSES), min_size=1, max_size=30))
def test_report_counts_and_class(classes):
    """PathReport's class, feasibility, counts and index lists follow the scripted
    classes (fails on any bookkeeping slip, e.g. stopping early by default)."""
    mp = pytest.MonkeyPatch()
    try:
        task = load_task(EXAMPLES / "guarded_wedge_on_floor.toml")
        samples = [((Q(i), Q(0), Q(0)), (Q(1), Q(0), Q(0))) for i in range(len(classes))]
        mp.setattr(run_mod, "discretize_path", lambda t, **kw: samples)
        mp.setattr(run_mod, "evaluate_configuration",
                   lambda t, c, v, *, index=None: _fake_result(c, v, classes[index], index))
        rep = evaluate_path(task, mode="exact", continuous=False)
    finally:
        mp.undo()
    expected = table_oracle(classes)
    assert rep.path_class == expected
    assert rep.feasible == (expected in ("free", "compliant", "guarded")
                            and "colliding" not in classes)
    assert len(rep.configurations) == len(classes) == rep.total_samples
    assert rep.counts == {k: classes.count(k) for k in CLASSES}
    assert list(rep.guarded) == [i for i, k in enumerate(classes) if k == "guarded"]
    assert list(rep.ambiguous) == [i for i, k in enumerate(classes) if k == "ambiguous"]
    assert list(rep.colliding) == [i for i, k in enumerate(classes) if k == "colliding"]
    if expected == "ambiguous":
        want = [i for i, k in enumerate(classes) if k in ("ambiguous", "colliding")]
    elif expected == "guarded":
        want = [i for i, k in enumerate(classes) if k == "guarded"]
    else:
        want = []
    assert [r.index for r in rep.blocking] == want
    assert not rep.stopped_early


def test_does_not_stop_at_first_ambiguous_by_default(scripted):
    """Every configuration is evaluated although #1 is ambiguous (fails if the paper's
    early return were kept as the default)."""
    rep, calls = scripted(["free", "ambiguous", "guarded", "ambiguous", "free"])
    assert calls == [0, 1, 2, 3, 4]
    assert rep.path_class == "ambiguous"
    assert rep.ambiguous == (1, 3) and rep.guarded == (2,)


def test_stop_at_first_ambiguous_option(scripted):
    """With the option the evaluation stops at the first ambiguous (or colliding)
    configuration and the class is the same."""
    rep, calls = scripted(["free", "compliant", "ambiguous", "guarded", "free"],
                          stop_at_first_ambiguous=True)
    assert calls == [0, 1, 2]
    assert rep.stopped_early and rep.path_class == "ambiguous"
    assert len(rep.configurations) == 3 and rep.total_samples == 5
    rep, calls = scripted(["free", "colliding", "free"], stop_at_first_ambiguous=True)
    assert calls == [0, 1] and rep.path_class == "ambiguous" and not rep.feasible
    # nothing to stop at: every sample runs and stopped_early stays False
    rep, calls = scripted(["free", "guarded"], stop_at_first_ambiguous=True)
    assert calls == [0, 1] and not rep.stopped_early


def test_progress_callback(scripted):
    """progress(done, total) is called once per configuration, in order."""
    seen = []
    scripted(["free", "compliant", "free"], progress=lambda d, t: seen.append((d, t)))
    assert seen == [(1, 3), (2, 3), (3, 3)]


def test_summary_text(scripted):
    """The summary names the path class, the counts, the blocking configurations with
    their reasons and the timing."""
    rep, _ = scripted(["free", "guarded", "free", "guarded"])
    text = rep.summary()
    assert "path class: GUARDED" in text
    assert "free 2" in text and "guarded 2" in text and "ambiguous 0" in text
    assert "recovery motion needed at 2 configurations" in text
    assert "#1" in text and "#3" in text and "scripted guarded" in text
    assert "configurations/s" in text
    rep, _ = scripted(["free"] * 3)
    text = rep.summary()
    assert "path class: FREE" in text and "blocked" not in text


# ------------------------------------------------------------------ real evaluation + JSON


@pytest.fixture(scope="module")
def guarded_report(example_task, example_report):
    """The wedge's task and its report, shared with every test of the session."""
    return example_task("guarded_wedge_on_floor"), example_report("guarded_wedge_on_floor")


def test_json_round_trip(guarded_report):
    """as_dict() survives json.dumps/json.loads unchanged and has the documented keys and
    types (fails on a non-JSON value such as an fmpq or a Truth slipping through)."""
    task, rep = guarded_report
    d = rep.as_dict()
    text = json.dumps(d)
    back = json.loads(text)
    assert back == d
    assert back["path_class"] == rep.path_class == "guarded"
    assert back["feasible"] is True
    assert back["counts"] == rep.counts
    assert isinstance(back["timing"]["seconds"], float)
    assert len(back["configurations"]) == len(rep.configurations)
    for item, r in zip(back["configurations"], rep.configurations):
        assert item["index"] == r.index
        assert item["class"] == r.cls
        assert isinstance(item["configuration"], list) and len(item["configuration"]) == 3
        # the exact strings parse back to the exact configuration; floats are its rounding
        assert tuple(Q(s) for s in item["configuration_exact"]) == tuple(r.configuration)
        assert item["configuration"] == [float(x) for x in r.configuration]
        assert tuple(Q(s) for s in item["velocity_exact"]) == tuple(r.velocity)
        assert isinstance(item["contacts"], list)
        for cd in item["contacts"]:
            assert cd["kind"] in ("vertex-edge", "edge-vertex")
            assert isinstance(cd["region"], int) and -1 <= cd["region"] <= 6
            assert cd["error_corrective"] in (True, False, None)
    # the guarded samples are the blocking ones and carry a reason
    assert back["blocking"] == list(rep.guarded) and rep.guarded
    for i in rep.guarded:
        assert back["configurations"][i]["reasons"]


def test_configuration_as_dict_exact_strings():
    """configuration_as_dict keeps exact strings next to the floats (1/3 is not 0.333...)."""
    r = ConfigurationResult((Q("1/3"), Q(0), Q("-0.1")), (Q(0), Q(0), Q(0)), "free", True,
                            "free", (), (), 7)
    d = configuration_as_dict(r)
    assert d["configuration_exact"] == ["1/3", "0", "-1/10"]
    assert d["configuration"] == [1 / 3, 0.0, -0.1]
    assert d["index"] == 7 and d["contacts"] == [] and d["class"] == "free"


@pytest.mark.slow  # 2-5 s in the quick selection
def test_stop_at_first_ambiguous_skips_the_rest_on_the_fast_path(monkeypatch):
    """Certified fast path with the option: the report ends at the same first ambiguous
    sample as the full evaluation, with the same classes up to it, and the samples after
    the 64-sample block that holds it are never evaluated (fails if the option only
    truncated a full evaluation)."""
    from pathval.evaluation import evaluate as evaluation

    task = load_task(EXAMPLES / "peg_in_hole_ambiguous.toml")
    full = evaluate_path(task)
    first = next(r.index for r in full.configurations if r.cls in ("ambiguous", "colliding"))
    seen = []
    real = evaluation._evaluate_block

    def counting(td, ch, *a, **k):
        seen.append(len(ch.c_exact))
        return real(td, ch, *a, **k)

    monkeypatch.setattr(evaluation, "_evaluate_block", counting)
    rep = evaluate_path(task, stop_at_first_ambiguous=True)
    assert rep.stopped_early and rep.path_class == full.path_class == "ambiguous"
    assert [r.cls for r in rep.configurations] == [r.cls for r in full.configurations[:first + 1]]
    assert sum(seen) == min(full.total_samples, (first // 64 + 1) * 64) < full.total_samples


@pytest.mark.slow  # 6-8 s in the quick selection
def test_json_witness_proofs_only_at_the_first_blocking_configurations(example_task, example_report):
    """The report's JSON attempts witness proofs at the first prove_witnesses blocking
    configurations and marks the rest as not attempted (null), so a long path with many
    witnesses stays fast; with the default every blocking witness of the ambiguous peg
    is attempted (and, docs/model.md, not proven)."""
    task, rep = example_task("peg_in_hole_ambiguous"), example_report("peg_in_hole_ambiguous")

    def proven(d):
        return [c["witness_proven"] for r in d["configurations"] for c in r["contacts"]
                if "witness" in c]

    full = proven(rep.as_dict())
    assert full and all(x is False for x in full)
    assert all(x is None for x in proven(rep.as_dict(prove_witnesses=0)))
    first = rep.blocking[0].index
    one = rep.as_dict(prove_witnesses=1)
    for r in one["configurations"]:
        for c in r["contacts"]:
            if "witness" in c:
                assert (c["witness_proven"] is None) == (r["index"] != first)
