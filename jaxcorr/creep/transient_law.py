"""The transient FASTSIM creep law of the growth model (`model.creep = "transient_fastsim"`): the coefficients
Q_P, Q_Omega, W_P, W_Omega of Afferrante & Ciavarella (2009, "Short-pitch rail corrugation: a possible
resonance-free regime as a step forward to explain the 'enigma'?", Wear, eq 6) from the frequency-domain
linearisation of the transient FASTSIM
([`jaxcorr.creep.linear_transient.linear_transient`][jaxcorr.creep.linear_transient.linear_transient]), at the
mean creepage of [`jaxcorr.creep.law.steady_creepage`][jaxcorr.creep.law.steady_creepage].

The linearisation gives, per unit relative perturbation of the load (N = N0 (1 + e^{i w t})) and of the
creepage (xi = xi0 (1 + e^{i w t})), the first harmonics of Fx and of the Archard wear deposited at a
fixed rail point (referred to the ripple's phase e^{i k X}). With xi = 1 - Omega R / V:

    Q_P = Fx^load / N0,             Q_Omega = -(R / V) Fx^creepage / xi0,
    W_P = c V wear^load / N0,       W_Omega = -R c wear^creepage / xi0,       c = mu H / k_w,

where wear is the worn cross-section per passage (m^2) and c V converts it to the dissipation scale: with
Archard's law the worn volume per metre of rail is k_w W / (mu H V)
([`jaxcorr.creep.law`][jaxcorr.creep.law]), so c V wear is the frictional power that deposits that wear. W1 is
then the wear that the rail point receives, in watts: the place where the dissipation lands is part of the
mechanics, and the lag factor of `model.lag` is not applied (nor the Carter/Barber functions:
`model.transient` is not used). The wear is FASTSIM's element friction work plus the elastic energy the
material carries out of the patch, booked as slip work where it leaves
([`jaxcorr.creep.fastsim.exit_release`][jaxcorr.creep.fastsim.exit_release]): in steady rolling the two
together meet the creepage work even where the slip zone is a fraction of an element (docs/contact.md, "The
energy that leaves the patch"; grid: `model.creep_grid`).

The responses depend on the wavelength through zeta = 4 pi a0 / lambda only. They are computed once per system
on `N_NODES` equally spaced nodes 0 <= zeta <= `ZETA_MAX` (values and their zeta-derivatives by forward-mode
AD) and interpolated by cubic Hermite polynomials
([`tabulated_response`][jaxcorr.creep.transient_law.tabulated_response]): a map, the Newton refinement of its
minima and every growth computation then cost one table, not one transient linearisation per point, and the
interpolant is C1 in zeta (Newton needs its first two derivatives). The interpolation error is of fourth order
in the node spacing (measured and tested against the direct linearisation). `ZETA_MAX` = 16 covers lambda >= 4
pi a0 / 16 = 0.785 a0 (about 5 mm for a0 = 6 mm); shorter wavelengths are rejected
([`check_wavelengths`][jaxcorr.creep.transient_law.check_wavelengths]).
"""

from __future__ import annotations

import jax
import jax.numpy as jnp
import numpy as np

from .. import contact
from .fastsim import HARDNESS, WEAR_COEFFICIENT
from .law import contact_state, steady_creepage
from .linear_transient import Harmonics, LinearTransient, linear_transient

ZETA_MAX = 16.0
"""The largest zeta = 4 pi a0 / lambda of the interpolation table (-)."""
N_NODES = 33
"""Nodes of the table, 0 <= zeta <= ZETA_MAX (spacing 0.5)."""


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
    """[`jaxcorr.creep.linear_transient.LinearTransient`][jaxcorr.creep.linear_transient.LinearTransient] of
    the system's contact at zeta (any shape) on the system's FASTSIM grid, at speed 1 m/s (the forces and the
    wear do not depend on the speed)."""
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
        patch_follows_load=system.model.creep_patch == "hertz",
    )


def check_wavelengths(system, wavelength) -> None:
    """ValueError where a concrete `wavelength` (m) is shorter than the table covers, i.e. where
    zeta = 4 pi a0 / lambda > `ZETA_MAX` (a0 of the system's contact)."""
    if isinstance(wavelength, jax.core.Tracer):
        return
    a0 = contact.geometry(system).a0
    if isinstance(a0, jax.core.Tracer):
        return
    shortest = 4 * np.pi * float(a0) / ZETA_MAX
    lam = np.asarray(wavelength, dtype=float)
    if lam.size and np.min(lam) < shortest:
        raise ValueError(
            f"wavelength = {np.min(lam):.6g} m is shorter than model.creep = 'transient_fastsim' covers: "
            f"the valid range is wavelength >= 4 pi a0 / {ZETA_MAX:g} = {shortest:.6g} m"
        )


def table(system) -> tuple[LinearTransient, LinearTransient]:
    """(the linearisation at the `N_NODES` nodes 0 <= zeta <= `ZETA_MAX`, its derivative by zeta): the
    interpolation table of [`tabulated_response`][jaxcorr.creep.transient_law.tabulated_response]."""
    nodes = jnp.linspace(0.0, ZETA_MAX, N_NODES)
    return jax.jvp(lambda z: response(system, z), (nodes,), (jnp.ones_like(nodes),))


def hermite(values, slopes, zeta):
    """Cubic Hermite interpolation on the equally spaced table nodes: values, slopes (N_NODES, ...) at
    the nodes, zeta any shape; returns zeta's shape + the trailing shape of `values`."""
    h = ZETA_MAX / (N_NODES - 1)
    u = jnp.asarray(zeta) / h
    i = jnp.clip(jnp.floor(u), 0, N_NODES - 2).astype(jnp.int32)
    t = (u - i).reshape(u.shape + (1,) * (values.ndim - 1))
    h00 = (1 + 2 * t) * (1 - t) ** 2
    h10 = t * (1 - t) ** 2
    h01 = t**2 * (3 - 2 * t)
    h11 = t**2 * (t - 1)
    return h00 * values[i] + h10 * h * slopes[i] + h01 * values[i + 1] + h11 * h * slopes[i + 1]


def tabulated_response(system, zeta) -> LinearTransient:
    """[`response`][jaxcorr.creep.transient_law.response] at zeta (any shape, 0 <= zeta <= `ZETA_MAX`)
    interpolated from [`table`][jaxcorr.creep.transient_law.table]: the drive responses interpolated, the
    steady and mean values exact."""
    r, d = table(system)

    def interpolate(h, dh):
        return Harmonics(*(hermite(v, s, zeta) for v, s in zip(h, dh, strict=True)))

    return r._replace(
        load=interpolate(r.load, d.load), creepage=interpolate(r.creepage, d.creepage), zeta=zeta
    )


def coefficients(system, speed, wavelength):
    """(Q_P, Q_Omega, W_P, W_Omega at (speed, wavelength), broadcast; their zeta -> 0 limits at speed) as
    [`jaxcorr.contact.Coefficients`][jaxcorr.contact.Coefficients], complex and real. speed V (m/s),
    wavelength lambda (m)."""
    g = contact.geometry(system)
    check_wavelengths(system, wavelength)
    zeta = contact.dimensionless_frequency(g.a0, jnp.asarray(wavelength))
    r = tabulated_response(system, zeta)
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
