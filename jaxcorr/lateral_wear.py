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
from .creep.fastsim import HARDNESS, WEAR_COEFFICIENT
from .creep.law import check_creep, linearisation, strip_grid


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
    speed, wavelength = jnp.asarray(speed), jnp.asarray(wavelength)
    grid = strip_grid(system)
    r = coupling.response(system, speed, wavelength)
    radius = system.wheel.radius
    # the slip's angular speed: the wheel's, and the rail's running surface moving with it (u1 = 0 on a
    # longitudinally rigid rail), as in the coupled solve
    slip = r.omega1 + 1j * r.omega * r.u1 / radius
    mu = system.contact.friction
    v = speed[..., None]
    per_watt = wear_coefficient / (mu * hardness * v * grid.dy)
    if creep == "transient_fastsim":
        from .creep.transient_law import tabulated_response

        g = contact.geometry(system)
        t = tabulated_response(system, contact.dimensionless_frequency(g.a0, wavelength))
        p0 = system.contact.normal_load
        inv_xi = jnp.where(t.xi0 > 0, 1 / jnp.where(t.xi0 > 0, t.xi0, 1.0), 0.0)
        # the default wear law of the linearisation, converted to the dissipation scale and back to
        # the requested one
        to_watts = mu * HARDNESS / WEAR_COEFFICIENT * v * grid.dy
        w1 = to_watts * (
            t.load.wear_strips / p0 * r.p1[..., None]
            - radius / v * t.creepage.wear_strips * inv_xi * slip[..., None]
        )
        w0 = to_watts * t.mean.wear_strips
        return WearDistribution(
            y=grid.y, strip_width=grid.dy, w1=w1, depth1=per_watt * w1, w0=w0, depth0=per_watt * w0
        )
    lin = linearisation(system)
    g = contact.geometry(system)
    if system.model.transient:
        zeta = contact.dimensionless_frequency(g.a0, wavelength)
        _, _, hw_p, hw_omega = contact.transient_functions(zeta, g.alpha)
    else:
        hw_p = hw_omega = jnp.ones_like(r.zeta)
    lag = contact.lag_factor(system.model.lag, r.zeta, system.contact.tractive_ratio)
    w1 = (
        v * lin.strips_n * (hw_p * r.p1)[..., None] - radius * lin.strips_xi * (hw_omega * slip)[..., None]
    ) * lag[..., None]
    w0 = v * lin.strips
    return WearDistribution(
        y=grid.y, strip_width=grid.dy, w1=w1, depth1=per_watt * w1, w0=w0, depth0=per_watt * w0
    )


__all__ = ["WearDistribution", "wear_distribution"]
