"""Measure the peak host memory of the stages of the ``jaxcorr`` commands, per grid point, for the
constants of the command line's resource guard (jaxcorr/cli/resources.py).

Run from the repository root, one stage and size per process (the peak resident set is a process-wide
maximum), at two sizes; the slope between them is the memory per point:

    python benchmarks/bench_cli_memory.py compute 400 361     # growth_map on 400 x 361 points
    python benchmarks/bench_cli_memory.py compute 1600 361

Stages: compute N_S N_L [PRESET] (growth_map on the full grid), grad N_S N_L (reverse-mode gradient of
the worst growth), figure N_S N_L (the map figure saved as PNG, from a synthetic map), csv N_S N_L (the
map's CSV), npz N_S N_L, sweep N_SYS N_S N_L (a one-parameter sweep), stability N_S N_T (the stability
map), simulate TRAVEL_M (one time-domain pass at 30 m/s), forecast YEARS (forecast figure and CSV),
receptance N_F. Prints one JSON line: the stage, its arguments, the peak resident set after the start-up
and a small warm-up, and the peak after the measured stage (bytes).
"""

import json
import os
import resource
import sys
import tempfile

import jax

jax.config.update("jax_enable_x64", True)
import numpy as np  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, ROOT)

import jaxcorr as jc  # noqa: E402
from jaxcorr.growth import GrowthMap  # noqa: E402
from jaxcorr.outputs import write_csv, write_map_data  # noqa: E402
from jaxcorr.plots import (  # noqa: E402
    forecast_figure,
    map_figure,
    receptance_figure,
    save_figure,  # noqa: E402
)


def peak():
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024


def grid(n_s, n_l):
    return np.linspace(10, 60, n_s), np.linspace(0.02, 0.2, n_l)


def synthetic_map(n_s, n_l):
    v, lam = grid(n_s, n_l)
    re = np.sin(v[:, None] / 7) * np.cos(lam[None, :] * 50) - 0.1
    return GrowthMap(v, lam, re, re.min(axis=1), lam[re.argmin(axis=1)], v / lam[re.argmin(axis=1)])


def stage(name, args, tmp):
    system = jc.load_preset(args[2] if name == "compute" and len(args) > 2 else "afferrante2009")
    if name == "compute":
        jc.growth_map(system, *grid(int(args[0]), int(args[1]))).re_w1.block_until_ready()
    elif name == "grad":
        g = jax.grad(jc.worst_re_w1)(system, *grid(int(args[0]), int(args[1])))
        jax.block_until_ready(g)
    elif name in ("figure", "csv", "npz"):
        m = synthetic_map(int(args[0]), int(args[1]))
        if name == "figure":
            save_figure(map_figure(m, "memory"), os.path.join(tmp, "m.png"))
        else:
            write_map_data(os.path.join(tmp, f"m.{name}"), m)
    elif name == "sweep":
        from jaxcorr.sweep import product_sweep

        values = {"contact.tractive_ratio": np.linspace(0.2, 0.6, int(args[0]))}
        product_sweep(system, values, *grid(int(args[1]), int(args[2])))
    elif name == "stability":
        from jaxcorr.stability import stability_map

        sm = stability_map(system, np.linspace(5, 60, int(args[0])), np.linspace(0.9, 0.999, int(args[1])))
        jax.block_until_ready(sm)
    elif name == "simulate":
        from jaxcorr.timedomain import study

        study.run(jc.load_preset("grassie_br_concrete"), 30.0, float(args[0]))
    elif name == "forecast":
        from jaxcorr import evolution as ev
        from jaxcorr.cli.report import forecast_columns

        traffic, law = ev.read_traffic(ev.example_traffic_path(), system)
        bands = list(range(16, -6, -1))
        f = ev.forecast(traffic, bands, ev.initial_levels(bands, None), int(args[0]), 50e-6, law)
        lam = np.asarray(f.wavelengths)
        fig = forecast_figure(lam, f.years, f.levels, lam, np.asarray(f.levels[0]), 30.0, "memory")
        save_figure(fig, os.path.join(tmp, "f.png"))
        write_csv(os.path.join(tmp, "f.csv"), forecast_columns(f, np.zeros(len(bands)), traffic))
    elif name == "receptance":
        from jaxcorr.receptances import receptance_curves

        freq = np.geomspace(20, 3000, int(args[0]))
        curves = {k: np.asarray(v) for k, v in receptance_curves(system.track, 2 * np.pi * freq).items()}
        save_figure(receptance_figure(freq, curves, "memory"), os.path.join(tmp, "h.png"))
    else:
        raise SystemExit(f"unknown stage {name}")


def main():
    name, args = sys.argv[1], sys.argv[2:]
    with tempfile.TemporaryDirectory() as tmp:
        warm = {"simulate": ["2"], "forecast": ["2"], "receptance": ["10"], "sweep": ["2", "3", "5"]}
        stage(name, warm.get(name, ["3", "5"] + args[2:]), tmp)  # imports, first compilation
        base = peak()
        stage(name, args, tmp)
        print(json.dumps({"stage": name, "args": args, "base_rss": base, "peak_rss": peak()}))


if __name__ == "__main__":
    main()
