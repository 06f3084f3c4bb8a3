"""Numerical helpers shared by every module: a gradient-safe division and a fast complex reciprocal.

A plain `jnp.where(c, f(x), g(x))` evaluates both branches, and the gradient of the branch that is not
selected still flows back multiplied by zero: `0 * nan = nan`. The remedy (optax `safe_norm`, jax-md
`safe_mask`) is to mask the *input* of each branch as well as its output, so both branches are always
evaluated at a harmless point; `safe_div` does that for division, and the branch splits in
[`jaxcorr.bessel`][jaxcorr.bessel] and [`jaxcorr.coupling`][jaxcorr.coupling] do it by hand.
"""

import jax.numpy as jnp


def safe_div(num, den, fill=0.0):
    """`num / den` where `den != 0`, `fill` elsewhere; gradients finite in both regions."""
    nonzero = den != 0
    den_safe = jnp.where(nonzero, den, jnp.ones_like(den))
    return jnp.where(nonzero, num / den_safe, fill)


def reciprocal(z):
    """1/z for complex z by conj(z)/|z|^2: one real division instead of XLA's scaled complex division
    (about 4x faster on a map). Callers pass normalised, O(1) quantities, so |z|^2 cannot overflow or
    underflow in float32 or float64."""
    a, b = jnp.real(z), jnp.imag(z)
    d = a * a + b * b
    return (a - 1j * b) / d
