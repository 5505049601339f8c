"""Distinguishability from the sensed configuration and force (issue 11).

d is TRUE for two or more compatible contacts only when no two of them can occur in one
realization and their sensed force domains, widened by the sensor bound e, are disjoint
(docs/model.md, "Distinguishability (d)"). Checked here against independent exact
oracles written from the specification, on pegs lowered into chamfered holes (two
obstacles, one chamfer contact on each side):

* **co-occurrence**: exact realizations (rational rotations, vertex displacements in
  their discs, placements and pose errors in subsets of their boxes) are searched for
  one where both contacts of a pair touch (a 2x2 exact solve for the object's
  translation); found, d must be FALSE;
* **sensed force**: exact realizations of each contact alone (the gap closed exactly
  along the normal) give the exact one-contact damping reaction (mode enumeration with
  exact solves, written from docs/mechanics, not from the code); it must lie in the
  code's enclosure, and where d is TRUE the reactions of two contacts must differ by more
  than 2e in some component (no sensed wrench within e of both);
* **monotone in e**: a better sensor (smaller e) never turns a TRUE d into FALSE, and
  never a GUARDED sample into an AMBIGUOUS one.

What would make these fail: a d that is TRUE for two contacts that some realization
makes touch together, or whose reactions come within 2e; a reaction enclosure missing an
exact reaction; a co-occurrence certificate or force test that depends on e the wrong
way.
"""

from __future__ import annotations

import os
import random
from fractions import Fraction as F

import numpy as np
import pytest

from exactgeo import ExactIntervals, Q
from pathval.contacts.enclosures import contact_enclosures
from pathval.contacts.forces import reaction_enclosures
from pathval.contacts.scene import Samples, params_of, scene_data
from pathval.contacts.identification import identify_block
from pathval.evaluation.evaluate import evaluate_samples
from pathval.task.loader import parse_task

#: exact realizations per configuration (PATHVAL_THOROUGH=1: 400)
ROUNDS = 400 if os.environ.get("PATHVAL_THOROUGH") else 20


def peg_task(half_width, force, *, gx="0.4", b="1", friction="0.2"):
    """A 10 wide peg over a hole of half-width ``half_width`` with 45° chamfers of depth
    3 (the shape of examples/peg_in_hole_ambiguous.toml)."""
    h = Q(half_width)
    top = h + 3
    return parse_task({
        "name": "peg",
        "object": {"vertices": [[-5, 0], [5, 0], [5, 40], [-5, 40]], "tolerance": "0.02"},
        "obstacle": [
            {"name": "left", "vertices": [[-40, -20], [str(-h), -20], [str(-h), -3],
                                          [str(-top), 0], [-40, 0]],
             "tolerance": "0.02", "placement": {"x": "0.05", "y": "0.05", "theta": "0.001"}},
            {"name": "right", "vertices": [[str(h), -20], [40, -20], [40, 0], [str(top), 0],
                                           [str(h), -3]],
             "tolerance": "0.02", "placement": {"x": "0.05", "y": "0.05", "theta": "0.001"}},
        ],
        "uncertainty": {"gripper": {"x": gx, "y": "0.05", "theta": "0.001"},
                        "object_in_gripper": {"x": "0.05", "y": "0.05", "theta": "0.001"},
                        "force_sensor": {"force": str(force), "torque": str(force)}},
        "control": {"damping": {"b": b, "b_theta": "400"}, "friction": friction},
        "path": {"configurations": [[0, 1, 0], [0, -1, 0]], "step": "0.1"},
    })


def _cases():
    """(task, samples) of pegs whose corners may touch both chamfers: the chamfer
    half-width at depth y below the top is half_width + 3 − y."""
    out = []
    for hw in ("5.5", "5.3"):
        for e in ("0", "0.01"):
            task = peg_task(hw, e, gx="1")
            smp = []
            for x in ("0", "0.1", "-0.2"):
                for dy in ("-2.5", "-2.6", "-2.7", "-2.75"):
                    y = Q(dy) + (Q(hw) - Q("5.5"))
                    smp.append(((Q(x), y, Q(0)), (Q(0), Q("-0.05"), Q(0))))
            out.append((task, smp))
    # a hole narrower than the peg: at y = −2.8 the corners touch both chamfers at once
    # (the two contacts act together in some realizations, their forces still differ)
    task = peg_task("4.8", "0", gx="1")
    out.append((task, [((Q(x), Q(y), Q(0)), (Q(0), Q("-0.05"), Q(0)))
                       for x in ("0", "0.1") for y in ("-2.75", "-2.8", "-2.85")]))
    return out


# ---------------------------------------------------------------- exact oracles
def rot(t):
    return ((1 - t * t) / (1 + t * t), 2 * t / (1 + t * t))


def apply(cs, p):
    c, s = cs
    return (c * p[0] - s * p[1], s * p[0] + c * p[1])


def cross(a, b):
    return a[0] * b[1] - a[1] * b[0]


def dot(a, b):
    return a[0] * b[0] + a[1] * b[1]


def sub(a, b):
    return (a[0] - b[0], a[1] - b[1])


def add(a, b):
    return (a[0] + b[0], a[1] + b[1])


def frac(q):
    return F(int(q.p), int(q.q))


def rand_unit(rng):
    return F(rng.randint(-1000, 1000), 1000)


def rand_disc(rng, r):
    while True:
        x, y = rand_unit(rng), rand_unit(rng)
        if x * x + y * y <= 1:
            return (x * r, y * r)


def realization(task, rng):
    """An exact realization, except the object's world translation δt (solved for):
    θ_c = 0 and θ_d = ψ (so any δt in the box (x_c + x_d, y_c + y_d) is realizable)."""
    u = task.uncertainty
    th = frac(u.object_in_gripper.theta)
    psi = rot(rand_unit(rng) * th / 2)  # |2 atan t| <= 2|t| <= θ_d
    tol = frac(task.object.tolerance)
    eo = [rand_disc(rng, tol) for _ in task.object.vertices]
    obs = {}
    for ob in task.obstacles:
        pl = ob.placement
        phi = rot(rand_unit(rng) * frac(pl.theta) / 2)
        s = (rand_unit(rng) * frac(pl.x), rand_unit(rng) * frac(pl.y))
        o = (frac(ob.origin[0]), frac(ob.origin[1]))
        verts = []
        for p in ob.vertices:
            e = rand_disc(rng, frac(ob.tolerance))
            q = apply(phi, sub(add((frac(p[0]), frac(p[1])), e), o))
            verts.append(add(add(q, o), s))
        obs[ob.name] = verts
    box = (frac(u.gripper.x + u.object_in_gripper.x), frac(u.gripper.y + u.object_in_gripper.y))
    return psi, eo, obs, box


def object_world(task, c, psi, eo, dt):
    """Object vertices in the world at configuration c (θ = 0) and translation error dt."""
    cx, cy = frac(c[0]), frac(c[1])
    return [add((cx + dt[0], cy + dt[1]), apply(psi, add((frac(p[0]), frac(p[1])), e)))
            for p, e in zip(task.object.vertices, eo)]


def contact_line(task, ct, c, psi, eo, obs):
    """The gap of contact ``ct`` as an affine function of δt: (g0, grad) with
    gap(δt) = g0 + grad·δt (gap = 0 on the contact line), and a function telling
    whether the contact point is within its edge at δt, its point and normal."""
    poly = obs[ct.obstacle]
    n, m = len(task.object.vertices), len(poly)

    def geom(dt):
        P = object_world(task, c, psi, eo, dt)
        if ct.kind == "vertex-edge":
            U0, U1 = poly[ct.obstacle_feature], poly[(ct.obstacle_feature + 1) % m]
            A = sub(U1, U0)
            pt = P[ct.object_feature]
            gap = cross(A, sub(pt, U0))
            along = dot(sub(pt, U0), A)
            nu = (A[1], -A[0])  # outward normal of the obstacle edge: acts on the object
        else:
            P0, P1 = P[ct.object_feature], P[(ct.object_feature + 1) % n]
            A = sub(P1, P0)
            pt = poly[ct.obstacle_feature]
            gap = cross(A, sub(pt, P0))
            along = dot(sub(pt, P0), A)
            nu = (-A[1], A[0])  # inward normal of the object edge
        return gap, 0 <= along <= dot(A, A), pt, nu

    g0 = geom((F(0), F(0)))[0]
    gx = geom((F(1), F(0)))[0] - g0
    gy = geom((F(0), F(1)))[0] - g0
    return g0, (gx, gy), geom


def exact_reaction(task, c, v, pt, nu, dt, mu):
    """The reaction wrench of the one-contact damping solution, exactly (None when not
    exactly one mode is valid). r = c + δt (θ = 0)."""
    ctl = task.control
    b, bt = frac(ctl.b), frac(ctl.b_theta)
    r = (frac(c[0]) + dt[0], frac(c[1]) + dt[1])
    d = sub(pt, r)
    t = (nu[1], -nu[0])
    N = (nu[0], nu[1], cross(d, nu))
    T = (t[0], t[1], cross(d, t))
    Ainv = (1 / b, 1 / b, 1 / bt)
    vc = tuple(frac(Q(x)) for x in v)

    def ip(x, y):
        return sum(x[i] * Ainv[i] * y[i] for i in range(3))

    def vel(w):
        return tuple(vc[i] + Ainv[i] * w[i] for i in range(3))

    g = tuple(vc[i] / Ainv[i] for i in range(3))
    nAg, tAg = ip(N, g), ip(T, g)
    valid = []
    if nAg >= 0:
        valid.append((0, 0, 0))
    a11, a12, a22 = ip(N, N), ip(N, T), ip(T, T)
    det = a11 * a22 - a12 * a12
    if det != 0:
        fn = (-nAg * a22 + tAg * a12) / det
        ft = (-tAg * a11 + nAg * a12) / det
        if fn >= 0 and abs(ft) <= mu * fn:
            valid.append(tuple(fn * N[i] + ft * T[i] for i in range(3)))
    for sigma in (1, -1):
        D = tuple(N[i] - sigma * mu * T[i] for i in range(3))
        den = ip(N, D)
        if den == 0:
            continue
        fn = -nAg / den
        w = tuple(fn * D[i] for i in range(3))
        vv = vel(w)
        if fn >= 0 and sigma * sum(T[i] * vv[i] for i in range(3)) > 0:
            valid.append(w)
    return valid[0] if len(valid) == 1 else None


def _identify(task, smp):
    td = scene_data(task, ExactIntervals)
    ch = Samples(ExactIntervals, smp)
    return td, ch, identify_block(td, ch)


def _enclosed(iv, x):
    return iv is not None and Q(iv.lo) <= Q(x.numerator) / Q(x.denominator) <= Q(iv.hi)


@pytest.mark.slow
def test_d_against_exact_co_occurrence_and_reactions():
    rng = random.Random(2026)
    told = pooled = found_together = inside = 0
    for task, smp in _cases():
        e = frac(task.uncertainty.force_sensor.force)
        mu = frac(task.control.mu_lo)
        td, ch, res = _identify(task, smp)
        for s, r in enumerate(res):
            S = r.ident.contacts
            if len(S) < 2:
                continue
            c, v = smp[s]
            told += r.ident.distinguishable
            its = tuple(np.array([it[i] for _, it in r.pairs]) for i in range(4))
            z = np.zeros(len(r.pairs), dtype=np.int64)
            params = params_of(ExactIntervals, [td.tree_of[o].bounds(1) for o in its[2]])
            G = contact_enclosures(td, ch.poses(z + s), its, params, need="all")
            W, known = reaction_enclosures(td, G, ch.velocities(z + s))
            reactions = {ct: [] for ct in S}
            for _ in range(ROUNDS):
                psi, eo, obs, box = realization(task, rng)
                lines = {ct: contact_line(task, ct, c, psi, eo, obs) for ct in S}
                # one contact alone: a random δt_y (or δt_x), the other component solved
                # so that the gap is exactly zero
                for k, ct in enumerate(S):
                    g0, (gx, gy), geom = lines[ct]
                    if rng.random() < 0.5 and gx != 0:
                        ty = rand_unit(rng) * box[1]
                        dt = (-(g0 + gy * ty) / gx, ty)
                    elif gy != 0:
                        tx = rand_unit(rng) * box[0]
                        dt = (tx, -(g0 + gx * tx) / gy)
                    else:
                        continue
                    if abs(dt[0]) > box[0] or abs(dt[1]) > box[1]:
                        continue
                    gap, within, pt, nu = geom(dt)
                    assert gap == 0
                    if not within:
                        continue
                    w = exact_reaction(task, c, v, pt, nu, dt, mu)
                    if w is None:
                        continue
                    if known[k]:
                        assert all(_enclosed(W[i].interval_at(k), w[i]) for i in range(3)), \
                            (ct, w)
                        inside += 1
                    reactions[ct].append(w)
                # two contacts together: solve both lines for δt
                for i in range(len(S)):
                    for j in range(i + 1, len(S)):
                        (g0a, (ax, ay), geoma), (g0b, (bx, by), geomb) = lines[S[i]], lines[S[j]]
                        det = ax * by - ay * bx
                        if det == 0:
                            continue
                        dt = ((-g0a * by + g0b * ay) / det, (-g0b * ax + g0a * bx) / det)
                        if abs(dt[0]) > box[0] or abs(dt[1]) > box[1]:
                            continue
                        if geoma(dt)[1] and geomb(dt)[1]:
                            found_together += 1
                            assert not r.ident.distinguishable, (S[i], S[j], c)
            if r.ident.distinguishable:
                for i in range(len(S)):
                    for j in range(i + 1, len(S)):
                        for wa in reactions[S[i]]:
                            for wb in reactions[S[j]]:
                                assert any(abs(wa[k] - wb[k]) > 2 * e for k in range(3))
                                pooled += 1
    # the test has power: some d TRUE, some exact reactions checked, some co-occurrences
    assert told > 0 and pooled > 0 and inside > 0 and found_together > 0, \
        (told, pooled, inside, found_together)


def _classes_and_d(task, smp):
    rs = evaluate_samples(task, smp)
    return [r.cls for r in rs], [r.distinguishable for r in rs]


@pytest.mark.slow
@pytest.mark.parametrize("hw", ["5.5", "5.3"])
def test_a_better_sensor_never_makes_a_verdict_less_certain(hw):
    """e1 < e2: d(e2) TRUE implies d(e1) TRUE, and no sample is GUARDED at e2 but
    AMBIGUOUS at e1; the sweep also shows e has an effect (d changes with e)."""
    smp = [((Q(x), Q(dy) + Q(hw) - Q("5.5"), Q(0)), (Q(0), Q("-0.05"), Q(0)))
           for x in ("0", "0.1") for dy in ("-2.5", "-2.7")]
    sweep = ["0", "0.001", "0.005", "0.01", "0.02", "0.05", "1", "50"]
    runs = [_classes_and_d(peg_task(hw, e, gx="1"), smp) for e in sweep]
    for k in range(len(sweep) - 1):
        (c1, d1), (c2, d2) = runs[k], runs[k + 1]
        for s in range(len(smp)):
            assert not (d2[s] and not d1[s]), (sweep[k], sweep[k + 1], s)
            assert not (c2[s] == "guarded" and c1[s] == "ambiguous"), (sweep[k], s)
    assert runs[0][1] != runs[-1][1]  # the sensor bound matters somewhere
