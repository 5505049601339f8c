"""Valid tasks near every singular boundary of the mechanics: ``verify`` and ``explain``
must answer 0 or 1 (a verdict), never 2 (bad input) or 3 (internal failure).

Issue 17. Each generated task is valid (the loader accepts it) and sits near a boundary
where an enclosure may contain a singular point:

* ``ill-posed``: friction near ``mu* = (L² + dx²) / |dx dy|``, where the contact becomes
  ill-posed (``mu |<N,T>| = <N,N>``), as a point or an interval straddling mu*;
* ``tangent``: commands with ``n_c = N·v`` zero or nearly (``vy = -dx omega``);
* ``short-edge``: a contact on an object edge of length 1e-4 .. 1e-9 (the normal of a
  near-zero-length edge), with a tolerance below half its length or none;
* ``mu-zero`` / ``mu-large``: friction 0, and 10 .. 10^6;
* ``L``: ``b_theta = b`` and ``b_theta >> b`` (L² up to 10^8), and ``b_theta << b``.

Three templates give the contacts: a block on a spike (object edge on obstacle vertex,
the task of issue 17), a triangle on a floor (object vertex on obstacle edge), and a
chisel whose short bottom edge rests on a spike. Configurations touch or nearly touch.

Oracle (soundness, independent of the box splitting): at orientation 0 every nominal
quantity is rational, so for each contact that ``explain`` labels k >= 0 with certainty,
the exact one-contact solution at the nominal realization (``pathval.contacts.mechanics`` on
exact rationals, both ends of the friction interval) must give k as well. A certified
label that disagrees is reported as unsound.

Usage::

    python tools/singular_tasks.py [--count 2000] [--seed 17] [--keep DIR]

Runs every task in-process through :func:`pathval.cli.main` (``verify --format json``
and ``explain --format json``) and prints the counts. Exit status 0 when every run
answered 0 or 1 and the oracle found nothing; 1 otherwise. The test suite runs a small
deterministic slice (``tests/pathval/evaluation/test_singular_boundaries.py``).
"""

from __future__ import annotations

import argparse
import contextlib
import io
import json
import random
import sys
import tempfile
import time
from collections import Counter
from fractions import Fraction as F
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
if str(ROOT) not in sys.path:
    sys.path.insert(0, str(ROOT))

from pathval.cli import main  # noqa: E402

__all__ = ["generate", "run_case", "run_many", "nominal_label"]


def _s(x) -> str:
    x = F(x)
    return str(x.numerator) if x.denominator == 1 else f"{x.numerator}/{x.denominator}"


def _pick(rng, xs):
    return xs[rng.randrange(len(xs))]


_DELTAS = [F(0), F(1, 10**12), F(-1, 10**12), F(1, 10**6), F(-1, 10**6), F(1, 1000),
           F(-1, 1000), F(1, 10), F(-1, 10)]
_L2 = [F(1), F(1), F(100), F(10**4), F(10**8), F(1, 100)]
_B = [F(1), F(3), F(1, 7)]


def _uncertainty(rng):
    kind = _pick(rng, ["none", "tiny", "moderate", "rotational"])
    if kind == "none":
        return kind, {}, F(0), F(0)
    if kind == "tiny":
        e = F(1, 10**9)
        return kind, {"gripper": {"x": _s(e), "y": _s(e), "theta": _s(e)},
                      "force_sensor": {"force": _s(e), "torque": _s(e)}}, e, e
    if kind == "moderate":
        return kind, {"gripper": {"x": "0.03", "y": "0.03", "theta": "0.003"},
                      "object_in_gripper": {"x": "0.02", "y": "0.02", "theta": "0.002"},
                      "force_sensor": {"force": "0.5", "torque": "2"}}, F(1, 100), F(1, 100)
    return kind, {"gripper": {"x": "0", "y": "0", "theta": "0.01"},
                  "force_sensor": {"force": "0", "torque": "0"}}, F(0), F(0)


def _friction(rng, mu_star):
    kind = _pick(rng, ["ill-posed", "ill-posed", "ill-interval", "mu-zero", "mu-large",
                       "moderate"])
    if kind == "ill-posed":
        mu = mu_star * (1 + _pick(rng, _DELTAS))
        return kind, _s(mu)
    if kind == "ill-interval":
        d = abs(_pick(rng, _DELTAS[1:]))
        return kind, [_s(mu_star * (1 - d)), _s(mu_star * (1 + d))]
    if kind == "mu-zero":
        return kind, "0"
    if kind == "mu-large":
        return kind, _s(_pick(rng, [F(10), F(1000), F(10**6)]))
    return kind, _s(_pick(rng, [F(1, 5), F(1, 2), F(1)]))


def _command(rng, dx):
    """A command near the tangent (n_c = vy + dx omega = 0 for the normal (0, 1)), or
    pressing, pulling, rotating."""
    kind = _pick(rng, ["tangent", "tangent", "near-tangent", "press", "pull", "rotate",
                       "random"])
    s = _pick(rng, [F(1, 100), F(1, 10), F(1, 2)])
    w = _pick(rng, [F(0), F(1, 100), F(-1, 100), F(1, 1000)])
    vx = s * _pick(rng, [1, -1, F(1, 3)])
    if kind == "tangent":
        vy = -dx * w
    elif kind == "near-tangent":
        vy = -dx * w + _pick(rng, [F(1, 10**9), F(-1, 10**9), F(1, 10**4), F(-1, 10**4)])
    elif kind == "press":
        vy = -s
    elif kind == "pull":
        vy = s
    elif kind == "rotate":
        vx, vy = F(0), F(0)
        w = w or F(1, 100)
    else:
        vx = F(rng.randint(-100, 100), 100)
        vy = F(rng.randint(-100, 100), 100)
        w = F(rng.randint(-10, 10), 1000)
    return kind, (vx, vy, w)


def _step(rng, k, v, L2):
    """A step giving at most 1, 3 or 8 samples per segment: the path's length in the
    damping metric is at most (k + 1)(|vx| + |vy| + L |omega|), L <= ceil(sqrt(L2))."""
    import math

    L_up = math.isqrt(int(L2.numerator) // int(L2.denominator)) + 1
    bound = (k + 1) * (abs(v[0]) + abs(v[1]) + L_up * abs(v[2]))
    return max(bound, F(1, 1000)) / _pick(rng, [1, 3, 8])


def generate(seed: int, index: int):
    """Case ``index`` of the stream ``seed``: ``(task dict, at, velocity, meta)``, exact
    strings throughout. Deterministic."""
    rng = random.Random(seed * 1_000_003 + index)
    template = _pick(rng, ["spike", "floor", "short-edge", "issue17"])
    L2 = _pick(rng, _L2)
    b = _pick(rng, _B)
    theta = _pick(rng, [F(0), F(0), F(1, 1000), F(1, 20), F(1, 2)])
    gap = _pick(rng, [F(0), F(0), F(1, 10**9), F(-1, 10**9), F(1, 10**4), F(1, 100)])
    ukind, unc, tol_obj, tol_obs = _uncertainty(rng)
    if template == "issue17":  # the task of issue 17, friction and damping varied
        ukind = "moderate"
        unc = {"gripper": {"x": "0.03", "y": "0.03", "theta": "0.003"},
               "object_in_gripper": {"x": "0.02", "y": "0.02", "theta": "0.002"},
               "force_sensor": {"force": "0.5", "torque": "2"}}
        tol_obj = tol_obs = F(1, 100)
        w, h = F(4), F(3)
        obj = [(-w, -h), (w, -h), (w, h), (-w, h)]
        obs = {"name": "spike", "vertices": [(-6, -6), (6, -6), (0, 0)],
               "placement": {"x": "0.02", "y": "0.02", "theta": "0.001",
                             "origin": ["0", "0"]}}
        theta = _pick(rng, [F(1, 20), F(1, 50), F(0)])
        x0 = _pick(rng, [F(-264931, 100000), F(-3), F(-2), F(-1, 2)])
        r = (x0, h + _pick(rng, [F(-1, 100), F(0), F(1, 100), F(3, 100)]))
        d = (-x0, -h)
    elif template == "spike":
        w, h = F(4), F(3)
        obj = [(-w, -h), (w, -h), (w, h), (-w, h)]
        obs = {"name": "spike", "vertices": [(-6, -6), (6, -6), (0, 0)]}
        x0 = _pick(rng, [F(-13, 4), F(1, 2), F(3), F(-1, 1000)])
        r = (x0, h + gap)
        d = (-x0, -h)
    elif template == "floor":
        px, py = _pick(rng, [(F(3), F(-2)), (F(-1, 2), F(-5)), (F(1, 1000), F(-1))])
        w = abs(px) + 2
        obj = [(px, py), (w, F(2)), (-w, F(2))]
        obs = {"name": "floor", "vertices": [(-50, -5), (50, -5), (50, 0), (-50, 0)]}
        x0 = F(rng.randint(-10, 10))
        r = (x0, -py + gap)
        d = (px, py)
    else:  # short-edge chisel; the reference point is offset from the short edge
        e = _pick(rng, [F(1, 10**4), F(1, 10**6), F(1, 10**9)])
        h, w, off = F(2), F(3), _pick(rng, [F(0), F(1), F(-5, 2)])
        obj = [(-w + off, 0), (-e + off, -h), (e + off, -h), (w + off, 0), (w + off, 3),
               (-w + off, 3)]
        obs = {"name": "spike", "vertices": [(-6, -6), (6, -6), (0, 0)]}
        x0 = -off + _pick(rng, [F(0), e / 2, -e])
        r = (x0, h + gap)
        d = (-x0, -h)
        tol_obj = _pick(rng, [F(0), e / 4])
        tol_obs = min(tol_obs, F(1, 100))
    dx, dy = d
    mu_star = (L2 + dx * dx) / abs(dx * dy) if dx != 0 and dy != 0 else F(1)
    fkind, friction = _friction(rng, mu_star)
    ckind, v = _command(rng, dx)
    k = _pick(rng, [0, 2, 5])  # the path approaches the configuration in k steps of v
    task = {
        "name": f"singular-{seed}-{index}",
        "object": {"vertices": [[_s(x), _s(y)] for x, y in obj], "tolerance": _s(tol_obj)},
        "obstacle": [{"name": obs["name"], "vertices": [[_s(x), _s(y)] for x, y in obs["vertices"]],
                      "tolerance": _s(tol_obs)}],
        "uncertainty": unc,
        "control": {"damping": {"b": _s(b), "b_theta": _s(b * L2)}, "friction": friction},
        "path": {"configurations": [[_s(r[0] - k * v[0]), _s(r[1] - k * v[1]), _s(theta - k * v[2])],
                                    [_s(r[0] + v[0]), _s(r[1] + v[1]), _s(theta + v[2])]],
                 "step": _s(_step(rng, k, v, L2))},
    }
    if "placement" in obs:
        task["obstacle"][0]["placement"] = obs["placement"]
    elif not tol_obs and not unc.get("gripper"):
        task["obstacle"][0]["placement"] = {"x": "0", "y": "0", "theta": "0"}
    at = (r[0], r[1], theta)
    meta = {"template": template, "L2": _s(L2), "friction": fkind, "command": ckind,
            "uncertainty": ukind, "theta0": theta == 0}
    return task, at, v, meta


# ------------------------------------------------------------------ exact nominal oracle


def nominal_label(task_dict, at, v, contact: dict, mu) -> int | None:
    """The region label of ``contact`` at the nominal realization (no uncertainty,
    friction ``mu``) for configuration ``at`` with orientation 0, computed exactly with
    :mod:`pathval.contacts.mechanics` on rationals; None when the nominal realization is not in
    this contact (a gap, or the contact point off the edge): a certified label is only a
    claim about realizations in which the contact occurs."""
    from flint import fmpq

    from pathval.contacts.mechanics import contact_forms, region_label

    def q(x):
        return fmpq(F(x).numerator, F(x).denominator)

    obj = [(q(x), q(y)) for x, y in task_dict["object"]["vertices"]]
    obs = [(q(x), q(y)) for x, y in task_dict["obstacle"][0]["vertices"]]
    rx, ry = q(at[0]), q(at[1])
    i, j = contact["object_feature"], contact["obstacle_feature"]
    if contact["kind"] == "vertex-edge":
        P = obj[i]
        A, B = obs[j], obs[(j + 1) % len(obs)]
        d = P
        nu = (B[1] - A[1], -(B[0] - A[0]))  # outward normal of the obstacle edge
        e = (B[0] - A[0], B[1] - A[1])
        rel = (P[0] + rx - A[0], P[1] + ry - A[1])
        t = (rel[0] * e[0] + rel[1] * e[1]) / (e[0] * e[0] + e[1] * e[1])
        if e[0] * rel[1] - e[1] * rel[0] != 0 or not 0 <= t <= 1:
            return None
    else:
        U, V = obj[i], obj[(i + 1) % len(obj)]
        W = obs[j]
        a = (V[0] - U[0], V[1] - U[1])
        M = ((U[0] + V[0]) / 2, (U[1] + V[1]) / 2)
        Wb = (W[0] - rx - M[0], W[1] - ry - M[1])
        lam = (Wb[0] * a[0] + Wb[1] * a[1]) / (a[0] * a[0] + a[1] * a[1])
        if abs(lam) > fmpq(1, 2) or a[0] * Wb[1] - a[1] * Wb[0] != 0:
            return None
        d = (M[0] + lam * a[0], M[1] + lam * a[1])
        nu = (-a[1], a[0])  # inward normal of the object edge
    damp = task_dict["control"]["damping"]
    f = contact_forms(d, nu, tuple(q(x) for x in v), q(damp["b"]), q(damp["b_theta"]))
    return region_label(f, q(mu))


# ------------------------------------------------------------------ running


def _call(argv):
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        try:
            code = main(argv)
        except BaseException as e:  # noqa: BLE001 -- a crash is what we count
            code = f"raised {type(e).__name__}: {e}"
    return code, out.getvalue(), err.getvalue()


def run_case(seed: int, index: int, directory: Path) -> dict:
    """Run verify and explain on case ``index``; the outcome as a dict (``ok`` False on
    any exit code other than 0/1, on a crash or on an oracle disagreement)."""
    t0 = time.perf_counter()
    task, at, v, meta = generate(seed, index)
    path = directory / f"case-{seed}-{index}.json"
    path.write_text(json.dumps(task))
    res = {"index": index, "meta": meta, "path": str(path), "problems": []}
    code, out, err = _call(["verify", str(path), "--format", "json"])
    res["verify"] = code
    if code not in (0, 1):
        res["problems"].append(f"verify exit {code}: {err.strip()[-300:]}")
    code, out, err = _call(["explain", str(path), f"--at={','.join(_s(x) for x in at)}",
                            f"--velocity={','.join(_s(x) for x in v)}", "--format", "json"])
    res["explain"] = code
    if code not in (0, 1):
        res["problems"].append(f"explain exit {code}: {err.strip()[-300:]}")
    elif meta["theta0"]:
        fr = task["control"]["friction"]
        mus = fr if isinstance(fr, list) else [fr]
        for c in json.loads(out)["contacts"]:
            if c["region"] < 0:
                continue
            res["certain_labels"] = res.get("certain_labels", 0) + 1
            for mu in mus:
                k = nominal_label(task, at, v, c, mu)
                if k is not None:
                    res["oracle_checks"] = res.get("oracle_checks", 0) + 1
                if k is not None and k != c["region"]:
                    res["problems"].append(
                        f"UNSOUND: certified region {c['region']} but the nominal "
                        f"realization (mu = {mu}) gives {k} for {c['kind']} "
                        f"{c['object_feature']}/{c['obstacle_feature']}")
    res["ok"] = not res["problems"]
    res["seconds"] = time.perf_counter() - t0
    return res


def run_many(count: int, seed: int, directory: Path, progress=None, first: int = 0) -> list[dict]:
    out = []
    for i in range(first, first + count):
        out.append(run_case(seed, i, directory))
        if progress:
            progress(len(out), count)
    return out


def _main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--count", type=int, default=2000)
    ap.add_argument("--seed", type=int, default=17)
    ap.add_argument("--first", type=int, default=0, help="index of the first case (shards)")
    ap.add_argument("--keep", type=Path, default=None,
                    help="directory for the generated task files (default: a temporary one)")
    a = ap.parse_args(argv)
    t0 = time.perf_counter()
    with tempfile.TemporaryDirectory() as tmp:
        d = a.keep or Path(tmp)
        d.mkdir(parents=True, exist_ok=True)

        def prog(k, n):
            if k % 100 == 0:
                print(f"  {k}/{n} ({time.perf_counter() - t0:.0f} s)", file=sys.stderr)

        results = run_many(a.count, a.seed, d, prog, first=a.first)
        bad = [r for r in results if not r["ok"]]
        codes = Counter((r["verify"], r["explain"]) for r in results)
        kinds = Counter()
        for r in results:
            for k in ("template", "friction", "command", "uncertainty"):
                kinds[f"{k}={r['meta'][k]}"] += 1
            kinds[f"L2={r['meta']['L2']}"] += 1
        labels = sum(r.get("certain_labels", 0) for r in results)
        checks = sum(r.get("oracle_checks", 0) for r in results)
        print(f"{len(results)} valid tasks near singular boundaries, seed {a.seed}, cases "
              f"{a.first}..{a.first + a.count - 1}, {time.perf_counter() - t0:.0f} s")
        print("exit codes (verify, explain):", dict(sorted(codes.items(), key=str)))
        print("cases by kind:", ", ".join(f"{k} {v}" for k, v in sorted(kinds.items())))
        print(f"certain region labels at orientation 0: {labels}; checked against the exact "
              f"nominal oracle (nominal realization in contact): {checks}")
        print(f"runs exiting 2 or 3 or crashing, or unsound: {len(bad)}")
        for r in bad[:20]:
            print("  case", r["index"], r["meta"], r["problems"])
            if a.keep is None:
                print("   ", json.dumps(generate(a.seed, r["index"])[0]))
        t_slow = sorted(results, key=lambda r: -r.get("seconds", 0))[:3]
        print("slowest cases:", [(r["index"], round(r.get("seconds", 0), 1)) for r in t_slow])
    return 0 if not bad else 1


if __name__ == "__main__":
    sys.exit(_main())
