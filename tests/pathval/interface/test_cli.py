"""Tests of the pathval command line: exit codes, JSON shape, one-line errors, plots, and
that task files are never modified.

Most tests call ``main(argv)`` in-process (fast); a few run a real subprocess to check
that no traceback reaches the user and that the exit code is what the shell sees.
"""

from __future__ import annotations

import hashlib
import json
import subprocess
import sys
from pathlib import Path

import pytest

from pathval.cli import main

EXAMPLES = Path(__file__).resolve().parents[3] / "examples"
GUARDED = EXAMPLES / "guarded_wedge_on_floor.toml"
FREE = EXAMPLES / "free_cluttered.toml"
PNG_MAGIC = b"\x89PNG\r\n\x1a\n"

# a tiny task whose path goes straight through an obstacle: colliding -> ambiguous
COLLIDING_TASK = """
name = "through-the-wall"
[object]
vertices = [[-1, -1], [1, -1], [1, 1], [-1, 1]]
[[obstacle]]
name = "wall"
vertices = [[-2, 10], [2, 10], [2, 20], [-2, 20]]
[control]
damping = { b = 1, b_theta = 1 }
friction = "0.3"
[path]
configurations = [[0, 0, 0], [0, 15, 0]]
step = 5
"""


def _digest(path: Path) -> tuple[str, int]:
    st = path.stat()
    return hashlib.sha256(path.read_bytes()).hexdigest(), st.st_mtime_ns


def run(capsys, *argv):
    code = main(list(map(str, argv)))
    out, err = capsys.readouterr()
    return code, out, err


def _one_error_line(err: str) -> str:
    lines = [ln for ln in err.splitlines() if ln.strip()]
    assert "Traceback" not in err
    assert lines and lines[-1].startswith("pathval: error: ")
    return lines[-1]


# ------------------------------------------------------------------ verify


def test_verify_guarded_text_exit_0(capsys):
    """A guarded path is feasible: exit 0; the summary names the class and the blocking
    configurations."""
    before = _digest(GUARDED)
    code, out, err = run(capsys, "verify", GUARDED)
    assert code == 0
    assert "path class: GUARDED" in out and "recovery motion needed" in out
    assert "pathval explain" in out  # points to the details
    assert _digest(GUARDED) == before


def test_verify_free_quiet(capsys):
    code, out, err = run(capsys, "verify", FREE, "--quiet")
    assert code == 0 and out == "free\n"


def test_verify_not_feasible_exit_1(tmp_path, capsys):
    """A colliding path is not feasible: exit 1 (text and JSON)."""
    f = tmp_path / "wall.toml"
    f.write_text(COLLIDING_TASK)
    code, out, err = run(capsys, "verify", f)
    assert code == 1 and "path class: AMBIGUOUS" in out and "penetrates" in out
    code, out, err = run(capsys, "verify", f, "--format", "json")
    assert code == 1
    d = json.loads(out)
    assert d["path_class"] == "ambiguous" and d["feasible"] is False and d["colliding"]


def test_verify_json_shape(capsys):
    """--format json prints one JSON object with the required keys and types, and nothing
    else on stdout (fails if a progress line or text leaks into it)."""
    code, out, err = run(capsys, "verify", GUARDED, "--format", "json", "--progress")
    assert code == 0
    d = json.loads(out)  # the whole stdout is one JSON document
    assert d["path_class"] == "guarded" and d["feasible"] is True
    assert isinstance(d["configurations"], list) and d["configurations"]
    for item in d["configurations"]:
        assert isinstance(item["index"], int)
        assert isinstance(item["configuration"], list) and len(item["configuration"]) == 3
        assert all(isinstance(x, float) for x in item["configuration"])
        assert item["class"] in ("free", "compliant", "guarded", "ambiguous", "colliding")
        assert isinstance(item["contacts"], list)
    assert set(d["counts"]) >= {"free", "compliant", "guarded", "ambiguous"}
    # --progress writes its updating line to stderr, never to stdout
    assert "[pathval]" in err and "[pathval]" not in out


def test_verify_bundled_example(capsys):
    """Without TASK the bundled example runs and the output says so."""
    code, out, err = run(capsys, "verify")
    assert code == 0
    assert "bundled example peg_in_hole.toml" in out
    assert "path class: COMPLIANT" in out
    code, out, err = run(capsys, "verify", "--format", "json")
    d = json.loads(out)
    assert d["example"] == "peg_in_hole.toml" and d["path_class"] == "compliant"


def test_verify_plot_png(tmp_path, capsys):
    """--plot writes a PNG file and leaves the task file unchanged."""
    before = _digest(GUARDED)
    png = tmp_path / "out.png"
    code, out, err = run(capsys, "verify", GUARDED, "--plot", png)
    assert code == 0
    assert png.read_bytes()[:8] == PNG_MAGIC
    assert f"plot written to {png}" in out
    assert _digest(GUARDED) == before


def test_plot_refuses_the_task_file(tmp_path, capsys):
    """The plot path may not be the task file (even with a .png name): exit 2 and the
    file is unchanged."""
    f = tmp_path / "task.png"  # a task file with a plot-like name (TOML content)
    f.write_text(COLLIDING_TASK)
    before = _digest(f)
    code, out, err = run(capsys, "verify", f, "--plot", f)
    assert code == 2 and "refusing to overwrite the task file" in _one_error_line(err)
    code, out, err = run(capsys, "explain", f, "--at", "0,0,0", "--velocity", "0,1,0",
                         "--plot", f)
    assert code == 2
    assert _digest(f) == before
    # and a non-image suffix is refused before any work
    code, out, err = run(capsys, "verify", GUARDED, "--plot", tmp_path / "x.toml")
    assert code == 2 and "--plot" in _one_error_line(err)
    assert not (tmp_path / "x.toml").exists()


def test_plot_without_matplotlib(monkeypatch, capsys, tmp_path):
    """Without matplotlib --plot fails with the one-line install hint and exit 2."""
    monkeypatch.setitem(sys.modules, "matplotlib", None)
    monkeypatch.setitem(sys.modules, "matplotlib.pyplot", None)
    code, out, err = run(capsys, "verify", GUARDED, "--plot", tmp_path / "p.png")
    assert code == 2
    assert _one_error_line(err) == ("pathval: error: plotting needs matplotlib, which is "
                                    "not installed: pip install matplotlib (or pip install "
                                    "'pathval[plot]')")


# ------------------------------------------------------------------ bad input


def test_bad_task_file_one_line(tmp_path, capsys):
    """A malformed task file gives one error line, exit 2, no traceback."""
    f = tmp_path / "bad.toml"
    f.write_text("[object\nvertices = 3\n")
    code, out, err = run(capsys, "verify", f)
    assert code == 2 and out == ""
    line = _one_error_line(err)
    assert "bad.toml" in line and "malformed TOML" in line
    assert len(err.strip().splitlines()) == 1


def test_invalid_task_content(tmp_path, capsys):
    """A task that parses but is invalid (clockwise polygon) also gives one line, exit 2."""
    f = tmp_path / "cw.toml"
    f.write_text(COLLIDING_TASK.replace("[[-1, -1], [1, -1], [1, 1], [-1, 1]]",
                                        "[[-1, -1], [-1, 1], [1, 1], [1, -1]]"))
    code, out, err = run(capsys, "verify", f)
    assert code == 2 and "object.vertices" in _one_error_line(err)


def test_missing_file(tmp_path, capsys):
    code, out, err = run(capsys, "verify", tmp_path / "nope.toml")
    assert code == 2 and "no such file" in _one_error_line(err)
    code, out, err = run(capsys, "explain", tmp_path / "nope.toml", "--at", "0,0,0",
                         "--velocity", "0,0,0")
    assert code == 2 and "no such file" in _one_error_line(err)


@pytest.mark.parametrize("at", ["1,2", "1,2,3,4", "a,0,0", "1/0,0,0", "nan,0,0", ",,"])
def test_bad_at(capsys, at):
    """Malformed --at values: exit 2 with a line naming --at."""
    code, out, err = run(capsys, "explain", GUARDED, "--at", at, "--velocity", "0,-1,0")
    assert code == 2 and "--at" in _one_error_line(err)


def test_bad_velocity(capsys):
    code, out, err = run(capsys, "explain", GUARDED, "--at", "0,5,0", "--velocity", "0,x,0")
    assert code == 2 and "--velocity" in _one_error_line(err)


@pytest.mark.parametrize("argv", [
    [],
    ["frobnicate"],
    ["verify", "--format", "yaml"],
    ["verify", "--no-such-option"],
    ["explain", str(GUARDED)],                       # --at/--velocity missing
    ["explain", str(GUARDED), "--at", "0,0,0", "--velocity", "0,0,0", "--contact", "x"],
])
def test_usage_errors_exit_2(capsys, argv):
    """argparse errors and a missing command give exit code 2."""
    code = main(argv)
    out, err = capsys.readouterr()
    assert code == 2 and "Traceback" not in err and "error" in err


def test_version(capsys):
    code = main(["--version"])
    out, err = capsys.readouterr()
    assert code == 0 and out.startswith("pathval ") and out.strip().split()[-1][0].isdigit()


# ------------------------------------------------------------------ explain


def test_explain_json(capsys):
    """explain --format json: configuration, velocity, distinguishable and the contacts
    with kind, features, obstacle, region (int) and error_corrective (true/false/null);
    numbers parsed exactly ("51/10")."""
    code, out, err = run(capsys, "explain", GUARDED, "--at", "0,51/10,0", "--velocity",
                         "0,-0.1,0", "--format", "json")
    assert code == 0
    d = json.loads(out)
    assert d["configuration"] == [0.0, 5.1, 0.0]
    assert d["configuration_exact"] == ["0", "51/10", "0"]
    assert d["velocity_exact"] == ["0", "-1/10", "0"]
    assert d["distinguishable"] is True
    assert len(d["contacts"]) == 1
    c = d["contacts"][0]
    assert c["kind"] == "vertex-edge" and c["object_feature"] == 0
    assert c["obstacle"] == "floor" and c["obstacle_feature"] == 2
    assert isinstance(c["region"], int) and c["region"] in (5, 6)
    assert c["error_corrective"] in (True, False, None)


def test_explain_json_joint_motion(capsys):
    """explain --format json gains "joint_motion": null with fewer than two contacts
    acting together; for the two-point peg, the contacts (entries as in "contacts"), the
    modes, the exact twist and jammed: the jamming peg sticks at both contacts with
    v = 0, the sliding one slides at both with an undetermined exact twist (it varies
    over the realizations) and jammed false. Text output shows it too."""
    code, out, err = run(capsys, "explain", GUARDED, "--at", "0,51/10,0", "--velocity",
                         "0,-0.1,0", "--format", "json")
    assert json.loads(out)["joint_motion"] is None
    at = ["--at", "0.1,-19.9,0.0094", "--velocity", "0,-0.05,0.0004"]
    code, out, err = run(capsys, "explain", EXAMPLES / "peg_in_hole_jam.toml", *at,
                         "--format", "json")
    d = json.loads(out)
    jm = d["joint_motion"]
    assert code == 0 and d["class"] == "guarded"  # the sensed force identifies the jam
    assert d["distinguishable"] is False and d["state_identified"] is True
    assert jm["contacts"] == d["contacts"]
    assert jm["modes"] == ["stick", "stick"] and jm["jammed"] is True
    assert jm["velocity"] == ["0", "0", "0"]
    code, out, err = run(capsys, "explain", EXAMPLES / "peg_in_hole_slide.toml", *at,
                         "--format", "json")
    d = json.loads(out)
    jm = d["joint_motion"]
    assert code == 0 and d["class"] == "compliant"
    assert jm["modes"] == ["slide", "slide"] and jm["jammed"] is False
    assert jm["velocity"] is None and len(jm["velocity_bounds"]) == 3
    code, out, err = run(capsys, "explain", EXAMPLES / "peg_in_hole_jam.toml", *at)
    assert "joint motion of the contacts acting together [0], [1]:" in out
    assert "modes: stick, stick" in out and "jammed: yes" in out
    assert "contact state identified by the sensed force: yes" in out


@pytest.mark.slow  # 2-5 s in the quick selection
def test_explain_plot_with_the_joint_panel(tmp_path, capsys):
    """With two contacts acting together, --plot adds the dual-plane panel of both
    friction cones (plot_joint_dual) and writes a PNG."""
    png = tmp_path / "jam.png"
    code, out, err = run(capsys, "explain", EXAMPLES / "peg_in_hole_jam.toml", "--at",
                         "0.1,-19.9,0.0094", "--velocity", "0,-0.05,0.0004", "--plot", png)
    assert code == 0 and png.read_bytes()[:8] == PNG_MAGIC and "Traceback" not in err


def test_explain_text_negative_numbers(capsys):
    """Values starting with '-' work after --at (with a space or '=')."""
    for argv in (["--at", "0,4.9,0", "--velocity", "0,-1/10,0"],
                 ["--at=0,4.9,0", "--velocity=0,-1/10,0"]):
        code, out, err = run(capsys, "explain", GUARDED, *argv, "--corrective", "paper")
        assert code == 0, err
        assert "compatible basic contacts: 1" in out
        assert "motion region: 5" in out or "motion region: 6" in out
        assert "error-corrective: no" in out and "why:" in out
        # the constrained test (the default): the wedge presses into the floor, the
        # deviation from the constrained reference is 0 at c_A = c_P and not provably
        # signed elsewhere (a rotation error), so it is undetermined, never FALSE
        code, out, err = run(capsys, "explain", GUARDED, *argv)
        assert code == 0, err
        assert "error-corrective: undetermined" in out and "why:" in out


def test_explain_free_configuration(capsys):
    code, out, err = run(capsys, "explain", FREE, "--at", "-20,4,0", "--velocity", "1,0,0")
    assert code == 0 and "compatible basic contacts: none" in out and "class: free" in out


def test_explain_plot(tmp_path, capsys):
    """explain --plot writes a PNG (world view + dual plane or placeholder); --contact out
    of range is exit 2; the task file is unchanged."""
    before = _digest(GUARDED)
    png = tmp_path / "contact.png"
    code, out, err = run(capsys, "explain", GUARDED, "--at", "0,5,0", "--velocity", "0,-0.1,0",
                         "--plot", png)
    assert code == 0 and png.read_bytes()[:8] == PNG_MAGIC
    code, out, err = run(capsys, "explain", GUARDED, "--at", "0,5,0", "--velocity",
                         "0,-0.1,0", "--plot", tmp_path / "c2.png", "--contact", "3")
    assert code == 2 and "--contact" in _one_error_line(err)
    # no contact at all: the plot still works (world view only)
    png3 = tmp_path / "free.png"
    code, out, err = run(capsys, "explain", FREE, "--at", "-20,4,0", "--velocity", "1,0,0",
                         "--plot", png3)
    assert code == 0 and png3.read_bytes()[:8] == PNG_MAGIC
    assert _digest(GUARDED) == before


def test_explain_plot_without_dualplane(tmp_path, capsys, monkeypatch):
    """When pathval.report.dualplane_plot cannot be imported the second panel is a placeholder and the
    plot is still written (fails if the import is not lazy or not guarded)."""
    monkeypatch.setitem(sys.modules, "pathval.report.dualplane_plot", None)
    png = tmp_path / "p.png"
    code, out, err = run(capsys, "explain", GUARDED, "--at", "0,5,0", "--velocity", "0,-0.1,0",
                         "--plot", png)
    assert code == 0 and png.read_bytes()[:8] == PNG_MAGIC
    from pathval.report.contact_plot import dual_panel
    from pathval.report.plot import require_matplotlib
    from pathval.contacts.enclosures import BasicContact

    plt = require_matplotlib()
    fig, ax = plt.subplots()
    try:
        from exactgeo import Q
        from pathval import load_task

        note = dual_panel(ax, load_task(GUARDED), (Q(0), Q(5), Q(0)),
                           BasicContact("vertex-edge", 0, "floor", 2), (Q(0), Q(-1), Q(0)))
    finally:
        plt.close(fig)
    assert note == "placeholder"


# ------------------------------------------------------------------ real processes


def _cli(*argv):
    return subprocess.run([sys.executable, "-m", "pathval.cli", *map(str, argv)],
                          capture_output=True, text=True, timeout=120)


@pytest.mark.slow
def test_subprocess_exit_codes_and_no_traceback(tmp_path):
    """As the shell sees it: 0 for a feasible path, 1 for a colliding one, 2 for a bad
    file, with exactly one error line and no traceback."""
    p = _cli("verify", GUARDED, "--quiet")
    assert p.returncode == 0 and p.stdout == "guarded\n"
    f = tmp_path / "wall.toml"
    f.write_text(COLLIDING_TASK)
    p = _cli("verify", f, "--format", "json")
    assert p.returncode == 1 and json.loads(p.stdout)["path_class"] == "ambiguous"
    bad = tmp_path / "bad.json"
    bad.write_text('{"object": {"vertices": [[0, 0], [1, 0], [0, 1]]}, "object": 1}')
    p = _cli("verify", bad)
    assert p.returncode == 2 and "Traceback" not in p.stderr
    assert p.stderr.count("\n") == 1 and p.stderr.startswith("pathval: error: ")
    assert "duplicate key" in p.stderr
    p = _cli("verify", "--format")
    assert p.returncode == 2 and "Traceback" not in p.stderr


WITNESS = Path(__file__).resolve().parents[1] / "data" / "witness_friction.toml"


def test_explain_proven_witness(capsys):
    """A −1 whose two witness boxes (low and high friction) are proven to contain a real
    contact: the text says so and the JSON carries the realizations. (Whether the proof
    is right is tested against an independent mpmath oracle in test_motion_oracle.)"""
    args = ("explain", WITNESS, "--at", "3/4,13/8,0", "--velocity=-2.152,-0.788,0.039")
    code, out, err = run(capsys, *args)
    assert code == 0, err
    assert "witness proven: the contact occurs in both parts" in out
    assert out.count("the contact occurs between") == 2
    code, out, err = run(capsys, *args, "--format", "json")
    c = json.loads(out)["contacts"][0]
    assert c["region"] == -1 and c["witness_proven"] is True
    assert sorted(w["region"] for w in c["witness"]) == [2, 6]
    for w in c["witness"]:
        seg = w["contact_occurs"]["segment"]
        assert len(seg) == 2 and set(seg[0]) >= {"gripper", "object_in_gripper", "placement"}


def test_explain_unproven_witness(capsys):
    """The ambiguous peg at the hole's entrance: the witnessed −1 of the obstacle vertex
    near the peg's corner is not proven (docs/model.md explains why), and says so."""
    code, out, err = run(capsys, "explain", EXAMPLES / "peg_in_hole_ambiguous.toml", "--at",
                         "0,-14/5,0", "--velocity", "0,-1/20,0", "--format", "json")
    d = json.loads(out)
    assert d["class"] == "ambiguous" and code == 1, err  # exit codes as verify's
    ws = [c for c in d["contacts"] if "witness" in c]
    assert ws and all(c["witness_proven"] is False for c in ws)
    assert all(w["contact_occurs"] is None for c in ws for w in c["witness"])
