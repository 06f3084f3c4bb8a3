"""The rail's 2 x 2 surface receptance (jaxcorr.receptances.surface): closed forms of the continuous Euler
rail and of the axial bar, reciprocity for every track model, H_vv = today's receptance, the discrete
track against a dense solve of a long finite lattice, the Timoshenko Green's functions against their
differential equations, the h = 0 limit, gradients of the new parameters, and finite values at the edges."""

import functools

import jax
import jax.numpy as jnp
import numpy as np
import pytest

import jaxcorr as jc
from jaxcorr.receptances.rail_discrete import cross_receptance
from jaxcorr.receptances.rail_section import ODD, greens, section_waves

OMEGA = 2 * np.pi * np.array([80.0, 350.0, 1200.0, 3000.0])  # rad/s
# response and force positions (m from a support, bay 0.65 m): above a loaded support, at a loaded
# mid-span, within a bay, on a support, across bays either way (one shape: the programs compile once)
X1 = np.array([0.0, 0.325, 0.1, 0.65, 1.9, -0.7])
X2 = np.array([0.0, 0.325, 0.2, 0.4, -0.3, 0.5])
H_UIC60 = 0.091  # m


def _continuous(beam="euler", layers=1, **extra):
    s = jc.load_preset("x2_uic60")
    rail = jc.Rail(**{**vars(s.track.rail), "head_height": H_UIC60, "loss_factor": 0.02})
    return jc.ContinuousTrack(
        rail=rail,
        pad_stiffness=120e6,
        spacing=0.65,
        pad_damping=16e3,
        pad_loss_factor=0.1,
        sleeper_mass=125.0,
        ballast_stiffness=140e6,
        ballast_damping=165e3,
        beam=beam,
        layers=layers,
        pad_longitudinal_stiffness=20e6,
        pad_longitudinal_damping=2.7e3,
        pad_longitudinal_loss_factor=0.1,
        **extra,
    )


def _discrete(beam="euler", loss=0.02, **extra):
    s = jc.load_preset("x2_uic60")
    rail = jc.Rail(**{**vars(s.track.rail), "head_height": H_UIC60, "loss_factor": loss})
    return jc.DiscreteTrack(
        **{
            **{k: getattr(s.track, k) for k in vars(s.track) if k != "rail"},
            "rail": rail,
            "beam": beam,
            **extra,
        }
    )


def _measured():
    rail = jc.load_preset("x2_uic60").track.rail
    f = np.array([100.0, 300.0, 1000.0, 3000.0, 5000.0])
    return jc.MeasuredTrack(
        rail=rail, frequencies_hz=tuple(f), real_part=tuple(1e-9 / f), imag_part=(-1e-9,) * 5
    )


def _rel(a, b):
    return float(np.max(np.abs(np.asarray(a) - np.asarray(b))) / np.max(np.abs(np.asarray(b))))


# --- closed forms of the continuous Euler rail and the axial bar --------------------------------------


def _euler_closed_form(track, omega, y):
    """G, ∂G/∂x1, ∂²G/∂x1∂x2 of the Euler rail on a one-layer smeared support, written here from the two
    waves G = -(i e^{-iβ|y|} + e^{-β|y|}) / (4 EJ β^3), β^4 = (m ω^2 - k_f)/EJ, -π/2 <= arg β <= 0."""
    rail = track.rail
    ej = rail.youngs_modulus * (1 + 1j * rail.loss_factor) * rail.second_moment
    kf = (
        track.pad_stiffness * (1 + 1j * track.pad_loss_factor) + 1j * omega * track.pad_damping
    ) / track.spacing
    q = (rail.mass_per_length * omega**2 - kf) / ej
    roots = np.stack(
        [np.abs(q) ** 0.25 * np.exp(1j * (np.angle(q) + 2 * np.pi * n) / 4) for n in range(-3, 1)]
    )
    ok = (np.angle(roots) <= 1e-14) & (np.angle(roots) >= -np.pi / 2 - 1e-14)
    beta = roots[np.argmax(ok, axis=0), np.arange(q.size)]
    ay, sy = np.abs(y), np.sign(y)
    g = -(1j * np.exp(-1j * beta * ay) + np.exp(-beta * ay)) / (4 * ej * beta**3)
    dg = -sy * (np.exp(-1j * beta * ay) - np.exp(-beta * ay)) / (4 * ej * beta**2)
    d2g = (1j * np.exp(-1j * beta * ay) - np.exp(-beta * ay)) / (4 * ej * beta)  # G''
    return g, dg, -d2g


def _axial_closed_form(track, omega, y):
    rail = track.rail
    ea = rail.youngs_modulus * (1 + 1j * rail.loss_factor) * rail.area
    kx = (
        track.pad_longitudinal_stiffness * (1 + 1j * track.pad_longitudinal_loss_factor)
        + 1j * omega * track.pad_longitudinal_damping
    ) / track.spacing
    kappa = np.sqrt((rail.mass_per_length * omega**2 - kx) / ea + 0j)
    kappa = np.where(kappa.imag > 0, -kappa, kappa)
    return np.exp(-1j * kappa * np.abs(y)) / (2j * kappa * ea)


@pytest.mark.parametrize("y", [0.0, 0.13, -0.4, 2.5])
def test_continuous_euler_matches_the_two_wave_closed_form(y):
    track = _continuous()
    H = np.asarray(jc.surface_receptance(track, OMEGA, y, 0.0))
    g, dg, d2 = _euler_closed_form(track, OMEGA, y)
    h = track.rail.head_height
    assert _rel(H[:, 0, 0], g) < 1e-10
    assert _rel(H[:, 1, 0], h * dg) < 1e-10 if y else np.all(H[:, 1, 0] == 0)
    # H_vl = h ∂G(x1 - x2)/∂x2 = -h G'(y)
    assert _rel(H[:, 0, 1], -h * dg) < 1e-10 if y else np.all(H[:, 0, 1] == 0)
    assert _rel(H[:, 1, 1], _axial_closed_form(track, OMEGA, y) + h * h * d2) < 1e-10


def test_axial_bar_static_limit():
    """u = Q e^{-sqrt(k_x/EA)|x|} / (2 sqrt(k_x EA)) as omega -> 0 without damping."""
    track = _continuous()
    rail = jc.Rail(**{**vars(track.rail), "loss_factor": 0.0})
    lossless = jc.ContinuousTrack(
        **{**vars(track), "rail": rail, "pad_longitudinal_loss_factor": 0.0, "pad_longitudinal_damping": 0.0}
    )
    omega, y = np.array([2 * np.pi * 1e-3]), 0.7
    H = np.asarray(jc.surface_receptance(lossless, omega, y, 0.0))[0]
    axial = H[1, 1] - rail.head_height**2 * _euler_closed_form(lossless, omega, y)[2][0]
    kx = track.pad_longitudinal_stiffness / track.spacing
    ea = rail.youngs_modulus * rail.area
    static = np.exp(-np.sqrt(kx / ea) * y) / (2 * np.sqrt(kx * ea))
    assert abs(axial - static) / static < 1e-9


# --- Timoshenko Green's functions against their differential equations --------------------------------


def _timoshenko_terms(rail):
    shear = rail.youngs_modulus / (2 * (1 + rail.poisson_ratio)) * (1 + 1j * rail.loss_factor)
    return (
        rail.youngs_modulus * (1 + 1j * rail.loss_factor) * rail.second_moment,
        rail.shear_coefficient * shear * rail.area,
        rail.mass_per_length * rail.second_moment / rail.area,
    )


@pytest.mark.parametrize("omega", [2 * np.pi * 300.0, 2 * np.pi * 2500.0])
def test_timoshenko_greens_functions_solve_the_beam_equations(omega):
    rail = _continuous().rail
    kf = 1.5e8 * (1 + 0.1j)
    ej, kga, rho_j = _timoshenko_terms(rail)
    m = rail.mass_per_length
    ks, amps = section_waves(rail, "timoshenko", omega, kf)

    def field(name, order):
        f = lambda x: greens(ks, amps[name], ODD[name], x)  # noqa: E731
        for _ in range(order):
            f = jax.jacfwd(f)
        return f

    x = 0.37
    for load in ("F", "M"):
        w, psi = "w" + load, "psi" + load
        shear = (
            kga * (field(w, 2)(x) - field(psi, 1)(x)) - kf * field(w, 0)(x) + m * omega**2 * field(w, 0)(x)
        )
        bend = (
            ej * field(psi, 2)(x)
            + kga * (field(w, 1)(x) - field(psi, 0)(x))
            + rho_j * omega**2 * field(psi, 0)(x)
        )
        scale = abs(kga * field(w, 2)(x)) + abs(ej * field(psi, 2)(x))
        assert abs(shear) / scale < 1e-9 and abs(bend) / scale < 1e-9
    tiny = 1e-12
    # unit force: ψ continuous (odd, zero on the load), the shear force κGA(w' - ψ) jumps by -1
    assert abs(sum(amps["psiF"])) < 1e-12 * abs(amps["psiF"][0])
    assert abs(2 * kga * field("wF", 1)(tiny) + 1) < 1e-8
    # unit moment: w continuous (odd), the bending moment EJ ψ' jumps by -1
    assert abs(sum(amps["wM"])) < 1e-12 * abs(amps["wM"][0])
    assert abs(2 * ej * field("psiM", 1)(tiny) + 1) < 1e-8
    # reciprocity of the two odd ones: G_wM(x) = G_ψF(-x)
    assert abs(field("wM", 0)(x) - field("psiF", 0)(-x)) < 1e-14 * abs(field("wM", 0)(x))


def test_timoshenko_tends_to_euler_at_high_shear_stiffness_and_low_frequency():
    track = _continuous("timoshenko")
    stiff = jc.ContinuousTrack(
        **{**vars(track), "rail": jc.Rail(**{**vars(track.rail), "shear_coefficient": 1e6})}
    )
    euler = jc.ContinuousTrack(**{**vars(track), "beam": "euler"})
    # what remains is the rotary inertia ρJω^2 of the Timoshenko rail: a difference growing as ω^2
    rel = []
    for f in (5.0, 10.0):
        a = np.asarray(jc.surface_receptance(stiff, 2 * np.pi * f, 0.4, 0.0))
        b = np.asarray(jc.surface_receptance(euler, 2 * np.pi * f, 0.4, 0.0))
        rel.append(np.abs(a - b) / np.abs(b))
    assert np.all(rel[0] < 3e-6)
    bending = [(0, 0), (0, 1), (1, 0)]  # H_ll adds the axial bar, which both beams share
    assert all(3.9 < rel[1][i, j] / rel[0][i, j] < 4.1 for i, j in bending)


# --- reciprocity, H_vv, the h = 0 limit -------------------------------------------------------------------


def _tracks():
    return {
        "continuous euler": _continuous("euler", layers=2),
        "continuous timoshenko": _continuous("timoshenko", layers=2),
        "discrete euler": _discrete("euler"),
        "discrete timoshenko": _discrete("timoshenko"),
        "euler tail": jc.load_preset("afferrante2009").track,
    }


@pytest.mark.parametrize("name", list(_tracks()))
def test_reciprocity(name):
    track = _tracks()[name]
    a = np.asarray(jc.surface_receptance(track, OMEGA[:, None], X1, X2))
    b = np.asarray(jc.surface_receptance(track, OMEGA[:, None], X2, X1))
    scale = np.max(np.abs(a))
    assert np.max(np.abs(a[..., 1, 0] - b[..., 0, 1])) < 1e-12 * scale
    assert np.max(np.abs(a[..., 0, 0] - b[..., 0, 0])) < 1e-12 * scale
    assert np.max(np.abs(a[..., 1, 1] - b[..., 1, 1])) < 1e-12 * scale
    assert np.all(np.isfinite(a))


def test_vertical_entry_is_todays_receptance():
    for track in (_continuous("euler", layers=2), _continuous("timoshenko", layers=2)):
        x = np.array([0.0, 0.21, -1.3])
        H = jc.surface_receptance(track, OMEGA[:, None], x, 0.0)
        assert np.array_equal(H[..., 0, 0], jc.receptance(track, OMEGA[:, None], x))
    for track in (_discrete("euler"), _discrete("timoshenko")):
        H = jc.surface_receptance(track, OMEGA[:, None], X1, X2)
        # one expression in two compiled programs: a few ulps apart (XLA contracts multiply-adds per program)
        assert _rel(H[..., 0, 0], jax.jit(cross_receptance)(track, OMEGA[:, None], X1, X2)) < 1e-13
        point = jc.receptance(track, OMEGA)  # the point receptance above a sleeper (another formula)
        assert _rel(H[:, 0, 0, 0], point) < 1e-12  # X1[0] = X2[0] = 0
    tail = jc.load_preset("afferrante2009").track
    H = jc.surface_receptance(tail, OMEGA, 0.0, 0.0)
    assert _rel(H[:, 0, 0], jc.receptance(tail, OMEGA)) < 1e-14
    assert np.all(H[:, 1, :] == 0) and np.all(H[:, :, 1] == 0)  # no cross-section: no longitudinal motion
    H = jc.surface_receptance(tail, OMEGA, 0.3, 0.1)
    assert _rel(H[:, 0, 0], jc.receptance(tail, OMEGA, 0.2)) < 1e-14
    measured = _measured()
    H = jc.surface_receptance(measured, OMEGA, 0.2, 0.2)
    assert np.array_equal(H[:, 0, 0], jc.receptance(measured, OMEGA))
    assert np.all(H[:, 1, :] == 0) and np.all(H[:, :, 1] == 0)


@pytest.mark.parametrize("name", ["continuous euler", "continuous timoshenko", "discrete timoshenko"])
def test_zero_head_height_leaves_no_coupling(name):
    track = _tracks()[name]
    flat = type(track)(**{**vars(track), "rail": jc.Rail(**{**vars(track.rail), "head_height": 0.0})})
    H = np.asarray(jc.surface_receptance(flat, OMEGA[:, None], X1, X2))
    assert np.all(H[..., 0, 1] == 0) and np.all(H[..., 1, 0] == 0)
    full = np.asarray(jc.surface_receptance(track, OMEGA[:, None], X1, X2))
    assert np.array_equal(H[..., 0, 0], full[..., 0, 0])
    assert np.all(H[..., 1, 1] != full[..., 1, 1])  # the h^2 bending term


# --- the discrete track: derivatives of the vertical receptance, and a dense finite lattice ------------


def test_discrete_euler_is_the_derivative_of_the_cross_receptance():
    """Euler: H_lv = h ∂H/∂x, H_vl = h ∂H/∂d, H_ll - axial = h^2 ∂²H/∂x∂d of cross_receptance (forward
    AD of a function smooth away from x = d), near the load and near and between supports."""
    track = _discrete("euler")
    no_lever = _with(track, "rail", "head_height", 0.0)
    h = track.rail.head_height
    d = 0.2
    xs = np.array([0.2 + 1e-3, 0.2 - 1e-3, 0.65 + 1e-4, 0.65 - 1e-4, 1.0, -0.9])

    def along(f):  # f(omega, x, d) -> one complex value, mapped over omega (rows) and x (columns)
        return jax.jit(jax.vmap(jax.vmap(f, in_axes=(None, 0, None)), in_axes=(0, None, None)))

    cross = lambda omega, x, d_: cross_receptance(track, omega, x, d_)  # noqa: E731
    dx = along(jax.jacfwd(cross, argnums=1))(OMEGA, xs, d)
    dd = along(jax.jacfwd(cross, argnums=2))(OMEGA, xs, d)
    dxd = along(jax.jacfwd(jax.jacfwd(cross, argnums=2), argnums=1))(OMEGA, xs, d)
    H = np.asarray(jc.surface_receptance(track, OMEGA[:, None], xs, np.full(6, d)))
    axial = np.asarray(jc.surface_receptance(no_lever, OMEGA[:, None], xs, np.full(6, d)))[..., 1, 1]
    scale = np.abs(H[..., 0, 0]) * h / 0.5  # h G / (a length of the order of the bending wavelength)
    assert np.all(np.abs(H[..., 1, 0] - h * dx) < 1e-9 * scale)
    assert np.all(np.abs(H[..., 0, 1] - h * dd) < 1e-9 * scale)
    assert np.all(np.abs(H[..., 1, 1] - axial - h * h * dxd) < 1e-9 * scale * h)


def _dense_lattice(track, omega, x, d, n_supports=601):
    """(len(x), 2, 2) surface receptances at x (m) for loads at d (m, as long as x) of a finite lattice of
    n_supports supports at nL (centred on 0): responses to a unit vertical force, a unit moment and a unit
    axial force at d, from the free Euler rail's Green's functions (written here)
    and the support reactions solved as a dense linear system."""
    rail = track.rail
    ej = rail.youngs_modulus * (1 + 1j * rail.loss_factor) * rail.second_moment
    ea = rail.youngs_modulus * (1 + 1j * rail.loss_factor) * rail.area
    m = rail.mass_per_length
    q = m * omega**2 / ej
    beta = np.abs(q) ** 0.25 * np.exp(1j * np.angle(q) / 4)  # arg in [-π/2, 0] for Im q <= 0
    if np.angle(q) > 0:
        beta = np.abs(q) ** 0.25 * np.exp(1j * (np.angle(q) - 2 * np.pi) / 4)

    def g_wf(y):
        ay = np.abs(y)
        return -(1j * np.exp(-1j * beta * ay) + np.exp(-beta * ay)) / (4 * ej * beta**3)

    def g_psif(y):  # ∂G/∂y
        ay = np.abs(y)
        return -np.sign(y) * (np.exp(-1j * beta * ay) - np.exp(-beta * ay)) / (4 * ej * beta**2)

    def g_psim(y):  # -∂²G/∂y²
        ay = np.abs(y)
        return -(1j * np.exp(-1j * beta * ay) - np.exp(-beta * ay)) / (4 * ej * beta)

    kappa = omega * np.sqrt(m / ea)
    kappa = np.where(kappa.imag > 0, -kappa, kappa)

    def g_u(y):
        return np.exp(-1j * kappa * np.abs(y)) / (2j * kappa * ea)

    big_k = complex(jc.receptances.support_stiffness(track, omega))
    k_x = track.pad_longitudinal_stiffness * (1 + 1j * track.pad_longitudinal_loss_factor) + (
        1j * omega * track.pad_longitudinal_damping
    )
    xn = (np.arange(n_supports) - n_supports // 2) * track.spacing
    eye = np.eye(n_supports)
    a_v = eye + big_k * g_wf(xn[:, None] - xn[None, :])
    a_u = eye + k_x * g_u(xn[:, None] - xn[None, :])
    # support deflections (columns: the loads at d) under a force, under a moment (w at xn for M at d:
    # -∂G/∂y(xn - d)) and the axial displacements under an axial force
    rows = xn[:, None] - d[None, :]
    w_f = np.linalg.solve(a_v, g_wf(rows))
    w_m = np.linalg.solve(a_v, -g_psif(rows))
    u_q = np.linalg.solve(a_u, g_u(rows))
    h = rail.head_height
    to = x[:, None] - xn[None, :]  # response points x rows, supports columns

    def reactions(g, w):
        return np.einsum("pn,np->p", g(to), w)

    hvv = g_wf(x - d) - big_k * reactions(g_wf, w_f)
    hlv = h * (g_psif(x - d) - big_k * reactions(g_psif, w_f))
    hvl = h * (-g_psif(x - d) - big_k * reactions(g_wf, w_m))
    bend = g_psim(x - d) - big_k * reactions(g_psif, w_m)
    hll = g_u(x - d) - k_x * reactions(g_u, u_q) + h * h * bend
    return np.moveaxis(np.array([[hvv, hvl], [hlv, hll]]), -1, 0)


def test_discrete_euler_against_a_dense_finite_lattice():
    track = _discrete(
        "euler",
        loss=0.1,
        pad_longitudinal_stiffness=20e6,
        pad_longitudinal_loss_factor=0.25,
        pad_longitudinal_damping=2.7e3,
    )
    x, d = X1, X2
    symmetric = x == d  # ψ at a symmetric load point vanishes: the off-diagonal terms are round-off
    surface = np.asarray(jc.surface_receptance(track, OMEGA[:, None], x, d))
    for omega, H in zip(OMEGA, surface, strict=True):
        ref = _dense_lattice(track, omega, x, d)
        for i, j in ((0, 0), (1, 0), (0, 1), (1, 1)):
            if i != j:
                tiny = 1e-13 * np.abs(H[symmetric, 0, 0])
                assert np.all(np.abs(H[symmetric, i, j]) < tiny) and np.all(
                    np.abs(ref[symmetric, i, j]) < tiny
                )
            keep = ~symmetric if i != j else slice(None)
            err = np.abs(H[keep, i, j] - ref[keep, i, j]) / np.abs(ref[keep, i, j])
            assert np.all(err < 1e-6), (omega, i, j, err)  # the finite lattice: 2e-7 (axial), 3e-13


@functools.partial(jax.jit, static_argnums=1)
def _free_timoshenko(rail, name, omega, y):
    ks, amps = section_waves(rail, "timoshenko", omega, 0.0)
    return greens(ks, amps[name], ODD[name], y)


def test_discrete_timoshenko_against_a_dense_finite_lattice():
    """The lattice sums with odd Green's functions, checked on the Timoshenko rail by a dense solve that
    uses the same free-rail waves (tested above against the beam equations)."""
    track = _discrete("timoshenko", loss=0.1)
    h = track.rail.head_height
    n = 601
    xn = (np.arange(n) - n // 2) * track.spacing
    surface = np.asarray(jc.surface_receptance(track, OMEGA[:, None], X1, X2))
    axial = np.asarray(
        jc.surface_receptance(_with(track, "rail", "head_height", 0.0), OMEGA[:, None], X1, X2)
    )
    for row in (1, 3):  # 350 Hz, 3 kHz
        omega = OMEGA[row]
        g = {name: functools.partial(_free_timoshenko, track.rail, name, omega) for name in ODD}
        big_k = complex(jc.receptances.support_stiffness(track, omega))
        a_v = np.eye(n) + big_k * g["wF"](xn[:, None] - xn[None, :])
        w_f = np.linalg.solve(a_v, g["wF"](xn[:, None] - X2[None, :]))  # columns: the loads
        w_m = np.linalg.solve(a_v, g["wM"](xn[:, None] - X2[None, :]))
        to = X1[:, None] - xn[None, :]
        hlv = h * (g["psiF"](X1 - X2) - big_k * np.einsum("pn,np->p", g["psiF"](to), w_f))
        hvl = h * (g["wM"](X1 - X2) - big_k * np.einsum("pn,np->p", g["wF"](to), w_m))
        bend = h * h * (g["psiM"](X1 - X2) - big_k * np.einsum("pn,np->p", g["psiF"](to), w_m))
        H = surface[row]
        symmetric = X1 == X2  # ψ at a loaded support or mid-span vanishes by symmetry
        tiny = 1e-12 * np.abs(H[symmetric, 0, 0])
        for got, want in ((H[:, 1, 0], hlv), (H[:, 0, 1], hvl)):
            assert np.all(np.abs(got[symmetric]) < tiny) and np.all(
                np.abs(want[symmetric]) < 1e-6 * np.abs(H[symmetric, 0, 0])  # the finite lattice: nearly
            )
            err = np.abs(got - want)[~symmetric] / np.abs(want[~symmetric])
            assert np.all(err < 1e-6), (omega, err)
        assert np.all(np.abs(H[:, 1, 1] - axial[row, :, 1, 1] - bend) < 1e-6 * np.abs(bend))


# --- gradients and edges ---------------------------------------------------------------------------------

NEW_PARAMETERS = [
    ("rail", "head_height"),
    ("track", "pad_longitudinal_stiffness"),
    ("track", "pad_longitudinal_loss_factor"),
    ("track", "pad_longitudinal_damping"),
]


def _with(track, where, name, value):
    if where == "rail":
        return type(track)(**{**vars(track), "rail": jc.Rail(**{**vars(track.rail), name: value})})
    return type(track)(**{**vars(track), name: value})


@pytest.mark.parametrize("name", ["continuous timoshenko", "discrete euler"])
def test_gradients_of_the_new_parameters_match_finite_differences(name):
    track = _tracks()[name]
    omega, x1, x2 = 2 * np.pi * 700.0, 0.5, 0.1
    # about a nonzero loss factor (the tracks' values, or 0.05 where they have none)
    values = np.array([getattr(track.rail if w == "rail" else track, p) or 0.05 for w, p in NEW_PARAMETERS])

    @jax.jit
    def scalar(v):
        t = track
        for (where, pname), value in zip(NEW_PARAMETERS, v, strict=True):
            t = _with(t, where, pname, value)
        H = jc.surface_receptance(t, omega, x1, x2)
        return jnp.sum(jnp.abs(H[1, :]) ** 2) * 1e18 + jnp.real(H[0, 1]) * 1e9

    ad = np.asarray(jax.jit(jax.grad(scalar))(values))
    for n, (_, pname) in enumerate(NEW_PARAMETERS):
        step = np.zeros(4)
        step[n] = 1e-5 * values[n]
        fd = (scalar(values + step) - scalar(values - step)) / (2 * step[n])
        assert abs(fd) > 0 and abs(ad[n] - fd) <= 1e-5 * abs(fd), (pname, ad[n], fd)


@pytest.mark.parametrize("name", list(_tracks()))
def test_finite_on_supports_at_mid_span_at_the_load_and_at_low_frequency(name):
    track = _tracks()[name]
    omega = 2 * np.pi * np.array([0.5, 5.0, 350.0, 3000.0])[:, None]
    x, d = X1, X2
    H = np.asarray(jc.surface_receptance(track, omega, x, d))
    assert H.shape == (4, 6, 2, 2) and np.all(np.isfinite(H))
    grad = jax.grad(
        lambda v: jnp.sum(jnp.abs(jc.surface_receptance(_with(track, "rail", "head_height", v), omega, x, d)))
    )(0.09)
    assert np.isfinite(grad)
    if name.startswith("discrete"):  # the point receptance is finite and the axial one positive-real at low f
        low = H[0, 0, 1, 1]
        assert low.real > 0 and abs(low.imag) < 0.1 * low.real


def test_bad_inputs_are_refused_before_any_computation():
    track = _continuous()
    with pytest.raises(ValueError, match="omega"):
        jc.surface_receptance(track, 0.0, 0.0, 0.0)
    with pytest.raises(ValueError, match="omega"):
        jc.surface_receptance(track, np.array([100.0, -1.0]), 0.0, 0.0)
    with pytest.raises(ValueError, match="x_response"):
        jc.surface_receptance(track, 100.0, np.nan, 0.0)
    with pytest.raises(ValueError, match="x_force"):
        jc.surface_receptance(track, 100.0, 0.0, np.inf)
    with pytest.raises(ValueError, match="no surface receptance model"):
        jc.surface_receptance("ballast", 100.0, 0.0, 0.0)
    with pytest.raises(ValueError, match="x_response must equal x_force"):
        jc.surface_receptance(_measured(), 2 * np.pi * 500.0, 0.2, 0.0)


def test_exports():
    assert jc.surface_receptance is jc.receptances.surface_receptance
