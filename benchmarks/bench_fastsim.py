"""Steady FASTSIM on 10^5 contact states: the JAX batch entry point against a vectorised NumPy FASTSIM
(the same algorithm and grid: for every state the flexibilities L1, L2, L3 from Kalker's creep
coefficients, interpolated in his table by the same formulae in NumPy; the unit patch's element tables
once; then the march over the columns in a Python loop on (states, strips) arrays).

    PYTHONPATH=$PWD python benchmarks/bench_fastsim.py [--states 100000] [--nx 20] [--ny 20]

Prints the median times after compilation, the ratio, the agreement and a flop estimate.
"""

import argparse
import math
import os
import statistics
import time

import jax
import numpy as np

jax.config.update("jax_enable_x64", True)

from jaxcorr.creep import fastsim as fs
from jaxcorr.creep import kalker

A, B, MU, G, NU = 6e-3, 4e-3, 0.3, 8e10, 0.28
LN16, LN4 = math.log(16.0), math.log(4.0)


def numpy_kalker_nodes():
    """The interpolation's constants, from Kalker's (1990) Table E.3 (jaxcorr.creep.kalker.TABLE): spline
    nodes x = ln(a/b), ln C (4 coefficients, 3 ν nodes, 19 rows), the node curvatures of the cubic spline
    in x (end curvature that of the parabola through the three end nodes) and the end slopes."""
    x = np.log(kalker.TABLE_RATIO)
    logc = np.moveaxis(np.log(kalker.TABLE), 1, -1)  # (4, 3, 19)
    h = np.diff(x)
    m = np.zeros((19, 19))
    m[0, 0] = m[-1, -1] = 1.0
    for i in range(1, 18):
        m[i, i - 1 : i + 2] = h[i - 1] / 6, (h[i - 1] + h[i]) / 3, h[i] / 6
    rhs = np.zeros(logc.shape)
    rhs[..., 1:-1] = np.diff(logc[..., 1:], axis=-1) / h[1:] - np.diff(logc[..., :-1], axis=-1) / h[:-1]
    for end, sl in ((0, slice(0, 3)), (-1, slice(-3, None))):
        xs, ys = x[sl], logc[..., sl]
        rhs[..., end] = 2 * (
            (ys[..., 2] - ys[..., 1]) / (xs[2] - xs[1]) - (ys[..., 1] - ys[..., 0]) / (xs[1] - xs[0])
        )
        rhs[..., end] /= xs[2] - xs[0]
    curv = np.linalg.solve(m, rhs.reshape(-1, 19).T).T.reshape(logc.shape)
    slope_l = (logc[..., 1] - logc[..., 0]) / h[0] - h[0] * (2 * curv[..., 0] + curv[..., 1]) / 6
    slope_r = (logc[..., -1] - logc[..., -2]) / h[-1] + h[-1] * (curv[..., -2] + 2 * curv[..., -1]) / 6
    return x, logc, curv, slope_l, slope_r


def numpy_kalker(g, nu, nodes):
    """ln C11, ln C22, ln C23, ln C33 at a/b = g and Poisson ratio nu (states (n,) or scalars), (4, n):
    the cubic spline in x = ln(a/b) per tabulated ν, quadratic interpolation in ν of 1/C (C11, C22, C23)
    and of ln C (C33), and beyond the end nodes Kalker's slender-ellipse limits plus a departure decaying
    like exp(±3 (x - x_end)) that matches value, slope and curvature at the node (docs/kalker.md)."""
    xn, logc, curv, slope_l, slope_r = nodes
    x = np.log(g)
    w = ((nu - 0.25) * (nu - 0.5) / 0.125, -nu * (nu - 0.5) / 0.0625, nu * (nu - 0.25) / 0.125)

    def weigh(v):  # sum over the ν nodes (axis 1)
        return w[0] * v[:, 0] + w[1] * v[:, 1] + w[2] * v[:, 2]

    def combine(y, dy=None, d2y=None):  # 1/C rule for C11..C23, ln C rule for C33: value (, slope, curvature)
        e = np.exp(-y[:3])
        p = weigh(e)
        value = np.concatenate([-np.log(p), weigh(y[3:])])
        if dy is None:
            return value
        dp = weigh(-dy[:3] * e)
        d2p = weigh((dy[:3] ** 2 - d2y[:3]) * e)
        slope = np.concatenate([-dp / p, weigh(dy[3:])])
        curvature = np.concatenate([-d2p / p + (dp / p) ** 2, weigh(d2y[3:])])
        return value, slope, curvature

    xc = np.clip(x, xn[0], xn[-1])
    i = np.sum(xc[..., None] >= xn[1:-1], axis=-1)
    x0, x1 = xn[i], xn[i + 1]
    hh, t0, t1 = x1 - x0, x1 - xc, xc - x0
    y0, y1, m0, m1 = logc[..., i], logc[..., i + 1], curv[..., i], curv[..., i + 1]
    inner = combine(
        (m0 * t0**3 + m1 * t1**3) / (6 * hh) + (y0 / hh - m0 * hh / 6) * t0 + (y1 / hh - m1 * hh / 6) * t1
    )
    zero = np.zeros_like(x + nu)
    shape = (4, 3) + (1,) * np.ndim(zero)

    def limit_small_a(z):
        l1mnu = np.log1p(-nu)
        u = 1 + nu * (LN16 - z - 5)
        c = math.log(math.pi**2 / 4)
        value = [
            c - l1mnu + zero,
            c + zero,
            math.log(math.pi / 3) + z / 2 - l1mnu + np.log(u),
            math.log(math.pi**2 / 16) - l1mnu - z,
        ]
        return (
            np.stack(value),
            np.stack([zero, zero, 0.5 - nu / u + zero, zero - 1]),
            np.stack([zero, zero, -((nu / u) ** 2) + zero, zero]),
        )

    def limit_small_b(z, tangent):
        lam = LN16 + 2 * z
        k = 3 - LN4
        d = lam - 2 * nu
        e = (1 - nu) * lam + 2 * nu
        ek = e + (1 - nu) * k
        de = 2 * (1 - nu)
        f = (1 - nu) * lam - 2 + 4 * nu
        value = [
            math.log(2 * math.pi) + z + np.log(d + k) - 2 * np.log(d),
            math.log(2 * math.pi) + z + np.log(ek) - 2 * np.log(e),
            math.log(2 * math.pi / 3) + 1.5 * z - np.log(f),
            tangent[0] + tangent[1] * (z - xn[-1]),
        ]
        slope = [1 + 2 / (d + k) - 4 / d, 1 + de / ek - 2 * de / e, 1.5 - de / f, tangent[1] + zero]
        curvature = [8 / d**2 - 4 / (d + k) ** 2, 2 * de**2 / e**2 - de**2 / ek**2, de**2 / f**2, zero]
        return np.stack(value), np.stack(slope), np.stack(curvature)

    def extension(z, end, decay, limit, state):
        a0, a1, a2 = limit(np.full_like(z, xn[end]))
        d0, d1, d2 = state[0] - a0, state[1] - a1, state[2] - a2
        beta = d1 - decay * d0
        gamma = (d2 - 2 * decay * d1 + decay**2 * d0) / 2
        t = z - xn[end]
        return limit(z)[0] + np.exp(decay * t) * (d0 + beta * t + gamma * t * t)

    ends = {}
    for end, slope in ((0, slope_l), (-1, slope_r)):
        ends[end] = combine(*(v.reshape(shape) for v in (logc[..., end], slope, curv[..., end])))
    left = extension(np.minimum(x, xn[0]), 0, 3.0, limit_small_a, ends[0])
    tangent = (ends[-1][0][3], ends[-1][1][3])
    right = extension(np.maximum(x, xn[-1]), -1, -3.0, lambda z: limit_small_b(z, tangent), ends[-1])
    return np.where(x < xn[0], left, np.where(x > xn[-1], right, inner))


def numpy_flexibilities(a, b, shear_modulus, poisson_ratio, nodes):
    """Kalker's (1982) FASTSIM flexibilities L1 = 8a/(3 C11 G), L2 = 8a/(3 C22 G),
    L3 = pi a sqrt(a/b)/(4 C23 G) (m/Pa), the coefficients from numpy_kalker."""
    c = np.exp(numpy_kalker(a / b, poisson_ratio, nodes))
    return (
        8 * a / (3 * c[0] * shear_modulus),
        8 * a / (3 * c[1] * shear_modulus),
        math.pi * a * np.sqrt(a / b) / (4 * c[2] * shear_modulus),
    )


def numpy_tables(nx, ny, shape):
    """The element geometry of the grid fitted to the unit patch (a = b = 1), the same for every state
    (jaxcorr.creep.fastsim.patch_tables): step and midpoint of the loading length, a/step, pressure over
    the peak pressure (the exact element average), element area, contact mask; (ny, nx) each."""
    dx, dy = 2 / nx, 2 / ny
    x = 1 - (np.arange(nx) + 0.5) * dx
    y = -1 + (np.arange(ny) + 0.5) * dy
    half = np.sqrt(1 - y * y)[:, None]
    hi = np.clip(x + dx / 2, -half, half)
    lo = np.clip(x - dx / 2, -half, half)
    frac = (hi - lo) / dx
    if shape == "parabolic":
        integral = half * half * (hi - lo) - (hi * hi * hi - lo * lo * lo) / 3
    else:

        def prim(u):
            return (u * np.sqrt(np.maximum(half * half - u * u, 0.0)) + half * half * np.arcsin(u / half)) / 2

        integral = prim(hi) - prim(lo)
    contact = frac > 0
    pbar = np.where(contact, integral / np.where(contact, frac * dx, 1.0), 0.0)
    step = np.clip(half - x, 0.0, dx)
    inv = np.where(step > 0, 1 / np.where(step > 0, step, 1.0), 0.0)
    return x, y, step, x + step / 2, inv, pbar, frac * dx * dy, contact


def numpy_fastsim(xi, eta, phi, load, a, b, shear_modulus, poisson_ratio, nx, ny, shape, nodes):
    """Vectorised NumPy FASTSIM (element-averaged pressure; docs/contact.md) for states (n,): returns
    fx, fy, mz, power at unit speed. The same algorithm as jaxcorr's batch: the flexibilities of every
    state from the Kalker table (numpy_flexibilities; nodes: numpy_kalker_nodes()), the unit patch's
    element tables once, then the march over the columns on (states, strips) arrays, the column sums as
    matrix-vector products."""
    l1, l2, l3 = numpy_flexibilities(a, b, shear_modulus, poisson_ratio, nodes)
    x, y, step_t, mid_t, inv_t, p_t, area_t, contact_t = numpy_tables(nx, ny, shape)
    n = xi.shape[0]
    p0 = (2 / math.pi if shape == "parabolic" else 3 / (2 * math.pi)) * load / (a * b)
    bound0 = (MU * p0)[:, None]
    a_, b_ = a[:, None], b[:, None]
    inc_x = (xi / l1)[:, None] - (phi / l3)[:, None] * (b_ * y)  # (n, ny)
    inc_y = (eta / l2)[:, None]
    spin_a = (phi / l3 * a)[:, None]
    sx_scale, sy_scale = (l1 / a)[:, None], (l2 / a)[:, None]
    px = np.zeros((n, ny))
    py = np.zeros((n, ny))
    sum_x, sum_y, sum_mx, sum_my, sum_w = (np.zeros(n) for _ in range(5))
    for i in range(nx):
        inside = contact_t[:, i]
        step = a_ * step_t[:, i]
        hx = px + inc_x * step
        hy = py + (inc_y + spin_a * mid_t[:, i]) * step
        bound = bound0 * p_t[:, i]
        norm = np.sqrt(hx * hx + hy * hy)
        slip = inside & (norm > bound)
        f = np.where(slip, bound / np.where(slip, norm, 1.0), 1.0)
        px = np.where(inside, hx * f, 0.0)
        py = np.where(inside, hy * f, 0.0)
        sx = np.where(slip, sx_scale * inv_t[:, i] * (hx - px), 0.0)
        sy = np.where(slip, sy_scale * inv_t[:, i] * (hy - py), 0.0)
        area = area_t[:, i]
        ax = px @ area
        ay = py @ area
        sum_x += ax
        sum_y += ay
        sum_mx += x[i] * ay
        sum_my += px @ (y * area)
        sum_w += ((hx + px) * sx + (hy + py) * sy) @ area
    ab = a * b
    return ab * sum_x, ab * sum_y, ab * (a * sum_mx - b * sum_my), ab * sum_w / 2


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--states", type=int, default=100_000)
    p.add_argument("--nx", type=int, default=20)
    p.add_argument("--ny", type=int, default=20)
    p.add_argument("--repeats", type=int, default=5)
    p.add_argument("--pressure", choices=fs.PRESSURE_OPTIONS, default="elliptic")
    args = p.parse_args()
    rng = np.random.default_rng(1)
    n = args.states
    xi = rng.uniform(-3e-3, 3e-3, n)
    eta = rng.uniform(-2e-3, 2e-3, n)
    phi = rng.uniform(-2.0, 2.0, n)
    load = rng.uniform(5e4, 1.5e5, n)
    a = A * (load / 1e5) ** (1 / 3)
    b = B * (load / 1e5) ** (1 / 3)
    nodes = numpy_kalker_nodes()  # the table's spline constants (jaxcorr computes its own at import)

    def run_jax():
        r = fs.fastsim_batch(
            xi, eta, phi, load, a, b, MU, G, NU, nx=args.nx, ny=args.ny, pressure_shape=args.pressure
        )
        return jax.block_until_ready(r)

    def run_numpy():
        return numpy_fastsim(xi, eta, phi, load, a, b, G, NU, args.nx, args.ny, args.pressure, nodes)

    flex = jax.jit(lambda a, b: fs.flexibilities(0.0, 0.0, 0.0, a, b, G, NU))
    rj, rn = run_jax(), run_numpy()  # compilation, and the agreement
    times = {"jax": [], "numpy": [], "jax_flex": [], "numpy_flex": []}
    calls = {
        "jax": run_jax,
        "numpy": run_numpy,
        "jax_flex": lambda: jax.block_until_ready(flex(a, b)),
        "numpy_flex": lambda: numpy_flexibilities(a, b, G, NU, nodes),
    }
    flex(a, b)
    for _ in range(args.repeats):  # interleaved, so that a change of load affects both sides alike
        for key, fun in calls.items():
            t0 = time.perf_counter()
            fun()
            times[key].append(time.perf_counter() - t0)
    t_jax, t_np, t_flex, t_np_flex = (statistics.median(times[k]) for k in calls)
    diff = max(
        float(np.max(np.abs(np.asarray(getattr(rj, k)) - v)) / float(np.max(np.abs(v))))
        for k, v in zip(("fx", "fy", "mz", "power"), rn, strict=True)
    )
    flex_diff = max(
        float(np.max(np.abs(np.asarray(u) / v - 1)))
        for u, v in zip(flex(a, b), numpy_flexibilities(a, b, G, NU, nodes), strict=True)
    )
    elements = n * args.nx * args.ny
    flops = 50 * elements  # about 50 operations per element step: march, saturation (a sqrt, a divide), sums
    print(
        f"{n} states x {args.nx} x {args.ny} elements, {args.pressure} pressure, float64, "
        f"{os.cpu_count()} CPUs, median of {args.repeats}, "
        f"load average {os.getloadavg()[0]:.1f}"
    )
    print(
        f"NumPy vectorised FASTSIM  {t_np * 1e3:9.1f} ms   of which the flexibilities {t_np_flex * 1e3:.1f} ms"
    )
    print(
        f"JAX fastsim_batch         {t_jax * 1e3:9.1f} ms   of which the flexibilities {t_flex * 1e3:.1f} ms"
        f" (timed alone)   ratio {t_np / t_jax:.1f}x"
    )
    print(
        f"max relative difference {diff:.1e} (flexibilities {flex_diff:.1e}); ~{flops / 1e9:.2f} GFLOP per "
        f"batch, JAX {flops / t_jax / 1e9:.2f} GFLOP/s, NumPy {flops / t_np / 1e9:.2f} GFLOP/s"
    )


if __name__ == "__main__":
    main()
