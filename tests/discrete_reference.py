"""Finite-track reference for the discrete-support receptance: N supports either side of the force,
the support deflections from a dense linear solve (NumPy, batched over frequencies), with the free-rail
Green's function written in NumPy. The test and benchmark baseline for jaxcorr.receptances.rail_discrete."""

import numpy as np


def free_waves(rail, beam, omega):
    """(k1, k2), (a1, a2): free-rail point response sum_j a_j exp(-i k_j |x|) (NumPy)."""
    ej = rail.youngs_modulus * (1 + 1j * rail.loss_factor) * rail.second_moment
    m = rail.mass_per_length
    if beam == "euler":
        beta = (m * omega**2 / ej + 0j) ** 0.25
        beta = np.where(np.imag(beta) > 0, -1j * beta, beta)
        amp = 1 / (4 * ej * beta**3)
        return (beta, -1j * beta), (-1j * amp, -amp)
    kga = (
        rail.shear_coefficient
        * rail.youngs_modulus
        / (2 * (1 + rail.poisson_ratio))
        * (1 + 1j * rail.loss_factor)
        * rail.area
    )
    rj = m * rail.second_moment / rail.area
    w2 = omega**2
    a = kga * ej
    b = -kga * rj * w2 - m * w2 * ej
    c = -m * w2 * (kga - rj * w2)
    d = np.sqrt(b * b - 4 * a * c)
    s1, s2 = (-b + d) / (2 * a), (-b - d) / (2 * a)
    ks, amps = [], []
    for s, o in ((s1, s2), (s2, s1)):
        k = np.sqrt(s + 0j)
        k = np.where(np.imag(k) > 0, -k, k)
        ks.append(k)
        amps.append(-1j * (ej * s + kga - rj * w2) / (2 * k * a * (s - o)))
    return tuple(ks), tuple(amps)


def support(track, omega):
    pad = track.pad_stiffness * (1 + 1j * track.pad_loss_factor) + 1j * omega * track.pad_damping
    if track.layers == 1:
        return pad
    below = (
        track.ballast_stiffness * (1 + 1j * track.ballast_loss_factor)
        + 1j * omega * track.ballast_damping
        - track.sleeper_mass * omega**2
    )
    return pad * below / (pad + below)


def finite_track(track, omega, x, d, n_side):
    """H(x, d) of a rail with 2 n_side + 1 supports at n L, n = -n_side..n_side (dense solve per frequency).
    omega: (n_f,) rad/s. Returns (n_f,) complex."""
    return finite_track_points(track, omega, [(x, d)], n_side)[:, 0]


def finite_track_points(track, omega, points, n_side):
    """H(x, d) of the same finite track for several (x, d) pairs: one dense matrix per frequency, solved for
    the force at every distinct d at once. omega: (n_f,) rad/s; points: sequence of (x, d) in m.
    Returns (n_f, n_points) complex."""
    omega = np.atleast_1d(np.asarray(omega, dtype=float))
    (k1, k2), (a1, a2) = free_waves(track.rail, track.beam, omega)

    def G(dist):  # (n_f, *dist.shape)
        dist = np.abs(np.asarray(dist, dtype=float))
        shape = (len(omega),) + (1,) * dist.ndim
        return a1.reshape(shape) * np.exp(-1j * k1.reshape(shape) * dist) + a2.reshape(shape) * np.exp(
            -1j * k2.reshape(shape) * dist
        )

    n = np.arange(-n_side, n_side + 1)
    xs = n * track.spacing
    K = support(track, omega)
    A = np.eye(len(n))[None] + K[:, None, None] * G(xs[:, None] - xs[None, :])
    x, d = (np.array([p[i] for p in points], dtype=float) for i in (0, 1))
    loads, column = np.unique(d, return_inverse=True)
    w = np.linalg.solve(A, G(xs[:, None] - loads[None, :]))[:, :, column]  # (n_f, n_supports, n_points)
    return G(x - d) - K[:, None] * np.sum(G(x[None, :] - xs[:, None]) * w, axis=1)
