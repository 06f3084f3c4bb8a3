"""The time-domain model against the linear model: harmonic extraction, the Doppler effect of the moving
load, the P1/Q1/Omega1/W1 agreement, and the departure from linearity at large amplitude."""

import dataclasses

import numpy as np
import pytest
from timedomain_systems import validation_system

import jaxcorr as jc
from jaxcorr.timedomain import validate as va


def test_harmonic_extraction_is_exact_on_a_synthetic_record():
    x = np.linspace(0.0, 1.0, 5001)
    lam, c = 0.037, 3.0 - 4.0j
    y = 7.0 + np.real(c * np.exp(2j * np.pi * x / lam)) + 0.5 * np.cos(4 * np.pi * x / lam + 1.0)
    assert va.harmonic(x, y, lam, 0.2) == pytest.approx(c, abs=1e-3)
    with pytest.raises(ValueError, match="shorter than one wavelength"):
        va.harmonic(x, y, 2.0, 0.2)


@pytest.mark.parametrize("beam", ["euler", "timoshenko"])
def test_moving_receptance_at_rest_is_the_stationary_receptance(beam):
    track = validation_system(beam).track
    omega = 2 * np.pi * np.array([150.0, 700.0, 1500.0])
    hv = va.moving_receptance(track, omega, 0.0)
    h0 = np.asarray(jc.receptance(track, omega))
    np.testing.assert_allclose(hv, h0, rtol=1e-5)  # quadrature error ~1e-6


def test_doppler_effect_is_small_and_quadratic_in_speed():
    """By the k -> -k symmetry the first-order Doppler term cancels: the moving-load receptance differs
    from the stationary one by O((V/c)^2): < 0.1 % and < 0.1 deg at 30 m/s over 300-1500 Hz (measured
    5.7e-4 and 0.085 deg at 300 Hz), four times that at 60 m/s."""
    track = validation_system().track
    omega = 2 * np.pi * np.array([300.0, 700.0, 1500.0])
    h0 = np.asarray(jc.receptance(track, omega))
    d30 = va.moving_receptance(track, omega, 30.0) / h0 - 1
    d60 = va.moving_receptance(track, omega, 60.0) / h0 - 1
    assert np.max(np.abs(np.abs(1 + d30) - 1)) < 1e-3
    assert np.max(np.abs(np.degrees(np.angle(1 + d30)))) < 0.1
    assert np.abs(d60[0]) / np.abs(d30[0]) == pytest.approx(4.0, rel=0.1)


def test_harmonics_agree_with_the_linear_model():
    """The linear check at three frequencies (small sizes): P1, Q1, Omega1, W1 within 1 % and 0.5 deg of
    coupling.response with the steady law and no lag (the target is 3 % / 3 deg; measured <= 0.32 %,
    0.11 deg; the full 300-1500 Hz table is the slow test below and `jaxcorr simulate --validate`)."""
    v = va.validation_table(validation_system(), 30.0, [300.0, 800.0, 1500.0], margin=5.0, settle_time=0.03)
    for key in v.sim:
        assert np.max(np.abs(v.magnitude_error[key])) < 0.01, key
        assert np.max(np.abs(v.phase_error_deg[key])) < 0.5, key
    # the linear reference really is the steady, no-lag model, and its harmonics are not trivial
    assert np.all(np.abs(v.linear["p1"]) > 10.0)  # N, for the 0.1 um ripple


@pytest.mark.slow
@pytest.mark.parametrize("name", ["validation", "grassie_br_concrete", "x2_uic60"])
def test_full_validation_table_300_to_1500_hz(name):
    """The target over 300-1500 Hz: 3 % and 3 deg (measured, largest over P1, Q1, Omega1, W1:
    0.06 % / 0.09 deg, 0.32 % / 0.24 deg, 0.56 % / 0.73 deg)."""
    if name == "validation":
        system = validation_system()
    else:
        s = jc.load_preset(name)
        system = dataclasses.replace(s, track=va.smeared(s.track))
    v = va.validation_table(system, 30.0, np.arange(300.0, 1501.0, 100.0))
    for key in v.sim:
        assert np.max(np.abs(v.magnitude_error[key])) < 0.03, key
        assert np.max(np.abs(v.phase_error_deg[key])) < 3.0, key


def test_loss_of_contact_and_departure_from_linearity():
    """At 1 kHz the linear model's |P1| reaches P0 for a ripple of about 38 um. A 1 % of that ripple is
    linear (P1 within 0.01 %); at twice it the wheel leaves the rail during a third of the record, the
    first harmonic of P is about a quarter below the linear prediction, while the mean load stays P0 (the wheel's
    vertical momentum balance) within 1 %."""
    s = validation_system()
    lam = 30.0 / 1000.0
    a_loss = va.contact_loss_amplitude(s, 30.0, lam)
    assert 30e-6 < a_loss < 50e-6
    n = va.nonlinearity(s, 30.0, lam, np.array([0.01, 2.0]) * a_loss, settle_time=0.03)
    assert abs(n.p1_ratio[0] - 1) < 1e-3 and n.contact_loss[0] == 0.0 and n.p_min[0] > 0.9 * 50e3
    assert n.contact_loss[1] > 0.2 and n.p_min[1] == 0.0
    assert abs(n.p1_ratio[1]) < 0.85 and abs(n.mean_shift[1]) < 0.01 * 50e3
