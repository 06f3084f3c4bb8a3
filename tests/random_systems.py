"""Random valid systems, drawn from the valid ranges of the parameter metadata (jaxcorr.params), as one
stacked System pytree (every dynamic leaf of shape (n,)) for jax.vmap.

How a value is drawn from its range (`jaxcorr.params.PARAMETERS[path].range`):
- a bounded range, e.g. [0, 1) or [-0.1, 0.1]: uniform over it, and an included end exactly with
  probability 1/20 each;
- a half-line (0, inf) or [0, inf) or (0, inf]: log-uniform over a decade either side of the path's
  typical value (`TYPICAL`, the shipped presets' values or, for a parameter the presets leave at 0, a
  usual one), clipped to the range; an included 0 or inf exactly with probability 1/10 each;
- the whole line (-inf, inf): uniform over +- the typical value.
Relations between parameters are kept: a discrete track's position below its spacing, a measured track's
frequencies increasing (its receptance that of a random continuous track, so a physical one), a finite
axle stiffness with model.wheel_rotation = torsion, a tractive ratio > 0 with the transient FASTSIM.
"""

import dataclasses
import math

import jax
import numpy as np

import jaxcorr as jc
from jaxcorr.params import PARAMETERS

TYPICAL = {
    "rail.youngs_modulus": 207e9,
    "rail.mass_per_length": 56.0,
    "rail.second_moment": 2.35e-5,
    "rail.area": 7.13e-3,
    "rail.shear_coefficient": 0.4,
    "rail.loss_factor": 0.01,
    "wheel.mass": 350.0,
    "wheel.inertia": 27.77,
    "wheel.radius": 0.46,
    "wheel.suspension_stiffness": 1.3e6,
    "wheel.suspension_damping": 2400.0,
    "wheel.sprung_mass": 1105.0,
    "wheel.modal_frequencies_hz": 400.0,
    "wheel.modal_damping": 0.01,
    "wheel.modal_masses": 700.0,
    "wheel.axle_torsional_stiffness": 5e6,
    "wheel.axle_torsional_damping": 500.0,
    "wheel.drive_inertia": 100.0,
    "contact.friction": 0.4,
    "contact.normal_load": 50e3,
    "contact.d_over_a": 3.0,
    "contact.lateral_creepage": 0.005,
    "contact.spin": 0.5,
    "contact.friction_decay": 0.6,
    "ripple.amplitude": 50e-6,
    "track.pad_stiffness": 280e6,
    "track.spacing": 0.65,
    "track.pad_damping": 50e3,
    "track.pad_loss_factor": 0.1,
    "track.sleeper_mass": 125.0,
    "track.ballast_stiffness": 100e6,
    "track.ballast_damping": 80e3,
    "track.ballast_loss_factor": 0.1,
    "rail.head_height": 0.09,
    "track.pad_longitudinal_stiffness": 20e6,
    "track.pad_longitudinal_damping": 3e3,
    "track.pad_longitudinal_loss_factor": 0.1,
}
"""A usual value of each half-line parameter (SI units): the centre of its log-uniform draw."""

DECADES = 1.0
"""Half-width of the log-uniform draw around the typical value, in decades."""


def draw(path, shape, rng):
    """Values of ``path`` (public dotted path) drawn from its valid range (module docstring)."""
    r = PARAMETERS[path].range
    if math.isinf(r.lo) and math.isinf(r.hi):
        t = TYPICAL[path]
        return rng.uniform(-t, t, shape)
    if math.isfinite(r.hi):
        x = rng.uniform(r.lo, r.hi, shape)
        pick = rng.random(shape)
        x = np.where((pick < 0.05) & r.lo_inclusive, r.lo, x)
        x = np.where((pick > 0.95) & r.hi_inclusive, r.hi, x)
        return np.where(r.contains(x), x, r.lo + 0.5 * (r.hi - r.lo))  # an excluded end never drawn
    t = TYPICAL[path]
    x = t * 10.0 ** rng.uniform(-DECADES, DECADES, shape)
    x = np.maximum(x, r.lo) if r.lo > 0 else x
    pick = rng.random(shape)
    x = np.where((pick < 0.1) & r.lo_inclusive, r.lo, x)
    x = np.where((pick > 0.9) & r.hi_inclusive, math.inf, x)
    return x


def _fill(obj, prefix, n, rng, skip=()):
    """A copy of the parameter dataclass ``obj`` with every param drawn (n,) (tuples: each entry)."""
    updates = {}
    for f in dataclasses.fields(obj):
        info = f.metadata["jaxcorr"]
        path = prefix + f.name
        if info.kind != "param" or path in skip:
            continue
        value = getattr(obj, f.name)
        if isinstance(value, tuple):
            updates[f.name] = tuple(draw(path, (n,), rng) for _ in value)
        else:
            updates[f.name] = draw(path, (n,), rng)
    return dataclasses.replace(obj, **updates)


def _rail(n, rng):
    rail = jc.Rail(1.0, 0.0, 1.0, 1.0)
    return _fill(rail, "rail.", n, rng)


def _supported(cls, n, rng, beam, layers):
    track = cls(rail=_rail(n, rng), pad_stiffness=1.0, spacing=1.0, beam=beam, layers=layers)
    track = _fill(track, "track.", n, rng, skip=("track.position",))
    if cls is jc.DiscreteTrack:
        track = dataclasses.replace(track, position=rng.uniform(0.0, 1.0, n) * track.spacing)
    return track


MEASURED_POINTS = 16
"""Frequencies of a random measured track's table."""


def measured_track(n, rng):
    """Measured tracks: the receptance of random continuous tracks at 16 log-spaced frequencies from
    f_lo (log-uniform 20-200 Hz) to 100 f_lo."""
    source = _supported(jc.ContinuousTrack, n, rng, "timoshenko", 2)
    f_lo = 10.0 ** rng.uniform(np.log10(20.0), np.log10(200.0), n)
    f = f_lo[:, None] * np.geomspace(1.0, 100.0, MEASURED_POINTS)[None, :]
    h = np.asarray(jax.jit(jax.vmap(jc.receptance))(source, 2 * np.pi * f))
    return jc.MeasuredTrack(
        rail=source.rail,
        frequencies_hz=tuple(f.T),
        real_part=tuple(h.real.T),
        imag_part=tuple(h.imag.T),
    )


def track(kind, n, rng, beam="timoshenko", layers=2):
    """n random tracks of model ``kind`` (the keys of jaxcorr.presets.TRACK_MODELS), stacked."""
    if kind == "euler_tail":
        return jc.EulerTail(rail=_rail(n, rng))
    if kind == "measured":
        return measured_track(n, rng)
    cls = {"continuous": jc.ContinuousTrack, "discrete": jc.DiscreteTrack}[kind]
    return _supported(cls, n, rng, beam, layers)


def systems(n, seed, track_kind="euler_tail", wheel_modes=0, beam="timoshenko", layers=2, **options):
    """n random valid systems (one stacked System, leaves (n,)) with model options ``options``
    (jaxcorr.Model fields) on a track of model ``track_kind``; ``wheel_modes`` flexible wheel modes."""
    rng = np.random.default_rng(seed)
    wheel = jc.Wheel(1.0, 1.0, 1.0, modal_frequencies_hz=(1.0,) * wheel_modes)
    wheel = dataclasses.replace(wheel, modal_damping=(1.0,) * wheel_modes, modal_masses=(1.0,) * wheel_modes)
    contact = jc.Contact(1.0, 1.0, 0.5, 1.0)
    model = jc.Model(**options)
    s = jc.System(
        track=track(track_kind, n, rng, beam, layers),
        wheel=_fill(wheel, "wheel.", n, rng),
        contact=_fill(contact, "contact.", n, rng),
        ripple=_fill(jc.Ripple(1.0), "ripple.", n, rng),
        model=model,
    )
    if model.wheel_rotation == "torsion":  # the axle model needs a finite shaft stiffness
        k_t = s.wheel.axle_torsional_stiffness
        finite = np.where(np.isinf(k_t), TYPICAL["wheel.axle_torsional_stiffness"], k_t)
        s = dataclasses.replace(s, wheel=dataclasses.replace(s.wheel, axle_torsional_stiffness=finite))
    if model.creep == "transient_fastsim":  # its linearisation is per unit creepage: tau > 0
        tau = s.contact.tractive_ratio
        s = dataclasses.replace(
            s, contact=dataclasses.replace(s.contact, tractive_ratio=np.where(tau > 0, tau, 0.5))
        )
    return s


def one(stacked, k):
    """System ``k`` of a stacked System (every leaf indexed), validated."""
    return jc.validate(jax.tree_util.tree_map(lambda x: x[k], stacked))
