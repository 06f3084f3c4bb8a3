"""Validation of the linear (frequency-domain) model by the time-domain simulator.

With a small ripple Delta cos(k x) the settled time histories are harmonic in the wheel position; the complex
harmonic X1 with X(x) ~ X0 + Re(X1 exp(i k x)) is extracted by least squares over a whole number of
wavelengths of the settled record ([`harmonic`][jaxcorr.timedomain.validate.harmonic]), which is the
convention of [`jaxcorr.coupling.response`][jaxcorr.coupling.response] (exp(+i omega t), x = V t, ripple Delta
exp(i k x)). The linear reference is that response with the steady contact law (`model.transient = False`) and
no dissipation lag (`model.lag = "none"`): what an instantaneous creep law linearises to.

Two differences are physical, not numerical: the linear model uses the stationary point receptance of the
infinite track, while the wheel moves (Doppler;
[`moving_receptance`][jaxcorr.timedomain.validate.moving_receptance] quantifies it); and on a discrete track
the wheel sees the receptance change along each bay (sleeper-passing modulation).
"""

import dataclasses
import math
from typing import Any, NamedTuple

import jax
import jax.numpy as jnp
import numpy as np

from .. import contact as fd_contact
from ..bogie import bogie_response
from ..coupling import response
from ..params import ContinuousTrack, ParameterError, Ripple
from ..receptances import receptance
from ..receptances.rail_continuous import foundation_stiffness
from . import patch_linear
from .integrate import make_plan, simulate
from .patch import FASTSIM_LAWS

QUANTITIES = (
    ("p1", "normal_force"),
    ("q1", "tangential_force"),
    ("omega1", "angular_speed"),
    ("w1", "dissipation"),
)


def steady_linear(system, amplitude, creep_law="carter"):
    """`system` with the steady contact law, no lag and ripple amplitude Delta (m): the linear model
    that the instantaneous time-domain contact linearises to; the model options it does not set (the
    friction law, the wheel rotation, the FASTSIM grid and pressure) are kept. creep_law `fastsim` or
    `transient_fastsim`: that `model.creep`; any other law: the Carter law."""
    creep = creep_law if creep_law in FASTSIM_LAWS else "carter"
    model = dataclasses.replace(system.model, lag="none", transient=False, creep=creep)
    return dataclasses.replace(system, model=model, ripple=Ripple(amplitude=amplitude))


def harmonic(x, y, wavelength, start):
    """Complex amplitude X1 of y(x) ~ y0 + Re(X1 exp(2 pi i x / wavelength)) by least squares over
    x >= start, trimmed to a whole number of wavelengths. x, y: 1-D arrays (m, any unit)."""
    x, y = np.asarray(x), np.asarray(y)
    keep = x >= start
    n_wave = math.floor((x[keep][-1] - x[keep][0]) / wavelength)
    if n_wave < 1:
        raise ValueError(
            f"the settled record ({x[keep][-1] - x[keep][0]:.3g} m) is shorter than one "
            f"wavelength ({wavelength:.3g} m)"
        )
    keep &= x < x[keep][0] + n_wave * wavelength
    k = 2 * np.pi / wavelength
    basis = np.column_stack([np.ones(keep.sum()), np.cos(k * x[keep]), np.sin(k * x[keep])])
    c = np.linalg.lstsq(basis, y[keep], rcond=None)[0]
    return c[1] - 1j * c[2]


class Validation(NamedTuple):
    """Agreement table: frequency_hz, wavelength (m) (n,); sim and linear: {"p1", "q1", "omega1", "w1"} ->
    complex (n,); magnitude_error = |sim|/|linear| - 1 and phase_error_deg = arg(sim/linear) (deg), same keys;
    doppler: |H_moving/H| - 1 and its phase (deg) on a continuous track, else None; plan: the Plan of the
    passes; moving: several wheels on a continuous track, sim / the moving-load bogie reference
    ([`moving_bogie_response`][jaxcorr.timedomain.validate.moving_bogie_response]), same keys, complex (n,
    n_wheels), else None; reference: what `linear` is; patch: for the FASTSIM laws, sim / the law linearised
    on the plan's own grid ([`patch_linear.response`][jaxcorr.timedomain.patch_linear.response]), same keys,
    complex (n,), else None; convected: with `model.rail_longitudinal = "surface"` (one wheel, scalar
    law), sim / the linear model with the convection of the rail's surface field by the moving load
    ([`convected_response`][jaxcorr.timedomain.validate.convected_response]), same keys, complex (n,), else
    None."""

    frequency_hz: Any
    wavelength: Any
    sim: Any
    linear: Any
    magnitude_error: Any
    phase_error_deg: Any
    doppler: Any
    plan: Any
    moving: Any = None
    reference: str = "coupling.response, steady law, no lag"
    patch: Any = None
    convected: Any = None


def static_elements(system, spec) -> int:
    """Elements of the FASTSIM grid `spec` along the static patch 2 a0 (nearest whole number)."""
    return round(2 * float(fd_contact.geometry(system).a0) / spec.dx)


def ripple_profiles(plan, wavelengths, amplitude):
    """Delta cos(2 pi x / lambda) at `plan.profile_positions()`: (len(wavelengths), 2 n + 1)."""
    x = plan.profile_positions()
    return amplitude * np.cos(2 * np.pi * x[None, :] / np.asarray(wavelengths)[:, None])


def validation_table(
    system,
    speed,
    frequencies_hz,
    amplitude=1e-7,
    window_time=0.04,
    margin=10.0,
    settle_time=0.1,
    wheel_offsets=(0.0,),
    **plan_options,
):
    """Simulate one pass per frequency (batched with vmap) with a ripple of `amplitude` (m) at wavelength V/f,
    and compare P1, Q1, Omega1, W1 with the steady linear model
    ([`Validation`][jaxcorr.timedomain.validate.Validation]). wheel_offsets: several wheels s_j behind the
    leading one (m): the reference is then [`jaxcorr.bogie.bogie_response`][jaxcorr.bogie.bogie_response], and
    every table entry has shape (n_freq, n_wheels), each wheel's harmonics in the leading wheel's time frame
    (x = V t), as the bogie model gives them. window_time: settled record used for the fit (s); margin (m) and
    settle_time (s): as in [`make_plan`][jaxcorr.timedomain.integrate.make_plan], larger by default than for a
    plain pass, because lightly damped tracks ring for long after the start and send waves back from the rail
    ends; plan_options: passed to make_plan.

    FASTSIM laws (`creep_law="fastsim"` or `"transient_fastsim"`, one wheel): the reference is
    [`jaxcorr.coupling.response`][jaxcorr.coupling.response] with that `model.creep`; `patch` holds the ratios
    to the law linearised on the plan's grid
    ([`patch_linear.response`][jaxcorr.timedomain.patch_linear.response]). Both domains use one grid: n x n
    elements on the static patch with n = `model.creep_grid` (`patch_elements` defaults to (n, n)); where the
    transient step rule needs more elements along (2 a0 / (V dt), even), the pass and the reference both take
    that number, n x n (the reference's `model.creep_grid` is then set to it). `transient_fastsim`: W1 is the
    harmonic of the friction work that each rail point received in its passage of the patch, V sum_j
    strip_work_j dy, at the rail point where it landed (`plan.strip_offset` behind the contact), which is what
    that `model.creep` calls W1 (the wear deposited at a fixed rail point, in watts).

    Example:

    ```python
    import dataclasses

    import jax
    import jaxcorr as jc

    jax.config.update("jax_enable_x64", True)  # the time-domain pass resolves a 0.1 um ripple in float64
    s = jc.load_preset("x2_uic60")
    system = dataclasses.replace(s, track=jc.timedomain.smeared(s.track))  # sleepers smeared
    v = jc.validation_table(system, 30.0, [300.0, 800.0], margin=5.0, settle_time=0.03)  # V (m/s), f (Hz)
    # |P1| over the linear model's, less 1 (-), and the phase error (deg): a few per cent and degrees here
    print(v.magnitude_error["p1"], v.phase_error_deg["p1"])
    ```
    """
    f = np.atleast_1d(np.asarray(frequencies_hz, dtype=float))
    if np.any(~np.isfinite(f) | (f <= 0)):
        raise ParameterError(
            f"frequencies_hz = {f[~np.isfinite(f) | (f <= 0)][:3]} (Hz) must be finite and > 0"
        )
    if not (np.isfinite(amplitude) and amplitude > 0):
        raise ParameterError(f"amplitude = {amplitude!r} (m) must be finite and > 0")
    speed = float(speed)
    if plan_options.get("creep_law") in FASTSIM_LAWS:
        n = int(system.model.creep_grid)
        plan_options.setdefault("patch_elements", (n, n))

    def plan_with(**options):
        return make_plan(
            system,
            speed,
            speed * (settle_time + window_time),
            margin=margin,
            settle_time=settle_time,
            wheel_offsets=wheel_offsets,
            **options,
        )

    plan = plan_with(**plan_options)
    if plan.patch is not None:
        # the frequency-domain law's grid is n x n elements on the static patch: the pass runs on the
        # same grid (the transient step rule may ask for more elements along: both then take that many)
        n = static_elements(system, plan.patch)
        if plan_options["patch_elements"] != (n, n):
            plan = plan_with(**{**plan_options, "patch_elements": (n, n)})
        system = dataclasses.replace(system, model=dataclasses.replace(system.model, creep_grid=n))
    wavelengths = speed / f
    profiles = ripple_profiles(plan, wavelengths, amplitude)
    recs = jax.vmap(lambda prof: simulate(system, plan, prof))(jnp.asarray(profiles))
    reference, own = Validation._field_defaults["reference"], None
    if plan.patch is not None:
        if plan.n_wheels > 1:
            raise ParameterError(f"creep_law = {plan.creep_law!r}: the validation is for one wheel")
        own = patch_linear.response(system, plan, wavelengths, amplitude)
    if plan.n_wheels == 1:
        lin = response(steady_linear(system, amplitude, plan.creep_law), speed, jnp.asarray(wavelengths))
        if own is not None:
            n = system.model.creep_grid
            reference = (
                f"coupling.response, model.creep = {plan.creep_law}, model.creep_grid = {n} "
                f"({n} x {n} elements in both), steady, no lag"
            )
    else:
        lin = bogie_response(
            steady_linear(system, amplitude), speed, jnp.asarray(wavelengths), plan.wheel_offsets
        )
    start = plan.x_start + plan.settle
    sim, ref, mag, phase = {}, {}, {}, {}
    for key, field in QUANTITIES:
        y, x = np.asarray(getattr(recs, field)), plan.positions()
        if key == "w1" and plan.creep_law == "transient_fastsim":
            # the friction work each rail point received in its passage, where it landed
            y, x = np.asarray(recs.strip_work).sum(-1) * plan.patch.dy * speed, x + plan.strip_offset
        sim[key] = np.array(
            [
                [harmonic(x, col, wavelengths[i], start) for col in np.atleast_2d(y[i].T)]
                for i in range(len(f))
            ]
        ).reshape(y.shape[:1] + y.shape[2:])
        ref[key] = np.asarray(getattr(lin, key))
        mag[key] = np.abs(sim[key]) / np.abs(ref[key]) - 1
        phase[key] = np.degrees(np.angle(sim[key] / ref[key]))
    doppler = None
    if isinstance(system.track, ContinuousTrack):
        h0 = np.asarray(receptance(system.track, 2 * np.pi * f))
        hv = moving_receptance(system.track, 2 * np.pi * f, speed)
        doppler = (np.abs(hv / h0) - 1, np.degrees(np.angle(hv / h0)))
    convected = None
    if system.model.rail_longitudinal == "surface" and plan.n_wheels == 1 and plan.patch is None:
        conv = convected_response(steady_linear(system, amplitude), speed, wavelengths)
        convected = {key: sim[key] / conv[key] for key in sim}
    moving = None
    if isinstance(system.track, ContinuousTrack) and plan.n_wheels > 1:
        mv = moving_bogie_response(steady_linear(system, amplitude), speed, wavelengths, plan.wheel_offsets)
        moving = {key: sim[key] / mv[key] for key in sim}
    own_ratio = None if own is None else {key: sim[key] / np.asarray(getattr(own, key)) for key in sim}
    return Validation(
        frequency_hz=f,
        wavelength=wavelengths,
        sim=sim,
        linear=ref,
        magnitude_error=mag,
        phase_error_deg=phase,
        doppler=doppler,
        plan=plan,
        moving=moving,
        reference=reference,
        patch=own_ratio,
        convected=convected,
    )


def _dynamic_stiffness(track, k, omega):
    """D(k, Omega) and numerator N(k, Omega) of the rail on its smeared foundation: w^ = N / D per unit force
    (the Fourier transforms behind
    [`jaxcorr.receptances.rail_continuous`][jaxcorr.receptances.rail_continuous]). Loss factors act with the
    sign of Omega (a real time signal)."""
    rail = track.rail
    sign = np.sign(omega)
    tr = dataclasses.replace(
        track,
        pad_loss_factor=track.pad_loss_factor * sign,
        ballast_loss_factor=track.ballast_loss_factor * sign,
    )
    kf = np.asarray(foundation_stiffness(tr, omega))
    eta = rail.loss_factor * sign
    ej = rail.youngs_modulus * rail.second_moment * (1 + 1j * eta)
    m = rail.mass_per_length
    if track.beam == "euler":
        return ej * k**4 + kf - m * omega**2, 1.0
    shear = rail.youngs_modulus / (2 * (1 + rail.poisson_ratio)) * (1 + 1j * eta)
    kga = rail.shear_coefficient * shear * rail.area
    rho_j = m * rail.second_moment / rail.area
    w2 = omega**2
    d = kga * ej * k**4 + (-kga * rho_j * w2 + (kf - m * w2) * ej) * k**2 + (kf - m * w2) * (kga - rho_j * w2)
    return d, ej * k**2 + kga - rho_j * w2


def moving_receptance(track, omega, speed, k_max=400.0, n=400_001, distance=0.0):
    """Receptance seen by a harmonic load exp(i omega t) moving at `speed` (m/s) along the infinite
    continuously supported rail, H_V(omega) = (1/2 pi) int N/D(k, omega - k V) dk (m/N, complex).

    distance d (m): the transfer receptance to a point moving with the load d behind it (d < 0: ahead),
    (1/2 pi) int N/D(k, omega - k V) exp(-i k d) dk; unlike the point receptance it changes to first
    order in V (waves run to a trailing wheel against the motion, to a leading one with it), which
    the stationary cross-receptances of [`jaxcorr.bogie`][jaxcorr.bogie] leave out.

    At V = 0 it is [`jaxcorr.receptances.receptance`][jaxcorr.receptances.receptance] (tested). Trapezoid rule
    on |k| <= k_max (rad/m) with n points (the integrand's peaks have a width of the decay rate, > 0.1 rad/m
    on a damped track) and the analytic k^-4 (Euler) or k^-2 (Timoshenko) tail beyond. Concrete NumPy, not
    jitted.
    """
    if not isinstance(track, ContinuousTrack):
        raise ParameterError("moving_receptance needs a continuous track")
    k = np.linspace(-k_max, k_max, n)
    out = []
    for w in np.atleast_1d(np.asarray(omega, dtype=float)):
        d, num = _dynamic_stiffness(track, k, w - k * speed)
        val = np.trapezoid(num / d * np.exp(-1j * k * distance), k) / (2 * np.pi)
        if distance != 0:
            out.append(val)  # the tail beyond k_max oscillates away, O(1 / (k_max^4 d))
            continue
        rail = track.rail
        if track.beam == "euler":
            tail = 2 / (3 * rail.youngs_modulus * rail.second_moment * k_max**3)
        else:
            shear = rail.youngs_modulus / (2 * (1 + rail.poisson_ratio))
            tail = 2 / (rail.shear_coefficient * shear * rail.area * k_max)
        out.append(val + tail / (2 * np.pi))
    return np.array(out)


class Nonlinearity(NamedTuple):
    """Departure from linearity at one wavelength, per ripple amplitude (n,): amplitude (m), p1_ratio
    = P1_sim / P1_linear (complex), contact_loss = fraction of the settled record with P = 0, p_min and
    p_max (N), mean_shift = mean(P) - P0 (N), w1_ratio = W1_sim / W1_linear (complex)."""

    amplitude: Any
    p1_ratio: Any
    contact_loss: Any
    p_min: Any
    p_max: Any
    mean_shift: Any
    w1_ratio: Any


def nonlinearity(system, speed, wavelength, amplitudes, window_time=0.04, **plan_options):
    """Passes at growing ripple amplitudes (m) at one wavelength (m): how far the first harmonics depart
    from the linear model, and how much of the time the wheel leaves the rail
    ([`Nonlinearity`][jaxcorr.timedomain.validate.Nonlinearity])."""
    amplitudes = np.atleast_1d(np.asarray(amplitudes, dtype=float))
    settle = plan_options.pop("settle_time", 0.03)
    plan = make_plan(system, speed, speed * (settle + window_time), settle_time=settle, **plan_options)
    x = plan.profile_positions()
    profiles = amplitudes[:, None] * np.cos(2 * np.pi * x[None, :] / wavelength)
    recs = jax.vmap(lambda prof: simulate(system, plan, prof))(jnp.asarray(profiles))
    start = plan.x_start + plan.settle
    pos = plan.positions()
    settled = pos >= start
    p = np.asarray(recs.normal_force)
    w = np.asarray(recs.dissipation)
    lin = response(steady_linear(system, 1.0), speed, wavelength)
    p1 = np.array([harmonic(pos, p[i], wavelength, start) for i in range(len(amplitudes))])
    w1 = np.array([harmonic(pos, w[i], wavelength, start) for i in range(len(amplitudes))])
    p0 = float(system.contact.normal_load)
    return Nonlinearity(
        amplitude=amplitudes,
        p1_ratio=p1 / (complex(lin.p1) * amplitudes),
        contact_loss=np.mean(p[:, settled] <= 0, axis=1),
        p_min=p[:, settled].min(1),
        p_max=p[:, settled].max(1),
        mean_shift=p[:, settled].mean(1) - p0,
        w1_ratio=w1 / (complex(lin.w1) * amplitudes),
    )


def contact_loss_amplitude(system, speed, wavelength):
    """The ripple amplitude (m) at which the linear model's |P1| reaches P0: above it the linear model
    predicts a negative contact force, i.e. the wheel must leave the rail."""
    lin = response(steady_linear(system, 1.0), speed, wavelength)
    return float(system.contact.normal_load) / abs(complex(lin.p1))


def convected_response(system, speed, wavelength, step=1e-4, relative=1e-4):
    """The one-wheel linear response (p1, q1, omega1, w1: complex (n,)) of `system` (with
    `model.rail_longitudinal = "surface"`) to first order in the load's speed V (m/s) in the rail's surface
    field. A load P e^{i omega t} moving at V on a uniform rail carries the field H_V(ξ) = H(ξ) + i V ∂²H/∂ξ∂omega
    (ξ = x - V t: the expansion of [`moving_receptance`][jaxcorr.timedomain.validate.moving_receptance]), and
    the rail's material under the load moves at (∂_t - V ∂_ξ) (H_V e^{i omega t}), so the surface slip per unit
    load is i omega H - V ∂/∂ξ ∂/∂omega (omega H). The vertical point receptance is even in ξ and keeps no
    first-order term (the normal contact sees a displacement, not a velocity); H_lv is odd (zero on the load)
    but its slope is not: the rail's rotation under the moving wheel slips the surface, a term first order in
    V that the stationary receptances of [`jaxcorr.coupling.response`][jaxcorr.coupling.response] leave out.
    Here the longitudinal rows of the 2 x 2 surface receptance become H_l. + (V / (i omega)) ∂/∂x_force
    ∂/∂omega (omega H_l.), by central differences (`step` in m, `relative` in omega). `system` as for
    [`jaxcorr.coupling.response`][jaxcorr.coupling.response] (use
    [`steady_linear`][jaxcorr.timedomain.validate.steady_linear] for the time domain's reference). Concrete
    NumPy."""
    from ..coupling import _each, linearised, solve_wheels
    from ..params import DiscreteTrack
    from ..receptances.surface import surface_matrix

    lam = np.atleast_1d(np.asarray(wavelength, dtype=float))
    x = linearised(system, jnp.asarray(speed), jnp.asarray(lam))
    omega = np.asarray(x.omega)
    x0 = float(system.track.position) if isinstance(system.track, DiscreteTrack) else 0.0

    def omega_h(factor, d):
        w = omega * factor
        return w[:, None, None] * np.asarray(surface_matrix(system.track, w, x0, x0 + d))

    slope = [(omega_h(f, step) - omega_h(f, -step)) / (2 * step) for f in (1 + relative, 1 - relative)]
    convection = (slope[0] - slope[1]) / (2 * relative * omega[:, None, None])
    h = np.array(surface_matrix(system.track, omega, x0, x0))
    h[..., 1, :] += speed / (1j * omega[:, None]) * convection[..., 1, :]
    r = solve_wheels(system, x, jnp.asarray(h), _each(system.ripple.amplitude))
    return {key: np.asarray(getattr(r, key))[..., 0] for key in ("p1", "q1", "omega1", "w1")}


def smeared(track):
    """The continuous (smeared) equivalent of a discrete track: the same per-support values, divided by
    the spacing along the rail; other tracks are returned unchanged."""
    from ..params import DiscreteTrack

    if not isinstance(track, DiscreteTrack):
        return track
    fields = {f.name: getattr(track, f.name) for f in dataclasses.fields(ContinuousTrack)}
    return ContinuousTrack(**fields)


def moving_bogie_response(system, speed, wavelength, spacings):
    """[`jaxcorr.bogie.bogie_response`][jaxcorr.bogie.bogie_response] (p1, q1, omega1, w1: complex
    (n_wavelength, n_wheels)) with the receptances between the contacts of the moving loads
    ([`moving_receptance`][jaxcorr.timedomain.validate.moving_receptance], continuous track) in place of the
    stationary ones: the linear reference that keeps the convection of the track's response by V, to separate
    that physical difference from the numerics. Concrete NumPy."""
    from ..bogie import check_spacings
    from ..contact import geometry
    from ..coupling import transfer
    from ..receptances import wheel_receptance

    s = np.asarray(check_spacings(spacings))
    lam = np.atleast_1d(np.asarray(wavelength, dtype=float))
    t = transfer(system, jnp.asarray(speed), jnp.asarray(lam))
    omega = np.asarray(t.omega)
    h = np.stack(
        [[moving_receptance(system.track, omega, speed, distance=sj - sl) for sl in s] for sj in s], -1
    ).transpose(1, 2, 0)  # (n_wavelength, j, l)
    k_hertz = float(geometry(system).k_hertz)
    h_own = np.asarray(wheel_receptance(system.wheel, omega)) + 1 / k_hertz
    a = h + np.eye(s.size) * h_own[:, None, None]
    phase = np.exp(-2j * np.pi * s[None, :] / lam[:, None])
    p1 = float(system.ripple.amplitude) * np.linalg.solve(a, phase[..., None])[..., 0]
    return {
        "p1": p1,
        "q1": np.asarray(t.q1)[:, None] * p1,
        "omega1": np.asarray(t.omega1)[:, None] * p1,
        "w1": np.asarray(t.w1)[:, None] * p1,
    }
