"""The text and CSV layouts of :mod:`jaxcorr.cli.report` on hand-made results (no model run), and the
invalid-frequency hatch of a map, drawn only for the Euler-tail track."""

import types

import numpy as np
import pytest

import jaxcorr as jc
from jaxcorr.cli import report
from jaxcorr.evolution import Forecast
from jaxcorr.growth import GrowthMap
from jaxcorr.plots import RECEPTANCE_VALID_HZ, map_figure, tail_valid_hz
from jaxcorr.sensitivities import Sensitivity
from jaxcorr.timedomain.validate import Nonlinearity, Validation


def small_sensitivity():
    return Sensitivity(
        paths=["contact.tractive_ratio", "wheel.mass"],
        values=np.array([0.5, 350.0]),
        gradient=np.array([-2.0, 0.01]),
        fd_gradient=np.array([-2.0000001, 0.0100002]),
        elasticity=np.array([2.0, -0.7]),
        lambda_gradient=np.array([1e-3, 2e-5]),
        fd_lambda_gradient=np.array([1.1e-3, 2.1e-5]),
        lambda_elasticity=np.array([0.25, -0.125]),
        worst=-0.5,
        wavelength=0.1266,
        skipped={},
    )


def test_sensitivity_table_and_columns():
    s = small_sensitivity()
    lines = report.sensitivity_table(s).splitlines()
    assert lines[0] == "worst growth g = -0.5 W at lambda* = 126.6 mm"
    assert lines[1].split() == ["parameter", "value", "dg/dp", "FD", "elast.", "g", "elast.", "lam*"]
    assert lines[2].split() == ["contact.tractive_ratio", "0.5", "-2", "-2", "2.000", "0.250"]
    assert lines[3].split() == ["wheel.mass", "350", "0.01", "0.01", "-0.700", "-0.125"]
    assert len(report.sensitivity_table(s, top=1).splitlines()) == 3
    cols = report.sensitivity_columns(s)
    assert list(cols) == [
        "path",
        "value",
        "gradient",
        "fd_gradient",
        "elasticity",
        "lambda_gradient_m",
        "fd_lambda_gradient_m",
        "lambda_elasticity",
    ]
    assert cols["path"] == s.paths and cols["fd_lambda_gradient_m"] is s.fd_lambda_gradient


def small_forecast(rate):
    bands = np.array([5, 4])
    years = np.array([0.0, 1.0, 2.0])
    levels = np.array([[-5.0, -5.6]]) + np.array([[0.0], [1.0], [2.0]]) * rate[None, :]
    to_go = np.where(rate > 0, 12.5, np.inf)
    return Forecast(
        bands=bands,
        wavelengths=0.01 * 10 ** (bands / 10),
        years=years,
        levels=levels,
        exponents=np.array([[1e-6, -1e-6]]),
        growth_rate_gf=np.array([[2e-6, -2e-6]]),
        annual=rate / 8.686,
        rate_db_per_year=rate,
        years_to_threshold=to_go,
        passes_to_threshold=to_go * 1e5,
        threshold=50e-6,
        passes_per_year=1e5,
        passages=2e5,
        component_wavelengths=np.ones((2, 9)),
        component_annual=np.ones((2, 9)),
        component_shares=np.ones((2, 9)),
    )


def test_forecast_report_and_columns():
    traffic = [
        types.SimpleNamespace(name="Intercity coach", passes_per_year=1e5, speeds=(44.4, 55.6), spacings=None)
    ]
    f = small_forecast(np.array([0.5, -0.1]))
    lines = report.forecast_report(f, traffic, ["", "lag"])
    assert lines[0] == "Intercity coach: 1e+05 wheelset passes/year at 44.4, 55.6 m/s"
    # 50 um peak is a band rms of 50 / sqrt(2) = 35.36 um, 20 log10(35.36) = 30.97 dB re 1 um
    assert lines[1] == "threshold 50 um peak (band rms 35.4 um, 31.0 dB); 1e+05 wheelset passes/year"
    assert lines[2] == "bands read by their energy: 9 components each, exponents over 2e+05 wheelset passes"
    assert lines[4].split() == ["5", "31.62", "-5.0", "-4.0", "0.5000", "12.5", "1.25e+06"]
    assert lines[5].split() == ["4", "25.12", "-5.6", "-5.8", "-0.1000", "inf", "inf", "lag"]
    assert lines[6] == "first to the threshold: band 5 (31.6 mm) after 12.5 years (1.25e+06 wheelset passes)"
    none = report.forecast_report(small_forecast(np.array([-0.5, -0.1])), traffic, ["", ""])
    assert none[-1] == "no band grows: the threshold is never reached"
    cols = report.forecast_columns(f, [1.0, np.nan], traffic)
    assert list(cols)[:7] == [
        "band",
        "wavelength_m",
        "iso3095_limit_db",
        "rate_db_per_year",
        "years_to_threshold",
        "passes_to_threshold",
        "passages",
    ]
    np.testing.assert_array_equal(cols["passages"], [2e5, 2e5])
    assert list(cols)[7:] == [
        "exponent_per_pass_intercity_coach",
        "gf_per_pass_intercity_coach",
        "level_db_year_0",
        "level_db_year_1",
        "level_db_year_2",
    ]
    np.testing.assert_array_equal(cols["level_db_year_2"], [-4.0, -5.8])


def validation(n_wheels):
    keys = ("p1", "q1", "omega1", "w1")
    shape = (2,) if n_wheels == 1 else (2, n_wheels)
    sim = {k: np.full(shape, 1.0 + 1.0j) * (i + 1) for i, k in enumerate(keys)}
    linear = {k: np.full(shape, 1.0 + 0.0j) * (i + 1) for i, k in enumerate(keys)}
    return Validation(
        frequency_hz=np.array([300.0, 900.0]),
        wavelength=np.array([0.1, 0.1 / 3]),
        sim=sim,
        linear=linear,
        magnitude_error={k: np.abs(sim[k] / linear[k]) - 1 for k in keys},
        phase_error_deg={k: np.degrees(np.angle(sim[k] / linear[k])) for k in keys},
        doppler=None,
        plan=types.SimpleNamespace(wheel_offsets=(0.0, 2.9)[:n_wheels]),
    )


def test_validation_rows_and_columns():
    v = validation(1)
    rows = report.validation_rows(v)
    assert rows[0].split() == [
        "f",
        "(Hz)",
        "lambda",
        "(mm)",
        "P1",
        "%",
        "P1",
        "deg",
        "Q1",
        "%",
        "Q1",
        "deg",
        "OMEGA1",
        "%",
        "OMEGA1",
        "deg",
        "W1",
        "%",
        "W1",
        "deg",
    ]
    # |1 + i| - 1 = 41.421 %, arg(1 + i) = 45 deg
    assert rows[1].split() == ["300", "100.00"] + ["41.421", "45.000"] * 4
    cols = report.validation_columns(v)
    assert cols["p1_magnitude_error"] is v.magnitude_error["p1"] and "w1_sim_im" in cols
    two = report.validation_columns(validation(2))
    assert "p1_sim_re_0" in two and "w1_phase_error_deg_1" in two and "p1_sim_re" not in two
    labels = [label for label, _ in report.wheel_tables(validation(2))]
    assert labels == [
        "wheel 0, 0 m behind the leading one (vs jaxcorr.bogie)",
        "wheel 1, 2.9 m behind the leading one (vs jaxcorr.bogie)",
    ]


def test_nonlinearity_rows():
    n = Nonlinearity(
        amplitude=np.array([1e-6]),
        p1_ratio=np.array([0.9j]),
        contact_loss=np.array([0.25]),
        p_min=np.array([0.0]),
        p_max=np.array([1.5e5]),
        mean_shift=np.array([500.0]),
        w1_ratio=np.array([-1.2]),
    )
    rows = report.nonlinearity_rows(n, (2.0,), 1000.0, 0.03, 5e-7, 5e4)
    assert rows[0] == "at 1000 Hz (lambda = 30.00 mm) the linear |P1| reaches P0 for Delta = 0.50 um"
    assert rows[2].split() == ["2.00", "1.000", "25.0", "0.900", "90.00", "0.000", "3.000", "1.000", "1.200"]


def legend_texts(fig):
    return [t.get_text() for t in fig.axes[0].get_legend().get_texts()]


@pytest.mark.parametrize(
    "preset, hatched", [("afferrante2009", True), ("grassie_br_concrete", False), ("x2_uic60", False)]
)
def test_map_hatches_the_invalid_tail_only_for_the_euler_tail_track(preset, hatched):
    track = jc.load_preset(preset).track
    assert tail_valid_hz(track) == (RECEPTANCE_VALID_HZ if hatched else None)
    speeds, lam = np.linspace(20.0, 40.0, 3), np.linspace(0.02, 0.2, 5)
    re_w1 = -np.outer(speeds, np.sin(np.pi * (lam - 0.02) / 0.18))
    m = GrowthMap(
        speeds=speeds,
        wavelengths=lam,
        re_w1=re_w1,
        min_re_w1=re_w1.min(axis=1),
        dominant_wavelength=np.full(3, 0.11),
        dominant_frequency=speeds / 0.11,
    )
    fig = map_figure(m, preset, valid_hz=tail_valid_hz(track))
    assert ("$f < 450$ Hz (tail invalid)" in legend_texts(fig)) == hatched
    assert any(c.get_hatch() == "///" for c in fig.axes[0].collections) == hatched
