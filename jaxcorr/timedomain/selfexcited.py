"""Self-excited oscillation in the time domain: a pass over a smooth rail from the steady state with a
small kick to the wheel's angular speed, and the growth rate and frequency of what follows.

This is the time-domain check of [`jaxcorr.stability`][jaxcorr.stability]: with the falling friction law
([`jaxcorr.friction`][jaxcorr.friction]) the nonlinear simulation must grow where the linear loop has a root
with Re s > 0, at that root's frequency, and decay where it has none.
"""

from typing import Any, NamedTuple

import jax
import numpy as np

from .. import stability
from ..params import replace
from . import integrate


class Oscillation(NamedTuple):
    """Fit of x(t) = Re(c exp(s t)) to a sampled signal: growth_rate Re s (1/s), frequency_hz
    Im s / 2 pi (Hz), and the relative rms residual of the fit (-)."""

    growth_rate: float
    frequency_hz: float
    residual: float


def fit_oscillation(signal, dt, samples_per_period=12.0, frequency_guess_hz=None) -> Oscillation:
    """The dominant damped (or growing) sinusoid of `signal` (1-D, sampled every dt seconds), by the
    second-order linear prediction of Prony's method: a damped sinusoid obeys
    x[n+1] = 2 r cos(theta) x[n] - r^2 x[n-1] exactly, with r = exp(Re s h), theta = Im s h at the
    sample spacing h; the two coefficients come from least squares. The signal is first decimated to
    about `samples_per_period` samples per period (from `frequency_guess_hz`, else from the zero
    crossings), which keeps that least-squares problem well conditioned. The signal is a deviation from
    the steady state (its mean is not removed)."""
    x = np.asarray(signal, dtype=float)
    if frequency_guess_hz is None:
        crossings = np.count_nonzero(np.diff(np.signbit(x)))
        frequency_guess_hz = max(crossings, 1) / (2 * x.size * dt)
    step = max(1, int(round(1 / (frequency_guess_hz * dt * samples_per_period))))
    y = x[::step]
    h = step * dt
    lhs = np.stack([y[1:-1], y[:-2]], axis=1)
    (a1, a2), *_ = np.linalg.lstsq(lhs, y[2:], rcond=None)
    r = np.sqrt(max(-a2, 1e-300))
    theta = np.arccos(np.clip(a1 / (2 * r), -1.0, 1.0))
    resid = y[2:] - lhs @ np.array([a1, a2])
    rel = float(np.sqrt(np.mean(resid**2)) / max(np.sqrt(np.mean(y**2)), 1e-300))
    return Oscillation(
        growth_rate=float(np.log(r) / h), frequency_hz=float(theta / (2 * np.pi * h)), residual=rel
    )


class KickedPass(NamedTuple):
    """A pass from the steady state with a kick: the plan, the record of the kicked pass, and the fitted
    oscillation of the kick's response in the wheel's angular speed."""

    plan: Any
    record: Any
    oscillation: Oscillation


def kicked_pass(
    system, speed, duration, kick=1e-6, settle_time=0.1, f_max_hz=1000.0, margin=5.0, linear_limit=1e-4
) -> KickedPass:
    """Simulate `duration` seconds at `speed` V (m/s) over a smooth rail twice, once with the wheel's
    angular speed raised at t = 0 by `kick` times its steady value Omega0, and fit the difference of
    the two angular speeds after `settle_time` (s).

    The difference is the free response to the kick: the start of a pass rings the wheel–track system
    too (the moving load's deflection differs slightly from the static one it starts from), near the
    torsional frequency, but the rotation does not act on the vertical dynamics, so that ringing is the
    same in both passes and cancels while the response stays linear. The fit ends at the first sample
    after `settle_time` where either pass's creepage departs from eps0 by more than `linear_limit`
    (a growing oscillation soon reaches the saturation of the creep law and turns into a limit cycle,
    which the linear loop does not describe). f_max_hz: the resolved frequency of
    [`integrate.make_plan`][jaxcorr.timedomain.integrate.make_plan] (the torsional mode is far below it);
    margin: the rail beyond the travel at each end (m). Both passes share one compiled program.
    """
    plan = integrate.make_plan(
        system, speed, speed * duration, margin=margin, f_max_hz=f_max_hz, settle_time=settle_time
    )
    profile = np.zeros(plan.profile_positions().size)
    state = integrate.initial_state(system, plan, profile)
    omega0 = float(np.asarray(state.om))
    _, still = integrate.run_from(system, plan, profile, state)
    _, rec = integrate.run_from(system, plan, profile, state._replace(om=state.om * (1 + kick)))
    start = int(np.ceil(settle_time / plan.dt))
    om_still, om_kicked = np.asarray(still.angular_speed), np.asarray(rec.angular_speed)
    excursion = np.maximum(np.abs(om_still - omega0), np.abs(om_kicked - omega0)) * float(system.wheel.radius)
    beyond = np.nonzero(excursion[start:] / speed > linear_limit)[0]
    stop = start + int(beyond[0]) if beyond.size else om_kicked.size
    if stop - start < 50:
        raise ValueError(
            f"kicked_pass: only {stop - start} linear samples after the settling time "
            f"{settle_time:g} s; shorten settle_time or the growth"
        )
    return KickedPass(
        plan=plan, record=rec, oscillation=fit_oscillation((om_kicked - om_still)[start:stop], plan.dt)
    )


class OnsetComparison(NamedTuple):
    """The onset of self-excitation from the linear loop and from the simulation (the speed in m/s, or
    the value of the parameter varied), and the growth rates (1/s) and frequencies (Hz) of both at the
    simulated points (arrays, one per point)."""

    linear_onset: float
    simulated_onset: float
    points: Any
    linear_growth: Any
    simulated_growth: Any
    linear_frequency_hz: Any
    simulated_frequency_hz: Any


def onset_comparison(
    system, lo, hi, path=None, speed=None, offsets=(-0.03, 0.03), duration=0.4, **kwargs
) -> OnsetComparison:
    """Compare the onset of the linear loop ([`jaxcorr.stability.onset`][jaxcorr.stability.onset]: the zero of
    its margin between `lo` and `hi`) with the simulation's: the growth rates of
    [`kicked_pass`][jaxcorr.timedomain.selfexcited.kicked_pass] at the linear onset times (1 + offset) for
    each offset, interpolated linearly to zero between the first and the last. path None: the onset speed
    (m/s); a parameter path (e.g. `contact.tractive_ratio`): its onset value at `speed` (m/s; every simulation
    then shares one compiled pass). kwargs go to
    [`kicked_pass`][jaxcorr.timedomain.selfexcited.kicked_pass]."""
    if path is None:

        def at(x):
            return system, x
    else:
        if speed is None:
            raise ValueError(f"onset_comparison: give the speed (m/s) at which to vary {path}")

        def at(x):
            return replace(system, {path: x}), speed

    linear = stability.onset(jax.jit(lambda x: stability.margin(*at(x))), lo, hi)
    points = np.array([linear * (1 + o) for o in offsets])
    lin = [stability.roots(*at(x)) for x in points]
    sim = [kicked_pass(*at(x), duration, **kwargs).oscillation for x in points]
    g_sim = np.array([o.growth_rate for o in sim])
    if not g_sim[0] * g_sim[-1] < 0:
        raise ValueError(
            f"onset_comparison: the simulated growth rates {g_sim} do not change sign between "
            f"{points[0]:g} and {points[-1]:g}"
        )
    simulated = float(points[0] - g_sim[0] * (points[-1] - points[0]) / (g_sim[-1] - g_sim[0]))
    return OnsetComparison(
        linear_onset=float(linear),
        simulated_onset=simulated,
        points=points,
        linear_growth=np.array([float(r.growth_rate) for r in lin]),
        simulated_growth=g_sim,
        linear_frequency_hz=np.array([float(r.frequency_hz) for r in lin]),
        simulated_frequency_hz=np.array([o.frequency_hz for o in sim]),
    )
