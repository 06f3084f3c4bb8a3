"""The FASTSIM creep laws of the time domain against the linear (frequency-domain) model with the same
law: the validation table of :func:`jaxcorr.timedomain.validate.validation_table` on the case of
docs/timedomain.md (the well-damped test track of tests/timedomain_systems.py, 30 m/s, a 0.1 um ripple,
0.03 s of settling, 5 m margins), at 300, 800 and 1500 Hz.

Run from the repository root:
    python benchmarks/validate_fastsim_laws.py [--grid 16] [--laws fastsim,transient_fastsim] [--ripple-um 0.1]

--grid sets model.creep_grid, the n x n elements on the static patch that both domains use (the
transient law takes more along, and then as many across, where its step rule needs them). Prints,
per law and quantity, |X1_sim|/|X1_lin| - 1 (%) and arg(X1_sim/X1_lin) (deg) against the
frequency-domain law, and against the law linearised on the pass's own grid. The target is 3 % and
3 deg. An accuracy check, not a timing: the wall time is printed for orientation only.
"""

import argparse
import os
import sys
import time

import jax

jax.config.update("jax_enable_x64", True)
import numpy as np  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, ROOT)
sys.path.insert(0, os.path.join(ROOT, "tests"))
from timedomain_systems import validation_system  # noqa: E402

import jaxcorr as jc  # noqa: E402
from jaxcorr.timedomain import validate as va  # noqa: E402

FREQUENCIES_HZ = (300.0, 800.0, 1500.0)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--grid", type=int, default=16, help="model.creep_grid (default 16)")
    parser.add_argument("--laws", default="fastsim,transient_fastsim")
    parser.add_argument("--ripple-um", type=float, default=0.1, help="ripple amplitude (um, default 0.1)")
    args = parser.parse_args()
    system = jc.replace(validation_system(), {"model.creep_grid": args.grid})
    for law in args.laws.split(","):
        t0 = time.perf_counter()
        v = va.validation_table(
            system,
            30.0,
            list(FREQUENCIES_HZ),
            amplitude=args.ripple_um * 1e-6,
            margin=5.0,
            settle_time=0.03,
            creep_law=law,
        )
        n = va.static_elements(system, v.plan.patch)
        print(
            f"{law}: {n} x {n} elements on the static patch; {v.reference}; {time.perf_counter() - t0:.0f} s"
        )
        worst = [0.0, 0.0]
        for key in v.sim:
            mag, phase = v.magnitude_error[key], v.phase_error_deg[key]
            own = v.patch[key]
            worst = [max(worst[0], np.max(np.abs(mag))), max(worst[1], np.max(np.abs(phase)))]
            row = "  ".join(f"{m * 100:+.2f} % / {p:+.2f} deg" for m, p in zip(mag, phase, strict=True))
            mine = "  ".join(f"{(abs(r) - 1) * 100:+.2f} % / {np.degrees(np.angle(r)):+.2f} deg" for r in own)
            print(f"  {key:7s} vs frequency domain: {row} | vs own linearisation: {mine}")
        print(f"  largest: {worst[0] * 100:.2f} % / {worst[1]:.2f} deg (target 3 % / 3 deg)")


if __name__ == "__main__":
    main()
