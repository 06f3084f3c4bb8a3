"""The work behind `jaxcorr simulate`: build the rail profile, run the pass (and the wear iteration),
collect the spectra. Plain functions of concrete inputs; the tables the command prints are
[`jaxcorr.cli.report`][jaxcorr.cli.report]'s."""

import numpy as np

from ..contact import geometry
from ..wear import DEFAULT_LAW
from . import wear
from .integrate import make_plan, simulate


def build_profile(plan, ripple=None, roughness=None):
    """Rail profile at `plan.profile_positions()` (m): the sum of a ripple (wavelength m, amplitude m)
    Delta cos(2 pi x / lambda) and a measured roughness (x from the leading wheel's start, height; it
    must begin s_max before it for several wheels), linearly interpolated; ValueError if the roughness
    does not cover the pass."""
    x = plan.profile_positions()
    profile = np.zeros_like(x)
    if ripple is not None:
        lam, amp = ripple
        profile += amp * np.cos(2 * np.pi * x / lam)
    if roughness is not None:
        rx, rh = roughness
        s = x - plan.x_start
        if rx[0] > s[0] + 1e-12 or rx[-1] < s[-1] - 1e-12:
            raise ValueError(
                f"the roughness covers x = {rx[0]:g}..{rx[-1]:g} m but the pass needs "
                f"{s[0]:.4g}..{s[-1]:.4g} m"
            )
        profile += np.interp(s, rx, rh)
    return profile


def run(
    system,
    speed,
    travel,
    ripple=None,
    roughness=None,
    passes=0.0,
    iterations=1,
    progress=None,
    law=DEFAULT_LAW,
    **plan_options,
):
    """One pass (passes = 0) or the wear iteration loop (`iterations` iterations of passes/iterations passages
    each). Returns a dict of NumPy arrays: the plan's positions and times, the record of the last pass, the
    initial and final profiles, spectra of P, creepage, and of the wear depth (per passage of the last pass,
    and after all passages as the profile change) under the wear law `law` ([`jaxcorr.wear`][jaxcorr.wear]).
    plan_options: of [`make_plan`][jaxcorr.timedomain.integrate.make_plan], e.g. wheel_offsets; with several
    wheels the record arrays and the P and creepage spectra have a last axis per wheel, the wear depth
    spectrum is that of all wheels in rail coordinates ([`rail_depth`][jaxcorr.timedomain.wear.rail_depth]),
    and x_m is the leading wheel's position. The FASTSIM laws add the strips' lateral positions strip_y_m, the
    record's strip_work, the lateral wear per passage of the last pass in rail coordinates (profile points x
    strips, [`lateral_depth`][jaxcorr.timedomain.wear.lateral_depth]) and the rail's lateral profile after all
    passages ([`lateral_change`][jaxcorr.timedomain.wear.lateral_change])."""
    plan = make_plan(system, speed, travel, **plan_options)
    wear.common_end(plan)  # several wheels: the travel must leave a stretch that all of them wear
    profile = build_profile(plan, ripple, roughness)
    lateral = None
    if passes > 0:
        it = wear.iterate(system, plan, profile, iterations, passes / iterations, progress=progress, law=law)
        record, final = it.record, np.asarray(it.profiles[-1])
        lateral = None if it.lateral is None else np.asarray(it.lateral[-1])
    else:
        record, final = simulate(system, plan, profile), profile
    depth = np.asarray(wear.line_depth(system, plan, record, law))
    out = {
        "x_m": plan.positions() - plan.x_start,
        "t_s": plan.dt * np.arange(plan.n_steps),
        "profile_x_m": plan.profile_positions() - plan.x_start,
        "profile_initial_m": profile,
        "profile_final_m": final,
        "wear_depth_per_passage_m": depth,
    }
    for field in record._fields[1:]:
        if getattr(record, field) is not None:
            out[field] = np.asarray(getattr(record, field))
    if plan.patch is not None:
        strips = wear.strip_depth(system, plan, record, law)
        out["strip_y_m"] = plan.patch.strip_positions()
        out["lateral_wear_depth_per_passage_m"] = np.asarray(wear.lateral_depth(plan, strips))
        out["lateral_profile_final_m"] = (
            np.zeros_like(out["lateral_wear_depth_per_passage_m"]) if lateral is None else lateral
        )
    rail = plan.n_wheels > 1
    if rail:
        out["rail_wear_depth_per_passage_m"] = np.asarray(wear.rail_depth(plan, depth, plan.strip_offset))
        out["wheel_offsets_m"] = np.asarray(plan.wheel_offsets)
    for name, values, at_profile in (
        ("normal_force", out["normal_force"], False),
        ("creepage", out["creepage"], False),
        ("wear_depth", out["rail_wear_depth_per_passage_m"] if rail else depth, rail),
        ("profile_change", final - profile, True),
    ):
        lam, amp = wear.spectrum(plan, values, at_profile)
        out[f"{name}_spectrum_wavelength_m"], out[f"{name}_spectrum_amplitude"] = lam, amp
    out["settle_m"] = np.asarray(plan.settle)
    out["dt_s"], out["n_modes"] = np.asarray(plan.dt), np.asarray(plan.n_modes)
    out["contact_half_width_m"] = np.asarray(float(geometry(system).b))
    return plan, out
