"""Independent oracles for the decisions every evaluation backend shares.

The float arithmetics are checked against the exact one, but the method is written once
(docs/architecture.md): every arithmetic calls the same ``corrective_verdict``,
``classify_configuration`` and ``collision.collision_status``, so a bug there cannot show
as a disagreement. These tests check them against oracles written here from
the specification (docs/model.md), not from the code:

* ``corrective_verdict``: the truth table of "TRUE only when every sub-box where the
  contact may occur proved E <= 0, FALSE only when every one proved E > 0", for every
  combination of its three flags. Fails if an answer is certified with a sub-box left
  undecided, or with sub-boxes of both signs.
* ``classify_configuration``: the reading of the pseudo-code in docs/model.md
  ("Configuration evaluation"), enumerated over every combination of collision status,
  distinguishability, up to three contacts, every region -1..6 and every error-corrective
  answer. Fails on any changed row of the table (e.g. region 4 at several contacts, or a
  GUARDED without d).
* the collision status, on real geometry: exact realizations of the uncertainty are
  sampled (rational vertex displacements in their discs, rational rotations, translations
  in their boxes) and the realized polygons are intersected exactly. "colliding" must
  overlap at every sample, "free" with no touching feature pair at none. Configurations
  where the interval tests cannot decide must give "possible", and a corner resting on a
  corner (some realizations overlap, some do not) must give "possible".
"""

import itertools
import random
from fractions import Fraction as F

import pytest
from flint import arb, ctx

from exactgeo import Interval, Q, Truth
from pathval import identify_contacts
from pathval.contacts.enclosures import BasicContact
from pathval.motion.corrective import corrective_verdict
from pathval.evaluation.evaluate import (
    AMBIGUOUS,
    COLLIDING,
    COMPLIANT,
    FREE,
    GUARDED,
    ContactResult,
    classify_configuration,
)
from pathval.motion.corrective import CorrectiveResult
from pathval.contacts.identification import ContactIdentification
from pathval.motion.regions import MotionRegion
from pathval.task.loader import parse_task

# ----------------------------------------------------------------- corrective_verdict


def verdict_oracle(saw_true, saw_false, undecided):
    """From the specification: the boxes where the contact may occur are those that
    proved E <= 0 (saw_true), proved E > 0 (saw_false) or stayed undecided."""
    if not saw_false and not undecided:
        return Truth.TRUE  # every such box proved E <= 0 (vacuously when there is none)
    if saw_false and not saw_true and not undecided:
        return Truth.FALSE
    return Truth.UNDETERMINED


@pytest.mark.parametrize("saw_true,saw_false,undecided",
                         list(itertools.product([False, True], repeat=3)))
@pytest.mark.parametrize("total", [None, Interval(-2, -1), Interval(-1, 1), Interval(1, 2)])
def test_corrective_verdict_matches_the_specification(saw_true, saw_false, undecided, total):
    r = corrective_verdict(saw_true, saw_false, undecided, total)
    assert r.value is verdict_oracle(saw_true, saw_false, undecided)
    assert r.margin is total
    if r.value is not Truth.TRUE:
        assert r.reason  # every non-TRUE answer says why
    # the JSON form: null exactly for undetermined
    assert r.as_json() == (None if r.value is Truth.UNDETERMINED else bool(r.value))


# ----------------------------------------------------------------- classification table

REGIONS = [-1, 0, 1, 2, 3, 4, 5, 6]
ANSWERS = [Truth.TRUE, Truth.FALSE, Truth.UNDETERMINED]


def class_oracle(collision, d, entries):
    """docs/model.md, 'Configuration evaluation', written out independently.

    ``entries``: (region, corrective Truth or None) per compatible contact."""
    if collision == "colliding":
        return COLLIDING
    if collision == "possible":
        return AMBIGUOUS
    if not entries:
        return FREE
    moving = [(k, e) for k, e in entries if k != 0]  # M: the contacts not broken
    if not moving:
        return FREE
    ks = [k for k, _ in moving]
    if len(moving) == 1:
        motion_ok = 1 <= ks[0] <= 6
    else:
        motion_ok = len(set(ks)) == 1 and 1 <= ks[0] <= 4
    feasible = motion_ok and all(e is Truth.TRUE for _, e in moving)
    if feasible:
        return COMPLIANT
    return GUARDED if d else AMBIGUOUS


def _entry_options():
    out = [(-1, None), (0, None)]
    for k in range(1, 7):
        out += [(k, a) for a in ANSWERS]
        out.append((k, None))  # region > 0 without an error-corrective answer
    return out


def _build(collision, d, entries):
    cs = tuple(BasicContact("vertex-edge", i, "o", 0) for i in range(len(entries)))
    ident = ContactIdentification((0, 0, 0), cs, d, collision, cs)
    results = [ContactResult(cs[i], MotionRegion(k, None if k >= 0 else "undetermined"),
                             None if e is None else CorrectiveResult(e, None if e is Truth.TRUE else "why"))
               for i, (k, e) in enumerate(entries)]
    return ident, results


@pytest.mark.parametrize("n", [0, 1, 2, 3])
def test_classification_matches_the_table_on_every_combination(n):
    opts = _entry_options()
    checked = 0
    seen = set()
    for entries in itertools.product(opts, repeat=n):
        for d in (True, False):
            for collision in (("free", "possible", "colliding") if n <= 2 else ("free",)):
                ident, results = _build(collision, d, entries)
                got = classify_configuration((0, 0, 0), (0, -1, 0), ident, results).cls
                want = class_oracle(collision, d, entries)
                assert got == want, (collision, d, entries)
                seen.add(want)
                checked += 1
    assert checked >= len(opts) ** n * 2
    if n >= 2:
        assert seen >= {FREE, COMPLIANT, GUARDED, AMBIGUOUS}


def test_named_rows_of_the_table():
    """The rows issue 8 names, spelled out (they are also in the enumeration above)."""
    T, Fa = Truth.TRUE, Truth.FALSE
    # several distinguishable contacts that are not motion-feasible: GUARDED
    ident, res = _build("free", True, [(1, T), (2, T)])
    assert classify_configuration((0, 0, 0), (0, -1, 0), ident, res).cls == GUARDED
    # the same, not distinguishable: AMBIGUOUS
    ident, res = _build("free", False, [(1, T), (2, T)])
    assert classify_configuration((0, 0, 0), (0, -1, 0), ident, res).cls == AMBIGUOUS
    # several contacts in one region 4 (sliding): COMPLIANT; in region 5 (sticking): not
    ident, res = _build("free", False, [(4, T), (4, T)])
    assert classify_configuration((0, 0, 0), (0, -1, 0), ident, res).cls == COMPLIANT
    ident, res = _build("free", False, [(5, T), (5, T)])
    assert classify_configuration((0, 0, 0), (0, -1, 0), ident, res).cls == AMBIGUOUS
    # one contact not error-corrective, distinguishable: GUARDED
    ident, res = _build("free", True, [(3, Fa)])
    assert classify_configuration((0, 0, 0), (0, -1, 0), ident, res).cls == GUARDED


# ----------------------------------------------------------------- collision status


def _task(obj, obstacles, grip=None, tol="0"):
    d = {"object": {"vertices": obj, "tolerance": tol},
         "obstacle": obstacles,
         "control": {"damping": {"b": "1", "b_theta": "100"}, "friction": "0.3"},
         "path": {"configurations": [[0, 0, 0]], "step": "1"}}
    if grip:
        d["uncertainty"] = {"gripper": grip}
    return d


def _orient(a, b, c):
    v = (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])
    return (v > 0) - (v < 0)


class Degenerate(Exception):
    pass


def _strictly_inside(p, poly):
    """Exact even-odd test; Degenerate when p is on a boundary line through an edge."""
    inside = False
    n = len(poly)
    for i in range(n):
        a, b = poly[i], poly[(i + 1) % n]
        if _orient(a, b, p) == 0 and min(a[0], b[0]) <= p[0] <= max(a[0], b[0]) \
                and min(a[1], b[1]) <= p[1] <= max(a[1], b[1]):
            raise Degenerate
        if (a[1] > p[1]) != (b[1] > p[1]):
            x = a[0] + (p[1] - a[1]) * (b[0] - a[0]) / (b[1] - a[1])
            if x == p[0]:
                raise Degenerate
            if x > p[0]:
                inside = not inside
    return inside


def interiors_overlap(P, O):
    """Exact: do the interiors of two simple polygons (rational vertices) intersect?
    Raises Degenerate for a sample with a vertex on the other's boundary or collinear
    edges (then the sample is discarded)."""
    for i in range(len(P)):
        a, b = P[i], P[(i + 1) % len(P)]
        for j in range(len(O)):
            c, d = O[j], O[(j + 1) % len(O)]
            s = [_orient(a, b, c), _orient(a, b, d), _orient(c, d, a), _orient(c, d, b)]
            if 0 in s:
                if s[0] == s[1] == 0 or s[2] == s[3] == 0 or _touches(a, b, c, d):
                    raise Degenerate
                continue
            if s[0] != s[1] and s[2] != s[3]:
                return True
    return any(_strictly_inside(p, O) for p in P) or any(_strictly_inside(q, P) for q in O)


def _on_segment(p, a, b):
    return _orient(a, b, p) == 0 and min(a[0], b[0]) <= p[0] <= max(a[0], b[0]) \
        and min(a[1], b[1]) <= p[1] <= max(a[1], b[1])


def _touches(a, b, c, d):
    return _on_segment(c, a, b) or _on_segment(d, a, b) or _on_segment(a, c, d) or _on_segment(b, c, d)


def rational_rotation(rng, bound):
    """(cos, sin) of an exact rotation by an angle of magnitude <= bound: the rational
    point ((1-t²)/(1+t²), 2t/(1+t²)) of the unit circle has angle 2 atan t, and
    |2 atan t| <= 2|t| <= bound."""
    if bound == 0:
        return F(1), F(0)
    t = F(rng.randint(-1000, 1000), 1000) * F(bound) / 2
    return (1 - t * t) / (1 + t * t), 2 * t / (1 + t * t)


def disc_offset(rng, r):
    r = F(r)
    if r == 0:
        return F(0), F(0)
    while True:
        e = (F(rng.randint(-1000, 1000), 1000) * r, F(rng.randint(-1000, 1000), 1000) * r)
        if e[0] ** 2 + e[1] ** 2 <= r * r:
            return e


def realize(spec, c, rng):
    """One exact realization of sources (a) and (c) at measured c = (x, y, 0): the object
    polygon and the obstacle polygons in the world frame (obstacles here have no
    placement error; their tolerance is sampled)."""
    g = spec.get("uncertainty", {}).get("gripper", {"x": 0, "y": 0, "theta": 0})
    X, Y, TH = F(str(g["x"])), F(str(g["y"])), F(str(g["theta"]))
    dx = F(rng.randint(-1000, 1000), 1000) * X
    dy = F(rng.randint(-1000, 1000), 1000) * Y
    co, si = rational_rotation(rng, TH)
    tol = F(str(spec["object"].get("tolerance", "0")))
    obj = []
    for vx, vy in spec["object"]["vertices"]:
        e = disc_offset(rng, tol)
        px, py = F(str(vx)) + e[0], F(str(vy)) + e[1]
        obj.append((F(c[0]) + dx + co * px - si * py, F(c[1]) + dy + si * px + co * py))
    obs = []
    for ob in spec["obstacle"]:
        t = F(str(ob.get("tolerance", "0")))
        poly = []
        for vx, vy in ob["vertices"]:
            e = disc_offset(rng, t)
            poly.append((F(str(vx)) + e[0], F(str(vy)) + e[1]))
        obs.append(poly)
    return obj, obs


def sampled_overlaps(spec, c, rng, n):
    out = []
    tries = 0
    while len(out) < n and tries < 4 * n:
        tries += 1
        obj, obs = realize(spec, c, rng)
        try:
            out.append(any(interiors_overlap(obj, o) for o in obs))
        except Degenerate:
            continue
    return out


SQUARE = [[-1, -1], [1, -1], [1, 1], [-1, 1]]
BLOCK = {"name": "block", "vertices": [[0, -10], [10, -10], [10, 0], [0, 0]], "tolerance": "0.01"}
CORNER_SPEC = _task(SQUARE, [BLOCK], grip={"x": "0.05", "y": "0.05", "theta": "0.02"}, tol="0.01")


@pytest.mark.slow
def test_collision_status_agrees_with_sampled_realizations():
    """A grid of measured configurations around the corner and the top edge of a block,
    from well apart to deep inside. At each, 24 exact realizations: 'colliding' must
    overlap in all of them, 'free' with no touching pair in none of them, and a status
    of 'free' at an overlapping sample needs a touching feature pair (the overlap is then
    the contact the compliant controller keeps). The grid must reach all three answers."""
    task = parse_task(CORNER_SPEC)
    rng = random.Random(8)
    statuses = {}
    for cx in ["-1.3", "-1.04", "-0.98", "0.9", "1", "1.03", "3"]:
        for cy in ["1.3", "1.04", "0.97", "0.5", "-2"]:
            c = (F(cx), F(cy), F(0))
            r = identify_contacts(task, (Q(cx), Q(cy), 0))
            statuses.setdefault(r.collision, []).append((cx, cy))
            samples = sampled_overlaps(CORNER_SPEC, c, rng, 24)
            assert len(samples) >= 12
            if r.collision == "colliding":
                assert all(samples), (cx, cy)
            if r.collision == "free" and not r.touching:
                assert not any(samples), (cx, cy)
            if r.collision == "free" and any(samples):
                assert r.touching, (cx, cy)
    assert set(statuses) == {"free", "colliding", "possible"}, statuses


def test_corner_on_corner_is_possible():
    """The square's corner over the block's corner within the uncertainty: sampled exact
    realizations overlap the block in some cases and not in others, and the overlapping
    ones can reach the block only through an invalid contact (an object edge on the
    block's corner from inside). Neither 'free' nor 'colliding' is proven: 'possible'."""
    task = parse_task(CORNER_SPEC)
    for c in [("1.02", "1.02"), ("1", "1"), ("0.99", "1.02")]:
        r = identify_contacts(task, (Q(c[0]), Q(c[1]), 0))
        assert r.collision == "possible", (c, r.notes)
        samples = sampled_overlaps(CORNER_SPEC, (F(c[0]), F(c[1]), F(0)), random.Random(1), 40)
        assert any(samples) and not all(samples), c


# A triangle rotated by 1/3 rad: its vertex 1 sits at the irrational point 4(cos, sin)(1/3).
# VQ is a rational point within 2^-200 of it, far below what the 80-bit interval
# enclosures of the rotation can resolve.
TH = Q("1/3")


def _vertex_near():
    with ctx.workprec(400):
        vx, vy = 4 * arb(TH).cos(), 4 * arb(TH).sin()
        return tuple(F(int((v * 2 ** 200).floor().unique_fmpz()), 2 ** 200) for v in (vx, vy))


TRIANGLE = [[0, 0], [4, 0], [0, 4]]


def _spec_with(obstacle):
    return _task(TRIANGLE, [{"name": "o", "vertices": [[str(x), str(y)] for x, y in obstacle]}])


def test_undecidable_overlap_without_touching_pair_is_possible():
    """An obstacle square whose right edge lies on the vertical line through the rotated
    vertex (within 2^-200), but a whole unit above it: no feature pair can touch, yet the
    interval point-in-polygon test of that vertex cannot decide on which side of the
    edge's line it lies, so the nominal overlap is undetermined. 'free' is then not
    proven: the status must be 'possible'."""
    vx, vy = _vertex_near()
    square = [(vx - F(1, 2), vy + 1), (vx, vy + 1), (vx, vy + 2), (vx - F(1, 2), vy + 2)]
    task = parse_task(_spec_with(square))
    r = identify_contacts(task, (0, 0, TH))
    assert r.touching == () and r.contacts == ()
    assert r.collision == "possible", r.notes
    assert any("could not be decided" in n for n in r.notes)


def test_undecidable_overlap_through_a_valid_contact_is_free():
    """The rotated vertex on a wall's face (within 2^-200), the object outside the wall
    locally: the nominal overlap is undecidable but can only be the contact itself, a
    valid vertex-edge contact that may touch. Treated as contact: 'free', with the
    contact in S."""
    vx, vy = _vertex_near()
    wall = [(vx, vy - 1), (vx + 5, vy - 1), (vx + 5, vy + 1), (vx, vy + 1)]
    task = parse_task(_spec_with(wall))
    r = identify_contacts(task, (0, 0, TH))
    assert r.contacts == (BasicContact("vertex-edge", 1, "o", 3),)
    assert r.collision == "free", r.notes


U_SHAPE = {"name": "U", "vertices": [[-20, -10], [20, -10], [20, 10], [10, 10], [10, 0],
                                     [-10, 0], [-10, 10], [-20, 10]]}


def test_bar_through_an_arm_is_colliding():
    """A bar passes right through the left arm of a U (both its ends outside the arm, so
    the only evidence of the overlap is edges crossing) while its right end is 0.05 from
    the right arm's inner face (a valid contact that may touch). The crossings involve no
    feature pair that can touch, so every realization overlaps: 'colliding' (sampled
    realizations confirm). 'free' would call a bar stuck through a wall a contact."""
    bar = [[-25, 4], [9.95, 4], [9.95, 6], [-25, 6]]
    spec = _task(bar, [U_SHAPE], grip={"x": "0.1", "y": "0.1", "theta": "0"})
    task = parse_task(spec)
    r = identify_contacts(task, (0, 0, 0))
    assert r.touching, "the right end may touch the right arm"
    assert r.collision == "colliding", r.notes
    samples = sampled_overlaps(spec, (F(0), F(0), F(0)), random.Random(3), 20)
    assert len(samples) >= 10 and all(samples)


# ----------------------------------------------------------------- the certain contact mode


@pytest.mark.slow
def test_certain_mode_holds_at_every_point_of_the_enclosure():
    """pathval.motion.corrective.margins picks the reaction of the one mode certain over an
    enclosure of the contact forms: the mode code of pathval.contacts.mechanics.modes_and_labels
    (the vectorised rule, run here on one-element exact interval arrays). Oracle: sample each form independently inside its interval (the
    certified functions treat them as independent, so their guarantee covers every such
    point) and the friction in its interval, and decide the modes exactly there with
    pathval.contacts.mechanics.mode_validity on exact numbers (proven equal to the solved damping
    law in proofs/contact_modes.py). A returned mode must be valid at every sample (that
    it is then the only one is the uniqueness theorem of proofs/contact_modes.py, which
    needs consistent forms, not independent samples). The random enclosures must produce
    every mode and None."""
    from flint import fmpq

    from exactgeo import ExactIntervals
    from pathval.contacts.mechanics import (
        MODE_NONE,
        MODES,
        ContactForms,
        mode_validity,
        modes_and_labels,
    )

    def _certain_mode(f, mu):
        arr = ExactIntervals.from_interval
        fa = ContactForms(*(arr([getattr(f, k)]) for k in ("a", "beta", "gamma", "n_c", "t_c",
                                                            "P", "Q", "r")), (), ())
        code = int(modes_and_labels(fa, arr([mu]))[1][0])
        return None if code == MODE_NONE else MODES[code]

    rng = random.Random(88)
    seen = set()

    def iv(center, width):
        return Interval(Q(center) - Q(width) * Q(rng.random()), Q(center) + Q(width) * Q(rng.random()))

    def pick(i):
        return i.lo + (i.hi - i.lo) * fmpq(rng.randint(0, 1000), 1000)

    for _ in range(700):
        w = rng.choice([0, 0.01, 0.1, 0.5])
        a = iv(rng.uniform(0.5, 3), w)
        gamma = iv(rng.uniform(0.5, 3), w)
        fields = dict(a=a, beta=iv(rng.uniform(-1, 1), w), gamma=gamma,
                      n_c=iv(rng.uniform(-1, 0.5), w), t_c=iv(rng.uniform(-1, 1), w),
                      P=iv(rng.uniform(-1, 1), w), Q=iv(rng.uniform(-1.5, 1.5), w),
                      r=iv(0, 1), N=(iv(0, 1), iv(0, 1), iv(0, 1)), T=(iv(0, 1), iv(0, 1), iv(0, 1)))
        mu = iv(rng.uniform(0, 1), rng.choice([0, 0.05, 0.3]))
        mu = Interval(max(mu.lo, 0), max(mu.hi, 0))
        f = ContactForms(**fields)
        m = _certain_mode(f, mu)
        seen.add(m)
        if m is None:
            continue
        for _ in range(10):
            pt = ContactForms(**{k: (tuple(pick(x) for x in v) if isinstance(v, tuple) else pick(v))
                                 for k, v in fields.items()})
            mu_pt = pick(mu)
            valid = mode_validity(pt, mu_pt)
            assert valid[m] is Truth.TRUE, (m, fields, mu)
    assert seen >= {None, "break", "stick", "slide+", "slide-"}, seen


# ----------------------------------------------------------------- nominal overlap predicates


def _crossing_oracle(a0, a1, b0, b1):
    """Exact: do the open segments a0a1 and b0b1 cross at one point interior to both?"""
    s = [_orient(a0, a1, b0), _orient(a0, a1, b1), _orient(b0, b1, a0), _orient(b0, b1, a1)]
    return s[0] * s[1] < 0 and s[2] * s[3] < 0


def test_proper_crossing_and_strict_inside_match_exact_oracles():
    """The certified building blocks of the nominal overlap test
    (exactgeo.polygons.segments_cross_properly, point_strictly_inside), on exact point boxes
    (their answers must then be decided and exact): a proper crossing excludes touching
    (an endpoint on the other segment, a T-junction) and collinear overlap; strictly
    inside excludes the boundary. Points are on a small integer grid, so touching and
    collinear cases are frequent."""
    from exactgeo import ExactIntervals, point_strictly_inside as _point_strictly_inside
    from exactgeo.polygons import segments_cross_properly
    from pathval.contacts import geometry as gm

    def _proper_crossing(*boxes):
        coords = [ExactIntervals.from_interval([b[k]]) for b in boxes for k in (0, 1)]
        v = int(segments_cross_properly(*coords)[0])
        return Truth.TRUE if v > 0 else (Truth.FALSE if v < 0 else Truth.UNDETERMINED)

    rng = random.Random(5)
    kinds = {True: 0, False: 0}
    touching = 0
    for _ in range(1500):
        pts = [(F(rng.randint(-3, 3)), F(rng.randint(-3, 3))) for _ in range(4)]
        if pts[0] == pts[1] or pts[2] == pts[3]:
            continue
        want = _crossing_oracle(*pts)
        got = _proper_crossing(*(gm.box(p) for p in pts))
        assert got is Truth.of(want), pts
        kinds[want] += 1
        touching += (not want) and _touches(*pts)
    assert kinds[True] > 100 and touching > 100, (kinds, touching)
    polys = [[(0, 0), (4, 0), (4, 3), (0, 3)], [(0, 0), (4, 0), (2, 1), (4, 4), (0, 4)],
             [(-2, -2), (2, -2), (0, 2)]]
    for poly in polys:
        P = [(F(x), F(y)) for x, y in poly]
        for x in range(-3, 6):
            for y in range(-3, 6):
                pt = (F(x, 2), F(y, 2))
                try:
                    want = _strictly_inside(pt, P)
                except Degenerate:
                    want = False  # on the boundary: not strictly inside
                got = _point_strictly_inside(gm.box(pt), [gm.box(p) for p in P])
                assert got is Truth.of(want), (poly, pt)


@pytest.mark.slow
def test_region_label_holds_at_every_point_of_the_enclosure():
    """pathval.contacts.mechanics.region_label on interval forms (what pathval.motion.regions certifies):
    a label k >= 0 must be the exact label at every point sampled independently inside
    the enclosure (and in the friction interval); the random enclosures must give every
    label 0..6 and -1."""
    from flint import fmpq

    from pathval.contacts.mechanics import ContactForms, region_label

    rng = random.Random(89)
    seen = set()

    def iv(center, width):
        return Interval(Q(center) - Q(width) * Q(rng.random()), Q(center) + Q(width) * Q(rng.random()))

    def pick(i):
        return i.lo + (i.hi - i.lo) * fmpq(rng.randint(0, 1000), 1000)

    for _ in range(500):
        w = rng.choice([0, 0.01, 0.1, 0.5])
        fields = dict(a=iv(rng.uniform(0.5, 3), w), beta=iv(rng.uniform(-1, 1), w),
                      gamma=iv(rng.uniform(0.5, 3), w), n_c=iv(rng.uniform(-1, 0.5), w),
                      t_c=iv(rng.uniform(-1, 1), w), P=iv(rng.uniform(-1, 1), w),
                      Q=iv(rng.uniform(-1.5, 1.5), w), r=iv(rng.uniform(-1, 1), w),
                      N=(iv(0, 1), iv(0, 1), iv(0, 1)), T=(iv(0, 1), iv(0, 1), iv(0, 1)))
        mu = iv(rng.uniform(0, 1), rng.choice([0, 0.05, 0.3]))
        mu = Interval(max(mu.lo, 0), max(mu.hi, 0))
        k = region_label(ContactForms(**fields), mu)
        seen.add(k)
        if k < 0:
            continue
        for _ in range(10):
            pt = ContactForms(**{n: (tuple(pick(x) for x in v) if isinstance(v, tuple) else pick(v))
                                 for n, v in fields.items()})
            assert region_label(pt, pick(mu)) == k, (k, fields, mu)
    assert seen >= set(range(-1, 7)), seen
    # The documented contract covers every point of the box, also one where a single mode
    # is not excluded but not proven: frictionless, Q = 0, P of either sign. At P < 0 no
    # mode holds (the forms of a real contact never give that point: a P - beta Q =
    # -(a gamma - beta^2) n_c > 0), so the label must be -1, not "stick".
    f = ContactForms(a=Interval(1), beta=Interval(0), gamma=Interval(1), n_c=Interval(-1),
                     t_c=Interval(0), P=Interval(-1, 1), Q=Interval(0), r=Interval(1),
                     N=(Interval(0),) * 3, T=(Interval(0),) * 3)
    assert region_label(f, Interval(0)) == -1
