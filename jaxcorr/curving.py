"""Steady curving of a two-axle bogie: the creepages of its wheels on the inner and the outer rail.

The model is the classical linear steady-curving theory of a bogie with coned wheels and linear creep
forces (D. Boocock 1969, "Steady-state motion of railway vehicles on curved track", Journal of Mechanical
Engineering Science 11; A. H. Wickens 2003, "Fundamentals of Rail Vehicle Dynamics: Guidance and
Stability", Swets & Zeitlinger; the creep coefficients of J. J. Kalker 1967/1990). The derivation and the
sign conventions are on the documentation page docs/curving.md; in short (SI units throughout):

Axes. x along the track, y outward (towards the outer rail), z up. Wheelset 1 leads, wheelset 2 trails,
at x_1 = +a and x_2 = -a from the bogie centre (wheelbase 2a). A wheelset is at lateral offset y_i from
the track centreline and has the angle of attack psi_i (its heading relative to the local track
tangent, > 0 when it points towards the outer rail). The rolling radii are r0 ± lambda y (outer +),
lambda the conicity, l0 the half distance between the contact points, R the curve radius.

Creepages (rigid slip velocity of the wheel over the rail divided by V, Kalker's definition):

    xi_outer = l0/R - lambda y/r0,   xi_inner = -xi_outer                  (longitudinal, free rolling)
    eta      = -psi cos(gamma)                                             (lateral, both wheels, y' = 0)
    phi      = sin(gamma)/r ± cos(gamma)/R   (+ outer, - inner)             (spin, in each wheel's frame)

gamma is the contact angle of the wheel; the yaw rate V/R of a wheelset that follows the curve adds
cos(gamma)/R to the spin of the outer wheel and subtracts it from the inner one. Pure rolling
(xi = 0) needs the offset y0 = r0 l0 / (lambda R).

Balance. The wheelsets hang from the bogie frame by a primary suspension of lateral stiffness k_y and
yaw stiffness k_psi per wheelset. With linear creep forces F_x = -f11 xi and F_y = -f22 eta per wheel,
the unbalanced lateral acceleration a_nc = V^2/R - g h/b_c (cant h over the base b_c) and the quasi-static
equilibrium of the two wheelsets (lateral force and yaw moment) and of the frame (lateral force and yaw
moment) give six linear equations; the seventh is either no flange force (N = 0) or, when the leading
wheelset would run beyond the flange clearance, y_1 = ±y_f with the flange force N as unknown. Spin
creep forces, gravitational stiffness, traction and the secondary yaw stiffness are left out (linear
theory of a free-rolling bogie; see docs/curving.md for what this means for the field cases).

Every function is pure and differentiable in its floating-point arguments (the flange switch is
piecewise: the derivative is one-sided at the switch itself).
"""

from __future__ import annotations

import math
from typing import NamedTuple

import jax
import jax.numpy as jnp
import numpy as np
from jax.typing import ArrayLike

from .contact import geometry
from .creep.kalker import kalker_coefficients

GRAVITY = 9.81  # m/s^2


class BogieData(NamedTuple):
    """A two-axle bogie on its wheels (a pytree: every field may be traced and differentiated).

    rolling_radius: r0, nominal rolling radius [m]. half_gauge: l0, half the lateral distance between the
    contact points of a wheelset [m]. conicity: lambda, (effective) conicity [-]. flange_clearance: y_f,
    lateral offset of a wheelset at which the flange of the outer wheel touches [m]. half_wheelbase: a
    [m]. yaw_stiffness: k_psi, primary yaw stiffness of one wheelset to the frame [N m/rad], in (0, inf]; inf =
    rigid. lateral_stiffness: k_y, primary lateral stiffness of one wheelset to the frame [N/m], in (0, inf];
    inf = rigid.
    f11, f22: linear longitudinal and lateral creep coefficients of one wheel [N] (Kalker: G a b C11,
    G a b C22). wheelset_mass: [kg]. frame_mass: mass whose unbalanced centrifugal force the frame
    carries: the frame and its share of the car body [kg]. tread_contact_angle: gamma of a wheel on its
    tread [rad]. flange_contact_angle: gamma of the outer wheel of a wheelset in flange contact [rad].
    """

    rolling_radius: ArrayLike
    half_gauge: ArrayLike
    conicity: ArrayLike
    flange_clearance: ArrayLike
    half_wheelbase: ArrayLike
    yaw_stiffness: ArrayLike
    lateral_stiffness: ArrayLike
    f11: ArrayLike
    f22: ArrayLike
    wheelset_mass: ArrayLike
    frame_mass: ArrayLike
    tread_contact_angle: ArrayLike
    flange_contact_angle: ArrayLike


class CurvingState(NamedTuple):
    """Steady position of a bogie in a curve.

    lateral_offset: (y_1, y_2) of the leading and the trailing wheelset [m], > 0 outward; shape (2,).
    angle_of_attack: (psi_1, psi_2) [rad], > 0 pointing to the outer rail; shape (2,).
    flange_force: N, the lateral force of the flange on the leading wheelset [N] (> 0 pushes it inward,
    < 0 outward at an inner-rail flange contact); 0 when it runs within the clearance.
    flange_contact: +1 outer flange, -1 inner flange, 0 none (float, for jit).
    frame_offset, frame_yaw: lateral offset [m] and yaw [rad] of the frame centre (the frame's offset
    includes the sagitta a^2/(2R) of the wheelbase chord).
    """

    lateral_offset: jax.Array
    angle_of_attack: jax.Array
    flange_force: jax.Array
    flange_contact: jax.Array
    frame_offset: jax.Array
    frame_yaw: jax.Array


class Creepages(NamedTuple):
    """Creepages of the four wheels of a bogie; every field has shape (2, 2): [wheelset (lead, trail),
    wheel (inner, outer)].

    longitudinal: xi [-] (> 0: the wheel's contact point slides forward over the rail). lateral: eta
    [-] (> 0: outward). spin: phi [1/m], each wheel in its own frame (> 0: the sense a tread coned
    down towards the field side gives). contact_angle: gamma [rad]. rolling_radius: r [m].
    """

    longitudinal: jax.Array
    lateral: jax.Array
    spin: jax.Array
    contact_angle: jax.Array
    rolling_radius: jax.Array


def _is_concrete(value) -> bool:
    return not isinstance(value, jax.core.Tracer)


def _check(name: str, value, unit: str, low: float, high: float, low_open: bool, high_open: bool) -> None:
    """ValueError naming `name`, its value and the valid range for a concrete value outside it."""
    if not _is_concrete(value):
        return
    arr = np.asarray(value, dtype=float)
    bad = np.isnan(arr)
    bad |= arr <= low if low_open else arr < low
    bad |= arr >= high if high_open else arr > high
    if np.any(bad):
        lo, hi = "(" if low_open else "[", ")" if high_open else "]"
        raise ValueError(
            f"{name} = {arr[bad].ravel()[:3].tolist()} {unit} is outside the valid range {lo}{low}, {high}{hi}"
        )


def _check_radius(radius) -> None:
    _check("radius", radius, "m", 0.0, math.inf, True, False)


def _check_wheel_geometry(rolling_radius, half_gauge, conicity) -> None:
    for name, value, unit in (
        ("rolling_radius", rolling_radius, "m"),
        ("half_gauge", half_gauge, "m"),
        ("conicity", conicity, ""),
    ):
        _check(name, value, unit, 0.0, math.inf, True, True)


def check_bogie(bogie: BogieData) -> None:
    """Refuse concrete bogie data outside their ranges (ValueError naming the field); tracers pass."""
    positive = {"rolling_radius": "m", "half_gauge": "m", "conicity": "", "flange_clearance": "m"}
    for name, unit in {**positive, "half_wheelbase": "m"}.items():
        _check(f"bogie.{name}", getattr(bogie, name), unit, 0.0, math.inf, True, True)
    # a frame without lateral springs has no defined position, and a wheelset free to yaw cannot be held
    # at the flange in the linear theory (its yaw balance would need xi = 0, i.e. y = y0)
    _check("bogie.yaw_stiffness", bogie.yaw_stiffness, "N m/rad", 0.0, math.inf, True, False)
    _check("bogie.lateral_stiffness", bogie.lateral_stiffness, "N/m", 0.0, math.inf, True, False)
    for name in ("f11", "f22"):
        _check(f"bogie.{name}", getattr(bogie, name), "N", 0.0, math.inf, True, True)
    for name in ("wheelset_mass", "frame_mass"):
        _check(f"bogie.{name}", getattr(bogie, name), "kg", 0.0, math.inf, False, True)
    for name in ("tread_contact_angle", "flange_contact_angle"):
        _check(f"bogie.{name}", getattr(bogie, name), "rad", -math.pi / 2, math.pi / 2, True, True)


def pure_rolling_offset(
    radius: ArrayLike, rolling_radius: ArrayLike, half_gauge: ArrayLike, conicity: ArrayLike
) -> jax.Array:
    """Lateral offset y0 = r0 l0 / (lambda R) [m] at which a coned wheelset rolls round a curve of radius
    `radius` (m, in (0, inf]) without longitudinal creepage; 0 on straight track (R = inf)."""
    _check_radius(radius)
    _check_wheel_geometry(rolling_radius, half_gauge, conicity)
    return rolling_radius * half_gauge / (conicity * jnp.asarray(radius))


def unbalanced_acceleration(
    speed: ArrayLike, radius: ArrayLike, cant: ArrayLike = 0.0, cant_base: ArrayLike = 1.5
) -> jax.Array:
    """Unbalanced lateral acceleration in the plane of the track, a_nc = (V^2/R) cos(theta) - g sin(theta)
    [m/s^2] with sin(theta) = cant / cant_base (> 0 outward: cant deficiency; < 0: cant excess).

    speed: V [m/s], >= 0. radius: R [m], in (0, inf]. cant: h, the superelevation of the outer rail [m],
    in [0, cant_base). cant_base: the distance between the rail centres over which h is measured [m]
    (1.5 m for standard gauge).
    """
    _check("speed", speed, "m/s", 0.0, math.inf, False, True)
    _check_radius(radius)
    _check("cant_base", cant_base, "m", 0.0, math.inf, True, True)
    _check(
        "cant", cant, "m", 0.0, float(np.min(cant_base)) if _is_concrete(cant_base) else math.inf, False, True
    )
    s = jnp.asarray(cant) / cant_base
    return jnp.asarray(speed) ** 2 / radius * jnp.sqrt(1.0 - s**2) - GRAVITY * s


def wheelset_creepages(
    radius: ArrayLike,
    lateral_offset: ArrayLike,
    angle_of_attack: ArrayLike,
    rolling_radius: ArrayLike,
    half_gauge: ArrayLike,
    conicity: ArrayLike,
    contact_angle_inner: ArrayLike,
    contact_angle_outer: ArrayLike,
) -> tuple[jax.Array, jax.Array, jax.Array, jax.Array]:
    """Creepages of the inner and the outer wheel of a free-rolling wheelset in steady curving.

    radius: R [m], in (0, inf]. lateral_offset: y [m], > 0 outward. angle_of_attack: psi [rad], > 0 to
    the outer rail. rolling_radius: r0 [m]. half_gauge: l0 [m]. conicity: lambda [-].
    contact_angle_inner, contact_angle_outer: gamma of each wheel [rad].

    Returns (xi, eta, phi, r): each of shape (..., 2) for (inner, outer): longitudinal xi = ±(l0/R -
    lambda y/r0) (outer +), lateral eta = -psi cos(gamma), spin phi = sin(gamma)/r ∓ cos(gamma)/R
    (inner -, outer +) [1/m], rolling radius r = r0 ∓ lambda y [m]. Formulas: module docstring.
    """
    _check_radius(radius)
    _check_wheel_geometry(rolling_radius, half_gauge, conicity)
    curvature = 1.0 / jnp.asarray(radius)
    y, psi = jnp.asarray(lateral_offset), jnp.asarray(angle_of_attack)
    xi_out = half_gauge * curvature - conicity * y / rolling_radius
    gamma = jnp.stack(
        jnp.broadcast_arrays(jnp.asarray(contact_angle_inner), jnp.asarray(contact_angle_outer)), -1
    )
    side = jnp.array([-1.0, 1.0])
    r = rolling_radius + side * (conicity * y)[..., None]
    xi = side * xi_out[..., None]
    eta = -psi[..., None] * jnp.cos(gamma)
    phi = jnp.sin(gamma) / r + side * jnp.cos(gamma) * curvature[..., None]
    return xi, eta, phi, r


def _law_weights(stiffness: ArrayLike, reference: ArrayLike) -> tuple[jax.Array, jax.Array]:
    """(k/(k + k_ref), 1/(k + k_ref)), with the limits (1, 0) at k = inf; NaN-free in value and gradient."""
    k = jnp.asarray(stiffness, dtype=jnp.result_type(stiffness, float))
    rigid = jnp.isinf(k)
    k_safe = jnp.where(rigid, 0.0, k)
    return jnp.where(rigid, 1.0, k_safe / (k_safe + reference)), jnp.where(
        rigid, 0.0, 1.0 / (k_safe + reference)
    )


def _solve_balance(
    bogie: BogieData, curvature: jax.Array, a_nc: jax.Array, flange_side: ArrayLike
) -> jax.Array:
    """Solve the seven linear equations for (y_b, psi_b, y_1, y_2, psi_1, psi_2, N).

    flange_side = 0: no flange contact (N = 0); ±1: y_1 = ±y_f. The suspension enters as compliances
    1/k (k = inf is a rigid connection) so that both limits are regular.
    """
    a, l0, r0, lam = bogie.half_wheelbase, bogie.half_gauge, bogie.rolling_radius, bogie.conicity
    f11, f22 = bogie.f11, bogie.f22
    # suspension law k d + F = 0 written as w_d d + w_F F = 0 with w_d = k/(k + k_ref), w_F = 1/(k + k_ref):
    # regular both for k = 0 (free) and k = inf (rigid)
    wy_d, wy_f = _law_weights(bogie.lateral_stiffness, f22 / l0)
    wp_d, wp_f = _law_weights(bogie.yaw_stiffness, f11 * l0**2)
    m_w, m_f = bogie.wheelset_mass, bogie.frame_mass
    sag = a**2 * curvature / 2
    # unknowns u = (y_b, psi_b, y1, y2, psi1, psi2, N, Fy1, Fy2, M1, M2): suspension forces on the
    # wheelsets Fy_i = -k_y dy_i, M_i = -k_psi dpsi_i, written as c Fy_i + dy_i = 0 (regular at k = inf)
    z, o = 0.0 * a, 1.0 + 0.0 * a
    flange = jnp.asarray(flange_side, dtype=jnp.result_type(a, float))
    in_contact = jnp.abs(flange)
    rows = [
        # wheelset lateral: 2 f22 psi_i + Fy_i - N (lead only) + m_w a_nc = 0
        [z, z, z, z, 2 * f22, z, -o, o, z, z, z],
        [z, z, z, z, z, 2 * f22, z, z, o, z, z],
        # wheelset yaw: 2 l0 f11 (l0/R - lam y_i/r0) + M_i = 0
        [z, z, -2 * l0 * f11 * lam / r0, z, z, z, z, z, z, o, z],
        [z, z, z, -2 * l0 * f11 * lam / r0, z, z, z, z, z, z, o],
        # frame lateral and yaw (reactions of the suspension forces): -(Fy1 + Fy2) + m_f a_nc = 0,
        # -(M1 + M2) - a (Fy1 - Fy2) = 0
        [z, z, z, z, z, z, z, -o, -o, z, z],
        [z, z, z, z, z, z, z, -a, a, -o, -o],
        # suspension laws with dy_i = y_i - y_b - x_i psi_b - sag, dpsi_i = psi_i - psi_b - x_i/R
        [-wy_d, -a * wy_d, wy_d, z, z, z, z, wy_f, z, z, z],
        [-wy_d, a * wy_d, z, wy_d, z, z, z, z, wy_f, z, z],
        [z, -wp_d, z, z, wp_d, z, z, z, z, wp_f, z],
        [z, -wp_d, z, z, z, wp_d, z, z, z, z, wp_f],
        # flange: N = 0, or y_1 = flange y_f
        [z, z, in_contact, z, z, z, 1 - in_contact, z, z, z, z],
    ]
    rhs = [
        -m_w * a_nc,
        -m_w * a_nc,
        -2 * l0**2 * f11 * curvature,
        -2 * l0**2 * f11 * curvature,
        -m_f * a_nc,
        z,
        wy_d * sag,
        wy_d * sag,
        wp_d * a * curvature,
        -wp_d * a * curvature,
        flange * bogie.flange_clearance,
    ]
    dtype = jnp.result_type(a, f11, float)
    mat = jnp.stack([jnp.stack([jnp.asarray(v, dtype) for v in row]) for row in rows])
    vec = jnp.stack([jnp.asarray(v, dtype) for v in rhs])
    # scale the columns (m, rad, N, N m) so that the solve is well conditioned whatever the units
    scale = jnp.stack(
        [
            jnp.asarray(s, dtype)
            for s in (1e-2, 1e-3, 1e-2, 1e-2, 1e-3, 1e-3, f22 * 1e-3, f22 * 1e-3, f22 * 1e-3)
        ]
        + [jnp.asarray(l0 * f11 * 1e-3, dtype)] * 2
    )
    return jnp.linalg.solve(mat * scale, vec) * scale


def bogie_curving(
    bogie: BogieData, radius: ArrayLike, speed: ArrayLike, cant: ArrayLike = 0.0, cant_base: ArrayLike = 1.5
) -> CurvingState:
    """Steady curving position of a two-axle bogie (linear theory; equations: module docstring).

    bogie: [`BogieData`][jaxcorr.curving.BogieData] (scalars). radius: R [m], in (0, inf]. speed: V [m/s], >=
    0. cant: h [m], in [0, cant_base). cant_base: [m]. The leading wheelset is held at the flange clearance
    y_f when the solution without flange force would put it beyond (outer rail) or below -y_f (inner rail);
    the trailing wheelset is assumed to stay within the clearance (check `lateral_offset[1]`).
    Raises ValueError for concrete inputs outside their ranges.
    """
    check_bogie(bogie)
    a_nc = unbalanced_acceleration(speed, radius, cant, cant_base)
    curvature = 1.0 / jnp.asarray(radius, dtype=jnp.result_type(radius, float))
    free = _solve_balance(bogie, curvature, a_nc, 0.0)
    side = jnp.where(
        free[2] > bogie.flange_clearance, 1.0, jnp.where(free[2] < -bogie.flange_clearance, -1.0, 0.0)
    )
    side = jax.lax.stop_gradient(side)
    held = _solve_balance(bogie, curvature, a_nc, side)
    u = jnp.where(side == 0.0, free, held)
    return CurvingState(
        lateral_offset=u[2:4],
        angle_of_attack=u[4:6],
        flange_force=u[6],
        flange_contact=side,
        frame_offset=u[0],
        frame_yaw=u[1],
    )


def bogie_creepages(
    bogie: BogieData, radius: ArrayLike, speed: ArrayLike, cant: ArrayLike = 0.0, cant_base: ArrayLike = 1.5
) -> Creepages:
    """Creepages of the four wheels of a bogie in steady curving
    ([`bogie_curving`][jaxcorr.curving.bogie_curving], then
    [`wheelset_creepages`][jaxcorr.curving.wheelset_creepages] with the tread contact angle, and the flange
    contact angle on the flanging wheel of the leading wheelset). Arguments as
    [`bogie_curving`][jaxcorr.curving.bogie_curving]; result: [`Creepages`][jaxcorr.curving.Creepages]."""
    state = bogie_curving(bogie, radius, speed, cant, cant_base)
    tread = jnp.asarray(bogie.tread_contact_angle, dtype=state.lateral_offset.dtype)
    flange = jnp.asarray(bogie.flange_contact_angle, dtype=state.lateral_offset.dtype)
    s = state.flange_contact
    lead_inner = jnp.where(s < 0, flange, tread)
    lead_outer = jnp.where(s > 0, flange, tread)
    g_in = jnp.stack([lead_inner, tread])
    g_out = jnp.stack([lead_outer, tread])
    xi, eta, phi, r = wheelset_creepages(
        radius,
        state.lateral_offset,
        state.angle_of_attack,
        bogie.rolling_radius,
        bogie.half_gauge,
        bogie.conicity,
        g_in,
        g_out,
    )
    return Creepages(
        longitudinal=xi, lateral=eta, spin=phi, contact_angle=jnp.stack([g_in, g_out], -1), rolling_radius=r
    )


def creep_coefficients(system) -> tuple[jax.Array, jax.Array]:
    """Linear creep coefficients (f11, f22) = G a b (C11, C22) [N] of one wheel of `system` (a
    [`jaxcorr.params.System`][jaxcorr.params.System]): the Hertz semi-axes a0, b and the shear modulus G of
    [`jaxcorr.contact.geometry`][jaxcorr.contact.geometry], Kalker's coefficients of
    [`jaxcorr.creep.kalker.kalker_coefficients`][jaxcorr.creep.kalker.kalker_coefficients] at a0/b and the
    rail's Poisson ratio."""
    g = geometry(system)
    c11, c22, _, _ = kalker_coefficients(g.a0 / g.b, system.rail.poisson_ratio)
    ab = g.shear_modulus * g.a0 * g.b
    return ab * c11, ab * c22
