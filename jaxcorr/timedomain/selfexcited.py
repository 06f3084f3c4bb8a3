"""Self-excited oscillation in the time domain: a pass over a smooth rail from the steady state with a
small kick to the wheel's angular speed, and the growth rate and frequency of what follows.

This is the time-domain check of :mod:`jaxcorr.stability`: with the falling friction law
(:mod:`jaxcorr.friction`) the nonlinear simulation must grow where the linear loop has a root with
Re s > 0, at that root's frequency, and decay where it has none.
"""

from typing import Any, NamedTuple

import numpy as np

from .. import stability
from . import integrate


class Oscillation(NamedTuple):
    """Fit of x(t) = Re(c exp(s t)) to a sampled signal: growth_rate Re s (1/s), frequency_hz
    Im s / 2 pi (Hz), and the relative rms residual of the fit (-)."""

    growth_rate: float
    frequency_hz: float
    residual: float


def fit_oscillation(signal, dt, samples_per_period=12.0, frequency_guess_hz=None) -> Oscillation:
    """The dominant damped (or growing) sinusoid of ``signal`` (1-D, sampled every dt seconds), by the
    second-order linear prediction of Prony's method: a damped sinusoid obeys
    x[n+1] = 2 r cos(theta) x[n] - r^2 x[n-1] exactly, with r = exp(Re s h), theta = Im s h at the
    sample spacing h; the two coefficients come from least squares. The signal is first decimated to
    about ``samples_per_period`` samples per period (from ``frequency_guess_hz``, else from the zero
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
    """A pass from the steady state with a kick: the plan, the record, and the fitted oscillation of the
    wheel's angular speed after the settling time."""

    plan: Any
    record: Any
    oscillation: Oscillation


def kicked_pass(
    system, speed, duration, kick=1e-6, settle_time=0.1, f_max_hz=1000.0, margin=5.0, linear_limit=2e-5
) -> KickedPass:
    """Simulate ``duration`` seconds at ``speed`` V (m/s) over a smooth rail, the wheel's angular speed
    raised at t = 0 by ``kick`` times its steady value Omega0, and fit the angular speed's deviation
    from Omega0 between ``settle_time`` (s; the start of the pass also rings the wheel, as the moving
    load's deflection differs slightly from the static one it starts from) and the first sample where
    the creepage departs from eps0 by more than ``linear_limit`` (the oscillation must stay linear: a growing one soon reaches the
    saturation of the creep law and turns into a limit cycle, which the linear loop does not describe).
    f_max_hz: the resolved frequency of :func:`.integrate.make_plan` (the torsional mode is far below
    it); margin: the rail beyond the travel at each end (m)."""
    plan = integrate.make_plan(
        system, speed, speed * duration, margin=margin, f_max_hz=f_max_hz, settle_time=settle_time
    )
    profile = np.zeros(plan.profile_positions().size)
    state = integrate.initial_state(system, plan, profile)
    omega0 = float(np.asarray(state.om))
    state = state._replace(om=state.om * (1 + kick))
    _, rec = integrate.run_from(system, plan, profile, state)
    start = int(np.ceil(settle_time / plan.dt))
    deviation = np.asarray(rec.angular_speed) - omega0
    beyond = np.nonzero(np.abs(deviation) * float(system.wheel.radius) / speed > linear_limit)[0]
    stop = int(beyond[0]) if beyond.size else deviation.size
    if stop - start < 50:
        raise ValueError(
            f"kicked_pass: only {max(stop - start, 0)} linear samples after the settling time; "
            "reduce kick or settle_time"
        )
    return KickedPass(plan=plan, record=rec, oscillation=fit_oscillation(deviation[start:stop], plan.dt))


class OnsetComparison(NamedTuple):
    """The onset speed of self-excitation from the linear loop and from the simulation (m/s), and the
    growth rates (1/s) and frequencies (Hz) of both at the simulated speeds (arrays, one per speed)."""

    linear_onset: float
    simulated_onset: float
    speeds: Any
    linear_growth: Any
    simulated_growth: Any
    linear_frequency_hz: Any
    simulated_frequency_hz: Any


def onset_comparison(system, lo, hi, offsets=(-0.03, 0.03), duration=0.4, **kwargs) -> OnsetComparison:
    """Compare the onset speed of the linear loop (:func:`jaxcorr.stability.onset` of its margin between
    the speeds ``lo`` and ``hi``, m/s) with the simulation's: the growth rates of :func:`kicked_pass` at
    the linear onset times (1 + offset) for each offset, interpolated linearly to zero (the
    outermost pair that brackets it). kwargs go to :func:`kicked_pass`."""
    linear = stability.onset(lambda v: stability.margin(system, v), lo, hi)
    speeds = np.array([linear * (1 + o) for o in offsets])
    lin = [stability.roots(system, v) for v in speeds]
    sim = [kicked_pass(system, v, duration, **kwargs).oscillation for v in speeds]
    g_sim = np.array([o.growth_rate for o in sim])
    if not g_sim[0] * g_sim[-1] < 0:
        raise ValueError(
            f"onset_comparison: the simulated growth rates {g_sim} do not change sign between "
            f"{speeds[0]:g} and {speeds[-1]:g} m/s"
        )
    simulated = float(speeds[0] - g_sim[0] * (speeds[-1] - speeds[0]) / (g_sim[-1] - g_sim[0]))
    return OnsetComparison(
        linear_onset=float(linear),
        simulated_onset=simulated,
        speeds=speeds,
        linear_growth=np.array([float(r.growth_rate) for r in lin]),
        simulated_growth=g_sim,
        linear_frequency_hz=np.array([float(r.frequency_hz) for r in lin]),
        simulated_frequency_hz=np.array([o.frequency_hz for o in sim]),
    )
