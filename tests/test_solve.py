"""The coupled linear solve of N contacts (jaxcorr.solve): one contact equals the one-wheel chain of
Afferrante & Ciavarella (2009, eqs 31, 6, 25–28) to round-off for every creep law, rotation model, lag and
filter option, on a continuous and a discrete track; N wheels on one rail equal the bogie's contact-force
matrix; a zero longitudinal block changes nothing; with a longitudinal block the solution satisfies the
unreduced equations (forces, wheel rotation, creep, rail velocity) solved independently with NumPy;
gradients through the solve are finite and match central differences; bad shapes are refused."""

import jax
import jax.numpy as jnp
import numpy as np
import pytest

import jaxcorr as jc
from jaxcorr import bogie, contact, coupling, friction, solve, stability
from jaxcorr.geometric_filter import geometric_gains
from jaxcorr.params import CREEP_OPTIONS
from jaxcorr.receptances import receptance, wheel_receptance

SPEEDS = np.array([[12.0], [30.0], [55.0]])  # m/s
WAVES = np.array([[0.025, 0.05, 0.11]])  # m
TIGHT = {"rtol": 1e-13, "atol": 0}
FIELDS = ("p1", "q1", "omega1", "w1")


def contact_inputs(system, speed, wavelength):
    """The per-contact inputs of the solve as the one-wheel chain computes them: creep coefficients of
    `model.creep` (with the friction law), rotation factor, lag and filter factors, Hertz stiffness."""
    g = contact.geometry(system)
    omega = 2 * jnp.pi * speed / wavelength
    zeta = contact.dimensionless_frequency(g.a0, wavelength)
    c, c0, lagged = coupling.contact_coefficients(system, speed, wavelength)
    c = friction.adjust(system, speed, c)
    if stability.torsion(system):
        rot = stability.rotation_factor(system, omega, c.q_omega)
    else:
        rot = coupling.inertia_factor(system, omega, c.q_omega, -c0.q_omega)
    lag = contact.lag_factor(system.model.lag, zeta, system.contact.tractive_ratio) if lagged else None
    gains = None if system.model.geometric_filter == "none" else tuple(geometric_gains(system, wavelength))
    return omega, c, rot, lag, gains, g.k_hertz


def chain_reference(system, speed, wavelength):
    """The one-wheel chain written out with plain divisions: P1 = Delta / (H_rail + H_w + 1/k_H) (eq 31),
    Q1 = Q_P (1 + Q_Omega g) P1 (eq 26), Omega1 = Q_P g P1 (eqs 6, 25), W1 = L (G_l W_P + G_c W_Omega Q_P
    g) P1 (eq 28)."""
    omega, c, rot, lag, gains, k = contact_inputs(system, speed, wavelength)
    h = receptance(system.track, omega) + wheel_receptance(system.wheel, omega) + 1 / k
    p1 = system.ripple.amplitude / h
    gl, gc = (1.0, 1.0) if gains is None else gains
    w = (gl * c.w_p + gc * c.w_omega * c.q_p * rot) * (1.0 if lag is None else lag)
    return {"p1": p1, "q1": c.q_p * (1 + c.q_omega * rot) * p1, "omega1": c.q_p * rot * p1, "w1": w * p1}


def one_contact(system, speed, wavelength, longitudinal=False):
    """The solve for one wheel: inputs with a contact axis of 1; the track matrix 1 x 1, or 2 x 2 with a
    zero longitudinal block."""
    omega, c, rot, lag, gains, k = contact_inputs(system, speed, wavelength)
    h = receptance(system.track, omega)[..., None, None]
    if longitudinal:
        h = jnp.pad(h, [(0, 0)] * (h.ndim - 2) + [(0, 1), (0, 1)])

    def axis(x):
        return None if x is None else jnp.asarray(x)[..., None]

    r = solve.solve_contacts(
        h,
        system.ripple.amplitude * jnp.ones((1,)),
        axis(wheel_receptance(system.wheel, omega)),
        k,
        contact.Coefficients(*(axis(x) for x in c)),
        axis(rot),
        gains=None if gains is None else tuple(axis(x) for x in gains),
        lag=axis(lag),
        omega=omega,
        radius=system.wheel.radius,
    )
    return {name: getattr(r, name)[..., 0] for name in FIELDS + ("u1",)}


CASES = [
    (preset, creep, {}) for preset in ("afferrante2009", "grassie_br_concrete") for creep in CREEP_OPTIONS
]
CASES += [
    ("afferrante2009", "carter", {"model.lag": "trailing_edge", "wheel.inertia": 0.0}),
    ("afferrante2009", "carter", {"model.lag": "none", "wheel.inertia": float("inf")}),
    (
        "grassie_br_concrete",
        "carter",
        {
            "model.wheel_rotation": "torsion",
            "wheel.axle_torsional_stiffness": 4e6,
            "wheel.drive_inertia": 30.0,
        },
    ),
    ("afferrante2009", "fastsim", {"model.geometric_filter": "muller", "contact.angle_of_attack": 0.004}),
]


def system_of(preset, creep, extra):
    updates = {"model.creep": creep, **extra}
    if creep != "carter":
        updates["model.creep_grid"] = 8
    return jc.replace(jc.load_preset(preset), updates)


@pytest.mark.parametrize("preset, creep, extra", CASES, ids=lambda x: x if isinstance(x, str) else "")
def test_one_contact_is_the_one_wheel_chain(preset, creep, extra):
    s = system_of(preset, creep, extra)
    got = one_contact(s, SPEEDS, WAVES)
    want = chain_reference(s, SPEEDS, WAVES)
    today = jc.response(s, SPEEDS, WAVES)
    t = coupling.transfer(s, SPEEDS, WAVES)
    for name in FIELDS:
        assert np.all(np.abs(np.asarray(want[name])) > 0) or name == "omega1", name
        np.testing.assert_allclose(np.asarray(got[name]), np.asarray(want[name]), **TIGHT, err_msg=name)
        np.testing.assert_allclose(
            np.asarray(got[name]), np.asarray(getattr(today, name)), **TIGHT, err_msg=name
        )
    for name in ("q1", "omega1", "w1"):
        np.testing.assert_allclose(
            np.asarray(got[name]), np.asarray(getattr(t, name) * today.p1), **TIGHT, err_msg=name
        )
    np.testing.assert_array_equal(np.asarray(got["u1"]), 0.0)
    # a 2 x 2 track matrix with a zero longitudinal block: the same forces
    full = one_contact(s, SPEEDS, WAVES, longitudinal=True)
    for name in FIELDS:
        np.testing.assert_allclose(np.asarray(full[name]), np.asarray(got[name]), **TIGHT, err_msg=name)


def n_contacts(system, speed, wavelength, spacings, longitudinal=False):
    """The solve for wheels s_j behind the leading one on one rail (the bogie's set-up)."""
    omega, c, rot, lag, gains, k = contact_inputs(system, speed, wavelength)
    s = jnp.asarray(spacings)
    h = bogie.receptance_matrix(system.track, omega, spacings)
    if longitudinal:  # interleave (vertical, longitudinal) per contact, the longitudinal parts zero
        n = len(spacings)
        full = jnp.zeros(h.shape[:-2] + (2 * n, 2 * n), h.dtype)
        h = full.at[..., 0::2, 0::2].set(h)
    r = solve.solve_contacts(
        h,
        system.ripple.amplitude * jnp.exp(-2j * jnp.pi / jnp.asarray(wavelength)[..., None] * s),
        wheel_receptance(system.wheel, omega)[..., None],
        k,
        contact.Coefficients(*(x[..., None] for x in c)),
        rot[..., None],
        gains=None if gains is None else tuple(x[..., None] for x in gains),
        lag=None if lag is None else lag[..., None],
        omega=omega,
        radius=system.wheel.radius,
    )
    return r


@pytest.mark.parametrize("preset", ["x2_uic60", "afferrante2009"])
def test_wheels_on_one_rail_are_the_bogie(preset):
    s = jc.load_preset(preset)
    spacings = (0.0, 2.9, 5.2)
    v, lam = 55.6, np.array([0.02, 0.05, 0.12])
    got = n_contacts(s, v, lam, spacings)
    today = bogie.bogie_response(s, v, lam, spacings)
    # independent of bogie_response: the contact-force matrix [H_r + (H_w + 1/k_H) I]^-1 times the ripple
    t = coupling.transfer(s, v, lam)
    m = bogie.contact_force_matrix(s, t.omega, spacings)
    p1 = s.ripple.amplitude * jnp.einsum(
        "...jl,...l->...j", m, jnp.exp(-2j * jnp.pi / lam[:, None] * jnp.asarray(spacings))
    )
    want = {"p1": p1, "q1": t.q1[:, None] * p1, "omega1": t.omega1[:, None] * p1, "w1": t.w1[:, None] * p1}
    for name in FIELDS:
        np.testing.assert_allclose(
            np.asarray(getattr(got, name)), np.asarray(want[name]), **TIGHT, err_msg=name
        )
        np.testing.assert_allclose(
            np.asarray(getattr(got, name)), np.asarray(getattr(today, name)), **TIGHT, err_msg=name
        )
    full = n_contacts(s, v, lam, spacings, longitudinal=True)
    for name in FIELDS:
        np.testing.assert_allclose(
            np.asarray(getattr(full, name)), np.asarray(getattr(got, name)), **TIGHT, err_msg=name
        )


def synthetic_surface(omega, spacings, scale):
    """A 2N x 2N receptance matrix with a longitudinal block (m/N): the track's vertical receptances and,
    for the longitudinal and cross terms, a reciprocal (symmetric) complex pattern decaying with distance,
    of size `scale` times the vertical point receptance."""
    n = len(spacings)
    s = np.asarray(spacings)
    dist = np.abs(s[:, None] - s[None, :])
    base = np.asarray(receptance(jc.load_preset("afferrante2009").track, omega))[..., None, None]
    h = np.zeros(np.shape(omega) + (2 * n, 2 * n), complex)
    h[..., 0::2, 0::2] = base * np.exp(-dist / 1.5) * np.exp(-0.7j * dist)
    h[..., 1::2, 1::2] = scale * base * (0.8 - 0.3j) * np.exp(-dist / 0.9)
    cross = scale * 0.2 * base * (0.3 + 0.5j) * np.exp(-dist)
    h[..., 0::2, 1::2] = cross
    h[..., 1::2, 0::2] = cross
    return h


def unreduced_reference(h, r, hw, k, c, m, lag, gains, omega, radius):
    """P, Q, Omega for each contact from the 3N unreduced equations, solved with NumPy at one frequency:
    w + (H_w + 1/k) P = r; Q = Q_P P + Q_Omega (Omega + i omega u / R); Omega = m Q (eq 25, m = R / (i
    omega I)); then W = L (G_l W_P P + G_c W_Omega (Omega + i omega u / R))."""
    n = len(r)
    a = np.zeros((3 * n, 3 * n), complex)
    b = np.zeros(3 * n, complex)
    ip, iq, io = np.arange(n), n + np.arange(n), 2 * n + np.arange(n)
    hvv, hvl, hlv, hll = h[0::2, 0::2], h[0::2, 1::2], h[1::2, 0::2], h[1::2, 1::2]
    s = 1j * omega / radius
    for j in range(n):
        a[j, ip] += hvv[j]
        a[j, iq] += hvl[j]
        a[j, ip[j]] += hw + 1 / k
        b[j] = r[j]
        a[n + j, iq[j]] = 1
        a[n + j, ip[j]] -= c.q_p
        a[n + j, io[j]] -= c.q_omega
        a[n + j, ip] -= c.q_omega * s * hlv[j]
        a[n + j, iq] -= c.q_omega * s * hll[j]
        a[2 * n + j, io[j]] = 1
        a[2 * n + j, iq[j]] = -m
    x = np.linalg.solve(a, b)
    p, q, om = x[ip], x[iq], x[io]
    u = hlv @ p + hll @ q
    w = lag * (gains[0] * c.w_p * p + gains[1] * c.w_omega * (om + s * u))
    return p, q, om, w, u


@pytest.mark.parametrize("inertia", [27.77, 3.0])
def test_longitudinal_block_satisfies_the_unreduced_equations(inertia):
    s = jc.replace(jc.load_preset("afferrante2009"), {"wheel.inertia": inertia})
    spacings = (0.0, 1.1, 2.5)
    n = len(spacings)
    v, lam = 30.0, np.array([0.04, 0.09])
    omega, c, rot, lag, _, k = contact_inputs(s, v, lam)
    gains = (0.9 + 0.05j, 0.7 - 0.1j)
    h = synthetic_surface(np.asarray(omega), spacings, scale=0.5)
    rough = s.ripple.amplitude * np.exp(-2j * np.pi / lam[:, None] * np.asarray(spacings))
    hw = np.asarray(wheel_receptance(s.wheel, omega))
    got = solve.solve_contacts(
        jnp.asarray(h), jnp.asarray(rough), jnp.asarray(hw)[:, None], k,
        contact.Coefficients(*(x[:, None] for x in c)), rot[:, None],
        gains=gains, lag=lag[:, None], omega=omega, radius=s.wheel.radius,
    )  # fmt: skip
    radius = float(s.wheel.radius)
    for i in range(len(lam)):
        ci = contact.Coefficients(*(complex(np.asarray(x)[i]) for x in c))
        m = radius / (1j * float(omega[i]) * inertia)
        want = unreduced_reference(
            h[i], rough[i], complex(hw[i]), float(k), ci, m, complex(lag[i]), gains, float(omega[i]), radius
        )
        for name, w in zip(("p1", "q1", "omega1", "w1", "u1"), want, strict=True):
            np.testing.assert_allclose(np.asarray(getattr(got, name))[i], w, rtol=1e-10, err_msg=name)
    # the longitudinal compliance matters: the forces differ from the vertical-only solve
    vertical = solve.solve_contacts(
        jnp.asarray(h[..., 0::2, 0::2]), jnp.asarray(rough), jnp.asarray(hw)[:, None], k,
        contact.Coefficients(*(x[:, None] for x in c)), rot[:, None], gains=gains, lag=lag[:, None],
    )  # fmt: skip
    assert np.max(np.abs(np.asarray(got.q1 / vertical.q1) - 1)) > 1e-2
    assert got.p1.shape == (len(lam), n)


def test_the_limits_of_the_wheel_inertia_with_a_longitudinal_block():
    """I_w = inf (g = 0): the wheel keeps its speed, Omega1 = 0; I_w = 0 (g = -1/Q_Omega): the tangential
    force is constant, Q1 = 0, whatever the rail does."""
    base = jc.load_preset("afferrante2009")
    spacings = (0.0, 1.1)
    v, lam = 30.0, np.array([0.04, 0.09])
    rough = base.ripple.amplitude * np.exp(-2j * np.pi / lam[:, None] * np.asarray(spacings))
    for inertia in (float("inf"), 0.0):
        s = jc.replace(base, {"wheel.inertia": inertia})
        omega, c, rot, lag, _, k = contact_inputs(s, v, lam)
        h = jnp.asarray(synthetic_surface(np.asarray(omega), spacings, scale=0.5))
        r = solve.solve_contacts(
            h, jnp.asarray(rough), wheel_receptance(s.wheel, omega)[:, None], k,
            contact.Coefficients(*(x[:, None] for x in c)), rot[:, None], lag=lag[:, None],
            omega=omega, radius=s.wheel.radius,
        )  # fmt: skip
        if inertia == 0.0:
            assert np.max(np.abs(np.asarray(r.q1))) <= 1e-12 * np.max(
                np.abs(np.asarray(c.q_p[:, None] * r.p1))
            )
        else:
            np.testing.assert_array_equal(np.asarray(r.omega1), 0.0)
        assert np.max(np.abs(np.asarray(r.u1))) > 0


def test_gradients_through_the_solve_are_finite_and_match_differences():
    s0 = jc.load_preset("afferrante2009")
    spacings = (0.0, 1.1)
    v, lam = 30.0, jnp.array([0.04, 0.09])

    def growth(load, longitudinal):
        s = jc.replace(s0, {"contact.normal_load": load})
        omega, c, rot, lag, _, k = contact_inputs(s, v, lam)
        h = bogie.receptance_matrix(s.track, omega, spacings)
        if longitudinal:
            full = jnp.zeros(h.shape[:-2] + (4, 4), h.dtype).at[..., 0::2, 0::2].set(h)
            h = full.at[..., 1::2, 1::2].set(0.3 * h)
        r = solve.solve_contacts(
            h, s.ripple.amplitude * jnp.exp(-2j * jnp.pi / lam[:, None] * jnp.asarray(spacings)),
            wheel_receptance(s.wheel, omega)[:, None], k, contact.Coefficients(*(x[:, None] for x in c)),
            rot[:, None], lag=lag[:, None], omega=omega, radius=s.wheel.radius,
        )  # fmt: skip
        return jnp.sum(jnp.real(r.w1))

    load = float(s0.contact.normal_load)
    h = 1e-5 * load
    for longitudinal in (False, True):
        grad = float(jax.grad(growth)(load, longitudinal))
        fd = (float(growth(load + h, longitudinal)) - float(growth(load - h, longitudinal))) / (2 * h)
        assert np.isfinite(grad) and grad != 0
        np.testing.assert_allclose(grad, fd, rtol=1e-6)


def test_interleave_orders_the_blocks_per_contact():
    rng = np.random.default_rng(1)
    blocks = rng.normal(size=(5, 3, 3, 2, 2)) + 1j * rng.normal(size=(5, 3, 3, 2, 2))
    h = np.asarray(solve.interleave(blocks))
    assert h.shape == (5, 6, 6)
    for j, m, a, b in np.ndindex(3, 3, 2, 2):
        assert h[:, 2 * j + a, 2 * m + b].tolist() == blocks[:, j, m, a, b].tolist()
    with pytest.raises(ValueError, match=r"blocks.shape = \(3, 2, 2, 2\) must end in \(N, N, 2, 2\)"):
        solve.interleave(np.zeros((3, 2, 2, 2)))


def test_bad_shapes_are_refused():
    c = contact.Coefficients(1.0, -1.0, 1.0, -1.0)
    with pytest.raises(ValueError, match=r"track.shape = \(3, 3\) must end in \(N, N\)"):
        solve.solve_contacts(jnp.eye(3), jnp.ones(2), 0.0, 1e9, c, 0.0)
    with pytest.raises(ValueError, match="needs the angular frequency omega"):
        solve.solve_contacts(jnp.eye(4), jnp.ones(2), 0.0, 1e9, c, 0.0)
    with pytest.raises(ValueError, match="roughness.shape"):
        solve.solve_contacts(jnp.eye(1), 1.0, 0.0, 1e9, c, 0.0)
