"""The X2 field study in the time domain: the wear iteration loop of A. Johansson and J. C. O. Nielsen
(2007), "Rail corrugation growth - influence of powered wheelsets with wheel tread irregularities", Wear
262, 1296-1307 (Fig 4), on the case of :mod:`.x2_case`, by :func:`jaxcorr.timedomain.forecast.roughness_forecast`.

The power bogie's two wheelsets (:data:`.x2_case.SPACINGS`) on round wheels roll over a random-phase ISO
3095 initial roughness (several seeds); each iteration simulates one pass and scales its wear (Archard,
:func:`.x2_case.wear_law`) to one year or to half a year of powered-wheelset passages
(:func:`.x2_case.passes_per_year`), as the paper does (Sec 4, Sec 5.2.2). Creep law: ``transient_fastsim``
(:data:`CREEP_LAW`), Kalker's FASTSIM with the contact's own memory, the time-domain counterpart of the
study's linearised transient FASTSIM (``model.creep = "transient_fastsim"``): at 200 km/h its step (the
material moves one element of the patch per step) costs about what steady ``fastsim`` costs (about 1.3 s
a pass of 7.7 m on the development machine, both), so the cheaper law buys nothing.

The linear reference of the statements is :func:`jaxcorr.evolution.forecast` of the same bogie, contact
law and traffic in the form the time-domain contact linearises to (steady, no dissipation lag:
:func:`jaxcorr.timedomain.validate.steady_linear` with the creep law ``transient_fastsim``).
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from ..evolution import forecast
from ..roughness import band_wavelengths
from ..timedomain.forecast import TimeDomainForecast, energy_mean, roughness_forecast
from ..timedomain.validate import steady_linear
from . import x2_case as case
from .common import BandLevels, Statement

CREEP_LAW = "transient_fastsim"
SEEDS = (0, 1, 2)
FORCE_YEAR = 4  # the paper compares the contact forces after 4 years with the initial ones (Sec 5.2.2)
PAPER_FORCE_HZ = (570.0, 830.0, 1100.0, 1410.0, 1750.0, 2200.0)  # Sec 5.2.2
FORCE_GROWTH_DB = 1.0  # a band's contact force "grows" when its level rises by more than this
SIMILAR_DB = 1.0  # "very similar" (Sec 5.2.2): one year and half a year per iteration within this, every band
QUICK_PATCH = (8, 6)  # FASTSIM elements (along, across) of the quick version (default: 16 x 10)
LINEAR_AMPLITUDE = 1e-6  # m, the linear model's ripple (it is linear in it; the growth exponent is not)


def run(
    quick: bool = False,
    progress: Callable[[str], None] | None = None,
    years: int | None = None,
    bands: tuple[int, ...] | None = None,
) -> tuple[tuple[BandLevels, ...], tuple[Statement, ...], dict]:
    """The time-domain forecast of the X2 case. Returns (spectra, statements, extra): spectra one
    :class:`~.common.BandLevels` (model "time_domain", rail "", half a year per iteration, seeds
    energy-averaged); statements (the scaling per iteration, the time domain against the linear
    forecast, the frequencies where the contact force grows); extra: named arrays (the one-year
    levels, per-seed levels, the contact-force levels by year, the linear levels).

    quick: one seed, the key bands (:data:`.x2_case.KEY_BANDS`; a shorter travel), a coarser FASTSIM grid
    (:data:`QUICK_PATCH`), one year (default); years:
    default :data:`.x2_case.YEARS` (1 when quick); bands: default :data:`.x2_case.BANDS` (the key bands
    when quick). progress: called as progress(message) after each iteration."""
    years = (1 if quick else case.YEARS) if years is None else int(years)
    bands = tuple(case.KEY_BANDS if quick else case.BANDS) if bands is None else tuple(bands)
    seeds = SEEDS[:1] if quick else SEEDS
    system, law, n = case.system(), case.wear_law(), case.passes_per_year()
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
    )
    if quick:
        common["patch_elements"] = QUICK_PATCH
    half = roughness_forecast(system, iterations_per_year=2, progress=report("half a year"), **common)
    one = roughness_forecast(
        system, iterations_per_year=1, progress=report("one year"), contact_force=False, **common
    )
    linear_system = steady_linear(system, LINEAR_AMPLITUDE, CREEP_LAW)
    lin = forecast((case.vehicle_class(linear_system),), bands, levels0, years, law=law)
    lin_levels = np.asarray(lin.levels)
    lin_growth = np.asarray(lin.exponents[0])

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
        linear_statement(half, lin_levels, lin_growth),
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


def linear_statement(half: TimeDomainForecast, lin_levels: np.ndarray, lin_growth: np.ndarray) -> Statement:
    """The time domain against the linear forecast of the same contact, traffic and wear law."""
    td = half.levels[-1] - half.levels[0]
    li = lin_levels[-1] - lin_levels[0]
    k = int(np.argmax(np.abs(td - li)))
    years = len(half.years) - 1
    return Statement(
        statement="Time domain against the linear forecast (same bogie, transient FASTSIM, Archard, traffic), "
        "ISO 3095 initial roughness (a small amplitude: microns against the static contact compression)",
        paper="",
        ours=f"level change after {years} yr: time domain {np.round(td, 2).tolist()} dB, linear "
        f"{np.round(li, 2).tolist()} dB; largest difference {td[k] - li[k]:+.2f} dB "
        f"({1e3 * half.wavelengths[k]:.1f} mm band)",
        reproduced=None,
        note="a check of ours, not a statement of the paper; the time domain also holds the sleeper passing "
        "and the wear not proportional to the roughness, which the linear model leaves out",
    )


def force_statement(half: TimeDomainForecast) -> Statement:
    """The bands where the contact force grows from year 0 to :data:`FORCE_YEAR` (or the last year)."""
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


__all__ = ["CREEP_LAW", "SEEDS", "run"]
