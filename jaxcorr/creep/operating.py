"""The operating point of a steady FASTSIM contact: the traction field of a given contact, and the mean
longitudinal creepage xi0 that carries a given tangential force, as differentiable functions.

Steady FASTSIM (Kalker 1982, "A fast algorithm for the simplified theory of rolling contact", Vehicle
System Dynamics 11, 1–13; the grid and element rule of [`jaxcorr.creep.fastsim`][jaxcorr.creep.fastsim])
gives Fx(xi; eta, phi, N, a, b, mu, L1, L2, L3), increasing in xi. The mean creepage of a contact that
carries the tangential force T (tau mu N for a tractive ratio tau) solves

    Fx(xi0; eta, phi, ...) = T.

The value is found by bisection (no derivative is taken through the loop); its derivative follows from
the implicit-function theorem, d xi0 = (dT - dFx/dtheta . d theta) / (dFx/dxi), as a custom JVP rule, so
forward and reverse mode see the exact derivative of the root. A force that FASTSIM cannot reach (T above
what the lateral creepage and spin leave for Fx) returns the bracket's upper end
([`creepage_bracket`][jaxcorr.creep.operating.creepage_bracket]).

[`steady_tractions`][jaxcorr.creep.operating.steady_tractions] is the march of
[`jaxcorr.creep.fastsim.fastsim_on_grid`][jaxcorr.creep.fastsim.fastsim_on_grid] with the element pressures
computed before the march (they do not depend on the creepages) and the flexibilities given: the same numbers,
a much smaller program to compile and differentiate twice (the growth model differentiates its coefficients,
which are themselves derivatives of FASTSIM).
"""

from __future__ import annotations

import functools
import math
from typing import Any, NamedTuple

import jax
import jax.numpy as jnp

from .fastsim import Grid, element_pressure, element_update, patch_grid, rigid_increments, strip_half_length

BISECTION_STEPS = 64  # halvings of the bracket: 2^-64 ~ 5e-20 of it, below round-off of xi0 in float64


class ContactState(NamedTuple):
    """A steady FASTSIM contact without its longitudinal creepage (every field a scalar, SI).

    eta: lateral creepage (-); phi: spin (1/m); normal_load N (N); a, b: semi-axes along the rolling
    direction and lateral (m); friction mu (-); l1, l2, l3: Kalker's flexibilities (m/Pa,
    [`jaxcorr.creep.kalker.creepage_flexibilities`][jaxcorr.creep.kalker.creepage_flexibilities]).
    """

    eta: Any
    phi: Any
    normal_load: Any
    a: Any
    b: Any
    friction: Any
    l1: Any
    l2: Any
    l3: Any


def at_load(state: ContactState, normal_load) -> ContactState:
    """`state` at another load N: Hertz at fixed curvatures, a and b proportional to N^(1/3), so a/b and
    Kalker's coefficients stay fixed and the flexibilities (proportional to a) scale with the semi-axes."""
    scale = (normal_load / state.normal_load) ** (1 / 3)
    return state._replace(
        normal_load=normal_load,
        a=state.a * scale,
        b=state.b * scale,
        l1=state.l1 * scale,
        l2=state.l2 * scale,
        l3=state.l3 * scale,
    )


class Tractions(NamedTuple):
    """Steady traction field (jaxcorr sign, maps (ny, nx) as in
    [`jaxcorr.creep.fastsim.Fastsim`][jaxcorr.creep.fastsim.Fastsim]): px, py (Pa); area: element area inside
    the patch (m^2); grid: the [`Grid`][jaxcorr.creep.fastsim.Grid]."""

    px: Any
    py: Any
    area: Any
    grid: Grid


def steady_tractions(
    xi, state: ContactState, nx: int, ny: int, pressure_shape: str = "elliptic"
) -> Tractions:
    """The steady FASTSIM tractions at creepage xi on an nx x ny grid fitted to the patch."""
    s = state
    grid = patch_grid(s.a, s.b, nx, ny)
    pe = element_pressure(s.normal_load, s.a, s.b, grid.x[:, None], grid.y[None, :], grid.dx, pressure_shape)
    half = strip_half_length(s.a, s.b, grid.y)
    inc_x, inc_y, spin_y = rigid_increments(xi, s.eta, s.phi, grid.y, s.l1, s.l2, s.l3)

    def column(carry, col):
        x, mean, fraction = col
        st = element_update(
            *carry, fraction > 0, x, half, s.friction * mean, inc_x, inc_y, spin_y, grid.dx, s.l1, s.l2
        )
        return (st.px, st.py), (st.px, st.py)

    zero = jnp.zeros(ny, dtype=jnp.result_type(xi, s.a))
    _, (px, py) = jax.lax.scan(column, (zero, zero), (grid.x, pe.mean, pe.fraction))
    area = (pe.fraction * (grid.dx * grid.dy)).T
    return Tractions(px=px.T, py=py.T, area=area, grid=grid)


def longitudinal_force(xi, state: ContactState, nx: int, ny: int, pressure_shape: str = "elliptic"):
    """Steady FASTSIM Fx (N, jaxcorr sign: along the slip) at creepage xi."""
    t = steady_tractions(xi, state, nx, ny, pressure_shape)
    return jnp.sum(t.px * t.area)


def strip_power(xi, state: ContactState, nx: int, ny: int, pressure_shape: str = "elliptic"):
    """(Fx in N, D_j in N): the longitudinal force and the rigid-slip power per unit speed of each strip
    (ny,), D_j = sum_i [(xi - phi y_j) px + (eta + phi x_i) py] dA, whose sum is xi Fx + eta Fy + phi Mz.

    In steady rolling the material of a strip enters and leaves the patch without traction, so its stored
    elastic energy does not change and V D_j is the strip's frictional power (W); FASTSIM's element
    friction work tends to it as the slip zone is resolved (docs/contact.md)."""
    t = steady_tractions(xi, state, nx, ny, pressure_shape)
    rate = (xi - state.phi * t.grid.y[:, None]) * t.px + (state.eta + state.phi * t.grid.x) * t.py
    return jnp.sum(t.px * t.area), jnp.sum(rate * t.area, axis=-1)


def creepage_bracket(state: ContactState):
    """Upper end of the bisection bracket for xi0 (-): 100 times the creepage 3 mu N L1 / (2 a^2) at which
    the stick traction xi (2a)/L1 reaches the peak bound mu p0 (elliptic pressure), plus 100 times the
    lateral and spin creepages, so that at the upper end the slip is nearly along x and Fx is close to
    mu N."""
    s = state
    p0 = 3 * s.normal_load / (2 * math.pi * s.a * s.b)
    full_slip = s.friction * p0 * s.l1 / s.a
    return 100 * (full_slip + jnp.abs(s.eta) + jnp.abs(s.phi) * jnp.sqrt(s.a * s.b))


@functools.partial(jax.custom_jvp, nondiff_argnums=(0, 1, 2))
def _root(nx: int, ny: int, pressure_shape: str, target, state: ContactState):
    def body(_, lohi):
        lo, hi = lohi
        mid = (lo + hi) / 2
        below = longitudinal_force(mid, state, nx, ny, pressure_shape) < target
        return jnp.where(below, mid, lo), jnp.where(below, hi, mid)

    hi0 = creepage_bracket(state)
    lo, hi = jax.lax.fori_loop(0, BISECTION_STEPS, body, (jnp.zeros_like(hi0), hi0))
    return jnp.where(target > 0, (lo + hi) / 2, 0.0)


@_root.defjvp
def _root_jvp(nx, ny, pressure_shape, primals, tangents):
    target, state = primals
    d_target, d_state = tangents
    xi0 = _root(nx, ny, pressure_shape, target, state)

    def force(xi, st):
        return longitudinal_force(xi, st, nx, ny, pressure_shape)

    # two passes, not one batched: the slope must stay a primal value (it selects below), while
    # d_fx is linear in the tangents
    slope = jax.jvp(lambda xi: force(xi, state), (xi0,), (jnp.ones_like(xi0),))[1]
    d_fx = jax.jvp(lambda st: force(xi0, st), (state,), (d_state,))[1]
    ok = slope > 0
    return xi0, jnp.where(ok, (d_target - d_fx) / jnp.where(ok, slope, 1.0), 0.0)


def mean_creepage(
    target, state: ContactState, *, nx: int = 32, ny: int = 32, pressure_shape: str = "elliptic"
):
    """xi0 >= 0 with steady FASTSIM Fx(xi0) = target (N) on an nx x ny grid fitted to the patch, the
    flexibilities of `state` and the given pressure shape ("elliptic" or "parabolic").

    Differentiable in `target` and every field of `state` (implicit-function theorem); jittable
    with nx, ny, pressure_shape static. A target <= 0 gives 0 when eta = phi = 0 (Fx(0) = 0); the
    derivative is set to zero where Fx does not grow with xi (full slip).
    """
    for name, value in (("nx", nx), ("ny", ny)):
        if not isinstance(value, int) or value < 1:
            raise ValueError(f"{name} = {value!r} must be a positive integer")
    dtype = jnp.result_type(*state, target, float)
    state = ContactState(*(jnp.asarray(v, dtype=dtype) for v in state))
    return _root(nx, ny, pressure_shape, jnp.asarray(target, dtype=dtype), state)


class Linearisation(NamedTuple):
    """Steady FASTSIM at the operating point xi0 and its derivatives in the load N (with the semi-axes and
    flexibilities following it, [`at_load`][jaxcorr.creep.operating.at_load]) and in the creepage xi.

    xi0 (-); fx (N); strips: D_j of [`strip_power`][jaxcorr.creep.operating.strip_power] (ny,) (N); fx_n (-),
    fx_xi (N): dFx/dN, dFx/dxi; strips_n (ny,) (-), strips_xi (ny,) (N): dD_j/dN, dD_j/dxi.
    """

    xi0: Any
    fx: Any
    strips: Any
    fx_n: Any
    fx_xi: Any
    strips_n: Any
    strips_xi: Any


def _linearise(nx, ny, pressure_shape, target, state):
    xi0 = _root(nx, ny, pressure_shape, target, state)

    def f(xi, n):
        return strip_power(xi, at_load(state, n), nx, ny, pressure_shape)

    fx, strips = f(xi0, state.normal_load)
    # both derivatives in one forward pass (tangents batched): row 0 along N, row 1 along xi
    eye = jnp.eye(2, dtype=xi0.dtype)
    (fx_n, fx_xi), (strips_n, strips_xi) = jax.vmap(
        lambda t: jax.jvp(f, (xi0, state.normal_load), (t[1], t[0]))[1]
    )(eye)
    return Linearisation(xi0, fx, strips, fx_n, fx_xi, strips_n, strips_xi)


def linearise(
    target, state: ContactState, *, nx: int = 32, ny: int = 32, pressure_shape: str = "elliptic"
) -> Linearisation:
    """[`Linearisation`][jaxcorr.creep.operating.Linearisation] of steady FASTSIM at the creepage that carries
    `target` (N), on an nx x ny grid fitted to the patch. Differentiable in `target` and `state` (forward and
    reverse mode)."""
    for name, value in (("nx", nx), ("ny", ny)):
        if not isinstance(value, int) or value < 1:
            raise ValueError(f"{name} = {value!r} must be a positive integer")
    dtype = jnp.result_type(*state, target, float)
    state = ContactState(*(jnp.asarray(v, dtype=dtype) for v in state))
    return _linearise(nx, ny, pressure_shape, jnp.asarray(target, dtype=dtype), state)
