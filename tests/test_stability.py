"""Stability of the wheel's rotational loop (Müller 1999, "A linear wheel-track model to predict
instability and short pitch corrugation", J. Sound Vib. 227): the roots against independent
constructions, the Nyquist count against the roots, the margin's gradient against central differences,
and the map."""

import dataclasses

import jax
import numpy as np
import pytest

import jaxcorr as jc
from jaxcorr import contact, friction, stability

K_T = 4.0e6  # N m/rad
I_W = 27.77


def _system(tau=0.99, transient=False, **extra):
    s = jc.load_preset("grassie_br_concrete")
    updates = {
        "model.friction_law": "polach",
        "contact.friction_decay": 3.0,
        "model.transient": transient,
        "contact.tractive_ratio": tau,
        "model.wheel_rotation": "torsion",
        "wheel.axle_torsional_stiffness": K_T,
        "wheel.axle_torsional_damping": 2 * 0.02 * np.sqrt(K_T * I_W),
    }
    updates.update(extra)
    return jc.replace(s, updates)


def _q_omega_autodiff(system, speed):
    """dQ/dOmega of phi(V eps) Q_c(P0, Omega) at the steady state, by jax (independent of the closed forms)."""
    r = system.wheel.radius

    def q(om):
        return friction.factor(system, speed * (1 - om * r / speed)) * contact.creep_force(
            system, system.contact.normal_load, om, speed
        )

    return float(jax.grad(q)(contact.steady_angular_speed(system, speed)))


@pytest.mark.parametrize("tau, speed", [(0.5, 20.0), (0.99, 30.0), (0.999, 10.0)])
def test_rigid_wheel_root_is_r_q_omega_over_inertia(tau, speed):
    s = _system(tau, **{"model.wheel_rotation": "rigid"})
    r = stability.roots(s, speed)
    expected = float(s.wheel.radius) * _q_omega_autodiff(s, speed) / I_W
    np.testing.assert_allclose(float(r.growth_rate), expected, rtol=1e-12)
    assert float(r.frequency_hz) == 0.0
    assert stability.nyquist_count(s, speed) == int(expected > 0)


@pytest.mark.parametrize("speed", [10.0, 15.0, 30.0])
def test_speed_controlled_torsion_roots_match_the_quadratic(speed):
    s = _system()
    d = float(s.wheel.radius) * _q_omega_autodiff(s, speed)
    c = float(s.wheel.axle_torsional_damping)
    expected = np.roots([I_W, c - d, K_T])
    got = np.asarray(stability.roots(s, speed).roots)
    np.testing.assert_allclose(np.sort_complex(got), np.sort_complex(expected), rtol=1e-12)


def test_wheelset_with_drive_inertia_matches_angle_coordinates():
    """Roots of the (speed, twist) matrix against the second-order system M theta'' + C theta' + K theta
    = 0 on the three angles (two wheels, the drive), whose extra zero root is the free angle."""
    i_d = 80.0
    s = _system(**{"wheel.drive_inertia": i_d})
    speed = 30.0
    d = float(s.wheel.radius) * _q_omega_autodiff(s, speed)
    c = float(s.wheel.axle_torsional_damping)
    pattern = np.array([[1.0, 0.0, -1.0], [0.0, 1.0, -1.0], [-1.0, -1.0, 2.0]])
    m = np.diag([I_W, I_W, i_d])
    damp = c * pattern - np.diag([d, d, 0.0])
    big = np.block(
        [[np.zeros((3, 3)), np.eye(3)], [-np.linalg.solve(m, K_T * pattern), -np.linalg.solve(m, damp)]]
    )
    ref = np.linalg.eigvals(big)
    ref = np.delete(ref, np.argmin(np.abs(ref)))
    got = np.asarray(stability.roots(s, speed).roots)
    np.testing.assert_allclose(np.sort_complex(got), np.sort_complex(ref), rtol=1e-9, atol=1e-9)
    # the rigid rotation of the wheelset diverges, near 2 d / (2 I_w + I_d) on stiff shafts
    real = got[np.abs(got.imag) < 1e-9].real
    assert real.size == 1 and abs(real[0] / (2 * d / (2 * I_W + i_d)) - 1) < 0.02
    assert stability.nyquist_count(s, speed) == int(np.sum(got.real > 0))


def test_constant_friction_is_always_stable():
    """With constant friction the creep curve only rises (Q_Omega < 0): every root decays, on every
    preset, rigid or on an elastic axle with a drive inertia, up to tau -> 1."""
    speeds, taus = np.array([5.0, 30.0, 80.0]), np.array([0.0, 0.5, 0.999])
    cases = [
        (
            name,
            {
                "model.wheel_rotation": "torsion",
                "wheel.axle_torsional_stiffness": K_T,
                "wheel.drive_inertia": 50.0,
            },
        )
        for name in jc.list_presets()
    ]
    cases += [
        ("afferrante2009", {}),
        ("afferrante2009", {"model.wheel_rotation": "torsion", "wheel.axle_torsional_stiffness": K_T}),
    ]
    for name, extra in cases:
        m = stability.stability_map(jc.replace(jc.load_preset(name), extra), speeds, taus)
        assert np.all(np.asarray(m.margin) > 0), (name, extra)


@pytest.mark.parametrize("tau, speed", [(0.9, 30.0), (0.99, 10.0), (0.99, 30.0), (0.999, 60.0)])
def test_nyquist_count_matches_the_roots(tau, speed):
    for transient in (False, True):
        s = _system(tau, transient)
        r = np.asarray(stability.roots(s, speed).roots)
        assert stability.nyquist_count(s, speed) == int(np.sum(r.real > 0)), (tau, speed, transient)


def test_transient_root_satisfies_its_own_characteristic_equation():
    """With Carter's Q^_Omega the least-stable root s* solves I s^2 + (c_t - R Q_Omega(Im s*)) s + k_t = 0."""
    s = _system(transient=True)
    speed = 20.0
    r = stability.roots(s, speed)
    star = complex(r.growth_rate + 2j * np.pi * r.frequency_hz)
    d = complex(stability.contact_damping(s, speed, star.imag))
    c = float(s.wheel.axle_torsional_damping)
    residual = I_W * star**2 + (c - d) * star + K_T
    assert abs(residual) < 1e-8 * K_T
    assert abs(d - complex(stability.contact_damping(_system(), speed))) > 0  # Carter does matter


GRADIENT_PATHS = (
    "contact.friction_decay",
    "contact.friction_limit_ratio",
    "contact.tractive_ratio",
    "contact.normal_load",
    "wheel.axle_torsional_damping",
    "wheel.axle_torsional_stiffness",
    "wheel.inertia",
    "wheel.drive_inertia",
)


def _richardson(f, x0, k, scale, rel=1e-3):
    """Central difference in x[k] with step h = rel * scale and Richardson extrapolation,
    (4 D(h/2) - D(h)) / 3: an O(h^4) error, with a step large enough to keep round-off small where the
    margin depends weakly on a parameter."""

    def central(h):
        e = np.zeros_like(x0)
        e[k] = h
        return (float(f(x0 + e)) - float(f(x0 - e))) / (2 * h)

    h = rel * scale
    return (4 * central(h / 2) - central(h)) / 3


@pytest.mark.parametrize(
    "transient, drive_inertia",
    [(False, 40.0), (True, 40.0), (True, float("inf"))],
)
def test_margin_gradient_matches_central_differences(transient, drive_inertia):
    """Every parameter of the loop at once. A light drive (40 kg m^2): the least-stable root is the
    wheelset's divergence; a speed-controlled one: the torsional mode (then I_d is not a leaf)."""
    s = _system(0.99, transient, **{"wheel.drive_inertia": drive_inertia})
    paths = GRADIENT_PATHS if np.isfinite(drive_inertia) else GRADIENT_PATHS[:-1]
    speed = 25.0
    x0 = np.array([float(jc.get(s, p)) for p in paths])

    @jax.jit
    def f(x):
        return stability.margin(jc.replace(s, dict(zip(paths, x, strict=True))), speed)

    g = np.asarray(jax.jit(jax.grad(f))(x0))
    for k, path in enumerate(paths):
        # near saturation the tractive ratio's scale is the distance 1 - tau to it
        scale = 1 - x0[k] if path == "contact.tractive_ratio" else x0[k]
        np.testing.assert_allclose(g[k], _richardson(f, x0, k, scale), rtol=1e-6, err_msg=path)
        assert g[k] != 0, path


def test_margin_gradient_in_speed():
    s = _system(0.99, False)
    g = float(jax.grad(lambda v: stability.margin(s, v))(20.0))
    h = 1e-4
    fd = (float(stability.margin(s, 20.0 + h)) - float(stability.margin(s, 20.0 - h))) / (2 * h)
    np.testing.assert_allclose(g, fd, rtol=1e-6)


def test_onset_is_where_the_margin_crosses_zero():
    s = _system()
    v = stability.onset(lambda x: stability.margin(s, x), 5.0, 40.0)
    assert abs(float(stability.margin(s, v))) < 1e-6
    assert float(stability.margin(s, 0.98 * v)) > 0 > float(stability.margin(s, 1.02 * v))
    # at onset the root is the undamped torsional mode
    np.testing.assert_allclose(
        float(stability.roots(s, v).frequency_hz), np.sqrt(K_T / I_W) / (2 * np.pi), rtol=1e-9
    )
    with pytest.raises(ValueError, match="does not change sign"):
        stability.onset(lambda x: stability.margin(s, x), 20.0, 40.0)


def test_stability_map_matches_the_points():
    s = _system()
    speeds, taus = np.array([10.0, 20.0, 40.0]), np.array([0.5, 0.99])
    m = stability.stability_map(s, speeds, taus)
    assert m.margin.shape == (2, 3) and m.frequency_hz.shape == (2, 3)
    for i, tau in enumerate(taus):
        for j, v in enumerate(speeds):
            t = dataclasses.replace(s, contact=dataclasses.replace(s.contact, tractive_ratio=tau))
            np.testing.assert_allclose(float(m.margin[i, j]), float(stability.margin(t, v)), rtol=1e-12)
    with pytest.raises(ValueError, match="tractive_ratios"):
        stability.stability_map(s, speeds, [1.0])
    with pytest.raises(ValueError, match="speeds"):
        stability.stability_map(s, [-1.0], taus)


def test_infinite_inertia_is_refused():
    with pytest.raises(ValueError, match="wheel.inertia"):
        stability.roots(jc.replace(_system(), {"wheel.inertia": float("inf")}), 20.0)


@pytest.mark.parametrize("tau", [0.0, 0.9999])
def test_margin_and_gradient_are_finite_at_the_edges(tau):
    """tau = 0 (no slip: w0 = 0, where |w| has its kink) and tau -> 1 (the creep law's slope -> 0)."""
    for law in ("constant", "polach"):
        s = _system(tau, True, **{"model.friction_law": law, "wheel.drive_inertia": 60.0})

        def f(b, t=tau, s=s):
            return stability.margin(
                jc.replace(s, {"contact.friction_decay": b, "contact.tractive_ratio": t}), 20.0
            )

        value, grad = jax.value_and_grad(f)(3.0)
        assert np.isfinite(float(value)) and np.isfinite(float(grad)), (law, tau)
        g_tau = jax.grad(lambda t, s=s: stability.margin(jc.replace(s, {"contact.tractive_ratio": t}), 20.0))(
            tau
        )
        assert np.isfinite(float(g_tau)), (law, tau)


def test_open_loop_of_the_speed_controlled_wheel():
    """L(i omega) = -d i omega / (k_t - I_w omega^2 + i omega c_t): at the torsional resonance it is
    -d / c_t, real, which reaches -1 exactly at the onset d = c_t."""
    s = _system()
    c = float(s.wheel.axle_torsional_damping)
    w0 = np.sqrt(K_T / I_W)
    for speed in (10.0, 20.0):
        d = float(s.wheel.radius) * _q_omega_autodiff(s, speed)
        np.testing.assert_allclose(complex(stability.open_loop(s, speed, w0)), -d / c, rtol=1e-9)
        om = np.array([0.3, 2.0]) * w0
        expected = -d * 1j * om / (K_T - I_W * om**2 + 1j * om * c)
        np.testing.assert_allclose(np.asarray(stability.open_loop(s, speed, om)), expected, rtol=1e-12)
    with pytest.raises(ValueError, match="drive_inertia"):
        stability.open_loop(jc.replace(s, {"wheel.drive_inertia": 50.0}), 20.0, w0)


def test_rotation_factor_limits_and_the_growth_chain():
    """The torsion model's g in the W1 chain (coupling.transfer): the closed form for a speed-controlled
    drive; a very stiff axle with a drive share J = I_d/2 is the rigid wheel of inertia I_w + J; and
    Omega1/P1 = Q_P g."""
    s = _system(0.3, False, **{"model.friction_law": "constant"})
    speed, lam = 30.0, np.array([0.05, 0.5, 1.0])
    omega = 2 * np.pi * speed / lam
    c0 = contact.zeroth_order(s, speed)
    q_om = float(c0.q_omega)
    r, c = float(s.wheel.radius), float(s.wheel.axle_torsional_damping)
    z = (I_W * (1j * omega) ** 2 + c * 1j * omega + K_T) / (r * 1j * omega)
    np.testing.assert_allclose(
        np.asarray(stability.rotation_factor(s, omega, q_om)), 1 / (z - q_om), rtol=1e-12
    )
    t = jc.coupling.transfer(s, speed, lam)
    np.testing.assert_allclose(np.asarray(t.omega1), float(c0.q_p) / (z - q_om), rtol=1e-12)
    stiff = jc.replace(s, {"wheel.axle_torsional_stiffness": 1e15, "wheel.drive_inertia": 40.0})
    rigid = jc.replace(s, {"model.wheel_rotation": "rigid", "wheel.inertia": I_W + 20.0})
    np.testing.assert_allclose(
        np.asarray(jc.coupling.transfer(stiff, speed, lam).w1),
        np.asarray(jc.coupling.transfer(rigid, speed, lam).w1),
        rtol=1e-7,
    )


def test_torsion_without_a_finite_stiffness_is_refused():
    s = jc.replace(jc.load_preset("afferrante2009"), {"model.wheel_rotation": "torsion"})
    with pytest.raises(ValueError, match="axle_torsional_stiffness"):
        stability.roots(s, 20.0)
    with pytest.raises(ValueError, match="axle_torsional_stiffness"):
        jc.w1(s, 20.0, 0.05)


def test_torsion_with_an_infinite_wheel_inertia_is_the_constant_creepage_limit():
    """I_w = inf on an elastic axle: the wheel keeps its speed, g = 0, W1 is that of the rigid wheel of
    infinite inertia (NaN before: inf / inf in the shaft impedance), and the gradient is finite."""
    s = jc.replace(_system(0.3, False), {"wheel.inertia": float("inf")})
    rigid = jc.replace(s, {"model.wheel_rotation": "rigid"})
    lam = np.array([0.03, 0.1, 0.6])
    np.testing.assert_array_equal(np.asarray(stability.rotation_factor(s, 2 * np.pi * 30 / lam, -5.0)), 0.0)
    np.testing.assert_allclose(
        np.asarray(jc.w1(s, 30.0, lam)), np.asarray(jc.w1(rigid, 30.0, lam)), rtol=1e-14
    )
    g = jax.grad(lambda s: jax.numpy.sum(jax.numpy.real(jc.w1(s, 30.0, lam))))(s)
    assert all(np.all(np.isfinite(x)) for x in jax.tree_util.tree_leaves(g))
    assert float(g.wheel.inertia) == 0.0
