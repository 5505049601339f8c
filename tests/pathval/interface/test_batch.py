"""Tests of several-task verification (pathval.batch, pathval.parallel) and of the runs on
real Dask clusters: a local one started by pathval and a separate `dask scheduler` /
`dask worker` pair on 127.0.0.1.

What would make them fail: an entry that differs from the single-task JSON report, tasks
out of the order given, a bad-input task that stops the others or is not reported, an
exit code that is not the worst, anything but JSON on stdout with --format json, parallel
or remote results that differ from the serial ones (verify and margin).
"""

from __future__ import annotations

import atexit
import json
import shutil
import tempfile
import socket
from pathlib import Path

import pytest
from flint import fmpq

from pathval.batch import (
    expand_task_arguments,
    is_batch,
    verify_many,
    without_timing,
)
from pathval.cli import main
from pathval.interface.exits import worst_exit_code
from pathval.margin import margin
from pathval.parallel import ClusterError, SerialRunner, open_runner, separate_loopback_cluster
from pathval.task.loader import load_task

ALL_EXAMPLES = Path(__file__).resolve().parents[3] / "examples"
#: The bundled examples a directory run is checked on: every one but the long sliding
#: examples of issue 12 (each is verified alone by test_examples.py); the directory is a
#: copy, so the glob of the command itself is what is tested.
SLOW = {"peg_along_wall.toml", "peg_along_wall_tilted.toml", "peg_chamfer_insertion.toml"}
EXAMPLES = Path(tempfile.mkdtemp(prefix="pathval-batch-examples-"))
atexit.register(shutil.rmtree, EXAMPLES, True)
for _p in ALL_EXAMPLES.glob("*.toml"):
    if _p.name not in SLOW:
        shutil.copy(_p, EXAMPLES / _p.name)
NAMES = sorted(p.name for p in EXAMPLES.glob("*.toml"))


def run(capsys, *argv):
    code = main([str(a) for a in argv])
    out, err = capsys.readouterr()
    return code, out, err


@pytest.fixture(scope="module")
def singles():
    """``pathval verify EXAMPLE --format json`` of each example (exit code, report)."""
    import contextlib
    import io

    out = {}
    for n in NAMES:
        buf = io.StringIO()
        with contextlib.redirect_stdout(buf), contextlib.redirect_stderr(io.StringIO()):
            code = main(["verify", str(EXAMPLES / n), "--format", "json"])
        out[n] = (code, json.loads(buf.getvalue()))
    return out


@pytest.fixture(scope="module")
def serial_entries(singles):
    """The entries a run over the examples directory must give, from the single runs."""
    return [without_timing(singles[n][1]) for n in NAMES]


# ------------------------------------------------------------------ rules


@pytest.mark.parametrize("codes, worst", [
    ([], 0), ([0], 0), ([0, 1, 0], 1), ([1, 2, 0], 2), ([2, 1], 2), ([0, 3, 2], 3),
    ([1, 70], 70),
])
def test_worst_exit_code(codes, worst):
    assert worst_exit_code(codes) == worst


def test_arguments_expand_in_order_given(tmp_path):
    d = tmp_path / "cell"
    d.mkdir()
    for name in ("b.toml", "a.json", "notes.txt", "c.TOML"):
        (d / name).write_text("x")
    (d / "sub").mkdir()
    (d / "sub" / "z.toml").write_text("x")
    empty = tmp_path / "empty"
    empty.mkdir()
    args = [str(d / "b.toml"), str(d), str(tmp_path / "cell" / "*.json"), str(empty),
            str(tmp_path / "nothing*.toml"), str(tmp_path / "missing.toml")]
    got = expand_task_arguments(args)
    assert [Path(g.path).name for g in got] == [
        "b.toml", "a.json", "b.toml", "c.TOML", "a.json", "empty", "nothing*.toml",
        "missing.toml"]
    assert [g.error is not None for g in got] == [False] * 5 + [True, True, False]
    assert is_batch([str(d)]) and is_batch(args[:2]) and is_batch([args[4]])
    assert not is_batch([str(d / "b.toml")]) and not is_batch([str(tmp_path / "missing.toml")])
    assert not is_batch([])


# ------------------------------------------------------------------ command line, serial


@pytest.mark.slow
def test_entries_are_the_single_task_reports_in_the_order_given(capsys, singles):
    paths = [EXAMPLES / n for n in reversed(NAMES)]
    code, out, err = run(capsys, "verify", *paths, "--jobs", "1", "--format", "json")
    d = json.loads(out)
    assert [e["source"] for e in d["tasks"]] == [str(p) for p in paths]
    for p, e in zip(paths, d["tasks"]):
        assert without_timing(e) == without_timing(singles[p.name][1])
    codes = [singles[n][0] for n in NAMES]
    assert code == d["exit_code"] == max(codes) == 1  # the ambiguous example
    assert err == ""  # no progress line when stderr is not a terminal
    # the library gives the same entries
    r = verify_many([str(EXAMPLES)], SerialRunner())
    assert [without_timing(e) for e in r.entries] == [
        without_timing(singles[n][1]) for n in NAMES]


def test_a_bad_task_is_reported_and_the_others_still_run(tmp_path, capsys):
    bad = tmp_path / "bad.toml"
    bad.write_text("[object]\nvertices = [[0, 0], [1, 0]]\n")
    good = EXAMPLES / "peg_in_hole_compliant.toml"
    code, out, err = run(capsys, "verify", good, bad, tmp_path / "missing.toml", good,
                         "--jobs", "1", "--format", "json")
    assert code == 2
    tasks = json.loads(out)["tasks"]
    assert [e["exit_code"] for e in tasks] == [0, 2, 2, 0]
    assert tasks[0]["path_class"] == tasks[3]["path_class"] == "compliant"
    assert "polygon needs at least 3 vertices" in tasks[1]["error"] or "required" in tasks[1]["error"]
    assert tasks[2]["error"].endswith("no such file")
    lines = err.splitlines()
    assert "Traceback" not in err and len(lines) == 2
    assert all(ln.startswith("pathval: error: ") for ln in lines)
    # text: the table names the bad tasks
    code, out, err = run(capsys, "verify", good, bad, "--jobs", "1")
    assert code == 2 and "bad input" in out and "exit code 2" in out
    assert out.splitlines()[0].split() == ["task", "class", "exit", "time", "(s)"]


def test_single_task_mode_is_unchanged(capsys):
    p = EXAMPLES / "free_cluttered.toml"
    c1, out1, _ = run(capsys, "verify", p, "--format", "json")
    c2, out2, _ = run(capsys, "verify", p, "--format", "json", "--jobs", "2")
    assert c1 == c2 == 0
    d1, d2 = json.loads(out1), json.loads(out2)
    assert "tasks" not in d1 and without_timing(d1) == without_timing(d2)
    c, out, _ = run(capsys, "verify", p, "-q")
    assert (c, out) == (0, "free\n")


def test_plot_needs_a_single_task(capsys, tmp_path):
    code, out, err = run(capsys, "verify", EXAMPLES, "--plot", tmp_path / "x.png")
    assert code == 2 and out == "" and "--plot" in err and "Traceback" not in err


# ------------------------------------------------------------------ real Dask clusters


@pytest.mark.slow
def test_local_cluster_gives_the_serial_results_and_keeps_stdout_clean(capsys, serial_entries):
    code, out, err = run(capsys, "verify", EXAMPLES, "--jobs", "2", "--format", "json",
                         "--progress")
    d = json.loads(out)  # nothing but the JSON object on stdout
    assert [without_timing(e) for e in d["tasks"]] == serial_entries
    assert code == 1 and "local Dask cluster of 2 worker processes" in d["runner"]
    assert f"[pathval] {len(NAMES)}/{len(NAMES)} tasks (100%)" in err
    assert "Traceback" not in err


@pytest.fixture(scope="module")
def separate_cluster():
    with separate_loopback_cluster(n_workers=1) as address:
        assert address.startswith("tcp://127.0.0.1:")
        yield address
    # stopped: nothing listens on the scheduler's port any more
    port = int(address.rsplit(":", 1)[1])
    with socket.socket() as s, pytest.raises(OSError):
        s.settimeout(2)
        s.connect(("127.0.0.1", port))


@pytest.mark.slow
def test_separate_scheduler_gives_the_serial_results(capsys, serial_entries, separate_cluster):
    code, out, err = run(capsys, "verify", EXAMPLES, "--scheduler", separate_cluster,
                         "--format", "json")
    d = json.loads(out)
    assert [without_timing(e) for e in d["tasks"]] == serial_entries, err
    assert code == 1 and separate_cluster in d["runner"]


def _no_times(d):
    if isinstance(d, dict):
        return {k: _no_times(v) for k, v in d.items() if k not in ("seconds", "runner")}
    if isinstance(d, list):
        return [_no_times(v) for v in d]
    return d


@pytest.mark.slow
def test_margin_on_a_separate_cluster_equals_the_serial_margin(separate_cluster):
    task = load_task(EXAMPLES / "peg_in_hole_ambiguous.toml")
    opts = dict(precision=fmpq(1, 4), max_scale=2)
    serial = margin(task, **opts)
    with open_runner(scheduler=separate_cluster) as runner:
        remote = margin(task, runner=runner, **opts)
    assert _no_times(remote.as_dict()) == _no_times(serial.as_dict())
    assert remote.verifications == serial.verifications >= 4


@pytest.mark.slow  # 2-5 s in the quick selection
def test_an_unreachable_scheduler_is_one_clear_error():
    with pytest.raises(ClusterError, match="cannot connect to the Dask scheduler"):
        with open_runner(scheduler="tcp://127.0.0.1:9", connect_timeout=1):
            pass
