"""Receptances of a rail on continuous support (exp(+i omega t), positive downward, m/N).

* [`euler_tail`][jaxcorr.receptances.rail_continuous.euler_tail]: the high-frequency tail of a free
Euler–Bernoulli beam (Afferrante & Ciavarella
  2009, eq 30);
* [`euler_on_foundation`][jaxcorr.receptances.rail_continuous.euler_on_foundation],
[`timoshenko_on_foundation`][jaxcorr.receptances.rail_continuous.timoshenko_on_foundation]: the rail on a
smeared support of
  dynamic stiffness k_f(omega) = K(omega)/L per metre (one or two layers,
  [`support`][jaxcorr.receptances.support]). References: Thompson, Railway Noise and Vibration (2nd ed.), ch.
  3; Grassie et al. (1982).

Both foundation models are the residue sum of the Fourier integral of the point-force response:
w(x) = -i sum_j N(k_j) e^{-i k_j |x|} / D'(k_j) over the two wavenumbers with Im k_j <= 0 (outgoing or
decaying waves), D(k) the dispersion polynomial, N its numerator. For Euler, D = EJ k^4 + k_f - m w^2.
"""

import jax.numpy as jnp

from .support import support_stiffness


def _bending_stiffness(rail):
    return rail.youngs_modulus * (1 + 1j * rail.loss_factor) * rail.second_moment


def euler_tail(track, omega, x=0.0):
    """Point receptance of an unsupported infinite Euler beam, H = e^{-i 3pi/4} / (2 sqrt2 (m^3 E J)^{1/4}
    omega^{3/2}) at x = 0 (eq 30), and its transfer receptance at distance x (m/N, complex).

    The support plays no role above ~450 Hz, which is where the paper uses it. With the bending
    wavenumber k = (m omega^2 / EJ)^{1/4}, the outgoing (exp(+i omega t)) solution is
    H(x) = A (e^{-i k|x|} - i e^{-k|x|}) with A = H(0)/(1 - i) (zero slope under the force, shear jump
    equal to the force); H(0) = -(1 + i)/(4 EJ k^3) is eq 30. A rail loss factor makes EJ complex.
    omega: angular frequency (rad/s, > 0), any shape; x: distance from the force (m).
    """
    rail = track.rail
    ej = _bending_stiffness(rail)
    m = rail.mass_per_length
    # omega * sqrt(omega), not omega ** 1.5: XLA's general pow is ~10x slower on a map; the complex
    # constant times a real reciprocal, not a complex division at every frequency (~4x slower)
    h0 = (
        jnp.exp(-0.75j * jnp.pi) / (2 * jnp.sqrt(2.0) * (m**3 * ej) ** 0.25) * (1 / (omega * jnp.sqrt(omega)))
    )
    if isinstance(x, (int, float)) and x == 0:
        return h0
    k = (m * omega**2 / ej) ** 0.25
    ax = jnp.abs(x)
    return h0 * (jnp.exp(-1j * k * ax) - 1j * jnp.exp(-k * ax)) / (1 - 1j)


def foundation_stiffness(track, omega):
    """Smeared support stiffness per metre of rail, k_f = K(omega) / L (N/m^2, complex)."""
    return support_stiffness(track, omega) / track.spacing


def _outgoing(k):
    """The square root branch with Im k <= 0 (a wave e^{-ikx} that decays or goes outward for x > 0)."""
    return jnp.where(jnp.imag(k) > 0, -k, k)


def _quartic_root_lower(q):
    """beta with beta^4 = q and -pi/2 <= arg(beta) <= 0, so that beta and -i beta both have Im <= 0.
    Physical q (damped) lies in the closed lower half plane."""
    ang = jnp.angle(q)
    ang = jnp.where(ang > 0, ang - 2 * jnp.pi, ang)
    return jnp.abs(q) ** 0.25 * jnp.exp(0.25j * ang)


def euler_waves(rail, omega, kf):
    """Wavenumbers (k1, k2) and amplitudes (a1, a2) of the point-force response of an Euler beam on a
    foundation of stiffness kf per metre (0 for a free beam): H(x) = sum_j a_j exp(-i k_j |x|).

    EJ w'''' + (k_f - m w^2) w = F delta(x): with beta^4 = (m w^2 - k_f)/EJ,
    H(x) = -(i e^{-i beta |x|} + e^{-beta |x|}) / (4 EJ beta^3), i.e. k = (beta, -i beta).
    """
    ej = _bending_stiffness(rail)
    beta = _quartic_root_lower((rail.mass_per_length * omega**2 - kf) / ej)
    amp = 1 / (4 * ej * beta**3)
    return (beta, -1j * beta), (-1j * amp, -amp)


def timoshenko_waves(rail, omega, kf):
    """Wavenumbers and amplitudes of the point-force response of a Timoshenko beam on a foundation kf.

    kGA (w'' - phi') - k_f w + m w^2 w = -F delta,  EJ phi'' + kGA (w' - phi) + rho J w^2 phi = 0.
    In the wavenumber domain w^ = F N(k)/D(k) with N = EJ k^2 + kGA - rho J w^2 and
    D = kGA EJ k^4 + (-kGA rho J w^2 + (k_f - m w^2) EJ) k^2 + (k_f - m w^2)(kGA - rho J w^2),
    a quadratic a s^2 + b s + c in s = k^2 with roots s_1, s_2; the residues give
    a_j = -i N(k_j) / (2 k_j a (s_j - s_other)), Im k_j <= 0.
    """
    t = timoshenko_terms(rail, omega, kf)
    ks, amps = [], []
    for k, s, other in t["roots"]:
        ks.append(k)
        amps.append(-1j * (t["ej"] * s + t["kga"] - t["rho_j_w2"]) / (2 * k * t["a"] * (s - other)))
    return tuple(ks), tuple(amps)


def timoshenko_terms(rail, omega, kf):
    """The terms of the Timoshenko dispersion relation D = a s^2 + b s + c, s = k^2 (see
    [`timoshenko_waves`][jaxcorr.receptances.rail_continuous.timoshenko_waves]): a dict with `ej` (EJ),
    `kga` (κGA), `rho_j_w2` (ρJ ω^2), `q` (k_f - m ω^2), `a` and `roots`, the two (k_j, s_j, s_other)
    with Im k_j <= 0."""
    ej = _bending_stiffness(rail)
    shear = rail.youngs_modulus / (2 * (1 + rail.poisson_ratio)) * (1 + 1j * rail.loss_factor)
    kga = rail.shear_coefficient * shear * rail.area
    m = rail.mass_per_length
    rho_j = m * rail.second_moment / rail.area
    w2 = omega**2
    a = kga * ej
    b = -kga * rho_j * w2 + (kf - m * w2) * ej
    c = (kf - m * w2) * (kga - rho_j * w2)
    disc = jnp.sqrt(b * b - 4 * a * c)
    # numerically stable pair of roots
    qq = -0.5 * (b + jnp.where(jnp.real(jnp.conj(b) * disc) >= 0, disc, -disc))
    s1, s2 = qq / a, c / qq
    roots = tuple((_outgoing(jnp.sqrt(s)), s, other) for s, other in ((s1, s2), (s2, s1)))
    return {"ej": ej, "kga": kga, "rho_j_w2": rho_j * w2, "q": kf - m * w2, "a": a, "roots": roots}


def beam_waves(rail, beam, omega, kf=0.0):
    """(k1, k2), (a1, a2) of the `beam` model ("euler" or "timoshenko")."""
    if beam == "euler":
        return euler_waves(rail, omega, kf)
    if beam == "timoshenko":
        return timoshenko_waves(rail, omega, kf)
    raise ValueError(f"track.beam = {beam!r} is not one of euler, timoshenko")


def superpose(waves, x):
    """sum_j a_j exp(-i k_j |x|) for waves = ((k1, k2), (a1, a2))."""
    (k1, k2), (a1, a2) = waves
    ax = jnp.abs(x)
    return a1 * jnp.exp(-1j * k1 * ax) + a2 * jnp.exp(-1j * k2 * ax)


def euler_on_foundation(track, omega, x=0.0):
    """Euler–Bernoulli rail on a smeared foundation: point (x = 0) or transfer receptance (m/N).
    Static limit: beta_s / (2 k_f), beta_s = (k_f / 4EJ)^{1/4} (Winkler). See
    [`euler_waves`][jaxcorr.receptances.rail_continuous.euler_waves]."""
    return superpose(euler_waves(track.rail, omega, foundation_stiffness(track, omega)), x)


def timoshenko_on_foundation(track, omega, x=0.0):
    """Timoshenko rail on a smeared foundation (m/N). See
    [`timoshenko_waves`][jaxcorr.receptances.rail_continuous.timoshenko_waves]."""
    return superpose(timoshenko_waves(track.rail, omega, foundation_stiffness(track, omega)), x)


def continuous(track, omega, x=0.0):
    """Receptance of a [`ContinuousTrack`][jaxcorr.params.ContinuousTrack] with its beam model."""
    return superpose(beam_waves(track.rail, track.beam, omega, foundation_stiffness(track, omega)), x)
