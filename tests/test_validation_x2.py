"""The X2 field study (A. Johansson and J. C. O. Nielsen, "Rail corrugation growth - influence of powered
wheelsets with wheel tread irregularities", Wear 262 (2007) 1296-1307): its set-up against the paper's
numbers, the linear forecast against the closed form of the growth exponent, and (slow) the whole study
and the ``jaxcorr validate x2`` files."""

import csv
import math

import numpy as np
import pytest

import jaxcorr as jc
from jaxcorr import band_energy as be
from jaxcorr import cli, contact, lateral_wear
from jaxcorr.curving_cases import x2_creepages
from jaxcorr.outputs import write_csv
from jaxcorr.roughness import band_wavelengths, contact_filter_db, profile_levels
from jaxcorr.validation import x2, x2_case
from jaxcorr.validation.peaks import local_maxima
from jaxcorr.wear import bogie_growth_exponent, growth_exponent


def test_setup_values_are_the_papers():
    assert x2_case.SPEED == pytest.approx(200 / 3.6)  # Sec 2.2, 200 km/h
    assert x2_case.SPACINGS == (0.0, 2.9)  # Sec 5.1, axle distance 2.9 m
    assert x2_case.YEARS == 6  # Fig 13
    # Sec 5.2.2: 44,000 bogie passages in 4 years, two powered wheelsets per bogie
    assert x2_case.passes_per_year() == pytest.approx(2 * 44000 / 4)
    law = x2_case.wear_law()
    assert (law.wear_coefficient, law.hardness) == (1.0e-4, 2.65e9)  # Sec 5.2.1
    s = x2_case.system()
    assert float(s.contact.friction) == 0.4  # Sec 5.2.1
    # Sec 2.2: 55 kN over the four powered wheelsets of one power unit, two wheels each
    q0 = float(s.contact.tractive_ratio) * float(s.contact.friction) * float(s.contact.normal_load)
    assert q0 == pytest.approx(55e3 / 8)
    assert float(s.wheel.mass) == 1390 / 2  # Sec 5.1: rigid wheelsets of 1390 kg
    assert float(s.wheel.radius) == pytest.approx(3.46 / (2 * math.pi), rel=2e-3)  # Sec 5.2.1
    # Table A.1: EI_Y = 6.41 MN m^2, m = 60 kg/m; Table A.2: the vertical support
    assert float(s.rail.youngs_modulus * s.rail.second_moment) == pytest.approx(6.41e6, rel=1e-4)
    assert float(s.rail.mass_per_length) == 60.0
    t = s.track
    assert (float(t.pad_stiffness), float(t.pad_damping)) == (120e6, 16e3)
    assert (float(t.ballast_stiffness), float(t.ballast_damping)) == (140e6, 165e3)
    # Sec 5.1: the simulations' sleeper distance 0.645 m; the line's nominal 0.65 m stays in the preset
    assert (float(t.sleeper_mass), float(t.spacing)) == (125.0, 0.645)
    assert float(jc.load_preset("x2_uic60").track.spacing) == 0.65
    assert s.model.creep == "transient_fastsim"
    # Sec 3.1: the sections rotate, the rail's longitudinal displacement is held at zero
    assert s.model.rail_longitudinal == "rotation"


def test_table_values_are_the_papers_where_the_model_has_them():
    rows = x2_case.table_check()
    assert len(rows) == len(x2_case.PAPER_TABLE_VALUES) == 19
    modelled = [r for r in rows if r[-1] is not None]
    assert len(modelled) == 12 and all(r[-1] is True for r in modelled), modelled
    # the rotational support terms of Table A.2 and the lateral and torsional stiffness are not modelled
    assert {r[1] for r in rows if r[-1] is None} >= {"pad stiffness k_p, phi_Y", "sleeper inertia m_s, phi_Y"}


def test_hertz_ellipse_of_the_radii():
    n = x2_case.hertz_d_over_a(0.551, 0.3)
    assert n == pytest.approx(2 * (0.3 / 0.551) ** (2 / 3), rel=1e-12)
    s = x2_case.system()
    assert float(s.contact.d_over_a) == pytest.approx(
        x2_case.hertz_d_over_a(float(s.wheel.radius)), rel=1e-12
    )
    g = contact.geometry(s)
    # the model's Hertz: R_e = sqrt(R R_r), the rail head radius 300 mm, a0 / b = (R / R_r)^(2/3)
    assert float(g.r_e) == pytest.approx(math.sqrt(float(s.wheel.radius) * 0.3), rel=1e-12)
    assert float(g.a0 / g.b) == pytest.approx((float(s.wheel.radius) / 0.3) ** (2 / 3), rel=1e-12)
    assert x2_case.contact_length(s) == pytest.approx(2 * float(g.a0), rel=1e-12)
    for bad in (0.0, -1.0, float("nan"), float("inf")):
        with pytest.raises(ValueError, match="rail_head_radius"):
            x2_case.hertz_d_over_a(0.551, bad)


def test_spin_is_the_tread_cone_of_the_inclined_rail():
    """sin(atan(1/30)) / r from the tangent-track kinematics of jaxcorr.curving, 0.0605 1/m."""
    _, eta, phi, _ = x2_creepages()
    s = x2_case.system()
    assert float(s.contact.spin) == pytest.approx(abs(float(phi[0])), rel=1e-12)
    assert float(s.contact.spin) == pytest.approx((1 / math.sqrt(901)) / (3.46 / (2 * math.pi)), rel=1e-12)
    assert float(s.contact.lateral_creepage) == float(eta[0]) == 0.0


def test_system_updates_and_bands():
    s = x2_case.system(**{"contact.spin": 0.0, "model.creep": "carter"})
    assert float(s.contact.spin) == 0.0 and s.model.creep == "carter"
    lam = band_wavelengths(x2_case.BANDS)
    assert lam.min() <= 0.02 * 1.001 and lam.max() >= 0.2  # covers 20-200 mm
    np.testing.assert_allclose(
        band_wavelengths(x2_case.KEY_BANDS), [0.0316, 0.0398, 0.0501, 0.0631], rtol=2e-3
    )


def test_initial_levels_are_iso3095_and_the_profile_carries_them():
    # ISO 3095:2013 limit, dB re 1 um, at 31.5, 40, 50 and 63 mm
    raw = x2_case.initial_levels(x2_case.KEY_BANDS, contact_filtered=False)
    np.testing.assert_array_equal(raw, [-5.0, -3.2, -1.1, 0.9])
    x, z = x2_case.initial_profile(seed=3, length=8.0, spacing=2e-3)
    assert x.shape == z.shape == (4000,)
    got = np.asarray(profile_levels(x, z, x2_case.BANDS, detrend="none"))
    np.testing.assert_allclose(got, x2_case.initial_levels(), atol=1e-9)


def test_initial_levels_are_contact_filtered_over_the_patch_length():
    """Sec 3.2: the profile averaged over the Hertz patch length 2 a0, transfer |sinc(2 a0 / lambda)|."""
    length = x2_case.contact_length()
    comp = x2_case.initial_component_levels()
    lam = be.component_wavelengths(band_wavelengths(x2_case.BANDS))
    h2 = np.sinc(length / lam) ** 2
    expected = (
        x2_case.initial_levels(contact_filtered=False)[:, None]
        - 10 * np.log10(lam.shape[1])
        + 10 * np.log10(h2)
    )
    np.testing.assert_allclose(comp, expected, rtol=0, atol=1e-9)
    band = x2_case.initial_levels()
    np.testing.assert_allclose(
        band, x2_case.initial_levels(contact_filtered=False) + 10 * np.log10(h2.mean(1)), atol=1e-9
    )
    # about the band filter of jaxcorr.roughness (64 points across each band)
    np.testing.assert_allclose(
        band - x2_case.initial_levels(contact_filtered=False),
        np.asarray(contact_filter_db(x2_case.BANDS, length)),
        atol=0.02,
    )
    assert band[0] < x2_case.initial_levels(contact_filtered=False)[0] - 9  # 20 mm: about -9.7 dB
    with pytest.raises(ValueError, match="contact_filtered"):
        x2_case.initial_levels(contact_filtered="yes")


def test_csv_text_with_commas_reads_back(tmp_path):
    """The comparison rows hold commas ("570, 830 Hz"): write_csv quotes them so a CSV reader splits the
    rows into the header's columns."""
    texts = ["570, 830 Hz", 'a "quoted" word', "plain"]
    write_csv(tmp_path / "t.csv", {"text": np.asarray(texts, dtype=object), "x": np.arange(3.0)})
    with open(tmp_path / "t.csv", newline="") as f:
        rows = list(csv.reader(f))
    assert rows[0] == ["text", "x"]
    assert [r[0] for r in rows[1:]] == texts and [float(r[1]) for r in rows[1:]] == [0.0, 1.0, 2.0]


def test_local_maxima():
    x = np.arange(7.0)
    np.testing.assert_array_equal(local_maxima(x, [0, 2, 1, 1, 3, 3, 0]), [1.0, 4.0])


@pytest.fixture(scope="module")
def carter():
    """The study's system with Carter's law: cheap to compile, the same forecast machinery."""
    return x2_case.system(**{"model.creep": "carter"})


def test_linear_forecast_is_the_closed_form_of_the_growth_exponent(carter):
    """At the band centre (the ablation row's reading)."""
    fc, levels = x2.linear_spectra(carter, band_reading="centre", wear_reading="patch_mean")
    lam = band_wavelengths(x2_case.BANDS)
    r = (
        np.asarray(bogie_growth_exponent(carter, x2_case.SPEED, lam, x2_case.SPACINGS, x2_case.wear_law()))
        / 2
    )
    np.testing.assert_allclose(levels.growth_per_pass, r, rtol=1e-10)
    y = np.arange(x2_case.YEARS + 1)
    expected = (
        x2_case.initial_levels()[None, :] + 20 / np.log(10) * x2_case.passes_per_year() * r * y[:, None]
    )
    np.testing.assert_allclose(levels.levels, expected, rtol=1e-10, atol=1e-10)
    assert levels.levels.shape == (x2_case.YEARS + 1, len(x2_case.BANDS))
    np.testing.assert_array_equal(levels.levels[0], x2_case.initial_levels())  # year 0 = ISO 3095


def test_linear_forecast_reads_the_band_energy(carter):
    """By default each band is the energy sum of its components, each growing with its own exponent, and
    growth_per_pass is the exponent of the band energy over the study's 6 years of passages."""
    fc, levels = x2.linear_spectra(carter, wear_reading="patch_mean", contact_filtered=False)
    lam = be.component_wavelengths(band_wavelengths(x2_case.BANDS))
    law = x2_case.wear_law()
    r = np.asarray(bogie_growth_exponent(carter, x2_case.SPEED, lam.ravel(), x2_case.SPACINGS, law)) / 2
    r = r.reshape(lam.shape)
    n = x2_case.passes_per_year() * np.arange(x2_case.YEARS + 1)
    gain = np.mean(np.exp(2 * r[None] * n[:, None, None]), axis=2)
    np.testing.assert_allclose(
        levels.levels,
        x2_case.initial_levels(contact_filtered=False) + 10 * np.log10(gain),
        rtol=1e-10,
        atol=1e-10,
    )
    big_n = x2.study_passages()
    assert big_n == n[-1] and float(fc.passages) == big_n
    np.testing.assert_allclose(levels.growth_per_pass, np.log(gain[-1]) / (2 * big_n), rtol=1e-9)
    # the key bands of the study's one-shot evaluation read the same way
    key = [x2_case.BANDS.index(k) for k in x2_case.KEY_BANDS]
    patch = dict(wear_reading="patch_mean", contact_filtered=False)
    np.testing.assert_allclose(x2.growth_per_pass(carter, **patch), levels.growth_per_pass[key], rtol=1e-9)
    centre = x2.growth_per_pass(carter, band_reading="centre", **patch)
    assert np.max(np.abs(centre - levels.growth_per_pass[key])) > 0  # the ablation row differs
    rows = [row for row in x2.ablation_cases(quick=True) if row[0] == "band centre instead of band energy"]
    assert len(rows) == 1 and rows[0][-1]["band_reading"] == "centre"
    # the filtered start weights the components by |H|^2: the band's energy exponent follows
    filtered, _ = x2.linear_spectra(carter, wear_reading="patch_mean")
    w = 10 ** (x2_case.initial_component_levels(sys=carter) / 10)
    expected = np.log(np.sum(w * np.exp(2 * r * big_n), 1) / np.sum(w, 1)) / (2 * big_n)
    np.testing.assert_allclose(np.asarray(filtered.exponents)[0], expected, rtol=1e-9)


def test_the_reference_ablations_switch_off_one_input_each():
    rows = x2.ablation_cases(quick=True)
    assert rows[0][-1] == x2.PAPER_READING and rows[0][1] == {}
    changed = {r[0]: (r[1], r[-1]) for r in rows}
    assert changed["head term off: rigid rail (model.rail_longitudinal = rigid)"][0] == {
        "model.rail_longitudinal": "rigid"
    }
    assert changed["(a) off: ISO 3095 start not contact-filtered"][1]["contact_filtered"] is False
    assert changed["(b) off: contact shape d/a0 = 3 (the earlier assumption)"][0] == {"contact.d_over_a": 3.0}
    assert changed["(c) off: wear read as the mean over the patch width"][1]["wear_reading"] == "patch_mean"
    with pytest.raises(ValueError, match="wear_reading"):
        x2.growth_per_pass(x2_case.system(), wear_reading="middle")


def test_centre_line_exponent_is_the_middle_strips_wear():
    """The study's centre-line reading against the bogie's strips of jaxcorr.lateral_wear (8 x 8 grid)."""
    s = x2_case.system(**{"model.creep_grid": 8})
    lam = np.array([0.04, 0.063])
    law = x2_case.wear_law()
    d = lateral_wear.bogie_wear_distribution(
        s, x2_case.SPEED, lam, x2_case.SPACINGS, law.wear_coefficient, law.hardness
    )
    mid = 0.5 * (np.asarray(d.depth1)[:, 3] + np.asarray(d.depth1)[:, 4])
    got = np.asarray(x2._exponents(s, lam, x2_case.SPACINGS, "centre_line"))[0]
    np.testing.assert_allclose(got, -mid.real / float(s.ripple.amplitude) / 2, rtol=1e-10)
    mean = np.asarray(x2._exponents(s, lam, x2_case.SPACINGS, "patch_mean"))[0]
    bog = np.asarray(bogie_growth_exponent(s, x2_case.SPEED, lam, x2_case.SPACINGS, law)) / 2
    np.testing.assert_allclose(mean, bog, rtol=1e-9)


@pytest.mark.slow
def test_core_growth_is_the_library_growth(carter):
    """The study's one-shot evaluation against jaxcorr.wear: the bogie per wheelset, and one wheelset."""
    key = band_wavelengths(x2_case.KEY_BANDS)
    law = x2_case.wear_law()
    bog = np.asarray(bogie_growth_exponent(carter, x2_case.SPEED, key, x2_case.SPACINGS, law)) / 2
    patch = dict(wear_reading="patch_mean")
    np.testing.assert_allclose(x2.growth_per_pass(carter, band_reading="centre", **patch), bog, rtol=1e-10)
    one = np.asarray(growth_exponent(carter, x2_case.SPEED, key, law))
    np.testing.assert_allclose(x2.growth_per_pass(carter, None, "centre", **patch), one, rtol=1e-8)


# --- the whole study (transient FASTSIM: compiling it takes minutes on a loaded machine) --------------


@pytest.fixture(scope="module")
def study():
    return x2.run(quick=True)


@pytest.mark.slow
def test_study_spectra_and_statements(study):
    assert study.name == "x2"
    s, td = study.spectra
    assert (s.model, s.rail) == ("linear", "") and (td.model, td.rail) == ("time_domain", "")
    assert td.levels.shape == s.levels.shape[:1] + (len(x2_case.KEY_BANDS),)  # quick: the key bands
    assert s.levels.shape == (x2_case.YEARS + 1, len(x2_case.BANDS))
    np.testing.assert_allclose(
        s.levels[0], x2_case.initial_levels(sys=x2_case.system(**{"model.creep_grid": 16})), atol=1e-9
    )
    # the band energy's level is convex in the years (a log-sum-exp of lines)
    assert np.all(np.diff(s.levels, 2, axis=0) >= -1e-12)
    assert len(study.statements) >= 7
    for row in study.statements:
        assert any(ch.isdigit() for ch in row.ours), row
        assert row.reproduced in (True, False, None)
    modes = study.statements[0]
    assert modes.reproduced is True  # the bogie modes within 3.5 % for the first five
    assert study.marks[0][:2] == (0.03, 0.07)


@pytest.mark.slow
def test_ablations_differ_where_the_ingredient_matters(study):
    base = np.asarray(study.ablations[0].growth_per_pass)
    assert base.shape == (4,) and np.all(np.isfinite(base))
    assert len(study.ablations) == 11
    scale = np.max(np.abs(base))
    for row in study.ablations[1:]:
        g = np.asarray(row.growth_per_pass)
        assert np.all(np.isfinite(g)) and row.note, row.ingredient
        if row.ingredient.startswith("(a) off"):
            # the contact filter only reweights a band's components: the exponents move a little
            assert 0 < np.max(np.abs(g - base)) <= 0.2 * scale, row.ingredient
        elif not row.ingredient.startswith("spin off"):
            assert np.max(np.abs(g - base)) > 0.05 * scale, row.ingredient


@pytest.mark.slow
def test_validate_command_writes_the_documented_csvs(study, tmp_path):
    out = tmp_path / "v"
    assert cli.main(["validate", "x2", "--quick", "--out", str(out)]) in (0, None)
    with open(out / "x2_bands.csv") as f:
        header = next(csv.reader(f))
    years = [f"year_{y}" for y in range(x2_case.YEARS + 1)]
    assert header == ["model", "rail", "band", "wavelength_mm", *years, "growth_per_pass"]
    with open(out / "x2_ablations.csv") as f:
        header = next(csv.reader(f))
    assert header[0] == "ingredient" and header[-1] == "note" and len(header) == 6
    for name in ("x2_comparison.csv", "x2_ablations.csv"):
        with open(out / name, newline="") as f:
            rows = list(csv.reader(f))
        assert len(rows) > 2 and all(len(r) == len(rows[0]) for r in rows), name
    for name in ("x2_comparison.csv", "x2_spectra.png", "x2_extra.npz"):
        assert (out / name).stat().st_size > 0
