"""Long-term growth of a roughness spectrum under a traffic mix, and forecasts to the grinding limit
(Müller 1999 Sec 5, Johansson & Nielsen 2007 Sec 5, the Cologne Egg paper's eq 9).

The model is linear: each Fourier component of the rail profile, of wavelength lambda fixed on the rail,
is multiplied at each wheel passage by exp(lambda_wear) ([`jaxcorr.wear`][jaxcorr.wear]), whatever the others
do. A vehicle class c runs at speeds V_i with probabilities p_i and passes n_c times a year, so after y years
a component has grown by exp(y R(lambda)) with the annual exponent

    R(lambda) = sum_c n_c sum_i p_i r_c(V_i, lambda),     r_c = growth exponent per wheelset passage.

A band is read as the energy of narrow-band components spread over it ([`jaxcorr.band_energy`][jaxcorr.band_energy],
`band_reading="energy"`, the default): with R_j = R(lambda_kj) at its n components and e_j their energy
shares, L_k(y) = L_k(0) + 10 log10(sum_j e_j exp(2 R_j y) / sum_j e_j), and its exponent per wheelset passage
over the N passages of the forecast is ln(E_k(N) / E_k(0)) / (2 N). `band_reading="centre"` reads it at its
centre wavelength alone: L_k(y) = L_k(0) + (20 / ln 10) R(lambda_k) y.

Threshold convention: a corrugation "reaches 50 um" when the peak amplitude of the equivalent harmonic
of its band, sqrt(2) r_k, reaches the threshold (r_k the band rms of eq 1): 50 um peak is
r_k = 35.4 um, L_k = 31.0 dB re 1 um. Years to the threshold are when L_k(y) first reaches that level
([`jaxcorr.band_energy.years_to_level`][jaxcorr.band_energy.years_to_level]; for the centre reading
ln(threshold / (sqrt2 r_k0)) / R), 0 where the band is already above it and inf where it does not grow;
passes are years times the wheelset passages of the whole mix per year. Everything below is differentiable
(jax.grad of years-to-threshold with respect to any parameter of any class).
"""

import dataclasses
import os
import tomllib
from importlib import resources
from typing import Any

import jax
import jax.numpy as jnp
import numpy as np

from ._checks import check_finite, check_positive
from .band_energy import (
    DB_PER_NEPER,
    DEFAULT_COMPONENTS,
    band_levels,
    check_reading,
    component_shares,
    component_wavelengths,
    energy_exponent,
    threshold_level,
    years_to_level,
)
from .bogie import check_spacings
from .coupling import check_wavelengths
from .params import ParameterError, pytree, replace
from .presets import load_preset
from .receptances import check_frequencies
from .roughness import band_wavelengths
from .wear import (
    DEFAULT_LAW,
    ArchardWear,
    EnergyWear,
    bogie_growth_exponent,
    growth_exponent,
    growth_rate_gf,
)

DEFAULT_THRESHOLD = 50e-6  # m, peak amplitude at which railways grind (a common grinding limit)


@pytree(["system", "speeds", "weights", "passes_per_year"], ["name", "spacings"])
class VehicleClass:
    """One class of the traffic: `system` (its wheel, contact and model on the line's track); speeds
    V_i (m/s, tuple) with weights p_i (any positive numbers, normalised to probabilities);
    passes_per_year: wheelset passages over the rail per year; spacings: None for independent
    wheelsets, or the distances s_j (m, s_0 = 0) of the wheelsets of one bogie, which then interact
    through the rail ([`jaxcorr.bogie`][jaxcorr.bogie]); the growth per wheelset passage is the bogie's over
    n."""

    system: Any
    speeds: Any
    weights: Any
    passes_per_year: Any
    name: str = "vehicle"
    spacings: Any = None


def check_traffic(traffic, wavelengths):
    """Validate a traffic mix (concrete values) against the wavelengths (m) it is evaluated at: speeds
    > 0, weights >= 0 (not all 0) of the same length, passes per year >= 0, and every class's
    frequencies V_i / lambda inside its track model's data."""
    if not traffic:
        raise ParameterError("the traffic mix has no vehicle class")
    lam = np.asarray(wavelengths, dtype=float)
    check_positive("wavelengths", lam, "m")
    for c in traffic:
        if any(isinstance(v, jax.core.Tracer) for v in (c.speeds, c.weights, c.passes_per_year)):
            continue
        v = check_class(c)
        check_frequencies(c.system.track, 2 * np.pi * v[:, None] / lam[None, :])
        check_wavelengths(c.system, lam)


def check_class(c, where=""):
    """The speeds (m/s, > 0), weights (>= 0, not all 0, one per speed) and passes per year (>= 0) of a
    vehicle class with concrete values; returns its speeds as a float array."""
    v, w = np.asarray(c.speeds, dtype=float), np.asarray(c.weights, dtype=float)
    try:
        check_positive(f"{c.name}: speeds", v, "m/s")
    except ValueError as err:
        raise ParameterError(f"{where}{err}") from None
    if v.shape != w.shape or v.ndim != 1 or np.any(~np.isfinite(w)) or np.any(w < 0) or w.sum() <= 0:
        raise ParameterError(
            f"{where}{c.name}: weights = {w.tolist()} must be >= 0, not all 0, one per speed ({v.size} speeds)"
        )
    n = float(np.asarray(c.passes_per_year))
    if not np.isfinite(n) or n < 0:
        raise ParameterError(f"{where}{c.name}: passes_per_year = {n} must be finite and >= 0")
    return v


def class_exponents(traffic, wavelengths, law=DEFAULT_LAW):
    """Growth exponent per wheelset passage of each class, averaged over its speed distribution,
    shape (n_classes, n_wavelengths) (-; > 0 grows). wavelengths (m), 1-D. Checked (concrete values,
    [`check_traffic`][jaxcorr.evolution.check_traffic]), then compiled as one program."""
    if not isinstance(wavelengths, jax.core.Tracer):
        check_traffic(traffic, wavelengths)
    return _class_exponents_jit(tuple(traffic), jnp.asarray(wavelengths), law)


def _class_exponents(traffic, wavelengths, law):
    lam = jnp.asarray(wavelengths)
    rows = []
    for c in traffic:
        v = jnp.asarray(c.speeds)[:, None]
        if c.spacings is None:
            r = growth_exponent(c.system, v, lam[None, :], law)
        else:
            r = bogie_growth_exponent(c.system, v, lam[None, :], c.spacings, law) / len(c.spacings)
        p = jnp.asarray(c.weights) / jnp.sum(jnp.asarray(c.weights))
        rows.append(p @ r)
    return jnp.stack(rows)


_class_exponents_jit = jax.jit(_class_exponents)


def _passes(traffic):
    return jnp.stack([jnp.asarray(c.passes_per_year, dtype=float) for c in traffic])


def annual_exponent(traffic, wavelengths, law=DEFAULT_LAW):
    """R(lambda) = sum_c n_c r_c(lambda) (1/year), shape (n_wavelengths,)."""
    return _passes(traffic) @ class_exponents(traffic, wavelengths, law)


def _check_levels(initial_levels, n, per, components=1):
    """Concrete initial levels: n finite values (dB), one per band or wavelength, or (energy reading,
    `components` > 1) n rows of `components` values, one per component."""
    check_finite("initial_levels", initial_levels, "dB")
    if isinstance(initial_levels, jax.core.Tracer):
        return
    shape = np.shape(initial_levels)
    if shape != (n,) and (components == 1 or shape != (n, components)):
        per_component = f" or ({n}, {components}), one per component" if components > 1 else ""
        raise ValueError(
            f"initial_levels of shape {shape} = {np.asarray(initial_levels)} must be {n} values (dB), one "
            f"per {per}{per_component}"
        )


@jax.jit
def _threshold_years(traffic, components, initial_levels, threshold, law):
    n_b, n = components.shape
    exps = _class_exponents(traffic, components.reshape(-1), law).reshape(-1, n_b, n)
    level0, shares = component_shares(initial_levels, n)
    return years_to_level(
        jnp.tensordot(_passes(traffic), exps, 1), shares, level0, threshold_level(threshold)
    )


def years_to_threshold(
    traffic,
    wavelengths,
    initial_levels,
    threshold=DEFAULT_THRESHOLD,
    law=DEFAULT_LAW,
    band_reading="energy",
    components=DEFAULT_COMPONENTS,
):
    """Years until each band's equivalent peak amplitude sqrt(2) r_k reaches `threshold` (m); shape
    (n_wavelengths,). Each of `wavelengths` (m) is the centre of a one-third-octave band, read as
    `band_reading` says ([`jaxcorr.band_energy`][jaxcorr.band_energy]: "energy", `components` narrow-band
    components over the band, or "centre"). initial_levels: dB re 1 um per wavelength, shape (n,), or
    per component, shape (n, components) (energy reading). Differentiable in the traffic (every class's
    system), the initial levels, the threshold and the wear law.

    Example:

    ```python
    import numpy as np
    import jaxcorr as jc
    from jaxcorr import evolution

    system = jc.load_preset("x2_uic60")
    traffic, law = jc.read_traffic(evolution.example_traffic_path(), system)
    lam = np.array([0.04, 0.05])  # wavelengths (m)
    years = jc.years_to_threshold(traffic, lam, np.zeros(2), 50e-6, law)  # from 0 dB re 1 um
    print(years)  # years to a 50 um peak amplitude (inf where the band does not grow)
    ```
    """
    check_reading(band_reading, components)
    lam = np.atleast_1d(np.asarray(wavelengths, dtype=float))
    check_positive("wavelengths", lam, "m")
    comp = component_wavelengths(lam, components, band_reading)
    check_traffic(traffic, comp.ravel())
    _check_levels(initial_levels, lam.size, "wavelength", comp.shape[1])
    check_positive("threshold", threshold, "m")
    return _threshold_years(tuple(traffic), jnp.asarray(comp), jnp.asarray(initial_levels), threshold, law)


@dataclasses.dataclass(frozen=True)
class Forecast:
    """A roughness forecast. bands (n_b,) band indices k; wavelengths (n_b,) their centres (m); years
    (n_y + 1,) 0 ... n_y; levels (n_y + 1, n_b) dB re 1 um after each year; exponents (n_c, n_b) each
    class's growth exponent per wheelset passage of the band as read (energy reading: of the band's
    energy, ln(E(N) / E(0)) / (2 N), had all N = `passages` wheelset passages of the forecast been of
    that class; centre reading: r_c(lambda_k)); growth_rate_gf (n_c, n_b) the Cologne Egg G_f =
    exp(exponent) - 1 per passage; annual (n_b,) the band's exponent per year of the mix over the
    forecast (1/year, ln(E(n_y) / E(0)) / (2 n_y); with several classes not the sum of n_c times
    `exponents`, the components adding their energies); rate_db_per_year (n_b,) 8.686 annual, the mean
    dB a year over the forecast; years_to_threshold (n_b,); passes_to_threshold (n_b,) wheelset passages
    of the mix; threshold (m, peak); passes_per_year (total of the mix); passages: wheelset passages of
    the mix over the forecast, n_y passes_per_year; component_wavelengths (n_b, n) m;
    component_annual (n_b, n) each component's amplitude exponent per year (1/year); component_shares
    (n_b, n) their initial energy shares (relative); band_reading: "energy" or "centre" (n = 1). A
    registered pytree (every field is data but band_reading)."""

    bands: Any
    wavelengths: Any
    years: Any
    levels: Any
    exponents: Any
    growth_rate_gf: Any
    annual: Any
    rate_db_per_year: Any
    years_to_threshold: Any
    passes_to_threshold: Any
    threshold: Any
    passes_per_year: Any
    passages: Any
    component_wavelengths: Any
    component_annual: Any
    component_shares: Any
    band_reading: str = "energy"


jax.tree_util.register_dataclass(
    Forecast,
    data_fields=[f.name for f in dataclasses.fields(Forecast) if f.name != "band_reading"],
    meta_fields=["band_reading"],
)


@jax.jit
def _forecast_arrays(traffic, components, initial_levels, years, threshold, law):
    # one call of the growth exponent for every component of every band: shape (n_c, n_b, n)
    n_b, n = components.shape
    per_class = _class_exponents(traffic, components.reshape(-1), law).reshape(-1, n_b, n)
    return _levels_from_exponents(per_class, _passes(traffic), initial_levels, years, threshold)


@jax.jit
def _levels_from_exponents(per_class, per_year, initial_levels, years, threshold):
    # per_class (n_c, n_b, n): each class's exponent per wheelset passage at every component
    n = per_class.shape[-1]
    rates = jnp.tensordot(per_year, per_class, 1)  # (n_b, n), 1/year
    level0, shares = component_shares(initial_levels, n)
    levels = band_levels(level0, shares, rates, years)
    total = jnp.sum(per_year)
    passages = years[-1] * total
    exponents = energy_exponent(per_class, shares[None], passages)
    annual = energy_exponent(rates, shares, years[-1])
    to_go = years_to_level(rates, shares, level0, threshold_level(threshold))
    # inf years stay inf passes (also for a mix with no passes at all, where inf * 0 would be nan)
    passes = jnp.where(jnp.isinf(to_go), jnp.inf, to_go * total)
    return exponents, annual, levels, to_go, passes, total, passages, rates, shares


def _checked(bands, initial_levels, years, threshold, band_reading, components):
    check_reading(band_reading, components)
    bands = np.atleast_1d(np.asarray(bands, dtype=int))
    lam = band_wavelengths(bands)
    comp = component_wavelengths(lam, components, band_reading)
    initial_levels = np.asarray(initial_levels, dtype=float)
    _check_levels(initial_levels, bands.size, "band", comp.shape[1])
    if not (np.isfinite(years) and int(years) == years and years >= 1):
        raise ValueError(f"years = {years} must be an integer >= 1")
    check_positive("threshold", threshold, "m")
    return bands, lam, comp, initial_levels, jnp.arange(int(years) + 1, dtype=float)


def _as_forecast(bands, lam, t, threshold, comp, band_reading, arrays):
    exponents, annual, levels, to_go, passes, total, passages, rates, shares = arrays
    return Forecast(
        bands=bands,
        wavelengths=lam,
        years=t,
        levels=levels,
        exponents=exponents,
        growth_rate_gf=growth_rate_gf(exponents),
        annual=annual,
        rate_db_per_year=DB_PER_NEPER * annual,
        years_to_threshold=to_go,
        passes_to_threshold=passes,
        threshold=threshold,
        passes_per_year=total,
        passages=passages,
        component_wavelengths=comp,
        component_annual=rates,
        component_shares=shares,
        band_reading=band_reading,
    )


def forecast_from_exponents(
    exponent,
    passes_per_year,
    bands,
    initial_levels,
    years,
    threshold=DEFAULT_THRESHOLD,
    band_reading="energy",
    components=DEFAULT_COMPONENTS,
):
    """The [`forecast`][jaxcorr.evolution.forecast] of classes whose growth exponents per wheelset passage
    come from elsewhere (e.g. the wear read on the centre line of the running band,
    [`jaxcorr.lateral_wear.centre_line`][jaxcorr.lateral_wear.centre_line]): exponent(wavelengths) returns
    them, shape (n_c, n) for the n component wavelengths (m, 1-D) it is given (-; > 0 grows);
    passes_per_year (n_c,) wheelset passages of each class a year. The rest as in
    [`forecast`][jaxcorr.evolution.forecast]; returns a [`Forecast`][jaxcorr.evolution.Forecast]."""
    bands, lam, comp, initial_levels, t = _checked(
        bands, initial_levels, years, threshold, band_reading, components
    )
    per_year = np.atleast_1d(np.asarray(passes_per_year, dtype=float))
    if per_year.ndim != 1 or not np.all(np.isfinite(per_year) & (per_year >= 0)):
        raise ValueError(f"passes_per_year = {passes_per_year!r} must be finite numbers >= 0, one per class")
    per_class = jnp.asarray(exponent(jnp.asarray(comp.ravel()))).reshape((-1,) + comp.shape)
    if per_class.shape[0] != per_year.size:
        raise ValueError(
            f"exponent gives {per_class.shape[0]} classes, passes_per_year has {per_year.size}: one each"
        )
    arrays = _levels_from_exponents(
        per_class, jnp.asarray(per_year), jnp.asarray(initial_levels), t, threshold
    )
    return _as_forecast(bands, lam, t, threshold, comp, band_reading, arrays)


def forecast(
    traffic,
    bands,
    initial_levels,
    years,
    threshold=DEFAULT_THRESHOLD,
    law=DEFAULT_LAW,
    band_reading="energy",
    components=DEFAULT_COMPONENTS,
):
    """Roughness level spectra after each of `years` years (int >= 1) of `traffic` for one-third-
    octave `bands` (indices k, eq 2) starting from `initial_levels` (dB re 1 um, one per band, shape
    (n_b,), shared equally in energy among the band's components; or one per component, shape
    (n_b, components), energy reading). band_reading: "energy" (default: each band the energy sum of
    `components` narrow-band components, log-spaced over the band, each growing with its own exponent,
    [`jaxcorr.band_energy`][jaxcorr.band_energy]) or "centre" (the band centre's exponent). Cost: one
    evaluation of the growth exponent at n_b components wavelengths per class and speed. Jitted after
    the checks; returns a [`Forecast`][jaxcorr.evolution.Forecast].

    Example:

    ```python
    import numpy as np
    import jaxcorr as jc
    from jaxcorr import evolution

    system = jc.load_preset("x2_uic60")
    traffic, law = jc.read_traffic(evolution.example_traffic_path(), system)
    bands = np.arange(3, 9)  # one-third-octave bands k: 20 mm to 63 mm
    f = jc.forecast(traffic, bands, np.zeros(6), 2, law=law)  # 2 years from 0 dB re 1 um
    print(f.levels[-1])  # dB re 1 um per band after two years
    ```
    """
    bands, lam, comp, initial_levels, t = _checked(
        bands, initial_levels, years, threshold, band_reading, components
    )
    check_traffic(traffic, comp.ravel())
    arrays = _forecast_arrays(
        tuple(traffic), jnp.asarray(comp), jnp.asarray(initial_levels), t, threshold, law
    )
    return _as_forecast(bands, lam, t, threshold, comp, band_reading, arrays)


# ---- traffic files -------------------------------------------------------------------------------

_CLASS_KEYS = {"name", "preset", "overrides", "speeds", "weights", "passes_per_year", "wheelset_spacings"}
_LAWS = {
    "energy": (EnergyWear, {"energy_coefficient": "coefficient", "density": "density"}),
    "archard": (
        ArchardWear,
        {"wear_coefficient": "wear_coefficient", "hardness": "hardness", "density": "density"},
    ),
}


def example_traffic_path():
    """Path of the shipped example traffic file (3 classes on the X2 line, see its comments)."""
    return str(resources.files("jaxcorr.traffic").joinpath("example.toml"))


def _wear_law(table, where):
    table = dict(table)
    kind = table.pop("law", "energy")
    if kind not in _LAWS:
        raise ParameterError(f"{where}: [wear] law = {kind!r} is not one of {', '.join(_LAWS)}")
    cls, keys = _LAWS[kind]
    unknown = set(table) - set(keys)
    if unknown:
        raise ParameterError(
            f"{where}: unknown [wear] key(s) {', '.join(sorted(unknown))} for law "
            f"{kind!r}; known: {', '.join(keys)}"
        )
    values = {keys[k]: float(v) for k, v in table.items()}
    for k, v in values.items():
        if not (np.isfinite(v) and v > 0):
            raise ParameterError(f"{where}: [wear] {k} = {v} must be finite and > 0")
    return cls(**values)


def read_traffic(path, base):
    """Read a traffic TOML file: a `[wear]` table (law = "energy" with energy_coefficient (kg/J) and
    density (kg/m^3), or law = "archard" with wear_coefficient, hardness (Pa), density) and one
    `[[vehicle]]` table per class with name, speeds (m/s), weights, passes_per_year (wheelset
    passages), optional overrides ({dotted path: value}), optional preset (the class's wheel, contact
    and model come from it; default: those of `base`) and optional wheelset_spacings (m, a bogie).
    The track of every class is `base`'s (one line); a class with its own preset takes nothing else
    from `base` (so command-line `--set` changes reach it only through the track).
    Returns (tuple of VehicleClass, wear law).

    Example:

    ```python
    import jaxcorr as jc
    from jaxcorr import evolution

    system = jc.load_preset("x2_uic60")  # the line's track
    traffic, law = jc.read_traffic(evolution.example_traffic_path(), system)
    print([c.name for c in traffic], type(law).__name__)  # three classes, ArchardWear
    ```
    """
    try:
        with open(path, "rb") as fh:
            data = tomllib.load(fh)
    except FileNotFoundError:
        raise ParameterError(f"traffic file '{path}' does not exist") from None
    except tomllib.TOMLDecodeError as err:
        raise ParameterError(f"traffic file '{path}': invalid TOML: {err}") from None
    where = os.path.basename(path)
    unknown = set(data) - {"name", "description", "wear", "vehicle"}
    if unknown:
        raise ParameterError(
            f"{where}: unknown section(s) {', '.join(sorted(unknown))}; known: wear, vehicle"
        )
    vehicles = data.get("vehicle", [])
    if not vehicles:
        raise ParameterError(f"{where}: no [[vehicle]] class")
    classes = []
    for i, table in enumerate(vehicles):
        name = str(table.get("name", f"vehicle {i + 1}"))
        bad = set(table) - _CLASS_KEYS
        missing = {"speeds", "weights", "passes_per_year"} - set(table)
        if bad or missing:
            raise ParameterError(
                f"{where}: class '{name}': unknown key(s) {sorted(bad)} / missing "
                f"{sorted(missing)}; known: {', '.join(sorted(_CLASS_KEYS))}"
            )
        system = base
        if "preset" in table:
            vehicle = load_preset(table["preset"])
            system = dataclasses.replace(vehicle, track=base.track)
        try:
            system = replace(system, dict(table.get("overrides", {})))
        except ParameterError as err:
            raise ParameterError(f"{where}: class '{name}': {err}") from None
        spacings = table.get("wheelset_spacings")
        if spacings is not None:
            try:
                spacings = check_spacings(spacings)
            except ValueError as err:
                raise ParameterError(f"{where}: class '{name}': {err}") from None
        try:
            vehicle_class = VehicleClass(
                system=system,
                speeds=tuple(float(v) for v in table["speeds"]),
                weights=tuple(float(v) for v in table["weights"]),
                passes_per_year=float(table["passes_per_year"]),
                name=name,
                spacings=spacings,
            )
        except (TypeError, ValueError):
            raise ParameterError(
                f"{where}: class '{name}': speeds, weights and passes_per_year must be numbers"
            ) from None
        check_class(vehicle_class, f"{where}: class ")
        classes.append(vehicle_class)
    return tuple(classes), _wear_law(data.get("wear", {}), where)


__all__ = [
    "DEFAULT_THRESHOLD",
    "Forecast",
    "VehicleClass",
    "annual_exponent",
    "check_traffic",
    "class_exponents",
    "example_traffic_path",
    "forecast",
    "forecast_from_exponents",
    "read_traffic",
    "years_to_threshold",
]


# ---- the forecast command's work -----------------------------------------------------------------

LOW_HZ_EULER_TAIL = 450.0  # the euler_tail track is valid above this (Afferrante & Ciavarella 2009)
SHORT_LAG_WAVELENGTH = 0.02  # m: below this the lag correction is no longer small (README)


def initial_levels(bands, roughness=None):
    """Initial band levels (dB re 1 um): of the profile CSV `roughness`
    ([`jaxcorr.roughness`][jaxcorr.roughness]), or the ISO 3095 limit spectrum (the initial roughness of
    Johansson & Nielsen 2007) when None."""
    from .roughness import iso3095_limit, profile_levels, read_profile_csv

    if roughness is None:
        return iso3095_limit(bands)
    x, z = read_profile_csv(roughness, min_points=16)  # a one-third-octave spectrum needs a few bins
    return np.asarray(profile_levels(x, z, bands))


def validity_notes(traffic, wavelengths):
    """Per band, '' or a short note where the linear model should not be trusted there: 'f<450Hz' for
    the euler_tail track below its validity, 'lag' for lambda < 20 mm with a lag correction."""
    from .params import EulerTail

    notes = []
    for lam in np.asarray(wavelengths):
        note = []
        if any(
            isinstance(c.system.track, EulerTail) and min(c.speeds) / lam < LOW_HZ_EULER_TAIL for c in traffic
        ):
            note.append("f<450Hz")
        if lam < SHORT_LAG_WAVELENGTH and any(c.system.model.lag != "none" for c in traffic):
            note.append("lag")
        notes.append(",".join(note))
    return notes


__all__ += ["initial_levels", "validity_notes"]
