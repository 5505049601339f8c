"""Independent physics check of the error-corrective test of constrained motion (issue 12).

Generated sliding tasks: a rectangular peg pushed along a straight face of an obstacle
(a wall at a random angle), flush (two corners on a vertical face) or tilted (one
corner),
commanded slightly into it, after an approach from off the face (so that every
realization starts clear of it); random translation errors, friction intervals, dampings, and
in half the tasks an orientation error (gripper and grasp together) of up to 0.1 rad. Each task is
verified by pathval (``evaluate_path``, the default test). For every task whose path the
test certifies COMPLIANT (samples and pieces), realizations of the uncertainty are drawn
(``pathval.simulation.sample_realization``) and the damping controller is rolled out in
pymunk (``pathval.simulation.rollout``, i15) twice per realization:

* the actual motion, from the realization as drawn (object pose ``c_m ∘ δ``);
* the nominal constrained motion of the same realization: the same shapes, placement and
  friction with the object's pose error δ set to zero, i.e. the nominal configuration, put
  on the surface by the contact, moving compliantly with the same command.

The deviation ``e(t) = |A(t) − P(t)|`` in ``(x, y, Lθ)`` is measured while the contact is
maintained: from when both are in their last, maintained contact and settled (``t0``: the
later start of it plus 20 engine steps) to the end;
the check fails when ``max e(t) − e(t0)`` exceeds the simulation's own error: twice the
deeper penetration of the two rollouts (how far the engine lets a contact configuration
sink off the surface) plus the largest difference of the growth between the rollout pair
at the time step and at half of it, measured on the first ``--halve`` pairs (the engine's
integration error of the measured quantity). Nothing of pathval's certified code is used by the oracle.

``--break rigid`` makes the test treat every contact as free of rotation error and of
compliant rotation (``D = 0``: the margin is 0 wherever the mode is certain), ``--break
turn`` drops only the rotation gate (E' used where the compliant motion turns: the test
before the gate), ``--break sign`` flips the sign of the constrained margin's pairing
(``−2Δ'·D``) and drops the gate; the check must catch a break that certifies paths whose
deviation grows.

Usage::

    python tools/check_constrained_physics.py [--tasks 60] [--rollouts 500] [--seed 1]
        [--break rigid|turn|sign] [--halve 10]

Exit status 0 when no rollout pair's deviation grows beyond the simulation's error.
"""

from __future__ import annotations

import argparse
import dataclasses
import math
import os
import sys
import time
from fractions import Fraction as F

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))

from pathval.report.path_report import evaluate_path  # noqa: E402
from pathval.simulation import default_tolerances, realization_rng, rollout, \
    sample_realization  # noqa: E402
from pathval.simulation.realization import compose_pose  # noqa: E402
from pathval.task.loader import parse_task  # noqa: E402
from pathval.task.model import PathSpec, Pose  # noqa: E402
from exactgeo import Q  # noqa: E402
import pathval.motion.constrained as constrained  # noqa: E402


def _dec(x: float, digits: int = 4) -> str:
    return str(F(round(x * 10**digits), 10**digits))


def generate(seed: int, i: int) -> dict:
    """Task i of the family (module docstring), as a dict."""
    rng = np.random.default_rng([seed, i])
    w, h = float(rng.uniform(6, 12)), float(rng.uniform(6, 12))
    tilted = bool(rng.random() < 0.5)
    # the face's angle from vertical; flush tasks use a vertical face, so that the peg's
    # side is exactly on it (a rotated face would be flush only up to rounding)
    alpha = float(rng.uniform(-0.5, 0.5)) if tilted else 0.0
    tau = float(rng.choice([-1, 1]) * rng.uniform(0.04, 0.1)) if tilted else 0.0
    theta = alpha + tau
    rot_err = float(rng.uniform(0.005, 0.1)) if rng.random() < 0.5 else 0.0
    xy = float(rng.uniform(0.03, 0.6))
    length = float(rng.uniform(5, 30))
    press = float(rng.uniform(0.1, 0.9)) * xy
    mu_lo = float(rng.uniform(0.05, 0.5))
    mu_hi = mu_lo + float(rng.uniform(0, 0.2))
    bt = float(rng.choice([25, 100, 400]))
    # the face: through the origin, direction u = R(alpha) (0, 1), outward normal n = (cos a, sin a)
    n = (math.cos(alpha), math.sin(alpha))
    u = (-math.sin(alpha), math.cos(alpha))
    big = 200.0
    wall = [(-big * n[0] - big * u[0], -big * n[1] - big * u[1]),
            (-big * u[0], -big * u[1]),
            (big * u[0], big * u[1]),
            (-big * n[0] + big * u[0], -big * n[1] + big * u[1])]
    verts = [(-w / 2, -h / 2), (w / 2, -h / 2), (w / 2, h / 2), (-w / 2, h / 2)]
    # the reference point placed so that the lowest corner along -n touches the face
    c, s = math.cos(theta), math.sin(theta)
    reach = max(-(n[0] * (c * x - s * y) + n[1] * (s * x + c * y)) for x, y in verts)
    start = (reach * n[0] - 20 * u[0], reach * n[1] - 20 * u[1])
    end = (start[0] + length * u[0] - press * n[0], start[1] + length * u[1] - press * n[1])
    # an approach from off the wall (every realization starts clear of it), sliding along
    off = 1.5 * xy + 0.05
    app = (start[0] - 4 * off * u[0] + off * n[0], start[1] - 4 * off * u[1] + off * n[1])
    return {
        "name": f"slide-{seed}-{i}",
        "object": {"vertices": [[_dec(x), _dec(y)] for x, y in verts]},
        "obstacle": [{"name": "wall", "vertices": [[_dec(x, 3), _dec(y, 3)] for x, y in wall]}],
        "uncertainty": {"gripper": {"x": _dec(xy / 2), "y": _dec(xy / 2), "theta": _dec(rot_err / 2, 5)},
                        "object_in_gripper": {"x": _dec(xy / 2), "y": _dec(xy / 2),
                                              "theta": _dec(rot_err / 2, 5)}},
        "control": {"damping": {"b": "1", "b_theta": _dec(bt)},
                    "friction": [_dec(mu_lo), _dec(mu_hi)]},
        "path": {"configurations": [[_dec(app[0], 6), _dec(app[1], 6), _dec(theta, 6)],
                                    [_dec(start[0], 6), _dec(start[1], 6), _dec(theta, 6)],
                                    [_dec(end[0], 6), _dec(end[1], 6), _dec(theta, 6)]],
                 "step": "0.5"},
    }


def _vertices_ccw(d):
    """The generated wall must be counter-clockwise; reverse it when not."""
    v = [(float(F(x)), float(F(y))) for x, y in d["obstacle"][0]["vertices"]]
    area = sum(v[k][0] * v[(k + 1) % 4][1] - v[(k + 1) % 4][0] * v[k][1] for k in range(4))
    if area < 0:
        d["obstacle"][0]["vertices"] = d["obstacle"][0]["vertices"][::-1]
    return d


def _contact_start(r):
    """When the rollout's last, maintained contact begins (0 when it starts touching and
    never separates), or None when it ends out of contact."""
    if r.contact_time <= 0:
        return None
    start = 0.0
    for e in r.events:
        if e.kind == "contact":
            start = e.time
        elif e.kind == "separation":
            start = None
    return start


def deviation_series(task, ra, rp, L2):
    """e(t) at the rows of the actual rollout (the reference interpolated linearly); the
    actual object's pose is the rollout's composed with its grasp error (zero for the
    object-centred reading, where the rollout moves the object itself)."""
    A, P = ra.trajectory, rp.trajectory
    grasp = ra.realization.grasp
    tp = P[:, 0]
    out = []
    for row in A:
        t = row[0]
        act = compose_pose(tuple(row[1:]), grasp)
        ref = [float(np.interp(t, tp, P[:, k])) for k in (1, 2, 3)]
        out.append((t, math.sqrt((act[0] - ref[0]) ** 2 + (act[1] - ref[1]) ** 2
                                 + L2 * (act[2] - ref[2]) ** 2)))
    return np.array(out)


def growth(task, ra, rp, L2, h):
    """(max e(t) − e(t0) over t >= t0, t0) or None when the pair never settles in contact."""
    ta, tp_ = _contact_start(ra), _contact_start(rp)
    if ta is None or tp_ is None:
        return None
    t0 = max(ta, tp_) + 20 * h
    e = deviation_series(task, ra, rp, L2)
    after = e[e[:, 0] >= t0]
    if len(after) < 2:
        return None
    return float(after[:, 1].max() - after[0, 1]), t0, e


def _shifted(task, shift):
    """The task with every configuration of its path moved by ``shift`` (exact binary
    values of the floats): the same commands from another start."""
    cfgs = tuple(Pose(c.x + Q(shift[0]), c.y + Q(shift[1]), c.theta + Q(shift[2]))
                 for c in task.path.configurations)
    return task.replace(path=PathSpec(cfgs, task.path.step))


def pair(task, real, tol, compliance="object"):
    """(actual, reference) rollouts of one realization. ``compliance="object"``: the
    damping law about the object's reference point r, the model of pathval
    (``docs/conventions.md``): the actual object starts at ``c₀ ∘ δ`` and is commanded the
    nominal path's velocities; ``"gripper"``: the engine's own reading, the damping law
    about the measured gripper frame with the object held at δ from it."""
    zero = dataclasses.replace(real, gripper=(0.0, 0.0, 0.0), object_in_gripper=(0.0, 0.0, 0.0))
    ref = rollout(task, zero, tolerances=tol)
    if compliance == "gripper":
        return rollout(task, real, tolerances=tol), ref
    c0 = task.path.configurations[0]
    c0f = (float(c0.x), float(c0.y), float(c0.theta))
    a0 = compose_pose(c0f, real.grasp)
    act = rollout(_shifted(task, tuple(a0[k] - c0f[k] for k in range(3))), zero, tolerances=tol)
    return act, ref


def apply_break(mode):
    if mode is None:
        return
    orig = constrained.constrained_margins
    if mode == "rigid":
        # every contact free of rotation error and of compliant rotation: D = 0, E' = 0
        def broken(td, G, v_rel, mode_A, act, kinds, rigid, step):
            m, h, s, still = orig(td, G, v_rel, mode_A, act, np.zeros_like(kinds),
                                  np.ones_like(rigid), step)
            return m, h, s, np.ones_like(still)
    elif mode == "turn":
        # the compliant rotation ignored (the test as it was before the rotation gate)
        def broken(td, G, v_rel, mode_A, act, kinds, rigid, step):
            m, h, s, still = orig(td, G, v_rel, mode_A, act, kinds, rigid, step)
            return m, h, s, np.ones_like(still)
    elif mode == "sign":
        # the pairing's sign flipped in the margin formula the constrained test uses
        formula = constrained.margin_formula
        constrained.margin_formula = lambda p, q, T_: formula(-p, q, T_)

        def broken(td, G, v_rel, mode_A, act, kinds, rigid, step):
            m, h, s, still = orig(td, G, v_rel, mode_A, act, kinds, rigid, step)
            return m, h, s, np.ones_like(still)
    else:
        raise SystemExit(f"--break: unknown mode {mode!r}")
    import pathval.motion.corrective as corrective
    corrective.constrained_margins = broken


def run(tasks=60, rollouts=500, seed=1, brk=None, halve=10, first=0, quiet=False, dt_div=40,
        compliance="object"):
    """The check; returns a dict of figures (and prints them)."""
    apply_break(brk)
    t0 = time.perf_counter()
    certified = []
    classes = {}
    for i in range(first, first + tasks):
        d = _vertices_ccw(generate(seed, i))
        try:
            task = parse_task(d, f"<generated {i}>")
        except Exception as e:  # a generated task the loader refuses: skipped
            classes["refused"] = classes.get("refused", 0) + 1
            continue
        rep = evaluate_path(task)
        classes[rep.path_class] = classes.get(rep.path_class, 0) + 1
        if rep.path_class == "compliant":
            certified.append(task)
    t_verify = time.perf_counter() - t0
    figures = {"tasks": tasks, "dt": f"step/{dt_div}", "compliance": compliance, "classes": classes, "certified": len(certified),
               "certified_with_rotation_error": sum(
                   1 for t in certified if t.uncertainty.gripper.theta != 0),
               "break": brk, "seconds_verify": round(t_verify, 1)}
    if not certified:
        figures.update(rollouts=0, violations=0)
        print(figures)
        return figures
    per = max(1, math.ceil(rollouts / len(certified)))
    done, violations, unsettled, worst, halve_err = 0, [], 0, -math.inf, 0.0
    t1 = time.perf_counter()
    checks = []
    for k, task in enumerate(certified):
        tol = default_tolerances(task, float(task.path.step) / dt_div)
        L2 = float(task.control.b_theta / task.control.b)
        for j in range(per):
            if done >= rollouts:
                break
            real = sample_realization(task, realization_rng(seed, 1000 * k + j))
            ra, rp = pair(task, real, tol, compliance)
            done += 1
            g = growth(task, ra, rp, L2, tol.dt)
            if g is None:
                unsettled += 1
                continue
            gr, t_0, e = g
            pen = max(ra.max_penetration, rp.max_penetration)
            checks.append((task, real, gr, pen, t_0, e, 1000 * k + j))
            if len(checks) <= halve:
                ha, hp = pair(task, real, tol.halved(), compliance)
                g2 = growth(task, ha, hp, L2, tol.dt / 2)
                if g2 is not None:  # the integration error of the measured growth
                    halve_err = max(halve_err, abs(g2[0] - gr))
    for task, real, gr, pen, t_0, e, key in checks:
        allowed = 2 * pen + halve_err
        worst = max(worst, gr - allowed)
        if gr > allowed:
            violations.append({"task": task.name, "realization": key, "growth": gr,
                               "allowed": allowed,
                               "rotation_error": float(task.uncertainty.gripper.theta) * 2})
    figures.update(rollouts=done, checked=len(checks), unsettled=unsettled,
                   halving_error=halve_err, violations=len(violations),
                   max_growth=max((c[2] for c in checks), default=0.0),
                   max_excess=worst, seconds_rollouts=round(time.perf_counter() - t1, 1),
                   first_violations=violations[:5])
    if not quiet:
        for key, val in figures.items():
            print(f"{key}: {val}")
    return figures


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--tasks", type=int, default=60)
    p.add_argument("--rollouts", type=int, default=500)
    p.add_argument("--seed", type=int, default=1)
    p.add_argument("--first", type=int, default=0)
    p.add_argument("--halve", type=int, default=10)
    p.add_argument("--break", dest="brk", default=None)
    p.add_argument("--dt-div", type=int, default=40, help="engine step = path step / N")
    p.add_argument("--compliance", choices=("object", "gripper"), default="object",
                   help="the centre of the damping law: the object's reference point "
                        "(pathval's model, default) or the gripper frame (the engine's)")
    a = p.parse_args(argv)
    f = run(a.tasks, a.rollouts, a.seed, a.brk, a.halve, a.first, dt_div=a.dt_div,
            compliance=a.compliance)
    return 1 if f["violations"] else 0


if __name__ == "__main__":
    sys.exit(main())
