"""The running surface's longitudinal motion on the finite modal rail (`model.rail_longitudinal = "surface"`).

The modal rail of [`track`][jaxcorr.timedomain.track] gets the rail's axial modes u = sum_n U_n sin(k_n x)
(fixed ends, the wavenumbers of the bending modes; modal mass m L / 2, stiffness EA k_n^2 L / 2, modal damping
of ratio eta/2 from the rail loss factor as for the bending) on the longitudinal pad springs and dampers
(`track.pad_longitudinal_stiffness`, `track.pad_longitudinal_damping`; to ground, on a sleeper held
longitudinally), smeared for a [`ContinuousTrack`][jaxcorr.params.ContinuousTrack], at the sleepers of a
[`DiscreteTrack`][jaxcorr.params.DiscreteTrack] (folded onto the sleeper modes as the vertical pads are).

The running surface, at `rail.head_height` h above the neutral axis, moves along the rail by
u_s = u + h ψ, ψ the section rotation: ψ = ∂w/∂x = sum_n W_n k_n cos(k_n x) for the Euler rail,
sum_n Ψ_n cos(k_n x) for the Timoshenko rail (w positive downward, u toward +x: the sign convention of
[`jaxcorr.receptances.rail_section`][jaxcorr.receptances.rail_section]). By virtual work, Q δu_s, a
tangential force Q at the surface loads the axial modes with Q sin(k_n x) and the rotation with the moment
h Q (on W_n: h Q k_n cos(k_n x), Euler; on Ψ_n: h Q cos(k_n x), Timoshenko), so that the modal rail's
surface receptance is reciprocal ([`modal_surface_receptance`][jaxcorr.timedomain.rail_surface.modal_surface_receptance]).

The modes left out are restored statically, as the vertical residual compliance is
([`track.residual_compliance`][jaxcorr.timedomain.track.residual_compliance]): the 2 x 2 static compliance of
the free rail (simply supported in bending, fixed ends axially) in closed form less its retained modes
([`static_residual`][jaxcorr.timedomain.rail_surface.static_residual]). In the time domain the longitudinal
part g_t of it cannot sit in series with an instantaneous creep law (the slip would depend on dQ/dt), so each
contact gets one residual surface coordinate u_r: compliance g_t, mass 1 / (g_t omega_r^2) with omega_r the
lowest left-out frequency (bending or axial), damping ratio eta/2; it adds u_r to the surface displacement and
is loaded by Q ([`residual_accelerations`][jaxcorr.timedomain.rail_surface.residual_accelerations]). Below
omega_r it is the static correction to O((omega / omega_r)^2). The cross terms of the residual (the vertical
displacement under Q and back) are left out; they vanish at a point of a uniform rail (odd in x2 - x1).
"""

import jax
import jax.numpy as jnp
import numpy as np

from .._checks import check_finite, check_positive
from . import track as trk


def axial_forces(tm, u, ud):
    """Generalised forces on the axial modes U (N,) (N): the rail's axial stiffness and modal damping and the
    longitudinal pads to ground (per sleeper through the folded sine block, which the pads see diagonally:
    B B^T = diag(n_r), [`track.sleeper_mode_norms`][jaxcorr.timedomain.track.sleeper_mode_norms])."""
    f = -tm.ka * u - tm.ca * ud
    if tm.proj is None:
        return f - tm.kx * u - tm.cx * ud
    n_sup = tm.fold.shape[0]
    fu, fud = trk._fold_modes(jnp.stack([u, ud]), n_sup)
    pad = trk.sleeper_mode_norms(tm) * (tm.kx * fu + tm.cx * fud)
    return f - trk._unfold_modes(pad, tm.k.shape[0])


def rotation_shape(tm, cos_kx):
    """The section rotation per modal coordinate at a point with cos(k_n x) = `cos_kx` (..., N): k_n cos(k_n x)
    per W_n for the Euler rail (ψ = ∂w/∂x), cos(k_n x) per Ψ_n for the Timoshenko rail (rad/m, rad)."""
    return cos_kx if tm.m_psi is not None else tm.k * cos_kx


def surface_velocity(tm, state, sin_kx, cos_kx):
    """du_s/dt of the modal rail at the contact(s) (m/s; scalar, or (n_wheels,) for sin_kx, cos_kx of shape
    (n_wheels, N)): U' sin(k x) + h ψ', without the residual coordinate."""
    bend = state.psid if tm.m_psi is not None else state.wd
    return jnp.sum(sin_kx * state.ud + tm.head * rotation_shape(tm, cos_kx) * bend, axis=-1)


def tangential_loads(tm, q, sin_kx, cos_kx):
    """Generalised forces of the tangential force(s) q at the surface (N; scalar, or (n_wheels,)): (on U, on
    W or Ψ) (N,) each; the second goes to W for the Euler rail, Ψ for the Timoshenko rail."""
    rot = rotation_shape(tm, cos_kx)
    if sin_kx.ndim == 1:
        return q * sin_kx, tm.head * q * rot
    return q @ sin_kx, tm.head * (q @ rot)


def _free_static(rail, beam, length):
    """Closed-form static Green's functions of the free rail of `length` (m): functions (x1, x2) -> the
    displacement at x1 per unit load at x2 for (w under F, ψ under F, w under M, ψ under M, u under Q);
    simply supported in bending (Euler, plus the shear term a b / (κGA L) of the Timoshenko rail in w under F:
    the rotations are Euler's there), fixed ends axially."""
    ej = rail.youngs_modulus * rail.second_moment
    ea = rail.youngs_modulus * rail.area
    big_l = length

    def below(x, d):  # x <= d
        return x * (big_l - d) * (2 * big_l * d - d * d - x * x) / (6 * ej * big_l)

    def bend(x, d):
        return jnp.where(x <= d, below(x, d), below(d, x))

    def bar(x, d):
        return jnp.minimum(x, d) * (big_l - jnp.maximum(x, d)) / big_l

    def w_f(x, d):
        total = bend(x, d)
        if beam == "timoshenko":
            shear = rail.youngs_modulus / (2 * (1 + rail.poisson_ratio))
            total = total + bar(x, d) / (rail.shear_coefficient * shear * rail.area)
        return total

    psi_f = jax.grad(bend, 0)
    w_m = jax.grad(bend, 1)
    psi_m = jax.grad(jax.grad(bend, 0), 1)
    return w_f, psi_f, w_m, psi_m, lambda x, d: bar(x, d) / ea


def _retained_static(tm, sin1, cos1, sin2, cos2):
    """The same five static compliances from the retained modes of the free rail (..., each)."""
    if tm.m_psi is None:
        c = 1 / tm.kww
        a, b, d = c, tm.k * c, tm.k**2 * c
    else:
        det = tm.kww * tm.kpp - tm.kwp**2
        a, b, d = tm.kpp / det, -tm.kwp / det, tm.kww / det
    terms = (a * sin1 * sin2, b * cos1 * sin2, b * sin1 * cos2, d * cos1 * cos2, sin1 * sin2 / tm.ka)
    return tuple(jnp.sum(t, axis=-1) for t in terms)


def _section(tm, terms):
    """[[H_vv, H_vl], [H_lv, H_ll]] (..., 2, 2) from (wF, ψF, wM, ψM, uQ) and the head height."""
    w_f, psi_f, w_m, psi_m, u_q = jnp.broadcast_arrays(*terms)
    h = tm.head
    top = jnp.stack([w_f, h * w_m], -1)
    return jnp.stack([top, jnp.stack([h * psi_f, u_q + h * h * psi_m], -1)], -2)


def static_residual(track, tm, length, x_response, x_force):
    """The static surface compliance (..., 2, 2) (m/N) of the modes that `tm` leaves out, between x_response
    and x_force (m, broadcast): the free rail's closed form less its retained modes (module docstring). `tm`:
    a [`ModalTrack`][jaxcorr.timedomain.track.ModalTrack] with `longitudinal`."""
    x1, x2 = jnp.broadcast_arrays(jnp.asarray(x_response, dtype=float), jnp.asarray(x_force, dtype=float))
    free = _free_static(track.rail, track.beam, length)
    flat1, flat2 = x1.ravel(), x2.ravel()
    exact = tuple(jax.vmap(f)(flat1, flat2).reshape(x1.shape) for f in free)
    k1, k2 = x1[..., None] * tm.k, x2[..., None] * tm.k
    kept = _retained_static(tm, jnp.sin(k1), jnp.cos(k1), jnp.sin(k2), jnp.cos(k2))
    return _section(tm, tuple(e - r for e, r in zip(exact, kept, strict=True)))


def residual_terms(track, tm, length, x, sin_kx, cos_kx):
    """(g_t, r_ψ) of the left-out modes at the contact x (m; or (n_wheels,)), from the closed forms at x = x
    less the retained modes: g_t (m/N, >= 0), the longitudinal point compliance (u under Q plus h^2 ψ under
    M), and r_ψ (rad/(N m)), the rotation under a moment, which is also ∂/∂x_force of the rotation under a
    force there: a load P moving at V convects the left-out rotation field, and the surface at the load moves
    by V h r_ψ P ([`convected_slip`][jaxcorr.timedomain.rail_surface.convected_slip])."""
    rail, big_l = track.rail, length
    ej = rail.youngs_modulus * rail.second_moment
    ea = rail.youngs_modulus * rail.area
    psi_m = (3 * x * x - 3 * big_l * x + big_l * big_l) / (3 * ej * big_l)
    u_q = x * (big_l - x) / (ea * big_l)
    _, _, _, kept_psi, kept_u = _retained_static(tm, sin_kx, cos_kx, sin_kx, cos_kx)
    r_psi = psi_m - kept_psi
    return (u_q - kept_u) + tm.head**2 * r_psi, r_psi


def tangential_residual(track, tm, length, x, sin_kx, cos_kx):
    """g_t (m/N) of [`residual_terms`][jaxcorr.timedomain.rail_surface.residual_terms]."""
    return residual_terms(track, tm, length, x, sin_kx, cos_kx)[0]


def convected_slip(tm, speed, r_psi, p):
    """V h r_ψ P (m/s): the surface velocity at a contact moving at `speed` V (m/s) under the normal force
    P (N) from the left-out modes' rotation field that the load carries along (their static field
    G(x, x_c(t)) P, differentiated in time at the contact: V ∂G/∂x_force). The retained modes carry theirs
    in their own coordinates."""
    return speed * tm.head * r_psi * p


def residual_frequency(track, length, n_modes, xp=jnp):
    """omega_r (rad/s): the lowest frequency of the free rail's left-out modes n = n_modes + 1, bending or
    axial. xp: the array module (numpy for a concrete float)."""
    bend = trk.bending_frequencies(track, length, n_modes + 1, xp=xp)[-1]
    rail = track.rail
    if xp is np:
        return min(
            float(bend),
            np.sqrt(float(rail.youngs_modulus) * float(rail.area) / float(rail.mass_per_length))
            * (n_modes + 1)
            * np.pi
            / length,
        )
    c_bar = jnp.sqrt(rail.youngs_modulus * rail.area / rail.mass_per_length)
    return jnp.minimum(bend, c_bar * (n_modes + 1) * jnp.pi / length)


def residual_accelerations(track, g_t, omega_r, q, ur, urd):
    """d^2 u_r/dt^2 (m/s^2) of the residual surface coordinate(s) u_r under the tangential force(s) q (N):
    m_r u_r'' = q - u_r / g_t - c_r u_r', m_r = 1 / (g_t omega_r^2), c_r = eta m_r omega_r (ratio eta/2)."""
    stiff = 1 / g_t
    mass = stiff / omega_r**2
    return (q - stiff * ur - track.rail.loss_factor * mass * omega_r * urd) / mass


def surface_shapes(tm, x):
    """(vertical, longitudinal) displacement of the running surface at x (m) per dense coordinate of
    [`track.dense_matrices`][jaxcorr.timedomain.track.dense_matrices] (ordered [W, Ψ, Z, U]): two vectors of
    that length (..., d)."""
    x = jnp.asarray(x, dtype=float)
    p = trk.n_points(tm)
    sin, cos = jnp.sin(x[..., None] * tm.k), jnp.cos(x[..., None] * tm.k)
    zero = jnp.zeros_like(sin)
    rot = tm.head * rotation_shape(tm, cos)
    z = [jnp.zeros(x.shape + (p,))] if tm.ms is not None else []
    if tm.m_psi is None:
        vert = [sin] + z + [zero]
        lon = [rot] + z + [sin]
    else:
        vert = [sin, zero] + z + [zero]
        lon = [zero, rot] + z + [sin]
    return jnp.concatenate(vert, -1), jnp.concatenate(lon, -1)


@jax.jit
def static_state(tm, p, q, x):
    """Static track state (dense coordinates, [`track.dense_matrices`][jaxcorr.timedomain.track.dense_matrices])
    under a downward force p (N) and a tangential surface force q (N) at x (m); x, p, q may be arrays (several
    wheels), summed."""
    _, stiff, _ = trk.dense_matrices(tm)
    vert, lon = surface_shapes(tm, x)
    load = jnp.asarray(p)[..., None] * vert + jnp.asarray(q)[..., None] * lon
    return jnp.linalg.solve(stiff, load if load.ndim == 1 else load.sum(axis=0))


def modal_surface_receptance(track, tm, length, omega, x_response, x_force, static_correction=True):
    """The finite modal rail's surface receptance (m/N, complex, exp(+i omega t)): shape
    broadcast(omega, x_response, x_force) + (2, 2), [[H_vv, H_vl], [H_lv, H_ll]] in the convention of
    [`jaxcorr.receptances.surface.surface_receptance`][jaxcorr.receptances.surface.surface_receptance]
    (vertical downward, longitudinal toward +x), from the dense matrices of `tm` (a
    [`ModalTrack`][jaxcorr.timedomain.track.ModalTrack] with `longitudinal`) plus, with `static_correction`,
    the static compliance of the left-out modes ([`static_residual`][jaxcorr.timedomain.rail_surface.static_residual]).
    omega (rad/s, > 0), positions along the finite rail (m, 0 <= x <= length)."""
    if tm.ka is None:
        raise ValueError("tm has no axial modes: build it with track.modal_track(..., longitudinal=True)")
    check_positive("omega", omega, "rad/s")
    for name, x in (("x_response", x_response), ("x_force", x_force)):
        check_finite(name, x, "m")
        bad = np.asarray(x)[(np.asarray(x) < 0) | (np.asarray(x) > length)]
        if bad.size:
            raise ValueError(f"{name} = {bad.ravel()[0]:g} (m) must lie on the rail, in [0, {length:g}]")
    return _modal_surface(track, tm, length, omega, x_response, x_force, bool(static_correction))


@jax.jit
def _dynamic_section(tm, omega, x_response, x_force):
    mass, stiff, damp = trk.dense_matrices(tm)
    omega, x1, x2 = jnp.broadcast_arrays(*(jnp.asarray(a, dtype=float) for a in (omega, x_response, x_force)))
    v1, l1 = surface_shapes(tm, x1)
    v2, l2 = surface_shapes(tm, x2)
    w = omega[..., None, None]
    dyn = stiff - w**2 * jnp.diag(mass) + 1j * w * damp
    rhs = jnp.stack([v2, l2], -1) + 0j  # (..., d, 2)
    sol = jnp.linalg.solve(dyn, rhs)
    return jnp.einsum("...da,...db->...ab", jnp.stack([v1, l1], -1), sol)


def _modal_surface(track, tm, length, omega, x_response, x_force, static_correction):
    h = _dynamic_section(tm, omega, x_response, x_force)
    if static_correction:
        h = h + static_residual(track, tm, length, x_response, x_force)
    return h
