"""Benchmark: a 10-year roughness forecast of a 3-class traffic mix over 25 one-third-octave bands
(target: < 5 s on this CPU after compilation).

Run from the repository root:  python benchmarks/bench_forecast.py   (add --quick for a smoke run)

The mix is the shipped example (jaxcorr/traffic/example.toml: X2 power bogies of two interacting
wheelsets 2.9 m apart, intercity coaches, freight locomotives; 7 speeds in all) on the x2_uic60 track
(discrete supports), bands k = -9 ... 15 (1.26 mm to 316 mm), a flat 0 dB initial spectrum.
Measured in one process, median of repeats: the first call (compilation included), the jitted
forecast after compilation (checks, transfer and all), and as the baseline the same forecast evaluated
op by op (jax.disable_jit); the compiled core alone with its XLA operation count; plus the gradient
of the first band's years-to-threshold with respect to the pad stiffness. The result is checked against
a year-by-year NumPy stepping of the growth factors.
"""

import argparse
import dataclasses
import json
import os
import sys
import time

import jax

jax.config.update("jax_enable_x64", True)
import numpy as np  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, ROOT)
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from timing import median_time  # noqa: E402

import jaxcorr as jc  # noqa: E402
from jaxcorr import evolution as ev  # noqa: E402

BANDS = np.arange(15, -10, -1)  # 25 bands, 316 mm ... 1.26 mm
YEARS = 10


def main(argv=None):
    ap = argparse.ArgumentParser()
    ap.add_argument("--quick", action="store_true")
    args = ap.parse_args(argv)
    repeats = 3 if args.quick else 15
    base = jc.load_preset("x2_uic60")
    traffic, law = ev.read_traffic(ev.example_traffic_path(), base)
    levels0 = np.zeros(BANDS.size)

    def run():
        f = ev.forecast(traffic, BANDS, levels0, YEARS, law=law)
        f.levels.block_until_ready()
        return f

    t0 = time.perf_counter()
    f = run()
    first = time.perf_counter() - t0
    jitted = median_time(run, repeats)
    # the compiled core alone (no input checks, no Python-side packing) and its XLA operation count
    import jax.numpy as jnp

    core_args = (
        tuple(traffic),
        jnp.asarray(jc.roughness.band_wavelengths(BANDS)),
        jnp.asarray(levels0),
        jnp.arange(YEARS + 1.0),
        ev.DEFAULT_THRESHOLD,
        law,
    )
    core = median_time(lambda: ev._forecast_arrays(*core_args)[2].block_until_ready(), repeats)
    cost = ev._forecast_arrays.lower(*core_args).compile().cost_analysis()
    cost = cost[0] if isinstance(cost, list) else cost

    with jax.disable_jit():
        eager = median_time(run, max(1, repeats // 5))

    # independent check: step the per-passage growth factors year by year in NumPy
    exps = np.asarray(f.exponents)
    passes = np.array([c.passes_per_year for c in traffic])
    amp = np.ones(BANDS.size)
    for _ in range(YEARS):
        amp = amp * np.prod(np.exp(exps) ** passes[:, None], axis=0)
    err = float(np.max(np.abs(20 * np.log10(amp) - np.asarray(f.levels[-1]))))

    def years_first_band(kp):
        mix = tuple(
            dataclasses.replace(c, system=jc.replace(c.system, {"track.pad_stiffness": kp})) for c in traffic
        )
        return ev.years_to_threshold(mix, jc.roughness.band_wavelengths(BANDS[:1]), levels0[:1], law=law)[0]

    grad = jax.jit(jax.grad(years_first_band))
    t0 = time.perf_counter()
    g = float(grad(120e6))
    grad_first = time.perf_counter() - t0
    grad_time = median_time(lambda: grad(120e6).block_until_ready(), repeats)

    result = {
        "bands": int(BANDS.size),
        "classes": len(traffic),
        "years": YEARS,
        "speeds": int(sum(len(c.speeds) for c in traffic)),
        "first_call_s": first,
        "forecast_after_compilation_s": jitted,
        "compiled_core_s": core,
        "core_flops": cost.get("flops"),
        "core_transcendentals": cost.get("transcendentals"),
        "eager_baseline_s": eager,
        "speedup_vs_eager": eager / jitted,
        "stepping_max_abs_diff_db": err,
        "grad_first_call_s": grad_first,
        "grad_after_compilation_s": grad_time,
        "d_years_d_pad_stiffness_per_MN_m": g * 1e6,
        "years_to_threshold_min": float(np.min(np.asarray(f.years_to_threshold))),
    }
    print(json.dumps(result, indent=2))
    return result


if __name__ == "__main__":
    main()
