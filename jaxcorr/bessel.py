"""Bessel functions of the first kind J0 and J1 in pure JAX, with ``jax.custom_jvp`` derivative rules.

``jax.scipy.special`` has no J0/J1 (its ``bessel_jn`` is deprecated and unstable), and the transient
contact functions of Afferrante & Ciavarella (2009, eqs 9, 11, 21, 22) need them, differentiable, on the
whole positive axis. The implementation is our own (coefficients from :mod:`jaxcorr._bessel_fit`):

* ``|x| <= 8``: Chebyshev series in ``(x/8)**2`` for ``J0(x)`` and ``J1(x)/x`` (both even and entire, so
  the series converge geometrically and J1 is exactly odd and exactly zero at 0);
* ``|x| > 8``: the Hankel form ``J_nu = sqrt(2/(pi x)) (P_nu cos chi - Q_nu sin chi)`` with ``P_nu`` and
  ``x Q_nu`` as Chebyshev series in ``(8/x)**2``. ``cos chi`` and ``sin chi`` are formed from ``cos x``
  and ``sin x`` so that no rounding of ``x - pi/4`` enters.

Accuracy (tests/test_bessel.py against SciPy): absolute error below 1e-15 in float64 on [0, 60] and
beyond, below 1e-6 in float32. Derivatives: ``J0' = -J1``, ``J1' = J0 - J1/x`` with ``J1/x`` taken from
the even series near 0, so ``J1'(0) = 1/2`` exactly and every order of derivative is finite at 0.
"""

import jax
import jax.numpy as jnp

from . import _bessel_coeffs as _c
from ._numerics import safe_where

_SQRT_2_OVER_PI = 0.7978845608028654
_INV_SQRT2 = 0.7071067811865476


def _clenshaw(coeffs, t):
    """Evaluate ``sum_k coeffs[k] T_k(t)`` (Chebyshev, first kind) for ``t`` in [-1, 1]."""
    b1 = jnp.zeros_like(t)
    b2 = jnp.zeros_like(t)
    t2 = 2 * t
    for c in reversed(coeffs[1:]):
        b1, b2 = c + t2 * b1 - b2, b1
    return coeffs[0] + t * b1 - b2


def _small_t(ax):
    return 2 * (ax / _c.X_SPLIT) ** 2 - 1


def _hankel(p_coeffs, q_coeffs, ax, cos_chi, sin_chi):
    """``sqrt(2/(pi x)) (P cos chi - Q sin chi)`` for ``x > 8`` from the fitted P and x Q / 8."""
    t = 2 * (_c.X_SPLIT / ax) ** 2 - 1
    p = _clenshaw(p_coeffs, t)
    q = _clenshaw(q_coeffs, t) * (_c.X_SPLIT / ax)
    return _SQRT_2_OVER_PI / jnp.sqrt(ax) * (p * cos_chi - q * sin_chi)


def _j0_large(ax):
    c, s = jnp.cos(ax), jnp.sin(ax)
    # chi = x - pi/4: cos chi = (c + s)/sqrt2, sin chi = (s - c)/sqrt2
    return _hankel(_c.P0_LARGE, _c.Q0_LARGE, ax, (c + s) * _INV_SQRT2, (s - c) * _INV_SQRT2)


def _j1_large(ax):
    c, s = jnp.cos(ax), jnp.sin(ax)
    # chi = x - 3 pi/4: cos chi = (s - c)/sqrt2, sin chi = -(s + c)/sqrt2
    return _hankel(_c.P1_LARGE, _c.Q1_LARGE, ax, (s - c) * _INV_SQRT2, -(s + c) * _INV_SQRT2)


def _as_float(x):
    x = jnp.asarray(x)
    if not jnp.issubdtype(x.dtype, jnp.floating):
        x = x.astype(jnp.result_type(float))
    return x


def _j0_impl(x):
    ax = jnp.abs(x)
    small = ax <= _c.X_SPLIT
    return safe_where(small, ax, jnp.asarray(_c.X_SPLIT, ax.dtype) * 2,
                      lambda a: _clenshaw(_c.J0_SMALL, _small_t(a)), _j0_large)


def j1_over_x(x):
    """``J1(x)/x``, equal to 1/2 at x = 0; smooth and differentiable to every order everywhere."""
    x = _as_float(x)
    ax = jnp.abs(x)
    small = ax <= _c.X_SPLIT
    return safe_where(small, ax, jnp.asarray(_c.X_SPLIT, ax.dtype) * 2,
                      lambda a: _clenshaw(_c.J1X_SMALL, _small_t(a)), lambda a: j1(a) / a)


def _j1_impl(x):
    ax = jnp.abs(x)
    small = ax <= _c.X_SPLIT
    mag = safe_where(small, ax, jnp.asarray(_c.X_SPLIT, ax.dtype) * 2,
                     lambda a: a * _clenshaw(_c.J1X_SMALL, _small_t(a)), _j1_large)
    return jnp.where(x < 0, -mag, mag)


@jax.custom_jvp
def _j0(x):
    return _j0_impl(x)


@_j0.defjvp
def _j0_jvp(primals, tangents):
    (x,), (t,) = primals, tangents
    return _j0(x), -_j1(x) * t


@jax.custom_jvp
def _j1(x):
    return _j1_impl(x)


@_j1.defjvp
def _j1_jvp(primals, tangents):
    (x,), (t,) = primals, tangents
    return _j1(x), (_j0(x) - j1_over_x(x)) * t


def j0(x):
    """Bessel function of the first kind of order 0, elementwise. Even in x; ``J0(0) = 1``.

    x: real array (any shape); the result has its shape and floating dtype.
    """
    return _j0(_as_float(x))


def j1(x):
    """Bessel function of the first kind of order 1, elementwise. Odd in x; ``J1(0) = 0``, ``J1'(0) = 1/2``.

    x: real array (any shape); the result has its shape and floating dtype.
    """
    return _j1(_as_float(x))
