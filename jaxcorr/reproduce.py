"""The results of Afferrante & Ciavarella (2009), "Short-pitch rail corrugation: a possible
resonance-free regime as a step forward to explain the 'enigma'?", Wear, Figs 3–10, recomputed: each
function returns a Figure and the columns of numbers behind it.

Figs 3–7 take any system (the paper's: preset afferrante2009, the Euler-tail track) and set the values
each figure varies (tau, d, I_w, P0). Figs 8–10 (`DISCRETE_FIGURES`) are those of a discretely
supported track; [`discrete_system`][jaxcorr.reproduce.discrete_system] chooses it: the given system when its
track is discrete, otherwise the preset `DISCRETE_PRESET` (the paper's BR concrete track) with the same
overrides. Every other value is the system's: nothing of a preset is repeated here."""

import numpy as np

from .growth import growth_map
from .params import DiscreteTrack, replace
from .plots import (
    F_STAR_LABEL,
    LAMBDA_STAR_LABEL,
    MIN_RE_W1_LABEL,
    SPEED_LABEL,
    TAU_LABEL,
    curves_figure,
    draw_map,
    new_figure,
    quantity,
    styled,
    system_label,
    tail_valid_hz,
)

SPEEDS = np.linspace(10.0, 60.0, 51)  # m/s, the paper's speed axis
WAVELENGTHS = np.linspace(0.02, 0.2, 361)  # m, lambda >= 20 mm (short-pitch range and above)
DISCRETE_FIGURES = ("fig8", "fig9", "fig10")
DISCRETE_PRESET = "grassie_br_concrete"  # the BR concrete-sleeper track of the paper's Fig 8


def _map(system, updates=None):
    return growth_map(replace(system, updates or {}), SPEEDS, WAVELENGTHS)


def discrete_system(system, overrides=None):
    """The system of Figs 8–10: `system` if its track is a [`DiscreteTrack`][jaxcorr.params.DiscreteTrack],
    otherwise the preset `DISCRETE_PRESET` with `overrides` ({dotted path: value}, those
    applied to `system`). Returns (system, True where it is the preset)."""
    if isinstance(system.track, DiscreteTrack):
        return system, False
    from .presets import load_preset

    return load_preset(DISCRETE_PRESET, overrides=overrides or {}), True


def _check_discrete(system, name):
    if not isinstance(system.track, DiscreteTrack):
        raise ValueError(  # noqa: TRY004 (a bad input value, not a programming error)
            f"{name} needs a DiscreteTrack, got {type(system.track).__name__} (see discrete_system)"
        )


@styled
def fig3(system):
    """Maps of -Re(W1) for d = 3, 6, 9, 12 a0 (tau = 0.1)."""
    fig = new_figure(10.0, 7.6)
    cols = {}
    for k, n in enumerate((3.0, 6.0, 9.0, 12.0)):
        s = replace(system, {"contact.d_over_a": n, "contact.tractive_ratio": 0.1})
        m = _map(s)
        ax = fig.add_subplot(2, 2, k + 1)
        draw_map(ax, m, valid_hz=tail_valid_hz(s.track), legend=k == 0)
        ax.set_title(f"({'abcd'[k]}) " + rf"$d = 2b = {n:g}\,a_0$", fontsize=9)
        cols[f"dominant_wavelength_m_d{n:g}"] = m.dominant_wavelength
        cols[f"min_re_w1_W_d{n:g}"] = m.min_re_w1
    fig.suptitle("Fig 3: " + system_label(s, skip=("d",)), fontsize=9)
    return fig, {"speed_m_s": SPEEDS, **cols}


def fig4(system):
    """min Re(W1) and `f*` against V for d = 3, 6, 9, 12 a0 (tau = 0.1)."""
    mins, freqs, cols = {}, {}, {}
    for n in (3.0, 6.0, 9.0, 12.0):
        m = _map(system, {"contact.d_over_a": n, "contact.tractive_ratio": 0.1})
        mins[quantity("d", n)] = np.asarray(m.min_re_w1)
        freqs[quantity("d", n)] = np.asarray(m.dominant_frequency)
        cols[f"min_re_w1_W_d{n:g}"] = m.min_re_w1
        cols[f"dominant_frequency_hz_d{n:g}"] = m.dominant_frequency
    fig = curves_figure(
        [
            dict(x=SPEEDS, curves=mins, xlabel=SPEED_LABEL, ylabel=MIN_RE_W1_LABEL),
            dict(x=SPEEDS, curves=freqs, xlabel=SPEED_LABEL, ylabel=F_STAR_LABEL),
        ],
        f"Fig 4: {quantity('tau', 0.1)}, " + system_label(system, skip=("tau", "d")),
    )
    return fig, {"speed_m_s": SPEEDS, **cols}


FIG5_SPEEDS = (10.0, 20.0, 30.0, 40.0, 50.0, 60.0)
FIG5_TAUS = np.linspace(0.02, 0.9, 45)
FIG5_CURVE_TAUS = (0.1, 0.3, 0.5, 0.7, 0.9)


def fig5(system):
    """(a) `λ*` against tau at several speeds; (b) min Re(W1) against V for several tau (d = 3 a0)."""
    idx = [int(np.argmin(np.abs(SPEEDS - v))) for v in FIG5_SPEEDS]
    lam = np.array(
        [
            np.asarray(_map(system, {"contact.tractive_ratio": float(t)}).dominant_wavelength)[idx]
            for t in FIG5_TAUS
        ]
    )
    mins = {
        quantity("tau", t): np.asarray(_map(system, {"contact.tractive_ratio": t}).min_re_w1)
        for t in FIG5_CURVE_TAUS
    }
    fig = curves_figure(
        [
            dict(
                x=FIG5_TAUS,
                curves={quantity("V", v): lam[:, k] * 1e3 for k, v in enumerate(FIG5_SPEEDS)},
                xlabel=TAU_LABEL,
                ylabel=LAMBDA_STAR_LABEL,
            ),
            dict(x=SPEEDS, curves=mins, xlabel=SPEED_LABEL, ylabel=MIN_RE_W1_LABEL),
        ],
        "Fig 5: " + system_label(system, skip=("tau",)),
    )
    cols_a = {
        "tractive_ratio": FIG5_TAUS,
        **{f"dominant_wavelength_m_V{v:g}": lam[:, k] for k, v in enumerate(FIG5_SPEEDS)},
    }
    cols_b = {
        "speed_m_s": SPEEDS,
        **{f"min_re_w1_W_tau{t:g}": mins[quantity("tau", t)] for t in FIG5_CURVE_TAUS},
    }
    return fig, (cols_a, cols_b)


def _vs_speed(system, cases, title):
    lam, mins, cols = {}, {}, {}
    for label, key, updates in cases:
        m = _map(system, updates)
        lam[label] = np.asarray(m.dominant_wavelength) * 1e3
        mins[label] = np.asarray(m.min_re_w1)
        cols[f"dominant_wavelength_m_{key}"] = m.dominant_wavelength
        cols[f"min_re_w1_W_{key}"] = m.min_re_w1
    fig = curves_figure(
        [
            dict(x=SPEEDS, curves=lam, xlabel=SPEED_LABEL, ylabel=LAMBDA_STAR_LABEL),
            dict(x=SPEEDS, curves=mins, xlabel=SPEED_LABEL, ylabel=MIN_RE_W1_LABEL),
        ],
        title,
    )
    return fig, {"speed_m_s": SPEEDS, **cols}


def fig6(system):
    """Wheel inertia: I_w -> inf (constant creepage), I_w -> 0 (constant force), Table 1 (tau = 0.5)."""
    s = replace(system, {"contact.tractive_ratio": 0.5})
    iw = float(system.wheel.inertia)
    cases = [
        (r"$I_w \to \infty$", "Iinf", {"wheel.inertia": float("inf")}),
        (r"$I_w \to 0$", "I0", {"wheel.inertia": 0.0}),
        (quantity("I_w", iw), "Itable", {}),
    ]
    return _vs_speed(s, cases, "Fig 6: " + system_label(s, skip=("I_w",)))


FIG7_LOADS = (25e3, 50e3, 75e3, 100e3)


def fig7(system):
    """Normal load P0 = 25, 50, 75, 100 kN (tau = 0.5)."""
    s = replace(system, {"contact.tractive_ratio": 0.5})
    cases = [(quantity("P0", p), f"P{p / 1e3:g}kN", {"contact.normal_load": p}) for p in FIG7_LOADS]
    return _vs_speed(s, cases, "Fig 7: " + system_label(s, skip=("P0",)))


def fig8(system):
    """Vertical receptance of the discretely supported track of `system` (the paper's: the BR track,
    preset grassie_br_concrete) above a sleeper and at mid-span, with the Euler-beam tail of eq 30."""
    from .params import EulerTail
    from .plots import receptance_figure
    from .receptances import receptance, receptance_curves

    _check_discrete(system, "fig8")
    track = system.track
    freq = np.geomspace(50.0, 3000.0, 400)
    w = 2 * np.pi * freq
    curves = {k: np.asarray(v) for k, v in receptance_curves(track, w).items()}
    curves["Euler tail (eq 30)"] = np.asarray(receptance(EulerTail(rail=track.rail), w))
    fig = receptance_figure(
        freq,
        curves,
        f"Fig 8: discrete track (pad {float(track.pad_stiffness) / 1e6:g} "
        f"MN/m, sleeper {float(track.sleeper_mass):g} kg, spacing {float(track.spacing):g} m)",
    )
    cols = {"frequency_hz": freq}
    for label, key in (
        ("above a sleeper", "sleeper"),
        ("mid-span", "midspan"),
        ("Euler tail (eq 30)", "tail"),
    ):
        cols[f"re_h_{key}_m_per_N"], cols[f"im_h_{key}_m_per_N"] = curves[label].real, curves[label].imag
    return fig, cols


@styled
def _discrete_maps(base, cases, title, shape):
    """Fig 3-style maps of the discrete system `base` for a list of (label, key, updates)."""
    fig = new_figure(5.0 * shape[1], 3.9 * shape[0])
    cols = {"speed_m_s": SPEEDS}
    for k, (label, key, updates) in enumerate(cases):
        m = _map(base, updates)
        ax = fig.add_subplot(shape[0], shape[1], k + 1)
        draw_map(ax, m, valid_hz=None, legend=k == 0)
        ax.set_title(label, fontsize=9)
        cols[f"dominant_wavelength_m_{key}"] = m.dominant_wavelength
        cols[f"min_re_w1_W_{key}"] = m.min_re_w1
    fig.suptitle(title + ": " + system_label(base, skip=("I_w",)), fontsize=9)
    return fig, cols


def fig9(system):
    """Discrete supports (the paper's: BR track), transient model: excitation above a sleeper and
    between sleepers (at half the spacing) of `system`."""
    _check_discrete(system, "fig9")
    half = float(system.track.spacing) / 2
    return _discrete_maps(
        system,
        [
            ("(a) above a sleeper", "sleeper", {"track.position": 0.0}),
            ("(b) between sleepers", "midspan", {"track.position": half}),
        ],
        "Fig 9: discrete supports",
        (1, 2),
    )


def fig10(system):
    """Discrete supports, transient effects removed (steady model): I_w -> 0 and the system's inertia
    (the paper's: Table 1), above and between sleepers of `system`."""
    _check_discrete(system, "fig10")
    steady = {"model.transient": False}
    half = float(system.track.spacing) / 2
    iw = quantity("I_w", system.wheel.inertia)
    return _discrete_maps(
        system,
        [
            (
                r"(a) $I_w \to 0$, on sleepers",
                "I0_sleeper",
                {**steady, "wheel.inertia": 0.0, "track.position": 0.0},
            ),
            (f"(b) {iw}, on sleepers", "Itable_sleeper", {**steady, "track.position": 0.0}),
            (
                r"(c) $I_w \to 0$, between sleepers",
                "I0_midspan",
                {**steady, "wheel.inertia": 0.0, "track.position": half},
            ),
            (f"(d) {iw}, between sleepers", "Itable_midspan", {**steady, "track.position": half}),
        ],
        "Fig 10: steady model, discrete supports",
        (2, 2),
    )


FIGURES = {
    "fig3": fig3,
    "fig4": fig4,
    "fig5": fig5,
    "fig6": fig6,
    "fig7": fig7,
    "fig8": fig8,
    "fig9": fig9,
    "fig10": fig10,
}
