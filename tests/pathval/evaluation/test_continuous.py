"""The whole path is certified, not only its samples (issue 10).

Each test says what would make it fail. The independent oracle of the slice test is
``tools/check_continuous.py`` (float search, 50-digit mpmath verdicts, no pathval code).
"""

from __future__ import annotations

import contextlib
import io
import json
import sys
from pathlib import Path

import pytest
from flint import fmpq

from exactgeo import Truth
from pathval.cli import main
from pathval.motion.corrective import error_corrective
from pathval.evaluation.evaluate import discretize_path, motion_bound, object_reach, path_pieces
from pathval.report.path_report import evaluate_path
from pathval.task.loader import parse_task
from tests.shared_reports import params

ROOT = Path(__file__).resolve().parents[3]
sys.path.insert(0, str(ROOT / "tools"))
import check_continuous as oracle  # noqa: E402


def _task(obj, obstacles, path, step, b_theta="1", unc="0.01", th="0.0005"):
    return parse_task({
        "object": {"vertices": obj},
        "obstacle": obstacles,
        "uncertainty": {"gripper": {"x": unc, "y": unc, "theta": th}},
        "control": {"damping": {"b": "1", "b_theta": b_theta}, "friction": "0.3"},
        "path": {"configurations": path, "step": step}})


# the three cases of the issue: the samples are clear, the motion between them is not
THIN_WALL = dict(obj=[[-5, -5], [5, -5], [5, 5], [-5, 5]],
                 obstacles=[{"name": "wall", "vertices": [[-50, 0], [50, 0], [50, 1], [-50, 1]]}],
                 path=[[0, -20, 0], [0, 21, 0]], step="15")
# a 400 mm bar, 0.2 thick, rotated by 0.1 rad (b_θ/b = 400, L = 20, step 0.05: 40 samples,
# the bar's end moves 0.5 per sample) past a pin half-way between two samples
ROTATING_BAR = dict(obj=[[-200, "-0.1"], [200, "-0.1"], [200, "0.1"], [-200, "0.1"]],
                    obstacles=[{"name": "pin", "vertices": [["189.98", "0.2175"],
                                                            ["190.02", "0.2175"],
                                                            ["190.02", "0.2575"],
                                                            ["189.98", "0.2575"]]}],
                    path=[[0, 0, 0], [0, 0, "0.1"]], step="0.05", b_theta="400", unc="0.001",
                    th="0.00001")
# a straight move from the left of a block to above it cuts the block's corner
CORNER = dict(obj=[[-1, -1], [1, -1], [1, 1], [-1, 1]],
              obstacles=[{"name": "block", "vertices": [[0, -20], [20, -20], [20, 0], [0, 0]]}],
              path=[[-3, -10, 0], [3, 3, 0]], step="15")


@pytest.mark.parametrize("case", [THIN_WALL, ROTATING_BAR, CORNER],
                         ids=["thin-wall", "rotating-bar", "corner"])
def test_hidden_contacts_are_not_certified_free(case):
    """Fails if the sampled verdict stops being FREE (then the case tests nothing) or if
    the continuous verdict is FREE or feasible (the motion between samples collides)."""
    task = _task(**case)
    sampled = evaluate_path(task, continuous=False)
    assert sampled.path_class == "free" and sampled.feasible
    rep = evaluate_path(task)
    assert rep.path_class == "ambiguous"
    assert not rep.feasible
    assert any(p.cls in ("ambiguous", "colliding") for p in rep.segments)


def test_rotating_bar_pin_collides_half_way():
    """The pieces next to the pin are colliding (every realization overlaps): fails if the
    piece at the pin's angle is not colliding."""
    rep = evaluate_path(_task(**ROTATING_BAR))
    at_pin = [p for p in rep.segments if p.start[2] <= fmpq(125, 100000) <= p.end[2]]
    assert at_pin and all(p.cls in ("colliding", "ambiguous") for p in at_pin)
    assert any(p.cls == "colliding" for p in rep.segments)


def test_thin_wall_cli_exit_1(tmp_path):
    """Fails if `pathval verify` accepts the thin wall (exit 0) or its JSON lacks pieces."""
    d = THIN_WALL
    f = tmp_path / "wall.json"
    f.write_text(json.dumps({
        "object": {"vertices": d["obj"]}, "obstacle": d["obstacles"],
        "uncertainty": {"gripper": {"x": "0.01", "y": "0.01", "theta": "0.0005"}},
        "control": {"damping": {"b": "1", "b_theta": "1"}, "friction": "0.3"},
        "path": {"configurations": d["path"], "step": d["step"]}}))
    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        code = main(["verify", str(f), "--format", "json"])
    assert code == 1
    doc = json.loads(out.getvalue())
    assert doc["path_class"] in ("ambiguous", "colliding")
    assert doc["feasible"] is False
    assert doc["segments"] and {s["class"] for s in doc["segments"]} - {"free"}


#: Every example, by file name: each test reads the session's report of the example
#: (tests/shared_reports.py); the flush-wall slide of issue 12 is long and marked slow.
EXAMPLES = sorted(p.name for p in (ROOT / "examples").glob("*.toml"))


@pytest.mark.slow
@pytest.mark.parametrize("name", params(EXAMPLES))
def test_segments_cover_the_path_in_order(name, example_task, example_report):
    """JSON "segments": in path order, without gaps, from the first configuration to the
    last, with exact strings; fails on a gap, an overlap or a missing end."""
    task = example_task(name)
    doc = example_report(name).as_dict()
    segs = doc["segments"]
    cfg = [[str(x) for x in c] for c in task.path.configurations]
    assert segs[0]["start"] == cfg[0] and segs[-1]["end"] == cfg[-1]
    for a, b in zip(segs, segs[1:]):
        assert a["end"] == b["start"]
        if a["segment"] == b["segment"]:
            assert a["t"][1] == b["t"][0]
        else:
            assert b["segment"] == a["segment"] + 1 and a["t"][1] == "1" and b["t"][0] == "0"
    assert all(s["class"] in ("free", "compliant", "guarded", "ambiguous", "colliding")
               for s in segs)
    # "configurations" keeps the samples
    assert len(doc["configurations"]) == len(discretize_path(task))


def test_initial_pieces_respect_the_step_as_a_motion_bound():
    """Every initial piece moves no point of the object farther than the step (rotation
    included), and every sample is a piece end: fails if the (x, y, L·θ) metric drives
    the pieces (the bar then gets 40 pieces that move its end by 0.5 > 0.05)."""
    task = _task(**ROTATING_BAR)
    reach = object_reach(task)
    pieces = path_pieces(task)
    assert all(motion_bound(tuple(e - s for s, e in zip(p.start, p.end)), reach)
               <= float(task.path.step) * (1 + 1e-6) for p in pieces)
    ends = {p.start for p in pieces} | {pieces[-1].end}
    assert all(tuple(c) in ends for c, _ in discretize_path(task))
    # a point at distance 200 moves 200·|dθ|: the bound is at least that
    assert motion_bound((0, 0, fmpq(1, 1000)), 200.0) >= 0.2


def test_continuous_and_one_step_corrective_agree_at_piece_ends(example_task, example_report):
    """At every compliant example sample with a contact motion (region > 0): one-step TRUE
    implies continuous TRUE, continuous FALSE implies one-step FALSE (E₀ <= E); and a
    piece whose continuous answer is TRUE has it TRUE at both its ends (a piece's
    enclosure contains its ends'). Fails if the margin formula or the piece enclosures
    disagree with the point test."""
    task = example_task("peg_in_hole_compliant.toml")
    rep = example_report("peg_in_hole_compliant.toml")
    seen = 0
    for p in rep.segments:
        for cr in p.result.contacts:
            if cr.region.label <= 0 or cr.corrective is None:
                continue
            for c in (p.start, p.end):
                one = error_corrective(task, c, cr.contact, p.piece.velocity, T=1).value
                cont = error_corrective(task, c, cr.contact, p.piece.velocity, T=0).value
                if one is Truth.TRUE:
                    assert cont is Truth.TRUE
                if cont is Truth.FALSE:
                    assert one is Truth.FALSE
                if cr.corrective.value is Truth.TRUE:
                    assert cont is Truth.TRUE
                seen += 1
    assert seen >= 4


@pytest.mark.parametrize("name", params(EXAMPLES))
def test_free_piece_with_contacts_only_broken(name, example_report):
    """The paper's rule: a piece free with contacts has all of them broken by the command
    (region 0). Fails if a FREE piece carries a contact the command does not break."""
    rep = example_report(name)
    for p in rep.segments:
        if p.cls == "free":
            assert all(cr.region.label == 0 for cr in p.result.contacts)


@pytest.mark.slow
def test_independent_check_slice():
    """A deterministic slice of tools/check_continuous.py: no FREE piece of 16 generated
    tasks lets a realization touch an obstacle (mpmath verdicts), some pieces come near
    (the check looks where it matters) and some tasks hide contacts between samples.
    Fails on a violation, or when the generator stops producing near misses."""
    stats, _, violations = oracle.run(16, seed=7, dense=17, quiet=True)
    assert not violations, violations[:1]
    assert stats["near"] >= 5 and stats["hidden"] >= 1 and stats["tasks"] >= 14


@pytest.mark.slow
def test_independent_check_catches_a_broken_piece_evaluation(monkeypatch):
    """Break the code on purpose: evaluate every piece at its start only (what a sampling
    checker does). The same slice must then find violations; fails if the oracle cannot
    tell a broken evaluation from a correct one."""
    from pathval.contacts import scene

    orig = scene.Samples.__init__

    def at_start_only(self, cls, samples, start=0, ends=None):
        orig(self, cls, samples, start, None)

    monkeypatch.setattr(scene.Samples, "__init__", at_start_only)
    stats, _, violations = oracle.run(16, seed=7, dense=17, quiet=True)
    assert violations
