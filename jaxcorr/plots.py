"""Matplotlib figures in one house style. Every function draws from arrays it is given (no computation)
onto a Figure created without pyplot, so nothing here depends on a display or a global backend.

The house style lives here and only here: [`STYLE`][jaxcorr.plots.STYLE] (fonts, line widths, mathtext),
applied by [`house_style`][jaxcorr.plots.house_style] (a context) or [`styled`][jaxcorr.plots.styled] (a
decorator of a function that draws) without touching the caller's global matplotlib settings; the colour
maps [`SEQUENTIAL`][jaxcorr.plots.SEQUENTIAL] and [`DIVERGING`][jaxcorr.plots.DIVERGING] (a quantity whose
sign matters, centred on zero by [`diverging_norm`][jaxcorr.plots.diverging_norm]); colour bars with
rounded ticks ([`colorbar`][jaxcorr.plots.colorbar]); and [`save_figure`][jaxcorr.plots.save_figure],
which takes the format from the file's suffix (one of [`FIGURE_SUFFIXES`][jaxcorr.plots.FIGURE_SUFFIXES]),
PNG at [`DPI`][jaxcorr.plots.DPI] dots per inch, PDF and SVG as vector files."""

import contextlib
import functools
import os

import matplotlib
import numpy as np
from matplotlib import colors, ticker
from matplotlib.cm import ScalarMappable
from matplotlib.figure import Figure
from matplotlib.patches import Patch

from .outputs import atomic_write

RECEPTANCE_VALID_HZ = 450.0  # Euler tail valid above this (Afferrante & Ciavarella 2009, Sec 4)
REFERENCE_LINES_HZ = (300.0, 1100.0)

FIGURE_SUFFIXES = (".png", ".pdf", ".svg")
"""The figure formats, taken from the output file's suffix (any case)."""
DPI = 200
"""Dots per inch of a PNG."""
SEQUENTIAL = "viridis"
"""The colour map of a magnitude (growth from zero up, the year of a spectrum)."""
DIVERGING = "RdBu_r"
"""The colour map of a signed quantity: red positive (grows), blue negative (decays), white zero."""
ROUND_STEPS = (1, 2, 2.5, 5, 10)
"""The steps of contour levels and colour-bar ticks, times a power of ten."""
STYLE = {
    "font.size": 9.0,
    "axes.titlesize": 9.0,
    "axes.labelsize": 9.0,
    "figure.titlesize": 10.0,
    "xtick.labelsize": 8.0,
    "ytick.labelsize": 8.0,
    "legend.fontsize": 7.5,
    "legend.framealpha": 0.9,
    "mathtext.fontset": "dejavusans",
    "axes.formatter.use_mathtext": True,  # an offset or exponent as ×10⁻³, not 1e-3
    "axes.formatter.limits": (-3, 4),
    "axes.linewidth": 0.8,
    "lines.linewidth": 1.2,
    "lines.markersize": 3.0,
    "grid.alpha": 0.3,
    "grid.linewidth": 0.6,
    "hatch.linewidth": 0.6,
    "image.cmap": SEQUENTIAL,
    "savefig.dpi": DPI,
    "pdf.fonttype": 42,  # TrueType fonts in a PDF: its text stays text
    "svg.fonttype": "path",  # an SVG draws its glyphs, so it looks the same without the font
    "svg.hashsalt": "jaxcorr",  # the same SVG for the same figure
}
"""The rcParams of every figure of the package."""

# axis labels shared by several figures
SPEED_LABEL = r"speed $V$ (m/s)"
WAVELENGTH_LABEL = r"wavelength $\lambda$ (mm)"
GROWTH_LABEL = r"growth $-\mathrm{Re}(W_1)$ (W)"
MIN_RE_W1_LABEL = r"$\mathrm{min}_\lambda\,\mathrm{Re}(W_1)$ (W)"
WORST_GROWTH_LABEL = r"growth $-\mathrm{min}_\lambda\,\mathrm{Re}(W_1)$ (W)"
LAMBDA_STAR_LABEL = r"$\lambda^*$ (mm)"
F_STAR_LABEL = r"$f^*$ (Hz)"
TAU_LABEL = r"tractive ratio $\tau$"
DECAY_LABEL = r"$\mathrm{Re}(W_1) \geq 0$: decays"


@contextlib.contextmanager
def house_style():
    """A context in which matplotlib uses [`STYLE`][jaxcorr.plots.STYLE]; the settings before it are
    restored on leaving it."""
    with matplotlib.rc_context(STYLE):
        yield


def styled(draw):
    """Decorator: run `draw` (a function that builds a figure) inside
    [`house_style`][jaxcorr.plots.house_style], so that its texts, lines and ticks take the style."""

    @functools.wraps(draw)
    def wrapper(*args, **kwargs):
        with house_style():
            return draw(*args, **kwargs)

    return wrapper


def new_figure(width, height):
    """An empty Figure of `width` x `height` inches with constrained layout (no pyplot)."""
    return Figure(figsize=(width, height), layout="constrained")


def figure_format(path):
    """The matplotlib format of a figure file from its suffix: 'png', 'pdf' or 'svg'. A ValueError naming
    the file and the valid suffixes for any other suffix."""
    suffix = os.path.splitext(str(path))[1].lower()
    if suffix not in FIGURE_SUFFIXES:
        raise ValueError(
            f"figure file '{path}': suffix '{suffix}' is not one of {', '.join(FIGURE_SUFFIXES)}"
            " (the format is taken from the suffix)"
        )
    return suffix[1:]


def save_figure(fig, path):
    """Write `fig` to `path` in the format of its suffix ([`figure_format`][jaxcorr.plots.figure_format],
    checked before anything is drawn): a PNG at [`DPI`][jaxcorr.plots.DPI] dots per inch, or a vector PDF
    or SVG (without a creation date, so the same figure gives the same file). Written atomically: a failed
    save leaves no file."""
    fmt = figure_format(path)
    metadata = {"png": {"Software": "jaxcorr"}, "pdf": {"CreationDate": None}, "svg": {"Date": None}}[fmt]
    with house_style():
        atomic_write(path, lambda tmp: fig.savefig(tmp, format=fmt, dpi=DPI, metadata=metadata))


def nice_levels(lo, hi, n=10):
    """About `n` contour levels covering [`lo`, `hi`] at round steps (1, 2, 2.5 or 5 times a power of
    ten), starting at `lo` when `lo` is 0."""
    levels = ticker.MaxNLocator(n, steps=ROUND_STEPS).tick_values(lo, hi)
    return levels[levels >= lo] if lo == 0 else levels


def diverging_norm(values):
    """A colour norm for a signed quantity, centred on zero (white in [`DIVERGING`][jaxcorr.plots.DIVERGING]):
    a TwoSlopeNorm from the smallest to the largest of `values` when they take both signs, otherwise
    limits symmetric about zero."""
    v = np.asarray(values, dtype=float)
    lo, hi = float(np.nanmin(v)), float(np.nanmax(v))
    if lo < 0 < hi:
        return colors.TwoSlopeNorm(vcenter=0.0, vmin=lo, vmax=hi)
    lim = max(abs(lo), abs(hi), 1e-300)
    return colors.TwoSlopeNorm(vcenter=0.0, vmin=-lim, vmax=lim)


def _diverging_ticks(norm, nbins=5):
    """Round ticks on each side of zero of a TwoSlopeNorm (its colour bar stretches the two sides)."""
    ticks = np.concatenate(
        [
            ticker.MaxNLocator(nbins, steps=ROUND_STEPS).tick_values(norm.vmin, 0.0),
            ticker.MaxNLocator(nbins, steps=ROUND_STEPS).tick_values(0.0, norm.vmax),
        ]
    )
    eps = 1e-9 * (norm.vmax - norm.vmin)
    return np.unique(ticks[(ticks >= norm.vmin - eps) & (ticks <= norm.vmax + eps)])


def colorbar(fig, mappable, ax, label, nbins=6):
    """A colour bar for `mappable` with round ticks: round steps either side of zero for a
    [`diverging_norm`][jaxcorr.plots.diverging_norm], otherwise about `nbins` ticks at round steps
    (on levels of a contour set made with [`nice_levels`][jaxcorr.plots.nice_levels])."""
    cb = fig.colorbar(mappable, ax=ax, label=label)
    if isinstance(mappable.norm, colors.TwoSlopeNorm):
        cb.set_ticks(_diverging_ticks(mappable.norm))
    else:
        cb.set_ticks(ticker.MaxNLocator(nbins, steps=ROUND_STEPS))
    return cb


def zero_contour(ax, x, y, z, label=None):
    """The contour z = 0 as a black line (labelled `label` on the line when given), where z takes both
    signs; returns the contour set or None."""
    z = np.asarray(z)
    if not (np.any(z > 0) and np.any(z < 0)):
        return None
    cs = ax.contour(x, y, z, levels=[0.0], colors="k", linewidths=1.5)
    if label:
        ax.clabel(cs, fmt={0.0: label}, fontsize=7)
    return cs


def _sci(value, _pos=None):
    """Mathtext of a positive number at 1, 2 or 5 times a power of ten, e.g. 2×10⁻⁹."""
    exponent = int(np.floor(np.log10(value) + 1e-9))
    mantissa = value / 10.0**exponent
    power = f"10^{{{exponent}}}"
    return f"${power}$" if np.isclose(mantissa, 1.0) else f"${mantissa:.0f}\\times{power}$"


def log_axis(axis, reverse=False, plain=True):
    """A log axis (wavelengths in mm, frequencies in Hz) with labelled ticks at 1, 2 and 5 times each
    power of ten, written as plain numbers (20, 50, 100, not 10²; `plain` False: 2×10⁻⁹, for quantities
    far from 1), and unlabelled minor ticks; `axis`: an Axes' xaxis or yaxis. `reverse`: decreasing (long
    wavelengths first)."""
    axis.set_major_locator(ticker.LogLocator(base=10.0, subs=(1.0, 2.0, 5.0), numticks=30))
    axis.set_major_formatter(
        ticker.FuncFormatter(lambda v, _: f"{v:g}") if plain else ticker.FuncFormatter(_sci)
    )
    axis.set_minor_locator(ticker.LogLocator(base=10.0, subs=np.arange(1.0, 10.0), numticks=30))
    axis.set_minor_formatter(ticker.NullFormatter())
    if reverse and not axis.get_inverted():
        axis.set_inverted(True)


def _num(value, digits):
    return r"\infty" if np.isinf(value) else f"{value:.{digits}g}"


def quantity(key, value):
    """Mathtext of one parameter value for titles and legends, SI units upright: `key` one of P0 (N,
    shown in kN), tau, d (in contact half-widths a0), I_w (kg m²), mu, V (m/s)."""
    value = float(value)
    texts = {
        "P0": lambda: rf"$P_0 = {_num(value / 1e3, 4)}$ kN",
        "tau": lambda: rf"$\tau = {_num(value, 3)}$",
        "d": lambda: rf"$d = {_num(value, 3)}\,a_0$",
        "I_w": lambda: rf"$I_w = {_num(value, 4)}\ \mathrm{{kg\,m^2}}$",
        "mu": lambda: rf"$\mu = {_num(value, 3)}$",
        "V": lambda: rf"$V = {_num(value, 4)}$ m/s",
    }
    if key not in texts:
        raise ValueError(f"quantity key = '{key}': must be one of {', '.join(texts)}")
    return texts[key]()


def tail_valid_hz(track):
    """The frequency (Hz) below which a map of `track` is shaded as invalid: RECEPTANCE_VALID_HZ for
    the Euler-tail track ([`EulerTail`][jaxcorr.params.EulerTail], the high-frequency tail of the
    receptance, which ignores the support), None (no shading) for the track models valid at every
    frequency."""
    from .params import EulerTail

    return RECEPTANCE_VALID_HZ if isinstance(track, EulerTail) else None


def system_label(system, skip=()):
    """Short description (mathtext) of the key parameters of a system, for figure titles. `skip`: keys
    among P0, tau, d, I_w, mu, lag to leave out (those a figure varies)."""
    c, w = system.contact, system.wheel
    values = {
        "P0": c.normal_load,
        "tau": c.tractive_ratio,
        "d": c.d_over_a,
        "I_w": w.inertia,
        "mu": c.friction,
    }
    parts = [quantity(k, v) for k, v in values.items() if k not in skip]
    if "lag" not in skip:
        parts.append("lag = " + system.model.lag + ("" if system.model.transient else ", steady"))
    return ", ".join(parts)


@styled
def draw_map(ax, m, valid_hz=None, lines_hz=REFERENCE_LINES_HZ, levels=14, legend=True):
    """Afferrante & Ciavarella (2009) Fig 3 style: filled contours of -Re(W1) from 0 to its maximum at
    about `levels` round levels (white where Re(W1) ≥ 0: the roughness decays, said in the legend),
    `λ*` markers per speed, dashed constant-frequency lines, and, where `valid_hz` is given (Hz, e.g.
    [`tail_valid_hz`][jaxcorr.plots.tail_valid_hz] of the map's track), the f < valid_hz region hatched as
    outside the track model's validity. `legend`: False leaves the legend out (the other panels of a
    figure whose first panel has it)."""
    speeds = np.asarray(m.speeds)
    lam_mm = np.asarray(m.wavelengths) * 1e3
    growth = -np.asarray(m.re_w1).T
    top = float(np.max(growth))
    if top > 0:
        cs = ax.contourf(speeds, lam_mm, growth, levels=nice_levels(0.0, top, levels), cmap=SEQUENTIAL)
        colorbar(ax.figure, cs, ax, GROWTH_LABEL)
    else:
        ax.text(0.5, 0.5, "no growth on this grid", transform=ax.transAxes, ha="center")
    grows = np.asarray(m.min_re_w1) < 0
    ax.plot(
        speeds[grows],
        np.asarray(m.dominant_wavelength)[grows] * 1e3,
        "o",
        ms=2.5,
        color="k",
        label=r"$\lambda^*$ (fastest growth)",
    )
    v_line = np.linspace(speeds.min(), speeds.max(), 50)
    for f, style in zip(lines_hz, ("--", "-."), strict=False):
        ax.plot(v_line, v_line / f * 1e3, style, color="tab:red", lw=1, label=rf"$f = {f:g}$ Hz")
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
            label=rf"$f < {valid_hz:g}$ Hz (tail invalid)",
        )
        ax.plot(v_line, v_line / valid_hz * 1e3, color="0.4", lw=0.8)
    handles, _ = ax.get_legend_handles_labels()
    handles.append(Patch(facecolor="white", edgecolor="0.3", lw=0.6, label=DECAY_LABEL))
    ax.set_xlim(speeds.min(), speeds.max())
    ax.set_ylim(lam_mm.min(), lam_mm.max())
    ax.set_xlabel(SPEED_LABEL)
    ax.set_ylabel(WAVELENGTH_LABEL)
    if legend:
        ax.legend(handles=handles, loc="upper left", fontsize=7)


@styled
def map_figure(m, title, valid_hz=None):
    """A one-panel figure of [`draw_map`][jaxcorr.plots.draw_map] (`valid_hz`: see there)."""
    fig = new_figure(6.5, 4.8)
    ax = fig.add_subplot()
    draw_map(ax, m, valid_hz=valid_hz)
    ax.set_title(title, fontsize=8)
    return fig


@styled
def curves_figure(panels, suptitle):
    """A row of line plots. `panels`: list of dicts with `x`, `curves` ({label: y}), `xlabel`,
    `ylabel` and optional `style` (matplotlib format string)."""
    fig = new_figure(4.2 * len(panels), 3.6)
    for k, p in enumerate(panels):
        ax = fig.add_subplot(1, len(panels), k + 1)
        for label, y in p["curves"].items():
            ax.plot(p["x"], y, p.get("style", "-o"), ms=2.5, label=label)
        ax.set_xlabel(p["xlabel"])
        ax.set_ylabel(p["ylabel"])
        ax.grid(True)
        ax.legend()
    fig.suptitle(suptitle, fontsize=9)
    return fig


@styled
def receptance_figure(freq_hz, curves, title):
    """Magnitude (log) and phase of receptances. curves: {label: complex array (m/N)}."""
    fig = new_figure(6.5, 5.6)
    ax_m, ax_p = fig.add_subplot(2, 1, 1), fig.add_subplot(2, 1, 2)
    for label, h in curves.items():
        h = np.asarray(h)
        ax_m.loglog(freq_hz, np.abs(h), label=label)
        ax_p.semilogx(freq_hz, np.degrees(np.angle(h)), label=label)
    ax_m.set_ylabel(r"receptance $|H|$ (m/N)")
    ax_p.set_ylabel(r"phase $\arg H$ (°)")
    ax_p.yaxis.set_major_locator(ticker.MultipleLocator(45))
    ax_p.set_xlabel(r"frequency $f$ (Hz)")
    log_axis(ax_m.xaxis)
    log_axis(ax_m.yaxis, plain=False)
    log_axis(ax_p.xaxis)
    for ax in (ax_m, ax_p):
        ax.grid(True, which="both")
        ax.legend()
    ax_m.set_title(title, fontsize=8)
    return fig


@styled
def tornado_figure(sens, top, title):
    """Tornado plot of a [`Sensitivity`][jaxcorr.sensitivities.Sensitivity]: elasticities of the worst
    growth g and of `λ*` for the `top` parameters ranked by |elasticity of g|."""
    n = min(top, len(sens.paths))
    fig = new_figure(8.0, 0.3 * n + 1.5)
    ax_g, ax_l = fig.add_subplot(1, 2, 1), fig.add_subplot(1, 2, 2, sharey=None)
    y = np.arange(n)[::-1]
    for ax, values, label in (
        (ax_g, sens.elasticity[:n], r"elasticity of $g$: $(p/g)\,\partial g/\partial p$"),
        (
            ax_l,
            sens.lambda_elasticity[:n],
            r"elasticity of $\lambda^*$: $(p/\lambda^*)\,\partial \lambda^*/\partial p$",
        ),
    ):
        colours = ["tab:red" if v > 0 else "tab:blue" for v in values]
        ax.barh(y, values, color=colours)
        ax.axvline(0, color="k", lw=0.8)
        ax.set_yticks(y)
        ax.set_xlabel(label, fontsize=8)
        ax.grid(True, axis="x")
    ax_g.set_yticklabels(sens.paths[:n], fontsize=7)
    ax_l.set_yticklabels([])
    ax_g.set_title(
        r"red: raising $p$ makes $g$ more negative (faster growth)" if sens.worst < 0 else "", fontsize=7
    )
    fig.suptitle(
        f"{title}\n$g = {sens.worst:.4g}$ W at $\\lambda^* = {sens.wavelength * 1e3:.4g}$ mm", fontsize=8
    )
    return fig


@styled
def history_figure(history, paths):
    """Convergence of [`optimise`][jaxcorr.optimisation.optimise]: worst growth and each varied parameter
    against iteration, one line per start."""
    fig = new_figure(3.6 * (1 + len(paths)), 3.2)
    starts = np.asarray(history["start"])
    for k, key in enumerate(["worst_growth_w"] + list(paths)):
        ax = fig.add_subplot(1, 1 + len(paths), k + 1)
        for j in np.unique(starts):
            sel = starts == j
            ax.plot(history["iteration"][sel], history[key][sel], lw=1, label=f"start {int(j) + 1}")
        ax.set_xlabel("iteration")
        ax.set_ylabel(r"worst growth $g$ (W)" if k == 0 else key, fontsize=8)
        ax.grid(True)
    fig.axes[0].legend()
    return fig


@styled
def study_history_figure(history, positions, names, top=8):
    """Convergence of a design-study search ([`jaxcorr.design_search.search`][jaxcorr.design_search.search]):
    the worst growth g (W) against evaluation, and each variable's position in its bounds (0: lower,
    1: upper; `positions` (evaluations, n), `names` (n,)), the `top` that moved most labelled."""
    fig = new_figure(11.0, 3.8)
    ax = fig.add_subplot(1, 2, 1)
    it = np.asarray(history["iteration"])
    g = np.asarray(history["worst_growth_w"])
    feasible = np.asarray(history["violation"]) <= 1e-12
    ax.plot(it, g, lw=1, label="each evaluation")
    best = np.maximum.accumulate(np.where(feasible, g, -np.inf))
    ax.plot(it[np.isfinite(best)], best[np.isfinite(best)], lw=1.5, label="best feasible")
    ax.set_xlabel("evaluation")
    ax.set_ylabel(r"worst growth $g$ (W)")
    ax.grid(True)
    ax.legend()
    ax = fig.add_subplot(1, 2, 2)
    positions = np.asarray(positions)
    moved = np.argsort(-np.abs(positions[-1] - positions[0]))[:top]
    for j in range(positions.shape[1]):
        label = names[j] if j in moved else None
        ax.plot(it, positions[:, j], lw=1.2 if label else 0.6, color=None if label else "0.75", label=label)
    ax.set_ylim(-0.03, 1.03)
    ax.set_xlabel("evaluation")
    ax.set_ylabel("position in the bounds (0: lower, 1: upper)", fontsize=8)
    ax.grid(True)
    ax.legend(fontsize=6, loc="center left", bbox_to_anchor=(1.0, 0.5))
    return fig


@styled
def sweep_figure(sweep, title):
    """Growth -min Re(W1) at the worst speed and wavelength of a
    [`product_sweep`][jaxcorr.sweep.product_sweep] over one parameter (a line, zero marked) or two
    (a map coloured on each side of zero, [`DIVERGING`][jaxcorr.plots.DIVERGING], with the zero contour)."""
    paths = list(sweep.values)
    fig = new_figure(6.0, 4.4)
    ax = fig.add_subplot()
    growth = -np.asarray(sweep.worst)
    label = WORST_GROWTH_LABEL + r"; $> 0$: grows"
    if len(paths) == 1:
        ax.plot(sweep.values[paths[0]], growth, "-o", ms=2.5)
        ax.axhline(0.0, color="k", lw=0.8)
        ax.set_xlabel(paths[0])
        ax.set_ylabel(label)
        ax.grid(True)
    else:
        x = sweep.values[paths[0]].reshape(sweep.shape)
        y = sweep.values[paths[1]].reshape(sweep.shape)
        z = growth.reshape(sweep.shape)
        pc = ax.pcolormesh(x, y, z, cmap=DIVERGING, norm=diverging_norm(z), shading="nearest")
        colorbar(fig, pc, ax, label)
        zero_contour(ax, x, y, z)
        ax.set_xlabel(paths[0])
        ax.set_ylabel(paths[1])
    ax.set_title(title, fontsize=8)
    return fig


def _year_colours(years):
    """A sequential colour per year and the mappable of its colour bar: one discrete bin per year while
    the colour map has enough colours for them, else a continuous scale."""
    years = np.asarray(years, dtype=float)
    step = float(np.min(np.diff(years))) if years.size > 1 else 1.0
    edges = np.concatenate([years - step / 2, [years[-1] + step / 2]])
    cmap = matplotlib.colormaps[SEQUENTIAL]
    if years.size < cmap.N:
        norm = colors.BoundaryNorm(edges, cmap.N)
    else:
        norm = colors.Normalize(edges[0], edges[-1])
    return [cmap(norm(y)) for y in years], ScalarMappable(norm=norm, cmap=cmap)


@styled
def forecast_figure(wavelengths, years, levels, iso_wavelengths, iso_levels, threshold_db, title):
    """Johansson & Nielsen (2007) Fig 13 style: roughness level spectra (dB re 1 µm) against wavelength
    (mm, log axis, long wavelengths left), one line per year coloured by year (a colour bar, not a legend),
    with the ISO 3095 limit and the grinding threshold; below, each year's change since year 0 (dB), which
    separates years whose levels overlap. wavelengths (n_b,) m; years (n_y,); levels (n_y, n_b) dB."""
    fig = new_figure(6.5, 6.0)
    ax, ax_d = fig.subplots(2, 1, sharex=True, height_ratios=(3, 2))
    lam_mm = np.asarray(wavelengths) * 1e3
    order = np.argsort(lam_mm)[::-1]
    levels = np.asarray(levels)[:, order]
    colours, mappable = _year_colours(years)
    for i in range(len(years)):
        ax.semilogx(lam_mm[order], levels[i], "-o", ms=2, lw=1.0, color=colours[i])
        ax_d.semilogx(lam_mm[order], levels[i] - levels[0], "-", lw=1.0, color=colours[i])
    iso_mm = np.asarray(iso_wavelengths) * 1e3
    ax.semilogx(iso_mm, iso_levels, "--", color="tab:red", lw=1.2, label="ISO 3095 limit")
    ax.axhline(threshold_db, color="k", ls=":", lw=1.2, label="grinding threshold")
    ax_d.axhline(0.0, color="k", lw=0.6)
    log_axis(ax.xaxis, reverse=True)
    ax.set_ylabel(r"roughness level $L_r$ (dB re 1 µm)")
    ax_d.set_ylabel(r"change since year 0 (dB)")
    ax_d.set_xlabel(WAVELENGTH_LABEL)
    for a in (ax, ax_d):
        a.grid(True, which="major")
        a.grid(True, which="minor", alpha=0.12)
    ax.legend(loc="best")
    cb = fig.colorbar(mappable, ax=[ax, ax_d], label="year", aspect=40)
    cb.set_ticks(ticker.MaxNLocator(min(len(years), 11), integer=True))
    ax.set_title(title, fontsize=8)
    return fig


@styled
def simulation_figure(out, title):
    """Time-domain pass ([`run`][jaxcorr.timedomain.study.run] output): contact force and creepage
    against position, their amplitude spectra against wavelength, and the wear spectrum."""
    fig = new_figure(10.0, 7.5)
    axes = [fig.add_subplot(3, 2, k + 1) for k in range(6)]
    x = out["x_m"]
    axes[0].plot(x, out["normal_force"] / 1e3, lw=0.6)
    axes[0].set_ylabel(r"contact force $P$ (kN)")
    axes[1].plot(x, out["creepage"] * 1e3, lw=0.6, color="tab:orange")
    axes[1].set_ylabel(r"creepage $\xi$ ($10^{-3}$)")
    for ax in axes[:2]:
        ax.axvspan(x[0], out["settle_m"], color="0.85", label="settling (excluded)")
        ax.set_xlabel(r"position $x$ (m)")
        ax.legend(loc="upper right")
    panels = (
        (axes[2], "normal_force", r"amplitude of $P$ (N)"),
        (axes[3], "creepage", r"amplitude of $\xi$"),
        (axes[4], "wear_depth", "wear depth per passage (m)"),
        (axes[5], "profile_change", "profile change after all passages (m)"),
    )
    for ax, name, label in panels:
        lam = out[f"{name}_spectrum_wavelength_m"] * 1e3
        amp = out[f"{name}_spectrum_amplitude"]
        keep = (lam >= 5) & (lam <= 1000)
        ax.loglog(lam[keep], np.maximum(amp[keep], 1e-300), lw=0.8)
        log_axis(ax.xaxis)
        ax.set_xlabel(WAVELENGTH_LABEL)
        ax.set_ylabel(label)
        ax.grid(True, which="both")
    fig.suptitle(title, fontsize=9)
    return fig
