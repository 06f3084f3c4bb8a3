"""The set-up of the Cologne Egg study: the contact of the leading wheelset on the inner and the outer rail of
the 350 m curve, from the steady-curving creepages of
[`jaxcorr.curving_cases.metro_creepages`][jaxcorr.curving_cases.metro_creepages].

Z. Wang, Z. Lei, Y. Zhao, Y. Xu (2020), "Rail corrugation characteristics of Cologne Egg fastener section
in small radius curve", Shock and Vibration: a metro type A vehicle at 40 km/h (Sec 2, 5.1), the guiding
wheelset with its flange on the outer rail at an offset of 9-10 mm, the inner wheel on the middle of the
rail head with a contact angle near zero, the outer wheel on the rail shoulder (Sec 5.2, Figs 9-13).

Each rail gets its own [`jaxcorr.params.System`][jaxcorr.params.System]: the `metro_cologne_egg` preset
(track, wheel, friction) with the contact of that rail's wheel:

- normal load N = Q cos(gamma) + Y sin(gamma): the static wheel load Q of the preset and, on the outer
  wheel, the flange force Y of the curving model, resolved on the normal of a contact inclined at gamma
  (the equilibrium of a contact normal and a tangential force in the contact plane; assumption (ours):
  the creep forces stay in the contact plane, the vertical dynamics act along the normal). At the
  balancing cant (`curving_cases.METRO_CANT`, ours) there is no quasi-static load transfer between
  the rails, so the outer wheel carries more only through its flange force;
- contact shape d/a0 = 2 (R_r / R)^(2/3) (eq 14 of the library's geometry, docs/model.md) with the rail's
  transverse radius R_r where the wheel touches: the 300 mm crown of the CN60 head on the inner rail
  (wear maximum at -1.1 mm, Sec 5.2) and its 80 mm shoulder arc on the outer rail (wear maximum at
  23.1 mm, Sec 5.2); the CN60 head radii are those of the Chinese 60 kg/m rail profile (TB/T 2344), the
  wheel taken as straight across (assumption (ours): the LMA tread's transverse radius is not given);
- lateral creepage eta and spin phi of that wheel (Kalker's convention,
[`jaxcorr.curving.Creepages`][jaxcorr.curving.Creepages]);
- tractive ratio tau = |Fx| / (mu N), Fx the steady FASTSIM force at the wheel's (xi, eta, phi) on the
  system's grid, so that the model's mean creepage (FASTSIM Fx(xi0, eta, phi) = tau mu N) is |xi| again.
  Only |xi| enters: (xi, eta, phi) and (-xi, eta, phi) are mirror images (y -> -y with every tangential
  quantity reversed), with the same dissipation.
"""

from __future__ import annotations

import dataclasses
import functools
import math

import jax.numpy as jnp
import numpy as np

from ..contact import geometry
from ..creep.fastsim import fastsim
from ..curving import Creepages, bogie_curving
from ..curving_cases import CANT_BASE, METRO_CANT, METRO_RADIUS, METRO_SPEED, metro_bogie, metro_creepages
from ..params import System, replace
from ..presets import load_preset

PRESET = "metro_cologne_egg"
SPEED = METRO_SPEED  # m/s, 40 km/h (Sec 2, 5.1)
INNER_RAIL_RADIUS = 0.300  # m, CN60 head crown radius (TB/T 2344); inner contact mid-head (Sec 5.2)
OUTER_RAIL_RADIUS = 0.080  # m, CN60 shoulder arc (TB/T 2344); outer contact on the shoulder (Sec 5.2), ours
RAILS = ("inner", "outer")
# FASTSIM pressure of the study: Hertz's (elliptic) one, the pressure of the Hertz patch. With the energy
# that material carries out of the patch booked as slip work, the transient FASTSIM's wear converges with
# either pressure: the key-band growth varies by +-4 % (elliptic) and +-5 % (parabolic) over grids 32, 48
# and 64 (docs/validation_cologne.md); Kalker's parabolic pressure is an ablation
PRESSURE = "elliptic"


@dataclasses.dataclass(frozen=True)
class RailContact:
    """The steady contact of one wheel on one rail: creepages xi (-), eta (-), phi (1/m) of the curving
    model, contact angle gamma (rad), normal load N (N), shape d/a0 (-)."""

    rail: str
    xi: float
    eta: float
    phi: float
    contact_angle: float
    normal_load: float
    d_over_a: float


def contact_shape(rail_radius: float, wheel_radius: float) -> float:
    """d/a0 = 2 b/a0 = 2 (R_r/R)^(2/3) of a wheel of rolling radius R on a rail crowned at R_r (m; both > 0):
    the inverse of the library's eq 14, a0/b = (R/R_r)^(2/3) (docs/model.md)."""
    if not (rail_radius > 0 and wheel_radius > 0):
        raise ValueError(f"rail_radius = {rail_radius}, wheel_radius = {wheel_radius} (m) must both be > 0")
    return 2.0 * (rail_radius / wheel_radius) ** (2.0 / 3.0)


@functools.cache
def _curving() -> tuple[Creepages, float, float]:
    """The leading bogie's creepages, flange force (N) and flange side, computed once per process."""
    c = metro_creepages()
    state = bogie_curving(metro_bogie(), METRO_RADIUS, METRO_SPEED, METRO_CANT, CANT_BASE)
    c = Creepages(*(np.asarray(v) for v in c))
    return c, float(state.flange_force), float(state.flange_contact)


def rail_contacts(wheelset: int = 0, base: System | None = None) -> dict[str, RailContact]:
    """The contacts of one wheelset of the leading bogie (0: leading, 1: trailing) on the inner and outer
    rail at 40 km/h in the 350 m curve, {rail: RailContact}; base: the system whose static wheel load Q and
    wheel radius are used (the preset by default)."""
    if wheelset not in (0, 1):
        raise ValueError(f"wheelset = {wheelset!r} must be 0 (leading) or 1 (trailing)")
    base = load_preset(PRESET) if base is None else base
    c, flange_force, flange_contact = _curving()
    q = float(base.contact.normal_load)
    radius = float(base.wheel.radius)
    flange = flange_force if (wheelset == 0 and flange_contact > 0) else 0.0
    out = {}
    for j, rail in enumerate(RAILS):
        gamma = float(c.contact_angle[wheelset, j])
        lateral = flange if rail == "outer" else 0.0
        r_rail = OUTER_RAIL_RADIUS if (rail == "outer" and lateral > 0) else INNER_RAIL_RADIUS
        out[rail] = RailContact(
            rail=rail,
            xi=float(c.longitudinal[wheelset, j]),
            eta=float(c.lateral[wheelset, j]),
            phi=float(c.spin[wheelset, j]),
            contact_angle=gamma,
            normal_load=q * math.cos(gamma) + lateral * math.sin(gamma),
            d_over_a=contact_shape(r_rail, radius),
        )
    return out


def fastsim_tractive_ratio(system: System, xi: float) -> float:
    """tau = |Fx| / (mu N): the steady FASTSIM longitudinal force at (|xi|, eta, phi) of `system`'s
    contact (its load, Hertz semi-axes, friction, lateral creepage and spin, grid and pressure shape)."""
    g = geometry(system)
    c, m = system.contact, system.model
    r = fastsim(
        abs(xi),
        c.lateral_creepage,
        c.spin,
        c.normal_load,
        g.a0,
        g.b,
        c.friction,
        g.shear_modulus,
        system.rail.poisson_ratio,
        nx=m.creep_grid,
        ny=m.creep_grid,
        pressure_shape=m.creep_pressure,
    )
    return float(jnp.abs(r.fx) / (c.friction * c.normal_load))


def rail_system(
    contact: RailContact,
    base: System | None = None,
    creep: str = "transient_fastsim",
    grid: int = 32,
    pressure: str = PRESSURE,
) -> System:
    """`base` (the preset by default) with the contact of `contact`, model.creep = `creep`,
    model.creep_grid = `grid` and model.creep_pressure = `pressure`; the tractive ratio from
    [`fastsim_tractive_ratio`][jaxcorr.validation.cologne_case.fastsim_tractive_ratio]."""
    base = load_preset(PRESET) if base is None else base
    s = replace(
        base,
        {
            "model.creep": creep,
            "model.creep_grid": grid,
            "model.creep_pressure": pressure,
            "contact.normal_load": contact.normal_load,
            "contact.d_over_a": contact.d_over_a,
            "contact.lateral_creepage": contact.eta,
            "contact.spin": contact.phi,
        },
    )
    tau = fastsim_tractive_ratio(s, contact.xi)
    return replace(s, {"contact.tractive_ratio": tau})


def rail_systems(
    wheelset: int = 0, creep: str = "transient_fastsim", grid: int = 32, pressure: str = PRESSURE
) -> dict[str, System]:
    """{"inner": System, "outer": System} of one wheelset (0 leading, 1 trailing):
    [`rail_system`][jaxcorr.validation.cologne_case.rail_system] of each
    [`rail_contacts`][jaxcorr.validation.cologne_case.rail_contacts]."""
    return {
        k: rail_system(v, creep=creep, grid=grid, pressure=pressure)
        for k, v in rail_contacts(wheelset).items()
    }


def contact_table(systems: dict[str, System]) -> dict[str, np.ndarray]:
    """The contact of each rail's system as columns (for the docs and the extra output): normal load (N),
    a0, b (m), tractive ratio, lateral creepage, spin (1/m)."""
    cols: dict[str, list] = {k: [] for k in ("normal_load", "a0", "b", "tractive_ratio", "eta", "phi")}
    for s in systems.values():
        g = geometry(s)
        cols["normal_load"].append(float(s.contact.normal_load))
        cols["a0"].append(float(g.a0))
        cols["b"].append(float(g.b))
        cols["tractive_ratio"].append(float(s.contact.tractive_ratio))
        cols["eta"].append(float(s.contact.lateral_creepage))
        cols["phi"].append(float(s.contact.spin))
    return {k: np.asarray(v) for k, v in cols.items()}


__all__ = [
    "INNER_RAIL_RADIUS",
    "OUTER_RAIL_RADIUS",
    "PRESET",
    "PRESSURE",
    "RAILS",
    "SPEED",
    "RailContact",
    "contact_shape",
    "contact_table",
    "fastsim_tractive_ratio",
    "rail_contacts",
    "rail_system",
    "rail_systems",
]
