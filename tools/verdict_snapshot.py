"""Snapshot of every verdict, to show a refactoring changes none (issue 22).

Runs ``pathval verify --format json`` in this process on every bundled example, on the
stored test tasks and on tasks drawn from the suites' generators (tools/singular_tasks.py,
tools/check_continuous.py, tools/check_constrained_physics.py), strips the timing, and
writes one JSON line per task: ``{"task": ..., "exit": ..., "report": ...}``.

Usage::

    python tools/verdict_snapshot.py OUT.jsonl [--generated N] [--skip-slow]
    python tools/verdict_snapshot.py --compare A.jsonl B.jsonl

``--compare`` prints the tasks whose report differs and exits 1 if any does. What it
cannot show: a change that alters verdicts only on tasks outside this set.
"""

from __future__ import annotations

import argparse
import contextlib
import io
import json
import sys
import tempfile
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "tools"))

from pathval.cli import main as cli_main  # noqa: E402

#: examples that take tens of seconds each (kept with --skip-slow off)
SLOW = {"peg_chamfer_insertion", "peg_along_wall", "peg_along_wall_tilted"}


def _strip(report):
    if isinstance(report, dict):
        return {k: _strip(v) for k, v in report.items() if k not in ("timing", "source")}
    if isinstance(report, list):
        return [_strip(v) for v in report]
    return report


def _verify(path: Path) -> dict:
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        try:
            code = cli_main(["verify", "--format", "json", "-q", str(path)])
        except SystemExit as e:  # argparse
            code = e.code
    text = out.getvalue()
    try:
        report = _strip(json.loads(text))
    except ValueError:
        report = {"stdout": text, "stderr": err.getvalue().strip().splitlines()[-1:]}
    return {"exit": code, "report": report}


def _generated(n: int, directory: Path):
    import check_constrained_physics as ccp
    import check_continuous as cc
    import singular_tasks as st

    for i in range(n):
        task = st.generate(17, i)[0]
        p = directory / f"singular-{i}.json"
        p.write_text(json.dumps(task))
        yield f"singular-{i}", p
    rng = np.random.default_rng(5)
    for i in range(n):
        task = cc.generate(rng, cc.KINDS[i % len(cc.KINDS)])
        p = directory / f"continuous-{i}.json"
        p.write_text(json.dumps(task))
        yield f"continuous-{i}", p
    for i in range(max(1, n // 4)):
        task = ccp.generate(1, i)
        p = directory / f"slide-{i}.json"
        p.write_text(json.dumps(task))
        yield f"slide-{i}", p


def snapshot(out: Path, generated: int, skip_slow: bool) -> int:
    files = [p for p in sorted((ROOT / "examples").glob("*.toml"))
             if not (skip_slow and p.stem in SLOW)]
    files += sorted((ROOT / "tests" / "pathval" / "data").glob("*.toml"))
    with tempfile.TemporaryDirectory() as tmp, out.open("w") as fh:
        items = [(f"{p.parent.name}/{p.name}", p) for p in files]
        items += list(_generated(generated, Path(tmp)))
        for k, (name, p) in enumerate(items):
            r = _verify(p)
            fh.write(json.dumps({"task": name, **r}, sort_keys=True) + "\n")
            fh.flush()
            print(f"[{k + 1}/{len(items)}] {name}: exit {r['exit']}", file=sys.stderr)
    return 0


def compare(a: Path, b: Path) -> int:
    def load(p):
        return {d["task"]: d for d in map(json.loads, p.read_text().splitlines())}

    A, B = load(a), load(b)
    bad = [t for t in A if t in B and A[t] != B[t]]
    missing = sorted(set(A) ^ set(B))
    for t in bad:
        print(f"DIFFERS: {t}")
    for t in missing:
        print(f"only in one: {t}")
    print(f"{len(set(A) & set(B))} tasks compared, {len(bad)} differ, {len(missing)} unmatched")
    return 1 if bad or missing else 0


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("out", nargs="?", type=Path)
    ap.add_argument("--generated", type=int, default=40)
    ap.add_argument("--skip-slow", action="store_true")
    ap.add_argument("--compare", nargs=2, type=Path)
    a = ap.parse_args(argv)
    if a.compare:
        return compare(*a.compare)
    if a.out is None:
        ap.error("OUT.jsonl is required")
    return snapshot(a.out, a.generated, a.skip_slow)


if __name__ == "__main__":
    sys.exit(main())
