"""The house style of every figure (jaxcorr.plots): PNG at 200 dpi, vector PDF and SVG taken from the
suffix, an unknown suffix refused before anything is drawn or written, symbols in mathtext (no ASCII
`tau`, `lambda*`, `mu`, `um`, `a0`), colour bars with round ticks, a note for the white (decaying)
part of a growth map, the stability map's signed quantities on a colour map centred on zero, and the
forecast's years on a colour bar. Figures are drawn from hand-made arrays (no model run)."""

import re
import types
import xml.etree.ElementTree as ET

import jax.numpy as jnp
import matplotlib
import numpy as np
import pytest
from matplotlib import colors
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.collections import QuadMesh
from matplotlib.contour import ContourSet
from PIL import Image

import jaxcorr as jc
from jaxcorr import plots
from jaxcorr import reproduce as rp
from jaxcorr.cli import main
from jaxcorr.cli.args import FIGURE_EXTENSIONS
from jaxcorr.cli.stability import stability_figure
from jaxcorr.cli.validate import spectra_figure
from jaxcorr.growth import GrowthMap
from jaxcorr.sensitivities import Sensitivity

SPEEDS = np.linspace(10.0, 60.0, 6)
LAM = np.linspace(0.02, 0.2, 19)


def growth_map(scale=6.761, speeds=SPEEDS, wavelengths=LAM):
    """A map that grows (Re(W1) < 0) in a band of wavelengths and decays elsewhere; its largest growth
    `scale` W, not a round number."""
    bump = np.sin(np.pi * (wavelengths - 0.02) / 0.12)
    re_w1 = -scale * np.outer(speeds / speeds.max(), bump)
    k = np.argmin(re_w1, axis=1)
    return GrowthMap(
        speeds=speeds,
        wavelengths=wavelengths,
        re_w1=re_w1,
        min_re_w1=re_w1.min(axis=1),
        dominant_wavelength=wavelengths[k],
        dominant_frequency=speeds / wavelengths[k],
    )


def fake_growth_map(system, speeds, wavelengths):
    """Stands in for the model's growth map (the figures are tested, not the model)."""
    return growth_map(float(np.max(speeds)), np.asarray(speeds), np.asarray(wavelengths))


def stability_panels():
    """Growth rates of both signs, lopsided (-413 to +57 1/s), and a wear growth of both signs."""
    speeds, taus = np.linspace(5.0, 60.0, 12), np.linspace(0.9, 0.999, 6)
    v, t = np.meshgrid(speeds, taus)
    margin = 413.0 * (0.97 - t) / 0.07 * np.exp(-(((v - 15.0) / 20.0) ** 2)) - 3.0
    min_re_w1 = 700.0 * (v - 52.0) / 52.0 - 2400.0 * np.exp(-(((v - 15.0) / 5.0) ** 2)) * t
    return speeds, taus, margin, 60.0 + 0.1 * v, min_re_w1


def forecast_args():
    bands = np.arange(16, -6, -1)
    lam = 10.0 ** (-bands / 10.0)
    years = np.arange(11.0)
    base = 17.0 - 0.8 * np.arange(bands.size)
    rate = 0.08 * np.sin(bands / 2.0)
    levels = base[None, :] + years[:, None] * rate[None, :]
    return lam, years, levels, lam[:10], base[:10], 31.0, "x2_uic60: ArchardWear"


def simulation_out():
    x = np.linspace(0.0, 20.0, 400)
    lam = np.geomspace(0.002, 2.0, 60)
    out = {"x_m": x, "settle_m": 2.0, "normal_force": 5e4 + 1e3 * np.sin(x), "creepage": 4e-3 + 0 * x}
    for name in ("normal_force", "creepage", "wear_depth", "profile_change"):
        out[f"{name}_spectrum_wavelength_m"] = lam
        out[f"{name}_spectrum_amplitude"] = 1e-9 / lam
    return out


def sensitivity():
    return Sensitivity(
        paths=["contact.tractive_ratio", "wheel.mass"],
        values=np.array([0.1, 600.0]),
        gradient=np.array([-40.0, -1e-3]),
        fd_gradient=np.array([-40.0, -1e-3]),
        elasticity=np.array([0.6, 0.1]),
        lambda_gradient=np.array([0.01, 0.0]),
        fd_lambda_gradient=np.array([0.01, 0.0]),
        lambda_elasticity=np.array([0.01, 0.0]),
        worst=-6.761,
        wavelength=0.1266,
        skipped={},
    )


def study():
    lam = 10.0 ** (-np.arange(16, -6, -1) / 10.0)
    spectrum = types.SimpleNamespace(
        rail="inner", model="linear", wavelengths=lam, levels=np.outer(np.arange(3.0), np.ones(lam.size))
    )
    return types.SimpleNamespace(
        name="x2", title="X2 line", spectra=[spectrum], marks=[(0.03, 0.08, "measured corrugation")]
    )


def fake_receptance_curves(track, w):
    return {"above a sleeper": 1e-9 / (1 + 1j * w / 600), "mid-span": 1.2e-9 / (1 + 1j * w / 600)}


@pytest.fixture(scope="module")
def every_figure():
    """{name: Figure} of every drawing function of the package on hand-made inputs, drawn once."""
    with pytest.MonkeyPatch.context() as monkeypatch:
        yield {name: drawn(fig) for name, fig in _every_figure(monkeypatch).items()}


def _every_figure(monkeypatch):
    from jaxcorr import receptances

    monkeypatch.setattr(receptances, "receptance_curves", fake_receptance_curves)
    monkeypatch.setattr(receptances, "receptance", lambda track, w: 1e-9 / (1j * w / 600) ** 2)
    monkeypatch.setattr(rp, "growth_map", fake_growth_map)
    monkeypatch.setattr(rp, "SPEEDS", SPEEDS)
    monkeypatch.setattr(rp, "WAVELENGTHS", LAM)
    monkeypatch.setattr(rp, "FIG5_TAUS", np.linspace(0.1, 0.9, 3))
    system = jc.load_preset("afferrante2009")
    discrete = jc.load_preset("grassie_br_concrete")
    title = "afferrante2009: " + plots.system_label(system)
    sweep2 = types.SimpleNamespace(
        values={
            "contact.tractive_ratio": np.repeat([0.1, 0.3, 0.5], 3),
            "wheel.mass": np.tile([500.0, 600, 700], 3),
        },
        worst=np.linspace(-5.3, 1.7, 9),
        shape=(3, 3),
    )
    figs = {
        "map": plots.map_figure(growth_map(), title, valid_hz=plots.RECEPTANCE_VALID_HZ),
        "stability": stability_figure(*stability_panels(), "stability: " + plots.system_label(system)),
        "forecast": plots.forecast_figure(*forecast_args()),
        "receptance": plots.receptance_figure(
            np.geomspace(50, 3000, 20), {"above a sleeper": np.full(20, 1e-9 + 1e-10j)}, "BR track"
        ),
        "tornado": plots.tornado_figure(sensitivity(), 2, "afferrante2009"),
        "history": plots.history_figure(
            {"start": np.zeros(4), "iteration": np.arange(4), "worst_growth_w": -np.arange(4.0)}, []
        ),
        "study_history": plots.study_history_figure(
            {"iteration": np.arange(4), "worst_growth_w": -np.arange(4.0)[::-1], "violation": np.zeros(4)},
            np.linspace(0.0, 1.0, 8).reshape(4, 2),
            ["track.pad_stiffness", "wheel.inertia"],
        ),
        "sweep": plots.sweep_figure(sweep2, "afferrante2009: worst growth"),
        "simulate": plots.simulation_figure(
            simulation_out(), "grassie_br_concrete: " + plots.quantity("V", 30)
        ),
        "validate": spectra_figure(study()),
    }
    for name in ("fig3", "fig4", "fig5", "fig6", "fig7"):
        figs[name] = rp.FIGURES[name](system)[0]
    for name in ("fig8", "fig9", "fig10"):
        figs[name] = rp.FIGURES[name](discrete)[0]
    return figs


def drawn(fig):
    FigureCanvasAgg(fig).draw()
    return fig


def figure_texts(fig):
    """Titles, axis labels (colour-bar labels among them), legend entries and free texts of `fig`."""
    texts = [fig.get_suptitle()]
    for ax in fig.axes:
        texts += [ax.get_title(loc) for loc in ("left", "center", "right")]
        texts += [ax.get_xlabel(), ax.get_ylabel()]
        if ax.get_legend():
            texts += [t.get_text() for t in ax.get_legend().get_texts()]
        texts += [t.get_text() for t in ax.texts]
    return [t for t in texts if t]


def colorbar_axes(fig):
    return [ax for ax in fig.axes if ax.get_label() == "<colorbar>"]


def colorbar_ticks(cax):
    """The tick values of a (vertical) colour bar within its range: those it shows."""
    lo, hi = sorted(cax.get_ylim())
    tol = 1e-9 * (hi - lo)
    return [v for v in cax.get_yticks() if lo - tol <= v <= hi + tol]


ASCII = re.compile(r"(?<![\\\w])(lambda\*?|tau|mu|um)(?![\w])|\ba0\b|kg m2|Re\(W1\)|->|\bdeg\b")


def test_every_figure_writes_symbols_and_units_in_mathtext(every_figure):
    for name, fig in every_figure.items():
        texts = figure_texts(fig)
        assert texts, name
        bad = [t for t in texts if ASCII.search(t)]
        assert bad == [], f"{name}: ASCII symbols in {bad}"
        assert all(t.count("$") % 2 == 0 for t in texts), name


def test_system_label_and_quantities_are_mathtext():
    label = plots.system_label(jc.load_preset("afferrante2009"))
    assert r"$I_w = 27.77\ \mathrm{kg\,m^2}$" in label
    assert r"$\tau = 0.1$" in label and r"$\mu = 0.4$" in label and r"$d = 3\,a_0$" in label
    assert r"$P_0 = 50$ kN" in label
    assert plots.quantity("I_w", float("inf")) == r"$I_w = \infty\ \mathrm{kg\,m^2}$"
    with pytest.raises(ValueError, match="quantity key = 'x'"):
        plots.quantity("x", 1.0)


def is_round_step(step):
    mantissa = step / 10 ** np.floor(np.log10(step))
    return any(np.isclose(mantissa, m) for m in (1.0, 2.0, 2.5, 5.0, 10.0))


def test_colorbar_ticks_are_round(every_figure):
    """Each colour bar of every figure ticks at numbers of at most 3 significant digits, evenly spaced at
    1, 2, 2.5 or 5 times a power of ten (on each side of zero for a diverging norm); the map's largest
    growth is 6.761 W, the stability map's ranges -413 ... 57 1/s."""
    checked = 0
    for name, fig in every_figure.items():
        for cax in colorbar_axes(fig):
            ticks = np.asarray(colorbar_ticks(cax))
            assert len(ticks) >= 3, (name, ticks)
            for v in ticks:
                assert float(f"{v:.3g}") == pytest.approx(v, abs=1e-12), (name, v)
            for side in (ticks[ticks <= 0], ticks[ticks >= 0]):
                if side.size > 1:
                    step = np.diff(side)
                    assert np.allclose(step, step[0]) and is_round_step(step[0]), (name, ticks)
            checked += 1
    assert checked >= 8


def test_growth_map_legend_says_white_is_decay():
    fig = plots.map_figure(growth_map(), "t")
    texts = [t.get_text() for t in fig.axes[0].get_legend().get_texts()]
    assert plots.DECAY_LABEL in texts and "decays" in plots.DECAY_LABEL
    (cs,) = [c for c in fig.axes[0].collections if isinstance(c, ContourSet)]
    assert cs.levels[0] == 0.0 and cs.levels[-1] >= 6.761  # white below 0: Re(W1) >= 0
    step = np.diff(cs.levels)
    assert np.allclose(step, step[0]) and 7 <= step.size <= 14 and is_round_step(step[0])


def test_stability_map_is_diverging_and_centred_on_zero():
    fig = stability_figure(*stability_panels(), "t")
    panels = [ax for ax in fig.axes if ax not in colorbar_axes(fig)]
    assert len(panels) == 2
    for ax in panels:
        (mesh,) = [c for c in ax.collections if isinstance(c, QuadMesh)]
        norm = mesh.norm
        assert isinstance(norm, colors.TwoSlopeNorm) and norm.vcenter == 0.0
        assert float(norm(0.0)) == pytest.approx(0.5)
        assert norm.vmin < 0 < norm.vmax
        assert mesh.get_cmap().name == plots.DIVERGING
        zero = [c for c in ax.collections if isinstance(c, ContourSet) and list(c.levels) == [0.0]]
        assert len(zero) == 1, "a zero contour line"
    # the lopsided growth rate keeps its range on each side: -413 ... 57 is not clipped to +-57
    data = -stability_panels()[2]
    (mesh,) = [c for c in panels[0].collections if isinstance(c, QuadMesh)]
    assert mesh.norm.vmin == pytest.approx(data.min()) and mesh.norm.vmax == pytest.approx(data.max())


def test_diverging_norm_of_one_sign_is_symmetric():
    norm = plots.diverging_norm([-3.0, -1.0])
    assert (norm.vmin, norm.vcenter, norm.vmax) == (-3.0, 0.0, 3.0)


def test_forecast_years_on_a_colour_bar_and_a_readable_log_axis():
    fig = drawn(plots.forecast_figure(*forecast_args()))
    ax = fig.axes[0]
    labels = [t.get_text() for t in ax.get_legend().get_texts()]
    assert labels == ["ISO 3095 limit", "grinding threshold"]  # no entry per year
    (cax,) = colorbar_axes(fig)
    assert cax.get_ylabel() == "year"
    year_lines = [ln for ln in ax.get_lines() if ln.get_marker() == "o"]
    assert len(year_lines) == 11
    assert len({ln.get_color() for ln in year_lines}) == 11  # a colour per year
    bottom = fig.axes[1]
    assert bottom.get_xlabel() == plots.WAVELENGTH_LABEL and "mm" in bottom.get_xlabel()
    assert bottom.xaxis.get_inverted()  # long wavelengths left
    lo, hi = sorted(bottom.get_xlim())
    shown = [
        t.get_text()
        for t, v in zip(bottom.get_xticklabels(), bottom.get_xticks(), strict=True)
        if lo <= v <= hi and t.get_text()
    ]
    assert len(shown) >= 5, shown
    assert all(re.fullmatch(r"\d+(\.\d+)?", s) for s in shown), shown  # plain numbers, no 10^k


def test_style_does_not_leak_into_the_callers_matplotlib():
    before = dict(matplotlib.rcParams)
    plots.map_figure(growth_map(), "t")
    assert dict(matplotlib.rcParams) == before


def test_png_is_written_at_200_dpi(tmp_path):
    fig = plots.map_figure(growth_map(), "t")
    path = tmp_path / "map.png"
    plots.save_figure(fig, str(path))
    data = path.read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n"
    with Image.open(path) as img:
        dpi = img.info["dpi"]
        size = img.size
    assert dpi == pytest.approx((plots.DPI, plots.DPI), rel=1e-3) and plots.DPI == 200
    w, h = fig.get_size_inches()
    assert size == (round(w * 200), round(h * 200))


@pytest.mark.parametrize("suffix", [".pdf", ".svg", ".PDF"])
def test_vector_figures_are_written_when_asked(tmp_path, suffix):
    fig = plots.map_figure(growth_map(), r"$\tau = 0.1$")
    path = tmp_path / f"map{suffix}"
    plots.save_figure(fig, str(path))
    data = path.read_bytes()
    if suffix.lower() == ".pdf":
        assert data[:5] == b"%PDF-" and data.rstrip().endswith(b"%%EOF")
    else:
        assert data[:5] == b"<?xml"
        root = ET.fromstring(data)
        assert root.tag == "{http://www.w3.org/2000/svg}svg"
    assert [p.name for p in tmp_path.iterdir()] == [path.name]  # no temporary file left
    assert b"CreationDate" not in data and b"<dc:date>" not in data  # no date in the file


def test_unknown_suffix_is_refused_and_nothing_written(tmp_path):
    fig = plots.map_figure(growth_map(), "t")
    for name in ("map.jpg", "map", "map.png.txt"):
        with pytest.raises(ValueError, match=r"\.png, \.pdf, \.svg"):
            plots.save_figure(fig, str(tmp_path / name))
    assert list(tmp_path.iterdir()) == []
    assert FIGURE_EXTENSIONS == plots.FIGURE_SUFFIXES  # the command line accepts what the saver writes


def test_cli_refuses_an_unknown_figure_suffix_before_computing(tmp_path, monkeypatch, capsys):
    from jaxcorr.cli import maps

    def never(*args, **kwargs):
        raise AssertionError("computed before checking --out")

    monkeypatch.setattr(maps, "growth_map", never)
    out = tmp_path / "map.jpg"
    assert main(["map", "--out", str(out), "--data", str(tmp_path / "m.csv")]) == 2
    err = capsys.readouterr().err
    assert ".png" in err and ".pdf" in err and ".svg" in err
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize("suffix", [".pdf", ".svg"])
def test_map_command_writes_the_format_of_the_suffix_and_its_numbers(tmp_path, monkeypatch, suffix):
    from jaxcorr.cli import maps

    def device_map(system, speeds, wavelengths):
        m = fake_growth_map(system, speeds, wavelengths)
        return GrowthMap(**{k: jnp.asarray(v) for k, v in vars(m).items()})

    monkeypatch.setattr(maps, "growth_map", device_map)
    out, data = tmp_path / f"map{suffix}", tmp_path / "map.csv"
    argv = ["map", "--speeds", "10:60:6", "--wavelengths-mm", "20:200:19", "--out", str(out)]
    assert main([*argv, "--data", str(data)]) == 0
    head = out.read_bytes()[:5]
    assert head == (b"%PDF-" if suffix == ".pdf" else b"<?xml")
    rows = np.genfromtxt(data, delimiter=",", names=True)
    assert rows.size == 6 * 19 and np.isfinite(rows["re_w1_W"]).all()


def test_folder_commands_take_a_figure_format(tmp_path, monkeypatch, capsys):
    """`reproduce` and `validate` write into a folder: `--format pdf|svg` sets their figures' format, any
    other is refused (exit 2, the valid ones listed) before anything runs."""
    from jaxcorr.cli import reproduce as cli_reproduce
    from jaxcorr.cli.validate import write_study

    for argv in (
        ["reproduce", "--out", str(tmp_path / "r")],
        ["validate", "x2", "--out", str(tmp_path / "v")],
    ):
        assert main([*argv, "--format", "jpg"]) == 2
        err = capsys.readouterr().err
        assert "'png', 'pdf', 'svg'" in err
    assert list(tmp_path.iterdir()) == []

    def fig4(system):
        return plots.curves_figure(
            [dict(x=SPEEDS, curves={"a": SPEEDS}, xlabel=plots.SPEED_LABEL, ylabel="y")], "t"
        ), {"speed_m_s": SPEEDS}

    monkeypatch.setattr(cli_reproduce.rp, "FIGURES", {"fig4": fig4})
    assert main(["reproduce", "--out", str(tmp_path / "r"), "--format", "svg"]) == 0
    assert sorted(p.name for p in (tmp_path / "r").iterdir()) == ["fig4.csv", "fig4.svg"]
    assert (tmp_path / "r" / "fig4.svg").read_bytes()[:5] == b"<?xml"

    spectrum = types.SimpleNamespace(
        rail="inner",
        model="linear",
        bands=np.arange(3),
        wavelengths=LAM[:3],
        levels=np.zeros((2, 3)),
        growth_per_pass=np.zeros(3),
    )
    s = types.SimpleNamespace(
        name="demo",
        title="t",
        spectra=[spectrum],
        marks=(),
        statements=(),
        ablations=(),
        key_wavelengths=LAM[:1],
        extra=None,
    )
    written = write_study(s, str(tmp_path), "pdf")
    assert str(tmp_path / "demo_spectra.pdf") in written
    assert (tmp_path / "demo_spectra.pdf").read_bytes()[:5] == b"%PDF-"


def test_forecast_with_more_years_than_the_colour_map_has_colours():
    lam, _, _, iso_lam, iso_levels, threshold, title = forecast_args()
    years = np.arange(401.0)
    levels = 17.0 - 0.8 * np.arange(lam.size)[None, :] + 0.01 * years[:, None]
    fig = drawn(plots.forecast_figure(lam, years, levels, iso_lam, iso_levels, threshold, title))
    year_lines = [ln for ln in fig.axes[0].get_lines() if ln.get_marker() == "o"]
    assert len(year_lines) == 401
    first, last = year_lines[0].get_color(), year_lines[-1].get_color()
    assert first != last  # the scale still spans the years
