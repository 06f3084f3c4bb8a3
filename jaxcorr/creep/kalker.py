"""Kalker's linear creep coefficients C11, C22, C23, C33 as smooth, differentiable functions of a/b and ν.

Kalker's linear (full-adhesion) theory of steady rolling of two elastically similar bodies with an
elliptical Hertzian contact of semi-axes a (rolling direction) and b (lateral) gives the creep forces

    Fx = -G a b C11 ξ,    Fy = -G a b (C22 η + sqrt(ab) C23 φ),    Mz = -G (ab)^(3/2) (-C23 η + sqrt(ab) C33 φ)

for longitudinal creepage ξ, lateral creepage η and spin φ [1/m] (Kalker's sign convention; the
coefficients themselves are positive). G is the combined shear modulus [Pa].

Sources of the numbers
----------------------
J.J. Kalker, "On the rolling contact of two elastic bodies in the presence of dry friction", PhD thesis,
Delft University of Technology, 1967; reprinted as Table E.3 of J.J. Kalker, "Three-dimensional elastic
bodies in rolling contact", Kluwer (Solid Mechanics and its Applications 2), 1990. The table gives the
coefficients at ν = 0, 0.25, 0.5 for a/b = 0.1, 0.2, ..., 1 and b/a = 0.9, ..., 0.1 (19 shapes).
The C11, C22, C23 columns were checked entry by entry against one independent digital reproduction of
Table E.3 (the open-source rolling-contact program CONTACT by E.A.H. Vollebregt and J.J. Kalker); all
agree, except that the two copies of the table in its sources differ at C23(a/b = 0.8, ν = 0.25), 1.15
against 1.25: 1.25 is used, the value that fits its neighbours along a/b and ν. C33 is not in that
reproduction; it was checked against Kalker's closed-form limit for a/b -> 0 (below) and for smoothness of
the table itself, so it rests on the printed table alone.

Kalker's (1967) closed-form limits for slender ellipses (the same forms are used by CONTACT), with g the
small axis ratio:

    a/b = g -> 0:  C11 = π²/(4(1-ν)),  C22 = π²/4,  C23 = π sqrt(g) (1 + ν(ln(16/g) - 5)) / (3(1-ν)),
                   C33 = π²/(16(1-ν) g)
    b/a = g -> 0:  Λ = ln(16/g²),
                   C11 = 2π/((Λ-2ν) g) (1 + (3 - ln 4)/(Λ-2ν)),
                   C22 = 2π/g (1 + (1-ν)(3 - ln 4)/((1-ν)Λ + 2ν)) / ((1-ν)Λ + 2ν),
                   C23 = 2π / (3 g^(3/2) ((1-ν)Λ - 2 + 4ν))

The a/b -> 0 forms for C11, C22 and C33 also follow from a strip-by-strip two-dimensional (Carter) solution
of the wide ellipse; see docs/kalker.md. No closed form for C33 as b/a -> 0 is used: there ln C33 is
continued along its tangent in ln(a/b) (log-log linear) from the last node.

Interpolation
-------------
- In the shape: x = ln(a/b) spans [ln 0.1, ln 10] with the 19 nodes; ln C is interpolated by a cubic
  spline in x for each coefficient and each tabulated ν (C2 in x, exact at the nodes; the end curvature
  is that of the parabola through the three end nodes).
- In ν: quadratic (Lagrange) interpolation through ν = 0, 0.25, 0.5 of 1/C for C11, C22, C23 (exact for
  the 1/(1-ν) and (Λ - 2ν)-type ν-dependences of the limits above) and of ln C for C33 (1/C would turn
  the table's monotone decrease in ν at b/a = 0.1 into a bump). Exact at the table's ν nodes.
- Beyond the last node on either side: ln C = ln A(x, ν) + exp(±3t) (δ0 + β t + γ t²), where A is the
  closed-form limit at the actual ν, t = x - x_end the distance in x = ln(a/b) from the end node (so the
  departure decays like (g/0.1)^3 times powers of ln g), and δ0, β, γ match value, slope and curvature of
  the interpolant at the end node: C2 across the node, and (at the tabulated ν) no overshoot past the
  limit; at intermediate ν the departure from monotone stays below 0.1 %, under the table's precision.

The result is smooth in both arguments, works under jit/vmap/grad, keeps the input float dtype
(float32 or float64), and is NaN-free for every a/b in (0, inf) and ν in [0, 0.5].

`creepage_flexibilities` gives the three flexibilities of Kalker's simplified theory (FASTSIM):
J.J. Kalker, "A fast algorithm for the simplified theory of rolling contact", Vehicle System Dynamics 11
(1982) 1-13: L1 = 8a/(3 C11 G), L2 = 8a/(3 C22 G), L3 = π a sqrt(a/b)/(4 C23 G) [m/Pa]. They are the
values for which the simplified theory without slip reproduces the linear theory's Fx(ξ), Fy(η), Fy(φ).
"""

from __future__ import annotations

import math

import jax
import jax.numpy as jnp
import numpy as np
from jax.typing import ArrayLike

__all__ = ["TABLE", "TABLE_NU", "TABLE_RATIO", "creepage_flexibilities", "kalker_coefficients"]

#: Poisson ratios of the table columns.
TABLE_NU = (0.0, 0.25, 0.5)
#: a/b of the 19 table rows: a/b = 0.1 ... 1 then b/a = 0.9 ... 0.1.
TABLE_RATIO = np.concatenate([np.arange(1, 11) / 10.0, 10.0 / np.arange(9, 0, -1)])

# Kalker (1990) Table E.3, rows in the order of TABLE_RATIO, columns ν = 0, 0.25, 0.5.
_C11 = [
    [2.51, 3.31, 4.85],
    [2.59, 3.37, 4.81],
    [2.68, 3.44, 4.80],
    [2.78, 3.53, 4.82],
    [2.88, 3.62, 4.83],
    [2.98, 3.72, 4.91],
    [3.09, 3.81, 4.97],
    [3.19, 3.91, 5.05],
    [3.29, 4.01, 5.12],
    [3.40, 4.12, 5.20],
    [3.51, 4.22, 5.30],
    [3.65, 4.36, 5.42],
    [3.82, 4.54, 5.58],
    [4.06, 4.78, 5.80],
    [4.37, 5.10, 6.11],
    [4.84, 5.57, 6.57],
    [5.57, 6.34, 7.34],
    [6.96, 7.78, 8.82],
    [10.7, 11.7, 12.9],
]
_C22 = [
    [2.51, 2.52, 2.53],
    [2.59, 2.63, 2.66],
    [2.68, 2.75, 2.81],
    [2.78, 2.88, 2.98],
    [2.88, 3.01, 3.14],
    [2.98, 3.14, 3.31],
    [3.09, 3.28, 3.48],
    [3.19, 3.41, 3.65],
    [3.29, 3.54, 3.82],
    [3.40, 3.67, 3.98],
    [3.51, 3.81, 4.16],
    [3.65, 3.99, 4.39],
    [3.82, 4.21, 4.67],
    [4.06, 4.50, 5.04],
    [4.37, 4.90, 5.56],
    [4.84, 5.48, 6.31],
    [5.57, 6.40, 7.51],
    [6.96, 8.14, 9.79],
    [10.7, 12.8, 16.0],
]
_C23 = [
    [0.334, 0.473, 0.731],
    [0.483, 0.603, 0.809],
    [0.607, 0.715, 0.889],
    [0.720, 0.823, 0.977],
    [0.827, 0.929, 1.07],
    [0.930, 1.03, 1.18],
    [1.03, 1.14, 1.29],
    [1.13, 1.25, 1.40],
    [1.23, 1.36, 1.51],
    [1.33, 1.47, 1.63],
    [1.44, 1.59, 1.77],
    [1.58, 1.75, 1.94],
    [1.76, 1.95, 2.18],
    [2.01, 2.23, 2.50],
    [2.35, 2.62, 2.96],
    [2.88, 3.24, 3.70],
    [3.79, 4.32, 5.01],
    [5.72, 6.63, 7.89],
    [12.2, 14.6, 18.0],
]
_C33 = [
    [6.42, 8.28, 11.7],
    [3.46, 4.27, 5.66],
    [2.49, 2.96, 3.72],
    [2.02, 2.32, 2.77],
    [1.74, 1.93, 2.22],
    [1.56, 1.68, 1.86],
    [1.43, 1.50, 1.60],
    [1.34, 1.37, 1.42],
    [1.27, 1.27, 1.27],
    [1.21, 1.19, 1.16],
    [1.16, 1.11, 1.06],
    [1.10, 1.04, 0.954],
    [1.05, 0.965, 0.852],
    [1.01, 0.892, 0.751],
    [0.958, 0.819, 0.650],
    [0.912, 0.747, 0.549],
    [0.868, 0.674, 0.446],
    [0.828, 0.601, 0.341],
    [0.795, 0.526, 0.228],
]
#: The table as an array of shape (4, 19, 3): coefficient (C11, C22, C23, C33), row, ν column.
TABLE = np.array([_C11, _C22, _C23, _C33])
TABLE.setflags(write=False)

_X = np.log(TABLE_RATIO)  # spline nodes in x = ln(a/b)
_X_LEFT, _X_RIGHT = float(_X[0]), float(_X[-1])
_DECAY = 3.0  # the table's departure from its limit decays like (g / 0.1)^3 beyond the last node
_LN4 = math.log(4.0)
_LN16 = math.log(16.0)


def _parabola_curvature(x: np.ndarray, y: np.ndarray) -> float:
    """Second derivative of the parabola through three points."""
    return 2.0 * ((y[2] - y[1]) / (x[2] - x[1]) - (y[1] - y[0]) / (x[1] - x[0])) / (x[2] - x[0])


def _spline_curvatures(x: np.ndarray, y: np.ndarray) -> np.ndarray:
    """Node second derivatives of the cubic spline through (x, y) (host-side, float64).

    End condition: the curvature at each end node is that of the parabola through the last three
    nodes, so the spline's end curvature follows the data (a natural spline's zero end curvature made
    the join to the limits overshoot).
    """
    n = len(x)
    h = np.diff(x)
    a = np.zeros((n, n))
    rhs = np.zeros(n)
    a[0, 0] = a[-1, -1] = 1.0
    rhs[0], rhs[-1] = _parabola_curvature(x[:3], y[:3]), _parabola_curvature(x[-3:], y[-3:])
    for i in range(1, n - 1):
        a[i, i - 1], a[i, i], a[i, i + 1] = h[i - 1] / 6.0, (h[i - 1] + h[i]) / 3.0, h[i] / 6.0
        rhs[i] = (y[i + 1] - y[i]) / h[i] - (y[i] - y[i - 1]) / h[i - 1]
    return np.linalg.solve(a, rhs)


_LOGC = np.log(TABLE)  # (4, 19, 3)
_M = np.apply_along_axis(lambda col: _spline_curvatures(_X, col), 1, _LOGC)  # (4, 19, 3)
_H = np.diff(_X)
# end slopes of the node splines, shape (4, 3)
_SLOPE_LEFT = (_LOGC[:, 1] - _LOGC[:, 0]) / _H[0] - _H[0] * (2.0 * _M[:, 0] + _M[:, 1]) / 6.0
_SLOPE_RIGHT = (_LOGC[:, -1] - _LOGC[:, -2]) / _H[-1] + _H[-1] * (_M[:, -2] + 2.0 * _M[:, -1]) / 6.0


def _lagrange_nu(nu: jax.Array) -> tuple:
    """Quadratic Lagrange weights for the ν nodes 0, 0.25, 0.5: three arrays of the shape of nu."""
    return ((nu - 0.25) * (nu - 0.5) / 0.125, -nu * (nu - 0.5) / 0.0625, nu * (nu - 0.25) / 0.125)


def _weigh(weights: tuple, nodes: jax.Array) -> jax.Array:
    """Σ_j w_j v_j over the ν nodes j (axis 1 of nodes, of size 3), written out as elementwise products.

    The node axis is a leading (major) axis and the states the trailing ones, so the products fuse into
    vectorised loops over the states (a reduction over a minor axis of size 3 does not vectorise).
    """
    return weights[0] * nodes[:, 0] + weights[1] * nodes[:, 1] + weights[2] * nodes[:, 2]


def _combine_nu(logc_nodes: jax.Array, weights: tuple) -> jax.Array:
    """ln C at ν from ln C at the three ν nodes (axis 1 of logc_nodes, shape (4, 3, ...)).

    C11, C22, C23: 1/C quadratic in ν (exact for their 1/(1-ν) and (Λ - 2ν)-type limits); C33: ln C
    quadratic in ν (1/C would not keep the table's monotone ν-dependence at b/a = 0.1).
    """
    recip = -jnp.log(_weigh(weights, jnp.exp(-logc_nodes[:3])))
    log = _weigh(weights, logc_nodes[3:])
    return jnp.concatenate([recip, log], axis=0)


def _spline_nodes(x: jax.Array, dtype) -> jax.Array:
    """ln C of the per-ν node splines at x (clipped to the table range); shape (4, 3, ...)."""
    nodes = jnp.asarray(_X, dtype)
    # where (not clip): at an end node the whole derivative must flow to x (clip would halve it)
    xc = jnp.where(x < nodes[0], nodes[0], jnp.where(x > nodes[-1], nodes[-1], x))
    # interval index: the count of interior nodes at or below xc (19 nodes: a compare per node, no search)
    i = jnp.sum(xc[..., None] >= nodes[1:-1], axis=-1)
    x0, x1 = nodes[i], nodes[i + 1]
    h, t0, t1 = x1 - x0, x1 - xc, xc - x0
    # tables (4, 3, 19): one gather per table picks the (4, 3) values of interval i, states trailing
    y, m = jnp.asarray(np.moveaxis(_LOGC, 1, -1), dtype), jnp.asarray(np.moveaxis(_M, 1, -1), dtype)
    y0, y1, m0, m1 = y[..., i], y[..., i + 1], m[..., i], m[..., i + 1]
    return (m0 * t0**3 + m1 * t1**3) / (6.0 * h) + (y0 / h - m0 * h / 6.0) * t0 + (y1 / h - m1 * h / 6.0) * t1


def _end_state(
    logc_end: np.ndarray, slope_end: np.ndarray, curv_end: np.ndarray, weights: tuple, ndim: int, dtype
):
    """Value, slope and curvature in x of the interpolated ln C at an end node, at the actual ν.

    For the 1/C rule, P = Σ_j w_j exp(-y_j(x)) and ln C = -ln P, y_j the node splines; for the ln C rule
    (C33) the node values, slopes and curvatures combine linearly. Each of shape (4, ...) with ndim
    trailing axes (of size 1 where ν is one scalar for all shapes).
    """
    shape = (4, 3) + (1,) * ndim
    y = np.reshape(logc_end, shape)
    m = np.reshape(slope_end, shape)
    k = np.reshape(curv_end, shape)
    e = np.exp(-y[:3])
    # the node values are constants: only the ν weights are arrays
    p = _weigh(weights, jnp.asarray(e, dtype))
    dp = _weigh(weights, jnp.asarray(-m[:3] * e, dtype))
    d2p = _weigh(weights, jnp.asarray((m[:3] ** 2 - k[:3]) * e, dtype))
    value = jnp.concatenate([-jnp.log(p), _weigh(weights, jnp.asarray(y[3:], dtype))])
    slope = jnp.concatenate([-dp / p, _weigh(weights, jnp.asarray(m[3:], dtype))])
    curvature = jnp.concatenate([-d2p / p + (dp / p) ** 2, _weigh(weights, jnp.asarray(k[3:], dtype))])
    return value, slope, curvature


def _log_limit_small_a(x: jax.Array, nu: jax.Array):
    """ln of Kalker's limits for a/b = exp(x) -> 0 (x <= ln 0.1) and their first two x-derivatives.

    Returns three arrays of shape (4, ...): value, d/dx, d²/dx².
    """
    zero = jnp.zeros_like(x + nu)
    l1mnu = jnp.log1p(-nu)
    u = 1.0 + nu * (_LN16 - x - 5.0)
    ln_pi2_4 = math.log(math.pi**2 / 4.0)
    value = [
        ln_pi2_4 - l1mnu + zero,
        ln_pi2_4 + zero,
        math.log(math.pi / 3.0) + 0.5 * x - l1mnu + jnp.log(u),
        math.log(math.pi**2 / 16.0) - l1mnu - x,
    ]
    slope = [zero, zero, 0.5 - nu / u + zero, -1.0 + zero]
    curvature = [zero, zero, -((nu / u) ** 2) + zero, zero]
    return jnp.stack(value), jnp.stack(slope), jnp.stack(curvature)


def _log_limit_small_b(x: jax.Array, nu: jax.Array, c33_tangent):
    """ln of Kalker's limits for b/a = exp(-x) -> 0 (x >= ln 10) and their first two x-derivatives.

    C33 has no closed form there and follows the tangent (value, slope) given at the end node.
    Returns three arrays of shape (4, ...): value, d/dx, d²/dx².
    """
    zero = jnp.zeros_like(x + nu)
    lam = _LN16 + 2.0 * x  # Λ = ln(16/g²) with g = b/a = exp(-x); dΛ/dx = 2
    k = 3.0 - _LN4
    d = lam - 2.0 * nu  # C11 = 2π e^x (d + k) / d²
    e = (1.0 - nu) * lam + 2.0 * nu  # C22 = 2π e^x (e + (1-ν) k) / e²
    e_k = e + (1.0 - nu) * k
    de = 2.0 * (1.0 - nu)
    f = (1.0 - nu) * lam - 2.0 + 4.0 * nu  # C23 = 2π e^(3x/2) / (3 f)
    c33_value, c33_slope = c33_tangent
    value = [
        math.log(2.0 * math.pi) + x + jnp.log(d + k) - 2.0 * jnp.log(d),
        math.log(2.0 * math.pi) + x + jnp.log(e_k) - 2.0 * jnp.log(e),
        math.log(2.0 * math.pi / 3.0) + 1.5 * x - jnp.log(f),
        c33_value + c33_slope * (x - _X_RIGHT),
    ]
    slope = [
        1.0 + 2.0 / (d + k) - 4.0 / d,
        1.0 + de / e_k - 2.0 * de / e,
        1.5 - de / f,
        c33_slope + zero,
    ]
    curvature = [
        8.0 / d**2 - 4.0 / (d + k) ** 2,
        2.0 * de**2 / e**2 - de**2 / e_k**2,
        de**2 / f**2,
        zero,
    ]
    return jnp.stack(value), jnp.stack(slope), jnp.stack(curvature)


def _extension(x, x_end, decay, limit, end_state):
    """ln C beyond an end node: the limit plus exp(decay t) (δ0 + β t + γ t²), t = x - x_end.

    β and γ make value, slope and curvature continuous at the node (C2); `decay` is +3 on the
    a/b -> 0 side (t <= 0) and -3 on the b/a -> 0 side (t >= 0). `limit(x)` returns the limit's ln
    and its first two x-derivatives.
    """
    a0, a1, a2 = limit(jnp.full_like(x, x_end))
    y0, y1, y2 = end_state
    d0, d1, d2 = y0 - a0, y1 - a1, y2 - a2
    beta = d1 - decay * d0
    gamma = 0.5 * (d2 - 2.0 * decay * d1 + decay**2 * d0)
    t = x - x_end
    return limit(x)[0] + jnp.exp(decay * t) * (d0 + beta * t + gamma * t**2)


def _is_concrete(value) -> bool:
    return not isinstance(value, jax.core.Tracer)


def _check_range(name: str, value, low: float, high: float, low_open: bool, meaning: str) -> None:
    arr = np.asarray(value, dtype=float)
    bad = ~np.isfinite(arr) | (arr <= low if low_open else arr < low) | (arr > high)
    if np.any(bad):
        first = arr[bad].flat[0] if arr.ndim else float(arr)
        lo = "(" if low_open else "["
        hi = "inf)" if math.isinf(high) else f"{high:g}]"
        raise ValueError(f"{name} ({meaning}) must be finite and in {lo}{low:g}, {hi}; got {first!r}")


def _float_dtype(*values):
    dtype = jnp.result_type(*values)
    return dtype if jnp.issubdtype(dtype, jnp.floating) else jnp.zeros(()).dtype


def kalker_coefficients(a_over_b: ArrayLike, poisson_ratio: ArrayLike):
    """Kalker's linear creep coefficients (C11, C22, C23, C33) for an elliptical contact.

    - `a_over_b`: ratio of the semi-axis a along the rolling direction to the lateral semi-axis b (-),
      any value in (0, inf); broadcasts with `poisson_ratio`.
    - `poisson_ratio`: combined Poisson ratio ν of the two bodies (-), in [0, 0.5].

    Returns (c11, c22, c23, c33), dimensionless, each of the broadcast shape of the inputs and their float
    dtype (float32 stays float32). Exact at Kalker's (1990) Table E.3 nodes, smooth (C2 in ln(a/b),
    rational in ν) between and beyond them; see the module docstring. Raises ValueError for concrete
    inputs outside the ranges above (inside jit the values pass unchecked).

    Example:

    ```python
    import jaxcorr as jc

    print(jc.kalker_coefficients(1.0, 0.25))  # C11, C22, C23, C33 (-) of a circular contact, nu = 0.25
    ```
    """
    if _is_concrete(a_over_b):
        _check_range("a_over_b", a_over_b, 0.0, math.inf, True, "semi-axis ratio a/b, a along rolling")
    if _is_concrete(poisson_ratio):
        _check_range("poisson_ratio", poisson_ratio, 0.0, 0.5, False, "Poisson ratio")
    dtype = _float_dtype(a_over_b, poisson_ratio)
    g, nu = jnp.asarray(a_over_b, dtype), jnp.asarray(poisson_ratio, dtype)
    # one ν for every shape (the common case): its ν weights and end states stay scalars
    g = jnp.broadcast_to(g, jnp.broadcast_shapes(g.shape, nu.shape))
    if nu.ndim:
        nu = jnp.broadcast_to(nu, g.shape)
    x = jnp.log(g)
    w = _lagrange_nu(nu)

    inner = _combine_nu(_spline_nodes(x, dtype), w)

    left_state = _end_state(_LOGC[:, 0], _SLOPE_LEFT, _M[:, 0], w, x.ndim, dtype)
    x_l = jnp.where(x < _X_LEFT, x, _X_LEFT)
    left = _extension(x_l, _X_LEFT, _DECAY, lambda z: _log_limit_small_a(z, nu), left_state)

    right_state = _end_state(_LOGC[:, -1], _SLOPE_RIGHT, _M[:, -1], w, x.ndim, dtype)
    x_r = jnp.where(x > _X_RIGHT, x, _X_RIGHT)
    tangent = (right_state[0][3], right_state[1][3])
    right = _extension(x_r, _X_RIGHT, -_DECAY, lambda z: _log_limit_small_b(z, nu, tangent), right_state)

    logc = jnp.where(x < _X_LEFT, left, jnp.where(x > _X_RIGHT, right, inner))
    c = jnp.exp(logc)
    return c[0], c[1], c[2], c[3]


def creepage_flexibilities(a: ArrayLike, b: ArrayLike, shear_modulus: ArrayLike, poisson_ratio: ArrayLike):
    """FASTSIM flexibilities (L1, L2, L3) of Kalker's simplified theory (Kalker 1982, VSD 11).

    L1 = 8a/(3 C11 G), L2 = 8a/(3 C22 G), L3 = π a sqrt(a/b)/(4 C23 G), with C_ij = kalker_coefficients(a/b, ν).

    Args:
        a: semi-axis of the contact ellipse along the rolling direction [m], > 0.
        b: lateral semi-axis [m], > 0.
        shear_modulus: combined shear modulus G [Pa], > 0.
        poisson_ratio: combined Poisson ratio ν [-], in [0, 0.5].

    Returns:
        (L1, L2, L3) [m/Pa], of the broadcast shape of the inputs: surface displacement per unit traction
        for the longitudinal, lateral and spin parts of the simplified theory.

    Raises:
        ValueError: for concrete inputs outside the ranges above.
    """
    for name, value, unit in (("a", a, "m"), ("b", b, "m"), ("shear_modulus", shear_modulus, "Pa")):
        if _is_concrete(value):
            _check_range(name, value, 0.0, math.inf, True, unit)
    dtype = _float_dtype(a, b, shear_modulus, poisson_ratio)
    a = jnp.asarray(a, dtype)
    b = jnp.asarray(b, dtype)
    shear_modulus = jnp.asarray(shear_modulus, dtype)
    c11, c22, c23, _ = kalker_coefficients(a / b, poisson_ratio)
    l1 = 8.0 * a / (3.0 * c11 * shear_modulus)
    l2 = 8.0 * a / (3.0 * c22 * shear_modulus)
    l3 = math.pi * a * jnp.sqrt(a / b) / (4.0 * c23 * shear_modulus)
    return l1, l2, l3
