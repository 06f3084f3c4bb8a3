"""Wheel–rail contact: Hertz geometry, the steady 3D partial-slip creep law, its zeroth-order
coefficients, the Carter/Barber transient functions and the dissipation-lag factor of `model.lag`.

Equation numbers are those of Afferrante & Ciavarella (2009), "Short-pitch rail corrugation: a possible
resonance-free regime as a step forward to explain the 'enigma'?", Wear; the conventions we chose where the
paper leaves them implicit are on the documentation's model page (docs/model.md). Every function is pure
and differentiable in every argument.
"""

from typing import Any, NamedTuple

import jax
import jax.numpy as jnp

from .bessel import j0_j1
from .params import LAG_OPTIONS


class Geometry(NamedTuple):
    """Contact quantities of the steady state (all SI).

    a0: semi-axis along the rail (m); b: lateral semi-axis (m); r_e: equivalent radius sqrt(R R_r) (m);
    e_star: E/(2(1 - nu^2)) (Pa); shear_modulus: G (Pa); alpha: a0/(2d) (-); c00: Kalker's coefficient
    (-); k_hertz: linearised Hertz stiffness (N/m); eps_max: creepage at full slip (-);
    eps0: mean creepage (-).
    """

    a0: Any
    b: Any
    r_e: Any
    e_star: Any
    shear_modulus: Any
    alpha: Any
    c00: Any
    k_hertz: Any
    eps_max: Any
    eps0: Any


@jax.jit
def geometry(system):
    """Steady contact of `system` (eqs 12–14, 30; the geometry convention of docs/model.md).

    The shape n = d/a0 with d = 2b fixes b/a0 = n/2; eq 14's a/b = (R/R_r)^(2/3) gives the rail's
    transverse radius R_r = R (b/a0)^(3/2); Hertz with R_e = sqrt(R R_r) gives c = sqrt(a0 b).
    """
    rail, contact = system.rail, system.contact
    e, nu = rail.youngs_modulus, rail.poisson_ratio
    p0, n = contact.normal_load, contact.d_over_a
    radius = system.wheel.radius
    b_over_a = n / 2
    r_rail = radius * b_over_a**1.5
    r_e = jnp.sqrt(radius * r_rail)
    e_star = e / (2 * (1 - nu**2))
    shear = e / (2 * (1 + nu))
    c = (3 * p0 * r_e / (4 * e_star)) ** (1 / 3)
    a0 = c / jnp.sqrt(b_over_a)
    b = c * jnp.sqrt(b_over_a)
    c00 = 2.84 + 1.2 / b_over_a
    # eq 30 with (1 - nu)^2, for which k_H = (6 E*^2 R_e P0)^(1/3) exactly (the paper prints 1 - nu^2)
    k_hertz = (6 * shear**2 * p0 * r_e / (1 - nu) ** 2) ** (1 / 3)
    eps_max = max_creepage(system, p0, r_e, c00)
    eps0 = eps_max * (1 - (1 - contact.tractive_ratio) ** (1 / 3))  # eq 12
    return Geometry(
        a0=a0,
        b=b,
        r_e=r_e,
        e_star=e_star,
        shear_modulus=shear,
        alpha=1 / (2 * n),
        c00=c00,
        k_hertz=k_hertz,
        eps_max=eps_max,
        eps0=eps0,
    )


def max_creepage(system, normal_load, r_e, c00):
    """Creepage at which the contact reaches full slip, eq 13; proportional to normal_load^(1/3)."""
    rail = system.rail
    nu = rail.poisson_ratio
    shear = rail.youngs_modulus / (2 * (1 + nu))
    mu = system.contact.friction
    return 3 * mu / c00 * (16 * normal_load / (9 * (1 - nu) ** 2 * r_e**2 * shear)) ** (1 / 3)


def creep_force(system, normal_load, angular_speed, speed):
    """Steady tangential force Q(P, Omega) of the 3D partial-slip law, eq 12 inverted (N).

    Q = mu P (1 - (1 - eps/eps_max)^3), eps = 1 - Omega R / V, eps_max(P) from eq 13.
    Valid for 0 <= eps <= eps_max (partial slip).
    """
    g = geometry(system)
    eps_max = max_creepage(system, normal_load, g.r_e, g.c00)
    eps = 1 - angular_speed * system.wheel.radius / speed
    return system.contact.friction * normal_load * (1 - (1 - eps / eps_max) ** 3)


def dissipation(system, normal_load, angular_speed, speed):
    """Frictional power W = V eps Q, eq 15 (W)."""
    eps = 1 - angular_speed * system.wheel.radius / speed
    return speed * eps * creep_force(system, normal_load, angular_speed, speed)


def steady_angular_speed(system, speed):
    """Omega0 = V (1 - eps0) / R (rad/s), the wheel speed at the mean creepage."""
    return speed * (1 - geometry(system).eps0) / system.wheel.radius


class Coefficients(NamedTuple):
    """Partial derivatives of Q and W with respect to P and Omega (steady or transient).

    q_p (-), q_omega (N s/rad), w_p (W/N = m/s), w_omega (W s/rad).
    """

    q_p: Any
    q_omega: Any
    w_p: Any
    w_omega: Any


@jax.jit
def zeroth_order(system, speed):
    """Zeroth-order (zeta = 0) coefficients of the 3D partial-slip law, eqs 16–19, at speed V (m/s).

    W_Omega is computed as V (dEps/dOmega Q0 + eps0 Q_Omega) = -R Q0 + V eps0 Q_Omega, which equals eq 19
    (2 eps0 V Q_Omega (1 + beta)) but stays finite as tau -> 1 where beta diverges.
    """
    g = geometry(system)
    mu, p0 = system.contact.friction, system.contact.normal_load
    radius = system.wheel.radius
    u = g.eps0 / g.eps_max
    q_p = 2 * mu * u * (1 - u / 2)  # eq 16
    q_omega = -3 * mu * radius * p0 / (speed * g.eps_max) * (1 - u) ** 2  # eq 17
    w_p = speed * g.eps0 * q_p  # eq 18
    q0 = mu * p0 * (1 - (1 - u) ** 3)
    w_omega = -radius * q0 + speed * g.eps0 * q_omega  # eq 19
    return Coefficients(q_p=q_p, q_omega=q_omega, w_p=w_p, w_omega=w_omega)


def beta(u):
    """beta(eps0/eps_max) of eq 20."""
    return (u / 2) * (1 - 2 * u / 3) / (1 - u) ** 2


def dimensionless_frequency(a0, wavelength):
    """zeta = 2 omega a0 / V = 4 pi a0 / lambda (eq 8)."""
    return 4 * jnp.pi * a0 / wavelength


def carter_integral(p):
    """I1(p) = int_{-1}^{1} exp(i p s) sqrt((1+s)/(1-s)) ds = pi (J0(p) + i J1(p)), eq 11 (complex)."""
    j0p, j1p = j0_j1(p)
    return jnp.pi * (j0p + 1j * j1p)


def _d_from_bessel(zeta, log_alpha, j0p, i1):
    return j0p - 1j * zeta / (2 * jnp.pi) * i1 * log_alpha


def d_function(zeta, alpha):
    """D(zeta, alpha) = J0(zeta/2) - (i zeta / 2 pi) I1(zeta/2) ln(alpha), eq 9 (complex).

    D never vanishes for real zeta (that would need J0 = J1 = 0), and D(0) = 1.
    """
    j0p, j1p = j0_j1(zeta / 2)
    return _d_from_bessel(zeta, jnp.log(alpha), j0p, jnp.pi * (j0p + 1j * j1p))


@jax.jit
def transient_functions(zeta, alpha):
    """Normalised transient functions (Q^_P, Q^_Omega, W^_P, W^_Omega), eqs 21–22; each -> 1 as zeta -> 0.

    zeta: dimensionless frequency (array); alpha = a0/(2d). Returns four complex arrays of zeta's shape.
    """
    j0p, j1p = j0_j1(zeta / 2)
    i1 = jnp.pi * (j0p + 1j * j1p)
    log_alpha = jnp.log(alpha)
    d = _d_from_bessel(zeta, log_alpha, j0p, i1)
    one_plus_log = 1 + log_alpha
    hq_p = 1 + 1j * zeta * one_plus_log * i1 / (2 * jnp.pi * d)
    hq_omega = i1 / (jnp.pi * d)
    hw_p = 1 + 1j * zeta * one_plus_log * j0p / d
    hw_omega = j0p / d
    return hq_p, hq_omega, hw_p, hw_omega


def lag_phase(zeta, tractive_ratio):
    """phi = (zeta/2)(1 - tau/2): the lag overestimate of placing the dissipation at the wheel position,
    zeta/2 in full stick (tau = 0) and zeta/4 in full sliding (tau = 1), linear in between (Sec 3)."""
    return zeta / 2 * (1 - tractive_ratio / 2)


def lag_factor(lag, zeta, tractive_ratio):
    """Multiplier of W1 for the `model.lag` option: `"paper"` exp(-i phi) (default; it reproduces the
    paper's quoted ~500 Hz results), `"none"` 1, `"trailing_edge"` exp(+i phi). See the README, "The
    open lag question"."""
    if lag not in LAG_OPTIONS:
        raise ValueError(f"model.lag = {lag!r} is not one of {', '.join(LAG_OPTIONS)}")
    if lag == "none":
        return jnp.ones_like(zeta) + 0j
    phi = lag_phase(zeta, tractive_ratio)
    return jnp.exp(-1j * phi) if lag == "paper" else jnp.exp(1j * phi)


@jax.jit
def coefficients(system, speed, wavelength, zeroth=None):
    """Dimensional Q_P, Q_Omega, W_P, W_Omega at (speed, wavelength), broadcast together (complex).

    `model.transient = False` gives the steady model (all four normalised functions = 1, the paper's
    Fig 10). The transient factors depend on the wavelength only, so on a speed x wavelength grid they
    are computed once per wavelength. zeroth: [`zeroth_order`][jaxcorr.contact.zeroth_order] at `speed`, if
    already computed.
    """
    c0 = zeroth_order(system, speed) if zeroth is None else zeroth
    if not system.model.transient:
        one = jnp.ones_like(jnp.asarray(wavelength)) * (1 + 0j)
        return Coefficients(c0.q_p * one, c0.q_omega * one, c0.w_p * one, c0.w_omega * one)
    g = geometry(system)
    hq_p, hq_omega, hw_p, hw_omega = transient_functions(dimensionless_frequency(g.a0, wavelength), g.alpha)
    return Coefficients(c0.q_p * hq_p, c0.q_omega * hq_omega, c0.w_p * hw_p, c0.w_omega * hw_omega)
