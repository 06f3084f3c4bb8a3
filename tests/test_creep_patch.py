"""The fixed-patch variant of the linearised transient FASTSIM (``patch_follows_load = False``, the
``model.creep_patch = "fixed"`` ablation of the X2 field study): its zeta -> 0 limit is the derivative of
steady FASTSIM with the semi-axes held at their mean size, and in full stick the load does not reach the
force at all (the stick traction xi (h - x) / L does not depend on the pressure)."""

import jax
import jax.numpy as jnp
import numpy as np

from jaxcorr.creep import fastsim as fs
from jaxcorr.creep import linear_transient as lt

A, B, N, MU, G, NU = 6e-3, 4e-3, 1e5, 0.3, 8e10, 0.28
ZETA = np.array([0.1, 0.5, 2.0, 5.0])
NX, NY, SHAPE = 16, 6, "parabolic"


def test_fixed_patch_zero_frequency_is_the_steady_derivative_at_fixed_axes():
    xi0, eta, phi = 8e-4, 3e-4, 0.6
    grid = fs.patch_grid(A, B, NX, NY)
    flex = fs.flexibilities(xi0, eta, phi, A, B, G, NU, "three")

    def fx(e):  # steady FASTSIM at the load N (1 + e), the semi-axes and flexibilities fixed
        return fs.fastsim_on_grid(xi0, eta, phi, N * (1 + e), A, B, MU, flex, grid, pressure_shape=SHAPE).fx

    want = float(jax.jacfwd(fx)(jnp.zeros(())))
    fixed = lt.linear_transient(
        xi0, eta, phi, N, A, B, MU, G, NU, ZETA, nx=NX, ny=NY, pressure_shape=SHAPE, patch_follows_load=False
    )
    np.testing.assert_allclose(float(fixed.load_steady.fx), want, rtol=1e-10)
    hertz = lt.linear_transient(xi0, eta, phi, N, A, B, MU, G, NU, ZETA, nx=NX, ny=NY, pressure_shape=SHAPE)
    # the option has teeth: the patch that follows the load changes the response
    assert abs(float(hertz.load_steady.fx) / want - 1) > 0.05
    np.testing.assert_allclose(np.asarray(fixed.mean.fx), np.asarray(hertz.mean.fx), rtol=1e-12)


def test_fixed_patch_in_full_stick_the_load_does_not_reach_the_force():
    fixed = lt.linear_transient(
        1e-8, 0.0, 0.0, N, A, B, MU, G, NU, ZETA, nx=NX, ny=NY, pressure_shape=SHAPE, patch_follows_load=False
    )
    assert np.max(np.abs(np.asarray(fixed.load.fx))) < 1e-12 * abs(float(fixed.mean.fx)) + 1e-30
