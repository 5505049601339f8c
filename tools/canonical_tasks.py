"""Canonical planar assembly primitives, judged by physics, beside pathval's verdict
(issues 23, 24, 26: the measuring instrument).

**Generator.** :func:`generate(seed, family, index)` gives one task of a family as a
pathval task dict (every number an exact decimal string) and its *sidecar* metadata (the
goal region and what the task is meant to do). The task dict states its goal region too,
as the loader's ``[goal] tolerance = {x, y, theta}`` (each bound rounded up to 6
significant digits); the sidecar keeps it as the floats the judge reads. Deterministic in
``(seed, family, index)``: ``numpy.random.default_rng([seed, family number, index])``.
Families (``docs/canonical.md``):

* ``chamfer``: a peg lowered into a blind hole with 45-degree chamfers, offset so that a
  lower corner may land on a chamfer and follow it in, seated on the bottom;
* ``chamferless``: a peg lowered into a chamferless through hole: even indices straight
  (the uncertainty may exceed the clearance: those land on the top face), odd indices
  tilted and commanded to tilt further (Whitney's two-point contact), with friction below
  or above Whitney's jamming threshold ``mu* = F l / (2 M)`` for the command;
* ``press``: a block pressed onto a floor: flat and flush, floor tilted with the block
  flush to it, or the block tilted (one corner lands first);
* ``corner``: a block pushed into the corner of a floor and a wall (diagonally, floor
  first, wall first);
* ``wall``: a block slid up a wall while commanded into it: flush face, flush with an
  orientation error, or tilted (one corner);
* ``slot``: a block pushed sideways into a slot with clearance, centred or pressed onto
  the slot's lower face;
* ``step``: a block slid along a floor, pressed onto it, that climbs a step by a ramp or
  slides off a step and is pressed onto the lower floor.

**Convex parts.** Every obstacle is a convex polygon; a hole, a corner or a step is two
or three convex parts, each with its own placement origin (so pathval does not fuse them
into one rigid part, and they are placed independently in pathval's model as in the
simulator's draws). The simulator cuts a non-convex obstacle into triangles
(``pathval.simulation.engine.triangulate``), and a corner sliding along the polygon can
catch on the triangles' internal edges: with the chamfered hole drawn as one non-convex
polygon, the zero-error realization of ``chamfer-1-5`` wedges 3.1 deep, tilted by
-0.078 rad, at both time steps; drawn as three convex parts, it seats at the bottom, tilted
by -0.005 rad.

The uncertainty of each task is a budget ``U`` (the lateral error that reaches the
contact) split over the gripper (35 %), the grasp (25 %), the placement (25 %) and the
vertex tolerances (the rest); for the clearance families ``U`` is a ratio (0.3 to 3) of the
clearance. Orientation errors (gripper, grasp, placement) are set in about half of the
tasks.

**Goal region** (the issue's ``[goal] tolerance = {x, y, theta}``): bounds on the
deviation of each coordinate of the final configuration of the *object* from where the
zero-error realization ends. Default: the initial domain (the composed gripper-grasp
error box, ``pathval.contacts.features.body_pose_error_bound``), widened by what the
surfaces do to where the part is held: each obstacle's placement error (its rotation at
the distance of the object from its origin), both vertex tolerances, and the engine's
penetration tolerance; theta by the placement's rotation plus what the shape tolerances
and the penetration tolerance turn a face of the object's smaller width. The sidecar also
states an *intended* end (where the part is meant to be: seated, in the hole, in the
corner) with its own tolerance: a task whose zero-error realization does not end there
(a jam, a missed hole) fails physically in every rollout.

**Physics judge** (:func:`judge`): ``R`` rollouts of the damping controller in pymunk,
through pathval's own simulator (``pathval.simulation.sample_realization`` and
``rollout``, time step ``dt`` given to ``default_tolerances``). The first rollouts are
*corners*: every pose bound (gripper, grasp, each obstacle's placement) at one of its two
ends, following the rows of an 8 x 8 Hadamard matrix (vertex errors and friction drawn
as usual); the rest are ``sample_realization`` draws from ``realization_rng(seed, i)``.
A rollout succeeds when it has no penetration beyond the engine's tolerance and the
object's final pose is within the goal tolerance of the zero-error realization's final
pose; the engine's ``jam`` ends the rollout where it stalls, which is then judged by the
same rule (a press held by the floor is where it should be; a jammed insertion is not).
A failing rollout is re-run with half the time step (the simulator's quasi-static check,
``Tolerances.halved``) against the zero-error realization at that step, and counts as a
failure only when it fails there too (``artefacts`` counts the others); when its final
pose moves by more than the goal tolerance between the two, a quarter step decides, and a
pose still moving is *not converged* (counted neither way). The zero-error realization is
run at half the step too: a reference that moves by more than the goal tolerance makes
the task *undecided*. The task
*succeeds physically* when the zero-error realization reaches the intended end and every
rollout succeeds.

**Verdict** (:func:`verdict`): ``pathval.evaluate_path`` (what ``pathval verify --format
json`` runs), with the first sample or piece that is not free or compliant and its reason.
*Unsound*: certified free or compliant while some rollout fails (must be 0).

Usage::

    python tools/canonical_tasks.py --per-family 6 --rollouts 16 --seed 1 --out DIR --jobs 2
        [--families chamfer,press] [--no-verify]

writes ``DIR/tasks/NAME.toml`` (task files ``pathval verify`` reads), ``DIR/tasks/NAME.goal.json``
(the sidecar), ``DIR/results.jsonl`` (one line per task) and ``DIR/table.md``; prints the
table. Exit status 0, or 3 when some task is unsound.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import sys
import time
from decimal import ROUND_CEILING, Decimal

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))

from pathval.task.loader import parse_task  # noqa: E402

FAMILIES = ("chamfer", "chamferless", "press", "corner", "wall", "slot", "step")
CERTIFIED = ("free", "compliant", "guarded")


# ------------------------------------------------------------------ numbers


def dec(x: float, digits: int = 4) -> str:
    """``x`` rounded to ``digits`` decimals, as an exact decimal string ("0.125", "-3")."""
    q = Decimal(int(round(float(x) * 10 ** digits))).scaleb(-digits).normalize()
    s = format(q, "f")
    return "0" if s in ("-0", "") else s


def _pt(p, digits=4):
    return [dec(p[0], digits), dec(p[1], digits)]


def _cfg(c, digits=5):
    return [dec(c[0], digits), dec(c[1], digits), dec(c[2], 6)]


def _rot(p, a, o=(0.0, 0.0)):
    c, s = math.cos(a), math.sin(a)
    x, y = p[0] - o[0], p[1] - o[1]
    return (o[0] + c * x - s * y, o[1] + s * x + c * y)


# ------------------------------------------------------------------ the uncertainty budget


def _uncertainty(rng, U, *, rotation: bool, placement_origin=(0.0, 0.0)):
    """Split the lateral budget ``U`` (module docstring); with ``rotation`` add orientation
    errors (gripper, grasp, placement) of about a milliradian."""
    th_g = float(rng.uniform(0.0005, 0.002)) if rotation else 0.0
    th_d = float(rng.uniform(0.0002, 0.001)) if rotation else 0.0
    th_p = float(rng.uniform(0.0003, 0.001)) if rotation else 0.0
    g = {"x": dec(0.35 * U, 5), "y": dec(0.35 * U, 5), "theta": dec(th_g, 6)}
    d = {"x": dec(0.25 * U, 5), "y": dec(0.25 * U, 5), "theta": dec(th_d, 6)}
    place = {"x": dec(0.25 * U, 5), "y": dec(0.25 * U, 5), "theta": dec(th_p, 6),
             "origin": _pt(placement_origin)}
    tol = dec(0.05 * U, 5)
    return g, d, place, tol


def _ratio(rng, index):
    """The uncertainty-to-clearance ratio of task ``index``: 0.3, 0.6, 1, 2, 3 in turn
    (jittered by up to 10 %)."""
    base = (0.3, 0.6, 1.0, 2.0, 3.0)[index % 5]
    return base * float(rng.uniform(0.9, 1.1))


def _task(name, obj, obstacles, g, d, place, tol, *, b_theta, friction, configs, step,
          force_sensor=("0.5", "5")):
    return {
        "name": name,
        "object": {"vertices": [_pt(v) for v in obj], "tolerance": tol},
        "obstacle": [{"name": ob[0], "vertices": [_pt(v) for v in ob[1]], "tolerance": tol,
                      "placement": dict(place, **({"origin": _pt(ob[2])} if len(ob) > 2 else {}))}
                     for ob in obstacles],
        "uncertainty": {"gripper": g, "object_in_gripper": d,
                        "force_sensor": {"force": force_sensor[0], "torque": force_sensor[1]}},
        "control": {"damping": {"b": "1", "b_theta": dec(b_theta, 2)},
                    "friction": friction if isinstance(friction, str) else list(friction)},
        "path": {"configurations": [_cfg(c) for c in configs], "step": dec(step, 3)},
    }


#: ``--press F``: every press commanded ``F`` times the normal uncertainty into its
#: surface instead of the default (about 1.3 times plus 0.05, so that every realization
#: reaches the surface); ``F < 1`` keeps the nominal path within the uncertainty of it
PRESS = {"factor": None}


def _press_depth(Un, factor, extra):
    if PRESS["factor"] is not None:
        return PRESS["factor"] * Un
    return factor * Un + extra


def _friction(rng, lo, hi, interval=True):
    a = float(rng.uniform(lo, hi))
    if interval and rng.random() < 0.5:
        return [dec(a, 3), dec(a + float(rng.uniform(0.02, 0.1)), 3)]
    return dec(a, 3)


# ------------------------------------------------------------------ the families


def _chamfer(rng, seed, index):
    w = float(rng.uniform(8, 12))
    H = 40.0
    c = float(rng.uniform(0.1, 0.5))
    ch = float(rng.uniform(1.5, 3.0))
    depth = float(rng.uniform(8, 15))
    r = _ratio(rng, index)
    U = r * c
    rotation = index % 2 == 1
    g, d, place, tol = _uncertainty(rng, U, rotation=rotation, placement_origin=(0, 0))
    a = w / 2 + c
    # three convex parts, each placed on its own (module docstring, "Convex parts")
    parts = [("left", [(-40, -depth), (-a, -depth), (-a, -ch), (-a - ch, 0), (-40, 0)], (-a, 0)),
             ("right", [(a, -depth), (40, -depth), (40, 0), (a + ch, 0), (a, -ch)], (a, 0)),
             ("bottom", [(-40, -depth - 15), (40, -depth - 15), (40, -depth), (-40, -depth)],
              (0, -depth))]
    # a lateral offset: the corner lands on a chamfer for the larger ones
    off = float(rng.choice([-1, 1])) * float(rng.uniform(0, c + 0.7 * ch))
    press = _press_depth(0.7 * U, 1.3, 0.05)
    # on a 45-degree chamfer the vertical command loses about as much descent as the
    # chamfer moves the peg sideways (more with friction): command that much further down
    lag = 2.5 * max(0.0, abs(off) + U - c)
    y0 = 1.0 + 2 * U
    configs = [(off, y0, 0.0), (off, -depth - press - lag, 0.0)]
    step = max(0.1, min(0.5, 2 * c))
    task = _task(f"chamfer-{seed}-{index}", [(-w / 2, 0), (w / 2, 0), (w / 2, H), (-w / 2, H)],
                 parts, g, d, place, tol, b_theta=400,
                 friction=_friction(rng, 0.1, 0.5), configs=configs, step=step)
    meta = {"what": f"peg {w:.2f} x 40 into a blind hole with 45-degree chamfers of {ch:.2f}, "
                    f"clearance {c:.3f} per side, depth {depth:.2f}; lowered at offset "
                    f"{off:+.3f}, seated {press:.3f} into the bottom",
            "clearance": c, "ratio": r, "budget": U, "orientation_errors": rotation,
            "intended": [0.0, -depth, 0.0],
            "intended_slack": [c, 0.0, 2 * c / depth]}
    return task, meta


def _chamferless(rng, seed, index):
    w = float(rng.uniform(8, 12))
    H = 40.0
    a_depth = 40.0
    straight = index % 2 == 0
    if straight:
        c = float(rng.uniform(0.1, 0.4))
        r = (0.5, 3.0, 1.0, 2.0)[(index // 2) % 4] * float(rng.uniform(0.9, 1.1))
        U = r * c
        rotation = (index // 2) % 2 == 1
        g, d, place, tol = _uncertainty(rng, U, rotation=rotation)
        off = float(rng.uniform(-0.3, 0.3)) * c
        D = float(rng.uniform(10, 20))
        configs = [(off, 1.0 + 2 * U, 0.0), (off, -D, 0.0)]
        bt = 400.0
        mu = _friction(rng, 0.1, 0.5)
        meta = {"what": f"straight peg {w:.2f} x 40 into a chamferless hole, clearance {c:.3f} "
                        f"per side, uncertainty {r:.2f} x the clearance; down to depth {D:.2f}",
                "clearance": c, "ratio": r, "budget": U, "orientation_errors": rotation,
                "intended": [0.0, -D, 0.0], "intended_slack": [c, 0.0, 2 * c / D]}
    else:
        # Whitney: tilted by th0, commanded to tilt by k per unit of descent; two-point
        # contact at depth l when l (th0 + k l) ~ 2c; jam when mu > mu* = F l / (2 M),
        # F = b v, M = b_theta k v (the command's wrench at r, the peg's bottom centre)
        c = float(rng.uniform(0.08, 0.2))
        D = float(rng.uniform(16, 24))
        l = D / 2
        th0 = float(rng.uniform(0.1, 0.4)) * 2 * c / l
        k = (2 * c / l - th0) / l
        mu_star_target = float(rng.uniform(0.25, 0.4))
        bt = l / (2 * k * mu_star_target)
        bt = float(round(bt))
        mu_star = l / (2 * bt * k)
        jam = (index // 2) % 2 == 0
        mu_val = mu_star * (float(rng.uniform(1.6, 2.5)) if jam else float(rng.uniform(0.2, 0.5)))
        mu = dec(mu_val, 3)
        r = float(rng.uniform(0.2, 0.5))
        U = r * c
        rotation = False
        g, d, place, tol = _uncertainty(rng, U, rotation=False)
        g["theta"] = dec(0.05 * th0, 6)
        x0 = 0.5 * c
        configs = [(x0, 1.0 + 2 * U + w / 2 * th0, th0), (x0, -D, th0 + k * (D + 1 + 2 * U))]
        meta = {"what": f"tilted peg {w:.2f} x 40 (tilt {th0:.4f}, commanded to tilt "
                        f"{k:.2e} rad per unit of descent) into a chamferless hole, clearance "
                        f"{c:.3f}; two-point contact near depth {l:.1f}; friction {mu} "
                        f"{'above' if jam else 'below'} Whitney's threshold {mu_star:.3f}",
                "clearance": c, "ratio": r, "budget": U, "orientation_errors": False,
                "whitney_mu_star": mu_star, "whitney_jam_expected": jam,
                "intended": [x0, -D, None], "intended_slack": [2 * c, 0.0, None]}
    a = w / 2 + c
    hole = [(-40, -a_depth), (-a, -a_depth), (-a, 0), (-40, 0)]
    hole_r = [(a, -a_depth), (40, -a_depth), (40, 0), (a, 0)]
    step = max(0.1, min(0.5, 2 * c))
    task = _task(f"chamferless-{seed}-{index}", [(-w / 2, 0), (w / 2, 0), (w / 2, H), (-w / 2, H)],
                 [("left", hole), ("right", hole_r)], g, d, place, tol, b_theta=bt,
                 friction=mu, configs=configs, step=step)
    return task, meta


def _block(rng, ref="bottom"):
    w = float(rng.uniform(10, 30))
    h = float(rng.uniform(5, 15))
    if ref == "bottom":
        verts = [(-w / 2, 0), (w / 2, 0), (w / 2, h), (-w / 2, h)]
    else:
        verts = [(-w / 2, -h / 2), (w / 2, -h / 2), (w / 2, h / 2), (-w / 2, h / 2)]
    return w, h, verts


def _press(rng, seed, index):
    w, h, verts = _block(rng)
    kind = ("flat", "tilted floor", "tilted block")[index % 3]
    U = float(rng.uniform(0.03, 0.3))
    rotation = index % 2 == 1 or kind == "tilted block"
    g, d, place, tol = _uncertainty(rng, U, rotation=rotation)
    alpha = float(rng.uniform(0.05, 0.3)) * float(rng.choice([-1, 1])) if kind == "tilted floor" else 0.0
    tau = float(rng.uniform(0.01, 0.04)) * float(rng.choice([-1, 1])) if kind == "tilted block" else 0.0
    theta = alpha + tau
    floor = [_rot(p, alpha) for p in [(-60, -20), (60, -20), (60, 0), (-60, 0)]]
    n = (-math.sin(alpha), math.cos(alpha))
    # the lowest point of the block along -n at theta, so the block touches at 'touch'
    cth, sth = math.cos(theta), math.sin(theta)
    reach = max(-(n[0] * (cth * x - sth * y) + n[1] * (sth * x + cth * y)) for x, y in verts)
    th_total = 0.003 if rotation else 0.0
    Un = U + w / 2 * th_total
    press = _press_depth(Un, 1.3, 0.05)
    touch = (reach * n[0], reach * n[1])
    up = 1.0 + 2 * Un
    configs = [(touch[0] + up * n[0], touch[1] + up * n[1], theta),
               (touch[0] - press * n[0], touch[1] - press * n[1], theta)]
    bt = float(rng.choice([100, 400, 1000]))
    task = _task(f"press-{seed}-{index}", verts, [("floor", floor)], g, d, place, tol,
                 b_theta=bt, friction=_friction(rng, 0.2, 0.8), configs=configs, step=0.5)
    meta = {"what": f"block {w:.1f} x {h:.1f} pressed {press:.3f} onto a floor ({kind}: floor "
                    f"angle {alpha:+.3f}, block tilt {tau:+.3f}), uncertainty budget {U:.3f}",
            "clearance": None, "ratio": None, "budget": U, "orientation_errors": rotation,
            "intended": [touch[0], touch[1], None if tau else theta],
            "intended_slack": [None, 0.0, None]}
    return task, meta


def _corner(rng, seed, index):
    w, h, verts = _block(rng)
    kind = ("diagonal", "floor first", "wall first")[index % 3]
    U = float(rng.uniform(0.03, 0.3))
    rotation = index % 2 == 1
    g, d, place, tol = _uncertainty(rng, U, rotation=rotation)
    parts = [("floor", [(0, -20), (60, -20), (60, 0), (0, 0)], (w / 2, 0)),
             ("wall", [(-30, -20), (0, -20), (0, 60), (-30, 60)], (0, h / 2))]
    th_total = 0.003 if rotation else 0.0
    Un = U + max(w, h) * th_total
    p = _press_depth(Un, 1.3, 0.05)
    cx, cy = w / 2, 0.0
    far = float(rng.uniform(3, 8))
    clear = 1.0 + 2 * Un
    if kind == "diagonal":
        configs = [(cx + far, cy + far, 0.0), (cx - p, cy - p, 0.0)]
    elif kind == "floor first":
        configs = [(cx + far, cy + clear, 0.0), (cx + far, cy - p, 0.0), (cx - p, cy - p, 0.0)]
    else:
        configs = [(cx + clear, cy + far, 0.0), (cx - p, cy + far, 0.0), (cx - p, cy - p, 0.0)]
    bt = float(rng.choice([100, 400, 1000]))
    task = _task(f"corner-{seed}-{index}", verts, parts, g, d, place, tol,
                 b_theta=bt, friction=_friction(rng, 0.1, 0.5), configs=configs, step=0.5)
    meta = {"what": f"block {w:.1f} x {h:.1f} pushed into a floor-wall corner ({kind}), "
                    f"pressed {p:.3f} into both, uncertainty budget {U:.3f}",
            "clearance": None, "ratio": None, "budget": U, "orientation_errors": rotation,
            "intended": [cx, cy, 0.0], "intended_slack": [0.0, 0.0, 0.0]}
    return task, meta


def _wall(rng, seed, index):
    w, h, verts = _block(rng, ref="centre")
    kind = ("flush", "tilted", "flush, orientation errors")[index % 3]
    U = float(rng.uniform(0.03, 0.3))
    rotation = kind != "flush"
    g, d, place, tol = _uncertainty(rng, U, rotation=rotation)
    tau = float(rng.uniform(0.02, 0.08)) * float(rng.choice([-1, 1])) if kind == "tilted" else 0.0
    wall = [(-30, -40), (0, -40), (0, 80), (-30, 80)]
    c, s = math.cos(tau), math.sin(tau)
    reach = max(-(c * x - s * y) for x, y in verts)
    th_total = 0.003 if rotation else 0.0
    Un = U + h / 2 * th_total
    press = _press_depth(Un, float(rng.uniform(1.1, 1.5)), 0.03)
    length = float(rng.uniform(10, 30))
    off = 1.0 + 2 * Un
    y0 = -20.0
    configs = [(reach + off, y0 - 4 * off, tau), (reach, y0, tau), (reach - press, y0 + length, tau)]
    bt = float(rng.choice([25, 100, 400]))
    task = _task(f"wall-{seed}-{index}", verts, [("wall", wall)], g, d, place, tol,
                 b_theta=bt, friction=_friction(rng, 0.1, 0.4), configs=configs, step=0.5)
    meta = {"what": f"block {w:.1f} x {h:.1f} slid {length:.1f} up a wall ({kind}: tilt "
                    f"{tau:+.3f}), commanded {press:.3f} into it, uncertainty budget {U:.3f}",
            "clearance": None, "ratio": None, "budget": U, "orientation_errors": rotation,
            "intended": [reach, y0 + length, None], "intended_slack": [0.0, None, None]}
    return task, meta


def _slot(rng, seed, index):
    w, h, verts = _block(rng)
    kind = ("centred", "pressed")[index % 2]
    c = float(rng.uniform(0.1, 0.5))
    r = _ratio(rng, index)
    U = r * c
    rotation = (index // 2) % 2 == 1
    g, d, place, tol = _uncertainty(rng, U, rotation=rotation, placement_origin=(0, 0))
    gap = h + 2 * c
    length = 40.0
    lower = [(0, -20), (length, -20), (length, 0), (0, 0)]
    upper = [(0, gap), (length, gap), (length, gap + 20), (0, gap + 20)]
    x0 = -w / 2 - 2 - 2 * U
    xe = float(rng.uniform(15, 25))
    if kind == "centred":
        configs = [(x0, c, 0.0), (xe, c, 0.0)]
        intended = [xe, c, 0.0]
        slack = [0.0, c, 2 * c / w]
    else:
        p = _press_depth(0.7 * U, 1.3, 0.05)
        # enter centred, then press onto the lower face once inside
        xin = w / 2 + 3.0
        configs = [(x0, c, 0.0), (xin, c, 0.0), (xe, -p, 0.0)]
        intended = [xe, 0.0, 0.0]
        slack = [0.0, 0.0, 0.0]
    bt = float(rng.choice([100, 400]))
    step = max(0.1, min(0.5, 2 * c))
    task = _task(f"slot-{seed}-{index}", verts, [("lower", lower), ("upper", upper)],
                 g, d, place, tol, b_theta=bt, friction=_friction(rng, 0.1, 0.4),
                 configs=configs, step=step)
    meta = {"what": f"block {w:.1f} x {h:.1f} pushed sideways into a slot of height {gap:.3f} "
                    f"(clearance {c:.3f} per side), {kind}, uncertainty {r:.2f} x the clearance",
            "clearance": c, "ratio": r, "budget": U, "orientation_errors": rotation,
            "intended": intended, "intended_slack": slack}
    return task, meta


def _step(rng, seed, index):
    w, h, verts = _block(rng)
    kind = ("climb", "slide off")[index % 2]
    U = float(rng.uniform(0.03, 0.3))
    rotation = (index // 2) % 2 == 1
    g, d, place, tol = _uncertainty(rng, U, rotation=rotation)
    s = float(rng.uniform(1, 4))
    th_total = 0.003 if rotation else 0.0
    Un = U + w / 2 * th_total
    p = _press_depth(Un, 1.3, 0.05)
    x0 = -w / 2 - float(rng.uniform(8, 15))
    clear = 1.0 + 2 * Un
    if kind == "climb":
        rr = s * float(rng.choice([1.0, 2.0]))   # a 45-degree or a gentler ramp
        parts = [("floor", [(-60, -20), (0, -20), (0, 0), (-60, 0)], (-w / 2, 0)),
                 ("step", [(0, -20), (60, -20), (60, s), (rr, s), (0, 0)], (rr / 2, s / 2))]
        xe = rr + w / 2 + float(rng.uniform(2, 6))
        # along the floor, up the ramp (the block's lower-right corner on it), along the top
        # ... and pressed onto the top at the end (a block the ramp lifted comes down)
        configs = [(x0, clear, 0.0), (x0, -p, 0.0), (-w / 2, -p, 0.0),
                   (rr - w / 2, s - p, 0.0), (xe, s - p, 0.0), (xe, s - 2 * p - (0.5 if PRESS['factor'] is None else 0.0), 0.0)]
        intended = [xe, s, 0.0]
        what = f"climbs a step of {s:.2f} by a ramp of run {rr:.2f}"
    else:
        parts = [("upper", [(-60, -20), (0, -20), (0, 0), (-60, 0)], (-w / 2, 0)),
                 ("lower", [(0, -20), (60, -20), (60, -s), (0, -s)], (w / 2, -s))]
        xe = w / 2 + float(rng.uniform(2, 6))
        configs = [(x0, clear, 0.0), (x0, -p, 0.0), (xe, -p, 0.0), (xe, -s - p, 0.0)]
        intended = [xe, -s, 0.0]
        what = f"slides off a step of {s:.2f} and is pressed onto the lower floor"
    bt = float(rng.choice([100, 400]))
    task = _task(f"step-{seed}-{index}", verts, parts, g, d, place, tol,
                 b_theta=bt, friction=_friction(rng, 0.1, 0.4), configs=configs, step=0.5)
    meta = {"what": f"block {w:.1f} x {h:.1f}, pressed {p:.3f} onto the floor, {what}; "
                    f"uncertainty budget {U:.3f}",
            "clearance": None, "ratio": None, "budget": U, "orientation_errors": rotation,
            "intended": intended, "intended_slack": [0.0, 0.0, 0.0]}
    return task, meta


_GENERATORS = {"chamfer": _chamfer, "chamferless": _chamferless, "press": _press,
               "corner": _corner, "wall": _wall, "slot": _slot, "step": _step}


def generate(seed: int, family: str, index: int) -> tuple[dict, dict]:
    """Task ``index`` of ``family`` under ``seed``: ``(task dict, sidecar metadata)``
    (module docstring). The metadata's ``goal`` is filled by :func:`goal_tolerance`."""
    if family not in _GENERATORS:
        raise ValueError(f"unknown family {family!r} (one of {', '.join(FAMILIES)})")
    rng = np.random.default_rng([int(seed), FAMILIES.index(family), int(index)])
    task, meta = _GENERATORS[family](rng, seed, index)
    meta = {"family": family, "seed": seed, "index": index, **meta}
    parsed = parse_task(task, source=f"{task['name']}.toml")
    goal = goal_tolerance(parsed, rollout_dt(parsed))
    task["goal"] = {"tolerance": {k: _dec_up(goal[k]) for k in ("x", "y", "theta")}}
    return task, meta


def _dec_up(x: float, digits: int = 6) -> str:
    """``x >= 0`` (its shortest repr) rounded up to ``digits`` significant digits, as a
    plain exact decimal string ("0.000123457", "12.5"): the goal a task file states is
    never tighter than the float computed (``float(_dec_up(x)) >= x``)."""
    d = Decimal(repr(float(x)))
    if d <= 0:
        return "0"
    q = d.quantize(Decimal(1).scaleb(d.adjusted() - digits + 1), rounding=ROUND_CEILING)
    return format(q.normalize(), "f")


# ------------------------------------------------------------------ goal region


def rollout_dt(task) -> float:
    """The judge's time step: a tenth of the path step (the simulator's default), at most
    a twentieth of the smallest non-zero translational error bound, and not below 0.005."""
    from pathval.contacts.features import body_pose_error_bound

    X, Y, _ = (float(v) for v in body_pose_error_bound(task))
    small = [v for v in (X, Y, float(task.object.tolerance)) if v > 0]
    dt = float(task.path.step) / 10
    if small:
        dt = min(dt, min(small) / 4)
    return max(dt, 0.005)


def goal_tolerance(task, dt: float) -> dict:
    """The goal region's ``{x, y, theta}`` (module docstring), floats."""
    from pathval.contacts.features import body_pose_error_bound

    X, Y, TH = (float(v) for v in body_pose_error_bound(task))
    tol_o = float(task.object.tolerance)
    end = task.path.configurations[-1]
    ex, ey, eth = float(end.x), float(end.y), float(end.theta)
    verts = [(float(x), float(y)) for x, y in task.object.vertices]
    c, s = math.cos(eth), math.sin(eth)
    world = [(ex + c * x - s * y, ey + s * x + c * y) for x, y in verts]
    xs = [v[0] for v in verts]
    ys = [v[1] for v in verts]
    width = max(1e-9, min(max(xs) - min(xs), max(ys) - min(ys)))
    pen = 4 * dt
    exy, eth_p, eshape = 0.0, 0.0, 0.0
    for ob in task.obstacles:
        pl = ob.placement
        ox, oy = float(ob.origin[0]), float(ob.origin[1])
        far = max(math.hypot(x - ox, y - oy) for x, y in world)
        exy = max(exy, max(float(pl.x), float(pl.y)) + float(pl.theta) * far)
        eth_p = max(eth_p, float(pl.theta))
        eshape = max(eshape, math.sqrt(2) * (tol_o + float(ob.tolerance)))
    lin = exy + eshape + pen
    return {"x": X + lin, "y": Y + lin,
            "theta": TH + eth_p + (2 * eshape + pen) / width}


# ------------------------------------------------------------------ the physics judge


_HADAMARD8 = [[1, 1, 1, 1, 1, 1, 1, 1], [1, -1, 1, -1, 1, -1, 1, -1],
              [1, 1, -1, -1, 1, 1, -1, -1], [1, -1, -1, 1, 1, -1, -1, 1],
              [1, 1, 1, 1, -1, -1, -1, -1], [1, -1, 1, -1, -1, 1, -1, 1],
              [1, 1, -1, -1, -1, -1, 1, 1], [1, -1, -1, 1, -1, 1, 1, -1]]


def corner_realization(task, k: int, seed: int):
    """Corner ``k`` (0..7): every pose bound at an end, signs from row ``k`` of an 8 x 8
    Hadamard matrix (columns: gripper x, y, theta; grasp x, y, theta; placement x, y
    with theta the product of the placement signs); vertex errors and friction drawn by
    ``sample_realization`` with ``realization_rng(seed, 10**6 + k)``."""
    import dataclasses

    from pathval.simulation import realization_rng, sample_realization

    base = sample_realization(task, realization_rng(seed, 10 ** 6 + k), seed=seed, index=-1 - k)
    h = _HADAMARD8[k % 8]
    if k >= 8:
        h = [-v for v in h]
    ug, ud = task.uncertainty.gripper, task.uncertainty.object_in_gripper
    grip = (h[1] * float(ug.x), h[2] * float(ug.y), h[3] * float(ug.theta))
    held = (h[4] * float(ud.x), h[5] * float(ud.y), h[6] * float(ud.theta))
    obstacles, placements = [], []
    for j, ((name, _), ob) in enumerate(zip(base.obstacles, task.obstacles)):
        # the obstacle as manufactured in this draw: undo the drawn placement, apply ours
        dx0, dy0, dth0 = base.placements[j]
        ox, oy = float(ob.origin[0]), float(ob.origin[1])
        man = []
        for x, y in base.obstacles[j][1]:
            x, y = x - dx0, y - dy0
            cc, ss = math.cos(-dth0), math.sin(-dth0)
            man.append((ox + cc * (x - ox) - ss * (y - oy), oy + ss * (x - ox) + cc * (y - oy)))
        sx, sy = h[7] * (1 if j % 2 == 0 else -1), h[3] * h[5]
        pl = ob.placement
        dx, dy, dth = sx * float(pl.x), sy * float(pl.y), sx * sy * float(pl.theta)
        cc, ss = math.cos(dth), math.sin(dth)
        world = tuple((ox + cc * (x - ox) - ss * (y - oy) + dx, oy + ss * (x - ox) + cc * (y - oy) + dy)
                      for x, y in man)
        obstacles.append((name, world))
        placements.append((dx, dy, dth))
    return dataclasses.replace(base, obstacles=tuple(obstacles), placements=tuple(placements),
                               gripper=grip, object_in_gripper=held)


def _object_pose(r):
    """The final pose of the object (measured configuration composed with the grasp)."""
    from pathval.simulation.realization import compose_pose

    return compose_pose(r.final_configuration, r.realization.grasp)


def _stalled(r) -> bool:
    """Did the object move less than 5 % of the commanded motion over the last tenth of
    the rollout's time (time is scaled so the command moves a point by at most 1 per unit)?"""
    tr = r.trajectory
    t_end = float(tr[-1, 0])
    span = max(t_end / 10, 1e-9)
    before = tr[tr[:, 0] <= t_end - span]
    if len(before) == 0:
        return False
    a, b = before[-1, 1:], tr[-1, 1:]
    return float(np.hypot(b[0] - a[0], b[1] - a[1])) < 0.05 * span * 0.5


def _outcome(task, real, tol, ref_pose, goal):
    """Run one rollout; ``(ok, kind, detail, rollout)``."""
    from pathval.simulation import rollout

    r = rollout(task, real, tolerances=tol)
    if r.failure == "penetration":
        return False, "penetration", r.reason, r
    pose = _object_pose(r)
    dev = [pose[0] - ref_pose[0], pose[1] - ref_pose[1], pose[2] - ref_pose[2]]
    over = [abs(dv) > goal[k] for dv, k in zip(dev, ("x", "y", "theta"))]
    if any(over):
        why = ", ".join(f"{k} {dv:+.4g} (tolerance {goal[k]:.3g})"
                        for dv, k, o in zip(dev, ("x", "y", "theta"), over) if o)
        kind = "jam" if _stalled(r) else "goal missed"
        return False, kind, (f"ends outside the goal: {why}; final object pose "
                             f"({pose[0]:.4g}, {pose[1]:.4g}, {pose[2]:.4g})"
                             + (", stalled at the end of the path" if kind == "jam" else "")), r
    return True, None, None, r


def _zero_pose(task, zero, tol):
    _, _, _, r = _outcome(task, zero, tol, (math.nan,) * 3,
                          {"x": math.inf, "y": math.inf, "theta": math.inf})
    return _object_pose(r)


def _apart(p, q, goal) -> bool:
    """Do two final poses differ by more than the goal tolerance in some coordinate?"""
    return any(abs(a - b) > goal[k] for a, b, k in zip(p, q, ("x", "y", "theta")))


def _fmt(p) -> str:
    return "(" + ", ".join(f"{v:.4g}" for v in p) + ")"


def _intended_ok(pose, meta, goal):
    """Does the zero-error end ``pose`` lie at the intended end (sidecar) within the goal
    tolerance plus the intended slack? ``(ok, why)``."""
    bad = []
    for k, name in enumerate(("x", "y", "theta")):
        want = meta["intended"][k]
        slack = meta["intended_slack"][k]
        if want is None or slack is None:
            continue
        lim = goal[name] + slack
        if abs(pose[k] - want) > lim:
            bad.append(f"{name} {pose[k]:.4g} instead of {want:.4g} (within {lim:.3g})")
    return (not bad), "; ".join(bad)


def judge(task, meta: dict, rollouts: int, seed: int) -> dict:
    """The physics verdict of ``task`` (module docstring), as a dict."""
    from pathval.simulation import default_tolerances, realization_rng, sample_realization
    from pathval.simulation.realization import Realization

    dt = meta.get("dt") or rollout_dt(task)
    goal = meta.get("goal") or goal_tolerance(task, dt)
    import dataclasses

    # the engine's jam stop (a stall longer than the goal radius ends the rollout) would
    # end a guarded press that stalls on its surface before the next segment moves it on:
    # every rollout runs the whole path, and a real jam is judged by where it ends
    tol = dataclasses.replace(default_tolerances(task, dt), jam_distance=math.inf)
    tol2 = tol.halved()
    tol4 = tol2.halved()
    ref4 = None
    t0 = time.perf_counter()
    zero = Realization.nominal(task)
    ok0, k0, d0, r0 = _outcome(task, zero, tol, (math.nan,) * 3, {"x": math.inf, "y": math.inf, "theta": math.inf})
    ref = _object_pose(r0)
    out = {"dt": dt, "goal": goal, "zero_error_end": list(ref), "zero_error_failure": r0.failure,
           "rollouts": 0, "succeeded": 0, "failures": [], "artefacts": 0, "kinds": {},
           "unconverged": 0, "unconverged_rollouts": []}
    intended, why = _intended_ok(ref, meta, goal)
    if r0.failure == "penetration":
        intended, why = False, r0.reason
    # the reference itself at half the step (reported, not used: a reference that moves by
    # more than the goal tolerance makes the task's judgement depend on the step)
    ref2 = _zero_pose(task, zero, tol2)
    out["zero_error_end_half_step"] = list(ref2)
    out["zero_error_apart"] = _apart(ref, ref2, goal)
    intended2, _ = _intended_ok(ref2, meta, goal)
    out["intended_reached_half_step"] = intended2
    out["intended_reached"] = intended
    out["intended_reason"] = why or None
    n_corner = min(8, rollouts // 2)
    for i in range(rollouts):
        if i < n_corner:
            real, label = corner_realization(task, i, seed), f"corner {i}"
        else:
            real = sample_realization(task, realization_rng(seed, i), seed=seed, index=i)
            label = f"draw {i}"
        ok, kind, detail, r = _outcome(task, real, tol, ref, goal)
        out["rollouts"] += 1
        unconverged = False
        if not ok:
            if ref2 is None:
                ref2 = _zero_pose(task, zero, tol2)
            ok2, kind2, detail2, r2 = _outcome(task, real, tol2, ref2, goal)
            if ok2:
                out["artefacts"] += 1
                ok = True
            elif _apart(_object_pose(r), _object_pose(r2), goal):
                # the failure itself changes with the step: a quarter step decides
                if ref4 is None:
                    ref4 = _zero_pose(task, zero, tol4)
                ok4, kind4, detail4, r4 = _outcome(task, real, tol4, ref4, goal)
                if ok4:
                    out["artefacts"] += 1
                    ok = True
                elif _apart(_object_pose(r2), _object_pose(r4), goal):
                    unconverged = True
                    kind, detail = kind4, (f"not converged: final object pose "
                                           f"{_fmt(_object_pose(r))} at dt, {_fmt(_object_pose(r2))} "
                                           f"at dt/2, {_fmt(_object_pose(r4))} at dt/4; " + detail4)
                else:
                    kind, detail = kind4, detail4
            else:
                kind, detail = kind2, detail2
        if ok:
            out["succeeded"] += 1
        elif unconverged:
            out["unconverged"] += 1
            if len(out["unconverged_rollouts"]) < 5:
                out["unconverged_rollouts"].append({"rollout": i, "realization": label,
                                                    "kind": kind, "reason": detail, "seed": seed})
        else:
            out["kinds"][kind] = out["kinds"].get(kind, 0) + 1
            if len(out["failures"]) < 5:
                out["failures"].append({"rollout": i, "realization": label, "kind": kind,
                                        "reason": detail, "seed": seed,
                                        "grasp": list(real.grasp),
                                        "placements": [list(p) for p in real.placements],
                                        "friction": real.friction})
    decide(out)
    out["seconds"] = time.perf_counter() - t0
    return out


def decide(ph: dict) -> dict:
    """Set ``ph["all_succeed"]`` and ``ph["undecided"]`` from the judge's counts: the task
    succeeds when the zero-error end is the intended one and every rollout succeeds; it is
    undecided when the reference moves with the step (by more than the goal tolerance, or
    across the intended-end check) or when no rollout fails for certain but some is not
    converged."""
    if "error" in ph:
        ph["all_succeed"], ph["undecided"] = False, False
        return ph
    intended = ph["intended_reached"]
    moved = bool(ph.get("zero_error_apart")) or (
        ph.get("intended_reached_half_step", intended) != intended)
    ph["zero_error_converged"] = not moved
    ph["all_succeed"] = bool(intended and ph["succeeded"] == ph["rollouts"] and not moved)
    ph["undecided"] = bool(moved or (intended and ph["unconverged"] and
                                     ph["succeeded"] + ph["unconverged"] == ph["rollouts"]))
    return ph


# ------------------------------------------------------------------ pathval's verdict


def main_reason(reasons) -> str:
    """The first reason that is not a note ("... treated as contact"), else the first."""
    real = [x for x in reasons if not x.endswith("treated as contact")]
    return (real or list(reasons) or ["no reason recorded"])[0]


def verdict(task) -> dict:
    """``pathval.evaluate_path`` of ``task``: class, counts, and the first sample or piece
    that is not free or compliant with its reason."""
    from pathval.report.path_report import evaluate_path

    t0 = time.perf_counter()
    pr = evaluate_path(task, tube=os.environ.get("CANONICAL_TUBE", "1") != "0",
                       tube_seconds=float(os.environ.get("CANONICAL_TUBE_SECONDS", "120")))
    first = None
    for kind, items in (("piece", pr.segments), ("sample", pr.configurations)):
        for j, item in enumerate(items):
            r = item.result if kind == "piece" else item
            if r.cls not in ("free", "compliant"):
                conf = (item.start if kind == "piece" else r.configuration)
                first = {"where": f"{kind} {j}", "class": r.cls,
                         "at": [float(v) for v in conf], "reasons": list(r.reasons),
                         "reason": main_reason(r.reasons)}
                break
        if first:
            break
    colliding = sum(c.collision == "colliding" for c in pr.configurations)
    return {"class": pr.path_class, "feasible": bool(pr.feasible), "samples": pr.counts,
            "colliding_samples": colliding,
            "pieces": pr.segment_counts, "first_not_compliant": first,
            "sampled_class": pr.sampled_class,
            "tube": None if pr.tube is None else {
                "reaches_goal": pr.tube.reaches_goal,
                "failure": None if pr.tube.failure is None else pr.tube.failure.kind,
                "seconds": pr.tube.seconds},
            "seconds": time.perf_counter() - t0}


# ------------------------------------------------------------------ one task, the table


def run_task(args) -> dict:
    seed, family, index, rollouts, do_verify = args[:5]
    PRESS["factor"] = args[5] if len(args) > 5 else None
    task_dict, meta = generate(seed, family, index)
    task = parse_task(task_dict, source=f"{task_dict['name']}.toml")
    dt = rollout_dt(task)
    meta["dt"] = dt
    meta["goal"] = goal_tolerance(task, dt)
    res = {"name": task.name, "family": family, "index": index, "meta": meta}
    try:
        res["physics"] = judge(task, meta, rollouts, seed)
    except Exception as e:  # a defect of the judge or the engine: reported, not hidden
        res["physics"] = {"error": f"{type(e).__name__}: {e}", "all_succeed": False,
                          "succeeded": 0, "rollouts": 0}
    if do_verify:
        try:
            res["pathval"] = verdict(task)
        except Exception as e:
            res["pathval"] = {"class": "error", "feasible": False,
                              "first_not_compliant": {"reason": f"{type(e).__name__}: {e}"}}
    fc = res.get("pathval", {}).get("class") in ("free", "compliant")
    res["certified_with_unconverged"] = bool(fc and res["physics"].get("unconverged"))
    res["unsound"] = bool(fc and res["physics"].get("succeeded", 0) < res["physics"].get("rollouts", 0)
                          or fc and not res["physics"].get("intended_reached", True))
    return res


def task_toml(d: dict) -> str:
    """The task dict as a TOML file (the subset of TOML the generator uses)."""
    def val(v):
        if isinstance(v, str):
            return json.dumps(v)
        if isinstance(v, (list, tuple)):
            return "[" + ", ".join(val(x) for x in v) + "]"
        if isinstance(v, dict):
            return "{ " + ", ".join(f"{k} = {val(x)}" for k, x in v.items()) + " }"
        return json.dumps(v)
    lines = [f"name = {val(d['name'])}", "", "[object]"]
    lines += [f"{k} = {val(v)}" for k, v in d["object"].items()]
    for ob in d.get("obstacle", []):
        lines += ["", "[[obstacle]]"] + [f"{k} = {val(v)}" for k, v in ob.items()]
    for sec in ("uncertainty", "control", "path", "method", "goal"):
        if sec in d:
            lines += ["", f"[{sec}]"] + [f"{k} = {val(v)}" for k, v in d[sec].items()]
    return "\n".join(lines) + "\n"


def table(results: list) -> list[dict]:
    rows = []
    for fam in list(FAMILIES) + ["all"]:
        rs = [r for r in results if fam == "all" or r["family"] == fam]
        if not rs:
            continue
        ok = [r for r in rs if r["physics"].get("all_succeed")]
        cls = lambda r: r.get("pathval", {}).get("class")  # noqa: E731
        rows.append({
            "family": fam, "tasks": len(rs), "succeed": len(ok),
            "feasible": sum(cls(r) in CERTIFIED for r in ok),
            "free_or_compliant": sum(cls(r) in ("free", "compliant") for r in ok),
            "compliant": sum(cls(r) == "compliant" for r in ok),
            "ambiguous": sum(cls(r) == "ambiguous" for r in ok),
            "fail_feasible": sum(cls(r) in CERTIFIED for r in rs if r not in ok),
            "unsound": sum(r["unsound"] for r in rs),
            "undecided": sum(bool(r["physics"].get("undecided")) for r in rs),
        })
    return rows


def table_md(rows) -> str:
    head = ("| family | tasks | succeed physically | certified feasible | free or compliant | "
            "compliant | ambiguous | failing, certified guarded | unsound | undecided |")
    out = [head, "|" + "---|" * 10]
    for r in rows:
        def pc(k):
            return f"{r[k]}" + (f" ({100 * r[k] / r['succeed']:.0f} %)" if r["succeed"] else "")
        out.append(f"| {r['family']} | {r['tasks']} | {r['succeed']} | {pc('feasible')} | "
                   f"{pc('free_or_compliant')} | {pc('compliant')} | {pc('ambiguous')} | "
                   f"{r['fail_feasible']} | {r['unsound']} | {r.get('undecided', 0)} |")
    return "\n".join(out)


def details_md(results) -> str:
    """Per family: failing tasks and their failure kinds, artefacts (rollouts that failed
    at dt and succeeded at dt/2), pathval's classes and median time, and the first reasons
    pathval gives (with how many tasks give each)."""
    out = ["| family | physical failures (tasks: kinds of failed rollouts) | artefact rollouts (failed at dt, succeeded at dt/2 or dt/4; not converged) | "
           "pathval classes (all tasks) | median pathval time (s) | first reasons (tasks) |",
           "|" + "---|" * 6]
    for fam in FAMILIES:
        rs = [r for r in results if r["family"] == fam]
        if not rs:
            continue
        fails = []
        for r in rs:
            ph = r["physics"]
            if not ph.get("all_succeed"):
                kinds = ", ".join(f"{k} {v}" for k, v in sorted(ph.get("kinds", {}).items()))
                z = "" if ph.get("intended_reached", True) else "zero-error misses the intended end; "
                if ph.get("zero_error_converged") is False:
                    z = "zero-error end moves with the step (undecided); " + z
                nfail = ph.get("rollouts", 0) - ph.get("succeeded", 0) - ph.get("unconverged", 0)
                unc = f", {ph['unconverged']} not converged" if ph.get("unconverged") else ""
                fails.append(f"{r['index']}: {z}{nfail}/{ph.get('rollouts', 0)} fail"
                             + (f" ({kinds})" if kinds else "") + unc)
        art = sum(r["physics"].get("artefacts", 0) for r in rs)
        unc = sum(r["physics"].get("unconverged", 0) for r in rs)
        if unc:
            art = f"{art}; not converged {unc}" 
        classes = {}
        for r in rs:
            c = r.get("pathval", {}).get("class")
            classes[c] = classes.get(c, 0) + 1
        times = sorted(r.get("pathval", {}).get("seconds", 0.0) for r in rs)
        med = times[len(times) // 2] if len(times) % 2 else (times[len(times) // 2 - 1] + times[len(times) // 2]) / 2
        reasons = {}
        for r in rs:
            f = r.get("pathval", {}).get("first_not_compliant")
            if f:
                key = _reason_kind(f.get("reason") or "")
                reasons[key] = reasons.get(key, 0) + 1
        rs_txt = "; ".join(f"{k} ({v})" for k, v in sorted(reasons.items(), key=lambda kv: -kv[1]))
        out.append(f"| {fam} | {'; '.join(fails) or 'none'} | {art} | "
                   f"{', '.join(f'{k} {v}' for k, v in sorted(classes.items(), key=str))} | "
                   f"{med:.1f} | {rs_txt} |")
    return "\n".join(out)


def _reason_kind(reason: str) -> str:
    """A reason with its specific features cut off (for counting)."""
    for cut in (" at object", " obstacle '", ": ", " (", "; "):
        if cut in reason:
            reason = reason.split(cut)[0]
    return reason.strip()


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--per-family", type=int, default=6)
    ap.add_argument("--rollouts", type=int, default=16)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--out", default=None, help="directory for the tasks, sidecars, results")
    ap.add_argument("--jobs", type=int, default=1)
    ap.add_argument("--families", default=",".join(FAMILIES))
    ap.add_argument("--no-verify", action="store_true", help="physics only")
    ap.add_argument("--press", type=float, default=None, metavar="F",
                    help="command every press F times the normal uncertainty into its surface "
                         "(default: 1.3 times plus 0.05, every realization reaches it)")
    ap.add_argument("--from", dest="from_dir", default=None,
                    help="re-render the tables from DIR/results.jsonl (no run)")
    args = ap.parse_args(argv)
    if args.from_dir:
        with open(os.path.join(args.from_dir, "results.jsonl")) as fh:
            results = [json.loads(line) for line in fh if line.strip()]
        for r in results:
            decide(r["physics"])
            pv = r.get("pathval", {}).get("class") in ("free", "compliant")
            r["unsound"] = bool(pv and (r["physics"].get("succeeded", 0) < r["physics"].get("rollouts", 0)
                                        or not r["physics"].get("intended_reached", True)))
        print(table_md(table(results)))
        print()
        print(details_md(results))
        return 3 if any(r["unsound"] for r in results) else 0
    PRESS["factor"] = args.press
    fams = [f.strip() for f in args.families.split(",") if f.strip()]
    for f in fams:
        if f not in FAMILIES:
            ap.error(f"unknown family {f!r}")
    t0 = time.perf_counter()
    jobs = [(args.seed, f, i, args.rollouts, not args.no_verify, args.press)
            for f in fams for i in range(args.per_family)]
    if args.out:
        os.makedirs(os.path.join(args.out, "tasks"), exist_ok=True)
        for seed, f, i, *_ in jobs:
            d, meta = generate(seed, f, i)
            task = parse_task(d)
            meta["dt"] = rollout_dt(task)
            meta["goal"] = goal_tolerance(task, meta["dt"])
            with open(os.path.join(args.out, "tasks", d["name"] + ".toml"), "w") as fh:
                fh.write(f"# {meta['what']}\n# goal (sidecar {d['name']}.goal.json): "
                         f"tolerance = {json.dumps(meta['goal'])}\n" + task_toml(d))
            with open(os.path.join(args.out, "tasks", d["name"] + ".goal.json"), "w") as fh:
                json.dump(meta, fh, indent=1)
    results = []
    if args.jobs > 1:
        import multiprocessing as mp

        with mp.get_context("spawn").Pool(args.jobs) as pool:
            for res in pool.imap(run_task, jobs):
                results.append(res)
                _progress(res)
    else:
        for j in jobs:
            res = run_task(j)
            results.append(res)
            _progress(res)
    wall = time.perf_counter() - t0
    rows = table(results)
    md = table_md(rows)
    print(md)
    print()
    print(details_md(results))
    print(f"wall time {wall:.1f} s, {len(results)} tasks, {args.rollouts} rollouts each, "
          f"seed {args.seed}, jobs {args.jobs}")
    for r in results:
        if r["unsound"]:
            print(f"UNSOUND: {r['name']} certified {r['pathval']['class']} but "
                  f"{r['physics']['rollouts'] - r['physics']['succeeded']} rollouts fail: "
                  f"{r['physics']['failures'][:2]}")
    if args.out:
        with open(os.path.join(args.out, "results.jsonl"), "w") as fh:
            for r in results:
                fh.write(json.dumps(r) + "\n")
        with open(os.path.join(args.out, "table.md"), "w") as fh:
            fh.write(md + "\n\n" + details_md(results) + f"\n\nwall time {wall:.1f} s; command: python tools/canonical_tasks.py "
                     + " ".join(sys.argv[1:] if argv is None else argv) + "\n")
    return 3 if any(r["unsound"] for r in results) else 0


def _progress(res):
    ph = res["physics"]
    pv = res.get("pathval", {})
    first = (pv.get("first_not_compliant") or {})
    print(f"{res['name']:<20} physics {ph.get('succeeded')}/{ph.get('rollouts')}"
          f"{'' if ph.get('intended_reached', True) else ' (zero-error misses the intended end)'}"
          f" art {ph.get('artefacts', 0)} unconv {ph.get('unconverged', 0)} {ph.get('seconds', 0):.1f}s | pathval {pv.get('class')} "
          f"{pv.get('seconds', 0):.1f}s | {(first.get('reason') or '')[:90]}", file=sys.stderr,
          flush=True)


if __name__ == "__main__":
    sys.exit(main())
