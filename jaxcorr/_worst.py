"""The worst-point engine behind growth maps, the design objectives, sweeps and the optimiser.

Every quantity minimised is a function of the wavelength lambda,

    f(lambda) = sum_s c_s Re(W1(V_s, lambda))

(one speed per map row: c = the unit vector of that speed; a traffic mix: the coefficients c_s of
[`jaxcorr.objectives.Conditions.speed_coefficients`][jaxcorr.objectives.Conditions.speed_coefficients]), and
its minimum over a wavelength band is found in four steps:

1. grid: Re(W1) on the speeds x wavelengths grid (`grid`);
2. bracket: the grid minimum and its two neighbouring cells (`bracket`);
3. refine: the vertex of the parabola through the three grid points nearest the minimum, then
   `N_NEWTON` Newton steps on df/dlambda = 0 kept within the neighbouring cells; a result that does not
   lower f is rejected (the grid point is kept), and a minimum on the band edge stays there
   (`refine`). Newton converges quadratically from the parabola's vertex. A map on the exact W1
   refines all its speeds together (`refine_columns`): its Newton derivatives are five-point
   central differences of W1, it starts from the quartic through five grid points, and it stops once no
   step exceeds `CONVERGED_STEP` of the cells (two passes on the Table 1 map), so its program holds
   one evaluation of W1 and no second derivative;
4. derivatives, with the parameters theta held fixed during 1-3: the envelope theorem for the minimum
   value, d min f / d theta = partial f / partial theta at `λ*` (`envelope_value`), and the
   implicit-function theorem for the minimiser, `dλ*/dθ` = -f_lambda,theta / f_lambda,lambda
   (0 on a band edge; `implicit_minimiser`; on the costly track models its lambda-derivatives are
   five-point central differences of f and of its exact parameter derivative). Both are custom JVP
   rules, so they hold in forward and reverse mode and cost a few points, not a differentiated grid;
   nothing extra is computed unless the result is differentiated.

Costly track models ([`jaxcorr.receptances.tabulated`][jaxcorr.receptances.tabulated]) evaluate grids much
larger than a log-frequency receptance table on that table and take the Newton derivatives from it; on smaller
grids (the objectives) they build no table and take the Newton derivatives by central differences of the exact
W1 (one evaluation at five points per step, compiled once inside the loop, instead of its second
derivative by automatic differentiation); `locate` evaluates their grid in chunks inside the same
loop, so an objective's program holds one evaluation of W1. The minimum itself is always evaluated with
the exact receptance.

The jitted entry points take the System pytree and arrays as arguments (static model options are static
fields of the pytree), so a call with new values, its gradient and its forward derivative reuse one
trace and the compiled programs. `worst_value` and `worst_minimiser` go one step further:
their JVP rule runs the compiled value-and-gradient program at the primal point and contracts it with
the tangents, so `jax.grad` of a function that calls them does not transform the engine again at
every call.
"""

import functools
from typing import Any, NamedTuple

import jax
import jax.numpy as jnp

from ._compile import options_jit
from .coupling import response
from .receptances import grid_table, tabulated
from .receptances.tabulate import N_TABLE

N_NEWTON = 4  # Newton steps from the parabolic estimate (3 already reach round-off on smooth rows)
# step of refine's "difference" derivatives (five-point central differences), as a share of the two cells
# around the grid minimum: it balances the truncation error of df/dlambda (step^4 times the fifth
# derivative, over 30) against its rounding error (~eps |f| / step). On the discrete track the exact slope
# at the lambda* found is then below 1e-8 of curvature x cell (asserted in tests/test_tabulate.py)
DIFFERENCE_STEP = 5e-3
# refine_columns ends its passes when no speed's Newton step exceeds this share of its two cells, and takes
# those last steps: Newton converging quadratically, what remains after one is ~ c step^2 with c = half the
# third over the second derivative; on the sharpest row of the 512 x 512 Table 1 map (c x cells ~ 0.5) that
# is ~5e-11 of the cells (~1e-12 of lambda*), the size of the five-point rule's own rounding
CONVERGED_STEP = 1e-5
# refine_columns's most passes: a row that starts far from its minimum (a coarse grid) may need more Newton
# steps than N_NEWTON (on a 40 x 61 Table 1 map, N_NEWTON steps from the parabola left lambda* 8e-5 of itself
# from the minimum); the passes end at convergence, so the limit costs nothing where the steps converge
MAX_PASSES = 10

# XLA options of the objective programs (locate, the located value and minimiser, their gradients) when
# they are compiled on their own: the CPU compiler's loop emitter compiles these long chains of complex
# elementwise operations in about half the time of its default fusion emitters and runs them as fast on
# objective-sized grids; the map stages (grid, summarise) keep the defaults, under which a large map runs
# ~3x faster. An XLA that does not know the option (recent releases) compiles without it (_compile).
OBJECTIVE_COMPILER_OPTIONS = {"xla_cpu_use_fusion_emitters": False}


def objective_jit(fun):
    """`jax.jit(fun)`, compiled with `OBJECTIVE_COMPILER_OPTIONS` when called with concrete
    arguments; inside another trace (a user's `jit`, `vmap`) the plain `jit`, inlined into the
    caller's program (JAX takes compiler options on top-level programs only)."""
    return options_jit(fun, OBJECTIVE_COMPILER_OPTIONS)


def point_re_w1(system, speed, wavelength, table=None):
    """Re(W1) (W) at speed V (m/s) and wavelength lambda (m), broadcast together, no argument checks.
    table: optional receptance table (`receptance_table`)."""
    return jnp.real(response(system, speed, wavelength, table).w1)


def weighted_re_w1(system, speeds, coeffs, wavelength, table=None):
    """f(lambda) = sum_s c_s Re(W1(V_s, lambda)) (W); speeds, coeffs (n_s,); wavelength any shape."""
    lam = jnp.asarray(wavelength)
    rows = point_re_w1(system, speeds[:, None], lam.reshape(1, -1), table)
    return (coeffs @ rows).reshape(lam.shape)


@jax.jit
def grid(system, speeds, wavelengths, table=None):
    """Re(W1) (W) on the grid, wavelength-major (n_l, n_s): on CPU this layout evaluates ~1.6x faster.
    speeds (n_s,) m/s; wavelengths (n_l,) m."""
    return point_re_w1(system, speeds[None, :], wavelengths[:, None], table)


@functools.partial(jax.jit, static_argnames=("surface", "axial"))
def receptance_table(track, speeds, wavelengths, surface=False, axial=True):
    """The receptance table covering every frequency 2 pi V / lambda of the grid (surface: of the 2 x 2
    surface receptance, for `model.rail_longitudinal = "surface"`, or without the rail's axial bar
    (axial = False) for `"rotation"`)."""
    omega_min = 2 * jnp.pi * jnp.min(speeds) / jnp.max(wavelengths)
    omega_max = 2 * jnp.pi * jnp.max(speeds) / jnp.min(wavelengths)
    return grid_table(track, omega_min, omega_max, surface, axial)


def use_table_for_grid(n_speeds, n_wavelengths):
    """Whether a grid of this size evaluates the tabulated receptance (many more points than nodes)."""
    return n_speeds * n_wavelengths > 4 * N_TABLE


def grid_receptance_table(system, speeds, wavelengths):
    """The receptance table `grid` uses for this system and grid, or None (exact receptance): only
    for the costly track models ([`jaxcorr.receptances.tabulated`][jaxcorr.receptances.tabulated]) on grids of
    many more points than the table has nodes; of the 2 x 2 surface receptance with
    `model.rail_longitudinal = "surface"` or `"rotation"`."""
    if tabulated(system.track) and use_table_for_grid(jnp.shape(speeds)[0], jnp.shape(wavelengths)[0]):
        option = system.model.rail_longitudinal
        surface, axial = option != "rigid", option == "surface"
        return receptance_table(system.track, speeds, wavelengths, surface, axial)
    return None


def lambda_derivatives(fun, lam):
    """(df/dlambda, d2f/dlambda2) of a scalar function at lam (forward over forward mode)."""

    def d1(y):
        return jax.jvp(fun, (y,), (jnp.ones_like(y),))[1]

    return jax.jvp(d1, (lam,), (jnp.ones_like(lam),))


def parabola_vertex(x, f, i):
    """Vertex of the parabola through the grid points i - 1, i, i + 1 of (x, f) (i interior)."""
    return vertex((x[i - 1], x[i], x[i + 1]), (f[i - 1], f[i], f[i + 1]))


def vertex(x, f):
    """Vertex of the parabola through the points (x[k], f[k]), k = 0, 1, 2 (x[1] where they are on a
    line); the points may be arrays of one shape."""
    num = (x[1] - x[0]) ** 2 * (f[1] - f[2]) - (x[1] - x[2]) ** 2 * (f[1] - f[0])
    den = (x[1] - x[0]) * (f[1] - f[2]) - (x[1] - x[2]) * (f[1] - f[0])
    return jnp.where(den != 0, x[1] - 0.5 * num / jnp.where(den != 0, den, 1.0), x[1])


def bracket(wavelengths, row):
    """Grid minimum i of `row` (n_l,), its neighbouring cells [lo, hi] and the parabolic estimate x0
    of the minimiser there (the grid point itself on an edge)."""
    n = wavelengths.shape[0]
    i = jnp.argmin(row)
    inner = (i > 0) & (i < n - 1)
    ic = jnp.clip(i, 1, n - 2)
    lo = wavelengths[jnp.maximum(i - 1, 0)]
    hi = wavelengths[jnp.minimum(i + 1, n - 1)]
    x0 = jnp.where(inner, jnp.clip(parabola_vertex(wavelengths, row, ic), lo, hi), wavelengths[i])
    return i, lo, hi, x0


def difference_derivatives(fun, lam, step):
    """(f(lam), df/dlambda, d2f/dlambda2) of a scalar function at lam from one evaluation of fun at the
    five points lam + k step, k = -2..2 (fourth-order central differences)."""
    return five_point(fun(lam + step * stencil(lam)), step)


def stencil(lam):
    """The offsets -2..2 of the five-point rule, in steps, in lam's dtype."""
    return jnp.array([-2.0, -1.0, 0.0, 1.0, 2.0], dtype=jnp.result_type(lam, float))


def five_point(f, step):
    """(f0, f', f'') at the centre from f at the five points of `stencil` (last axis): the fourth-order
    central differences (f-2 - f2 + 8 (f1 - f-1)) / 12h and (16 (f-1 + f1) - (f-2 + f2) - 30 f0) / 12h^2,
    errors h^4 f^(5)/30 and h^4 f^(6)/90."""
    d1 = (f[..., 0] - f[..., 4] + 8 * (f[..., 3] - f[..., 1])) / (12 * step)
    d2 = (16 * (f[..., 1] + f[..., 3]) - (f[..., 0] + f[..., 4]) - 30 * f[..., 2]) / (12 * step * step)
    return f[..., 2], d1, d2


def _newton_step(x, d1, d2, lo, hi):
    step = jnp.where(d2 > 0, -d1 / jnp.where(d2 > 0, d2, 1.0), 0.0)
    return jnp.clip(x + step, lo, hi)


def refine(fun, wavelengths, row, derivatives: str = "exact", newton_fun=None):
    """Refined minimiser of `fun` (scalar lambda -> scalar, parameters fixed) near the grid minimum of
    `row` = fun on `wavelengths`: parabola, then `N_NEWTON` Newton steps clipped to the neighbouring
    cells, rejected if fun there is not <= the grid minimum. Returns (`λ*`, `fun(λ*)`, interior,
    width): interior = 1.0 where `λ*` is strictly inside the neighbouring cells (not on the band edge),
    else 0.0; width, the two cells' width (m).

    derivatives: "exact", the Newton derivatives by automatic differentiation of `newton_fun` (default
    fun; e.g. the same function on a receptance table that a large grid has built anyway); "difference", by
    five-point central differences of step `DIFFERENCE_STEP` times the two cells' width, from one
    evaluation of fun at five points per step inside the loop (so the costly track models compile one
    evaluation of fun, not its second derivative; the last pass evaluates `f(λ*)` and its step is
    discarded)."""
    i, lo, hi, x0 = bracket(wavelengths, row)
    if derivatives == "exact":
        newton_fun = fun if newton_fun is None else newton_fun

        def newton(_, x):
            d1, d2 = lambda_derivatives(newton_fun, x)
            return _newton_step(x, d1, d2, lo, hi)

        x = jax.lax.fori_loop(0, N_NEWTON, newton, x0)
        fx = fun(x)
    else:
        h = DIFFERENCE_STEP * (hi - lo)

        def newton(_, carry):
            x = carry[0]
            f, d1, d2 = difference_derivatives(fun, x, h)
            return _newton_step(x, d1, d2, lo, hi), x, f

        _, x, fx = jax.lax.fori_loop(0, N_NEWTON + 1, newton, (x0, x0, row[i]))
    return accepted(x, fx, wavelengths[i], row[i], lo, hi)


def column_minima(re_t):
    """Index (n_s,) of the first minimum of each column of `re_t` (n_l, n_s), of the first NaN where a
    column holds one (as `jnp.argmin`): a minimum and an integer minimum, two reductions that the CPU
    vectorises along the speeds, instead of `argmin`'s reduction of (value, index) pairs (2-4x slower
    on the 512 x 512 map)."""
    n = re_t.shape[0]
    hit = (re_t == jnp.min(re_t, axis=0)) | jnp.isnan(re_t)
    return jnp.min(jnp.where(hit, jnp.arange(n, dtype=jnp.int32)[:, None], n), axis=0)


def bracket_columns(wavelengths, re_t):
    """`bracket` of every column of `re_t` (n_l, n_s) at once: (i, lo, hi, x0), each (n_s,)."""
    n = wavelengths.shape[0]
    i = column_minima(re_t)
    ic = jnp.clip(i, 1, n - 2)
    nodes = ic[None, :] + jnp.arange(-1, 2)[:, None]
    x0 = vertex(wavelengths[nodes], jnp.take_along_axis(re_t, nodes, axis=0))
    lo = wavelengths[jnp.maximum(i - 1, 0)]
    hi = wavelengths[jnp.minimum(i + 1, n - 1)]
    inner = (i > 0) & (i < n - 1)
    return i, lo, hi, jnp.where(inner, jnp.clip(x0, lo, hi), wavelengths[i])


def quartic_start(wavelengths, re_t, i, x0):
    """A closer Newton start than the parabola: the minimiser in the neighbouring cells of the quartic
    through the five grid points i - 2..i + 2 of each column of `re_t` (n_l, n_s) (grid minima i and
    parabolic estimates x0 (n_s,) from `bracket_columns`), by three Newton steps on the polynomial from
    x0. Where the five points are not equally spaced or i is within two points of the band edge, x0
    itself. It only moves the start (on the 512 x 512 Table 1 map from 1e-3 to 4e-5 of `λ*` at worst): the
    refinement converges to the same `λ*` from either. Returns the start (n_s,) in m."""
    n = wavelengths.shape[0]
    ic = jnp.clip(i, 2, n - 3)
    nodes = ic[None, :] + jnp.arange(-2, 3)[:, None]
    x, f = wavelengths[nodes], jnp.take_along_axis(re_t, nodes, axis=0)
    d = (x[4] - x[0]) / 4
    uniform = jnp.all(jnp.abs(jnp.diff(x, axis=0) - d) <= 1e-9 * d, axis=0)
    # the quartic's Taylor coefficients at x_i in u = (lambda - x_i) / d
    a1 = (f[0] - f[4] + 8 * (f[3] - f[1])) / 12
    a2 = (16 * (f[1] + f[3]) - (f[0] + f[4]) - 30 * f[2]) / 24
    a3 = (f[4] - f[0] + 2 * (f[1] - f[3])) / 12
    a4 = (f[0] + f[4] - 4 * (f[1] + f[3]) + 6 * f[2]) / 24
    u = (x0 - x[2]) / d
    for _ in range(3):
        slope = a1 + u * (2 * a2 + u * (3 * a3 + 4 * a4 * u))
        u = _newton_step(u, slope, 2 * a2 + u * (6 * a3 + 12 * a4 * u), -1.0, 1.0)
    return jnp.where(uniform & (i >= 2) & (i <= n - 3), x[2] + d * u, x0)


def value_and_derivatives(fun, lam):
    """(f(lam), df/dlambda, d2f/dlambda2) of an elementwise function of lam (forward over forward mode)."""

    def first(y):
        return jax.jvp(fun, (y,), (jnp.ones_like(y),))

    (value, d1), (_, d2) = jax.jvp(first, (lam,), (jnp.ones_like(lam),))
    return value, d1, d2


def map_derivatives(dtype) -> str:
    """The Newton derivatives of `refine_columns` for a map of this float dtype: "difference" in float64;
    "exact" in lower precision, where the five-point rule's rounding error (eps f / step) would move `λ*`
    by ~1e-3 of itself."""
    return "difference" if jnp.finfo(dtype).eps < 1e-10 else "exact"


def whole(f):
    """f (k, n) itself, through a product with the k x k identity (exact: each element is f x 1 plus
    zeros), so that XLA's CPU compiler evaluates the expression behind f as one fused loop and stores it
    once. Read by slices, as the five-point rule reads it, that expression is otherwise split into
    several partial loops, some recomputed for each slice (the refinement's passes ran 2.7x slower).
    A non-finite element spreads NaN to its column (0 x inf)."""
    return jnp.eye(f.shape[0], dtype=f.dtype) @ f


def refine_columns(fun, wavelengths, re_t, derivatives: str = "difference"):
    """`refine`'s "difference" rule for every speed of a map at once, in one loop over all speeds.

    `fun` maps wavelengths λ (k, n_s) m to f (k, n_s) W, column s at the points of speed s (parameters
    fixed); `re_t` (n_l, n_s) W is `fun` on `wavelengths` (n_l,) m, the wavelength-major grid of `grid`.
    The long axis is last so that the CPU vectorises along it (on (n_s, 5) points W1 ran 2-3x slower).

    Each pass evaluates `fun` at the five points of `stencil` around every speed's estimate (one
    evaluation of W1 on (5, n_s) points, compiled once inside the loop) and takes a Newton step from
    their central differences (`DIFFERENCE_STEP`); `derivatives="exact"` takes f and its derivatives by
    forward-mode automatic differentiation at the estimates instead (`map_derivatives`). It starts from
    `quartic_start` and stops after the pass in which no Newton step exceeds `CONVERGED_STEP` of its two
    cells, taking those last steps, f at their ends from the pass's Taylor polynomial (exact to round-off
    for such steps): two passes on the 512 x 512 Table 1 map. After `MAX_PASSES` passes a speed whose
    step is still larger keeps the last centre and its value. A result that does not lower f below the
    grid minimum is rejected (`accepted`).

    Returns (`λ*` m, `f(λ*)` W, interior, width m), each (n_s,), as `refine`."""
    i, lo, hi, x0 = bracket_columns(wavelengths, re_t)
    grid_value = jnp.take_along_axis(re_t, i[None, :], axis=0)[0]
    width = hi - lo
    h = DIFFERENCE_STEP * width
    offsets = stencil(x0)[:, None]

    def more(carry):
        passes, converged = carry[0], carry[4]
        return (passes < MAX_PASSES) & ~converged

    def newton(carry):
        passes, x = carry[:2]
        if derivatives == "exact":
            value, d1, d2 = value_and_derivatives(lambda y: fun(y[None])[0], x)
        else:
            value, d1, d2 = five_point(jnp.moveaxis(whole(fun(x + h * offsets)), 0, -1), h)
        step = _newton_step(x, d1, d2, lo, hi) - x
        small = jnp.abs(step) <= CONVERGED_STEP * width
        # a small last step is taken, and f at its end is the pass's Taylor polynomial (its error, the third
        # derivative x step^3 / 6, is below round-off); otherwise the centre and its value
        found = jnp.where(small, x + step, x)
        found_value = jnp.where(small, value + step * (d1 + 0.5 * d2 * step), value)
        return passes + 1, x + step, found, found_value, jnp.all(small)

    start = quartic_start(wavelengths, re_t, i, x0)
    carry = (jnp.asarray(0), start, start, grid_value, jnp.asarray(False))
    x, fx = jax.lax.while_loop(more, newton, carry)[2:4]
    return accepted(x, fx, wavelengths[i], grid_value, lo, hi)


def accepted(x, fx, grid_lambda, grid_value, lo, hi):
    """(`λ*`, `f(λ*)`, interior, width) of a refinement x, f(x) from the grid minimum (grid_lambda,
    grid_value) within the cells [lo, hi]: the grid point where the refinement does not lower f, interior
    = 1.0 strictly inside the cells, width = hi - lo (m)."""
    better = fx <= grid_value
    x = jnp.where(better, x, grid_lambda)
    fx = jnp.where(better, fx, grid_value)
    return x, fx, ((x > lo) & (x < hi)).astype(x.dtype), hi - lo


def refine_point(system, fun, wavelengths, row, table=None):
    """`refine` of `fun(system, lambda, table)` (parameters fixed) with the Newton derivatives
    this track needs: on a receptance table where the grid has one (a large map; the derivatives of the
    interpolant, cheap to compile and to run), by central differences of the exact function on the costly
    track models otherwise (their second derivative compiles slowly), exact derivatives on the others.
    The minimum is always evaluated with the exact receptance."""
    exact = lambda y: fun(system, y, None)
    if table is not None:
        return refine(exact, wavelengths, row, "exact", lambda y: fun(system, y, table))
    return refine(exact, wavelengths, row, "difference" if tabulated(system.track) else "exact")


@functools.partial(jax.custom_jvp, nondiff_argnums=(0,))
def envelope_value(fun, args, lam, value):
    """`value` = `fun(*args, lam)` at the minimiser lam; its derivative is the envelope theorem,
    d value = partial fun / partial args . d args at fixed lam (the tangents of lam and value are not
    used: both were found with the parameters fixed)."""
    return value


@envelope_value.defjvp
def _envelope_jvp(fun, primals, tangents):
    args, lam, value = primals
    _, d_value = jax.jvp(lambda *a: fun(*a, lam), tuple(args), tuple(tangents[0]))
    return value, d_value


@functools.partial(jax.custom_jvp, nondiff_argnums=(0, 1))
def implicit_minimiser(fun, by_differences, args, lam, interior, width):
    """`lam`, the minimiser of `fun(*args, .)`; its derivative is the implicit-function theorem,
    d lam = -(d f_lambda / d args . d args) / f_lambda,lambda where `interior` > 0 and the curvature is
    positive, 0 on a band edge.

    by_differences (static): False, f_lambda and f_lambda,lambda by automatic differentiation; True (the
    costly track models, whose mixed second derivative compiles slowly), by the five-point central
    differences of `difference_derivatives` with step `DIFFERENCE_STEP` x `width` (the two grid
    cells around the minimum, m), applied to f and to its exact first derivative in the parameters (one
    forward-mode derivative of fun at five points)."""
    return lam


@implicit_minimiser.defjvp
def _implicit_jvp(fun, by_differences, primals, tangents):
    args, lam, interior, width = primals
    if by_differences:
        h = DIFFERENCE_STEP * width
        points = lam + h * stencil(lam)
        f, df = jax.jvp(lambda *a: fun(*a, points), tuple(args), tuple(tangents[0]))
        d_slope = five_point(df, h)[1]
        curvature = five_point(f, h)[2]
    else:

        def slope(*a):
            return jax.jvp(lambda y: fun(*a, y), (lam,), (jnp.ones_like(lam),))[1]

        _, d_slope = jax.jvp(slope, tuple(args), tuple(tangents[0]))
        curvature = lambda_derivatives(lambda y: fun(*args, y), lam)[1]
    ok = (interior > 0) & (curvature > 0)
    return lam, jnp.where(ok, -d_slope / jnp.where(ok, curvature, 1.0), 0.0)


@jax.jit
def summarise(system, speeds, wavelengths, re_t, table=None):
    """Per-speed refined minima of a grid `re_t` (n_l, n_s) W from `grid` at `speeds` (n_s,) m/s and
    `wavelengths` (n_l,) m (`table`: the receptance table the grid used, or None).

    On the exact W1 (no table) all speeds are refined together (`refine_columns`); on a table each speed
    takes Newton steps on the interpolant and its minimum is evaluated exactly (`refine_point`). Returns
    (re_w1 (n_s, n_l) W, min Re(W1) (n_s,) W, `λ*` (n_s,) m, `f* = V / λ*` (n_s,) Hz, speeds, wavelengths),
    the minimum and `λ*` differentiable (envelope and implicit-function theorems) in `system` and
    `speeds`; the last two are the map's axes as given, as device arrays."""
    fixed, v_f = jax.lax.stop_gradient((system, speeds))
    if table is None:  # the exact W1 on the grid: all speeds refined together
        rule = map_derivatives(re_t.dtype)
        found = refine_columns(lambda y: point_re_w1(fixed, v_f, y), wavelengths, re_t, rule)
    else:  # Newton on the table the grid used, each speed on its own (refine_point)
        table = jax.lax.stop_gradient(table)

        def refine_row(v, row):
            return refine_point(fixed, lambda s, y, t: point_re_w1(s, v, y, t), wavelengths, row, table)

        found = jax.vmap(refine_row)(v_f, re_t.T)

    def derivatives(v, lam, value, interior, width):
        return (
            envelope_value(point_re_w1, (system, v), lam, value),
            implicit_minimiser(point_re_w1, tabulated(system.track), (system, v), lam, interior, width),
        )

    mins, lam_star = jax.vmap(derivatives)(speeds, *jax.lax.stop_gradient(found))
    return re_t.T, mins, lam_star, speeds / lam_star, speeds, wavelengths


class Located(NamedTuple):
    """The minimum of f over the band, found with the parameters fixed (no derivatives): coeffs (n_s,)
    the c_s of f there (the unit vector of the worst speed when the speeds are not weighted); wavelength
    `λ*` (m); value `f(λ*)` (W); interior (1.0 inside the band, 0.0 on its edge); speed_index (the
    worst speed, -1 for weighted speeds); width: the two grid cells around the grid minimum (m)."""

    coeffs: Any
    wavelength: Any
    value: Any
    interior: Any
    speed_index: Any
    width: Any


def _locate_in_one_loop(system, speeds, coeffs, wavelengths):
    """`locate` on the costly track models for grids smaller than the receptance table: the grid,
    in chunks of five wavelengths, and the Newton passes of `refine`'s "difference" rule evaluate
    the exact W1 on (n_s, 5) points in one loop, so the program holds one evaluation of W1 instead of
    two (the grid's and the loop's). The same points, the same steps and the same acceptance rule as
    `grid` followed by `refine_point`, so the same result to round-off."""
    n_s, n_l = speeds.shape[0], wavelengths.shape[0]
    dtype = jnp.result_type(wavelengths, speeds, float)
    offsets = stencil(jnp.zeros((), dtype))
    k = offsets.shape[0]
    chunks = -(-n_l // k)
    padded = jnp.concatenate([wavelengths, jnp.full(chunks * k - n_l, wavelengths[-1], wavelengths.dtype)])
    weighted = coeffs is not None

    def brackets(buffer):
        rows = buffer[:, :n_l]
        if weighted:
            row = coeffs @ rows
            return (*bracket(wavelengths, row), row)
        return jax.vmap(lambda r: (*bracket(wavelengths, r), r))(rows)

    def passes(step, carry):
        buffer, x = carry[:2]
        on_grid = step < chunks
        start = jnp.minimum(step, chunks - 1) * k
        grid_points = jnp.broadcast_to(jax.lax.dynamic_slice(padded, (start,), (k,)), (n_s, k))
        _, lo, hi, x0, _ = brackets(buffer)  # used from the first Newton pass on, the grid complete
        x = jnp.where(step == chunks, x0, x)
        h = DIFFERENCE_STEP * (hi - lo)
        newton_points = jnp.broadcast_to(x[..., None] + h[..., None] * offsets, (n_s, k))
        f = point_re_w1(system, speeds[:, None], jnp.where(on_grid, grid_points, newton_points))
        buffer = jnp.where(on_grid, jax.lax.dynamic_update_slice(buffer, f, (0, start)), buffer)
        value, d1, d2 = five_point(coeffs @ f if weighted else f, h)
        return buffer, _newton_step(x, d1, d2, lo, hi), x, value

    shape = () if weighted else (n_s,)
    zero = jnp.zeros(shape, dtype)
    start = (jnp.zeros((n_s, chunks * k), dtype), zero, zero, zero)
    buffer, _, x, fx = jax.lax.fori_loop(0, chunks + N_NEWTON + 1, passes, start)
    i, lo, hi, _, row = brackets(buffer)
    at_grid = row[i] if weighted else jnp.take_along_axis(row, i[:, None], axis=1)[:, 0]
    return _located(coeffs, *accepted(x, fx, wavelengths[i], at_grid, lo, hi))


def _located(coeffs, lam, value, interior, width):
    """The `Located` of refined minima: of f itself where `coeffs` (n_s,) weigh the speeds
    (scalar fields), else the worst of the per-speed minima (fields (n_s,))."""
    if coeffs is not None:
        return Located(coeffs, lam, value, interior, speed_index=jnp.asarray(-1), width=width)
    k = jnp.argmin(value)
    one_hot = jax.nn.one_hot(k, value.shape[0], dtype=lam.dtype)
    return Located(one_hot, lam[k], value[k], interior[k], speed_index=k, width=width[k])


@objective_jit
def locate(system, speeds, coeffs, wavelengths):
    """The worst point over speeds (n_s,) m/s and the band `wavelengths` (n_l,) m, parameters held fixed.

    coeffs None: the minimum over speeds of each speed's refined minimum over the band (the worst
    operating point); coeffs (n_s,): the refined minimum of f(lambda) = sum_s c_s Re(W1(V_s, lambda)).
    Returns a `Located`."""
    system, speeds, coeffs = jax.lax.stop_gradient((system, speeds, coeffs))
    table = grid_receptance_table(system, speeds, wavelengths)
    if table is None and tabulated(system.track):
        return _locate_in_one_loop(system, speeds, coeffs, wavelengths)
    re_t = grid(system, speeds, wavelengths, table)
    if coeffs is None:

        def one(v, row):
            return refine_point(system, lambda s, y, t: point_re_w1(s, v, y, t), wavelengths, row, table)

        return _located(None, *jax.vmap(one)(speeds, re_t.T))
    found = refine_point(
        system, lambda s, y, t: weighted_re_w1(s, speeds, coeffs, y, t), wavelengths, re_t @ coeffs, table
    )
    return _located(coeffs, *found)


@objective_jit
def located_value(system, speeds, coeffs, wavelengths):
    """The worst growth, min over the band (and over speeds when `coeffs` is None) of f (W), with the
    envelope-theorem derivative in `system` and `speeds` (see `locate` for the arguments)."""
    p = locate(system, speeds, coeffs, wavelengths)
    return envelope_value(weighted_re_w1, (system, speeds, p.coeffs), p.wavelength, p.value)


@objective_jit
def located_minimiser(system, speeds, coeffs, wavelengths):
    """`λ*` (m) of `located_value`, with the implicit-function derivative (0 on a band edge)."""
    p = locate(system, speeds, coeffs, wavelengths)
    return implicit_minimiser(
        weighted_re_w1, tabulated(system.track), (system, speeds, p.coeffs), p.wavelength, p.interior, p.width
    )


@jax.jit
def contract(gradients, tangents):
    """sum over the leaves of gradient * tangent (leaves without a float tangent contribute 0); one
    compiled contraction, linear in the tangents."""
    total = jnp.zeros(())
    for g, t in zip(jax.tree_util.tree_leaves(gradients), jax.tree_util.tree_leaves(tangents), strict=False):
        if jnp.issubdtype(t.dtype, jnp.inexact):
            total = total + jnp.sum(g * t)
    return total


def _with_compiled_derivative(fun, value_and_grad):
    """`fun` with a JVP rule that runs `value_and_grad` (compiled, cached) at the primal point and
    contracts its gradient in (system, speeds) with the tangents: under `jax.grad` or `jax.jacfwd` the
    compiled program runs as it is, instead of being transformed again at every call."""
    wrapped = jax.custom_jvp(fun)

    def rule(primals, tangents):
        value, gradients = value_and_grad(*primals)
        return value, contract(gradients, tangents[:2])

    wrapped.defjvp(rule)
    return wrapped


def _located_value_and_grad(system, speeds, coeffs, wavelengths):
    p = locate(system, speeds, coeffs, wavelengths)
    # the envelope theorem, as in located_value's JVP rule, but in forward mode: one batched JVP of the
    # points at lambda* (a tangent per parameter) compiles faster than the transposed program of reverse
    # mode, and costs no more at run time for a few points and a few tens of parameters
    gradients = jax.jacfwd(weighted_re_w1, argnums=(0, 1))(system, speeds, p.coeffs, p.wavelength)
    return p.value, gradients


worst_value_and_grad = objective_jit(_located_value_and_grad)
worst_value_and_grad.__doc__ = """(`worst_value`, (its gradient in `system`, a System-shaped
pytree, and in `speeds`)) from one compiled program (the envelope theorem in forward mode)."""
worst_minimiser_and_grad = objective_jit(jax.value_and_grad(located_minimiser, argnums=(0, 1)))

worst_value = _with_compiled_derivative(located_value, worst_value_and_grad)
worst_value.__doc__ = """`located_value`, differentiable in forward and reverse mode in `system` and
`speeds` through `worst_value_and_grad` (envelope theorem)."""
worst_minimiser = _with_compiled_derivative(located_minimiser, worst_minimiser_and_grad)
worst_minimiser.__doc__ = """`located_minimiser`, differentiable in forward and reverse mode in
`system` and `speeds` through its compiled gradient (implicit-function theorem)."""


__all__ = [
    "CONVERGED_STEP",
    "DIFFERENCE_STEP",
    "MAX_PASSES",
    "N_NEWTON",
    "OBJECTIVE_COMPILER_OPTIONS",
    "Located",
    "accepted",
    "bracket",
    "bracket_columns",
    "column_minima",
    "contract",
    "difference_derivatives",
    "five_point",
    "envelope_value",
    "grid",
    "grid_receptance_table",
    "implicit_minimiser",
    "lambda_derivatives",
    "map_derivatives",
    "locate",
    "located_minimiser",
    "located_value",
    "objective_jit",
    "parabola_vertex",
    "quartic_start",
    "point_re_w1",
    "receptance_table",
    "refine",
    "refine_point",
    "refine_columns",
    "stencil",
    "summarise",
    "use_table_for_grid",
    "value_and_derivatives",
    "vertex",
    "weighted_re_w1",
    "worst_minimiser",
    "worst_minimiser_and_grad",
    "worst_value",
    "worst_value_and_grad",
]
