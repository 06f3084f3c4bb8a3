"""Wear laws: from the dissipation fluctuation W1 to the growth of the ripple per wheel passage, for the
frictional-energy law (Müller 1999, "A linear wheel-track model to predict instability and short pitch
corrugation", J. Sound Vib.; "Rail corrugation characteristics of Cologne Egg fastener section in small
radius curve", its eq 5) and for Archard's law (Johansson & Nielsen 2007, "Rail corrugation growth —
influence of powered wheelsets with wheel tread irregularities", Wear 262). A wear law is one object,
[`EnergyWear`][jaxcorr.wear.EnergyWear] or [`ArchardWear`][jaxcorr.wear.ArchardWear], accepted by every wear
computation of the library: here, the forecast ([`jaxcorr.evolution`][jaxcorr.evolution]) and the time domain
([`jaxcorr.timedomain.wear`][jaxcorr.timedomain.wear]).

The depth worn per wheel passage is k_E W / (rho 2b V): the energy dissipated per unit rail length W/V,
spread over the contact width 2b, times the energy wear coefficient k_E (kg/J) over the density rho.
For the ripple Delta exp(i k x) this gives Delta_{n+1} = Delta_n (1 + lambda) with the complex wear rate

    lambda = -kappa W1 / Delta,   kappa = k_E / (rho 2b V)   (Müller 1999 eq 10: Delta_n = Delta_0 e^{lambda n}),

whose real part is the growth exponent per passage (> 0: growth) and whose imaginary part is the phase
drift of the ripple along the rail per passage (rad). The Cologne Egg paper's wear growth rate (its
eq 9) is G_f = |Delta_n / Delta_0|^{1/n} - 1 = exp(Re lambda) - 1 per passage.

Archard (Johansson & Nielsen 2007 eq 3): V_wear = k_w N d / H. In the slip zone the frictional work is
mu N d, so the worn mass per unit frictional work is rho k_w / (mu H): k_E = rho k_w / (mu H), with the
system's friction coefficient mu (`contact.friction`).
"""

import jax.numpy as jnp

from . import contact, coupling
from ._checks import check_positive
from .bogie import bogie_response
from .geometric_filter import check_geometric_filter, geometric_filter
from .growth import w1
from .params import ParameterTypeError, pytree

RAIL_DENSITY = 7800.0  # kg/m^3, Cologne Egg paper Sec 2.3 (eq 6)


@pytree(["coefficient", "density"])
class EnergyWear:
    """Frictional-energy wear law. coefficient: k_E, worn mass per dissipated energy (kg/J; 1e-9 in the
    Cologne Egg paper, its eq 5, "K = 1e-9 kg/(N m)"); density: rho (kg/m^3)."""

    coefficient: object = 1e-9
    density: object = RAIL_DENSITY


@pytree(["wear_coefficient", "hardness", "density"])
class ArchardWear:
    """Archard's wear law (Johansson & Nielsen 2007 eq 3): wear_coefficient k_w (-; 1e-4 in their Sec
    5.2.1, measured 0 to 4.4e-4 in twin-disc tests); hardness H of the rail (Pa; 2.65 GPa); density rho
    (kg/m^3). The friction coefficient is the system's `contact.friction`."""

    wear_coefficient: object = 1e-4
    hardness: object = 2.65e9
    density: object = RAIL_DENSITY


DEFAULT_LAW = EnergyWear()  # the default of every `law=` argument (immutable)


def energy_coefficient(system, law):
    """k_E (kg/J) of a wear law; for Archard k_E = rho k_w / (mu H) with mu = `contact.friction`."""
    if isinstance(law, EnergyWear):
        check_positive("law.coefficient", law.coefficient, "kg/J")
        check_positive("law.density", law.density, "kg/m^3")
        return law.coefficient
    if isinstance(law, ArchardWear):
        check_positive("law.wear_coefficient", law.wear_coefficient, "-")
        check_positive("law.hardness", law.hardness, "Pa")
        check_positive("law.density", law.density, "kg/m^3")
        return law.density * law.wear_coefficient / (system.contact.friction * law.hardness)
    raise ParameterTypeError(f"law = {law!r} is not a wear law: use EnergyWear or ArchardWear")


def wear_factor(system, speed, law):
    """kappa = k_E / (rho 2b V) (m per joule per second, i.e. depth worn per passage per watt); speed V
    (m/s) any shape."""
    b = contact.geometry(system).b
    return energy_coefficient(system, law) / (law.density * 2 * b * jnp.asarray(speed))


def growth_exponent(system, speed, wavelength, law=DEFAULT_LAW):
    """Growth exponent per wheel passage, r = -kappa Re(W1 / Delta), kappa = k_E / (rho 2b V) (-; > 0
    grows), broadcast over speed V (m/s) and wavelength lambda (m); law: a wear law
    ([`EnergyWear`][jaxcorr.wear.EnergyWear] by default, k_E = 1e-9 kg/J, rho = 7800 kg/m^3, or
    [`ArchardWear`][jaxcorr.wear.ArchardWear]). After n passages Delta_n = Delta_0 exp(n r).

    Example:

    ```python
    import numpy as np
    import jaxcorr as jc

    system = jc.load_preset("afferrante2009")
    r = jc.growth_exponent(system, 30.0, np.array([0.05, 0.065, 0.08]))  # per passage (-)
    print(r)  # > 0 grows: Delta_n = Delta_0 exp(n r)
    ```
    """
    re = jnp.real(w1(system, speed, wavelength))
    return -wear_factor(system, speed, law) * re / system.ripple.amplitude


def passes_to_grow(system, speed, wavelength, from_amplitude, to_amplitude, law=DEFAULT_LAW):
    """Number of wheel passages for the ripple to grow from `from_amplitude` to `to_amplitude` (m)
    under the wear law `law`; `inf` where it does not grow.

    Example:

    ```python
    import jaxcorr as jc

    system = jc.load_preset("afferrante2009")
    print(jc.passes_to_grow(system, 30.0, 0.065, 1e-6, 10e-6))  # passages from 1 um to 10 um
    ```
    """
    check_positive("from_amplitude", from_amplitude, "m")
    check_positive("to_amplitude", to_amplitude, "m")
    r = growth_exponent(system, speed, wavelength, law)
    log_ratio = jnp.log(jnp.asarray(to_amplitude) / from_amplitude)
    grows = r > 0
    return jnp.where(grows, log_ratio / jnp.where(grows, r, 1.0), jnp.inf)


def wear_rate(system, speed, wavelength, law=DEFAULT_LAW):
    """Müller's complex wear rate per passage, lambda = -kappa W1 / Delta (-): Re = growth exponent,
    Im = phase drift of the ripple per passage (rad).

    Example:

    ```python
    import jaxcorr as jc

    system = jc.load_preset("afferrante2009")
    rate = jc.wear_rate(system, 30.0, 0.065)  # complex, per passage
    print(rate.real, rate.imag)  # growth exponent (-) and phase drift (rad)
    ```
    """
    kappa = wear_factor(system, speed, law)
    return -kappa * w1(system, speed, wavelength) / system.ripple.amplitude


def growth_rate_gf(exponent):
    """Cologne Egg wear growth rate per passage, G_f = |D_n/D_0|^{1/n} - 1 = exp(r) - 1 (its eq 9), from
    the growth exponent r per passage (any shape)."""
    return jnp.expm1(exponent)


def mean_wear_depth(system, speed, law=DEFAULT_LAW):
    """Uniform depth worn per wheel passage, k_E W0 / (rho 2b V) (m), with W0 = V eps0 Q0 the steady
    dissipation (eq 15); speed V (m/s)."""
    w0 = contact.dissipation(
        system, system.contact.normal_load, contact.steady_angular_speed(system, speed), speed
    )
    return wear_factor(system, speed, law) * w0


def bogie_growth_exponent(system, speed, wavelength, spacings, law=DEFAULT_LAW):
    """Growth exponent per passage of the whole group of wheels s_j apart ([`jaxcorr.bogie`][jaxcorr.bogie]),
    -kappa Re(W1_rail / Delta) (-); for wheels that do not interact, standing alike in their bays, it
    is n times one wheel's.

    Example:

    ```python
    import jaxcorr as jc

    system = jc.load_preset("afferrante2009")
    print(jc.bogie_growth_exponent(system, 30.0, 0.065, (0.0, 2.5)))  # per bogie passage (-)
    ```
    """
    kappa = wear_factor(system, speed, law)
    w1_rail = bogie_response(system, speed, wavelength, spacings).w1_rail
    return -kappa * jnp.real(w1_rail) / system.ripple.amplitude


def dynamics_omitted_growth(system, speed, wavelength, law=None):
    """Growth exponent per passage (-, > 0 grows) with the dynamic motion of wheel and track omitted
    (Müller 1999, Fig 6): P1 = k_H Delta, Omega1 = 0, W1 = W_P k_H Delta times the lag factor of
    `model.lag` (and the geometric gain of [`jaxcorr.geometric_filter`][jaxcorr.geometric_filter] with
    `model.geometric_filter = "muller"`); law: a wear law of this module (its default when None).
    Broadcast over speed V (m/s) and wavelength lambda (m); independent of V.

    Example:

    ```python
    import numpy as np
    import jaxcorr as jc

    system = jc.load_preset("afferrante2009")
    lam = np.array([0.03, 0.06, 0.12])  # m
    print(jc.dynamics_omitted_growth(system, 30.0, lam))  # growth exponent per passage (-)
    ```
    """
    check_positive("speed", speed, "m/s")
    check_positive("wavelength", wavelength, "m")
    law = DEFAULT_LAW if law is None else law
    speed, wavelength = jnp.asarray(speed), jnp.asarray(wavelength)
    g = contact.geometry(system)
    c, _, lagged = coupling.contact_coefficients(system, speed, wavelength)
    w_p = c.w_p
    if lagged:
        zeta = contact.dimensionless_frequency(g.a0, wavelength)
        w_p = w_p * contact.lag_factor(system.model.lag, zeta, system.contact.tractive_ratio)
    if check_geometric_filter(system) == "muller":
        w_p = w_p * geometric_filter(system, wavelength)
    return -wear_factor(system, speed, law) * g.k_hertz * jnp.real(w_p)


__all__ = [
    "DEFAULT_LAW",
    "RAIL_DENSITY",
    "ArchardWear",
    "EnergyWear",
    "bogie_growth_exponent",
    "dynamics_omitted_growth",
    "energy_coefficient",
    "growth_exponent",
    "growth_rate_gf",
    "mean_wear_depth",
    "passes_to_grow",
    "wear_factor",
    "wear_rate",
]
