"""Scaling of ``pathval verify`` with the input's size: time and peak memory (issue 13).

Each row is one fresh process ``python -m pathval.cli verify TASK --format json`` (its
peak resident set size from ``/usr/bin/time -f %M``), on generated tasks:

* a path of 10³ .. 10⁵ samples (the free cluttered example's path, with the step set so
  that it has that many samples);
* an object of 10 .. 10⁴ vertices (a regular polygon, tolerance 1e-4, next to a floor;
  10 samples), and the same object with a tolerance the loader must refuse (exit 2).

Usage: ``python bench/scaling.py [--quick]`` (``--quick``: the smaller sizes only).
Prints a table; wall times depend on the machine's load, compare rows of one run.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import re
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def _measure(task_path: Path):
    """(exit code, wall s, peak RSS MB, the JSON report or None, stderr). The peak RSS is
    the process's own, from ``/usr/bin/time -f %M`` (a fresh exec, so none of this
    script's memory is counted)."""
    t0 = time.perf_counter()
    p = subprocess.run(["/usr/bin/time", "-f", "PEAK_KB %M", sys.executable, "-m",
                        "pathval.cli", "verify", str(task_path), "--format", "json",
                        "--max-samples", "10000000"],
                       cwd=ROOT, capture_output=True, env={**os.environ, "PYTHONPATH": str(ROOT)})
    wall = time.perf_counter() - t0
    err = p.stderr.decode()
    m = re.search(r"PEAK_KB (\d+)", err)
    kb = int(m.group(1)) if m else -1
    err = "\n".join(ln for ln in err.splitlines() if not ln.startswith("PEAK_KB"))
    rep = None
    if p.returncode in (0, 1):
        d = json.loads(p.stdout)
        rep = {"samples": d["samples"], "timing": d["timing"], "path_class": d["path_class"]}
    return p.returncode, wall, kb / 1024.0, rep, err


def _path_task(samples: int, d: Path) -> Path:
    text = (ROOT / "examples" / "free_cluttered.toml").read_text()
    # path length in the damping metric from the example's own configurations
    import tomllib

    t = tomllib.loads(text)
    cs = [[float(x) for x in c] for c in t["path"]["configurations"]]
    b = float(t["control"]["damping"]["b"])
    bt = float(t["control"]["damping"]["b_theta"])
    L = math.sqrt(bt / b)
    length = sum(math.dist((a[0], a[1], L * a[2]), (c[0], c[1], L * c[2]))
                 for a, c in zip(cs, cs[1:]))
    step = length / samples
    text = re.sub(r'step = [^\n]*', f'step = "{step:.12g}"', text)
    p = d / f"path_{samples}.toml"
    p.write_text(text)
    return p


def _polygon_task(n: int, tol: str, d: Path) -> Path:
    R = 100.0
    pts = [[f"{R * math.cos(2 * math.pi * k / n):.6f}", f"{R * math.sin(2 * math.pi * k / n):.6f}"]
           for k in range(n)]
    task = {"name": f"polygon-{n}", "object": {"vertices": pts, "tolerance": tol},
            "obstacle": [{"name": "floor", "vertices": [["-500", "-300"], ["500", "-300"],
                                                         ["500", "-200"], ["-500", "-200"]],
                          "tolerance": "0.01"}],
            "uncertainty": {"gripper": {"x": "0.05", "y": "0.05", "theta": "0.001"}},
            "control": {"damping": {"b": "1", "b_theta": "100"}, "friction": "0.3"},
            "path": {"configurations": [["0", "-95", "0"], ["0", "-100", "0"]], "step": "0.5"}}
    p = d / f"poly_{n}_{tol}.json"
    p.write_text(json.dumps(task))
    return p


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--quick", action="store_true")
    a = ap.parse_args(argv)
    path_sizes = [10**3, 10**4] if a.quick else [10**3, 10**4, 10**5]
    poly_sizes = [10, 100, 1000] if a.quick else [10, 100, 1000, 10**4]
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        d = Path(tmp)
        for n in path_sizes:
            code, wall, mb, rep, err = _measure(_path_task(n, d))
            rows.append((f"path, {n} samples requested", code,
                         rep["samples"] if rep else "-", wall,
                         rep["timing"]["seconds"] if rep and "timing" in rep else None, mb,
                         rep["path_class"] if rep else err.strip()[:60]))
        for n in poly_sizes:
            code, wall, mb, rep, err = _measure(_polygon_task(n, "0.0001", d))
            rows.append((f"object, {n} vertices", code, rep["samples"] if rep else "-",
                         wall, rep["timing"]["seconds"] if rep and "timing" in rep else None,
                         mb, rep["path_class"] if rep else err.strip()[:60]))
        for n in poly_sizes[-2:]:
            code, wall, mb, rep, err = _measure(_polygon_task(n, "50", d))
            rows.append((f"object, {n} vertices, tolerance refused", code, "-", wall, None, mb,
                         err.strip().split(": ")[-1][:60]))
    print(f"{'input':40s} {'exit':>4s} {'samples':>8s} {'wall s':>7s} {'eval s':>7s} "
          f"{'peak MB':>8s}  result")
    for name, code, smp, wall, ev, mb, res in rows:
        evs = f"{ev:7.2f}" if isinstance(ev, (int, float)) else f"{'-':>7s}"
        print(f"{name:40s} {code:4d} {smp!s:>8s} {wall:7.2f} {evs} {mb:8.1f}  {res}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
