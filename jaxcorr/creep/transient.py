"""Transient (non-steady) FASTSIM: the traction of every strip element carried with the material as it
passes through a patch whose size, pressure and creepages change in time.

Kalker's simplified theory (J.J. Kalker, "A fast algorithm for the simplified theory of rolling contact",
Vehicle System Dynamics 11 (1982) 1–13) with the time derivative of the surface displacement kept, as in
the non-steady FASTSIM of J. Alonso & J.G. Giménez, "Non-steady state modelling of wheel–rail contact
problem for the dynamic simulation of railway vehicles", Vehicle System Dynamics 46 (2008): in a
frame that moves with the patch the slip of a material point is the rigid slip plus the material rate of
its surface displacement, s = w + (1/V) Du/Dt. With the time step chosen so that V dt = dx, a material
point moves exactly one grid element per step, so Du/Dt is the difference between the element's
displacement now and the displacement its material had one element upstream one step earlier.

What is carried is the displacement u = L p of each material point; the flexibilities L1, L2, L3 all scale
with the semi-axis a (a/b is fixed when a and b both follow N^(1/3)), so the traction carried from the
previous step is multiplied by a(t - dt)/a(t) before the stick increment is added. Material that enters the
patch starts from zero displacement. Material that leaves it slips free (the Coulomb bound mu p falls to zero
at the trailing edge), and the elastic energy it carried out is booked as slip work on the element where it
left ([`jaxcorr.creep.fastsim.exit_release`][jaxcorr.creep.fastsim.exit_release]; docs/contact.md, "The energy
that leaves the patch"). The grid is fixed to the moving patch and must cover the largest patch of the run
([`covering_grid`][jaxcorr.creep.transient.covering_grid]); with constant input the march is the steady
FASTSIM of [`jaxcorr.creep.fastsim.fastsim_on_grid`][jaxcorr.creep.fastsim.fastsim_on_grid] (`release=True`)
on the same grid, to round-off, once the first material in contact has left the grid (nx steps).
"""

from __future__ import annotations

import math
from typing import Any, NamedTuple

import jax
import jax.numpy as jnp

from .fastsim import (
    HARDNESS,
    WEAR_COEFFICIENT,
    Fastsim,
    Grid,
    element_pressure,
    element_update,
    exit_release,
    flexibilities,
    reduce_fields,
    release_depth,
    rigid_increments,
    strip_half_length,
    wear_depth,
)


class History(NamedTuple):
    """Per time step (leading axis n_steps) of a transient run (jaxcorr sign).

    fx, fy (N), mz (N m), power: frictional power (W), centroid: x of the dissipation centroid in the
    patch (m); wear_exit: (n_steps, ny) Archard depth (m) worn on the rail point that is at the last grid
    column (x = grid.x[-1], behind the trailing edge) at that step, i.e. the whole wear of one passage
    of the patch over that rail point, whose rail coordinate is X = V t + grid.x[-1].
    """

    fx: Any
    fy: Any
    mz: Any
    power: Any
    centroid: Any
    wear_exit: Any


class Transient(NamedTuple):
    """A transient run: its [`History`][jaxcorr.creep.transient.History] and the
    [`Fastsim`][jaxcorr.creep.fastsim.Fastsim] fields of the last step (the wear field there is that of
    `History.wear_exit[-1]`)."""

    history: History
    final: Fastsim


def covering_grid(a_max, b_max, dx, dy) -> Grid:
    """A uniform grid with spacings dx, dy whose element centres cover [-a_max, a_max] x [-b_max, b_max]
    (static sizes: a_max, b_max, dx, dy must be concrete numbers). Centres are symmetric about 0."""
    nx = 2 * math.ceil(float(a_max) / float(dx) - 0.5) + 2
    ny = 2 * math.ceil(float(b_max) / float(dy) - 0.5) + 2
    x = (nx - 1) / 2 * dx - jnp.arange(nx) * dx
    y = -(ny - 1) / 2 * dy + jnp.arange(ny) * dy
    return Grid(x=x, y=y, dx=jnp.asarray(dx), dy=jnp.asarray(dy))


def _shift(field, fill):
    """Move the material one element downstream (towards larger column index); fill enters at column 0."""
    first = jnp.full(field.shape[:-1] + (1,), fill, dtype=field.dtype)
    return jnp.concatenate([first, field[..., :-1]], axis=-1)


def transient_fastsim(
    xi,
    eta,
    phi,
    normal_load,
    a0,
    b0,
    load0,
    friction,
    shear_modulus,
    poisson_ratio,
    grid: Grid,
    speed=1.0,
    *,
    flexibility: str = "three",
    pressure_shape: str = "elliptic",
    wear_coefficient=WEAR_COEFFICIENT,
    hardness=HARDNESS,
) -> Transient:
    """March the transient FASTSIM through time steps dt = grid.dx / speed.

    xi, eta (-), phi (1/m), normal_load (N): arrays of shape (n_steps,), the input at each step. The semi-axes
    are a0 (N/load0)^(1/3) and b0 (N/load0)^(1/3) (Hertz at fixed curvatures), the pressure has the given
    shape ([`jaxcorr.creep.fastsim.pressure`][jaxcorr.creep.fastsim.pressure]). friction mu, shear_modulus G
    (Pa), poisson_ratio: constants. grid: fixed to the patch and covering its largest extent. At t = 0 the
    patch carries no tangential traction (creepage applied suddenly). Returns
    [`Transient`][jaxcorr.creep.transient.Transient]. Differentiable; vmap over the inputs for several runs.
    """
    xi, eta, phi, normal_load = jnp.broadcast_arrays(*(jnp.asarray(v) for v in (xi, eta, phi, normal_load)))
    y = grid.y[:, None]
    x = grid.x[None, :]

    def geometry(load):
        s = (load / load0) ** (1 / 3)
        return a0 * s, b0 * s

    def step(carry, inp):
        px_prev, py_prev, acc_prev, a_prev, fraction_prev = carry[:5]
        xi_t, eta_t, phi_t, load_t = inp
        a, b = geometry(load_t)
        l1, l2, l3 = flexibilities(xi_t, eta_t, phi_t, a, b, shear_modulus, poisson_ratio, flexibility)
        half = strip_half_length(a, b, y)
        inc_x, inc_y, spin_y = rigid_increments(xi_t, eta_t, phi_t, y, l1, l2, l3)
        pe = element_pressure(load_t, a, b, x, y, grid.dx, pressure_shape)
        contact = pe.fraction > 0
        ratio = a_prev / a
        px_up = _shift(px_prev, 0.0) * ratio
        py_up = _shift(py_prev, 0.0) * ratio
        s = element_update(
            px_up, py_up, contact, x, half, friction * pe.mean, inc_x, inc_y, spin_y, grid.dx, l1, l2
        )
        # the material that leaves the contact frees its springs by slip: booked as slip work
        gone = exit_release(px_up, py_up, _shift(fraction_prev, 0.0), pe.fraction, l1, l2)
        fx, fy, mz, density, power, centroid, _ = reduce_fields(
            grid, s.px, s.py, s.work, pe.fraction, friction, speed, wear_coefficient, hardness, gone
        )
        acc = (
            _shift(acc_prev, 0.0)
            + wear_depth(s.work, pe.fraction, grid.dx, friction, wear_coefficient, hardness)
            + release_depth(gone, friction, wear_coefficient, hardness)
        )
        new = (s.px, s.py, acc, a, pe.fraction, pe.mean, s.slip, s.sx, s.sy, density)
        return new, History(fx=fx, fy=fy, mz=mz, power=power, centroid=centroid, wear_exit=acc[:, -1])

    a_init, _ = geometry(normal_load[0])
    dtype = jnp.result_type(xi, normal_load, grid.x)
    zeros = jnp.zeros((grid.y.shape[0], grid.x.shape[0]), dtype=dtype)
    flags = jnp.zeros(zeros.shape, dtype=bool)
    init = (zeros, zeros, zeros, a_init.astype(dtype), zeros, zeros, flags, zeros, zeros, zeros)
    last, hist = jax.lax.scan(step, init, (xi, eta, phi, normal_load))
    px, py, _, _, fraction, pn, slip, sx, sy, density = last
    final = Fastsim(
        fx=hist.fx[-1],
        fy=hist.fy[-1],
        mz=hist.mz[-1],
        traction_x=px,
        traction_y=py,
        pressure=pn,
        fraction=fraction,
        slip=slip,
        slip_x=sx * speed,
        slip_y=sy * speed,
        power_density=density,
        power=hist.power[-1],
        centroid=hist.centroid[-1],
        wear=hist.wear_exit[-1],
        grid=grid,
    )
    return Transient(history=hist, final=final)
