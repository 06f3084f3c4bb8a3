"""Long-term growth under a traffic mix (jaxcorr.evolution): the linear per-band evolution, the
threshold convention, traffic files, and the gradient of years-to-threshold."""

import dataclasses

import jax
import numpy as np
import pytest

import jaxcorr as jc
from jaxcorr import band_energy as be
from jaxcorr import evolution as ev
from jaxcorr import roughness as ro
from jaxcorr import wear

BANDS = [3, 5, 7, 9]  # 20 ... 79 mm


@pytest.fixture(scope="module")
def base():
    return jc.load_preset("afferrante2009")


def _mix(base, tau=0.3, passes=(2e5, 5e4), bogie=None):
    a = ev.VehicleClass(
        system=jc.replace(base, {"contact.tractive_ratio": tau}),
        speeds=(30.0, 40.0),
        weights=(1.0, 3.0),
        passes_per_year=passes[0],
        name="a",
        spacings=bogie,
    )
    b = ev.VehicleClass(
        system=jc.replace(base, {"contact.normal_load": 80e3}),
        speeds=(35.0,),
        weights=(1.0,),
        passes_per_year=passes[1],
        name="b",
    )
    return (a, b)


def test_class_exponent_is_the_speed_weighted_mean(base):
    lam = ro.band_wavelengths(BANDS)
    mix = _mix(base)
    r = np.asarray(ev.class_exponents(mix, lam))
    s = mix[0].system
    hand = 0.25 * np.asarray(wear.growth_exponent(s, 30.0, lam)) + 0.75 * np.asarray(
        wear.growth_exponent(s, 40.0, lam)
    )
    np.testing.assert_allclose(r[0], hand, rtol=1e-13)
    np.testing.assert_allclose(np.asarray(ev.annual_exponent(mix, lam)), 2e5 * r[0] + 5e4 * r[1], rtol=1e-13)


def test_forecast_levels_and_threshold_by_hand(base):
    mix = _mix(base)
    levels0 = np.array([-6.2, -5.0, -1.1, 2.9])
    f = ev.forecast(mix, BANDS, levels0, 4, band_reading="centre")
    annual = np.asarray(ev.annual_exponent(mix, ro.band_wavelengths(BANDS)))
    np.testing.assert_allclose(
        np.asarray(f.levels), levels0 + 20 / np.log(10) * annual * np.arange(5)[:, None], rtol=1e-13
    )
    # threshold: peak of the equivalent harmonic sqrt(2) r_k = 50 um
    r0 = 1e-6 * 10 ** (levels0 / 20)
    hand = np.where(annual > 0, np.log(50e-6 / (np.sqrt(2) * r0)) / np.where(annual > 0, annual, 1), np.inf)
    np.testing.assert_allclose(np.asarray(f.years_to_threshold), hand, rtol=1e-12)
    np.testing.assert_allclose(np.asarray(f.passes_to_threshold), hand * 2.5e5, rtol=1e-12)
    np.testing.assert_allclose(np.asarray(f.growth_rate_gf), np.expm1(np.asarray(f.exponents)), rtol=1e-12)
    assert np.any(annual > 0) and np.any(annual < 0)  # the case tests both branches
    # a band already above the threshold needs 0 years
    for reading in ("centre", "energy"):
        above = ev.years_to_threshold(mix, ro.band_wavelengths(BANDS), np.full(4, 40.0), band_reading=reading)
        assert np.all(np.asarray(above) == 0)


def test_twice_the_passes_squares_the_growth_factor(base):
    """At the band centre; the energy reading's levels depend on the passages alone too (year 1 of twice
    the passes is year 2), but the sum of components is no longer a power of one factor."""
    levels0 = np.zeros(4)
    one = ev.forecast(_mix(base), BANDS, levels0, 2, band_reading="centre")
    two = ev.forecast(_mix(base, passes=(4e5, 1e5)), BANDS, levels0, 1, band_reading="centre")
    one_e = ev.forecast(_mix(base), BANDS, levels0, 2)
    two_e = ev.forecast(_mix(base, passes=(4e5, 1e5)), BANDS, levels0, 1)
    np.testing.assert_allclose(np.asarray(two_e.levels[1]), np.asarray(one_e.levels[2]), rtol=1e-12)
    factor = lambda f, y: 10 ** ((np.asarray(f.levels[y]) - levels0) / 20)  # amplitude growth factor
    np.testing.assert_allclose(factor(two, 1), factor(one, 1) ** 2, rtol=1e-12)
    np.testing.assert_allclose(factor(one, 2), factor(one, 1) ** 2, rtol=1e-12)


def test_no_traction_no_growth(base):
    mix = tuple(
        dataclasses.replace(c, system=jc.replace(c.system, {"contact.tractive_ratio": 0.0}))
        for c in _mix(base)
    )
    f = ev.forecast(mix, BANDS, np.zeros(4), 3)
    assert np.all(np.asarray(f.levels) == 0) and np.all(np.isinf(np.asarray(f.years_to_threshold)))
    # no traffic at all: nothing grows, and the passes stay inf (not inf * 0)
    idle = tuple(dataclasses.replace(c, passes_per_year=0.0) for c in _mix(base))
    f = ev.forecast(idle, BANDS, np.zeros(4), 1)
    assert np.all(np.isinf(np.asarray(f.passes_to_threshold)))


def test_years_to_threshold_gradient_matches_finite_differences(base):
    """d(years)/d(parameter) for a class parameter (tau) and for a parameter every class shares (the
    rail's second moment), against central differences."""
    lam = ro.band_wavelengths([9])  # 79 mm, a growing band of this mix
    levels0 = np.array([0.0])

    def years_tau(tau):
        return ev.years_to_threshold(_mix(base, tau=tau), lam, levels0)[0]

    def years_rail(j):
        mix = tuple(
            dataclasses.replace(c, system=jc.replace(c.system, {"rail.second_moment": j})) for c in _mix(base)
        )
        return ev.years_to_threshold(mix, lam, levels0)[0]

    for fun, x, h in ((years_tau, 0.3, 1e-5), (years_rail, 2.35e-5, 1e-9)):
        value = float(fun(x))
        assert np.isfinite(value) and value > 0
        fd = (float(fun(x + h)) - float(fun(x - h))) / (2 * h)
        np.testing.assert_allclose(float(jax.grad(fun)(x)), fd, rtol=1e-5)


def test_bogie_class(base):
    lam = ro.band_wavelengths(BANDS)
    mix = _mix(base, bogie=(0.0, 2.5))
    r = np.asarray(ev.class_exponents(mix, lam))[0]
    s = mix[0].system
    hand = sum(
        p * np.asarray(wear.bogie_growth_exponent(s, v, lam, (0.0, 2.5))) / 2
        for p, v in ((0.25, 30.0), (0.75, 40.0))
    )
    np.testing.assert_allclose(r, hand, rtol=1e-13)


def test_example_traffic_file(base):
    traffic, law = ev.read_traffic(ev.example_traffic_path(), jc.load_preset("x2_uic60"))
    assert [c.name for c in traffic] == ["X2 power bogie", "intercity coach", "freight locomotive"]
    assert isinstance(law, wear.ArchardWear) and float(law.wear_coefficient) == 1e-4
    assert traffic[0].spacings == (0.0, 2.9) and float(traffic[0].system.contact.tractive_ratio) == 0.212
    assert float(traffic[2].system.contact.normal_load) == 110e3
    assert all(isinstance(c.system.track, jc.DiscreteTrack) for c in traffic)


@pytest.mark.parametrize(
    "text, match",
    [
        ("[[vehicle]]\nspeeds = [30.0]\nweights = [1.0]\n", "missing"),
        ("[[vehicle]]\nspeeds = [30.0]\nweights = [1.0]\npasses_per_year = 1\nspeed = 3\n", "unknown key"),
        (
            "[[vehicle]]\nspeeds = [30.0]\nweights = [1.0]\npasses_per_year = 1\n"
            'overrides = { "contact.tractive_ratio" = 1.5 }\n',
            "tractive_ratio",
        ),
        (
            '[wear]\nlaw = "magic"\n[[vehicle]]\nspeeds = [30.0]\nweights = [1.0]\npasses_per_year = 1\n',
            "law",
        ),
        (
            '[wear]\nlaw = "archard"\nhardness = -1\n[[vehicle]]\nspeeds = [30.0]\nweights = [1.0]\n'
            "passes_per_year = 1\n",
            "hardness",
        ),
        ('name = "x"\n', "no \\[\\[vehicle\\]\\]"),
    ],
)
def test_bad_traffic_files(tmp_path, base, text, match):
    path = tmp_path / "t.toml"
    path.write_text(text)
    with pytest.raises(jc.ParameterError, match=match):
        ev.read_traffic(str(path), base)


def test_bad_forecast_inputs(base):
    mix = _mix(base)
    bad = (dataclasses.replace(mix[0], speeds=(30.0, -1.0)),)
    with pytest.raises(ValueError, match="speeds"):
        ev.forecast(bad, BANDS, np.zeros(4), 1)
    with pytest.raises(ValueError, match="weights"):
        ev.forecast((dataclasses.replace(mix[0], weights=(0.0, 0.0)),), BANDS, np.zeros(4), 1)
    with pytest.raises(ValueError, match="one per band"):
        ev.forecast(mix, BANDS, np.zeros(3), 1)
    with pytest.raises(ValueError, match="years"):
        ev.forecast(mix, BANDS, np.zeros(4), 0)


def test_validity_notes(base):
    mix = _mix(base)
    notes = ev.validity_notes(mix, ro.band_wavelengths([-3, 5, 16]))
    assert notes == ["lag", "", "f<450Hz"]  # 5 mm: lag correction; 398 mm at 30 m/s: 75 Hz


def test_years_gradient_three_ways_and_at_the_edges(base):
    """jacfwd == jacrev, and finite (zero) gradients where a band does not grow (band 5 of this mix),
    where it is already above the threshold (0 years), and at tau = 0 (no traction, the edge of the
    valid range)."""
    lam = ro.band_wavelengths([9, 5, 9])
    levels = np.array([0.0, 0.0, 40.0])

    def years(tau):
        return ev.years_to_threshold(_mix(base, tau=tau), lam, levels, band_reading="centre")

    fwd, rev = jax.jit(jax.jacfwd(years)), jax.jit(jax.jacrev(years))
    g = np.asarray(fwd(0.3))
    np.testing.assert_allclose(np.asarray(rev(0.3)), g, rtol=1e-10)
    y = np.asarray(years(0.3))
    assert np.isfinite(y[0]) and y[1] == np.inf and y[2] == 0
    assert g[0] != 0 and g[1] == 0 and g[2] == 0
    assert np.all(np.isfinite(np.asarray(fwd(0.0))))


def test_class_with_its_own_preset_keeps_the_line_track(tmp_path, base):
    path = tmp_path / "t.toml"
    path.write_text(
        '[[vehicle]]\nname = "metro"\npreset = "metro_cologne_egg"\nspeeds = [30.0]\n'
        "weights = [1.0]\npasses_per_year = 1000\n"
        'overrides = { "contact.tractive_ratio" = 0.2 }\n'
    )
    (c,), law = ev.read_traffic(str(path), base)
    assert isinstance(law, wear.EnergyWear) and float(law.coefficient) == 1e-9
    assert c.system.track == base.track
    assert float(c.system.wheel.mass) == 710.0 and float(c.system.contact.tractive_ratio) == 0.2


def test_exponents_check_the_mix_before_their_compiled_program(base):
    """class_exponents (and years_to_threshold through it) check the concrete mix first: inside the
    compiled program a negative speed would give numbers, not an error."""
    mix = _mix(base)
    lam = ro.band_wavelengths(BANDS)
    bad = (dataclasses.replace(mix[0], speeds=(30.0, -1.0)),)
    with pytest.raises(ValueError, match="speeds"):
        ev.class_exponents(bad, lam)
    with pytest.raises(ValueError, match="weights"):
        ev.years_to_threshold((dataclasses.replace(mix[0], weights=(0.0, 0.0)),), lam, np.zeros(lam.size))
    with pytest.raises(ValueError, match="wavelengths"):
        ev.class_exponents(mix, -lam)
    # the checked mix gives what the forecast's own compiled program gives
    np.testing.assert_allclose(
        np.asarray(ev.class_exponents(mix, lam)),
        np.asarray(ev.forecast(mix, BANDS, np.zeros(lam.size), 1, band_reading="centre").exponents),
        rtol=1e-13,
    )


def test_measured_track_frequencies_are_checked(base):
    """Speeds x band-centre wavelengths must lie inside a measured receptance table (check_frequencies)."""
    track = jc.MeasuredTrack(
        rail=base.rail,
        frequencies_hz=(200.0, 400.0, 800.0, 1600.0),
        real_part=(1e-9, 8e-10, 5e-10, 3e-10),
        imag_part=(-1e-9, -8e-10, -5e-10, -3e-10),
    )
    c = ev.VehicleClass(
        system=dataclasses.replace(base, track=track), speeds=(30.0,), weights=(1.0,), passes_per_year=1e5
    )
    with pytest.raises(ValueError):
        ev.forecast((c,), [7, 16], np.zeros(2), 1)  # 30 m/s over 398 mm is 75 Hz, below the table


# ---- the band read as the energy of its components -------------------------------------------------


def test_energy_forecast_is_the_sum_of_component_energies(base):
    """Levels, annual and class exponents, passages and years to the threshold of the default (energy)
    reading against NumPy on the class exponents at the components."""
    mix = _mix(base)
    levels0 = np.array([-6.2, -5.0, -1.1, 2.9])
    f = ev.forecast(mix, BANDS, levels0, 4)
    n = be.DEFAULT_COMPONENTS
    assert f.band_reading == "energy" and f.component_wavelengths.shape == (4, n)
    lam = be.component_wavelengths(ro.band_wavelengths(BANDS), n)
    np.testing.assert_array_equal(f.component_wavelengths, lam)
    r = np.asarray(ev.class_exponents(mix, lam.ravel())).reshape(2, 4, n)  # per passage
    per_year = np.array([2e5, 5e4])
    rates = np.einsum("c,cbj->bj", per_year, r)
    years = np.arange(5.0)
    ms = (
        (1e-6 * 10 ** (levels0 / 20))[None, :, None] ** 2 / n * np.exp(2 * rates[None] * years[:, None, None])
    )
    np.testing.assert_allclose(np.asarray(f.levels), 10 * np.log10(ms.sum(axis=2) / 1e-12), rtol=1e-12)
    n = 4 * per_year.sum()
    assert float(f.passages) == n
    np.testing.assert_allclose(
        np.asarray(f.annual), np.log(np.mean(np.exp(2 * rates * 4), axis=1)) / 8, rtol=1e-10
    )
    np.testing.assert_allclose(
        np.asarray(f.exponents), np.log(np.mean(np.exp(2 * r * n), axis=2)) / (2 * n), rtol=1e-10
    )
    np.testing.assert_allclose(
        np.asarray(f.rate_db_per_year) * 4, np.asarray(f.levels[-1] - f.levels[0]), rtol=1e-10
    )
    # years to the threshold: where the band level reaches 31.0 dB (peak 50 um), the same from years_to_threshold
    y = np.asarray(f.years_to_threshold)
    np.testing.assert_allclose(
        np.asarray(ev.years_to_threshold(mix, ro.band_wavelengths(BANDS), levels0)), y, rtol=1e-12
    )
    finite = np.isfinite(y)
    assert np.any(finite)
    ms0 = (1e-6 * 10 ** (levels0[finite] / 20))[:, None] ** 2
    at = 10 * np.log10(np.mean(ms0 * np.exp(2 * rates[finite] * y[finite, None]), axis=1) / 1e-12)
    np.testing.assert_allclose(at, 20 * np.log10(50 / np.sqrt(2)), atol=1e-9)
    assert np.all(rates[~finite].max(axis=1) <= 0)  # inf only where no component grows
    np.testing.assert_allclose(np.asarray(f.passes_to_threshold)[finite], y[finite] * 2.5e5, rtol=1e-12)


def test_reading_switch_and_component_count(base):
    """The centre reading is the one-component energy reading; the component count changes the
    components; one level per component is an initial spectrum inside the band."""
    mix = _mix(base)
    levels0 = np.zeros(4)
    centre = ev.forecast(mix, BANDS, levels0, 2, band_reading="centre")
    one = ev.forecast(mix, BANDS, levels0, 2, components=1)
    np.testing.assert_allclose(np.asarray(one.levels), np.asarray(centre.levels), rtol=1e-14, atol=1e-14)
    np.testing.assert_array_equal(centre.component_wavelengths[:, 0], ro.band_wavelengths(BANDS))
    energy = ev.forecast(mix, BANDS, levels0, 2)
    assert np.max(np.abs(np.asarray(energy.exponents) - np.asarray(centre.exponents))) > 1e-9
    assert ev.forecast(mix, BANDS, levels0, 1, components=5).component_wavelengths.shape == (4, 5)
    # one level per component, equal: the same as one level per band 10 log10(n) dB higher
    n = be.DEFAULT_COMPONENTS
    spread = ev.forecast(mix, BANDS, np.full((4, n), -10 * np.log10(n)), 2)
    np.testing.assert_allclose(np.asarray(spread.levels), np.asarray(energy.levels), atol=1e-12)


def test_band_exponent_gradient_matches_finite_differences(base):
    """d(band energy exponent)/d(tau) of the forecast and d(years)/d(tau) of the energy reading."""

    def exponent(tau):
        return ev.forecast(_mix(base, tau=tau), [7, 9], np.zeros(2), 3).exponents[0]

    def years(tau):
        return ev.years_to_threshold(_mix(base, tau=tau), ro.band_wavelengths([9]), np.zeros(1))[0]

    h = 1e-5
    g = np.asarray(jax.jacfwd(exponent)(0.3))
    fd = (np.asarray(exponent(0.3 + h)) - np.asarray(exponent(0.3 - h))) / (2 * h)
    assert np.all(np.isfinite(g)) and np.all(g != 0)
    np.testing.assert_allclose(g, fd, rtol=1e-6)
    assert np.isfinite(float(years(0.3)))
    np.testing.assert_allclose(
        float(jax.grad(years)(0.3)), (float(years(0.3 + h)) - float(years(0.3 - h))) / (2 * h), rtol=1e-5
    )


@pytest.mark.parametrize(
    "kwargs, match",
    [
        ({"components": 0}, r"components = 0 must be an integer >= 1"),
        ({"band_reading": "mean"}, r"band_reading = 'mean' must be one of 'energy', 'centre'"),
    ],
)
def test_bad_reading_is_refused_before_any_computation(base, kwargs, match):
    mix = _mix(base)
    with pytest.raises(ValueError, match=match):
        ev.forecast(mix, BANDS, np.zeros(4), 1, **kwargs)
    with pytest.raises(ValueError, match=match):
        ev.years_to_threshold(mix, ro.band_wavelengths(BANDS), np.zeros(4), **kwargs)
    with pytest.raises(
        ValueError, match=rf"one per band or \(4, {be.DEFAULT_COMPONENTS}\), one per component"
    ):
        ev.forecast(mix, BANDS, np.zeros((4, 3)), 1)


def test_forecast_from_exponents_is_the_forecast_of_the_same_exponents(base):
    mix = _mix(base)
    levels0 = np.array([-6.2, -5.0, -1.1, 2.9])
    f = ev.forecast(mix, BANDS, levels0, 3, components=5)
    g = ev.forecast_from_exponents(
        lambda lam: ev.class_exponents(mix, lam),
        [c.passes_per_year for c in mix],
        BANDS,
        levels0,
        3,
        components=5,
    )
    for name in (
        "levels",
        "exponents",
        "annual",
        "years_to_threshold",
        "component_annual",
        "component_shares",
    ):
        np.testing.assert_allclose(np.asarray(getattr(g, name)), np.asarray(getattr(f, name)), rtol=1e-12)
    with pytest.raises(ValueError, match="passes_per_year"):
        ev.forecast_from_exponents(lambda lam: ev.class_exponents(mix, lam), [1.0], BANDS, levels0, 3)
    with pytest.raises(ValueError, match="passes_per_year"):
        ev.forecast_from_exponents(lambda lam: ev.class_exponents(mix, lam), [-1.0, 2.0], BANDS, levels0, 3)
