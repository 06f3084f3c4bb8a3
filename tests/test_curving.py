"""Steady curving (jaxcorr.curving, jaxcorr.curving_cases): limits, closed forms of the linear theory
(Boocock 1969; Wickens 2003), an independent NumPy solve of the same balance in displacement form, the
symmetry of the two wheels, gradients against central differences, bad input, and the two field cases
(Wang, Lei, Zhao & Xu 2020, Shock and Vibration; Johansson & Nielsen 2007, Wear 262)."""

import math

import jax
import jax.numpy as jnp
import numpy as np
import pytest

from jaxcorr import curving as cv
from jaxcorr import curving_cases as cc

R, V = 350.0, 40.0 / 3.6
BOGIE = cv.BogieData(
    rolling_radius=0.42,
    half_gauge=0.75,
    conicity=0.1,
    flange_clearance=1.0,  # out of reach unless a test sets it
    half_wheelbase=1.25,
    yaw_stiffness=1.094e6,
    lateral_stiffness=1.094e6,
    f11=1.03e7,
    f22=8.5e6,
    wheelset_mass=1420.0,
    frame_mass=17440.0,
    tread_contact_angle=0.025,
    flange_contact_angle=0.35,
)


def numpy_balance(b, radius, a_nc, flange_y=None):
    """The same equilibrium written in displacements (stiffness form), solved by NumPy: unknowns
    (y_b, psi_b, y1, y2, psi1, psi2) and, with ``flange_y``, N with y1 = flange_y."""
    a, l0, r0, lam = b.half_wheelbase, b.half_gauge, b.rolling_radius, b.conicity
    ky, kp, f11, f22 = b.lateral_stiffness, b.yaw_stiffness, b.f11, b.f22
    k = 1.0 / radius
    sag = a**2 * k / 2
    n = 7
    m = np.zeros((n, n))
    rhs = np.zeros(n)
    x = (a, -a)
    for i in range(2):
        yi, pi = 2 + i, 4 + i
        # lateral: 2 f22 psi_i - ky (y_i - y_b - x_i psi_b - sag) - N delta_i0 + m_w a_nc = 0
        m[i, pi] += 2 * f22
        m[i, yi] -= ky
        m[i, 0] += ky
        m[i, 1] += ky * x[i]
        rhs[i] = -b.wheelset_mass * a_nc - ky * sag
        # yaw: 2 l0 f11 (l0 k - lam y_i / r0) - kp (psi_i - psi_b - x_i k) = 0
        m[2 + i, yi] -= 2 * l0 * f11 * lam / r0
        m[2 + i, pi] -= kp
        m[2 + i, 1] += kp
        rhs[2 + i] = -2 * l0**2 * f11 * k - kp * x[i] * k
        # frame: sum ky dy_i + m_f a_nc = 0 ; sum (kp dpsi_i + x_i ky dy_i) = 0
        m[4, yi] += ky
        m[4, 0] -= ky
        m[4, 1] -= ky * x[i]
        m[5, pi] += kp
        m[5, 1] -= kp
        m[5, yi] += x[i] * ky
        m[5, 0] -= x[i] * ky
        m[5, 1] -= x[i] ** 2 * ky
    rhs[4] = -b.frame_mass * a_nc + 2 * ky * sag
    rhs[5] = kp * (a * k - a * k) + sum(x[i] * ky * sag for i in range(2))
    m[0, 6] = -1.0
    if flange_y is None:
        m[6, 6] = 1.0
    else:
        m[6, 2] = 1.0
        rhs[6] = flange_y
    return np.linalg.solve(m, rhs)


def test_pure_rolling_offset_and_zero_longitudinal_creepage():
    y0 = cv.pure_rolling_offset(R, 0.42, 0.75, 0.1)
    assert float(y0) == pytest.approx(0.42 * 0.75 / (0.1 * R), rel=1e-15)
    xi, eta, phi, r = cv.wheelset_creepages(R, y0, 0.0, 0.42, 0.75, 0.1, 0.025, 0.025)
    np.testing.assert_allclose(np.asarray(xi), 0.0, atol=1e-18)
    np.testing.assert_allclose(np.asarray(r), [0.42 - 0.1 * float(y0), 0.42 + 0.1 * float(y0)], rtol=1e-15)
    # the rolling-radius difference is the one that makes the outer wheel cover (R + l0)/(R - l0) times
    # the distance of the inner one
    assert float(r[1] / r[0]) == pytest.approx((R + 0.75) / (R - 0.75), rel=2e-5)
    # wheelsets (almost) free to yaw settle on the pure-rolling line; the yaw stiffness 1e-3 N m/rad
    # moves them by k_psi/(2 l0^2 f11) ~ 1e-10 relative
    free = BOGIE._replace(yaw_stiffness=1e-3)
    s = cv.bogie_curving(free, R, 0.0)
    np.testing.assert_allclose(np.asarray(s.lateral_offset), float(y0), rtol=1e-9)
    np.testing.assert_allclose(np.asarray(s.angle_of_attack), 0.0, atol=1e-15)


def test_straight_track_limit():
    s = cv.bogie_curving(BOGIE, math.inf, 55.0)
    np.testing.assert_allclose(np.asarray(s.lateral_offset), 0.0, atol=1e-15)
    np.testing.assert_allclose(np.asarray(s.angle_of_attack), 0.0, atol=1e-15)
    assert float(s.flange_force) == 0.0 and float(s.flange_contact) == 0.0
    c = cv.bogie_creepages(BOGIE, math.inf, 55.0)
    np.testing.assert_allclose(np.asarray(c.longitudinal), 0.0, atol=1e-15)
    np.testing.assert_allclose(np.asarray(c.lateral), 0.0, atol=1e-15)
    np.testing.assert_allclose(np.asarray(c.spin), math.sin(0.025) / 0.42, rtol=1e-14)
    # a large radius approaches the straight track continuously
    far = cv.bogie_creepages(BOGIE, 1e12, 55.0)
    np.testing.assert_allclose(np.asarray(far.longitudinal), 0.0, atol=1e-9)
    np.testing.assert_allclose(np.asarray(far.lateral), 0.0, atol=1e-9)


def test_inner_and_outer_wheel_symmetry():
    y, psi = 0.004, 2e-3
    xi, eta, phi, r = (np.asarray(v) for v in cv.wheelset_creepages(R, y, psi, 0.42, 0.75, 0.1, 0.03, 0.03))
    assert xi[0] == -xi[1] and xi[1] == pytest.approx(0.75 / R - 0.1 * y / 0.42, rel=1e-14)
    assert eta[0] == eta[1] == pytest.approx(-psi * math.cos(0.03), rel=1e-15)
    # the wheelset's yaw rate V/R adds to the outer wheel's spin and takes from the inner one
    np.testing.assert_allclose(phi - np.sin(0.03) / r, [-math.cos(0.03) / R, math.cos(0.03) / R], rtol=1e-12)
    # on straight track the offset -y is the mirror image: the two wheels swap
    a = [np.asarray(v) for v in cv.wheelset_creepages(math.inf, y, 0.0, 0.42, 0.75, 0.1, 0.03, 0.03)]
    b = [np.asarray(v) for v in cv.wheelset_creepages(math.inf, -y, 0.0, 0.42, 0.75, 0.1, 0.03, 0.03)]
    for u, w in zip(a, b, strict=True):
        np.testing.assert_allclose(u, w[::-1], rtol=1e-15, atol=1e-18)


def test_rigid_bogie_closed_form():
    """Rigid bogie, no cant deficiency, within the clearance: both wheelsets at
    y = (r0/(lam R)) (l0 + a^2 f22/(l0 f11)) with angles of attack +-a/R (Wickens 2003)."""
    b = BOGIE._replace(yaw_stiffness=math.inf, lateral_stiffness=math.inf)
    s = cv.bogie_curving(b, R, 0.0)
    y = 0.42 / (0.1 * R) * (0.75 + 1.25**2 * b.f22 / (0.75 * b.f11))
    np.testing.assert_allclose(np.asarray(s.lateral_offset), [y, y], rtol=1e-12)
    np.testing.assert_allclose(np.asarray(s.angle_of_attack), [1.25 / R, -1.25 / R], rtol=1e-12)
    assert abs(float(s.frame_yaw)) < 1e-12


def test_cant_deficiency_closed_form_with_free_yaw():
    """No yaw stiffness (the limit k_psi -> 0; 1e-3 N m/rad changes the result by ~1e-10 relative): the
    wheelsets roll on the pure-rolling line and carry the unbalanced force by lateral creep alone,
    psi = -(m_w + m_f/2) a_nc / (2 f22)."""
    b = BOGIE._replace(yaw_stiffness=1e-3)
    s = cv.bogie_curving(b, R, V, 0.02)
    a_nc = V**2 / R * math.sqrt(1 - (0.02 / 1.5) ** 2) - 9.81 * 0.02 / 1.5
    assert float(cv.unbalanced_acceleration(V, R, 0.02)) == pytest.approx(a_nc, rel=1e-14)
    psi = -(1420.0 + 17440.0 / 2) * a_nc / (2 * b.f22)
    np.testing.assert_allclose(np.asarray(s.angle_of_attack), [psi, psi], rtol=1e-9)
    np.testing.assert_allclose(np.asarray(s.lateral_offset), 0.42 * 0.75 / (0.1 * R), rtol=1e-9)


@pytest.mark.parametrize("cant", [0.0, 0.0539, 0.1])
def test_against_numpy_balance(cant):
    a_nc = float(cv.unbalanced_acceleration(V, R, cant))
    ref = numpy_balance(BOGIE, R, a_nc)
    s = cv.bogie_curving(BOGIE, R, V, cant)
    got = np.r_[
        float(s.frame_offset), float(s.frame_yaw), np.asarray(s.lateral_offset), np.asarray(s.angle_of_attack)
    ]
    np.testing.assert_allclose(got, ref[:6], rtol=1e-10, atol=1e-15)
    # with the flange touching at 8 mm (below the free offset of the leading wheelset)
    b = BOGIE._replace(flange_clearance=0.008)
    ref = numpy_balance(b, R, a_nc, flange_y=0.008)
    s = cv.bogie_curving(b, R, V, cant)
    assert float(s.flange_contact) == 1.0 and float(s.lateral_offset[0]) == pytest.approx(0.008, rel=1e-13)
    got = np.r_[
        float(s.frame_offset), float(s.frame_yaw), np.asarray(s.lateral_offset), np.asarray(s.angle_of_attack)
    ]
    np.testing.assert_allclose(got, ref[:6], rtol=1e-10, atol=1e-15)
    assert float(s.flange_force) == pytest.approx(ref[6], rel=1e-10) and ref[6] > 0
    # the lateral forces of the whole bogie balance
    total = (
        2 * b.f22 * float(jnp.sum(s.angle_of_attack)) - float(s.flange_force) + (2 * 1420.0 + 17440.0) * a_nc
    )
    assert abs(total) < 1e-9 * float(s.flange_force)


def test_inner_flange_contact_at_cant_excess():
    """A canted straight track at rest: the bogie slides down the cant; with a tiny clearance the leading
    wheelset is held by its inner flange (negative flange force)."""
    b = BOGIE._replace(flange_clearance=1e-4, lateral_stiffness=math.inf)
    s = cv.bogie_curving(b, math.inf, 0.0, 0.15)
    assert float(s.flange_contact) == -1.0 and float(s.lateral_offset[0]) == pytest.approx(-1e-4, rel=1e-12)
    assert float(s.flange_force) < 0
    c = cv.bogie_creepages(b, math.inf, 0.0, 0.15)
    assert float(c.contact_angle[0, 0]) == 0.35 and float(c.contact_angle[0, 1]) == 0.025


@pytest.mark.parametrize("clearance", [1.0, 0.008])
def test_gradients_against_central_differences(clearance):
    b = BOGIE._replace(flange_clearance=clearance)
    weights = jnp.asarray(np.random.default_rng(3).normal(size=(3, 2, 2)))

    def f(x):
        radius, speed, cant, k_psi, lam = x
        c = cv.bogie_creepages(b._replace(yaw_stiffness=k_psi, conicity=lam), radius, speed, cant)
        return jnp.sum(weights[0] * c.longitudinal * 1e3 + weights[1] * c.lateral * 1e3 + weights[2] * c.spin)

    f = jax.jit(f)
    x0 = jnp.array([R, V, 0.03, 1.094e6, 0.1])
    g = np.asarray(jax.jit(jax.grad(f))(x0))
    for i in range(5):
        h = 1e-5 * float(x0[i])
        e = jnp.zeros(5).at[i].set(h)
        fd = (float(f(x0 + e)) - float(f(x0 - e))) / (2 * h)
        assert g[i] == pytest.approx(fd, rel=1e-6, abs=1e-10 * abs(float(f(x0)) / float(x0[i]))), i
    assert np.all(np.isfinite(g))
    # NaN-free at the rigid and the free ends of the suspension
    for k in (1e-3, math.inf):
        gk = jax.grad(lambda r: jnp.sum(cv.bogie_creepages(b._replace(yaw_stiffness=k), r, V).lateral))(R)
        assert np.isfinite(float(gk))


@pytest.mark.parametrize(
    "call, name",
    [
        (lambda: cv.pure_rolling_offset(0.0, 0.42, 0.75, 0.1), "radius"),
        (lambda: cv.pure_rolling_offset(R, 0.42, 0.75, -0.1), "conicity"),
        (lambda: cv.unbalanced_acceleration(-1.0, R), "speed"),
        (lambda: cv.unbalanced_acceleration(V, R, 1.6), "cant"),
        (lambda: cv.bogie_curving(BOGIE._replace(yaw_stiffness=0.0), R, V), "bogie.yaw_stiffness"),
        (lambda: cv.bogie_curving(BOGIE._replace(f22=float("nan")), R, V), "bogie.f22"),
        (lambda: cv.bogie_curving(BOGIE._replace(lateral_stiffness=0.0), R, V), "bogie.lateral_stiffness"),
        (lambda: cv.bogie_curving(BOGIE, -R, V), "radius"),
        (lambda: cv.wheelset_creepages(R, 0.0, 0.0, 0.0, 0.75, 0.1, 0.0, 0.0), "rolling_radius"),
    ],
)
def test_bad_input_is_refused_with_its_name_and_range(call, name):
    with pytest.raises(ValueError, match=rf"{name} = .* valid range"):
        call()


def test_creep_coefficients_are_kalkers_on_the_hertz_ellipse():
    import jaxcorr as jc
    from jaxcorr.contact import geometry
    from jaxcorr.creep.kalker import kalker_coefficients

    s = jc.load_preset("metro_cologne_egg")
    g = geometry(s)
    c11, c22, _, _ = kalker_coefficients(g.a0 / g.b, 0.3)
    f11, f22 = cv.creep_coefficients(s)
    assert float(f11) == pytest.approx(float(g.shear_modulus * g.a0 * g.b * c11), rel=1e-14)
    assert float(f22) == pytest.approx(float(g.shear_modulus * g.a0 * g.b * c22), rel=1e-14)


def test_metro_case():
    """Cologne Egg paper, Sec 5.2: the wheelset runs 9-10 mm off centre with its flange on the outer
    rail, the inner wheel's contact angle is near zero and the outer contact lies on the shoulder."""
    assert 0.009 <= float(cv.pure_rolling_offset(cc.METRO_RADIUS, 0.42, 0.75, 0.1)) <= 0.010
    assert float(cv.unbalanced_acceleration(cc.METRO_SPEED, cc.METRO_RADIUS, cc.METRO_CANT)) == pytest.approx(
        0.0, abs=2e-5
    )
    for rigid in (False, True):
        s = cv.bogie_curving(cc.metro_bogie(rigid), cc.METRO_RADIUS, cc.METRO_SPEED, cc.METRO_CANT)
        c = cc.metro_creepages(rigid)
        assert float(s.flange_contact) == 1.0 and float(s.lateral_offset[0]) == pytest.approx(0.010)
        assert float(c.contact_angle[0, 0]) < float(c.contact_angle[0, 1])
        assert float(c.spin[0, 1]) > 10 * float(c.spin[0, 0]) > 0
    steer, rigid = cc.metro_creepages(False), cc.metro_creepages(True)
    # the bogie that cannot steer runs its leading wheelset at an angle of attack above a/R
    assert abs(float(rigid.lateral[0, 0])) > 1.25 / cc.METRO_RADIUS * math.cos(0.025)
    assert abs(float(steer.lateral[0, 0])) < abs(float(rigid.lateral[0, 0]))


def test_x2_case_on_tangent_track():
    xi, eta, phi, r = cc.x2_creepages()
    np.testing.assert_allclose(np.asarray(xi), 0.0, atol=1e-18)
    np.testing.assert_allclose(np.asarray(eta), 0.0, atol=1e-18)
    np.testing.assert_allclose(np.asarray(r), 3.46 / (2 * math.pi), rtol=1e-15)
    np.testing.assert_allclose(np.asarray(phi), math.sin(math.atan(1 / 30)) * 2 * math.pi / 3.46, rtol=1e-14)


def test_metro_preset_p2_resonance_is_the_papers_35_hz():
    """Cologne Egg paper Sec 5.3: the basic frequency of the rail wear, 35.1 Hz, is the P2 resonance (the
    unsprung mass and the track on the resilient foundation). The contact force per unit roughness of one
    rigid wheel of the corrected preset (its added wheelset modes of Fig 16 removed: P2 is the resonance of
    the unsprung mass as a whole) peaks within 1 Hz of it."""
    import jaxcorr as jc
    from jaxcorr import bogie

    s = jc.load_preset(
        "metro_cologne_egg",
        {"wheel.modal_frequencies_hz": (), "wheel.modal_damping": (), "wheel.modal_masses": ()},
    )
    f = np.arange(20.0, 60.01, 0.25)
    m = np.abs(np.asarray(bogie.contact_force_matrix(s, 2 * np.pi * f, (0.0,)))[:, 0, 0])
    assert 0 < np.argmax(m) < f.size - 1
    assert abs(f[np.argmax(m)] - 35.1) < 1.0
