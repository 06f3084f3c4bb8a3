"""Wear from the simulated dissipation, and the wear iteration loop of Johansson & Nielsen (2007, Fig 4)
and the Cologne Egg paper (Fig 4): simulate a pass, scale its wear to a number of passages, update the
rail profile, repeat.

Wear law: a wear-law object of [`jaxcorr.wear`][jaxcorr.wear] ([`EnergyWear`][jaxcorr.wear.EnergyWear], the
default, or [`ArchardWear`][jaxcorr.wear.ArchardWear]), as in
[`jaxcorr.wear.growth_exponent`][jaxcorr.wear.growth_exponent]: the depth worn per passage at rail position x
is k_E W(x) / (rho 2b V), the energy dissipated per metre of rail, W/V, spread over the contact width 2b
(Johansson & Nielsen 2007, eq 3 for Archard's law; the Cologne Egg paper's frictional-work law with K = 1e-9
kg/(N m)). The record's start (`plan.settle`, the transient from the static initial state) is excluded, as
Johansson & Nielsen exclude the first sleeper bays. The uniform part of the wear (its mean over the settled
window) is removed before the profile update: it lowers the rail head uniformly and does not excite the wheel;
a short cosine taper just before the window keeps the update continuous (nothing beyond the end of the record
is simulated, so the end needs none).

Several wheels (`plan.wheel_offsets`): each wheel wears the rail at its own position x - s_j, and the
depths are summed in rail coordinates ([`rail_depth`][jaxcorr.timedomain.wear.rail_depth]). Only the stretch
that every wheel has crossed after settling, [x_start + settle, x_end - s_max], is worn (a taper at both
ends), so the travel must exceed s_max + settle.

The FASTSIM laws ([`patch`][jaxcorr.timedomain.patch]) also give the wear across the rail: each strip y_j of
the patch grid (`plan.patch.strip_positions()`) dissipates the frictional energy `record.strip_work` per unit
rail area in one passage of the patch in the state of the step, and wears k_E / rho times it
([`strip_depth`][jaxcorr.timedomain.wear.strip_depth]; for Archard's law Johansson & Nielsen 2007, eq 4, k_w p
|s| dx / H summed over the strip's elements). `fastsim`: like the scalar depth, it is put at the rail point
under the contact at that step, on the strip's line
([`lateral_depth`][jaxcorr.timedomain.wear.lateral_depth]), and the strips' sum sum_j depth_j dy / (2b) is the
scalar depth of [`wear_depth`][jaxcorr.timedomain.wear.wear_depth] (both from the patch's frictional power,
which the FASTSIM laws record as the dissipation). `transient_fastsim`: the friction work is carried with the
rail material through the patch, and what each rail point received is put at that point as it leaves the grid
(`plan.strip_offset` behind the contact); over a pass it sums to the scalar wear, less what the patch holds at
the end and plus what it held at the start. The wheel rolls on the scalar profile, which
[`iterate`][jaxcorr.timedomain.wear.iterate] wears by [`line_depth`][jaxcorr.timedomain.wear.line_depth]: for
`transient_fastsim` the received work across the width, landed where it was received (not the patch's
instantaneous power put at the contact point: in non-steady rolling the two differ in amplitude and phase, and
the received work is the wear, which is also what the frequency-domain `model.creep = "transient_fastsim"`
calls W1). [`iterate`][jaxcorr.timedomain.wear.iterate] also keeps the rail's lateral profile, the worn depth
of every strip along the rail, uniform part included.
"""

from typing import Any, NamedTuple

import jax.numpy as jnp
import numpy as np

from ..contact import geometry
from ..wear import DEFAULT_LAW, energy_coefficient
from .integrate import simulate

TAPER = 0.05  # m, cosine taper before the worn window


def wear_depth(system, plan, record, law=DEFAULT_LAW):
    """Depth worn by one passage at `record.x` (m, (n_steps,)): k_E W / (rho 2b V), with k_E (kg/J) and
    rho (kg/m^3) of the wear law `law` (default k_E = 1e-9 kg/J, rho = 7800 kg/m^3); b is the static
    contact half-width."""
    b = geometry(system).b
    return energy_coefficient(system, law) * record.dissipation / (law.density * 2 * b * plan.speed)


def strip_depth(system, plan, record, law=DEFAULT_LAW):
    """Depth worn per passage on each strip (m): k_E strip_work / rho, (n_steps, ny) ((n_steps, n_wheels,
    ny) for several wheels), strips at `plan.patch.strip_positions()`. ValueError for a record of a
    scalar creep law (no strips)."""
    if record.strip_work is None:
        raise ValueError(
            f"creep_law = {plan.creep_law!r} has no strips: the lateral wear needs 'fastsim' or "
            "'transient_fastsim'"
        )
    return energy_coefficient(system, law) / law.density * record.strip_work


def line_depth(system, plan, record, law=DEFAULT_LAW):
    """Depth worn per passage on the line the wheel rolls on (m, shape of
    [`wear_depth`][jaxcorr.timedomain.wear.wear_depth]), at the rail points `plan.wheel_positions() +
    plan.strip_offset`. `transient_fastsim`: the wear each rail point received in its passage of the patch,
    averaged over the contact width, sum_j depth_j dy / (2b)
    ([`strip_depth`][jaxcorr.timedomain.wear.strip_depth]; b the static half-width, as in
    [`wear_depth`][jaxcorr.timedomain.wear.wear_depth]); the other laws:
    [`wear_depth`][jaxcorr.timedomain.wear.wear_depth] (strip_offset is 0 for them)."""
    if plan.creep_law != "transient_fastsim":
        return wear_depth(system, plan, record, law)
    b = geometry(system).b
    return jnp.sum(strip_depth(system, plan, record, law), axis=-1) * (plan.patch.dy / (2 * b))


def lateral_depth(plan, depth):
    """Depth worn per passage by all wheels, on each strip in rail coordinates (m, (2 n_steps + 1 +
    lead, ny) at `plan.profile_positions()`): as [`rail_depth`][jaxcorr.timedomain.wear.rail_depth], each
    strip's column of [`strip_depth`][jaxcorr.timedomain.wear.strip_depth] put at the rail points x - s_j +
    `plan.strip_offset` where it landed."""
    xp = jnp.asarray(plan.profile_positions())
    depth = jnp.reshape(jnp.asarray(depth), (plan.n_steps, -1, jnp.shape(depth)[-1]))
    xw = np.reshape(plan.wheel_positions(), (plan.n_steps, -1)) + plan.strip_offset
    # a landing point that is a profile point up to round-off counts as inside the landed range
    tol = 1e-9 * plan.step_length
    inside = [(xp >= xw[0, w] - tol) & (xp <= xw[-1, w] + tol) for w in range(depth.shape[1])]
    cols = []
    for j in range(depth.shape[-1]):
        cols.append(
            sum(
                jnp.where(inside[w], jnp.interp(xp, jnp.asarray(xw[:, w]), depth[:, w, j]), 0.0)
                for w in range(depth.shape[1])
            )
        )
    return jnp.stack(cols, axis=-1)


def lateral_change(plan, depth, passages):
    """Change of the rail's lateral profile (m, (profile points, ny)) after `passages` passages that
    each wear `depth` ([`strip_depth`][jaxcorr.timedomain.wear.strip_depth]): minus the windowed
    [`lateral_depth`][jaxcorr.timedomain.wear.lateral_depth] (the window of
    [`profile_change`][jaxcorr.timedomain.wear.profile_change]), the uniform part kept."""
    xp = plan.profile_positions()
    wgt = window_weights(plan, xp)
    if plan.n_wheels > 1:
        end = common_end(plan)
        wgt = wgt * (
            0.5 + 0.5 * jnp.cos(jnp.pi * jnp.clip((jnp.asarray(xp) - end + TAPER) / TAPER, 0.0, 1.0))
        )
    return -passages * lateral_depth(plan, depth) * wgt[:, None]


def window_weights(plan, x):
    """1 from the end of the settling distance on, 0 before it less TAPER metres, a cosine between."""
    s = jnp.asarray(x) - (plan.x_start + plan.settle - TAPER)
    return 0.5 - 0.5 * jnp.cos(jnp.pi * jnp.clip(s / TAPER, 0.0, 1.0))


def rail_depth(plan, depth, offset=0.0):
    """Depth worn per passage by all wheels together, in rail coordinates at `plan.profile_positions()`
    (m): sum_j depth_j interpolated at x - s_j + offset, zero where wheel j did not run. depth:
    (n_steps, n_wheels) from [`wear_depth`][jaxcorr.timedomain.wear.wear_depth] (offset 0) or
    [`line_depth`][jaxcorr.timedomain.wear.line_depth] (offset `plan.strip_offset`); one wheel: (n_steps,)."""
    xp = jnp.asarray(plan.profile_positions())
    depth = jnp.reshape(jnp.asarray(depth), (plan.n_steps, -1))
    xw = np.reshape(plan.wheel_positions(), (plan.n_steps, -1)) + float(offset)
    return sum(
        jnp.interp(xp, jnp.asarray(xw[:, j]), depth[:, j], left=0.0, right=0.0) for j in range(depth.shape[1])
    )


def common_end(plan):
    """End of the rail stretch that every wheel crosses (m): x_end - s_max; +inf for one wheel."""
    if plan.n_wheels == 1:
        return np.inf
    end = plan.positions()[-1] - plan.wheel_offsets[-1]
    if end - 2 * TAPER <= plan.x_start + plan.settle:
        raise ValueError(
            f"the travel ({plan.step_length * plan.n_steps:.4g} m) must exceed the wheel "
            f"spacing s_max = {plan.wheel_offsets[-1]:g} m plus the settling distance "
            f"{plan.settle:.4g} m plus {2 * TAPER:g} m, so that all wheels wear a common stretch"
        )
    return end


def profile_change(plan, depth, passages, offset=0.0):
    """Change of the rail profile (m, at `plan.profile_positions()`) after `passages` passages that each wear
    `depth` (at `plan.positions() + offset`, (n_steps, n_wheels) for several wheels): minus the windowed,
    mean-free depth times passages (several wheels: of [`rail_depth`][jaxcorr.timedomain.wear.rail_depth]).
    offset: where the depth lands relative to the contact point (m; `plan.strip_offset` for
    [`line_depth`][jaxcorr.timedomain.wear.line_depth]); with one wheel the rail beyond the last landing point
    is not worn."""
    if plan.n_wheels > 1:
        xp = plan.profile_positions()
        end = common_end(plan)
        wgt = window_weights(plan, xp) * (
            0.5 + 0.5 * jnp.cos(jnp.pi * jnp.clip((jnp.asarray(xp) - end + TAPER) / TAPER, 0.0, 1.0))
        )
        total = rail_depth(plan, depth, offset)
        mean = jnp.sum(total * wgt) / jnp.sum(wgt)
        return -passages * (total - mean) * wgt
    x = plan.positions() + float(offset)
    wgt = window_weights(plan, x)
    mean = jnp.sum(depth * wgt) / jnp.sum(wgt)
    fluct = (depth - mean) * wgt
    xp = jnp.asarray(plan.profile_positions())
    change = -passages * jnp.interp(xp, jnp.asarray(x), fluct)
    if offset == 0:
        return change
    # a landing point that is a profile point up to round-off counts as landed
    return jnp.where(xp <= x[-1] + 1e-9 * plan.step_length, change, 0.0)


class Iteration(NamedTuple):
    """Result of [`iterate`][jaxcorr.timedomain.wear.iterate]: profiles (iterations + 1, 2 n + 1) at
    `plan.profile_positions()` (m), the wear depth per passage of each iteration (iterations, n_steps) (m,
    [`line_depth`][jaxcorr.timedomain.wear.line_depth]), and the last Record; lateral: for the FASTSIM laws
    the rail's lateral profile, the height change of every strip (iterations + 1, 2 n + 1, ny) (m,
    [`lateral_change`][jaxcorr.timedomain.wear.lateral_change] accumulated; None for the scalar laws)."""

    profiles: Any
    depths: Any
    record: Any
    lateral: Any = None


def iterate(system, plan, profile, iterations, passages_per_iteration, progress=None, law=DEFAULT_LAW):
    """The wear iteration loop: `iterations` times, simulate a pass over the current profile, scale
    its wear to `passages_per_iteration` passages and update the profile. progress: called as
    progress(i, iterations, rms_profile_m) after each iteration (e.g. to print). law: the wear law of
    [`wear_depth`][jaxcorr.timedomain.wear.wear_depth]."""
    profiles, depths = [jnp.asarray(profile)], []
    lateral = None if plan.patch is None else [jnp.zeros((profiles[0].shape[0], plan.patch.ny))]
    record = None
    for i in range(iterations):
        record = simulate(system, plan, profiles[-1])
        depth = line_depth(system, plan, record, law)
        profiles.append(profiles[-1] + profile_change(plan, depth, passages_per_iteration, plan.strip_offset))
        depths.append(depth)
        if lateral is not None:
            strips = strip_depth(system, plan, record, law)
            lateral.append(lateral[-1] + lateral_change(plan, strips, passages_per_iteration))
        if progress is not None:
            progress(i + 1, iterations, float(jnp.sqrt(jnp.mean(profiles[-1] ** 2))))
    return Iteration(
        profiles=jnp.stack(profiles),
        depths=jnp.stack(depths) if depths else None,
        record=record,
        lateral=None if lateral is None else jnp.stack(lateral),
    )


def spectrum(plan, values, at_profile=False):
    """Single-sided amplitude spectrum of a record (or a profile, at_profile=True) over the settled
    window, rectangular window: returns (wavelengths (m), amplitudes), the DC term dropped. A record of
    several wheels (n_steps, n_wheels) gives amplitudes (n_wavelengths, n_wheels); with several wheels
    a profile's window ends at [`common_end`][jaxcorr.timedomain.wear.common_end]."""
    x = plan.profile_positions() if at_profile else plan.positions()
    y = np.asarray(values)
    keep = (x >= plan.x_start + plan.settle) & (x <= (common_end(plan) if at_profile else np.inf))
    y = y[keep] - y[keep].mean(axis=0)
    dx = x[1] - x[0]
    amp = 2 * np.abs(np.fft.rfft(y, axis=0)) / y.shape[0]
    k = np.fft.rfftfreq(y.shape[0], dx)
    return 1 / k[1:], amp[1:]


def multisine(plan, wavelengths, amplitude, seed=0):
    """A broadband test roughness: sum_j amplitude cos(2 pi x / lambda_j + phi_j) with random phases (seeded)
    at `plan.profile_positions()` (m). Choose wavelengths that fit a whole number of times in the settled
    window so that each component is separated exactly by [`component`][jaxcorr.timedomain.wear.component]."""
    rng = np.random.default_rng(seed)
    x = plan.profile_positions()
    phases = rng.uniform(0, 2 * np.pi, len(wavelengths))
    k = 2 * np.pi / np.asarray(wavelengths)
    return amplitude * np.cos(x[:, None] * k[None, :] + phases[None, :]).sum(axis=1)


def window_wavelengths(plan, shortest, longest):
    """Wavelengths L_w / j (m) that fit a whole number j of times in the settled window of length L_w,
    between `shortest` and `longest`."""
    length = plan.step_length * plan.n_steps - plan.settle
    j = np.arange(max(1, int(np.ceil(length / longest))), int(np.floor(length / shortest)) + 1)
    return length / j


def component(plan, x, values, wavelength):
    """Complex Fourier coefficient c of `values` at `wavelength` over the settled window
    [x_start + settle, x_start + settle + L_w): values ~ Re(c exp(2 pi i x / wavelength)) + ..."""
    x, y = np.asarray(x), np.asarray(values)
    start = plan.x_start + plan.settle
    keep = (x >= start) & (x < start + plan.step_length * plan.n_steps - plan.settle - 1e-12)
    return 2 * np.mean(y[keep] * np.exp(-2j * np.pi * x[keep] / wavelength))
