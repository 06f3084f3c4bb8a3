"""Measured track receptance: a table (frequency in Hz, Re H, Im H in m/N) read from CSV and
interpolated smoothly in log-frequency (piecewise cubic Hermite with centred-difference slopes, C1).

Outside the measured range there is no data: the public entry points (`jaxcorr.w1`,
`jaxcorr.growth_map`, [`check_range`][jaxcorr.receptances.measured_data.check_range]) refuse such frequencies
with a ValueError before computing; inside compiled code the table is clamped to its end values, so nothing
turns into NaN.
"""

import jax
import jax.numpy as jnp
import numpy as np

from .._csvread import read_rows


def read_csv(path):
    """Read a receptance CSV: three numeric columns f_hz, re_m_per_N, im_m_per_N; an optional header
    row; at least 4 rows; frequencies > 0 and strictly increasing. Returns three float tuples."""
    data = read_rows(path, 3, "three", "frequency Hz, Re H, Im H in m/N", "measured receptance")
    if data.shape[0] < 4:
        raise ValueError(f"{path}: needs at least 4 rows of (frequency Hz, Re H, Im H), got {data.shape[0]}")
    f = data[:, 0]
    if not np.all(np.isfinite(data)) or np.any(f <= 0) or np.any(np.diff(f) <= 0):
        raise ValueError(
            f"{path}: frequencies must be finite, > 0 and strictly increasing, and every value finite"
        )
    return tuple(f), tuple(data[:, 1]), tuple(data[:, 2])


def check_range(track, omega):
    """ValueError if concrete frequencies `omega` (rad/s) fall outside the measured range."""
    f = np.asarray(omega, dtype=float) / (2 * np.pi)
    lo, hi = track.frequencies_hz[0], track.frequencies_hz[-1]
    if isinstance(lo, jax.core.Tracer) or isinstance(hi, jax.core.Tracer):
        return  # a traced table (grad or vmap over the whole system): clamped inside, no NaN
    if np.any(f < lo * (1 - 1e-12)) or np.any(f > hi * (1 + 1e-12)):
        raise ValueError(
            f"frequencies {f.min():.4g}-{f.max():.4g} Hz fall outside the measured "
            f"receptance range {lo:.4g}-{hi:.4g} Hz (track.frequencies_hz)"
        )


def measured(track, omega, x=0.0):
    """Interpolated measured point receptance (m/N). Only the point receptance (x = 0) is measured."""
    if not (isinstance(x, (int, float)) and x == 0):
        raise ValueError("a measured receptance is a point receptance: x must be 0")
    y = jnp.log(jnp.asarray(track.frequencies_hz))
    h = jnp.asarray(track.real_part) + 1j * jnp.asarray(track.imag_part)
    # centred-difference slopes in ln f (one-sided at the ends)
    dy = jnp.diff(y)
    dh = jnp.diff(h) / dy
    slopes = jnp.concatenate([dh[:1], (dh[1:] * dy[:-1] + dh[:-1] * dy[1:]) / (dy[1:] + dy[:-1]), dh[-1:]])
    q = jnp.clip(jnp.log(jnp.asarray(omega) / (2 * jnp.pi)), y[0], y[-1])
    k = jnp.clip(jnp.searchsorted(y, q, side="right") - 1, 0, y.shape[0] - 2)
    step = dy[k]
    t = (q - y[k]) / step
    t2, t3 = t * t, t * t * t
    return (
        (2 * t3 - 3 * t2 + 1) * h[k]
        + (t3 - 2 * t2 + t) * step * slopes[k]
        + (-2 * t3 + 3 * t2) * h[k + 1]
        + (t3 - t2) * step * slopes[k + 1]
    )
