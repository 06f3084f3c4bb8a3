"""Parameter pytrees of a wheel–rail system, functional update by dotted path, and validation.

Every physical quantity is a dynamic leaf (so `jax.grad` and `jax.vmap` reach it); model choices are
static fields. All values are SI (m, s, kg, N, Pa). The dotted paths users see are the attribute paths
below, plus the alias `rail.* -> track.rail.*`: the rail belongs to the track model, because the track
receptance `jaxcorr.receptance(system.track, omega)` needs it, and `system.rail` is a read-only view
of it. The parameter reference (`docs/parameters.md`) is generated from these definitions.

Each field is described once, by [`param`][jaxcorr.params.param] (a dynamic leaf: unit, valid range, meaning),
[`option`][jaxcorr.params.option] (a static model choice: allowed values, meaning) or
[`group`][jaxcorr.params.group] (a nested group). The pytree registration,
[`check_value`][jaxcorr.params.check_value], [`validate`][jaxcorr.params.validate],
[`parameter_paths`][jaxcorr.params.parameter_paths], the error messages and the documentation tables are all
derived from that metadata, so adding a parameter is one line, e.g. `spin: Scalar = param(0.0, unit="1/m",
range="(-inf, inf)", doc="spin creepage")`.
"""

from __future__ import annotations

import dataclasses
import difflib
import math
import re
from collections.abc import Iterator
from typing import Any, TypeAlias

import jax
import numpy as np

Scalar: TypeAlias = float | np.ndarray | jax.Array
"""A dynamic leaf: a Python float, or a NumPy or JAX scalar or array (a batch under `jax.vmap`)."""
Values: TypeAlias = tuple[float, ...] | np.ndarray | jax.Array
"""A dynamic leaf holding one value per item (wheel modes, measured frequencies)."""

LAG_OPTIONS = ("paper", "none", "trailing_edge")
"""The values of `model.lag`, the lag correction of W1: `paper` exp(-iφ), `none` or `trailing_edge`
exp(+iφ), φ = (ζ/2)(1 - τ/2) (see [`lag_factor`][jaxcorr.contact.lag_factor])."""
CREEP_OPTIONS = ("carter", "fastsim", "transient_fastsim")
"""The values of `model.creep`, the creep law of the contact coefficients: `carter` (the 3D Carter law),
`fastsim` (steady FASTSIM linearised by AD) or `transient_fastsim` (linearised transient FASTSIM)."""
CREEP_GRID_OPTIONS = (8, 16, 24, 32, 48, 64)
CREEP_PRESSURE_OPTIONS = ("elliptic", "parabolic")
CREEP_PATCH_OPTIONS = ("hertz", "fixed")
FRICTION_LAWS = ("constant", "polach")
WHEEL_ROTATIONS = ("rigid", "torsion")
RAIL_LONGITUDINAL_OPTIONS = ("rigid", "surface", "rotation")
"""The values of `model.rail_longitudinal`: `rigid`, the running surface moves only vertically (the
Afferrante & Ciavarella 2009 model); `surface`, it also moves along the rail, by the section's rotation
times `rail.head_height` and by the rail's axial motion on the pads
([`surface_receptance`][jaxcorr.receptances.surface.surface_receptance]), and that motion enters each
contact's creepage in the coupled solve ([`jaxcorr.solve`][jaxcorr.solve]); `rotation`, the same with the
rail's axial motion held at zero (u = 0, u_s = h ψ: the section rotates, the rail does not move along
itself; the track of Johansson & Nielsen 2007, "Rail corrugation growth — influence of powered wheelsets
with wheel tread irregularities", Wear 262, Sec 3.1, whose longitudinal track displacements are
constrained to zero). The time-domain modal rail has `rigid` and `surface` only."""
GEOMETRIC_FILTER_OPTIONS = ("none", "muller")

_META_KEY = "jaxcorr"


class ParameterError(ValueError):
    """Invalid parameter value or unknown parameter path."""


class ParameterTypeError(ParameterError, TypeError):
    """An argument of the wrong kind (e.g. a string for a track model): a ValueError like every refused
    input, and a TypeError."""


@dataclasses.dataclass(frozen=True)
class Range:
    """An interval of valid values. Infinity is valid only at an infinite, inclusive end ("[0, inf]");
    NaN never is."""

    lo: float
    hi: float
    lo_inclusive: bool
    hi_inclusive: bool

    @classmethod
    def parse(cls, text: str) -> Range:
        """`"(0, inf)"`, `"[0, 0.5)"`, `"[0, inf]"`: brackets include the end, parentheses exclude it."""
        m = re.fullmatch(r"\s*([\[(])\s*([^,\s]+)\s*,\s*([^,\s]+)\s*([\])])\s*", text)
        if not m:
            raise ValueError(f"range {text!r} is not of the form '(lo, hi]'")
        lo, hi = float(m.group(2)), float(m.group(3))
        if not lo < hi:
            raise ValueError(f"range {text!r}: need lo < hi")
        return cls(lo, hi, m.group(1) == "[", m.group(4) == "]")

    def __str__(self) -> str:
        return (
            f"{'[' if self.lo_inclusive else '('}{self.lo:g}, {self.hi:g}{']' if self.hi_inclusive else ')'}"
        )

    def contains(self, arr: np.ndarray) -> np.ndarray:
        """Elementwise: is each value of `arr` (a float array) inside the range?"""
        lo_ok = (arr >= self.lo) if self.lo_inclusive else (arr > self.lo)
        hi_ok = (arr <= self.hi) if self.hi_inclusive else (arr < self.hi)
        inf_ok = (np.isposinf(arr) & (self.hi == math.inf) & self.hi_inclusive) | (
            np.isneginf(arr) & (self.lo == -math.inf) & self.lo_inclusive
        )
        return lo_ok & hi_ok & (np.isfinite(arr) | inf_ok)


@dataclasses.dataclass(frozen=True)
class FieldInfo:
    """What one dataclass field is, as stored in its metadata.

    kind: "param" (a dynamic pytree leaf), "option" (a static model choice, a pytree meta field) or
    "group" (a nested parameter group: a pytree child, or a meta field when `static`).
    unit: SI unit ("-" for dimensionless); range: valid values of a param (each element of a tuple);
    choices: allowed values of an option; doc: one-line meaning; symbol: the symbol in the papers.
    """

    kind: str
    doc: str
    unit: str = ""
    range: Range | None = None
    choices: tuple = ()
    symbol: str = ""
    static: bool = False

    @property
    def is_static(self) -> bool:
        return self.kind == "option" or (self.kind == "group" and self.static)


def _field(default: Any, info: FieldInfo) -> Any:
    if default is dataclasses.MISSING:
        return dataclasses.field(metadata={_META_KEY: info})
    return dataclasses.field(default=default, metadata={_META_KEY: info})


def param(default: Any = dataclasses.MISSING, *, unit: str, range: str, doc: str, symbol: str = "") -> Any:
    """A dynamic parameter (a pytree leaf, differentiable): default (omit for a required one), SI unit,
    valid range as `"(lo, hi]"` text (see [`Range.parse`][jaxcorr.params.Range.parse]), one-line meaning,
    paper symbol."""
    return _field(default, FieldInfo("param", doc, unit=unit, range=Range.parse(range), symbol=symbol))


def option(default: Any, *, choices: tuple, doc: str) -> Any:
    """A static model choice (a pytree meta field): default, the allowed values, one-line meaning."""
    if default not in choices:
        raise ValueError(f"default {default!r} is not one of {choices}")
    return _field(default, FieldInfo("option", doc, choices=tuple(choices)))


def group(default: Any = dataclasses.MISSING, *, doc: str, static: bool = False) -> Any:
    """A nested parameter group (a pytree child; a meta field when `static`, e.g. the model options)."""
    return _field(default, FieldInfo("group", doc, static=static))


def field_info(cls_or_obj: Any, name: str) -> FieldInfo:
    """The [`FieldInfo`][jaxcorr.params.FieldInfo] of field `name` of a parameter class (or instance)."""
    for f in dataclasses.fields(cls_or_obj):
        if f.name == name:
            return f.metadata[_META_KEY]
    raise KeyError(name)


def fields_info(cls_or_obj: Any) -> dict[str, FieldInfo]:
    """{field name: FieldInfo} of a parameter class (or instance), in field order."""
    return {f.name: f.metadata[_META_KEY] for f in dataclasses.fields(cls_or_obj)}


def _choice_text(value: Any) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"  # the TOML and --set spelling
    return str(value)


def _field_doc(name: str, info: FieldInfo) -> str:
    if info.kind == "param":
        symbol = f"{info.symbol}, " if info.symbol else ""
        return f"{name} ({symbol}{info.unit}, {info.range}): {info.doc}"
    if info.kind == "option":
        return f"{name} (static, one of {', '.join(_choice_text(c) for c in info.choices)}): {info.doc}"
    return f"{name}: {info.doc}"


def base_dataclass(cls: type) -> type:
    """Frozen dataclass whose every field is described by [`param`][jaxcorr.params.param],
    [`option`][jaxcorr.params.option] or [`group`][jaxcorr.params.group] (a shared base of parameter classes;
    not a pytree itself)."""
    cls = dataclasses.dataclass(frozen=True)(cls)
    for f in dataclasses.fields(cls):
        if _META_KEY not in f.metadata:
            raise TypeError(f"{cls.__name__}.{f.name} has no param/option/group metadata")
    return cls


def pytree_dataclass(cls: type) -> type:
    """[`base_dataclass`][jaxcorr.params.base_dataclass] registered as a JAX pytree, its data fields (params,
    groups) and meta fields (options, static groups) read from the field metadata. The class docstring gains
    an `Attributes` section generated from the same metadata."""
    cls = base_dataclass(cls)
    data, meta = [], []
    for f in dataclasses.fields(cls):
        (meta if f.metadata[_META_KEY].is_static else data).append(f.name)
    if cls.__doc__:
        lines = [_field_doc(n, i) for n, i in fields_info(cls).items()]
        cls.__doc__ = (
            cls.__doc__.rstrip() + "\n\n    Attributes:\n" + "".join(f"        {x}\n" for x in lines)
        )
    return jax.tree_util.register_dataclass(cls, data_fields=data, meta_fields=meta)


def pytree(data_fields, meta_fields=()):
    """Class decorator: a frozen dataclass registered as a JAX pytree with explicit data and static field
    lists (for result and state containers whose fields carry no parameter metadata)."""

    def wrap(cls):
        cls = dataclasses.dataclass(frozen=True)(cls)
        return jax.tree_util.register_dataclass(
            cls, data_fields=list(data_fields), meta_fields=list(meta_fields)
        )

    return wrap


@pytree_dataclass
class Rail:
    """Rail (and, for the contact, wheel) material and section. The defaults of the section are those of
    a 56 kg/m rail (A = m_r / 7850 kg/m^3), with no damping."""

    youngs_modulus: Scalar = param(
        unit="Pa", range="(0, inf)", symbol="E", doc="Young's modulus of rail and wheel"
    )
    poisson_ratio: Scalar = param(
        unit="-", range="[0, 0.5)", symbol="ν", doc="Poisson's ratio of rail and wheel"
    )
    mass_per_length: Scalar = param(unit="kg/m", range="(0, inf)", symbol="m_r", doc="rail mass per metre")
    second_moment: Scalar = param(
        unit="m^4",
        range="(0, inf)",
        symbol="J_r",
        doc="second moment of area about the horizontal axis (vertical bending)",
    )
    area: Scalar = param(
        7.13e-3,
        unit="m^2",
        range="(0, inf)",
        symbol="A",
        doc="section area (Timoshenko beam: rotary inertia m_r J_r / A, shear stiffness κGA)",
    )
    shear_coefficient: Scalar = param(
        0.4, unit="-", range="(0, inf)", symbol="κ", doc="Timoshenko shear coefficient"
    )
    loss_factor: Scalar = param(
        0.0, unit="-", range="[0, inf)", symbol="η_r", doc="rail loss factor: hysteretic damping on E and G"
    )
    head_height: Scalar = param(
        0.0,
        unit="m",
        range="[0, inf)",
        symbol="h",
        doc="height of the running surface above the neutral axis of vertical bending, the lever arm of a "
        "longitudinal surface force (used only by jaxcorr.surface_receptance; 0 = none). 60E1/UIC60: "
        "0.091 = the 172 mm rail height of EN 13674-1 less the neutral axis at about 81 mm above the foot",
    )


@pytree_dataclass
class EulerTail:
    """Track model of Afferrante & Ciavarella (2009, eq 30): the high-frequency tail of the point
    receptance of an Euler–Bernoulli beam, valid above about 450 Hz, where the support plays no role."""

    rail: Rail = group(doc="the rail (paths rail.*)")


@base_dataclass
class SupportedTrack:
    """Fields shared by the rail on supports, continuous or discrete (a base class, not a track model).
    Support values are per support (per sleeper and rail); a layer's dynamic stiffness is
    k (1 + i eta) + i omega c."""

    rail: Rail = group(doc="the rail (paths rail.*)")
    pad_stiffness: Scalar = param(
        unit="N/m", range="(0, inf)", symbol="k_p", doc="rail pad stiffness, per support"
    )
    spacing: Scalar = param(unit="m", range="(0, inf)", symbol="L", doc="support (sleeper) spacing")
    pad_damping: Scalar = param(
        0.0, unit="N s/m", range="[0, inf)", symbol="c_p", doc="viscous pad damping, per support"
    )
    pad_loss_factor: Scalar = param(
        0.0, unit="-", range="[0, inf)", symbol="η_p", doc="hysteretic pad loss factor"
    )
    sleeper_mass: Scalar = param(
        0.0,
        unit="kg",
        range="[0, inf)",
        symbol="m_s",
        doc="sleeper mass per rail end (half a monobloc sleeper)",
    )
    ballast_stiffness: Scalar = param(
        0.0, unit="N/m", range="[0, inf)", symbol="k_b", doc="ballast and subgrade stiffness, per support"
    )
    ballast_damping: Scalar = param(
        0.0, unit="N s/m", range="[0, inf)", symbol="c_b", doc="viscous ballast damping, per support"
    )
    ballast_loss_factor: Scalar = param(
        0.0, unit="-", range="[0, inf)", symbol="η_b", doc="hysteretic ballast loss factor"
    )
    pad_longitudinal_stiffness: Scalar = param(
        0.0,
        unit="N/m",
        range="[0, inf)",
        symbol="k_x",
        doc="longitudinal (shear) stiffness of the pad and fastening per support, on a sleeper held "
        "longitudinally (used only by jaxcorr.surface_receptance; 0 = a free bar)",
    )
    pad_longitudinal_damping: Scalar = param(
        0.0,
        unit="N s/m",
        range="[0, inf)",
        symbol="c_x",
        doc="viscous longitudinal pad damping, per support (jaxcorr.surface_receptance)",
    )
    pad_longitudinal_loss_factor: Scalar = param(
        0.0,
        unit="-",
        range="[0, inf)",
        symbol="η_x",
        doc="hysteretic loss factor of the longitudinal pad stiffness (jaxcorr.surface_receptance)",
    )
    beam: str = option("timoshenko", choices=("euler", "timoshenko"), doc="beam theory of the rail")
    layers: int = option(
        2, choices=(1, 2), doc="support layers: 1 = pad on rigid ground, 2 = pad – sleeper mass – ballast"
    )


@pytree_dataclass
class ContinuousTrack(SupportedTrack):
    """Rail on a continuous (smeared) support: the per-support values divided by the spacing."""


@pytree_dataclass
class DiscreteTrack(SupportedTrack):
    """Rail on discrete, periodic supports (an infinite track). The receptance is exact for the infinite
    track ([`jaxcorr.receptances.rail_discrete`][jaxcorr.receptances.rail_discrete]); it needs some damping (a
    pad or rail loss) to be well defined in the pass bands."""

    position: Scalar = param(
        0.0,
        unit="m",
        range="[0, inf)",
        doc="wheel position in the bay, below track.spacing: 0 = above a sleeper, spacing/2 = mid-span",
    )


@pytree_dataclass
class MeasuredTrack:
    """A measured point receptance of the track
    ([`jaxcorr.receptances.measured_data`][jaxcorr.receptances.measured_data]): at least 4 increasing
    frequencies, and the receptance's real and imaginary parts of equal length."""

    rail: Rail = group(doc="the rail, kept for the contact (E, ν) (paths rail.*)")
    frequencies_hz: Values = param(unit="Hz", range="(0, inf)", doc="measurement frequencies, increasing")
    real_part: Values = param(unit="m/N", range="(-inf, inf)", doc="real part of the point receptance")
    imag_part: Values = param(unit="m/N", range="(-inf, inf)", doc="imaginary part of the point receptance")


Track: TypeAlias = EulerTail | ContinuousTrack | DiscreteTrack | MeasuredTrack
TRACK_CLASSES: tuple[type, ...] = (EulerTail, ContinuousTrack, DiscreteTrack, MeasuredTrack)


@pytree_dataclass
class Wheel:
    """Wheel. Vertical dynamics
    ([`jaxcorr.receptances.wheel.wheel_receptance`][jaxcorr.receptances.wheel.wheel_receptance]): a rigid mass
    (the paper's model) by default; optionally a primary suspension to a sprung mass, and flexible wheel modes
    (the three modal tuples have equal lengths, one entry per mode)."""

    mass: Scalar = param(unit="kg", range="(0, inf)", symbol="M_w", doc="unsprung mass per wheel")
    inertia: Scalar = param(
        unit="kg m^2",
        range="[0, inf]",
        symbol="I_w",
        doc="polar inertia about the axle (0 = constant force, inf = constant creepage)",
    )
    radius: Scalar = param(unit="m", range="(0, inf)", symbol="R", doc="rolling radius")
    suspension_stiffness: Scalar = param(
        0.0,
        unit="N/m",
        range="[0, inf)",
        symbol="k_1",
        doc="primary suspension stiffness (0 = no sprung mass)",
    )
    suspension_damping: Scalar = param(
        0.0, unit="N s/m", range="[0, inf)", symbol="c_1", doc="primary suspension damping"
    )
    sprung_mass: Scalar = param(
        0.0,
        unit="kg",
        range="[0, inf)",
        doc="sprung mass on the suspension (the wheel's share of the bogie frame)",
    )
    modal_frequencies_hz: Values = param(
        (), unit="Hz", range="(0, inf)", doc="natural frequency of each flexible wheel mode"
    )
    modal_damping: Values = param((), unit="-", range="[0, inf)", doc="damping ratio of each wheel mode")
    modal_masses: Values = param(
        (), unit="kg", range="(0, inf)", doc="modal mass of each wheel mode at the contact point"
    )
    axle_torsional_stiffness: Scalar = param(
        float("inf"),
        unit="N m/rad",
        range="(0, inf]",
        symbol="k_t",
        doc="torsional stiffness of the axle between the wheel and the drive (model.wheel_rotation = torsion; "
        "finite there)",
    )
    axle_torsional_damping: Scalar = param(
        0.0, unit="N m s/rad", range="[0, inf)", symbol="c_t", doc="torsional damping of that axle"
    )
    drive_inertia: Scalar = param(
        float("inf"),
        unit="kg m^2",
        range="(0, inf]",
        symbol="I_d",
        doc="drive (gear and motor) inertia of the wheelset on its axle (inf = speed-controlled drive)",
    )


@pytree_dataclass
class Contact:
    """Wheel–rail contact (a0: the contact semi-axis along the rail)."""

    friction: Scalar = param(unit="-", range="(0, inf)", symbol="μ", doc="friction coefficient")
    normal_load: Scalar = param(unit="N", range="(0, inf)", symbol="P0", doc="static wheel load")
    tractive_ratio: Scalar = param(
        unit="-",
        range="[0, 1)",
        symbol="τ",
        doc="Q0/(μ P0): the share of the friction used by traction or braking",
    )
    d_over_a: Scalar = param(
        unit="-", range="(0, inf)", symbol="n = d/a0", doc="contact shape: d = 2b, the lateral width over a0"
    )
    lateral_creepage: Scalar = param(
        0.0,
        unit="-",
        range="(-inf, inf)",
        symbol="η",
        doc="lateral creepage (Kalker's sign), used by model.creep = fastsim and transient_fastsim",
    )
    spin: Scalar = param(
        0.0,
        unit="1/m",
        range="(-inf, inf)",
        symbol="φ",
        doc="spin creepage, about sin(γ)/R at contact angle γ; used by the FASTSIM creep laws",
    )
    friction_limit_ratio: Scalar = param(
        0.4,
        unit="-",
        range="(0, 1]",
        symbol="A",
        doc="falling friction (model.friction_law = polach): μ(w → inf)/μ, Polach (2005)",
    )
    friction_decay: Scalar = param(
        0.6,
        unit="s/m",
        range="[0, inf)",
        symbol="B",
        doc="falling friction (model.friction_law = polach): decay of μ with the slip velocity w",
    )
    angle_of_attack: Scalar = param(
        0.0,
        unit="rad",
        range="[-0.1, 0.1]",
        symbol="ψ0",
        doc="mean angle of attack (yaw) of the wheelset to the rail over the passes "
        "(model.geometric_filter = muller)",
    )
    angle_of_attack_spread: Scalar = param(
        0.0,
        unit="rad",
        range="[0, 0.1]",
        symbol="σψ",
        doc="standard deviation of the angle of attack from pass to pass, Gaussian (vehicles, wheel "
        "profiles, curving; model.geometric_filter = muller)",
    )


@pytree_dataclass
class Ripple:
    """Harmonic ripple on the running surface."""

    amplitude: Scalar = param(
        unit="m", range="(0, inf)", symbol="Δ", doc="ripple amplitude (W1 is proportional to it)"
    )


@pytree_dataclass
class Model:
    """Model options (static)."""

    lag: str = option(
        "paper",
        choices=LAG_OPTIONS,
        doc="lag correction of W1: paper exp(-iφ), none, trailing_edge exp(+iφ); φ = (ζ/2)(1 - τ/2)",
    )
    transient: bool = option(
        True,
        choices=(True, False),
        doc="Carter/Barber transient contact functions, or the steady model (false)",
    )
    creep: str = option(
        "carter",
        choices=CREEP_OPTIONS,
        doc="creep law of the contact coefficients: carter (3D Carter law, eqs 12-19), fastsim (steady "
        "FASTSIM linearised by AD, times the transient functions), transient_fastsim (linearised transient "
        "FASTSIM; wear at a rail point, model.lag and model.transient not applied)",
    )
    creep_grid: int = option(
        32,
        choices=CREEP_GRID_OPTIONS,
        doc="FASTSIM grid of the FASTSIM creep laws: n x n elements fitted to the contact patch",
    )
    creep_pressure: str = option(
        "elliptic",
        choices=CREEP_PRESSURE_OPTIONS,
        doc="FASTSIM normal pressure: elliptic (Hertz) or parabolic (Kalker's FASTSIM choice)",
    )
    creep_patch: str = option(
        "hertz",
        choices=CREEP_PATCH_OPTIONS,
        doc="contact patch of model.creep = transient_fastsim under the load fluctuation: hertz (a, b follow "
        "N^(1/3)) or fixed (held at the mean size, only the pressure follows the load: an ablation)",
    )
    friction_law: str = option(
        "constant",
        choices=FRICTION_LAWS,
        doc="friction coefficient: constant μ, or falling with the slip velocity (Polach 2005)",
    )
    wheel_rotation: str = option(
        "rigid",
        choices=WHEEL_ROTATIONS,
        doc="wheel rotation: rigid, inertia I_w; or torsion, on an elastic axle to a drive (wheel.axle_*, "
        "wheel.drive_inertia)",
    )
    rail_longitudinal: str = option(
        "rigid",
        choices=RAIL_LONGITUDINAL_OPTIONS,
        doc="the running surface along the rail: rigid (moves only vertically), or surface (it also moves "
        "longitudinally, by the section rotation times rail.head_height and the rail's axial motion on "
        "the pads; that slip enters every contact's creepage), or rotation (the section rotation alone, "
        "the rail's axial motion held at zero)",
    )
    geometric_filter: str = option(
        "none",
        choices=GEOMETRIC_FILTER_OPTIONS,
        doc="Müller's geometric filter of the wear fluctuation: none, or muller (the FASTSIM lateral wear "
        "distribution read and worn along the strips of a wheelset at angle of attack ψ, Gaussian over "
        "the passes; docs/geometric_filter.md)",
    )


@pytree_dataclass
class System:
    """A complete wheel–rail system: the input of every growth computation."""

    track: Track = group(
        doc="the track model (one of EulerTail, ContinuousTrack, DiscreteTrack, "
        "MeasuredTrack); it holds the rail"
    )
    wheel: Wheel = group(doc="the wheel")
    contact: Contact = group(doc="the wheel–rail contact")
    ripple: Ripple = group(doc="the ripple on the running surface")
    model: Model = group(Model(), doc="model options", static=True)

    @property
    def rail(self) -> Rail:
        """The rail of the track model (read-only view; update it with `replace(s, {'rail.youngs_modulus':
        ...})`)."""
        return self.track.rail


GROUP_CLASSES: dict[str, type] = {
    "rail": Rail,
    "wheel": Wheel,
    "contact": Contact,
    "ripple": Ripple,
    "model": Model,
}
"""The groups every System has, by public prefix (the rail through its alias)."""

_ALIASES = {"rail.": "track.rail."}


def _canonical(path):
    for short, full in _ALIASES.items():
        if path.startswith(short):
            return full + path[len(short) :]
    return path


def _public(path):
    for short, full in _ALIASES.items():
        if path.startswith(full):
            return short + path[len(full) :]
    return path


def iter_fields(cls_or_obj: Any, prefix: str = "") -> Iterator[tuple[str, FieldInfo, Any]]:
    """(public dotted path, FieldInfo, owner) of every param and option under a parameter class or
    instance, depth first in field order; groups are descended into (an instance's actual values, a
    class's annotated group classes where they are a single class)."""
    for f in dataclasses.fields(cls_or_obj):
        info = f.metadata[_META_KEY]
        path = prefix + f.name
        if info.kind == "group":
            child = getattr(cls_or_obj, f.name) if not isinstance(cls_or_obj, type) else _group_class(f)
            if dataclasses.is_dataclass(child):
                yield from iter_fields(child, path + ".")
        else:
            yield _public(path), info, cls_or_obj


def _group_class(f):
    # the annotation names one parameter class (a string: annotations are postponed), or a union (None)
    cls = globals().get(f.type) if isinstance(f.type, str) else f.type
    return cls if isinstance(cls, type) and dataclasses.is_dataclass(cls) else None


def _registry():
    """public path -> FieldInfo for every param and option of every group and track model."""
    reg = {}
    prefixes = {cls: ("track.rail." if name == "rail" else name + ".") for name, cls in GROUP_CLASSES.items()}
    prefixes.update((cls, "track.") for cls in TRACK_CLASSES)
    for cls, prefix in prefixes.items():
        for path, info, _ in iter_fields(cls, prefix):
            if reg.setdefault(path, info) != info:
                raise TypeError(f"{path} is described twice, differently")
    return reg


PARAMETERS: dict[str, FieldInfo] = _registry()
"""public dotted path -> FieldInfo of every parameter and option (`track.*` over all track models)."""

# path -> (lower, upper, lower_inclusive, upper_inclusive, unit) of the dynamic parameters, derived from
# the field metadata (kept for callers that read bounds).
RANGES: dict[str, tuple[float, float, bool, bool, str]] = {
    p: (i.range.lo, i.range.hi, i.range.lo_inclusive, i.range.hi_inclusive, i.unit)
    for p, i in PARAMETERS.items()
    if i.kind == "param"
}


def parameter_paths(system: Any, include_static: bool = True) -> list[str]:
    """Dotted paths of every parameter of `system` (public spelling, e.g. `rail.youngs_modulus`, in Pa);
    without `include_static`, only the dynamic ones (no model options, no track.beam/track.layers).

    Example:

    ```python
    import jaxcorr as jc

    system = jc.load_preset("afferrante2009")
    print(jc.parameter_paths(system, include_static=False)[:3])  # rail.youngs_modulus, ...
    ```
    """
    return [p for p, info, _ in iter_fields(system) if include_static or not info.is_static]


def get(system: Any, path: str) -> Any:
    """Value at a dotted path, in the parameter's SI unit (a string for a model option).

    Example:

    ```python
    import jaxcorr as jc

    system = jc.load_preset("afferrante2009")
    print(jc.get(system, "contact.normal_load"))  # N
    ```
    """
    obj = system
    for name in resolve_path(system, path):
        obj = getattr(obj, name)
    return obj


def resolve_path(system: Any, path: str) -> list[str]:
    """Attribute names of a dotted `path` in `system` (the alias `rail.*` resolved); a
    `ParameterError` with the close names for an unknown path, or for a path that names a group."""
    full = _canonical(path)
    obj = system
    names = full.split(".")
    for i, name in enumerate(names):
        if not dataclasses.is_dataclass(obj) or name not in {f.name for f in dataclasses.fields(obj)}:
            known = parameter_paths(system)
            close = difflib.get_close_matches(path, known, n=5, cutoff=0.5)
            hint = f"; close names: {', '.join(close)}" if close else f"; known: {', '.join(known)}"
            raise ParameterError(f"unknown parameter path '{path}'{hint}")
        obj = getattr(obj, name)
        if i < len(names) - 1 and not dataclasses.is_dataclass(obj):
            raise ParameterError(f"unknown parameter path '{path}': '{name}' is a value, not a group")
    if dataclasses.is_dataclass(obj):
        raise ParameterError(f"'{path}' names a group; give one of its fields")
    return names


def set_names(obj: Any, names: list[str], value: Any) -> Any:
    """A copy of the dataclass tree `obj` with the field at attribute path `names` set to `value`."""
    if len(names) == 1:
        return dataclasses.replace(obj, **{names[0]: value})
    child = getattr(obj, names[0])
    return dataclasses.replace(obj, **{names[0]: set_names(child, names[1:], value)})


def _owner_info(system, names):
    obj = system
    for name in names[:-1]:
        obj = getattr(obj, name)
    return field_info(obj, names[-1])


def replace(system: System, updates: dict[str, Any]) -> System:
    """Functional update: a copy of `system` with `{dotted_path: value}` applied (values in SI units).

    Concrete values are validated (`ParameterError`, a `ValueError`, naming path, value and valid
    range); traced values (inside `jit`/`grad`) are passed through unchecked. An option takes the
    allowed value it equals (`track.layers = 1.0` from the command line is stored as `1`).

    Example:

    ```python
    import jaxcorr as jc

    system = jc.load_preset("afferrante2009")
    heavier = jc.replace(system, {"contact.normal_load": 120e3, "model.lag": "none"})  # N; an option
    print(jc.get(heavier, "contact.normal_load"))
    ```
    """
    for path, value in updates.items():
        names = resolve_path(system, path)
        info = _owner_info(system, names)
        _check(_public(".".join(names)), info, value)
        if info.kind == "option":
            value = next(c for c in info.choices if _is_choice(value, c))
        system = set_names(system, names, value)
    return validate_relations(system)


def validate_relations(system: System) -> System:
    """Checks that involve more than one parameter (concrete values only)."""
    track = getattr(system, "track", None)
    if isinstance(track, MeasuredTrack) and _is_concrete(track.frequencies_hz):
        f = np.asarray(track.frequencies_hz, dtype=float)
        if not (
            f.ndim == 1
            and f.size >= 4
            and np.size(track.real_part) == f.size
            and np.size(track.imag_part) == f.size
            and np.all(f > 0)
            and np.all(np.diff(f) > 0)
        ):
            raise ParameterError(
                "track.frequencies_hz must be >= 4 increasing positive values with "
                "track.real_part and track.imag_part of the same length"
            )
    wheel = getattr(system, "wheel", None)
    if wheel is not None:
        sizes = {
            name: np.size(getattr(wheel, name))
            for name in ("modal_frequencies_hz", "modal_damping", "modal_masses")
        }
        if len(set(sizes.values())) > 1:
            raise ParameterError(
                "wheel.modal_frequencies_hz, wheel.modal_damping and wheel.modal_masses "
                f"must have equal lengths, got {sizes}"
            )
    if (
        isinstance(track, DiscreteTrack)
        and _is_concrete(track.position)
        and _is_concrete(track.spacing)
        and np.any(np.asarray(track.position) >= np.asarray(track.spacing))
    ):
        raise ParameterError(
            f"track.position = {track.position} must be below track.spacing = "
            f"{track.spacing} (m): 0 = above a sleeper, spacing/2 = mid-span"
        )
    return system


def _is_concrete(value):
    """No traced value in `value` (a leaf or a tuple of leaves)."""
    return not any(isinstance(x, jax.core.Tracer) for x in jax.tree_util.tree_leaves(value))


def _is_choice(value, choice):
    # True == 1 in Python: a bool option takes only bools, and an int option no bools
    return isinstance(value, bool) == isinstance(choice, bool) and value == choice


def _check(path, info, value):
    if info.kind == "option":
        if not any(_is_choice(value, c) for c in info.choices):
            raise ParameterError(
                f"{path} = {value!r} is not one of {', '.join(_choice_text(c) for c in info.choices)}"
            )
        return
    if info.kind != "param" or not _is_concrete(value):
        return
    try:
        arr = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise ParameterError(
            f"{path} = {value!r} is not a number: the valid range is {info.range} ({info.unit})"
        ) from None
    ok = info.range.contains(arr)
    if not np.all(ok):
        shown = value if arr.ndim == 0 else arr[~ok].ravel()[:3]
        raise ParameterError(f"{path} = {shown} is outside the valid range {info.range} ({info.unit})")


def check_value(path: str, value: Any) -> None:
    """Raise `ParameterError` if a concrete `value` is outside the valid range (or the choices) of
    `path`; unknown paths and traced values pass unchecked."""
    path = _public(_canonical(path))
    if path in PARAMETERS:
        _check(path, PARAMETERS[path], value)


def validate(system: System) -> System:
    """Check every concrete parameter of `system` (SI values) against its valid range; returns it unchanged
    or raises ParameterError.

    Example:

    ```python
    import jaxcorr as jc

    system = jc.validate(jc.load_preset("afferrante2009"))  # unchanged, or ParameterError
    ```
    """
    for path, info, owner in iter_fields(system):
        _check(path, info, getattr(owner, path.rsplit(".", 1)[-1]))
    return validate_relations(system)
