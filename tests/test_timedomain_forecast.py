"""The time-domain roughness forecast (the wear iteration loop over years, Johansson & Nielsen 2007, Fig 4)
against the linear growth of every Fourier component (jaxcorr.wear.wear_rate) and the linear forecast
(jaxcorr.evolution.forecast), the scaling per iteration, and its input checks."""

import numpy as np
import pytest
from timedomain_systems import validation_system

from jaxcorr import evolution as ev
from jaxcorr.roughness import band_index
from jaxcorr.timedomain import validate as va
from jaxcorr.timedomain.forecast import DB_PER_NEPER, linear_levels, measured_window, roughness_forecast
from jaxcorr.timedomain.integrate import _simulate
from jaxcorr.wear import ArchardWear, wear_rate

SPEED = 30.0
BANDS = (7, 9, 11)  # 50, 79 and 126 mm: 240-600 Hz at 30 m/s, around the growth map's peak
# dB re 1 um: 1 um rms per band, far above the wear of the start transient, far below contact loss
LEVELS = np.zeros(3)
PASSES = 1e5  # a year: |N lambda| <= 0.12 for every bin, so the explicit Euler step is near the exponential
LAW = ArchardWear()
SEEDS = (0, 1)


@pytest.fixture(scope="module")
def runs():
    s = validation_system()
    out = {}
    for ipy in (1, 2):
        out[ipy] = roughness_forecast(
            s,
            SPEED,
            BANDS,
            LEVELS,
            1,
            PASSES,
            iterations_per_year=ipy,
            seeds=SEEDS,
            law=LAW,
            contact_force=False,
        )
    assert out[1].plan == out[2].plan
    return s, out, bin_rates(s, out[1].plan)


def bin_rates(system, plan):
    """lambda_j, per passage, of every FFT bin of the measured window in each band (the profile's energy
    is shared equally among them): the linear wear rate of each Fourier component."""
    i0, i1 = measured_window(plan)
    n, h = i1 - i0, 0.5 * plan.step_length
    lam = n * h / np.arange(1, n // 2 + 1)
    band = band_index(lam)
    lam = lam[np.isin(band, BANDS)]
    rate = np.asarray(wear_rate(va.steady_linear(system, 1.0), SPEED, lam, LAW))
    return [rate[band_index(lam) == k] for k in BANDS]


def test_year_zero_is_the_initial_spectrum_and_the_loop_compiles_once(runs):
    _, out, _ = runs
    for ipy, f in out.items():
        np.testing.assert_allclose(f.seed_levels[:, 0], np.broadcast_to(LEVELS, (2, 3)), atol=1e-9)
        assert f.levels.shape == (2, 3) and f.seed_levels.shape == (2, 2, 3)
        assert f.passages_per_iteration == PASSES / ipy
    # one plan for both runs and all iterations: a further run of it compiles nothing
    before = _simulate._cache_size()
    roughness_forecast(
        validation_system(), SPEED, BANDS, LEVELS, 1, PASSES, 2, (3,), LAW, contact_force=False
    )
    assert _simulate._cache_size() == before


def test_each_band_grows_as_its_components_do_in_the_linear_model(runs):
    """In the linear limit an iteration multiplies each Fourier component by 1 + N lambda_j (N the
    passages of the iteration, lambda_j Müller's complex wear rate of the steady no-lag linear model), so
    a band of equal-energy bins changes by 10 log10 mean_j |1 + N lambda_j|^(2 m) after m iterations. The
    simulated level change matches it within 3 % of the largest change: the per-component agreement of
    the simulated wear with the linear growth rate (tests/test_timedomain_wear.py)."""
    s, out, rates = runs
    for ipy, f in out.items():
        z = [PASSES / ipy * r for r in rates]
        expected = np.array([10 * np.log10(np.mean(np.abs(1 + zk) ** (2 * ipy))) for zk in z])
        got = f.levels[1] - f.levels[0]
        assert np.max(np.abs(got - expected)) < 0.03 * np.max(np.abs(expected))


def test_agrees_with_the_linear_forecast_within_the_band_averaging(runs):
    """evolution.forecast read at the band centre gives a band the growth exponent of its centre wavelength,
    exp(N Re lambda_k),
    the time domain the mean over the band's bins of the Euler step: their difference, computed from the
    linear model, plus the 3 % of the numerics bounds the simulated difference to the linear forecast."""
    s, out, rates = runs
    traffic = (ev.VehicleClass(va.steady_linear(s, 1.0), (SPEED,), (1.0,), PASSES),)
    lin = ev.forecast(traffic, BANDS, LEVELS, 1, law=LAW, band_reading="centre")
    change = np.asarray(lin.levels[1] - lin.levels[0])
    for ipy, f in out.items():
        z = [PASSES / ipy * r for r in rates]
        scheme = np.array([10 * np.log10(np.mean(np.abs(1 + zk) ** (2 * ipy))) for zk in z])
        got = f.levels[1] - f.levels[0]
        bound = np.abs(scheme - change) + 0.03 * np.max(np.abs(change))
        assert np.all(np.abs(got - change) <= bound)
        np.testing.assert_allclose(f.growth_per_pass, got / (DB_PER_NEPER * PASSES), rtol=1e-12)
    assert np.all(change > 0.25)  # dB: the case grows measurably in every band


def test_linear_levels_are_the_euler_step_of_every_component(runs):
    """forecast.linear_levels, the linear counterpart of the loop on its own Fourier components, is the
    mean over the band's bins of |1 + N lambda_j|^(2 m), lambda_j from jaxcorr.wear.wear_rate (one wheel,
    a continuous track: no bay average), and year 0 is the forecast's own initial spectrum."""
    s, out, rates = runs
    for ipy, f in out.items():
        assert f.iterations_per_year == ipy
        got = linear_levels(va.steady_linear(s, 1.0), f, LAW)
        z = [PASSES / ipy * r for r in rates]
        expected = np.array([10 * np.log10(np.mean(np.abs(1 + zk) ** (2 * ipy))) for zk in z])
        np.testing.assert_allclose(got[0], f.levels[0], rtol=0, atol=1e-12)
        np.testing.assert_allclose(got[1] - got[0], expected, rtol=1e-9, atol=1e-12)
    with pytest.raises(ValueError, match="bay_positions"):
        linear_levels(va.steady_linear(s, 1.0), out[1], LAW, bay_positions=0)


def test_one_year_and_two_half_years_agree_in_the_linear_limit(runs):
    """One iteration of N passages against two of N / 2: ln|1 + z| - 2 ln|1 + z / 2| = -Re(z^2) / 4 +
    O(z^3) nepers, at most (20 / ln 10) |z|^2 / 4 dB per bin; plus the 3 % of the numerics."""
    s, out, rates = runs
    z = PASSES * np.concatenate(rates)
    one, two = (out[i].levels[1] - out[i].levels[0] for i in (1, 2))
    bound = DB_PER_NEPER * np.max(np.abs(z)) ** 2 / 4 + 0.03 * np.max(np.abs(one))
    assert np.max(np.abs(one - two)) <= bound
    assert bound < 0.1  # dB: the two scalings are the same forecast here


@pytest.mark.parametrize(
    "name, kwargs",
    [
        ("years", dict(years=0)),
        ("years", dict(years=1.5)),
        ("passes_per_year", dict(passes_per_year=-1.0)),
        ("iterations_per_year", dict(iterations_per_year=0)),
        ("initial_levels", dict(initial_levels=[0.0, 0.0])),
        ("bands", dict(bands=(7, 9, 30))),
        ("bands", dict(bands=(7, 9, 11), f_max_hz=500.0)),
        ("seeds", dict(seeds=())),
    ],
)
def test_bad_input_names_the_parameter(name, kwargs):
    args = dict(bands=BANDS, initial_levels=LEVELS, years=1, passes_per_year=PASSES)
    args.update(kwargs)
    if "initial_levels" not in kwargs and len(args["bands"]) != 3:
        args["initial_levels"] = np.zeros(len(args["bands"]))
    with pytest.raises(ValueError, match=name):
        roughness_forecast(validation_system(), SPEED, travel=3.0, **args)


@pytest.mark.slow
def test_x2_six_years_in_the_time_domain():
    """The X2 study's six-year loop (two wheelsets, transient FASTSIM, Archard, three seeds, 13 bands, one
    year and half a year per iteration; minutes): year 0 is the ISO 3095 spectrum in every seed, the
    growth per passage is the fitted slope of the levels, and the statements follow their stated rules."""
    from jaxcorr.validation import x2_case as case
    from jaxcorr.validation import x2_timedomain as x2td

    spectra, statements, extra = x2td.run()
    (td,) = spectra
    assert td.model == "time_domain" and td.rail == ""
    assert td.levels.shape == (case.YEARS + 1, len(case.BANDS)) and np.all(np.isfinite(td.levels))
    iso = case.initial_levels(case.BANDS)
    np.testing.assert_allclose(
        extra["td_seed_levels_half_year"][:, 0], np.broadcast_to(iso, (3, iso.size)), atol=1e-9
    )
    passes = case.passes_per_year() * np.arange(case.YEARS + 1)
    slope = np.polyfit(passes, td.levels, 1)[0] / DB_PER_NEPER
    np.testing.assert_allclose(td.growth_per_pass, slope, rtol=1e-9, atol=1e-15)
    scaling, linear, force = statements
    a = x2td.linear_agreement(
        td.levels, extra["td_seed_levels_half_year"], extra["td_linear_component_levels"]
    )
    assert linear.reproduced == bool(np.all(np.abs(a["difference"]) <= a["allowance"]))
    # year 0 of the linear counterpart is the time domain's own initial spectrum
    np.testing.assert_allclose(extra["td_linear_component_levels"][0], td.levels[0], atol=1e-12)
    diff = np.max(np.abs(extra["td_levels_one_year"][-1] - extra["td_levels_half_year"][-1]))
    assert scaling.reproduced == bool(diff <= x2td.SIMILAR_DB)
    growth = extra["td_force_levels_db_re_1N"][x2td.FORCE_YEAR] - extra["td_force_levels_db_re_1N"][0]
    assert np.all(np.isfinite(growth))
    if np.all(growth <= x2td.FORCE_GROWTH_DB):  # no band grows: none of the paper's frequencies is found
        assert force.reproduced is False
