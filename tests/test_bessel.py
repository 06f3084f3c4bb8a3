import jax
import jax.numpy as jnp
import numpy as np
import pytest
import scipy.special as sp
from jax.test_util import check_grads

import jaxcorr as jc
from jaxcorr.bessel import j0_j1, j1_over_x

X = np.linspace(0.0, 60.0, 60001)


def test_values_float64_against_scipy():
    assert np.max(np.abs(np.asarray(jc.j0(X)) - sp.j0(X))) <= 1e-13
    assert np.max(np.abs(np.asarray(jc.j1(X)) - sp.j1(X))) <= 1e-13


def test_first_derivatives_float64_against_scipy():
    d0 = jax.vmap(jax.grad(jc.j0))(X)
    d1 = jax.vmap(jax.grad(jc.j1))(X)
    assert np.max(np.abs(np.asarray(d0) + sp.j1(X))) <= 1e-13
    assert np.max(np.abs(np.asarray(d1) - sp.jvp(1, X))) <= 1e-13


def test_second_derivatives_against_scipy():
    x = X[::7]
    d2 = jax.vmap(jax.grad(jax.grad(jc.j0)))(x)
    assert np.max(np.abs(np.asarray(d2) - sp.jvp(0, x, 2))) <= 1e-13
    d2 = jax.vmap(jax.grad(jax.grad(jc.j1)))(x)
    assert np.max(np.abs(np.asarray(d2) - sp.jvp(1, x, 2))) <= 1e-13


def test_beyond_60_uses_hankel_form():
    x = np.linspace(60, 500, 5001)
    assert np.max(np.abs(np.asarray(jc.j0(x)) - sp.j0(x))) <= 1e-14
    assert np.max(np.abs(np.asarray(jc.j1(x)) - sp.j1(x))) <= 1e-14


def test_float32():
    x = X.astype(np.float32)
    ref = x.astype(np.float64)
    v0, v1 = jc.j0(x), jc.j1(x)
    assert v0.dtype == jnp.float32 and v1.dtype == jnp.float32
    assert np.max(np.abs(np.asarray(v0, float) - sp.j0(ref))) <= 1e-6
    assert np.max(np.abs(np.asarray(v1, float) - sp.j1(ref))) <= 1e-6
    d0 = jax.vmap(jax.grad(jc.j0))(x)
    d1 = jax.vmap(jax.grad(jc.j1))(x)
    assert d0.dtype == jnp.float32
    assert np.max(np.abs(np.asarray(d0, float) + sp.j1(ref))) <= 1e-6
    assert np.max(np.abs(np.asarray(d1, float) - sp.jvp(1, ref))) <= 1e-6


def test_exact_at_zero_with_derivatives():
    # Taylor series: J0 = 1 - x^2/4 + x^4/64, J1 = x/2 - x^3/16
    assert jc.j0(0.0) == 1.0 and jc.j1(0.0) == 0.0
    g = jax.grad
    assert g(jc.j0)(0.0) == 0.0
    assert g(jc.j1)(0.0) == 0.5
    assert g(g(jc.j0))(0.0) == pytest.approx(-0.5, abs=1e-15)
    assert g(g(jc.j1))(0.0) == 0.0
    assert g(g(g(jc.j1)))(0.0) == pytest.approx(-6 / 16, abs=1e-14)
    assert g(g(g(g(jc.j0))))(0.0) == pytest.approx(24 / 64, abs=1e-14)
    assert j1_over_x(0.0) == 0.5


def test_symmetry():
    x = np.linspace(0.0, 40.0, 4001)
    np.testing.assert_array_equal(np.asarray(jc.j0(-x)), np.asarray(jc.j0(x)))
    np.testing.assert_array_equal(np.asarray(jc.j1(-x)), -np.asarray(jc.j1(x)))
    np.testing.assert_array_equal(jax.vmap(jax.grad(jc.j1))(-x), jax.vmap(jax.grad(jc.j1))(x))


def test_j1_over_x_and_its_derivative():
    x = np.linspace(1e-6, 60, 20001)
    assert np.max(np.abs(np.asarray(j1_over_x(x)) - sp.j1(x) / x)) <= 1e-14
    d = jax.vmap(jax.grad(j1_over_x))(x)
    assert np.max(np.abs(np.asarray(d) + sp.jv(2, x) / x)) <= 1e-14


def test_transforms_jit_vmap_and_integer_input():
    x = jnp.linspace(0, 30, 301).reshape(7, 43)
    np.testing.assert_allclose(jax.jit(jc.j0)(x), sp.j0(np.asarray(x)), atol=1e-14)
    np.testing.assert_allclose(jax.vmap(jc.j1)(x), sp.j1(np.asarray(x)), atol=1e-14)
    assert jc.j0(3).dtype == jnp.float64
    # the pair shares its evaluation with the single functions; compiled as different programs, recent
    # XLA may contract their multiply-adds differently: equal to a few ulps of O(1) values
    a, b = j0_j1(x)
    np.testing.assert_allclose(a, jc.j0(x), rtol=0, atol=8 * np.finfo(float).eps)
    np.testing.assert_allclose(b, jc.j1(x), rtol=0, atol=8 * np.finfo(float).eps)


@pytest.mark.parametrize("x0", [0.0, 0.3, 7.999, 8.0, 8.001, 25.0, 59.0])
def test_check_grads_and_modes(x0):
    check_grads(jc.j0, (x0,), order=2, modes=("fwd", "rev"), atol=1e-7, rtol=1e-7)
    check_grads(jc.j1, (x0,), order=2, modes=("fwd", "rev"), atol=1e-7, rtol=1e-7)
    x = jnp.array([x0, x0 + 1.0])
    np.testing.assert_allclose(jax.jacfwd(jc.j1)(x), jax.jacrev(jc.j1)(x), atol=1e-15)


def test_continuity_at_branch_split():
    x = np.nextafter(8.0, [0.0, 20.0])
    v = np.asarray(jc.j0(x))
    assert abs(v[0] - v[1]) < 1e-14
