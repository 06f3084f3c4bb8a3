"""Time-domain confirmation of the loop's stability (:mod:`jaxcorr.stability`): with the falling friction
law of Polach (2005, Wear 258) a kicked wheel on an elastic axle oscillates at the predicted frequency,
growing where the linear loop has a root with Re s > 0 and decaying where it has none, and the onset
(the speed, or the tractive ratio, at which the margin crosses zero) agrees."""

import dataclasses

import numpy as np
import pytest

import jaxcorr as jc
from jaxcorr import stability
from jaxcorr.timedomain import selfexcited, validate

K_T = 4.0e6  # N m/rad: a 60 Hz first torsional mode on a 27.8 kg m^2 wheel


def _system(name, **extra):
    """A preset on its smeared (continuous) track, so that a smooth rail loads the wheel steadily (the
    sleeper-passing modulation would force the rotation near the torsional frequency), with the falling
    friction law and the wheel on an elastic axle (2 % damping) to a speed-controlled drive."""
    s = jc.load_preset(name)
    s = dataclasses.replace(s, track=validate.smeared(s.track))
    inertia = float(s.wheel.inertia)
    updates = {
        "model.friction_law": "polach",
        "contact.friction_decay": 3.0,
        "model.transient": False,  # the contact law of the simulator
        "contact.tractive_ratio": 0.99,
        "model.wheel_rotation": "torsion",
        "wheel.axle_torsional_stiffness": K_T,
        "wheel.axle_torsional_damping": 2 * 0.02 * np.sqrt(K_T * inertia),
    }
    updates.update(extra)
    return jc.replace(s, updates)


def test_fit_recovers_a_damped_sinusoid():
    dt, sigma, f = 1e-4, -3.7, 57.0
    t = np.arange(4000) * dt
    x = 1e-6 * np.exp(sigma * t) * np.cos(2 * np.pi * f * t + 0.4)
    o = selfexcited.fit_oscillation(x, dt)
    np.testing.assert_allclose([o.growth_rate, o.frequency_hz], [sigma, f], rtol=1e-9)
    assert o.residual < 1e-9


def test_tractive_ratio_onset_short():
    """At 30 m/s on the BR track: the simulation grows above the linear onset in tau and decays below
    it, at the predicted frequency; the simulated onset is within 2 % of the linear one (and within
    2 % of its distance 1 - tau to saturation)."""
    s = _system("grassie_br_concrete")
    oc = selfexcited.onset_comparison(
        s, 0.5, 0.999, path="contact.tractive_ratio", speed=30.0, offsets=(-0.004, 0.004), duration=0.3
    )
    assert oc.simulated_growth[0] < 0 < oc.simulated_growth[-1]
    np.testing.assert_allclose(oc.simulated_frequency_hz, oc.linear_frequency_hz, rtol=0.05)
    np.testing.assert_allclose(oc.simulated_growth, oc.linear_growth, rtol=0.2)
    assert abs(oc.simulated_onset / oc.linear_onset - 1) < 0.02
    assert abs((1 - oc.simulated_onset) / (1 - oc.linear_onset) - 1) < 0.02


@pytest.mark.parametrize("name, lo, hi", [("grassie_br_concrete", 5.0, 40.0), ("x2_uic60", 5.0, 40.0)])
def test_speed_onset(name, lo, hi):
    """The onset speed at tau = 0.99, linear against simulated, within 2 %; frequencies within 5 %, and
    far into the unstable range (twice the onset speed) the growing oscillation has the root's
    frequency too."""
    s = _system(name)
    oc = selfexcited.onset_comparison(s, lo, hi)
    assert abs(oc.simulated_onset / oc.linear_onset - 1) < 0.02
    np.testing.assert_allclose(oc.simulated_frequency_hz, oc.linear_frequency_hz, rtol=0.05)
    v = 2 * oc.linear_onset
    r = stability.roots(s, v)
    kp = selfexcited.kicked_pass(s, v, 0.3, kick=1e-7, settle_time=0.02)
    assert float(r.growth_rate) > 0 and kp.oscillation.growth_rate > 0
    np.testing.assert_allclose(kp.oscillation.frequency_hz, float(r.frequency_hz), rtol=0.05)


def test_steady_linear_keeps_the_other_model_options():
    s = _system("grassie_br_concrete", **{"model.transient": True})
    ref = validate.steady_linear(s, 1e-7)
    assert (ref.model.lag, ref.model.transient) == ("none", False)
    assert (ref.model.friction_law, ref.model.wheel_rotation) == ("polach", "torsion")


def test_forced_response_on_an_elastic_axle_matches_the_linear_chain():
    """A ripple at 40, 100 and 300 Hz with the wheel on its 60 Hz axle (constant friction, tau = 0.5): the
    simulated P1, Omega1 and W1 against coupling.response with the torsion model's rotational mobility
    (measured: within 0.61 % and 0.62 deg). Q1 is left out: near the torsional frequency it is a small
    difference of two large terms."""
    s = _system("grassie_br_concrete", **{"model.friction_law": "constant", "contact.tractive_ratio": 0.5})
    v = validate.validation_table(s, 30.0, [40.0, 100.0, 300.0], f_max_hz=2000.0)
    for key in ("p1", "omega1", "w1"):
        assert np.all(np.abs(v.magnitude_error[key]) < 0.01), (key, v.magnitude_error[key])
        assert np.all(np.abs(v.phase_error_deg[key]) < 1.0), (key, v.phase_error_deg[key])
