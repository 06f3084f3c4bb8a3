"""Friction laws: a constant friction coefficient, or one that falls with the slip velocity.

Polach (2005), "Creep forces in simulations of traction vehicles running on adhesion limit", Wear 258,
992-1000: mu = mu0 [(1 - A) exp(-B w) + A], with w the magnitude of the slip velocity (m/s), A the ratio
of the friction at infinite slip velocity to the maximum friction mu0, and B (s/m) the rate of its
fall. Here mu0 is `contact.friction` and the law enters as a factor

    phi(w) = mu(w) / mu0 = (1 - A) exp(-B |w|) + A,        phi(0) = 1,

applied to the whole force of whatever creep law (`model.friction_law = "polach"`; `"constant"`,
the default, is phi = 1 and leaves every result unchanged). The factor scales the force level, not the
creepage at which a law saturates (its eps_max stays that of mu0): the minimal change that applies to
any law. Past saturation the force is then mu(w) P, whose slope in w is negative: the "negative friction
characteristic" of the stick-slip cycle in "Vehicle-track modelling for rail corrugation initiation
investigation" (Australian Rail CRC Project #82), whose own falling form a - b (1 - exp(-c w)) is the
same law with a = mu0 P, b = (1 - A) mu0 P, c = B.

The slip velocity of a wheel rolling at speed V with creepage eps is w = V eps. The tractive ratio
keeps its meaning as the share of the available friction that is used, tau = Q0 / (mu(w0) P0), so the
mean creepage eps0 (eq 12 of Afferrante & Ciavarella 2009) does not change and the mean force is
Q0 = tau mu0 phi(V eps0) P0.
"""

from typing import Any

import jax.numpy as jnp

from . import contact
from .contact import Coefficients
from .params import FRICTION_LAWS


def _law(system) -> str:
    law = system.model.friction_law
    if law not in FRICTION_LAWS:
        raise ValueError(f"model.friction_law = {law!r} is not one of {', '.join(FRICTION_LAWS)}")
    return law


def factor(system, slip_velocity) -> Any:
    """phi(w) = mu(w)/mu0 (-) at slip velocity w (m/s, any sign, any shape): 1 for the constant law."""
    w = jnp.abs(jnp.asarray(slip_velocity))
    if _law(system) == "constant":
        return jnp.ones_like(w)
    a, b = system.contact.friction_limit_ratio, system.contact.friction_decay
    return (1 - a) * jnp.exp(-b * w) + a


def factor_slope(system, slip_velocity) -> Any:
    """d phi / d w (s/m) at slip velocity w (m/s): -B (1 - A) exp(-B |w|) sgn(w); 0 for the constant law."""
    w = jnp.asarray(slip_velocity)
    if _law(system) == "constant":
        return jnp.zeros_like(w)
    a, b = system.contact.friction_limit_ratio, system.contact.friction_decay
    return -b * (1 - a) * jnp.exp(-b * jnp.abs(w)) * jnp.sign(w)


def mean_slip_velocity(system, speed) -> Any:
    """w0 = V eps0 (m/s), the slip velocity of the steady state at speed V (m/s)."""
    return speed * contact.geometry(system).eps0


def mean_force(system, speed) -> Any:
    """Q0 = tau mu0 phi(V eps0) P0 (N): the mean tangential force at speed V (m/s)."""
    c = system.contact
    return c.tractive_ratio * c.friction * c.normal_load * factor(system, mean_slip_velocity(system, speed))


def falling_term(system, speed) -> Any:
    """dQ/dOmega from the friction factor alone (N s/rad): -R Q0c phi'(w0), with Q0c = tau mu0 P0 the
    force of the creep law at mu0. Positive for a falling law (the wheel speeds up, the slip velocity
    drops, the friction rises); zero for the constant law."""
    c = system.contact
    q0c = c.tractive_ratio * c.friction * c.normal_load
    return -system.wheel.radius * q0c * factor_slope(system, mean_slip_velocity(system, speed))


def adjust(system, speed, coeffs: Coefficients) -> Coefficients:
    """The creep and dissipation coefficients ([`jaxcorr.contact.Coefficients`][jaxcorr.contact.Coefficients],
    steady or transient, any shape) of the law times phi(w), linearised at speed V (m/s).

    With Q = phi(V eps) Q_c(P, Omega) and eps = 1 - Omega R / V:
    Q_P = phi Q_cP; Q_Omega = phi Q_cOmega - R phi' Q_c; W = V eps Q gives W_P = phi W_cP and
    W_Omega = phi W_cOmega - V eps0 R phi' Q_c. The friction term is instantaneous (the friction follows
    the slip velocity without delay), so it carries no transient (Carter) factor. Unchanged (the same
    object) for the constant law.
    """
    if _law(system) == "constant":
        return coeffs
    phi = factor(system, mean_slip_velocity(system, speed))
    extra = falling_term(system, speed)
    eps0 = contact.geometry(system).eps0
    return Coefficients(
        q_p=phi * coeffs.q_p,
        q_omega=phi * coeffs.q_omega + extra,
        w_p=phi * coeffs.w_p,
        w_omega=phi * coeffs.w_omega + speed * eps0 * extra,
    )


def steady_coefficients(system, speed) -> Coefficients:
    """[`jaxcorr.contact.zeroth_order`][jaxcorr.contact.zeroth_order] with the friction law applied (zeta =
    0)."""
    return adjust(system, speed, contact.zeroth_order(system, speed))
