"""model.rail_longitudinal: the running surface's longitudinal motion in the coupled solve, for one wheel
(jaxcorr.coupling.response) and for wheels on one rail (jaxcorr.bogie.bogie_response)."""

import jax
import jax.numpy as jnp
import numpy as np
import pytest

import jaxcorr as jc
from jaxcorr import contact, solve, track_matrix
from jaxcorr.coupling import linearised

SPEEDS = np.array([30.0, 55.6])
WAVES = np.array([0.035, 0.05, 0.08])


def _surface(system):
    return jc.replace(system, {"model.rail_longitudinal": "surface"})


def _w1(system):
    return np.asarray(jc.response(system, SPEEDS[:, None], WAVES[None, :]).w1)


def test_default_is_rigid_and_the_euler_tail_has_no_longitudinal_motion():
    """Every preset keeps today's rigid rail by default; on the Euler tail of Afferrante & Ciavarella
    (2009), which has no cross-section, the surface option solves the same equations with a zero
    longitudinal block: the same W1 to round-off."""
    for name in jc.list_presets():
        assert jc.load_preset(name).model.rail_longitudinal == "rigid"
    paper = jc.load_preset("afferrante2009")
    np.testing.assert_allclose(_w1(_surface(paper)), _w1(paper), rtol=1e-13)


def test_one_wheel_solves_with_the_surface_receptance_at_its_contact():
    """On the X2 track the surface option is the solve with `jc.surface_receptance` at the wheel's
    position in the bay (built here from the public function), and it changes W1."""
    system = _surface(jc.replace(jc.load_preset("x2_uic60"), {"track.position": 0.15}))
    v, lam = SPEEDS[:, None], WAVES[None, :]
    x = linearised(system, v, lam)
    p = system.track.position
    h = np.asarray(jc.surface_receptance(system.track, np.asarray(x.omega), p, p))  # (..., 2, 2)
    c = x.coefficients
    each = lambda a: None if a is None else jnp.asarray(a)[..., None]
    ref = solve.solve_contacts(
        jnp.asarray(h),
        each(system.ripple.amplitude + 0 * v * lam),
        each(jc.wheel_receptance(system.wheel, x.omega)),
        x.k_hertz,
        contact.Coefficients(*(each(a) for a in (c.q_p, c.q_omega, c.w_p, c.w_omega))),
        each(x.rotation),
        lag=each(x.lag),
        omega=x.omega,
        radius=system.wheel.radius,
    )
    got = jc.response(system, v, lam)
    np.testing.assert_allclose(np.asarray(got.w1), np.asarray(ref.w1)[..., 0], rtol=1e-12)
    rigid = _w1(jc.replace(system, {"model.rail_longitudinal": "rigid"}))
    assert np.max(np.abs(np.asarray(got.w1) - rigid) / np.abs(rigid)) > 1e-3


def test_bogie_couples_the_wheels_through_the_rail_slope():
    """Two wheelsets on the X2 track: the surface option's 4 x 4 track matrix from the public surface
    receptance between the two contacts, and a response that differs from the rigid rail's."""
    system = _surface(jc.load_preset("x2_uic60"))
    spacings = (0.0, 2.9)
    b = jc.bogie_response(system, 55.6, WAVES, spacings)
    assert np.all(np.isfinite(np.asarray(b.w1)))
    x = np.asarray(system.track.position) - np.asarray(spacings)
    omega = 2 * np.pi * 55.6 / WAVES
    blocks = np.asarray(jc.surface_receptance(system.track, omega[:, None, None], x[:, None], x[None, :]))
    h = np.asarray(track_matrix.surface_contact_matrix(system.track, omega, spacings))
    tiny = 1e-13 * np.max(np.abs(blocks))  # a wheel's own cross terms above a sleeper: zero to round-off
    np.testing.assert_allclose(h[:, 0::2, 0::2], blocks[..., 0, 0], rtol=1e-12, atol=tiny)
    np.testing.assert_allclose(h[:, 1::2, 0::2], blocks[..., 1, 0], rtol=1e-12, atol=tiny)
    np.testing.assert_allclose(h[:, 0::2, 1::2], blocks[..., 0, 1], rtol=1e-12, atol=tiny)
    # the slope at one wheel under the other wheel's load (zero for a wheel's own point above a sleeper)
    assert np.min(np.abs(blocks[:, 0, 1, 1, 0])) > 0
    rigid = jc.bogie_response(jc.replace(system, {"model.rail_longitudinal": "rigid"}), 55.6, WAVES, spacings)
    assert np.max(np.abs(np.asarray(b.w1_rail) - np.asarray(rigid.w1_rail))) > 1e-3 * np.max(
        np.abs(np.asarray(rigid.w1_rail))
    )


@pytest.mark.parametrize("path", ["rail.head_height", "track.pad_longitudinal_stiffness"])
def test_gradient_in_the_new_parameters_equals_central_differences(path):
    system = _surface(jc.replace(jc.load_preset("x2_uic60"), {"track.position": 0.15}))

    def f(s):
        return jnp.real(jc.response(s, 55.6, 0.05).w1)

    g = jc.get(jax.grad(f)(system), path)
    x0 = float(jc.get(system, path))
    h = 1e-4 * x0
    fd = (float(f(jc.replace(system, {path: x0 + h}))) - float(f(jc.replace(system, {path: x0 - h})))) / (
        2 * h
    )
    assert abs(fd) > 0
    assert float(g) == pytest.approx(fd, rel=1e-5)


def test_a_map_with_the_surface_term_is_finite():
    system = _surface(jc.load_preset("x2_uic60"))
    m = jc.growth_map(system, np.linspace(40.0, 60.0, 3), np.linspace(0.03, 0.08, 11))
    assert np.all(np.isfinite(np.asarray(m.re_w1)))
    assert np.all(np.isfinite(np.asarray(m.dominant_wavelength)))


def test_the_map_table_of_the_surface_receptance_interpolates_it():
    """A large map on a discrete track interpolates the 2 x 2 surface receptance at the wheel from a
    log-frequency Hermite table (as the vertical one): against the exact point surface receptance between
    the nodes, 300-2000 Hz on the X2 track 0.15 m into the bay."""
    from jaxcorr.receptances import grid_table
    from jaxcorr.receptances.surface import point_matrix, surface_point, surface_receptance
    from jaxcorr.receptances.tabulate import hermite_interpolate

    track = jc.replace(jc.load_preset("x2_uic60"), {"track.position": 0.15}).track
    w0, w1 = 2 * np.pi * 300.0, 2 * np.pi * 2000.0
    table = jax.jit(lambda t: grid_table(t, w0, w1, surface=True))(track)
    omega = jnp.asarray(np.exp(np.random.default_rng(3).uniform(np.log(w0), np.log(w1), 200)))
    got = np.asarray(point_matrix(jax.jit(hermite_interpolate)(table, omega)))
    exact = np.asarray(jax.jit(surface_point)(track, omega))
    # the point's own lattice sums (reciprocity, no bay offset) against the general two-point ones
    general = np.asarray(surface_receptance(track, omega, 0.15, 0.15))
    np.testing.assert_allclose(exact, general, rtol=1e-11, atol=1e-11 * np.abs(general).max())
    assert got.shape == (200, 2, 2)
    for a in range(2):
        for b in range(2):
            scale = np.max(np.abs(exact[:, a, b]))
            assert np.max(np.abs(got[:, a, b] - exact[:, a, b])) < 1e-6 * scale


def test_rotation_holds_the_rails_axial_motion_at_zero():
    """model.rail_longitudinal = rotation: the surface receptance without the axial bar (u = 0, u_s = h
    psi), the track of Johansson & Nielsen (2007) whose longitudinal displacements are held; between the
    rigid rail and the full surface term."""
    from jaxcorr.receptances.rail_discrete_section import axial_cross

    system = jc.replace(jc.load_preset("x2_uic60"), {"model.rail_longitudinal": "rotation"})
    spacings = (0.0, 2.9)
    omega = 2 * np.pi * 55.6 / WAVES
    full = np.asarray(track_matrix.surface_contact_matrix(system.track, omega, spacings))
    held = np.asarray(track_matrix.contact_matrix(system, omega, spacings))
    x = np.asarray(track_matrix.contact_positions(system.track, spacings))
    bar = np.asarray(axial_cross(system.track, omega[:, None, None], x[:, None], x[None, :]))
    np.testing.assert_allclose(held[:, 1::2, 1::2], full[:, 1::2, 1::2] - bar, rtol=1e-12, atol=1e-25)
    np.testing.assert_array_equal(held[:, 0::2, :], full[:, 0::2, :])
    np.testing.assert_array_equal(held[:, 1::2, 0::2], full[:, 1::2, 0::2])
    w = {
        o: np.asarray(
            jc.bogie_response(
                jc.replace(system, {"model.rail_longitudinal": o}), 55.6, WAVES, spacings
            ).w1_rail
        )
        for o in ("rigid", "surface", "rotation")
    }
    assert np.max(np.abs(w["rotation"] - w["surface"])) > 1e-3 * np.max(np.abs(w["rigid"]))
    assert np.max(np.abs(w["rotation"] - w["rigid"])) > 1e-3 * np.max(np.abs(w["rigid"]))
    # without a head height the rotation moves no surface: the rigid rail's W1
    flat = jc.replace(system, {"rail.head_height": 0.0})
    np.testing.assert_allclose(
        np.asarray(jc.bogie_response(flat, 55.6, WAVES, spacings).w1_rail), w["rigid"], rtol=1e-10
    )


def test_rotation_maps_interpolate_the_surface_receptance_without_its_axial_bar():
    """A large map with `rotation` tabulates the point surface receptance without the axial bar: the
    table's W1 matches the exact W1 at the same points, and the table differs from the `surface` one
    only in H_ll (the bar)."""
    from jaxcorr._worst import grid_receptance_table
    from jaxcorr.receptances.surface import surface_matrix, surface_point_parts

    system = jc.replace(
        jc.load_preset("x2_uic60"), {"model.rail_longitudinal": "rotation", "track.position": 0.15}
    )
    speeds, waves = np.linspace(30.0, 70.0, 64), np.linspace(0.02, 0.2, 512)
    table = grid_receptance_table(system, speeds, waves)
    full = grid_receptance_table(jc.replace(system, {"model.rail_longitudinal": "surface"}), speeds, waves)
    assert isinstance(table[1], tuple) and len(table[1]) == 3
    np.testing.assert_array_equal(table[1][0], full[1][0])
    np.testing.assert_array_equal(table[1][1], full[1][1])
    assert np.max(np.abs(table[1][2] - full[1][2])) > 1e-3 * np.max(np.abs(full[1][2]))
    omega = jnp.asarray(np.exp(table[0][::512]))
    parts = surface_point_parts(system.track, omega, axial=False)
    general = surface_matrix(system.track, omega, 0.15, 0.15, axial=False)
    for got, (a, b) in zip(parts, ((0, 0), (0, 1), (1, 1)), strict=True):
        np.testing.assert_allclose(
            got, general[:, a, b], rtol=1e-10, atol=1e-11 * np.abs(general[:, a, b]).max()
        )
    v, lam = jnp.asarray([35.0, 55.6, 68.0]), jnp.asarray([0.031, 0.05, 0.11])
    tabled = jc.response(system, v, lam, table=table).w1
    exact = jc.response(system, v, lam).w1
    np.testing.assert_allclose(tabled, exact, rtol=1e-6)
