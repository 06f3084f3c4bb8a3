"""The transient FASTSIM transfer functions against the Carter/Barber functions and the lag options.

For drive = "load" the FASTSIM force and dissipation ratios are compared with Q^_P and W^_P, for
drive = "creepage" with Q^_Omega and W^_Omega (Afferrante & Ciavarella 2009, eqs 9, 11, 21, 22; an
angular-speed fluctuation is a creepage fluctuation). The wear ratio is the wear at a fixed rail point,
and wear / dissipation is the factor that the mechanics puts between the dissipation at the time the
wheel is over a point and the wear that point receives: the quantity the `model.lag` options
([`jaxcorr.contact.lag_factor`][jaxcorr.contact.lag_factor]) model by exp(-i phi), 1 or exp(+i phi), phi =
(zeta/2)(1 - tau/2).

`python -m jaxcorr.creep.compare` writes docs/figures/transient_rolling.png and .csv (tau = 0.5) and
docs/figures/transient_rolling_tau0.1.csv.
"""

from __future__ import annotations

import csv
from pathlib import Path

import jax.numpy as jnp
import numpy as np

from .. import contact as carter
from ..contact import lag_factor
from ..params import LAG_OPTIONS
from .transfer import rolling_transfer

ZETAS = (0.05, 0.1, 0.2, 0.35, 0.5, 0.75, 1.0, 1.5, 2.0, 3.0, 5.0, 7.0, 10.0)


def compare(
    system,
    zetas=ZETAS,
    *,
    nx: int = 32,
    ny: int = 8,
    pressure_shape: str = "parabolic",
    amplitude: float = 0.01,
) -> dict:
    """Arrays over zeta: FASTSIM ratios per drive, the Carter/Barber functions and the lag factors.

    Keys: `zeta`; `{load,creepage}_{force,dissipation,centroid,wear}` (complex); `carter_q_p`,
    `carter_q_omega`, `carter_w_p`, `carter_w_omega` (complex); `lag_<option>` (complex); `creepage` (the
    FASTSIM mean creepage, -) and `carter_creepage` (eq 12's).
    """
    g = carter.geometry(system)
    zeta = np.asarray(zetas, dtype=float)
    lam = 4 * np.pi * float(g.a0) / zeta
    out = {"zeta": zeta}
    for drive in ("load", "creepage"):
        r = rolling_transfer(
            system, lam, drive, amplitude=amplitude, nx=nx, ny=ny, pressure_shape=pressure_shape
        )
        for name in ("force", "dissipation", "centroid", "wear"):
            out[f"{drive}_{name}"] = np.asarray(getattr(r, name))
        out["creepage"] = r.creepage
    h = carter.transient_functions(jnp.asarray(zeta), g.alpha)
    for key, v in zip(("carter_q_p", "carter_q_omega", "carter_w_p", "carter_w_omega"), h, strict=True):
        out[key] = np.asarray(v)
    tau = float(system.contact.tractive_ratio)
    for lag in LAG_OPTIONS:
        out[f"lag_{lag}"] = np.asarray(lag_factor(lag, jnp.asarray(zeta), tau))
    out["carter_creepage"] = float(g.eps0)
    out["tractive_ratio"] = tau
    return out


def write_csv(result: dict, path) -> None:
    """One row per zeta: |.| and arg(.) (rad) of every complex array of
    [`compare`][jaxcorr.creep.compare.compare]."""
    keys = [k for k, v in result.items() if isinstance(v, np.ndarray) and np.iscomplexobj(v)]
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["zeta"] + [f"{k}_{part}" for k in keys for part in ("abs", "arg")])
        for i, z in enumerate(result["zeta"]):
            row = [f"{z:.4g}"]
            for k in keys:
                v = result[k][i]
                row += [f"{abs(v):.5f}", f"{np.angle(v):.5f}"]
            w.writerow(row)


def plot(result: dict, path) -> None:
    """Magnitude and phase of the FASTSIM ratios against Carter/Barber; the mechanical lag
    (wear / dissipation) against the lag options."""
    from ..plots import house_style, save_figure

    with house_style():
        fig = _plot(result)
    save_figure(fig, str(path))


def _plot(result: dict):
    from ..plots import new_figure

    z = result["zeta"]
    fig = new_figure(12.0, 6.5)
    axes = fig.subplots(2, 3, sharex=True)
    pairs = [
        ("load", "carter_q_p", "carter_w_p", r"$\hat Q_P$", r"$\hat W_P$"),
        ("creepage", "carter_q_omega", "carter_w_omega", r"$\hat Q_\Omega$", r"$\hat W_\Omega$"),
    ]
    for row, (drive, cq, cw, lq, lw) in enumerate(pairs):
        ax_m, ax_p, ax_l = axes[row]
        for key, label, style in (
            (f"{drive}_force", "FASTSIM force", "C0-"),
            (f"{drive}_dissipation", "FASTSIM dissipation", "C1-"),
            (f"{drive}_wear", "FASTSIM rail-point wear", "C2-"),
            (cq, f"Carter/Barber {lq}", "C0--"),
            (cw, f"Carter/Barber {lw}", "C1--"),
        ):
            ax_m.semilogx(z, np.abs(result[key]), style, label=label)
            ax_p.semilogx(z, np.unwrap(np.angle(result[key])), style, label=label)
        mech = result[f"{drive}_wear"] / result[f"{drive}_dissipation"]
        ax_l.semilogx(z, np.unwrap(np.angle(mech)), "k-", lw=2, label="FASTSIM wear / dissipation")
        for lag, style in (("paper", "C3--"), ("none", "C7:"), ("trailing_edge", "C4-.")):
            ax_l.semilogx(z, np.unwrap(np.angle(result[f"lag_{lag}"])), style, label=f"lag = {lag}")
        for ax in (ax_m, ax_p, ax_l):
            ax.grid(True, which="both")
        ax_m.set_ylabel(f"drive = {drive}\n|ratio|")
        ax_p.set_ylabel("phase (rad)")
        ax_l.set_ylabel("lag phase (rad)")
        ax_l.set_ylim(-5.5, 5.5)
    for ax in axes[1]:
        ax.set_xlabel(r"$\zeta = 4\pi a_0/\lambda$")
    axes[0, 0].legend(fontsize=7)
    axes[0, 2].legend(fontsize=7)
    fig.suptitle(
        "Transient FASTSIM vs Carter/Barber transient functions and the dissipation-lag options"
        f" ($\\tau = {result['tractive_ratio']:g}$)"
    )
    return fig


def main() -> None:
    """The Table 1 system of Afferrante & Ciavarella (2009) at tau = 0.5 on 64 x 16 elements (its slip zone,
    about a fifth of the patch, is resolved; grid-converged to about 1 %), figure and CSV; and the same
    at the system's own tau = 0.1 on 32 x 8 elements, CSV only (its slip zone is 3.5 % of the patch,
    about one element: qualitative, see docs/contact.md)."""
    import dataclasses

    import jax

    jax.config.update("jax_enable_x64", True)
    from ..presets import load_preset

    system = load_preset("afferrante2009")
    out = Path("docs/figures")
    out.mkdir(parents=True, exist_ok=True)
    low = compare(system, nx=32, ny=8)
    write_csv(low, out / "transient_rolling_tau0.1.csv")
    half = dataclasses.replace(system, contact=dataclasses.replace(system.contact, tractive_ratio=0.5))
    result = compare(half, nx=64, ny=16)
    write_csv(result, out / "transient_rolling.csv")
    plot(result, out / "transient_rolling.png")
    for tau, r in ((0.1, low), (0.5, result)):
        print(
            f"tau = {tau}: FASTSIM mean creepage {r['creepage']:.4e}, Carter eq 12 {r['carter_creepage']:.4e}"
        )


if __name__ == "__main__":
    main()
