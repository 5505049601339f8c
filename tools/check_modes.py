"""Certified and exact modes give the same class at every sample (not a test: a check).

Run ``python tools/check_modes.py [--near N]``. Tasks: every bundled task file
(examples/, pathval/data/, tests/pathval/data/) on its discretized path, and the generated
tasks of tests/pathval/evaluation/test_certified_mode_vs_exact.py (peg between walls, block on a floor, with and
without uncertainty, chamfered hole, L-shape) on their paths plus N configurations near
the contacts each. For every sample it compares the class of
``evaluate_samples(mode="certified")`` with ``mode="exact"`` (the same code in exact
rational intervals) and prints the counts; exit status 1 on any difference.
"""

from __future__ import annotations

import argparse
import importlib.util
import sys
from collections import Counter
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from pathval.errors import PathvalError  # noqa: E402
from pathval.evaluation.evaluate import discretize_path, evaluate_samples  # noqa: E402
from pathval.task.loader import load_task  # noqa: E402


def _test_module():
    path = ROOT / "tests" / "pathval" / "test_certified_mode_vs_exact.py"
    spec = importlib.util.spec_from_file_location("_modes_tasks", path)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def compare(name, task, samples):
    cert = evaluate_samples(task, samples, mode="certified")
    exact = evaluate_samples(task, samples, mode="exact")
    diff = [(i, a.cls, b.cls) for i, (a, b) in enumerate(zip(cert, exact)) if a.cls != b.cls]
    counts = Counter(r.cls.value for r in exact)
    print(f"{name:40s} {len(samples):5d} samples  differ: {len(diff):3d}  {dict(counts)}",
          flush=True)
    for i, a, b in diff[:5]:
        print(f"    sample {i}: certified {a}, exact {b}")
    return len(diff)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--near", type=int, default=150)
    args = ap.parse_args(argv)
    bad = 0
    files = sorted((ROOT / "examples").glob("*.toml")) + sorted((ROOT / "pathval" / "data").glob("*.toml")) \
        + sorted((ROOT / "tests" / "pathval" / "data").glob("*.toml"))
    for f in files:
        try:
            task = load_task(f)
        except PathvalError as e:
            print(f"{f.relative_to(ROOT)}: skipped ({e})")
            continue
        bad += compare(str(f.relative_to(ROOT)), task, discretize_path(task))
    mod = _test_module()
    for name in sorted(mod.TASKS):
        task = mod.TASKS[name]()
        smp = discretize_path(task) + mod.samples_near_contacts(name, args.near, seed=11)
        bad += compare(f"generated: {name}", task, smp)
    print("total samples that differ:", bad)
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
