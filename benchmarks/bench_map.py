"""Benchmark: a 512 x 512 speed–wavelength map, its worst-growth gradient, and the flop floor.

Run from the repository root:  python benchmarks/bench_map.py   (add --quick for a smoke run)

Measured, in one process on one machine, after compilation, median of repeats (the map, its grid and
the baseline called in turn, round after round):
  * jaxcorr.growth_map (grid + per-speed minimum refined by Newton + lambda*) against the independent
    vectorised NumPy/SciPy implementation of the same formulas (tests/numpy_reference.py) followed by
    a per-speed argmin (no refinement, so the baseline does less work);
  * the envelope-theorem gradient of the worst growth (jax.grad of jaxcorr.worst_re_w1) against one
    forward map, and against central finite differences over every parameter (two maps each);
  * XLA's flop count per map point and the time floor it implies at this CPU's measured peak
    (a float64 matrix product) — the map is bound by transcendentals and memory, not flops.
"""

import argparse
import json
import os
import platform
import sys

import jax

jax.config.update("jax_enable_x64", True)
import jax.numpy as jnp  # noqa: E402
import numpy as np  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, "tests"))
sys.path.insert(0, ROOT)
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import numpy_reference as ref  # noqa: E402
from timing import interleaved_median_times, median_time  # noqa: E402

import jaxcorr as jc  # noqa: E402
from jaxcorr import _worst  # noqa: E402


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--n", type=int, default=512)
    ap.add_argument("--repeats", type=int, default=15)
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--json", help="write the results to this JSON file")
    a = ap.parse_args()
    n, reps = (64, 2) if a.quick else (a.n, a.repeats)

    system = jc.load_preset("afferrante2009")
    speeds = np.linspace(10.0, 60.0, n)
    waves = np.linspace(0.02, 0.2, n)
    p = ref.table1()
    res = {
        "n_speeds": n,
        "n_wavelengths": n,
        "points": n * n,
        "repeats": reps,
        "cpu": platform.processor() or platform.machine(),
        "cores": os.cpu_count(),
        "jax": jax.__version__,
        "numpy": np.__version__,
    }

    def numpy_map():
        re = ref.w1(p, speeds[:, None], waves[None, :]).real
        i = np.argmin(re, axis=1)
        return re, waves[i]

    def jax_map():
        return jc.growth_map(system, speeds, waves).min_re_w1.block_until_ready()

    grid_only = _worst.grid  # Re(W1) only, wavelength-major layout
    sv, sl = jnp.asarray(speeds), jnp.asarray(waves)

    def jax_grid():
        return grid_only(system, sv, sl).block_until_ready()

    # agreement of the two implementations on this grid
    re_np, _ = numpy_map()
    m = jc.growth_map(system, speeds, waves)
    res["max_rel_diff_vs_numpy"] = float(np.max(np.abs(np.asarray(m.re_w1) - re_np)) / np.max(np.abs(re_np)))

    # the three in turn, round after round (timing.interleaved_median_times)
    t = interleaved_median_times({"numpy": numpy_map, "map": jax_map, "grid": jax_grid}, reps)
    res["numpy_map_s"], res["jax_map_s"], res["jax_grid_only_s"] = t["numpy"], t["map"], t["grid"]
    res["speedup_map"] = res["numpy_map_s"] / res["jax_map_s"]
    res["speedup_grid_only"] = res["numpy_map_s"] / res["jax_grid_only_s"]

    # compile once per shape
    def cache_size():
        return _worst.grid._cache_size() + _worst.summarise._cache_size()

    before = cache_size()
    for tau in (0.2, 0.3, 0.4):
        jc.growth_map(jc.replace(system, {"contact.tractive_ratio": tau}), speeds, waves)
    res["recompilations_for_3_new_parameter_values"] = cache_size() - before

    # gradient of the worst growth: envelope theorem vs one forward map vs finite differences
    grad_fn = jax.grad(lambda s: jc.worst_re_w1(s, speeds, waves))

    def jax_grad():
        return jax.block_until_ready(grad_fn(system))

    res["grad_s"] = median_time(jax_grad, reps)
    res["grad_over_forward"] = res["grad_s"] / res["jax_map_s"]
    ones = jnp.ones(())

    def jax_vjp():
        value, pullback = jax.vjp(lambda s: jc.worst_re_w1(s, speeds, waves), system)
        return jax.block_until_ready(pullback(ones))

    res["value_and_grad_by_vjp_s"] = median_time(jax_vjp, reps)
    res["vjp_over_forward"] = res["value_and_grad_by_vjp_s"] / res["jax_map_s"]
    paths = jc.parameter_paths(system, include_static=False)
    g = grad_fn(system)
    fd_errs = {}
    paths = [p for p in paths if np.size(jc.get(system, p)) == 1]  # scalars (no wheel-mode lists)
    for path in paths:
        x = float(jc.get(system, path))
        if x == 0 or not np.isfinite(x):  # on the edge of its range (rail.loss_factor = 0, a rigid
            continue  # axle's torsional stiffness = inf): no central difference
        h = 1e-5 * abs(x)
        fp = float(jc.worst_re_w1(jc.replace(system, {path: x + h}), speeds, waves))
        fm = float(jc.worst_re_w1(jc.replace(system, {path: x - h}), speeds, waves))
        fd = (fp - fm) / (2 * h)
        fd_errs[path] = abs(float(jc.get(g, path)) - fd) / max(abs(fd), 1e-300)
    res["grad_vs_fd_max_rel_err"] = max(fd_errs.values())
    res["fd_checked_parameters"] = len(fd_errs)
    res["fd_gradient_maps"] = 2 * len(paths)
    res["fd_over_grad"] = 2 * len(paths) * res["jax_map_s"] / res["grad_s"]

    # flops per point (XLA cost analysis of the grid) and the floor at the measured peak
    cost = grid_only.lower(system, sv, sl).compile().cost_analysis()
    cost = cost[0] if isinstance(cost, (list, tuple)) else cost
    res["xla_flops_per_point"] = float(cost.get("flops", float("nan"))) / (n * n)
    res["xla_transcendentals_per_point"] = float(cost.get("transcendentals", float("nan"))) / (n * n)
    k = 2048
    A = np.random.default_rng(0).standard_normal((k, k))
    t_mm = median_time(lambda: A @ A, 3)
    res["measured_peak_gflops_f64_matmul"] = 2 * k**3 / t_mm / 1e9
    res["flop_floor_s"] = res["xla_flops_per_point"] * n * n / (res["measured_peak_gflops_f64_matmul"] * 1e9)
    res["jax_grid_over_flop_floor"] = res["jax_grid_only_s"] / res["flop_floor_s"]

    for key, val in res.items():
        print(f"{key:45s} {val:.4g}" if isinstance(val, float) else f"{key:45s} {val}")
    if a.json:
        with open(a.json, "w") as fh:
            json.dump(res, fh, indent=1)


if __name__ == "__main__":
    main()
