"""Soundness of the contact enclosures against sampled exact realizations.

Each realization of the uncertainty is built exactly in rationals: configurations with
θ = 0, rotations by rational rotations (cos, sin) = ((1-t²)/(1+t²), 2t/(1+t²)) whose angle
2·atan(t) is within the bound (|2 atan t| <= 2|t|), gripper and grasp errors composed
exactly, vertex perturbations inside the tolerance discs, placement errors. Every quantity
of the realization (gap, position along the edge, d, ν, the configuration error, the gap at
the nominal configuration) must lie in the enclosure computed by
``pathval.contacts.enclosures.contact_geometry``. A too-narrow enclosure (a sign slip, a missing
source, a wrong composition bound) makes this fail.
"""

import random
from fractions import Fraction as F

import pytest

from exactgeo import Q
from pathval.contacts.enclosures import (
    body_pose_error_bound,
    candidate_contacts,
    contact_geometry,
    parameter_box,
)
from pathval.task.loader import parse_task

TASK = {
    "name": "soundness",
    "object": {"vertices": [[-5, 0], [5, 0], [6, 30], [-4, 38]], "tolerance": "0.05"},
    "obstacle": [
        {
            "name": "block",
            "vertices": [[-20, -10], [4, -12], [9, -1], [-18, 1]],
            "tolerance": "0.04",
            "placement": {"x": "0.1", "y": "0.05", "theta": "0.004", "origin": [2, 3]},
        }
    ],
    "uncertainty": {
        "gripper": {"x": "0.1", "y": "0.1", "theta": "0.003"},
        "object_in_gripper": {"x": "0.2", "y": "0.15", "theta": "0.005"},
    },
    "control": {"damping": {"b": "2", "b_theta": "300"}, "friction": ["0.2", "0.4"]},
    "path": {"configurations": [[0, 1, 0]], "step": "1"},
}


def rot(t):
    t = F(t)
    return ((1 - t * t) / (1 + t * t), 2 * t / (1 + t * t))


def apply(cs, p):
    c, s = cs
    return (c * p[0] - s * p[1], s * p[0] + c * p[1])


def compose(a, b):
    return (a[0] * b[0] - a[1] * b[1], a[1] * b[0] + a[0] * b[1])


def rand_in(rng, bound):
    bound = F(str(bound))
    return F(rng.randint(-1000, 1000), 1000) * bound


def rand_disc(rng, r):
    r = F(str(r))
    while True:
        x, y = F(rng.randint(-100, 100), 100), F(rng.randint(-100, 100), 100)
        if x * x + y * y <= 1:
            return (x * r, y * r)


def rand_rot(rng, bound):
    # |2 atan t| <= 2|t| <= bound
    return rot(F(rng.randint(-1000, 1000), 2000) * F(str(bound)))


def inside(iv, x):
    return Q(iv.lo) <= Q(x) <= Q(iv.hi)


def realize(task, rng):
    u = task.uncertainty
    rc = rand_rot(rng, u.gripper.theta)
    rd = rand_rot(rng, u.object_in_gripper.theta)
    tc = (rand_in(rng, u.gripper.x), rand_in(rng, u.gripper.y))
    td = (rand_in(rng, u.object_in_gripper.x), rand_in(rng, u.object_in_gripper.y))
    # body-frame composition: δ = δc ∘ δd
    dpos = (tc[0] + apply(rc, td)[0], tc[1] + apply(rc, td)[1])
    drot = compose(rc, rd)
    ob = task.obstacles[0]
    phi = rand_rot(rng, ob.placement.theta)
    s = (rand_in(rng, ob.placement.x), rand_in(rng, ob.placement.y))
    eo = [rand_disc(rng, task.object.tolerance) for _ in task.object.vertices]
    eO = [rand_disc(rng, ob.tolerance) for _ in ob.vertices]
    return dict(dpos=dpos, drot=drot, phi=phi, s=s, eo=eo, eO=eO, angles=(rc, rd))


def world(task, c, R):
    """Exact realized world geometry for configuration c with θ = 0."""
    pos = (F(str(c[0])) + R["dpos"][0], F(str(c[1])) + R["dpos"][1])
    obj = [
        (pos[0] + apply(R["drot"], (F(str(p[0])) + e[0], F(str(p[1])) + e[1]))[0],
         pos[1] + apply(R["drot"], (F(str(p[0])) + e[0], F(str(p[1])) + e[1]))[1])
        for p, e in zip(task.object.vertices, R["eo"])
    ]
    ob = task.obstacles[0]
    o = (F(str(ob.origin[0])), F(str(ob.origin[1])))
    obs = []
    for p, e in zip(ob.vertices, R["eO"]):
        q = (F(str(p[0])) + e[0] - o[0], F(str(p[1])) + e[1] - o[1])
        q = apply(R["phi"], q)
        obs.append((q[0] + o[0] + R["s"][0], q[1] + o[1] + R["s"][1]))
    return pos, obj, obs


def sub(a, b):
    return (a[0] - b[0], a[1] - b[1])


def cross(a, b):
    return a[0] * b[1] - a[1] * b[0]


def dot(a, b):
    return a[0] * b[0] + a[1] * b[1]


def test_composed_pose_error_bound_holds():
    """The body-pose composition bound of docs/model.md covers exact compositions."""
    task = parse_task(TASK)
    X, Y, TH = body_pose_error_bound(task)
    rng = random.Random(1)
    for _ in range(2000):
        R = realize(task, rng)
        assert abs(R["dpos"][0]) <= F(str(X)) and abs(R["dpos"][1]) <= F(str(Y))
        # the composed rotation's angle: |2atan t_c + 2atan t_d| <= bound, check via sin
        c, s = R["drot"]
        assert c > 0 and abs(s) <= F(str(TH))  # |sin a| <= |a| <= TH


@pytest.mark.parametrize("config", [(0, 1, 0), (F(1, 3), F(-1, 7), 0), (-2, 3, 0)])
def test_enclosures_contain_realizations(config):
    task = parse_task(TASK)
    ob = task.obstacles[0]
    rng = random.Random(hash(config) & 0xFFFF)
    contacts = list(candidate_contacts(task, ob))
    geoms = {k: contact_geometry(task, config, k) for k in contacts}
    n, m = len(task.object.vertices), len(ob.vertices)
    checked = 0
    for _ in range(60):
        R = realize(task, rng)
        pos, obj, obs = world(task, config, R)
        o = (F(str(ob.origin[0])), F(str(ob.origin[1])))
        # relative pose of the object in the obstacle's actual frame
        phi_inv = (R["phi"][0], -R["phi"][1])
        prel = apply(phi_inv, (pos[0] - o[0] - R["s"][0], pos[1] - o[1] - R["s"][1]))
        prel = (prel[0] + o[0], prel[1] + o[1])
        delta_t = (prel[0] - F(str(config[0])), prel[1] - F(str(config[1])))
        for k, gm in geoms.items():
            if k.kind == "vertex-edge":
                P = obj[k.object_feature]
                A, B = obs[k.obstacle_feature], obs[(k.obstacle_feature + 1) % m]
                a = sub(B, A)
                M = ((A[0] + B[0]) / 2, (A[1] + B[1]) / 2)
                gap = -cross(a, sub(P, A))
                along = dot(sub(P, M), a)  # measured from the edge midpoint
                d = sub(P, pos)
                nu = (a[1], -a[0])
                # gap at the nominal configuration with realized shapes
                Pb = task.object.vertices[k.object_feature]
                e = R["eo"][k.object_feature]
                Pc = (F(str(config[0])) + F(str(Pb[0])) + e[0], F(str(config[1])) + F(str(Pb[1])) + e[1])
                An = tuple(F(str(x)) + y for x, y in zip(ob.vertices[k.obstacle_feature], R["eO"][k.obstacle_feature]))
                Bn = tuple(F(str(x)) + y for x, y in zip(ob.vertices[(k.obstacle_feature + 1) % m], R["eO"][(k.obstacle_feature + 1) % m]))
                gap_c = -cross(sub(Bn, An), sub(Pc, An))
            else:
                U, V = obj[k.object_feature], obj[(k.object_feature + 1) % n]
                W = obs[k.obstacle_feature]
                a = sub(V, U)
                M = ((U[0] + V[0]) / 2, (U[1] + V[1]) / 2)
                gap = -cross(a, sub(W, U))
                along = dot(sub(W, M), a)  # measured from the edge midpoint
                lam = min(max(along / dot(a, a) + F(1, 2), F(0)), F(1))
                d = (U[0] + lam * a[0] - pos[0], U[1] + lam * a[1] - pos[1])
                nu = (-a[1], a[0])
                gap_c = None
            assert inside(gm.gap, gap), (k, "gap")
            assert inside(gm.along, along), (k, "along")
            assert inside(gm.d[0], d[0]) and inside(gm.d[1], d[1]), (k, "d")
            assert inside(gm.nu[0], nu[0]) and inside(gm.nu[1], nu[1]), (k, "nu")
            assert inside(gm.delta_t[0], delta_t[0]) and inside(gm.delta_t[1], delta_t[1]), (k, "dt")
            d_rel = apply(phi_inv, d)
            nu_rel = apply(phi_inv, nu)
            assert inside(gm.d_rel[0], d_rel[0]) and inside(gm.d_rel[1], d_rel[1]), (k, "d_rel")
            assert inside(gm.nu_rel[0], nu_rel[0]) and inside(gm.nu_rel[1], nu_rel[1]), (k, "nu_rel")
            if gap_c is not None:
                assert inside(gm.gap_at_c, gap_c), (k, "gap_at_c")
            checked += 1
    assert checked == 60 * len(contacts)


def test_parameter_box_covers_realized_angles():
    """The rotation parameters of a realization lie in the parameter box (sin bound)."""
    task = parse_task(TASK)
    pb = parameter_box(task, task.obstacles[0])
    rng = random.Random(5)
    for _ in range(500):
        R = realize(task, rng)
        assert abs(R["drot"][1]) <= F(str(pb.obj_rot.hi))
        assert abs(R["phi"][1]) <= F(str(pb.obs_rot.hi))
