"""Numerical helpers shared by every module: a gradient-safe division and a fast complex reciprocal.

A plain ``jnp.where(c, f(x), g(x))`` evaluates both branches, and the gradient of the branch that is not
selected still flows back multiplied by zero: ``0 * nan = nan``. The remedy (optax ``safe_norm``, jax-md
``safe_mask``) is to mask the *input* of each branch as well as its output, so both branches are always
evaluated at a harmless point; :func:`safe_div` does that for division, and the branch splits in
:mod:`jaxcorr.bessel` and :mod:`jaxcorr.coupling` do it by hand.
"""

import jax
import jax.numpy as jnp


def safe_div(num, den, fill=0.0):
    """``num / den`` where ``den != 0``, ``fill`` elsewhere; gradients finite in both regions."""
    nonzero = den != 0
    den_safe = jnp.where(nonzero, den, jnp.ones_like(den))
    return jnp.where(nonzero, num / den_safe, fill)


def reciprocal(z):
    """1/z for complex z by conj(z)/|z|^2: one real division instead of XLA's scaled complex division
    (about 3x faster on a map). The real and imaginary parts are scaled by the real 1/|z|^2 and joined by
    `lax.complex`: written (a - ib) / |z|^2, JAX promotes |z|^2 to complex and XLA divides as for any
    complex denominator, no faster than 1/z itself. Callers pass normalised, O(1) quantities, so |z|^2
    cannot overflow or underflow in float32 or float64."""
    a, b = jnp.real(z), jnp.imag(z)
    r = 1 / (a * a + b * b)
    return jax.lax.complex(a * r, -b * r)
