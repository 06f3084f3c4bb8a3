"""The transient FASTSIM creep law of the growth model (``model.creep = "transient_fastsim"``): the
coefficients Q_P, Q_Omega, W_P, W_Omega of Afferrante & Ciavarella (2009, "Short-pitch rail corrugation:
a possible resonance-free regime as a step forward to explain the 'enigma'?", Wear, eq 6) from the
frequency-domain linearisation of the transient FASTSIM (:func:`jaxcorr.creep.linear_transient.
linear_transient`), at the mean creepage of :func:`jaxcorr.creep.law.steady_creepage`.

The linearisation gives, per unit relative perturbation of the load (N = N0 (1 + e^{i w t})) and of the
creepage (xi = xi0 (1 + e^{i w t})), the first harmonics of Fx and of the Archard wear deposited at a
fixed rail point (referred to the ripple's phase e^{i k X}). With xi = 1 - Omega R / V:

    Q_P = Fx^load / N0,             Q_Omega = -(R / V) Fx^creepage / xi0,
    W_P = c V wear^load / N0,       W_Omega = -R c wear^creepage / xi0,       c = mu H / k_w,

where wear is the worn cross-section per passage (m^2) and c V converts it to the dissipation scale:
with Archard's law the worn volume per metre of rail is k_w W / (mu H V) (:mod:`jaxcorr.creep.law`), so
c V wear is the frictional power that deposits that wear. W1 is then the wear that the rail point
receives, in watts: the place where the dissipation lands is part of the mechanics, and the lag factor of
``model.lag`` is not applied (nor the Carter/Barber functions: ``model.transient`` is not used). The
wear is FASTSIM's element friction work, so the slip zone must be resolved by the grid
(``model.creep_grid``; docs/contact.md, "Creep laws in the growth model").
"""

from __future__ import annotations

import jax
import jax.numpy as jnp

from .. import contact
from .fastsim import HARDNESS, WEAR_COEFFICIENT
from .law import contact_state, steady_creepage
from .linear_transient import linear_transient


def check_system(system) -> None:
    """ValueError for a concrete tractive ratio of 0: the creepage drive of the linearisation is per
    unit relative creepage, xi0 (1 + e^{i w t}), which vanishes with xi0."""
    tau = system.contact.tractive_ratio
    if not isinstance(tau, jax.core.Tracer) and not jnp.all(jnp.asarray(tau) > 0):
        raise ValueError(
            f"contact.tractive_ratio = {tau!r} must be > 0 with model.creep = 'transient_fastsim' "
            "(the creepage response is per unit relative creepage)"
        )


def response(system, zeta):
    """:class:`jaxcorr.creep.linear_transient.LinearTransient` of the system's contact at zeta (any shape)
    on the system's FASTSIM grid, at speed 1 m/s (the forces and the wear do not depend on the speed)."""
    check_system(system)
    g = contact.geometry(system)
    s = contact_state(system)
    n = system.model.creep_grid
    xi0 = steady_creepage(system)
    return linear_transient(
        xi0,
        s.eta,
        s.phi,
        s.normal_load,
        s.a,
        s.b,
        s.friction,
        g.shear_modulus,
        system.rail.poisson_ratio,
        zeta,
        nx=n,
        ny=n,
        pressure_shape=system.model.creep_pressure,
    )


def coefficients(system, speed, wavelength):
    """(Q_P, Q_Omega, W_P, W_Omega at (speed, wavelength), broadcast; their zeta -> 0 limits at speed) as
    :class:`jaxcorr.contact.Coefficients`, complex and real. speed V (m/s), wavelength lambda (m)."""
    g = contact.geometry(system)
    zeta = contact.dimensionless_frequency(g.a0, jnp.asarray(wavelength))
    r = response(system, zeta)
    p0, radius = system.contact.normal_load, system.wheel.radius
    xi0 = r.xi0
    inv_xi = jnp.where(xi0 > 0, 1 / jnp.where(xi0 > 0, xi0, 1.0), 0.0)
    c = system.contact.friction * HARDNESS / WEAR_COEFFICIENT

    def coeffs(load, creepage):
        return contact.Coefficients(
            q_p=load.fx / p0 + 0 * speed,
            q_omega=-radius / speed * creepage.fx * inv_xi,
            w_p=c * speed * load.wear / p0,
            w_omega=-radius * c * creepage.wear * inv_xi + 0 * speed,
        )

    return coeffs(r.load, r.creepage), coeffs(r.load_steady, r.creepage_steady)
