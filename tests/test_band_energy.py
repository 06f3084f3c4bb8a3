"""How a band is read (jaxcorr.band_energy): the components of a band, the energy exponent against its closed
forms, the band levels against an independent NumPy sum, the crossing of a level, gradients, bad input."""

import jax
import jax.numpy as jnp
import numpy as np
import pytest

from jaxcorr import band_energy as be
from jaxcorr import roughness as ro

DB = 20 / np.log(10)


def test_components_are_log_spaced_inside_the_band_edges():
    centres = ro.band_wavelengths([3, 7])
    lam = be.component_wavelengths(centres, 9)
    lo, hi = ro.band_edges([3, 7])
    assert lam.shape == (2, 9)
    assert np.all(lam > lo[:, None]) and np.all(lam < hi[:, None])
    steps = np.diff(np.log(lam), axis=1)
    np.testing.assert_allclose(steps, np.log(10) / 10 / 9, rtol=1e-12)  # a tenth of a decade in 9 cells
    np.testing.assert_allclose(lam[:, 4], centres, rtol=1e-14)  # odd count: the middle one is the centre
    np.testing.assert_allclose(be.component_wavelengths(centres, 1)[:, 0], centres, rtol=1e-14)
    np.testing.assert_array_equal(be.component_wavelengths(centres, band_reading="centre"), centres[:, None])


def test_equal_exponents_give_exactly_that_exponent():
    r = jnp.asarray([[-3.1e-7] * 9, [1.6e-7] * 9, [0.0] * 9])
    for shares in (jnp.ones((3, 9)), jnp.asarray(np.random.default_rng(1).uniform(0.1, 2.0, (3, 9)))):
        for n in (1.0, 1.3e6, 0.0):
            got = np.asarray(be.energy_exponent(r, shares, n))
            assert np.all(got == np.asarray(r[:, 0])), (n, got)


def test_two_opposite_exponents_give_the_closed_form():
    """E(N) / E(0) = (a e^(2rN) + b e^(-2rN)) / (a + b): equal shares give ln cosh(2 r N) / (2 N)."""
    r, n = 1.6e-7, 1.3e6
    rates = jnp.asarray([[r, -r]])
    got = float(be.energy_exponent(rates, jnp.ones((1, 2)), n)[0])
    np.testing.assert_allclose(got, np.log(np.cosh(2 * r * n)) / (2 * n), rtol=1e-12)
    a, b = 0.25, 0.75
    got = float(be.energy_exponent(rates, jnp.asarray([[a, b]]), n)[0])
    hand = np.log((a * np.exp(2 * r * n) + b * np.exp(-2 * r * n)) / (a + b)) / (2 * n)
    np.testing.assert_allclose(got, hand, rtol=1e-12)
    # no passages: the limit, the share-weighted mean of the exponents
    np.testing.assert_allclose(float(be.energy_exponent(rates, jnp.asarray([[a, b]]), 0.0)[0]), (a - b) * r)


def test_band_levels_are_the_energy_sum_of_the_components():
    rng = np.random.default_rng(3)
    rates = rng.normal(0.0, 0.3, (4, 7))  # 1/year
    levels0 = np.array([-6.0, 0.0, 3.5, 12.0])
    years = np.arange(6.0)
    got = np.asarray(
        be.band_levels(jnp.asarray(levels0), jnp.ones((4, 7)), jnp.asarray(rates), jnp.asarray(years))
    )
    # numpy: each component holds 1/7 of the band's mean-square, its amplitude grows by exp(R y)
    ms0 = (1e-6 * 10 ** (levels0 / 20)) ** 2 / 7
    ms = ms0[None, :, None] * np.exp(2 * rates[None] * years[:, None, None])
    hand = 20 * np.log10(np.sqrt(ms.sum(axis=2)) / 1e-6)
    np.testing.assert_allclose(got, hand, rtol=1e-12, atol=1e-12)
    np.testing.assert_array_equal(got[0], levels0)
    # one level per component: the band level is their energy sum
    comp = levels0[:, None] + rng.normal(0.0, 3.0, (4, 7))
    band, shares = be.component_shares(jnp.asarray(comp), 7)
    np.testing.assert_allclose(np.asarray(band), 10 * np.log10(np.sum(10 ** (comp / 10), axis=1)), rtol=1e-13)
    np.testing.assert_allclose(
        np.asarray(shares) / np.asarray(shares).sum(1, keepdims=True),
        10 ** (comp / 10) / np.sum(10 ** (comp / 10), axis=1, keepdims=True),
        rtol=1e-12,
    )


def test_years_to_level_is_the_crossing_of_the_band_level():
    """A band that first falls (its decaying components hold most of its energy) and then rises, one
    that rises, one that does not grow and one above the target already."""
    rates = jnp.asarray([[-0.5, -0.4, 0.05], [0.1, 0.2, 0.3], [-0.1, -0.2, 0.0], [0.1, 0.1, 0.1]])
    shares = jnp.asarray([[1.0, 1.0, 0.01], [1.0, 1.0, 1.0], [1.0, 1.0, 1.0], [1.0, 1.0, 1.0]])
    levels0 = jnp.asarray([0.0, 0.0, 0.0, 40.0])
    target = 31.0
    y = np.asarray(be.years_to_level(rates, shares, levels0, target))
    assert np.isinf(y[2]) and y[3] == 0
    at = np.asarray(be.band_levels(levels0[:2], shares[:2], rates[:2], jnp.asarray(y[:2]))).diagonal()
    np.testing.assert_allclose(at, target, atol=1e-9)
    # the first crossing: below the target on a fine grid before it
    grid = jnp.linspace(0.0, 1.0, 2001)[:, None] * jnp.asarray(y[:2])[None, :]
    for b in range(2):
        curve = np.asarray(
            be.band_levels(levels0[b : b + 1], shares[b : b + 1], rates[b : b + 1], grid[:-1, b])
        )
        assert np.all(curve < target)
    first = np.asarray(be.band_levels(levels0[:1], shares[:1], rates[:1], jnp.asarray([1.0])))[0, 0]
    assert first < 0  # the first band does fall first
    # one component: the closed form
    one = float(be.years_to_level(rates[1:2, 2:], shares[1:2, 2:], levels0[1:2], target)[0])
    np.testing.assert_allclose(one, target / (DB * 0.3), rtol=1e-14)


def test_gradients_are_finite_and_match_finite_differences():
    """d(band exponent)/d(rate scale) and d(years)/d(rate scale), against central differences; finite
    where a band does not grow or is above the target."""
    base = jnp.asarray([[-0.5, -0.4, 0.05], [0.1, 0.2, 0.3], [-0.1, -0.2, 0.0], [0.1, 0.1, 0.1]])
    shares = jnp.asarray([[1.0, 1.0, 0.01], [1.0, 2.0, 1.0], [1.0, 1.0, 1.0], [1.0, 1.0, 1.0]])
    levels0 = jnp.asarray([0.0, 0.0, 0.0, 40.0])

    def exponent(s):
        return be.energy_exponent(base * s, shares, 6.0)

    def years(s):
        return be.years_to_level(base * s, shares, levels0, 31.0)

    h = 1e-6
    for fun, rows in ((exponent, slice(0, 4)), (years, slice(0, 2))):
        g = np.asarray(jax.jacfwd(fun)(1.0))
        np.testing.assert_allclose(np.asarray(jax.jacrev(fun)(1.0)), g, rtol=1e-10)
        fd = (np.asarray(fun(1.0 + h))[rows] - np.asarray(fun(1.0 - h))[rows]) / (2 * h)
        np.testing.assert_allclose(g[rows], fd, rtol=1e-6)
        assert np.all(np.isfinite(g))
    g = np.asarray(jax.jacfwd(years)(1.0))
    assert g[2] == 0 and g[3] == 0
    # no passages: the gradient of the weighted mean
    np.testing.assert_allclose(
        np.asarray(jax.jacfwd(lambda s: be.energy_exponent(base * s, shares, 0.0))(1.0)),
        np.asarray(jnp.sum(shares * base, axis=1) / jnp.sum(shares, axis=1)),
        rtol=1e-12,
    )


@pytest.mark.parametrize(
    "reading, components, match",
    [
        ("mean", 9, r"band_reading = 'mean' must be one of 'energy', 'centre'"),
        ("energy", 0, r"components = 0 must be an integer >= 1"),
        ("energy", 2.5, r"components = 2.5 must be an integer >= 1"),
        ("energy", True, r"components = True must be an integer >= 1"),
    ],
)
def test_bad_reading_or_count_is_refused(reading, components, match):
    with pytest.raises(ValueError, match=match):
        be.component_wavelengths([0.05], components, reading)
