"""The moving-load slip that the stationary linear model leaves out, on the X2 track at 200 km/h.

Run from the repository root:  python benchmarks/x2_moving_load.py

One wheel of `x2_uic60` with `model.rail_longitudinal = "surface"`, 0.15 m into the bay, 55.6 m/s: W1 of
`jaxcorr.response` (stationary receptances) against `jaxcorr.timedomain.validate.convected_response` (the
longitudinal rows of the surface receptance to first order in the load's speed, the reference the time
domain agrees with), at the four key bands of the X2 study and 80 mm. Prints |W1 ratio| and its phase.
"""

import os
import sys

import jax

jax.config.update("jax_enable_x64", True)
import numpy as np  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))

import jaxcorr as jc  # noqa: E402
from jaxcorr.timedomain.validate import convected_response  # noqa: E402

SPEED = 55.6  # m/s, 200 km/h
WAVELENGTHS = np.array([0.0316, 0.0398, 0.0501, 0.0631, 0.08])


def main():
    system = jc.load_preset("x2_uic60", {"model.rail_longitudinal": "surface", "track.position": 0.15})
    stationary = np.asarray(jc.response(system, SPEED, WAVELENGTHS).w1)
    moving = convected_response(system, SPEED, WAVELENGTHS)["w1"]
    print("wavelength_mm  re_w1_stationary_W  re_w1_first_order_W  abs_ratio  phase_deg")
    for lam, a, b in zip(WAVELENGTHS, stationary, moving, strict=True):
        r = b / a
        print(
            f"{lam * 1e3:13.1f}  {a.real:+18.4e}  {b.real:+19.4e}  {abs(r):9.3f}  {np.degrees(np.angle(r)):+9.1f}"
        )


if __name__ == "__main__":
    main()
