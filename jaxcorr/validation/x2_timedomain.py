"""The X2 field study in the time domain: the wear iteration loop of A. Johansson and J. C. O. Nielsen
(2007), "Rail corrugation growth - influence of powered wheelsets with wheel tread irregularities", Wear
262, 1296-1307 (Fig 4), on the case of [`x2_case`][jaxcorr.validation.x2_case], by
[`jaxcorr.timedomain.forecast.roughness_forecast`][jaxcorr.timedomain.forecast.roughness_forecast].

The power bogie's two wheelsets ([`x2_case.SPACINGS`][jaxcorr.validation.x2_case.SPACINGS]) on round wheels
roll over a random-phase ISO 3095 initial roughness (several seeds); each iteration simulates one pass and
scales its wear (Archard, [`x2_case.wear_law`][jaxcorr.validation.x2_case.wear_law]) to one year or to half a
year of powered-wheelset passages ([`x2_case.passes_per_year`][jaxcorr.validation.x2_case.passes_per_year]),
as the paper does (Sec 4, Sec 5.2.2). Creep law: `transient_fastsim` (`CREEP_LAW`), Kalker's FASTSIM with the
contact's own memory, the time-domain counterpart of the study's linearised transient FASTSIM (`model.creep =
"transient_fastsim"`): at 200 km/h its step (the material moves one element of the patch per step) costs about
what steady `fastsim` costs (about 1.3 s a pass of 7.7 m on the development machine, both), so the cheaper law
buys nothing.

The linear reference is the model the time-domain contact linearises to (steady, no dissipation lag:
[`jaxcorr.timedomain.validate.steady_linear`][jaxcorr.timedomain.validate.steady_linear] with the creep law
`transient_fastsim`) on the pass's own FASTSIM grid (`GRID` x `GRID` elements on the static patch in both
domains), in two forms: [`jaxcorr.evolution.forecast`][jaxcorr.evolution.forecast] of the same bogie and
traffic (each band at its centre wavelength, the wheel at `track.position`), and
[`jaxcorr.timedomain.forecast.linear_levels`][jaxcorr.timedomain.forecast.linear_levels], the same iteration
applied to each Fourier component of the time domain's measured window, the wear rate averaged over the
wheel's position in the sleeper bay. The second is what the time domain must reproduce at small amplitude;
what it leaves out (the coupling of components by the sleeper passing, which depends on the random phases)
shows as the scatter over the seeds.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from ..evolution import forecast
from ..params import replace
from ..roughness import band_wavelengths
from ..timedomain.forecast import TimeDomainForecast, energy_mean, linear_levels, roughness_forecast
from ..timedomain.validate import steady_linear
from . import x2_case as case
from .common import BandLevels, Statement

CREEP_LAW = "transient_fastsim"
SEEDS = (0, 1, 2)
FORCE_YEAR = 4  # the paper compares the contact forces after 4 years with the initial ones (Sec 5.2.2)
PAPER_FORCE_HZ = (570.0, 830.0, 1100.0, 1410.0, 1750.0, 2200.0)  # Sec 5.2.2
FORCE_GROWTH_DB = 1.0  # a band's contact force "grows" when its level rises by more than this
SIMILAR_DB = 1.0  # "very similar" (Sec 5.2.2): one year and half a year per iteration within this, every band
GRID = 16  # FASTSIM elements along and across the static patch, in the pass and in the linear reference
QUICK_GRID = 8  # the same, quick version
LINEAR_AMPLITUDE = 1e-6  # m, the linear model's ripple (it is linear in it; the growth exponent is not)
BAY_POSITIONS = 8  # wheel positions in the sleeper bay averaged by the per-component linear reference
NUMERICS = 0.03  # the pass against the linear model, of the largest change, on a continuous track


def run(
    quick: bool = False,
    progress: Callable[[str], None] | None = None,
    years: int | None = None,
    bands: tuple[int, ...] | None = None,
) -> tuple[tuple[BandLevels, ...], tuple[Statement, ...], dict]:
    """The time-domain forecast of the X2 case. Returns (spectra, statements, extra): spectra one
    [`BandLevels`][jaxcorr.validation.common.BandLevels] (model "time_domain", rail "", half a year per
    iteration, seeds energy-averaged); statements (the scaling per iteration, the time domain against the
    linear forecast, the frequencies where the contact force grows); extra: named arrays (the one-year
    levels, per-seed levels, the contact-force levels by year, the linear levels).

    quick: one seed, the key bands ([`x2_case.KEY_BANDS`][jaxcorr.validation.x2_case.KEY_BANDS]; a shorter
    travel), a coarser FASTSIM grid (`QUICK_GRID`), one year (default); years:
    default [`x2_case.YEARS`][jaxcorr.validation.x2_case.YEARS] (1 when quick); bands: default
    [`x2_case.BANDS`][jaxcorr.validation.x2_case.BANDS] (the key bands when quick). progress: called as
    progress(message) after each iteration."""
    years = (1 if quick else case.YEARS) if years is None else int(years)
    bands = tuple(case.KEY_BANDS if quick else case.BANDS) if bands is None else tuple(bands)
    seeds = SEEDS[:1] if quick else SEEDS
    grid = QUICK_GRID if quick else GRID
    # the time domain's modal rail has no 'rotation' option (the study's): it and its linear reference run rigid
    system = case.system(**{"model.rail_longitudinal": "rigid"})
    law, n = case.wear_law(), case.passes_per_year()
    levels0 = case.initial_levels(bands)

    def report(label):
        if progress is None:
            return None
        return lambda done, total, note: progress(f"time domain, {label}: {done}/{total} ({note})")

    common = dict(
        speed=case.SPEED,
        bands=bands,
        initial_levels=levels0,
        years=years,
        passes_per_year=n,
        seeds=seeds,
        law=law,
        wheel_offsets=case.SPACINGS,
        creep_law=CREEP_LAW,
        patch_elements=(grid, grid),
    )
    half = roughness_forecast(system, iterations_per_year=2, progress=report("half a year"), **common)
    one = roughness_forecast(
        system, iterations_per_year=1, progress=report("one year"), contact_force=False, **common
    )
    linear_system = replace(steady_linear(system, LINEAR_AMPLITUDE, CREEP_LAW), {"model.creep_grid": grid})
    lin = forecast((case.vehicle_class(linear_system),), bands, levels0, years, law=law)
    lin_levels = np.asarray(lin.levels)
    lin_growth = np.asarray(lin.exponents[0])
    bin_levels = linear_levels(linear_system, half, law, BAY_POSITIONS)

    spectra = (
        BandLevels(
            model="time_domain",
            rail="",
            bands=np.asarray(bands),
            wavelengths=band_wavelengths(bands),
            levels=half.levels,
            growth_per_pass=half.growth_per_pass,
        ),
    )
    statements = (
        scaling_statement(one, half),
        linear_statement(half, bin_levels, grid),
        force_statement(half),
    )
    extra = {
        "td_bands": np.asarray(bands),
        "td_levels_half_year": half.levels,
        "td_levels_one_year": one.levels,
        "td_seed_levels_half_year": half.seed_levels,
        "td_force_levels_db_re_1N": energy_mean(half.force_levels, axis=0),
        "td_force_frequencies_hz": half.frequencies,
        "td_linear_levels": lin_levels,
        "td_linear_growth_per_pass": lin_growth,
        "td_linear_component_levels": bin_levels,
    }
    return spectra, statements, extra


def scaling_statement(one: TimeDomainForecast, half: TimeDomainForecast) -> Statement:
    """One year against half a year of traffic per iteration: the largest band difference after the
    last year (dB)."""
    diff = np.abs(one.levels[-1] - half.levels[-1])
    k = int(np.argmax(diff))
    years = len(one.years) - 1
    return Statement(
        statement="Round wheels: one year of traffic per iteration gives very similar rail roughness to half "
        "a year per iteration (Sec 5.2.2, Fig 13)",
        paper="very similar",
        ours=f"max |L(1 yr) - L(1/2 yr)| after {years} yr = {diff[k]:.2f} dB "
        f"({1e3 * one.wavelengths[k]:.1f} mm band)",
        reproduced=bool(diff.max() <= SIMILAR_DB),
        note=f"'very similar' read as within {SIMILAR_DB:g} dB in every band; explicit Euler step per iteration, "
        "the two agree to O((N lambda)^2)",
    )


def linear_agreement(levels: np.ndarray, seed_levels: np.ndarray, bin_levels: np.ndarray) -> dict:
    """The time domain against its per-component linear counterpart after the last year, per band (dB). levels
    (n_y + 1, n_b): the seed-averaged time-domain levels; seed_levels (n_s, n_y + 1, n_b): each seed's;
    bin_levels (n_y + 1, n_b):
    [`jaxcorr.timedomain.forecast.linear_levels`][jaxcorr.timedomain.forecast.linear_levels]. Returns the
    difference of the levels, the largest linear change, the standard error over the seeds of the per-seed
    difference of the changes (NaN with one seed) and the allowance `NUMERICS` times the largest change plus
    two standard errors."""
    lin_change = bin_levels[-1] - bin_levels[0]
    diff = levels[-1] - bin_levels[-1]
    per_seed = seed_levels[:, -1] - seed_levels[:, 0] - lin_change
    n = per_seed.shape[0]
    error = per_seed.std(axis=0, ddof=1) / np.sqrt(n) if n > 1 else np.full(diff.shape, np.nan)
    largest = float(np.max(np.abs(lin_change)))
    return {
        "difference": diff,
        "largest_change": largest,
        "seed_error": error,
        "allowance": NUMERICS * largest + 2 * error,
    }


def linear_statement(half: TimeDomainForecast, bin_levels: np.ndarray, grid: int) -> Statement:
    """The time domain against the linear model of the same contact, grid, traffic and wear law, on the same
    Fourier components
    ([`jaxcorr.timedomain.forecast.linear_levels`][jaxcorr.timedomain.forecast.linear_levels])."""
    a = linear_agreement(half.levels, half.seed_levels, bin_levels)
    td = half.levels[-1] - half.levels[0]
    li = bin_levels[-1] - bin_levels[0]
    k = int(np.argmax(np.abs(a["difference"])))
    years = len(half.years) - 1
    several = half.seed_levels.shape[0] > 1
    return Statement(
        statement="Time domain against the linear model (same bogie, transient FASTSIM on the same "
        f"{grid} x {grid} grid, Archard, traffic, Fourier components), ISO 3095 initial roughness (a small "
        "amplitude: microns against the static contact compression)",
        paper="",
        ours=f"level change after {years} yr: time domain {np.round(td, 3).tolist()} dB, linear "
        f"{np.round(li, 3).tolist()} dB; largest difference {a['difference'][k]:+.3f} dB "
        f"({1e3 * half.wavelengths[k]:.1f} mm band), "
        + (f"allowance there {a['allowance'][k]:.3f} dB" if several else "one seed: no scatter, no verdict"),
        reproduced=bool(np.all(np.abs(a["difference"]) <= a["allowance"])) if several else None,
        note=f"a check of ours, not a statement of the paper: agreement when every band is within "
        f"{NUMERICS:.0%} of the largest change (the numerics) plus twice the standard error over the seeds "
        "(the sleeper passing couples neighbouring components, which the linear model leaves out, by an "
        "amount that depends on the random phases); the linear rate averaged over the position in the bay",
    )


def force_statement(half: TimeDomainForecast) -> Statement:
    """The bands where the contact force grows from year 0 to `FORCE_YEAR` (or the last year)."""
    year = min(FORCE_YEAR, len(half.years) - 1)
    force = energy_mean(half.force_levels, axis=0)
    growth = force[year] - force[0]
    f = half.frequencies
    grows = growth > FORCE_GROWTH_DB
    lo, hi = f * 10**-0.05, f * 10**0.05
    covered = [any(g and a <= p < b for g, a, b in zip(grows, lo, hi, strict=True)) for p in PAPER_FORCE_HZ]
    in_range = [lo.min() <= p < hi.max() for p in PAPER_FORCE_HZ]
    listed = ", ".join(f"{fk:.0f} Hz ({gk:+.1f} dB)" for fk, gk in zip(f, growth, strict=True))
    return Statement(
        statement=f"The contact force grows after {FORCE_YEAR} years around 570, 830, 1100, 1410, 1750 and "
        "2200 Hz: local rail bending modes between the two wheelsets of the bogie (Sec 5.2.2)",
        paper=", ".join(f"{p:.0f}" for p in PAPER_FORCE_HZ) + " Hz",
        ours=f"after {year} yr, one-third-octave bands of the normal force: {listed}",
        reproduced=bool(all(c for c, r in zip(covered, in_range, strict=True) if r))
        if any(in_range)
        else None,
        note=f"a band grows when its force level rises by > {FORCE_GROWTH_DB:g} dB; reproduced when every "
        "paper frequency inside the bands falls in a growing band (the bands cannot separate narrow peaks)",
    )


__all__ = ["CREEP_LAW", "GRID", "SEEDS", "linear_agreement", "run"]
