"""The running surface's longitudinal motion on the finite modal rail (model.rail_longitudinal = "surface"):
the modal rail's surface receptance against the exact infinite tracks and its reciprocity, the axial forces
against the dense matrices, the rigid option unchanged, and the time-domain harmonics against the linear
model."""

import dataclasses

import jax.numpy as jnp
import numpy as np
import pytest
from timedomain_systems import surface_system, validation_system

import jaxcorr as jc
from jaxcorr.timedomain import rail_surface as rs
from jaxcorr.timedomain import track as trk
from jaxcorr.timedomain import validate as va

FREQS = np.array([100.0, 300.0, 600.0, 1000.0, 1500.0])


def modal(track, length, f_top=10e3):
    tm = trk.modal_track(track, length, trk.n_modes_for(track, length, f_top), longitudinal=True)
    return tm, lambda x1, x2, freqs=FREQS, **kw: np.asarray(
        rs.modal_surface_receptance(track, tm, length, 2 * np.pi * freqs, x1, x2, **kw)
    )


@pytest.mark.parametrize("beam", ["euler", "timoshenko"])
def test_point_surface_receptance_matches_the_continuous_track(beam):
    """Mid-length of a 20 m rail, modes to 10 kHz plus the static correction: the 2 x 2 surface receptance is
    jc.surface_receptance's to 1 % / 0.5 deg over 100-1500 Hz (measured: H_vv <= 0.08 %, H_ll <= 0.34 %
    Euler, 0.69 % Timoshenko); H_vl = H_lv = 0 on the load (odd). Without the correction H_ll misses 15-20 %
    (Euler) at 1500 Hz: the axial and the h^2 rotation sums converge as 1/N."""
    track = surface_system(beam).track
    h0 = np.asarray(jc.surface_receptance(track, 2 * np.pi * FREQS, 0.0, 0.0))
    _, h = modal(track, 20.0)
    got = h(10.0, 10.0)
    for a in (0, 1):
        assert np.max(np.abs(got[:, a, a] / h0[:, a, a] - 1)) < 0.01
        assert np.max(np.abs(np.degrees(np.angle(got[:, a, a] / h0[:, a, a])))) < 0.5
    assert np.max(np.abs(got[:, 0, 1])) < 1e-12 * np.max(np.abs(got[:, 1, 1]))
    bare = h(10.0, 10.0, static_correction=False)
    assert abs(bare[-1, 1, 1] / h0[-1, 1, 1] - 1) > (0.1 if beam == "euler" else 0.05)


def test_modal_surface_receptance_is_reciprocal_and_its_vertical_block_is_frf():
    """H_lv(x1, x2) = H_vl(x2, x1) to round-off (the static correction too), and H_vv without it is
    track.frf of the same modes (the axial modes do not touch the vertical)."""
    track = surface_system("timoshenko").track
    tm, h = modal(track, 12.0)
    h12, h21 = h(5.3, 6.4), h(6.4, 5.3)
    np.testing.assert_allclose(h12[:, 1, 0], h21[:, 0, 1], rtol=1e-10, atol=1e-12 * np.abs(h12).max())
    np.testing.assert_allclose(h12[:, 1, 1], h21[:, 1, 1], rtol=1e-10)
    assert np.min(np.abs(h12[:, 1, 0])) > 1e-3 * np.min(np.abs(h12[:, 1, 1]))  # a real coupling off the load
    bare = h(6.0, 6.0, static_correction=False)[:, 0, 0]
    np.testing.assert_allclose(bare, np.asarray(trk.frf(tm, 2 * np.pi * FREQS, 6.0)), rtol=1e-10)


def test_discrete_track_against_the_exact_floquet_surface_receptance():
    """BR track (discrete, 28 bays, modes to 10 kHz), with a heavy longitudinal pad damping (3e5 N s/m: the
    axial waves then decay before the rail ends): H_ll matches the exact periodic track at mid-span to 1.3 %
    / 0.6 deg over 100-1500 Hz (measured 0.52, 0.50, 0.87, 1.22, 1.07 %), above a sleeper to 2.5 % / 1.5 deg
    up to 600 Hz and 6 % at 1500 Hz: the pad damper under the contact meets the axial displacement of the
    retained modes only, whose left-out part converges as 1/N (twice the modes halve it, shown)."""
    s = jc.load_preset("grassie_br_concrete")
    length = 28 * 0.7
    for pos, bound in ((0.35, 0.013), (0.0, 0.025)):
        track = jc.replace(s, {"track.position": pos, "track.pad_longitudinal_damping": 3e5}).track
        h0 = np.asarray(jc.surface_receptance(track, 2 * np.pi * FREQS, pos, pos))
        _, h = modal(track, length)
        got = h(14.5 * 0.7 + pos, 14.5 * 0.7 + pos)
        ratio = got[:, 1, 1] / h0[:, 1, 1]
        band = slice(None) if pos else slice(0, 3)
        assert np.max(np.abs(ratio[band] - 1)) < bound
        assert np.max(np.abs(np.degrees(np.angle(ratio[band])))) < 1.5
        if not pos:
            assert abs(ratio[-1] - 1) < 0.065
            _, fine = modal(track, length, f_top=40e3)
            finer = fine(14.5 * 0.7, 14.5 * 0.7, freqs=FREQS[-1:])[0, 1, 1] / h0[-1, 1, 1]
            assert abs(finer - 1) < 0.6 * abs(ratio[-1] - 1)


@pytest.mark.parametrize("discrete", [False, True])
def test_axial_forces_equal_the_dense_matrices(discrete):
    s = jc.load_preset("grassie_br_concrete")
    fields = {f.name: getattr(s.track, f.name) for f in dataclasses.fields(jc.ContinuousTrack)}
    track = jc.DiscreteTrack(**fields) if discrete else jc.ContinuousTrack(**fields)
    n = 40  # on 10 sleepers: modes fold more than once
    tm = trk.modal_track(track, 7.0, n, longitudinal=True)
    _, stiff, damp = trk.dense_matrices(tm)
    rng = np.random.default_rng(3)
    u, ud = jnp.asarray(rng.normal(size=n)), jnp.asarray(rng.normal(size=n))
    dense = -(stiff[-n:, -n:] @ u + damp[-n:, -n:] @ ud)
    np.testing.assert_allclose(
        np.asarray(rs.axial_forces(tm, u, ud)), dense, rtol=1e-10, atol=1e-8 * float(jnp.abs(dense).max())
    )
    assert float(jnp.abs(stiff[-n:, :-n]).max()) == 0.0  # uncoupled from the rest of the track


def _short_pass(system):
    plan = jc.make_plan(system, 30.0, 0.05, margin=2.0)
    x = plan.profile_positions()
    return plan, jc.simulate(system, plan, 1e-6 * np.cos(2 * np.pi * x / 0.04))


def test_rigid_ignores_the_longitudinal_parameters_and_plans_are_kept_apart():
    """model.rail_longitudinal = "rigid" runs the vertical model alone: the records are equal bit for bit
    whether or not the head height and the longitudinal pads are given; a plan made for one option is
    refused with the other; a hysteretic longitudinal pad is refused with the surface option, and the
    linear model's `rotation` is refused."""
    surface = surface_system()
    rigid = jc.replace(surface, {"model.rail_longitudinal": "rigid"})
    plan, a = _short_pass(rigid)
    _, b = _short_pass(validation_system())
    for field in a._fields:
        if getattr(a, field) is not None:
            assert np.array_equal(np.asarray(getattr(a, field)), np.asarray(getattr(b, field))), field
    with pytest.raises(jc.ParameterError, match="rail_longitudinal"):
        jc.simulate(surface, plan, np.zeros(2 * plan.n_steps + 1))
    with pytest.raises(jc.ParameterError, match="pad_longitudinal_loss_factor"):
        jc.make_plan(jc.replace(surface, {"track.pad_longitudinal_loss_factor": 0.1}), 30.0, 0.05)
    # the linear model's 'rotation' (no axial motion) has no modal-rail counterpart: refused, not run rigid
    with pytest.raises(jc.ParameterError, match="'rotation'"):
        jc.make_plan(jc.replace(surface, {"model.rail_longitudinal": "rotation"}), 30.0, 0.05)


def test_surface_pass_moves_the_surface_and_changes_the_creep_force():
    """A short surface pass: finite, the axial modes move, and the tangential force differs from the
    rigid rail's by more than 1 % of its fluctuation."""
    surface = surface_system()
    plan, rec = _short_pass(surface)
    _, rigid = _short_pass(jc.replace(surface, {"model.rail_longitudinal": "rigid"}))
    q, q_rigid = np.asarray(rec.tangential_force), np.asarray(rigid.tangential_force)
    assert np.all(np.isfinite(q))
    assert np.max(np.abs(q - q_rigid)) > 0.01 * np.ptp(q_rigid)
    assert plan.rail_longitudinal == "surface"


def test_surface_harmonics_agree_with_the_linear_model():
    """The head term in the time domain against the linear model with model.rail_longitudinal = "surface",
    three frequencies (small sizes). The time domain's wheel moves: the rail's rotation field under the load
    (odd, zero on it, with a slope) slips the surface at V dh psi/dx, a first-order term in V that the
    stationary receptances leave out. Against the linear model to first order in V
    (validate.convected_response): P1, Q1, Omega1, W1 within 1.5 % and 1 deg (measured <= 1.02 %, 0.67 deg);
    against the stationary linear model the difference is that term (Q1 up to 4 %, W1 up to 9 % / 7 deg
    here), larger than the residual by a factor above 3."""
    v = va.validation_table(surface_system(), 30.0, [300.0, 800.0, 1500.0], margin=5.0, settle_time=0.03)
    worst_stationary = 0.0
    for key in v.sim:
        assert np.max(np.abs(np.abs(v.convected[key]) - 1)) < 0.015, key
        assert np.max(np.abs(np.degrees(np.angle(v.convected[key])))) < 1.0, key
        worst_stationary = max(worst_stationary, np.max(np.abs(v.magnitude_error[key])))
    assert worst_stationary > 3 * max(np.max(np.abs(np.abs(v.convected[k]) - 1)) for k in v.sim)
    assert np.all(np.abs(v.linear["q1"]) > 1.0)  # N, for the 0.1 um ripple


@pytest.mark.slow
@pytest.mark.parametrize("beam", ["euler", "timoshenko"])
def test_surface_full_table_300_to_1500_hz(beam):
    """300-1500 Hz against the linear model to first order in V: within 3 % and 3 deg."""
    v = va.validation_table(surface_system(beam), 30.0, np.arange(300.0, 1501.0, 100.0))
    for key in v.sim:
        assert np.max(np.abs(np.abs(v.convected[key]) - 1)) < 0.03, key
        assert np.max(np.abs(np.degrees(np.angle(v.convected[key])))) < 3.0, key


def test_modal_surface_receptance_refuses_bad_input():
    track = surface_system().track
    tm, _ = modal(track, 12.0)
    with pytest.raises(ValueError, match="omega"):
        rs.modal_surface_receptance(track, tm, 12.0, -1.0, 6.0, 6.0)
    with pytest.raises(ValueError, match="x_force = 13"):
        rs.modal_surface_receptance(track, tm, 12.0, 100.0, 6.0, 13.0)
    with pytest.raises(ValueError, match="x_response"):
        rs.modal_surface_receptance(track, tm, 12.0, 100.0, np.nan, 6.0)
    with pytest.raises(ValueError, match="no axial modes"):
        rs.modal_surface_receptance(track, trk.modal_track(track, 12.0, 8), 12.0, 100.0, 6.0, 6.0)


def test_energy_with_the_axial_modes_undamped_contact_free():
    """As the vertical energy test of the integrator: no dampers, the wheel clear of the rail (no contact
    force, so no tangential force), the track released from a random deflection of its normal modes below
    2 kHz, axial modes included: the energy of mechanical_energy (which now counts the axial modes) changes
    as RK4's amplification predicts, to 1e-9 of it."""
    from test_timedomain_integrate import _rk4_gain

    s = jc.replace(
        surface_system("euler"),
        {"track.pad_damping": 0.0, "track.ballast_damping": 0.0, "track.pad_longitudinal_damping": 0.0},
    )
    plan = jc.make_plan(s, 30.0, 0.3, margin=3.0, chunk=50)
    profile = jnp.zeros(2 * plan.n_steps + 1)
    tm = trk.modal_track(s.track, plan.length, plan.n_modes, longitudinal=True)
    mass, stiff, _ = (np.asarray(a) for a in trk.dense_matrices(tm))
    lam, vec = np.linalg.eigh(stiff / np.sqrt(np.outer(mass, mass)))
    amp = 1e-4 * np.random.default_rng(1).normal(size=lam.size) * (np.sqrt(lam) < 2 * np.pi * 2000)
    q0 = (vec @ amp) / np.sqrt(mass)
    n = plan.n_modes
    state0 = jc.timedomain.initial_state(s, plan, profile)
    state0 = state0._replace(
        w=jnp.asarray(q0[:n]),
        z=jnp.asarray(q0[n : q0.size - n]),
        u=jnp.asarray(q0[q0.size - n :]),
        ur=jnp.zeros(()),
        zw=jnp.asarray(-0.2),
    )
    assert float(jnp.max(jnp.abs(state0.u))) > 0
    final, rec = jc.timedomain.run_from(s, plan, profile, state0)
    assert float(jnp.max(rec.normal_force)) == 0.0
    wheel = lambda st: 0.5 * 350.0 * st.zwd**2 - 50e3 * st.zw  # noqa: E731
    e0 = float(jc.timedomain.mechanical_energy(s, plan, state0) - wheel(state0))
    e1 = float(jc.timedomain.mechanical_energy(s, plan, final) - wheel(final))
    predicted = np.sum(0.5 * lam * amp**2 * _rk4_gain(np.sqrt(lam) * plan.dt) ** (2 * plan.n_steps))
    assert e0 == pytest.approx(np.sum(0.5 * lam * amp**2), rel=1e-12)
    assert abs(e1 - predicted) < 1e-9 * e0
