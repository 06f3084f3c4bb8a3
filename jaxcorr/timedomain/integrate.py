"""Fixed-step time integration of the wheel–track model in `lax.scan`.

Scheme: classical fourth-order Runge–Kutta on the first-order system (rail modes, sleepers, wheel, suspension,
wheel rotation, optionally the lagged creep force). Step rule
([`make_plan`][jaxcorr.timedomain.integrate.make_plan]):

    dt = min(1 / (10 f_max), 2.5 / r_max)

ten steps per period of the highest frequency to resolve, f_max (5 kHz by default; RK4's phase error
there is (2 pi / 10)^5 / 120 = 8e-4 rad per step and far smaller below), and inside RK4's stability
region (|lambda| dt < 2.5, which it contains on and left of the imaginary axis) for the fastest rate
r_max of the model linearised about the static state: the largest natural frequency of track + wheel +
Hertz spring, the largest damping rate, the wheel-rotation rate R |dQ/dOmega| / I_w and the creep lag
rate V / l. The rail keeps the modes up to 2 f_max plus the static correction of the rest
([`track.residual_compliance`][jaxcorr.timedomain.track.residual_compliance]).

Several wheels (`wheel_offsets`, the distances s_j of each wheel behind the leading one, as in
[`jaxcorr.bogie`][jaxcorr.bogie]): wheel j runs at x(t) - s_j with its own vertical (and sprung-mass) and
rotational DOFs, static load, torque and Hertz contact; the rail feels the sum of the contact forces through
the mode shapes at each contact point. Each contact keeps its own residual compliance; the static compliance
of the left-out modes between two contacts is neglected, which keeps each contact's Newton solve scalar
(measured on the BR validation track, modes to 10 kHz: 2.6e-3, 1.7e-3 and 5.6e-4 of the contact
compliance 1/k_H at 0.3, 1.0 and 2.9 m). With one wheel, (0.0,), the one-wheel code path runs unchanged
(scalar wheel states and records).

The FASTSIM creep laws ([`patch`][jaxcorr.timedomain.patch]) evaluate the contact patch at every RK4 stage;
the traction map of `transient_fastsim` is carried beside the RK4 state and marched once per step, one element
per step (dx = V dt), its later stages interpolating the material's motion through the element
([`patch.stage_force`][jaxcorr.timedomain.patch.stage_force]).

The scan runs in chunks, each under `jax.checkpoint`: reverse-mode gradients through a pass store one
state per chunk and recompute inside a chunk, so memory grows as sqrt(steps), not steps.
"""

import dataclasses
import functools
import math
from typing import Any, NamedTuple

import jax
import jax.numpy as jnp
import numpy as np
from jax import lax
from jax.flatten_util import ravel_pytree

from .. import contact as fd_contact
from .. import friction, stability
from .._checks import check_finite, check_nonnegative
from ..bogie import check_spacings
from ..params import DiscreteTrack, ParameterError, ParameterTypeError, System, validate
from . import contact, patch, wheels
from . import rail_surface as surf
from . import track as trk

STEPS_PER_PERIOD = 10
STABILITY = 2.5


@dataclasses.dataclass(frozen=True)
class Plan:
    """Static description of a pass (hashable; concrete floats and ints, SI). Not a pytree: it is the
    static argument of the compiled pass (hashed into the compilation cache, never traced).

    speed: V (m/s); dt: time step (s); n_steps: steps (a multiple of chunk); chunk: steps per checkpointed
    chunk; length: rail length L (m); x_start: wheel position at t = 0 (m); n_modes: rail modes;
    settle: distance excluded from wear and harmonics at the start of the pass (m); suspension: whether
    the wheel has a sprung mass; creep_law: one of `contact.CREEP_LAWS`; kalker_c11: C11 of the
    Johnson–Vermeulen law (None: the frequency-domain C00); relaxation_length: l of the first-order creep
    transient (m; None: instantaneous, the steady law); f_max_hz: resolved frequency (Hz); n_supports:
    sleepers of a discrete track (None for a continuous one); wheel_offsets: s_j (m), the distance of
    each wheel behind the leading one, (0.0,) for one wheel; patch: the FASTSIM grid of the laws
    `fastsim` and `transient_fastsim` ([`patch.PatchSpec`][jaxcorr.timedomain.patch.PatchSpec]; None for the
    scalar laws). `x_start` and [`positions`][jaxcorr.timedomain.integrate.Plan.positions] are the leading
    wheel's; wheel j is at x - s_j. torsion: whether the wheel turns on an elastic axle (`model.wheel_rotation
    = "torsion"`); drive: whether that axle's drive has a finite inertia. rail_longitudinal: the
    `model.rail_longitudinal` the plan was made for (`surface`: the rail's axial modes, the head term and a
    residual surface coordinate per contact, [`rail_surface`][jaxcorr.timedomain.rail_surface]).
    """

    speed: float
    dt: float
    n_steps: int
    chunk: int
    length: float
    x_start: float
    n_modes: int
    settle: float
    suspension: bool
    creep_law: str = "carter"
    kalker_c11: Any = None
    relaxation_length: Any = None
    f_max_hz: float = 5000.0
    n_supports: Any = None
    wheel_offsets: tuple = (0.0,)
    patch: Any = None
    torsion: bool = False
    drive: bool = False
    rail_longitudinal: str = "rigid"

    @property
    def n_wheels(self):
        """Number of wheels."""
        return len(self.wheel_offsets)

    @property
    def profile_lead(self):
        """Profile samples before the leading wheel's start: ceil(2 s_max / (V dt)) (0 for one wheel)."""
        return math.ceil(2 * self.wheel_offsets[-1] / self.step_length - 1e-9)

    @property
    def strip_offset(self):
        """Where the record's strip_work lands, behind the contact point (m): 0 for `fastsim` (the
        passage of the patch in the step's state, put at the contact point as the scalar wear), the
        grid's last column grid.x[-1] < 0 for `transient_fastsim` (the rail point leaving the grid)."""
        if self.creep_law != "transient_fastsim":
            return 0.0
        return float(self.patch.grid().x[-1])

    @property
    def step_length(self):
        """Distance travelled per step, V dt (m)."""
        return self.speed * self.dt

    def positions(self):
        """Wheel positions at the recorded steps, x_start + k V dt, k = 0..n_steps-1 (m)."""
        return self.x_start + self.step_length * np.arange(self.n_steps)

    def wheel_positions(self):
        """Positions of every wheel at the recorded steps (m): (n_steps,) for one wheel, else
        (n_steps, n_wheels), x - s_j."""
        x = self.positions()
        return x if self.n_wheels == 1 else x[:, None] - np.asarray(self.wheel_offsets)[None, :]

    def profile_positions(self):
        """Where a rail profile is sampled (m, rail coordinates): every half step, 2 n_steps + 1 points from
        the leading wheel's start for one wheel; for several,
        [`profile_lead`][jaxcorr.timedomain.integrate.Plan.profile_lead] more before it, so that the grid
        covers the last wheel (each wheel reads it by linear interpolation, exact when s_j is a multiple of V
        dt / 2)."""
        first = -self.profile_lead
        return self.x_start + 0.5 * self.step_length * np.arange(first, 2 * self.n_steps + 1)


class State(NamedTuple):
    """Integrator state: rail modal w, wd (N,); Timoshenko psi, psid (N,) or (0,); sleepers z, zd
    (n_pts,) or (0,); wheel zw, zwd; sprung mass zb, zbd ((0,) without suspension); wheel angular speed
    om (rad/s); lagged creep force q (N); traction: the traction map of `transient_fastsim` at the
    previous step ([`patch.Traction`][jaxcorr.timedomain.patch.Traction], with a leading wheel axis for
    several wheels; None for the other laws); with the axle torsion model, the twist between the wheel and the
    drive (rad) and the drive's angular speed om_drive (rad/s), else (0,). With `model.rail_longitudinal =
    "surface"`: the rail's axial modal u, ud (N,) and each contact's residual surface coordinate ur, urd
    (m, m/s; [`rail_surface`][jaxcorr.timedomain.rail_surface]), else None. The wheel states are scalars ((1,)
    for zb, zbd) for one wheel, (n_wheels,) for several."""

    w: Any
    wd: Any
    psi: Any
    psid: Any
    z: Any
    zd: Any
    zw: Any
    zwd: Any
    zb: Any
    zbd: Any
    om: Any
    q: Any
    traction: Any = None
    twist: Any = None
    om_drive: Any = None
    u: Any = None
    ud: Any = None
    ur: Any = None
    urd: Any = None


class Record(NamedTuple):
    """Per-step time histories (n_steps,), SI: position x (m), normal_force P (N), tangential_force Q (N),
    creepage eps (-), angular_speed Omega (rad/s), dissipation W = V eps Q (W), wheel_displacement (m, down),
    rail_displacement at the contact (m, down). The FASTSIM laws record the frictional power of the patch as
    the dissipation (-> V eps Q at zero lateral creepage and spin) and strip_work: the frictional energy per
    unit rail area on each strip (J/m^2, (n_steps, ny), strips at `plan.patch.strip_positions()`; None for the
    scalar laws), at the rail point x + plan.strip_offset: for `fastsim` one passage of the patch in the state
    of the step, for `transient_fastsim` what the rail point leaving the grid received in its passage. With
    several wheels every field but x has shape (n_steps, n_wheels) (strip_work (n_steps, n_wheels, ny)); x
    stays the leading wheel's position."""

    x: Any
    normal_force: Any
    tangential_force: Any
    creepage: Any
    angular_speed: Any
    dissipation: Any
    wheel_displacement: Any
    rail_displacement: Any
    strip_work: Any = None


def check_system(system):
    """ParameterError unless the time-domain model can run `system` (concrete values)."""
    if not isinstance(system, System):
        raise ParameterTypeError(f"system = {system!r} is not a jaxcorr.System")
    validate(system)
    trk.check_track(system.track)
    wheel = system.wheel
    if np.size(wheel.modal_frequencies_hz):
        raise ParameterError(
            "wheel.modal_frequencies_hz: flexible wheel modes are not in the "
            "time-domain model; leave them empty"
        )
    if not float(wheel.inertia) > 0:
        raise ParameterError(
            f"wheel.inertia = {float(wheel.inertia):g}: the time-domain model needs "
            "I_w > 0 (kg m^2; inf = constant creepage)"
        )
    if float(wheel.sprung_mass) > 0 and not float(wheel.suspension_stiffness) > 0:
        raise ParameterError("wheel.suspension_stiffness must be > 0 (N/m) with a sprung mass")
    if system.model.rail_longitudinal not in ("rigid", "surface"):
        raise ParameterError(
            f"model.rail_longitudinal = {system.model.rail_longitudinal!r}: the time-domain modal rail has "
            "'rigid' and 'surface' (the section rotation and the rail's axial modes); 'rotation' (the axial "
            "motion held at zero) is a linear-model option only"
        )
    value = float(system.track.pad_longitudinal_loss_factor)
    if system.model.rail_longitudinal == "surface" and value != 0:
        raise ParameterError(
            f"track.pad_longitudinal_loss_factor = {value:g}: hysteretic damping has no causal time-domain "
            "form; give a viscous damping (track.pad_longitudinal_damping)"
        )


def _linear_rate(system, tm, length, x, speed, suspension, q_omega=None):
    """Largest |eigenvalue| bound of the model linearised about the static state (1/s), for the step
    rule. x: the wheel position(s) (m), a float or a sequence (one per wheel); q_omega: dQ/dOmega of the
    creep law (N s/rad; default the Carter law's, eq 17)."""
    mass, stiff, damp = (np.asarray(a) for a in trk.dense_matrices(tm))
    n, d = tm.k.shape[0], mass.shape[0]
    wheel = system.wheel
    xs = np.atleast_1d(np.asarray(x, dtype=float))
    extra = 2 if suspension else 1
    surface = tm.ka is not None  # then one residual surface coordinate per wheel, after the wheels
    size = d + (extra + surface) * xs.size
    big_m = np.concatenate(
        [mass] + [[float(wheel.mass)] + [float(wheel.sprung_mass)] * (extra - 1)] * xs.size
    )
    if q_omega is None and (surface or not math.isinf(float(wheel.inertia))):
        q_omega = float(friction.steady_coefficients(system, speed).q_omega)
    big_k = np.zeros((size, size))
    big_c = np.zeros_like(big_k)
    big_k[:d, :d], big_c[:d, :d] = stiff, damp
    if surface:
        omega_r = surf.residual_frequency(system.track, length, n, xp=np)
        k = np.asarray(tm.k)
        g_t = np.array(
            [
                float(surf.tangential_residual(system.track, tm, length, xj, np.sin(k * xj), np.cos(k * xj)))
                for xj in xs
            ]
        )
        big_m = np.concatenate([big_m, 1 / (g_t * omega_r**2)])
        big_k[size - xs.size :, size - xs.size :] = np.diag(1 / g_t)
    for j, xj in enumerate(xs):
        dw = d + extra * j
        phi = np.zeros(size)
        phi[:n] = np.asarray(trk.mode_shapes(tm, xj))
        phi[dw] = -1.0
        big_k += float(fd_contact.geometry(system).k_hertz) * np.outer(phi, phi)
        if suspension:
            e = np.zeros(size)
            e[dw], e[dw + 1] = 1.0, -1.0
            big_k += float(wheel.suspension_stiffness) * np.outer(e, e)
            big_c += float(wheel.suspension_damping) * np.outer(e, e)
        if surface:  # the creep law damps the surface's slip u_s' = (modal + residual)'
            lon = np.zeros(size)
            lon[:d] = np.asarray(surf.surface_shapes(tm, xj)[1])
            lon[size - xs.size + j] = 1.0
            big_c += abs(q_omega) / float(wheel.radius) * np.outer(lon, lon)
    s = 1 / np.sqrt(big_m)
    omega_max = math.sqrt(max(np.linalg.eigvalsh(s[:, None] * big_k * s[None, :]).max(), 0.0))
    damp_max = max(np.linalg.eigvalsh(s[:, None] * big_c * s[None, :]).max(), 0.0)
    rates = [omega_max, damp_max]
    if not math.isinf(float(wheel.inertia)):
        rates.append(abs(q_omega) * float(wheel.radius) / float(wheel.inertia))
        k_t, c_t = float(wheel.axle_torsional_stiffness), float(wheel.axle_torsional_damping)
        if system.model.wheel_rotation == "torsion":
            rates += [math.sqrt(k_t / float(wheel.inertia)), c_t / float(wheel.inertia)]
    return max(rates)


def make_plan(
    system,
    speed,
    travel,
    margin=None,
    f_max_hz=5000.0,
    settle_time=0.03,
    creep_law="carter",
    kalker_c11=None,
    relaxation_length=None,
    chunk=None,
    wheel_offsets=(0.0,),
    patch_elements=patch.DEFAULT_ELEMENTS,
    patch_cover=patch.DEFAULT_COVER,
):
    """Plan a pass of the wheel(s) over `travel` metres at `speed` V (m/s), checking every input.

    margin: rail beyond the travel at each end (m; default max(5 m, 8 sleeper spacings), so that waves
    sent out by the wheel come back attenuated by twice the margin times the track decay rate: 30 dB at
    3 dB/m); the rail length is travel + 2 margin (a whole number of bays for a discrete track, the wheel
    starting at `track.position` in its bay). settle_time: the start of the pass excluded from wear and
    harmonics (s). wheel_offsets: s_j (m), each wheel's distance behind the leading one (s_0 = 0,
    increasing); the rail then extends the margin behind the last wheel, which starts at x_start - s_max
    (on a discrete track, each wheel at position - s_j in its bay, as in [`jaxcorr.bogie`][jaxcorr.bogie]).
    See the module docstring for the step rule.

    FASTSIM laws ([`patch`][jaxcorr.timedomain.patch]): patch_elements (nx, ny) elements along and across the
    static patch 2 a0 x 2 b0, patch_cover the largest normal load covered by the grid (multiples of P0; beyond
    it the patch is cut at the grid's edge); both even, so that the element edges fall on the ends and the
    centre of the static patch, as on the frequency-domain grid of `model.creep_grid`.
    `transient_fastsim` moves the material one element per step, dx = V dt: the step is shortened
    where needed so that 2 a0 / (V dt) is an even whole number, at least nx.

    Example:

    ```python
    import jaxcorr as jc

    system = jc.load_preset("x2_uic60")  # a discrete track: the time domain takes discrete or continuous
    plan = jc.make_plan(system, 30.0, 0.5)  # 0.5 m of travel at 30 m/s
    print(plan.n_steps, plan.dt)  # time steps, step (s)
    ```
    """
    check_system(system)
    try:
        wheel_offsets = check_spacings(wheel_offsets, "wheel_offsets")
    except ValueError as err:
        raise ParameterError(str(err)) from None
    s_max = wheel_offsets[-1]
    check_nonnegative("settle_time", settle_time, "s")
    speed, travel = float(speed), float(travel)
    for name, value in (("speed", speed), ("travel", travel), ("f_max_hz", f_max_hz)):
        if not (math.isfinite(value) and value > 0):
            raise ParameterError(f"{name} = {value:g} must be finite and > 0")
    if creep_law not in contact.CREEP_LAWS:
        raise ParameterError(f"creep_law = {creep_law!r} is not one of {', '.join(contact.CREEP_LAWS)}")
    if relaxation_length is not None and not float(relaxation_length) > 0:
        raise ParameterError(f"relaxation_length = {relaxation_length} must be > 0 (m) or None")
    fast = creep_law in patch.FASTSIM_LAWS
    if fast:
        _check_patch_options(creep_law, relaxation_length, patch_elements, patch_cover)
        if system.model.friction_law != "constant":
            raise ParameterError(
                f"model.friction_law = {system.model.friction_law!r} needs a scalar creep law "
                f"(creep_law = {creep_law!r}); the valid friction law with the FASTSIM laws is 'constant'"
            )
    track = system.track
    spacing = float(track.spacing)
    margin = max(5.0, 8 * spacing) if margin is None else float(margin)
    if not margin > 0:
        raise ParameterError(f"margin = {margin:g} must be > 0 (m)")
    if isinstance(track, DiscreteTrack):
        first = math.ceil((margin + s_max) / spacing - 0.5)
        x_start = (first + 0.5) * spacing + float(track.position)
        n_bays = math.ceil((x_start + travel + margin) / spacing)
        length = n_bays * spacing
        n_supports = n_bays
    else:
        x_start, length, n_supports = margin + s_max, travel + 2 * margin + s_max, None
    n_modes = trk.n_modes_for(track, length, 2 * f_max_hz)
    surface = system.model.rail_longitudinal == "surface"
    tm = trk.modal_track(track, length, n_modes, longitudinal=surface)
    suspension = float(system.wheel.sprung_mass) > 0
    try:
        torsion = stability.torsion(system)
    except ValueError as err:
        raise ParameterError(str(err)) from None
    q_omega = _fastsim_q_omega(system, speed, patch_elements, patch_cover) if fast else None
    rate = _linear_rate(system, tm, length, x_start - np.asarray(wheel_offsets), speed, suspension, q_omega)
    if relaxation_length is not None:
        rate = max(rate, speed / float(relaxation_length))
    dt = min(1 / (STEPS_PER_PERIOD * f_max_hz), STABILITY / rate)
    spec = None
    if fast:
        if creep_law == "transient_fastsim":
            two_a = 2 * float(fd_contact.geometry(system).a0)
            # an even number of elements on the static patch 2 a0, so that the element edges fall on
            # its ends and centre, as on the grid of the frequency-domain law (model.creep_grid)
            n_along = max(math.ceil(two_a / (speed * dt) - 1e-9), patch_elements[0])
            dt = two_a / (speed * (n_along + n_along % 2))
        spec = patch.patch_spec(system, creep_law, speed * dt, patch_elements, patch_cover)
        if spec.nx * spec.ny > patch.MAX_ELEMENTS:
            raise ParameterError(
                f"the FASTSIM grid would have {spec.nx} x {spec.ny} elements (more than "
                f"{patch.MAX_ELEMENTS}): reduce patch_elements or patch_cover, or raise the speed"
            )
    n_steps = math.ceil(travel / (speed * dt))
    chunk = chunk or max(16, int(math.sqrt(n_steps)))
    n_steps = chunk * math.ceil(n_steps / chunk)
    if n_steps > 5_000_000:
        raise ParameterError(
            f"the pass needs {n_steps} steps of {dt:.3g} s: reduce travel or f_max_hz, "
            "or raise wheel.inertia (a very light wheel needs tiny steps)"
        )
    return Plan(
        speed=speed,
        dt=dt,
        n_steps=n_steps,
        chunk=chunk,
        length=length,
        x_start=x_start,
        n_modes=n_modes,
        settle=min(settle_time * speed, travel / 2),
        suspension=suspension,
        creep_law=creep_law,
        kalker_c11=None if kalker_c11 is None else float(kalker_c11),
        relaxation_length=None if relaxation_length is None else float(relaxation_length),
        f_max_hz=float(f_max_hz),
        n_supports=n_supports,
        wheel_offsets=wheel_offsets,
        patch=spec,
        torsion=torsion,
        drive=not math.isinf(float(system.wheel.drive_inertia)),
        rail_longitudinal=system.model.rail_longitudinal,
    )


def _check_patch_options(creep_law, relaxation_length, elements, cover):
    if relaxation_length is not None:
        raise ParameterError(
            f"relaxation_length = {relaxation_length}: the creep law {creep_law!r} has no first-order lag "
            "(give None; transient_fastsim carries the contact's own memory)"
        )
    ok = isinstance(elements, tuple | list) and len(elements) == 2
    if not ok or not all(isinstance(n, int | np.integer) and 2 <= n <= 200 and n % 2 == 0 for n in elements):
        raise ParameterError(
            f"patch_elements = {elements!r} must be two even integers (nx, ny) in [2, 200] (element edges "
            "on the ends and the centre of the static patch)"
        )
    if not (math.isfinite(float(cover)) and float(cover) >= 1):
        raise ParameterError(f"patch_cover = {cover!r} must be >= 1 (the largest load covered, / P0)")


def _fastsim_q_omega(system, speed, elements, cover):
    """dQ/dOmega (N s/rad) of steady FASTSIM at the mean creepage, for the step rule (concrete)."""
    spec = patch.patch_spec(system, "fastsim", 0.0, elements, cover)
    _, slope = patch.rotation_slope(
        spec, speed, patch.patch_constants(system), wheels.mean_tangential_force(system)
    )
    return -float(slope) * float(system.wheel.radius) / speed


def _split(tm, vec):
    """(w, psi, z) of the dense coordinates (and u, the axial modes, as a fourth with `longitudinal`)."""
    n, p = tm.k.shape[0], trk.n_points(tm)
    empty = jnp.zeros(0, vec.dtype)
    w = vec[:n]
    psi = vec[n : 2 * n] if tm.m_psi is not None else empty
    end = vec.shape[0] - (0 if tm.ka is None else n)
    z = vec[end - p : end] if tm.ms is not None else empty
    return (w, psi, z) if tm.ka is None else (w, psi, z, vec[end:])


def _start_positions(plan):
    """Wheel positions at t = 0: x_start (one wheel) or x_start - s_j (n_wheels,)."""
    if plan.n_wheels == 1:
        return plan.x_start
    return jnp.asarray(plan.x_start - np.asarray(plan.wheel_offsets))


def initial_state(system, plan, profile):
    """Static equilibrium under P0 at each wheel's start, the wheels rolling at the mean creepage eps0 (of the
    plan's creep law: for the FASTSIM laws the xi0 of
    [`patch.mean_creepage`][jaxcorr.timedomain.patch.mean_creepage] on the plan's grid, with
    `transient_fastsim`'s traction map the steady one there). profile: as for
    [`simulate`][jaxcorr.timedomain.integrate.simulate] (at `plan.profile_positions()`)."""
    return _initial_state(system, plan, _wheel_profiles(plan, profile)[0])


def _initial_state(system, plan, r0):
    """[`initial_state`][jaxcorr.timedomain.integrate.initial_state] from the profile height(s) r0 (m) under
    the wheel(s) at t = 0."""
    tm = _modal(system, plan)
    p0 = system.contact.normal_load
    x0 = _start_positions(plan)
    ones = 1.0 if plan.n_wheels == 1 else jnp.ones(plan.n_wheels)
    q0 = wheels.mean_tangential_force(system, plan.speed) * ones
    axial = {}
    if tm.ka is None:
        w, psi, z = _split(tm, trk.static_deflection(tm, p0, x0))
    else:  # the static tangential force Q0 at the surface too
        w, psi, z, u = _split(tm, surf.static_state(tm, p0, q0, x0))
        kx = jnp.asarray(x0)[..., None] * tm.k
        g_t = surf.tangential_residual(system.track, tm, plan.length, x0, jnp.sin(kx), jnp.cos(kx))
        axial = dict(u=u, ud=jnp.zeros_like(u), ur=g_t * q0, urd=jnp.zeros_like(g_t * q0))
    phi = trk.mode_shapes(tm, x0)
    g = trk.residual_compliance(system.track, tm, plan.length, x0, phi)
    _, delta0 = contact.hertz_constant(system)
    zw = phi @ w + g * p0 + delta0 - r0
    if plan.suspension:
        zb = zw + p0 / system.wheel.suspension_stiffness
        zb = zb[None] if plan.n_wheels == 1 else zb
    else:
        zb = jnp.zeros(0)
    om = fd_contact.steady_angular_speed(system, plan.speed) * ones
    traction = None
    if plan.patch is not None:
        c, grid = patch.patch_constants(system), plan.patch.grid()
        xi0 = patch.mean_creepage(c, grid, wheels.mean_tangential_force(system))
        om = plan.speed * (1 - xi0) / system.wheel.radius * ones
        if plan.creep_law == "transient_fastsim":
            traction = patch.steady_map(c, grid, p0, xi0, plan.speed)[1]
            if plan.n_wheels > 1:
                traction = jax.tree_util.tree_map(
                    lambda a: jnp.broadcast_to(a, (plan.n_wheels,) + jnp.shape(a)), traction
                )
    if plan.torsion:
        twist, om_drive = q0 * system.wheel.radius / system.wheel.axle_torsional_stiffness, om
    else:
        twist = om_drive = jnp.zeros(0)
    return State(
        w=w,
        wd=jnp.zeros_like(w),
        psi=psi,
        psid=jnp.zeros_like(psi),
        z=z,
        zd=jnp.zeros_like(z),
        zw=zw,
        zwd=jnp.zeros_like(zw),
        zb=zb,
        zbd=jnp.zeros_like(zb),
        om=om,
        q=q0,
        traction=traction,
        twist=twist,
        om_drive=om_drive,
        **axial,
    )


def _modal(system, plan):
    """The plan's [`ModalTrack`][jaxcorr.timedomain.track.ModalTrack] of `system` (with the axial modes for
    `model.rail_longitudinal = "surface"`)."""
    surface = plan.rail_longitudinal == "surface"
    return trk.modal_track(system.track, plan.length, plan.n_modes, plan.n_supports, longitudinal=surface)


def _half_step_positions(plan):
    """Wheel positions at every half step (m, NumPy): (2 n_steps + 1,) for one wheel, else
    (2 n_steps + 1, n_wheels), x - s_j."""
    x = plan.x_start + 0.5 * plan.step_length * np.arange(2 * plan.n_steps + 1)
    return x if plan.n_wheels == 1 else x[:, None] - np.asarray(plan.wheel_offsets)[None, :]


def _wheel_profiles(plan, profile):
    """Profile heights under the wheel(s) at every half step (m): the profile itself for one wheel,
    else (2 n_steps + 1, n_wheels), each wheel's heights interpolated at x - s_j."""
    profile = jnp.asarray(profile)
    if plan.n_wheels == 1:
        return profile
    return jnp.interp(jnp.asarray(_half_step_positions(plan)), jnp.asarray(plan.profile_positions()), profile)


def _contact(system, plan, tm, c_hertz, state, x, r, phi, cphi=None, r_psi=None):
    g = trk.residual_compliance(system.track, tm, plan.length, x, phi)
    w_modal = jnp.sum(phi * state.w, axis=-1)
    p = contact.normal_force(c_hertz, state.zw - w_modal + r, g)
    if cphi is None:
        eps = 1 - state.om * system.wheel.radius / plan.speed
    else:  # the rail surface's longitudinal velocity reduces the slip
        rail = (
            surf.surface_velocity(tm, state, phi, cphi)
            + state.urd
            + surf.convected_slip(tm, plan.speed, r_psi, p)
        )
        eps = 1 - (state.om * system.wheel.radius + rail) / plan.speed
    return p, eps, w_modal + g * p


def _derivative(system, plan, tm, c_hertz, state, x, r, phi, creep=None):
    """d state / dt at wheel position x (m), profile height r (m), mode shapes phi = sin(k x) (with
    `model.rail_longitudinal = "surface"`, the pair (sin(k x), cos(k x))), with the
    sleepers of a discrete track in sleeper-mode coordinates
    ([`track.to_sleeper_modes`][jaxcorr.timedomain.track.to_sleeper_modes]); also returns (P, Q, eps, rail
    displacement at the contact, aux) for the record. creep: (P, eps) -> (Q, aux), the creep law of the stage
    (default: the plan's scalar law, aux None)."""
    phi, cphi = phi if isinstance(phi, tuple) else (phi, None)
    g_t = r_psi = None
    if cphi is not None:
        g_t, r_psi = surf.residual_terms(system.track, tm, plan.length, x, phi, cphi)
    p, eps, w_rail = _contact(system, plan, tm, c_hertz, state, x, r, phi, cphi, r_psi)
    if creep is None:
        q_steady, aux = contact.creep_force(system, p, eps, plan.creep_law, plan.kalker_c11), None
        q_steady = friction.factor(system, plan.speed * eps) * q_steady  # model.friction_law
    else:
        q_steady, aux = creep(p, eps)
    q = q_steady if plan.relaxation_length is None else state.q
    f_w, f_psi, f_z = trk.track_forces_in_sleeper_modes(
        tm, state.w, state.wd, state.psi, state.psid, state.z, state.zd
    )
    a_w = (f_w + (p * phi if phi.ndim == 1 else p @ phi)) / tm.m_w
    a_psi = state.psi if f_psi is None else f_psi / tm.m_psi
    a_z = state.z if f_z is None else f_z / tm.ms
    a_zw, a_zb = wheels.vertical_accelerations(
        system.wheel, plan.suspension, system.contact.normal_load, p, state.zw, state.zwd, state.zb, state.zbd
    )
    q_rate = (
        0.0 if plan.relaxation_length is None else plan.speed / plan.relaxation_length * (q_steady - state.q)
    )
    if plan.torsion:
        om_rate, twist_rate, drive_rate = wheels.torsion_accelerations(
            system, plan.drive, q, plan.speed, state.om, state.twist, state.om_drive
        )
    else:
        om_rate = wheels.angular_acceleration(system, q, plan.speed)
        twist_rate, drive_rate = state.twist, state.om_drive
    axial = {}
    if cphi is not None:  # the head term: Q at the surface, an axial force and a moment h Q
        on_u, on_rotation = surf.tangential_loads(tm, q, phi, cphi)
        if f_psi is None:
            a_w = a_w + on_rotation / tm.m_w
        else:
            a_psi = a_psi + on_rotation / tm.m_psi
        omega_r = surf.residual_frequency(system.track, plan.length, plan.n_modes)
        axial = dict(
            u=state.ud,
            ud=(surf.axial_forces(tm, state.u, state.ud) + on_u) / tm.m_w,
            ur=state.urd,
            urd=surf.residual_accelerations(system.track, g_t, omega_r, q, state.ur, state.urd),
        )
    return State(
        w=state.wd,
        wd=a_w,
        psi=state.psid,
        psid=a_psi,
        z=state.zd,
        zd=a_z,
        zw=state.zwd,
        zwd=a_zw,
        zb=state.zbd,
        zbd=a_zb,
        om=om_rate,
        q=q_rate * jnp.ones_like(state.q),
        twist=twist_rate,
        om_drive=drive_rate,
        **axial,
    ), (p, q, eps, w_rail, aux)


def _pass(system, plan, profile, state0=None):
    tm = _modal(system, plan)
    surface = tm.ka is not None
    c_hertz, _ = contact.hertz_constant(system)
    dt = plan.dt
    profile = _wheel_profiles(plan, profile)
    x = jnp.asarray(_half_step_positions(plan))
    inputs = (
        jnp.stack([x[0:-1:2], x[1::2]], 1),
        jnp.stack([profile[0:-1:2], profile[1::2]], 1),
        x[2::2],
        profile[2::2],
    )
    n_chunks = plan.n_steps // plan.chunk
    inputs = jax.tree_util.tree_map(lambda a: a.reshape((n_chunks, plan.chunk) + a.shape[1:]), inputs)

    # mode shapes at the three RK4 positions of a step by angle addition from sin/cos(k x0) (carried,
    # recomputed exactly at each chunk start): two multiply-adds per mode instead of a sine
    half = 0.5 * plan.step_length
    c_half, s_half = jnp.cos(tm.k * half), jnp.sin(tm.k * half)

    state0 = _initial_state(system, plan, profile[0]) if state0 is None else state0
    # inside the pass a discrete track's sleepers move in sleeper-mode coordinates, in which the pads
    # are diagonal (trk.track_forces_in_sleeper_modes); the State outside stays per sleeper
    state0 = _sleepers(state0, lambda z: trk.to_sleeper_modes(tm, z))
    # the RK4 stages work on one flat vector (four fused vector operations per step, not one per leaf);
    # the traction map of transient_fastsim is carried beside it, updated once per step
    y0, unravel = ravel_pytree(state0._replace(traction=None))
    laws = _creep_stages(system, plan)

    def deriv(y, xk, rk, phi, creep):
        d, aux = _derivative(system, plan, tm, c_hertz, unravel(y), xk, rk, phi, creep)
        return ravel_pytree(d)[0], aux

    def step(carry, inp):
        y, traction, sin0, cos0 = carry
        (x0, xh), (r0, rh), x1, r1 = inp
        sinh, cosh = sin0 * c_half + cos0 * s_half, cos0 * c_half - sin0 * s_half
        sin1, cos1 = sinh * c_half + cosh * s_half, cosh * c_half - sinh * s_half
        shapes = ((sin0, cos0), (sinh, cosh), (sin1, cos1)) if surface else (sin0, sinh, sin1)
        k1, (p, q, eps, w_rail, aux) = deriv(y, x0, r0, shapes[0], laws(traction)[0])
        forces = None
        if aux is not None:
            forces, marched = aux
            traction = traction if marched is None else marched
        _, half_stage, last = laws(traction)
        k2, _ = deriv(y + dt / 2 * k1, xh, rh, shapes[1], half_stage)
        k3, _ = deriv(y + dt / 2 * k2, xh, rh, shapes[1], half_stage)
        k4, _ = deriv(y + dt * k3, x1, r1, shapes[2], last)
        state = unravel(y)
        if forces is None:
            rec = (p, q, eps, state.om, plan.speed * eps * q, state.zw, w_rail)
        else:
            rec = (p, q, eps, state.om, forces.power, state.zw, w_rail, forces.strip_work)
        return (y + (k1 + 2 * k2 + 2 * k3 + k4) * (dt / 6), traction, sin1, cos1), rec

    @jax.checkpoint
    def run_chunk(carry, inp):
        x0 = inp[0][0, 0]
        kx = x0[..., None] * tm.k
        (y, traction, _, _), rec = lax.scan(step, carry + (jnp.sin(kx), jnp.cos(kx)), inp)
        return (y, traction), rec

    (final, traction), recs = lax.scan(run_chunk, (y0, state0.traction), inputs)
    recs = [a.reshape((plan.n_steps,) + a.shape[2:]) for a in recs]
    final = _sleepers(unravel(final), lambda zeta: trk.from_sleeper_modes(tm, zeta))
    return final._replace(traction=traction), Record(jnp.asarray(plan.positions()), *recs)


def _creep_stages(system, plan):
    """The creep laws of the RK4 stages: laws(traction) -> (first, half, last), each None (the plan's
    scalar law) or (P, eps) -> (Q, aux). `fastsim`: steady FASTSIM at every stage, aux = (PatchForces,
    None) at the first. `transient_fastsim`, from the traction map S_{k-1} of the previous step: the
    first stage marches it to S_k at the step's input (aux = (PatchForces, S_k)); laws(S_k) then gives the
    half and last stages, the force of the material moved by half and by one element
    ([`patch.stage_force`][jaxcorr.timedomain.patch.stage_force]). Several wheels: vmapped over the wheel
    axis."""
    if plan.patch is None:
        return lambda traction: (None, None, None)
    c, grid, speed = patch.patch_constants(system), plan.patch.grid(), plan.speed

    def per_wheel(fun):
        return fun if plan.n_wheels == 1 else jax.vmap(fun)

    if plan.creep_law == "fastsim":
        steady = per_wheel(lambda p, e: patch.steady(c, grid, p, e, speed))

        def first(p, e):
            f = steady(p, e)
            return f.fx, (f, None)

        def later(p, e):
            return steady(p, e).fx, None

        return lambda traction: (first, later, later)

    marched = per_wheel(lambda s, p, e: patch.march(c, grid, s, p, e, speed))

    def stage(fraction):
        return per_wheel(lambda s, p, e: patch.stage_force(c, grid, s, p, e, speed, fraction))

    half, last = stage(0.5), stage(1.0)

    def laws(traction):
        def first(p, e):
            f, new = marched(traction, p, e)
            return f.fx, (f, new)

        return first, lambda p, e: (half(traction, p, e), None), lambda p, e: (last(traction, p, e), None)

    return laws


def _sleepers(state, transform):
    return state._replace(z=transform(state.z), zd=transform(state.zd))


def check_profile(plan, profile):
    """Refuse a rail profile that `plan` cannot run: it must be one height (m) at each of
    `plan.profile_positions()` (2 n_steps + 1 for one wheel, `profile_lead` more for several), and finite
    (checked where concrete; a traced profile is checked for its shape only)."""
    n = 2 * plan.n_steps + 1 + plan.profile_lead
    shape = tuple(np.shape(profile))
    if shape != (n,):
        raise ValueError(
            f"profile: shape {shape} must be ({n},): one height (m) at each of plan.profile_positions()"
        )
    if not isinstance(profile, jax.core.Tracer):
        check_finite("profile", profile, "m")


def check_plan(system, plan):
    """ParameterError unless `plan` was made for `system`'s `model.rail_longitudinal` (the step rule and the
    state differ)."""
    if plan.rail_longitudinal != system.model.rail_longitudinal:
        raise ParameterError(
            f"model.rail_longitudinal = {system.model.rail_longitudinal!r} but the plan was made for "
            f"{plan.rail_longitudinal!r}: make the plan with this system"
        )


def simulate(system, plan, profile):
    """One pass of the wheel over the rail profile from static equilibrium: a
    [`Record`][jaxcorr.timedomain.integrate.Record].

    system: the System pytree (differentiable in every leaf); plan: a
    [`Plan`][jaxcorr.timedomain.integrate.Plan] from [`make_plan`][jaxcorr.timedomain.integrate.make_plan]
    (static); profile: rail surface height above its mean (m, positive up, i.e. a crest raises the contact
    force), sampled at `plan.profile_positions()` (2 n_steps + 1 values for one wheel). Compiles once per plan.

    Example:

    ```python
    import jax
    import numpy as np
    import jaxcorr as jc

    jax.config.update("jax_enable_x64", True)
    system = jc.load_preset("x2_uic60")
    plan = jc.make_plan(system, 30.0, 0.5)  # 0.5 m at 30 m/s
    x = plan.profile_positions()  # m
    record = jc.simulate(system, plan, 1e-6 * np.cos(2 * np.pi * x / 0.065))  # 1 um ripple, 65 mm
    print(record.normal_force.min(), record.normal_force.max())  # contact force P (N)
    ```

    Raises ValueError for a profile of the wrong shape or with a NaN or infinite height
    ([`check_profile`][jaxcorr.timedomain.integrate.check_profile]), before anything is compiled.
    """
    check_profile(plan, profile)
    check_plan(system, plan)
    return _simulate(system, plan, profile)


@functools.partial(jax.jit, static_argnums=1)
def _simulate(system, plan, profile):
    return _pass(system, plan, profile)[1]


def run_from(system, plan, profile, state0):
    """Like [`simulate`][jaxcorr.timedomain.integrate.simulate] from a given
    [`State`][jaxcorr.timedomain.integrate.State] `state0`; returns (final State, Record)."""
    check_profile(plan, profile)
    check_plan(system, plan)
    return _run_from(system, plan, profile, state0)


@functools.partial(jax.jit, static_argnums=1)
def _run_from(system, plan, profile, state0):
    return _pass(system, plan, profile, state0)


def mechanical_energy(system, plan, state, profile_height=0.0, x=None):
    """Mechanical energy of track and wheel (J): kinetic + elastic energy of the track, wheel (and
    sprung mass) kinetic energy, the potential -P0 z of the static load, the Hertz energy
    (2/5) C_H delta^2.5 and the residual-compliance energy g P^2 / 2 at the contact (x: wheel position,
    default x_start; with several wheels, summed over them, x their positions, default x_start - s_j);
    with `model.rail_longitudinal = "surface"` also the axial modes' and each residual surface coordinate's
    energy. Conserved when every damper is zero and the contact transmits no creep force."""
    tm = _modal(system, plan)
    mass, stiff, _ = trk.dense_matrices(tm)
    axial = tm.ka is not None
    q = jnp.concatenate([state.w, state.psi, state.z] + ([state.u] if axial else []))
    v = jnp.concatenate([state.wd, state.psid, state.zd] + ([state.ud] if axial else []))
    energy = 0.5 * v @ (mass * v) + 0.5 * q @ (stiff @ q)
    wheel, p0 = system.wheel, system.contact.normal_load
    energy = energy + 0.5 * wheel.mass * jnp.sum(state.zwd**2)
    if plan.suspension:
        energy = (
            energy
            + 0.5 * wheel.sprung_mass * jnp.sum(state.zbd**2)
            - p0 * jnp.sum(state.zb)
            + 0.5 * wheel.suspension_stiffness * jnp.sum((state.zb - state.zw) ** 2)
        )
    else:
        energy = energy - p0 * jnp.sum(state.zw)
    x = _start_positions(plan) if x is None else x
    c_hertz, _ = contact.hertz_constant(system)
    phi = trk.mode_shapes(tm, x)
    g = trk.residual_compliance(system.track, tm, plan.length, x, phi)
    p = contact.normal_force(c_hertz, state.zw - phi @ state.w + profile_height, g)
    delta = (p / c_hertz) ** (2 / 3)
    if axial:
        kx = jnp.asarray(x)[..., None] * tm.k
        g_t = surf.tangential_residual(system.track, tm, plan.length, x, jnp.sin(kx), jnp.cos(kx))
        omega_r = surf.residual_frequency(system.track, plan.length, plan.n_modes)
        energy = energy + jnp.sum(0.5 * state.urd**2 / (g_t * omega_r**2) + 0.5 * state.ur**2 / g_t)
    return energy + jnp.sum(0.4 * c_hertz * delta**2.5 + 0.5 * g * p**2)
