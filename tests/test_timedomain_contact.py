"""Nonlinear contact of the time-domain model: Hertz constant, series compliance, creep laws, and the
linearisation that must equal the frequency-domain coefficients."""

import jax
import numpy as np
import pytest

import jaxcorr as jc
from jaxcorr import contact as fd
from jaxcorr.timedomain import contact as tc

SYSTEM = jc.load_preset("grassie_br_concrete")


def test_hertz_constant_linearises_to_k_hertz():
    c_h, delta0 = tc.hertz_constant(SYSTEM)
    p = lambda d: tc.normal_force(c_h, d, 0.0)  # noqa: E731
    assert float(p(delta0)) == pytest.approx(50e3, rel=1e-12)
    assert float(jax.grad(p)(delta0)) == pytest.approx(float(fd.geometry(SYSTEM).k_hertz), rel=1e-12)


def test_series_compliance_solves_the_implicit_equation():
    c_h, delta0 = (float(a) for a in tc.hertz_constant(SYSTEM))
    for g in (0.0, 1e-11, 2e-10):
        for s in (1e-7, delta0, 5 * delta0):
            p = float(tc.normal_force(c_h, s, g))
            y = s - g * p
            assert p == pytest.approx(c_h * y**1.5, rel=1e-12)


def test_loss_of_contact_is_zero_force_with_finite_gradients():
    c_h, _ = tc.hertz_constant(SYSTEM)
    f = lambda s: tc.normal_force(c_h, s, 1e-11)  # noqa: E731
    assert float(f(-1e-6)) == 0.0 and float(jax.grad(f)(-1e-6)) == 0.0
    assert np.isfinite(float(jax.grad(f)(0.0))) and np.isfinite(float(jax.grad(f)(1e-12)))
    q = lambda p: tc.creep_force(SYSTEM, p, 1e-3)  # noqa: E731
    assert float(q(0.0)) == 0.0 and np.isfinite(float(jax.grad(q)(0.0)))


def test_carter_law_is_the_frequency_domain_creep_force_in_partial_slip():
    v = 30.0
    radius = float(SYSTEM.wheel.radius)
    g = fd.geometry(SYSTEM)
    for p in (2e4, 5e4, 9e4):
        for frac in (0.05, 0.3, 0.9):
            eps = frac * float(fd.max_creepage(SYSTEM, p, g.r_e, g.c00))
            omega = v * (1 - eps) / radius
            ref = float(fd.creep_force(SYSTEM, p, omega, v))
            assert float(tc.creep_force(SYSTEM, p, eps)) == pytest.approx(ref, rel=1e-12)


def test_saturation_and_symmetry():
    mu, p = float(SYSTEM.contact.friction), 5e4
    eps_max = float(fd.geometry(SYSTEM).eps_max)
    for law in ("carter", "johnson_vermeulen", "fastsim"):
        # FASTSIM in full slip: mu P up to the midpoint rule across the strips (0.08 % on 10 strips)
        rel = 1e-3 if law == "fastsim" else 1e-12
        assert float(tc.creep_force(SYSTEM, p, 3 * eps_max, law)) == pytest.approx(mu * p, rel=rel)
        assert float(tc.creep_force(SYSTEM, p, -0.4 * eps_max, law)) == pytest.approx(
            -float(tc.creep_force(SYSTEM, p, 0.4 * eps_max, law)), rel=1e-12
        )


def test_johnson_vermeulen_is_the_seed_formula_and_equals_carter_with_c00():
    """Australian Rail CRC report #82, "Vehicle-track modelling for rail corrugation initiation
    investigation": F = mu N (x - x^2/3 + x^3/27), x = f33 eps / (mu N), f33 = G a b C11 (its printed
    formula lacks the leading x; with it, F'(0) = f33, Kalker's linear law). With C11 = C00 it is the
    Carter law exactly, because 3 mu P / eps_max of eq 13 equals G a b C00."""
    g = fd.geometry(SYSTEM)
    mu = float(SYSTEM.contact.friction)
    for p in (3e4, 5e4):
        for eps in (1e-4, 1e-3, 2.5e-3):
            c = (3 * p * float(g.r_e) / (4 * float(g.e_star))) ** (1 / 3)
            for c11 in (float(g.c00), 4.12):
                f33 = float(g.shear_modulus) * c * c * c11
                x = f33 * eps / (mu * p)
                ref = mu * p * (x - x**2 / 3 + x**3 / 27) if x < 3 else mu * p
                got = float(tc.creep_force(SYSTEM, p, eps, "johnson_vermeulen", c11))
                assert got == pytest.approx(ref, rel=1e-12)
            assert float(tc.creep_force(SYSTEM, p, eps, "johnson_vermeulen")) == pytest.approx(
                float(tc.creep_force(SYSTEM, p, eps, "carter")), rel=1e-12
            )


def test_linearisation_equals_zeroth_order_coefficients():
    """dQ/dP and dQ/dOmega of the time-domain law at the steady state are eqs 16-17."""
    v = 30.0
    radius = float(SYSTEM.wheel.radius)
    om0 = float(fd.steady_angular_speed(SYSTEM, v))

    def q(p, om):
        return tc.creep_force(SYSTEM, p, 1 - om * radius / v)

    dp, dom = jax.grad(q, argnums=(0, 1))(50e3, om0)
    c0 = fd.zeroth_order(SYSTEM, v)
    assert float(dp) == pytest.approx(float(c0.q_p), rel=1e-10)
    assert float(dom) == pytest.approx(float(c0.q_omega), rel=1e-10)
    tau = float(SYSTEM.contact.tractive_ratio)
    assert float(q(50e3, om0)) == pytest.approx(tau * 0.4 * 50e3, rel=1e-12)


def test_unknown_creep_law():
    with pytest.raises(ValueError, match="creep law"):
        tc.creep_force(SYSTEM, 5e4, 1e-3, "polach")
