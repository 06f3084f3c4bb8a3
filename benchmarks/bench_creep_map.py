"""Benchmark: the cost of a 512 x 512 growth map for each creep law (``model.creep``), relative to the
Carter map in the same run.

Run from the repository root:  python benchmarks/bench_creep_map.py   (add --quick for a smoke run)

Measured, in one process, after compilation (one warm-up call per option), median of repeats:
jaxcorr.growth_map (grid + per-speed minimum refined by Newton + lambda*) of the Table 1 system at
tau = 0.5 with lateral creepage 2e-4 and spin 0.1 1/m, for every option of CREEP_OPTIONS, and its
ratio to the Carter map. The FASTSIM coefficients depend on neither the speed nor the wavelength
("fastsim") or on the wavelength only ("transient_fastsim"), so they are computed once per map or once
per wavelength, not per grid point; the target is a ratio <= 5.
"""

import argparse
import json
import os
import platform
import sys

import jax

jax.config.update("jax_enable_x64", True)
import numpy as np  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, ROOT)
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from timing import median_time  # noqa: E402

import jaxcorr as jc  # noqa: E402
from jaxcorr.params import CREEP_OPTIONS  # noqa: E402

TARGET_RATIO = 5.0


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--n", type=int, default=512)
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--json", help="write the results to this JSON file")
    a = ap.parse_args()
    n, reps = (64, 2) if a.quick else (a.n, a.repeats)
    base = jc.load_preset(
        "afferrante2009",
        {"contact.tractive_ratio": 0.5, "contact.lateral_creepage": 2e-4, "contact.spin": 0.1},
    )
    speeds = np.linspace(10.0, 60.0, n)
    waves = np.linspace(0.02, 0.2, n)
    res = {
        "points": n * n,
        "repeats": reps,
        "cpu": platform.processor() or platform.machine(),
        "cores": os.cpu_count(),
        "jax": jax.__version__,
    }
    times = {}
    for creep in CREEP_OPTIONS:
        system = jc.replace(base, {"model.creep": creep})

        def run(system=system):
            return jc.growth_map(system, speeds, waves).min_re_w1.block_until_ready()

        run()  # compile
        times[creep] = median_time(run, reps)
        res[f"{creep}_s"] = times[creep]
    for creep in CREEP_OPTIONS:
        res[f"{creep}_over_carter"] = times[creep] / times["carter"]
    res["target_ratio"] = TARGET_RATIO
    for k, v in res.items():
        print(f"{k}: {v:.4g}" if isinstance(v, float) else f"{k}: {v}")
    if a.json:
        with open(a.json, "w") as f:
            json.dump(res, f, indent=2)


if __name__ == "__main__":
    main()
