"""The lateral distribution of the first-order dissipation W1 and of the Archard wear across the strips of
the FASTSIM contact (`model.creep = "fastsim"` or `"transient_fastsim"`), from the solved response P1,
Omega1 of [`jaxcorr.coupling.response`][jaxcorr.coupling.response] and the strip linearisation of the creep
laws ([`jaxcorr.creep.law`][jaxcorr.creep.law], [`jaxcorr.creep.transient_law`][jaxcorr.creep.transient_law]).

Strip j of the steady contact dissipates D_j = sum_i [(xi - phi y_j) px + (eta + phi x_i) py] dA per unit
speed (the rigid-slip power, [`jaxcorr.creep.law`][jaxcorr.creep.law]); with Archard's law (Johansson &
Nielsen 2007, "Rail corrugation growth — influence of powered wheelsets with wheel tread irregularities",
Wear 262, eq 4) the depth worn per passage on strip j is k_w D_j / (mu H dy). The first-order share of
strip j is W_P,j P1 + W_Omega,j Omega1, so the shares sum to W1.
"""

from __future__ import annotations

from typing import Any, NamedTuple

import jax.numpy as jnp

from . import contact, coupling
from ._checks import check_positive
from .coupling import ONE_CONTACT
from .creep.fastsim import HARDNESS, WEAR_COEFFICIENT
from .creep.law import check_creep, linearisation, strip_grid
from .track_matrix import contact_matrix


class WearDistribution(NamedTuple):
    """The first-order dissipation and Archard wear per lateral strip of the contact.

    y: strip centres (ny,) (m); strip_width (m); w1: complex W1 share of each strip, shape
    broadcast(speed, wavelength) + (ny,) (W), summing over the last axis to [`jaxcorr.w1`][jaxcorr.growth.w1];
    depth1: complex first-order Archard depth worn per passage on each strip, k_w w1 / (mu H V dy) (m),
    same shape; w0: steady dissipation of each strip (ny,) at the speed (W), and depth0 its depth (m).
    """

    y: Any
    strip_width: Any
    w1: Any
    depth1: Any
    w0: Any
    depth0: Any


def wear_distribution(
    system, speed, wavelength, wear_coefficient=WEAR_COEFFICIENT, hardness=HARDNESS
) -> WearDistribution:
    """Lateral distribution of W1 and of the first-order Archard wear, for the FASTSIM creep laws.

    speed V (m/s) and wavelength lambda (m) broadcast together; wear_coefficient k_w (-) and hardness H
    (Pa) of Archard's law (defaults of [`jaxcorr.creep.fastsim`][jaxcorr.creep.fastsim]; with
    `"transient_fastsim"` the wear itself is computed with the defaults, which the conversion to watts then
    cancels).

    The slip's angular-speed fluctuation S1 of the solve ([`jaxcorr.solve`][jaxcorr.solve]) drives the
    creepage part: Omega1 on a rigid rail, Omega1 + i omega u1 / R where the running surface moves along
    the rail (`model.rail_longitudinal`), written Omega1 below.

    - `"fastsim"`: each strip's share is (W_P,j P1 + W_Omega,j Omega1) times the same transient
      function and lag factor as the total, W_P,j = V dD_j/dN, W_Omega,j = -R dD_j/dxi
      ([`jaxcorr.creep.operating.strip_power`][jaxcorr.creep.operating.strip_power]); depth1 = k_w w1 / (mu H
      V dy).
    - `"transient_fastsim"`: the wear of each strip at a fixed rail point from the linearised
      transient FASTSIM ([`jaxcorr.creep.transient_law`][jaxcorr.creep.transient_law]), w1 = (mu H V / k_w) dy
      depth1.
    - `"carter"` has no lateral resolution: ValueError.

    Example:

    ```python
    import jaxcorr as jc

    system = jc.load_preset("afferrante2009", {"model.creep": "fastsim", "model.creep_grid": 16})
    d = jc.wear_distribution(system, 30.0, 0.065)  # V (m/s), lambda (m)
    print(d.y.shape, abs(d.depth1).max())  # strip centres y (m); first-order wear depth per passage (m)
    ```
    """
    return bogie_wear_distribution(system, speed, wavelength, ONE_CONTACT, wear_coefficient, hardness)


def _check_lateral(system, speed, wavelength, wear_coefficient, hardness):
    creep = check_creep(system)
    if creep == "carter":
        raise ValueError(
            "model.creep = 'carter' has no lateral wear distribution: use model.creep = 'fastsim' or "
            "'transient_fastsim'"
        )
    check_positive("speed", speed, "m/s")
    check_positive("wavelength", wavelength, "m")
    check_positive("wear_coefficient", wear_coefficient, "-")
    check_positive("hardness", hardness, "Pa")
    return creep


def _strips(system, speed, wavelength, creep, p1, slip1, wear_coefficient, hardness):
    """The [`WearDistribution`][jaxcorr.lateral_wear.WearDistribution] of contacts with the load fluctuation
    p1 (N) and the slip's angular-speed fluctuation slip1 (rad/s: Omega1, plus i omega u1 / R where the
    running surface moves along the rail, [`jaxcorr.solve`][jaxcorr.solve]), both of shape
    broadcast(speed, wavelength)."""
    grid = strip_grid(system)
    radius = system.wheel.radius
    mu = system.contact.friction
    v = speed[..., None]
    per_watt = wear_coefficient / (mu * hardness * v * grid.dy)
    lam = wavelength
    p1, slip1 = p1[..., None], slip1[..., None]
    if creep == "transient_fastsim":
        from .creep.transient_law import tabulated_response

        g = contact.geometry(system)
        t = tabulated_response(system, contact.dimensionless_frequency(g.a0, lam))
        p0 = system.contact.normal_load
        inv_xi = jnp.where(t.xi0 > 0, 1 / jnp.where(t.xi0 > 0, t.xi0, 1.0), 0.0)
        # the default wear law of the linearisation, converted to the dissipation scale and back to
        # the requested one
        to_watts = mu * HARDNESS / WEAR_COEFFICIENT * v * grid.dy
        w1 = to_watts * (t.load.wear_strips / p0 * p1 - radius / v * t.creepage.wear_strips * inv_xi * slip1)
        w0 = to_watts * t.mean.wear_strips
        return WearDistribution(
            y=grid.y, strip_width=grid.dy, w1=w1, depth1=per_watt * w1, w0=w0, depth0=per_watt * w0
        )
    lin = linearisation(system)
    g = contact.geometry(system)
    zeta = contact.dimensionless_frequency(g.a0, lam)
    if system.model.transient:
        _, _, hw_p, hw_omega = contact.transient_functions(zeta, g.alpha)
    else:
        hw_p = hw_omega = jnp.ones_like(zeta)
    lag = contact.lag_factor(system.model.lag, zeta, system.contact.tractive_ratio)[..., None]
    w1 = (
        v * lin.strips_n * hw_p[..., None] * p1 - radius * lin.strips_xi * hw_omega[..., None] * slip1
    ) * lag
    w0 = v * lin.strips
    return WearDistribution(
        y=grid.y, strip_width=grid.dy, w1=w1, depth1=per_watt * w1, w0=w0, depth0=per_watt * w0
    )


def bogie_wear_distribution(
    system, speed, wavelength, spacings, wear_coefficient=WEAR_COEFFICIENT, hardness=HARDNESS
) -> WearDistribution:
    """The lateral distribution of the wear of a group of wheels s_j (m) behind the leading one on one rail
    ([`jaxcorr.bogie.bogie_response`][jaxcorr.bogie.bogie_response]), in rail coordinates: each wheel's
    strips as in [`wear_distribution`][jaxcorr.lateral_wear.wear_distribution], with the slip of its
    contact (its Omega1 and, with `model.rail_longitudinal` = surface or rotation, the running surface's
    velocity i omega u1 / R), summed over the wheels with the ripple's phase exp(i k s_j), as W1_rail is.
    w1 and depth1: shape broadcast(speed, wavelength) + (ny,), summing over the strips to the bogie's
    W1_rail (W) and the first-order depth worn per bogie passage on each strip (m); w0, depth0: one wheel's
    steady dissipation and depth per strip, shape speed.shape + (ny,) (W, m)."""
    from .bogie import check_spacings

    creep = _check_lateral(system, speed, wavelength, wear_coefficient, hardness)
    speed, wavelength = jnp.asarray(speed), jnp.asarray(wavelength)
    s = jnp.asarray(check_spacings(spacings), dtype=float)
    x = coupling.linearised(system, speed, wavelength)
    k = 2 * jnp.pi / wavelength[..., None]
    h = contact_matrix(system, x.omega, s)
    r = coupling.solve_wheels(system, x, h, system.ripple.amplitude * jnp.exp(-1j * k * s))
    slip1 = r.omega1 + 1j * x.omega[..., None] * r.u1 / system.wheel.radius
    # each wheel on a trailing axis: speed and wavelength broadcast to (..., N)
    d = _strips(
        system, speed[..., None], wavelength[..., None], creep, r.p1, slip1, wear_coefficient, hardness
    )
    phase = jnp.exp(1j * k * s)[..., None]
    return d._replace(
        w1=jnp.sum(d.w1 * phase, axis=-2),
        depth1=jnp.sum(d.depth1 * phase, axis=-2),
        w0=d.w0[..., 0, :],
        depth0=d.depth0[..., 0, :],
    )


def centre_line(distribution: WearDistribution):
    """The value on the centre line y = 0 of the running band of a per-strip quantity's last axis: the
    middle strip (odd count) or the mean of the two middle ones (even count, the linear interpolation to y
    = 0), shape distribution.depth1.shape[:-1]: the first-order depth there (m per unit of the
    distribution's scale)."""
    ny = distribution.depth1.shape[-1]
    mid = ny // 2
    if ny % 2:
        return distribution.depth1[..., mid]
    return 0.5 * (distribution.depth1[..., mid - 1] + distribution.depth1[..., mid])


__all__ = ["WearDistribution", "bogie_wear_distribution", "centre_line", "wear_distribution"]
