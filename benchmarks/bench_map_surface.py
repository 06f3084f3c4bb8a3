"""Benchmark: a 512 x 512 map of the X2 track with the rail's longitudinal surface motion against the same
map with the rigid rail.

Run from the repository root:  python benchmarks/bench_map_surface.py

`jaxcorr.growth_map` on `x2_uic60` (30-70 m/s, 20-200 mm) with model.rail_longitudinal = rigid and
surface: first call (compilation included), then the median of 9 rounds after compilation, the two maps
called in turn in each round (benchmarks/timing.py). Target: surface / rigid <= 2.

Then the objective and its gradient with the surface term: `worst_growth` and `worst_growth_and_grad`
(every parameter of the System) on the same track at 30-70 m/s (5 speeds) x 20-200 mm (91 wavelengths),
median of 9 interleaved rounds after compilation. Target: gradient / objective <= 3.
"""

import os
import sys
import time

import jax

jax.config.update("jax_enable_x64", True)
import numpy as np  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, ROOT)
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

from timing import interleaved_median_times  # noqa: E402

import jaxcorr as jc  # noqa: E402
from jaxcorr.objectives import worst_growth, worst_growth_and_grad  # noqa: E402


def main():
    system = jc.load_preset("x2_uic60")
    speeds, waves = np.linspace(30.0, 70.0, 512), np.linspace(0.02, 0.2, 512)
    maps = {}
    for option in ("rigid", "surface"):
        s = jc.replace(system, {"model.rail_longitudinal": option})
        maps[option] = (lambda s: lambda: jc.growth_map(s, speeds, waves).min_re_w1.block_until_ready())(s)
        t0 = time.perf_counter()
        maps[option]()
        print(f"{option:<8} first call {time.perf_counter() - t0:.1f} s (compilation included)", flush=True)
    t = interleaved_median_times(maps, 9)
    for option, seconds in t.items():
        print(f"{option:<8} {seconds * 1e3:.1f} ms after compilation")
    print(f"surface / rigid {t['surface'] / t['rigid']:.2f}")

    cond = jc.Conditions(np.linspace(30.0, 70.0, 5), np.linspace(0.02, 0.2, 91))
    s = jc.replace(system, {"model.rail_longitudinal": "surface"})
    calls = {
        "objective": lambda: jax.block_until_ready(worst_growth(s, cond)),
        "gradient": lambda: jax.block_until_ready(worst_growth_and_grad(s, cond)),
    }
    for call in calls.values():
        call()
    t = interleaved_median_times(calls, 9)
    print(f"surface objective {t['objective'] * 1e3:.2f} ms, gradient {t['gradient'] * 1e3:.2f} ms")
    print(f"gradient / objective {t['gradient'] / t['objective']:.2f}")


if __name__ == "__main__":
    main()
