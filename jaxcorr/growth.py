"""W1 of a system, the growth indicator Re(W1), speed–wavelength maps with the dominant wavelength
refined below the grid spacing, the worst growth with an envelope-theorem gradient, and growth rates in
physical units (DESIGN.md §3.7).

Sign convention: Re(W1) < 0 means the ripple grows (more wear in its troughs).
"""

import dataclasses
from typing import Any

import jax
import jax.numpy as jnp
import numpy as np

from .coupling import response
from .contact import geometry

N_NEWTON = 4  # Newton steps refining lambda* from the grid minimum (quadratic convergence)


def _check_positive(name, value, unit):
    if isinstance(value, jax.core.Tracer):
        return
    arr = np.asarray(value, dtype=float)
    bad = ~np.isfinite(arr) | (arr <= 0)
    if np.any(bad):
        raise ValueError(f"{name} = {arr[bad].ravel()[:3]} ({unit}) must be finite and > 0")


def w1(system, speed, wavelength):
    """Complex dissipation fluctuation W1 (W) for the system's ripple amplitude, eq 28 with eq 31.

    speed: V (m/s, > 0); wavelength: lambda (m, > 0); arrays broadcast together (NumPy rules), e.g.
    ``w1(s, v[:, None], lam[None, :])`` for a grid. Re(W1) < 0 means growth.
    """
    _check_positive("speed", speed, "m/s")
    _check_positive("wavelength", wavelength, "m")
    return response(system, jnp.asarray(speed), jnp.asarray(wavelength)).w1


def re_w1(system, speed, wavelength):
    """Re(W1) (W), the growth indicator (negative = growth); broadcasts like :func:`w1`."""
    return jnp.real(w1(system, speed, wavelength))


@dataclasses.dataclass(frozen=True)
class GrowthMap:
    """A speed–wavelength map of Re(W1).

    speeds (n_s,) m/s; wavelengths (n_l,) m; re_w1 (n_s, n_l) W; min_re_w1 (n_s,) W, the minimum over
    wavelength at each speed, refined below the grid spacing; dominant_wavelength (n_s,) m, lambda*;
    dominant_frequency (n_s,) Hz, f* = V / lambda*.
    """
    speeds: Any
    wavelengths: Any
    re_w1: Any
    min_re_w1: Any
    dominant_wavelength: Any
    dominant_frequency: Any


jax.tree_util.register_dataclass(
    GrowthMap, data_fields=["speeds", "wavelengths", "re_w1", "min_re_w1", "dominant_wavelength",
                            "dominant_frequency"], meta_fields=[])


def _scalar_re(system, speed, lam):
    return jnp.real(response(system, speed, lam).w1)


def _derivatives(system, speed, lam):
    """d/dlambda and d2/dlambda2 of Re(W1) at one point (forward-over-forward mode)."""
    def d1(x):
        return jax.jvp(lambda y: _scalar_re(system, speed, y), (x,), (jnp.ones_like(x),))[1]
    first, second = jax.jvp(d1, (lam,), (jnp.ones_like(lam),))
    return first, second


def _refine(system, speed, wavelengths, row):
    """Refine the grid minimum of one map row by Newton steps on d Re(W1)/d lambda = 0.

    The steps stay within the two neighbouring grid cells; a step that does not lower Re(W1) is
    rejected (the grid point is kept). The returned lambda* carries the implicit-function gradient
    d lambda*/d theta = -(d2 f / d lambda d theta) / (d2 f / d lambda2) at an interior minimum, and the
    returned minimum carries the envelope-theorem gradient (partial derivative at fixed lambda*).
    """
    n = wavelengths.shape[0]
    i = jnp.argmin(row)
    lo = wavelengths[jnp.maximum(i - 1, 0)]
    hi = wavelengths[jnp.minimum(i + 1, n - 1)]
    fixed = jax.lax.stop_gradient(system)

    def newton(_, x):
        d1, d2 = _derivatives(fixed, speed, x)
        step = jnp.where(d2 > 0, -d1 / jnp.where(d2 > 0, d2, 1.0), 0.0)
        return jnp.clip(x + step, lo, hi)

    x = jax.lax.fori_loop(0, N_NEWTON, newton, wavelengths[i])
    x = jnp.where(_scalar_re(fixed, speed, x) <= row[i], x, wavelengths[i])
    x = jax.lax.stop_gradient(x)
    d1, d2 = _derivatives(system, speed, x)
    interior = (x > lo) & (x < hi) & (d2 > 0)
    lam_star = jnp.where(interior, x - d1 / jnp.where(interior, d2, 1.0), x)
    # value at the (gradient-free) minimiser: the envelope theorem gives the right total derivative
    return _scalar_re(system, speed, x), lam_star


@jax.jit
def _growth_map(system, speeds, wavelengths):
    re = jnp.real(response(system, speeds[:, None], wavelengths[None, :]).w1)
    mins, lam_star = jax.vmap(lambda v, r: _refine(system, v, wavelengths, r))(speeds, re)
    return GrowthMap(speeds=speeds, wavelengths=wavelengths, re_w1=re, min_re_w1=mins,
                     dominant_wavelength=lam_star, dominant_frequency=speeds / lam_star)


def check_grid(speeds, wavelengths):
    """Validate map axes (concrete values): 1-D, finite, > 0, wavelengths strictly increasing."""
    for name, arr, unit in (("speeds", speeds, "m/s"), ("wavelengths", wavelengths, "m")):
        if isinstance(arr, jax.core.Tracer):
            continue
        a = np.asarray(arr, dtype=float)
        if a.ndim != 1 or a.size < (3 if name == "wavelengths" else 1):
            raise ValueError(f"{name} must be a 1-D array with at least "
                             f"{3 if name == 'wavelengths' else 1} values, got shape {a.shape}")
        _check_positive(name, a, unit)
        if name == "wavelengths" and np.any(np.diff(a) <= 0):
            raise ValueError("wavelengths must be strictly increasing")


def growth_map(system, speeds, wavelengths):
    """Re(W1) on the grid speeds x wavelengths, with per-speed minimum, lambda* and f*.

    speeds (n_s,) m/s; wavelengths (n_l,) m, strictly increasing, n_l >= 3. Jitted: compiles once per
    (shapes, dtypes, model options) and is differentiable (see :func:`_refine` for the gradients of the
    minimum and of lambda*). Returns a :class:`GrowthMap`.
    """
    check_grid(speeds, wavelengths)
    return _growth_map(system, jnp.asarray(speeds), jnp.asarray(wavelengths))


def worst_re_w1(system, speeds, wavelengths):
    """The worst growth min over the map of Re(W1) (W), differentiable in ``system`` at the cost of one
    forward map plus one point: the map is searched without gradients and the gradient is the partial
    derivative at the refined minimiser (envelope theorem)."""
    m = growth_map(jax.lax.stop_gradient(system), speeds, wavelengths)
    k = jnp.argmin(m.min_re_w1)
    speed = jnp.asarray(speeds)[k]
    lam = jax.lax.stop_gradient(m.dominant_wavelength[k])
    return _scalar_re(system, speed, lam)


def growth_exponent(system, speed, wavelength, energy_coefficient=1e-9, density=7800.0):
    """Growth exponent per wheel passage, r = -kappa Re(W1/Delta), kappa = k_E / (rho 2b V) (DESIGN §3.7).

    The depth worn per passage is k_E W / (rho 2b V): dissipated energy per unit rail length W/V,
    spread over the contact width 2b. energy_coefficient: k_E (kg/J; 1e-9 from the Cologne Egg paper);
    density: rho (kg/m^3). Positive r means growth; after n passes Delta_n = Delta_0 exp(n r).
    For Archard's law use energy_coefficient = density * k_w / (mu H) (Johansson & Nielsen).
    """
    b = geometry(system).b
    kappa = energy_coefficient / (density * 2 * b * jnp.asarray(speed))
    return -kappa * jnp.real(w1(system, speed, wavelength)) / system.ripple.amplitude


def passes_to_grow(system, speed, wavelength, from_amplitude, to_amplitude, **wear):
    """Number of wheel passages for the ripple to grow from ``from_amplitude`` to ``to_amplitude`` (m);
    ``inf`` where it does not grow. ``wear``: keyword arguments of :func:`growth_exponent`."""
    r = growth_exponent(system, speed, wavelength, **wear)
    log_ratio = jnp.log(jnp.asarray(to_amplitude) / from_amplitude)
    grows = r > 0
    return jnp.where(grows, log_ratio / jnp.where(grows, r, 1.0), jnp.inf)
