"""The creep-law option of the growth model (``model.creep``): the Carter default unchanged, the steady
FASTSIM coefficients against finite differences of FASTSIM and against Kalker's linear theory, the
differentiable mean creepage against the independent bisection of :mod:`jaxcorr.creep.transfer`, the
energy identity behind W and the Archard wear, gradients of Re(W1) against central differences, the
transient FASTSIM option, and every growth computation with non-zero lateral creepage and spin."""

import dataclasses
import math

import jax
import jax.numpy as jnp
import numpy as np
import pytest

import jaxcorr as jc
from jaxcorr import contact, coupling, lateral_wear
from jaxcorr.cli.args import load_system
from jaxcorr.creep import law, operating, transient_law
from jaxcorr.creep import transfer as rolling
from jaxcorr.creep.fastsim import (
    HARDNESS,
    WEAR_COEFFICIENT,
    fastsim,
    fastsim_on_grid,
    flexibilities,
    patch_grid,
)
from jaxcorr.creep.kalker import kalker_coefficients
from jaxcorr.params import CREEP_OPTIONS, ParameterError

BASE = jc.load_preset("afferrante2009")
SMALL = {"model.creep": "fastsim", "model.creep_grid": 8}
SPIN = {"contact.lateral_creepage": 4e-4, "contact.spin": 0.2, "contact.tractive_ratio": 0.3}


def fastsim_system(**extra):
    return jc.replace(BASE, {**SMALL, **extra})


def carter_transfer(system, speed, wavelength):
    """The frequency-domain chain as it was before the creep option: eqs 16-19, 21-22, 25-28, lag."""
    g = contact.geometry(system)
    omega = 2 * jnp.pi * speed / wavelength
    zeta = contact.dimensionless_frequency(g.a0, wavelength)
    c0 = contact.zeroth_order(system, speed)
    c = contact.coefficients(system, speed, wavelength, c0)
    gi = coupling.inertia_factor(system, omega, c.q_omega, -c0.q_omega)
    w1 = (c.w_p + c.w_omega * c.q_p * gi) * coupling.lag_factor(
        system.model.lag, zeta, system.contact.tractive_ratio
    )
    return c.q_p * (1 + c.q_omega * gi), c.q_p * gi, w1


# ---------------------------------------------------------------- the option and the parameters


def test_defaults_are_carter_and_zero_creepages():
    assert jc.Model().creep == "carter" and CREEP_OPTIONS[0] == "carter"
    assert BASE.contact.lateral_creepage == 0.0 and BASE.contact.spin == 0.0


@pytest.mark.parametrize("lag", ["paper", "none", "trailing_edge"])
@pytest.mark.parametrize("transient", [True, False])
def test_carter_default_is_the_chain_before_the_option(lag, transient):
    s = jc.replace(BASE, {"model.lag": lag, "model.transient": transient})
    v, lam = jnp.array([[10.0], [30.0], [60.0]]), jnp.array([[0.02, 0.05, 0.12]])
    t = coupling.transfer(s, v, lam)
    q1, om1, w1 = carter_transfer(s, v, lam)
    np.testing.assert_array_equal(t.q1, q1)
    np.testing.assert_array_equal(t.omega1, om1)
    np.testing.assert_array_equal(t.w1, w1)
    # the new creepages are not read by the Carter law
    s2 = jc.replace(s, SPIN | {"contact.tractive_ratio": s.contact.tractive_ratio})
    np.testing.assert_array_equal(coupling.transfer(s2, v, lam).w1, t.w1)


def test_bad_option_and_values_are_rejected():
    with pytest.raises(ParameterError, match=r"model.creep = 'kalker' is not one of carter, fastsim"):
        jc.replace(BASE, {"model.creep": "kalker"})
    with pytest.raises(ParameterError, match="model.creep_grid"):
        jc.replace(BASE, {"model.creep_grid": 10})
    with pytest.raises(ParameterError, match=r"contact.spin = nan is outside the valid range"):
        jc.replace(BASE, {"contact.spin": float("nan")})
    bad = dataclasses.replace(BASE, model=dataclasses.replace(BASE.model, creep="kalker"))
    with pytest.raises(ValueError, match=r"model.creep = 'kalker' is not one of"):
        coupling.transfer(bad, 30.0, 0.05)
    with pytest.raises(ValueError, match="no lateral wear distribution"):
        lateral_wear.wear_distribution(BASE, 30.0, 0.05)
    assert jc.replace(BASE, {"contact.lateral_creepage": -0.01}).contact.lateral_creepage == -0.01


def test_cli_set_reaches_the_option():
    s = load_system("afferrante2009", ["model.creep=fastsim", "model.creep_grid=16", "contact.spin=0.5"])
    assert (s.model.creep, s.model.creep_grid, s.contact.spin) == ("fastsim", 16, 0.5)
    assert isinstance(s.model.creep_grid, int)


# ---------------------------------------------------------------- steady FASTSIM pieces


def _state(system):
    return law.contact_state(system)


def test_lean_march_is_fastsim_on_grid():
    s = fastsim_system(**{"contact.lateral_creepage": 3e-4, "contact.spin": 0.4})
    st = _state(s)
    for shape in ("elliptic", "parabolic"):
        t = jax.jit(operating.steady_tractions, static_argnums=(2, 3, 4))(2e-4, st, 12, 10, shape)
        flex = flexibilities(2e-4, st.eta, st.phi, st.a, st.b, contact.geometry(s).shear_modulus, 0.3)
        ref = jax.jit(fastsim_on_grid, static_argnames="pressure_shape")(
            2e-4, st.eta, st.phi, st.normal_load, st.a, st.b, st.friction, flex,
            patch_grid(st.a, st.b, 12, 10), pressure_shape=shape,
        )  # fmt: skip
        np.testing.assert_allclose(t.px, ref.traction_x, rtol=1e-12, atol=1e-9)
        np.testing.assert_allclose(t.py, ref.traction_y, rtol=1e-12, atol=1e-9)
        fx, strips = jax.jit(operating.strip_power, static_argnums=(2, 3, 4))(2e-4, st, 12, 10, shape)
        np.testing.assert_allclose(fx, ref.fx, rtol=1e-12)
        # the rigid-slip power of the strips sums to xi Fx + eta Fy + phi Mz
        np.testing.assert_allclose(
            jnp.sum(strips), 2e-4 * ref.fx + st.eta * ref.fy + st.phi * ref.mz, rtol=1e-12
        )


def test_element_friction_work_tends_to_the_rigid_slip_power():
    """W is the rigid-slip power; FASTSIM's element friction work (and so its Archard wear) approaches it
    where the slip zone is resolved (tau = 0.5, parabolic pressure, 64 x 64), and the element wear is
    exactly k_w / (mu H V) times the element work."""
    s = jc.replace(BASE, {"contact.tractive_ratio": 0.5})
    st = _state(s)
    g = contact.geometry(s)
    target = 0.5 * st.friction * st.normal_load
    xi0 = operating.mean_creepage(target, st, nx=64, ny=64, pressure_shape="parabolic")
    r = fastsim(xi0, 0.0, 0.0, st.normal_load, st.a, st.b, st.friction, g.shear_modulus, 0.3, 30.0,
                nx=64, ny=64, pressure_shape="parabolic")  # fmt: skip
    _, strips = jax.jit(operating.strip_power, static_argnums=(2, 3, 4))(xi0, st, 64, 64, "parabolic")
    assert abs(float(r.power) / (30.0 * float(jnp.sum(strips))) - 1) < 0.02
    volume = jnp.sum(r.wear) * r.grid.dy  # worn cross-section per passage (m^2)
    np.testing.assert_allclose(
        volume, WEAR_COEFFICIENT * r.power / (st.friction * HARDNESS * 30.0), rtol=1e-12
    )
    # the strip distribution: the element wear of the strips near the centre against k_w D_j/(mu H dy)
    depth = WEAR_COEFFICIENT * strips / (st.friction * HARDNESS * r.grid.dy)
    mid = slice(16, 48)
    np.testing.assert_allclose(r.wear[mid], depth[mid], rtol=0.05)


# ---------------------------------------------------------------- the mean creepage


@pytest.mark.parametrize("tau,eta,phi", [(0.1, 0.0, 0.0), (0.5, 3e-4, 0.3), (0.9, -2e-4, -0.5)])
def test_mean_creepage_matches_the_float_bisection(tau, eta, phi):
    s = jc.replace(
        BASE, {"contact.tractive_ratio": tau, "contact.lateral_creepage": eta, "contact.spin": phi}
    )
    st = _state(s)
    ref = rolling.mean_creepage(rolling.setup(s), patch_grid(st.a, st.b, 16, 16))
    xi0 = operating.mean_creepage(tau * st.friction * st.normal_load, st, nx=16, ny=16)
    np.testing.assert_allclose(xi0, ref, rtol=1e-10)


def test_mean_creepage_derivative_and_edges():
    st = _state(BASE)

    @jax.jit
    def xi0(tau, mu):
        return operating.mean_creepage(tau * mu * st.normal_load, st._replace(friction=mu), nx=16, ny=16)

    grad = jax.grad(xi0, argnums=(0, 1))(0.3, 0.4)
    h = 1e-6
    fd_tau = (xi0(0.3 + h, 0.4) - xi0(0.3 - h, 0.4)) / (2 * h)
    fd_mu = (xi0(0.3, 0.4 + h) - xi0(0.3, 0.4 - h)) / (2 * h)
    np.testing.assert_allclose(grad, (fd_tau, fd_mu), rtol=1e-6)
    # zero creepage at tau = 0, and a finite derivative there and near saturation
    assert float(xi0(0.0, 0.4)) == 0.0
    for tau in (0.0, 0.99):
        assert np.all(np.isfinite(jax.grad(xi0, argnums=(0, 1))(tau, 0.4)))


# ---------------------------------------------------------------- the zeroth-order coefficients


def _fd_coefficients(system, speed, h=1e-7):
    """Central differences of fastsim_on_grid (semi-axes and patch grid following the load) at xi0."""
    st = _state(system)
    n, shape = system.model.creep_grid, system.model.creep_pressure
    g = contact.geometry(system)
    xi0 = float(law.steady_creepage(system))
    radius = system.wheel.radius

    @jax.jit
    def run(xi, load):
        scale = (load / st.normal_load) ** (1 / 3)
        a, b = st.a * scale, st.b * scale
        flex = flexibilities(xi, st.eta, st.phi, a, b, g.shear_modulus, system.rail.poisson_ratio)
        r = fastsim_on_grid(xi, st.eta, st.phi, load, a, b, st.friction, flex, patch_grid(a, b, n, n),
                            pressure_shape=shape)  # fmt: skip
        return r, jnp.stack([r.fx, xi * r.fx + st.eta * r.fy + st.phi * r.mz])

    p0 = st.normal_load
    rp, fp = run(xi0, p0 * (1 + h))
    rm, fm = run(xi0, p0 * (1 - h))
    assert np.array_equal(rp.slip, rm.slip)  # no stick/slip switch inside the difference
    d_n = (fp - fm) / (2 * h * p0)
    rp, fp = run(xi0 * (1 + h), p0)
    rm, fm = run(xi0 * (1 - h), p0)
    assert np.array_equal(rp.slip, rm.slip)
    d_xi = (fp - fm) / (2 * h * xi0)
    return np.array([d_n[0], -radius / speed * d_xi[0], speed * d_n[1], -radius * d_xi[1]])


@pytest.mark.parametrize("extra", [{}, SPIN, {"model.creep_pressure": "parabolic", **SPIN}])
def test_coefficients_match_finite_differences_of_fastsim(extra):
    s = fastsim_system(**extra)
    c = law.zeroth_order(s, 30.0)
    np.testing.assert_allclose(np.array(c), _fd_coefficients(s, 30.0), rtol=1e-6)


def test_kalker_linear_limit():
    """At small tau (eta = phi = 0) the contact is almost all stick: Fx = G a b C11 xi with a, b ~ N^(1/3),
    so Q_Omega = -(R/V) G a b C11 and Q_P = (2/3) Fx / N = (2/3) tau mu. Tolerance 2e-3: the grid error
    of the linear limit at 32 x 32 (3e-4 at 40 x 40, docs/contact.md) plus the slip at the trailing
    edge, which at tau = 1e-3 changes the slope by O(tau)."""
    tau = 1e-3
    s = jc.replace(BASE, {"model.creep": "fastsim", "contact.tractive_ratio": tau})
    g = contact.geometry(s)
    c11 = kalker_coefficients(g.a0 / g.b, s.rail.poisson_ratio)[0]
    c = law.zeroth_order(s, 30.0)
    np.testing.assert_allclose(
        c.q_omega, -s.wheel.radius / 30.0 * g.shear_modulus * g.a0 * g.b * c11, rtol=2e-3
    )
    np.testing.assert_allclose(c.q_p, 2 / 3 * tau * s.contact.friction, rtol=2e-3)


def test_coefficients_finite_at_zero_and_near_full_slip():
    for tau in (0.0, 0.99):
        s = jc.replace(BASE, {**SMALL, "contact.tractive_ratio": tau})
        c = law.zeroth_order(s, 30.0)
        assert np.all(np.isfinite(np.array(c)))
        assert np.all(np.isfinite(np.asarray(jc.w1(s, 30.0, 0.05))))
    s0 = jc.replace(BASE, {**SMALL, "contact.tractive_ratio": 0.0})
    assert float(law.zeroth_order(s0, 30.0).w_p) == 0.0  # no creepage, no dissipation


# ---------------------------------------------------------------- W1: gradients, wear distribution


GRAD_PATHS = ["track.pad_stiffness", "wheel.inertia", "contact.friction", "contact.spin"]


@pytest.mark.slow
def test_gradient_of_re_w1_matches_central_differences():
    s = jc.load_preset("grassie_br_concrete", {**SMALL, **SPIN, "model.creep_grid": 16})
    value = jax.jit(lambda s: jc.re_w1(s, 30.0, 0.08))
    grad = jax.jit(jax.grad(lambda s: jc.re_w1(s, 30.0, 0.08)))(s)
    for path in GRAD_PATHS:
        p = float(jc.get(s, path))
        h = 1e-6 * abs(p)
        fd = (value(jc.replace(s, {path: p + h})) - value(jc.replace(s, {path: p - h}))) / (2 * h)
        np.testing.assert_allclose(jc.get(grad, path), fd, rtol=1e-6, err_msg=path)


@pytest.mark.parametrize("transient", [True, False])
def test_wear_distribution_sums_to_w1_and_is_archard(transient):
    s = fastsim_system(**SPIN, **{"model.transient": transient})
    lam = jnp.array([0.03, 0.07])
    d = lateral_wear.wear_distribution(s, 30.0, lam)
    assert d.w1.shape == (2, 8) and d.y.shape == (8,)
    np.testing.assert_allclose(jnp.sum(d.w1, axis=-1), jc.w1(s, 30.0, lam), rtol=1e-12)
    per_watt = WEAR_COEFFICIENT / (s.contact.friction * HARDNESS * 30.0 * d.strip_width)
    np.testing.assert_allclose(d.depth1, per_watt * d.w1, rtol=1e-12)
    # the steady dissipation of the strips is V (xi0 Fx + eta Fy + phi Mz)
    st = _state(s)
    xi0 = law.steady_creepage(s)
    r = fastsim_on_grid(
        xi0, st.eta, st.phi, st.normal_load, st.a, st.b, st.friction, (st.l1, st.l2, st.l3),
        patch_grid(st.a, st.b, 8, 8),
    )  # fmt: skip
    np.testing.assert_allclose(jnp.sum(d.w0), 30.0 * (xi0 * r.fx + st.eta * r.fy + st.phi * r.mz), rtol=1e-12)
    assert np.allclose(d.y, -d.y[::-1])


@pytest.mark.parametrize("creep", ["fastsim", "transient_fastsim"])
def test_wear_distribution_with_the_rails_surface_motion_sums_to_w1(creep):
    """With the rail's running surface moving along the rail, the strips see the slip of the wheel and of
    the surface together, as W1 does: their sum is W1 (it was not with the wheel's rotation alone)."""
    s = jc.replace(
        jc.load_preset("x2_uic60"),
        {**SMALL, **SPIN, "model.creep": creep, "model.rail_longitudinal": "surface", "track.position": 0.15},
    )
    lam = jnp.array([0.04, 0.07])
    r = jc.response(s, 50.0, lam)
    assert np.all(np.abs(r.u1) > 0)
    d = lateral_wear.wear_distribution(s, 50.0, lam)
    np.testing.assert_allclose(jnp.sum(d.w1, axis=-1), r.w1, rtol=1e-10)


# ---------------------------------------------------------------- transient FASTSIM


def test_transient_fastsim_limits_and_options():
    s = jc.replace(BASE, {"model.creep": "transient_fastsim", "model.creep_grid": 8,
                          "contact.tractive_ratio": 0.5})  # fmt: skip
    c, c0 = transient_law.coefficients(s, 30.0, jnp.array([1e4]))
    steady = law.zeroth_order(jc.replace(s, {"model.creep": "fastsim"}), 30.0)
    # zeta -> 0: the transient coefficients tend to the quasi-steady ones (first order in zeta) ...
    for name in ("q_p", "q_omega", "w_p", "w_omega"):
        np.testing.assert_allclose(getattr(c, name)[0], getattr(c0, name), rtol=1e-4, err_msg=name)
    # ... and the creepage derivative of the force is steady FASTSIM's on the same grid
    np.testing.assert_allclose(c0.q_omega, steady.q_omega, rtol=1e-10)
    lam = jnp.array([0.03, 0.08])
    w = jc.w1(s, 30.0, lam)
    assert np.all(np.isfinite(np.asarray(w)))
    # the mechanics replace the lag and the Carter/Barber functions
    for update in ({"model.lag": "none"}, {"model.transient": False}):
        np.testing.assert_array_equal(jc.w1(jc.replace(s, update), 30.0, lam), w)
    d = lateral_wear.wear_distribution(s, 30.0, lam)
    np.testing.assert_allclose(jnp.sum(d.w1, axis=-1), w, rtol=1e-10)
    with pytest.raises(ValueError, match="contact.tractive_ratio = 0.0 must be > 0"):
        jc.w1(jc.replace(s, {"contact.tractive_ratio": 0.0}), 30.0, 0.05)


def test_transient_fastsim_table_interpolates_the_direct_linearisation():
    """The zeta table of the transient law against the direct linearisation at random zeta: cubic
    Hermite on a 0.5 spacing, whose error is h^4/384 times the fourth zeta-derivative (asserted below
    1e-5 of the largest response), and wavelengths beyond the table rejected."""
    s = jc.replace(BASE, {"model.creep": "transient_fastsim", "model.creep_grid": 16,
                          "contact.tractive_ratio": 0.5, "contact.spin": 0.1})  # fmt: skip
    z = jnp.asarray(np.random.default_rng(0).uniform(0.0, transient_law.ZETA_MAX, 64))
    direct, table = transient_law.response(s, z), transient_law.tabulated_response(s, z)
    for drive in ("load", "creepage"):
        for name in ("fx", "power", "wear", "wear_strips"):
            e, i = getattr(getattr(direct, drive), name), getattr(getattr(table, drive), name)
            assert float(jnp.max(jnp.abs(i - e)) / jnp.max(jnp.abs(e))) < 1e-5, (drive, name)
    shortest = 4 * np.pi * float(contact.geometry(s).a0) / transient_law.ZETA_MAX
    with pytest.raises(ValueError, match="wavelength = .* the valid range is wavelength >="):
        jc.w1(s, 30.0, 0.9 * shortest)
    with pytest.raises(ValueError, match="the valid range is wavelength >="):
        jc.growth_map(s, np.array([20.0, 30.0]), np.linspace(0.9 * shortest, 0.05, 5))
    assert np.isfinite(float(jc.re_w1(s, 30.0, 1.01 * shortest)))


# ---------------------------------------------------------------- every growth computation


SPEEDS = np.array([20.0, 40.0])
WAVES = np.linspace(0.03, 0.09, 7)


@pytest.fixture(scope="module")
def spin_system():
    return fastsim_system(**SPIN)


def test_w1_and_bogie_run_with_fastsim(spin_system):
    s = spin_system
    w = jc.w1(s, SPEEDS[:, None], WAVES[None, :])
    assert w.shape == (2, 7) and np.all(np.isfinite(np.asarray(w)))
    assert not np.allclose(w, jc.w1(jc.replace(s, {"contact.spin": 0.0}), SPEEDS[:, None], WAVES[None, :]))
    euler_bogie = jc.bogie_response(s, 30.0, WAVES, (0.0, 2.5))
    assert np.all(np.isfinite(np.asarray(euler_bogie.w1_rail)))


@pytest.mark.slow
def test_maps_objectives_and_forecasts_run_with_fastsim(spin_system):
    s = spin_system
    m = jc.growth_map(s, SPEEDS, WAVES)
    assert np.all(np.isfinite(np.asarray(m.re_w1))) and np.all(np.isfinite(np.asarray(m.min_re_w1)))
    worst, d_worst = jax.value_and_grad(lambda s: jc.worst_re_w1(s, SPEEDS, WAVES))(s)
    assert math.isfinite(float(worst)) and math.isfinite(float(d_worst.contact.spin))
    cond = jc.Conditions(SPEEDS, WAVES)
    g, d_g = jax.value_and_grad(lambda s: jc.worst_growth(s, cond))(s)
    assert math.isfinite(float(g)) and math.isfinite(float(d_g.contact.lateral_creepage))
    sens = jc.sensitivity(s, cond, finite_differences=False)
    assert np.all(np.isfinite(np.asarray(sens.gradient, dtype=float)))
    res = jc.optimise(s, cond, {"wheel.inertia": (5.0, 50.0)}, max_iter=1, progress=False)
    assert math.isfinite(res.value)
    mix = (jc.VehicleClass(s, (20.0, 40.0), (1.0, 1.0), 1e5),)
    f = jc.forecast(mix, [3, 5], np.zeros(2), 1)
    assert np.all(np.isfinite(np.asarray(f.levels)))
    mix2 = (jc.VehicleClass(s, (30.0,), (1.0,), 1e5, spacings=(0.0, 2.5)),)
    assert np.all(np.isfinite(np.asarray(jc.forecast(mix2, [3, 5], np.zeros(2), 1).levels)))
