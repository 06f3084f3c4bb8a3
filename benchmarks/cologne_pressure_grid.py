"""The Cologne Egg study's creep law against its grid and pressure: the growth per wheelset passage of the
inner rail (leading wheelset, transient FASTSIM) in the 20, 31.5, 63 and 80 mm bands (band means of 5
wavelengths) and the growth peaks over 100-600 Hz (2 Hz steps), for the Hertz (elliptic) and Kalker's
parabolic pressure on grids 32, 48 and 64.

    PYTHONPATH=$PWD python benchmarks/cologne_pressure_grid.py [--grids 32,48,64]
"""

import argparse

import jax

jax.config.update("jax_enable_x64", True)

import numpy as np

from jaxcorr.validation import cologne, cologne_case
from jaxcorr.validation.peaks import local_maxima

BANDS = np.array([3, 5, 8, 9])  # 20, 31.5, 63, 80 mm


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--grids", default="32,48,64")
    args = p.parse_args()
    f = np.arange(100.0, 600.0, 2.0)
    print("pressure, grid | 20 mm | 31.5 mm | 63 mm | 80 mm | growth peaks 100-600 Hz")
    for pressure in ("elliptic", "parabolic"):
        for grid in (int(g) for g in args.grids.split(",")):
            s = cologne_case.rail_systems(0, grid=grid, pressure=pressure)["inner"]
            g = np.asarray(cologne.band_growth(s, BANDS, 5))
            peaks = local_maxima(f, np.asarray(cologne.growth_spectrum(s, f)))
            cells = " | ".join(f"{v:.3g}" for v in g)
            print(f"{pressure}, {grid} | {cells} | {', '.join(f'{x:.0f}' for x in peaks)} Hz", flush=True)


if __name__ == "__main__":
    main()
