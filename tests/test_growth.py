import jax
import jax.numpy as jnp
import numpy as np
import numpy_reference as ref
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from jax.test_util import check_grads
from scipy.optimize import minimize_scalar

import jaxcorr as jc
from jaxcorr import _worst


@pytest.fixture(scope="module")
def system():
    return jc.load_preset("afferrante2009")


SPEEDS = np.linspace(10.0, 60.0, 11)
WAVES = np.linspace(0.02, 0.2, 181)


def _ref_params(s):
    return ref.table1(
        E=s.rail.youngs_modulus,
        nu=s.rail.poisson_ratio,
        mu=s.contact.friction,
        R=s.wheel.radius,
        Mw=s.wheel.mass,
        Iw=s.wheel.inertia,
        mr=s.rail.mass_per_length,
        Jr=s.rail.second_moment,
        Delta=s.ripple.amplitude,
        P0=s.contact.normal_load,
        tau=s.contact.tractive_ratio,
        n=s.contact.d_over_a,
        lag=s.model.lag,
        transient=s.model.transient,
    )


@pytest.mark.parametrize(
    "updates",
    [
        {},
        {"model.lag": "none"},
        {"model.lag": "trailing_edge"},
        {"model.transient": False},
        {"wheel.inertia": float("inf")},
        {"wheel.inertia": 0.0},
        {"contact.tractive_ratio": 0.7},
        {"contact.d_over_a": 12.0, "contact.normal_load": 100e3},
    ],
)
def test_w1_matches_independent_numpy_reference(system, updates):
    s = jc.replace(system, updates)
    ours = np.asarray(jc.w1(s, SPEEDS[:, None], WAVES[None, :]))
    theirs = ref.w1(_ref_params(s), SPEEDS[:, None], WAVES[None, :])
    np.testing.assert_allclose(ours, theirs, rtol=1e-11, atol=1e-12 * np.max(np.abs(theirs)))


def test_w1_broadcasting(system):
    assert jc.w1(system, 30.0, 0.05).shape == ()
    assert jc.w1(system, SPEEDS, 0.05).shape == (11,)
    assert jc.w1(system, SPEEDS[:, None], WAVES[None, :]).shape == (11, 181)
    a = jc.w1(system, SPEEDS[:, None], WAVES[None, :])
    np.testing.assert_allclose(a[3, 7], jc.w1(system, SPEEDS[3], WAVES[7]), rtol=1e-14)


def test_w1_bad_input(system):
    with pytest.raises(ValueError, match="speed"):
        jc.w1(system, -1.0, 0.05)
    with pytest.raises(ValueError, match="wavelength"):
        jc.w1(system, 10.0, np.array([0.05, np.nan]))


def test_growth_map_fields_and_refinement(system):
    m = jc.growth_map(system, SPEEDS, WAVES)
    assert m.re_w1.shape == (11, 181) and m.min_re_w1.shape == (11,)
    np.testing.assert_allclose(m.dominant_frequency, SPEEDS / np.asarray(m.dominant_wavelength))
    p = _ref_params(system)
    for k, v in enumerate(SPEEDS):
        i = int(np.argmin(np.asarray(m.re_w1[k])))
        res = minimize_scalar(
            lambda lam: ref.w1(p, v, lam).real,
            bounds=(WAVES[i - 1], WAVES[i + 1]),
            method="bounded",
            options=dict(xatol=1e-12),
        )
        assert float(m.dominant_wavelength[k]) == pytest.approx(res.x, rel=1e-7)
        assert float(m.min_re_w1[k]) == pytest.approx(res.fun, rel=1e-10)
        assert float(m.min_re_w1[k]) <= float(m.re_w1[k, i])
    # refinement is grid independent: a 4x finer grid gives the same lambda*
    fine = jc.growth_map(system, SPEEDS, np.linspace(0.02, 0.2, 721))
    np.testing.assert_allclose(fine.dominant_wavelength, m.dominant_wavelength, rtol=1e-8)


def test_minimum_on_grid_edge_stays_on_edge(system):
    s = jc.replace(system, {"contact.tractive_ratio": 0.5})
    # the true minimum at 10 m/s (the first speed) lies below this band; the grid has the shape of the
    # module's maps, so the map's programs and their derivative are shared with the tests below
    waves = np.linspace(0.05, 0.06, WAVES.size)
    m = jc.growth_map(s, SPEEDS, waves)
    assert float(SPEEDS[0]) == 10.0
    assert float(m.dominant_wavelength[0]) == pytest.approx(0.05)
    jac = jax.jacrev(lambda s: jc.growth_map(s, SPEEDS, waves).min_re_w1)(s)
    assert np.isfinite(float(jac.contact.normal_load[0]))


def test_difference_derivatives_and_both_refinements_agree():
    """The five-point central differences of the costly tracks' Newton steps against the exact
    derivatives of a quartic (their error terms, h^4 f^(5)/30 and h^4 f^(6)/90, vanish: what is left is
    rounding), and the refined minimiser of a smooth row by both rules against the closed form."""
    f = lambda x: 3.0 + 2.0 * (x - 0.3) ** 2 + 5.0 * (x - 0.3) ** 3 - 7.0 * (x - 0.3) ** 4
    x, h = jnp.asarray(0.31), jnp.asarray(1e-3)
    value, d1, d2 = _worst.difference_derivatives(f, x, h)
    exact = _worst.lambda_derivatives(f, x)
    assert float(value) == float(f(x))
    assert float(d1) == pytest.approx(float(exact[0]), rel=1e-9)
    assert float(d2) == pytest.approx(float(exact[1]), rel=1e-7)
    g = lambda x: -jnp.cos(40.0 * (x - 0.1234)) + 0.3 * x
    grid = jnp.linspace(0.0, 0.25, 26)
    exact_min = _worst.refine(g, grid, g(grid), "exact")
    difference_min = _worst.refine(g, grid, g(grid), "difference")
    true = 0.1234 + float(np.arcsin(-0.3 / 40.0)) / 40.0  # g' = 40 sin(40 (x - x0)) + 0.3 = 0
    assert float(exact_min[0]) == pytest.approx(true, abs=1e-12)
    assert float(difference_min[0]) == pytest.approx(true, abs=1e-11)
    assert float(difference_min[1]) == pytest.approx(float(g(true)), abs=1e-14)
    assert float(difference_min[2]) == 1.0


def test_whole_is_exact_and_the_refinement_through_it_unchanged(system):
    """`whole` (the identity product that keeps W1 in one fused loop) returns its argument bit for bit,
    and the map's refinement through it equals the same passes read without it: to round-off in the
    minimum, and in `λ*` to the five-point rule's rounding (XLA contracts multiply-adds per fused loop,
    so W1 differs by ulps between the two programs and the slope's rounding, ~eps |f| / h, moves
    `λ*` by ~1e-12 of itself)."""
    f = jnp.asarray(
        np.random.default_rng(1).standard_normal((5, 37)) * 10.0 ** np.arange(-150, 185, 9.1)[:37]
    )
    assert np.array_equal(np.asarray(_worst.whole(f)), np.asarray(f))
    v, lam = jnp.asarray(SPEEDS), jnp.asarray(WAVES)
    re_t = _worst.grid(system, v, lam)
    fun = lambda y: _worst.point_re_w1(system, v, y)
    refined = jax.jit(lambda r: _worst.refine_columns(fun, lam, r))(re_t)
    plain = jax.jit(lambda r: _worst.refine_columns(lambda y: jnp.asarray(fun(y)), lam, r))
    with pytest.MonkeyPatch.context() as patch:
        patch.setattr(_worst, "whole", lambda x: x)
        unread = plain(re_t)
    for a, b, rtol in zip(refined, unread, (5e-12, 1e-14, 0.0, 0.0), strict=True):
        np.testing.assert_allclose(np.asarray(a), np.asarray(b), rtol=rtol, atol=0)


def test_map_compiles_once_per_shape(system):
    def size():
        return _worst.grid._cache_size() + _worst.summarise._cache_size()

    jc.growth_map(system, SPEEDS, WAVES)
    before = size()
    jc.growth_map(
        jc.replace(system, {"contact.tractive_ratio": 0.3, "wheel.inertia": 5.0}), SPEEDS * 1.1, WAVES
    )
    jc.growth_map(jc.replace(system, {"contact.normal_load": 80e3}), SPEEDS, WAVES)
    assert size() == before  # new parameter values: no recompilation
    jc.growth_map(system, SPEEDS[:5], WAVES)
    assert size() == before + 2  # new shape: each stage compiles once
    jc.growth_map(jc.replace(system, {"model.lag": "none"}), SPEEDS, WAVES)
    assert size() == before + 4  # a new static option compiles once


PATHS = [
    "contact.tractive_ratio",
    "contact.normal_load",
    "wheel.inertia",
    "contact.d_over_a",
    "contact.friction",
    "wheel.mass",
    "rail.second_moment",
]


def _fd(f, s, path, rel=1e-5):
    x = float(jc.get(s, path))
    h = rel * abs(x)
    return (f(jc.replace(s, {path: x + h})) - f(jc.replace(s, {path: x - h}))) / (2 * h)


@pytest.mark.parametrize("path", PATHS)
def test_worst_growth_envelope_gradient_equals_central_differences(system, path):
    waves = np.linspace(0.02, 0.2, 361)
    f = lambda s: float(jc.worst_re_w1(s, SPEEDS, waves))
    g = jax.grad(lambda s: jc.worst_re_w1(s, SPEEDS, waves))(system)
    assert float(jc.get(g, path)) == pytest.approx(_fd(f, system, path), rel=1e-6)


def test_min_curve_gradient_equals_central_differences(system):
    f = lambda s: jc.growth_map(s, SPEEDS, WAVES).min_re_w1
    jac = jax.jacrev(f)(system)
    for path in ("contact.tractive_ratio", "wheel.inertia"):
        np.testing.assert_allclose(
            jc.get(jac, path), _fd(lambda s: np.asarray(f(s)), system, path), rtol=1e-6
        )


def test_dominant_wavelength_implicit_gradient(system):
    f = lambda s: jc.growth_map(s, SPEEDS, WAVES).dominant_wavelength
    jac = jax.jacrev(f)(system)
    fd = _fd(lambda s: np.asarray(f(s)), system, "contact.tractive_ratio", rel=1e-4)
    np.testing.assert_allclose(jc.get(jac, "contact.tractive_ratio"), fd, rtol=1e-5)


# order 1 in the default run; order 2 (derivatives of the derivatives) compiles four more programs
@pytest.mark.parametrize("order", [1, pytest.param(2, marks=pytest.mark.slow)])
def test_w1_gradients_three_ways(system, order):
    def f(x):
        tau, p0, iw = x
        s = jc.replace(
            system, {"contact.tractive_ratio": tau, "contact.normal_load": p0, "wheel.inertia": iw}
        )
        w = jc.w1(s, SPEEDS[:3, None], WAVES[None, ::60])
        return jnp.concatenate([jnp.real(w).ravel(), jnp.imag(w).ravel()])

    f = jax.jit(f)
    x0 = jnp.array([0.3, 50e3, 27.77])
    np.testing.assert_allclose(jax.jacfwd(f)(x0), jax.jacrev(f)(x0), rtol=1e-10, atol=1e-14)
    scale = jnp.array([0.1, 1e4, 10.0])
    check_grads(
        lambda y: f(x0 + y * scale), (jnp.zeros(3),), order=order, modes=("fwd", "rev"), atol=1e-5, rtol=1e-5
    )


def test_gradients_at_zero_traction_and_zero_frequency(system):
    s0 = jc.replace(system, {"contact.tractive_ratio": 0.0})
    f = lambda tau: jnp.real(jc.w1(jc.replace(system, {"contact.tractive_ratio": tau}), 30.0, 0.05))
    # W_P and W_Omega Q_P are both O(eps0^2) = O(tau^2): the slope at tau = 0 is exactly zero and the
    # curvature is finite and matches differences (tau < 0 is outside the valid range: one-sided)
    assert float(jax.grad(f)(0.0)) == 0.0
    h = 1e-4
    curv = float(jax.grad(jax.grad(f))(0.0))
    assert np.isfinite(curv) and curv < 0
    assert curv == pytest.approx(float(2 * (f(h) - f(0.0)) / h**2), rel=1e-3)
    for tau in (1e-3, 0.05):
        assert float(jax.grad(f)(tau)) == pytest.approx(
            float((f(tau + 1e-7) - f(tau - 1e-7)) / 2e-7), rel=1e-6
        )
    assert complex(jc.w1(s0, 30.0, 0.05)) == 0.0  # no traction, no growth
    # zeta -> 0: very long wavelength, finite gradients in every parameter
    grads = jax.grad(lambda s: jnp.real(jc.w1(s, 30.0, 1e3)))(system)
    assert all(np.isfinite(float(x)) for x in jax.tree_util.tree_leaves(grads))


@settings(max_examples=25, deadline=None)
@given(
    tau=st.floats(0.0, 0.999),
    n=st.floats(0.5, 20.0),
    p0=st.floats(1e3, 3e5),
    iw=st.one_of(st.just(0.0), st.just(float("inf")), st.floats(1e-3, 1e3)),
    mu=st.floats(0.05, 1.0),
    lag=st.sampled_from(jc.LAG_OPTIONS),
    transient=st.booleans(),
)
def test_no_nan_in_the_valid_domain(system, tau, n, p0, iw, mu, lag, transient):
    s = jc.replace(
        system,
        {
            "contact.tractive_ratio": tau,
            "contact.d_over_a": n,
            "contact.normal_load": p0,
            "wheel.inertia": iw,
            "contact.friction": mu,
            "model.lag": lag,
            "model.transient": transient,
        },
    )
    v = np.array([[0.5], [10.0], [120.0]])
    lam = np.array([[1e-3, 0.02, 0.3, 10.0]])
    w, g = _w1_and_gradient(s, v, lam)
    assert np.all(np.isfinite(np.asarray(w)))
    assert all(np.all(np.isfinite(np.asarray(x))) for x in jax.tree_util.tree_leaves(g))


@jax.jit
def _w1_and_gradient(s, v, lam):
    """W1 on the grid and the gradient of the sum of its real part: one program per model option (the
    examples above differ in values and in the static options only)."""
    return jc.w1(s, v, lam), jax.grad(lambda s: jnp.sum(jnp.real(jc.w1(s, v, lam))))(s)


def test_linear_in_ripple_amplitude(system):
    w_a = jc.w1(system, SPEEDS[:, None], WAVES[None, :])
    w_b = jc.w1(jc.replace(system, {"ripple.amplitude": 5e-6}), SPEEDS[:, None], WAVES[None, :])
    np.testing.assert_allclose(w_b, w_a / 10, rtol=1e-13)


def test_growth_exponent_and_passes_by_hand(system):
    from jaxcorr.contact import geometry

    v, lam = 30.0, 0.06
    w = complex(jc.w1(system, v, lam))
    b = float(geometry(system).b)
    kappa = 1e-9 / (7800.0 * 2 * b * v)
    r = float(jc.growth_exponent(system, v, lam))
    assert r == pytest.approx(-kappa * w.real / 50e-6, rel=1e-13)
    n = float(jc.passes_to_grow(system, v, lam, 5e-6, 50e-6))
    if r > 0:
        assert n == pytest.approx(np.log(10) / r, rel=1e-13)
        # exp(n r) reaches the target
        assert 5e-6 * np.exp(n * r) == pytest.approx(50e-6, rel=1e-12)
    # an Archard coefficient converts via k_E = rho k_w / (mu H)
    r2 = float(jc.growth_exponent(system, v, lam, jc.EnergyWear(coefficient=7800 * 1e-4 / (0.4 * 2.65e9))))
    assert r2 == pytest.approx(r * (7800 * 1e-4 / (0.4 * 2.65e9)) / 1e-9, rel=1e-12)
    decaying = jc.replace(system, {"model.lag": "trailing_edge"})
    lam_d = np.linspace(0.02, 0.2, 50)
    rr = np.asarray(jc.growth_exponent(decaying, v, lam_d))
    nn = np.asarray(jc.passes_to_grow(decaying, v, lam_d, 5e-6, 50e-6))
    assert np.all(np.isinf(nn[rr <= 0])) and np.all(np.isfinite(nn[rr > 0]))


def test_float32_path(system):
    v = SPEEDS.astype(np.float32)
    lam = WAVES.astype(np.float32)
    m32 = jc.growth_map(system, v, lam)
    m64 = jc.growth_map(system, SPEEDS, WAVES)
    assert m32.re_w1.dtype == jnp.float32
    np.testing.assert_allclose(
        m32.re_w1, m64.re_w1, rtol=2e-4, atol=2e-4 * float(jnp.max(jnp.abs(m64.re_w1)))
    )
    np.testing.assert_allclose(m32.dominant_wavelength, m64.dominant_wavelength, rtol=1e-3)


def test_map_input_validation(system):
    with pytest.raises(ValueError, match="strictly increasing"):
        jc.growth_map(system, SPEEDS, WAVES[::-1])
    with pytest.raises(ValueError, match="speeds"):
        jc.growth_map(system, -SPEEDS, WAVES)
    with pytest.raises(ValueError, match="at least 3"):
        jc.growth_map(system, SPEEDS, WAVES[:2])
    with pytest.raises(ValueError, match="1-D"):
        jc.growth_map(system, SPEEDS[:, None], WAVES)
