"""Benchmark: 1,000 Monte-Carlo rollouts (``pathval simulate``) beside the certified
verification (``pathval verify``) of the same task, as a ratio measured in one run.

Run ``python bench/simulate.py [--rollouts N] [--clock cpu|wall] [--scale S] [TASK ...]``
(default: examples/*.toml, 1,000 rollouts; ``--scale`` adds each task with its
uncertainty bounds scaled by S, so that more rollouts reach the contacts). Not a test: it prints, per task, the certified verdict,
the rollouts' counts, the time of the rollouts (:func:`pathval.simulation.simulate` with
no verification and no halved-step check: the engine only), the time of the certified
verification (:func:`pathval.report.path_report.evaluate_path`; ``cold``: the first call,
with the per-task precomputation a user pays once; ``warm``: best of 3 calls after it)
and the ratio rollouts / verification (cold). ``--clock cpu`` (default) uses the process
CPU time, which other processes on a shared machine disturb far less than the wall clock.
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from pathval.report.path_report import evaluate_path  # noqa: E402
from pathval.simulation import simulate  # noqa: E402
from pathval.task.loader import load_task  # noqa: E402


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("tasks", nargs="*")
    ap.add_argument("--rollouts", type=int, default=1000)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--clock", choices=("cpu", "wall"), default="cpu")
    ap.add_argument("--scale", default=None,
                    help="also run each task with its uncertainty bounds scaled by this "
                         "exact factor (more rollouts reach the contacts)")
    args = ap.parse_args()
    clock = time.process_time if args.clock == "cpu" else time.perf_counter
    files = [Path(t) for t in args.tasks] or sorted((ROOT / "examples").glob("*.toml"))
    print(f"{args.rollouts} rollouts per task, seed {args.seed}, clock: {args.clock}")
    head = (f"{'task':34} {'class':10} {'ok':>5} {'fail':>5} {'contact':>7} "
            f"{'rollouts s':>10} {'verify cold s':>13} {'verify warm s':>13} {'ratio':>8}")
    print(head)
    runs = []
    for f in files:
        runs.append((f.name, load_task(f)))
        if args.scale:
            runs.append((f"{f.name} x{args.scale}",
                         load_task(f).with_uncertainty_scaled(args.scale)))
    for name, task in runs:
        t0 = clock()
        rep = evaluate_path(task)
        cold = clock() - t0
        warm = float("inf")
        for _ in range(3):
            t0 = clock()
            evaluate_path(task)
            warm = min(warm, clock() - t0)
        t0 = clock()
        sim = simulate(task, args.rollouts, seed=args.seed, step_check=0, verify=False, keep=0)
        roll = clock() - t0
        print(f"{name:34} {rep.path_class:10} {sim.succeeded:5d} "
              f"{sim.rollouts - sim.succeeded:5d} {sim.with_contact:7d} {roll:10.2f} "
              f"{cold:13.3f} {warm:13.3f} {roll / cold:8.1f}")


if __name__ == "__main__":
    main()
