"""``pathval plan`` with the real planner (OMPL): a certified path is found, written and
accepted by ``pathval verify``; a scene whose opening is narrower than the uncertainty
gives an honest "no certified path" (exit 1) with the blocking pieces; bad input exits 2.

What would make these fail: a motion validator that accepts an uncertified motion (the
written path would not verify free or compliant), a written file that is not a task
``verify`` reads, a planner that reports success without a certified path, a path that
does not start at the start or end at the goal, a traceback on bad input, a task file
written over.
"""

from __future__ import annotations

import hashlib
import json
from pathlib import Path

import pytest

from exactgeo import Q
from pathval.cli import main
from pathval.errors import InputError
from pathval.interface.failures import classify_failure
from pathval.planning import plan
from pathval.planning.output import write_planned_task
from pathval.report.path_report import evaluate_path
from pathval.task.loader import load_task

EXAMPLES = Path(__file__).resolve().parents[3] / "examples"
COMPLIANT = EXAMPLES / "peg_in_hole_compliant.toml"
TIGHT = EXAMPLES / "peg_in_hole_ambiguous.toml"  # uncertainty 0.55 > clearance 0.5


def run(capsys, *argv):
    code = main(list(map(str, argv)))
    out, err = capsys.readouterr()
    return code, out, err


@pytest.mark.slow
def test_plan_finds_a_path_that_verify_accepts(capsys, tmp_path):
    out_file = tmp_path / "planned.toml"
    png = tmp_path / "tree.png"
    before = hashlib.sha256(COMPLIANT.read_bytes()).hexdigest()
    code, out, err = run(capsys, "plan", COMPLIANT, "--start=0,5,0", "--goal=0,-3.25,0",
                         "--time", 60, "--seed", 1, "-o", out_file, "--plot", png,
                         "--format", "json")
    d = json.loads(out)
    assert code == 0 == d["exit_code"] and d["certified"] is True
    assert d["path_class"] in ("free", "compliant")
    planned = load_task(out_file)
    cs = [tuple(c) for c in planned.path.configurations]
    assert cs[0] == (Q(0), Q(5), Q(0)) and cs[-1] == (Q(0), Q("-3.25"), Q(0))
    assert planned.obstacles == load_task(COMPLIANT).obstacles
    # verify, as a user would run it, accepts the new file
    code, out, err = run(capsys, "verify", out_file, "--format", "json")
    v = json.loads(out)
    assert code == 0 and v["path_class"] in ("free", "compliant")
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert hashlib.sha256(COMPLIANT.read_bytes()).hexdigest() == before


@pytest.mark.slow
def test_library_plan_every_motion_certified():
    task = load_task(COMPLIANT)
    r = plan(task, (-1, "-1.5", 0), start=(-10, 6, 0), time_limit=60, seed=2)
    assert r.certified and r.motions_valid >= len(r.task.path.configurations) - 1
    # independently re-verify each segment of the written path on its own
    cs = r.task.path.configurations
    for a, b in zip(cs, cs[1:]):
        seg = task.replace(path=type(task.path)((a, b), task.path.step))
        assert evaluate_path(seg).path_class in ("free", "compliant")


@pytest.mark.slow
def test_an_opening_narrower_than_the_uncertainty_has_no_certified_path(capsys, tmp_path):
    code, out, err = run(capsys, "plan", TIGHT, "--start=0,5,0", "--goal=0,-3.25,0",
                         "--time", 2, "--format", "json")
    d = json.loads(out)
    assert code == 1 == d["exit_code"] and d["certified"] is False
    assert d["blocking"] and all(b["class"] not in ("free", "compliant") for b in d["blocking"])
    assert "no certified path" in d["message"]
    assert d["path_class"] not in ("free", "compliant")


@pytest.mark.parametrize("argv, needle", [
    (["--goal=1,2"], "--goal"),
    (["--goal=a,b,c"], "--goal"),
    (["--goal=0,0,0", "--time", "0"], "--time"),
    (["--goal=0,0,0", "--planner", "Nope"], "--planner"),
    (["--goal=0,0,0", "--bounds=1,0,0,1"], "--bounds"),
    (["--goal=0,0,0", "-o", "out.txt"], "-o"),
])
def test_bad_input_is_one_line_and_exit_2(capsys, argv, needle):
    code, out, err = run(capsys, "plan", COMPLIANT, *argv)
    assert code == 2 and out == ""
    lines = [ln for ln in err.splitlines() if ln.strip()]
    assert len(lines) == 1 and lines[0].startswith("pathval: error: ") and needle in lines[0]


def test_plan_refuses_to_write_over_the_task_file(capsys, tmp_path):
    f = tmp_path / "task.toml"
    f.write_bytes(COMPLIANT.read_bytes())
    code, out, err = run(capsys, "plan", f, "--goal=0,-3.25,0", "-o", f)
    assert code == 2 and "refusing to overwrite" in err
    assert f.read_bytes() == COMPLIANT.read_bytes()


@pytest.mark.slow
def test_a_goal_inside_an_obstacle_is_refused_honestly(capsys):
    code, out, err = run(capsys, "plan", COMPLIANT, "--goal=-20,-10,0", "--format", "json")
    d = json.loads(out)
    assert code == 1 and not d["certified"] and "goal is certainly colliding" in d["message"]


def test_a_planned_task_that_cannot_be_written_is_bad_input(tmp_path):
    """-o to a file the system refuses (a name too long): one InputError line naming -o,
    exit code 2 (pathval.interface.files.write_task_file), not an internal failure."""
    with pytest.raises(InputError) as e:
        write_planned_task(load_task(COMPLIANT), tmp_path / ("x" * 300 + ".toml"))
    assert str(e.value).startswith("-o: cannot write ") and classify_failure(e.value) == 2
