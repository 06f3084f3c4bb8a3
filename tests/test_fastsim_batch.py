"""The batch FASTSIM on the patch's element tables (jaxcorr.creep.fastsim.fastsim_batch, fastsim_forces)
against the map-forming march of fastsim (Kalker 1982, "A fast algorithm for the simplified theory of
rolling contact", Vehicle System Dynamics 11): both pressure shapes, patches of varying size and aspect,
an odd strip count, and derivatives (forward, reverse, central finite differences)."""

import jax
import jax.numpy as jnp
import numpy as np
import pytest

from jaxcorr.creep import fastsim as fs

G, NU, MU = 8e10, 0.28, 0.3
run = jax.jit(fs.fastsim, static_argnames=("nx", "ny", "flexibility", "pressure_shape"))


@pytest.mark.parametrize("shape", fs.PRESSURE_OPTIONS)
def test_batch_matches_maps_on_varying_patches(shape):
    rng = np.random.default_rng(3)
    n = 4
    xi = rng.uniform(-2e-3, 2e-3, n)
    eta = rng.uniform(-1e-3, 1e-3, n)
    phi = rng.uniform(-1.0, 1.0, n)
    load = rng.uniform(5e4, 1.5e5, n)
    a = rng.uniform(3e-3, 8e-3, n)
    b = rng.uniform(2e-3, 9e-3, n)
    batch = fs.fastsim_batch(xi, eta, phi, load, a, b, MU, G, NU, nx=9, ny=7, pressure_shape=shape)
    for k in range(n):
        one = run(xi[k], eta[k], phi[k], load[k], a[k], b[k], MU, G, NU, nx=9, ny=7, pressure_shape=shape)
        area = jnp.sum(jnp.where(one.slip, one.fraction, 0.0)) * one.grid.dx * one.grid.dy
        assert float(batch.slip_area[k]) == pytest.approx(float(area), rel=1e-12)
        for name in ("fx", "fy", "mz", "power"):
            assert float(getattr(batch, name)[k]) == pytest.approx(float(getattr(one, name)), rel=1e-12)


def test_patch_tables_are_the_unit_patch_elements():
    t = fs.patch_tables(6, 5, "elliptic")
    grid = fs.patch_grid(1.0, 1.0, 6, 5)
    pe = fs.element_pressure(1.0, 1.0, 1.0, grid.x[None, :], grid.y[:, None], grid.dx, "elliptic")
    peak = fs.pressure(1.0, 1.0, 1.0, 0.0, 0.0, "elliptic")
    np.testing.assert_allclose(t.pressure, np.asarray(pe.mean / peak), rtol=1e-15, atol=0)
    np.testing.assert_allclose(t.area, np.asarray(pe.fraction) * float(grid.dx * grid.dy), rtol=1e-15)
    assert t.step.shape == (5, 6) and np.all(t.step >= 0) and np.all(t.step <= float(grid.dx) + 1e-15)


@pytest.mark.parametrize("shape", fs.PRESSURE_OPTIONS)
def test_forces_derivatives_match_maps_and_finite_differences(shape):
    v0 = jnp.asarray([8e-4, -3e-4, 0.6, 1e5, 6e-3, 4e-3, MU])

    def forces(v):
        r = fs.fastsim_forces(*v, G, NU, nx=8, ny=5, pressure_shape=shape)
        return jnp.stack([r.fx, r.fy, r.mz, r.power])

    def maps(v):
        r = fs.fastsim(*v, G, NU, nx=8, ny=5, pressure_shape=shape)
        return jnp.stack([r.fx, r.fy, r.mz, r.power])

    rev = np.asarray(jax.jit(jax.jacrev(forces))(v0))
    fwd = np.asarray(jax.jit(jax.jacfwd(forces))(v0))
    ref = np.asarray(jax.jit(jax.jacrev(maps))(v0))
    scale = np.max(np.abs(ref), axis=1)  # per output
    f = jax.jit(forces)
    fd = np.empty_like(ref)
    for k in range(7):
        h = 1e-6 * abs(float(v0[k]))
        e = jnp.zeros(7).at[k].set(h)
        fd[:, k] = (np.asarray(f(v0 + e)) - np.asarray(f(v0 - e))) / (2 * h)
    for row in range(4):
        np.testing.assert_allclose(rev[row], ref[row], rtol=0, atol=1e-12 * scale[row])
        np.testing.assert_allclose(fwd[row], ref[row], rtol=0, atol=1e-12 * scale[row])
        np.testing.assert_allclose(rev[row], fd[row], rtol=0, atol=1e-5 * scale[row])


def test_batch_no_nan_gradient_at_zero_creepage_and_full_saturation():
    def total(v):
        r = fs.fastsim_forces(v[0], v[1], v[2], 1e5, 6e-3, 4e-3, MU, G, NU, nx=6, ny=4)
        return r.fx + r.fy + r.mz + r.power + r.slip_area

    for creep in ((0.0, 0.0, 0.0), (5.0, 5.0, 100.0)):
        g = jax.grad(total)(jnp.asarray(creep))
        assert np.all(np.isfinite(np.asarray(g)))


def test_batch_compiled_with_reassociation_matches_the_plain_program_and_differentiates():
    """The top-level batch is compiled with reassociation allowed (jaxcorr._compile); inside another
    trace it is the plain program. Both give the same forces, and its gradient goes through the second."""
    rng = np.random.default_rng(5)
    n = 64
    xi, eta = rng.uniform(-3e-3, 3e-3, n), rng.uniform(-2e-3, 2e-3, n)
    phi, load = rng.uniform(-2.0, 2.0, n), rng.uniform(5e4, 1.5e5, n)
    a, b = 6e-3 * (load / 1e5) ** (1 / 3), 4e-3 * (load / 1e5) ** (1 / 3)

    def batch(xi):
        return fs.fastsim_batch(xi, eta, phi, load, a, b, MU, G, NU, nx=8, ny=6)

    top = batch(xi)
    nested = jax.jit(batch)(xi)
    for name in fs.Forces._fields:
        np.testing.assert_allclose(getattr(top, name), getattr(nested, name), rtol=1e-13, atol=0)
    g = jax.grad(lambda v: jnp.sum(batch(v).fx))(jnp.asarray(xi))
    h = 1e-9
    k = 3
    e = np.zeros(n)
    e[k] = h
    fd = (float(jnp.sum(batch(xi + e).fx)) - float(jnp.sum(batch(xi - e).fx))) / (2 * h)
    assert float(g[k]) == pytest.approx(fd, rel=1e-6)
