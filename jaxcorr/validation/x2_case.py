"""The set-up of the X2 field study: A. Johansson and J. C. O. Nielsen (2007), "Rail corrugation growth -
influence of powered wheelsets with wheel tread irregularities", Wear 262, 1296-1307.

The line: tangent track, UIC60 900A rails inclined 1:30 on Pandrol fastenings and concrete monobloc
sleepers (250 kg) at 0.65 m on ballast (Sec 2.2, Tables A.1-A.2: the `x2_uic60` preset); one-way
traffic of X2 trains at 200 km/h (Sec 2.2). Only the powered wheelsets of the X2 power units are
simulated (Sec 5.2.1): a bogie of two rigid wheelsets of 1390 kg, 2.9 m apart (Sec 5.1), on round
wheels with the new S1002 profile (Sec 3.2), each wheelset exerting a quarter of the 55 kN traction of
one power unit (Sec 2.2: the maximum traction on the 10 per mille up-slopes at Vretstorp and
Sodertalje). Wear by Archard's law with k_w = 1e-4, H = 2.65 GPa and mu = 0.4 (Sec 5.2.1, eq 3). The
initial rail roughness is the ISO 3095 limit spectrum (Sec 3.2, Sec 5.2.1), contact-filtered over the
Hertz patch length (Sec 3.2); the Hertz ellipse is that of the wheel radius and the UIC60 head radius; the
sleepers stand 0.645 m apart as in the paper's simulations (Sec 5.1); the running surface moves along the
rail by the section's rotation, the rail's axial motion held at zero (Sec 3.1).

Every value the paper does not give is marked "assumption (ours)" with the reason. SI units.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from .. import contact
from ..band_energy import DEFAULT_COMPONENTS, component_wavelengths
from ..curving_cases import X2_CONTACT_ANGLE, X2_ROLLING_RADIUS
from ..evolution import VehicleClass
from ..params import System, replace
from ..presets import load_preset
from ..roughness import band_wavelengths, contact_filter, iso3095_limit, synthetic_profile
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


RAIL_HEAD_RADIUS = 0.3
"""m: the crown radius of the UIC60 (60E1) rail head, 300 mm (EN 13674-1). The paper names the profile
(UIC60, Sec 3.2, Table A.1) but gives no radius: this value is the profile's, not the paper's."""

SLEEPER_SPACING = 0.645
"""m: the sleeper distance of the paper's simulations (Sec 5.1: "30 sleeper bays, sleeper distance 0.645
m"); the line's nominal distance is 0.65 m (Sec 2.2, the `x2_uic60` preset's `track.spacing`)."""

RAIL_LONGITUDINAL = "rotation"
"""`model.rail_longitudinal` of the study: the running surface moves along the rail by the section's
rotation times the head height, u_s = h ψ, with the rail's axial motion held at zero. Our reading of the
paper: its rail is a Rayleigh-Timoshenko-Saint-Venant beam whose sections rotate (Sec 3.1; Table A.2
supports that rotation about the lateral axis, φ_Y), the contact is searched on the rail head's surface
(Sec 3.3), and "longitudinal and lateral track displacements are constrained to zero in the present
application" (Sec 3.1)."""

WEAR_READINGS = ("centre_line", "patch_mean")
"""Where the study reads the rail's wear: on the centre line of the running band (the default: the paper
maps the wear of each FASTSIM strip onto the rail mesh, Sec 4, and its contact reads the rail there), or
the mean over the patch width 2b (the library's growth exponent)."""


def hertz_d_over_a(wheel_radius: float, rail_head_radius: float = RAIL_HEAD_RADIUS) -> float:
    """The contact shape d/a0 = 2b/a0 (-) of the wheel's rolling radius R and the rail head's transverse
    radius R_r (m, both > 0; the wheel's tread taken as straight across the rail, the new S1002 near its
    taping line, an assumption (ours)), in the Hertz model of
    [`jaxcorr.contact.geometry`][jaxcorr.contact.geometry] (eq 14 of Afferrante & Ciavarella 2009, a/b =
    (R/R_r)^(2/3)): d/a0 = 2 (R_r/R)^(2/3). With it the geometry's R_e = sqrt(R R_r), the exact Hertz
    equivalent radius of the two curvatures. R = 0.551 m, R_r = 0.3 m: 1.334 (a0 = 7.3 mm, b = 4.9 mm
    at 81 kN)."""
    for name, value in (("wheel_radius", wheel_radius), ("rail_head_radius", rail_head_radius)):
        if not (math.isfinite(value) and value > 0):
            raise ValueError(f"{name} = {value!r} m must be finite and > 0")
    return 2.0 * (rail_head_radius / wheel_radius) ** (2.0 / 3.0)


PAPER_TABLE_VALUES = (
    (
        "A.1",
        "bending stiffness about the lateral axis EI_Y",
        6.41e6,
        "N m^2",
        "rail.youngs_modulus*rail.second_moment",
    ),
    ("A.1", "bending stiffness about the vertical axis EI_Z", 1.08e6, "N m^2", None),
    ("A.1", "Saint-Venant torsional stiffness GK_V", 0.18e6, "N m^2", None),
    ("A.1", "mass distribution", 60.0, "kg/m", "rail.mass_per_length"),
    ("A.1", "cross-section area", 7.69e-3, "m^2", "rail.area"),
    ("A.1", "Young's modulus", 210e9, "Pa", "rail.youngs_modulus"),
    ("A.1", "Poisson's ratio", 0.3, "-", "rail.poisson_ratio"),
    ("A.1", "rail inclination", 1 / 30, "-", None),
    ("A.2", "pad stiffness k_p, Z", 120e6, "N/m", "track.pad_stiffness"),
    ("A.2", "pad stiffness k_p, phi_Y", 225e3, "N m/rad", None),
    ("A.2", "ballast stiffness k_b, Z", 140e6, "N/m", "track.ballast_stiffness"),
    ("A.2", "ballast stiffness k_b, phi_Y", 915e3, "N m/rad", None),
    ("A.2", "pad damping c_p, Z", 16.0e3, "N s/m", "track.pad_damping"),
    ("A.2", "pad damping c_p, phi_Y", 30.0, "N m s/rad", None),
    ("A.2", "ballast damping c_b, Z", 165e3, "N s/m", "track.ballast_damping"),
    ("A.2", "ballast damping c_b, phi_Y", 1080.0, "N m s/rad", None),
    ("A.2", "sleeper mass m_s, Z", 125.0, "kg", "track.sleeper_mass"),
    ("A.2", "sleeper inertia m_s, phi_Y", 2.0, "kg m^2", None),
    ("Sec 5.1", "sleeper distance of the simulations", 0.645, "m", "track.spacing"),
)
"""Every value of the paper's Tables A.1-A.2, with the rail inclination and the simulations' sleeper
distance: (table, quantity, the paper's value, unit, the system path that carries it or None where the model
has no such parameter; a product of two paths is written with `*`)."""


def table_check(sys: System | None = None) -> list[tuple]:
    """The paper's values of [`PAPER_TABLE_VALUES`][jaxcorr.validation.x2_case.PAPER_TABLE_VALUES] beside
    those of `sys` (default [`system`][jaxcorr.validation.x2_case.system]) and of the `x2_uic60` preset:
    rows (table, quantity, unit, paper, study value or None, preset value or None, agrees: True / False /
    None where the model has no such parameter). The rail inclination enters as the contact angle of
    [`SPIN`][jaxcorr.validation.x2_case.SPIN]; it is compared with atan(1/30)."""
    from ..params import get

    study, preset = system() if sys is None else sys, load_preset("x2_uic60")

    def value(s, path):
        out = 1.0
        for part in path.split("*"):
            out *= float(get(s, part))
        return out

    rows = []
    for table, quantity, paper, unit, path in PAPER_TABLE_VALUES:
        if quantity == "rail inclination":
            ours = math.tan(X2_CONTACT_ANGLE)
            rows.append((table, quantity, unit, paper, ours, None, math.isclose(ours, paper, rel_tol=1e-9)))
            continue
        if path is None:
            rows.append((table, quantity, unit, paper, None, None, None))
            continue
        a, b = value(study, path), value(preset, path)
        rows.append((table, quantity, unit, paper, a, b, math.isclose(a, paper, rel_tol=1e-3)))
    return rows


def system(**updates: Any) -> System:
    """The study's system: the `x2_uic60` preset (Tables A.1-A.2, Sec 5.1) with the linearised transient
    FASTSIM creep law (`model.creep = "transient_fastsim"`; the paper computes its wear with FASTSIM and
    Archard's law, Sec 1 and 4, in the time domain), the lateral creepage and spin of
    [`LATERAL_CREEPAGE`][jaxcorr.validation.x2_case.LATERAL_CREEPAGE] and
    [`SPIN`][jaxcorr.validation.x2_case.SPIN], the tractive force of
    [`TRACTIVE_FORCE_PER_WHEEL`][jaxcorr.validation.x2_case.TRACTIVE_FORCE_PER_WHEEL], the Hertz ellipse of
    the wheel and rail head radii ([`hertz_d_over_a`][jaxcorr.validation.x2_case.hertz_d_over_a]), the
    simulations' sleeper distance [`SLEEPER_SPACING`][jaxcorr.validation.x2_case.SLEEPER_SPACING] and the
    rail of [`RAIL_LONGITUDINAL`][jaxcorr.validation.x2_case.RAIL_LONGITUDINAL]. updates: {"path": value}
    overrides on top (e.g. `system(**{"contact.spin": 0.0})`; dotted paths need the dict form; the
    preset's own values back: `{"contact.d_over_a": 3.0, "track.spacing": 0.65,
    "model.rail_longitudinal": "rigid"}`)."""
    base = load_preset("x2_uic60")
    study = {
        "model.creep": "transient_fastsim",
        "model.rail_longitudinal": RAIL_LONGITUDINAL,
        "contact.spin": SPIN,
        "contact.lateral_creepage": LATERAL_CREEPAGE,
        "contact.tractive_ratio": TRACTIVE_FORCE_PER_WHEEL
        / (base.contact.friction * base.contact.normal_load),
        "contact.d_over_a": hertz_d_over_a(float(base.wheel.radius)),
        "track.spacing": SLEEPER_SPACING,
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


def contact_length(sys: System | None = None) -> float:
    """The length 2 a0 (m) of the Hertz patch along the rail under the static wheel load of `sys` (default
    [`system`][jaxcorr.validation.x2_case.system]): the window of the paper's contact filter (Sec 3.2:
    "successive averaging of the irregularity with a distance corresponding to the longitudinal length of
    the Hertzian contact patch for the current axle load")."""
    return float(2 * contact.geometry(system() if sys is None else sys).a0)


def _check_filter(contact_filtered):
    if contact_filtered not in (True, False):
        raise ValueError(f"contact_filtered = {contact_filtered!r} must be True or False")


def initial_levels(bands=BANDS, contact_filtered: bool = True, sys: System | None = None) -> np.ndarray:
    """Initial rail roughness (dB re 1 um) per band, shape (n_bands,): the ISO 3095 limit spectrum (Sec 3.2,
    Sec 5.2.1), contact-filtered as the paper does (Sec 3.2, Fig 3a: the initial profile averaged over the
    patch length 2 a0 of [`contact_length`][jaxcorr.validation.x2_case.contact_length], amplitude transfer
    |sinc(2 a0 / λ)|, [`jaxcorr.roughness.contact_filter`][jaxcorr.roughness.contact_filter]) when
    `contact_filtered` (default), else the spectrum as is. Each band's filtered level is the energy mean of
    |H|^2 over its [`DEFAULT_COMPONENTS`][jaxcorr.band_energy.DEFAULT_COMPONENTS] components, the energy sum
    of [`initial_component_levels`][jaxcorr.validation.x2_case.initial_component_levels]."""
    _check_filter(contact_filtered)
    if not contact_filtered:
        return iso3095_limit(bands)
    comp = initial_component_levels(bands, True, sys)
    top = comp.max(axis=1, keepdims=True)
    return top[:, 0] + 10 * np.log10(np.sum(10 ** ((comp - top) / 10), axis=1))


def initial_component_levels(
    bands=BANDS, contact_filtered: bool = True, sys: System | None = None, components=DEFAULT_COMPONENTS
) -> np.ndarray:
    """The initial levels of the narrow-band components of each band (dB re 1 um, the level of each
    component's rms), shape (n_bands, components), at the wavelengths of
    [`jaxcorr.band_energy.component_wavelengths`][jaxcorr.band_energy.component_wavelengths]: the band's ISO
    3095 energy shared equally, times |H(λ)|^2 of the contact filter when `contact_filtered` (see
    [`initial_levels`][jaxcorr.validation.x2_case.initial_levels]); the input of the linear forecast's
    energy reading."""
    _check_filter(contact_filtered)
    lam = component_wavelengths(band_wavelengths(bands), components)
    levels = iso3095_limit(bands)[:, None] - 10 * np.log10(components) + 0 * lam
    if contact_filtered:
        levels = levels + 20 * np.log10(np.asarray(contact_filter(lam, contact_length(sys))))
    return levels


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
    "PAPER_TABLE_VALUES",
    "RAIL_HEAD_RADIUS",
    "RAIL_LONGITUDINAL",
    "SLEEPER_SPACING",
    "WEAR_READINGS",
    "SPACINGS",
    "SPEED",
    "SPIN",
    "TRACTIVE_FORCE_PER_WHEEL",
    "WHEELSET_PASSES_PER_YEAR",
    "YEARS",
    "band_centres",
    "contact_length",
    "hertz_d_over_a",
    "initial_component_levels",
    "initial_levels",
    "initial_profile",
    "table_check",
    "passes_per_year",
    "system",
    "vehicle_class",
    "wear_law",
]
