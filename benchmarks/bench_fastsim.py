"""Steady FASTSIM on 10^5 contact states: the JAX batch entry point against a vectorised NumPy FASTSIM
(the same algorithm and grid: the unit patch's element tables once, then the march over the columns in a
Python loop on (states, strips) arrays).

    PYTHONPATH=$PWD python benchmarks/bench_fastsim.py [--states 100000] [--nx 20] [--ny 20]

Prints the median times after compilation, the ratio, the agreement and a flop estimate.
"""

import argparse
import math
import os
import sys

import jax
import numpy as np

jax.config.update("jax_enable_x64", True)
sys.path.insert(0, os.path.dirname(__file__))

from timing import median_time

from jaxcorr.creep import fastsim as fs

A, B, MU, G, NU = 6e-3, 4e-3, 0.3, 8e10, 0.28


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


def numpy_fastsim(xi, eta, phi, load, a, b, l1, l2, l3, nx, ny, shape="elliptic"):
    """Vectorised NumPy FASTSIM (element-averaged pressure; docs/contact.md) for states (n,): returns
    fx, fy, mz, power at unit speed. The same algorithm as jaxcorr's batch: the unit patch's element
    tables once, then the march over the columns on (states, strips) arrays, the column sums as
    matrix-vector products."""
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
    l1, l2, l3 = (np.asarray(v) for v in fs.creepage_flexibilities(a, b, G, NU))

    def run_jax():
        r = fs.fastsim_batch(
            xi, eta, phi, load, a, b, MU, G, NU, nx=args.nx, ny=args.ny, pressure_shape=args.pressure
        )
        return jax.block_until_ready(r)

    def run_numpy():
        return numpy_fastsim(xi, eta, phi, load, a, b, l1, l2, l3, args.nx, args.ny, args.pressure)

    flex = jax.jit(lambda a, b: fs.flexibilities(0.0, 0.0, 0.0, a, b, G, NU))

    t_jax = median_time(run_jax, args.repeats)
    t_flex = median_time(lambda: jax.block_until_ready(flex(a, b)), args.repeats)
    t_np = median_time(run_numpy, args.repeats)
    rj, rn = run_jax(), run_numpy()
    diff = max(
        float(np.max(np.abs(np.asarray(getattr(rj, k)) - v)) / float(np.max(np.abs(v))))
        for k, v in zip(("fx", "fy", "mz", "power"), rn, strict=True)
    )
    elements = n * args.nx * args.ny
    flops = 50 * elements  # about 50 operations per element step: march, saturation (a sqrt, a divide), sums
    print(
        f"{n} states x {args.nx} x {args.ny} elements, {args.pressure} pressure, float64, "
        f"{os.cpu_count()} CPUs, "
        f"load average {os.getloadavg()[0]:.1f}"
    )
    print(f"NumPy vectorised FASTSIM  {t_np * 1e3:9.1f} ms")
    print(f"JAX fastsim_batch         {t_jax * 1e3:9.1f} ms   ratio {t_np / t_jax:.1f}x")
    print(f"  of which the flexibilities L1, L2, L3 (given to the NumPy baseline) {t_flex * 1e3:.1f} ms")
    print(
        f"max relative difference {diff:.1e}; ~{flops / 1e9:.2f} GFLOP per batch, "
        f"JAX {flops / t_jax / 1e9:.2f} GFLOP/s, NumPy {flops / t_np / 1e9:.2f} GFLOP/s"
    )


if __name__ == "__main__":
    main()
