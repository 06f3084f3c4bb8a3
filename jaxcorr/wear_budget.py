"""The wear budget of a forecast: how deep the rail wears on average, beside the ripple growth a forecast
asks of it. A ripple cannot grow deeper than the rail wears: the depth worn in one passage at a rail point,
d(x) = d0 + delta cos(k x + phase), is never negative, so the ripple's amplitude grows by at most d0 per
passage (delta <= d0), by at most the mean depth D = n d0 over n passages, and its growth exponent per
passage at amplitude A is at most d0 / A. Several bands at once share the same budget: their amplitudes add
at the worst-aligned point.

A band of level L (dB re 1 um, Johansson & Nielsen 2007, "Rail corrugation growth — influence of powered
wheelsets with wheel tread irregularities", Wear 262, eq 1) holds the rms r = 1 um 10^(L/20); its equivalent
harmonic has the amplitude sqrt(2) r.

The mean depth per passage is the steady wear of the contact: with the FASTSIM creep laws, the strips' depths
of [`jaxcorr.lateral_wear.wear_distribution`][jaxcorr.lateral_wear.wear_distribution] (the mean over the
patch width 2b, and on the centre line of the running band); with Carter's law, the mean of
[`jaxcorr.wear.mean_wear_depth`][jaxcorr.wear.mean_wear_depth] (no centre line). SI units.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from ._checks import check_positive
from .roughness import REFERENCE_RMS
from .wear import ArchardWear, mean_wear_depth


class WearBudget(NamedTuple):
    """The wear budget of one wheelset class. depth_mean, depth_centre: depth worn per wheelset passage
    (m), the mean over the patch width and on the centre line of the running band (depth_centre None with
    Carter's law); per_year_mean, per_year_centre (m); over_years_mean, over_years_centre (m) over `years`;
    amplitude_from, amplitude_to (n_b,): the bands' harmonic amplitudes at the two levels (m);
    growth_needed (n_b,) = amplitude_to - amplitude_from (m); growth_needed_together: their sum, the
    worst-aligned point of all bands (m); exponent_needed (n_b,): the growth exponent per passage that
    takes each band from one level to the other in `years` (-); exponent_allowed_from,
    exponent_allowed_to (n_b,): the largest exponent the mean wear allows at each amplitude, d0 / A (-, of
    the centre line where it is given, else of the mean)."""

    depth_mean: float
    depth_centre: float | None
    per_year_mean: float
    per_year_centre: float | None
    over_years_mean: float
    over_years_centre: float | None
    amplitude_from: np.ndarray
    amplitude_to: np.ndarray
    growth_needed: np.ndarray
    growth_needed_together: float
    exponent_needed: np.ndarray
    exponent_allowed_from: np.ndarray
    exponent_allowed_to: np.ndarray


def band_amplitude(level):
    """The amplitude (m) of the harmonic with the rms of a band of level `level` (dB re 1 um), any shape."""
    return np.sqrt(2.0) * REFERENCE_RMS * 10 ** (np.asarray(level, dtype=float) / 20)


def depth_per_passage(system, speed, law):
    """(mean over the patch width, on the centre line or None) depth worn per wheel passage (m) at speed V
    (m/s) with the wear law `law` ([`jaxcorr.wear.ArchardWear`][jaxcorr.wear.ArchardWear] with the FASTSIM
    creep laws; any law of [`jaxcorr.wear`][jaxcorr.wear] with Carter's law)."""
    check_positive("speed", speed, "m/s")
    if system.model.creep == "carter":
        return float(mean_wear_depth(system, speed, law)), None
    if not isinstance(law, ArchardWear):
        raise ValueError(
            f"law = {law!r}: the FASTSIM strips wear by Archard's law; give an ArchardWear (or use "
            "model.creep = 'carter')"
        )
    from .lateral_wear import centre_line, wear_distribution

    d = wear_distribution(system, speed, 0.1, law.wear_coefficient, law.hardness)
    depth0 = np.asarray(d.depth0)
    centre = float(np.asarray(centre_line(d._replace(depth1=d.depth0))))
    return float(np.mean(depth0)), centre


def wear_budget(system, speed, law, passes_per_year, years, level_from, level_to) -> WearBudget:
    """The [`WearBudget`][jaxcorr.wear_budget.WearBudget] of `passes_per_year` (> 0) wheel passages a year
    of `system` at speed V (m/s) with the wear law `law`, over `years` (> 0), against the growth of bands
    from `level_from` to `level_to` (dB re 1 um, shape (n_b,) each, broadcast)."""
    check_positive("passes_per_year", passes_per_year, "1/year")
    check_positive("years", years, "year")
    lo, hi = np.broadcast_arrays(np.atleast_1d(level_from), np.atleast_1d(level_to))
    for name, value in (("level_from", lo), ("level_to", hi)):
        if not np.all(np.isfinite(value)):
            raise ValueError(f"{name} = {value!r} must be finite levels (dB re 1 um)")
    mean, centre = depth_per_passage(system, speed, law)
    a_from, a_to = band_amplitude(lo), band_amplitude(hi)
    passages = passes_per_year * years
    d0 = mean if centre is None else centre
    return WearBudget(
        depth_mean=mean,
        depth_centre=centre,
        per_year_mean=mean * passes_per_year,
        per_year_centre=None if centre is None else centre * passes_per_year,
        over_years_mean=mean * passages,
        over_years_centre=None if centre is None else centre * passages,
        amplitude_from=a_from,
        amplitude_to=a_to,
        growth_needed=a_to - a_from,
        growth_needed_together=float(np.sum(a_to - a_from)),
        exponent_needed=np.log(a_to / a_from) / passages,
        exponent_allowed_from=d0 / a_from,
        exponent_allowed_to=d0 / a_to,
    )


__all__ = ["WearBudget", "band_amplitude", "depth_per_passage", "wear_budget"]
