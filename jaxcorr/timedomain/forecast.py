"""A time-domain roughness forecast: the wear iteration loop of Johansson & Nielsen (2007), "Rail
corrugation growth - influence of powered wheelsets with wheel tread irregularities", Wear 262, Fig 4,
run over years from a random-phase initial roughness, with the one-third-octave rail roughness levels
(their eqs 1-2) after each year.

For each seed the initial profile is a random-phase realisation of the initial band levels
([`jaxcorr.roughness.synthetic_profile`][jaxcorr.roughness.synthetic_profile]). Each iteration simulates one
pass of the wheel(s) over the current profile ([`integrate.simulate`][jaxcorr.timedomain.integrate.simulate]),
scales its wear to the traffic of 1 / `iterations_per_year` of a year and updates the profile in rail
coordinates ([`wear.iterate`][jaxcorr.timedomain.wear.iterate], one iteration per call). Johansson & Nielsen
scale one simulated pass to one year (or half a year) of traffic: within an iteration the profile, and so the
dynamics, is frozen, so the iteration is the explicit Euler step Delta -> Delta (1 + N lambda) of the linear
growth Delta -> Delta exp(N lambda) ([`jaxcorr.wear`][jaxcorr.wear], N the passages of the iteration); a finer
scaling (more iterations per year) converges to the exponential, and the two agree to O((N lambda)^2).

Passages: `passes_per_year` counts wheelset passages, as
[`jaxcorr.evolution.VehicleClass`][jaxcorr.evolution.VehicleClass] does; a simulated pass of n wheels
(`wheel_offsets`) is n wheelset passages, so each iteration scales the pass by passes_per_year /
(iterations_per_year n).

Window: the band levels are those of the profile over the measured window, the rail that every wheel
crosses in its settled state: from `x_start + settle` (the start transient excluded, as Johansson &
Nielsen exclude the first sleeper bays) to the end of the record (one wheel) or to
[`wear.common_end`][jaxcorr.timedomain.wear.common_end] less the taper (several wheels). The initial profile
is one period of the random-phase profile over that window, repeated along the whole rail, so its levels in
the window are the initial levels exactly (every band energy on whole window harmonics) and the wheel has run
over the same stationary roughness before it enters the window.
"""

import dataclasses
import math
from collections.abc import Callable, Sequence
from typing import Any, NamedTuple

import jax.numpy as jnp
import numpy as np

from ..bogie import bogie_response
from ..evolution import DB_PER_NEPER
from ..params import DiscreteTrack
from ..roughness import (
    REFERENCE_RMS,
    band_edges,
    band_index,
    band_levels,
    band_wavelengths,
    resolved_bands,
    synthetic_profile,
)
from ..wear import DEFAULT_LAW, wear_factor
from .integrate import Plan, make_plan, simulate
from .wear import TAPER, common_end, iterate

WINDOW_WAVELENGTHS = 15  # window / longest band wavelength: >= 3 FFT bins in every band (0.23 L / lambda)
F_MAX_FACTOR = 1.2  # f_max over the highest band-edge frequency V / lambda_lower of the shortest band


class TimeDomainForecast(NamedTuple):
    """Result of [`roughness_forecast`][jaxcorr.timedomain.forecast.roughness_forecast].

    bands (n_b,): band indices k, lambda_k = 0.01 * 10^(k/10) m; wavelengths (n_b,): lambda_k (m);
    years (n_y + 1,): 0 ... n_y; levels (n_y + 1, n_b): rail roughness levels (dB re 1 um) after each
    year, energy-averaged over the seeds, 10 log10(mean_s 10^(L_s / 10)); seed_levels (n_s, n_y + 1,
    n_b): each seed's; growth_per_pass (n_b,): growth exponent per wheelset passage (-, > 0 grows), the
    least-squares slope of `levels` against wheelset passages over DB_PER_NEPER = 20 / ln 10;
    force_levels (n_s, n_y + 1, n_b): band levels of the normal contact force (dB re 1 N, energy sum
    over the wheels) of the pass over the profile of each year (the first pass of the year; the last
    row from one extra pass after the last year, NaN when `contact_force` is False), force bands
    by wavelength, i.e. at the frequencies V / lambda_k; frequencies (n_b,): V / lambda_k (Hz);
    profiles (n_s, n_profile): each seed's final profile at `plan.profile_positions()` (m);
    window: (start, end) of the measured window (m, rail coordinates); passages_per_iteration:
    simulated passes each iteration stands for (passes of all wheels together); plan: the
    [`Plan`][jaxcorr.timedomain.integrate.Plan]; iterations_per_year: simulated passes a year. Not a pytree:
    concrete results of a loop of simulations."""

    bands: np.ndarray
    wavelengths: np.ndarray
    years: np.ndarray
    levels: np.ndarray
    seed_levels: np.ndarray
    growth_per_pass: np.ndarray
    force_levels: np.ndarray
    frequencies: np.ndarray
    profiles: np.ndarray
    window: tuple[float, float]
    passages_per_iteration: float
    plan: Any
    iterations_per_year: int = 1


def energy_mean(levels, axis=0):
    """Energy average of levels (dB) along `axis`: 10 log10(mean 10^(L / 10))."""
    return 10 * np.log10(np.mean(10 ** (np.asarray(levels) / 10), axis=axis))


def default_travel(speed, bands, wheel_offsets=(0.0,), settle_time=0.03, bay=0.0):
    """The travel (m) that gives a measured window of WINDOW_WAVELENGTHS times the longest band wavelength (at
    least three FFT bins in every band: a band holds 0.23 L_w / lambda_k of them) after the settling distance
    settle_time V and the wheel spacing s_max, plus the two tapers and one sleeper bay `bay` (m; 0 for a
    continuous track), which [`measured_window`][jaxcorr.timedomain.forecast.measured_window] may trim."""
    longest = float(np.max(band_edges(bands)[1]))
    window = WINDOW_WAVELENGTHS * longest + bay
    return settle_time * float(speed) + float(wheel_offsets[-1]) + 2 * TAPER + window


def default_f_max(speed, bands):
    """Resolved frequency (Hz): F_MAX_FACTOR times V / lambda at the lower edge of the shortest band."""
    return F_MAX_FACTOR * float(speed) / float(np.min(band_edges(bands)[0]))


def measured_window(plan: Plan) -> tuple[int, int]:
    """Index range [i0, i1) of `plan.profile_positions()` of the measured window (see the module); on
    a discrete track trimmed to the nearest whole number of sleeper bays below its length, so that the
    wear of the sleeper passing, periodic in the bay, falls on window harmonics and leaks into no band."""
    xp = plan.profile_positions()
    # one wheel: up to the last rail point worn, strip_offset (<= 0) behind the last contact point
    end = (
        xp[-1] + 0.5 * plan.step_length + plan.strip_offset
        if plan.n_wheels == 1
        else common_end(plan) - TAPER
    )
    inside = np.nonzero((xp >= plan.x_start + plan.settle) & (xp < end - 1e-12))[0]
    i0, n = int(inside[0]), inside.size
    if plan.n_supports is not None:
        bay, h = plan.length / plan.n_supports, 0.5 * plan.step_length
        bays = math.floor(n * h / bay + 1e-9)
        n = round(bays * bay / h) if bays >= 1 else n
    return i0, i0 + n


def _check(bands, initial_levels, years, passes_per_year, iterations_per_year, seeds):
    bands = np.atleast_1d(np.asarray(bands))
    if bands.ndim != 1 or bands.size == 0 or not np.all(bands == np.round(bands)):
        raise ValueError(f"bands = {bands.tolist()} must be a non-empty list of integer band indices")
    bands = bands.astype(int)
    levels = np.atleast_1d(np.asarray(initial_levels, dtype=float))
    if levels.shape != bands.shape or not np.all(np.isfinite(levels)):
        raise ValueError(
            f"initial_levels = {levels.tolist()} must be {bands.size} finite values (dB re 1 um), one per band"
        )
    if not (isinstance(years, int | np.integer) and years >= 1):
        raise ValueError(f"years = {years!r} must be an integer >= 1")
    if not (isinstance(iterations_per_year, int | np.integer) and iterations_per_year >= 1):
        raise ValueError(f"iterations_per_year = {iterations_per_year!r} must be an integer >= 1")
    n = float(passes_per_year)
    if not (math.isfinite(n) and n >= 0):
        raise ValueError(f"passes_per_year = {passes_per_year!r} must be finite and >= 0 (wheelset passages)")
    seeds = tuple(int(s) for s in seeds)
    if not seeds:
        raise ValueError("seeds = () must hold at least one seed")
    return bands, levels, seeds


def _check_resolved(bands, speed, plan, n_window):
    h = 0.5 * plan.step_length
    have = set(resolved_bands(n_window, h).tolist())
    lo, _ = band_edges(bands)
    fast = [int(k) for k, lam in zip(bands, lo, strict=True) if speed / lam > plan.f_max_hz]
    missing = [int(k) for k in bands if int(k) not in have]
    if missing or fast:
        raise ValueError(
            f"bands = {bands.tolist()}: band(s) {missing + fast} are not resolved: the measured window "
            f"({n_window * h:.4g} m at {h:.3g} m) holds bands {min(have)} ... {max(have)}, and a band's "
            f"highest frequency V / lambda_lower must be <= f_max_hz = {plan.f_max_hz:g} Hz"
        )


def roughness_forecast(
    system,
    speed: float,
    bands: Sequence[int],
    initial_levels: Sequence[float],
    years: int,
    passes_per_year: float,
    iterations_per_year: int = 1,
    seeds: Sequence[int] = (0, 1, 2),
    law=DEFAULT_LAW,
    wheel_offsets: Sequence[float] = (0.0,),
    travel: float | None = None,
    progress: Callable[[int, int, str], None] | None = None,
    contact_force: bool = True,
    **plan_options,
) -> TimeDomainForecast:
    """The time-domain roughness forecast (see the module): for each seed, `years` years of the wear
    iteration loop, `iterations_per_year` simulated passes a year, each scaled to passes_per_year /
    (iterations_per_year n_wheels) passes of the wheels at `wheel_offsets` (m, a bogie's wheelsets).

    system: the System (concrete; its wheel, contact and track); speed V (m/s); bands: one-third-octave band
    indices k; initial_levels: dB re 1 um, one per band (e.g.
    [`jaxcorr.roughness.iso3095_limit`][jaxcorr.roughness.iso3095_limit]); passes_per_year: wheelset passages
    a year (>= 0); seeds: of the random phases; law: the wear law ([`jaxcorr.wear`][jaxcorr.wear], e.g.
    ArchardWear()); travel (m): default [`default_travel`][jaxcorr.timedomain.forecast.default_travel], a
    measured window of 15 times the longest band wavelength (>= 3 FFT bins per band) after the settling
    distance and s_max; plan_options: of [`make_plan`][jaxcorr.timedomain.integrate.make_plan] (creep_law,
    f_max_hz: default [`default_f_max`][jaxcorr.timedomain.forecast.default_f_max], 1.2 V / lambda at the
    shortest band's lower edge, ...). Every band must be resolved by the window and lie below f_max
    (ValueError naming `bands` otherwise). progress: called as progress(done, total, note) after each
    iteration. contact_force: run one more pass per seed over the final profile for the last row of
    `force_levels`.

    One plan for every pass: [`simulate`][jaxcorr.timedomain.integrate.simulate] compiles once for the whole
    loop. Cost: (years iterations_per_year + contact_force) passes per seed, each n_steps = travel / (V dt)
    RK4 steps. The initial levels must stand well above the wear that is not proportional to the roughness
    (the decay of the start transient, the sleeper passing): 1 um per band is, 10 nm is not
    (docs/timedomain.md). Run in float64 (`jax_enable_x64`, as the command line does): in float32 the FASTSIM
    passes of the X2 case return NaN after a few thousand steps. Returns a
    [`TimeDomainForecast`][jaxcorr.timedomain.forecast.TimeDomainForecast]."""
    bands, levels0, seeds = _check(bands, initial_levels, years, passes_per_year, iterations_per_year, seeds)
    offsets = tuple(float(s) for s in wheel_offsets)
    plan_options.setdefault("f_max_hz", default_f_max(speed, bands))
    if travel is None:
        bay = float(system.track.spacing) if isinstance(system.track, DiscreteTrack) else 0.0
        travel = default_travel(speed, bands, offsets, plan_options.get("settle_time", 0.03), bay)
    plan = make_plan(system, speed, travel, wheel_offsets=offsets, **plan_options)
    i0, i1 = measured_window(plan)
    n_w, h = i1 - i0, 0.5 * plan.step_length
    _check_resolved(bands, float(speed), plan, n_w)

    passages = float(passes_per_year) / (iterations_per_year * plan.n_wheels)
    n_profile = plan.profile_positions().size
    n_iter = int(years) * iterations_per_year
    rec_keep = plan.positions() >= plan.x_start + plan.settle

    def force_levels(record):
        p = np.reshape(np.asarray(record.normal_force), (plan.n_steps, -1))[rec_keep]
        per_wheel = [
            np.asarray(band_levels(REFERENCE_RMS * p[:, j], plan.step_length, bands, "mean"))
            for j in range(p.shape[1])
        ]
        return 10 * np.log10(np.sum(10 ** (np.asarray(per_wheel) / 10), axis=0))

    seed_levels = np.empty((len(seeds), int(years) + 1, bands.size))
    forces = np.full_like(seed_levels, np.nan)
    finals = np.empty((len(seeds), n_profile))
    done, total = 0, len(seeds) * n_iter
    for s, seed in enumerate(seeds):
        _, period = synthetic_profile(levels0, bands, n_w * h, h, seed)
        profile = jnp.asarray(period[(np.arange(n_profile) - i0) % n_w])
        seed_levels[s, 0] = np.asarray(band_levels(profile[i0:i1], h, bands, "mean"))
        for i in range(n_iter):
            it = iterate(system, plan, profile, 1, passages, law=law)
            if i % iterations_per_year == 0:
                forces[s, i // iterations_per_year] = force_levels(it.record)
            profile = it.profiles[-1]
            done += 1
            if (i + 1) % iterations_per_year == 0:
                seed_levels[s, (i + 1) // iterations_per_year] = np.asarray(
                    band_levels(profile[i0:i1], h, bands, "mean")
                )
            if progress is not None:
                rms = float(jnp.sqrt(jnp.mean(profile[i0:i1] ** 2)))
                progress(done, total, f"seed {seed}, year {(i + 1) / iterations_per_year:g}, rms {rms:.3g} m")
        if contact_force:
            forces[s, -1] = force_levels(simulate(system, plan, profile))
        finals[s] = np.asarray(profile)

    mean = energy_mean(seed_levels)
    t = np.arange(int(years) + 1, dtype=float)
    slope = np.polyfit(t, mean, 1)[0]  # dB per year, per band
    per_pass = slope / (DB_PER_NEPER * passes_per_year) if passes_per_year > 0 else np.zeros(bands.size)
    return TimeDomainForecast(
        bands=bands,
        wavelengths=band_wavelengths(bands),
        years=t,
        levels=mean,
        seed_levels=seed_levels,
        growth_per_pass=np.asarray(per_pass),
        force_levels=forces,
        frequencies=float(speed) / band_wavelengths(bands),
        profiles=finals,
        window=(float(plan.profile_positions()[i0]), float(plan.profile_positions()[i1 - 1] + h)),
        passages_per_iteration=passages,
        plan=plan,
        iterations_per_year=int(iterations_per_year),
    )


def window_bins(plan: Plan, bands: Sequence[int]) -> tuple[np.ndarray, np.ndarray]:
    """The Fourier components of the measured window that fall in `bands`: their wavelengths (m) and
    band indices, shape (n,) each. The window holds n_w profile points h = step_length / 2 apart; its
    harmonics have wavelengths n_w h / j, j = 1 ... n_w / 2."""
    i0, i1 = measured_window(plan)
    n_w, h = i1 - i0, 0.5 * plan.step_length
    lam = n_w * h / np.arange(1, n_w // 2 + 1)
    band = np.asarray(band_index(lam))
    keep = np.isin(band, np.asarray(bands))
    return lam[keep], band[keep]


def linear_levels(
    linear_system, result: TimeDomainForecast, law=DEFAULT_LAW, bay_positions: int = 8
) -> np.ndarray:
    """The linear model's counterpart of a time-domain forecast, on the forecast's own Fourier components:
    the band levels (dB re 1 um) after each year, shape (n_y + 1, n_b).

    Each component j of the measured window ([`window_bins`][jaxcorr.timedomain.forecast.window_bins]) is
    multiplied per iteration by 1 + N lambda_j, the explicit Euler step the loop takes (see the module), with
    N = `result.passages_per_iteration` simulated passes and lambda_j = -kappa W1_rail / Delta the complex
    wear rate of one pass of the wheels at `plan.wheel_offsets`
    ([`jaxcorr.bogie.bogie_response`][jaxcorr.bogie.bogie_response],
    [`jaxcorr.wear.wear_factor`][jaxcorr.wear.wear_factor]) at the plan's speed. The band's energy is shared
    equally among its components
    ([`jaxcorr.roughness.synthetic_profile`][jaxcorr.roughness.synthetic_profile]), so after m iterations the
    band level has changed by 10 log10 mean_j |1 + N lambda_j|^(2 m). On a discrete track the wheels meet
    every rail point at another place in its bay, and the linear model holds them at one (`track.position`):
    lambda_j is averaged over `bay_positions` equally spaced positions of the leading wheel in the bay (the
    other wheels at theirs, `position - s_j`). What this leaves out is what the time domain adds: the coupling
    of components by the sleeper passing, the wear not proportional to the roughness and any nonlinearity.

    linear_system: the System the time-domain contact linearises to, with the forecast's FASTSIM grid
    ([`validate.steady_linear`][jaxcorr.timedomain.validate.steady_linear], `model.creep_grid` the pass's
    elements along and across); law: the wear law of the forecast; bay_positions: >= 1 (ignored on a
    continuous track)."""
    if int(bay_positions) < 1:
        raise ValueError(f"bay_positions = {bay_positions} must be >= 1")
    plan = result.plan
    lam, band = window_bins(plan, result.bands)
    speed = float(plan.speed)
    offsets = tuple(float(s) for s in plan.wheel_offsets)
    if isinstance(linear_system.track, DiscreteTrack):
        spacing = float(linear_system.track.spacing)
        positions = spacing * np.arange(int(bay_positions)) / int(bay_positions)
    else:
        positions = (None,)
    rate = np.zeros(lam.shape, complex)
    for x in positions:
        s = linear_system
        if x is not None:
            s = dataclasses.replace(s, track=dataclasses.replace(s.track, position=float(x)))
        w1 = bogie_response(s, speed, jnp.asarray(lam), offsets).w1_rail
        rate += -np.asarray(wear_factor(s, speed, law) * w1 / s.ripple.amplitude) / len(positions)
    z = result.passages_per_iteration * rate
    m = result.iterations_per_year * np.asarray(result.years)
    change = np.array(
        [[10 * np.log10(np.mean(np.abs(1 + z[band == k]) ** (2 * mi))) for k in result.bands] for mi in m]
    )
    return result.levels[0] + change


__all__ = [
    "TimeDomainForecast",
    "default_f_max",
    "default_travel",
    "energy_mean",
    "linear_levels",
    "measured_window",
    "roughness_forecast",
    "window_bins",
]
