"""Müller's geometric filter on the BR design study: the worst (dominant) wavelength of
grassie_br_concrete per speed, 20-50 m/s, wavelengths 20-200 mm, without and with the filter; and the
figure of docs/geometric_filter.md (gain and dynamics-omitted growth vs wavelength at three speeds).

Run from the repository root:  python benchmarks/geometric_filter_br.py [--figure docs/figures]
"""

import argparse
import os
import sys

import jax

jax.config.update("jax_enable_x64", True)
import numpy as np  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))

import jaxcorr as jc  # noqa: E402
from jaxcorr import contact  # noqa: E402
from jaxcorr.geometric_filter import geometric_filter  # noqa: E402
from jaxcorr.wear import dynamics_omitted_growth  # noqa: E402

SPEEDS = np.array([20.0, 25.0, 30.0, 35.0, 40.0, 45.0, 50.0])
WAVELENGTHS = np.linspace(0.020, 0.200, 181)
MULLER_ANGLE = np.deg2rad(0.083)  # Müller (1999) Sec 5.2: misalignment angle -0.083 deg
CASES = {  # (angle of attack psi0, spread s) in rad
    "Müller's angle, spread 10 mrad": (MULLER_ANGLE, 0.01),
    "largest allowed: 0.1 rad, spread 0.1 rad": (0.1, 0.1),
}


def filtered(system, angle, spread):
    return jc.replace(
        system,
        {
            "model.geometric_filter": "muller",
            "contact.angle_of_attack": angle,
            "contact.angle_of_attack_spread": spread,
        },
    )


def study(system):
    """Rows (case, speed, dominant wavelength mm, min Re(W1) W)."""
    rows = []
    base = jc.growth_map(system, SPEEDS, WAVELENGTHS)
    rows += [
        ("no filter", v, 1e3 * lam, m)
        for v, lam, m in zip(SPEEDS, base.dominant_wavelength, base.min_re_w1, strict=True)
    ]
    for name, (angle, spread) in CASES.items():
        gm = jc.growth_map(filtered(system, angle, spread), SPEEDS, WAVELENGTHS)
        rows += [
            (name, v, 1e3 * lam, m)
            for v, lam, m in zip(SPEEDS, gm.dominant_wavelength, gm.min_re_w1, strict=True)
        ]
    return rows


def figure(system, folder):
    from jaxcorr import plots

    lam = np.geomspace(0.002, 0.5, 241)
    speeds = (20.0, 30.0, 50.0)
    s10 = filtered(system, MULLER_ANGLE, 0.01)
    big = filtered(system, 0.1, 0.1)
    gain_m = np.abs(np.asarray(geometric_filter(s10, lam)))
    gain_big = np.abs(np.asarray(geometric_filter(big, lam)))
    growth = np.stack([np.asarray(dynamics_omitted_growth(system, v, lam)) for v in speeds])
    header = "wavelength_m,gain_muller_angle_spread10mrad,gain_0.1rad_spread0.1rad," + ",".join(
        f"dynamics_omitted_growth_{v:g}mps" for v in speeds
    )
    data = np.column_stack([lam, gain_m, gain_big, growth.T])
    np.savetxt(os.path.join(folder, "geometric_filter.csv"), data, delimiter=",", header=header, comments="")
    with plots.house_style():
        fig = plots.new_figure(6.0, 5.6)
        ax1, ax2 = fig.subplots(2, 1, sharex=True)
        mm = lam * 1e3
        ax1.semilogx(mm, gain_m, label=r"$\psi_0 = 0.083°$, $s = 10$ mrad")
        ax1.semilogx(mm, gain_big, "--", label=r"$\psi_0 = s = 0.1$ rad (range limit)")
        ax1.set_ylabel(r"gain $|G|$ (any speed)")
        for v, r, ls in zip(speeds, growth, ("-", "--", ":"), strict=True):
            ax2.semilogx(mm, r, ls, label=plots.quantity("V", v))
        ax2.axhline(0, color="k", lw=0.5)
        ax2.set_xlabel(plots.WAVELENGTH_LABEL)
        ax2.set_ylabel("growth per passage, dynamics omitted")
        plots.log_axis(ax2.xaxis)
        for ax in (ax1, ax2):
            ax.axvspan(20.0, 100.0, color="0.9", zorder=0)
            ax.grid(True, which="major")
            ax.legend()
        fig.suptitle("grassie_br_concrete: Müller's filter (grey: 20–100 mm)")
    plots.save_figure(fig, os.path.join(folder, "geometric_filter.png"))


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--figure", help="folder for geometric_filter.csv and .png")
    args = ap.parse_args(argv)
    system = jc.load_preset("grassie_br_concrete")
    g = contact.geometry(system)
    print(f"a0 = {1e3 * float(g.a0):.2f} mm, b = {1e3 * float(g.b):.2f} mm")
    r = np.asarray(dynamics_omitted_growth(system, 30.0, np.geomspace(0.002, 0.5, 2001)))
    lam = np.geomspace(0.002, 0.5, 2001)
    grows = lam[r > 0]
    print(f"dynamics omitted: grows for {1e3 * grows.min():.1f} to {1e3 * grows.max():.1f} mm (any speed)")
    lam = np.geomspace(0.01, 0.5, 3001)  # the band's search grid (as in tests/test_geometric_filter.py)
    for v in (20.0, 30.0, 50.0):
        r = np.asarray(dynamics_omitted_growth(system, v, lam))
        i = int(np.argmax(np.where((lam > 0.015) & (lam < 0.2), r, -np.inf)))  # the hump's peak
        j = int(np.argmin(np.where(lam < lam[i], r, np.inf)))  # the trough on its short side
        k = i + int(np.argmax(r[i:] < r[j]))  # back down to the trough's level
        print(
            f"  V = {v:g} m/s: promoted band {1e3 * lam[j]:.1f} to {1e3 * lam[k]:.1f} mm, peak "
            f"{1e3 * lam[i]:.1f} mm (r = {r[i]:.3g}; trough r = {r[j]:.3g}; r(200 mm) = "
            f"{np.interp(0.2, lam, r):.3g})"
        )
    print("| case | " + " | ".join(f"{v:g} m/s" for v in SPEEDS) + " |")
    print("|---|" + "---|" * len(SPEEDS))
    rows = study(system)
    for name in ["no filter", *CASES]:
        cells = [f"{lam:.1f}" for case, _, lam, _ in rows if case == name]
        print(f"| {name} | " + " | ".join(cells) + " |")
    peak = 0.037  # the promoted band's peak printed above (m)
    for case, v, lam_star, _ in rows:
        if case == "no filter" and v in (20.0, 50.0):
            lam2 = np.array([peak, lam_star / 1e3])
            full = np.asarray(jc.growth_exponent(system, v, lam2))
            geo = np.asarray(dynamics_omitted_growth(system, v, lam2))
            print(
                f"V = {v:g} m/s: growth exponent at {1e3 * peak:.0f} mm {full[0]:.3g} (dynamics omitted "
                f"{geo[0]:.3g}); at the worst {lam_star:.1f} mm {full[1]:.3g} (dynamics omitted {geo[1]:.3g})"
            )
    if args.figure:
        figure(system, args.figure)


if __name__ == "__main__":
    main()
