"""The X2 study's key bands with and without the running surface's longitudinal motion.

Run from the repository root:  python benchmarks/x2_rail_longitudinal.py

Prints the growth exponent per wheelset passage (-, > 0 grows) in the study's key bands (31.6, 39.8, 50.1
and 63.1 mm; Johansson & Nielsen 2007, the X2 power bogie of two wheelsets 2.9 m apart at 200 km/h,
`jaxcorr.validation.x2.growth_per_pass`) for model.rail_longitudinal = rigid and surface, each band read
at its centre and by its energy, at three wheel positions in the bay (above a sleeper, 0.15 m, mid-span).
"""

import os
import sys

import jax

jax.config.update("jax_enable_x64", True)
import numpy as np  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))

import jaxcorr as jc  # noqa: E402
from jaxcorr.validation import x2  # noqa: E402


def main():
    system = jc.load_preset("x2_uic60")
    print("position (m)  rail       reading   key bands 31.6, 39.8, 50.1, 63.1 mm (growth per passage)")
    for position in (0.0, 0.15, 0.5 * float(system.track.spacing)):
        for option in ("rigid", "surface"):
            for reading in ("centre", "energy"):
                s = jc.replace(system, {"model.rail_longitudinal": option, "track.position": position})
                r = np.asarray(x2.growth_per_pass(s, band_reading=reading))
                print(
                    f"{position:<13.3f} {option:<10} {reading:<9} " + "  ".join(f"{x:+.2e}" for x in r),
                    flush=True,
                )


if __name__ == "__main__":
    main()
