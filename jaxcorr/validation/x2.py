"""The X2 field study: the linear forecast of the rail roughness under X2 power bogies at 200 km/h, compared
point by point with A. Johansson and J. C. O. Nielsen (2007), "Rail corrugation growth - influence of powered
wheelsets with wheel tread irregularities", Wear 262, 1296-1307, and the ablations that explain the
difference. The set-up (every number and its source):
[`jaxcorr.validation.x2_case`][jaxcorr.validation.x2_case]; the page: docs/validation_x2.md.

The linear model ([`jaxcorr.evolution`][jaxcorr.evolution]): each Fourier component of the rail profile grows
by exp(r) per wheelset passage, r the bogie's growth exponent per wheelset
([`jaxcorr.wear.bogie_growth_exponent`][jaxcorr.wear.bogie_growth_exponent] over 2), and a band is the energy
sum of narrow-band components over it ([`jaxcorr.band_energy`][jaxcorr.band_energy]): L_k(y) = L_k(0) + 10
log10(mean_j exp(2 n r(lambda_kj) y)) with n wheelset passages a year, and the band's growth per wheelset
passage is that of its energy over the study's N = 6 n passages, ln(E_k(N) / E_k(0)) / (2 N). The band-centre
reading, L_k(y) = L_k(0) + (20 / ln 10) n r(lambda_k) y, is an ablation row. The contact force follows the roughness through the
coupled receptances of the two wheels and the rail
([`jaxcorr.bogie.bogie_response`][jaxcorr.bogie.bogie_response]), so in a band it grows as the roughness does.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable
from functools import partial

import jax
import jax.numpy as jnp
import numpy as np

from .. import bogie
from ..band_energy import DEFAULT_COMPONENTS, component_wavelengths, energy_exponent, years_to_level
from ..evolution import DB_PER_NEPER, forecast, forecast_from_exponents
from ..lateral_wear import bogie_wear_distribution, centre_line
from ..params import System, replace
from ..receptances import receptance
from ..roughness import band_wavelengths
from ..wear import wear_factor
from ..wear_budget import wear_budget
from . import x2_case as case
from . import x2_timedomain
from .common import Ablation, BandLevels, Statement, Study
from .peaks import local_maxima, nearest_peaks

PAPER_BOGIE_MODES_HZ = (570.0, 830.0, 1100.0, 1410.0, 1750.0, 2200.0)
"""Local rail bending modes between the two wheelsets, where the contact force grows after 4 years (Sec
5.2.2, Fig 7): 3 ... 8 half-waves between the wheels."""
PAPER_TRACK_RESONANCES_HZ = (110.0, 300.0, 940.0)
"""Vertical track resonances below 2.5 kHz (Sec 3.1): the track on the ballast, the rail on the pads,
the pinned-pinned resonance."""
PAPER_WEAR_PEAKS_M = (0.04, 0.05, 0.067)
"""Peaks of the wear depth spectrum of the fifth year (Fig 9), at 1410, 1100 and 830 Hz."""
FIELD_LEVEL_DB = 20.0
"""The field level (dB re 1 um) reached by the model after 6 years and by the rails after about 10
(Sec 5.2.2, Fig 13). The text gives no rail level in numbers; it says the rail and the powered-wheel
roughness are similar in level and wavelength (Sec 2.2), and the powered X2 wheels reach up to 20 dB re
1 um at 3-8 cm (Sec 1). Our reading of it: 20 dB."""
GROWS = (0.03, 0.07, "3-7 cm: grows (Fig 13)")
UNDERESTIMATED = (0.08, 0.16, "8-16 cm: model below field")
FREQ_HZ = np.arange(150.0, 2780.0, 1.0)
"""Frequencies of the contact-force spectra (Hz): 2.0 cm to 37 cm at 200 km/h."""

TRACK_FREQ_HZ = np.arange(20.0, 1500.0, 0.5)
"""Frequencies (Hz) of the mid-span track receptance whose peaks are the track resonances."""


def _bogie_exponent(system, lam, spacings, wear_reading):
    # growth exponent per wheelset passage of the bogie at lam (m), the wear read by `wear_reading`
    if wear_reading == "centre_line":
        law = case.wear_law()
        d = bogie_wear_distribution(system, case.SPEED, lam, spacings, law.wear_coefficient, law.hardness)
        return -jnp.real(centre_line(d)) / system.ripple.amplitude / len(spacings)
    resp = bogie.bogie_response(system, case.SPEED, lam, spacings)
    kappa = wear_factor(system, case.SPEED, case.wear_law())
    return (
        -kappa * jnp.real(resp.w1_rail) / system.ripple.amplitude / len(spacings)
    )  # as bogie_growth_exponent


@partial(jax.jit, static_argnames=("spacings", "wear_reading"))
def _core(system, lam_f, lam_key, omega_track, spacings, wear_reading):
    # one evaluation for both wavelength sets: the transient FASTSIM table is traced once
    nf = lam_f.shape[0]
    lam = jnp.concatenate([lam_f, lam_key])
    resp = bogie.bogie_response(system, case.SPEED, lam_f, spacings)
    r = _bogie_exponent(system, lam, spacings, wear_reading)
    mid = dataclasses.replace(system.track, position=system.track.spacing / 2)
    return {
        "p1": resp.p1,
        "m": bogie.contact_force_matrix(system, 2 * jnp.pi * case.SPEED / lam_f, spacings),
        "r_f": r[:nf],
        "r_key": r[nf:],
        "track_mid": jnp.abs(receptance(mid, omega_track)),
    }


@partial(jax.jit, static_argnames=("spacings", "wear_reading"))
def _exponents(system, lam, spacings, wear_reading):
    return _bogie_exponent(system, lam, spacings, wear_reading)[None, :]


def check_wear_reading(wear_reading):
    """Refuse a `wear_reading` that is not one of
    [`case.WEAR_READINGS`][jaxcorr.validation.x2_case.WEAR_READINGS], naming it and the valid values."""
    if wear_reading not in case.WEAR_READINGS:
        raise ValueError(
            f"wear_reading = {wear_reading!r} must be one of {', '.join(map(repr, case.WEAR_READINGS))}"
        )


def _spacings(spacings):
    return (0.0,) if spacings is None else tuple(float(x) for x in spacings)


def study_passages() -> float:
    """N, the wheelset passages of the study's forecast ([`case.YEARS`][jaxcorr.validation.x2_case.YEARS]
    years of [`case.passes_per_year`][jaxcorr.validation.x2_case.passes_per_year]) over which a band's energy
    exponent is read."""
    return case.YEARS * case.passes_per_year()


def core(
    system: System,
    spacings=case.SPACINGS,
    freq_hz=FREQ_HZ,
    key_bands=case.KEY_BANDS,
    band_reading="energy",
    components=DEFAULT_COMPONENTS,
    wear_reading="centre_line",
    contact_filtered=True,
) -> dict:
    """One jitted evaluation of everything the study needs from one system at
    [`case.SPEED`][jaxcorr.validation.x2_case.SPEED]: p1 (n_f, n) the contact force of each wheel per ripple
    (N, complex; ripple of `ripple.amplitude`), m (n_f, n, n) the contact-force matrix (N/m), r_f (n_f,) the
    growth exponents per wheelset passage (-) at V / freq_hz, r_key_components (n_key, n_c) those at the
    components of the key bands ([`jaxcorr.band_energy.component_wavelengths`][jaxcorr.band_energy.component_wavelengths]
    of `band_reading` and `components`), r_key (n_key,) the key bands' exponents as read (energy: of the band
    energy over [`study_passages`][jaxcorr.validation.x2.study_passages], the components weighted by their
    initial energy, [`case.initial_component_levels`][jaxcorr.validation.x2_case.initial_component_levels]
    with `contact_filtered`; centre: at the centre), track_mid (n_t,) |receptance| at mid-span (m/N) on
    [`TRACK_FREQ_HZ`][jaxcorr.validation.x2.TRACK_FREQ_HZ]. spacings: the wheelsets (m); None is one wheelset
    (spacings (0,), the bogie formulas of one wheel). wear_reading: where the rail's wear is read
    ([`case.WEAR_READINGS`][jaxcorr.validation.x2_case.WEAR_READINGS]: "centre_line", the FASTSIM creep laws
    only, or "patch_mean"). Recompiled once per model option set, spacings, wear reading and component
    count."""
    check_wear_reading(wear_reading)
    sp = _spacings(spacings)
    key = component_wavelengths(band_wavelengths(key_bands), components, band_reading)
    out = _core(
        system,
        jnp.asarray(case.SPEED / np.asarray(freq_hz)),
        jnp.asarray(key.ravel()),
        jnp.asarray(2 * np.pi * TRACK_FREQ_HZ),
        sp,
        wear_reading,
    )
    out = {k: np.asarray(v) for k, v in out.items()}
    out["r_key_components"] = out["r_key"].reshape(key.shape)
    rk = out["r_key_components"]
    if band_reading == "energy":
        levels = case.initial_component_levels(key_bands, contact_filtered, system, components)
        shares = 10 ** ((levels - levels.max(axis=1, keepdims=True)) / 10)
    else:
        shares = np.ones(rk.shape)
    out["r_key"] = np.asarray(energy_exponent(jnp.asarray(rk), jnp.asarray(shares), study_passages()))
    return out


def growth_per_pass(
    system: System,
    spacings=case.SPACINGS,
    band_reading="energy",
    components=DEFAULT_COMPONENTS,
    wear_reading="centre_line",
    contact_filtered=True,
) -> np.ndarray:
    """Growth exponent per wheelset passage (-; > 0 grows) in
    [`case.KEY_BANDS`][jaxcorr.validation.x2_case.KEY_BANDS] at
    [`case.SPEED`][jaxcorr.validation.x2_case.SPEED] with Archard's law of the study; spacings: the wheelsets
    of the bogie (m), None for one wheelset; band_reading: "energy" (the exponent of the band's energy over
    the study's passages, `components` components per band, weighted by their initial energy, contact-filtered
    with `contact_filtered`) or "centre" (at the band centre); wear_reading: "centre_line" or "patch_mean"
    ([`core`][jaxcorr.validation.x2.core])."""
    return core(
        system,
        spacings,
        band_reading=band_reading,
        components=components,
        wear_reading=wear_reading,
        contact_filtered=contact_filtered,
    )["r_key"]


def linear_spectra(
    system: System,
    years: int = case.YEARS,
    band_reading="energy",
    wear_reading="centre_line",
    contact_filtered=True,
    passes_per_year=None,
):
    """The linear forecast of the study: ([`jaxcorr.evolution.Forecast`][jaxcorr.evolution.Forecast], its
    BandLevels) from [`case.initial_levels`][jaxcorr.validation.x2_case.initial_levels] (per component with
    the energy reading) with `contact_filtered`; band_reading: of
    [`jaxcorr.evolution.forecast`][jaxcorr.evolution.forecast]; wear_reading: "centre_line" (the growth
    exponent of the wear on the centre line of the running band,
    [`jaxcorr.evolution.forecast_from_exponents`][jaxcorr.evolution.forecast_from_exponents]) or
    "patch_mean" (the library's exponent, [`jaxcorr.evolution.forecast`][jaxcorr.evolution.forecast]);
    passes_per_year: wheelset passages a year (default
    [`case.passes_per_year`][jaxcorr.validation.x2_case.passes_per_year])."""
    check_wear_reading(wear_reading)
    n = case.passes_per_year() if passes_per_year is None else passes_per_year
    if band_reading == "energy":
        initial = case.initial_component_levels(case.BANDS, contact_filtered, system)
    else:
        initial = case.initial_levels(case.BANDS, contact_filtered, system)
    if wear_reading == "patch_mean":
        fc = forecast(
            [case.vehicle_class(system, passes_per_year=n)],
            case.BANDS,
            initial,
            years,
            law=case.wear_law(),
            band_reading=band_reading,
        )
    else:
        fc = forecast_from_exponents(
            lambda lam: _exponents(system, lam, case.SPACINGS, wear_reading),
            [n],
            case.BANDS,
            initial,
            years,
            band_reading=band_reading,
        )
    levels = BandLevels(
        model="linear",
        rail="",
        bands=np.asarray(case.BANDS),
        wavelengths=np.asarray(fc.wavelengths),
        levels=np.asarray(fc.levels),
        growth_per_pass=np.asarray(fc.exponents)[0],
    )
    return fc, levels


def force_spectra(system: System, freq_hz=FREQ_HZ) -> dict:
    """Contact-force spectra on `freq_hz`: the bogie's coupled response to a unit ripple
    ([`jaxcorr.bogie.bogie_response`][jaxcorr.bogie.bogie_response]), its growth per wheelset passage and
    after 4 years."""
    c = core(system, case.SPACINGS, freq_hz)
    amp = float(system.ripple.amplitude)
    return {
        "frequency_hz": np.asarray(freq_hz),
        "wavelength_m": case.SPEED / np.asarray(freq_hz),
        "force_per_roughness_lead": np.abs(c["p1"][:, 0]) / amp,  # N/m, leading wheel
        "force_per_roughness_trail": np.abs(c["p1"][:, 1]) / amp,
        # N/m, the force at one wheel per roughness under the other: its peaks are the bogie modes
        "mode_force_per_roughness": np.abs(c["m"][:, 1, 0]),
        "growth_per_pass": c["r_f"],
        "force_ratio_year_4": np.exp(4 * case.passes_per_year() * c["r_f"]),
        "track_frequency_hz": TRACK_FREQ_HZ,
        "track_receptance_midspan": c["track_mid"],  # m/N
        "key_growth_per_pass": c["r_key"],
    }


def _hz_list(values) -> str:
    """'584, 815 Hz' of frequencies (Hz), or 'none'."""
    text = ", ".join(f"{v:.0f}" for v in values)
    return f"{text} Hz" if text else "none"


def _window_mean(f: np.ndarray, y: np.ndarray, centre: float, width: float) -> float:
    sel = np.abs(f - centre) <= width / 2
    return float(np.mean(y[sel]))


def _ranges(f: np.ndarray, mask: np.ndarray, shortest: float = 20.0) -> str:
    """The contiguous ranges of f (Hz) where mask holds, at least `shortest` wide, as text."""
    m = np.concatenate([[False], np.asarray(mask, dtype=bool), [False]]).astype(int)
    starts, ends = np.nonzero(np.diff(m) == 1)[0], np.nonzero(np.diff(m) == -1)[0] - 1
    wide = [(f[i], f[j]) for i, j in zip(starts, ends, strict=True) if f[j] - f[i] >= shortest]
    return ", ".join(f"{lo:.0f}-{hi:.0f}" for lo, hi in wide) or "none"


def _years_to(level: float, fc, bands: np.ndarray) -> str:
    """Fewest years for any of the forecast `fc`'s `bands` (a mask) to reach `level` (dB), its levels read
    as the forecast reads them ([`jaxcorr.band_energy.years_to_level`][jaxcorr.band_energy.years_to_level])."""
    years = np.asarray(
        years_to_level(
            jnp.asarray(fc.component_annual)[bands],
            jnp.asarray(fc.component_shares)[bands],
            jnp.asarray(fc.levels)[0][bands],
            level,
        )
    )
    if np.all(np.isinf(years)):
        return "never (no band grows)"
    return f"{np.min(years):.0f}"


def statements(system: System, fc, spectra: dict, **options) -> tuple[Statement, ...]:
    """The paper's statements with our numbers beside them; options: the wear_reading and
    contact_filtered of [`linear_spectra`][jaxcorr.validation.x2.linear_spectra] that made `fc`."""
    f = spectra["frequency_hz"]
    period = case.SPEED / case.SPACINGS[1]  # Hz: the interference of the two wheels' wear, V / s
    modes = local_maxima(f, spectra["mode_force_per_roughness"])
    ours_modes = nearest_peaks(modes, PAPER_BOGIE_MODES_HZ).tolist()
    dev = [abs(o / p - 1) for o, p in zip(ours_modes, PAPER_BOGIE_MODES_HZ, strict=True)]
    r = spectra["growth_per_pass"]
    grows_at = [_window_mean(f, r, fm, period) > 0 for fm in ours_modes]
    # smoothed over one interference period V / s (the wear of the two wheels beats at that period)
    width = max(int(round(period / float(np.mean(np.diff(f))))), 1)
    smooth = np.convolve(r, np.ones(width) / width, mode="same")
    grow_ranges = _ranges(f, smooth > 0)
    rows = []
    rows.append(
        Statement(
            "local rail bending modes between the wheelsets (Sec 5.1-5.2.2, Figs 5, 7)",
            ", ".join(f"{p:.0f}" for p in PAPER_BOGIE_MODES_HZ) + " Hz",
            ", ".join(f"{o:.0f}" for o in ours_modes) + f" Hz (largest deviation {100 * max(dev):.1f} %)",
            bool(max(dev[:5]) < 0.035),
            "peaks of the force at one wheel per unit roughness under the other (contact_force_matrix); "
            "reproduced: the first five within 3.5 %; the sixth is the worst match",
        )
    )
    track_peaks = local_maxima(spectra["track_frequency_hz"], spectra["track_receptance_midspan"])
    ours_track = nearest_peaks(track_peaks, PAPER_TRACK_RESONANCES_HZ).tolist()
    dev_t = [abs(o / p - 1) for o, p in zip(ours_track, PAPER_TRACK_RESONANCES_HZ, strict=True)]
    rows.append(
        Statement(
            "vertical track resonances (Sec 3.1)",
            ", ".join(f"{p:.0f}" for p in PAPER_TRACK_RESONANCES_HZ) + " Hz",
            ", ".join(f"{o:.0f}" for o in ours_track) + f" Hz (largest deviation {100 * max(dev_t):.1f} %)",
            bool(max(dev_t) < 0.1),
            "peaks of the point receptance at mid-span (10 % tolerance: the paper gives round numbers)",
        )
    )
    rows.append(
        Statement(
            "the contact force grows after 4 years at the bogie modes (Sec 5.2.2, Fig 7)",
            "grows at all of " + ", ".join(f"{p:.0f}" for p in PAPER_BOGIE_MODES_HZ) + " Hz",
            "grows at "
            + _hz_list(o for o, g in zip(ours_modes, grows_at, strict=True) if g)
            + "; falls at "
            + _hz_list(o for o, g in zip(ours_modes, grows_at, strict=True) if not g)
            + f"; the force grows over {grow_ranges} Hz (mean over V / s)",
            bool(all(grows_at)),
            "the linear model's force in a band scales with the roughness there (coupled receptances, "
            f"bogie_response), so it grows where the growth exponent is > 0; mean over one {period:.1f} Hz "
            "interference period of the two wheels (V / s) about each mode",
        )
    )
    lam, levels = np.asarray(fc.wavelengths), np.asarray(fc.levels)
    rate = np.asarray(fc.rate_db_per_year)
    in_peak = (lam >= 0.03) & (lam <= 0.07)
    rows.append(
        Statement(
            "a broad peak grows at 3-7 cm in 6 years (Sec 5.2.2, Fig 13)",
            "broad peak at 3-7 cm, shape as measured",
            f"3-7 cm bands change by {np.min(rate[in_peak]) * case.YEARS:+.2f} to "
            f"{np.max(rate[in_peak]) * case.YEARS:+.2f} dB in 6 years "
            + (
                "(all grow)"
                if np.all(rate[in_peak] > 0)
                else "(worn down)"
                if np.all(rate[in_peak] < 0)
                else "(some grow)"
            ),
            bool(np.all(rate[in_peak] > 0)),
            "rate_db_per_year times 6 in the bands 31.6, 39.8, 50.1, 63.1 mm",
        )
    )
    final = levels[-1]
    rows.append(
        Statement(
            "field levels after about 10 years are reached after 6 simulated years (Sec 5.2.2, Fig 13)",
            f"about {FIELD_LEVEL_DB:.0f} dB re 1 um at 3-8 cm after 6 years (model), 10 years (field)",
            f"largest level at 3-7 cm after 6 years {np.max(final[in_peak]):.1f} dB; years to "
            f"{FIELD_LEVEL_DB:.0f} dB there: {_years_to(FIELD_LEVEL_DB, fc, in_peak)}",
            bool(np.max(final[in_peak]) >= FIELD_LEVEL_DB - 3),
            "field level: see FIELD_LEVEL_DB (our reading of Secs 1 and 2.2; Fig 13 gives no number in the "
            "text); the model's forecast after 6 years",
        )
    )
    # the paper's rate: from the ISO 3095 level to the field level in 6 years, in the 3-7 cm bands
    needed = (FIELD_LEVEL_DB - levels[0][in_peak]) / case.YEARS / DB_PER_NEPER / case.passes_per_year()
    key_r = np.asarray(fc.exponents)[0][in_peak]
    rows.append(
        Statement(
            "growth per wheelset passage that the paper's rate implies at 3-7 cm (Sec 5.2.2, Fig 13)",
            f"{np.min(needed):.1e} to {np.max(needed):.1e} (ISO 3095 to {FIELD_LEVEL_DB:.0f} dB in 6 years, "
            f"{case.passes_per_year():.0f} passages a year)",
            f"{np.min(key_r):+.1e} to {np.max(key_r):+.1e}; largest |ours| / smallest needed = "
            f"{np.max(np.abs(key_r)) / np.min(needed):.3f}",
            False,
            "(L_field - L_0) / (6 years x 8.686 dB/neper x passages a year); even the magnitude of our "
            "exponent is far below it",
        )
    )
    r_bands = np.asarray(fc.exponents)[0]
    key_r_all = r_bands[(lam >= 0.03) & (lam <= 0.07)]
    mean_r = float(np.mean(key_r_all))
    fastest = int(np.argmax(r_bands))
    parts = {
        "mean at 30-70 mm > 0": mean_r > 0,
        "fastest band at 30-80 mm": bool(0.03 <= lam[fastest] <= 0.08),
        "its exponent >= 1e-6": bool(r_bands[fastest] >= 1e-6),
    }
    rows.append(
        Statement(
            "the 30-70 mm bands grow on average, the fastest-growing band lies at 30-80 mm and grows by >= 1e-6 "
            "per wheelset passage (the field's target for the linear forecast by band energy)",
            "mean exponent at 30-70 mm > 0; fastest band at 30-80 mm; >= 1e-6 per passage",
            f"mean at 30-70 mm {mean_r:+.1e} ({', '.join(f'{x:+.1e}' for x in key_r_all)}); fastest band "
            f"{1e3 * lam[fastest]:.0f} mm at {r_bands[fastest]:+.1e}; met: "
            + ", ".join(f"{k} {'yes' if v else 'no'}" for k, v in parts.items()),
            bool(all(parts.values())),
            "growth exponent per wheelset passage of each band's energy over the 6 years, all 13 bands",
        )
    )
    budget = wear_budget(
        system,
        case.SPEED,
        case.wear_law(),
        case.passes_per_year(),
        case.YEARS,
        levels[0][in_peak],
        FIELD_LEVEL_DB,
    )
    worn = budget.over_years_mean if budget.over_years_centre is None else budget.over_years_centre
    rows.append(
        Statement(
            "the rail wears deep enough for the 3-7 cm ripple to reach the field level in 6 years",
            f"amplitude growth {1e6 * np.min(budget.growth_needed):.1f} to {1e6 * np.max(budget.growth_needed):.1f} um "
            f"a band ({1e6 * budget.growth_needed_together:.0f} um the four together)",
            f"mean wear in 6 years {1e6 * budget.over_years_mean:.1f} um over the patch width, "
            + (
                f"{1e6 * budget.over_years_centre:.1f} um on the centre line"
                if budget.over_years_centre is not None
                else "no centre line (Carter's law)"
            )
            + f" ({1e9 * budget.depth_mean:.3f} nm a wheelset passage)",
            bool(worn >= np.max(budget.growth_needed)),
            "a ripple cannot grow deeper than the rail wears (jaxcorr.wear_budget): the steady wear of the "
            "contact, 22,000 wheelset passages a year",
        )
    )
    band = (lam >= 0.08) & (lam <= 0.16)
    rows.append(
        Statement(
            "the model underestimates the growth at 8-16 cm (Sec 5.2.2, Fig 13)",
            "model below the field at 8-16 cm (no number)",
            f"8-16 cm bands change by {np.min(rate[band]) * case.YEARS:+.2f} to "
            f"{np.max(rate[band]) * case.YEARS:+.2f} dB in 6 years; the largest growth of our spectrum is "
            f"{np.max(rate) * case.YEARS:+.2f} dB at {1e3 * lam[np.argmax(rate)]:.0f} mm",
            None,
            "the paper gives no field number; in our model 8-16 cm is where the roughness grows",
        )
    )
    lam_f = spectra["wavelength_m"]
    in_range = (lam_f >= 0.02) & (lam_f <= 0.316)
    best = lam_f[in_range][np.argmax(smooth[in_range])]
    rows.append(
        Statement(
            "wear depth peaks at 4, 5 and 6.7 cm (1410, 1100, 830 Hz; Sec 5.2.2, Fig 9)",
            ", ".join(f"{1e3 * x:.0f}" for x in PAPER_WEAR_PEAKS_M) + " mm",
            f"largest mean growth per passage at {1e3 * best:.0f} mm ({case.SPEED / best:.0f} Hz, "
            f"{np.max(smooth[in_range]):+.1e}); "
            + ", ".join(
                f"{1e3 * x:.0f} mm: {_window_mean(f, r, case.SPEED / x, period):+.2e}"
                for x in PAPER_WEAR_PEAKS_M
            ),
            bool(all(_window_mean(f, r, case.SPEED / x, period) > 0 for x in PAPER_WEAR_PEAKS_M)),
            "growth exponent per wheelset passage, mean over one V / s period about each",
        )
    )
    # one year against half a year of traffic per iteration: the exact exponential forecast
    half, _ = linear_spectra(
        system, case.YEARS, fc.band_reading, passes_per_year=case.passes_per_year() / 2, **options
    )  # half a year per step: step 2j is year j
    diff = float(np.max(np.abs(np.asarray(half.levels)[::2] - levels[: case.YEARS // 2 + 1])))
    rows.append(
        Statement(
            "one year or half a year of traffic per iteration gives very similar results (Sec 5.2.2)",
            "very similar (round wheels)",
            f"largest difference {diff:.1e} dB over the bands and years",
            True,
            "zero by construction for the exact linear forecast (each component grows by exp(n r) "
            "whatever the step); the time-domain forecast reports its own numbers",
        )
    )
    return tuple(rows)


PREVIOUS_SETUP = {"model.rail_longitudinal": "rigid", "contact.d_over_a": 3.0, "track.spacing": 0.65}
"""The system updates that restore the study's earlier set-up (with `contact_filtered=False` and
`wear_reading="patch_mean"`): the rigid rail, the assumed contact shape d/a0 = 3 and the nominal sleeper
distance."""

PAPER_READING = {"band_reading": "energy", "wear_reading": "centre_line", "contact_filtered": True}
"""The reading options of the reference row: band energy, wear on the centre line, contact-filtered start."""


def ablation_cases(quick: bool) -> list[tuple]:
    """(ingredient, updates of the study's system, spacings, note, reading options) of each ablation row;
    the options are the band_reading, wear_reading and contact_filtered of
    [`growth_per_pass`][jaxcorr.validation.x2.growth_per_pass] ([`PAPER_READING`][jaxcorr.validation.x2.PAPER_READING]
    unless the row changes them). The first rows switch off, one at a time, the rail's rotation and the
    three inputs taken from the paper (contact filter, Hertz ellipse of the radii, wear on the centre line),
    then all of them together (the earlier set-up)."""
    base = case.system()
    p0, mu = float(base.contact.normal_load), float(base.contact.friction)
    paper, patch = dict(PAPER_READING), {**PAPER_READING, "wear_reading": "patch_mean"}
    rows = [
        ("the study (transient FASTSIM, spin, two wheelsets)", {}, case.SPACINGS, "the reference row", paper),
        (
            "head term off: rigid rail (model.rail_longitudinal = rigid)",
            {"model.rail_longitudinal": "rigid"},
            case.SPACINGS,
            "the running surface moves only vertically (Afferrante & Ciavarella)",
            paper,
        ),
        (
            "axial motion on too (model.rail_longitudinal = surface)",
            {"model.rail_longitudinal": "surface"},
            case.SPACINGS,
            "the rail also slides along itself on pads of k_x = 20 MN/m (ours), which the paper holds",
            paper,
        ),
        (
            "(a) off: ISO 3095 start not contact-filtered",
            {},
            case.SPACINGS,
            "the band's components weighted by the unfiltered spectrum; the levels start higher",
            {**paper, "contact_filtered": False},
        ),
        (
            "(b) off: contact shape d/a0 = 3 (the earlier assumption)",
            {"contact.d_over_a": 3.0},
            case.SPACINGS,
            "a wide patch (b = 1.5 a0) instead of the ellipse of the radii (d/a0 = 1.33)",
            paper,
        ),
        (
            "(c) off: wear read as the mean over the patch width",
            {},
            case.SPACINGS,
            "the library's growth exponent, the wear spread evenly over 2b",
            patch,
        ),
        (
            "sleeper distance 0.65 m (the line's nominal; the paper simulates 0.645 m)",
            {"track.spacing": 0.65},
            case.SPACINGS,
            "the sleeper bay 0.8 % longer",
            paper,
        ),
        (
            "all off: the earlier set-up (rigid, d/a0 = 3, 0.65 m, unfiltered, patch mean)",
            PREVIOUS_SETUP,
            case.SPACINGS,
            "the study before these inputs were taken from the paper",
            {**patch, "contact_filtered": False},
        ),
        (
            "band centre instead of band energy",
            {},
            case.SPACINGS,
            "each band read at its centre wavelength alone, not as the energy of its components",
            {**paper, "band_reading": "centre"},
        ),
        (
            "spin off (lateral creepage is 0 already)",
            {"contact.spin": 0.0},
            case.SPACINGS,
            "the tread-cone spin's share of the slip and wear",
            paper,
        ),
        (
            "one wheelset",
            {},
            None,
            "without the second wheelset: no local rail bending modes between the wheels",
            paper,
        ),
    ]
    if quick:
        return rows
    inertia = 0.5 * float(base.wheel.mass) * float(base.wheel.radius) ** 2
    return rows + [
        (
            "transient rolling off: steady FASTSIM (model.creep = fastsim, model.transient = false)",
            {"model.creep": "fastsim", "model.transient": False},
            case.SPACINGS,
            "quasi-steady creep: the patch's memory of the load removed",
            paper,
        ),
        (
            "steady FASTSIM times Carter/Barber functions (fastsim, transient = true, lag = paper)",
            {"model.creep": "fastsim"},
            case.SPACINGS,
            "the transient functions of the Carter model on the FASTSIM creep coefficients",
            paper,
        ),
        (
            "Carter's law, lag = paper",
            {"model.creep": "carter", "model.lag": "paper"},
            case.SPACINGS,
            "Afferrante & Ciavarella's model, wear at the patch centre shifted by exp(-i phi)",
            patch,
        ),
        (
            "Carter's law, lag = none",
            {"model.creep": "carter", "model.lag": "none"},
            case.SPACINGS,
            "Carter's law without a lag of the wear",
            patch,
        ),
        (
            "Carter's law, lag = trailing_edge",
            {"model.creep": "carter", "model.lag": "trailing_edge"},
            case.SPACINGS,
            "Carter's law with the wear lagging to the trailing edge, exp(+i phi)",
            patch,
        ),
        (
            "wheel inertia I_w -> inf (constant creepage)",
            {"wheel.inertia": float("inf")},
            case.SPACINGS,
            "the wheel's rotation cannot follow the force: the creepage is fixed by the drive",
            paper,
        ),
        (
            f"wheel inertia I_w = M R^2 / 2 = {inertia:.0f} kg m^2 (a uniform disc)",
            {"wheel.inertia": inertia},
            case.SPACINGS,
            "another rotational inertia, assumption (ours): the wheel's mass as a uniform disc",
            paper,
        ),
        (
            "contact patch fixed at its mean size (model.creep_patch = fixed)",
            {"model.creep_patch": "fixed"},
            case.SPACINGS,
            "the patch size does not follow the load: only the pressure does",
            paper,
        ),
        (
            "half the traction (27.5 kN per power unit)",
            {"contact.tractive_ratio": case.TRACTIVE_FORCE_PER_WHEEL / 2 / (mu * p0)},
            case.SPACINGS,
            "the paper's down-slope argument (Sec 2.2): less traction, less corrugation",
            paper,
        ),
        (
            f"static wheel load 90 kN (same traction force; ours is {p0 / 1e3:.0f} kN)",
            {
                "contact.normal_load": 90e3,
                "contact.tractive_ratio": case.TRACTIVE_FORCE_PER_WHEEL / (mu * 90e3),
            },
            case.SPACINGS,
            "the load is an assumption (ours): a heavier axle (18.3 t), a larger patch",
            paper,
        ),
        (
            "friction mu = 0.3 (same traction force)",
            {"contact.friction": 0.3, "contact.tractive_ratio": case.TRACTIVE_FORCE_PER_WHEEL / (0.3 * p0)},
            case.SPACINGS,
            "a lower friction coefficient, the slip zone larger for the same force",
            paper,
        ),
    ]


def ablations(system: System, quick: bool, progress, base_key: np.ndarray) -> tuple[Ablation, ...]:
    """The ablation rows: growth per wheelset passage in
    [`case.KEY_BANDS`][jaxcorr.validation.x2_case.KEY_BANDS]. system: the study's (with its grid); base_key:
    its own key-band growth (the first row, not recomputed)."""
    out = []
    for ingredient, updates, spacings, note, reading in ablation_cases(quick):
        if not updates and spacings == case.SPACINGS and reading == PAPER_READING:
            out.append(Ablation(ingredient, base_key, note))
            continue
        progress(f"ablation: {ingredient}")
        out.append(Ablation(ingredient, growth_per_pass(replace(system, updates), spacings, **reading), note))
    return tuple(out)


def run(
    quick: bool = False, progress: Callable[[str], None] | None = None, time_domain: bool = True
) -> Study:
    """The X2 study. quick: a 16 x 16 FASTSIM grid (instead of 32 x 32) and the first eleven ablations (the
    inputs from the paper switched off one at a time, the band reading, the spin, one wheelset);
    time_domain: False leaves out the time-domain forecast (the linear study alone)."""
    progress = progress or (lambda msg: None)
    system = case.system()
    if quick:
        system = replace(system, {"model.creep_grid": 16})
    progress("linear forecast")
    fc, levels = linear_spectra(system)
    progress("contact-force spectra")
    spectra = force_spectra(system)
    progress("comparison")
    rows = statements(system, fc, spectra)
    abl = ablations(system, quick, progress, spectra["key_growth_per_pass"])
    td_spectra, td_rows, td_extra = (), (), {}
    if time_domain:
        progress("time domain")
        td_spectra, td_rows, td_extra = x2_timedomain.run(quick, progress, years=case.YEARS)
    return Study(
        name="x2",
        title="X2 line, 200 km/h, power bogie 2.9 m (Johansson & Nielsen 2007): linear"
        + (" and time-domain forecasts" if time_domain else " forecast")
        + ", years 0-6",
        spectra=(levels, *td_spectra),
        statements=tuple(
            r._replace(ours=f"{model}: {r.ours}")
            for model, group in (("linear", rows), ("time domain", td_rows))
            for r in group
        ),
        key_wavelengths=band_wavelengths(case.KEY_BANDS),
        ablations=abl,
        marks=(GROWS, UNDERESTIMATED),
        extra={**spectra, **td_extra, "db_per_neper": np.asarray(DB_PER_NEPER)},
    )


__all__ = [
    "FIELD_LEVEL_DB",
    "FREQ_HZ",
    "PAPER_BOGIE_MODES_HZ",
    "PAPER_READING",
    "PAPER_TRACK_RESONANCES_HZ",
    "PAPER_WEAR_PEAKS_M",
    "PREVIOUS_SETUP",
    "TRACK_FREQ_HZ",
    "ablation_cases",
    "ablations",
    "check_wear_reading",
    "core",
    "force_spectra",
    "growth_per_pass",
    "linear_spectra",
    "run",
    "statements",
    "study_passages",
]
