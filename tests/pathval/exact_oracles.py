"""Exact rational pieces shared by the tests' realization oracles (not a test module):
samplers (``rational_rotation``, ``disc_point``: drawn from a ``random.Random`` so that a
test's samples are reproducible from its seed) and the one-contact damping law solved from
the mechanics notes' closed forms (``one_contact_reaction``), independently of pathval.
"""

from fractions import Fraction as F

__all__ = ["rational_rotation", "disc_point", "one_contact_reaction", "mode_kind"]


def rational_rotation(rng, bound):
    """An exact rotation (cos, sin, t) by the angle 2 atan t, |2 atan t| <= 2|t| <= bound."""
    t = F(rng.randint(-1000, 1000), 1000) * F(bound) / 2
    return (1 - t * t) / (1 + t * t), 2 * t / (1 + t * t), t


def disc_point(rng, r):
    """An exact point of the disc of radius r about the origin (rejection sampling on a
    grid of step r/1000)."""
    while True:
        e = (F(rng.randint(-1000, 1000), 1000) * r, F(rng.randint(-1000, 1000), 1000) * r)
        if e[0] ** 2 + e[1] ** 2 <= r * r:
            return e


def one_contact_reaction(d, nu, v, mu, b, bt):
    """``(mode, w)`` of the one-contact damping law, exactly: the reaction wrench ``w`` of
    the unique valid mode (``"break"``, ``"stick"``, ``"slide+1"`` or ``"slide-1"``, the
    sign σ of the slip along T = (ν_y, −ν_x)), for the contact point ``d`` relative to r,
    the normal ``nu``, the command ``v``, friction ``mu`` and damping ``b``, ``bt``.
    Asserts that exactly one mode is valid."""
    tx, ty = nu[1], -nu[0]
    N = (nu[0], nu[1], d[0] * nu[1] - d[1] * nu[0])
    T = (tx, ty, d[0] * ty - d[1] * tx)
    A = (1 / b, 1 / b, 1 / bt)
    g = (b * v[0], b * v[1], bt * v[2])

    def ip(x, y):
        return sum(A[i] * x[i] * y[i] for i in range(3))

    if ip(N, g) >= 0:
        return "break", (0, 0, 0)
    a11, a12, a22 = ip(N, N), ip(N, T), ip(T, T)
    det = a11 * a22 - a12 * a12
    fn = (-ip(N, g) * a22 + a12 * ip(T, g)) / det
    ft = (-a11 * ip(T, g) + a12 * ip(N, g)) / det
    found = []
    if fn >= 0 and abs(ft) <= mu * fn:
        found.append(("stick", tuple(fn * N[i] + ft * T[i] for i in range(3))))
    for sigma in (1, -1):
        D = tuple(N[i] - sigma * mu * T[i] for i in range(3))
        f = -ip(N, g) / ip(N, D)
        w = tuple(f * D[i] for i in range(3))
        vel = tuple(A[i] * (g[i] + w[i]) for i in range(3))
        if f >= 0 and sigma * sum(T[i] * vel[i] for i in range(3)) > 0:
            found.append((f"slide{sigma:+d}", w))
    assert len(found) == 1, found
    return found[0]


def mode_kind(mode):
    """"slide" for either slide of :func:`one_contact_reaction`, else the mode itself."""
    return "slide" if mode.startswith("slide") else mode
