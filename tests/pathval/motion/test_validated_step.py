"""The validated step (pathval.motion.validated) against closed-form solutions.

Every claim of the module is checked against an exact or certified (arb, then outward
rational) evaluation of the true solution: samples of the initial box (corners, middle) and
of time; a sample is "inside" a box only if its whole certified enclosure is.
"""


import numpy as np
from flint import arb, ctx, fmpq

from exactgeo import CertifiedFloats, Interval
from exactgeo.intervals import arb_to_interval
from exactgeo.signs import Truth
from pathval.motion.validated import (
    DEFAULT_BITS, DEFAULT_INFLATE, EMPTY, LinearConstraint, a_priori_enclosure, as_box,
    autonomous, box_add, box_in_interior, box_scale, box_within, certainly_moving, contract,
    dot, mean_value_end, step, step_end, widen,
)

Q = fmpq


def _inside(values, box):
    """Is every certified value (an arb ball per coordinate) inside the box?"""
    return all(b.contains(arb_to_interval(v)) for v, b in zip(values, box))


def _samples(D0):
    """Corners and the middle of a box (exact rationals)."""
    corners = [[]]
    for x in D0:
        corners = [c + [v] for c in corners for v in (x.lo, x.hi)]
    return corners + [[x.mid for x in D0]]


def _check_invariant(D0, h, F, A):
    """What a closed a priori enclosure claims, recomputed here: tube = D0 + [0,h]·F(E) and
    tube ⊆ int E (exact)."""
    v = as_box(F(A.box, A.times))
    assert A.velocity == v
    assert A.tube == box_add(as_box(D0), box_scale(Interval(0, h), v))
    assert box_in_interior(A.tube, A.box)


def test_constant_velocity_is_exact():
    """δ̇ ∈ a (a constant box): the tube is exactly D0 + [0, h]·a, D1 exactly D0 + h·a, and E
    exactly the first candidate (the tube widened once, rounded outward). Fails if the
    end enclosure, the tube or the widening formula is wrong, or E does not strictly
    contain the tube."""
    a = (Interval(1, 2), Interval(Q(-1, 3), 0), Interval(0))
    D0 = as_box([(0, Q(1, 10)), (1, 1), (Q(-1, 7), Q(1, 7))])
    F = autonomous(lambda E: a)
    h = Q(3, 4)
    A = a_priori_enclosure(D0, h, F)
    assert A.closed and A.iterations == 1
    tube = tuple(d + Interval(0, h) * v for d, v in zip(D0, a))
    assert A.tube == tube
    assert A.box == widen(tube, *DEFAULT_INFLATE, DEFAULT_BITS)
    assert box_in_interior(tube, A.box)
    assert step_end(D0, h, A.velocity) == tuple(d + h * v for d, v in zip(D0, a))
    S = step(D0, h, F)
    assert S.complete and len(S.pieces) == 1 and S.end == tuple(d + h * v for d, v in zip(D0, a))


def test_contraction_contains_the_exponential():
    """δ̇ = −k δ, solution x0·e^{−kt}: every sampled solution lies in each piece's tube at
    sampled times and in its end enclosure. Fails if a piece's tube or end misses the
    solution (a wrong sign in the interval product, D1 computed with F(D0) instead of F(E),
    a piece starting from the wrong box)."""
    k = Q(3, 2)
    D0 = as_box([(1, Q(11, 10)), (Q(-1, 2), Q(-1, 4))])
    F = autonomous(lambda E: tuple(-k * x for x in E))
    S = step(D0, 2, F, end_bits=64)
    assert S.complete and S.pieces[0].times.lo == 0 and S.pieces[-1].times.hi == 2
    for p in S.pieces:
        _check_invariant(p.start, p.times.width, F, a_priori_enclosure(
            p.start, p.times.width, F, t0=p.times.lo))
    ctx.prec = 128
    for x0 in _samples(D0):
        for p in S.pieces:
            for j in range(5):
                t = p.times.lo + p.times.width * j / 4
                val = [arb(c) * (arb(-k * t)).exp() for c in x0]
                assert _inside(val, p.tube), (x0, t)
            end = [arb(c) * (arb(-k * p.times.hi)).exp() for c in x0]
            assert _inside(end, p.end)
    # the first-order step never narrows a box (width D1 = width D0 + h·width F(E)): the
    # errors are absorbed by contract(), not by the step
    for p in S.pieces:
        assert all(e.width >= s.width for e, s in zip(p.end, p.start))


def test_rotation_on_a_fine_grid():
    """δ̇ = A δ with A the rotation generator ω[[0, −1], [1, 0]]: exp(tA) x0 on a grid of
    200 times lies in the a priori box and the tube of its piece, and at piece ends in D1.
    Fails if the step loses the coupling between coordinates, the pieces do not tile the
    time interval, or the wrapping is mis-handled unsoundly."""
    w = Q(2)
    D0 = as_box([(1, Q(101, 100)), (0, Q(1, 100))])
    F = autonomous(lambda E: (-w * E[1], w * E[0]))
    T = Q(1, 2)
    S = step(D0, T, F, end_bits=64)
    assert S.complete
    assert all(a.times.hi == b.times.lo for a, b in zip(S.pieces, S.pieces[1:]))
    ctx.prec = 128

    def sol(x0, t):
        c, s = (arb(w * t)).cos(), (arb(w * t)).sin()
        return [c * x0[0] - s * x0[1], s * x0[0] + c * x0[1]]

    for x0 in _samples(D0):
        for i in range(201):
            t = T * i / 200
            p = next(p for p in S.pieces if p.times.lo <= t <= p.times.hi)
            assert _inside(sol(x0, t), p.tube) and _inside(sol(x0, t), p.box), (x0, t)
        for p in S.pieces:
            assert _inside(sol(x0, p.times.hi), p.end)


def _minus_sign(E):
    """An enclosure of the Filippov velocities of δ̇ = −sign(δ) over a box: −1 where δ > 0,
    +1 where δ < 0, the hull [−1, 1] when the box meets 0 (sliding at 0)."""
    out = []
    for x in E:
        out.append(Interval(-1) if x.lo > 0 else Interval(1) if x.hi < 0 else Interval(-1, 1))
    return tuple(out)


def test_switched_sliding_system():
    """δ̇ = −sign(δ) (Filippov: x(t) = sign(x0)·max(|x0| − t, 0), sliding at 0 afterwards),
    plus a drift ẏ = 1: every sample of the solution lies in the tube of its piece and at
    the end in D1, and a closed a priori box satisfies its own inclusion (the first
    candidate here does not close: E₁ meets 0, so F(E₁) = [−1, 1]). Fails if the step
    accepts an unverified candidate or the end enclosure misses the sliding solution."""
    D0 = as_box([(Q(1, 8), Q(1, 4)), (0, 0)])
    F = autonomous(lambda E: (_minus_sign(E)[0], Interval(1)))
    A = a_priori_enclosure(D0, Q(1, 2), F)
    assert A.closed and A.iterations >= 2
    _check_invariant(D0, Q(1, 2), F, A)
    for D in (D0, as_box([(Q(-1, 4), Q(1, 2)), (0, 0)])):
        S = step(D, 1, F)
        assert S.complete
        for x0 in _samples(D):
            for p in S.pieces:
                for j in range(9):
                    t = p.times.lo + p.times.width * j / 8
                    x = (1 if x0[0] > 0 else -1) * max(abs(x0[0]) - t, Q(0))
                    assert p.tube[0].contains(x) and p.tube[1].contains(x0[1] + t), (x0, t)
            x1 = (1 if x0[0] > 0 else -1) * max(abs(x0[0]) - 1, Q(0))
            assert S.end[0].contains(x1) and S.end[1].contains(x0[1] + 1)
        assert S.end[0].contains(0)


def test_blow_up_is_not_closed_then_halving_succeeds():
    """δ̇ = δ² from x0 ∈ [1, 11/10] blows up before t = 10/11 < 1: no box exists for h = 1,
    so the a priori enclosure must report NotClosed (a box would be a false claim); the
    step to 1/2 closes only after halving, and 1/(1/x0 − t) lies in every tube and end.
    With h = 1 the step stops before the blow-up and reports the failing piece. Fails if a
    non-closing iteration is returned as a box, or the halving loses the tiling."""
    D0 = as_box([(1, Q(11, 10))])
    F = autonomous(lambda E: (E[0].square(),))
    A = a_priori_enclosure(D0, 1, F)
    assert not A.closed and A.reason
    S = step(D0, Q(1, 2), F, end_bits=64)
    assert S.complete and len(S.pieces) > 1
    assert S.pieces[0].times.lo == 0 and S.pieces[-1].times.hi == Q(1, 2)
    assert all(a.times.hi == b.times.lo for a, b in zip(S.pieces, S.pieces[1:]))
    for x0 in (Q(1), Q(21, 20), Q(11, 10)):
        for p in S.pieces:
            for j in range(5):
                t = p.times.lo + p.times.width * j / 4
                assert p.tube[0].contains(1 / (1 / x0 - t))
            assert p.end[0].contains(1 / (1 / x0 - p.times.hi))
    S = step(D0, 1, F, max_depth=6, end_bits=64)
    assert not S.complete and S.failure.times.lo < Q(10, 11)
    assert (S.pieces[-1].times.hi if S.pieces else 0) == S.failure.times.lo


def test_velocity_from_float_arrays_and_unbounded():
    """F may return CertifiedFloats arrays (exact float bounds); an infinite bound or a
    singular enclosure makes the step not closed, never a box. Fails if float bounds are
    converted inexactly or an unbounded velocity is accepted."""
    F = autonomous(lambda E: CertifiedFloats(np.array([0.5, -0.25]), np.array([0.75, 0.0])))
    A = a_priori_enclosure([0, 0], 1, F)
    assert A.closed and A.velocity == (Interval(Q(1, 2), Q(3, 4)), Interval(Q(-1, 4), 0))
    Finf = autonomous(lambda E: CertifiedFloats(np.array([0.0]), np.array([np.inf])))
    assert not a_priori_enclosure([0], 1, Finf).closed
    Fsing = autonomous(lambda E: (Interval(1) / E[0],))
    assert not a_priori_enclosure([(-1, 1)], 1, Fsing).closed


def _brute_range(D, a, lo, hi, i):
    """Exact min/max of δ_i over D ∩ {lo <= a·δ <= hi} (2-D): the vertices of the polygon
    are the box corners inside the slab and the slab lines' crossings of the box edges."""
    pts = [(x, y) for x in (D[0].lo, D[0].hi) for y in (D[1].lo, D[1].hi)]
    for c in (lo, hi):
        for x in (D[0].lo, D[0].hi):
            if a[1] != 0:
                pts.append((x, (c - a[0] * x) / a[1]))
        for y in (D[1].lo, D[1].hi):
            if a[0] != 0:
                pts.append(((c - a[1] * y) / a[0], y))
    ok = [p for p in pts if D[0].contains(p[0]) and D[1].contains(p[1])
          and lo <= a[0] * p[0] + a[1] * p[1] <= hi]
    return (min(p[i] for p in ok), max(p[i] for p in ok)) if ok else None


def test_linear_contraction_is_the_exact_hull():
    """One linear constraint on a 2-D box: the contracted box is exactly the bounding box of
    the polygon D ∩ {a·δ ∈ [lo, hi]} (brute-force vertex enumeration), EMPTY exactly when
    the polygon is empty. Fails if the backward step uses contracted coordinates wrongly,
    a sign of a_i is mishandled, or a feasible point is lost."""
    import random
    rng = random.Random(23)
    r = lambda: Q(rng.randint(-6, 6), rng.randint(1, 4))  # noqa: E731
    for _ in range(300):
        D = tuple(Interval(min(u, v), max(u, v)) for u, v in ((r(), r()), (r(), r())))
        a = (r(), r())
        lo, hi = sorted((r(), r()))
        got = contract(D, LinearConstraint(a, lo, hi))
        want = [_brute_range(D, a, lo, hi, i) for i in (0, 1)]
        if want[0] is None:
            assert got is EMPTY, (D, a, lo, hi)
            continue
        assert got == tuple(Interval(*w) for w in want), (D, a, lo, hi, got, want)
    # half-spaces and the box constraint
    D = as_box([(0, 1), (0, 1)])
    assert contract(D, LinearConstraint((1, 1), None, Q(1, 2))) == as_box([(0, Q(1, 2))] * 2)
    assert contract(D, LinearConstraint((1, 0), 2, None)) is EMPTY and not EMPTY
    assert contract(D, [None, Interval(Q(1, 2), 3)]) == as_box([(0, 1), (Q(1, 2), 1)])
    assert contract(D, [(2, 3), None]) is EMPTY
    assert dot((1, -2), D) == Interval(-2, 1)


def test_certainly_moving():
    """The jam predicate: TRUE iff the lower bound of the velocity along u is > 0, FALSE iff
    its upper bound is <= 0. Fails if a velocity enclosure reaching 0 is called moving."""
    assert certainly_moving(Interval(Q(1, 1000), 1)) is Truth.TRUE
    assert certainly_moving(Interval(0, 1)) is Truth.UNDETERMINED
    assert certainly_moving(Interval(-1, 0)) is Truth.FALSE
    assert certainly_moving(dot((1, 0, 0), as_box([(Q(1, 2), 1), (-5, 5), (0, 0)]))) is Truth.TRUE
    assert box_within(as_box([(0, 1)]), as_box([(0, 1)]))


def test_a_tube_touching_the_box_is_not_closed():
    """The theorem needs D0 + [0, h]·F(E) inside the *interior* of E: with F(E) = [0, E.hi]
    from D0 = {0}, h = 1, the tube always reaches E's upper bound exactly, so no candidate
    is accepted. Fails if the verification is the non-strict inclusion (which the
    counterexample of the module docstring shows unsound without regularity of F)."""
    F = autonomous(lambda E: (Interval(0, E[0].hi),))
    A = a_priori_enclosure([0], 1, F)
    assert not A.closed and A.iterations == 8


def test_mean_value_end_contracts_and_encloses():
    """With the Jacobian (one smooth mode) the end enclosure φ(c) + Y·(D0 − c) follows a
    contracting flow: δ̇ = −(3/2)δ over 64 pieces of 1/32 ends narrower than it started
    (the first-order D0 + h·F(E) only widens) and holds x0·e^{−3t/2}; δ̇ = δ² (J = 2δ)
    holds the exact rational flow x0/(1 − t·x0) at every piece end; the rotation holds its
    exact flow. Fails if Y misses ∂φ/∂δ0 (a wrong variational system, J taken over D0
    instead of E), the centre step is wrong, or the intersection with step_end drops it."""
    k = Q(3, 2)
    F = autonomous(lambda E: tuple(-k * x for x in E))
    D0 = as_box([(1, Q(11, 10))])
    D, ctx.prec = D0, 128
    for i in range(64):
        S = step(D, Q(1, 32), F, t0=Q(i, 32), J=lambda E, T: [[-k]], end_bits=64)
        assert S.complete and len(S.pieces) == 1
        D = S.end
    assert D[0].width < D0[0].width / 5
    for x0 in (Q(1), Q(21, 20), Q(11, 10)):
        assert _inside([arb(x0) * arb(-3).exp()], D)
    Fsq = autonomous(lambda E: (E[0].square(),))
    D = as_box([(1, Q(11, 10))])
    for i in range(8):
        A = a_priori_enclosure(D, Q(1, 16), Fsq, t0=Q(i, 16))
        mv = mean_value_end(D, Q(1, 16), Fsq, lambda E, T: [[2 * E[0]]], A)
        assert mv is not None and box_within(mv, step_end(D, Q(1, 16), A.velocity))
        D = mv
        t = Q(i + 1, 16)
        for x0 in (Q(1), Q(21, 20), Q(11, 10)):
            assert D[0].contains(x0 / (1 - t * x0))
    w = Q(2)
    Fr = autonomous(lambda E: (-w * E[1], w * E[0]))
    Dr = as_box([(1, Q(102, 100)), (0, Q(1, 100))])  # unequal widths: coordinates not swapped
    S = step(Dr, Q(1, 2), Fr, J=lambda E, T: [[0, -w], [w, 0]], end_bits=64)
    assert S.complete
    for x0 in _samples(Dr):
        for p in S.pieces:
            c, s = arb(w * p.times.hi).cos(), arb(w * p.times.hi).sin()
            assert _inside([c * x0[0] - s * x0[1], s * x0[0] + c * x0[1]], p.end)


def test_mean_value_end_needs_the_a_priori_jacobian():
    """δ̇ = −kδ from D0 = [−1, 1] (centre 0, so φ(c) = 0 exactly): the end must hold
    ±e^{−kh}, which exceeds 1 − kh — the value of Y without its own a priori enclosure
    (Y = I + h·J instead of I + h·J·Y_E). And J is evaluated over the a priori box E,
    not over D0 (trajectories from D0 leave D0). Fails on either shortcut."""
    k, h = Q(3, 2), Q(1, 4)
    F = autonomous(lambda E: tuple(-k * x for x in E))
    seen = []
    J = lambda E, T: seen.append(E) or [[-k]]  # noqa: E731
    D0 = as_box([(-1, 1)])
    A = a_priori_enclosure(D0, h, F)
    mv = mean_value_end(D0, h, F, J, A)
    ctx.prec = 128
    assert _inside([arb(-k * h).exp()], mv) and _inside([-arb(-k * h).exp()], mv)
    assert mv[0].width < step_end(D0, h, A.velocity)[0].width
    assert seen and all(E == A.box for E in seen)


def test_free_space_carries_the_box_unchanged():
    """F = 0 (free space: the deviation is carried unchanged): the end of a step is exactly
    D0, first-order and mean-value (J = 0) alike, on a box of unequal widths. Fails if the
    end widens a motionless box or the mean-value form mixes up coordinates."""
    D0 = as_box([(0, 1), (Q(-1, 3), 2), (0, 0)])
    F = autonomous(lambda E: (Interval(0),) * 3)
    A = a_priori_enclosure(D0, 5, F)
    assert step_end(D0, 5, A.velocity) == D0
    assert mean_value_end(D0, 5, F, lambda E, T: [[0] * 3] * 3, A) == D0
    assert step(D0, 5, F).end == D0 and step(D0, 5, F, J=lambda E, T: [[0] * 3] * 3).end == D0


def test_time_dependent_velocity_uses_the_piece_times():
    """δ̇ = t (F(E, T) = T, as the tube's F depends on the nominal path over the piece), from
    t0 = 1: δ(t) = δ0 + (t² − 1)/2 lies in every tube and end; the halving keeps absolute
    times. Fails if F is given the wrong time interval (relative instead of absolute, the
    whole step instead of the piece) or t0 is dropped."""
    F = lambda E, T: (T,)  # noqa: E731
    D0 = as_box([(0, Q(1, 10))])
    S = step(D0, 2, F, t0=1, max_depth=4)
    assert S.complete and S.pieces[0].times.lo == 1 and S.pieces[-1].times.hi == 3
    for x0 in (Q(0), Q(1, 10)):
        for p in S.pieces:
            for j in range(5):
                t = p.times.lo + p.times.width * j / 4
                assert p.tube[0].contains(x0 + (t * t - 1) / 2)
            assert p.end[0].contains(x0 + (p.times.hi ** 2 - 1) / 2)
    seen = []
    step(D0, 2, lambda E, T: seen.append(T) or (Interval(1),), t0=1)
    assert seen and all(T == Interval(1, 3) for T in seen)
