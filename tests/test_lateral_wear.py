"""The lateral wear distribution of a group of wheels on one rail (jaxcorr.lateral_wear): its strips sum to
the bogie's W1_rail on rigid and moving running surfaces, one wheel's distribution is the single-wheel one,
and the centre line reads the middle of the running band."""

import jax
import numpy as np
import pytest

import jaxcorr as jc
from jaxcorr import lateral_wear

jax.config.update("jax_enable_x64", True)

SPACINGS = (0.0, 2.9)
LAM = np.array([0.04, 0.063])


def _system(option, creep="transient_fastsim"):
    return jc.load_preset(
        "x2_uic60",
        {
            "model.creep": creep,
            "model.creep_grid": 8,
            "model.rail_longitudinal": option,
            "contact.spin": 0.06,
        },
    )


@pytest.mark.parametrize("option", ["rigid", "surface", "rotation"])
def test_bogie_strips_sum_to_the_bogie_w1_rail(option):
    s = _system(option)
    d = lateral_wear.bogie_wear_distribution(s, 55.6, LAM, SPACINGS)
    w1_rail = np.asarray(jc.bogie_response(s, 55.6, LAM, SPACINGS).w1_rail)
    assert d.w1.shape == (2, 8)
    np.testing.assert_allclose(np.sum(np.asarray(d.w1), axis=-1), w1_rail, rtol=1e-9)


def test_fastsim_bogie_strips_sum_to_the_bogie_w1_rail():
    s = _system("surface", creep="fastsim")
    d = lateral_wear.bogie_wear_distribution(s, 55.6, LAM, SPACINGS)
    w1_rail = np.asarray(jc.bogie_response(s, 55.6, LAM, SPACINGS).w1_rail)
    np.testing.assert_allclose(np.sum(np.asarray(d.w1), axis=-1), w1_rail, rtol=1e-9)


def test_one_wheel_is_the_single_wheel_distribution_and_the_surface_slip_counts():
    s = _system("surface")
    one = lateral_wear.wear_distribution(s, 55.6, LAM)
    np.testing.assert_allclose(
        np.sum(np.asarray(one.w1), axis=-1), np.asarray(jc.w1(s, 55.6, LAM)), rtol=1e-9
    )
    rigid = lateral_wear.wear_distribution(_system("rigid"), 55.6, LAM)
    assert np.max(np.abs(np.asarray(one.w1) - np.asarray(rigid.w1))) > 1e-3 * np.max(np.abs(rigid.w1))


def test_centre_line_is_the_middle_of_the_band():
    s = _system("rigid")
    d = lateral_wear.bogie_wear_distribution(s, 55.6, LAM, SPACINGS)
    c = np.asarray(lateral_wear.centre_line(d))
    np.testing.assert_allclose(c, 0.5 * (np.asarray(d.depth1)[:, 3] + np.asarray(d.depth1)[:, 4]), rtol=1e-12)
    # the elliptic pressure wears the middle of the band more than its mean over the width
    mean = np.sum(np.asarray(d.depth0)) / d.depth0.shape[-1]
    assert float(lateral_wear.centre_line(d._replace(depth1=d.depth0))) > mean


def test_bogie_distribution_refuses_carter():
    with pytest.raises(ValueError, match="carter"):
        lateral_wear.bogie_wear_distribution(_system("rigid", creep="carter"), 55.6, LAM, SPACINGS)
