"""Falling friction law (Polach 2005, "Creep forces in simulations of traction vehicles running on
adhesion limit", Wear 258) as a factor on the creep law: the factor, its slope, the linearised
coefficients against automatic differentiation of the full law, and the unchanged defaults."""

import math

import jax
import jax.numpy as jnp
import numpy as np
import pytest

import jaxcorr as jc
from jaxcorr import contact, coupling, friction
from jaxcorr.timedomain import wheels

A, B = 0.35, 2.5  # s/m


@pytest.fixture(scope="module")
def base():
    return jc.load_preset("afferrante2009")


@pytest.fixture(scope="module")
def falling(base):
    return jc.replace(
        base,
        {"model.friction_law": "polach", "contact.friction_limit_ratio": A, "contact.friction_decay": B},
    )


def test_factor_is_polachs_law(falling):
    w = np.array([0.0, 0.01, 0.3, 2.0, 40.0, -0.3])
    expected = np.array([(1 - A) * math.exp(-B * abs(x)) + A for x in w])
    np.testing.assert_allclose(np.asarray(friction.factor(falling, w)), expected, rtol=1e-14)
    slope = jax.vmap(jax.grad(lambda x: friction.factor(falling, x)))(jnp.asarray(w[1:]))
    np.testing.assert_allclose(
        np.asarray(friction.factor_slope(falling, w[1:])), np.asarray(slope), rtol=1e-12
    )


def test_crc_form_is_the_same_law(falling):
    """The falling branch a - b (1 - exp(-c w)) of the Australian Rail CRC Project #82 report equals
    mu0 P phi(w) with a = mu0 P, b = (1 - A) mu0 P, c = B."""
    mu_p = 0.4 * 50e3
    w = np.linspace(0.0, 5.0, 11)
    crc = mu_p - (1 - A) * mu_p * (1 - np.exp(-B * w))
    np.testing.assert_allclose(mu_p * np.asarray(friction.factor(falling, w)), crc, rtol=1e-14)


def test_constant_law_changes_nothing(base):
    """The default law is phi = 1: W1 bit-for-bit the same whatever its coefficients; Polach with A = 1
    (no fall) is the same law."""
    speeds, lam = jnp.array([20.0, 40.0]), jnp.array([0.03, 0.06, 0.1])
    ref = coupling.transfer(base, speeds[:, None], lam[None, :]).w1
    other = jc.replace(base, {"contact.friction_limit_ratio": 0.2, "contact.friction_decay": 7.0})
    np.testing.assert_array_equal(np.asarray(coupling.transfer(other, speeds[:, None], lam[None, :]).w1), ref)
    flat = jc.replace(base, {"model.friction_law": "polach", "contact.friction_limit_ratio": 1.0})
    np.testing.assert_allclose(
        np.asarray(coupling.transfer(flat, speeds[:, None], lam[None, :]).w1), np.asarray(ref), rtol=1e-13
    )


def test_linearised_coefficients_match_autodiff_of_the_full_law(falling):
    """Q(P, Omega) = phi(V eps) Q_c(P, Omega) and W = V eps Q differentiated by jax: the closed forms of
    friction.adjust at the steady state (eqs 16-19 of Afferrante & Ciavarella 2009 plus the friction
    term)."""
    speed = 27.0
    r = falling.wheel.radius

    def q(p, om):
        eps = 1 - om * r / speed
        return friction.factor(falling, speed * eps) * contact.creep_force(falling, p, om, speed)

    def w(p, om):
        return speed * (1 - om * r / speed) * q(p, om)

    p0, om0 = falling.contact.normal_load, contact.steady_angular_speed(falling, speed)
    c = friction.steady_coefficients(falling, speed)
    np.testing.assert_allclose(float(c.q_p), float(jax.grad(q, 0)(p0, om0)), rtol=1e-10)
    np.testing.assert_allclose(float(c.q_omega), float(jax.grad(q, 1)(p0, om0)), rtol=1e-10)
    np.testing.assert_allclose(float(c.w_p), float(jax.grad(w, 0)(p0, om0)), rtol=1e-10)
    np.testing.assert_allclose(float(c.w_omega), float(jax.grad(w, 1)(p0, om0)), rtol=1e-10)
    np.testing.assert_allclose(float(friction.mean_force(falling, speed)), float(q(p0, om0)), rtol=1e-12)


def test_falling_friction_makes_the_creep_slope_positive_near_saturation(falling):
    """Q_Omega < 0 (a rising creep curve) at a moderate tractive ratio; the falling term wins as the
    creep curve flattens towards saturation (tau -> 1) and Q_Omega > 0 (a falling creep curve)."""
    low = friction.steady_coefficients(jc.replace(falling, {"contact.tractive_ratio": 0.3}), 20.0)
    high = friction.steady_coefficients(jc.replace(falling, {"contact.tractive_ratio": 0.999}), 20.0)
    assert float(low.q_omega) < 0 < float(high.q_omega)
    constant = contact.zeroth_order(
        jc.replace(falling, {"contact.tractive_ratio": 0.999, "model.friction_law": "constant"}), 20.0
    )
    assert float(constant.q_omega) < 0


def test_time_domain_mean_torque_keeps_the_mean_creepage(falling):
    speed = 25.0
    q0 = float(wheels.mean_tangential_force(falling, speed))
    eps0 = float(contact.geometry(falling).eps0)
    c = falling.contact
    expected = c.tractive_ratio * c.friction * c.normal_load * ((1 - A) * math.exp(-B * speed * eps0) + A)
    np.testing.assert_allclose(q0, expected, rtol=1e-13)
    assert float(wheels.mean_tangential_force(falling)) == pytest.approx(
        c.tractive_ratio * c.friction * c.normal_load
    )


@pytest.mark.parametrize(
    "path, value",
    [
        ("contact.friction_limit_ratio", 0.0),
        ("contact.friction_limit_ratio", 1.5),
        ("contact.friction_decay", -1.0),
        ("model.friction_law", "stribeck"),
    ],
)
def test_bad_friction_parameters_are_refused(base, path, value):
    with pytest.raises(ValueError, match=path.replace(".", r"\.")):
        jc.replace(base, {path: value})
