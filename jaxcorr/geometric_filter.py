"""Müller's geometric filter: how the lateral structure of the contact filters the wear fluctuation, and
the wear rate with the structural dynamics omitted.

Müller (1999, "A linear wheel-track model to predict instability and short pitch corrugation", J. Sound
Vib.) writes the ripple and the frictional work across the contact width 2b in three lateral shapes (his
eq 1 and the frictional-work expansion of his Sec 5: uniform, tilt eta/b, curvature 3/2 (eta/b)^2 - 1/2),
grows them with the frictional-energy hypothesis (Sec 5: d Delta z / dn = -(k0 / rho A) Delta W) into
three wear rates lambda_1..3 (his eq 10), and calls the dominant one, Re lambda_3, computed with the
dynamic motion of wheel and track omitted, a geometric filter that "promotes corrugation growth in a
wavelength band between 0.02 and 0.1 m" and "is independent of vehicle speed" (Sec 5.1, Fig 6). The paper
gives the filter as that computed curve, not as a formula. This module gives the two parts of it that the
project's model can carry (docs/geometric_filter.md derives both):

1. [`dynamics_omitted_growth`][jaxcorr.wear.dynamics_omitted_growth] (in [`jaxcorr.wear`][jaxcorr.wear],
   above the solve it omits): the growth exponent per passage with the receptances of wheel and
   track and the wheel's rotational response omitted, Müller's construction of Fig 6 in this model:
   P1 = k_H Delta, Omega1 = 0, so W1 = W_P k_H Delta (times the lag factor) and
   r = -kappa k_H Re(W_P L), kappa = k_E / (rho 2b V). W_P is proportional to V and kappa to 1/V, and the
   transient functions and the lag depend on k a0 only, so r depends on the wavelength alone: Müller's
   speed independence holds exactly.

2. [`geometric_filter`][jaxcorr.geometric_filter.geometric_filter]: the lateral filter of the wear of one
passage. The strips of the FASTSIM patch
   run along the wheel's rolling direction; at angle of attack psi the strip at lateral offset eta_j
   crosses the rail at x = V t + psi eta_j. A ripple Delta exp(i k x) with wavefronts square to the rail is
   read by the strips with their shares p_j of the normal load, and the wear of strip j (share w_j of the
   wear fluctuation, from [`jaxcorr.creep.operating.linearise`][jaxcorr.creep.operating.linearise]) is laid
   down psi eta_j further on, so the patch-averaged wear of one passage is multiplied by

       G_pass(k, psi) = sum_i sum_j p_i w_j exp(i k psi (eta_i - eta_j)),   sum p = sum w = 1.

   Over many passages the angle of attack is Gaussian, psi ~ N(psi0, s^2) (vehicles, wheel profiles,
   curving); each passage's growth is small, so the growth exponent is multiplied by the mean,

       G(k) = sum_m c_m exp(i k psi0 m dy - (k s m dy)^2 / 2),   c_m = sum_i p_i w_(i-m)

   (eta_i - eta_j = m dy on the uniform strip grid). G = 1 at psi0 = s = 0 and for k -> 0; it is a
   low-pass in wavelength with its half-gain point near lambda = 2 pi |psi| b / 1.39 for uniform shares.
   The lateral wander of the contact from pass to pass does not enter: it moves the whole patch, reading
   and wear alike, and averages the tilt and curvature shapes of Müller's eq 1 out of a ripple uniform
   across the running band, which is the ripple the longitudinal model carries.

With `model.geometric_filter = "muller"` the wear fluctuation W1 of every growth computation is filtered, the
load part W_P P1 by the gain of the load shares dD_j/dN and the creepage part W_Omega Omega1 by that of the
creepage shares dD_j/dxi ([`jaxcorr.coupling.transfer`][jaxcorr.coupling.transfer]), so growth maps, forecasts
and the design objectives all minimise the filtered field.
"""

from __future__ import annotations

from typing import Any, NamedTuple

import jax
import jax.numpy as jnp
import numpy as np

from . import contact
from ._checks import check_positive
from .params import GEOMETRIC_FILTER_OPTIONS

HALF_GAIN_ARGUMENT = 1.3915573782515103  # x with (sin x / x)^2 = 1/2


class LateralShapes(NamedTuple):
    """The lateral structure of the FASTSIM patch: strip centres eta (ny,) (m), strip width dy (m), the
    strips' shares of the normal load p (ny,) (-, sum 1), of the load part of the wear fluctuation
    w_load (ny,) (-, sum 1, dD_j/dN) and of its creepage part w_creepage (ny,) (-, sum 1, dD_j/dxi)."""

    eta: Any
    dy: Any
    p: Any
    w_load: Any
    w_creepage: Any


class GeometricGains(NamedTuple):
    """Gains (complex, -, shape of the wavelength) of the load part and the creepage part of W1."""

    load: Any
    creepage: Any


def check_geometric_filter(system) -> str:
    """`system.model.geometric_filter`, or a ValueError naming the valid options."""
    option = system.model.geometric_filter
    if option not in GEOMETRIC_FILTER_OPTIONS:
        raise ValueError(
            f"model.geometric_filter = {option!r} is not one of {', '.join(GEOMETRIC_FILTER_OPTIONS)}"
        )
    return option


def load_shares(eta, b, pressure: str):
    """Shares of the normal load carried by strips at eta (m) of a patch of lateral semi-axis b (m): the
    pressure integrated along each strip, (1 - (eta/b)^2) for the elliptic (Hertz) pressure and
    (1 - (eta/b)^2)^(3/2) for the parabolic one, normalised to sum 1."""
    u = jnp.clip(1 - (eta / b) ** 2, 0.0, None)
    if pressure == "elliptic":
        s = u
    elif pressure == "parabolic":
        s = u * jnp.sqrt(u)
    else:
        raise ValueError(f"model.creep_pressure = {pressure!r} is not one of elliptic, parabolic")
    return s / jnp.sum(s)


def lateral_shapes(system) -> LateralShapes:
    """The [`LateralShapes`][jaxcorr.geometric_filter.LateralShapes] of `system`'s FASTSIM patch at its
    operating point (any `model.creep`: the shapes come from steady FASTSIM on the `model.creep_grid`
    grid)."""
    from .creep import law  # the FASTSIM modules are imported on first use

    grid = law.strip_grid(system)
    lin = law.linearisation(system)
    g = contact.geometry(system)
    p = load_shares(grid.y, g.b, system.model.creep_pressure)
    return LateralShapes(
        eta=grid.y,
        dy=grid.dy,
        p=p,
        w_load=lin.strips_n / jnp.sum(lin.strips_n),
        w_creepage=lin.strips_xi / jnp.sum(lin.strips_xi),
    )


def _check_angles(angle, spread) -> None:
    for name, value, lo in (("angle_of_attack", angle, -0.1), ("angle_of_attack_spread", spread, 0.0)):
        if isinstance(value, (int, float, np.ndarray, np.generic)):
            arr = np.asarray(value, float)
            if not np.all(np.isfinite(arr) & (arr >= lo) & (arr <= 0.1)):
                raise ValueError(f"contact.{name} = {value} is outside the valid range [{lo:g}, 0.1] (rad)")


def filter_gain(p, w, dy, wavelength, angle, spread):
    """The mean passage gain G(k) (complex, -) of the module docstring for strip shares p, w (ny,) (any
    normalisation: divided by their sums here), strip width dy (m), wavelength lambda (m, > 0, any shape),
    mean angle of attack psi0 (rad) and its standard deviation s (rad, >= 0)."""
    check_positive("wavelength", wavelength, "m")
    _check_angles(angle, spread)
    return _filter_gain(p, w, dy, wavelength, angle, spread)


@jax.jit
def _filter_gain(p, w, dy, wavelength, angle, spread):
    p = p / jnp.sum(p)
    w = w / jnp.sum(w)
    n = p.shape[-1]
    c = jnp.correlate(p, w, mode="full")  # c[m + n - 1] = sum_i p_i w_(i-m)
    sep = (jnp.arange(2 * n - 1) - (n - 1)) * dy  # eta_i - eta_j
    k = 2 * jnp.pi / jnp.asarray(wavelength)[..., None]
    # exp(i k psi0 (eta_i - eta_j) - (k s (eta_i - eta_j))^2 / 2)
    phase = k * angle * sep
    decay = -0.5 * (k * spread * sep) ** 2
    return jnp.sum(c * jnp.exp(decay + 1j * phase), axis=-1)


def geometric_gains(system, wavelength) -> GeometricGains:
    """The [`GeometricGains`][jaxcorr.geometric_filter.GeometricGains] of `system` at wavelength lambda (m,
    any shape): the load and the creepage part of W1, with `contact.angle_of_attack` and
    `contact.angle_of_attack_spread`."""
    s = lateral_shapes(system)
    c = system.contact
    return GeometricGains(
        load=filter_gain(s.p, s.w_load, s.dy, wavelength, c.angle_of_attack, c.angle_of_attack_spread),
        creepage=filter_gain(
            s.p, s.w_creepage, s.dy, wavelength, c.angle_of_attack, c.angle_of_attack_spread
        ),
    )


def geometric_filter(system, wavelength):
    """Müller's geometric (lateral) filter of the wear of one passage, averaged over the passes: the gain
    (complex, -, shape of `wavelength`) of the load part of W1, the part Müller's filter of Fig 6 keeps
    (dynamics omitted). wavelength lambda (m, > 0). Real for a laterally symmetric contact (no lateral
    creepage or spin) at psi0 = 0; 1 at psi0 = s = 0."""
    return geometric_gains(system, wavelength).load


def half_gain_wavelength(angle, b):
    """The wavelength (m) at which the gain of uniform shares across 2b (m) falls to 1/2 at a fixed angle
    of attack psi (rad): (sin(k psi b) / (k psi b))^2 = 1/2, lambda = 2 pi |psi| b / 1.3916."""
    return 2 * np.pi * np.abs(angle) * b / HALF_GAIN_ARGUMENT


__all__ = [
    "HALF_GAIN_ARGUMENT",
    "GeometricGains",
    "LateralShapes",
    "check_geometric_filter",
    "filter_gain",
    "geometric_filter",
    "geometric_gains",
    "half_gain_wavelength",
    "lateral_shapes",
    "load_shares",
]
