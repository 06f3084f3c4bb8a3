"""Bessel functions of the first kind J0 and J1 in pure JAX, with `jax.custom_jvp` derivative rules.

`jax.scipy.special` has no J0/J1 (its `bessel_jn` is deprecated and unstable), and the transient
contact functions of Afferrante & Ciavarella (2009, eqs 9, 11, 21, 22) need them, differentiable, on the
whole positive axis. The implementation is our own (coefficients from `tools/bessel_fit.py` in the
repository):

* `|x| <= 8`: Chebyshev series in `(x/8)**2` for `J0(x)` and `J1(x)/x` (both even and entire,
  so the series converge geometrically and their coefficients stay below 0.4, which keeps float32
  rounding small; J1 = x (J1/x) is exactly odd). At x = 0 the values 1 and 1/2 of the two series are
  set exactly, so J0(0) = 1, J1(0) = 0, J1'(0) = 1/2 hold to the bit;
* `|x| > 8`: the Hankel form `J_nu = sqrt(2/(pi x)) (P_nu cos chi - Q_nu sin chi)` with `P_nu` and
  `x Q_nu` as Chebyshev series in `(8/x)**2`. `cos chi` and `sin chi` are formed from `cos x`
  and `sin x` so that no rounding of `x - pi/4` enters.

Accuracy (tests/test_bessel.py against SciPy): absolute error below 1e-15 in float64 on [0, 60] and
beyond, below 1e-6 in float32. Derivatives: `J0' = -J1`, `J1' = J0 - J1/x` with `J1/x` taken from
the even series near 0, so `J1'(0) = 1/2` exactly and every order of derivative is finite at 0.
"""

import jax
import jax.numpy as jnp
import numpy as np

from . import _bessel_coeffs as _c

_SQRT_2_OVER_PI = 0.7978845608028654
_INV_SQRT2 = 0.7071067811865476


def _clenshaw(coeffs, t):
    """Evaluate `sum_k coeffs[k] T_k(t)` (Chebyshev, first kind) for `t` in [-1, 1]."""
    b1 = jnp.zeros_like(t)
    b2 = jnp.zeros_like(t)
    t2 = 2 * t
    for c in reversed(coeffs[1:]):
        b1, b2 = c + t2 * b1 - b2, b1
    return coeffs[0] + t * b1 - b2


def _hankel(p_coeffs, q_coeffs, ax, cos_chi, sin_chi):
    """`sqrt(2/(pi x)) (P cos chi - Q sin chi)` for `x > 8` from the fitted P and x Q / 8."""
    t = 2 * (_c.X_SPLIT / ax) ** 2 - 1
    p = _clenshaw(p_coeffs, t)
    q = _clenshaw(q_coeffs, t) * (_c.X_SPLIT / ax)
    return _SQRT_2_OVER_PI / jnp.sqrt(ax) * (p * cos_chi - q * sin_chi)


def _as_float(x):
    x = jnp.asarray(x)
    if not jnp.issubdtype(x.dtype, jnp.floating):
        x = x.astype(jnp.result_type(float))
    return x


_J1X_DERIV = tuple(float(c) for c in np.polynomial.chebyshev.chebder(np.array(_c.J1X_SMALL)))


def _small(x):
    t = 2 * (x / _c.X_SPLIT) ** 2 - 1
    zero = x == 0
    return (jnp.where(zero, 1.0, _clenshaw(_c.J0_SMALL, t)), jnp.where(zero, 0.5, _clenshaw(_c.J1X_SMALL, t)))


def _large(ax):
    c, s = jnp.cos(ax), jnp.sin(ax)
    # chi0 = x - pi/4:   cos = (c + s)/sqrt2, sin = (s - c)/sqrt2
    # chi1 = x - 3pi/4:  cos = (s - c)/sqrt2, sin = -(s + c)/sqrt2
    cp, cm = (c + s) * _INV_SQRT2, (s - c) * _INV_SQRT2
    j0 = _hankel(_c.P0_LARGE, _c.Q0_LARGE, ax, cp, cm)
    j1 = _hankel(_c.P1_LARGE, _c.Q1_LARGE, ax, cm, -cp)
    return j0, j1 / ax


def _split(x):
    """(small?, x for the series branch, |x| for the Hankel branch): both branches always see valid
    inputs, so neither produces NaN values or gradients (see jaxcorr._numerics). The series branch
    keeps the sign of x: it depends on `x**2` only, and autodiff through abs() would lose the even
    derivatives at 0."""
    ax = jnp.abs(x)
    small = ax <= _c.X_SPLIT
    return small, jnp.where(small, x, 0.0), jnp.where(small, 2 * _c.X_SPLIT, ax)


def _d_j1_over_x(x, j0, j1x):
    """d/dx (J1(x)/x) = -J2(x)/x: from the differentiated series near 0 (no cancellation), from
    (J0 - 2 J1/x)/x beyond the split, with j0 = J0(x) and j1x = J1(x)/x as `_bessel` returned them
    (beyond the split they are the Hankel branch at |x|; below it the second branch is discarded and
    only has to stay finite). Plain JAX, so it is itself differentiable."""
    small, x_s, a_l = _split(x)
    # d/dx S(t), t = 2 (x/8)^2 - 1: S'(t) * 4 x / 64
    t = 2 * (x_s / _c.X_SPLIT) ** 2 - 1
    ds = _clenshaw(_J1X_DERIV, t) * 4 * x_s / _c.X_SPLIT**2
    dl = jnp.sign(x) * (j0 - 2 * j1x) / a_l
    return jnp.where(small, ds, dl)


@jax.custom_jvp
def _bessel(x):
    """(J0(x), J1(x), J1(x)/x), evaluated together so they share the branch work."""
    small, x_s, a_l = _split(x)
    j0_s, j1x_s = _small(x_s)
    j0_l, j1x_l = _large(a_l)
    j0 = jnp.where(small, j0_s, j0_l)
    j1x = jnp.where(small, j1x_s, j1x_l)
    return j0, x * j1x, j1x


@_bessel.defjvp
def _bessel_jvp(primals, tangents):
    (x,), (t,) = primals, tangents
    j0, j1, j1x = _bessel(x)
    return (j0, j1, j1x), (-j1 * t, (j0 - j1x) * t, _d_j1_over_x(x, j0, j1x) * t)


@jax.jit
def j0(x):
    """Bessel function of the first kind of order 0, elementwise. Even in x; `J0(0) = 1`.

    x: real array (any shape, dimensionless); the result (-) has its shape and floating dtype.

    Example:

    ```python
    import numpy as np
    import jaxcorr as jc

    x = np.linspace(0.0, 10.0, 5)
    print(jc.j0(x))  # 1 at x = 0, first zero near x = 2.405
    ```
    """
    return _bessel(_as_float(x))[0]


@jax.jit
def j1(x):
    """Bessel function of the first kind of order 1, elementwise. Odd in x; `J1(0) = 0`, `J1'(0) = 1/2`.

    x: real array (any shape, dimensionless); the result (-) has its shape and floating dtype.

    Example:

    ```python
    import numpy as np
    import jaxcorr as jc

    print(jc.j1(np.array([0.0, 1.8412])))  # 0, then the maximum 0.5819 of J1
    ```
    """
    return _bessel(_as_float(x))[1]


@jax.jit
def j1_over_x(x):
    """`J1(x)/x`, equal to 1/2 at x = 0; smooth and differentiable to every order everywhere."""
    return _bessel(_as_float(x))[2]


@jax.jit
def j0_j1(x):
    """`(J0(x), J1(x))` from one evaluation (cheaper than calling both)."""
    out = _bessel(_as_float(x))
    return out[0], out[1]
