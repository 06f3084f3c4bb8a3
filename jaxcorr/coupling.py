"""Vertical and rotational coupling: P1 from the receptances (eq 31), the wheel-inertia coupling of
Q1, Omega1 and W1 (eqs 25–28) with exact limits, and the dissipation-lag option applied to W1
([`jaxcorr.contact.lag_factor`][jaxcorr.contact.lag_factor]; README, "The open lag question").

Afferrante & Ciavarella (2009) equation numbers throughout. All functions broadcast over their array
arguments and are differentiable in every parameter.
"""

from typing import Any, NamedTuple

import jax.numpy as jnp

from . import contact, friction, stability
from ._checks import check_positive
from ._numerics import reciprocal
from .contact import lag_factor, lag_phase  # noqa: F401 (lag_phase: still reachable here)
from .params import CREEP_OPTIONS
from .receptances import receptance, wheel_receptance
from .receptances.tabulate import hermite_interpolate


def normal_load_amplitude(system, omega, k_hertz, h_track=None):
    """P1 = Delta / (H_rail + H_w + 1/k_H), eq 31 (N, complex). omega: angular frequency (rad/s);
    h_track: the rail receptance at omega if already evaluated (e.g. on a map grid)."""
    if h_track is None:
        h_track = receptance(system.track, omega)
    # normalised by the contact compliance so the complex reciprocal works on an O(1) number
    h = (h_track + wheel_receptance(system.wheel, omega)) * k_hertz + 1
    return system.ripple.amplitude * k_hertz * reciprocal(h)


def inertia_factor(system, omega, q_omega, q_omega_scale):
    """g = 1 / (i omega I_w / R - Q_Omega), so that Omega1 = Q_P g P1 and W1 = (W_P + W_Omega Q_P g) P1.

    Exact at both limits: I_w = inf gives g = 0 (constant creepage, Grassie–Johnson); I_w = 0 gives
    g = -1/Q_Omega (constant tangential force). The gradient with respect to I_w is finite at both
    (zero at inf).
    """
    inertia = jnp.asarray(system.wheel.inertia)
    infinite = jnp.isinf(inertia)
    inertia_safe = jnp.where(infinite, jnp.ones_like(inertia), inertia)
    # multiplied by the reciprocals of the radius and of the scale, not divided: a complex division at
    # every point of a map costs ~4x a complex product
    inv_scale = 1 / q_omega_scale
    den = (1j * (inertia_safe / system.wheel.radius) * omega - q_omega) * inv_scale
    g = reciprocal(den) * inv_scale
    return jnp.where(infinite, jnp.zeros_like(g), g)


class Response(NamedTuple):
    """First-order response to the ripple Delta exp(i k x): complex amplitudes of the normal force P1 (N),
    tangential force Q1 (N), wheel angular speed Omega1 (rad/s) and dissipated power W1 (W, including
    the lag option), plus omega (rad/s) and zeta (-)."""

    p1: Any
    q1: Any
    omega1: Any
    w1: Any
    omega: Any
    zeta: Any


class Transfer(NamedTuple):
    """Response per unit normal-force fluctuation P1 at one (speed, wavelength): Q1/P1 (-),
    Omega1/P1 (rad/s/N), W1/P1 (W/N, including the lag option), plus omega (rad/s), zeta (-) and the
    linearised Hertz stiffness k_hertz (N/m). The chain of eqs 6 and 25-28 after P1 is linear in P1,
    so one wheel ([`response`][jaxcorr.coupling.response]) and several wheels on one rail
    ([`jaxcorr.bogie`][jaxcorr.bogie]) share it."""

    q1: Any
    omega1: Any
    w1: Any
    omega: Any
    zeta: Any
    k_hertz: Any


def contact_coefficients(system, speed, wavelength):
    """(Q_P, Q_Omega, W_P, W_Omega at (speed, wavelength), their zeroth-order values, whether
    `model.lag` applies) for the creep law `model.creep`:

    - `"carter"`: the 3D Carter law (eqs 16-19) times the Carter/Barber functions (eqs 21-22);
    - `"fastsim"`: steady FASTSIM linearised by AD
    ([`jaxcorr.creep.law.zeroth_order`][jaxcorr.creep.law.zeroth_order]) times the
      same Carter/Barber functions (1 with `model.transient = False`);
    - `"transient_fastsim"`: the linearised transient FASTSIM
      ([`jaxcorr.creep.transient_law.coefficients`][jaxcorr.creep.transient_law.coefficients]), W from the
      wear at a fixed rail point, so the lag factor does not apply.
    """
    creep = system.model.creep
    if creep not in CREEP_OPTIONS:
        raise ValueError(f"model.creep = {creep!r} is not one of {', '.join(CREEP_OPTIONS)}")
    if creep != "carter" and system.model.friction_law != "constant":
        # the falling-friction linearisation (jaxcorr.friction.adjust) uses the Carter law's eps0 and Q0
        raise ValueError(
            f"model.friction_law = {system.model.friction_law!r} needs model.creep = 'carter' "
            f"(model.creep = {creep!r}); the valid friction law with the FASTSIM creep laws is 'constant'"
        )
    if creep == "carter":
        c0 = contact.zeroth_order(system, speed)
        return contact.coefficients(system, speed, wavelength, c0), c0, True
    if creep == "fastsim":
        from .creep import law  # imported on first use: the FASTSIM modules are not needed for carter

        c0 = law.zeroth_order(system, speed)
        return contact.coefficients(system, speed, wavelength, c0), c0, True
    from .creep import transient_law

    c, c0 = transient_law.coefficients(system, speed, wavelength)
    return c, c0, False


def check_wavelengths(system, wavelength) -> None:
    """ValueError for concrete wavelengths (m) outside the range of the creep law `model.creep` (only
    `"transient_fastsim"`, tabulated in zeta, has a shortest wavelength)."""
    if system.model.creep == "transient_fastsim":
        from .creep import transient_law

        transient_law.check_wavelengths(system, wavelength)


def transfer(system, speed, wavelength):
    """The [`Transfer`][jaxcorr.coupling.Transfer] coefficients at (speed V in m/s, wavelength lambda in m),
    broadcast."""
    g = contact.geometry(system)
    omega = 2 * jnp.pi * speed / wavelength
    zeta = contact.dimensionless_frequency(g.a0, wavelength)
    c, c0, lagged = contact_coefficients(system, speed, wavelength)
    c = friction.adjust(system, speed, c)  # the falling friction factor (model.friction_law)
    if stability.torsion(system):  # model.wheel_rotation: the wheel on an elastic axle to its drive
        gi = stability.rotation_factor(system, omega, c.q_omega)
    else:
        gi = inertia_factor(system, omega, c.q_omega, -c0.q_omega)
    omega1 = c.q_p * gi  # from eqs 6 and 25
    q1 = c.q_p * (1 + c.q_omega * gi)  # eq 26
    if system.model.geometric_filter == "none":
        w1 = c.w_p + c.w_omega * c.q_p * gi  # eq 28
    else:  # Müller's geometric filter on each part of W1 (jaxcorr.geometric_filter)
        from .geometric_filter import check_geometric_filter, geometric_gains

        check_geometric_filter(system)
        gains = geometric_gains(system, wavelength)
        w1 = gains.load * c.w_p + gains.creepage * c.w_omega * c.q_p * gi
    if lagged:
        w1 = w1 * lag_factor(system.model.lag, zeta, system.contact.tractive_ratio)
    return Transfer(q1=q1, omega1=omega1, w1=w1, omega=omega, zeta=zeta, k_hertz=g.k_hertz)


def response(system, speed, wavelength, table=None):
    """The full first-order response at (speed V in m/s, wavelength lambda in m), broadcast together. table:
    optional log-frequency table of the track receptance
    ([`jaxcorr.receptances.grid_table`][jaxcorr.receptances.grid_table]) to interpolate instead of evaluating
    the track model at every point of a map.

    Example:

    ```python
    import jaxcorr as jc

    system = jc.load_preset("afferrante2009")
    r = jc.response(system, 30.0, 0.065)  # V = 30 m/s, lambda = 65 mm
    print(abs(r.p1), abs(r.w1))  # |P1| (N) and |W1| (W) for the preset's ripple amplitude
    ```
    """
    check_positive("speed", speed, "m/s")
    check_positive("wavelength", wavelength, "m")
    t = transfer(system, speed, wavelength)
    h_track = None if table is None else hermite_interpolate(table, t.omega)
    p1 = normal_load_amplitude(system, t.omega, t.k_hertz, h_track)
    return Response(p1=p1, q1=t.q1 * p1, omega1=t.omega1 * p1, w1=t.w1 * p1, omega=t.omega, zeta=t.zeta)
