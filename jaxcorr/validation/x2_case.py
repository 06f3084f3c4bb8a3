"""The set-up of the X2 field study: A. Johansson and J. C. O. Nielsen (2007), "Rail corrugation growth -
influence of powered wheelsets with wheel tread irregularities", Wear 262, 1296-1307.

The line: tangent track, UIC60 900A rails inclined 1:30 on Pandrol fastenings and concrete monobloc
sleepers (250 kg) at 0.65 m on ballast (Sec 2.2, Tables A.1-A.2: the `x2_uic60` preset); one-way
traffic of X2 trains at 200 km/h (Sec 2.2). Only the powered wheelsets of the X2 power units are
simulated (Sec 5.2.1): a bogie of two rigid wheelsets of 1390 kg, 2.9 m apart (Sec 5.1), on round
wheels with the new S1002 profile (Sec 3.2), each wheelset exerting a quarter of the 55 kN traction of
one power unit (Sec 2.2: the maximum traction on the 10 per mille up-slopes at Vretstorp and
Sodertalje). Wear by Archard's law with k_w = 1e-4, H = 2.65 GPa and mu = 0.4 (Sec 5.2.1, eq 3). The
initial rail roughness is the ISO 3095 limit spectrum (Sec 3.2, Sec 5.2.1).

Every value the paper does not give is marked "assumption (ours)" with the reason. SI units.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from ..curving_cases import X2_CONTACT_ANGLE, X2_ROLLING_RADIUS
from ..evolution import VehicleClass
from ..params import System, replace
from ..presets import load_preset
from ..roughness import band_wavelengths, iso3095_limit, synthetic_profile
from ..wear import ArchardWear

SPEED = 200.0 / 3.6
"""Train speed (m/s): 200 km/h, the operating speed of the X2 trains on the sites (Sec 2.2, Sec 5)."""

SPACINGS = (0.0, 2.9)
"""Positions of the two wheelsets of the X2 power bogie along the rail (m), the leading one at 0: axle
distance 2.9 m (Sec 5.1)."""

BANDS = tuple(range(3, 16))
"""One-third-octave band indices k the study reports (lambda_k = 0.01 * 10^(k/10) m): k = 3 ... 15,
20.0 mm to 316 mm, the initial irregularity interval 2.0-31.6 cm of the paper's simulations (Sec 3.2,
Fig 13); it covers 20-200 mm."""

KEY_BANDS = (5, 6, 7, 8)
"""The bands of the ablations: 31.5, 40, 50 and 63 mm, the 3-7 cm of the paper's broad peak (Fig 13)."""

YEARS = 6
"""Simulated years of X2 traffic (Fig 13)."""

TRACTIVE_FORCE_PER_WHEEL = 55e3 / 4 / 2
"""N: 55 kN of one power unit over its four powered wheelsets (Sec 2.2), shared by the two wheels of a
wheelset (6875 N); the preset's `contact.tractive_ratio` is this over mu P0."""

SPIN = math.sin(X2_CONTACT_ANGLE) / X2_ROLLING_RADIUS
"""Spin creepage (1/m) of a centred wheelset on tangent track, sin(gamma) / r (Kalker's kinematics,
[`jaxcorr.curving_cases.x2_creepages`][jaxcorr.curving_cases.x2_creepages]): rolling radius r = 3.46 m / (2
pi) = 0.551 m (Sec 5.2.1: one wheel circumference is 3.46 m); contact angle gamma = atan(1/30), assumption
(ours): a new S1002 wheel (Sec 3.2) on UIC60 inclined 1:30 (Table A.1) touches near the crown of the rail,
where the rail's surface is inclined by the rail inclination; the paper gives no contact angle. 0.0605 1/m.
The right rail has the opposite sign; the longitudinal results are symmetric in it, so one rail is
computed."""

LATERAL_CREEPAGE = 0.0
"""Lateral creepage (-) of a centred wheelset on tangent track (no yaw, no lateral velocity: Sec 5.2.2
reports a lateral motion of the contact of about 0.1 mm only). Assumption (ours): the paper's wheelsets
hunt slightly; we take the centred mean."""

WHEELSET_PASSES_PER_YEAR = 2 * 44_000 / 4
"""Powered wheelset passages over the rail per year: 44,000 bogie passages in 4 years of X2 traffic (Sec
5.2.2, from the 2005 train schedule of the line, Sec 5.2.1), two powered wheelsets per bogie: 22,000."""


def system(**updates: Any) -> System:
    """The study's system: the `x2_uic60` preset (Tables A.1-A.2, Sec 5.1) with the linearised transient
    FASTSIM creep law (`model.creep = "transient_fastsim"`; the paper computes its wear with FASTSIM and
    Archard's law, Sec 1 and 4, in the time domain), the lateral creepage and spin of
    [`LATERAL_CREEPAGE`][jaxcorr.validation.x2_case.LATERAL_CREEPAGE] and
    [`SPIN`][jaxcorr.validation.x2_case.SPIN], and the tractive force of
    [`TRACTIVE_FORCE_PER_WHEEL`][jaxcorr.validation.x2_case.TRACTIVE_FORCE_PER_WHEEL]. updates: {"path":
    value} overrides on top (e.g. `system(**{"contact.spin": 0.0})`; dotted paths need the dict form)."""
    base = load_preset("x2_uic60")
    study = {
        "model.creep": "transient_fastsim",
        "contact.spin": SPIN,
        "contact.lateral_creepage": LATERAL_CREEPAGE,
        "contact.tractive_ratio": TRACTIVE_FORCE_PER_WHEEL
        / (base.contact.friction * base.contact.normal_load),
    }
    return replace(replace(base, study), dict(updates)) if updates else replace(base, study)


def wear_law() -> ArchardWear:
    """Archard's law of Sec 4 (eq 3): k_w = 1.0e-4 and rail hardness H = 2.65 GPa (Sec 5.2.1); rail density
    7800 kg/m^3 (`jaxcorr.wear.RAIL_DENSITY`; it cancels in the depth)."""
    return ArchardWear(wear_coefficient=1.0e-4, hardness=2.65e9)


def passes_per_year() -> float:
    """Powered wheelset passages per year over the rail
    ([`WHEELSET_PASSES_PER_YEAR`][jaxcorr.validation.x2_case.WHEELSET_PASSES_PER_YEAR], 22,000)."""
    return WHEELSET_PASSES_PER_YEAR


def vehicle_class(
    sys: System | None = None,
    spacings: tuple[float, ...] | None = SPACINGS,
    passes_per_year: float | None = None,
) -> VehicleClass:
    """The X2 power bogie as a forecast class: one speed ([`SPEED`][jaxcorr.validation.x2_case.SPEED]),
    wheelsets at `spacings` (m; None: independent wheelsets). sys: default
    [`system`][jaxcorr.validation.x2_case.system]; passes_per_year: wheelset passages a year, default
    [`WHEELSET_PASSES_PER_YEAR`][jaxcorr.validation.x2_case.WHEELSET_PASSES_PER_YEAR]."""
    return VehicleClass(
        system=system() if sys is None else sys,
        speeds=(SPEED,),
        weights=(1.0,),
        passes_per_year=WHEELSET_PASSES_PER_YEAR if passes_per_year is None else passes_per_year,
        name="X2 power bogie",
        spacings=spacings,
    )


def initial_levels(bands=BANDS) -> np.ndarray:
    """Initial rail roughness (dB re 1 um) per band: the ISO 3095 limit spectrum (Sec 3.2, Fig 3a), shape
    (n_bands,). Unfiltered: the paper filters the profile by the contact length before its simulation;
    the linear model holds the contact's filtering in its creep law, so the spectrum is taken as is."""
    return iso3095_limit(bands)


def initial_profile(seed: int = 0, length: float = 25 * 0.65, spacing: float = 1e-3) -> tuple:
    """A random-phase initial rail profile with the levels of
    [`initial_levels`][jaxcorr.validation.x2_case.initial_levels] in
    [`BANDS`][jaxcorr.validation.x2_case.BANDS]
    ([`jaxcorr.roughness.synthetic_profile`][jaxcorr.roughness.synthetic_profile]): (x, z), m, shape (n,)
    each, n = length / spacing. Default length: 25 sleeper bays (the wear evaluation length of Fig 9)."""
    return synthetic_profile(initial_levels(BANDS), BANDS, length, spacing, seed=seed)


def band_centres(bands=BANDS) -> np.ndarray:
    """The centre wavelengths (m) of `bands`."""
    return band_wavelengths(bands)


__all__ = [
    "BANDS",
    "KEY_BANDS",
    "LATERAL_CREEPAGE",
    "SPACINGS",
    "SPEED",
    "SPIN",
    "TRACTIVE_FORCE_PER_WHEEL",
    "WHEELSET_PASSES_PER_YEAR",
    "YEARS",
    "band_centres",
    "initial_levels",
    "initial_profile",
    "passes_per_year",
    "system",
    "vehicle_class",
    "wear_law",
]
