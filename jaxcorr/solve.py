"""One linear solve for N wheel–rail contacts: the normal force P1, the tangential force Q1, the wheel's
angular-speed fluctuation Omega1 and the dissipation fluctuation W1 of each contact, from the track's
receptances between the contacts and each contact's linearised wheel, contact and creep.

Afferrante & Ciavarella (2009, "Short-pitch rail corrugation: a possible resonance-free regime as a step
forward to explain the 'enigma'?", Wear) equation numbers throughout. Everything here is given as arrays
(no system, no option): the callers ([`jaxcorr.coupling`][jaxcorr.coupling] for one wheel,
[`jaxcorr.bogie`][jaxcorr.bogie] for several on one rail) evaluate the receptances, the creep law of
`model.creep`, the rotation factor and the lag and filter factors, and this module solves.

## The equations

Contact j (j = 1..N) meets the ripple with the complex amplitude r_j (m; r_j = Delta exp(-i k s_j) for a
wheel s_j behind the leading one, time dependence exp(i omega t)). Forces on the rail: P_j downward (the
normal-load fluctuation, N), Q_j along the direction of travel (the tangential-force fluctuation, N; the
force on the wheel is -Q_j, so that Q > 0 with the creepage xi = 1 - Omega R / V > 0). Displacements of
the rail surface at contact j: w_j downward, u_j along the direction of travel (m). The track's
receptance matrix H relates them for all contacts at once, ordered per contact (vertical, longitudinal):

    [w_1, u_1, ..., w_N, u_N] = H [P_1, Q_1, ..., P_N, Q_N],   H[..., 2j + a, 2l + b]  (m/N),

a, b = 0 vertical, 1 longitudinal (stationary contacts: the convection of the track's response by V is
neglected, as in the one-wheel model). A track given by its vertical receptances alone (N x N, as today's
track models) is this matrix with a rigid rail longitudinally (u = 0).

Normal contact (eq 31 for one wheel): the rail's deflection, the wheel's own vertical receptance H_w,j
and the linearised Hertz spring k_H,j take up the ripple,

    w_j + (H_w,j + 1/k_H,j) P_j = r_j.                                                            (1)

Creep (eq 6): the fluctuations depend on the load and on the creepage, xi = (V - Omega R - du/dt) / V at
the contact (the rail's surface moving with the wheel reduces the slip; du/dt = i omega u). A rail
velocity i omega u therefore acts as an angular-speed fluctuation i omega u / R, and with
S_j = Omega_j + i omega u_j / R_j (the slip's angular speed),

    Q_j = Q_P,j P_j + Q_Omega,j S_j,    W_j = L_j (G_load,j W_P,j P_j + G_creep,j W_Omega,j S_j),   (2)

with the coefficients Q_P, Q_Omega, W_P, W_Omega of the creep law of `model.creep` at the contact's
(speed, wavelength), L_j the lag factor of `model.lag` (1 where the law places the wear itself) and
G_load, G_creep the gains of Müller's geometric filter (1 without it).

Wheel rotation (eq 25): Omega_j = m_j Q_j with the wheel's rotational mobility m_j (m = R / (i omega I_w)
for the rigid wheel, the wheel on its elastic axle for `model.wheel_rotation = "torsion"`). The callers
give it as the rotation factor of the one-wheel chain, g_j = m_j / (1 - m_j Q_Omega,j) = 1 / (1/m_j - Q_Omega,j)
([`jaxcorr.coupling.inertia_factor`][jaxcorr.coupling.inertia_factor],
[`jaxcorr.stability.rotation_factor`][jaxcorr.stability.rotation_factor]), which stays finite at I_w = 0
(g = -1/Q_Omega) and I_w = inf (g = 0). Eliminating Omega_j from (2) and eq 25,

    Q_j (1 - m_j Q_Omega,j) = Q_P,j P_j + Q_Omega,j v_j / R_j,    v_j = i omega u_j,

and with 1 / (1 - m Q_Omega) = 1 + Q_Omega g = T and m / (1 - m Q_Omega) = g:

    Q_j      = t_Q,j P_j + T_j Q_Omega,j v_j / R_j,        t_Q = Q_P (1 + Q_Omega g)                (eq 26)
    Omega_j  = t_Omega,j P_j + g_j Q_Omega,j v_j / R_j,    t_Omega = Q_P g                          (eqs 6, 25)
    W_j      = t_W,j P_j + L_j G_creep,j W_Omega,j T_j v_j / R_j,
                                                           t_W = L (G_load W_P + G_creep W_Omega Q_P g)  (eq 28)

(S = Omega + v / R = t_Omega P + T v / R). The t's are the chain per unit load of a longitudinally rigid
rail ([`per_unit_load`][jaxcorr.solve.per_unit_load]), the single wheel's
[`jaxcorr.coupling.Transfer`][jaxcorr.coupling.Transfer]. The unknowns are then the 2N forces: with
u = H_lv P + H_ll Q and w = H_vv P + H_vl Q (the blocks of H), (1) and the first line above are

    (H_vv + diag(H_w + 1/k_H)) P + H_vl Q            = r,
    -(diag(t_Q) + D H_lv) P + (I - D H_ll) Q         = 0,     D = diag(T Q_Omega i omega / R),   (3)

one linear system of 2N equations per frequency, solved with the unknowns scaled by 1/k_H and the
tangential rows by 1/k_H (all its entries O(1)). Omega1 and W1 then follow from P, Q and u as above.

Without the longitudinal block (an N x N vertical matrix, or H_vl = H_lv = H_ll = 0) the second line of
(3) is Q = t_Q P, and the first the vertical system of the one-wheel model (eq 31) and of several wheels
on one rail; these are solved as such (N = 1: P = r k_H / (1 + k_H (H_rail + H_w)), the reciprocal of
eq 31), so that the result is the chain of eqs 6 and 25–28 after P1 in the same arithmetic.

A longitudinal receptance enters only through the track matrix: the 2 x 2 block of each pair of
contacts (vertical, longitudinal) in the sign convention above, assembled by
[`interleave`][jaxcorr.solve.interleave].
"""

from typing import Any, NamedTuple

import jax.numpy as jnp

from ._numerics import reciprocal


class UnitLoad(NamedTuple):
    """The chain of eqs 6 and 25–28 per unit normal-force fluctuation on a longitudinally rigid rail:
    Q1/P1 (-), Omega1/P1 (rad/s/N) and W1/P1 (W/N, with the lag and the filter gains)."""

    q1: Any
    omega1: Any
    w1: Any


class Solution(NamedTuple):
    """The first-order response of N contacts, each field of shape (..., N) (complex): normal force p1
    (N), tangential force q1 (N), wheel angular speed omega1 (rad/s), dissipation w1 (W, with the lag
    and the filter gains), and the longitudinal displacement u1 of the rail's surface at the contact (m;
    0 without a longitudinal block in the track matrix)."""

    p1: Any
    q1: Any
    omega1: Any
    w1: Any
    u1: Any


def interleave(blocks):
    """The track matrix of [`solve_contacts`][jaxcorr.solve.solve_contacts], (..., 2N, 2N) ordered per
    contact (vertical, longitudinal), from the 2 x 2 receptance blocks of each pair of contacts, blocks
    (..., N, N, 2, 2) (m/N): blocks[..., j, l, a, b] = the displacement a at contact j per unit force b at
    contact l (a, b = 0 vertical, 1 longitudinal), as a surface receptance between two points gives it."""
    blocks = jnp.asarray(blocks)
    if blocks.ndim < 4 or blocks.shape[-2:] != (2, 2) or blocks.shape[-4] != blocks.shape[-3]:
        raise ValueError(f"blocks.shape = {blocks.shape} must end in (N, N, 2, 2) (N contacts)")
    n = blocks.shape[-3]
    return jnp.swapaxes(blocks, -3, -2).reshape(blocks.shape[:-4] + (2 * n, 2 * n))


def per_unit_load(coefficients, rotation, gains=None, lag=None) -> UnitLoad:
    """The [`UnitLoad`][jaxcorr.solve.UnitLoad] chain (eqs 6, 25, 26, 28) of contacts with creep
    coefficients `coefficients` ([`jaxcorr.contact.Coefficients`][jaxcorr.contact.Coefficients]: Q_P (-),
    Q_Omega (N s/rad), W_P (W/N), W_Omega (W s/rad)), rotation factor `rotation` g (rad/s/N), filter
    gains `gains` (a pair (load, creepage), -; None: no filter) and lag factor `lag` (-; None: not
    applied), all broadcast together."""
    c, g = coefficients, rotation
    omega1 = c.q_p * g  # from eqs 6 and 25
    q1 = c.q_p * (1 + c.q_omega * g)  # eq 26
    if gains is None:
        w1 = c.w_p + c.w_omega * c.q_p * g  # eq 28
    else:  # the geometric filter's gain on each part of W1
        load, creepage = gains
        w1 = load * c.w_p + creepage * c.w_omega * c.q_p * g
    if lag is not None:
        w1 = w1 * lag
    return UnitLoad(q1=q1, omega1=omega1, w1=w1)


def _check_shapes(track, roughness, omega, radius):
    n = jnp.shape(roughness)[-1] if jnp.ndim(roughness) else None
    shape = jnp.shape(track)
    if n is None or len(shape) < 2 or shape[-1] != shape[-2] or shape[-1] not in (n, 2 * n):
        raise ValueError(
            f"track.shape = {shape} must end in (N, N) (vertical) or (2N, 2N) (vertical and longitudinal "
            f"per contact) for the N = {n} contacts of roughness.shape = {jnp.shape(roughness)}"
        )
    longitudinal = shape[-1] == 2 * n
    if longitudinal:
        _check_longitudinal_inputs(omega, radius)
    return n, longitudinal


def _check_blocks(blocks, roughness, omega, radius):
    n = jnp.shape(roughness)[-1] if jnp.ndim(roughness) else None
    shapes = [jnp.shape(b) for b in blocks]
    if len(blocks) != 4 or any(len(sh) < 2 or sh[-2:] != (n, n) for sh in shapes):
        raise ValueError(
            f"track blocks of shapes {shapes} must be four (H_vv, H_vl, H_lv, H_ll), each ending in "
            f"(N, N) for the N = {n} contacts of roughness.shape = {jnp.shape(roughness)}"
        )
    _check_longitudinal_inputs(omega, radius)


def _check_longitudinal_inputs(omega, radius):
    if omega is None or radius is None:
        raise ValueError(
            f"omega = {omega!r} and radius = {radius!r}: a track matrix with a longitudinal block needs "
            "the angular frequency omega (rad/s, > 0) and the wheel radius (m, > 0)"
        )


def solve_contacts(
    track,
    roughness,
    wheel_receptance,
    k_hertz,
    coefficients,
    rotation,
    gains=None,
    lag=None,
    omega=None,
    radius=None,
) -> Solution:
    """Solve the N contacts of the module docstring, eqs (1)–(3), for the
    [`Solution`][jaxcorr.solve.Solution] (each field (..., N)).

    track: the track's receptance matrix between the contacts (m/N, complex), (..., N, N) vertical, or
    (..., 2N, 2N) vertical and longitudinal ordered per contact (vertical, longitudinal), or its four
    blocks (H_vv, H_vl, H_lv, H_ll), each (..., N, N) (as a map's table gives them); roughness: the
    ripple's amplitude r_j under each contact (m, complex), (..., N); wheel_receptance: H_w (m/N);
    k_hertz: linearised Hertz stiffness (N/m); coefficients: the creep coefficients
    ([`jaxcorr.contact.Coefficients`][jaxcorr.contact.Coefficients]); rotation: the rotation factor g
    (rad/s/N); gains: the geometric filter's (load, creepage) gains (-; None: no filter); lag: the lag
    factor of W1 (-; None: not applied); omega: angular frequency (rad/s) and radius: the wheel radius
    (m), needed with a longitudinal block only. Every per-contact input broadcasts to (..., N) and the
    frequency axes of all inputs broadcast together.
    """
    unit = per_unit_load(coefficients, rotation, gains, lag)
    if isinstance(track, tuple):  # the four blocks, as the map's table gives them
        _check_blocks(track, roughness, omega, radius)
        blocks = track
    else:
        _, longitudinal = _check_shapes(track, roughness, omega, radius)
        if not longitudinal:
            p1 = normal_forces(track, roughness, wheel_receptance, k_hertz)
            zero = jnp.zeros_like(p1)
            return Solution(p1=p1, q1=unit.q1 * p1, omega1=unit.omega1 * p1, w1=unit.w1 * p1, u1=zero)
        blocks = (
            track[..., 0::2, 0::2],
            track[..., 0::2, 1::2],
            track[..., 1::2, 0::2],
            track[..., 1::2, 1::2],
        )
    return _coupled_forces(
        blocks, roughness, wheel_receptance, k_hertz, coefficients, rotation, gains, lag, omega, radius, unit
    )


def normal_forces(track, roughness, wheel_receptance, k_hertz):
    """The normal forces P (..., N) (N, complex) of contacts on a longitudinally rigid rail, from
    (H + diag(H_w + 1/k_H)) P = r: track (..., N, N) the vertical receptance matrix (m/N), roughness
    (..., N) (m), wheel_receptance H_w and k_hertz (N/m) per contact (broadcast to (..., N)). For one
    contact eq 31, P = r k_H / (1 + k_H (H + H_w)) by the fast complex reciprocal; normalised by the
    contact compliance so that the reciprocal (or the solve) works on O(1) numbers."""
    n = jnp.shape(track)[-1]
    if n == 1:
        h = (track[..., 0] + wheel_receptance) * k_hertz + 1
        return roughness * k_hertz * reciprocal(h)
    h_own = wheel_receptance + 1 / k_hertz
    eye = jnp.eye(n, dtype=bool)
    # columns scaled by k_H: the unknown is P / k_H (m)
    a = (track + jnp.where(eye, h_own[..., None, :] if jnp.ndim(h_own) else h_own, 0.0)) * _row(k_hertz)
    return k_hertz * _linear_solve(a, roughness)


def _row(x):
    """x (..., N) as a row (..., 1, N) that scales the columns of a matrix; a scalar stays a scalar."""
    return jnp.asarray(x)[..., None, :] if jnp.ndim(x) else x


def _column(x):
    """x (..., N) as a column (..., N, 1) that scales the rows of a matrix; a scalar stays a scalar."""
    return jnp.asarray(x)[..., :, None] if jnp.ndim(x) else x


def _linear_solve(a, b):
    """x with a x = b for a (..., M, M) and b (..., M), their batch axes broadcast together."""
    batch = jnp.broadcast_shapes(a.shape[:-2], jnp.shape(b)[:-1])
    m = a.shape[-1]
    a = jnp.broadcast_to(a, batch + (m, m))
    b = jnp.broadcast_to(b, batch + (m,))
    return jnp.linalg.solve(a, b[..., None])[..., 0]


def _coupled_forces(
    blocks, roughness, wheel_receptance, k_hertz, coefficients, rotation, gains, lag, omega, radius, unit
):
    """The 2N-equation system (3) of the module docstring, then Omega1 and W1 from P, Q and u; blocks:
    (H_vv, H_vl, H_lv, H_ll), each (..., N, N)."""
    c, g = coefficients, rotation
    n = jnp.shape(roughness)[-1]
    ones = jnp.ones(n)
    h_vv, h_vl, h_lv, h_ll = blocks
    k = k_hertz * ones  # (..., N)
    t = 1 + c.q_omega * g  # T = 1 / (1 - m Q_Omega)
    slip = 1j * jnp.asarray(omega)[..., None] / (radius * ones)  # i omega / R (1/(m s))
    d = t * c.q_omega * slip  # D (N/m)
    h_own = (wheel_receptance + 1 / k_hertz) * ones
    if n == 1:  # one contact: the 2 x 2 system (3) by Cramer's rule, with the fast reciprocal of its
        # determinant (a batched LAPACK solve of 2 x 2 systems took ~6x the rest of a map's point)
        a_vv, a_vl = (h_vv[..., 0, 0] + h_own[..., 0]) * k[..., 0], h_vl[..., 0, 0] * k[..., 0]
        a_lv, a_ll = -(unit.q1[..., 0] + d[..., 0] * h_lv[..., 0, 0]), 1 - d[..., 0] * h_ll[..., 0, 0]
        scale = roughness[..., 0] * reciprocal(a_vv * a_ll - a_vl * a_lv)
        y = jnp.stack([a_ll * scale, -a_lv * scale], axis=-1)
    else:
        y = _solve_blocks(h_vv, h_vl, h_lv, h_ll, h_own, k, d, unit, roughness, ones)
    p1, q1 = k * y[..., :n], k * y[..., n:]
    u1 = jnp.einsum("...jl,...l->...j", h_lv, p1) + jnp.einsum("...jl,...l->...j", h_ll, q1)
    v = slip * u1  # i omega u / R (rad/s)
    omega1 = unit.omega1 * p1 + g * c.q_omega * v
    creepage_gain = 1.0 if gains is None else gains[1]
    lag_w = 1.0 if lag is None else lag
    w1 = unit.w1 * p1 + lag_w * creepage_gain * c.w_omega * t * v
    return Solution(p1=p1, q1=q1, omega1=omega1, w1=w1, u1=u1)


def _solve_blocks(h_vv, h_vl, h_lv, h_ll, h_own, k, d, unit, roughness, ones):
    """(P / k_H, Q / k_H) (..., 2N) (m) of N > 1 contacts from system (3), assembled and solved."""
    n = ones.shape[0]
    eye = jnp.eye(n)
    col, row = _row(k), _column(1 / k)
    # unknowns P / k_H and Q / k_H (m); the normal rows in m, the tangential rows divided by k_H (m)
    a_vv = (h_vv + eye * h_own[..., None, :]) * col
    a_vl = h_vl * col
    a_lv = -(eye * (unit.q1 * ones)[..., None, :] + _column(d) * h_lv) * col * row
    a_ll = (eye - _column(d) * h_ll) * col * row
    batch = jnp.broadcast_shapes(a_vv.shape[:-2], a_vl.shape[:-2], a_lv.shape[:-2], a_ll.shape[:-2])
    blocks = [[jnp.broadcast_to(b, batch + (n, n)) for b in pair] for pair in ((a_vv, a_vl), (a_lv, a_ll))]
    a = jnp.concatenate([jnp.concatenate(pair, axis=-1) for pair in blocks], axis=-2)
    rhs = jnp.concatenate([roughness * ones, jnp.zeros(jnp.shape(roughness * ones), dtype=a.dtype)], axis=-1)
    return _linear_solve(a, rhs)
