"""Section receptances of the rail on discrete periodic supports (exact for the infinite track): rotation
and deflection under a force or a moment, and the axial bar on discrete longitudinal pad springs.

Bending. The vertical supports react with forces only, so the lattice method of
[`rail_discrete`][jaxcorr.receptances.rail_discrete] holds for any response R (w or ψ) and load L (F or M)
with three free-rail Green's functions of the same two waves
([`section_waves`][jaxcorr.receptances.rail_section.section_waves]): G_wL (support deflections under the
load: the sum b), G_RF (the response to the support forces: the sum c) and G_RL (the direct term). An odd
Green's function takes the sign of its argument in the half-sums of b and c. The residues at rho_j cancel
G_RL for every pair because each free wave has one ratio ψ/w whatever loads it. Under the mirror about
a support a rotation and a moment change sign: H_RL(x, d) = ±H_RL(-x, -d), minus for the odd pairs.
Euler and Timoshenko rails alike; rotational pad stiffness is not modelled.

Axial. A free bar's Green's function is one wave, a exp(-i κ |x|) ([`axial_wave`][jaxcorr.receptances.rail_section.axial_wave]
with k_x = 0), and the longitudinal pad springs K_x = k_x (1 + i η_x) + i omega c_x at x_n = n L react with forces, so
the same lattice sums hold with one wave: 1 + K_x g(z) = 0 is linear in u = z + 1/z, u = t - K_x e,
one Floquet multiplier |mu| < 1, and H(x, d) = -mu^m c(mu) b(mu) / (mu g'(mu)).
"""

import jax.numpy as jnp

from .._numerics import ratio
from .rail_discrete import (
    DECAY_LIMIT,
    _inside_root,
    _sum_over_floquet,
    bay_coordinates,
    floquet,
    mirrored_sum,
)
from .rail_section import ODD, axial_wave, section_waves
from .support import layer_stiffness


def _pairs(track, omega, names):
    """{name: the `pair` of `_sum_over_floquet` (None for "wF")} of the Green's functions `names`."""
    _, amps = section_waves(track.rail, track.beam, omega, 0.0)
    out = {}
    for name in names:
        response, load = name[:-1], name[-1]
        out[name] = None
        if name != "wF":
            out[name] = (
                (amps[response + "F"], ODD[response + "F"]),
                (amps["w" + load], ODD["w" + load]),
                amps[name],
            )
    return out


def bending_cross(track, omega, x, d, names=("wF", "psiF", "wM", "psiM")):
    """{name: H_RL(x, d)} for the Green's functions `names` of
    `GREENS` ("wF", "psiF", "wM", "psiM"): response at x to a
    unit load at d (positions from a support, m; broadcast with omega, rad/s). The Floquet waves are
    solved once for all of them."""
    omega = jnp.asarray(omega)
    lattice = floquet(track, omega)
    pairs = _pairs(track, omega, names)
    return {name: mirrored_sum(track, omega, x, d, pairs[name], ODD[name], lattice) for name in names}


def bending_point(track, omega, d, names=("wF", "psiF", "psiM")):
    """{name: H_RL(d, d)}: [`bending_cross`][jaxcorr.receptances.rail_discrete_section.bending_cross] at one
    point d (m from a support; a scalar), without the bay offset's power mu^m and with the wave factors
    shared between response and load (as the vertical point receptance is evaluated)."""
    omega = jnp.asarray(omega)
    lattice = floquet(track, omega)
    pairs = _pairs(track, omega, names)
    d0 = jnp.mod(jnp.asarray(d, dtype=float), track.spacing)
    return {name: _sum_over_floquet(track, omega, None, d0, d0, pairs[name], lattice) for name in names}


def axial_support_stiffness(track, omega):
    """K_x = k_x (1 + i η_x) + i omega c_x of one longitudinal pad (N/m, complex)."""
    return layer_stiffness(
        track.pad_longitudinal_stiffness,
        track.pad_longitudinal_damping,
        track.pad_longitudinal_loss_factor,
        omega,
    )


def axial_cross(track, omega, x, d):
    """Axial receptance u(x) per unit axial force at d (m/N) of the rail on discrete longitudinal pad
    springs (module docstring); positions from a support (m), broadcast with omega (rad/s)."""
    _, m, xp, d0 = bay_coordinates(track.spacing, x, d)
    return _axial(track, jnp.asarray(omega), m, xp, d0)


def axial_point(track, omega, d):
    """[`axial_cross`][jaxcorr.receptances.rail_discrete_section.axial_cross] at one point d (m from a
    support), without the bay offset's power mu^m."""
    d0 = jnp.mod(jnp.asarray(d, dtype=float), track.spacing)
    return _axial(track, jnp.asarray(omega), None, d0, d0)


def _axial(track, omega, m, xp, d0):
    """The lattice sum of the axial bar, m >= 0 bays apart (None: the point itself, xp = d0)."""
    spacing = track.spacing
    kappa, amp = axial_wave(track.rail, omega)
    kappa = jnp.real(kappa) + 1j * jnp.maximum(jnp.imag(kappa), -DECAY_LIMIT / spacing)
    big_k = axial_support_stiffness(track, omega)
    free = big_k == 0
    big_k = jnp.where(free, 1 / jnp.abs(amp), big_k)  # a harmless stiffness where the bar is free
    rho = jnp.exp(-1j * kappa * spacing)
    one = 1.0 + 0 * rho
    inv = ratio(one, rho)
    t = rho + inv
    e = amp * (rho - inv)
    mu = _inside_root(t - big_k * e)
    inv_mu = ratio(one, mu)
    inv_minus, inv_one = ratio(one, mu - rho), ratio(one, 1 - rho * mu)
    wave = lambda y: jnp.exp(-1j * kappa * y)  # noqa: E731 (0 <= y <= L: no growing exponential)
    b = amp * (wave(spacing - d0) * inv_minus + wave(d0) * inv_one)
    c = amp * (wave(xp) * inv_minus + wave(spacing - xp) * inv_one)
    gap = mu + inv_mu - t
    term = ratio(c * b, -(mu - inv_mu) * ratio(ratio(ratio(e, gap), gap), mu))
    if m is None:
        return jnp.where(free, amp + 0 * term, -term)
    free_bar = amp * jnp.exp(-1j * kappa * (m * spacing + xp - d0))
    return jnp.where(free, free_bar, -(mu**m) * term)
