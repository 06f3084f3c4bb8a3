"""The X2 time-domain forecast against its linear counterpart on the same Fourier components and grid.

One roughness forecast of the X2 case (:mod:`jaxcorr.validation.x2_case`: the power bogie's two wheelsets
at 200 km/h, Archard wear, ISO 3095 start, half a year per iteration) with the creep law ``--law`` on
``--grid`` x ``--grid`` elements, and :func:`jaxcorr.timedomain.forecast.linear_levels` of the linear
model the contact linearises to on the same grid (bay-averaged). Prints the level change of every band in
both and their difference (dB).

    PYTHONPATH=$PWD python benchmarks/x2_agreement.py [--law transient_fastsim|fastsim] [--years 1]
        [--seeds 0] [--grid 16]
"""

import argparse
import time

import jax

jax.config.update("jax_enable_x64", True)

import numpy as np

from jaxcorr.params import replace
from jaxcorr.timedomain.forecast import linear_levels, roughness_forecast
from jaxcorr.timedomain.validate import steady_linear
from jaxcorr.validation import x2_case as case


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--law", choices=("transient_fastsim", "fastsim"), default="transient_fastsim")
    p.add_argument("--years", type=int, default=1)
    p.add_argument("--seeds", default="0", help="comma-separated seeds of the random phases")
    p.add_argument("--grid", type=int, default=16)
    args = p.parse_args()
    seeds = tuple(int(s) for s in args.seeds.split(","))
    bands = case.BANDS
    # the time domain has no longitudinal surface motion: both sides on the rigid rail
    system, law = case.system(**{"model.rail_longitudinal": "rigid"}), case.wear_law()
    t0 = time.perf_counter()
    result = roughness_forecast(
        system,
        case.SPEED,
        bands,
        case.initial_levels(bands),
        args.years,
        case.passes_per_year(),
        iterations_per_year=2,
        seeds=seeds,
        law=law,
        wheel_offsets=case.SPACINGS,
        creep_law=args.law,
        patch_elements=(args.grid, args.grid),
        contact_force=False,
    )
    t_td = time.perf_counter() - t0
    linear = replace(steady_linear(system, 1e-6, args.law), {"model.creep_grid": args.grid})
    lin = linear_levels(linear, result, law)
    td_change = result.levels[-1] - result.levels[0]
    lin_change = lin[-1] - lin[0]
    print(
        f"X2, {args.law}, {args.grid} x {args.grid}, {args.years} yr, seeds {seeds}; time domain {t_td:.1f} s"
    )
    print("band  lambda (mm)  time domain (dB)  linear (dB)  difference (dB)")
    for k, lam, a, b in zip(bands, 1e3 * result.wavelengths, td_change, lin_change, strict=True):
        print(f"{k:4d}  {lam:11.1f}  {a:+16.4f}  {b:+11.4f}  {a - b:+15.4f}")
    print(
        f"largest difference {np.max(np.abs(td_change - lin_change)):.4f} dB, "
        f"largest linear change {np.max(np.abs(lin_change)):.4f} dB"
    )


if __name__ == "__main__":
    main()
