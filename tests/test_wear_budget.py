"""The wear budget (jaxcorr.wear_budget): the mean depth per passage is the library's steady wear, the
amplitudes and exponents follow their closed forms, the centre line of the elliptic contact wears more than
the mean, and bad input is refused."""

import math

import jax
import numpy as np
import pytest

import jaxcorr as jc
from jaxcorr import wear_budget as wb
from jaxcorr.wear import ArchardWear, EnergyWear, mean_wear_depth

jax.config.update("jax_enable_x64", True)

LAW = ArchardWear(wear_coefficient=1e-4, hardness=2.65e9)


def test_carter_budget_is_the_mean_wear_and_the_closed_forms():
    s = jc.load_preset("x2_uic60")
    b = wb.wear_budget(s, 55.6, LAW, 22000.0, 6, np.array([-5.0, 0.0]), 20.0)
    d0 = float(mean_wear_depth(s, 55.6, LAW))
    assert b.depth_mean == pytest.approx(d0, rel=1e-12) and b.depth_centre is None
    assert b.per_year_mean == pytest.approx(22000 * d0, rel=1e-12)
    assert b.over_years_mean == pytest.approx(6 * 22000 * d0, rel=1e-12)
    np.testing.assert_allclose(b.amplitude_from, math.sqrt(2) * 1e-6 * 10 ** (np.array([-5.0, 0.0]) / 20))
    np.testing.assert_allclose(b.amplitude_to, math.sqrt(2) * 1e-5)
    np.testing.assert_allclose(b.growth_needed, b.amplitude_to - b.amplitude_from)
    assert b.growth_needed_together == pytest.approx(float(np.sum(b.growth_needed)))
    # the needed exponent takes each band from one amplitude to the other in 6 x 22,000 passages
    np.testing.assert_allclose(np.exp(b.exponent_needed * 6 * 22000), b.amplitude_to / b.amplitude_from)
    np.testing.assert_allclose(b.exponent_allowed_to, d0 / b.amplitude_to)


def test_fastsim_centre_line_wears_more_than_the_mean():
    s = jc.load_preset("x2_uic60", {"model.creep": "transient_fastsim", "model.creep_grid": 8})
    mean, centre = wb.depth_per_passage(s, 55.6, LAW)
    d = jc.wear_distribution(s, 55.6, 0.1, LAW.wear_coefficient, LAW.hardness)
    assert mean == pytest.approx(float(np.mean(np.asarray(d.depth0))), rel=1e-12)
    assert centre > mean > 0
    with pytest.raises(ValueError, match="ArchardWear"):
        wb.depth_per_passage(s, 55.6, EnergyWear())


def test_bad_inputs_are_refused():
    s = jc.load_preset("x2_uic60")
    with pytest.raises(ValueError, match="passes_per_year"):
        wb.wear_budget(s, 55.6, LAW, 0.0, 6, 0.0, 20.0)
    with pytest.raises(ValueError, match="years"):
        wb.wear_budget(s, 55.6, LAW, 1.0, -1, 0.0, 20.0)
    with pytest.raises(ValueError, match="level_to"):
        wb.wear_budget(s, 55.6, LAW, 1.0, 6, 0.0, float("nan"))
    with pytest.raises(ValueError, match="speed"):
        wb.wear_budget(s, -1.0, LAW, 1.0, 6, 0.0, 20.0)
