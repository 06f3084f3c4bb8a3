import jax
import jax.numpy as jnp
import numpy as np
import pytest

import jaxcorr as jc
from jaxcorr.receptances import grid_table, tabulated
from jaxcorr.receptances.tabulate import N_TABLE, hermite_interpolate


def test_table_interpolation_matches_exact_receptance():
    track = jc.load_preset("grassie_br_concrete").track
    w = 2 * np.pi * np.geomspace(50.0, 3000.0, 20011)  # dense: resolves the pinned-pinned peak
    exact = np.asarray(jc.receptance(track, w))
    table = grid_table(track, w.min(), w.max())
    approx = np.asarray(hermite_interpolate(table, w))
    err = np.abs(approx / exact - 1)
    assert np.max(err) < 1e-6  # measured 5.1e-7, at the pinned-pinned feature
    assert np.max(err[np.abs(w / (2 * np.pi) - 945) > 20]) < 1e-8  # measured 3.9e-9
    mid = jc.DiscreteTrack(**{**track.__dict__, "position": 0.35})
    exact = np.asarray(jc.receptance(mid, w))
    approx = np.asarray(hermite_interpolate(grid_table(mid, w.min(), w.max()), w))
    err = np.abs(approx / exact - 1)
    assert np.max(err) < 5e-5  # measured 2.5e-5, at the pinned-pinned peak
    assert np.max(err[np.abs(w / (2 * np.pi) - 945) > 20]) < 1e-7  # measured 6.2e-8


def test_discrete_map_equals_pointwise_w1():
    s = jc.load_preset("grassie_br_concrete")
    assert tabulated(s.track) and not tabulated(jc.load_preset("afferrante2009").track)
    speeds, waves = np.linspace(10, 60, 41), np.linspace(0.02, 0.2, 451)  # large enough to tabulate
    assert speeds.size * waves.size > 4 * N_TABLE
    m = jc.growth_map(s, speeds, waves)
    exact = np.asarray(jc.w1(s, speeds[:, None], waves[None, :])).real
    np.testing.assert_allclose(m.re_w1, exact, rtol=5e-5, atol=1e-7 * np.max(np.abs(exact)))


@pytest.mark.slow
def test_discrete_map_through_the_table_is_differentiable():
    # ~25 s of compilation; the default run differentiates discrete-track objectives in test_objectives
    s = jc.load_preset("grassie_br_concrete")
    speeds, waves = np.linspace(10, 60, 41), np.linspace(0.02, 0.2, 451)
    assert speeds.size * waves.size > 4 * N_TABLE
    f = lambda s: jc.growth_map(s, speeds, waves).re_w1[3, 20]
    g = float(jax.grad(f)(s).track.pad_stiffness)
    kp = s.track.pad_stiffness
    fd = (
        f(jc.replace(s, {"track.pad_stiffness": kp * (1 + 1e-6)}))
        - f(jc.replace(s, {"track.pad_stiffness": kp * (1 - 1e-6)}))
    ) / (2e-6 * kp)
    assert g == pytest.approx(float(fd), rel=1e-6)


@jax.jit
def exact_slope(system, speed, wavelength):
    """d Re(W1) / d lambda (W/m) of the exact W1, one compiled program for every speed."""
    return jax.grad(lambda lam: jc.w1(system, speed, lam).real)(wavelength)


def test_refinement_finds_the_exact_minimiser():
    """On the discrete track Newton runs on central differences of the exact W1 (the grid, below the
    table's size, is exact too). The minimiser agrees with a bounded scalar minimisation of the exact W1,
    and the exact slope there (automatic differentiation) vanishes to round-off of the curvature."""
    from scipy.optimize import minimize_scalar

    s = jc.load_preset("grassie_br_concrete")
    speeds, waves = np.array([15.0, 30.0, 45.0]), np.linspace(0.02, 0.2, 181)
    m = jc.growth_map(s, speeds, waves)
    cell = waves[1] - waves[0]
    for k, v in enumerate(speeds):
        i = int(np.argmin(np.asarray(m.re_w1[k])))
        if i in (0, len(waves) - 1):
            continue
        res = minimize_scalar(
            lambda lam: float(jc.w1(s, v, lam).real),
            bounds=(waves[i - 1], waves[i + 1]),
            method="bounded",
            options=dict(xatol=1e-12),
        )
        lam_star = float(m.dominant_wavelength[k])
        assert lam_star == pytest.approx(res.x, rel=1e-6)
        assert float(m.min_re_w1[k]) == pytest.approx(res.fun, rel=1e-10)
        slope = float(exact_slope(s, v, lam_star))
        # the curvature from the exact slope's central difference: its second derivative would compile
        # a program of its own for nothing the check needs
        delta = 1e-3 * cell
        curvature = float(exact_slope(s, v, lam_star + delta) - exact_slope(s, v, lam_star - delta)) / (
            2 * delta
        )
        assert curvature > 0
        assert abs(slope) < 1e-8 * curvature * cell  # measured 1e-12 to 2e-10


@pytest.mark.parametrize("weighted", [False, True])
def test_objective_grid_and_newton_in_one_loop_equal_the_two_stages(weighted):
    """On grids smaller than the table the objectives evaluate the grid (in chunks) and the Newton passes
    with one W1 inside one loop; that is the grid followed by the refinement, to round-off."""
    from jaxcorr import _worst

    s = jc.load_preset("grassie_br_concrete")
    speeds, band = np.linspace(15.0, 40.0, 6), np.linspace(0.03, 0.30, 91)  # the notebooks' shapes
    coeffs = np.array([1.0, 1.0, 2.0, 4.0, 8.0, 4.0]) / 20.0 if weighted else None
    found = _worst.locate(s, speeds, coeffs, band)

    @jax.jit
    def two_stages(s, band):
        re_t = _worst.grid(s, speeds, band)
        if weighted:
            fun = lambda x, y, t: _worst.weighted_re_w1(x, speeds, coeffs, y, t)
            return _worst.refine_point(s, fun, band, re_t @ coeffs)
        one = lambda v, row: _worst.refine_point(s, lambda x, y, t: _worst.point_re_w1(x, v, y, t), band, row)
        return jax.vmap(one)(speeds, re_t.T)

    lam, value, interior, width = (np.asarray(v) for v in two_stages(s, jnp.asarray(band)))
    if not weighted:
        k = int(np.argmin(value))
        assert int(found.speed_index) == k
        lam, value, interior, width = lam[k], value[k], interior[k], width[k]
    assert float(found.wavelength) == pytest.approx(float(lam), rel=1e-11)
    assert float(found.value) == pytest.approx(float(value), rel=1e-13)
    assert float(found.interior) == float(interior) == 1.0
    assert float(found.width) == pytest.approx(float(width), rel=1e-14)
