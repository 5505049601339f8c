"""Benchmark of the filtered orient2d: certified batch vs raw float64 vs exact only.

Run ``python bench/kernel.py [--n N] [--repeats R] [--exact-sample M]``. Not a test: it
prints timings (best of R interleaved repeats) and ratios, the stage counts, and checks
that on the near-degenerate grid every certified answer equals the exact one.

* raw: numpy float64 ``(qx-px)*(ry-py) - (qy-py)*(rx-px)`` on the same arrays (no
  guarantee), and the same followed by ``np.sign(...).astype(int8)`` (the same output
  type as the certified function).
* certified: ``exactgeo.orient2d_many`` (float stage vectorised, undecided rows to the
  ball and exact stages).
* exact only: ``orient2d_many`` with the float and ball stages disabled, timed on a
  subsample of M rows and scaled to n per element (stated in the output).
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from exactgeo.predicates import (  # noqa: E402
    StageCounts,
    ball_filter_disabled,
    float_filter_disabled,
    orient2d_many,
)
from exactgeo.numbers import Q  # noqa: E402


def raw_det(P, Qa, R):
    px, py = P[:, 0], P[:, 1]
    qx, qy = Qa[:, 0], Qa[:, 1]
    rx, ry = R[:, 0], R[:, 1]
    return (qx - px) * (ry - py) - (qy - py) * (rx - px)


def raw_sign(P, Qa, R):
    return np.sign(raw_det(P, Qa, R)).astype(np.int8)


def certified(P, Qa, R, stats=None):
    return orient2d_many(P, Qa, R, stats=stats)


def exact_only(P, Qa, R, stats=None):
    with float_filter_disabled(), ball_filter_disabled():
        return orient2d_many(P, Qa, R, stats=stats)


def best_times(fns, repeats):
    """Interleaved repeats: round i runs every fn once; returns the best time of each."""
    best = [float("inf")] * len(fns)
    for _ in range(repeats):
        for j, fn in enumerate(fns):
            t0 = time.perf_counter()
            fn()
            best[j] = min(best[j], time.perf_counter() - t0)
    return best


def kettner_grid(k=256):
    """p = (0.5 + i*ulp, 0.5 + j*ulp), q = (12, 12), r = (24, 24), i, j < k (Kettner et al.)."""
    ulp = 2.0**-53  # spacing of doubles in [0.5, 1)
    i, j = np.meshgrid(np.arange(k), np.arange(k), indexing="ij")
    P = np.column_stack([0.5 + i.ravel() * ulp, 0.5 + j.ravel() * ulp])
    n = len(P)
    return P, np.tile([12.0, 12.0], (n, 1)), np.tile([24.0, 24.0], (n, 1))


def exact_reference(P, Qa, R):
    out = np.empty(len(P), dtype=np.int8)
    for i in range(len(P)):
        px, py = Q(float(P[i, 0])), Q(float(P[i, 1]))
        v = (Q(float(Qa[i, 0])) - px) * (Q(float(R[i, 1])) - py) - (Q(float(Qa[i, 1])) - py) * (
            Q(float(R[i, 0])) - px
        )
        out[i] = (v > 0) - (v < 0)
    return out


def report(label, P, Qa, R, repeats, m_exact, targets=True):
    n = len(P)
    st = StageCounts()
    certified(P, Qa, R, stats=st)  # warm-up and counts
    m = min(m_exact, n)
    sub = (P[:m], Qa[:m], R[:m])
    t_raw, t_raws, t_cert, t_ex_sub = best_times(
        [
            lambda: raw_det(P, Qa, R),
            lambda: raw_sign(P, Qa, R),
            lambda: certified(P, Qa, R),
            lambda: exact_only(*sub),
        ],
        repeats,
    )
    t_ex = t_ex_sub / m * n
    print(f"\n== {label}: n = {n}")
    print(f"  raw numpy float64 det : {t_raw * 1e3:10.2f} ms   ({t_raw / n * 1e9:8.1f} ns/pt)")
    print(f"  raw det + sign to int8 : {t_raws * 1e3:10.2f} ms   ({t_raws / n * 1e9:8.1f} ns/pt)")
    print(f"  certified orient2d_many: {t_cert * 1e3:10.2f} ms   ({t_cert / n * 1e9:8.1f} ns/pt)")
    print(
        f"  exact-only path        : {t_ex * 1e3:10.2f} ms   ({t_ex / n * 1e9:8.1f} ns/pt)"
        f"   [timed on the first {m} rows, scaled per element]"
    )
    tgt = (lambda t: f"   (target >= {t})") if targets else (lambda t: "")
    print(f"  certified speed / raw det speed : {t_raw / t_cert:6.2f}{tgt(0.5)}")
    print(f"  certified speed / raw sign speed: {t_raws / t_cert:6.2f}")
    print(f"  certified speed / exact speed   : {t_ex / t_cert:8.1f}{tgt(20)}")
    print(f"  stage counts (certified run)    : {st.as_dict()}   total = {st.total}")
    return st


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--n", type=int, default=10**6, help="number of random point triples")
    ap.add_argument("--repeats", type=int, default=5, help="interleaved repeats (best taken)")
    ap.add_argument("--exact-sample", type=int, default=20000, help="rows timed on the exact-only path")
    ap.add_argument("--grid", type=int, default=256, help="side of the near-degenerate grid")
    args = ap.parse_args(argv)

    rng = np.random.default_rng(20240601)
    n = args.n
    P, Qa, R = rng.random((n, 2)), rng.random((n, 2)), rng.random((n, 2))
    print(f"numpy {np.__version__}; best of {args.repeats} interleaved repeats")
    report("uniform random points in [0,1)^2", P, Qa, R, args.repeats, args.exact_sample)

    G = kettner_grid(args.grid)
    report(
        f"near-degenerate grid {args.grid}x{args.grid} (Kettner et al.: p = (0.5,0.5) + (i,j) ulp, q = (12,12), r = (24,24))",
        *G,
        max(1, args.repeats // 2),
        args.exact_sample,
        targets=False,
    )
    got = certified(*G)
    ref = exact_reference(*G)
    raw_sign = np.sign(raw_det(*G)).astype(np.int8)
    agree = int((got == ref).sum())
    print(f"  certified == exact on the grid: {agree} / {len(ref)}")
    print(f"  raw float sign == exact on the grid: {int((raw_sign == ref).sum())} / {len(ref)}"
          f"   (zero {int((ref == 0).sum())}, positive {int((ref > 0).sum())}, negative {int((ref < 0).sum())} exactly)")
    return 0 if agree == len(ref) else 1


if __name__ == "__main__":
    sys.exit(main())
