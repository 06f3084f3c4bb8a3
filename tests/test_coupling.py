import jax
import jax.numpy as jnp
import numpy as np
import pytest

import jaxcorr as jc
from jaxcorr import contact, coupling


@pytest.fixture
def system():
    return jc.load_preset("afferrante2009")


V = np.array([[12.0], [30.0], [55.0]])
LAM = np.array([[0.02, 0.045, 0.08, 0.15]])


def _parts(s):
    c = contact.coefficients(s, V, LAM)
    r = jc.response(s, V, LAM)
    return c, r


def test_eq31_normal_load(system):
    g = contact.geometry(system)
    w = 2 * np.pi * V / LAM
    h = jc.receptance(system.track, w) - 1 / (350.0 * w**2) + 1 / g.k_hertz
    np.testing.assert_allclose(np.asarray(jc.response(system, V, LAM).p1), 50e-6 / np.asarray(h), rtol=1e-14)


def test_first_order_equations_hold(system):
    """eq 6 (Q1 = Q_P P1 + Q_Omega Omega1, W1 = W_P P1 + W_Omega Omega1) and eq 25 (i w I Omega1 = Q1 R)."""
    s = jc.replace(system, {"model.lag": "none"})
    c, r = _parts(s)
    np.testing.assert_allclose(r.q1, c.q_p * r.p1 + c.q_omega * r.omega1, rtol=1e-12)
    np.testing.assert_allclose(r.w1, c.w_p * r.p1 + c.w_omega * r.omega1, rtol=1e-12)
    np.testing.assert_allclose(1j * r.omega * 27.77 * r.omega1, r.q1 * 0.46, rtol=1e-12)


def test_infinite_inertia_is_constant_creepage_exactly(system):
    s = jc.replace(system, {"wheel.inertia": float("inf"), "model.lag": "none"})
    c, r = _parts(s)
    # omega1 is exactly 0; W1 and Q1 are the constant-creepage products to the rounding of one product
    # (recent XLA contracts multiply-adds per program, so the chain and the product may differ by an ulp)
    tight = {"rtol": 4 * np.finfo(float).eps, "atol": 0}
    np.testing.assert_allclose(np.asarray(r.w1), np.asarray(c.w_p * r.p1), **tight)
    np.testing.assert_array_equal(np.asarray(r.omega1), 0.0)
    np.testing.assert_allclose(np.asarray(r.q1), np.asarray(c.q_p * r.p1), **tight)


def test_zero_inertia_is_constant_tangential_force_exactly(system):
    s = jc.replace(system, {"wheel.inertia": 0.0, "model.lag": "none"})
    c, r = _parts(s)
    np.testing.assert_allclose(
        np.asarray(r.w1), np.asarray((c.w_p - c.w_omega * c.q_p / c.q_omega) * r.p1), rtol=1e-13
    )
    assert np.max(np.abs(np.asarray(r.q1))) <= 1e-12 * np.max(np.abs(np.asarray(c.q_p * r.p1)))


def test_finite_inertia_tends_to_the_limits(system):
    base = jc.replace(system, {"model.lag": "none"})
    w_inf = jc.w1(jc.replace(base, {"wheel.inertia": float("inf")}), V, LAM)
    w_zero = jc.w1(jc.replace(base, {"wheel.inertia": 0.0}), V, LAM)
    np.testing.assert_allclose(jc.w1(jc.replace(base, {"wheel.inertia": 1e12}), V, LAM), w_inf, rtol=1e-6)
    np.testing.assert_allclose(jc.w1(jc.replace(base, {"wheel.inertia": 1e-12}), V, LAM), w_zero, rtol=1e-6)


def test_eq29_constant_force_at_zero_frequency(system):
    """I_w -> 0, zeta = 0: W1 = -2 mu eps0^2/eps_max (1 - eps0/(2 eps_max)) (1 + 2 beta) V P1 (eq 29)."""
    for tau in (0.1, 0.5, 0.9):
        s = jc.replace(system, {"wheel.inertia": 0.0, "model.lag": "none", "contact.tractive_ratio": tau})
        g = contact.geometry(s)
        u = g.eps0 / g.eps_max
        eq29 = -2 * 0.4 * g.eps0**2 / g.eps_max * (1 - u / 2) * (1 + 2 * contact.beta(u)) * 30.0
        steady = jc.replace(s, {"model.transient": False})
        r = jc.response(steady, 30.0, 0.05)
        assert complex(r.w1 / r.p1) == pytest.approx(complex(eq29), rel=1e-12)
        r = jc.response(s, 30.0, 1e4)  # transient model as zeta -> 0 (zeta ~ 5e-6)
        assert complex(r.w1 / r.p1) == pytest.approx(complex(eq29), rel=1e-4)


def test_lag_options(system):
    r_none = jc.response(jc.replace(system, {"model.lag": "none"}), V, LAM)
    phi = np.asarray(r_none.zeta) / 2 * (1 - 0.1 / 2)
    for lag, sign in (("paper", -1), ("trailing_edge", +1)):
        w = jc.w1(jc.replace(system, {"model.lag": lag}), V, LAM)
        np.testing.assert_allclose(np.asarray(w), np.asarray(r_none.w1) * np.exp(sign * 1j * phi), rtol=1e-13)
    # full stick lag zeta/2, full sliding zeta/4
    assert float(coupling.lag_phase(2.0, 0.0)) == 1.0 and float(coupling.lag_phase(2.0, 1.0)) == 0.5


def test_inertia_gradient_finite_at_limits(system):
    def f(iw):
        return jnp.real(jc.w1(jc.replace(system, {"wheel.inertia": iw}), 30.0, 0.05))

    g_inf = jax.grad(f)(jnp.inf)
    g_zero = jax.grad(f)(0.0)
    assert float(g_inf) == 0.0
    h = 1e-6
    assert float(g_zero) == pytest.approx(float((f(h) - f(0.0)) / h), rel=1e-4)
