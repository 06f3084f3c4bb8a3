"""The linearised transient FASTSIM (jaxcorr.creep.linear_transient): it is the small-amplitude limit of
the time-marched rolling transfer functions, its zeta -> 0 limit is the derivative of steady FASTSIM, it
meets closed forms derived for one strip, its gradients match finite differences, and it is NaN-free,
jittable and checks its input."""

import jax
import jax.numpy as jnp
import numpy as np
import pytest

import jaxcorr as jc
from jaxcorr.creep import fastsim as fs
from jaxcorr.creep import linear_transient as lt
from jaxcorr.creep import transfer as tf
from jaxcorr.creep.kalker import creepage_flexibilities
from jaxcorr.creep.transient import covering_grid, transient_fastsim

A, B, N, MU, G, NU = 6e-3, 4e-3, 1e5, 0.3, 8e10, 0.28
ZETA = np.array([0.1, 0.5, 2.0, 5.0])
# the grid of the rolling_transfer comparison (its tests use the same): even counts, so that both models
# have the same element centres; Kalker's parabolic pressure, whose slip zone two elements resolve at the
# preset's tractive ratio
SMALL = {"nx": 16, "ny": 6, "pressure_shape": "parabolic"}
RATIOS = ("force", "dissipation", "centroid", "wear")
MARCH = jax.jit(lambda *args: transient_fastsim(*args, pressure_shape="parabolic"))


@pytest.fixture(scope="module")
def system():
    return jc.load_preset("afferrante2009")


@pytest.fixture(scope="module")
def linear(system):
    a0 = tf.setup(system).a0
    r = lt.linear_transient_system(system, 4 * np.pi * a0 / ZETA, **SMALL)
    return {drive: lt.transfer_ratios(r, drive) for drive in tf.DRIVE_OPTIONS}


@pytest.mark.parametrize("amplitude", [0.01, 0.001])
@pytest.mark.parametrize("drive", tf.DRIVE_OPTIONS)
def test_matches_rolling_transfer(system, linear, drive, amplitude):
    """The time march's first harmonic at amplitude e against the linearisation.

    A smooth response changes its first harmonic by O(e^2) (the cubic term; the quadratic one only
    shifts the mean and feeds the second harmonic), so at e = 0.001 the two agree to 2e-5 = 20 e^2. At
    e = 0.01 the load drive moves each strip's ends by e a / 3 = 3e-3 a and some end then crosses an
    element edge during the cycle (element length a / 8): a kink whose share of the first harmonic is of
    the order of e, so there the bound is 3 e relative to the ratio where it exceeds 1 (the dissipation,
    which counts the elastic energy the material carries out of the patch, reaches 3 times its
    quasi-steady harmonic at zeta = 5). The creepage drive's force is piecewise linear in the creepage at
    fixed load and no element changes its stick/slip state: equal to round-off.
    """
    a0 = tf.setup(system).a0
    rt = tf.rolling_transfer(system, 4 * np.pi * a0 / ZETA, drive, amplitude=amplitude, **SMALL)
    lin = linear[drive]
    assert float(lin.creepage) == pytest.approx(rt.creepage, rel=1e-12)
    np.testing.assert_allclose(np.asarray(lin.zeta), ZETA, rtol=1e-12)
    errors = {}
    for name in RATIOS:
        want = np.asarray(getattr(lin, name))
        errors[name] = (np.abs(want - getattr(rt, name)) / np.maximum(1.0, np.abs(want))).max()
    bound = 20 * amplitude**2 if amplitude < 0.005 else 3 * amplitude
    for name in RATIOS:
        assert errors[name] < bound, (name, errors[name])
    if drive == "creepage":
        assert errors["force"] < 1e-12
    elif amplitude > 0.005:
        # the difference at 1 % is the nonlinearity of the march, not the method: it is well above the
        # O(e^2) bound of a smooth response
        assert max(errors.values()) > 20 * amplitude**2


@pytest.mark.parametrize("drive", tf.DRIVE_OPTIONS)
def test_matches_the_march_per_strip(drive):
    """Every output, per strip, against the first harmonic of transient_fastsim itself, with lateral
    creepage and spin (so the slip direction turns): 12 x 4 elements, parabolic pressure, a period of
    exactly 60 steps (zeta = 2 pi nx / 60) fitted over two whole periods after the warm-up, amplitude
    e = 1e-4. No element switches at that amplitude, so the difference is the O(e^2) of a smooth
    response: bound 10 e^2 relative."""
    nx, ny, period, e = 12, 4, 60, 1e-4
    xi0, eta, phi = 8e-4, 2e-4, 0.4
    zeta = 2 * np.pi * nx / period
    dx = 2 * A / nx
    grid = covering_grid(A, B, dx, 2 * B / ny)  # patch_grid's centres plus a rim of empty elements
    n = grid.x.shape[0] + 1 + 2 * period
    t = np.arange(n) * dx  # V = 1
    omega = zeta / (2 * A)
    mod = 1 + e * np.cos(omega * t)
    load = N * mod if drive == "load" else np.full(n, N)
    xi = xi0 * mod if drive == "creepage" else np.full(n, xi0)
    h = MARCH(
        jnp.asarray(xi), jnp.full(n, eta), jnp.full(n, phi), jnp.asarray(load), A, B, N, MU, G, NU, grid
    ).history
    fit = slice(n - 2 * period, n)

    def harmonic(series):
        return tf.first_harmonic(np.asarray(series)[fit], t[fit], omega) / e

    exit_phase = np.exp(-1j * omega * float(grid.x[-1]))  # the exiting rail point is at X = V t + x_exit
    strips = np.array([harmonic(h.wear_exit[:, j]) for j in range(1, ny + 1)]) * exit_phase
    r = lt.linear_transient(xi0, eta, phi, N, A, B, MU, G, NU, zeta, nx=nx, ny=ny, pressure_shape="parabolic")
    got = getattr(r, drive)
    for name, want in (("fx", harmonic(h.fx)), ("fy", harmonic(h.fy)), ("power", harmonic(h.power))):
        assert abs(complex(getattr(got, name)) - want) < 10 * e**2 * abs(want), name
    want_m = harmonic(h.centroid * h.power)
    assert abs(complex(got.moment) - want_m) < 10 * e**2 * abs(want_m)
    np.testing.assert_allclose(
        np.asarray(got.wear_strips), strips, rtol=0, atol=10 * e**2 * np.abs(strips).max()
    )
    # the rim rows of the covering grid stay empty
    assert np.abs(np.asarray(h.wear_exit)[:, [0, -1]]).max() == 0


def steady_outputs(xi0, eta, phi, nx, ny, flexibility, shape):
    """Steady FASTSIM on the fixed grid at relative load and creepage changes (e_load, e_xi)."""
    fitted = fs.patch_grid(A, B, nx, ny)
    # with the empty column behind the patch where the linear law books the released energy
    grid = fitted._replace(x=jnp.concatenate([fitted.x, fitted.x[-1:] - fitted.dx]))

    def outputs(e):
        load = N * (1 + e[0])
        xi = xi0 * (1 + e[1])
        scale = (load / N) ** (1 / 3)
        a, b = A * scale, B * scale
        flex = fs.flexibilities(xi, eta, phi, a, b, G, NU, flexibility)
        r = fs.fastsim_on_grid(xi, eta, phi, load, a, b, MU, flex, grid, pressure_shape=shape, release=True)
        return jnp.concatenate(
            [jnp.stack([r.fx, r.fy, r.power, r.centroid * r.power, jnp.sum(r.wear) * grid.dy]), r.wear]
        )

    return outputs


def flat(h: lt.Harmonics):
    return np.concatenate([np.asarray([h.fx, h.fy, h.power, h.moment, h.wear]), np.asarray(h.wear_strips)])


@pytest.mark.parametrize(
    "flexibility, shape, nx, ny",
    [("three", "parabolic", 16, 6), ("weighted", "elliptic", 12, 4)],
)
def test_zero_frequency_is_the_steady_derivative(flexibility, shape, nx, ny):
    """zeta -> 0: the recursion at z = 1 is the derivative of steady FASTSIM on the same grid by the
    relative load (patch, pressure and flexibilities following it) and by the relative creepage."""
    xi0, eta, phi = 8e-4, 3e-4, 0.6
    r = lt.linear_transient(
        xi0, eta, phi, N, A, B, MU, G, NU, ZETA, nx=nx, ny=ny, flexibility=flexibility, pressure_shape=shape
    )
    outputs = steady_outputs(xi0, eta, phi, nx, ny, flexibility, shape)
    jac = np.asarray(jax.jit(jax.jacfwd(outputs))(jnp.zeros(2)))
    mean = np.asarray(jax.jit(outputs)(jnp.zeros(2)))
    for got, want in (
        (flat(r.load_steady), jac[:, 0]),
        (flat(r.creepage_steady), jac[:, 1]),
        (flat(r.mean), mean),
    ):
        np.testing.assert_allclose(got, want, rtol=1e-10, atol=1e-12 * np.abs(want).max())
    # and the harmonic at small zeta tends to it linearly (zeta of ZETA's shape: the same compiled program)
    small = lt.linear_transient(
        xi0, eta, phi, N, A, B, MU, G, NU, 1e-4 * 2.0 ** np.arange(4), nx=nx, ny=ny,
        flexibility=flexibility, pressure_shape=shape,
    )  # fmt: skip
    dev = np.abs(np.asarray(small.load.fx) - float(r.load_steady.fx))
    np.testing.assert_allclose(dev[1:] / dev[:-1], 2.0, rtol=1e-3)


# One strip pair (ny = 2: strips at y = +-b/2, half-length h = a sqrt(3)/2), longitudinal creepage,
# parabolic pressure p_n = p_c (1 - x^2/h^2), flexibility L = L1; continuum limit of the march (derived
# in docs/contact.md, "Linearised transient FASTSIM"). k = zeta / (2 a0).
STRIP_NX = 400


def strip_constants():
    l1 = float(creepage_flexibilities(A, B, G, NU)[0])
    h = A * np.sqrt(3) / 2
    p_c = 2 * N / (np.pi * A * B) * 0.75
    return l1, h, p_c, ZETA / (2 * A)


def entry_integral(k, d):
    """(1 - e^{-i k d}) / (i k): the displacement harmonic of material that has stuck for a length d."""
    return (1 - np.exp(-1j * k * d)) / (1j * k)


def test_strip_creepage_drive_closed_form():
    """Partial slip, creepage drive. The stick zone is d = 2h - xi h^2 / (L mu p_c) long; its
    displacement harmonic is xi0 (1 - e^{-iks})/(ik) at a distance s from the leading edge, the slip
    zone's traction mu p_n does not change, and the stick/slip boundary moves by u/s there. Then
    force: (2/(ikd)) (1 - (1 - e^{-ikd})/(ikd)); dissipation: (p_s E + Pi)/(p_s d + Pi); wear at a rail
    point: (int_slip p_n e^{-ikx} dx + p_s E e^{-ik x_s})/(Pi + p_s d), with E = (1 - e^{-ikd})/(ik),
    p_s = p_n(x_s), Pi = int_slip p_n dx. The march resolves the boundaries to one element, a phase of
    at most k dx = zeta / nx: the bound."""
    xi0 = 4e-4
    l1, h, p_c, k = strip_constants()
    d = 2 * h - xi0 * h * h / (l1 * MU * p_c)
    x_s = h - d
    assert 0.5 * h < d < 2 * h  # partial slip
    nodes, weights = np.polynomial.legendre.leggauss(20)  # exact for the polynomial pressure
    x = (x_s - h) / 2 + (x_s + h) / 2 * nodes
    w = (x_s + h) / 2 * weights
    p = p_c * (1 - x**2 / h**2)
    p_s = p_c * (1 - x_s**2 / h**2)
    big_pi = np.sum(w * p)
    e = entry_integral(k, d)
    want = {
        "force": 2 / (1j * k * d) * (1 - e / d),
        "dissipation": (p_s * e + big_pi) / (p_s * d + big_pi),
        "wear": (np.exp(-1j * k[:, None] * x) @ (w * p) + p_s * e * np.exp(-1j * k * x_s))
        / (big_pi + p_s * d),
    }
    r = lt.linear_transient(
        xi0, 0.0, 0.0, N, A, B, MU, G, NU, ZETA, nx=STRIP_NX, ny=2, pressure_shape="parabolic"
    )
    got = lt.transfer_ratios(r, "creepage")
    for name, value in want.items():
        err = np.abs(np.asarray(getattr(got, name)) - value)
        assert np.all(err < ZETA / STRIP_NX), (name, err)
        # the transient effect is resolved: well above the bound from zeta = 0.5
        assert np.all(np.abs(value - 1)[1:] > 3 * ZETA[1:] / STRIP_NX), name


def test_strip_load_drive_closed_form():
    """Full stick (creepage so small that no element slips), load drive. The displacement is carried
    with the material, u = xi (h(t_entry) - x), so its harmonic is xi delta_h delayed by the transit
    from the leading edge; the trailing edge adds u(-h) delta_h and the flexibility L ~ a scales the
    traction by -delta_a / a. With beta = delta_h / h = (1/3) / (1 - y^2/b^2) (the strip at fixed y
    lengthens faster than a, since b grows too) and alpha = 1/3 per unit relative load, the ratio is
    (beta R + beta - alpha) / (2 beta - alpha), R = (1 - e^{-2ikh}) / (2ikh); here beta = 4/9: (4R + 1)/5.
    Bound as above."""
    _, h, _, k = strip_constants()
    big_r = entry_integral(k, 2 * h) / (2 * h)
    r = lt.linear_transient(
        1e-8, 0.0, 0.0, N, A, B, MU, G, NU, ZETA, nx=STRIP_NX, ny=2, pressure_shape="parabolic"
    )
    got = np.asarray(lt.transfer_ratios(r, "load").force)
    err = np.abs(got - (4 * big_r + 1) / 5)
    assert np.all(err < ZETA / STRIP_NX), err
    # quasi-steady: F ~ h^2 / L, d ln F / d ln N = 2 beta - alpha = 5/9 (to the grid error)
    assert float(r.load_steady.fx / r.mean.fx) == pytest.approx(5 / 9, rel=1e-2)


def test_strip_load_closed_form_has_teeth():
    _, h, _, k = strip_constants()
    ratio = (4 * entry_integral(k, 2 * h) / (2 * h) + 1) / 5
    assert np.all(np.abs(ratio - 1)[1:] > 3 * ZETA[1:] / STRIP_NX)


STATE = {
    "xi0": 6e-4,
    "load": N,
    "friction": MU,
    "eta": 2e-4,
    "phi": 0.3,
    "a0": A,
    "b": B,
    "shear_modulus": G,
    "poisson_ratio": NU,
}
EDGE_ZETA = jnp.asarray([0.5, 2.0, 0.5, 2.0])  # ZETA's shape: one compiled program for every call here


def responses(xi0, load, friction, eta=2e-4, phi=0.3, a0=A, b=B, g=G, nu=NU):
    """A few real outputs of both drives."""
    r = lt.linear_transient(xi0, eta, phi, load, a0, b, friction, g, nu, EDGE_ZETA, **SMALL)
    parts = [r.load.fx, r.load.power, r.load.wear, r.creepage.fx, r.creepage.power, r.creepage.wear]
    c = jnp.concatenate(parts)
    return jnp.concatenate([c.real, c.imag])


RESPONSES = jax.jit(responses)
# forward mode by every float argument of the state, compiled once for the tests below
JACOBIAN = jax.jit(jax.jacfwd(responses, argnums=tuple(range(len(STATE)))))


@jax.jit
def slip_map(xi0, load, friction, eta=2e-4, phi=0.3, a0=A, b=B, g=G, nu=NU):
    return fs.fastsim(
        xi0, eta, phi, load, a0, b, friction, g, nu, nx=16, ny=6, pressure_shape="parabolic"
    ).slip


def test_gradients_match_central_differences():
    """d/d(xi0, load, friction, eta, phi, a0, b, G, nu) against central differences with a relative step
    1e-5 (truncation error 1e-10 relative), at a state whose stick/slip map is the same on both sides of
    every step."""
    args = tuple(float(v) for v in STATE.values())
    jac = np.asarray(JACOBIAN(*args))
    f = RESPONSES
    base = np.asarray(slip_map(*args))
    assert 0 < base.sum() < base.size  # partial slip
    for n, name in enumerate(STATE):
        step = 1e-5 * args[n]
        hi, lo = list(args), list(args)
        hi[n] += step
        lo[n] -= step
        for moved in (hi, lo):
            np.testing.assert_array_equal(np.asarray(slip_map(*moved)), base)
        fd = (np.asarray(f(*hi)) - np.asarray(f(*lo))) / (2 * step)
        np.testing.assert_allclose(jac[n], fd, rtol=1e-6, atol=1e-6 * np.abs(fd).max(), err_msg=name)


@pytest.mark.slow
def test_reverse_mode_gradients():
    """Reverse mode (jax.grad, what an objective uses) by every float argument, zeta and speed included,
    finite; d/d(eta, phi, a0, b, G, nu) of a scalar of the ratios and harmonics (weighted flexibility,
    elliptic pressure) against central differences (step 1e-5). Slow: the reverse-mode program takes a
    minute to compile on a loaded two-core machine; forward mode is checked in the default run."""
    kw = {"nx": 12, "ny": 4, "flexibility": "weighted", "pressure_shape": "elliptic"}

    def scalar(*args):
        r = lt.linear_transient(*args, **kw)
        q = lt.transfer_ratios(r, "load")
        return (
            jnp.sum(jnp.abs(q.wear)) + jnp.sum(jnp.angle(q.force)) + 1e-3 * jnp.sum(jnp.abs(r.creepage.power))
        )

    args = (6e-4, 2e-4, 0.3, N, A, B, MU, G, NU, jnp.asarray([0.5, 2.0]), 1.5)
    which = (1, 2, 4, 5, 7, 8)
    grad = jax.jit(jax.grad(scalar, argnums=tuple(range(len(args)))))(*args)
    assert all(np.all(np.isfinite(np.asarray(g))) for g in grad)
    f = jax.jit(scalar)
    for i in which:
        step = 1e-5 * args[i]
        hi, lo = list(args), list(args)
        hi[i] += step
        lo[i] -= step
        fd = (float(f(*hi)) - float(f(*lo))) / (2 * step)
        assert float(grad[i]) == pytest.approx(fd, rel=1e-6), i


@pytest.mark.parametrize("xi0", [0.0, 1e-12, 2e-2])
def test_finite_at_tiny_creepage_and_full_slip(xi0):
    """Every harmonic and every gradient finite at zero and tiny creepage (all stick; the trial
    traction's norm is masked at zero) and at a creepage where every element slips."""
    if xi0 > 0.01:
        assert np.all(np.asarray(slip_map(xi0, N, MU)) == (np.asarray(slip_map(1.0, N, MU))))
    out = RESPONSES(xi0, *tuple(STATE.values())[1:])
    jac = JACOBIAN(xi0, *tuple(STATE.values())[1:])
    assert np.all(np.isfinite(np.asarray(out)))
    assert all(np.all(np.isfinite(np.asarray(j))) for j in jac)
    if xi0 > 0:
        r = lt.linear_transient(xi0, 2e-4, 0.3, N, A, B, MU, G, NU, EDGE_ZETA, **SMALL)
        for drive in tf.DRIVE_OPTIONS:
            for name in RATIOS:
                assert np.all(np.isfinite(np.asarray(getattr(lt.transfer_ratios(r, drive), name)))), (
                    drive,
                    name,
                )


def test_jit_vmap_and_shapes():
    zeta = jnp.asarray(np.linspace(0.2, 4.0, 8).reshape(2, 4))
    run = jax.jit(lt.linear_transient, static_argnames=("nx", "ny", "flexibility", "pressure_shape"))
    r = run(6e-4, 2e-4, 0.3, N, A, B, MU, G, NU, zeta, **SMALL)
    for h in (r.load, r.creepage):
        for name in ("fx", "fy", "power", "moment", "wear"):
            assert getattr(h, name).shape == (2, 4) and jnp.iscomplexobj(getattr(h, name))
        assert h.wear_strips.shape == (2, 4, SMALL["ny"])
        np.testing.assert_allclose(
            np.asarray(h.wear), np.asarray(h.wear_strips.sum(-1) * 2 * B / SMALL["ny"])
        )
    for h in (r.load_steady, r.creepage_steady, r.mean):
        assert h.fx.shape == () and h.wear_strips.shape == (SMALL["ny"],)
    assert r.y.shape == (SMALL["ny"],)
    rows = jax.vmap(lambda zr: lt.linear_transient(6e-4, 2e-4, 0.3, N, A, B, MU, G, NU, zr, **SMALL).load.fx)(
        zeta
    )
    np.testing.assert_allclose(np.asarray(rows), np.asarray(r.load.fx), rtol=1e-12)
    ratios = lt.transfer_ratios(r, "creepage")
    assert ratios.force.shape == (2, 4) and ratios.zeta.shape == (2, 4)


GOOD = {
    "xi0": 6e-4,
    "eta": 0.0,
    "phi": 0.0,
    "normal_load": N,
    "a0": A,
    "b": B,
    "friction": MU,
    "shear_modulus": G,
    "poisson_ratio": NU,
    "zeta": ZETA,
}


@pytest.mark.parametrize(
    "change, name",
    [
        ({"nx": 0}, "nx"),
        ({"ny": 2.0}, "ny"),
        ({"flexibility": "four"}, "flexibility"),
        ({"pressure_shape": "flat"}, "pressure_shape"),
        ({"normal_load": -1.0}, "normal_load"),
        ({"a0": 0.0}, "a0"),
        ({"b": np.inf}, "b"),
        ({"friction": np.nan}, "friction"),
        ({"shear_modulus": 0.0}, "shear_modulus"),
        ({"poisson_ratio": 0.5}, "poisson_ratio"),
        ({"zeta": np.array([0.5, -1.0])}, "zeta"),
        ({"xi0": np.nan}, "xi0"),
        ({"speed": 0.0}, "speed"),
    ],
)
def test_bad_input(change, name):
    kwargs = {**GOOD, **SMALL, **change}
    with pytest.raises(ValueError, match=rf"^{name} = .* (must|is not one of)"):
        lt.linear_transient(**kwargs)


def test_bad_drive_and_wavelength(system):
    r = lt.linear_transient(**GOOD, **SMALL)
    with pytest.raises(ValueError, match="drive = 'speed'"):
        lt.transfer_ratios(r, "speed")
    with pytest.raises(ValueError, match="wavelength"):
        lt.linear_transient_system(system, np.array([0.05, -0.01]), **SMALL)


def wear_response(system, n, zeta):
    """(load-driven, creepage-driven) wear harmonics of the linearised law on n x n elements."""
    s = tf.setup(system)
    xi0 = tf.mean_creepage(s, fs.patch_grid(s.a0, s.b, n, n), "three", "elliptic")
    r = lt.linear_transient(
        xi0, s.eta, s.phi, s.load, s.a0, s.b, s.friction, s.shear_modulus, s.poisson_ratio, zeta, nx=n, ny=n
    )
    return np.asarray(r.load.wear), np.asarray(r.creepage.wear)


@pytest.mark.slow
def test_load_driven_wear_converges_with_the_grid():
    """W_P (the load-driven wear) on the time-domain validation track (tau = 0.5) at 300 and 800 Hz,
    30 m/s: the change from n = 16 to 32 is more than twice that from 32 to 64 (it converges; before the
    energy leaving the patch was booked, the second change was the larger: docs/contact.md, "The energy
    that leaves the patch"), and n = 32 is within 3 % of n = 64; W_Omega within 2.5 %."""
    from timedomain_systems import validation_system

    system = validation_system()
    a0 = tf.setup(system).a0
    zeta = 4 * np.pi * a0 * np.array([300.0, 800.0]) / 30.0
    w = {n: wear_response(system, n, zeta) for n in (16, 32, 64)}
    first = np.abs(w[16][0] - w[32][0])
    second = np.abs(w[32][0] - w[64][0])
    assert np.all(second < first / 2), (first / np.abs(w[64][0]), second / np.abs(w[64][0]))
    assert np.all(second < 0.03 * np.abs(w[64][0]))
    assert np.all(np.abs(w[32][1] - w[64][1]) < 0.025 * np.abs(w[64][1]))
