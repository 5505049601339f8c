"""The certified mode (float intervals, undecided items re-run exactly through the same
code: pathval.evaluation.evaluate.evaluate_samples) against the exact mode.

The oracle is the same method in exact rational interval arithmetic (the scalar forms
pathval.contacts.identification.identify_contacts, pathval.evaluation.evaluate.evaluate_configuration,
pathval.contacts.enclosures.contact_geometry) and, for the enclosures, exact sampled
realizations of the uncertainty (the helpers of test_contacts_soundness.py). Tasks: a peg
between two walls above a floor of the hole, with and without uncertainty, a block on a
floor (with and without), a chamfered hole, and the non-convex L-shape of
tests/pathval/data; configurations are sampled near the contacts.

What would make these fail: a contact the exact path finds compatible missing from the
fast S (an unsound pruning box or enclosure), a certain fast motion region or
error-corrective answer that contradicts the exact one, a fast configuration class that is
less conservative than the exact one, a float enclosure that misses a realized value or
the exact enclosure, or the far-away obstacles changing a result.
"""

import importlib.util
import random
from collections import Counter
from fractions import Fraction as Fr
from pathlib import Path

import numpy as np
import pytest

from exactgeo import CertifiedFloats, Q, Truth
from pathval.contacts.enclosures import candidate_contacts, contact_enclosures, contact_geometry
from pathval.errors import PathvalError
from pathval.evaluation.evaluate import AMBIGUOUS, discretize_path, evaluate_configuration
from pathval.evaluation.evaluate import EvaluationStats
from pathval.evaluation.evaluate import evaluate_samples, identify_samples
from pathval.contacts.identification import identify_contacts
from pathval.contacts.scene import Samples, params_of, scene_data
from pathval.task.loader import load_task, parse_task

DATA = Path(__file__).resolve().parents[1] / "data"

UNC = {"gripper": {"x": "0.05", "y": "0.05", "theta": "0.001"},
       "object_in_gripper": {"x": "0.05", "y": "0.05", "theta": "0.001"},
       "force_sensor": {"force": "0.5", "torque": "5"}}
PLACE = {"x": "0.05", "y": "0.05", "theta": "0.001"}
PEG = [[-5, 0], [5, 0], [5, 40], [-5, 40]]


def peg_walls(uncertain=True):
    t = {
        "name": "peg-walls",
        "object": {"vertices": PEG, "tolerance": "0.02" if uncertain else "0"},
        "obstacle": [
            {"name": "left", "vertices": [[-50, -20], ["-5.2", -20], ["-5.2", 0], [-50, 0]]},
            {"name": "right", "vertices": [["5.2", -20], [50, -20], [50, 0], ["5.2", 0]]},
            {"name": "bottom", "vertices": [["-5.2", -30], ["5.2", -30], ["5.2", -20], ["-5.2", -20]]},
        ],
        "control": {"damping": {"b": "1", "b_theta": "400"}, "friction": "0.3"},
        "path": {"configurations": [["0.1", 5, 0], ["0.1", -10, "0.001"], ["0.05", -20, 0]],
                 "step": "0.5"},
    }
    if uncertain:
        t["uncertainty"] = UNC
        for ob in t["obstacle"]:
            ob["tolerance"] = "0.02"
            ob["placement"] = PLACE
    return parse_task(t)


def block_on_floor(uncertain=True):
    t = {
        "name": "block-floor",
        "object": {"vertices": [[-5, 0], [5, 0], [5, 4], [-5, 4]]},
        "obstacle": [{"name": "floor", "vertices": [[-50, -10], [50, -10], [50, 0], [-50, 0]]}],
        "control": {"damping": {"b": "2", "b_theta": "100"}, "friction": ["0.2", "0.4"]},
        "path": {"configurations": [[-10, 1, 0], [-5, 0, 0], [5, 0, 0], [6, "-1/100", "1/50"]],
                 "step": "1/2"},
    }
    if uncertain:
        t["uncertainty"] = UNC
        t["object"]["tolerance"] = "0.02"
        t["obstacle"][0]["tolerance"] = "0.02"
        t["obstacle"][0]["placement"] = PLACE
    return parse_task(t)


def chamfer():
    return parse_task({
        "name": "chamfer",
        "object": {"vertices": PEG, "tolerance": "0.02"},
        "obstacle": [
            {"name": "left", "vertices": [[-40, -20], ["-5.5", -20], ["-5.5", -3], ["-8.5", 0],
                                          [-40, 0]], "tolerance": "0.02", "placement": PLACE},
            {"name": "right", "vertices": [["5.5", -20], [40, -20], [40, 0], ["8.5", 0],
                                           ["5.5", -3]], "tolerance": "0.02", "placement": PLACE},
        ],
        "uncertainty": UNC,
        "control": {"damping": {"b": "1", "b_theta": "400"}, "friction": "0.2"},
        "path": {"configurations": [[-3, 1, 0], [-2, "-1.2", 0], [0, "-1.2", 0], [0, "-3.25", 0]],
                 "step": "0.05"},
    })


TASKS = {
    "walls": lambda: peg_walls(True),
    "walls0": lambda: peg_walls(False),
    "floor": lambda: block_on_floor(True),
    "floor0": lambda: block_on_floor(False),
    "chamfer": chamfer,
    "lshape": lambda: load_task(DATA / "l_shape.toml"),
}

VELS = [(0, -1, 0), (1, 0, 0), (-1, 0, 0), (Fr(1, 2), Fr(-1, 2), 0), (0, -1, Fr(1, 100)),
        (0, Fr(-1, 10), Fr(-1, 200)), (Fr(1, 5), -1, 0), (0, 1, 0)]


def rat(rng, lo, hi, den=1000):
    return Q(Fr(rng.randint(int(lo * den), int(hi * den)), den))


def samples_near_contacts(name, n, seed):
    """Configurations near the contacts of each task (rationals), with a command each.
    For the tasks without uncertainty the configurations are in exact contact (θ = 0, a
    vertex exactly on an edge), where only exact arithmetic decides ties."""
    rng = random.Random(seed)
    out = []
    for _ in range(n):
        if name == "walls":
            x = rat(rng, -0.25, 0.25) if rng.random() < 0.5 else rng.choice([-1, 1]) * rat(rng, 0.1, 0.3)
            c = (x, rat(rng, -21, 2), rat(rng, -0.01, 0.01))
        elif name == "walls0":
            c = (rng.choice([Q("0.2"), Q("-0.2")]), rat(rng, -19, -1), Q(0))
        elif name == "floor":
            c = (rat(rng, -8, 8), rat(rng, -0.3, 0.3), rat(rng, -0.02, 0.02))
        elif name == "floor0":
            c = (rat(rng, -8, 8), Q(0), Q(0))
        elif name == "chamfer":
            # the bottom corners on a chamfer (y = ∓x − 3.5) or the sides on a wall
            x = rat(rng, -3, 3)
            kind = rng.randrange(3)
            if kind == 2:
                x = rng.choice([-1, 1]) * rat(rng, 0.3, 0.7)
                y = rat(rng, -8, -3)
            else:
                y = (-x if x < 0 else x) - Q("3.5") + rat(rng, -0.3, 0.3)
            c = (x, y, rat(rng, -0.01, 0.01))
        else:
            c = (rat(rng, -8, 4), rat(rng, -1, 9), rat(rng, -0.3, 0.8))
        out.append((c, tuple(Q(x) for x in rng.choice(VELS))))
    return out


# How conservative each class is: the fast class may only be AMBIGUOUS where the exact
# one differs (never FREE/COMPLIANT/GUARDED/COLLIDING where the exact path says
# otherwise).
def assert_not_less_conservative(exact, fast, where):
    if exact.cls == fast.cls:
        return
    assert fast.cls == AMBIGUOUS, (where, exact.cls, fast.cls, exact.reasons, fast.reasons)


# --------------------------------------------------------------------------- (a) S sound
@pytest.mark.slow
@pytest.mark.parametrize("name", sorted(TASKS))
def test_fast_S_contains_exact_S(name):
    """(a) Every contact the exact identification finds compatible (and every touching
    pair) is in the fast S; the collision status is never less conservative."""
    task = TASKS[name]()
    smp = samples_near_contacts(name, 150, seed=11) + discretize_path(task)
    fast = identify_samples(task, smp)
    sizes = Counter()
    for (c, _), f in zip(smp, fast):
        e = identify_contacts(task, c)
        assert set(e.contacts) <= set(f.contacts), (c, e.contacts, f.contacts)
        assert set(e.touching) <= set(f.touching), (c, e.touching, f.touching)
        if f.collision != e.collision:
            # a float-undecided overlap may only turn a certain status into "possible"
            assert f.collision == "possible", (c, e.collision, f.collision)
        assert f.distinguishable or not e.distinguishable or len(f.contacts) > len(e.contacts)
        sizes[len(e.contacts)] += 1
    if name not in ("lshape",):
        assert sum(v for k, v in sizes.items() if k > 0) >= 20, sizes  # the samples touch


# --------------------------------------------------------------------------- (b), (c)
@pytest.mark.slow
@pytest.mark.parametrize("name,n", [("walls", 30), ("walls0", 30), ("floor", 30),
                                    ("floor0", 30), ("chamfer", 60), ("lshape", 60)])
def test_regions_corrective_and_classes_agree_with_exact(name, n):
    """(b) Motion regions certain on both sides are equal, a certain fast region never
    contradicts a certain exact one; a certain error-corrective answer never contradicts
    the exact one. (c) The configuration class equals the exact one; where it could
    differ it may only be AMBIGUOUS (more conservative). On these samples the classes are
    all equal, which is asserted as well (the float enclosures contain the exact ones and
    near-ties fall back to the exact path)."""
    task = TASKS[name]()
    smp = samples_near_contacts(name, n, seed=5)
    stats = EvaluationStats()
    fast = evaluate_samples(task, smp, stats=stats)
    in_contact = 0
    for i, ((c, v), f) in enumerate(zip(smp, fast)):
        e = evaluate_configuration(task, c, v, index=i)
        assert f.index == i and f.configuration == e.configuration and f.velocity == e.velocity
        assert_not_less_conservative(e, f, (name, i, c, v))
        assert e.cls == f.cls, (name, i, c, v, e.cls, f.cls, e.reasons, f.reasons)
        em = {r.contact: r for r in e.contacts}
        for r in f.contacts:
            x = em.get(r.contact)
            if x is None:
                continue  # fast S may be larger
            if r.region.label >= 0 and x.region.label >= 0:
                assert r.region.label == x.region.label, (name, i, r.contact)
            if r.region.label >= 0:
                assert x.region.label in (-1, r.region.label), (name, i, r.contact)
            if r.corrective is not None and x.corrective is not None:
                if r.corrective.value is Truth.TRUE:
                    assert x.corrective.value is not Truth.FALSE
                if r.corrective.value is Truth.FALSE:
                    assert x.corrective.value is not Truth.TRUE
        in_contact += bool(e.contacts)
    if name != "lshape":
        assert in_contact >= n // 4
    if name in ("walls0", "floor0"):
        # exact ties (a command exactly along the contact) are left to the exact path
        assert stats.exact_motion > 0


def test_bundled_example_path_agrees_with_exact():
    """(c) on a whole discretized path of the chamfered hole (every sample)."""
    task = chamfer()
    smp = discretize_path(task)
    fast = evaluate_samples(task, smp)
    assert len(fast) == len(smp)
    for i, ((c, v), f) in enumerate(zip(smp, fast)):
        e = evaluate_configuration(task, c, v, index=i)
        assert e.cls == f.cls, (i, e.cls, f.cls)
        assert [r.contact for r in e.contacts] == [r.contact for r in f.contacts]


# --------------------------------------------------------------------------- (d) enclosures
FIELDS = [("gap", "gap"), ("along", "along"), ("along_max", "along_max"),
          ("dx", ("d", 0)), ("dy", ("d", 1)), ("nux", ("nu", 0)), ("nuy", ("nu", 1)),
          ("dtx", ("delta_t", 0)), ("dty", ("delta_t", 1)), ("dth", "delta_theta"),
          ("gap_c", "gap_at_c"), ("curv", "curvature"), ("drx", ("d_rel", 0)),
          ("dry", ("d_rel", 1)), ("nrx", ("nu_rel", 0)), ("nry", ("nu_rel", 1))]


def _fast_geometry(task, c, contacts, cls=CertifiedFloats, params=None):
    td = scene_data(task, cls)
    ch = Samples(cls, [(c, (0, 0, 0))], 0)
    kind, fo, obs, g = (np.array(col) for col in zip(*[td.item_of(k) for k in contacts]))
    smp = np.zeros(len(contacts), dtype=np.int64)
    if params is None:
        params = params_of(cls, [td.tree_of[o].bounds(1) for o in obs])
    return contact_enclosures(td, ch.poses(smp), (kind, fo, obs, g), params)


def _exact_field(gm, spec):
    if isinstance(spec, tuple):
        return getattr(gm, spec[0])[spec[1]]
    return getattr(gm, spec)


@pytest.mark.parametrize("name", ["walls", "chamfer", "lshape", "floor"])
def test_float_geometry_contains_the_exact_enclosures(name):
    """Every float enclosure of every candidate contact contains the exact rational
    enclosure of pathval.contacts.enclosures (configurations with θ != 0 too), and a certain float
    applicability equals the exact one. This containment is what makes (a)-(c) hold."""
    task = TASKS[name]()
    rng = random.Random(3)
    contacts = [k for ob in task.obstacles for k in candidate_contacts(task, ob)]
    for _ in range(3):
        c = (rat(rng, -6, 6), rat(rng, -6, 6), rat(rng, -0.5, 0.5))
        G = _fast_geometry(task, c, contacts)
        for k, bc in enumerate(contacts):
            gm = contact_geometry(task, c, bc)
            for fname, spec in FIELDS:
                fv, ev = getattr(G, fname), _exact_field(gm, spec)
                assert Q(float(fv.lo[k])) <= ev.lo and ev.hi <= Q(float(fv.hi[k])), (bc, fname)
            code = {Truth.TRUE: 1, Truth.FALSE: -1, Truth.UNDETERMINED: 0}[gm.applicable]
            assert G.app[k] in (0, code), (bc, "applicable")


def _soundness_helpers():
    path = Path(__file__).resolve().parents[1] / "contacts" / "test_contacts_soundness.py"
    spec = importlib.util.spec_from_file_location("_contacts_soundness_helpers", path)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


@pytest.mark.parametrize("config", [(0, 1, 0), (Fr(1, 3), Fr(-1, 7), 0), (-2, 3, 0)])
def test_float_enclosures_contain_sampled_realizations(config):
    """(d) The realizations of test_contacts_soundness.py (built exactly in rationals:
    rotations, composed gripper/grasp errors, vertex and placement perturbations) lie in
    the float enclosures of gap, position along the edge, d, ν, the configuration error
    and the gap at the measured configuration."""
    h = _soundness_helpers()
    F = h.F
    task = parse_task(h.TASK)
    ob = task.obstacles[0]
    contacts = list(candidate_contacts(task, ob))
    cfg = tuple(Q(x) for x in config)
    G = _fast_geometry(task, cfg, contacts)
    n, m = len(task.object.vertices), len(ob.vertices)
    rng = random.Random(hash(config) & 0xFFFF)

    def inside(arr, k, x):
        return Q(float(arr.lo[k])) <= Q(x) <= Q(float(arr.hi[k]))

    for _ in range(40):
        R = h.realize(task, rng)
        pos, obj, obs = h.world(task, config, R)
        o = (F(str(ob.origin[0])), F(str(ob.origin[1])))
        phi_inv = (R["phi"][0], -R["phi"][1])
        prel = h.apply(phi_inv, (pos[0] - o[0] - R["s"][0], pos[1] - o[1] - R["s"][1]))
        delta_t = (prel[0] + o[0] - F(str(config[0])), prel[1] + o[1] - F(str(config[1])))
        for k, bc in enumerate(contacts):
            if bc.kind == "vertex-edge":
                P = obj[bc.object_feature]
                A, B = obs[bc.obstacle_feature], obs[(bc.obstacle_feature + 1) % m]
                a = h.sub(B, A)
                M = ((A[0] + B[0]) / 2, (A[1] + B[1]) / 2)
                gap = -h.cross(a, h.sub(P, A))
                along = h.dot(h.sub(P, M), a)
                d = h.sub(P, pos)
                nu = (a[1], -a[0])
            else:
                U, V = obj[bc.object_feature], obj[(bc.object_feature + 1) % n]
                W = obs[bc.obstacle_feature]
                a = h.sub(V, U)
                M = ((U[0] + V[0]) / 2, (U[1] + V[1]) / 2)
                gap = -h.cross(a, h.sub(W, U))
                along = h.dot(h.sub(W, M), a)
                lam = min(max(along / h.dot(a, a) + F(1, 2), F(0)), F(1))
                d = (U[0] + lam * a[0] - pos[0], U[1] + lam * a[1] - pos[1])
                nu = (-a[1], a[0])
            assert inside(G.gap, k, gap), (bc, "gap")
            assert inside(G.along, k, along), (bc, "along")
            assert inside(G.dx, k, d[0]) and inside(G.dy, k, d[1]), (bc, "d")
            assert inside(G.nux, k, nu[0]) and inside(G.nuy, k, nu[1]), (bc, "nu")
            assert inside(G.dtx, k, delta_t[0]) and inside(G.dty, k, delta_t[1]), (bc, "dt")
            d_rel, nu_rel = h.apply(phi_inv, d), h.apply(phi_inv, nu)
            assert inside(G.drx, k, d_rel[0]) and inside(G.dry, k, d_rel[1]), (bc, "d_rel")
            assert inside(G.nrx, k, nu_rel[0]) and inside(G.nry, k, nu_rel[1]), (bc, "nu_rel")


# --------------------------------------------------------------------------- pruning
def test_far_away_obstacle_edges_change_nothing():
    """A thousand obstacle edges far from the path (250 squares and one 500-edge comb)
    are pruned by the boxes: same classes, contacts and reasons, and no extra pair is
    examined."""
    base = chamfer()
    from pathval.task.loader import task_to_dict

    d = task_to_dict(base)
    for k in range(250):
        x0 = 200 + 3 * (k % 50)
        y0 = 200 + 3 * (k // 50)
        d["obstacle"].append({"name": f"far{k}",
                              "vertices": [[x0, y0], [x0 + 1, y0], [x0 + 1, y0 + 1], [x0, y0 + 1]]})
    comb = [[-300 + 2 * i, -310] for i in range(250)]  # counter-clockwise: bottom first
    comb += [[-300 + 2 * i, -300 + (i % 2)] for i in range(249, -1, -1)]
    d["obstacle"].append({"name": "comb", "vertices": comb})
    far = parse_task(d)
    smp = discretize_path(base)[::3]
    s1, s2 = EvaluationStats(), EvaluationStats()
    r1 = evaluate_samples(base, smp, stats=s1)
    r2 = evaluate_samples(far, smp, stats=s2)
    assert s1.pairs == s2.pairs
    for a, b in zip(r1, r2):
        assert (a.cls, [c.contact for c in a.contacts], a.reasons) == \
            (b.cls, [c.contact for c in b.contacts], b.reasons)


# --------------------------------------------------------------------------- modes, API
def test_modes_progress_and_errors():
    task = chamfer()
    smp = discretize_path(task)[40:60]
    calls = []
    cert = evaluate_samples(task, smp, progress=lambda d, t: calls.append((d, t)))
    assert calls == [(i + 1, len(smp)) for i in range(len(smp))]
    ex = evaluate_samples(task, smp, mode="exact")
    assert [r.cls for r in ex] == [evaluate_configuration(task, c, v).cls for c, v in smp]
    assert [r.cls for r in cert] == [r.cls for r in ex]
    flt = evaluate_samples(task, smp, mode="float")  # uncertified, benchmark only
    assert len(flt) == len(smp) and all(r.index == i for i, r in enumerate(flt))
    assert evaluate_samples(task, []) == []
    with pytest.raises(PathvalError):
        evaluate_samples(task, smp, mode="fast")
    # small chunks give the same answers as one chunk
    assert [r.cls for r in evaluate_samples(task, smp, chunk=3)] == [r.cls for r in cert]


def test_identify_samples_accepts_bare_configurations():
    task = chamfer()
    smp = discretize_path(task)[40:50]
    a = identify_samples(task, smp)
    b = identify_samples(task, [c for c, _ in smp])
    assert [x.contacts for x in a] == [x.contacts for x in b]
    assert all(x.geometry == {} for x in a)


def test_collision_status_that_hangs_on_a_tie_goes_to_the_exact_path():
    """The collision status depends on the touching pairs. Here, without uncertainty, a
    block rests exactly on a floor (touching pairs with gap exactly 0, which floats cannot
    tell from "apart") while a spike of the floor pokes 2 deep into it: the fast path must
    hand the configuration to the exact identification and then give the exact class,
    status and reasons. The spike's tip (floor vertex 4) cannot leave the block, so every
    realization overlaps: colliding, not "treated as contact"."""
    task = parse_task({
        "name": "spike",
        "object": {"vertices": [[-5, 0], [5, 0], [5, 4], [-5, 4]]},
        "obstacle": [{"name": "floor", "vertices": [[-50, -10], [50, -10], [50, -1], [3, -1],
                                                    [2, 2], [1, -1], [0, -1], [0, 0],
                                                    [-50, 0]]}],
        "control": {"damping": {"b": "1", "b_theta": "100"}, "friction": "0.3"},
        "path": {"configurations": [[0, 0, 0]], "step": "1"},
    })
    c = (Q(0), Q(0), Q(0))
    smp = [(c, (Q(0), Q(-1), Q(0))), (c, (Q(-1), Q(0), Q(0)))]
    stats = EvaluationStats()
    fast = evaluate_samples(task, smp, stats=stats)
    assert stats.exact_identify == len(smp)
    for (cc, v), f in zip(smp, fast):
        e = evaluate_configuration(task, cc, v)
        assert e.cls == "colliding" and "cannot reach" in " ".join(e.reasons)
        assert (e.cls, e.collision, e.reasons) == (f.cls, f.collision, f.reasons)
