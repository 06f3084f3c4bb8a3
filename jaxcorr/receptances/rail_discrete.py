"""Rail on discrete periodic supports: exact receptances of the infinite track in closed form.

Method (Green's functions, as Heckl 1995 and Thompson 2024 §3.7, with the lattice sums done exactly).
The free rail's point-force response is a sum of two waves, G(x) = sum_j a_j exp(-i k_j |x|)
([`beam_waves`][jaxcorr.receptances.rail_continuous.beam_waves]; Im k_j < 0, which is where Heckl's erratum on
the sign of the decaying wavenumber lives). Supports of dynamic stiffness K(omega) stand at x_n = n L.
A unit force at d gives support deflections w_n with

    w_m + K sum_n G((m - n) L) w_n = G(m L - d),

and the rail deflection w(x) = G(x - d) - K sum_n G(x - n L) w_n. Because G(nL) = sum_j a_j rho_j^|n|
with rho_j = exp(-i k_j L), the Fourier series in n are geometric: with z = exp(i theta) and
u = z + 1/z,

    g(z)  = sum_n G(nL) z^-n         = sum_j e_j / (u - t_j),  e_j = a_j (rho_j - 1/rho_j), t_j = rho_j + 1/rho_j
    b(z)  = sum_m G(mL - d) z^-m     = sum_j a_j [e^{i k_j d} rho_j / (z - rho_j) + e^{-i k_j d} / (1 - rho_j z)]
    c(z)  = sum_n G(x' - nL) z^n     = sum_j a_j [e^{-i k_j x'} z / (z - rho_j) + e^{i k_j x'} rho_j z / (1 - rho_j z)]

and w(x) = G(x - d) - K (1/2 pi) int z^m c b / (1 + K g) d theta for x = m L + x' >= d. The integral is a
sum of residues inside the unit circle. At z = rho_j they cancel G(x - d) exactly; what remains are the
two Floquet waves, the roots |mu_r| < 1 of 1 + K g = 0, a quadratic in u (the periodic-structure
dispersion relation u = 2 cos(q L)):

    H(x, d) = - sum_r mu_r^m c(mu_r) b(mu_r) / (mu_r g'(mu_r)),   g'(z) = -(1 - z^-2) sum_j e_j/(u - t_j)^2.

Cost: O(1) per frequency, no matrix solve, differentiable in every parameter. Positions with x < d are
mapped by the mirror symmetry of the track about a support, H(x, d) = H(-x, -d).
"""

import jax.numpy as jnp

from .._numerics import ratio
from .rail_continuous import beam_waves
from .support import support_stiffness

DECAY_LIMIT = 600.0
"""The largest decay -Im(k_j) L of a free-rail wave over one bay that is resolved (see `floquet`)."""


def _stable_quadratic_roots(p, q):
    """Roots of u^2 + p u + q = 0 without cancellation. Solved for p / s and q / s^2, s = max(|p|,
    sqrt|q|), so that no p^2 is formed: p and q grow like exp(|Im k| L), and p^2 overflowed for short
    waves on widely spaced supports where p itself is finite."""
    scale = jnp.maximum(jnp.abs(p), jnp.sqrt(jnp.abs(q)))
    pn, qn = ratio(p, scale), ratio(ratio(q, scale), scale)
    disc = jnp.sqrt(pn * pn - 4 * qn)
    big = -0.5 * scale * (pn + jnp.where(jnp.real(jnp.conj(pn) * disc) >= 0, disc, -disc))
    return big, ratio(q, big)


def _inside_root(u):
    """The root |z| <= 1 of z^2 - u z + 1 = 0 (the other is its reciprocal), solved for u / s and
    1 / s^2, s = max(|u|, 1) (no u^2 to overflow)."""
    scale = jnp.maximum(jnp.abs(u), 1.0)
    un, cn = ratio(u, scale), ratio(ratio(1.0 + 0 * scale, scale), scale)
    disc = jnp.sqrt(un * un - 4 * cn)
    big = 0.5 * scale * (un + jnp.where(jnp.real(jnp.conj(un) * disc) >= 0, disc, -disc))
    return ratio(1.0 + 0 * big, big)


def floquet(track, omega):
    """Free-rail waves and the two decaying Floquet multipliers of the periodic track.

    Returns (waves, rho, e, t, mu): waves = ((k1, k2), (a1, a2)); rho_j = exp(-i k_j L);
    e_j, t_j as in the module docstring; mu = (mu_1, mu_2) with |mu_r| < 1.

    rho_j, e_j and t_j are of size exp(+-|Im k_j| L): short evanescent waves on widely spaced supports
    (tens of kHz on a 5 m bay) reach exp(+-700). Every quotient of them is taken by
    `jaxcorr._numerics.ratio` (its derivative never squares a denominator), and the roots are
    solved scaled, so values and gradients stay finite; a wave that decays by more than
    exp(-`DECAY_LIMIT`) over one bay (it couples no two supports in float64, where
    exp(-600) = 3e-261) has its decay rate held at `DECAY_LIMIT` / L, so that 1 / rho_j cannot
    overflow. That changes the receptance only where the wheel stands within a few L / 600 of a
    support, by the difference of two waves that both decay within millimetres.
    """
    waves = beam_waves(track.rail, track.beam, omega, 0.0)
    (k1, k2), amps = waves
    spacing = track.spacing
    ks = tuple(jnp.real(k) + 1j * jnp.maximum(jnp.imag(k), -DECAY_LIMIT / spacing) for k in (k1, k2))
    a1, a2 = amps
    big_k = support_stiffness(track, omega)
    # K = 0 (a massless sleeper on no ballast: the supports carry nothing) is the free rail, which
    # _sum_over_floquet selects; the roots are solved at a harmless stiffness there (masked input)
    big_k = jnp.where(big_k == 0, 1 / jnp.abs(a1 + a2), big_k)
    rho = tuple(jnp.exp(-1j * k * spacing) for k in ks)
    inv = tuple(ratio(1.0 + 0 * r, r) for r in rho)
    t = (rho[0] + inv[0], rho[1] + inv[1])
    e = (a1 * (rho[0] - inv[0]), a2 * (rho[1] - inv[1]))
    # (u - t1)(u - t2) + K e1 (u - t2) + K e2 (u - t1) = 0
    p = -(t[0] + t[1]) + big_k * (e[0] + e[1])
    q = t[0] * t[1] - big_k * (e[0] * t[1] + e[1] * t[0])
    u1, u2 = _stable_quadratic_roots(p, q)
    return (ks, amps), rho, e, t, (_inside_root(u1), _inside_root(u2))


def _sum_over_floquet(track, omega, m, xp, d0, pair=None, lattice=None):
    """-sum_r mu_r^m c(mu_r) b(mu_r) / (mu_r g'(mu_r)) for 0 <= d0, xp < L, m >= 0 (module docstring).

    `pair` (None: the deflection under a force) = (response, load, direct) for other free-rail Green's
    functions sharing the wavenumbers: response = (amplitudes, odd) of the response at x to a support
    force, load = (amplitudes, odd) of the support deflection under the load at d, direct = the
    amplitudes of the response to the load (x - d >= 0); an odd Green's function changes sign with x.
    The residues at rho_j still cancel the direct term, as each wave's response-to-deflection ratio is
    the same for every load. `lattice`: `floquet(track, omega)` where the caller has it already.

    The exponentials are written with A_j(y) = exp(-i k_j y) for 0 <= y <= L only, using
    exp(+i k_j y) rho_j = A_j(L - y), so that no growing exponential appears:
    b = sum_j a_j [A_j(L - d0)/(mu - rho_j) + A_j(d0)/(1 - rho_j mu)],
    c = mu sum_j a_j [A_j(xp)/(mu - rho_j) + A_j(L - xp)/(1 - rho_j mu)].
    """
    ((k1, k2), (a1, a2)), rho, e, t, mus = floquet(track, omega) if lattice is None else lattice
    free = support_stiffness(track, omega) == 0
    spacing = track.spacing
    ks, amps = (k1, k2), (a1, a2)
    (amps_c, odd_c), (amps_b, odd_b), direct = ((amps, False), (amps, False), amps) if pair is None else pair
    ad = [jnp.exp(-1j * k * d0) for k in ks]
    ad_rest = [jnp.exp(-1j * k * (spacing - d0)) for k in ks]
    same = xp is d0
    ax = ad if same else [jnp.exp(-1j * k * xp) for k in ks]
    ax_rest = ad_rest if same else [jnp.exp(-1j * k * (spacing - xp)) for k in ks]
    total = 0
    for mu in mus:
        one = 1.0 + 0 * mu
        b = c = dg_sum = 0
        inv_mu = ratio(one, mu)
        for j in range(2):
            inv_minus = ratio(one, mu - rho[j])
            inv_one = ratio(one, 1 - rho[j] * mu)
            behind_b, behind_c = ad[j] * inv_one, ax_rest[j] * inv_one
            b = b + amps_b[j] * (ad_rest[j] * inv_minus + (-behind_b if odd_b else behind_b))
            c = c + amps_c[j] * (ax[j] * inv_minus + (-behind_c if odd_c else behind_c))
            gap = mu + inv_mu - t[j]  # of the size of e_j: divided in turn, not squared
            dg_sum = dg_sum + ratio(ratio(e[j], gap), gap)
        # c carries a factor mu, and mu g'(mu) = -(mu - 1/mu) dg_sum: the mu cancels. As
        # (mu - 1/mu) (dg_sum / mu), not (1 - 1/mu^2) dg_sum: 1/mu^2 overflows where 1/mu does not
        term = ratio(c * b, -(mu - inv_mu) * ratio(dg_sum, mu))
        total = total + (term if m is None else mu**m * term)
    # no support: the free rail's G(x - d) = sum_j a_j exp(-i k_j (x - d)), x - d = m L + xp - d0 >= 0
    distance = 0.0 if m is None else m * spacing + xp - d0
    free_rail = sum(a * jnp.exp(-1j * k * distance) for k, a in zip(ks, direct, strict=True))
    return jnp.where(free, free_rail, -total)


def cross_receptance(track, omega, x, d):
    """Receptance H(x, d) (m/N) of the infinite periodic track: deflection at x for a unit force at d.

    x, d: positions along the rail (m) measured from a support (supports at multiples of
    `track.spacing`); any values, broadcast with omega. Reciprocal: H(x, d) = H(d, x).
    """
    return mirrored_sum(track, omega, x, d)


def mirrored_sum(track, omega, x, d, pair=None, odd=False, lattice=None):
    """`_sum_over_floquet` at any x, d: positions with x < d by the mirror symmetry of the track about a
    support, H(x, d) = H(-x, -d), or -H(-x, -d) where the Green's function of `pair` is `odd` (a
    rotation responding to a force, a deflection to a moment)."""
    omega = jnp.asarray(omega)
    flip, m, xp, d0 = bay_coordinates(track.spacing, x, d)
    total = _sum_over_floquet(track, omega, m, xp, d0, pair, lattice)
    return jnp.where(flip, -total, total) if odd else total


def bay_coordinates(spacing, x, d):
    """(flip, m, xp, d0) of a response at x to a load at d (m): flip = x < d (mirrored about a support,
    x, d -> -x, -d), then the load d0 and the response xp in [0, spacing) of their bays, m >= 0 bays
    apart."""
    x, d = jnp.asarray(x), jnp.asarray(d)
    flip = x < d
    xs, ds = jnp.where(flip, -x, x), jnp.where(flip, -d, d)
    d0 = jnp.mod(ds, spacing)
    x0 = xs + (d0 - ds)
    m = jnp.floor(x0 / spacing)
    return flip, m, x0 - m * spacing, d0


def point_receptance(track, omega, d):
    """H(d, d) (m/N): the point receptance at position d in a bay (0 = above a sleeper)."""
    d0 = jnp.mod(jnp.asarray(d), track.spacing)
    return _sum_over_floquet(track, jnp.asarray(omega), None, d0, d0)


def discrete(track, omega, x=0.0):
    """Receptance of a [`DiscreteTrack`][jaxcorr.params.DiscreteTrack] for a force at `track.position`:
    x = 0 gives the point receptance, x != 0 the transfer receptance at distance x from the force."""
    if isinstance(x, (int, float)) and x == 0:
        return point_receptance(track, omega, track.position)
    return cross_receptance(track, omega, track.position + x, track.position)
