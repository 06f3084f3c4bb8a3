"""``jaxcorr reproduce`` honours --preset and --set: Figs 3-7 on the given system, Figs 8-10 on a
discretely supported one (the given system's when its track is discrete, else the BR preset with the
same overrides), with the bay geometry and the wheel inertia read from that system."""

import argparse

import numpy as np
import pytest

import jaxcorr as jc
from jaxcorr import reproduce as rp
from jaxcorr.cli.reproduce import figure_systems
from jaxcorr.growth import GrowthMap


def test_figs_8_to_10_use_the_br_preset_with_the_overrides(capsys):
    systems = figure_systems(argparse.Namespace(preset="afferrante2009", set=["contact.tractive_ratio=0.3"]))
    out = capsys.readouterr().out
    assert "preset grassie_br_concrete" in out and "with the --set overrides" in out
    expected = jc.load_preset("grassie_br_concrete", overrides={"contact.tractive_ratio": 0.3})
    for name in rp.DISCRETE_FIGURES:
        assert systems[name] == expected
    assert systems["fig3"] == jc.load_preset("afferrante2009", overrides={"contact.tractive_ratio": 0.3})


def test_figs_8_to_10_use_a_discrete_preset_itself(capsys):
    systems = figure_systems(argparse.Namespace(preset="x2_uic60", set=None))
    assert "use x2_uic60" in capsys.readouterr().out
    assert all(s == jc.load_preset("x2_uic60") for s in systems.values())


def test_discrete_figures_refuse_a_continuous_track():
    with pytest.raises(ValueError, match="fig9 needs a DiscreteTrack"):
        rp.fig9(jc.load_preset("afferrante2009"))


S06 = {"track.spacing": 0.6, "track.pad_stiffness": 90e6, "wheel.inertia": 20.0}


def test_fig8_reads_the_track_of_the_system():
    """A 0.6 m bay, 90 MN/m pads: Fig 8's title says so and its curves are that track's."""
    s = jc.load_preset("grassie_br_concrete", overrides=S06)
    fig, cols = rp.fig8(s)
    assert "pad 90 MN/m" in fig.axes[0].get_title() and "0.6 m" in fig.axes[0].get_title()
    h = complex(
        jc.receptance(jc.replace(s, {"track.position": 0.3}).track, 2 * np.pi * cols["frequency_hz"][0])
    )
    assert cols["re_h_midspan_m_per_N"][0] == pytest.approx(h.real, rel=1e-9)
    assert cols["im_h_midspan_m_per_N"][0] == pytest.approx(h.imag, rel=1e-9)


def test_figs_9_and_10_map_the_bay_and_inertia_of_the_system(monkeypatch):
    """The maps Figs 9-10 ask for (recorded, not computed): above a sleeper and at half the 0.6 m bay,
    the steady model for Fig 10, its inertia 20 kg m2 in the panel titles."""
    asked = []

    def fake_map(system, speeds, wavelengths):
        asked.append(system)
        re_w1 = -np.outer(speeds, np.ones_like(wavelengths))
        return GrowthMap(
            speeds=speeds,
            wavelengths=wavelengths,
            re_w1=re_w1,
            min_re_w1=re_w1[:, 0],
            dominant_wavelength=np.full(speeds.shape, 0.1),
            dominant_frequency=speeds / 0.1,
        )

    monkeypatch.setattr(rp, "growth_map", fake_map)
    s = jc.load_preset("grassie_br_concrete", overrides=S06)
    rp.fig9(s)
    assert asked == [jc.replace(s, {"track.position": 0.0}), jc.replace(s, {"track.position": 0.3})]
    asked.clear()
    fig, cols = rp.fig10(s)
    steady = {"model.transient": False}
    assert asked == [
        jc.replace(s, {**steady, "wheel.inertia": 0.0, "track.position": 0.0}),
        jc.replace(s, {**steady, "track.position": 0.0}),
        jc.replace(s, {**steady, "wheel.inertia": 0.0, "track.position": 0.3}),
        jc.replace(s, {**steady, "track.position": 0.3}),
    ]
    titles = [ax.get_title() for ax in fig.axes if ax.get_title()]
    inertia = r"$I_w = 20\ \mathrm{kg\,m^2}$"
    assert f"(b) {inertia}, on sleepers" in titles and f"(d) {inertia}, between sleepers" in titles
    assert set(cols) == {"speed_m_s"} | {
        f"{q}_{k}"
        for q in ("dominant_wavelength_m", "min_re_w1_W")
        for k in ("I0_sleeper", "Itable_sleeper", "I0_midspan", "Itable_midspan")
    }


@pytest.mark.slow
def test_fig9_numbers_are_those_of_the_maps(monkeypatch):
    monkeypatch.setattr(rp, "SPEEDS", np.linspace(20.0, 40.0, 3))
    monkeypatch.setattr(rp, "WAVELENGTHS", np.linspace(0.04, 0.12, 17))
    s = jc.load_preset("grassie_br_concrete", overrides=S06)
    _, cols = rp.fig9(s)
    m = jc.growth_map(jc.replace(s, {"track.position": 0.3}), rp.SPEEDS, rp.WAVELENGTHS)
    np.testing.assert_allclose(cols["min_re_w1_W_midspan"], m.min_re_w1, rtol=1e-12)
    np.testing.assert_array_equal(cols["speed_m_s"], rp.SPEEDS)
