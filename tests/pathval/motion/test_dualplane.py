"""Unit properties of pathval.motion.decomposition (§4.1) and pathval.motion.dualplane (§4.2).

The label-level comparison with the exact damping solution lives in
``test_motion_oracle.py``; here each construction is checked against an independent
formula: the frame's orthogonality and handedness, the decomposition identities and the
resulting motion (against the closed-form damping solution, recomputed here with
Fractions), the partition's points and lines (against exactgeo's generic constructions
``line_through``/``dual_point``/``dual_line``), that the seven regions partition the signed
plane, the input errors, and the drawing.
"""

from __future__ import annotations

import math
from pathlib import Path
from fractions import Fraction as F

import pytest
from hypothesis import assume, given
from hypothesis import strategies as st

from exactgeo import HPoint, Q, dual_line, dual_point, line_through
from exactgeo.errors import DegenerateError, ExactGeoError, InvalidNumberError
from pathval.motion.decomposition import (
    BREAK,
    STICK,
    ContactInputError,
    IllPosedContactError,
    contact_frame,
    decompose,
    region_by_decomposition,
    valid_modes,
)
from pathval.motion.dualplane import (
    DualPartition,
    classify_dual_point,
    partition,
    region_by_dual_plane,
)

fr_ = st.fractions
pairs = st.tuples(fr_(-6, 6, max_denominator=40), fr_(-6, 6, max_denominator=40))
normals = st.tuples(fr_(-3, 3, max_denominator=40), fr_(-3, 3, max_denominator=40)).filter(
    lambda n: n != (0, 0))
mus = fr_(0, 2, max_denominator=40)
bs = fr_(F(1, 5), 5, max_denominator=40)
bts = fr_(F(1, 5), 60, max_denominator=40)
cmds = st.tuples(fr_(-3, 3, max_denominator=40), fr_(-3, 3, max_denominator=40),
                 fr_(-1, 1, max_denominator=40))


def dot(u, w):
    return sum(x * y for x, y in zip(u, w))


def det3(u, v, w):
    return (u[0] * (v[1] * w[2] - v[2] * w[1]) - u[1] * (v[0] * w[2] - v[2] * w[0])
            + u[2] * (v[0] * w[1] - v[1] * w[0]))


# ----------------------------------------------------------------------------------------
# the frame and the decomposition


@pytest.mark.slow  # 2-5 s in the quick selection
@given(pairs, normals, mus, bs, bts)
def test_frame_is_orthogonal_and_right_handed(d, nu, mu, b, bt):
    """e_r = B t_r, e_p, N pairwise orthogonal in <u, w> = uᵀB⁻¹w; det[e_r, e_p, N] > 0
    (right-handed; B^(-1/2) has positive determinant); <T, e_p> > 0 (S+ = +t̂). Fails on a
    frame built with the Euclidean metric or with t_p = t_r × n."""
    fr = contact_frame(d, nu, mu, b, bt)
    ip = fr.inner
    assert ip(fr.e_r, fr.N) == 0 and ip(fr.e_p, fr.N) == 0 and ip(fr.e_p, fr.e_r) == 0
    assert det3(fr.e_r, fr.e_p, fr.N) > 0
    assert ip(fr.T, fr.e_p) > 0
    assert dot(fr.N, fr.t_r) == 0 and dot(fr.T, fr.t_r) == 0
    assert fr.well_posed == (fr.mu * abs(ip(fr.N, fr.T)) < ip(fr.N, fr.N))


def damping_motion(d, nu, mu, b, bt, v):
    """The closed-form damping solution's motion v_o for the unique valid mode (None when
    the contact is ill-posed or the mode is not unique). Independent of pathval."""
    d, nu, v = [tuple(F(x) for x in t) for t in (d, nu, v)]
    mu, b, bt = F(mu), F(b), F(bt)
    N = (nu[0], nu[1], d[0] * nu[1] - d[1] * nu[0])
    T = (nu[1], -nu[0], -d[0] * nu[0] - d[1] * nu[1])
    Ad = (1 / b, 1 / b, 1 / bt)
    g = (b * v[0], b * v[1], bt * v[2])

    def A(u, w):
        return sum(x * y * a for x, y, a in zip(u, w, Ad))

    if mu * abs(A(N, T)) >= A(N, N):
        return None
    if A(N, g) >= 0:
        return "break", tuple(x * a for x, a in zip(g, Ad))
    det = A(N, N) * A(T, T) - A(N, T) ** 2
    fn = (-A(N, g) * A(T, T) + A(N, T) * A(T, g)) / det
    ft = (-A(N, N) * A(T, g) + A(N, T) * A(N, g)) / det
    out = []
    if fn >= 0 and abs(ft) <= mu * fn:
        w = tuple(x + fn * y + ft * z for x, y, z in zip(g, N, T))
        out.append(("stick", tuple(x * a for x, a in zip(w, Ad))))
    for s in (1, -1):
        D = tuple(x - s * mu * y for x, y in zip(N, T))
        f = -A(N, g) / A(N, D)
        w = tuple(x + f * y for x, y in zip(g, D))
        if f >= 0 and s * A(T, w) > 0:
            out.append(("slide+" if s > 0 else "slide-", tuple(x * a for x, a in zip(w, Ad))))
    return out[0] if len(out) == 1 else None


@pytest.mark.slow  # 2-5 s in the quick selection
@given(pairs, normals, mus, bs, bts, cmds)
def test_decomposition_identities_and_motion(d, nu, mu, b, bt, v):
    """g_A = g_f + g_tr, g_f ∈ Π_f, g_tr ∥ e_r; Proposition 2's factor is 1; g_N is
    tangent; and the motion A g_N and the mode equal the closed-form damping solution.
    Fails when Proposition 1 projects onto the wrong edge or along the wrong direction."""
    fr = contact_frame(d, nu, mu, b, bt)
    assume(fr.well_posed)
    dc = decompose(d, nu, mu, b, bt, v)
    assert tuple(x + y for x, y in zip(dc.g_f, dc.g_tr)) == dc.g_A
    assert dot(dc.g_f, fr.t_r) == 0
    assert all(dc.g_tr[i] * fr.e_r[j] == dc.g_tr[j] * fr.e_r[i] for i in range(3) for j in range(3))
    ref = damping_motion(d, nu, mu, b, bt, v)
    assume(ref is not None)
    mode, vo = ref
    assert dc.mode == mode
    assert tuple(map(fmpq_to_f, dc.v_o)) == vo
    if mode != BREAK:
        assert dc.lam == 1
        assert fr.inner(dc.g_N, fr.N) == 0
    if mode == STICK:
        assert dc.inside_cone and dc.g_N == dc.g_tr  # pure rotation about p


def fmpq_to_f(x):
    return F(int(x.p), int(x.q))


def test_decompose_refuses_an_ill_posed_contact():
    """Proposition 1 is undefined for a jamming contact (μ|⟨N,T⟩| >= ⟨N,N⟩); decompose
    says so with IllPosedContactError, while region_by_decomposition still answers (the
    single valid mode or −1). Fails if decompose returns a label there."""
    d, nu, mu, b, bt = (-4, 4), (0, 1), 2, 1, 1
    assert not contact_frame(d, nu, mu, b, bt).well_posed
    with pytest.raises(IllPosedContactError):
        decompose(d, nu, mu, b, bt, (0, -1, 0))
    modes = valid_modes(d, nu, mu, b, bt, (0, -1, 0))
    k = region_by_decomposition(d, nu, mu, b, bt, (0, -1, 0))
    assert (k == -1) == (sum(modes.values()) != 1)
    assert region_by_dual_plane(d, nu, mu, b, bt, (0, -1, 0)) == k


def test_known_physical_cases():
    """A vertex below r on a floor (d = (0, −1), ν = (0, 1), t̂ = (1, 0)): pushing down
    sticks with zero torque about p (6); pushing right and down without friction slides
    along +x while the torque about p is clockwise (1 = S+R−); pushing left, 3·(S−) with a
    CCW torque; pulling up breaks (0). Fails on a sign slip in S or R."""
    d, nu, b, bt = (0, -1), (0, 1), 1, 1
    for fn in (region_by_decomposition, region_by_dual_plane):
        assert fn(d, nu, F(1, 2), b, bt, (0, -1, 0)) == 6
        assert fn(d, nu, 0, b, bt, (1, -1, 0)) == 1
        assert fn(d, nu, 0, b, bt, (-1, -1, 0)) == 3
        assert fn(d, nu, F(1, 2), b, bt, (0, 1, 0)) == 0
        assert fn(d, nu, F(1, 2), b, bt, (0, -1, F(1, 10))) == 6  # CCW spin: R+
        assert fn(d, nu, F(1, 2), b, bt, (0, -1, F(-1, 10))) == 5


def test_input_errors():
    """Bad input raises a typed error (an ExactGeoError) with one clear message."""
    with pytest.raises(DegenerateError, match="zero vector"):
        region_by_decomposition((1, 0), (0, 0), 1, 1, 1, (0, 0, 0))
    with pytest.raises(ContactInputError, match="b > 0"):
        region_by_dual_plane((1, 0), (0, 1), 1, 0, 1, (0, 0, 0))
    with pytest.raises(ContactInputError, match="b_theta > 0"):
        partition((1, 0), (0, 1), 1, 1, -2)
    with pytest.raises(ContactInputError, match=">= 0"):
        decompose((1, 0), (0, 1), -1, 1, 1, (0, 0, 0))
    with pytest.raises(ContactInputError, match="pair"):
        contact_frame((1, 0, 0), (0, 1), 1, 1, 1)
    with pytest.raises(ContactInputError, match="triple"):
        region_by_dual_plane((1, 0), (0, 1), 1, 1, 1, (0, 0))
    with pytest.raises(InvalidNumberError):
        region_by_decomposition((math.nan, 0), (0, 1), 1, 1, 1, (0, 0, 0))
    for exc in (ContactInputError, IllPosedContactError):
        assert issubclass(exc, ExactGeoError)


# ----------------------------------------------------------------------------------------
# the dual-plane partition


@pytest.mark.slow  # 2-5 s in the quick selection
@given(pairs, normals, mus, bs, bts)
def test_partition_elements(d, nu, mu, b, bt):
    """Steps (1)-(6) against exactgeo's generic constructions: the pole of π'_f is p and
    π'_f is dual_line(p); N' is dual_point(line_through(p, p + ν)); T'_r = p·b/b_θ;
    T'_p, N' and the FC ends lie on π'_f; T'_r and T'_p on π'_t; π'_r joins T'_r and N';
    the edge lines pass through T'_r and an FC end; T'_r, T'_p, N' form a self-polar
    triangle for (X, Y, W) ↦ line (X, Y, W b/b_θ)."""
    part = partition(d, nu, mu, b, bt)
    assert isinstance(part, DualPartition)
    d = tuple(Q(x) for x in d)
    if d != (0, 0):
        assert part.pi_f.same_oriented_line(dual_line(d))
    assert part.contact_point == HPoint(d[0], d[1], 1)
    p, q = d, (d[0] + Q(nu[0]), d[1] + Q(nu[1]))
    assert part.N_prime == dual_point(line_through(p, q))
    assert part.T_r == HPoint(d[0] * Q(b), d[1] * Q(b), Q(bt))

    def on(P, ln):
        return dot(ln.coefficients, P.coordinates) == 0

    for P in (part.T_p, part.N_prime, *part.FC):
        assert on(P, part.pi_f)
    assert on(part.T_r, part.pi_t) and on(part.T_p, part.pi_t)
    assert on(part.T_r, part.pi_r) and on(part.N_prime, part.pi_r)
    assert on(part.T_r, part.edge_plus) and on(part.FC[1], part.edge_plus)
    assert on(part.T_r, part.edge_minus) and on(part.FC[0], part.edge_minus)
    k = Q(b) / Q(bt)

    def polar(P):
        X, Y, W = P.coordinates
        return (X, Y, W * k)

    def through(ln, P, Q):
        return dot(ln, P.coordinates) == 0 and dot(ln, Q.coordinates) == 0

    assert through(polar(part.T_r), part.T_p, part.N_prime)
    assert through(polar(part.N_prime), part.T_r, part.T_p)
    assert through(polar(part.T_p), part.T_r, part.N_prime)


@pytest.mark.slow
@given(pairs, normals, mus, bs, bts,
       st.tuples(fr_(-5, 5, max_denominator=20), fr_(-5, 5, max_denominator=20),
                 fr_(-5, 5, max_denominator=20)))
def test_regions_partition_the_signed_plane(d, nu, mu, b, bt, X):
    """For a well-posed contact, every signed point lies in exactly one of the regions 0-6,
    and the stick regions agree with the signed hulls (classify_dual_point raises
    otherwise) -- for random points and for the special points of the partition (on its
    lines, where ties are decided by the conventions)."""
    part = partition(d, nu, mu, b, bt)
    assume(part.well_posed)
    pts = [X, part.T_r, part.T_r.antipode(), part.T_p, part.T_p.antipode(), part.N_prime,
           part.N_prime.antipode(), *part.FC, *(P.antipode() for P in part.FC),
           (0, 0, 0)]
    for P in pts:
        k = classify_dual_point(part, P)
        assert 0 <= k <= 6
    # the antipodes of FC ends are sticking commands on π'_f: R+ (6)
    for P in part.FC:
        assert classify_dual_point(part, P.antipode()) == 6
        assert classify_dual_point(part, P) == 0  # a pull along a cone edge breaks
    assert classify_dual_point(part, part.T_r) == 0  # on π'_t: tangent, breaks


# ----------------------------------------------------------------------------------------
# drawing


def test_plot_dual_plane(tmp_path):
    """The drawing runs on a real task (with and without uncertainty), shades the regions,
    draws the bands and labels the command's region in the title; saved as a non-empty
    PNG. Fails when the drawing code raises or draws nothing."""
    matplotlib = pytest.importorskip("matplotlib")
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from pathval import load_task
    from pathval.contacts.enclosures import BasicContact
    from pathval.report.dualplane_plot import plot_dual_plane

    task = load_task(Path(__file__).resolve().parents[1] / "data" / "peg_in_hole.toml")
    ct = BasicContact("vertex-edge", 0, "left", 2)
    fig, axs = plt.subplots(1, 2, figsize=(10, 5))
    part = plot_dual_plane(axs[0], task, (-10, 0, 0), ct, (0, -1, F(1, 1000)))
    plot_dual_plane(axs[1], task.without_uncertainty(), (-10, 0, 0), ct, (1, -1, 0), sign=-1)
    assert isinstance(part, DualPartition)
    assert len(axs[0].patches) >= 5  # regions and bands
    texts = {t.get_text() for t in axs[0].texts}
    assert any("S0R+" in t for t in texts) and any("S+R-" in t for t in texts)
    k = region_by_dual_plane(part.frame.d, part.frame.nu, part.frame.mu, part.frame.b,
                             part.frame.b_theta, (0, -1, F(1, 1000)))
    assert f"region {k}" in axs[0].get_title()
    out = tmp_path / "dual.png"
    fig.savefig(out, dpi=60)
    plt.close(fig)
    assert out.stat().st_size > 10000
