"""Several wheels in the time-domain simulator: the plan covers every wheel, static
equilibrium under all loads, far wheels are independent, each wheel's harmonics against the
several-wheelset frequency-domain model (jaxcorr.bogie) and its moving-load form, wear summed in rail
coordinates, and the gradient of the bogie's wear."""

import jax
import jax.numpy as jnp
import numpy as np
import pytest
from timedomain_systems import validation_system

import jaxcorr as jc
from jaxcorr import bogie
from jaxcorr import contact as fd
from jaxcorr.timedomain import integrate as ig
from jaxcorr.timedomain import validate as va
from jaxcorr.timedomain import wear

SPEED = 30.0
FREQ = np.array([300.0, 800.0, 1500.0])


def test_plan_covers_every_wheel():
    s = validation_system()
    one = ig.make_plan(s, SPEED, 1.0)
    two = ig.make_plan(s, SPEED, 1.0, wheel_offsets=(0.0, 2.9))
    assert one == ig.make_plan(s, SPEED, 1.0, wheel_offsets=[0]) and one.n_wheels == 1
    # the last wheel starts a margin from the rail end, the rail is longer by the spacing
    assert two.x_start - 2.9 == pytest.approx(one.x_start) and two.length == pytest.approx(one.length + 2.9)
    xp = two.profile_positions()
    assert xp[0] <= two.x_start - 2.9 < xp[0] + 0.5 * two.step_length
    assert xp[-1] == pytest.approx(one.profile_positions()[-1] + 2.9)
    np.testing.assert_allclose(two.wheel_positions()[:, 1], two.positions() - 2.9)
    # discrete track: each wheel at track.position - s_j in its bay (the bogie model's convention)
    d = jc.load_preset("grassie_br_concrete")
    t = d.track
    pd = ig.make_plan(d, SPEED, 1.0, wheel_offsets=(0.0, 2.9))
    for sj in pd.wheel_offsets:
        bay = ((pd.x_start - sj) / t.spacing) % 1.0
        assert bay == pytest.approx(((t.position - sj) / t.spacing + 0.5) % 1.0)
    assert pd.x_start - 2.9 >= max(5.0, 8 * t.spacing) and pd.length / t.spacing == pytest.approx(
        pd.n_supports
    )
    for bad in ((0.5, 1.0), (0.0, -1.0), (0.0, 1.0, 1.0)):
        with pytest.raises(jc.ParameterError, match="wheel spacings"):
            ig.make_plan(s, SPEED, 1.0, wheel_offsets=bad)


def test_static_state_of_two_wheels_is_the_energy_minimum():
    """initial_state carries both static loads: the potential energy (mechanical_energy at rest) is
    stationary in every rail mode, sleeper and wheel displacement."""
    s = validation_system()
    plan = ig.make_plan(s, SPEED, 0.2, wheel_offsets=(0.0, 1.0))
    profile = jnp.asarray(1e-6 * np.cos(2 * np.pi * plan.profile_positions() / 0.07))
    st = ig.initial_state(s, plan, profile)
    r0 = np.interp(plan.x_start - np.array([0.0, 1.0]), plan.profile_positions(), profile)

    def energy(w, z, zw):
        return ig.mechanical_energy(s, plan, st._replace(w=w, z=z, zw=zw), profile_height=jnp.asarray(r0))

    grads = jax.grad(energy, argnums=(0, 1, 2))(st.w, st.z, st.zw)
    scale = 50e3 * 1e-3  # N x m: P0 times a millimetre
    assert max(float(jnp.max(jnp.abs(g))) for g in grads) < 1e-9 * scale


def _harmonics(s, plan, profile, lam):
    rec = ig.simulate(s, plan, jnp.asarray(profile))
    start = plan.x_start + plan.settle
    p = np.atleast_2d(np.asarray(rec.normal_force).T)
    return np.array([va.harmonic(plan.positions(), col, lam, start) for col in p]), rec


def test_far_wheels_are_independent():
    """Two wheels 12 m apart on the validation track (waves decay >= 6 dB/m): each responds to a
    ripple as the lone wheel does, the trailing one with the ripple's phase exp(-i k s) at its place
    (measured: P1 within 1.2e-4 and 1.6e-4)."""
    s = validation_system()
    lam, far = SPEED / 800.0, 12.0
    lone = ig.make_plan(s, SPEED, 1.5, settle_time=0.02)
    pair = ig.make_plan(s, SPEED, 1.5, settle_time=0.02, wheel_offsets=(0.0, far))
    ripple = lambda x: 1e-7 * np.cos(2 * np.pi * x / lam)  # noqa: E731
    p_lone, _ = _harmonics(s, lone, ripple(lone.profile_positions()), lam)
    p_pair, rec = _harmonics(s, pair, ripple(pair.profile_positions()), lam)
    np.testing.assert_allclose(np.asarray(rec.normal_force[0]), 50e3, rtol=1e-9)  # static start
    assert abs(p_pair[0] / p_lone[0] - 1) < 1e-3
    assert abs(p_pair[1] * np.exp(2j * np.pi * far / lam) / p_lone[0] - 1) < 1e-3
    assert abs(p_lone[0]) > 10.0  # N, a real response to the 0.1 um ripple


@pytest.fixture(scope="module", params=[2.9, pytest.param(1.0, marks=pytest.mark.slow)])
def bogie_table(request):
    """The agreement table of two wheels (validation_table with wheel_offsets) and the moving-load
    reference at the same frequencies (1.0 m: slow; the default run checks 1.0 m through the wear
    test below)."""
    s = validation_system()
    offsets = (0.0, request.param)
    v = va.validation_table(s, SPEED, FREQ, wheel_offsets=offsets)
    moving = va.moving_bogie_response(va.steady_linear(s, 1e-7), SPEED, SPEED / FREQ, offsets)
    return s, offsets, v, moving


def test_each_wheel_agrees_with_the_bogie_model(bogie_table):
    """For a bogie, the linear check: P1, Q1, Omega1, W1 of each of two wheels 2.9 m (and 1.0 m) apart
    within 3 % and 3 deg of jaxcorr.bogie.bogie_response with the steady law and no lag, at 300, 800
    and 1500 Hz (measured, largest: 1.1 % / 1.4 deg at 2.9 m; 1.6 % / 1.8 deg at 1.0 m), where the
    interaction between the wheels changes P1 by 5-12 % (2.9 m) and 16-44 % (1.0 m)."""
    s, offsets, v, _ = bogie_table
    for key in v.sim:
        assert v.sim[key].shape == (FREQ.size, 2)
        assert np.max(np.abs(v.magnitude_error[key])) < 0.03, key
        assert np.max(np.abs(v.phase_error_deg[key])) < 3.0, key
    k = 2 * np.pi * FREQ / SPEED
    lone = np.asarray(jc.response(va.steady_linear(s, 1e-7), SPEED, SPEED / FREQ).p1)
    own_phase = v.linear["p1"] * np.exp(1j * k[:, None] * np.asarray(offsets)[None, :])
    assert np.min(np.abs(own_phase / lone[:, None] - 1)) > 0.04


def test_the_difference_is_the_convection_of_the_track_response(bogie_table):
    """What the bogie model leaves out is the motion of the loads: with the moving-load receptances
    between the contacts (transfer receptances change by up to 17 % and 11 deg at 30 m/s, to first
    order in V), the time domain agrees within 0.5 % and 0.3 deg (measured 0.27 % / 0.15 deg)."""
    _, _, v, moving = bogie_table
    for key in v.sim:
        r = v.sim[key] / moving[key]
        assert np.max(np.abs(np.abs(r) - 1)) < 0.005, key
        assert np.max(np.abs(np.degrees(np.angle(r)))) < 0.3, key


def test_moving_transfer_receptance_at_rest_and_its_mirror_symmetry():
    """At V = 0 the moving transfer receptance is the stationary one of jc.receptance (the closed form
    of the continuous track); moving, a point d behind the load at +V sees what a point d ahead sees
    at -V, and behind differs from ahead to first order in V."""
    track = validation_system().track
    omega = 2 * np.pi * np.array([300.0, 1500.0])
    for d in (1.0, 2.9):
        np.testing.assert_allclose(
            va.moving_receptance(track, omega, 0.0, distance=d),
            np.asarray(jc.receptance(track, omega, d)),
            rtol=1e-5,
        )
        behind = va.moving_receptance(track, omega, SPEED, distance=d)
        np.testing.assert_allclose(behind, va.moving_receptance(track, omega, -SPEED, distance=-d), rtol=1e-9)
        ahead = va.moving_receptance(track, omega, SPEED, distance=-d)
        assert np.min(np.abs(behind / ahead - 1)) > 0.02


def test_rail_depth_sums_the_wheels_in_rail_coordinates():
    """A depth c_j cos(k x_j) recorded by wheel j at its own position x_j = x - s_j adds up on the rail
    to (sum_j c_j) cos(k x) where every wheel ran, and to the leading wheel's alone where only it ran."""
    s = validation_system()
    plan = ig.make_plan(s, SPEED, 1.0, wheel_offsets=(0.0, 0.4))
    lam, c = 0.05, np.array([1.0, 3.0])
    xw = plan.wheel_positions()
    total = np.asarray(wear.rail_depth(plan, c * np.cos(2 * np.pi * xw / lam)))
    xp = plan.profile_positions()
    both = (xp > plan.x_start + 1e-3) & (xp < plan.positions()[-1] - 0.4 - 1e-3)
    # linear interpolation between record points: error <= (k V dt)^2 / 8 sum_j c_j = 2.8e-3
    np.testing.assert_allclose(total[both], 4.0 * np.cos(2 * np.pi * xp[both] / lam), atol=3e-3)
    lead_only = xp > plan.positions()[-1] - 0.4 + 1e-3
    np.testing.assert_allclose(total[lead_only][:-2], np.cos(2 * np.pi * xp[lead_only][:-2] / lam), atol=2e-3)
    change = np.asarray(wear.profile_change(plan, c * np.cos(2 * np.pi * xw / lam), 10.0))
    assert np.all(change[xp > plan.positions()[-1] - 0.4] == 0.0)
    with pytest.raises(ValueError, match="must exceed the wheel spacing"):
        wear.profile_change(ig.make_plan(s, SPEED, 0.5, wheel_offsets=(0.0, 0.4)), c * xw, 1.0)


def test_bogie_wear_along_the_rail_is_the_linear_w1_rail():
    """The wear of two wheels 1 m apart over a 0.1 um ripple at 800 Hz, summed in rail coordinates, has
    the harmonic kappa W1_rail of jaxcorr.bogie (W1_rail = sum_j W1_j exp(i k s_j)) within 3 % / 3 deg,
    and of its moving-load form within 0.5 % / 0.3 deg (measured 0.60 % / 0.63 deg and 0.11 % / 0.05 deg;
    the pair wears 1.85 times one wheel's W1 here)."""
    s = validation_system()
    offsets, lam = (0.0, 1.0), SPEED / 800.0
    plan = ig.make_plan(
        s, SPEED, SPEED * 0.1 + 1.0 + 1.0, margin=10.0, settle_time=0.1, wheel_offsets=offsets
    )
    profile = 1e-7 * np.cos(2 * np.pi * plan.profile_positions() / lam)
    rec = ig.simulate(s, plan, jnp.asarray(profile))
    total = np.asarray(wear.rail_depth(plan, wear.wear_depth(s, plan, rec)))
    xp = plan.profile_positions()
    keep = xp <= wear.common_end(plan)
    sim = va.harmonic(xp[keep], total[keep], lam, plan.x_start + plan.settle)
    kappa = 1e-9 / (7800.0 * 2 * float(fd.geometry(s).b) * SPEED)
    lin = va.steady_linear(s, 1e-7)
    ref = kappa * complex(bogie.bogie_response(lin, SPEED, lam, offsets).w1_rail)
    moving = va.moving_bogie_response(lin, SPEED, lam, offsets)
    ref_moving = kappa * np.sum(moving["w1"][0] * np.exp(2j * np.pi * np.asarray(offsets) / lam))
    assert abs(abs(sim / ref) - 1) < 0.03 and abs(np.degrees(np.angle(sim / ref))) < 3.0
    assert abs(abs(sim / ref_moving) - 1) < 0.005 and abs(np.degrees(np.angle(sim / ref_moving))) < 0.3


@pytest.mark.slow  # 9 s, mostly compiling the reverse pass; the one-wheel gradient is in the default run
def test_gradient_of_bogie_wear_matches_finite_differences():
    """d/d(track.pad_stiffness) of the mean-square fluctuating rail wear of two wheels 0.4 m apart
    after one pass over a 72 mm ripple: reverse mode through the checkpointed scan against central
    finite differences (relative step 1e-4)."""
    s = validation_system()
    plan = ig.make_plan(s, SPEED, 1.2, margin=3.0, wheel_offsets=(0.0, 0.4))
    profile = jnp.asarray(1e-6 * np.cos(2 * np.pi * plan.profile_positions() / 0.072))

    def objective(pad):
        sys = jc.replace(s, {"track.pad_stiffness": pad})
        change = wear.profile_change(plan, wear.wear_depth(sys, plan, ig.simulate(sys, plan, profile)), 1.0)
        return jnp.mean(change**2) * 1e30

    p0, h = 280e6, 280e6 * 1e-4
    grad = float(jax.jit(jax.grad(objective))(p0))
    fd_grad = (float(objective(p0 + h)) - float(objective(p0 - h))) / (2 * h)
    assert grad == pytest.approx(fd_grad, rel=1e-4)
    assert abs(fd_grad) * p0 > 1e-3 * float(objective(p0))
