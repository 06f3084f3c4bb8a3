"""Stability of the coupled wheel–track loop: self-excited oscillation, as opposed to wear-driven growth.

The linearised loop of Müller (1999), "A linear wheel-track model to predict instability and short pitch
corrugation", J. Sound Vib. 227: the contact turns a fluctuation of the wheel's motion into a force
fluctuation, the structure turns the force back into motion. In the vertical-longitudinal model of
jaxcorr (Afferrante & Ciavarella 2009) the loop has two channels, with gain matrix (s = Laplace variable)

    [P1]   [ -k_H (H_rail + H_w)       0     ] [P1]
    [T1] = [  R Q_P Y                R Q_Omega Y ] [T1]  (T1: the contact torque on the wheel),

where Y(s) is the wheel's rotational mobility (rad/s per N m). The normal force acts on the rotation
(Q_P) but the tangential force does not act on the vertical dynamics, so det(I - K) factorises into the
vertical factor 1 + k_H (H_rail + H_w), whose zeros are the poles of the passive (damped) wheel–track
system and so are stable, and the rotational factor F(s) = det(I - R Q_Omega(s) Y(s)). Self-excitation
can only come from the rotational factor, and only where R Q_Omega > 0: where the creep force rises when
the wheel speeds up, i.e. beyond the peak of the creep curve, which a falling friction law
([`jaxcorr.friction`][jaxcorr.friction]) makes possible (with the constant-friction law Q_Omega < 0 always).

The rotation (`model.wheel_rotation`): by default the rigid wheel of inertia I_w,
Y = 1 / (I_w s), a single real root s = R Q_Omega / I_w (a divergence: the wheel runs away, the adhesion
limit). With `"torsion"` (and a finite torsional stiffness k_t), a wheelset of two identical wheels (each I_w)
on shafts of stiffness k_t and damping c_t to a drive inertia I_d that carries the mean torque; I_d = inf is a
speed-controlled drive. The equations of motion (speeds Omega_j, twists phi_j = theta_j - theta_d):

    I_w dOmega_j/dt = d Omega_j - k_t phi_j - c_t (Omega_j - Omega_d),    d = R Q_Omega,
    I_d dOmega_d/dt = sum_j [k_t phi_j + c_t (Omega_j - Omega_d)],        dphi_j/dt = Omega_j - Omega_d.

Both wheels run on identical rails at the same operating point. The roots are the eigenvalues of this
first-order system: the first torsional mode, f ~ sqrt(k_t / I_w) / 2 pi for a speed-controlled drive,
loses its damping where d > c_t (the contact's negative damping beats the axle's); with a finite I_d
the rigid rotation (a real root, near 2 d / (2 I_w + I_d) on stiff shafts) diverges as soon as
d > 0.

The transient (Carter) contact makes Q_Omega depend on frequency; the roots then use Q_Omega at the
root's own frequency (eight fixed-point iterations from the steady value): exact for the steady
model (`model.transient = false`, the model of the time-domain simulator), a frozen-frequency
approximation otherwise. [`nyquist_count`][jaxcorr.stability.nyquist_count] counts the unstable roots
independently, by the argument principle (the Nyquist criterion) on F evaluated along the imaginary axis.

Margin: [`margin`][jaxcorr.stability.margin] = -max Re(s) (1/s), the decay rate of the least-stable root;
positive is stable. It is differentiable in every parameter (simple eigenvalues).
"""

import functools
from typing import Any, NamedTuple

import jax
import jax.numpy as jnp
import numpy as np

from . import contact, friction
from ._numerics import reciprocal
from .contact import Coefficients
from .params import WHEEL_ROTATIONS

ITERATIONS = 8


def _check_inertia(system) -> None:
    inertia = system.wheel.inertia
    if not isinstance(inertia, jax.core.Tracer):
        value = float(np.asarray(inertia))
        if not (np.isfinite(value) and value > 0):
            raise ValueError(
                f"wheel.inertia = {value:g}: the rotational loop needs a finite I_w > 0 (kg m^2)"
            )


def _is_inf(value) -> bool:
    """True for a concrete infinite value (a traced value is taken as finite)."""
    return not isinstance(value, jax.core.Tracer) and bool(np.all(np.isinf(np.asarray(value))))


def torsion(system) -> bool:
    """Whether the wheelset torsion model is on (`model.wheel_rotation = "torsion"`, a static option);
    ValueError if it is and a concrete `wheel.axle_torsional_stiffness` is not finite."""
    rotation = system.model.wheel_rotation
    if rotation not in WHEEL_ROTATIONS:
        raise ValueError(f"model.wheel_rotation = {rotation!r} is not one of {', '.join(WHEEL_ROTATIONS)}")
    if rotation == "rigid":
        return False
    if _is_inf(system.wheel.axle_torsional_stiffness):
        raise ValueError(
            "wheel.axle_torsional_stiffness = inf: model.wheel_rotation = torsion needs a finite "
            "stiffness (N m/rad, > 0)"
        )
    return True


def rotation_factor(system, omega, q_omega) -> Any:
    """g = 1 / (1 / (R Y(i omega)) - Q_Omega) of the torsion model, in place of
    [`jaxcorr.coupling.inertia_factor`][jaxcorr.coupling.inertia_factor] (Omega1 = Q_P g P1, from iOmega1 = Y
    R Q1), for one wheel on one rail: the wheel on its shaft to a speed-controlled drive, or to the drive's
    share J = I_d / 2 (the wheelset's symmetric motion, as in the time domain):
    1/(R Y) = s [I_w J s^2 + (I_w + J)(c_t s + k_t)] / (R (J s^2 + c_t s + k_t)), s = i omega, which is
    (I_w s^2 + c_t s + k_t) / (R s) for J = inf; g = 0 for I_w = inf. Safe for traced values (an
    infinite I_d or I_w is selected with masked inputs); omega > 0 (rad/s), q_omega (N s/rad) broadcast together."""
    w = system.wheel
    s = 1j * jnp.asarray(omega)
    i_w, r = jnp.asarray(w.inertia), w.radius
    # I_w = inf: the wheel keeps its speed whatever the shaft does, g = 0 (as in the rigid model); the
    # input masked too, so that the gradient is 0, not inf * 0
    infinite_wheel = jnp.isinf(i_w)
    i_w = jnp.where(infinite_wheel, jnp.ones_like(i_w), i_w)
    k, c = w.axle_torsional_stiffness, w.axle_torsional_damping
    share = 0.5 * jnp.asarray(w.drive_inertia)
    fixed = jnp.isinf(share)
    j = jnp.where(fixed, jnp.ones_like(share), share)
    shaft = c * s + k
    z_fixed = (i_w * s**2 + shaft) / (r * s)
    z_free = s * (i_w * j * s**2 + (i_w + j) * shaft) / (r * (j * s**2 + shaft))
    z = jnp.where(fixed, z_fixed, z_free)
    scale = k / (r * jnp.abs(s))  # the shaft's impedance: an O(1) denominator for the reciprocal
    g = reciprocal((z - q_omega) / scale) / scale
    return jnp.where(infinite_wheel, jnp.zeros_like(g), g)


def contact_damping(system, speed, omega=0.0) -> Any:
    """d = R Q_Omega (N m s/rad) at speed V (m/s) and angular frequency omega (rad/s, >= 0): the torque
    per unit wheel angular speed that the contact feeds back, with the friction law and (`model.transient`)
    Carter's Q^_Omega(zeta), zeta = 2 omega a0 / V. Complex; real at omega = 0 or in the steady model.
    d < 0 damps the rotation, d > 0 (a falling creep curve) feeds it."""
    c0 = contact.zeroth_order(system, speed)
    hq = 1.0 + 0j
    if system.model.transient:
        g = contact.geometry(system)
        zeta = 2 * jnp.abs(omega) * g.a0 / speed
        hq = contact.transient_functions(zeta, g.alpha)[1]
    c = Coefficients(c0.q_p, c0.q_omega * hq, c0.w_p, c0.w_omega)
    q_omega = friction.adjust(system, speed, c).q_omega
    return system.wheel.radius * q_omega


def state_matrix(system, d) -> Any:
    """First-order matrix A (dx/dt = A x) of the rotational loop with contact damping d (N m s/rad).

    Rigid wheel: (1, 1), [d / I_w]. Torsion with a speed-controlled drive (I_d = inf): (2, 2) on
    (Omega, phi) of one wheel (the other's is the same). Torsion with a drive inertia: (5, 5) on
    (Omega_1, Omega_2, Omega_d, phi_1, phi_2).
    """
    return _state_matrix(system, d, _is_inf(system.wheel.drive_inertia))


def _state_matrix(system, d, infinite_drive: bool):
    w = system.wheel
    i_w = w.inertia
    if not torsion(system):
        return jnp.reshape(d / i_w, (1, 1))
    k, c = w.axle_torsional_stiffness, w.axle_torsional_damping
    if infinite_drive:
        return jnp.array([[(d - c) / i_w, -k / i_w], [1.0 + 0 * d, 0.0 * d]])
    i_d = w.drive_inertia
    z = 0.0 * d
    return jnp.array(
        [
            [(d - c) / i_w, z, c / i_w + z, -k / i_w + z, z],
            [z, (d - c) / i_w, c / i_w + z, z, -k / i_w + z],
            [c / i_d + z, c / i_d + z, -2 * c / i_d + z, k / i_d + z, k / i_d + z],
            [1.0 + z, z, -1.0 + z, z, z],
            [z, 1.0 + z, -1.0 + z, z, z],
        ]
    )


class Roots(NamedTuple):
    """Roots of the rotational loop at one operating point: every root s (1/s, complex, (n,)), and the
    least-stable one's growth rate Re s (1/s) and frequency |Im s| / 2 pi (Hz)."""

    roots: Any
    growth_rate: Any
    frequency_hz: Any


def _least_stable(s):
    # roots of a real matrix come in conjugate pairs; with a complex d (Carter's Q_Omega at the root's
    # frequency) only the upper half plane is the physical one
    key = jnp.where(jnp.imag(s) >= -1e-9 * (1 + jnp.abs(s)), jnp.real(s), -jnp.inf)
    return s[jnp.argmax(key)]


def roots(system, speed) -> Roots:
    """[`Roots`][jaxcorr.stability.Roots] of the rotational loop at speed V (m/s). See the module docstring.
    The inputs are checked here; the loop then runs as one compiled program (the drive's kind static)."""
    _check_inertia(system)
    torsion(system)  # its concrete check, before the trace
    return _roots(system, speed, _is_inf(system.wheel.drive_inertia))


@functools.partial(jax.jit, static_argnames="infinite_drive")
def _roots(system, speed, infinite_drive: bool) -> Roots:
    d = contact_damping(system, speed)
    s = jnp.linalg.eigvals(_state_matrix(system, jnp.real(d), infinite_drive))
    if system.model.transient:

        def iterate(_, s):
            d = contact_damping(system, speed, jnp.abs(jnp.imag(_least_stable(s))))
            return jnp.linalg.eigvals(_state_matrix(system, d, infinite_drive))

        s = jax.lax.fori_loop(0, ITERATIONS, iterate, s)
    star = _least_stable(s)
    return Roots(roots=s, growth_rate=jnp.real(star), frequency_hz=jnp.abs(jnp.imag(star)) / (2 * jnp.pi))


def growth_rate(system, speed) -> Any:
    """Re s of the least-stable root (1/s): > 0 self-excited (unstable), < 0 decaying."""
    return roots(system, speed).growth_rate


def margin(system, speed) -> Any:
    """Stability margin -max Re(s) (1/s): the decay rate of the least-stable root; > 0 stable."""
    return -growth_rate(system, speed)


def mobility(system, s) -> Any:
    """Rotational mobility of the wheel(s), angular speed per contact torque (rad/(N m s)) at complex s
    (any shape): rigid 1 / (I_w s); torsion with I_d = inf s / (I_w s^2 + c_t s + k_t); with a drive
    inertia the 2 x 2 matrix s [D(s)^-1] over the two wheels, D = s^2 M + s C + K (shape s.shape + (2, 2))."""
    w = system.wheel
    s = jnp.asarray(s)
    if not torsion(system):
        return 1 / (w.inertia * s)
    k, c = w.axle_torsional_stiffness, w.axle_torsional_damping
    if _is_inf(w.drive_inertia):
        return s / (w.inertia * s**2 + c * s + k)
    m = jnp.array([w.inertia, w.inertia, w.drive_inertia])
    pattern = jnp.array([[1.0, 0.0, -1.0], [0.0, 1.0, -1.0], [-1.0, -1.0, 2.0]])
    dyn = s[..., None, None] ** 2 * jnp.diag(m) + (s[..., None, None] * c + k) * pattern
    return s[..., None, None] * jnp.linalg.inv(dyn)[..., :2, :2]


def loop_factor(system, speed, s) -> Any:
    """F(s) = det(I - d Y(s)), the rotational factor of det(I - K) (complex, s's shape), with Q_Omega at
    frequency |Im s|. For the rigid wheel and the speed-controlled drive it is 1 + L(s) with the
    open-loop transfer function L = -d Y of one wheel (the two wheels of a wheelset are then
    independent)."""
    s = jnp.asarray(s)
    d = contact_damping(system, speed, jnp.abs(jnp.imag(s)))
    d = jnp.where(jnp.imag(s) < 0, jnp.conj(d), d)  # d(-omega) = conj d(omega): a real time response
    y = mobility(system, s)
    if y.ndim == s.ndim:
        return 1 - d * y
    eye = jnp.eye(2)
    return jnp.linalg.det(eye - d[..., None, None] * y)


def open_loop(system, speed, omega) -> Any:
    """The open-loop transfer function L(i omega) = -d(omega) Y(i omega) of one wheel (complex, omega's
    shape; omega in rad/s, any sign), whose Nyquist plot is read against -1: the rigid wheel, or the
    wheel on its axle to a speed-controlled drive (for a finite drive inertia the two wheels are coupled:
    use [`loop_factor`][jaxcorr.stability.loop_factor], the determinant)."""
    w = system.wheel
    if torsion(system) and not _is_inf(w.drive_inertia):
        raise ValueError(
            f"open_loop: wheel.drive_inertia = {float(np.asarray(w.drive_inertia)):g} couples the two wheels; "
            "use loop_factor (det(I - d Y)) instead"
        )
    return loop_factor(system, speed, 1j * jnp.asarray(omega, dtype=float)) - 1


def open_loop_poles(system) -> Any:
    """Poles of the mobility Y (1/s, complex): the roots of the loop without contact (d = 0), plus
    s = 0 for the free rotation of the rigid wheel or the wheelset with a finite drive inertia."""
    s = jnp.linalg.eigvals(state_matrix(system, 0.0))
    return s


def nyquist_count(system, speed, shift=None, omega_max=None, n=40001) -> int:
    """Number of unstable roots (Re s > -shift) by the argument principle (Nyquist criterion) on the
    contour Re s = -shift, |Im s| <= omega_max closed through the right half-plane where F -> 1:
    Z = P - (change of arg F along the line) / 2 pi, P the open-loop poles right of the line.

    shift (1/s): the contour's distance left of the imaginary axis, so that poles on the axis (the free
    rotation, an undamped axle) are enclosed (Müller's "indenting to the left"); default 1e-3 of the
    largest open-loop rate. omega_max: default 1e3 times that rate. Concrete values only (NumPy).
    """
    poles = np.asarray(open_loop_poles(system))
    d0 = abs(complex(contact_damping(system, speed)))
    w = system.wheel
    scale = max(np.max(np.abs(poles)), d0 / float(w.inertia), 1.0)
    shift = 1e-3 * scale if shift is None else float(shift)
    omega_max = 1e3 * scale if omega_max is None else float(omega_max)
    # sinh spacing: dense near 0 and at the torsional resonance scale, out to omega_max
    u = np.linspace(-1, 1, n)
    omega = scale * np.sinh(u * np.arcsinh(omega_max / scale))
    f = np.asarray(loop_factor(system, speed, -shift + 1j * omega))
    change = np.sum(np.angle(f[1:] / f[:-1]))
    p = int(np.sum(np.real(poles) > -shift))  # the free rotation s = 0 is among them
    return int(round(p - change / (2 * np.pi)))


def onset(fn, lo, hi, tol=1e-10, max_iter=200) -> float:
    """The zero of a scalar function fn (e.g. a margin against speed) between lo and hi, by bisection
    (fn(lo) and fn(hi) of opposite signs, else ValueError naming them). Relative tolerance tol."""
    f_lo, f_hi = float(fn(lo)), float(fn(hi))
    if not np.sign(f_lo) * np.sign(f_hi) < 0:
        raise ValueError(
            f"onset: the margin does not change sign between {lo:g} ({f_lo:g}) and {hi:g} ({f_hi:g})"
        )
    for _ in range(max_iter):
        mid = 0.5 * (lo + hi)
        f_mid = float(fn(mid))
        if np.sign(f_mid) == np.sign(f_lo):
            lo, f_lo = mid, f_mid
        else:
            hi = mid
        if abs(hi - lo) <= tol * abs(hi):
            break
    return 0.5 * (lo + hi)


class StabilityMap(NamedTuple):
    """Stability over speed x tractive ratio: speeds (n_s,) m/s, tractive_ratios (n_t,), margin
    (n_t, n_s) 1/s (> 0 stable), frequency_hz (n_t, n_s) of the least-stable root."""

    speeds: Any
    tractive_ratios: Any
    margin: Any
    frequency_hz: Any


def _with_tau(system, tau):
    import dataclasses

    return dataclasses.replace(system, contact=dataclasses.replace(system.contact, tractive_ratio=tau))


def stability_map(system, speeds, tractive_ratios) -> StabilityMap:
    """[`StabilityMap`][jaxcorr.stability.StabilityMap] of `system` on the grid speeds (n_s,) m/s x
    tractive_ratios (n_t,) (-) (vmapped, jitted): margin (1/s, > 0 stable) and frequency (Hz).

    Example:

    ```python
    import numpy as np
    import jaxcorr as jc

    system = jc.load_preset("afferrante2009")
    m = jc.stability_map(system, np.array([20.0, 40.0]), np.array([0.1, 0.5, 0.9]))
    print(m.margin.shape, (m.margin > 0).all())  # (3, 2) in 1/s; > 0 stable
    ```
    """
    _check_inertia(system)
    speeds = jnp.asarray(speeds, dtype=float)
    taus = jnp.asarray(tractive_ratios, dtype=float)
    if speeds.ndim != 1 or not bool(jnp.all((speeds > 0) & jnp.isfinite(speeds))):
        raise ValueError(f"speeds = {np.asarray(speeds)} must be a 1-D array of finite values > 0 (m/s)")
    if taus.ndim != 1 or not bool(jnp.all((taus >= 0) & (taus < 1))):
        raise ValueError(f"tractive_ratios = {np.asarray(taus)} must be a 1-D array in [0, 1)")

    def point(tau, v):
        r = roots(_with_tau(system, tau), v)
        return -r.growth_rate, r.frequency_hz

    fn = jax.jit(jax.vmap(jax.vmap(point, in_axes=(None, 0)), in_axes=(0, None)))
    m, f = fn(taus, speeds)
    return StabilityMap(speeds=speeds, tractive_ratios=taus, margin=m, frequency_hz=f)
