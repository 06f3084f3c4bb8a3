"""Grid convergence of the transient FASTSIM wear (docs/contact.md, "The energy that leaves the patch").

Default: W_P (load-driven wear) and W_Omega of :func:`jaxcorr.creep.linear_transient.linear_transient`
on n x n elements, relative to the finest grid, on the time-domain validation track (tau = 0.5, 30 m/s)
at the given frequencies. ``--balance``: steady FASTSIM's element power over the creepage power
V xi Fx, without and with the released energy booked (``fastsim_on_grid(..., release=True)``).

    PYTHONPATH=. python benchmarks/transient_wear_convergence.py [--grids 16,24,32,48,64,96,128]
        [--freqs 300,800,1500,2200,2780] [--balance]
"""

from __future__ import annotations

import argparse
import math
import sys
from pathlib import Path

import jax

jax.config.update("jax_enable_x64", True)

import jax.numpy as jnp  # noqa: E402
import numpy as np  # noqa: E402

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))

from jaxcorr.creep import fastsim as fs  # noqa: E402
from jaxcorr.creep import linear_transient as lt  # noqa: E402
from jaxcorr.creep import transfer as tf  # noqa: E402


def convergence(grids: list[int], freqs: np.ndarray, speed: float = 30.0) -> None:
    from timedomain_systems import validation_system

    s = tf.setup(validation_system())
    zeta = 4 * math.pi * s.a0 / (speed / freqs)
    print("zeta", np.round(zeta, 3))
    res = {}
    for n in grids:
        xi0 = tf.mean_creepage(s, fs.patch_grid(s.a0, s.b, n, n), "three", "elliptic")
        r = lt.linear_transient(
            xi0, s.eta, s.phi, s.load, s.a0, s.b, s.friction, s.shear_modulus, s.poisson_ratio, zeta,
            nx=n, ny=n,
        )  # fmt: skip
        res[n] = (np.asarray(r.load.wear), np.asarray(r.creepage.wear / xi0), float(r.mean.wear))
    ref = res[grids[-1]]
    for n in grids:
        wp, wo, m = res[n]
        mag = " / ".join(f"{100 * (abs(x) / abs(y) - 1):+.1f}" for x, y in zip(wp, ref[0], strict=True))
        arg = " / ".join(f"{np.degrees(np.angle(x / y)):+.1f}" for x, y in zip(wp, ref[0], strict=True))
        om = " / ".join(f"{100 * (abs(x) / abs(y) - 1):+.2f}" for x, y in zip(wo, ref[1], strict=True))
        print(
            f"n={n:4d} |W_P| {mag} %  arg {arg} deg | |W_O| {om} % | mean wear {100 * (m / ref[2] - 1):+.2f} %"
        )


def balance(grids: list[int]) -> None:
    a, b, load, mu, g, nu = 6e-3, 4e-3, 1e5, 0.3, 8e10, 0.28
    for shape in fs.PRESSURE_OPTIONS:
        for xi in (2e-4, 1e-3):
            for n in grids:
                fitted = fs.patch_grid(a, b, n, n)
                grid = fitted._replace(x=jnp.concatenate([fitted.x, fitted.x[-1:] - fitted.dx]))
                flex = fs.flexibilities(xi, 0.0, 0.0, a, b, g, nu)
                out = [
                    fs.fastsim_on_grid(
                        xi, 0.0, 0.0, load, a, b, mu, flex, grid, pressure_shape=shape, release=r
                    )
                    for r in (False, True)
                ]
                ratios = [float(o.power / (xi * o.fx)) for o in out]
                print(
                    f"{shape:9s} xi {xi:.0e} n {n:4d}: slip only {ratios[0]:.3f}, slip + release {ratios[1]:.3f}"
                )


if __name__ == "__main__":
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--grids", default="16,24,32,48,64,96,128")
    ap.add_argument("--freqs", default="300,800,1500,2200,2780")
    ap.add_argument("--balance", action="store_true")
    args = ap.parse_args()
    grids = [int(v) for v in args.grids.split(",")]
    if args.balance:
        balance(grids)
    else:
        convergence(grids, np.array([float(v) for v in args.freqs.split(",")]))
