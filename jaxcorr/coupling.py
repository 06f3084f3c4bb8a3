"""One wheel on the track: its contact linearised at (speed, wavelength) (the creep coefficients of
`model.creep`, the wheel-inertia coupling of eqs 25–28 with exact limits, the dissipation-lag option
([`jaxcorr.contact.lag_factor`][jaxcorr.contact.lag_factor]; README, "The open lag question") and the
geometric filter), and its response P1, Q1, Omega1, W1 from the one linear solve of
[`jaxcorr.solve`][jaxcorr.solve], which several wheels on one rail ([`jaxcorr.bogie`][jaxcorr.bogie]) share.

Afferrante & Ciavarella (2009) equation numbers throughout. All functions broadcast over their array
arguments and are differentiable in every parameter.
"""

from typing import Any, NamedTuple

import jax.numpy as jnp

from . import contact, friction, solve, stability
from ._checks import check_positive
from ._numerics import reciprocal
from .contact import lag_factor, lag_phase  # noqa: F401 (lag_phase: still reachable here)
from .params import CREEP_OPTIONS
from .receptances import receptance, wheel_receptance
from .receptances.tabulate import hermite_interpolate
from .track_matrix import contact_blocks

ONE_CONTACT = (0.0,)  # the wheel's spacing behind itself: one contact at the wheel (track_matrix)


def normal_load_amplitude(system, omega, k_hertz, h_track=None):
    """P1 = Delta / (H_rail + H_w + 1/k_H), eq 31 (N, complex). omega: angular frequency (rad/s);
    h_track: the rail receptance at omega if already evaluated (e.g. on a map grid)."""
    if h_track is None:
        h_track = receptance(system.track, omega)
    one = jnp.asarray(h_track)[..., None, None]  # the 1 x 1 receptance matrix of one contact
    p1 = solve.normal_forces(
        one, _each(system.ripple.amplitude), _each(wheel_receptance(system.wheel, omega)), k_hertz
    )
    return p1[..., 0]


def _each(x):
    """x with the trailing contact axis of the solve ([`jaxcorr.solve`][jaxcorr.solve]); None stays None."""
    return None if x is None else jnp.asarray(x)[..., None]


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
    the lag option), plus omega (rad/s), zeta (-) and the longitudinal displacement u1 of the rail's
    running surface at the contact (m; 0 with `model.rail_longitudinal = "rigid"`)."""

    p1: Any
    q1: Any
    omega1: Any
    w1: Any
    omega: Any
    zeta: Any
    u1: Any = 0.0


class Transfer(NamedTuple):
    """Response per unit normal-force fluctuation P1 at one (speed, wavelength): Q1/P1 (-),
    Omega1/P1 (rad/s/N), W1/P1 (W/N, including the lag option), plus omega (rad/s), zeta (-) and the
    linearised Hertz stiffness k_hertz (N/m): the chain of eqs 6 and 25-28 after P1 on a longitudinally
    rigid rail ([`jaxcorr.solve.per_unit_load`][jaxcorr.solve.per_unit_load])."""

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


class Linearised(NamedTuple):
    """One wheel's contact linearised at (speed, wavelength), broadcast together: omega (rad/s), zeta (-),
    k_hertz (N/m), the creep coefficients of `model.creep` with the friction law
    ([`jaxcorr.contact.Coefficients`][jaxcorr.contact.Coefficients]), the rotation factor g (rad/s/N),
    the geometric filter's (load, creepage) gains (-; None without the filter) and the lag factor of W1
    (-; None where `model.creep` places the wear itself): the per-contact inputs of
    [`jaxcorr.solve.solve_contacts`][jaxcorr.solve.solve_contacts]."""

    omega: Any
    zeta: Any
    k_hertz: Any
    coefficients: Any
    rotation: Any
    gains: Any
    lag: Any


def linearised(system, speed, wavelength) -> Linearised:
    """The [`Linearised`][jaxcorr.coupling.Linearised] contact of `system`'s wheel at (speed V in m/s,
    wavelength lambda in m), broadcast."""
    g = contact.geometry(system)
    omega = 2 * jnp.pi * speed / wavelength
    zeta = contact.dimensionless_frequency(g.a0, wavelength)
    c, c0, lagged = contact_coefficients(system, speed, wavelength)
    c = friction.adjust(system, speed, c)  # the falling friction factor (model.friction_law)
    if stability.torsion(system):  # model.wheel_rotation: the wheel on an elastic axle to its drive
        gi = stability.rotation_factor(system, omega, c.q_omega)
    else:
        gi = inertia_factor(system, omega, c.q_omega, -c0.q_omega)
    gains = None
    if system.model.geometric_filter != "none":  # Müller's geometric filter on each part of W1
        from .geometric_filter import check_geometric_filter, geometric_gains

        check_geometric_filter(system)
        gains = geometric_gains(system, wavelength)
    lag = lag_factor(system.model.lag, zeta, system.contact.tractive_ratio) if lagged else None
    return Linearised(
        omega=omega, zeta=zeta, k_hertz=g.k_hertz, coefficients=c, rotation=gi, gains=gains, lag=lag
    )


def transfer(system, speed, wavelength):
    """The [`Transfer`][jaxcorr.coupling.Transfer] coefficients at (speed V in m/s, wavelength lambda in m),
    broadcast."""
    x = linearised(system, speed, wavelength)
    u = solve.per_unit_load(x.coefficients, x.rotation, x.gains, x.lag)
    return Transfer(q1=u.q1, omega1=u.omega1, w1=u.w1, omega=x.omega, zeta=x.zeta, k_hertz=x.k_hertz)


def solve_wheels(system, x: Linearised, track, roughness) -> solve.Solution:
    """The [`jaxcorr.solve.Solution`][jaxcorr.solve.Solution] of N wheels alike to `system`'s, each with
    the contact `x` ([`linearised`][jaxcorr.coupling.linearised]): track (..., N, N) the vertical
    receptance matrix between them, or (..., 2N, 2N) vertical and longitudinal per contact (m/N);
    roughness (..., N) the ripple's amplitude under each wheel (m, complex)."""
    c = x.coefficients
    return solve.solve_contacts(
        track,
        roughness,
        _each(wheel_receptance(system.wheel, x.omega)),
        x.k_hertz,
        contact.Coefficients(_each(c.q_p), _each(c.q_omega), _each(c.w_p), _each(c.w_omega)),
        _each(x.rotation),
        gains=None if x.gains is None else tuple(_each(v) for v in x.gains),
        lag=_each(x.lag),
        omega=x.omega,
        radius=system.wheel.radius,
    )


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
    x = linearised(system, speed, wavelength)
    if table is None:
        h_track = contact_blocks(system, x.omega, ONE_CONTACT)
    else:  # the map's table: the vertical point receptance, or the 2 x 2 surface one (model.rail_longitudinal)
        h = hermite_interpolate(table, x.omega)
        if system.model.rail_longitudinal != "rigid":  # the four blocks: a stacked matrix slowed the map 3x
            h_track = tuple(v[..., None, None] for v in (h[0], h[1], h[1], h[2]))
        else:
            h_track = h[..., None, None]
    r = solve_wheels(system, x, h_track, _each(system.ripple.amplitude))
    return Response(
        p1=r.p1[..., 0],
        q1=r.q1[..., 0],
        omega1=r.omega1[..., 0],
        w1=r.w1[..., 0],
        omega=x.omega,
        zeta=x.zeta,
        u1=r.u1[..., 0],
    )
