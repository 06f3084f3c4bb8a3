"""Benchmark: the six-year time-domain roughness forecast of the X2 study.

Run from the repository root:  python benchmarks/bench_x2_timedomain.py [--quick]

The whole of :func:`jaxcorr.validation.x2_timedomain.run` (the power bogie's two wheelsets on the X2 track at
200 km/h, transient FASTSIM, Archard wear, three seeds, 13 bands, six years at half a year and at one year
per iteration, plus the linear forecast it is compared with), wall time from a fresh process (compilation
included, as a user meets it), against the floor of 10 minutes. Baseline in the same run: one pass of the
same plan after compilation, so that the loop's time can be read as a number of passes.
"""

import os
import sys
import time

import jax

jax.config.update("jax_enable_x64", True)
import jax.numpy as jnp  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))  # this checkout first
import jaxcorr  # noqa: E402
from jaxcorr.timedomain import integrate as ig  # noqa: E402
from jaxcorr.timedomain.forecast import default_f_max, default_travel  # noqa: E402
from jaxcorr.validation import x2_case as case  # noqa: E402
from jaxcorr.validation import x2_timedomain as x2td  # noqa: E402

assert os.path.dirname(os.path.dirname(os.path.abspath(__file__))) in jaxcorr.__file__, jaxcorr.__file__

FLOOR_S = 600.0


def main(quick: bool) -> None:
    t0 = time.perf_counter()
    lines = []
    spectra, statements, _ = x2td.run(quick=quick, progress=lines.append)
    loop = time.perf_counter() - t0
    print(f"x2_timedomain.run(quick={quick}): {loop:.1f} s (floor {FLOOR_S:.0f} s), {len(lines)} iterations")
    bands = case.KEY_BANDS if quick else case.BANDS
    travel = default_travel(case.SPEED, bands, case.SPACINGS, 0.03, float(case.system().track.spacing))
    plan = ig.make_plan(
        case.system(),
        case.SPEED,
        travel,
        wheel_offsets=case.SPACINGS,
        creep_law=x2td.CREEP_LAW,
        f_max_hz=default_f_max(case.SPEED, bands),
    )
    profile = jnp.zeros(plan.profile_positions().size)
    jax.block_until_ready(ig.simulate(case.system(), plan, profile))
    t1 = time.perf_counter()
    jax.block_until_ready(ig.simulate(case.system(), plan, profile + 1e-9))
    one = time.perf_counter() - t1
    print(
        f"one pass ({plan.n_steps} steps of {plan.dt:.3g} s, {plan.n_modes} modes): {one:.2f} s; loop = {loop / one:.0f} passes"
    )
    for s in statements:
        print(f"- {s.statement}: {s.ours} [{s.reproduced}]")


if __name__ == "__main__":
    main("--quick" in sys.argv[1:])
