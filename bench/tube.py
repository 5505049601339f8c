"""Benchmark of the reachable tube beside the certified verification (issue 23, speed).

Run ``python bench/tube.py [--repeats R] [--clock cpu|wall] [--only GLOB]
[--max-seconds S] [--with-report] [--warm] [--per-family N] [--seeds 1,2]
[--families chamfer,press] [--no-examples] [--no-canonical]``. Not a test: it prints
timings (best of R interleaved repeats: each round runs every variant once, as in
``bench/path.py``) and ratios; progress goes to stderr. ``--clock cpu`` (default) times
with the process's CPU time (``time.process_time``), which other processes on a shared
machine disturb far less than the wall clock; ``--clock wall`` uses ``time.perf_counter``.

Variants, timed side by side on the same task in one run:

* cert: ``pathval.report.path_report.evaluate_path(task)`` (default options, no tube:
  the certified verdict of the samples and pieces, what ``pathval verify`` runs);
* tube: ``pathval.tube.reachable_tube(task)`` (the tube of the task and that of its
  zero-error task, compared with the goal region);
* report (only with ``--with-report``): ``evaluate_path(task, tube=True)``, both of the
  above in one call (about their sum; ``pathval verify --tube``).

Cold by default: the per-task caches (``pathval.contacts.scene`` and the tube's effective
tasks, ``pathval.tube.effective``) are emptied before every timed call, so each time
includes the one-off precomputation a fresh ``pathval verify`` does, and no variant
profits from what another computed. ``--warm`` keeps them (then with R >= 2 the best time
excludes that precomputation; the first variant of the first round pays it).

**Cap.** ``--max-seconds S`` (default 60) stops a call that runs longer than S seconds of
the chosen clock (a ``SIGPROF``/``SIGALRM`` interval timer: CPU time with ``--clock cpu``,
wall time with ``--clock wall``); the time is then shown as ``>S`` and that variant is not
repeated on that task. ``--max-seconds 0``: no cap.

**Bundled examples** (``examples/*.toml``, or those whose file name or stem matches
``--only GLOB``; may be repeated), one row each, then the largest and the median
tube/cert over the examples where neither call hit the cap:

* ``samples``: number of path samples (``discretize_path``);
* ``cert s``, ``tube s``, ``report s``: best time of each variant, in seconds;
* ``tube/cert``: tube time over cert time (issue 23 asks at most 3);
* ``pieces``: number of pieces of the tube (``Tube.pieces``; a halved piece counts as two);
* ``goal``: ``yes`` when the tube proves every realization ends in the goal region
  (``Tube.reaches_goal``), else ``no`` with the failure's kind (``leaves goal``,
  ``motion undetermined``, ``not closed``) or ``no goal box`` (the tube is complete but the
  zero-error realization's end is not enclosed tightly enough for a goal box:
  ``Tube.notes``), ``timeout`` when every tube run hit the cap;
* ``class``: the path class of the certified verification (samples and pieces).

**Generated canonical tasks** (``tools/canonical_tasks.py``'s ``generate(seed, family,
index)``, the dict read by ``parse_task`` as its ``verdict`` does; no physics judge):
``--per-family N`` (default 1) tasks per family (indices 0..N-1) for each seed of
``--seeds`` (default 1), one row per task with the same columns, then per family (and
over all tasks) the number of tasks, the median tube and cert times and the largest tube
time (issue 23 asks under 2 s per task for the tube; a capped time counts as more than
the cap, so a median shown as ``>S`` means at least half the tasks hit the cap).
"""

from __future__ import annotations

import argparse
import fnmatch
import importlib.util
import signal
import statistics
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from pathval.contacts import scene  # noqa: E402
from pathval.errors import PathvalError  # noqa: E402
from pathval.evaluation.evaluate import discretize_path  # noqa: E402
from pathval.report.path_report import evaluate_path  # noqa: E402
from pathval.task.loader import load_task, parse_task  # noqa: E402
from pathval.tube import effective as tube_effective  # noqa: E402
from pathval.tube import reachable_tube  # noqa: E402

CLOCK = [time.process_time]
TIMER = [signal.ITIMER_PROF, signal.SIGPROF]
INF = float("inf")


class Capped(Exception):
    """A timed call ran past ``--max-seconds``."""


def _on_timer(signum, frame):
    raise Capped()


def clear_caches():
    scene.clear_cache()
    tube_effective._CACHE.clear()  # the tube's effective tasks (no public clear)


def timed(fn, cap):
    """``(seconds, result)`` of ``fn()``; ``(inf, None)`` when it runs past ``cap``."""
    which, sig = TIMER
    old = signal.signal(sig, _on_timer)
    if cap > 0:
        signal.setitimer(which, cap)
    t0 = CLOCK[0]()
    try:
        res = fn()
        return CLOCK[0]() - t0, res
    except Capped:
        return INF, None
    finally:
        signal.setitimer(which, 0)
        signal.signal(sig, old)


def measure(name, task, variants, repeats, cap, warm):
    """Best time and last result of each variant (interleaved repeats); a capped variant
    is not run again."""
    best = {k: INF for k in variants}
    out = {k: None for k in variants}
    capped = set()
    for r in range(repeats):
        for k, fn in variants.items():
            if k in capped:
                continue
            if not warm:
                clear_caches()
            print(f"  {name}: {k} (round {r + 1}/{repeats}) ...", end="", file=sys.stderr, flush=True)
            t, res = timed(fn, cap)
            print(f" {'capped' if t == INF else f'{t:.2f} s'}", file=sys.stderr, flush=True)
            if t == INF:
                capped.add(k)
                continue
            best[k] = min(best[k], t)
            out[k] = res
    return best, out


def variants_of(task, with_report):
    v = {"cert": lambda: evaluate_path(task), "tube": lambda: reachable_tube(task)}
    if with_report:
        v["report"] = lambda: evaluate_path(task, tube=True)
    return v


def fmt_s(t, cap):
    return f">{cap:g}" if t == INF else f"{t:.3f}"


def goal_text(tb):
    if tb is None:
        return "timeout"
    if tb.reaches_goal:
        return "yes"
    if tb.failure is not None:
        return f"no ({tb.failure.kind})"
    if tb.goal is None:  # complete, but no goal box (Tube.notes says why)
        return "no (no goal box)"
    return "no"


def head(with_report, label="example"):
    h = f"{label:38s} {'samples':>7s} {'cert s':>8s} {'tube s':>8s} {'tube/cert':>9s} "
    if with_report:
        h += f"{'report s':>8s} "
    return h + f"{'pieces':>6s}  {'class':10s} goal"


def row(name, task, best, out, cap, with_report):
    n = len(discretize_path(task))
    c, t = best["cert"], best["tube"]
    if c == INF and t == INF:
        ratio = "?"
    elif t == INF:
        ratio = f">{cap / c:.1f}" if c > 0 else "?"
    elif c == INF:
        ratio = f"<{t / cap:.2f}"
    else:
        ratio = f"{t / c:.2f}" if c > 0 else "inf"
    tb = out["tube"]
    if tb is None and with_report and out.get("report") is not None:
        tb = out["report"].tube
    s = f"{name:38s} {n:7d} {fmt_s(c, cap):>8s} {fmt_s(t, cap):>8s} {ratio:>9s} "
    if with_report:
        s += f"{fmt_s(best['report'], cap):>8s} "
    pieces = "-" if tb is None else str(len(tb.pieces))
    cls = "-" if out["cert"] is None else out["cert"].path_class
    return s + f"{pieces:>6s}  {cls:10s} {goal_text(tb)}"


def median_text(ts, cap):
    if not ts:
        return "-"
    m = statistics.median(ts)  # inf sorts last: a capped time counts as more than the cap
    return f">{cap:g}" if m == INF else f"{m:.3f}"


def examples(args):
    files = sorted((ROOT / "examples").glob("*.toml"))
    if args.only:
        files = [f for f in files if any(fnmatch.fnmatch(f.name, g) or fnmatch.fnmatch(f.stem, g)
                                         for g in args.only)]
    print("bundled examples")
    print(head(args.with_report))
    ratios = []
    for f in files:
        name = str(f.relative_to(ROOT))
        try:
            task = load_task(f)
        except PathvalError as e:  # an invalid or unsupported task file
            print(f"{name}: skipped ({e})")
            continue
        print(f"{name}", file=sys.stderr, flush=True)
        best, out = measure(f.stem, task, variants_of(task, args.with_report), args.repeats,
                            args.max_seconds, args.warm)
        print(row(name, task, best, out, args.max_seconds, args.with_report), flush=True)
        if best["cert"] < INF and best["tube"] < INF:
            ratios.append(best["tube"] / best["cert"])
    if ratios:
        print(f"tube/cert over {len(ratios)} uncapped examples: max {max(ratios):.2f}, "
              f"median {statistics.median(ratios):.2f}")


def _canonical_module():
    path = ROOT / "tools" / "canonical_tasks.py"
    spec = importlib.util.spec_from_file_location("canonical_tasks_bench", path)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def canonical(args):
    ct = _canonical_module()
    fams = [f.strip() for f in args.families.split(",") if f.strip()] if args.families else list(ct.FAMILIES)
    for f in fams:
        if f not in ct.FAMILIES:
            raise SystemExit(f"unknown family {f!r} (one of {', '.join(ct.FAMILIES)})")
    seeds = [int(s) for s in args.seeds.split(",") if s.strip()]
    print(f"generated canonical tasks (tools/canonical_tasks.py; seeds {','.join(map(str, seeds))}, "
          f"{args.per_family} per family; no physics judge)")
    print(head(args.with_report, "task"))
    per_family: dict[str, list[tuple[float, float]]] = {f: [] for f in fams}
    for seed in seeds:
        for fam in fams:
            for i in range(args.per_family):
                d, _meta = ct.generate(seed, fam, i)
                task = parse_task(d, source=f"{d['name']}.toml")
                name = f"{d['name']} (seed {seed})"
                print(name, file=sys.stderr, flush=True)
                best, out = measure(d["name"], task, variants_of(task, args.with_report),
                                    args.repeats, args.max_seconds, args.warm)
                print(row(name, task, best, out, args.max_seconds, args.with_report), flush=True)
                per_family[fam].append((best["tube"], best["cert"]))
    print()
    print(f"{'family':12s} {'tasks':>5s} {'median tube s':>13s} {'median cert s':>13s} {'max tube s':>10s}")
    allt, allc = [], []
    for fam, ts in per_family.items():
        tt, cc = [t for t, _ in ts], [c for _, c in ts]
        allt += tt
        allc += cc
        print(f"{fam:12s} {len(ts):5d} {median_text(tt, args.max_seconds):>13s} "
              f"{median_text(cc, args.max_seconds):>13s} {fmt_s(max(tt), args.max_seconds):>10s}")
    print(f"{'all':12s} {len(allt):5d} {median_text(allt, args.max_seconds):>13s} "
          f"{median_text(allc, args.max_seconds):>13s} {fmt_s(max(allt), args.max_seconds):>10s}")


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--clock", choices=("cpu", "wall"), default="cpu",
                    help="time with the process's CPU time (default) or the wall clock")
    ap.add_argument("--max-seconds", type=float, default=60.0,
                    help="cap on one timed call, in seconds of the clock (0: no cap)")
    ap.add_argument("--only", action="append", metavar="GLOB",
                    help="only the examples whose file name or stem matches GLOB (repeatable)")
    ap.add_argument("--with-report", action="store_true",
                    help="also time evaluate_path(task, tube=True)")
    ap.add_argument("--warm", action="store_true",
                    help="keep the per-task caches between timed calls")
    ap.add_argument("--per-family", type=int, default=1, help="canonical tasks per family")
    ap.add_argument("--seeds", default="1", help="comma-separated seeds of the canonical tasks")
    ap.add_argument("--families", default=None, help="comma-separated canonical families (default: all)")
    ap.add_argument("--no-examples", action="store_true", help="skip the bundled examples")
    ap.add_argument("--no-canonical", action="store_true", help="skip the generated canonical tasks")
    args = ap.parse_args(argv)
    if args.clock == "cpu":
        CLOCK[0], TIMER[:] = time.process_time, [signal.ITIMER_PROF, signal.SIGPROF]
    else:
        CLOCK[0], TIMER[:] = time.perf_counter, [signal.ITIMER_REAL, signal.SIGALRM]
    cap = f"cap {args.max_seconds:g} s per call" if args.max_seconds > 0 else "no cap"
    print(f"{args.clock} time, best of {args.repeats} interleaved repeats, "
          f"{'warm caches' if args.warm else 'cold (caches emptied before every call)'}, {cap}; "
          "cert = evaluate_path(task), tube = reachable_tube(task)"
          + (", report = evaluate_path(task, tube=True)" if args.with_report else "")
          + "; goal = the tube proves every realization ends in the goal region")
    if not args.no_examples:
        print()
        examples(args)
    if not args.no_canonical:
        print()
        canonical(args)


if __name__ == "__main__":
    main()
