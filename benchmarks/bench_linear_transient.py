"""The linearised transient FASTSIM for 512 wavelengths against the time-marched rolling transfer.

    PYTHONPATH=$PWD python benchmarks/bench_linear_transient.py [--zetas 512] [--nx 40] [--ny 20]

Afferrante & Ciavarella (2009) Table 1 system, Hertz (elliptic) pressure. Prints the first call of
``linear_transient`` (compilation included), its median after compilation for ``--zetas`` values of
zeta in [0.05, 10], and, in the same run, ``rolling_transfer`` (which compiles at every call) for four
wavelengths at amplitude 0.001, with the largest difference of the four ratios.
"""

import argparse
import os
import sys
import time

import jax
import numpy as np

jax.config.update("jax_enable_x64", True)
sys.path.insert(0, os.path.dirname(__file__))

from timing import median_time

import jaxcorr as jc
from jaxcorr.creep import linear_transient as lt
from jaxcorr.creep import transfer as tf
from jaxcorr.creep.fastsim import patch_grid


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--zetas", type=int, default=512)
    parser.add_argument("--nx", type=int, default=40)
    parser.add_argument("--ny", type=int, default=20)
    args = parser.parse_args()
    system = jc.load_preset("afferrante2009")
    s = tf.setup(system)
    grid = {"nx": args.nx, "ny": args.ny}
    xi0 = tf.mean_creepage(s, patch_grid(s.a0, s.b, args.nx, args.ny))
    zeta = np.geomspace(0.05, 10.0, args.zetas)

    def run(z=zeta):
        r = lt.linear_transient(
            xi0, s.eta, s.phi, s.load, s.a0, s.b, s.friction, s.shear_modulus, s.poisson_ratio, z, **grid
        )
        return jax.block_until_ready(r)

    t0 = time.perf_counter()
    run()
    first = time.perf_counter() - t0
    median = median_time(run, 5)
    print(f"linear_transient, {args.zetas} zetas, {args.nx} x {args.ny}: first call {first:.2f} s, "
          f"then median {1e3 * median:.1f} ms ({1e6 * median / args.zetas:.1f} us per zeta)")  # fmt: skip

    few = np.array([0.5, 1.0, 2.0, 5.0])
    lam = 4 * np.pi * s.a0 / few
    t0 = time.perf_counter()
    march = tf.rolling_transfer(system, lam, "load", amplitude=0.001, **grid)
    marched = time.perf_counter() - t0
    lin = lt.transfer_ratios(run(few), "load")
    diff = max(np.abs(np.asarray(getattr(lin, n)) - getattr(march, n)).max() for n in ("force", "wear"))
    print(f"rolling_transfer, 4 zetas (0.5 to 5), load drive: {marched:.2f} s per call "
          f"({marched / 4:.2f} s per zeta); per zeta {marched / 4 / (median / args.zetas):.0f} x the "
          f"linearisation; largest difference of force and wear ratios {diff:.1e}")  # fmt: skip
    print(f"load average {os.getloadavg()[0]:.1f} (2 cores shared with other sessions)")


if __name__ == "__main__":
    main()
