import jax
import jax.numpy as jnp
import mpmath as mp
import numpy as np
import pytest
from numpy_reference import contact as ref_contact
from numpy_reference import table1

import jaxcorr as jc
from jaxcorr import contact


@pytest.fixture
def system():
    return jc.load_preset("afferrante2009")


def test_geometry_matches_hertz_by_hand(system):
    g = contact.geometry(system)
    r = ref_contact(table1())
    for ours, theirs in [
        (g.a0, r["a0"]),
        (g.b, r["b"]),
        (g.r_e, r["re"]),
        (g.c00, r["c00"]),
        (g.eps_max, r["emax"]),
        (g.eps0, r["e0"]),
    ]:
        assert float(ours) == pytest.approx(theirs, rel=1e-14)
    assert float(g.b / g.a0) == pytest.approx(1.5, rel=1e-14)  # d = 2b = 3 a0
    assert float(g.alpha) == pytest.approx(1 / 6)
    # Hertz: P0 = (4/3) E* sqrt(a0 b) ^3 / R_e  <=>  c^3 = 3 P0 R_e / (4 E*)
    assert float((g.a0 * g.b) ** 1.5 * 4 * g.e_star / (3 * g.r_e)) == pytest.approx(50e3, rel=1e-13)


def test_hertz_stiffness_form(system):
    """eq 30 with (1 - nu)^2 equals the textbook (6 E*^2 R_e P0)^(1/3) = 3 P0 / (2 delta0)."""
    g = contact.geometry(system)
    assert float(g.k_hertz) == pytest.approx(float((6 * g.e_star**2 * g.r_e * 50e3) ** (1 / 3)), rel=1e-14)
    # secant check on P = (4/3) E* sqrt(R_e) delta^(3/2): dP/d delta = 3 P / (2 delta)
    delta0 = (3 * 50e3 / (4 * float(g.e_star) * np.sqrt(float(g.r_e)))) ** (2 / 3)
    assert float(g.k_hertz) == pytest.approx(1.5 * 50e3 / delta0, rel=1e-12)


def test_circular_contact_kalker_coefficient(system):
    s = jc.replace(system, {"contact.d_over_a": 2.0})  # b = a0
    g = contact.geometry(s)
    assert float(g.c00) == pytest.approx(4.04)
    assert float(g.a0) == pytest.approx(float(g.b))


def test_mean_creepage_reproduces_tractive_ratio(system):
    for tau in (0.0, 0.1, 0.5, 0.9):
        s = jc.replace(system, {"contact.tractive_ratio": tau})
        v = 30.0
        om0 = contact.steady_angular_speed(s, v)
        q = contact.creep_force(s, 50e3, om0, v)
        # abs: one ulp of creepage times dQ/deps ~ 1e7 N
        assert float(q) == pytest.approx(tau * 0.4 * 50e3, rel=1e-12, abs=1e-7)


@pytest.mark.parametrize("tau", [0.0, 0.05, 0.1, 0.5, 0.9, 0.99])
@pytest.mark.parametrize("speed", [10.0, 45.0])
def test_zeroth_order_equals_jacfwd_of_eq15(system, tau, speed):
    s = jc.replace(system, {"contact.tractive_ratio": tau})
    p0 = 50e3
    om0 = contact.steady_angular_speed(s, speed)
    dq = jax.jacfwd(lambda p, o: contact.creep_force(s, p, o, speed), argnums=(0, 1))(p0, om0)
    dw = jax.jacfwd(lambda p, o: contact.dissipation(s, p, o, speed), argnums=(0, 1))(p0, om0)
    c = contact.zeroth_order(s, speed)
    for closed, auto in [(c.q_p, dq[0]), (c.q_omega, dq[1]), (c.w_p, dw[0]), (c.w_omega, dw[1])]:
        assert float(closed) == pytest.approx(float(auto), rel=1e-12, abs=1e-12 * abs(float(auto)) + 1e-15)


def test_eq19_with_beta_equals_combined_form(system):
    for tau in (0.01, 0.3, 0.8):
        s = jc.replace(system, {"contact.tractive_ratio": tau})
        g = contact.geometry(s)
        c = contact.zeroth_order(s, 20.0)
        u = g.eps0 / g.eps_max
        eq19 = 2 * g.eps0 * 20.0 * c.q_omega * (1 + contact.beta(u))
        assert float(c.w_omega) == pytest.approx(float(eq19), rel=1e-12)
        assert float(c.w_p) == pytest.approx(float(20.0 * g.eps0 * c.q_p), rel=1e-14)  # eq 18


def test_no_traction_no_creep_coefficients(system):
    s = jc.replace(system, {"contact.tractive_ratio": 0.0})
    c = contact.zeroth_order(s, 30.0)
    assert float(c.q_p) == 0.0 and float(c.w_p) == 0.0 and float(c.w_omega) == 0.0
    assert float(c.q_omega) < 0


def _carter_quadrature(p):
    mp.mp.dps = 30
    f = lambda s: mp.exp(1j * p * s) * mp.sqrt((1 + s) / (1 - s))
    return complex(mp.quad(f, [-1, 0, 1]))


@pytest.mark.parametrize("p", [0.0, 0.01, 0.7, 2.0, 5.5, 12.0, 30.0])
def test_carter_integral_against_mpmath_quadrature(p):
    ours = complex(contact.carter_integral(jnp.asarray(p)))
    ref = _carter_quadrature(p)
    assert abs(ours - ref) <= 1e-12 * max(1.0, abs(ref))


def test_d_function_definition():
    z = jnp.linspace(0.0, 20.0, 41)
    alpha = 1 / 6
    d = contact.d_function(z, alpha)
    p = np.asarray(z) / 2
    import scipy.special as sp

    ref = sp.j0(p) - 1j * np.asarray(z) / (2 * np.pi) * np.pi * (sp.j0(p) + 1j * sp.j1(p)) * np.log(alpha)
    np.testing.assert_allclose(np.asarray(d), ref, rtol=1e-13, atol=1e-14)
    assert complex(d[0]) == 1.0
    assert np.min(np.abs(np.asarray(contact.d_function(jnp.linspace(0, 200, 20001), alpha)))) > 0.05


def test_transient_functions_tend_to_one_and_are_smooth():
    hats = contact.transient_functions(jnp.asarray(0.0), 1 / 6)
    for h in hats:
        assert complex(h) == 1.0
    small = contact.transient_functions(jnp.asarray(1e-6), 1 / 6)
    for h in small:
        assert abs(complex(h) - 1) < 1e-5
    # gradient at zeta = 0 is finite (first-order term i zeta (...))
    for k in range(4):
        g = jax.grad(lambda z: jnp.imag(contact.transient_functions(z, 1 / 6)[k]))(0.0)
        assert np.isfinite(float(g))


def test_transient_functions_match_reference_formulas():
    import scipy.special as sp

    z = np.linspace(0.01, 15, 300)
    a = 1 / 18
    la = np.log(a)
    p = z / 2
    i1 = np.pi * (sp.j0(p) + 1j * sp.j1(p))
    d = sp.j0(p) - 1j * z / (2 * np.pi) * i1 * la
    ref = [
        1 + 1j * z * (1 + la) * i1 / (2 * np.pi * d),
        i1 / (np.pi * d),
        1 + 1j * z * (1 + la) * sp.j0(p) / d,
        sp.j0(p) / d,
    ]
    for ours, r in zip(contact.transient_functions(jnp.asarray(z), a), ref, strict=False):
        np.testing.assert_allclose(np.asarray(ours), r, rtol=1e-12)


def test_steady_variant_sets_hats_to_one(system):
    s = jc.replace(system, {"model.transient": False})
    c = contact.coefficients(s, 30.0, jnp.linspace(0.01, 0.2, 7))
    c0 = contact.zeroth_order(s, 30.0)
    # the same expressions in two compiled programs: equal to the last bits they round (recent XLA fuses
    # and contracts multiply-adds per program, so a 1-ulp difference, or the sign of a zero, may remain)
    for full, zero in zip(c, c0, strict=False):
        np.testing.assert_allclose(
            np.asarray(full), np.full(7, complex(zero)), rtol=4 * np.finfo(float).eps, atol=0
        )
