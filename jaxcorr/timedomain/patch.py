"""FASTSIM creep laws of the time-domain model: the contact patch on a grid fixed to the wheel's contact
point, evaluated at every time step.

Kalker's simplified theory (J.J. Kalker, "A fast algorithm for the simplified theory of rolling contact",
Vehicle System Dynamics 11 (1982) 1–13) on the element grid of
[`jaxcorr.creep.fastsim`][jaxcorr.creep.fastsim], with the semi-axes of the Hertz patch at the instantaneous
normal load, a(P) = a0 (P/P0)^(1/3) and b(P) = b0 (P/P0)^(1/3) (a0, b0 and the shear modulus from
[`jaxcorr.contact.geometry`][jaxcorr.contact.geometry]), the longitudinal creepage xi = 1 - Omega R / V of the
wheel, and the lateral creepage and spin of the system (`contact.lateral_creepage`, `contact.spin`; zero where
the system has none).

Two laws:

- `fastsim`: steady FASTSIM at the instantaneous input, [`steady`][jaxcorr.timedomain.patch.steady] (the march
of
  [`jaxcorr.creep.fastsim.fastsim_on_grid`][jaxcorr.creep.fastsim.fastsim_on_grid], unrolled over the grid
  columns so that it fuses into the integrator's step; the same tractions, tested equal).
- `transient_fastsim`: the non-steady FASTSIM of J. Alonso & J.G. Giménez, "Non-steady state modelling
  of wheel–rail contact problem for the dynamic simulation of railway vehicles", Vehicle System Dynamics
  46 (2008), as in [`jaxcorr.creep.transient`][jaxcorr.creep.transient]: the traction of every element is
  carried with the material, which moves one element per time step (dx = V dt),
  [`march`][jaxcorr.timedomain.patch.march]. The traction map is the integrator's state from step to step.

The grid ([`PatchSpec`][jaxcorr.timedomain.patch.PatchSpec]) is fixed in the moving contact frame and covers
the patch up to a normal load `cover` P0; its strips are fixed lateral positions y_j on the rail (m, from the
nominal contact line), so each strip wears its own line of the rail. Where P = 0 (loss of contact) force,
power and wear are zero, with finite gradients.

The wear measure is the frictional work of the slip zone, whose Archard wear is k_w p |s| dt / H (A. Johansson
& J.C.O. Nielsen, "Rail corrugation growth — influence of powered wheelsets with wheel tread irregularities",
Wear 262 (2007), eq 4). `transient_fastsim` takes it element by element (the slip-released elastic energy of
[`jaxcorr.creep.fastsim.element_update`][jaxcorr.creep.fastsim.element_update], and the energy the material
carries out of the contact, [`jaxcorr.creep.fastsim.exit_release`][jaxcorr.creep.fastsim.exit_release]),
carried with the rail material through the patch: in transient rolling the stored elastic energy changes, so
only the local slip work is the dissipation. `fastsim` takes each strip's total by the steady energy balance:
the material of a strip enters and leaves the patch without traction, so its elastic energy is the same at
entry and exit and the strip's friction work per passage is its rigid-slip work sum_i [(xi - phi y_j) px +
(eta + phi x_i) py] dx, which converges with the tractions, while the element work needs the slip zone
resolved (9.5 % off in W_P on 16 x 16 elements at a tractive ratio of 0.5). The frequency-domain law of
`model.creep = "fastsim"` ([`jaxcorr.creep.law`][jaxcorr.creep.law]) uses the same strip measure,
`"transient_fastsim"` ([`jaxcorr.creep.transient_law`][jaxcorr.creep.transient_law]) the same element work.
"""

from __future__ import annotations

import dataclasses
import functools
import math
from typing import Any, NamedTuple

import jax
import jax.numpy as jnp
import numpy as np

from .. import contact as fd_contact
from ..creep.fastsim import (
    Grid,
    element_fraction,
    element_pressure,
    element_update,
    exit_release,
    flexibilities,
    rigid_increments,
    strip_half_length,
)
from ..creep.transient import covering_grid

FASTSIM_LAWS = ("fastsim", "transient_fastsim")
DEFAULT_ELEMENTS = (16, 10)  # elements along and across the static patch (along: the transient's least)
DEFAULT_COVER = 2.0  # the grid covers the patch up to this normal load, in multiples of P0
MAX_ELEMENTS = 20_000
NEWTON_STEPS = 12


@dataclasses.dataclass(frozen=True)
class PatchSpec:
    """The FASTSIM grid of a plan (hashable, concrete SI floats): element length dx and strip width dy
    (m), and the half-extents a_max, b_max (m) that the element centres cover
    ([`grid`][jaxcorr.timedomain.patch.PatchSpec.grid])."""

    dx: float
    dy: float
    a_max: float
    b_max: float

    def grid(self) -> Grid:
        """The [`jaxcorr.creep.fastsim.Grid`][jaxcorr.creep.fastsim.Grid] (centres symmetric about the contact
        point)."""
        return covering_grid(self.a_max, self.b_max, self.dx, self.dy)

    @property
    def nx(self) -> int:
        """Elements along the rolling direction."""
        return 2 * math.ceil(self.a_max / self.dx - 0.5) + 2

    @property
    def ny(self) -> int:
        """Strips across."""
        return 2 * math.ceil(self.b_max / self.dy - 0.5) + 2

    def strip_positions(self) -> np.ndarray:
        """y_j of the strips (m, lateral, from the nominal contact line): (ny,)."""
        return -(self.ny - 1) / 2 * self.dy + np.arange(self.ny) * self.dy


def patch_spec(system, law: str, step_length: float, elements=DEFAULT_ELEMENTS, cover=DEFAULT_COVER):
    """The grid of a plan (concrete `system`): nx = elements[0] along the static patch 2 a0 (dx =
    2 a0 / nx; for `transient_fastsim` dx must be the step length V dt, and the caller chooses dt so
    that it is), ny = elements[1] across 2 b0; covering the patch up to the load cover P0."""
    nx, ny = elements
    g = fd_contact.geometry(system)
    a0, b0 = float(g.a0), float(g.b)
    grow = float(cover) ** (1 / 3)
    dx = float(step_length) if law == "transient_fastsim" else 2 * a0 / nx
    return PatchSpec(dx=dx, dy=2 * b0 / ny, a_max=a0 * grow, b_max=b0 * grow)


class Patch(NamedTuple):
    """Contact constants of the FASTSIM laws (pytree leaves may be traced): a0, b0 semi-axes at the
    static load load0 (m, N), friction mu, shear_modulus G (Pa), poisson_ratio, lateral creepage eta
    (-), spin phi (1/m)."""

    a0: Any
    b0: Any
    load0: Any
    friction: Any
    shear_modulus: Any
    poisson_ratio: Any
    eta: Any
    phi: Any


def patch_constants(system) -> Patch:
    """The [`Patch`][jaxcorr.timedomain.patch.Patch] of `system`."""
    g = fd_contact.geometry(system)
    c = system.contact
    return Patch(
        a0=g.a0,
        b0=g.b,
        load0=c.normal_load,
        friction=c.friction,
        shear_modulus=g.shear_modulus,
        poisson_ratio=system.rail.poisson_ratio,
        eta=c.lateral_creepage,
        phi=c.spin,
    )


class Traction(NamedTuple):
    """Traction map carried by `transient_fastsim`: px, py (Pa, (ny, nx), jaxcorr sign), the
    semi-axis a (m) of the patch it was computed on, and wear: the frictional energy per unit area that
    the rail material now at each element has received since it entered the grid (J/m^2, (ny, nx))."""

    px: Any
    py: Any
    semi_axis: Any
    wear: Any


class PatchForces(NamedTuple):
    """fx: longitudinal creep force (N, the sign of the creepage, as the Carter law's Q); power: frictional
    power (W); strip_work: frictional energy per unit rail area on each strip (J/m^2, (ny,)): steady
    ([`steady`][jaxcorr.timedomain.patch.steady]), what one passage of the patch in this state dissipates (the
    strip's rigid-slip work, module docstring), so that sum_j strip_work_j dy = power / V; marched
    ([`march`][jaxcorr.timedomain.patch.march]), what the rail point leaving the grid at this step (x =
    grid.x[-1], behind the patch) received during its whole passage."""

    fx: Any
    power: Any
    strip_work: Any


class _Input(NamedTuple):
    touching: Any
    a: Any
    flex: Any
    half: Any
    inc: Any
    fraction: Any
    contact: Any
    bound: Any


def _input(c: Patch, grid: Grid, load, xi) -> _Input:
    """Patch at load P (N) and creepage xi: semi-axes, flexibilities, strip half-lengths, stick
    increments, element pressure (ny, nx)."""
    touching = load > 0
    p = jnp.where(touching, load, c.load0)
    scale = (p / c.load0) ** (1 / 3)
    a, b = c.a0 * scale, c.b0 * scale
    flex = flexibilities(xi, c.eta, c.phi, a, b, c.shear_modulus, c.poisson_ratio)
    half = strip_half_length(a, b, grid.y)[:, None]
    inc = rigid_increments(xi, c.eta, c.phi, grid.y[:, None], *flex)
    pe = element_pressure(p, a, b, grid.x[None, :], grid.y[:, None], grid.dx)
    contact = (pe.fraction > 0) & touching
    return _Input(touching, a, flex, half, inc, pe.fraction, contact, c.friction * pe.mean)


def _reduce(grid: Grid, px, work, fraction, speed, exit_work=None, release=None) -> PatchForces:
    length = fraction * grid.dx
    strip_work = jnp.sum(work * length, axis=-1)
    if release is not None:
        strip_work = strip_work + jnp.sum(release, axis=-1)
    return PatchForces(
        fx=jnp.sum(px * length) * grid.dy,
        power=jnp.sum(strip_work) * grid.dy * speed,
        strip_work=strip_work if exit_work is None else exit_work,
    )


def steady_map(c: Patch, grid: Grid, load, xi, speed, unroll: int = 1):
    """Steady FASTSIM at (load P, creepage xi): ([`PatchForces`][jaxcorr.timedomain.patch.PatchForces],
    [`Traction`][jaxcorr.timedomain.patch.Traction]). The column march of
    [`jaxcorr.creep.fastsim.fastsim_on_grid`][jaxcorr.creep.fastsim.fastsim_on_grid] (lax.scan over the
    columns, `unroll` of them per iteration), with the element pressures computed for the whole grid before
    it."""
    s = _input(c, grid, load, xi)
    inc_x, inc_y, spin_y = s.inc
    l1, l2, _ = s.flex
    ny = grid.y.shape[0]

    def column(carry, col):
        x, contact, bound = col
        st = element_update(
            *carry, contact, x, s.half[:, 0], bound, inc_x[:, 0], inc_y, spin_y, grid.dx, l1, l2
        )
        return (st.px, st.py), (st.px, st.py, st.work)

    zero = jnp.zeros(ny, dtype=jnp.result_type(xi, load, grid.x))
    cols = (grid.x, s.contact.T, s.bound.T)
    _, (px, py, work) = jax.lax.scan(column, (zero, zero), cols, unroll=unroll)
    px, py, work = (f.T for f in (px, py, work))
    # what the rail material has received on its way through the patch, the energy it carries out
    # of the contact included (as `march` books it, so that constant input marches to this map)
    l1, l2, _ = s.flex
    gone = exit_release(_shift(px), _shift(py), _shift(s.fraction * s.touching), s.fraction, l1, l2)
    received = jnp.cumsum(work * s.fraction * grid.dx + gone, axis=-1)
    # the strips' frictional work per passage by the steady energy balance: the rigid-slip work
    # sum_i [(xi - phi y_j) px + (eta + phi x_i) py] dx (module docstring, "wear measure")
    rate = (xi - c.phi * grid.y[:, None]) * px + (c.eta + c.phi * grid.x[None, :]) * py
    rate = jnp.where(s.touching, rate, 0.0)
    return _reduce(grid, px, rate, s.fraction, speed), Traction(px, py, s.a, received)


def steady(c: Patch, grid: Grid, load, xi, speed, unroll: int = 1) -> PatchForces:
    """Steady FASTSIM forces at the instantaneous load P (N) and creepage xi (-); V: speed (m/s)."""
    return steady_map(c, grid, load, xi, speed, unroll)[0]


def _shift(field):
    """Material one element downstream (towards larger column index); zero traction enters."""
    return jnp.concatenate([jnp.zeros_like(field[..., :1]), field[..., :-1]], axis=-1)


def march(c: Patch, grid: Grid, traction: Traction, load, xi, speed):
    """One step of the transient FASTSIM (dt = grid.dx / V): the traction of the previous step moved one
    element downstream and scaled by a_prev / a (the displacement u = L p is carried and L scales with a),
    plus the stick increment, saturated at mu p
    ([`jaxcorr.creep.fastsim.element_update`][jaxcorr.creep.fastsim.element_update]); the same update as
    [`jaxcorr.creep.transient.transient_fastsim`][jaxcorr.creep.transient.transient_fastsim]; the rail
    material's received friction work moves with it (its `wear_exit`). Returns (PatchForces, Traction)."""
    return _march(grid, _input(c, grid, load, xi), traction, speed, c.b0 / c.a0)


def _march(grid: Grid, s: _Input, traction: Traction, speed, b_over_a):
    ratio = traction.semi_axis / s.a
    inc_x, inc_y, spin_y = s.inc
    l1, l2, _ = s.flex
    px_up, py_up = _shift(traction.px) * ratio, _shift(traction.py) * ratio
    # the material that leaves the contact frees its springs by slip, booked as slip work; its share in
    # the contact one step earlier follows from the semi-axis the map was computed on
    a_prev = traction.semi_axis
    fraction_prev = element_fraction(a_prev, a_prev * b_over_a, grid.x[None, :], grid.y[:, None], grid.dx)
    gone = exit_release(px_up, py_up, _shift(fraction_prev), s.fraction, l1, l2)
    st = element_update(
        px_up,
        py_up,
        s.contact,
        grid.x[None, :],
        s.half,
        s.bound,
        inc_x,
        inc_y,
        spin_y,
        grid.dx,
        l1,
        l2,
    )
    received = _shift(traction.wear) + st.work * s.fraction * grid.dx + gone
    forces = _reduce(grid, st.px, st.work, s.fraction, speed, received[..., -1], gone)
    return forces, Traction(st.px, st.py, s.a, received)


def held_force(c: Patch, grid: Grid, traction: Traction, load, xi):
    """fx (N) of the traction map not yet moved, at a new input: scaled by a_prev / a and saturated at
    the new mu p (zero outside the new patch). At the input it was computed at, it is that map's force."""
    return _held(grid, _input(c, grid, load, xi), traction)


def _held(grid: Grid, s: _Input, traction: Traction):
    ratio = traction.semi_axis / s.a
    hx, hy = traction.px * ratio, traction.py * ratio
    n2 = hx * hx + hy * hy
    pos = n2 > s.bound * s.bound
    scale = jnp.where(pos, s.bound / jnp.sqrt(jnp.where(pos, n2, 1.0)), 1.0)
    px = jnp.where(s.contact, hx * scale, 0.0)
    return jnp.sum(px * s.fraction) * grid.dx * grid.dy


def stage_force(c: Patch, grid: Grid, traction: Traction, load, xi, speed, fraction):
    """fx (N) at a fraction c of the step after the map `traction`: (1 - c) times the held map
    ([`held_force`][jaxcorr.timedomain.patch.held_force]) plus c times the marched one
    ([`march`][jaxcorr.timedomain.patch.march]), both at the stage's input; the material moves linearly
    through the element, so this is second order in dt for the stick part, and the slip part responds to the
    stage's load at once."""
    s = _input(c, grid, load, xi)
    moved = _march(grid, s, traction, speed, c.b0 / c.a0)[0].fx
    if fraction == 1:
        return moved
    return (1 - fraction) * _held(grid, s, traction) + fraction * moved


@functools.partial(jax.jit, static_argnums=(0, 1))
def rotation_slope(spec: PatchSpec, speed: float, c: Patch, target):
    """(xi0, dfx/dxi at xi0) of steady FASTSIM on `spec`'s grid (N), jitted: for the step rule."""
    grid = spec.grid()
    xi0 = mean_creepage(c, grid, target)
    return xi0, jax.grad(lambda xi: steady(c, grid, c.load0, xi, speed).fx)(xi0)


def mean_creepage(c: Patch, grid: Grid, target, iterations: int = NEWTON_STEPS):
    """xi0 with steady FASTSIM fx(P0, xi0) = target (N) on `grid`: Newton from xi = 0 (fx is concave
    and increasing in xi, so the iterates rise monotonically to the root), then one more Newton step
    through which the gradient flows (at the root it is the implicit-function derivative
    (d target - d fx) / (dfx/dxi)); traceable."""

    def newton(xi, cc, tgt):
        val, slope = jax.jvp(lambda v: steady(cc, grid, cc.load0, v, 1.0).fx, (xi,), (jnp.ones_like(xi),))
        return xi + (tgt - val) / slope

    frozen = jax.lax.stop_gradient((c, target))
    xi = jnp.zeros((), dtype=jnp.result_type(target, float))
    xi = jax.lax.fori_loop(0, iterations, lambda _, v: newton(v, *frozen), xi)
    return newton(jax.lax.stop_gradient(xi), c, target)
