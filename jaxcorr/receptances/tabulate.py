"""Receptances on a map grid through a dense log-frequency table.

A speed x wavelength map asks for the receptance at n_s x n_l distinct frequencies. For track models
whose receptance is costly per frequency (the discrete track: about ten complex exponentials, square
roots and divisions), it is evaluated instead at `N_TABLE` log-spaced frequencies spanning the map,
with its exact derivative d H / d ln(omega) (forward mode), and interpolated by cubic Hermite
polynomials in ln(omega). The error is of order (Delta ln omega)^4 H''''/384. With 4097 nodes over the
50-3000 Hz of a typical map it is largest at the pinned-pinned resonance of the BR track (rail loss
factor 0.01): 2.5e-5 relative at the mid-span peak, 5e-7 above a sleeper, 6e-8 and 4e-9 more than
20 Hz from it, 1e-10 more than 100 Hz from it (tests/test_tabulate.py). The table is built by its
own compiled stage before the map (fused into one program, XLA recomputed the table at every grid
point: 30x slower); gradients with respect to every track parameter flow through it. Point
evaluations (`jaxcorr.w1`, the refined minima) stay exact.
"""

import jax
import jax.numpy as jnp

N_TABLE = 4097


def hermite_table(fun, omega_min, omega_max, n=N_TABLE):
    """Nodes y_k = ln omega_k (uniform), values H(omega_k) and slopes dH/dy at the nodes."""
    y = jnp.linspace(jnp.log(omega_min), jnp.log(omega_max), n)
    omega = jnp.exp(y)
    values, slopes = jax.jvp(fun, (omega,), (omega,))
    return y, values, slopes


def hermite_interpolate(table, omega):
    """Cubic Hermite interpolation of a [`hermite_table`][jaxcorr.receptances.tabulate.hermite_table] at
    `omega` (inside the table range): of omega's shape, or a tuple of such for a table of a tuple of
    receptances."""
    y, values, slopes = table
    n = y.shape[0]
    step = (y[-1] - y[0]) / (n - 1)
    s = (jnp.log(omega) - y[0]) / step
    k = jnp.clip(jnp.floor(s).astype(jnp.int32), 0, n - 2)
    t = s - k
    t2, t3 = t * t, t * t * t
    h00 = 2 * t3 - 3 * t2 + 1
    h10 = t3 - 2 * t2 + t
    h01 = -2 * t3 + 3 * t2
    h11 = t3 - t2
    if isinstance(values, tuple):  # several receptances (the surface one's entries): the same weights
        return tuple(
            h00 * v[k] + h10 * step * d[k] + h01 * v[k + 1] + h11 * step * d[k + 1]
            for v, d in zip(values, slopes, strict=True)
        )
    return h00 * values[k] + h10 * step * slopes[k] + h01 * values[k + 1] + h11 * step * slopes[k + 1]
