"""The FASTSIM creep laws of the time domain: the laws equal the FASTSIM of jaxcorr.creep (steady and
transient), Kalker's linear limit, loss of contact, the mean creepage; in the integrator the record is
the law at the recorded input, the strips' wear sums to the scalar wear and lands on its strip under the
contact, gradients match finite differences, one trace per plan; and the small-ripple harmonics agree
with the law linearised on the same grid."""

import functools

import jax
import jax.numpy as jnp
import numpy as np
import pytest
from timedomain_systems import validation_system

import jaxcorr as jc
from jaxcorr import contact as fd
from jaxcorr.creep import fastsim as fs
from jaxcorr.creep.kalker import kalker_coefficients
from jaxcorr.creep.transient import transient_fastsim
from jaxcorr.timedomain import contact as tc
from jaxcorr.timedomain import integrate as ig
from jaxcorr.timedomain import patch as pt
from jaxcorr.timedomain import validate as va
from jaxcorr.timedomain import wear
from jaxcorr.wear import ArchardWear, EnergyWear

SYSTEM = validation_system()
C = pt.patch_constants(SYSTEM)
SPEC = pt.patch_spec(SYSTEM, "fastsim", 0.0)
GRID = SPEC.grid()
V = 30.0
STEADY = jax.jit(pt.steady)
STEADY_MAP = jax.jit(pt.steady_map)
MARCH = jax.jit(pt.march)
HELD = jax.jit(pt.held_force)


@jax.jit
def _reference(c, load, xi, grid=GRID):
    scale = (load / c.load0) ** (1 / 3)
    a, b = c.a0 * scale, c.b0 * scale
    flex = fs.flexibilities(xi, c.eta, c.phi, a, b, c.shear_modulus, c.poisson_ratio)
    return fs.fastsim_on_grid(xi, c.eta, c.phi, load, a, b, c.friction, flex, grid, V)


@pytest.mark.parametrize("eta, phi", [(0.0, 0.0), (4e-4, 0.0), (2e-4, 0.6)])
def test_steady_law_is_fastsim_on_grid(eta, phi):
    c = C._replace(eta=eta, phi=phi)
    for load in (2e4, 5e4, 8e4):
        for xi in (2e-4, 1e-3, -3e-3):
            got = STEADY(c, GRID, load, xi, V)
            ref = _reference(c, load, xi)
            assert float(got.fx) == pytest.approx(float(ref.fx), rel=1e-12, abs=1e-9)
            # the strips' friction work is their rigid-slip work (steady energy balance), summed here
            # from fastsim_on_grid's tractions; in total the creepage power V (xi Fx + eta Fy + phi Mz)
            rate = (xi - phi * GRID.y[:, None]) * ref.traction_x + (eta + phi * GRID.x) * ref.traction_y
            strips = np.sum(np.asarray(rate * ref.fraction) * float(GRID.dx), axis=-1)
            scale = float(np.abs(strips).max())
            np.testing.assert_allclose(got.strip_work, strips, rtol=1e-11, atol=1e-12 * scale)
            creepage_power = V * (xi * float(ref.fx) + eta * float(ref.fy) + phi * float(ref.mz))
            assert float(got.power) == pytest.approx(creepage_power, rel=1e-11, abs=1e-9)
            # sum_j strip_work_j dy = power / V
            assert float(jnp.sum(got.strip_work) * GRID.dy * V) == pytest.approx(float(got.power), rel=1e-12)


def test_march_is_transient_fastsim_and_constant_input_gives_steady():
    spec = pt.patch_spec(SYSTEM, "transient_fastsim", 2 * float(C.a0) / 16)
    grid = spec.grid()
    n = 2 * grid.x.shape[0]
    k = np.arange(n)
    load = 5e4 * (1 + 0.2 * np.sin(2 * np.pi * k / 13))
    xi = 1e-3 * (1 + 0.3 * np.cos(2 * np.pi * k / 7))
    ref = transient_fastsim(
        xi, 0 * xi, 0 * xi, load, C.a0, C.b0, C.load0, C.friction, C.shear_modulus, C.poisson_ratio, grid, V
    ).history
    zero = jnp.zeros((grid.y.shape[0], grid.x.shape[0]))
    trac = pt.Traction(zero, zero, C.a0 * (load[0] / 5e4) ** (1 / 3), zero)
    archard = fs.WEAR_COEFFICIENT / (float(C.friction) * fs.HARDNESS)
    for i in range(n):
        f, trac = MARCH(C, grid, trac, load[i], xi[i], V)
        assert float(f.fx) == pytest.approx(float(ref.fx[i]), rel=1e-12)
        assert float(f.power) == pytest.approx(float(ref.power[i]), rel=1e-12, abs=1e-9)
        # the friction work carried with the rail material: its wear as it leaves the grid
        np.testing.assert_allclose(f.strip_work * archard, ref.wear_exit[i], rtol=1e-12, atol=1e-24)
        # the held map at the input it was marched at is that map
        assert float(HELD(C, grid, trac, load[i], xi[i])) == pytest.approx(float(f.fx), rel=1e-12)
    # constant input: after the first material has left the grid the march is steady FASTSIM
    for _ in range(grid.x.shape[0] + 1):
        f, trac = MARCH(C, grid, trac, 6e4, 8e-4, V)
    st, smap = STEADY_MAP(C, grid, 6e4, 8e-4, V)
    assert float(f.fx) == pytest.approx(float(st.fx), rel=1e-12)
    np.testing.assert_allclose(
        f.strip_work, smap.wear[:, -1], rtol=1e-10, atol=1e-12 * float(smap.wear.max())
    )
    np.testing.assert_allclose(trac.wear, smap.wear, rtol=1e-10, atol=1e-12 * float(st.strip_work.max()))
    np.testing.assert_allclose(trac.px, smap.px, rtol=0, atol=1e-9 * float(jnp.abs(smap.px).max()))


def test_kalker_linear_limit_at_small_creepage():
    """eta = phi = 0, xi -> 0: Fx = G a b C11 xi (Kalker's linear theory, which the three flexibilities
    reproduce without slip), to the grid's error, second order in the element size: measured 0.50 %,
    0.13 % and 0.033 % with 16 x 10 (the default), 32 x 20 and 64 x 40 elements on the static patch
    (the last in the slow run)."""
    c11 = float(kalker_coefficients(float(C.a0 / C.b0), float(C.poisson_ratio))[0])
    xi = 1e-7
    linear = float(C.shear_modulus * C.a0 * C.b0) * c11 * xi
    errors = []
    for elements in ((16, 10), (32, 20)):
        grid = pt.patch_spec(SYSTEM, "fastsim", 0.0, elements).grid()
        errors.append(float(STEADY(C, grid, C.load0, xi, V).fx) / linear - 1)
    assert 0 < errors[0] < 6e-3 and 3.5 < errors[0] / errors[1] < 4.5
    # the creep_force entry of the law uses the default grid
    assert float(tc.creep_force(SYSTEM, 5e4, xi, "fastsim")) == pytest.approx(
        linear * (1 + errors[0]), rel=1e-10
    )
    with pytest.raises(ValueError, match="traction map"):
        tc.creep_force(SYSTEM, 5e4, xi, "transient_fastsim")


def test_loss_of_contact_is_zero_with_finite_gradients():
    def steady(load):
        f = pt.steady(C, GRID, load, 1e-3, V)
        return f.fx + f.power + jnp.sum(f.strip_work)

    def march(load):
        trac = pt.steady_map(C, GRID, C.load0, 1e-3, V)[1]
        return pt.march(C, GRID, trac, load, 1e-3, V)[0].fx + pt.stage_force(
            C, GRID, trac, load, 1e-3, V, 0.5
        )

    loads = jnp.array([0.0, -5.0, 1e-3])
    for fun in (steady, march):
        value, grad = jax.jit(jax.vmap(jax.value_and_grad(fun)))(loads)
        assert float(value[0]) == 0.0 and float(value[1]) == 0.0
        assert np.all(np.isfinite(np.asarray(grad)))


def test_mean_creepage_carries_the_mean_force_with_its_gradient():
    target = 0.5 * 0.4 * 5e4  # tau mu P0

    @jax.jit
    def xi0(mu):
        return pt.mean_creepage(C._replace(friction=mu), GRID, 0.5 * mu * C.load0)

    x = xi0(0.4)
    assert float(STEADY(C, GRID, C.load0, x, 1.0).fx) == pytest.approx(target, rel=1e-12)
    h = 1e-5
    fdiff = (float(xi0(0.4 + h)) - float(xi0(0.4 - h))) / (2 * h)
    assert float(jax.grad(xi0)(0.4)) == pytest.approx(fdiff, rel=1e-6)


def test_plan_of_the_fastsim_laws():
    plan = ig.make_plan(SYSTEM, V, 0.2, margin=5.0, creep_law="transient_fastsim")
    # the material moves one element per step, and the static patch is a whole number of them
    assert plan.patch.dx == pytest.approx(plan.step_length, rel=1e-12)
    n = 2 * float(C.a0) / plan.patch.dx
    assert n == pytest.approx(round(n), abs=1e-9) and round(n) >= pt.DEFAULT_ELEMENTS[0]
    assert round(n) % 2 == 0  # element edges on the ends and the centre of the static patch
    assert np.min(np.abs(plan.patch.grid().x)) == pytest.approx(plan.patch.dx / 2, rel=1e-12)
    assert plan.dt <= 1 / (10 * 5000.0)
    steady = ig.make_plan(SYSTEM, V, 0.2, margin=5.0, creep_law="fastsim", patch_elements=(12, 8))
    assert steady.patch.dx == pytest.approx(2 * float(C.a0) / 12)
    assert steady.patch.dy == pytest.approx(2 * float(C.b0) / 8)
    # the strips cover the patch at twice the static load (the default cover)
    edge = steady.patch.strip_positions()[-1] + steady.patch.dy / 2
    assert edge >= float(C.b0) * 2 ** (1 / 3) > edge - steady.patch.dy
    for bad, match in (
        (dict(relaxation_length=0.01), "relaxation_length"),
        (dict(patch_elements=(1, 8)), "patch_elements"),
        (dict(patch_elements=(15, 8)), "two even integers"),
        (dict(patch_cover=0.5), "patch_cover"),
    ):
        with pytest.raises(jc.ParameterError, match=match):
            ig.make_plan(SYSTEM, V, 0.2, margin=5.0, creep_law="fastsim", **bad)


@functools.cache
def _pass(law):
    plan = ig.make_plan(SYSTEM, V, 0.25, margin=5.0, creep_law=law)
    profile = 2e-6 * np.cos(2 * np.pi * plan.profile_positions() / 0.04)
    return plan, profile, ig.simulate(SYSTEM, plan, jnp.asarray(profile))


def test_fastsim_record_is_the_steady_law_at_the_recorded_input():
    plan, _, rec = _pass("fastsim")
    grid = plan.patch.grid()
    f = jax.vmap(lambda p, e: pt.steady(C, grid, p, e, V))(rec.normal_force, rec.creepage)
    np.testing.assert_allclose(rec.tangential_force, f.fx, rtol=1e-12)
    np.testing.assert_allclose(rec.dissipation, f.power, rtol=1e-12)
    np.testing.assert_allclose(
        rec.strip_work, f.strip_work, rtol=1e-12, atol=1e-12 * float(f.strip_work.max())
    )
    # the wheel starts at the FASTSIM mean creepage, so the mean force stays tau mu P0
    q0 = 0.5 * 0.4 * 5e4
    assert abs(float(jnp.mean(rec.tangential_force)) / q0 - 1) < 0.01


def test_transient_record_is_the_march_of_the_recorded_input():
    plan, profile, rec = _pass("transient_fastsim")
    grid = plan.patch.grid()
    trac = ig.initial_state(SYSTEM, plan, jnp.asarray(profile)).traction

    def step(trac, inp):
        f, new = pt.march(C, grid, trac, *inp, V)
        return new, (f.fx, f.power)

    final, (fx, power) = jax.lax.scan(step, trac, (rec.normal_force, rec.creepage))
    np.testing.assert_allclose(rec.tangential_force, fx, rtol=1e-11)
    np.testing.assert_allclose(rec.dissipation, power, rtol=1e-10)
    # the friction work landed on the rail before the last step is the work done, less what the grid
    # holds after it, plus what it held at the start (the steady map) less its last column
    landed = float(jnp.sum(rec.strip_work[:-1]))
    done = float(jnp.sum(rec.dissipation)) / V / plan.patch.dy
    held = float(jnp.sum(trac.wear) - jnp.sum(trac.wear[:, -1]) - jnp.sum(final.wear))
    assert landed == pytest.approx(done + held, rel=1e-10)


@pytest.mark.parametrize("law", pt.FASTSIM_LAWS)
def test_the_profile_is_worn_by_the_received_wear_where_it_landed(law):
    """iterate wears the scalar profile by wear.line_depth: fastsim its scalar wear under the contact;
    transient_fastsim the strips' received wear over the width, put strip_offset behind the contact
    (profile point 2k + shift for step k), the rail beyond the last landing point unworn."""
    plan, _, rec = _pass(law)
    b = float(fd.geometry(SYSTEM).b)
    line = wear.line_depth(SYSTEM, plan, rec)
    strips = jnp.sum(wear.strip_depth(SYSTEM, plan, rec), axis=-1) * plan.patch.dy / (2 * b)
    if law == "fastsim":
        np.testing.assert_allclose(line, wear.wear_depth(SYSTEM, plan, rec), rtol=1e-12)
    else:
        np.testing.assert_allclose(line, strips, rtol=1e-12)
    change = np.asarray(wear.profile_change(plan, line, 1e5, plan.strip_offset))
    x = plan.positions() + plan.strip_offset
    wgt = np.asarray(wear.window_weights(plan, x))
    expected = -1e5 * (np.asarray(line) - np.sum(np.asarray(line) * wgt) / np.sum(wgt)) * wgt
    shift = round(2 * plan.strip_offset / plan.step_length)
    k = np.arange(plan.n_steps)
    k = k[2 * k + shift >= 0]
    np.testing.assert_allclose(
        change[2 * k + shift], expected[k], rtol=1e-12, atol=1e-12 * np.abs(expected).max()
    )
    if law == "transient_fastsim":  # the rail beyond the last landing point is not worn
        assert np.abs(change[2 * k[-1] + shift + 1 :]).max() == 0.0


@pytest.mark.parametrize("law", pt.FASTSIM_LAWS)
def test_strip_wear_sums_to_the_wear_and_lands_under_the_contact(law):
    plan, _, rec = _pass(law)
    b = float(fd.geometry(SYSTEM).b)
    archard = ArchardWear()
    settled = plan.positions() >= plan.x_start + plan.settle
    for wl in (archard, EnergyWear()):
        strips = wear.strip_depth(SYSTEM, plan, rec, wl)
        total = jnp.sum(strips, axis=-1) * plan.patch.dy / (2 * b)
        scalar = wear.wear_depth(SYSTEM, plan, rec, wl)
        if law == "fastsim":
            np.testing.assert_allclose(total, scalar, rtol=1e-12)
        else:  # carried through the patch: the same on average over the settled pass
            ratio = float(jnp.mean(total[settled])) / float(jnp.mean(scalar[settled]))
            assert ratio == pytest.approx(1.0, abs=1e-3)
    strips = wear.strip_depth(SYSTEM, plan, rec, archard)
    # each strip's wear lands on its own line of the rail, at the rail point x_k + strip_offset, which
    # is the profile point 2k + shift (a whole number of half steps behind the contact)
    lateral = wear.lateral_depth(plan, strips)
    xp = plan.profile_positions()
    assert lateral.shape == (xp.size, plan.patch.ny)
    shift = round(2 * plan.strip_offset / plan.step_length)
    assert shift * plan.step_length / 2 == pytest.approx(plan.strip_offset, abs=1e-12)
    assert (shift == 0) == (law == "fastsim")
    k = np.arange(plan.n_steps)
    k = k[2 * k + shift >= 0]
    np.testing.assert_allclose(lateral[2 * k + shift], strips[k], rtol=1e-12)
    np.testing.assert_allclose(
        lateral[2 * k[:-1] + shift + 1], 0.5 * (strips[k[:-1]] + strips[k[:-1] + 1]), rtol=1e-12
    )
    assert float(jnp.abs(lateral[2 * k[-1] + shift + 1 :]).max()) == 0.0  # beyond the last landing
    # no lateral creepage or spin: symmetric across the rail, nothing beyond the patch
    y = plan.patch.strip_positions()
    np.testing.assert_allclose(strips, strips[:, ::-1], rtol=1e-9, atol=1e-9 * float(strips.max()))
    b_max = b * (float(rec.normal_force.max()) / 5e4) ** (1 / 3)
    assert float(jnp.abs(strips[:, np.abs(y) - plan.patch.dy / 2 >= b_max]).max()) == 0.0
    assert float(strips[settled][:, np.abs(y) < b / 2].min()) > 0
    # the lateral profile of the wear loop: the window, the uniform part kept, width mean = scalar depth
    change = wear.lateral_change(plan, strips, 1e5)
    wgt = wear.window_weights(plan, xp)
    np.testing.assert_allclose(change, -1e5 * lateral * wgt[:, None], rtol=1e-12)


@pytest.mark.parametrize("law", pt.FASTSIM_LAWS)
def test_one_trace_per_plan(law):
    plan, profile, _ = _pass(law)
    before = ig._simulate._cache_size()
    other = jc.replace(SYSTEM, {"track.pad_stiffness": 300e6, "contact.friction": 0.35})
    ig.simulate(other, plan, jnp.asarray(0.5 * profile)).normal_force.block_until_ready()
    ig.simulate(SYSTEM, plan, jnp.asarray(profile)).normal_force.block_until_ready()
    assert ig._simulate._cache_size() == before


def test_gradients_of_the_laws_match_finite_differences():
    """d/dP and d/dxi of the steady law's force, power and central-strip work, and of the marched and
    stage forces, against central differences (the integrator's gradient: the slow test below)."""
    mid = GRID.y.shape[0] // 2
    trac = STEADY_MAP(C, GRID, 5.2e4, 1.1e-3, V)[1]

    def outputs(u):
        f = pt.steady(C, GRID, u[0], u[1], V)
        g, _ = pt.march(C, GRID, trac, u[0], u[1], V)
        half = pt.stage_force(C, GRID, trac, u[0], u[1], V, 0.5)
        return jnp.stack([f.fx, f.power, f.strip_work[mid] * 1e3, g.fx, g.power, half])

    u0 = jnp.array([5e4, 1e-3])
    jac = np.asarray(jax.jit(jax.jacfwd(outputs))(u0))
    rev = np.asarray(jax.jit(jax.jacrev(outputs))(u0))
    np.testing.assert_allclose(rev, jac, rtol=1e-10, atol=1e-12 * np.abs(jac).max())
    run = jax.jit(jax.vmap(outputs))
    for i, h in enumerate((5.0, 1e-7)):
        step = np.zeros(2)
        step[i] = h
        up, dn = np.asarray(run(jnp.stack([u0 + step, u0 - step])))
        np.testing.assert_allclose(
            jac[:, i], (up - dn) / (2 * h), rtol=2e-4, atol=1e-8 * np.abs(jac[:, i]).max()
        )


@pytest.mark.slow
def test_gradient_of_the_strip_wear_matches_finite_differences():
    """Reverse mode through the pass with the steady FASTSIM law: d(rms of the central strip's wear
    fluctuation)/d(pad stiffness) and d/d(friction) against central differences."""
    plan, profile, _ = _pass("fastsim")
    wgt = wear.window_weights(plan, plan.positions())
    mid = plan.patch.ny // 2

    def objective(pad, mu):
        s = jc.replace(SYSTEM, {"track.pad_stiffness": pad, "contact.friction": mu})
        d = wear.strip_depth(s, plan, ig.simulate(s, plan, jnp.asarray(profile)), ArchardWear())[:, mid]
        mean = jnp.sum(d * wgt) / jnp.sum(wgt)
        return jnp.sum(((d - mean) * wgt) ** 2) / jnp.sum(wgt) * 1e30

    g = jax.grad(objective, argnums=(0, 1))(280e6, 0.4)
    for i, (x, h) in enumerate(((280e6, 2e5), (0.4, 1e-4))):
        args = [280e6, 0.4]
        up, dn = list(args), list(args)
        up[i], dn[i] = x + h, x - h
        ref = (float(objective(*up)) - float(objective(*dn))) / (2 * h)
        assert np.isfinite(float(g[i])) and float(g[i]) == pytest.approx(ref, rel=2e-4)


@pytest.mark.parametrize(
    "law", [pytest.param("fastsim"), pytest.param("transient_fastsim", marks=pytest.mark.slow)]
)
def test_harmonics_agree_with_the_frequency_domain_law_on_one_grid(law):
    """Small ripple at 800 Hz: P1, Q1, Omega1, W1 of the pass within 3 % and 3 deg of the frequency-domain
    model with the same law (model.creep, on the same 16 x 16 grid; 18 x 18 for the transient law, whose
    step rule needs 18 along at 30 m/s) and of the law linearised by AD on the pass's own grid.
    Measured at 300, 800, 1500 Hz against the frequency-domain law: steady <= 2.3 % and 0.11 deg (the
    grid refitted to the patch at every load there), transient <= 0.94 % and 0.59 deg (before the
    common grid and wear measure: 9.2 % and 113 % in W1; docs/timedomain.md)."""
    system = jc.replace(SYSTEM, {"model.creep_grid": 16})
    v = va.validation_table(system, V, [800.0], margin=5.0, settle_time=0.03, window_time=0.02, creep_law=law)
    n = 18 if law == "transient_fastsim" else 16
    assert va.static_elements(system, v.plan.patch) == n
    assert round(2 * float(C.b0) / v.plan.patch.dy) == n
    assert f"model.creep_grid = {n}" in v.reference
    for key in v.sim:
        assert abs(v.patch[key][0]) == pytest.approx(1.0, abs=0.03), key
        assert abs(np.degrees(np.angle(v.patch[key][0]))) < 3.0, key
        assert abs(v.magnitude_error[key][0]) < 0.03, key
        assert abs(v.phase_error_deg[key][0]) < 3.0, key
    assert abs(v.linear["p1"][0]) > 10.0


@pytest.mark.slow
def test_transient_harmonics_agree_at_high_zeta():
    """The X2 case's high frequencies (zeta = 4 pi a0 / lambda = 4.4 and 5.6 at 2200 and 2780 Hz and
    30 m/s) on the validation track, 0.1 um ripple: P1 and W1 of the transient pass within 3 % and 3 deg
    of the frequency-domain law and of the law linearised on the pass's own grid (measured after the
    energy leaving the patch was booked: W1 within 0.5 % and 0.7 deg; docs/timedomain.md)."""
    system = jc.replace(SYSTEM, {"model.creep_grid": 16})
    v = va.validation_table(
        system,
        V,
        [2200.0, 2780.0],
        margin=5.0,
        settle_time=0.03,
        window_time=0.02,
        creep_law="transient_fastsim",
    )
    for key in ("p1", "w1"):
        assert np.all(np.abs(np.abs(v.patch[key]) - 1) < 0.03), key
        assert np.all(np.abs(np.degrees(np.angle(v.patch[key]))) < 3.0), key
        assert np.all(np.abs(v.magnitude_error[key]) < 0.03), key
        assert np.all(np.abs(v.phase_error_deg[key]) < 3.0), key


def test_one_grid_gives_the_frequency_domain_laws_in_both_domains():
    """On n x n elements on the static patch (edges on its ends and centre lines), the time-domain laws
    linearised by AD give the frequency-domain laws of model.creep with model.creep_grid = n: the
    transient law all four coefficients (the same march, the same element friction work; at zeta on
    nodes of its interpolation table, where the table is exact), the steady law Q_Omega and W_Omega at
    P0 (the same grid there) and W_P / Q_P = V xi0 (the same strip measure, the rigid-slip work; Q_P
    itself differs by the grid refitted to the patch at every load)."""
    import dataclasses

    from jaxcorr.creep import law as fd_law
    from jaxcorr.creep import transient_law
    from jaxcorr.timedomain import patch_linear

    n = 8
    system = jc.replace(SYSTEM, {"model.creep_grid": n})
    a0 = float(C.a0)
    zeta = np.array([1.0, 3.0, 5.0])  # table nodes (spacing 0.5), up to the X2 case's high frequencies
    omega = zeta * V / (2 * a0)
    steady_plan = ig.make_plan(system, V, 0.05, margin=5.0, creep_law="fastsim", patch_elements=(n, n))
    dt = 2 * a0 / (n * V)
    spec = pt.patch_spec(system, "transient_fastsim", V * dt, (n, n))
    plan = dataclasses.replace(steady_plan, creep_law="transient_fastsim", dt=dt, patch=spec)
    td = patch_linear.coefficients(system, plan, omega)
    model = dataclasses.replace(system.model, creep="transient_fastsim")
    fd_c, _ = transient_law.coefficients(dataclasses.replace(system, model=model), V, 2 * np.pi * V / omega)
    for key in ("q_p", "q_omega", "w_p", "w_omega"):
        np.testing.assert_allclose(getattr(td, key), np.asarray(getattr(fd_c, key)), rtol=1e-9, err_msg=key)
    st = patch_linear.coefficients(system, steady_plan, omega[:1])
    model = dataclasses.replace(system.model, creep="fastsim")
    fd_s = fd_law.zeroth_order(dataclasses.replace(system, model=model), V)
    for key in ("q_omega", "w_omega"):
        assert complex(getattr(st, key)[0]) == pytest.approx(float(getattr(fd_s, key)), rel=1e-9), key
    ratio = float(fd_s.w_p) / float(fd_s.q_p)
    assert ratio == pytest.approx(V * st.xi0, rel=1e-9)
    assert complex(st.w_p[0] / st.q_p[0]) == pytest.approx(ratio, rel=1e-9)
