"""How the linear forecast reads a one-third-octave band: as the energy of narrow-band components spread
over the band, or at its centre wavelength alone.

A band k (the one-third-octave bands of A. Johansson and J. C. O. Nielsen (2007), "Rail corrugation growth -
influence of powered wheelsets with wheel tread irregularities", Wear 262, eqs 1-2) spans the wavelengths
between its edges lambda_k 10^(-+1/20) ([`jaxcorr.roughness.band_edges`][jaxcorr.roughness.band_edges], the
edges the time-domain forecast sorts its Fourier components by). The energy reading represents it by n
components at log-spaced wavelengths lambda_kj, the centres of n equal cells in log(lambda) between the edges
(for odd n the middle one is the centre lambda_k). Component j holds the share e_j of the band's energy
(equal shares 1 / n unless a spectrum is given per component) and its amplitude grows by exp(R_j y) in y
years (R_j the annual exponent at lambda_kj), so the band level is

    L_k(y) = L_k(0) + 10 log10( sum_j e_j exp(2 R_j y) / sum_j e_j ),

and the band's exponent per wheelset passage over N passages is that of its energy,

    r_k = ln(E_k(N) / E_k(0)) / (2 N).

Where every component has the same exponent r, r_k = r exactly; the centre reading is the one component at
lambda_k, L_k(y) = L_k(0) + (20 / ln 10) R(lambda_k) y. The level of an energy band is convex in time (a
log-sum-exp of lines), not a line: it may fall before it rises, and it crosses a level above its start at
most once (see [`years_to_level`][jaxcorr.band_energy.years_to_level]).

Everything here is JAX and differentiable: the sums are taken about the largest exponent (held out of the
gradient, which the shifted sum does not depend on), so no exp overflows and no gradient is NaN.
"""

import jax
import jax.numpy as jnp
import numpy as np

from .roughness import REFERENCE_RMS, band_edges

DEFAULT_COMPONENTS = 33
"""Narrow-band components per band of the energy reading: 33 log-spaced wavelengths, 0.70 % apart, the
middle one at the band centre. Enough to resolve the beat of a bogie's two wheelsets, whose wear beats with
the period V / s in frequency (19.2 Hz for the X2 power bogie, 10-20 beats in one band at 3-7 cm): there the
key-band exponents with 33, 65 and 129 components agree within 0.5 %, while 9 and 17 components are off by up
to a factor 3.5 (63 mm)."""
BAND_READINGS = ("energy", "centre")
"""The readings of a band: the energy of its components, or its centre wavelength alone."""
DB_PER_NEPER = 20 / np.log(10)
BISECTIONS = 80
"""Halvings of the bracket of a level crossing in [`years_to_level`][jaxcorr.band_energy.years_to_level]
(2^-80 of the bracket: below float64 resolution)."""


def check_reading(band_reading, components):
    """Refuse an unknown `band_reading` (one of [`BAND_READINGS`][jaxcorr.band_energy.BAND_READINGS]) or a
    `components` that is not an integer >= 1, naming the parameter, its value and the valid range."""
    if band_reading not in BAND_READINGS:
        raise ValueError(
            f"band_reading = {band_reading!r} must be one of {', '.join(map(repr, BAND_READINGS))}"
        )
    ok = isinstance(components, int | np.integer) and not isinstance(components, bool) and components >= 1
    if not ok:
        raise ValueError(
            f"components = {components!r} must be an integer >= 1 (narrow-band components per band)"
        )


def component_wavelengths(centres, components=DEFAULT_COMPONENTS, band_reading="energy"):
    """Wavelengths (m) of the components of the one-third-octave bands centred on `centres` (m, shape (n_b,)),
    shape (n_b, n): n = `components` log-spaced cell centres between the band edges lambda 10^(-+1/20) for the
    energy reading, the centre alone (n = 1) for the centre reading."""
    check_reading(band_reading, components)
    lam = np.atleast_1d(np.asarray(centres, dtype=float))
    if band_reading == "centre":
        return lam[:, None].copy()
    lo, hi = band_edges(10 * np.log10(lam / 0.01))
    u = (np.arange(components) + 0.5) / components
    return np.exp(np.log(lo)[:, None] + u[None, :] * np.log(hi / lo)[:, None])


def component_shares(initial_levels, n):
    """(band levels (n_b,) dB re 1 um, energy shares (n_b, n)) of `initial_levels`: one level per band
    (shape (n_b,), shared equally among the n components) or one per component (shape (n_b, n), each the
    level of its component's rms; the band level is their energy sum). Shares are relative (any scale)."""
    levels = jnp.asarray(initial_levels)
    if levels.ndim == 1:
        return levels, jnp.ones(levels.shape + (n,))
    top = jax.lax.stop_gradient(jnp.max(levels, axis=-1, keepdims=True))
    shares = 10 ** ((levels - top) / 10)
    return top[:, 0] + 10 * jnp.log10(jnp.sum(shares, axis=-1)), shares


def _log_gain(rates, shares, t):
    """ln(E(t) / E(0)) of bands whose components (last axis) grow in amplitude by exp(rates t); t broadcasts
    against rates[..., 0]. Summed about the largest rate (out of the gradient: the result does not depend on
    it)."""
    top = jax.lax.stop_gradient(jnp.max(rates, axis=-1))
    t = jnp.asarray(t)
    rel = jnp.sum(shares * jnp.exp(2 * (rates - top[..., None]) * t[..., None]), axis=-1)
    return 2 * top * t + jnp.log(rel) - jnp.log(jnp.sum(shares, axis=-1))


def band_levels(initial_levels, shares, rates, times):
    """Band levels (dB re 1 um) after each of `times`, shape (n_t, n_b): initial_levels (n_b,), shares (n_b, n)
    the components' energy shares, rates (n_b, n) their amplitude exponents per unit of `times` (n_t,)."""
    return initial_levels[None, :] + 0.5 * DB_PER_NEPER * _log_gain(rates[None], shares[None], times[:, None])


def energy_exponent(rates, shares, passages):
    """The exponent of a band's energy, ln(E(N) / E(0)) / (2 N), shape rates.shape[:-1]: rates (..., n) the
    components' exponents per passage, shares (..., n) their energy shares, N = `passages` (>= 0; at N = 0
    the limit, the share-weighted mean of the rates). Equal rates r give r exactly."""
    top = jax.lax.stop_gradient(jnp.max(rates, axis=-1))
    n = jnp.asarray(passages, dtype=jnp.result_type(rates))
    some = n > 0
    safe = jnp.where(some, n, 1.0)
    rel = jnp.sum(shares * jnp.exp(2 * (rates - top[..., None]) * safe), axis=-1)
    spread = (jnp.log(rel) - jnp.log(jnp.sum(shares, axis=-1))) / (2 * safe)
    mean = jnp.sum(shares * (rates - top[..., None]), axis=-1) / jnp.sum(shares, axis=-1)
    return top + jnp.where(some, spread, mean)


def threshold_level(threshold):
    """The band level (dB re 1 um) whose equivalent harmonic has the peak amplitude `threshold` (m): the band
    rms threshold / sqrt 2."""
    return DB_PER_NEPER * jnp.log(threshold / (jnp.sqrt(2.0) * REFERENCE_RMS))


def years_to_level(rates, shares, initial_levels, target):
    """Years until each band's level reaches `target` (dB re 1 um), shape (n_b,): rates (n_b, n) the
    components' annual exponents (1/year), shares (n_b, n), initial_levels (n_b,) dB. 0 where a band starts at
    or above the target, inf where none of its components grows.

    The rule: the level is convex in time, so the years below the target form one interval from 0; its end is
    the crossing, bracketed by 0 and the time the fastest component alone needs (its share of the energy
    reaching the target), found by bisection ([`BISECTIONS`][jaxcorr.band_energy.BISECTIONS] halvings), then
    one Newton step whose gradient is that of the implicit crossing, dy = -dL / (dL/dy). One component: the
    closed form (target - L(0)) / (8.686 R)."""
    gap = target - initial_levels
    top = jnp.max(rates, axis=-1)
    grows, below = top > 0, gap > 0
    if rates.shape[-1] == 1:
        years = gap / (DB_PER_NEPER * jnp.where(grows, top, 1.0))
    else:
        frac = shares / jnp.sum(shares, axis=-1, keepdims=True)
        lead = jnp.take_along_axis(frac, jnp.argmax(rates, axis=-1)[:, None], axis=-1)[:, 0]
        lead = jnp.maximum(lead, jnp.finfo(frac.dtype).tiny)
        hi0 = (gap - 0.5 * DB_PER_NEPER * jnp.log(lead)) / (DB_PER_NEPER * jnp.where(grows, top, 1.0))
        hi0 = jax.lax.stop_gradient(jnp.where(grows & below, hi0, 1.0))
        gap_s = jax.lax.stop_gradient(gap)

        def halve(_, bracket):
            lo, hi = bracket
            mid = 0.5 * (lo + hi)
            up = 0.5 * DB_PER_NEPER * _log_gain(rates, shares, mid) >= gap_s
            return jnp.where(up, lo, mid), jnp.where(up, mid, hi)

        lo, hi = jax.lax.fori_loop(0, BISECTIONS, halve, (jnp.zeros_like(hi0), hi0))
        y0 = jax.lax.stop_gradient(0.5 * (lo + hi))
        weights = shares * jnp.exp(2 * (rates - jax.lax.stop_gradient(top)[:, None]) * y0[:, None])
        slope = DB_PER_NEPER * jnp.sum(weights * rates, axis=-1) / jnp.sum(weights, axis=-1)
        ok = grows & below
        excess = 0.5 * DB_PER_NEPER * _log_gain(rates, shares, y0) - gap
        years = y0 - excess / jnp.where(ok, slope, 1.0)
    return jnp.where(below, jnp.where(grows, years, jnp.inf), jnp.zeros_like(years))


__all__ = [
    "BAND_READINGS",
    "BISECTIONS",
    "DEFAULT_COMPONENTS",
    "band_levels",
    "check_reading",
    "component_shares",
    "component_wavelengths",
    "energy_exponent",
    "threshold_level",
    "years_to_level",
]
