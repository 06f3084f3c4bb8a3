"""Several wheels on one rail (jaxcorr.bogie): the one-wheel limit, independent wheels at large spacing,
the local rail bending modes between the two wheelsets of an X2 bogie (Johansson & Nielsen 2007), and
their effect on growth."""

import jax
import numpy as np
import pytest
from bogie_reference import bogie_reference
from scipy.signal import find_peaks

import jaxcorr as jc
from jaxcorr import bogie, wear

V = 55.6  # m/s, 200 km/h
LAM = np.array([0.02, 0.03, 0.05, 0.08, 0.12])
FREQ = np.linspace(400.0, 2500.0, 2101)  # Hz, 1 Hz steps


@pytest.fixture(scope="module")
def x2():
    return jc.load_preset("x2_uic60")


@pytest.mark.parametrize("preset", ["x2_uic60", "afferrante2009"])
def test_one_wheel_is_the_single_wheel_model(preset):
    s = jc.load_preset(preset)
    r = bogie.bogie_response(s, V, LAM, (0.0,))
    ref = jc.response(s, V, LAM)
    for got, want in (
        (r.p1[..., 0], ref.p1),
        (r.q1[..., 0], ref.q1),
        (r.w1[..., 0], ref.w1),
        (r.w1_rail, ref.w1),
    ):
        np.testing.assert_allclose(np.asarray(got), np.asarray(want), rtol=1e-12)


def test_receptance_matrix_is_reciprocal_with_point_receptances_on_the_diagonal(x2):
    w = 2 * np.pi * np.array([300.0, 900.0, 1500.0])
    h = np.asarray(bogie.receptance_matrix(x2.track, w, (0.0, 2.9, 5.2)))
    np.testing.assert_allclose(h, np.swapaxes(h, -1, -2), rtol=1e-10)
    from jaxcorr.receptances.rail_discrete import point_receptance

    for j, sj in enumerate((0.0, 2.9, 5.2)):
        np.testing.assert_allclose(h[:, j, j], np.asarray(point_receptance(x2.track, w, -sj)), rtol=1e-10)
    s = jc.load_preset("afferrante2009")
    h = np.asarray(bogie.receptance_matrix(s.track, w, (0.0, 2.9)))
    np.testing.assert_allclose(h[:, 0, 1], np.asarray(jc.receptance(s.track, w, 2.9)), rtol=1e-14)
    np.testing.assert_allclose(h[:, 0, 0], np.asarray(jc.receptance(s.track, w)), rtol=1e-14)


def test_very_large_spacing_gives_independent_wheels(x2):
    single = jc.response(x2, V, LAM)
    far_s = 1540 * 0.65  # m: a whole number of bays, so both wheels stand above a sleeper
    far = bogie.bogie_response(x2, V, LAM, (0.0, far_s))
    k = 2 * np.pi / LAM
    # each wheel meets the ripple with its own phase and otherwise responds as if alone
    np.testing.assert_allclose(
        np.asarray(far.p1[:, 1]) * np.exp(1j * k * far_s), np.asarray(single.p1), rtol=1e-9
    )
    np.testing.assert_allclose(np.asarray(far.w1_rail), 2 * np.asarray(single.w1), rtol=1e-9)
    np.testing.assert_allclose(
        np.asarray(wear.bogie_growth_exponent(x2, V, LAM, (0.0, far_s))),
        2 * np.asarray(wear.growth_exponent(x2, V, LAM)),
        rtol=1e-9,
    )
    # off the sleeper grid, the trailing wheel responds as a lone wheel at its own bay position
    odd = bogie.bogie_response(x2, V, LAM, (0.0, far_s + 0.3))
    alone = jc.response(jc.replace(x2, {"track.position": 0.65 - 0.3}), V, LAM)
    np.testing.assert_allclose(
        np.asarray(odd.p1[:, 1]) * np.exp(1j * k * (far_s + 0.3)), np.asarray(alone.p1), rtol=1e-9
    )
    # ... which the 2.9 m bogie is not
    near = bogie.bogie_response(x2, V, LAM, (0.0, 2.9))
    assert np.max(np.abs(np.asarray(near.w1_rail) / (2 * np.asarray(single.w1)) - 1)) > 0.1


def _mode_peaks(system, spacing):
    m = np.asarray(bogie.contact_force_matrix(system, 2 * np.pi * FREQ, (0.0, spacing)))
    peaks, _ = find_peaks(np.abs(m[:, 1, 0]))
    return FREQ[peaks]


def test_local_bending_modes_between_x2_wheelsets(x2):
    """Johansson & Nielsen (2007) Sec 5.2.2: local rail bending modes between the two wheelsets of the
    bogie (2.9 m) at about 570, 830, 1100 and 1410 Hz (and 1750, 2200 Hz). The force at the trailing
    wheel per unit roughness under the leading one peaks at 589, 825, 1113, 1422, 1756, 2105 Hz here."""
    peaks = _mode_peaks(x2, 2.9)
    for f_seed in (570.0, 830.0, 1100.0, 1410.0, 1750.0):
        assert np.min(np.abs(peaks - f_seed)) / f_seed < 0.035, (f_seed, peaks)
    # a single wheel on the same track has no resonance there: its contact force per unit roughness
    # varies monotonically through each of those frequencies
    one = np.abs(np.asarray(bogie.contact_force_matrix(x2, 2 * np.pi * FREQ, (0.0,)))[:, 0, 0])
    single_peaks = FREQ[find_peaks(one)[0]]
    for f in peaks[:5]:
        assert np.all(np.abs(single_peaks - f) > 40.0), (f, single_peaks)


def _reference(system, freq, spacings, roughness, n_side=120, cases=False):
    from jaxcorr import contact
    from jaxcorr.receptances import wheel_receptance

    w = 2 * np.pi * np.asarray(freq)
    own = np.asarray(wheel_receptance(system.wheel, w)) + 1 / float(contact.geometry(system).k_hertz)
    return bogie_reference(
        system.track, w, system.track.position - np.asarray(spacings), own, roughness, n_side, cases
    )


def test_contact_forces_against_a_dense_finite_track_solve(x2):
    # away from the pinned-pinned resonance (~940 Hz), where waves travel hundreds of metres and a
    # finite reference needs ~400 supports each side, 150 converge to 1e-7
    freq = np.array([120.0, 300.0, 587.0, 1415.0, 2300.0])
    spacings = (0.0, 2.9, 5.2)
    m = np.asarray(bogie.contact_force_matrix(x2, 2 * np.pi * freq, spacings))
    p, _ = _reference(x2, freq, spacings, np.eye(3), n_side=150, cases=True)
    np.testing.assert_allclose(p, m, rtol=2e-6)
    # and the response to the ripple itself, each wheel meeting it with its phase exp(-i k s_j)
    lam = V / freq
    r = bogie.bogie_response(x2, V, lam, spacings)
    p, _ = _reference(
        x2,
        freq,
        spacings,
        float(x2.ripple.amplitude) * np.exp(-2j * np.pi * np.asarray(spacings)[None, :] / lam[:, None]),
        n_side=150,
    )
    np.testing.assert_allclose(np.asarray(r.p1), p, rtol=2e-6)


def test_mode_shapes_have_three_to_eight_half_waves_between_the_wheelsets(x2):
    """Johansson & Nielsen (2007) identify the modes as 3, 4, 5, 6, 7 and 8 half wavelengths between
    the wheels of the bogie. At each of our six peaks the rail deflection between the wheelsets (dense
    reference, roughness under the leading wheel) has that many half waves (nodes + 1), in order."""
    peaks = _mode_peaks(x2, 2.9)
    peaks = peaks[(peaks > 500) & (peaks < 2200)]
    assert len(peaks) == 6, peaks
    _, deflection = _reference(x2, peaks, (0.0, 2.9), np.array([1.0, 0.0]))
    x = np.linspace(-2.9, 0.0, 581)[5:-5]  # between the wheels, off the contact points
    shapes = deflection(x)
    half_waves = []
    for y in shapes:
        real = np.real(y * np.exp(-0.5j * np.angle(np.sum(y * y))))  # the dominant real shape
        half_waves.append(int(np.sum(np.diff(np.sign(real)) != 0)) + 1)
    assert half_waves == [3, 4, 5, 6, 7, 8], (peaks, half_waves)


def test_bogie_changes_growth_at_the_mode_wavelengths(x2):
    """At 200 km/h the 2.9 m bogie's growth per wheelset passage differs from a lone wheel's most near
    the wavelengths V/f of the local modes (not a uniform factor)."""
    lam = V / np.linspace(450.0, 2400.0, 200)
    r1 = np.asarray(wear.growth_exponent(x2, V, lam))
    r2 = np.asarray(wear.bogie_growth_exponent(x2, V, lam, (0.0, 2.9))) / 2
    assert np.max(np.abs(r2 - r1)) > 0.2 * np.max(np.abs(r1))


def test_bogie_gradient_matches_finite_differences(x2):
    def f(kp):
        s = jc.replace(x2, {"track.pad_stiffness": kp})
        return wear.bogie_growth_exponent(s, V, 0.05, (0.0, 2.9))

    kp, h = 120e6, 1e3
    fd = (f(kp + h) - f(kp - h)) / (2 * h)
    np.testing.assert_allclose(float(jax.grad(f)(kp)), float(fd), rtol=1e-5)


def test_measured_track_and_bad_spacings_are_refused(x2):
    with pytest.raises(ValueError, match="increase"):
        bogie.bogie_response(x2, V, 0.05, (0.0, 0.0))
    with pytest.raises(ValueError, match="start at 0"):
        bogie.bogie_response(x2, V, 0.05, (1.0, 2.0))
    track = jc.MeasuredTrack(
        rail=x2.rail,
        frequencies_hz=(100.0, 200.0, 400.0, 800.0),
        real_part=(1e-9,) * 4,
        imag_part=(-1e-9,) * 4,
    )
    with pytest.raises(ValueError, match="cross-receptance"):
        bogie.receptance_matrix(track, 1000.0, (0.0, 2.9))
