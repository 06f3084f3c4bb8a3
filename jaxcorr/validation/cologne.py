"""The Cologne Egg field study: Z. Wang, Z. Lei, Y. Zhao, Y. Xu (2020), "Rail corrugation characteristics of
Cologne Egg fastener section in small radius curve", Shock and Vibration.

The field: a metro type A vehicle at about 40 km/h in a 350 m curve on slab track with Cologne Egg
fasteners; the inner rail corrugates at 20, 31.5 and 63-80 mm (Sec 2, Fig 1b), the outer rail hardly
(Sec 1, 5.2); the paper's simulated inner-rail wear grows fastest at 142, 177, 355 and 560 Hz (Sec 5.3,
Fig 17), near the modes of its wheelset-track model at 141.7, 173.8, 355.1 and 558.9 Hz (Fig 16).

What this module computes (docs/validation_cologne.md):

- the growth exponent per wheelset passage r(f) of the leading wheelset on each rail, 20-600 Hz, with
  the `metro_cologne_egg` preset and the contact of [`cologne_case`][jaxcorr.validation.cologne_case]
  (steady-curving creepages), the energy wear law of the paper's eq 5 (K = 1e-9 kg/J,
  [`jaxcorr.wear.EnergyWear`][jaxcorr.wear.EnergyWear]) and the linearised transient FASTSIM (`model.creep =
  "transient_fastsim"`: the only creep law of the library that carries the lateral creepage and the spin of a
  curving wheel into the transient contact, with the wear deposited where the mechanics puts it), on the Hertz
  (elliptic) pressure (`cologne_case.PRESSURE`);
- the one-third-octave band growth: the mean of r over the band (log-spaced wavelengths), and a
  forecast by year 0..6 of the band levels from the ISO 3095 limit spectrum under an assumed traffic
  (assumption (ours): the paper gives none), with the leading and the trailing wheelsets of each bogie
  as two classes ([`jaxcorr.evolution.VehicleClass`][jaxcorr.evolution.VehicleClass]), each with its own
  creepages;
- the statements of the paper with our numbers, and the ablations in the key bands 20, 31.5, 63, 80 mm.
"""

from __future__ import annotations

import dataclasses
import time
from collections.abc import Callable

import numpy as np

from ..band_energy import component_wavelengths
from ..bogie import contact_force_matrix
from ..evolution import DB_PER_NEPER, VehicleClass, class_exponents
from ..params import System, replace
from ..receptances.wheel import wheel_receptance
from ..roughness import band_wavelengths, iso3095_limit
from ..wear import EnergyWear
from .cologne_case import SPEED, rail_contacts, rail_system
from .common import Ablation, BandLevels, Statement, Study
from .peaks import local_maxima, nearest_peaks

LAW = EnergyWear(coefficient=1e-9)  # kg/J, the paper's eq 5 (K = 1e-9 kg/(N m)); rho = 7800 kg/m^3 (eq 6)
BANDS = np.arange(2, 15)  # one-third-octave bands 15.8 mm ... 251 mm (44-700 Hz at 40 km/h)
KEY_WAVELENGTHS = np.array([0.020, 0.0315, 0.063, 0.080])  # m, the paper's corrugation (Sec 2, Fig 1b)
PAPER_FREQUENCIES = np.array([142.0, 177.0, 355.0, 560.0])  # Hz, wear growth peaks (Sec 5.3, Fig 17)
PAPER_MODES = np.array([141.7, 173.8, 355.1, 558.9])  # Hz, modes of Fig 16
PAPER_P2 = 35.1  # Hz, the basic frequency of the inner-rail wear, the P2 resonance (Sec 5.3, Fig 14)
YEARS = 6
# assumption (ours): 200 trains a day on the track, 6 cars of 4 wheelsets (a type A metro train), every day
TRAINS_PER_YEAR = 200 * 365
WHEELSETS_PER_BOGIE = 2
BOGIES_PER_TRAIN = 12
PEAK_TOLERANCE = 0.05  # a growth peak within 5 % of the paper's frequency counts as the same peak
MARKS = ((0.019, 0.021, "20 mm"), (0.030, 0.033, "31.5 mm"), (0.063, 0.080, "63-80 mm"))


def _no_modes(system: System) -> System:
    return replace(
        system, {"wheel.modal_frequencies_hz": (), "wheel.modal_damping": (), "wheel.modal_masses": ()}
    )


def band_grid(bands: np.ndarray, points: int) -> np.ndarray:
    """Wavelengths (m), shape (n_bands, points): `points` log-spaced values inside each band's edges
    (cell centres, so that their mean is the band mean of a function smooth on the grid), the components
    of the forecast's energy reading
    ([`jaxcorr.band_energy.component_wavelengths`][jaxcorr.band_energy.component_wavelengths])."""
    return component_wavelengths(band_wavelengths(bands), int(points))


def band_growth(system: System, bands: np.ndarray, points: int) -> np.ndarray:
    """Growth exponent per passage of `system` at 40 km/h averaged over each band, shape (n_bands,)."""
    lam = band_grid(bands, points)
    traffic = (VehicleClass(system, (SPEED,), (1.0,), 1.0),)
    return np.asarray(class_exponents(traffic, lam.ravel(), LAW)[0]).reshape(lam.shape).mean(axis=1)


def growth_spectrum(system: System, frequencies: np.ndarray) -> np.ndarray:
    """Growth exponent per passage at 40 km/h at the passing frequencies `frequencies` (Hz)."""
    traffic = (VehicleClass(system, (SPEED,), (1.0,), 1.0),)
    return np.asarray(class_exponents(traffic, SPEED / np.asarray(frequencies), LAW)[0])


def coupled_resonances(system: System, frequencies: np.ndarray) -> np.ndarray:
    """Frequencies (Hz) of the peaks of one wheel's contact force per unit roughness |P1/Delta| =
    1/|H_r + H_w + 1/k_H| on the grid `frequencies`: the resonances of the wheel on the track."""
    m = np.abs(np.asarray(contact_force_matrix(system, 2 * np.pi * frequencies, (0.0,)))[:, 0, 0])
    return local_maxima(frequencies, m)


def wheel_resonances(system: System, frequencies: np.ndarray) -> np.ndarray:
    """Frequencies (Hz) of the peaks of the wheel's receptance |H_w| on the grid `frequencies`."""
    return local_maxima(
        frequencies, np.abs(np.asarray(wheel_receptance(system.wheel, 2 * np.pi * frequencies)))
    )


def _fmt_hz(values) -> str:
    return ", ".join(f"{v:.4g}" for v in np.atleast_1d(values)) + " Hz"


def _fmt_mm(values) -> str:
    return ", ".join(f"{1e3 * v:.3g}" for v in np.atleast_1d(values)) + " mm"


def run(quick: bool = False, progress: Callable[[str], None] | None = None) -> Study:
    """The Cologne Egg study (module docstring). quick: FASTSIM grid 16 instead of 32, 3 instead of 9
    wavelengths per band, 5 Hz instead of 1 Hz steps of the growth spectrum; same statements and rows.
    The numbers of docs/validation_cologne.md are in double precision (`jax_enable_x64`, which the
    command line switches on; the library does not switch it on by itself)."""
    say = progress or (lambda msg: None)
    t0 = time.perf_counter()
    grid, points, df = (16, 3, 5.0) if quick else (32, 9, 1.0)
    contacts = [rail_contacts(0), rail_contacts(1)]
    lead = {k: rail_system(v, grid=grid) for k, v in contacts[0].items()}
    trail = {k: rail_system(v, grid=grid) for k, v in contacts[1].items()}
    say(f"contacts ({time.perf_counter() - t0:.1f} s)")

    freqs = np.arange(20.0, 600.0 + df / 2, df)
    spectrum = {k: growth_spectrum(s, freqs) for k, s in lead.items()}
    say(f"growth spectra ({time.perf_counter() - t0:.1f} s)")

    # forecast: leading and trailing wheelsets, half of the wheelset passages each
    per_class = TRAINS_PER_YEAR * BOGIES_PER_TRAIN
    lam = band_grid(BANDS, points)
    initial = iso3095_limit(BANDS)
    spectra, band_rows = [], {}
    for rail in ("inner", "outer"):
        traffic = (
            VehicleClass(lead[rail], (SPEED,), (1.0,), float(per_class), "leading wheelsets"),
            VehicleClass(trail[rail], (SPEED,), (1.0,), float(per_class), "trailing wheelsets"),
        )
        r = np.asarray(class_exponents(traffic, lam.ravel(), LAW)).reshape(2, *lam.shape).mean(axis=2)
        band_rows[rail] = r
        annual = per_class * r.sum(axis=0)
        years = np.arange(YEARS + 1, dtype=float)
        levels = initial[None, :] + DB_PER_NEPER * annual[None, :] * years[:, None]
        spectra.append(
            BandLevels("linear", rail, BANDS.copy(), band_wavelengths(BANDS), levels, r.mean(axis=0))
        )
    say(f"forecast ({time.perf_counter() - t0:.1f} s)")

    # ablations in the key bands (leading wheelset, inner rail unless said)
    key_bands = np.round(10 * np.log10(KEY_WAVELENGTHS / 0.01)).astype(int)
    inner, outer = lead["inner"], lead["outer"]
    c_in, c_out = contacts[0]["inner"], contacts[0]["outer"]

    def key(system: System) -> np.ndarray:
        return band_growth(system, key_bands, points)

    carter = replace(inner, {"model.creep": "carter"})
    rows = [
        ("the study: inner rail, leading wheelset, transient FASTSIM", inner, ""),
        ("outer-rail contact on the inner rail (= the outer rail: both share one track)", outer, ""),
        ("Carter's law (longitudinal only), lag = paper", carter, ""),
        ("Carter's law, lag = none", replace(carter, {"model.lag": "none"}), ""),
        ("Carter's law, lag = trailing_edge", replace(carter, {"model.lag": "trailing_edge"}), ""),
        (
            "lateral creepage and spin off (same xi, tau from FASTSIM)",
            rail_system(dataclasses.replace(c_in, eta=0.0, phi=0.0), grid=grid),
            "",
        ),
        (
            "outer spin on the inner rail",
            rail_system(dataclasses.replace(c_in, phi=c_out.phi), grid=grid),
            "",
        ),
        (
            "outer load and contact shape on the inner rail",
            rail_system(
                dataclasses.replace(c_in, normal_load=c_out.normal_load, d_over_a=c_out.d_over_a), grid=grid
            ),
            "",
        ),
        ("modes of Fig 16 off (the rigid wheelset on its suspension)", _no_modes(inner), ""),
        ("Kalker's parabolic pressure in FASTSIM", rail_system(c_in, grid=grid, pressure="parabolic"), ""),
        ("trailing wheelset, inner rail", trail["inner"], ""),
    ]
    key_growth = [key(s) for _, s, _ in rows]
    study_key = key_growth[0]
    notes = []
    for (name, _, _), g in zip(rows, key_growth, strict=True):
        ratio = g / study_key
        notes.append("x study: " + ", ".join(f"{v:.3g}" for v in ratio) if name != rows[0][0] else "")
    ablations = tuple(
        Ablation(name, g, note) for (name, _, _), g, note in zip(rows, key_growth, notes, strict=True)
    )
    say(f"ablations ({time.perf_counter() - t0:.1f} s)")

    # statements
    f_fine = np.arange(20.0, 700.0, 0.25)
    wheel_peaks = wheel_resonances(inner, f_fine)
    coupled = coupled_resonances(inner, f_fine)
    coupled_rigid = coupled_resonances(_no_modes(inner), f_fine)
    band_in = spectra[0].growth_per_pass
    wl = band_wavelengths(BANDS)
    band_peaks = local_maxima(wl, band_in)
    # a band maximum at either end of the range counts too
    band_peaks = np.concatenate(
        [
            band_peaks,
            wl[[0]] if band_in[0] > band_in[1] else [],
            wl[[-1]] if band_in[-1] > band_in[-2] else [],
        ]
    )
    mid = (freqs >= 100.0) & (freqs <= 600.0)
    peaks_in = local_maxima(freqs[mid], spectrum["inner"][mid])
    near = nearest_peaks(peaks_in, PAPER_FREQUENCIES)
    low = freqs < 100.0
    p2_growth = freqs[low][np.argmax(spectrum["inner"][low])]
    key_in, key_out = key_growth[0], key_growth[1]
    target_bands = {3: "20 mm", 5: "31.5 mm", 8: "63 mm", 9: "80 mm"}
    found = [k for k in target_bands if np.any(np.isclose(band_peaks, band_wavelengths(k)))]
    statements = (
        Statement(
            "inner rail corrugation wavelengths (Sec 2, Fig 1b)",
            "20, 31.5, 63-80 mm",
            "band maxima of the inner growth at " + _fmt_mm(np.sort(band_peaks)),
            bool(3 in found and 5 in found and (8 in found or 9 in found)),
            "one-third-octave band means of the growth per wheelset passage (leading and trailing)",
        ),
        Statement(
            "wear growth peak frequencies on the inner rail (Sec 5.3, Fig 17)",
            _fmt_hz(PAPER_FREQUENCIES),
            "nearest growth peaks " + _fmt_hz(near) + "; all peaks 100-600 Hz: " + _fmt_hz(peaks_in),
            bool(np.all(np.abs(near - PAPER_FREQUENCIES) <= PEAK_TOLERANCE * PAPER_FREQUENCIES)),
            f"leading wheelset, {df:g} Hz steps; the same peak within {100 * PEAK_TOLERANCE:g} %",
        ),
        Statement(
            "the inner rail corrugates, the outer hardly (Sec 1, 5.1-5.2)",
            "inner grows, outer uniform wear",
            "outer/inner growth in 20, 31.5, 63, 80 mm: " + ", ".join(f"{v:.3g}" for v in key_out / key_in),
            bool(np.all(key_out < key_in)),
            "leading wheelset; both rails share the track model, they differ by their contacts only",
        ),
        Statement(
            "modes of the wheelset-track model (Sec 5.3, Fig 16): peaks of the wheel receptance",
            _fmt_hz(PAPER_MODES),
            _fmt_hz(nearest_peaks(wheel_peaks, PAPER_MODES)),
            bool(
                np.all(np.abs(nearest_peaks(wheel_peaks, PAPER_MODES) - PAPER_MODES) <= 0.005 * PAPER_MODES)
            ),
            "carried as wheel modes with assumed modal masses (710 kg) and damping (0.01)",
        ),
        Statement(
            "the same modes as resonances of the wheel on the track (contact force per unit roughness)",
            _fmt_hz(PAPER_MODES),
            _fmt_hz(nearest_peaks(coupled, PAPER_MODES)),
            bool(
                np.all(
                    np.abs(nearest_peaks(coupled, PAPER_MODES) - PAPER_MODES) <= PEAK_TOLERANCE * PAPER_MODES
                )
            ),
            "the track's compliance lowers the wheel modes; it depends on the assumed modal masses",
        ),
        Statement(
            "the basic frequency of the inner-rail wear, the P2 resonance (Sec 5.3, Fig 14)",
            f"{PAPER_P2:g} Hz",
            f"growth maximum below 100 Hz at {p2_growth:.4g} Hz; contact-force resonance "
            f"{nearest_peaks(coupled, np.array([PAPER_P2]))[0]:.4g} Hz "
            f"({nearest_peaks(coupled_rigid, np.array([PAPER_P2]))[0]:.4g} Hz without the added modes)",
            bool(abs(p2_growth - PAPER_P2) <= PEAK_TOLERANCE * PAPER_P2),
            "",
        ),
        Statement(
            "the inner rail vibrates more than the outer at the modes (Sec 5.3)",
            "inner > outer",
            "one vertical track model for both rails",
            None,
            "the model has no second rail and no lateral dynamics",
        ),
    )
    say(f"statements ({time.perf_counter() - t0:.1f} s)")
    extra = {
        "frequency_hz": freqs,
        "growth_inner": spectrum["inner"],
        "growth_outer": spectrum["outer"],
        "band_growth_inner_by_class": band_rows["inner"],
        "band_growth_outer_by_class": band_rows["outer"],
    }
    return Study(
        name="cologne",
        title="Cologne Egg curve, R = 350 m, 40 km/h: linear model with transient FASTSIM, ISO 3095 start",
        spectra=tuple(spectra),
        statements=statements,
        key_wavelengths=KEY_WAVELENGTHS.copy(),
        ablations=ablations,
        marks=MARKS,
        extra=extra,
    )


__all__ = [
    "BANDS",
    "KEY_WAVELENGTHS",
    "LAW",
    "PAPER_FREQUENCIES",
    "PAPER_MODES",
    "band_grid",
    "band_growth",
    "coupled_resonances",
    "growth_spectrum",
    "run",
    "wheel_resonances",
]
