"""Numerical helpers shared by every module: a gradient-safe division, a quotient whose derivative
does not square its denominator, and a fast complex reciprocal.

A plain `jnp.where(c, f(x), g(x))` evaluates both branches, and the gradient of the branch that is not
selected still flows back multiplied by zero: `0 * nan = nan`. The remedy (optax `safe_norm`, jax-md
`safe_mask`) is to mask the *input* of each branch as well as its output, so both branches are always
evaluated at a harmless point; `safe_div` does that for division, and the branch splits in
[`jaxcorr.bessel`][jaxcorr.bessel] and [`jaxcorr.coupling`][jaxcorr.coupling] do it by hand.
"""

import jax
import jax.numpy as jnp


def safe_div(num, den, fill=0.0):
    """`num / den` where `den != 0`, `fill` elsewhere; gradients finite in both regions."""
    nonzero = den != 0
    den_safe = jnp.where(nonzero, den, jnp.ones_like(den))
    return jnp.where(nonzero, num / den_safe, fill)


def _divide(num, den):
    """num / den, a complex den scaled first by the larger modulus of its parts: compiled XLA may divide
    complex numbers as num conj(den) / |den|^2, which overflows to 0 or inf for |den| > 1e154."""
    if not jnp.iscomplexobj(den):
        return num / den
    scale = 1 / jnp.maximum(jnp.abs(jnp.real(den)), jnp.abs(jnp.imag(den)))
    return (num * scale) / (den * scale)


@jax.custom_jvp
def ratio(num, den):
    """`num / den` for quantities of any size whose quotient is representable (down to exp(+-700)):
    the division is scaled (see `_divide`), and the derivative is `(d num - ratio d den) / den`, not
    `d num / den - num d den / den^2`, whose `den^2` overflows or underflows there (inf * 0 = NaN)."""
    return _divide(num, den)


@ratio.defjvp
def _ratio_jvp(primals, tangents):
    num, den = primals
    d_num, d_den = tangents
    r = _divide(num, den)
    return r, _divide(d_num - r * d_den, den)


def reciprocal(z):
    """1/z for complex z by conj(z)/|z|^2: one real division instead of XLA's scaled complex division
    (about 3x faster on a map). The real and imaginary parts are scaled by the real 1/|z|^2 and joined by
    `lax.complex`: written (a - ib) / |z|^2, JAX promotes |z|^2 to complex and XLA divides as for any
    complex denominator, no faster than 1/z itself. Callers pass normalised, O(1) quantities, so |z|^2
    cannot overflow or underflow in float32 or float64."""
    a, b = jnp.real(z), jnp.imag(z)
    r = 1 / (a * a + b * b)
    return jax.lax.complex(a * r, -b * r)
