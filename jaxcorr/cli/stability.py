"""`jaxcorr stability`: the stability map of the wheel's rotational loop over speed x tractive ratio
([`jaxcorr.stability`][jaxcorr.stability]: self-excited oscillation), beside the worst wear-driven growth on
the same grid ([`jaxcorr.growth.growth_map`][jaxcorr.growth.growth_map]: the most unstable wavelength's -min
Re(W1))."""

import time

import numpy as np
from matplotlib.figure import Figure

from ..growth import growth_map
from ..outputs import write_csv
from ..params import replace
from ..plots import (
    DIVERGING,
    SPEED_LABEL,
    TAU_LABEL,
    WORST_GROWTH_LABEL,
    colorbar,
    diverging_norm,
    new_figure,
    save_figure,
    styled,
    system_label,
    zero_contour,
)
from ..stability import stability_map
from .args import FIGURE_EXTENSIONS, UsageError, check_out, load, parse_range, usage_errors


def crossings(x, y) -> list[float]:
    """The x (linearly interpolated) at which y changes sign along x (1-D arrays of equal length)."""
    x, y = np.asarray(x, dtype=float), np.asarray(y, dtype=float)
    out = []
    for i in np.nonzero(np.signbit(y[:-1]) != np.signbit(y[1:]))[0]:
        out.append(float(x[i] - y[i] * (x[i + 1] - x[i]) / (y[i + 1] - y[i])))
    return out


def stability_columns(speeds, taus, margin, frequency, min_re_w1, lam_star, f_star) -> dict:
    """CSV columns, one row per operating point (tractive ratio major, speed minor)."""
    v, t = np.meshgrid(speeds, taus)
    m = np.asarray(margin)
    return {
        "speed_m_per_s": v.ravel(),
        "tractive_ratio": t.ravel(),
        "stability_margin_per_s": m.ravel(),
        "growth_rate_per_s": -m.ravel(),
        "stable": (m.ravel() > 0).astype(int),
        "oscillation_frequency_hz": np.asarray(frequency).ravel(),
        "min_re_w1_W": np.asarray(min_re_w1).ravel(),
        "dominant_wavelength_m": np.asarray(lam_star).ravel(),
        "dominant_frequency_hz": np.asarray(f_star).ravel(),
    }


@styled
def stability_figure(speeds, taus, margin, frequency, min_re_w1, title) -> Figure:
    """Two panels on speed x tractive ratio, each a signed quantity on a colour map centred on zero
    (red grows, blue decays) with its zero contour: the growth rate -margin of the least-stable root of
    the rotational loop (1/s; self-excited above the onset contour), and the wear-driven growth
    -min Re(W1) (W) of the most unstable wavelength (corrugation grows where it is positive)."""
    fig = new_figure(10.0, 4.2)
    axes = fig.subplots(1, 2)
    growth = -np.asarray(margin)
    wear = -np.asarray(min_re_w1)
    panels = (
        (axes[0], growth, "growth rate of the least-stable root (1/s)", "onset"),
        (axes[1], wear, "wear-driven " + WORST_GROWTH_LABEL, "0"),
    )
    for ax, z, label, zero_label in panels:
        pc = ax.pcolormesh(speeds, taus, z, cmap=DIVERGING, norm=diverging_norm(z), shading="auto")
        colorbar(fig, pc, ax, label)
        zero_contour(ax, speeds, taus, z, zero_label)
    unstable = growth > 0
    if np.any(unstable):
        f = np.where(unstable, np.asarray(frequency), np.nan)
        axes[0].set_title(
            f"self-excited oscillation: unstable at {int(unstable.sum())} of {unstable.size} points, "
            f"{np.nanmin(f):.3g}–{np.nanmax(f):.3g} Hz",
            fontsize=9,
        )
    else:
        axes[0].set_title("self-excited oscillation: stable everywhere", fontsize=9)
    axes[1].set_title("wear-driven growth (most unstable wavelength)", fontsize=9)
    for ax in axes:
        ax.set_xlabel(SPEED_LABEL)
        ax.set_ylabel(TAU_LABEL)
    fig.suptitle(title, fontsize=9)
    return fig


def cmd_stability(args) -> None:
    speeds = parse_range(args.speeds, "--speeds")
    taus = parse_range(args.tractive_ratios, "--tractive-ratios")
    if not taus[-1] < 1:
        raise UsageError(
            f"--tractive-ratios = '{args.tractive_ratios}': the tractive ratio must stay below 1"
        )
    wavelengths = parse_range(args.wavelengths_mm, "--wavelengths-mm", 1e-3)
    check_out(args.out, FIGURE_EXTENSIONS, "--out")
    if args.data:
        check_out(args.data, (".csv",), "--data")
    system = load(args)

    t0 = time.perf_counter()
    rows = []  # per tractive ratio, only the per-speed summary of its growth map (not the whole map)
    with usage_errors():
        sm = stability_map(system, speeds, taus)
        for t in taus:
            m = growth_map(replace(system, {"contact.tractive_ratio": float(t)}), speeds, wavelengths)
            rows.append([np.asarray(a) for a in (m.min_re_w1, m.dominant_wavelength, m.dominant_frequency)])
    margin, freq = np.asarray(sm.margin), np.asarray(sm.frequency_hz)
    min_re, lam, f_star = (np.stack(a) for a in zip(*rows, strict=True))
    elapsed = time.perf_counter() - t0

    title = f"{args.preset}: {system_label(system, skip=('tau',))}, friction {system.model.friction_law}"
    fig = stability_figure(speeds, taus, margin, freq, min_re, title)
    written = []
    if args.data:
        write_csv(args.data, stability_columns(speeds, taus, margin, freq, min_re, lam, f_star))
        written.append(args.data)
    save_figure(fig, args.out)
    written.append(args.out)
    n_unstable = int(np.sum(margin <= 0))
    print(
        f"{len(taus)} x {len(speeds)} stability map in {elapsed:.2f} s (incl. compilation): "
        f"{n_unstable} of {margin.size} operating points self-excited."
    )
    for tau, row in zip(taus, margin, strict=True):
        onsets = crossings(speeds, row)
        if onsets:
            print(
                f"  tau = {tau:.4g}: margin crosses zero at V = "
                + ", ".join(f"{v:.4g}" for v in onsets)
                + " m/s"
            )
    print("wrote " + ", ".join(written))
