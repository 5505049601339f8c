"""Benchmark of ``pathval verify`` on many tasks: serial against a local Dask cluster and
against a separate ``dask scheduler`` / ``dask worker`` pair on 127.0.0.1.

    python bench/batch.py [--tasks 200] [--jobs 2] [--seed 16] [--no-separate]

Generates ``--tasks`` valid task files from the bundled examples (seeded: uncertainty
scaled by 0.25..3, the path shifted sideways, the step refined by 0.5..1, friction
varied), then runs, each as its own ``pathval verify DIR --format json`` process, side by
side in one run:

1. ``--jobs 1`` (serial, no cluster),
2. ``--jobs N`` (a local Dask cluster of N worker processes, started and stopped by the
   command: its start-up is included in the wall time),
3. ``--scheduler ADDRESS`` on a separately started scheduler with N one-thread workers.

It prints the wall times, the speed-up, the classes and whether every task's report
(without its timing) is identical to the serial one; exits 1 when any differs. The load
average is printed too: other processes on the machine slow the parallel run more than
the serial one.
"""

from __future__ import annotations

import argparse
import json
import os
import random
import resource
import subprocess
import sys
import tempfile
import time
from collections import Counter
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from flint import fmpq  # noqa: E402

from pathval.batch import without_timing  # noqa: E402
from pathval.errors import TaskError  # noqa: E402
from pathval.margin import SOURCES, scale_task  # noqa: E402
from pathval.parallel import separate_loopback_cluster  # noqa: E402
from pathval.task.loader import load_task, parse_task, task_to_dict  # noqa: E402


def generate(n: int, seed: int, directory: Path) -> list[Path]:
    """``n`` valid task files made from the examples (seeded)."""
    import tomli_w

    rng = random.Random(seed)
    bases = [load_task(p) for p in sorted((ROOT / "examples").glob("*.toml"))]
    out = []
    while len(out) < n:
        base = rng.choice(bases)
        f = fmpq(rng.randint(25, 300), 100)
        try:
            t = scale_task(base, {k: f for k in SOURCES})
        except TaskError:
            continue
        d = task_to_dict(t)
        dx = fmpq(rng.randint(-30, 30), 100)
        d["path"]["configurations"] = [[str(fmpq(x) + dx), y, th]
                                       for x, y, th in d["path"]["configurations"]]
        d["path"]["step"] = str(fmpq(d["path"]["step"]) * fmpq(rng.randint(50, 100), 100))
        if rng.random() < 0.5:
            mu = fmpq(rng.randint(10, 60), 100)
            d["control"]["friction"] = [str(mu), str(mu + fmpq(rng.randint(0, 10), 100))]
        d["name"] = f"gen-{len(out):03d}-{base.name}"
        try:
            parse_task(d, d["name"])
        except TaskError:
            continue
        p = directory / f"task_{len(out):03d}.toml"
        p.write_text(tomli_w.dumps(d))
        out.append(p)
    return out


def children_cpu() -> float:
    """User + system CPU seconds of every finished (waited-for) descendant so far."""
    r = resource.getrusage(resource.RUSAGE_CHILDREN)
    return r.ru_utime + r.ru_stime


def verify(directory: Path, *extra: str) -> tuple[float, dict, int]:
    cmd = [sys.executable, "-m", "pathval.cli", "verify", str(directory), "--format", "json",
           *extra]
    t0 = time.perf_counter()
    r = subprocess.run(cmd, cwd=ROOT, capture_output=True, text=True)
    wall = time.perf_counter() - t0
    if r.returncode not in (0, 1):
        sys.exit(f"{' '.join(cmd)} exited {r.returncode}: {r.stderr[-2000:]}")
    return wall, json.loads(r.stdout), r.returncode


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--tasks", type=int, default=200)
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--seed", type=int, default=16)
    ap.add_argument("--no-separate", action="store_true",
                    help="skip the run on a separately started scheduler")
    args = ap.parse_args()
    print(f"load average before: {' '.join(f'{x:.2f}' for x in os.getloadavg())} "
          f"({os.cpu_count()} cores)")
    with tempfile.TemporaryDirectory(prefix="pathval-bench-") as tmp:
        d = Path(tmp)
        files = generate(args.tasks, args.seed, d)
        print(f"{len(files)} generated tasks in {d}")
        runs = [("serial (--jobs 1)", ("--jobs", "1")),
                (f"local Dask cluster (--jobs {args.jobs})", ("--jobs", str(args.jobs)))]
        results, cpu = {}, {}
        for label, extra in runs:
            c0 = children_cpu()
            results[label] = verify(d, *extra)
            cpu[label] = children_cpu() - c0
        if not args.no_separate:
            c0 = children_cpu()
            with separate_loopback_cluster(n_workers=args.jobs) as address:
                label = f"separate scheduler, {args.jobs} workers (--scheduler)"
                results[label] = verify(d, "--scheduler", address)
            cpu[label] = children_cpu() - c0  # includes the cluster's start and stop
        serial_wall, serial, serial_code = results[runs[0][0]]
        ref = [without_timing(e) for e in serial["tasks"]]
        classes = Counter(e.get("path_class", "bad input") for e in serial["tasks"])
        evaluated = sum(e["timing"]["seconds"] for e in serial["tasks"])
        print("classes: " + ", ".join(f"{k} {v}" for k, v in sorted(classes.items())))
        print(f"sum of the per-task evaluation times (serial): {evaluated:.2f} s")
        print(f"{'run':<48} {'wall (s)':>9} {'speed-up':>9} {'CPU (s)':>8} {'cores used':>10}"
              "  exit  identical to serial")
        ok = True
        for label, (wall, data, code) in results.items():
            same = [without_timing(e) for e in data["tasks"]] == ref
            ok &= same and code == serial_code
            print(f"{label:<48} {wall:9.2f} {serial_wall / wall:9.2f} {cpu[label]:8.2f} "
                  f"{cpu[label] / wall:10.2f}  {code:>4}  "
                  f"{'yes' if same else 'NO'} ({len(data['tasks'])} tasks)")
    print(f"load average after: {' '.join(f'{x:.2f}' for x in os.getloadavg())}")
    print("cores used = CPU seconds of the run's processes / wall seconds: on a busy "
          "machine it stays below the workers asked for, and so does the speed-up")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
