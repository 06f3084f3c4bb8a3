"""The exact small-amplitude harmonic response of the transient FASTSIM march, in the frequency domain.

The transient FASTSIM of [`jaxcorr.creep.transient`][jaxcorr.creep.transient] (Kalker's simplified theory,
J.J. Kalker, "A fast algorithm for the simplified theory of rolling contact", Vehicle System Dynamics 11
(1982) 1–13, with the material rate of the surface displacement kept as in J. Alonso & J.G. Giménez,
"Non-steady state modelling of wheel–rail contact problem for the dynamic simulation of railway vehicles",
Vehicle System Dynamics 46 (2008) 179–196) marches in steps V dt = dx, so that the material of element i at
step n was in element i - 1 at step n - 1:

    u_i^n = E_i(u_{i-1}^{n-1}, N^{n-1}, q^n),

with u = (p_x, p_y) the traction, q^n = (xi, eta, phi, N) the input at step n, N^{n-1} the load one step
earlier (the carried traction is scaled by a(t - dt)/a(t), a ∝ N^(1/3)) and E_i the element rule of
[`jaxcorr.creep.fastsim.element_update`][jaxcorr.creep.fastsim.element_update] (stick increment, Coulomb bound
mu p_n). The outputs of step n (force, frictional power, its first moment, the Archard wear of each element)
are functions of the same arguments, element by element. About the steady state `u*_i = E_i(u*_{i-1}, N0, q0)`
a small input perturbation q^n = q0 + Re(q̂ e^{i w t_n}) gives, to first order, u_i^n = `u*_i` + Re(û_i e^{i w
t_n}) with

    û_i = J_i z û_{i-1} + K_i q̂ + z P_i N̂,        z = e^{-i w dx / V} = e^{-i zeta / nx},

where J_i = dE_i/du (2 x 2), K_i = dE_i/dq and P_i = dE_i/dN^{n-1} are the real Jacobians at the steady
state, with each element's stick/slip state, and its being in the patch or not, frozen there. In slip
the traction is mu p_n along the trial (stick) traction, so J_i is the projection that keeps the
direction change of the trial traction, and K_i carries the pressure perturbation mu dp_n along the
steady direction. The map is real-linear, so applying the real Jacobians to a complex û is applying
them to its real and imaginary parts separately. A steady march (`lax.scan` over the columns,
vectorised over the strips) gives each column's upstream traction; the Jacobians of every element come
at once from `jax.jvp` of the element rule, vmapped over the columns and five tangents (the rule acts
element by element, so a tangent of ones gives the diagonal); the complex recursion then runs along the
strips (a second `lax.scan`) for both drives and every zeta at once. zeta = 2 w a0 / V (L. Afferrante
& M. Ciavarella, "Short-pitch rail corrugation: a possible resonance-free regime as a step forward to
explain the 'enigma'?", Wear (2009), eq 8), dx = 2 a0 / nx.

Outputs, per unit relative perturbation (drive "load": N = N0 (1 + e^{i w t}) at fixed creepage; drive
"creepage": xi = xi0 (1 + e^{i w t}) at fixed load), are sums over the elements of the output harmonics. The
wear at a fixed rail point X collects what each element deposits as the point passes it: element i at time t
wears the rail point X = V t + x_i, so the wear harmonic referred to e^{i k X} (k = w / V) is sum_i ŵ_i e^{-i
k x_i}, the convention of [`jaxcorr.creep.transfer.rolling_transfer`][jaxcorr.creep.transfer.rolling_transfer]
(whose exit correction e^{-i w x_exit} leads to the same sum). At zeta = 0 (z = 1, no phase) the recursion is
the derivative of steady FASTSIM, the quasi-steady response. The ratios of `rolling_transfer` follow by
division ([`transfer_ratios`][jaxcorr.creep.linear_transient.transfer_ratios]); they agree with it to the
nonlinearity of its finite amplitude.

The elastic energy the material carries out of the contact is booked as slip work where it leaves
([`jaxcorr.creep.fastsim.exit_release`][jaxcorr.creep.fastsim.exit_release], with the upstream element's share
in the patch at the load one step earlier); the grid has one empty column behind the patch for the material of
the last column. The derivation and the checks are in docs/contact.md ("Linearised transient FASTSIM", "The
energy that leaves the patch").
"""

from __future__ import annotations

import math
from functools import partial
from typing import Any, NamedTuple

import jax
import jax.numpy as jnp
import numpy as np

from .fastsim import (
    FLEXIBILITY_OPTIONS,
    HARDNESS,
    PRESSURE_OPTIONS,
    WEAR_COEFFICIENT,
    element_fraction,
    element_pressure,
    element_update,
    exit_release,
    patch_grid,
    release_depth,
    rigid_increments,
    strip_half_length,
    wear_depth,
    weighted_flexibility,
)
from .kalker import creepage_flexibilities
from .transfer import DRIVE_OPTIONS, RollingTransfer, mean_creepage, setup


class Harmonics(NamedTuple):
    """Responses of the contact (jaxcorr sign), per unit relative perturbation of the drive (complex
    first harmonics, referred to e^{i w t}), or steady values.

    fx, fy: tangential forces (N); power: total frictional power (W); moment: its first moment about the
    patch centre along x (W m; the dissipation centroid is moment / power); wear: Archard wear at a fixed
    rail point, integrated across the strips (m^2: worn cross-section per passage); wear_strips: the
    same per lateral strip (m), last axis ny.
    """

    fx: Any
    fy: Any
    power: Any
    moment: Any
    wear: Any
    wear_strips: Any


class LinearTransient(NamedTuple):
    """The linearised transient FASTSIM at one steady state.

    load, creepage: [`Harmonics`][jaxcorr.creep.linear_transient.Harmonics], complex, of zeta's shape
    (wear_strips: zeta's shape + (ny,)), for the drives N = N0 (1 + e^{i w t}) and xi = xi0 (1 + e^{i w t});
    load_steady, creepage_steady: their quasi-steady limits (zeta -> 0, real, the derivative of steady FASTSIM
    by the relative input); mean: the steady state itself (real; power and moment at the given speed); zeta: 2
    w a0 / V (-); xi0: the mean longitudinal creepage (-); y: the strip centres (m, (ny,)).
    """

    load: Harmonics
    creepage: Harmonics
    load_steady: Harmonics
    creepage_steady: Harmonics
    mean: Harmonics
    zeta: Any
    xi0: Any
    y: Any


N_OUT = 7  # element outputs: px, py, fx, fy, power, moment, wear (see _element)


def linear_transient(
    xi0,
    eta,
    phi,
    normal_load,
    a0,
    b,
    friction,
    shear_modulus,
    poisson_ratio,
    zeta,
    speed=1.0,
    *,
    nx: int = 40,
    ny: int = 20,
    flexibility: str = "three",
    pressure_shape: str = "elliptic",
    wear_coefficient=WEAR_COEFFICIENT,
    hardness=HARDNESS,
    patch_follows_load: bool = True,
) -> LinearTransient:
    """First-order harmonic response of the transient FASTSIM about its steady state, for both drives.

    xi0, eta (-), phi (1/m): steady creepages; normal_load N0 (N); a0, b: semi-axes at N0 (m; both scale as
    (N/N0)^(1/3), the flexibilities with a); friction mu (-); shear_modulus G (Pa); poisson_ratio (-); zeta: 2
    w a0 / V, any shape, >= 0; speed V (m/s: scales power and moment only). nx, ny: elements of the grid
    [`jaxcorr.creep.fastsim.patch_grid`][jaxcorr.creep.fastsim.patch_grid] (dx = 2 a0 / nx = V dt; for even nx
    and ny the element centres of
    [`jaxcorr.creep.transfer.rolling_transfer`][jaxcorr.creep.transfer.rolling_transfer]'s grid, which only
    adds empty elements; with odd ny the central strip ends on an element edge, where the response has a
    kink). flexibility, pressure_shape, wear_coefficient, hardness: as in
    [`jaxcorr.creep.fastsim.fastsim`][jaxcorr.creep.fastsim.fastsim]. patch_follows_load: True (Hertz) lets a
    and b follow (N/N0)^(1/3); False holds the patch at its mean size, so that only the pressure (and the
    traction bound mu p_n) follows the load: an ablation that isolates the effect of the varying patch size on
    the response.

    Pure and differentiable in every float argument (jit with nx, ny, flexibility, pressure_shape
    static; bad concrete input raises ValueError). The stick/slip map is that of the steady state: the
    result is the exact derivative of the march by the amplitude, away from states where an element is
    exactly at the Coulomb bound. Returns [`LinearTransient`][jaxcorr.creep.linear_transient.LinearTransient].
    """
    check_inputs(
        xi0, eta, phi, normal_load, a0, b, friction, shear_modulus, poisson_ratio, zeta, speed,
        nx, ny, flexibility, pressure_shape,
    )  # fmt: skip
    key = (nx, ny, flexibility, pressure_shape, bool(patch_follows_load))
    if key not in _COMPILED:
        _COMPILED[key] = jax.jit(partial(_linear_transient, nx=nx, ny=ny, flexibility=flexibility,
                                         pressure_shape=pressure_shape,
                                         patch_follows_load=bool(patch_follows_load)))  # fmt: skip
    return _COMPILED[key](
        xi0, eta, phi, normal_load, a0, b, friction, shear_modulus, poisson_ratio, zeta, speed,
        wear_coefficient, hardness,
    )  # fmt: skip


_COMPILED: dict = {}


def _linear_transient(
    xi0, eta, phi, normal_load, a0, b, friction, shear_modulus, poisson_ratio, zeta, speed,
    wear_coefficient, hardness, *, nx: int, ny: int, flexibility: str, pressure_shape: str,
    patch_follows_load: bool = True,
) -> LinearTransient:  # fmt: skip
    dtype = jnp.result_type(float)
    xi0, eta, phi, n0, a0, b, mu, g, nu, speed = (
        jnp.asarray(v, dtype=dtype)
        for v in (xi0, eta, phi, normal_load, a0, b, friction, shear_modulus, poisson_ratio, speed)
    )
    zeta = jnp.asarray(zeta, dtype=dtype)
    fitted = patch_grid(a0, b, nx, ny)
    # one empty column behind the patch, where the material of the last column leaves the contact and
    # its released energy is booked (the time-domain grid covers it too)
    grid = fitted._replace(x=jnp.concatenate([fitted.x, fitted.x[-1:] - fitted.dx]))
    # Kalker's L1, L2, L3 at N0; they depend on a/b, fixed as a and b follow N^(1/3), so each is a0's
    # multiple and scales with a (one evaluation of the creep coefficients serves every load)
    base = creepage_flexibilities(a0, b, g, nu)

    def flex_at(xi, scale):
        l1, l2, l3 = (v * scale for v in base)
        if flexibility == "weighted":
            ell = weighted_flexibility(xi, eta, phi, a0 * scale, b * scale, l1, l2, l3)
            return ell, ell, ell
        return l1, l2, l3

    y = grid.y
    # the quasi-steady limit is the same recursion at zeta = 0, appended to the batch
    flat = jnp.concatenate([jnp.ravel(zeta), jnp.zeros(1, dtype)])
    z = jnp.exp(-1j * flat / nx)[:, None, None, None]  # (m, 1, 1, 1): one step's delay, e^{-i w dx / V}
    k = flat / (2 * a0)  # wavenumber w / V (1/m)

    def element(x, px_in, py_in, load_prev, xi, load):
        """The step of the strips' elements at column x from the traction their material carried one
        element upstream: N_OUT arrays (ny,) stacked (traction, force, power and moment contributions,
        Archard depth)."""
        if patch_follows_load:
            scale_prev = (load_prev / n0) ** (1 / 3)
            scale = (load / n0) ** (1 / 3)
            ratio = scale_prev / scale
        else:  # the patch held at its mean size (the ablation of patch_follows_load = False)
            scale = ratio = scale_prev = jnp.ones_like(load)
        a, bb = a0 * scale, b * scale
        l1, l2, l3 = flex_at(xi, scale)
        half = strip_half_length(a, bb, y)  # a(y) at fixed y: the strip lengthens faster than a
        inc_x, inc_y, spin_y = rigid_increments(xi, eta, phi, y, l1, l2, l3)
        pe = element_pressure(load, a, bb, x, y, grid.dx, pressure_shape)
        s = element_update(
            px_in * ratio, py_in * ratio, pe.fraction > 0, x, half, mu * pe.mean, inc_x, inc_y, spin_y,
            grid.dx, l1, l2,
        )  # fmt: skip
        # the material that leaves the contact frees its springs by slip, booked as slip work; its share
        # one step earlier is that of the upstream element on the patch of the previous load
        fraction_up = element_fraction(a0 * scale_prev, b * scale_prev, x + grid.dx, y, grid.dx)
        gone = exit_release(px_in * ratio, py_in * ratio, fraction_up, pe.fraction, l1, l2)
        area = pe.fraction * (grid.dx * grid.dy)
        power = s.work * speed * area + gone * (speed * grid.dy)
        wear = wear_depth(s.work, pe.fraction, grid.dx, mu, wear_coefficient, hardness) + release_depth(
            gone, mu, wear_coefficient, hardness
        )
        return jnp.stack([s.px, s.py, s.px * area, s.py * area, power, x * power, wear])

    # five tangents, in the order of the arguments: unit upstream px, unit upstream py, relative load
    # one step earlier, relative creepage, relative load now (the element rule acts strip by strip, so
    # a tangent of ones gives the diagonal of its Jacobian)
    unit = jnp.eye(5, dtype=dtype)
    tangents = (
        unit[:, 0:1] * jnp.ones(ny, dtype),
        unit[:, 1:2] * jnp.ones(ny, dtype),
        unit[:, 2] * n0,
        unit[:, 3] * xi0,
        unit[:, 4] * n0,
    )

    def steady_column(carry, x):
        values = element(x, *carry, n0, xi0, n0)
        return (values[0], values[1]), (carry, values)

    zero = jnp.zeros(ny, dtype)
    # the steady march: the upstream traction of every column and the steady outputs
    _, (upstream, values) = jax.lax.scan(steady_column, (zero, zero), grid.x)

    def jacobians(x, px_up, py_up):
        primal = (px_up, py_up, n0, xi0, n0)
        return jax.vmap(lambda *t: jax.jvp(partial(element, x), primal, t)[1])(*tangents)

    # (nx, 5 tangents, N_OUT, ny): independent elements, so no scan is needed here
    d = jax.vmap(jacobians)(grid.x, *upstream)
    d_px, d_py, d_prev, d_xi, d_load = (d[:, j] for j in range(5))  # (nx, N_OUT, ny) each
    current = jnp.stack([d_load, d_xi], axis=1)  # (nx, drive, N_OUT, ny)
    previous = jnp.stack([d_prev, jnp.zeros_like(d_prev)], axis=1)
    phases = jnp.exp(-1j * k[None, :] * grid.x[:, None])  # (nx, m)

    def column(carry, col):
        """One column: the harmonics û of both drives at every zeta (a linear recursion)."""
        u_hat, acc = carry
        jx, jy, fc, fp, phase = col
        c = z * u_hat  # (m, drive, 2, ny): the harmonic the material brings from upstream
        out = jx * c[:, :, 0:1] + jy * c[:, :, 1:2] + fc + z * fp  # (m, drive, N_OUT, ny)
        # element i's wear lands on the rail point X = V t + x_i: referred to e^{i k X}, e^{-i k x_i}
        wear = out[:, :, 6:] * phase[:, None, None, None]
        return (out[:, :, :2], acc + jnp.concatenate([out[:, :, 2:6], wear], axis=2)), None

    ctype = jnp.result_type(dtype, jnp.complex64)
    m = flat.shape[0]
    init = (jnp.zeros((m, 2, 2, ny), ctype), jnp.zeros((m, 2, N_OUT - 2, ny), ctype))
    (_, every), _ = jax.lax.scan(column, init, (d_px, d_py, current, previous, phases))
    acc, acc0 = every[:-1], every[-1].real  # (n, drive, 5, ny), (drive, 5, ny)
    mean_sums = jnp.sum(values[:, 2:], axis=0)  # (5, ny)

    def harmonics(sums, shape):
        strips = sums[..., 4, :]
        return Harmonics(
            fx=jnp.sum(sums[..., 0, :], axis=-1).reshape(shape),
            fy=jnp.sum(sums[..., 1, :], axis=-1).reshape(shape),
            power=jnp.sum(sums[..., 2, :], axis=-1).reshape(shape),
            moment=jnp.sum(sums[..., 3, :], axis=-1).reshape(shape),
            wear=(jnp.sum(strips, axis=-1) * grid.dy).reshape(shape),
            wear_strips=strips.reshape(shape + (ny,)),
        )

    shape = jnp.shape(zeta)
    return LinearTransient(
        load=harmonics(acc[:, 0], shape),
        creepage=harmonics(acc[:, 1], shape),
        load_steady=harmonics(acc0[0], ()),
        creepage_steady=harmonics(acc0[1], ()),
        mean=harmonics(mean_sums, ()),
        zeta=zeta,
        xi0=xi0,
        y=grid.y,
    )


def transfer_ratios(result: LinearTransient, drive: str = "load") -> RollingTransfer:
    """The ratios of [`jaxcorr.creep.transfer.rolling_transfer`][jaxcorr.creep.transfer.rolling_transfer]
    (transient over quasi-steady first harmonic of force Fx, dissipation, dissipation centroid,
    strip-integrated wear at a rail point) from a
    [`LinearTransient`][jaxcorr.creep.linear_transient.LinearTransient], for drive "load" or "creepage". The
    centroid harmonic is linearised, (M̂ - x̄ P̂) / P̄ with x̄ = M̄ / P̄, as there."""
    if drive not in DRIVE_OPTIONS:
        raise ValueError(f"drive = {drive!r} is not one of {', '.join(DRIVE_OPTIONS)}")
    h = getattr(result, drive)
    q = getattr(result, f"{drive}_steady")
    x_mean = result.mean.moment / result.mean.power
    return RollingTransfer(
        force=h.fx / q.fx,
        dissipation=h.power / q.power,
        centroid=(h.moment - x_mean * h.power) / (q.moment - x_mean * q.power),
        wear=h.wear / q.wear,
        zeta=result.zeta,
        creepage=result.xi0,
    )


def linear_transient_system(
    system,
    wavelength,
    *,
    nx: int = 40,
    ny: int = 20,
    flexibility: str = "three",
    pressure_shape: str = "elliptic",
) -> LinearTransient:
    """[`linear_transient`][jaxcorr.creep.linear_transient.linear_transient] for the contact of `system`
    ([`jaxcorr.creep.transfer.setup`][jaxcorr.creep.transfer.setup]) at wavelengths lambda (m, any shape; zeta
    = 4 pi a0 / lambda), at the mean creepage xi0 that gives the system's tractive force on the same grid
    ([`jaxcorr.creep.transfer.mean_creepage`][jaxcorr.creep.transfer.mean_creepage]), as
    [`jaxcorr.creep.transfer.rolling_transfer`][jaxcorr.creep.transfer.rolling_transfer] uses. Speed 1 m/s
    (the ratios do not depend on it)."""
    lam = np.asarray(wavelength, dtype=float)
    if lam.size == 0 or not np.all(np.isfinite(lam)) or np.any(lam <= 0):
        raise ValueError(f"wavelength = {wavelength!r} must be finite and > 0")
    s = setup(system)
    check_inputs(
        0.0, s.eta, s.phi, s.load, s.a0, s.b, s.friction, s.shear_modulus, s.poisson_ratio, 0.0, 1.0,
        nx, ny, flexibility, pressure_shape,
    )  # fmt: skip
    xi0 = mean_creepage(s, patch_grid(s.a0, s.b, nx, ny), flexibility, pressure_shape)
    return linear_transient(
        xi0, s.eta, s.phi, s.load, s.a0, s.b, s.friction, s.shear_modulus, s.poisson_ratio,
        4 * math.pi * s.a0 / lam, nx=nx, ny=ny, flexibility=flexibility, pressure_shape=pressure_shape,
    )  # fmt: skip


def check_inputs(
    xi0, eta, phi, normal_load, a0, b, friction, shear_modulus, poisson_ratio, zeta, speed,
    nx, ny, flexibility, pressure_shape,
) -> None:  # fmt: skip
    """ValueError naming the parameter, its value and the valid range, for concrete values (traced values
    are left to the caller)."""
    for name, value in (("nx", nx), ("ny", ny)):
        if not isinstance(value, int) or isinstance(value, bool) or value < 1:
            raise ValueError(f"{name} = {value!r} must be a positive integer")
    if flexibility not in FLEXIBILITY_OPTIONS:
        raise ValueError(f"flexibility = {flexibility!r} is not one of {', '.join(FLEXIBILITY_OPTIONS)}")
    if pressure_shape not in PRESSURE_OPTIONS:
        raise ValueError(f"pressure_shape = {pressure_shape!r} is not one of {', '.join(PRESSURE_OPTIONS)}")
    rules = (
        ("xi0", xi0, "finite", lambda v: True),
        ("eta", eta, "finite", lambda v: True),
        ("phi", phi, "finite", lambda v: True),
        ("normal_load", normal_load, "finite and > 0", lambda v: v > 0),
        ("a0", a0, "finite and > 0", lambda v: v > 0),
        ("b", b, "finite and > 0", lambda v: v > 0),
        ("friction", friction, "finite and > 0", lambda v: v > 0),
        ("shear_modulus", shear_modulus, "finite and > 0", lambda v: v > 0),
        ("poisson_ratio", poisson_ratio, "in [0, 0.5)", lambda v: (v >= 0) & (v < 0.5)),
        ("zeta", zeta, "finite and >= 0", lambda v: v >= 0),
        ("speed", speed, "finite and > 0", lambda v: v > 0),
    )
    for name, value, valid, ok in rules:
        if isinstance(value, jax.core.Tracer):
            continue
        v = np.asarray(value, dtype=float)
        if v.size == 0 or not (np.all(np.isfinite(v)) and np.all(ok(v))):
            raise ValueError(f"{name} = {value!r} must be {valid}")
