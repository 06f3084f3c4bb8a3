"""Transient FASTSIM and the rolling transfer functions: constant input gives steady FASTSIM exactly, the
march equals an independent NumPy loop, the transfer ratios tend to 1 as zeta -> 0 and are linear."""

import fastsim_reference as ref
import jax
import jax.numpy as jnp
import numpy as np
import pytest

import jaxcorr as jc
from jaxcorr.creep import fastsim as fs
from jaxcorr.creep import transfer as tf
from jaxcorr.creep.transient import covering_grid, transient_fastsim

A, B, N, MU, G, NU = 6e-3, 4e-3, 1e5, 0.3, 8e10, 0.28
march = jax.jit(transient_fastsim, static_argnames=("flexibility", "pressure_shape"))


@pytest.mark.parametrize("shape", fs.PRESSURE_OPTIONS)
@pytest.mark.parametrize("kind", fs.FLEXIBILITY_OPTIONS)
def test_constant_input_is_steady_fastsim(shape, kind):
    grid = covering_grid(1.02 * A, 1.02 * B, 2 * A / 12, 2 * B / 8)
    xi, eta, phi = 1e-3, 3e-4, 0.5
    n = grid.x.shape[0] + 3
    out = march(
        jnp.full(n, xi),
        jnp.full(n, eta),
        jnp.full(n, phi),
        jnp.full(n, N),
        A,
        B,
        N,
        MU,
        G,
        NU,
        grid,
        20.0,
        flexibility=kind,
        pressure_shape=shape,
    )
    st = fs.fastsim_on_grid(
        xi,
        eta,
        phi,
        N,
        A,
        B,
        MU,
        fs.flexibilities(xi, eta, phi, A, B, G, NU, kind),
        grid,
        20.0,
        pressure_shape=shape,
        release=True,
    )
    f = out.final
    np.testing.assert_array_equal(np.asarray(f.slip), np.asarray(st.slip))
    for name in ("fx", "fy", "mz", "power", "centroid"):
        assert float(getattr(f, name)) == pytest.approx(float(getattr(st, name)), rel=1e-12)
    scale = float(jnp.abs(st.traction_x).max())
    np.testing.assert_allclose(
        np.asarray(f.traction_x), np.asarray(st.traction_x), rtol=0, atol=1e-12 * scale
    )
    np.testing.assert_allclose(
        np.asarray(f.traction_y), np.asarray(st.traction_y), rtol=0, atol=1e-12 * scale
    )
    np.testing.assert_allclose(
        np.asarray(f.wear), np.asarray(st.wear), rtol=1e-12, atol=1e-12 * float(st.wear.max())
    )
    # after the first material has left the grid the history is constant
    assert np.ptp(np.asarray(out.history.fx[-3:])) <= 1e-12 * abs(float(st.fx))


@pytest.mark.parametrize("shape", fs.PRESSURE_OPTIONS)
def test_varying_input_matches_numpy_loop(shape):
    grid = covering_grid(1.05 * A, 1.05 * B, 2 * A / 8, 2 * B / 6)
    n = 24
    t = np.arange(n)
    load = N * (1 + 0.12 * np.sin(0.7 * t))
    xi = 1e-3 * (1 + 0.5 * np.cos(0.4 * t))
    eta = 2e-4 * np.sin(0.3 * t)
    phi = 0.4 + 0.2 * np.cos(0.5 * t)
    out = march(
        jnp.asarray(xi),
        jnp.asarray(eta),
        jnp.asarray(phi),
        jnp.asarray(load),
        A,
        B,
        N,
        MU,
        G,
        NU,
        grid,
        15.0,
        pressure_shape=shape,
    )

    def flex_of(xi_k, eta_k, phi_k, a, b):
        return tuple(float(v) for v in fs.flexibilities(xi_k, eta_k, phi_k, a, b, G, NU, "three"))

    o = ref.transient(
        xi,
        eta,
        phi,
        load,
        A,
        B,
        N,
        MU,
        flex_of,
        np.asarray(grid.x),
        np.asarray(grid.y),
        float(grid.dx),
        float(grid.dy),
        shape,
        15.0,
    )
    h = out.history
    for name in ("fx", "fy", "mz", "power", "centroid"):
        np.testing.assert_allclose(
            np.asarray(getattr(h, name)), o[name], rtol=1e-12, atol=1e-12 * np.abs(o[name]).max()
        )
    np.testing.assert_allclose(
        np.asarray(h.wear_exit), o["wear_exit"], rtol=1e-12, atol=1e-12 * o["wear_exit"].max()
    )
    scale = np.abs(o["px"]).max()
    np.testing.assert_allclose(np.asarray(out.final.traction_x), o["px"], rtol=0, atol=1e-12 * scale)


def test_transient_gradient_is_finite():
    grid = covering_grid(1.05 * A, 1.05 * B, 2 * A / 8, 2 * B / 6)
    n = 20

    def total(amp):
        load = N * (1 + amp * jnp.cos(0.5 * jnp.arange(n)))
        h = transient_fastsim(
            jnp.full(n, 1e-3), jnp.zeros(n), jnp.zeros(n), load, A, B, N, MU, G, NU, grid
        ).history
        return jnp.sum(h.fx) + jnp.sum(h.power)

    g = jax.jit(jax.grad(total))(0.0)
    assert np.isfinite(float(g)) and float(g) != 0.0


@pytest.fixture(scope="module")
def system():
    return jc.load_preset("afferrante2009")


@pytest.fixture(scope="module")
def small_zeta(system):
    a0 = float(jc.contact.geometry(system).a0)
    zeta = np.array([0.1, 0.2])
    return zeta, tf.rolling_transfer(
        system, 4 * np.pi * a0 / zeta, "load", nx=16, ny=6, pressure_shape="parabolic"
    )


def stored_energy_lag(system, nx=16, ny=6):
    """(V / 2 a0) (dE/dN) / (dP/dN) at V = 1 m/s: the first-order lag of the instantaneous dissipation P
    behind the quasi-steady one per unit zeta that the elastic energy E = sum L p^2 / 2 dA stored in the
    patch gives (P = creepage power - dE/dt, omega = zeta V / (2 a0)); steady FASTSIM by central
    differences of the load at the mean creepage, the released energy booked."""
    s = tf.setup(system)
    grid = covering_grid(s.a0 * 1.01 ** (1 / 3), s.b * 1.01 ** (1 / 3), 2 * s.a0 / nx, 2 * s.b / ny)
    xi0 = tf.mean_creepage(s, grid, "three", "parabolic")

    def energy_and_power(e):
        load = s.load * (1 + e)
        a, b = s.a0 * (1 + e) ** (1 / 3), s.b * (1 + e) ** (1 / 3)
        flex = fs.flexibilities(xi0, s.eta, s.phi, a, b, s.shear_modulus, s.poisson_ratio)
        r = fs.fastsim_on_grid(
            xi0, s.eta, s.phi, load, a, b, s.friction, flex, grid, pressure_shape="parabolic", release=True
        )
        area = r.fraction * grid.dx * grid.dy
        return float(jnp.sum(area * (flex[0] * r.traction_x**2 + flex[1] * r.traction_y**2)) / 2), float(
            r.power
        )

    (e1, p1), (e0, p0) = energy_and_power(1e-4), energy_and_power(-1e-4)
    return (e1 - e0) / (p1 - p0) / (2 * s.a0)


def test_transfer_tends_to_one(system, small_zeta):
    """All four ratios -> 1 as zeta -> 0, with a deviation proportional to zeta (first order). The
    dissipation, which books the energy the material carries out of the patch at the instant it leaves,
    also lags by the rate of the stored elastic energy: its deviation is below zeta (1 + that lag)."""
    zeta, r = small_zeta
    lag = stored_energy_lag(system)
    assert 0.5 < lag < 1.5  # the stored energy's share is of order one at the preset's tractive ratio
    for name in ("force", "dissipation", "centroid", "wear"):
        dev = np.abs(getattr(r, name) - 1)
        assert np.all(dev < zeta * (1 + lag if name == "dissipation" else 1)), name
        assert dev[0] / dev[1] == pytest.approx(0.5, abs=0.1), name
    assert np.all(np.imag(r.dissipation) < 0)  # the dissipation lags
    assert r.zeta == pytest.approx(zeta, rel=1e-12)


@pytest.mark.parametrize("drive", tf.DRIVE_OPTIONS)
def test_transfer_is_linear(system, drive):
    a0 = float(jc.contact.geometry(system).a0)
    lam = 4 * np.pi * a0 / np.array([0.5, 1.0])
    kw = {"nx": 16, "ny": 6, "pressure_shape": "parabolic"}
    r1 = tf.rolling_transfer(system, lam, drive, amplitude=0.01, **kw)
    r2 = tf.rolling_transfer(system, lam, drive, amplitude=0.005, **kw)
    # the instantaneous dissipation books the energy leaving the patch at the step the trailing edge
    # passes an element edge, a kink whose share of the first harmonic is of order e (7.5e-3 at e = 0.01,
    # zeta = 1, on a ratio of 1.4): its linearity is checked at e = 0.001 against the linearised law
    # (tests/test_linear_transient.py::test_matches_rolling_transfer, within 20 e^2)
    for name in ("force", "wear"):
        # 16 elements: the patch boundary crossing element centres leaves 2e-3 (load drive, zeta = 1)
        assert np.abs(getattr(r1, name) - getattr(r2, name)).max() < 5e-3, name
    assert r1.creepage == pytest.approx(r2.creepage, rel=1e-12)


def test_mean_creepage_gives_the_tractive_force(system):
    s = tf.setup(system)
    grid = covering_grid(s.a0, s.b, 2 * s.a0 / 16, 2 * s.b / 6)
    xi0 = tf.mean_creepage(s, grid)
    r = fs.fastsim_on_grid(
        xi0,
        0.0,
        0.0,
        s.load,
        s.a0,
        s.b,
        s.friction,
        fs.flexibilities(xi0, 0.0, 0.0, s.a0, s.b, s.shear_modulus, s.poisson_ratio),
        grid,
    )
    assert float(r.fx) == pytest.approx(s.tractive_ratio * s.friction * s.load, rel=1e-10)


@pytest.mark.parametrize(
    "kwargs, name",
    [
        ({"drive": "speed"}, "drive"),
        ({"amplitude": 0.0}, "amplitude"),
        ({"nx": 0}, "nx"),
        ({"nx": 4, "ny": 2}, "nx"),
    ],
)
def test_bad_transfer_input(system, kwargs, name):
    with pytest.raises(ValueError, match=name):
        tf.rolling_transfer(system, 0.05, **{"drive": "load", **kwargs})


def test_compare_writes_numbers(system, tmp_path):
    from jaxcorr.coupling import lag_factor
    from jaxcorr.creep.compare import compare, write_csv

    r = compare(system, zetas=(0.5, 1.0), nx=24, ny=4)
    assert np.all(np.isfinite(r["load_wear"])) and np.all(np.isfinite(r["creepage_dissipation"]))
    phi = np.array([0.5, 1.0]) / 2 * (1 - 0.1 / 2)
    np.testing.assert_allclose(r["lag_trailing_edge"], np.exp(1j * phi), rtol=1e-12)
    np.testing.assert_allclose(r["lag_paper"], np.asarray(lag_factor("paper", jnp.asarray([0.5, 1.0]), 0.1)))
    g = jc.contact.geometry(system)
    np.testing.assert_allclose(
        r["carter_q_p"],
        np.asarray(jc.contact.transient_functions(jnp.asarray([0.5, 1.0]), g.alpha)[0]),
        rtol=1e-12,
    )
    write_csv(r, tmp_path / "t.csv")
    lines = (tmp_path / "t.csv").read_text().splitlines()
    assert len(lines) == 3 and lines[0].startswith("zeta,load_force_abs")


def test_exit_release_books_the_springs_energy():
    """A single element whose material leaves the contact with traction q books L q^2 / 2 per unit area
    (per direction); a share that stays books nothing; where the contact grows nothing either."""
    q, r, ell = 1.3e6, -0.4e6, 2.0e-11
    assert float(fs.exit_release(q, r, 1.0, 0.0, ell, 3 * ell)) == pytest.approx(
        ell * q * q / 2 + 3 * ell * r * r / 2, rel=1e-15
    )
    assert float(fs.exit_release(q, r, 0.7, 0.2, ell, ell)) == pytest.approx(0.5 * ell * (q * q + r * r) / 2)
    assert float(fs.exit_release(q, r, 1.0, 1.0, ell, ell)) == 0.0
    assert float(fs.exit_release(q, r, 0.3, 0.6, ell, ell)) == 0.0


@pytest.mark.parametrize("shape", fs.PRESSURE_OPTIONS)
def test_release_is_the_energy_leaving_the_steady_patch(shape):
    """Steady FASTSIM with the release booked minus without it, in power and wear, is the closed form
    V dy sum_i max(f_{i-1} - f_i, 0) (L1 px_{i-1}^2 + L2 py_{i-1}^2) / 2 of the steady tractions (NumPy)."""
    grid = covering_grid(1.02 * A, 1.02 * B, 2 * A / 12, 2 * B / 8)
    xi, eta, phi, speed = 1e-3, 3e-4, 0.5, 20.0
    flex = fs.flexibilities(xi, eta, phi, A, B, G, NU)
    run = [
        fs.fastsim_on_grid(xi, eta, phi, N, A, B, MU, flex, grid, speed, pressure_shape=shape, release=r)
        for r in (False, True)
    ]
    px, py, f = (np.asarray(v) for v in (run[0].traction_x, run[0].traction_y, run[0].fraction))
    l1, l2 = float(flex[0]), float(flex[1])
    gone = np.maximum(f[:, :-1] - f[:, 1:], 0.0) * (l1 * px[:, :-1] ** 2 + l2 * py[:, :-1] ** 2) / 2
    assert gone.sum() > 0 and np.abs(px[:, -1]).max() == 0  # released inside the grid
    dy = float(grid.dy)
    assert float(run[1].power - run[0].power) == pytest.approx(speed * dy * gone.sum(), rel=1e-10)
    depth = fs.WEAR_COEFFICIENT * gone.sum(axis=1) / (MU * fs.HARDNESS)
    np.testing.assert_allclose(
        np.asarray(run[1].wear - run[0].wear), depth, rtol=1e-10, atol=1e-12 * depth.max()
    )
    for name in ("fx", "fy", "mz"):
        assert float(getattr(run[1], name)) == float(getattr(run[0], name))


@pytest.mark.parametrize("shape", fs.PRESSURE_OPTIONS)
def test_release_closes_the_steady_energy_balance(shape):
    """Steady rolling: the strip's elastic energy is zero at entry and exit, so slip work = creepage work
    V xi Fx (eta = phi = 0). With the release booked the element power meets it to O(1/n) where the slip
    zone is not resolved (xi = 2e-4: a fraction of an element slips); without, it misses most of it."""
    xi = 2e-4
    gaps = []
    for n in (16, 32, 64):
        fitted = fs.patch_grid(A, B, n, n)
        grid = fitted._replace(x=jnp.concatenate([fitted.x, fitted.x[-1:] - fitted.dx]))
        flex = fs.flexibilities(xi, 0.0, 0.0, A, B, G, NU)
        r = [
            fs.fastsim_on_grid(xi, 0.0, 0.0, N, A, B, MU, flex, grid, pressure_shape=shape, release=k)
            for k in (False, True)
        ]
        assert float(r[0].power / (xi * r[0].fx)) < 0.7
        gaps.append(abs(float(r[1].power / (xi * r[1].fx)) - 1))
    assert gaps[0] < 0.08 and gaps[1] < 0.6 * gaps[0] and gaps[2] < 0.6 * gaps[1]
