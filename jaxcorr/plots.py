"""Matplotlib figures. Every function draws from arrays it is given (no computation) onto a Figure
created without pyplot, so nothing here depends on a display or a global backend."""

import numpy as np
from matplotlib.figure import Figure

RECEPTANCE_VALID_HZ = 450.0  # Euler tail valid above this (Afferrante & Ciavarella 2009, Sec 4)
REFERENCE_LINES_HZ = (300.0, 1100.0)


def tail_valid_hz(track):
    """The frequency (Hz) below which a map of `track` is shaded as invalid: RECEPTANCE_VALID_HZ for
    the Euler-tail track ([`jaxcorr.params.EulerTail`][jaxcorr.params.EulerTail], the high-frequency tail of
    the receptance, which ignores the support), None (no shading) for the track models valid at every
    frequency."""
    from .params import EulerTail

    return RECEPTANCE_VALID_HZ if isinstance(track, EulerTail) else None


def system_label(system, skip=()):
    """Short description of the key parameters of a system, for figure titles. `skip`: keys among
    P0, tau, d, I_w, mu, lag to leave out (those a figure varies)."""
    c, w = system.contact, system.wheel
    inertia = float(w.inertia)
    parts = {
        "P0": f"P0 = {float(c.normal_load) / 1e3:.4g} kN",
        "tau": f"tau = {float(c.tractive_ratio):.3g}",
        "d": f"d = {float(c.d_over_a):.3g} a0",
        "I_w": f"I_w = {'inf' if np.isinf(inertia) else f'{inertia:.4g}'} kg m2",
        "mu": f"mu = {float(c.friction):.3g}",
        "lag": "lag = " + system.model.lag + ("" if system.model.transient else ", steady"),
    }
    return ", ".join(v for k, v in parts.items() if k not in skip)


def draw_map(ax, m, valid_hz=None, lines_hz=REFERENCE_LINES_HZ, levels=10):
    """Afferrante & Ciavarella (2009) Fig 3 style: filled contours of -Re(W1) from 0 to its maximum in
    `levels` levels, `λ*` markers per speed, dashed constant-frequency lines, and, where
    `valid_hz` is given (Hz, e.g. [`tail_valid_hz`][jaxcorr.plots.tail_valid_hz] of the map's track), the f <
    valid_hz region hatched as outside the track model's validity."""
    speeds = np.asarray(m.speeds)
    lam_mm = np.asarray(m.wavelengths) * 1e3
    growth = -np.asarray(m.re_w1).T
    top = float(np.max(growth))
    if top > 0:
        cs = ax.contourf(speeds, lam_mm, growth, levels=np.linspace(0, top, levels + 1), cmap="viridis")
        ax.figure.colorbar(cs, ax=ax, label="-Re(W1) (W)")
    else:
        ax.text(0.5, 0.5, "no growth on this grid", transform=ax.transAxes, ha="center")
    grows = np.asarray(m.min_re_w1) < 0
    ax.plot(
        speeds[grows],
        np.asarray(m.dominant_wavelength)[grows] * 1e3,
        "o",
        ms=3,
        color="k",
        label="lambda* (max growth)",
    )
    v_line = np.linspace(speeds.min(), speeds.max(), 50)
    for f, style in zip(lines_hz, ("--", "-."), strict=False):
        ax.plot(v_line, v_line / f * 1e3, style, color="tab:red", lw=1, label=f"{f:g} Hz")
    if valid_hz:
        ax.fill_between(
            v_line,
            v_line / valid_hz * 1e3,
            lam_mm.max(),
            facecolor="white",
            alpha=0.3,
            edgecolor="0.4",
            hatch="///",
            lw=0,
            label=f"f < {valid_hz:g} Hz (tail invalid)",
        )
        ax.plot(v_line, v_line / valid_hz * 1e3, color="0.4", lw=0.8)
    ax.set_xlim(speeds.min(), speeds.max())
    ax.set_ylim(lam_mm.min(), lam_mm.max())
    ax.set_xlabel("speed V (m/s)")
    ax.set_ylabel("wavelength (mm)")
    ax.legend(loc="upper left", fontsize=7)


def map_figure(m, title, valid_hz=None):
    """A one-panel figure of [`draw_map`][jaxcorr.plots.draw_map] (`valid_hz`: see there)."""
    fig = Figure(figsize=(7.5, 5.5), layout="constrained")
    ax = fig.add_subplot()
    draw_map(ax, m, valid_hz=valid_hz)
    ax.set_title(title, fontsize=8)
    return fig


def curves_figure(panels, suptitle):
    """A row of line plots. `panels`: list of dicts with `x`, `curves` ({label: y}), `xlabel`,
    `ylabel` and optional `style` (matplotlib format string)."""
    fig = Figure(figsize=(5.0 * len(panels), 4.2), layout="constrained")
    for k, p in enumerate(panels):
        ax = fig.add_subplot(1, len(panels), k + 1)
        for label, y in p["curves"].items():
            ax.plot(p["x"], y, p.get("style", "-o"), ms=3, label=label)
        ax.set_xlabel(p["xlabel"])
        ax.set_ylabel(p["ylabel"])
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7)
    fig.suptitle(suptitle, fontsize=9)
    return fig


def receptance_figure(freq_hz, curves, title):
    """Magnitude (log) and phase of receptances. curves: {label: complex array (m/N)}."""
    fig = Figure(figsize=(7.5, 6.5), layout="constrained")
    ax_m, ax_p = fig.add_subplot(2, 1, 1), fig.add_subplot(2, 1, 2)
    for label, h in curves.items():
        h = np.asarray(h)
        ax_m.loglog(freq_hz, np.abs(h), label=label)
        ax_p.semilogx(freq_hz, np.degrees(np.angle(h)), label=label)
    ax_m.set_ylabel("|H| (m/N)")
    ax_p.set_ylabel("phase (deg)")
    ax_p.set_xlabel("frequency (Hz)")
    for ax in (ax_m, ax_p):
        ax.grid(alpha=0.3, which="both")
        ax.legend(fontsize=7)
    ax_m.set_title(title, fontsize=8)
    return fig


def tornado_figure(sens, top, title):
    """Tornado plot of a [`jaxcorr.sensitivities.Sensitivity`][jaxcorr.sensitivities.Sensitivity]:
    elasticities of the worst growth g and of `λ*` for the `top` parameters ranked by |elasticity of g|."""
    n = min(top, len(sens.paths))
    fig = Figure(figsize=(9.0, 0.35 * n + 1.6), layout="constrained")
    ax_g, ax_l = fig.add_subplot(1, 2, 1), fig.add_subplot(1, 2, 2, sharey=None)
    y = np.arange(n)[::-1]
    for ax, values, label in (
        (ax_g, sens.elasticity[:n], "elasticity of g: (p/g) dg/dp"),
        (ax_l, sens.lambda_elasticity[:n], "elasticity of lambda*: (p/lambda*) dlambda*/dp"),
    ):
        colours = ["tab:red" if v > 0 else "tab:blue" for v in values]
        ax.barh(y, values, color=colours)
        ax.axvline(0, color="k", lw=0.8)
        ax.set_yticks(y)
        ax.set_xlabel(label, fontsize=8)
        ax.grid(axis="x", alpha=0.3)
    ax_g.set_yticklabels(sens.paths[:n], fontsize=7)
    ax_l.set_yticklabels([])
    ax_g.set_title("red: raising p makes g more negative (more growth)" if sens.worst < 0 else "", fontsize=7)
    fig.suptitle(f"{title}\ng = {sens.worst:.4g} W at lambda* = {sens.wavelength * 1e3:.4g} mm", fontsize=8)
    return fig


def history_figure(history, paths):
    """Convergence of [`jaxcorr.optimisation.optimise`][jaxcorr.optimisation.optimise]: worst growth and each
    varied parameter against iteration, one line per start."""
    fig = Figure(figsize=(4.0 * (1 + len(paths)), 3.6), layout="constrained")
    starts = np.asarray(history["start"])
    for k, key in enumerate(["worst_growth_w"] + list(paths)):
        ax = fig.add_subplot(1, 1 + len(paths), k + 1)
        for j in np.unique(starts):
            sel = starts == j
            ax.plot(history["iteration"][sel], history[key][sel], lw=1, label=f"start {int(j) + 1}")
        ax.set_xlabel("iteration")
        ax.set_ylabel("worst growth g (W)" if k == 0 else key, fontsize=8)
        ax.grid(alpha=0.3)
    fig.axes[0].legend(fontsize=7)
    return fig


def sweep_figure(sweep, title):
    """Worst growth of a [`jaxcorr.sweep.product_sweep`][jaxcorr.sweep.product_sweep] over one (line) or two
    (contours) parameters."""
    paths = list(sweep.values)
    fig = Figure(figsize=(7.0, 5.0), layout="constrained")
    ax = fig.add_subplot()
    if len(paths) == 1:
        ax.plot(sweep.values[paths[0]], sweep.worst, "-o", ms=3)
        ax.set_xlabel(paths[0])
        ax.set_ylabel("worst growth min Re(W1) (W)")
        ax.grid(alpha=0.3)
    else:
        x = sweep.values[paths[0]].reshape(sweep.shape)
        y = sweep.values[paths[1]].reshape(sweep.shape)
        cs = ax.contourf(x, y, sweep.worst.reshape(sweep.shape), levels=12, cmap="viridis")
        fig.colorbar(cs, ax=ax, label="worst growth min Re(W1) (W); higher = less growth")
        ax.set_xlabel(paths[0])
        ax.set_ylabel(paths[1])
    ax.set_title(title, fontsize=8)
    return fig


def forecast_figure(wavelengths, years, levels, iso_wavelengths, iso_levels, threshold_db, title):
    """Johansson & Nielsen (2007) Fig 13 style: roughness level spectra (dB re 1 um) against wavelength
    (cm, long wavelengths left), one line per year, with the ISO 3095 limit and the grinding threshold.
    wavelengths (n_b,) m; years (n_y,); levels (n_y, n_b) dB."""
    fig = Figure(figsize=(7.5, 5.0), layout="constrained")
    ax = fig.add_subplot()
    lam_cm = np.asarray(wavelengths) * 100
    order = np.argsort(lam_cm)[::-1]
    colours = [(0.1 + 0.8 * i / max(len(years) - 1, 1),) * 3 for i in range(len(years))]
    for i, y in enumerate(years):
        ax.semilogx(
            lam_cm[order],
            np.asarray(levels)[i, order],
            "-o",
            ms=2.5,
            lw=1.6 if i in (0, len(years) - 1) else 0.8,
            color=colours[::-1][i],
            label=f"year {y:g}",
        )
    ax.semilogx(np.asarray(iso_wavelengths) * 100, iso_levels, "--", color="tab:red", label="ISO 3095 limit")
    ax.axhline(threshold_db, color="tab:blue", ls=":", label="grinding threshold")
    ax.invert_xaxis()
    ax.set_xlabel("wavelength (cm)")
    ax.set_ylabel("roughness level (dB re 1 um)")
    ax.grid(alpha=0.3, which="both")
    ax.legend(fontsize=7, ncol=2)
    ax.set_title(title, fontsize=8)
    return fig


def simulation_figure(out, title):
    """Time-domain pass ([`jaxcorr.timedomain.study.run`][jaxcorr.timedomain.study.run] output): contact force
    and creepage against position, their amplitude spectra against wavelength, and the wear spectrum."""
    fig = Figure(figsize=(11.0, 8.0), layout="constrained")
    axes = [fig.add_subplot(3, 2, k + 1) for k in range(6)]
    x = out["x_m"]
    axes[0].plot(x, out["normal_force"] / 1e3, lw=0.6)
    axes[0].set_ylabel("contact force P (kN)")
    axes[1].plot(x, out["creepage"] * 1e3, lw=0.6, color="tab:orange")
    axes[1].set_ylabel("creepage (1e-3)")
    for ax in axes[:2]:
        ax.axvspan(x[0], out["settle_m"], color="0.85", label="settling (excluded)")
        ax.set_xlabel("position x (m)")
        ax.legend(fontsize=7, loc="upper right")
    panels = (
        (axes[2], "normal_force", "P amplitude (N)"),
        (axes[3], "creepage", "creepage amplitude"),
        (axes[4], "wear_depth", "wear depth per passage (m)"),
        (axes[5], "profile_change", "profile change after all passages (m)"),
    )
    for ax, name, label in panels:
        lam = out[f"{name}_spectrum_wavelength_m"] * 1e3
        amp = out[f"{name}_spectrum_amplitude"]
        keep = (lam >= 5) & (lam <= 1000)
        ax.loglog(lam[keep], np.maximum(amp[keep], 1e-300), lw=0.8)
        ax.set_xlabel("wavelength (mm)")
        ax.set_ylabel(label)
        ax.grid(alpha=0.3, which="both")
    fig.suptitle(title, fontsize=9)
    return fig
