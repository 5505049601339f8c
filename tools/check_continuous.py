"""Independent check of the continuous verdicts (issue 10): no piece of path certified
FREE lets some realization of the uncertainty touch an obstacle anywhere on it.

For generated tasks built to hide contacts between samples (thin walls and pins crossed
with a large step, long rotating bars passing pins, corners cut by a segment), the script
runs ``pathval.report.path_report.evaluate_path`` (the code under test) and then, for every piece the
report classifies FREE, walks the piece densely (equally spaced parameters plus a local
search for the closest approach) with sampled and adversarial realizations of sources
(a)-(d) (every vertex within its tolerance disc, the pose errors within their boxes,
composed as ``c ∘ δc ∘ δd``, ``docs/model.md``) and measures the separation of the realized
convex polygons (separating-axis test). The oracle shares no code with pathval: the
geometry is numpy float64 for the search and 50-digit mpmath for every verdict (a
configuration counts as touching only when the mpmath separation is <= 1e-40; a float
separation below 1e-6 is always re-checked in mpmath).

A FREE piece promises (``docs/model.md``) that at every configuration of it, for every
realization, the object is clear of every obstacle *or* touches only through basic
contacts that the report lists for the piece with region 0 (the command breaks them: the
paper's rule). So a touch is a violation unless every vertex the overlap pushes inside the
other body (an object vertex inside the obstacle, an obstacle vertex inside the object) is
the vertex of such a listed broken contact (an edge crossing without a vertex inside is
always a violation), and a configuration where even the realization pushed away from the
obstacle overlaps it (every realization overlaps there, as far as the oracle can tell) is a
violation whatever contacts are listed.

Usage::

    python tools/check_continuous.py [--tasks 2000] [--seed 1] [--first 0] [--break MODE]

Task i is generated from the seed pair (seed, i), so runs over disjoint index ranges
(``--first``) add up; tasks the loader refuses (a generated polygon it cannot prove
simple under its tolerance) are skipped and not counted.

``--break starts`` evaluates every piece at its start configuration only (the bug of a
checker that looks at the samples); ``--break union`` explains a nominal overlap on a
piece by every pair that may touch somewhere on it (a bug this check found). Both must make
the check fail. Exit status 0 when no violation is found.
"""

from __future__ import annotations

import argparse
import math
import sys
import time
from pathlib import Path

import mpmath
import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from pathval.report.path_report import evaluate_path  # noqa: E402  (the code under test)
from pathval.task.loader import parse_task  # noqa: E402  (the input)

mpmath.mp.dps = 50

KINDS = ("wall", "pin", "bar", "corner")


# --------------------------------------------------------------------------- generation
def _s(x: float) -> str:
    return f"{x:.6f}"


def _rect(cx, cy, hw, hh, ang=0.0):
    c, s = math.cos(ang), math.sin(ang)
    pts = [(-hw, -hh), (hw, -hh), (hw, hh), (-hw, hh)]
    return [[_s(cx + c * x - s * y), _s(cy + s * x + c * y)] for x, y in pts]


def _unc(rng, scale=1.0):
    def pose():
        return {"x": _s(rng.uniform(0, 0.15) * scale), "y": _s(rng.uniform(0, 0.15) * scale),
                "theta": _s(rng.uniform(0, 0.003))}
    return {"gripper": pose(), "object_in_gripper": pose()}


def _obstacle(rng, name, vertices):
    ob = {"name": name, "vertices": vertices, "tolerance": _s(rng.uniform(0, 0.03))}
    if rng.random() < 0.7:
        ob["placement"] = {"x": _s(rng.uniform(0, 0.1)), "y": _s(rng.uniform(0, 0.1)),
                           "theta": _s(rng.uniform(0, 0.002))}
    return ob


def generate(rng, kind) -> dict:
    """One task dict of the given kind (convex object and obstacles)."""
    if kind == "wall":
        hw, hh = rng.uniform(1, 6), rng.uniform(1, 6)
        th = rng.uniform(0.2, 3)
        ang = rng.uniform(-0.4, 0.4)
        x_off = rng.uniform(-1, 1) * (hw + 60) if rng.random() < 0.5 else rng.uniform(-hw, hw)
        wall = _rect(0, 0, 50, th / 2, ang)
        # cross it, or pass along its end
        y0, y1 = -rng.uniform(hh + th, 30), rng.uniform(hh + th, 30)
        path = [[_s(x_off), _s(y0), _s(rng.uniform(-0.3, 0.3))],
                [_s(x_off + rng.uniform(-5, 5)), _s(y1), _s(rng.uniform(-0.3, 0.3))]]
        obj = _rect(0, 0, hw, hh)
        obs = [_obstacle(rng, "wall", wall)]
        step = _s(rng.uniform(3, 40))
        bt = _s(rng.uniform(1, 100))
    elif kind == "pin":
        hw, hh = rng.uniform(0.5, 5), rng.uniform(0.5, 5)
        obj = _rect(0, 0, hw, hh)
        L = rng.uniform(10, 60)
        path = [[_s(-L / 2), "0", "0"], [_s(L / 2), _s(rng.uniform(-3, 3)), _s(rng.uniform(-0.5, 0.5))]]
        obs = []
        for k in range(rng.integers(1, 4)):
            px = rng.uniform(-L / 2, L / 2)
            py = rng.uniform(-1.5, 1.5) * (hh + 1)
            r = rng.uniform(0.03, 0.6)
            obs.append(_obstacle(rng, f"pin{k}", _rect(px, py, r, r, rng.uniform(0, 1))))
        step = _s(rng.uniform(2, 30))
        bt = _s(rng.uniform(1, 50))
    elif kind == "bar":
        half = rng.uniform(25, 200)
        thick = rng.uniform(0.05, 1.5)
        obj = _rect(0, 0, half, thick)
        rot = rng.uniform(0.02, 0.4) * rng.choice([-1, 1])
        path = [["0", "0", "0"], [_s(rng.uniform(-1, 1)), _s(rng.uniform(-1, 1)), _s(rot)]]
        obs = []
        for k in range(rng.integers(1, 4)):
            rad = rng.uniform(0.3, 1.05) * half
            a = rng.uniform(0, 1) * rot
            side = rng.choice([-1, 1])
            r = rng.uniform(0.02, 0.4)
            obs.append(_obstacle(rng, f"pin{k}", _rect(side * rad * math.cos(a),
                                                       side * rad * math.sin(a), r, r, 0.3)))
        step = _s(rng.uniform(0.02, 2))
        bt = _s(rng.uniform(1, 400))
    else:  # corner
        hw, hh = rng.uniform(0.5, 4), rng.uniform(0.5, 4)
        obj = _rect(0, 0, hw, hh)
        block = [["0", "-20"], ["20", "-20"], ["20", "0"], ["0", "0"]]
        off = rng.uniform(-2, 4)
        a = rng.uniform(0.3, 1.3)
        d = (hw + hh) * 0.8 + off  # distance of the segment's line from the corner
        nx, ny = -math.sin(a), math.cos(a)  # left normal of the direction (cos a, -sin a)
        mx, my = d * nx, d * ny
        Ls = rng.uniform(8, 30)
        dx, dy = math.cos(a), -math.sin(a)
        path = [[_s(mx - dx * Ls - 3), _s(my - dy * Ls), "0"],
                [_s(mx + dx * Ls * 0.2), _s(my + dy * Ls * 0.2), _s(rng.uniform(-0.3, 0.3))]]
        obs = [_obstacle(rng, "block", block)]
        step = _s(rng.uniform(3, 40))
        bt = _s(rng.uniform(1, 50))
    return {"name": kind, "object": {"vertices": obj, "tolerance": _s(rng.uniform(0, 0.02))},
            "obstacle": obs, "uncertainty": _unc(rng),
            "control": {"damping": {"b": "1", "b_theta": bt}, "friction": "0.3"},
            "path": {"configurations": path, "step": step}}


# --------------------------------------------------------------------------- the oracle
def _f(q):
    return int(q.p) / int(q.q)


def _m(q):
    return mpmath.mpf(int(q.p)) / int(q.q)


class Oracle:
    """The realized geometry of one task in float64 (search) or mpmath (verdicts)."""

    def __init__(self, task):
        self.task = task
        o = task.object
        self.obj = np.array([[_f(x), _f(y)] for x, y in o.vertices])
        self.eo = _f(o.tolerance)
        u = task.uncertainty
        self.gc = (_f(u.gripper.x), _f(u.gripper.y), _f(u.gripper.theta))
        self.gd = (_f(u.object_in_gripper.x), _f(u.object_in_gripper.y),
                   _f(u.object_in_gripper.theta))
        self.obs = []
        for ob in task.obstacles:
            self.obs.append((np.array([[_f(x), _f(y)] for x, y in ob.vertices]), _f(ob.tolerance),
                             (_f(ob.placement.x), _f(ob.placement.y), _f(ob.placement.theta)),
                             (_f(ob.origin[0]), _f(ob.origin[1]))))

    def far(self, s0, s1, k) -> bool:
        """Can obstacle k certainly not be reached on the piece s0 -> s1? The nominal
        separation at the midpoint exceeds the most any point of either body can move:
        half the piece's motion plus every uncertainty displacement (float, with a
        generous margin; only an oracle shortcut)."""
        zero = ((0, 0, 0), (0, 0, 0), np.zeros_like(self.obj), (0, 0, 0),
                np.zeros_like(self.obs[k][0]))
        mid = tuple((a + b) / 2 for a, b in zip(s0, s1))
        sep = separation(*self.polygons(mid, k, zero))
        rho = float(np.max(np.hypot(self.obj[:, 0], self.obj[:, 1])))
        d = np.subtract(s1, s0)
        move = 0.5 * (math.hypot(d[0], d[1]) + (rho + 1) * abs(d[2]))
        u_obj = (math.hypot(self.gc[0], self.gc[1]) + math.hypot(self.gd[0], self.gd[1])
                 + (rho + 1) * (self.gc[2] + self.gd[2]) + self.eo)
        V, eO, (px, py, pth), org = self.obs[k]
        r_obs = float(np.max(np.hypot(V[:, 0] - org[0], V[:, 1] - org[1])))
        u_obs = math.hypot(px, py) + r_obs * pth + eO
        return sep > 1.5 * (move + u_obj + u_obs) + 1e-3

    def realizations(self, q, k, rng, n_random=4, away=False):
        """Realizations as tuples (δc, δd, object vertex displacements, obstacle placement,
        obstacle vertex displacements) for configuration q and obstacle k: adversarial ones
        (everything pushed toward the other body, rotation errors at their extremes or 0)
        and random ones."""
        V, eO, (px, py, pth), _ = self.obs[k]
        x, y, th = q
        R = np.array([[math.cos(th), -math.sin(th)], [math.sin(th), math.cos(th)]])
        cen_o = np.array([x, y]) + R @ self.obj.mean(axis=0)
        u = V.mean(axis=0) - cen_o
        nu = np.linalg.norm(u)
        u = u / nu if nu > 0 else np.array([1.0, 0.0])
        if away:
            # against the axis of least overlap of the nominal bodies (separating-axis)
            zero = ((0, 0, 0), (0, 0, 0), np.zeros_like(self.obj), (0, 0, 0), np.zeros_like(V))
            _, dir_a = separation(*self.polygons(q, k, zero), axis=True)
            u = np.array(dir_a, dtype=float)  # the object moves along u
        ub = R.T @ u
        out = []
        for sc in (-1, 0, 1):
            for sd in (-1, 0, 1):
                for so in (-1, 1):
                    dc = (self.gc[0] * np.sign(ub[0]), self.gc[1] * np.sign(ub[1]), sc * self.gc[2])
                    dd = (self.gd[0] * np.sign(ub[0]), self.gd[1] * np.sign(ub[1]), sd * self.gd[2])
                    eo = np.tile(ub * self.eo, (len(self.obj), 1))
                    pl = (-px * np.sign(u[0]), -py * np.sign(u[1]), so * pth)
                    eov = np.tile(-u * eO, (len(V), 1))
                    out.append((dc, dd, eo, pl, eov))
        for _ in range(n_random):
            dc = tuple(rng.uniform(-b, b) for b in self.gc)
            dd = tuple(rng.uniform(-b, b) for b in self.gd)
            eo = _disc(rng, len(self.obj), self.eo)
            pl = (rng.uniform(-px, px), rng.uniform(-py, py), rng.uniform(-pth, pth))
            eov = _disc(rng, len(V), eO)
            out.append((dc, dd, eo, pl, eov))
        return out

    def polygons(self, q, k, real, mp=False):
        """The realized object and obstacle k at configuration q (float or mpmath)."""
        dc, dd, eo, pl, eov = real
        V, _, _, org = self.obs[k]
        if mp:
            cos, sin, num = mpmath.cos, mpmath.sin, mpmath.mpf
        else:
            cos, sin, num = math.cos, math.sin, float
        x, y, th = (num(v) for v in q)

        def rot(a, p):
            return (cos(a) * p[0] - sin(a) * p[1], sin(a) * p[0] + cos(a) * p[1])

        A = []
        for (vx, vy), (ex, ey) in zip(self.obj, eo):
            p = (num(vx) + num(ex), num(vy) + num(ey))
            p = rot(num(dd[2]), p)
            p = (p[0] + num(dd[0]), p[1] + num(dd[1]))
            p = rot(num(dc[2]), p)
            p = (p[0] + num(dc[0]), p[1] + num(dc[1]))
            p = rot(th, p)
            A.append((p[0] + x, p[1] + y))
        B = []
        for (vx, vy), (ex, ey) in zip(V, eov):
            p = (num(vx) + num(ex) - num(org[0]), num(vy) + num(ey) - num(org[1]))
            p = rot(num(pl[2]), p)
            B.append((p[0] + num(org[0]) + num(pl[0]), p[1] + num(org[1]) + num(pl[1])))
        return A, B


def _disc(rng, n, r):
    a = rng.uniform(0, 2 * math.pi, n)
    rr = r * np.sqrt(rng.uniform(0, 1, n))
    return np.stack([rr * np.cos(a), rr * np.sin(a)], axis=1)


def separation(A, B, mp=False, axis=False):
    """Separating-axis separation of two convex CCW polygons: > 0 apart (a lower bound on
    their distance), <= 0 touching or overlapping. ``axis``: also the unit direction in
    which moving A increases the separation fastest along the best axis."""
    sq = mpmath.sqrt if mp else math.sqrt
    best, best_dir = None, None
    for sgn, (P, Q) in ((-1, (A, B)), (1, (B, A))):
        n = len(P)
        for i in range(n):
            ax, ay = P[i]
            bx, by = P[(i + 1) % n]
            nx, ny = by - ay, ax - bx  # outward normal of a CCW polygon
            ln = sq(nx * nx + ny * ny)
            nx, ny = nx / ln, ny / ln
            d = min((qx - ax) * nx + (qy - ay) * ny for qx, qy in Q)
            if best is None or d > best:
                best, best_dir = d, (sgn * nx, sgn * ny)
    return (best, best_dir) if axis else best


def _inside(P, q):
    n = len(P)
    return all((P[(i + 1) % n][0] - P[i][0]) * (q[1] - P[i][1])
               - (P[(i + 1) % n][1] - P[i][1]) * (q[0] - P[i][0]) > 0 for i in range(n))


def _nearest_edge(P, q):
    n = len(P)
    best, arg = None, None
    for i in range(n):
        (ax, ay), (bx, by) = P[i], P[(i + 1) % n]
        ln = math.hypot(bx - ax, by - ay)
        d = abs((bx - ax) * (q[1] - ay) - (by - ay) * (q[0] - ax)) / ln
        if best is None or d < best:
            best, arg = d, i
    return arg


def touching_pairs(A, B, name):
    """The vertices that an overlap of the realized object A and obstacle B (float)
    pushes inside the other body: ("object", i) for object vertex i inside B,
    ("obstacle", name, j) for obstacle vertex j inside A. None when the overlap has no
    vertex inside (edges crossing only)."""
    out = set()
    for i, q in enumerate(A):
        if _inside(B, q):
            out.add(("object", i))
    for j, q in enumerate(B):
        if _inside(A, q):
            out.add(("obstacle", name, j))
    return out or None


def contact_vertex(c):
    """The vertex of a basic contact as :func:`touching_pairs` names it."""
    if c.kind == "vertex-edge":
        return ("object", c.object_feature)
    return ("obstacle", c.obstacle, c.obstacle_feature)


def overlapped_everywhere(orc, p, dense=33):
    """Is there a configuration of piece ``p`` where even the realization pushed *away*
    from an obstacle (every translation, tolerance and placement error against the
    direction to it; rotation errors at both extremes and zero) overlaps it, in 50-digit
    arithmetic? Then, as far as the oracle can tell, every realization overlaps there:
    the configuration is colliding, whatever contacts the report lists. Returns the
    configuration and the separation, or None."""
    s0, s1 = np.array([_f(v) for v in p.start]), np.array([_f(v) for v in p.end])
    for k in range(len(orc.obs)):
        if orc.far(tuple(s0), tuple(s1), k):
            continue
        for ti in np.linspace(0, 1, dense):
            q = tuple(s0 + (s1 - s0) * ti)
            best = max(separation(*orc.polygons(q, k, real))
                       for real in orc.realizations(q, k, None, n_random=0, away=True))
            if best < -1e-9:
                t = mpmath.mpf(ti)
                qm = tuple(_m(a) + (_m(b) - _m(a)) * t for a, b in zip(p.start, p.end))
                real = max(orc.realizations(q, k, None, n_random=0, away=True),
                           key=lambda r: separation(*orc.polygons(q, k, r)))
                d = separation(*orc.polygons(qm, k, real, mp=True), mp=True)
                if d < 0:
                    return qm, d
    return None


def check_piece(orc, p, rng, dense=33):
    """The smallest separation found on piece ``p`` (float search, mpmath verdict):
    (separation, configuration) of the worst case, mpmath whenever the float value is
    below 1e-6."""
    s0, s1 = np.array([_f(v) for v in p.start]), np.array([_f(v) for v in p.end])
    worst = (math.inf, None, None, None)
    for k in range(len(orc.obs)):
        mid = (s0 + s1) / 2
        if orc.far(tuple(s0), tuple(s1), k):
            continue
        reals = orc.realizations(tuple(mid), k, rng)
        for ti in np.linspace(0, 1, dense):
            q = tuple(s0 + (s1 - s0) * ti)
            for real in orc.realizations(q, k, rng, n_random=1)[:18] + reals[18:]:
                d = separation(*orc.polygons(q, k, real))
                if d < worst[0]:
                    worst = (d, ti, k, real)
    d, ti, k, real = worst
    if ti is None:
        return math.inf, None, None
    # local search for the closest approach on the worst realization
    lo, hi = max(0.0, ti - 1 / (dense - 1)), min(1.0, ti + 1 / (dense - 1))
    for _ in range(40):
        a, b = lo + (hi - lo) / 3, hi - (hi - lo) / 3
        da = separation(*orc.polygons(tuple(s0 + (s1 - s0) * a), k, real))
        db = separation(*orc.polygons(tuple(s0 + (s1 - s0) * b), k, real))
        if da < db:
            hi = b
        else:
            lo = a
    tb = (lo + hi) / 2
    db = separation(*orc.polygons(tuple(s0 + (s1 - s0) * tb), k, real))
    if db < d:
        d, ti = db, tb
    if d < 1e-6:
        # the verdict in 50-digit arithmetic, at the exact configuration of the piece
        t = mpmath.mpf(ti)
        q = tuple(_m(a) + (_m(b) - _m(a)) * t for a, b in zip(p.start, p.end))
        d = separation(*orc.polygons(q, k, real, mp=True), mp=True)
        pairs = touching_pairs(*orc.polygons(tuple(float(x) for x in q), k, real),
                               orc.task.obstacles[k].name)
        return d, q, pairs
    return d, tuple(s0 + (s1 - s0) * ti), None


# --------------------------------------------------------------------------- breaking
def _break(mode):
    """Break the code under test on purpose (the check must then fail)."""
    from pathval.contacts import collision
    from pathval.contacts import scene

    if mode == "starts":
        orig = scene.Samples.__init__

        def init(self, cls, samples, start=0, ends=None):
            orig(self, cls, samples, start, None)
            self.c_end = [None] * self.S

        scene.Samples.__init__ = init
    elif mode == "union":
        import pathval.contacts.identification as ident

        def touchable(td, ch, s, pairs):
            return {ct for ct, _ in pairs}  # the union over the piece (the bug)

        ident.touchable_on_piece = touchable


def run(n_tasks, seed, dense=33, quiet=False, first=0):
    rng = np.random.default_rng(seed)
    stats = {k: 0 for k in ("tasks", "pieces", "free", "free_broken", "near", "touch_broken",
                            "violations", "samples_free", "hidden")}
    per_kind = {k: 0 for k in KINDS}
    violations = []
    t0 = time.time()
    for i in range(first, first + n_tasks):
        kind = KINDS[i % len(KINDS)]
        d = generate(np.random.default_rng([seed, i]), kind)
        try:
            task = parse_task(d, f"generated[{i}]")
        except Exception:  # a generated polygon the loader refuses: skip it
            continue
        rep = evaluate_path(task)
        samp = evaluate_path(task, continuous=False)
        stats["tasks"] += 1
        per_kind[kind] += 1
        stats["samples_free"] += samp.path_class == "free"
        stats["hidden"] += samp.path_class == "free" and rep.path_class != "free"
        orc = Oracle(task)
        for p in rep.segments:
            stats["pieces"] += 1
            if p.cls != "free":
                continue
            stats["free"] += 1
            broken = {contact_vertex(c.contact) for c in p.result.contacts
                      if c.region.label == 0}
            stats["free_broken"] += bool(broken)
            sep, q, pairs = check_piece(orc, p.piece, rng, dense)
            if sep < 1:
                stats["near"] += 1
            touches = sep <= mpmath.mpf("1e-40")
            inside = overlapped_everywhere(orc, p.piece, dense) if touches else None
            if inside is not None:
                stats["violations"] += 1
                violations.append((i, kind, p.piece, inside[0], inside[1], d))
                if not quiet:
                    print(f"VIOLATION task {i} ({kind}): free piece {p.piece.start} -> "
                          f"{p.piece.end}: every realization tried overlaps at {inside[0]}",
                          flush=True)
                continue
            if touches and broken and pairs is not None and pairs <= broken:
                # the paper's rule: a configuration whose only contacts are broken by the
                # command is free; the touch is one of them (reported, region 0)
                stats["touch_broken"] += 1
                touches = False
            if touches:
                stats["violations"] += 1
                violations.append((i, kind, p.piece, q, sep, d))
                if not quiet:
                    print(f"VIOLATION task {i} ({kind}): free piece {p.piece.start} -> "
                          f"{p.piece.end} touches at {q}: separation {mpmath.nstr(sep, 8)}",
                          flush=True)
        if not quiet and (i + 1 - first) % 100 == 0:
            print(f"{i + 1} tasks, {time.time() - t0:.0f} s: {stats}", flush=True)
    stats["seconds"] = round(time.time() - t0, 1)
    return stats, per_kind, violations


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--tasks", type=int, default=2000)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--dense", type=int, default=33)
    ap.add_argument("--first", type=int, default=0, help="index of the first generated task")
    ap.add_argument("--break", dest="brk", choices=("none", "starts", "union"),
                    default="none")
    a = ap.parse_args(argv)
    if a.brk != "none":
        _break(a.brk)
    stats, per_kind, violations = run(a.tasks, a.seed, a.dense, first=a.first)
    print("tasks per kind:", per_kind)
    print("result:", stats)
    return 1 if violations else 0


if __name__ == "__main__":
    sys.exit(main())
