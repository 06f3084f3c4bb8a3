"""Several wheels on one rail (a bogie; Johansson & Nielsen 2007): the contact forces of all wheels from
the track's cross-receptances, each wheel's Q1, Omega1 and W1, and their wear summed in rail coordinates.

Wheel j runs a distance s_j behind the leading wheel (s_0 = 0), at rail coordinate x_j(t) = V t - s_j,
so it meets the ripple Delta exp(i k x) as Delta exp(i omega t) exp(-i k s_j). Contact compatibility at
each wheel (eq 31 of Afferrante & Ciavarella 2009 for one wheel) becomes the small linear system

    sum_l [H_r(x_j, x_l) + delta_jl (H_w + 1/k_H)] P_l = Delta exp(-i k s_j),

with H_r(x_j, x_l) the rail deflection at wheel j per unit force at wheel l (stationary loads: the convection
of the track's response by V is neglected, as in the one-wheel model). It is the one linear solve of
[`jaxcorr.solve`][jaxcorr.solve] that one wheel uses too, with the receptance matrix of the N wheels; each
wheel's W1_j then follows from its P_j through the same chain as one wheel
([`jaxcorr.coupling.transfer`][jaxcorr.coupling.transfer]). Wheel j
passes rail point x at t = (x + s_j)/V, so its wear there is proportional to Re(W1_j exp(i k s_j) exp(i k x)):
the bogie's dissipation fluctuation in the rail's frame, with the phase of the ripple, is

    W1_rail = sum_j W1_j exp(+i k s_j),

which for one wheel is W1, and for wheels that do not interact (cross-receptances -> 0) the sum of each
lone wheel's W1 at its own position (n W1 when the wheels stand alike in their bays).

On a discrete track the wheels stand at x_j = track.position - s_j measured from a support, so the
wheels' positions in their bays follow from the spacing (the track is periodic); the linear model holds
them fixed there, as it holds one wheel at `track.position`.
"""

from typing import Any, NamedTuple

import jax
import jax.numpy as jnp
import numpy as np

from . import contact
from ._checks import check_positive
from .coupling import linearised, solve_wheels
from .receptances import wheel_receptance
from .track_matrix import contact_matrix, vertical_matrix


def check_spacings(spacings, name="spacings"):
    """Validate wheel spacings s_j (m, concrete): a non-empty 1-D tuple, s_0 = 0, strictly increasing
    (`name`: the argument, for the message)."""
    try:
        s = np.asarray(spacings, dtype=float)
    except (TypeError, ValueError):
        raise ValueError(f"{name} = {spacings!r} (m) is not a list of numbers") from None
    if s.ndim != 1 or s.size < 1 or s[0] != 0 or np.any(~np.isfinite(s)) or np.any(np.diff(s) <= 0):
        raise ValueError(
            f"{name} = {[float(x) for x in np.atleast_1d(s)]} (m) must start at 0 and increase strictly, "
            "every value finite (wheel spacings: the distance of each wheel behind the leading one)"
        )
    return tuple(float(v) for v in s)


def receptance_matrix(track, omega, spacings):
    """Rail receptances between the contact points, H[..., j, l] = deflection at wheel j per unit force
    at wheel l (m/N, complex), shape omega.shape + (n, n). spacings: s_j (m), a tuple of floats.

    Discrete track: [`cross_receptance`][jaxcorr.receptances.rail_discrete.cross_receptance] at x_j = position
    - s_j. Continuous track and Euler tail: the transfer receptance at distance |s_j - s_l| (translation
    invariant). A measured track has no transfer receptance and is refused.
    """
    return _receptance_matrix(track, omega, jnp.asarray(spacings, dtype=float))


@jax.jit
def _receptance_matrix(track, omega, s):
    return vertical_matrix(track, omega, s)


class BogieResponse(NamedTuple):
    """First-order response of n wheels on one rail to the ripple Delta exp(i k x).

    p1, q1, omega1, w1: per wheel, shape (..., n), complex amplitudes in each wheel's own time frame
    (N, N, rad/s, W); w1_rail (...): sum_j W1_j exp(i k s_j), the bogie's dissipation fluctuation with
    the ripple's phase in rail coordinates (W), to compare with one wheel's W1; omega (rad/s), zeta (-).
    """

    p1: Any
    q1: Any
    omega1: Any
    w1: Any
    w1_rail: Any
    omega: Any
    zeta: Any


def contact_force_matrix(system, omega, spacings):
    """Contact forces per unit roughness, M[..., j, l] = P_j / r_l (N/m, complex), shape
    omega.shape + (n, n): the force at wheel j for a unit roughness amplitude under wheel l alone,
    M = [H_r + (H_w + 1/k_H) I]^{-1}. Its peaks are the resonances of the coupled wheels and rail,
    among them the local rail bending modes between the wheelsets. omega (rad/s).

    Example:

    ```python
    import numpy as np
    import jaxcorr as jc

    system = jc.load_preset("afferrante2009")
    omega = 2 * np.pi * np.array([100.0, 500.0])  # rad/s
    m = jc.contact_force_matrix(system, omega, (0.0, 2.5))
    print(m.shape)  # (2, 2, 2): P_j / r_l in N/m
    ```
    """
    check_positive("omega", omega, "rad/s")
    return _contact_force_matrix(system, omega, jnp.asarray(check_spacings(spacings), dtype=float))


@jax.jit
def _contact_force_matrix(system, omega, s):
    omega = jnp.asarray(omega)
    k_hertz = contact.geometry(system).k_hertz
    # normalised by the contact compliance 1/k_H, so the inverse works on O(1) numbers
    h_own = (wheel_receptance(system.wheel, omega) + 1 / k_hertz)[..., None, None]
    a = (_receptance_matrix(system.track, omega, s) + jnp.eye(s.shape[0]) * h_own) * k_hertz
    return k_hertz * jnp.linalg.inv(a)


def bogie_response(system, speed, wavelength, spacings):
    """Response of wheels s_j (m) behind the leading one, all identical to `system`'s wheel, at
    (speed V in m/s, wavelength lambda in m) broadcast together. See the module docstring.

    Example:

    ```python
    import jaxcorr as jc

    system = jc.load_preset("afferrante2009")
    b = jc.bogie_response(system, 30.0, 0.065, (0.0, 2.5))  # two wheelsets 2.5 m apart
    print(b.w1.shape, b.w1_rail)  # (2,) per wheel (W); the pair's W1 in rail coordinates (W)
    ```
    """
    spacings = check_spacings(spacings)
    check_positive("speed", speed, "m/s")
    check_positive("wavelength", wavelength, "m")
    speed, wavelength = jnp.asarray(speed), jnp.asarray(wavelength)
    x = linearised(system, speed, wavelength)
    s = jnp.asarray(spacings)
    k = 2 * jnp.pi / wavelength[..., None]
    if system.model.rail_longitudinal != "rigid":  # vertical and longitudinal, (..., 2n, 2n)
        h = contact_matrix(system, x.omega, s)
    else:
        h = _receptance_matrix(system.track, x.omega, s)
    r = solve_wheels(system, x, h, system.ripple.amplitude * jnp.exp(-1j * k * s))
    return BogieResponse(
        p1=r.p1,
        q1=r.q1,
        omega1=r.omega1,
        w1=r.w1,
        w1_rail=jnp.sum(r.w1 * jnp.exp(1j * k * s), axis=-1),
        omega=x.omega,
        zeta=x.zeta,
    )
