"""Müller's geometric filter (Müller 1999, "A linear wheel-track model to predict instability and short
pitch corrugation", J. Sound Vib.): the lateral passage gain against an explicit double sum, the
discrete Dirichlet kernel (uniform shares) and Gauss-Hermite quadrature over the angle of attack; an
analytic bound; the dynamics-omitted growth (his Fig 6 construction) independent of speed, with its
promoted band near 0.02-0.1 m and the band scaling with the patch length; the option in the growth field
and in the design objective, with gradients against central finite differences; bad input."""

import jax
import jax.numpy as jnp
import numpy as np
import pytest

import jaxcorr as jc
from jaxcorr import contact
from jaxcorr.geometric_filter import (
    filter_gain,
    geometric_filter,
    half_gain_wavelength,
    lateral_shapes,
)
from jaxcorr.objectives import Conditions, locate, worst_growth, worst_growth_and_grad
from jaxcorr.params import ParameterError
from jaxcorr.wear import dynamics_omitted_growth

MULLER_ANGLE = np.deg2rad(0.083)  # Müller (1999) Sec 5.2, misalignment angle


def dirichlet(q, n, dy):
    """(1/n) sum_j exp(i q eta_j) over n strips of width dy centred on 0: sin(n q dy/2) / (n sin(q dy/2))."""
    x = q * dy / 2
    return np.where(np.abs(x) < 1e-12, 1.0, np.sin(n * x) / (n * np.sin(np.where(x == 0, 1.0, x))))


@pytest.fixture(scope="module")
def br():
    return jc.replace(jc.load_preset("grassie_br_concrete"), {"model.creep_grid": 8})


@pytest.fixture(scope="module")
def paper():
    return jc.replace(jc.load_preset("afferrante2009"), {"model.creep_grid": 8})


def test_gain_is_the_double_sum_over_strip_pairs():
    rng = np.random.default_rng(1)
    n, dy = 9, 0.8e-3
    p, w = rng.random(n), rng.random(n)
    eta = (np.arange(n) - (n - 1) / 2) * dy
    lam = np.array([0.5e-3, 2e-3, 0.03])
    angle, spread = 0.04, 0.03
    got = np.asarray(filter_gain(jnp.array(p), jnp.array(w), dy, lam, angle, spread))
    pn, wn = p / p.sum(), w / w.sum()
    d = eta[:, None] - eta[None, :]
    for g, lam_k in zip(got, lam, strict=True):
        k = 2 * np.pi / lam_k
        ref = np.sum(pn[:, None] * wn[None, :] * np.exp(1j * k * angle * d - 0.5 * (k * spread * d) ** 2))
        assert g == pytest.approx(ref, rel=1e-13, abs=1e-15)


def test_zero_angle_gives_unit_gain():
    rng = np.random.default_rng(2)
    p, w = jnp.array(rng.random(12)), jnp.array(rng.random(12))
    g = np.asarray(filter_gain(p, w, 1e-3, np.geomspace(1e-4, 1.0, 7), 0.0, 0.0))
    np.testing.assert_allclose(g, 1.0, rtol=1e-14, atol=1e-15)


def test_uniform_shares_at_a_fixed_angle_give_the_squared_dirichlet_kernel():
    n, dy, angle = 16, 0.9e-3, 0.07
    ones = jnp.ones(n)
    lam = np.geomspace(2e-4, 0.05, 9)
    got = np.asarray(filter_gain(ones, ones, dy, lam, angle, 0.0))
    q = 2 * np.pi / lam * angle
    np.testing.assert_allclose(got.real, dirichlet(q, n, dy) ** 2, rtol=1e-12, atol=1e-14)
    np.testing.assert_allclose(got.imag, 0.0, atol=1e-14)


def test_gaussian_angle_spread_against_gauss_hermite_quadrature():
    n, dy, mean, spread = 10, 1e-3, 0.02, 0.05
    ones = jnp.ones(n)
    lam = np.array([1e-3, 4e-3, 0.02])
    got = np.asarray(filter_gain(ones, ones, dy, lam, mean, spread))
    x, wts = np.polynomial.hermite_e.hermegauss(80)  # weight exp(-x^2/2)
    for g, lam_k in zip(got, lam, strict=True):
        psi = mean + spread * x
        ref = np.sum(wts * dirichlet(2 * np.pi / lam_k * psi, n, dy) ** 2) / np.sqrt(2 * np.pi)
        assert g.real == pytest.approx(ref, rel=1e-10)
        assert abs(g.imag) < 1e-14


def test_half_gain_wavelength_of_uniform_shares():
    # the continuous limit: many strips, (sin x / x)^2 = 1/2 at the returned wavelength
    b, angle, n = 7e-3, 0.05, 4000
    lam = half_gain_wavelength(angle, b)
    ones = jnp.ones(n)
    g = float(np.real(filter_gain(ones, ones, 2 * b / n, lam, angle, 0.0)))
    assert g == pytest.approx(0.5, rel=1e-6)


def test_system_gain_is_bounded_and_real_for_a_symmetric_contact(paper):
    s = jc.replace(
        paper,
        {"contact.angle_of_attack": 0.0, "contact.angle_of_attack_spread": 0.1},
    )
    lam = np.geomspace(1e-3, 1.0, 25)
    g = np.asarray(geometric_filter(s, lam))
    assert np.all(np.isfinite(g))
    np.testing.assert_allclose(g.imag, 0.0, atol=1e-14)
    assert np.all((g.real > 0) & (g.real <= 1 + 1e-14))
    assert np.all(np.diff(g.real) >= -1e-14)  # a low-pass in wavelength
    sh = lateral_shapes(s)
    assert float(jnp.sum(sh.p)) == pytest.approx(1.0, rel=1e-14)
    np.testing.assert_allclose(np.asarray(sh.p), np.asarray(sh.p)[::-1], rtol=1e-12)


def test_gain_within_the_analytic_bound_at_muller_angle(paper):
    # 1 - Re G = sum c_m (1 - cos(k psi0 d) exp(-(k s d)^2/2)) <= sum c_m (k d)^2 (psi0^2 + s^2)/2 with
    # |d| <= 2b: so at Müller's angle the lateral filter passes 0.02-0.2 m to better than 1e-5
    spread = 0.01
    s = jc.replace(paper, {"contact.angle_of_attack": MULLER_ANGLE, "contact.angle_of_attack_spread": spread})
    b = float(contact.geometry(s).b)
    lam = np.linspace(0.02, 0.2, 10)
    g = np.asarray(geometric_filter(s, lam))
    k = 2 * np.pi / lam
    bound = 2 * (k * b) ** 2 * (MULLER_ANGLE**2 + spread**2)
    assert np.all(1 - g.real <= bound)
    assert np.all(bound < 2e-2)


SPEEDS3 = (20.0, 30.0, 50.0)


def promoted_band(system, speed):
    """The hump of the dynamics-omitted growth: (short-side local minimum, peak, wavelength where the
    growth falls back to the short-side minimum), in m, on a fine log grid."""
    lam = np.geomspace(0.01, 0.5, 3001)
    r = np.asarray(dynamics_omitted_growth(system, speed, lam))
    i = int(np.argmax(np.where((lam > 0.015) & (lam < 0.2), r, -np.inf)))
    j = int(np.argmin(np.where(lam < lam[i], r, np.inf)))
    k = i + int(np.argmax(r[i:] < r[j]))
    return lam[j], lam[i], lam[k], r


def test_dynamics_omitted_growth_is_independent_of_speed(br):
    lam = np.geomspace(2e-3, 0.5, 200)
    rows = [np.asarray(dynamics_omitted_growth(br, v, lam)) for v in SPEEDS3]
    for r in rows[1:]:
        np.testing.assert_allclose(r, rows[0], rtol=1e-12, atol=0)


def test_dynamics_omitted_growth_promotes_about_0_02_to_0_1_m_at_every_speed(br):
    # Müller (1999) Sec 5.1: the geometric filter promotes growth between 0.02 and 0.1 m, independent of
    # speed. Here the band is the hump of the dynamics-omitted growth (less decay than on either side).
    bands = [promoted_band(br, v)[:3] for v in SPEEDS3]
    for lo, peak, hi in bands:
        assert 0.015 < lo < 0.025
        assert 0.02 < peak < 0.1
        assert 0.07 < hi < 0.13
    assert len({b for b in bands}) == 1  # the same grid points at each speed


def test_promoted_band_scales_with_the_patch_length(br):
    # with the dynamics omitted the growth is a function of k a0 only (transient functions and lag of
    # zeta = 4 pi a0 / lambda; d/a0 fixed): the band edges move with a0 ~ P0^(1/3)
    heavy = jc.replace(br, {"contact.normal_load": 8 * float(br.contact.normal_load)})
    ratio = float(contact.geometry(heavy).a0 / contact.geometry(br).a0)
    assert ratio == pytest.approx(2.0, rel=1e-12)
    lam = np.geomspace(0.01, 0.5, 50)
    r1 = np.asarray(dynamics_omitted_growth(br, 30.0, lam))
    r2 = np.asarray(dynamics_omitted_growth(heavy, 30.0, ratio * lam))
    np.testing.assert_allclose(r2 / r2[0], r1 / r1[0], rtol=1e-10)


def filtered(system, angle, spread):
    """``system`` with Müller's geometric filter on at angle of attack ``angle`` and spread ``spread``
    (rad)."""
    return jc.replace(
        system,
        {
            "model.geometric_filter": "muller",
            "contact.angle_of_attack": angle,
            "contact.angle_of_attack_spread": spread,
        },
    )


def test_option_off_and_zero_angles_leave_the_growth_unchanged(paper):
    lam = np.linspace(0.03, 0.12, 7)
    base = np.asarray(jc.w1(paper, 30.0, lam))
    on = jc.replace(paper, {"model.geometric_filter": "muller"})
    np.testing.assert_allclose(np.asarray(jc.w1(on, 30.0, lam)), base, rtol=1e-13)
    tilted = filtered(paper, 0.1, 0.1)
    changed = np.asarray(jc.w1(tilted, 30.0, lam))
    assert np.all(np.abs(changed - base) > 1e-6 * np.abs(base))


def central(fun, system, path, h):
    p = float(jc.get(system, path))
    return (float(fun(jc.replace(system, {path: p + h}))) - float(fun(jc.replace(system, {path: p - h})))) / (
        2 * h
    )


@pytest.fixture(scope="module")
def shapes(paper):
    return lateral_shapes(paper)


def test_gain_gradients_against_central_differences(shapes):
    sh = shapes

    def gain(lam, angle, spread):
        return jnp.real(filter_gain(sh.p, sh.w_load, sh.dy, lam, angle, spread))

    x = (3e-3, 0.03, 0.04)
    grads = jax.grad(gain, argnums=(0, 1, 2))(*x)
    for i, g in enumerate(grads):
        h = 1e-5 * x[i]
        up = list(x)
        dn = list(x)
        up[i] += h
        dn[i] -= h
        fd = (float(gain(*up)) - float(gain(*dn))) / (2 * h)
        assert float(g) == pytest.approx(fd, rel=1e-6)


def test_no_nan_at_the_domain_edges(shapes):
    sh = shapes

    def gain(lam, angle, spread):
        return jnp.real(filter_gain(sh.p, sh.w_creepage, sh.dy, lam, angle, spread))

    for lam in (1e-6, 1e-3, 1e3):
        for angle, spread in ((0.0, 0.0), (0.1, 0.1), (-0.1, 0.0)):
            value = float(gain(lam, angle, spread))
            grads = jax.grad(gain, argnums=(0, 1, 2))(lam, angle, spread)
            assert np.isfinite(value) and all(np.isfinite(float(g)) for g in grads)
            if spread == 0:  # the Gaussian factor is even in s
                assert float(grads[2]) == 0.0


def test_filtered_growth_gradient_in_the_angles(paper):
    # the growth exponent of the filtered field, differentiated in the two filter parameters
    on = jc.replace(paper, {"model.geometric_filter": "muller"})
    lam, speed = 0.02, 30.0

    def growth(angle, spread):
        s = jc.replace(on, {"contact.angle_of_attack": angle, "contact.angle_of_attack_spread": spread})
        return jc.growth_exponent(s, speed, lam)

    x = (0.05, 0.07)
    grads = jax.grad(growth, argnums=(0, 1))(*x)
    for i, g in enumerate(grads):
        h = 1e-5 * x[i]
        up, dn = list(x), list(x)
        up[i] += h
        dn[i] -= h
        fd = (float(growth(*up)) - float(growth(*dn))) / (2 * h)
        assert float(g) == pytest.approx(fd, rel=1e-6)
        assert abs(float(g)) > 0


def test_shares_of_pure_longitudinal_creepage_are_the_load_shares(shapes):
    # each FASTSIM strip of the elliptic patch is the same problem scaled: the creepage term
    # xi a_j (1 - u) / L over the traction bound mu p_j sqrt(1 - u^2) has the same ratio on every strip
    # (a_j and p_j both go as sqrt(1 - (eta/b)^2)), so with no lateral creepage or spin the wear shares
    # are the load shares (1 - (eta/b)^2) up to the strip discretisation, and the load and creepage parts
    # have one shape
    np.testing.assert_allclose(np.asarray(shapes.w_load), np.asarray(shapes.w_creepage), rtol=1e-10)
    np.testing.assert_allclose(np.asarray(shapes.w_load), np.asarray(shapes.p), rtol=5e-3)


@pytest.mark.slow
def test_gain_gradient_through_the_fastsim_shares(paper):
    s = jc.replace(
        paper,
        {
            "contact.angle_of_attack": 0.03,
            "contact.angle_of_attack_spread": 0.04,
            "contact.spin": 0.5,
            "contact.lateral_creepage": 1e-4,
        },
    )

    def gain(system):
        return jnp.real(geometric_filter(system, 3e-3))

    grad = jax.grad(gain)(s)
    for path, h in (
        ("contact.spin", 1e-5),
        ("contact.lateral_creepage", 1e-9),
        ("contact.tractive_ratio", 1e-6),
    ):
        assert float(jc.get(grad, path)) == pytest.approx(central(gain, s, path, h), rel=1e-6)


@pytest.mark.slow
def test_objective_gradient_with_the_filter_on(paper):
    s = filtered(paper, 0.06, 0.08)
    cond = Conditions(np.array([20.0, 35.0]), np.linspace(0.01, 0.06, 26))
    value, grad = worst_growth_and_grad(s, cond)
    assert float(value) == pytest.approx(float(worst_growth(s, cond)), rel=1e-12)
    off = worst_growth(jc.replace(s, {"model.geometric_filter": "none"}), cond)
    assert float(value) != pytest.approx(float(off), rel=1e-6)  # the filter enters the field minimised

    def g(system):
        return worst_growth(system, cond)

    for path, h in (
        ("contact.angle_of_attack_spread", 1e-5),
        ("contact.angle_of_attack", 1e-5),
        ("wheel.mass", 1e-3),
        ("contact.friction", 1e-6),
    ):
        assert float(jc.get(grad, path)) == pytest.approx(central(g, s, path, h), rel=1e-6)


@pytest.mark.slow
def test_objective_with_the_filter_on_is_the_refined_minimum_of_the_filtered_field(paper):
    s = filtered(paper, 0.1, 0.1)
    speeds, band = np.array([20.0, 35.0]), np.linspace(0.03, 0.12, 46)
    cond = Conditions(speeds, band)
    value = float(worst_growth(s, cond))
    w = locate(s, cond)
    assert value == pytest.approx(float(jc.re_w1(s, speeds[w.speed_index], w.wavelength)), rel=1e-12)
    fine = np.linspace(band[0], band[-1], 20001)
    brute = np.asarray(jc.re_w1(s, speeds[:, None], fine[None, :])).min()
    assert brute >= value - 1e-9 * abs(value)
    assert value == pytest.approx(brute, rel=1e-7)
    off = float(worst_growth(jc.replace(s, {"model.geometric_filter": "none"}), cond))
    assert abs(value - off) > 1e-6 * abs(off)


@pytest.mark.parametrize(
    "update, match",
    [
        ({"contact.angle_of_attack": 0.2}, r"contact\.angle_of_attack = 0\.2 is outside the valid range"),
        (
            {"contact.angle_of_attack_spread": -0.01},
            r"contact\.angle_of_attack_spread = -0\.01 .*\[0, 0\.1\]",
        ),
        (
            {"model.geometric_filter": "gauss"},
            r"model\.geometric_filter = 'gauss' is not one of none, muller",
        ),
    ],
)
def test_bad_parameters_raise(paper, update, match):
    with pytest.raises(ParameterError, match=match):
        jc.replace(paper, update)


def test_bad_arguments_raise():
    ones = jnp.ones(4)
    with pytest.raises(ValueError, match="wavelength"):
        filter_gain(ones, ones, 1e-3, -0.01, 0.0, 0.0)
    with pytest.raises(ValueError, match=r"contact\.angle_of_attack = 0\.5 .*\[-0\.1, 0\.1\] \(rad\)"):
        filter_gain(ones, ones, 1e-3, 0.01, 0.5, 0.0)
    with pytest.raises(ValueError, match=r"contact\.angle_of_attack_spread = -1\.0"):
        filter_gain(ones, ones, 1e-3, 0.01, 0.0, -1.0)
