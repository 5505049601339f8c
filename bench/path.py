"""Benchmark of Path-Evaluation: certified batch floats vs plain floats vs exact rationals.

Run ``python bench/path.py [--repeats R] [--exact-sample M] [--clock cpu|wall]``. Not a
test: it prints timings (best of R interleaved repeats: each round runs every variant
once) and ratios. ``--clock cpu`` (default) times with the process's CPU time
(``time.process_time``), which other processes on a shared machine disturb far less than
the wall clock; ``--clock wall`` uses ``time.perf_counter``.

* certified: ``pathval.evaluation.evaluate.evaluate_samples(mode="certified")`` (float intervals
  rounded outward, certified sin/cos, undecided thin items re-run exactly, same code);
* float: the same algorithm in plain round-to-nearest float64, numpy sin/cos, no fallback
  (``mode="float"``; uncertified, the speed of light of this implementation);
* continuous: the certified verdict of the whole path, samples *and* pieces of path
  (``evaluate_samples`` then ``pathval.evaluation.evaluate.evaluate_pieces`` reusing the sample
  results; what ``evaluate_path`` runs by default); ``cont/cert`` is its time over the
  sampled certified time;
* exact: ``pathval.evaluation.evaluate.evaluate_configuration`` per sample, timed on M samples
  spread evenly over the path and scaled to the whole path per configuration (stated in
  the output as "exact~").

Scenes: the bundled task files (examples/*.toml, pathval/data/*.toml; missing ones are
skipped) and a generated chamfered peg-in-hole: with N far-away obstacle edges (N = 0,
1000, 4000, as N/4 far squares or one N-edge comb), and with the path sampled at step
s, s/2, s/4 (path length L, 2L, 4L in samples). The one-off per-task precomputation
(cached per task and arithmetic) is excluded by a warm-up call and printed separately.
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from pathval.contacts import scene
from pathval.errors import PathvalError
from pathval.evaluation.evaluate import (
    EvaluationStats,
    discretize_path,
    evaluate_configuration,
    evaluate_pieces,
    evaluate_samples,
)
from pathval.task.loader import load_task, parse_task

PLACE = {"x": "0.05", "y": "0.05", "theta": "0.001"}


def chamfered_peg(step="0.05"):
    return {
        "name": "peg-in-hole-chamfer",
        "object": {"vertices": [[-5, 0], [5, 0], [5, 40], [-5, 40]], "tolerance": "0.02"},
        "obstacle": [
            {"name": "left", "vertices": [[-40, -20], ["-5.5", -20], ["-5.5", -3], ["-8.5", 0],
                                          [-40, 0]], "tolerance": "0.02", "placement": PLACE},
            {"name": "right", "vertices": [["5.5", -20], [40, -20], [40, 0], ["8.5", 0],
                                           ["5.5", -3]], "tolerance": "0.02", "placement": PLACE},
        ],
        "uncertainty": {"gripper": PLACE, "object_in_gripper": PLACE,
                        "force_sensor": {"force": "0.5", "torque": "5"}},
        "control": {"damping": {"b": "1", "b_theta": "400"}, "friction": "0.2"},
        "path": {"configurations": [[-3, 1, 0], [-2, "-1.2", 0], [0, "-1.2", 0], [0, "-3.25", 0]],
                 "step": step},
    }


def with_far_edges(d, n_edges, style):
    """Add n_edges obstacle edges at least 150 units away from the hole."""
    d = dict(d)
    d["obstacle"] = list(d["obstacle"])
    if style == "squares":
        for k in range(n_edges // 4):
            x0, y0 = 200 + 3 * (k % 100), 200 + 3 * (k // 100)
            d["obstacle"].append({"name": f"far{k}", "vertices": [[x0, y0], [x0 + 1, y0],
                                                                 [x0 + 1, y0 + 1], [x0, y0 + 1]]})
    else:
        half = n_edges // 2
        comb = [[-300 + 2 * i, -310] for i in range(half)]
        comb += [[-300 + 2 * i, -300 + (i % 2)] for i in range(half - 1, -1, -1)]
        d["obstacle"].append({"name": "comb", "vertices": comb})
    return d


CLOCK = [time.process_time]


def best_times(fns, repeats):
    clock = CLOCK[0]
    best = [float("inf")] * len(fns)
    for _ in range(repeats):
        for j, fn in enumerate(fns):
            t0 = clock()
            fn()
            best[j] = min(best[j], clock() - t0)
    return best


def cold_time(task, samples, repeats):
    """Best of ``repeats`` cold certified runs: every per-task cache cleared first, so
    the time includes all precomputation (float and, where used, exact scene data)."""
    best = float("inf")
    for _ in range(repeats):
        scene.clear_cache()
        t0 = CLOCK[0]()
        evaluate_samples(task, samples)
        best = min(best, CLOCK[0]() - t0)
    return best


def measure(task, repeats, exact_sample, run_exact=True):
    samples = discretize_path(task)
    n = len(samples)
    cold = cold_time(task, samples, repeats)
    evaluate_samples(task, samples[:1], mode="float")
    stats = EvaluationStats()
    evaluate_samples(task, samples, stats=stats)
    m = min(exact_sample, n)
    idx = sorted({round(i * (n - 1) / max(1, m - 1)) for i in range(m)})  # spread over the path
    sub = [samples[i] for i in idx]
    def continuous():
        res = evaluate_samples(task, samples)
        return evaluate_pieces(task, samples=samples, sample_results=res)

    fns = [lambda: evaluate_samples(task, samples), lambda: evaluate_samples(task, samples, mode="float"),
           continuous]
    if run_exact:
        fns.append(lambda: [evaluate_configuration(task, c, v) for c, v in sub])
    t = best_times(fns, repeats)
    cert, flt, cont = t[0], t[1], t[2]
    exact = t[3] / len(sub) * n if run_exact else float("nan")
    pieces = len(continuous())
    return {"n": n, "cert": cert, "float": flt, "exact": exact, "pre": max(0.0, cold - cert),
            "cold": cold, "stats": stats, "sub": len(sub), "cont": cont, "pieces": pieces}


def row(name, m):
    cps = m["n"] / m["cert"]
    fps = m["n"] / m["float"]
    st = m["stats"]
    fb = st.exact_motion + st.exact_corrective + st.exact_overlap + st.exact_identify
    return (f"{name:34s} {m['n']:6d} {m['cert'] * 1e3:9.1f} {m['pieces']:6d} "
            f"{m['cont'] * 1e3:8.1f} {m['cont'] / m['cert']:9.2f} {m['float'] * 1e3:8.1f} "
            f"{cps:9.0f} {fps:9.0f} {m['cert'] / m['float']:6.2f} "
            f"{m['exact'] * 1e3:10.0f} {m['exact'] / m['cert']:8.0f} {m['pre'] * 1e3:7.0f} {fb:5d}")


HEAD = (f"{'scene':34s} {'samples':>6s} {'cert ms':>9s} {'pieces':>6s} {'cont ms':>8s} "
        f"{'cont/cert':>9s} {'float ms':>8s} {'cert c/s':>9s} "
        f"{'float c/s':>9s} {'c/f':>6s} {'exact~ ms':>10s} {'ex/cert':>8s} {'pre ms':>7s} "
        f"{'fallb':>5s}")


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument("--exact-sample", type=int, default=40,
                    help="samples timed with the exact path (scaled per configuration)")
    ap.add_argument("--bundled-only", action="store_true",
                    help="only the bundled task files (skip the generated scenes)")
    ap.add_argument("--clock", choices=("cpu", "wall"), default="cpu",
                    help="time with the process's CPU time (default) or the wall clock")
    args = ap.parse_args(argv)
    CLOCK[0] = time.process_time if args.clock == "cpu" else time.perf_counter
    R, M = args.repeats, args.exact_sample
    print(f"{args.clock} time, best of {R} interleaved repeats; exact~ = exact path timed on {M} evenly spread "
          "samples, scaled to the path per configuration; c/f = certified/float time; "
          "ex/cert = exact~/certified time; pre = cold minus warm certified time (per-task "
          "precomputation, cached per task and arithmetic; 'cold' ratios compare cold runs); "
          "fallb = (configuration, contact) items sent to the exact path by the certified mode")
    print()
    print("bundled task files")
    print(HEAD)
    files = sorted((ROOT / "examples").glob("*.toml")) + sorted((ROOT / "pathval" / "data").glob("*.toml"))
    for f in files:
        try:
            task = load_task(f)
        except PathvalError as e:  # an invalid or unsupported task file
            print(f"{f.relative_to(ROOT)}: skipped ({e})")
            continue
        print(row(str(f.relative_to(ROOT)), measure(task, R, M)))
    if args.bundled_only:
        return
    print()
    print("generated chamfered peg-in-hole: far-away obstacle edges (time vs number of edges)")
    print(HEAD)
    base = chamfered_peg()
    ref = None
    for style in ("squares", "comb"):
        for n_edges in (0, 1000, 4000):
            if n_edges == 0 and style == "comb":
                continue
            task = parse_task(with_far_edges(base, n_edges, style) if n_edges else base)
            m = measure(task, R, M, run_exact=(n_edges <= 1000))
            if n_edges == 0:
                ref = m["cert"]
            label = f"+{n_edges} far edges ({style})" if n_edges else "no far edges"
            if n_edges == 0:
                ref_cold = m["cold"]
            print(row(label, m) + f"   x{m['cert'] / ref:.2f} vs none "
                  f"(x{m['cold'] / ref_cold:.2f} cold)")
    print()
    print("generated chamfered peg-in-hole: path length (time vs samples)")
    print(HEAD)
    ref = None
    for k, step in enumerate(("0.05", "0.025", "0.0125")):
        task = parse_task(chamfered_peg(step))
        m = measure(task, R, M)
        per = m["cert"] / m["n"]
        ref = ref or per
        print(row(f"step {step} ({2 ** k}L)", m) + f"   {per * 1e6:.0f} us/sample (x{per / ref:.2f})")


if __name__ == "__main__":
    main()
