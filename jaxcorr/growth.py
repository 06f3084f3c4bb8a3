"""W1 of a system, the growth indicator Re(W1), and speed–wavelength maps with the per-speed minimum and
dominant wavelength refined below the grid spacing (Afferrante & Ciavarella 2009,
"Short-pitch rail corrugation: a possible resonance-free regime as a step forward to explain the
'enigma'?", Wear, eq 28 with eq 31). The refinement and its derivatives are those of the worst-point
engine (`jaxcorr._worst`). Growth per wheel passage in physical units: [`jaxcorr.wear`][jaxcorr.wear].

Sign convention: Re(W1) < 0 means the ripple grows (more wear in its troughs).
"""

import dataclasses
from typing import Any

import jax
import jax.numpy as jnp
import numpy as np

from ._checks import check_grid, check_positive, grid_frequencies
from ._worst import grid, grid_receptance_table, summarise, worst_value
from .coupling import check_wavelengths, response
from .receptances import check_frequencies


def w1(system, speed, wavelength):
    """Complex dissipation fluctuation W1 (W) for the system's ripple amplitude, eq 28 with eq 31.

    speed: V (m/s, > 0); wavelength: lambda (m, > 0); arrays broadcast together (NumPy rules), e.g.
    `w1(s, v[:, None], lam[None, :])` for a grid. Re(W1) < 0 means growth.

    Example:

    ```python
    import numpy as np
    import jaxcorr as jc

    system = jc.load_preset("afferrante2009")
    v = np.array([20.0, 40.0])  # speeds (m/s)
    lam = np.linspace(0.03, 0.1, 8)  # wavelengths (m)
    w = jc.w1(system, v[:, None], lam[None, :])  # (2, 8) complex, W
    print(w.real.min())  # < 0: some wavelength grows
    ```
    """
    check_positive("speed", speed, "m/s")
    check_positive("wavelength", wavelength, "m")
    if not isinstance(speed, jax.core.Tracer) and not isinstance(wavelength, jax.core.Tracer):
        check_frequencies(system.track, 2 * np.pi * np.asarray(speed, float) / np.asarray(wavelength, float))
        check_wavelengths(system, wavelength)
    return response(system, jnp.asarray(speed), jnp.asarray(wavelength)).w1


def re_w1(system, speed, wavelength):
    """Re(W1) (W), the growth indicator (negative = growth); broadcasts like [`w1`][jaxcorr.growth.w1].

    Example:

    ```python
    import jaxcorr as jc

    system = jc.load_preset("afferrante2009")
    print(jc.re_w1(system, 30.0, 0.065))  # W; negative: this ripple grows
    ```
    """
    return jnp.real(w1(system, speed, wavelength))


@dataclasses.dataclass(frozen=True)
class GrowthMap:
    """A speed–wavelength map of Re(W1) (a registered pytree: every field is data).

    speeds (n_s,) m/s; wavelengths (n_l,) m; re_w1 (n_s, n_l) W; min_re_w1 (n_s,) W, the minimum over
    wavelength at each speed, refined below the grid spacing; dominant_wavelength (n_s,) m, `λ*`;
    dominant_frequency (n_s,) Hz, `f* = V / λ*`.
    """

    speeds: Any
    wavelengths: Any
    re_w1: Any
    min_re_w1: Any
    dominant_wavelength: Any
    dominant_frequency: Any


jax.tree_util.register_dataclass(
    GrowthMap,
    data_fields=["speeds", "wavelengths", "re_w1", "min_re_w1", "dominant_wavelength", "dominant_frequency"],
    meta_fields=[],
)


def _array(values):
    """A JAX or NumPy array as it is (tracers included); anything else (a list) as a NumPy array."""
    return values if isinstance(values, (jax.Array, np.ndarray)) else np.asarray(values)


def _concrete(*arrays):
    return not any(isinstance(a, jax.core.Tracer) for a in arrays)


def growth_map(system, speeds, wavelengths):
    """Re(W1) on the grid speeds x wavelengths, with per-speed minimum, `λ*` and `f*`.

    speeds (n_s,) m/s; wavelengths (n_l,) m, strictly increasing, n_l >= 3. Compiles once per (shapes,
    dtypes, model options) and is differentiable: the minimum by the envelope theorem, `λ*` by the
    implicit-function theorem (`jaxcorr._worst`). Returns a [`GrowthMap`][jaxcorr.growth.GrowthMap].

    Example:

    ```python
    import numpy as np
    import jaxcorr as jc

    system = jc.load_preset("afferrante2009")
    m = jc.growth_map(system, np.linspace(10.0, 60.0, 6), np.linspace(0.02, 0.2, 91))
    print(m.dominant_frequency)  # f* (Hz) per speed: 442 Hz at 10 m/s ... 474 Hz at 60 m/s
    ```
    """
    check_grid(speeds, wavelengths)
    if _concrete(speeds, wavelengths):
        check_frequencies(system.track, grid_frequencies(speeds, wavelengths))
        check_wavelengths(system, wavelengths)
    # host arrays go to the compiled stages as they are (the stages' own transfer is ~10x cheaper than
    # jnp.asarray's), and the map's axes come back from summarise as device arrays
    speeds, wavelengths = _array(speeds), _array(wavelengths)
    # two compiled stages, not one: fused into one program, XLA merges the row reductions into the
    # grid loops and the map runs ~2x slower on CPU
    table = grid_receptance_table(system, speeds, wavelengths)
    re_t = grid(system, speeds, wavelengths, table)
    re, mins, lam_star, f_star, speeds, wavelengths = summarise(system, speeds, wavelengths, re_t, table)
    return GrowthMap(
        speeds=speeds,
        wavelengths=wavelengths,
        re_w1=re,
        min_re_w1=mins,
        dominant_wavelength=lam_star,
        dominant_frequency=f_star,
    )


def worst_re_w1(system, speeds, wavelengths):
    """The worst growth, min over the map of Re(W1) (W), differentiable in `system` (and `speeds`)
    in forward and reverse mode.

    The derivative is the partial derivative at the refined minimiser (envelope theorem): it costs one
    map plus one point, not a differentiated map.

    Example:

    ```python
    import jax
    import numpy as np
    import jaxcorr as jc

    system = jc.load_preset("afferrante2009")
    speeds, lam = np.array([20.0, 40.0]), np.linspace(0.02, 0.2, 46)
    print(jc.worst_re_w1(system, speeds, lam))  # W, most negative Re(W1) of the map
    g = jax.grad(jc.worst_re_w1)(system, speeds, lam)  # a System of derivatives
    print(g.contact.tractive_ratio)  # W per unit of tau
    ```
    """
    check_grid(speeds, wavelengths)
    if _concrete(speeds, wavelengths):
        check_frequencies(system.track, grid_frequencies(speeds, wavelengths))
        check_wavelengths(system, wavelengths)
    return worst_value(system, jnp.asarray(speeds), None, jnp.asarray(wavelengths))
