"""Nonlinear wheel–rail contact of the time-domain model: Hertz normal force with loss of contact, the
saturating creep force, and the optional first-order transient over the contact length.

The constants are those of the frequency-domain model ([`jaxcorr.contact`][jaxcorr.contact]), so that the
linearisation about the static state is identical to it: C_H is chosen so that dP/d(delta) at P0 equals the
linearised Hertz stiffness k_H of [`jaxcorr.contact.geometry`][jaxcorr.contact.geometry], and the creep law is
eq 12 of Afferrante & Ciavarella (2009) with eps_max(P) of eq 13
([`jaxcorr.contact.max_creepage`][jaxcorr.contact.max_creepage]).
"""

import jax.numpy as jnp

from .. import contact as fd_contact
from . import patch

CREEP_LAWS = ("carter", "johnson_vermeulen") + patch.FASTSIM_LAWS
NEWTON_STEPS = 4


def hertz_constant(system):
    """C_H (N/m^1.5) of P = C_H delta^1.5 such that P(delta0) = P0 and dP/d(delta)(delta0) = k_H:
    delta0 = 1.5 P0 / k_H, C_H = P0 / delta0^1.5. Returns (C_H, delta0)."""
    p0 = system.contact.normal_load
    delta0 = 1.5 * p0 / fd_contact.geometry(system).k_hertz
    return p0 / delta0**1.5, delta0


def normal_force(c_hertz, approach, compliance):
    """Hertz force P = C_H max(delta, 0)^1.5 (N) with delta = approach - compliance P: the contact in series
    with the rail's residual compliance (m/N, >= 0,
    [`track.residual_compliance`][jaxcorr.timedomain.track.residual_compliance]).

    approach: wheel displacement minus modal rail displacement plus roughness (m). Solved by Newton on
    y + g C_H y^1.5 = approach for y = delta > 0, from y = approach (convex, so it converges monotonically).
    Zero, with zero gradient, where approach <= 0 (loss of contact).
    """
    touching = approach > 0
    s = jnp.where(touching, approach, 1.0)
    gc = compliance * c_hertz
    y = s
    for _ in range(NEWTON_STEPS):
        root = jnp.sqrt(y)
        y = y - (y + gc * y * root - s) / (1 + 1.5 * gc * root)
    y = jnp.maximum(y, 0.0)
    return jnp.where(touching, c_hertz * y * jnp.sqrt(y), 0.0)


def creep_force(system, normal_load, creepage, law="carter", kalker_c11=None):
    """Tangential force Q(P, eps) (N) of the saturating creep law, any sign of eps, saturating at mu P.

    `carter` (default): Q = mu P sgn(eps) (1 - (1 - min(|eps|/eps_max(P), 1))^3), eqs 12-13 (the same
    function as [`jaxcorr.contact.creep_force`][jaxcorr.contact.creep_force] in partial slip, tested).
    `johnson_vermeulen` (Australian Rail CRC report #82, "Vehicle-track modelling for rail corrugation
    initiation investigation": its printed formula with the leading x restored): x = f33 |eps| / (mu P) with
    Kalker's f33 = G a b C11, Q = mu P sgn(eps) (x - x^2/3 + x^3/27) for x < 3 and mu P beyond; C11 defaults
    to the frequency-domain C00, for which it is the carter law exactly (f33 = 3 mu P / eps_max: tested).
    `fastsim`: steady FASTSIM ([`patch.steady`][jaxcorr.timedomain.patch.steady]) on the default grid of
    [`patch.patch_spec`][jaxcorr.timedomain.patch.patch_spec], with the system's lateral creepage and spin.
    `transient_fastsim` has a state (the traction map): it is not a function of (P, eps);
    [`patch.march`][jaxcorr.timedomain.patch.march] steps it. Zero without contact (P = 0), with finite
    gradients.
    """
    if law not in CREEP_LAWS:
        raise ValueError(f"creep law {law!r} is not one of {', '.join(CREEP_LAWS)}")
    if law == "transient_fastsim":
        raise ValueError("creep law 'transient_fastsim' carries a traction map: step it with patch.march")
    if law == "fastsim":
        grid = patch.patch_spec(system, law, 0.0).grid()
        return patch.steady(patch.patch_constants(system), grid, normal_load, creepage, 1.0).fx
    g = fd_contact.geometry(system)
    mu = system.contact.friction
    touching = normal_load > 0
    p = jnp.where(touching, normal_load, 1.0)
    mag = jnp.abs(creepage)
    if law == "carter":
        u = mag / fd_contact.max_creepage(system, p, g.r_e, g.c00)
    else:
        c11 = g.c00 if kalker_c11 is None else kalker_c11
        c = (3 * p * g.r_e / (4 * g.e_star)) ** (1 / 3)  # sqrt(a b) at load P
        u = g.shear_modulus * c**2 * c11 * mag / (3 * mu * p)  # x / 3
    u = jnp.minimum(u, 1.0)
    q = mu * p * jnp.sign(creepage) * (1 - (1 - u) ** 3)
    return jnp.where(touching, q, 0.0)
