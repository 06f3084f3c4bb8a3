"""Rolling transfer functions from the transient FASTSIM: the first-harmonic response of the contact to a
small harmonic load (or creepage) perturbation, divided by the quasi-steady response.

The drive is N(t) = N0 (1 + e cos wt) (drive="load", creepage fixed) or xi(t) = xi0 (1 + e cos wt)
(drive="creepage", load fixed), with zeta = 2 w a0 / V = 4 pi a0 / lambda (Afferrante & Ciavarella 2009,
eq 8) and time dependence exp(+i w t) (a ripple exp(i k X) crossed at speed V). The run covers the
warm-up (the patch memory is one transit, 2a/V, so the response is periodic once the first material has
left the grid) and then at least `periods` periods; the first harmonic is fitted by least squares on
whole periods at the end. The quasi-steady reference is steady FASTSIM on the same grid at the
instantaneous input, at the same time samples and fitted the same way, so all four ratios tend to 1 as
zeta -> 0. The centroid harmonic is linearised, (c_M - x_c c_P) / P with M the first moment of the
dissipation about the patch centre and P the power.

Mean creepage: the steady FASTSIM force is inverted for xi0 such that Fx(xi0) = tau mu N0 with the
system's tractive ratio tau (lateral creepage and spin from `system.contact`),
so the FASTSIM system carries the same mean tangential force as the project's Carter law.
"""

from __future__ import annotations

import math
from typing import Any, NamedTuple

import jax
import jax.numpy as jnp
import numpy as np

from .. import contact as carter
from .fastsim import Grid, fastsim_on_grid, flexibilities
from .transient import covering_grid, transient_fastsim

DRIVE_OPTIONS = ("load", "creepage")


class RollingTransfer(NamedTuple):
    """Complex first-harmonic ratios (transient / quasi-steady), each of the wavelengths' shape.

    force: Fx; dissipation: total frictional power; centroid: x of the dissipation centroid in the patch;
    wear: Archard wear (integrated across the strips) deposited at a fixed rail point X as the patch
    passes over it, referred to the quasi-steady wear of a patch centred at X (phase exp(i k X)).
    zeta: 4 pi a0 / lambda (-); creepage: the mean longitudinal creepage xi0 used (-).
    """

    force: Any
    dissipation: Any
    centroid: Any
    wear: Any
    zeta: Any
    creepage: Any


class Setup(NamedTuple):
    """The FASTSIM contact of a system: semi-axes a0, b (m), load N0 (N), friction, G (Pa), Poisson
    ratio, lateral creepage, spin (1/m), tractive ratio."""

    a0: float
    b: float
    load: float
    friction: float
    shear_modulus: float
    poisson_ratio: float
    eta: float
    phi: float
    tractive_ratio: float


def setup(system) -> Setup:
    """The contact of `system` (Hertz semi-axes from
    [`jaxcorr.contact.geometry`][jaxcorr.contact.geometry])."""
    g = carter.geometry(system)
    c = system.contact
    return Setup(
        a0=float(g.a0),
        b=float(g.b),
        load=float(c.normal_load),
        friction=float(c.friction),
        shear_modulus=float(g.shear_modulus),
        poisson_ratio=float(system.rail.poisson_ratio),
        eta=float(c.lateral_creepage),
        phi=float(c.spin),
        tractive_ratio=float(c.tractive_ratio),
    )


def mean_creepage(
    s: Setup, grid: Grid, flexibility: str = "three", pressure_shape: str = "elliptic", iterations: int = 80
) -> float:
    """xi0 >= 0 with steady FASTSIM Fx(xi0) = tau mu N0 on `grid` (bisection; Fx increases with xi)."""
    if not 0 <= s.tractive_ratio < 1:
        raise ValueError(f"contact.tractive_ratio = {s.tractive_ratio!r} must be in [0, 1)")
    target = s.tractive_ratio * s.friction * s.load
    p0 = 3 * s.load / (2 * math.pi * s.a0 * s.b)
    l1 = float(flexibilities(1.0, 0.0, 0.0, s.a0, s.b, s.shear_modulus, s.poisson_ratio, "three")[0])
    hi0 = 100 * s.friction * p0 * l1 / s.a0

    @jax.jit
    def solve(target):
        def fx(xi):
            flex = flexibilities(xi, s.eta, s.phi, s.a0, s.b, s.shear_modulus, s.poisson_ratio, flexibility)
            return fastsim_on_grid(
                xi, s.eta, s.phi, s.load, s.a0, s.b, s.friction, flex, grid, pressure_shape=pressure_shape
            ).fx

        def body(_, lohi):
            lo, hi = lohi
            mid = (lo + hi) / 2
            below = fx(mid) < target
            return jnp.where(below, mid, lo), jnp.where(below, hi, mid)

        lo, hi = jax.lax.fori_loop(0, iterations, body, (jnp.zeros(()), jnp.asarray(hi0)))
        return (lo + hi) / 2

    return float(solve(target))


def first_harmonic(values, t, omega):
    """Least-squares c with values ~ m + Re(c exp(i omega t)) (complex), over the samples given."""
    t = np.asarray(t)
    basis = np.stack([np.ones_like(t), np.cos(omega * t), np.sin(omega * t)], axis=1)
    coef = np.linalg.lstsq(basis, np.asarray(values), rcond=None)[0]
    return coef[1] - 1j * coef[2]


def _quasi_steady(s: Setup, grid: Grid, flexibility: str, pressure_shape: str):
    """Steady FASTSIM at one instantaneous input: (Fx, power, dissipation moment, strip-integrated wear)."""

    def one(xi_k, load_k):
        scale = (load_k / s.load) ** (1 / 3)
        a, b = s.a0 * scale, s.b * scale
        flex = flexibilities(xi_k, s.eta, s.phi, a, b, s.shear_modulus, s.poisson_ratio, flexibility)
        # the released energy booked as slip work, as in the transient march (its steady state)
        r = fastsim_on_grid(
            xi_k, s.eta, s.phi, load_k, a, b, s.friction, flex, grid, pressure_shape=pressure_shape,
            release=True,
        )  # fmt: skip
        return jnp.stack([r.fx, r.power, r.centroid * r.power, jnp.sum(r.wear) * grid.dy])

    return one


def _harmonics(series, t, omega, sl):
    """First harmonics of Fx, power and wear, and the linearised centroid harmonic
    (c_M - x_mean c_P) / P_mean with M the dissipation moment, over the samples sl."""
    c = np.array([first_harmonic(series[q, sl], t[sl], omega) for q in range(4)])
    p_mean = np.mean(series[1, sl])
    x_mean = np.mean(series[2, sl]) / p_mean
    return np.array([c[0], c[1], (c[2] - x_mean * c[1]) / p_mean, c[3]])


def rolling_transfer(
    system,
    wavelength,
    drive: str = "load",
    *,
    amplitude: float = 0.01,
    nx: int = 40,
    ny: int = 20,
    periods: int = 1,
    flexibility: str = "three",
    pressure_shape: str = "elliptic",
) -> RollingTransfer:
    """Transient-to-quasi-steady first-harmonic ratios of FASTSIM at the system's mean creepage.

    wavelength: lambda (m), scalar or 1-D array (zeta = 4 pi a0 / lambda); drive: "load" or "creepage";
    amplitude: relative perturbation e (small, so that the response is linear); nx, ny: elements across
    the mean patch (dx = 2 a0 / nx = V dt, dy = 2 b / ny); periods: least number of fitted periods;
    flexibility, pressure_shape: as in [`jaxcorr.creep.fastsim.fastsim`][jaxcorr.creep.fastsim.fastsim]. With
    the elliptic pressure the slip zone at small tractive ratio is a few per cent of the patch (it grows like
    tau^2), so nx must be large to resolve it; the parabolic pressure's grows like tau.
    Returns [`RollingTransfer`][jaxcorr.creep.transfer.RollingTransfer]. Cost grows like nx^2 ny / zeta_min.

    Example:

    ```python
    import jaxcorr as jc

    system = jc.load_preset("afferrante2009")
    t = jc.rolling_transfer(system, 0.065, nx=20, ny=10)  # lambda = 65 mm, a coarse grid
    print(abs(t.force), abs(t.dissipation))  # transient over quasi-steady force and dissipation (-)
    ```
    """
    if drive not in DRIVE_OPTIONS:
        raise ValueError(f"drive = {drive!r} is not one of {', '.join(DRIVE_OPTIONS)}")
    if not 0 < amplitude < 0.5:
        raise ValueError(f"amplitude = {amplitude!r} must be in (0, 0.5)")
    for name, value in (("nx", nx), ("ny", ny), ("periods", periods)):
        if not isinstance(value, int) or value < 1:
            raise ValueError(f"{name} = {value!r} must be a positive integer")
    lam = np.atleast_1d(np.asarray(wavelength, dtype=float))
    if lam.ndim != 1 or np.any(~np.isfinite(lam) | (lam <= 0)):
        raise ValueError(f"wavelength = {wavelength!r} (m) must be finite and > 0 (scalar or 1-D)")
    s = setup(system)
    dx, dy = 2 * s.a0 / nx, 2 * s.b / ny
    grow = (1 + amplitude) ** (1 / 3) if drive == "load" else 1.0
    grid = covering_grid(s.a0 * grow, s.b * grow, dx, dy)
    xi0 = mean_creepage(s, grid, flexibility, pressure_shape)
    flex0 = flexibilities(xi0, s.eta, s.phi, s.a0, s.b, s.shear_modulus, s.poisson_ratio, flexibility)
    mean_state = fastsim_on_grid(
        xi0, s.eta, s.phi, s.load, s.a0, s.b, s.friction, flex0, grid, pressure_shape=pressure_shape
    )
    if not float(mean_state.power) > 0:
        raise ValueError(
            f"nx = {nx}: no element slips at the mean state (tractive ratio "
            f"{s.tractive_ratio}), so the dissipation is not resolved; increase nx"
        )
    zeta = 4 * np.pi * s.a0 / lam
    steps_per_period = lam / dx
    warm = grid.x.shape[0] + 1
    n_steps = warm + int(np.ceil(periods * steps_per_period.max())) + 1
    t = np.arange(n_steps) * dx  # V = 1 m/s: times in s equal distances in m
    omega = 2 * np.pi / lam  # rad/s at V = 1
    mod = 1 + amplitude * np.cos(omega[:, None] * t[None, :])
    if drive == "load":
        load, xi = s.load * mod, np.full_like(mod, xi0)
    else:
        load, xi = np.full_like(mod, s.load), xi0 * mod

    def run(xi_k, load_k):
        h = transient_fastsim(
            xi_k,
            jnp.full_like(xi_k, s.eta),
            jnp.full_like(xi_k, s.phi),
            load_k,
            s.a0,
            s.b,
            s.load,
            s.friction,
            s.shear_modulus,
            s.poisson_ratio,
            grid,
            flexibility=flexibility,
            pressure_shape=pressure_shape,
        ).history
        transient = jnp.stack([h.fx, h.power, h.centroid * h.power, jnp.sum(h.wear_exit, axis=-1) * grid.dy])
        return transient, jax.vmap(steady)(xi_k, load_k).T

    steady = _quasi_steady(s, grid, flexibility, pressure_shape)
    series, qs_series = (np.asarray(v) for v in jax.jit(jax.vmap(run))(jnp.asarray(xi), jnp.asarray(load)))
    x_exit = float(grid.x[-1])
    ratios = np.empty((lam.size, 4), dtype=complex)
    for k in range(lam.size):
        whole = np.floor((n_steps - warm) / steps_per_period[k])
        window = round(float(whole * steps_per_period[k]))
        sl = slice(n_steps - window, n_steps)
        c = _harmonics(series[k], t, omega[k], sl)
        c[3] *= np.exp(-1j * omega[k] * x_exit)  # the exiting rail point is at X = V t + x_exit
        ratios[k] = c / _harmonics(qs_series[k], t, omega[k], sl)
    shape = np.shape(wavelength)
    return RollingTransfer(
        force=ratios[:, 0].reshape(shape),
        dissipation=ratios[:, 1].reshape(shape),
        centroid=ratios[:, 2].reshape(shape),
        wear=ratios[:, 3].reshape(shape),
        zeta=zeta.reshape(shape),
        creepage=xi0,
    )
