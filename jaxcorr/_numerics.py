"""Numerical helpers shared by every module: safe division and a gradient-safe ``where``.

A plain ``jnp.where(c, f(x), g(x))`` evaluates both branches, and the gradient of the branch that is not
selected still flows back multiplied by zero: ``0 * nan = nan``. The remedy (optax ``safe_norm``, jax-md
``safe_mask``) is to mask the *input* of each branch as well as its output, so both branches are always
evaluated at a harmless point.
"""

import jax.numpy as jnp


def safe_where(cond, x, safe_value, fun_true, fun_false):
    """``fun_true(x)`` where ``cond`` else ``fun_false(x)``, with gradients that are NaN-free.

    Each function is evaluated only on inputs for which it is valid: ``fun_true`` sees ``x`` where
    ``cond`` holds and ``safe_value`` elsewhere; ``fun_false`` the opposite.
    """
    x_true = jnp.where(cond, x, safe_value)
    x_false = jnp.where(cond, safe_value, x)
    return jnp.where(cond, fun_true(x_true), fun_false(x_false))


def safe_div(num, den, fill=0.0):
    """``num / den`` where ``den != 0``, ``fill`` elsewhere; gradients finite in both regions."""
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
