import dataclasses
import functools

import discrete_reference as ref
import jax
import jax.numpy as jnp
import numpy as np
import pytest
from scipy.signal import find_peaks

import jaxcorr as jc
from jaxcorr.receptances.rail_discrete import cross_receptance


def _track(beam="timoshenko", **kw):
    rail = jc.Rail(
        youngs_modulus=210e9,
        poisson_ratio=0.3,
        mass_per_length=60.0,
        second_moment=6.41e6 / 210e9,
        area=7.69e-3,
        shear_coefficient=0.4,
        loss_factor=kw.pop("loss_factor", 0.0),
    )
    values = dict(
        pad_stiffness=120e6,
        spacing=0.65,
        pad_damping=16e3,
        sleeper_mass=125.0,
        ballast_stiffness=140e6,
        ballast_damping=165e3,
    )
    values.update(kw)
    return jc.DiscreteTrack(rail=rail, beam=beam, **values)


F_HZ = np.array([30.0, 110.0, 300.0, 700.0, 940.0, 1500.0, 2500.0])


POINTS = ((0.0, 0.0), (0.325, 0.325), (0.5, 0.1), (1.7, 0.2), (0.1, 0.5), (-2.3, 0.6))


@functools.cache
def _dense(beam, layers):
    """The converged finite track's H at every (x, d) of POINTS: one factorisation per frequency for all of
    them. (n_f, n_points) complex."""
    return ref.finite_track_points(
        _track(beam, layers=layers, loss_factor=0.01), 2 * np.pi * F_HZ, POINTS, 400
    )


@pytest.mark.parametrize("beam", ["euler", "timoshenko"])
@pytest.mark.parametrize("layers", [1, 2])
@pytest.mark.parametrize("point", range(len(POINTS)))
def test_infinite_track_equals_converged_finite_track(beam, layers, point):
    """The closed form agrees with a dense solve of 801 supports (converged: at 940 Hz, 401 supports
    differ from the closed form by 1.4e-7, 801 by 5e-14)."""
    t = _track(beam, layers=layers, loss_factor=0.01)
    x, d = POINTS[point]
    ours = np.asarray(cross_receptance(t, 2 * np.pi * F_HZ, x, d))
    np.testing.assert_allclose(ours, _dense(beam, layers)[:, point], rtol=1e-8)


def test_finite_track_converges_to_the_closed_form():
    t = _track("timoshenko", loss_factor=0.01)
    w = 2 * np.pi * F_HZ
    exact = np.asarray(jc.receptance(t, w))
    errs = [np.max(np.abs(ref.finite_track(t, w, 0.0, 0.0, n) / exact - 1)) for n in (25, 100, 400)]
    assert errs[0] > errs[1] > errs[2] and errs[2] < 1e-10


def test_reciprocity_and_periodicity():
    t = _track("timoshenko", loss_factor=0.01)
    w = 2 * np.pi * np.array([200.0, 1000.0])
    for x, d in ((0.2, 0.5), (1.4, -0.3), (0.0, 3.0)):
        np.testing.assert_allclose(cross_receptance(t, w, x, d), cross_receptance(t, w, d, x), rtol=1e-10)
        np.testing.assert_allclose(
            cross_receptance(t, w, x + 0.65, d + 0.65), cross_receptance(t, w, x, d), rtol=1e-10
        )


def test_continuous_approximation_at_long_wavelength():
    """Where the deflection spans many bays (beta L << 1, beta = (k_p / (4 EJ L))^(1/4)), the smeared
    support gives the same receptance, above a sleeper and at mid-span alike; the difference shrinks
    as beta L does. Measured for the X2 support (beta L = 0.9), softer pads: differences fall."""
    w = 2 * np.pi * 1.0
    prev = None
    for kp in (120e6, 12e6, 1.2e6, 0.12e6):
        t = _track("timoshenko", layers=1, pad_stiffness=kp, loss_factor=0.01)
        c = complex(
            jc.receptance(jc.ContinuousTrack(**{k: v for k, v in t.__dict__.items() if k != "position"}), w)
        )
        diff = max(
            abs(complex(jc.receptance(jc.DiscreteTrack(**{**t.__dict__, "position": pos}), w)) / c - 1)
            for pos in (0.0, 0.325)
        )
        assert prev is None or diff < prev
        prev = diff
    assert prev < 1e-3


def test_x2_track_resonances_of_johansson_nielsen():
    """Johansson & Nielsen (2007, Wear 262): vertical resonances near 110 Hz and 300 Hz and the
    pinned-pinned resonance at 940 Hz (mid-span). Measured: 111 Hz, 286 Hz and 943 Hz at mid-span; above
    a sleeper the pinned-pinned frequency is an anti-resonance (960 Hz)."""
    s = jc.load_preset("x2_uic60")
    f = np.linspace(20, 2500, 12401)
    mid = jc.replace(s, {"track.position": s.track.spacing / 2})
    a_mid = np.abs(np.asarray(jc.receptance(mid.track, 2 * np.pi * f)))
    peaks = f[find_peaks(a_mid)[0]]
    for target, tol in ((110, 15), (300, 30), (940, 30)):
        assert np.min(np.abs(peaks - target)) < tol, (target, peaks)
    a_sl = np.abs(np.asarray(jc.receptance(s.track, 2 * np.pi * f)))
    troughs = f[find_peaks(-a_sl)[0]]
    assert np.min(np.abs(troughs - 940)) < 40


@pytest.mark.parametrize(
    "path", ["pad_stiffness", "sleeper_mass", "ballast_stiffness", "spacing", "position", "pad_damping"]
)
def test_gradients_against_differences(path):
    t = _track("timoshenko", position=0.2, loss_factor=0.01)
    w = 2 * np.pi * np.array([90.0, 320.0, 900.0, 1800.0])

    def f(v):
        h = jc.receptance(jc.DiscreteTrack(**{**t.__dict__, path: v}), w)
        return jnp.concatenate([jnp.real(h), jnp.imag(h)])

    v0 = getattr(t, path)
    h = 1e-6 * v0
    fd = (f(v0 + h) - f(v0 - h)) / (2 * h)
    g = jax.jacfwd(f)(v0)
    np.testing.assert_allclose(g, fd, rtol=1e-5, atol=1e-7 * float(jnp.max(jnp.abs(fd))))
    np.testing.assert_allclose(jax.jacrev(f)(v0), g, rtol=1e-9, atol=1e-12 * float(jnp.max(jnp.abs(g))))


def test_position_must_lie_in_a_bay():
    s = jc.load_preset("x2_uic60")
    with pytest.raises(ValueError, match="track.position"):
        jc.replace(s, {"track.position": 0.65})


def test_short_waves_on_wide_bays_stay_finite_in_value_and_gradient():
    """The evanescent wave of an Euler rail decays by exp(-|Im k| L) over a bay: 6 m bays at 50-800 kHz
    reach |Im k| L = 190-740, past where exp(2 |Im k| L) overflows (the quadratic's p^2, a gradient's
    den^2: NaN from |Im k| L = 177 before) and past the DECAY_LIMIT hold (600). Values and gradients
    are finite, and the gradient is the central difference of the values in that range."""
    from jaxcorr.receptances.rail_continuous import beam_waves
    from jaxcorr.receptances.rail_discrete import DECAY_LIMIT, point_receptance

    omega = 2 * np.pi * np.geomspace(5e4, 8e5, 12)
    base = _track("euler", spacing=6.0, loss_factor=0.01, position=0.0)

    def h(spacing, position):
        t = dataclasses.replace(base, spacing=spacing, position=position)
        return point_receptance(t, omega, position)

    # one program each for all positions (the position is an argument, not a new closure)
    value_of = jax.jit(h)
    jac_of = jax.jit(jax.jacfwd(h))
    grad_of = jax.jit(jax.grad(lambda s, p: jnp.sum(jnp.real(h(s, p)))))
    for position in (0.0, 0.05, 3.0):
        track = _track("euler", spacing=6.0, loss_factor=0.01, position=position)
        (_, k2), _ = beam_waves(track.rail, "euler", omega, 0.0)
        decay = np.abs(np.imag(np.asarray(k2))) * 6.0
        assert decay.min() < 200 and decay.max() > DECAY_LIMIT + 100
        value = np.asarray(value_of(6.0, position))
        np.testing.assert_allclose(value, np.asarray(point_receptance(track, omega, position)), rtol=1e-12)
        jac = np.asarray(jac_of(6.0, position))
        grad = np.asarray(grad_of(6.0, position))
        assert np.all(np.isfinite(value)) and np.all(np.isfinite(jac)) and np.isfinite(grad)
        assert grad == pytest.approx(np.sum(np.real(jac)), rel=1e-10)
        step = 1e-6
        fd = (np.asarray(value_of(6.0 + step, position)) - np.asarray(value_of(6.0 - step, position))) / (
            2 * step
        )
        inside = decay < DECAY_LIMIT  # the hold makes the value flat in L beyond it
        np.testing.assert_allclose(jac[inside], fd[inside], rtol=1e-5, atol=1e-7 * np.abs(value).max())


def test_supports_that_carry_nothing_are_the_free_rail():
    """Two layers with a massless sleeper on no ballast: K = 0, the free rail (each value valid alone).
    The Floquet roots then fall on rho_j (1 / 0: NaN before); the receptance is the continuous track's
    with the same support, which is the free rail too, above a sleeper, in the bay and across bays."""
    omega = 2 * np.pi * np.array([30.0, 91.0, 850.0, 4000.0])
    for beam in ("euler", "timoshenko"):
        track = _track(beam, sleeper_mass=0.0, ballast_stiffness=0.0, ballast_damping=0.0, position=0.2)
        smeared = jc.ContinuousTrack(**{k: v for k, v in vars(track).items() if k != "position"})
        np.testing.assert_allclose(jc.receptance(track, omega), jc.receptance(smeared, omega), rtol=1e-12)
        for x in (0.3, 1.7):
            np.testing.assert_allclose(
                cross_receptance(track, omega, 0.2 + x, 0.2), jc.receptance(smeared, omega, x), rtol=1e-12
            )
        g = jax.grad(lambda t: jnp.sum(jnp.real(jc.receptance(t, omega))))(track)
        assert all(np.all(np.isfinite(leaf)) for leaf in jax.tree_util.tree_leaves(g))
