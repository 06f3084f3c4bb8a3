"""Bad inputs are refused at the public boundary, before any computation: every public function (the
names of jaxcorr.__all__) raises a ValueError that names the parameter, the value given and the valid
range; every command exits with code 2 and one line on stderr that does the same, and writes nothing.

One row per (callable, parameter, bad value): negative, zero, NaN, infinite, a wrong type, an empty
file, a file with the wrong columns. A row gives the words the message must contain (the parameter,
the value as the message spells it, the valid range); "" stands for a value not echoed (a file's
content)."""

import dataclasses
import math
import os

import numpy as np
import pytest

import jaxcorr as jc
from jaxcorr.cli import main

NAN, INF = math.nan, math.inf
V, LAM = 30.0, 0.05  # a valid speed (m/s) and wavelength (m)
SPEEDS = np.array([20.0, 30.0])
WAVES = np.linspace(0.03, 0.1, 5)


@dataclasses.dataclass
class Files:
    empty: str
    wrong_columns: str
    words: str
    missing: str


@pytest.fixture(scope="module")
def files(tmp_path_factory):
    d = tmp_path_factory.mktemp("inputs")
    (d / "empty.csv").write_text("")
    (d / "wrong_columns.csv").write_text("x,y,z\n0.0,1e-6,3\n0.1,2e-6,4\n")
    (d / "words.csv").write_text("x,height\n0.0,a\n")
    return Files(*(str(d / n) for n in ("empty.csv", "wrong_columns.csv", "words.csv")), str(d / "none.csv"))


S = jc.load_preset("afferrante2009")
D = jc.load_preset("grassie_br_concrete")
SF = jc.replace(S, {"model.creep": "fastsim", "model.creep_grid": 8})


def _conditions(**kw):
    return jc.Conditions(**{"speeds": SPEEDS, "wavelengths": WAVES, **kw})


def _traffic(**kw):
    values = {"system": S, "speeds": (20.0, 30.0), "weights": (1.0, 1.0), "passes_per_year": 1e6, **kw}
    return (jc.VehicleClass(**values),)


def _optimise(conditions=None, vary=(0.1, 0.5), **options):
    conditions = _conditions() if conditions is None else conditions
    return jc.optimise(S, conditions, {"contact.tractive_ratio": vary}, progress=False, **options)


def _replace(path):
    return lambda x: jc.replace(S, {path: x})


ROWS = [
    # name, call(bad), bad values, words every message has besides the value
    ("w1 speed", lambda x: jc.w1(S, x, LAM), (-1.0, 0.0, NAN, INF, "fast"), ("speed", "> 0")),
    ("w1 wavelength", lambda x: jc.w1(S, V, x), (-0.05, 0.0, NAN, INF, [LAM, NAN]), ("wavelength", "> 0")),
    ("re_w1 speed", lambda x: jc.re_w1(S, x, LAM), (-1.0, NAN), ("speed", "> 0")),
    ("re_w1 wavelength", lambda x: jc.re_w1(S, V, x), (0.0, INF), ("wavelength", "> 0")),
    ("response speed", lambda x: jc.response(S, x, LAM), (-1.0, 0.0, NAN, INF), ("speed", "> 0")),
    ("response wavelength", lambda x: jc.response(S, V, x), (-0.05, NAN), ("wavelength", "> 0")),
    (
        "growth_map speeds",
        lambda x: jc.growth_map(S, [x, 30.0], WAVES),
        (-10.0, 0.0, NAN, INF),
        ("speeds", "> 0"),
    ),
    (
        "growth_map wavelengths",
        lambda x: jc.growth_map(S, SPEEDS, [0.02, x, 0.2]),
        (-0.05, NAN, INF),
        ("wavelengths", "> 0"),
    ),
    ("worst_re_w1 speeds", lambda x: jc.worst_re_w1(S, [x], WAVES), (-10.0, NAN), ("speeds", "> 0")),
    (
        "worst_re_w1 wavelengths",
        lambda x: jc.worst_re_w1(S, SPEEDS, [0.02, 0.05, x]),
        (0.0, INF),
        ("wavelengths", "> 0"),
    ),
    ("Conditions speeds", lambda x: _conditions(speeds=[x]), (-1.0, 0.0, NAN, INF), ("speeds", "> 0")),
    (
        "Conditions wavelengths",
        lambda x: _conditions(wavelengths=[0.02, 0.05, x]),
        (-0.1, NAN),
        ("wavelengths", "> 0"),
    ),
    ("Conditions weights", lambda x: _conditions(weights=[1.0, x]), (-1.0, NAN, INF), ("weights", ">= 0")),
    ("Conditions positions", lambda x: _conditions(positions=[x]), (-0.1, NAN, INF), ("positions", ">= 0")),
    (
        "worst_growth conditions",
        lambda x: jc.worst_growth(S, x),
        ("fast", None),
        ("conditions", "Conditions"),
    ),
    (
        "worst_wavelength conditions",
        lambda x: jc.worst_wavelength(S, x),
        ("fast",),
        ("conditions", "Conditions"),
    ),
    (
        "soft_worst_growth temperature",
        lambda x: jc.soft_worst_growth(S, _conditions(), x),
        (-1.0, 0.0, NAN, INF),
        ("temperature", "> 0"),
    ),
    (
        "dynamics_omitted_growth speed",
        lambda x: jc.dynamics_omitted_growth(S, x, LAM),
        (-1.0, NAN),
        ("speed", "> 0"),
    ),
    (
        "dynamics_omitted_growth wavelength",
        lambda x: jc.dynamics_omitted_growth(S, V, x),
        (0.0, INF),
        ("wavelength", "> 0"),
    ),
    ("growth_exponent speed", lambda x: jc.growth_exponent(S, x, LAM), (-1.0, 0.0, NAN), ("speed", "> 0")),
    ("growth_exponent wavelength", lambda x: jc.growth_exponent(S, V, x), (-1.0, INF), ("wavelength", "> 0")),
    (
        "growth_exponent law",
        lambda x: jc.growth_exponent(S, V, LAM, x),
        ("energy", None),
        ("law", "EnergyWear"),
    ),
    ("wear_rate speed", lambda x: jc.wear_rate(S, x, LAM), (-1.0, NAN), ("speed", "> 0")),
    (
        "passes_to_grow from_amplitude",
        lambda x: jc.passes_to_grow(S, V, LAM, x, 50e-6),
        (-1e-6, 0.0, NAN, INF),
        ("from_amplitude", "> 0"),
    ),
    (
        "passes_to_grow to_amplitude",
        lambda x: jc.passes_to_grow(S, V, LAM, 5e-6, x),
        (-1e-6, 0.0, NAN, INF),
        ("to_amplitude", "> 0"),
    ),
    (
        "EnergyWear coefficient",
        lambda x: jc.growth_exponent(S, V, LAM, jc.EnergyWear(coefficient=x)),
        (-1e-9, 0.0, NAN, INF, "k"),
        ("law.coefficient", "> 0"),
    ),
    (
        "EnergyWear density",
        lambda x: jc.wear_rate(S, V, LAM, jc.EnergyWear(density=x)),
        (-7800.0, 0.0, NAN),
        ("law.density", "> 0"),
    ),
    (
        "ArchardWear wear_coefficient",
        lambda x: jc.growth_exponent(S, V, LAM, jc.ArchardWear(wear_coefficient=x)),
        (-1e-4, 0.0, NAN, INF),
        ("law.wear_coefficient", "> 0"),
    ),
    (
        "ArchardWear hardness",
        lambda x: jc.passes_to_grow(S, V, LAM, 5e-6, 5e-5, jc.ArchardWear(hardness=x)),
        (-1.0, 0.0, INF),
        ("law.hardness", "> 0"),
    ),
    (
        "ArchardWear density",
        lambda x: jc.bogie_growth_exponent(S, V, LAM, [0.0, 2.5], jc.ArchardWear(density=x)),
        (0.0, NAN),
        ("law.density", "> 0"),
    ),
    (
        "bogie_growth_exponent spacings",
        lambda x: jc.bogie_growth_exponent(S, V, LAM, [0.0, x]),
        (-2.5, NAN, INF),
        ("spacings", ""),
    ),
    (
        "bogie_response speed",
        lambda x: jc.bogie_response(S, x, LAM, [0.0, 2.5]),
        (-1.0, 0.0, NAN),
        ("speed", "> 0"),
    ),
    (
        "bogie_response spacings",
        lambda x: jc.bogie_response(S, V, LAM, [0.0, x]),
        (-2.5, NAN, INF),
        ("spacings", ""),
    ),
    (
        "contact_force_matrix omega",
        lambda x: jc.contact_force_matrix(S, x, [0.0, 2.5]),
        (-1.0, 0.0, NAN, INF),
        ("omega", "> 0"),
    ),
    (
        "contact_force_matrix spacings",
        lambda x: jc.contact_force_matrix(S, 3000.0, [0.0, x]),
        (-2.5, NAN),
        ("spacings", ""),
    ),
    (
        "stability_map speeds",
        lambda x: jc.stability_map(S, [x, 30.0], [0.95]),
        (-1.0, 0.0, NAN, INF),
        ("speeds", "> 0"),
    ),
    (
        "stability_map tractive_ratios",
        lambda x: jc.stability_map(S, [30.0], [x]),
        (-0.1, 1.0, 1.5, NAN),
        ("tractive_ratios", "[0, 1)"),
    ),
    (
        "receptance omega",
        lambda x: jc.receptance(D.track, x),
        (-1.0, 0.0, NAN, INF, "fast"),
        ("omega", "> 0"),
    ),
    ("receptance x", lambda x: jc.receptance(D.track, 3000.0, x), (NAN, INF), ("x", "finite")),
    ("receptance track", lambda x: jc.receptance(x, 3000.0), ("discrete", None), ("track", "EulerTail")),
    (
        "surface_receptance omega",
        lambda x: jc.surface_receptance(D.track, x, 0.0, 0.0),
        (-1.0, 0.0, NAN, INF, "fast"),
        ("omega", "> 0"),
    ),
    (
        "surface_receptance x_response",
        lambda x: jc.surface_receptance(D.track, 3000.0, x, 0.0),
        (NAN, INF),
        ("x_response", "finite"),
    ),
    (
        "surface_receptance x_force",
        lambda x: jc.surface_receptance(D.track, 3000.0, 0.0, x),
        (NAN, INF),
        ("x_force", "finite"),
    ),
    (
        "surface_receptance track",
        lambda x: jc.surface_receptance(x, 3000.0, 0.0, 0.0),
        ("discrete", None),
        ("track", "EulerTail"),
    ),
    (
        "wheel_receptance omega",
        lambda x: jc.wheel_receptance(S.wheel, x),
        (-1.0, 0.0, NAN, INF),
        ("omega", "> 0"),
    ),
    (
        "kalker_coefficients a_over_b",
        lambda x: jc.kalker_coefficients(x, 0.3),
        (-1.0, 0.0, NAN, INF),
        ("a_over_b", "(0, inf)"),
    ),
    (
        "kalker_coefficients poisson_ratio",
        lambda x: jc.kalker_coefficients(1.0, x),
        (-0.1, 0.6, NAN),
        ("poisson_ratio", "[0, 0.5]"),
    ),
    (
        "rolling_transfer wavelength",
        lambda x: jc.rolling_transfer(S, x),
        (-0.05, 0.0, NAN, INF),
        ("wavelength", "> 0"),
    ),
    ("rolling_transfer drive", lambda x: jc.rolling_transfer(S, LAM, x), ("torque",), ("drive", "load")),
    (
        "rolling_transfer amplitude",
        lambda x: jc.rolling_transfer(S, LAM, amplitude=x),
        (-0.01, 0.0, 0.5, NAN),
        ("amplitude", "(0, 0.5)"),
    ),
    ("rolling_transfer nx", lambda x: jc.rolling_transfer(S, LAM, nx=x), (0, -4, 2.5), ("nx", "")),
    ("rolling_transfer ny", lambda x: jc.rolling_transfer(S, LAM, ny=x), (0, -4), ("ny", "")),
    ("rolling_transfer periods", lambda x: jc.rolling_transfer(S, LAM, periods=x), (0, -1), ("periods", "")),
    (
        "rolling_transfer flexibility",
        lambda x: jc.rolling_transfer(S, LAM, flexibility=x),
        ("four",),
        ("flexibility", "three"),
    ),
    (
        "rolling_transfer pressure_shape",
        lambda x: jc.rolling_transfer(S, LAM, pressure_shape=x),
        ("square",),
        ("pressure_shape", "elliptic"),
    ),
    (
        "wear_distribution speed",
        lambda x: jc.wear_distribution(SF, x, LAM),
        (-1.0, 0.0, NAN),
        ("speed", "> 0"),
    ),
    (
        "wear_distribution wavelength",
        lambda x: jc.wear_distribution(SF, V, x),
        (-1.0, INF),
        ("wavelength", "> 0"),
    ),
    (
        "wear_distribution wear_coefficient",
        lambda x: jc.wear_distribution(SF, V, LAM, wear_coefficient=x),
        (-1e-4, 0.0, NAN),
        ("wear_coefficient", "> 0"),
    ),
    (
        "wear_distribution hardness",
        lambda x: jc.wear_distribution(SF, V, LAM, hardness=x),
        (0.0, INF),
        ("hardness", "> 0"),
    ),
    (
        "band_levels z",
        lambda x: jc.band_levels(np.array([0.0, x, 0.0, 1e-6] * 64), 1e-3, [0, 1]),
        (NAN, INF),
        ("z", "finite"),
    ),
    (
        "band_levels spacing",
        lambda x: jc.band_levels(np.zeros(256), x, [0, 1]),
        (-1e-3, 0.0, NAN, INF),
        ("spacing", "> 0"),
    ),
    (
        "band_levels detrend",
        lambda x: jc.band_levels(np.zeros(256), 1e-3, [0, 1], detrend=x),
        ("cubic",),
        ("detrend", "linear"),
    ),
    (
        "band_levels bands",
        lambda x: jc.band_levels(np.zeros(256), 1e-3, x),
        ([], [0.5], [NAN]),
        ("bands", ""),
    ),
    ("iso3095_limit bands", lambda x: jc.iso3095_limit(x), ([40], [0.5], []), ("bands", "")),
    (
        "synthetic_profile levels",
        lambda x: jc.synthetic_profile([x, 0.0], [0, 1], 2.0, 1e-3),
        (NAN, INF),
        ("levels", "finite"),
    ),
    (
        "synthetic_profile length",
        lambda x: jc.synthetic_profile([0.0, 0.0], [0, 1], x, 1e-3),
        (-2.0, 0.0, NAN, INF),
        ("length", "> 0"),
    ),
    (
        "synthetic_profile spacing",
        lambda x: jc.synthetic_profile([0.0, 0.0], [0, 1], 2.0, x),
        (-1e-3, 0.0, NAN),
        ("spacing", "> 0"),
    ),
    (
        "forecast years",
        lambda x: jc.forecast(_traffic(), [0, 1], [0.0, 0.0], x),
        (0, -1, 1.5, NAN),
        ("years", ">= 1"),
    ),
    (
        "forecast threshold",
        lambda x: jc.forecast(_traffic(), [0, 1], [0.0, 0.0], 2, threshold=x),
        (-1e-5, 0.0, NAN, INF),
        ("threshold", "> 0"),
    ),
    (
        "forecast initial_levels",
        lambda x: jc.forecast(_traffic(), [0, 1], [0.0, x], 2),
        (NAN, INF),
        ("initial_levels", "finite"),
    ),
    (
        "forecast traffic speeds",
        lambda x: jc.forecast(_traffic(speeds=(x, 30.0)), [0, 1], [0.0, 0.0], 2),
        (-20.0, 0.0, NAN),
        ("speeds", "> 0"),
    ),
    (
        "forecast traffic weights",
        lambda x: jc.forecast(_traffic(weights=(x, 1.0)), [0, 1], [0.0, 0.0], 2),
        (-1.0, NAN),
        ("weights", ">= 0"),
    ),
    (
        "forecast traffic passes_per_year",
        lambda x: jc.forecast(_traffic(passes_per_year=x), [0, 1], [0.0, 0.0], 2),
        (-1.0, NAN, INF),
        ("passes_per_year", ">= 0"),
    ),
    (
        "forecast traffic",
        lambda x: jc.forecast(x, [0, 1], [0.0, 0.0], 2),
        ((),),
        ("traffic", "vehicle class"),
    ),
    (
        "years_to_threshold wavelengths",
        lambda x: jc.years_to_threshold(_traffic(), [0.05, x], [0.0, 0.0]),
        (-0.05, 0.0, NAN),
        ("wavelengths", "> 0"),
    ),
    (
        "years_to_threshold threshold",
        lambda x: jc.years_to_threshold(_traffic(), [0.05], [0.0], threshold=x),
        (-1e-5, 0.0, NAN),
        ("threshold", "> 0"),
    ),
    (
        "years_to_threshold initial_levels",
        lambda x: jc.years_to_threshold(_traffic(), [0.05, 0.1], [0.0, x]),
        (NAN, INF),
        ("initial_levels", "finite"),
    ),
    (
        "replace contact.friction",
        _replace("contact.friction"),
        (-0.4, 0.0, NAN, INF, "high"),
        ("contact.friction", "(0, inf)"),
    ),
    (
        "replace contact.tractive_ratio",
        _replace("contact.tractive_ratio"),
        (-0.1, 1.0, NAN),
        ("contact.tractive_ratio", "[0, 1)"),
    ),
    (
        "replace rail.poisson_ratio",
        _replace("rail.poisson_ratio"),
        (-0.1, 0.5, NAN),
        ("rail.poisson_ratio", "[0, 0.5)"),
    ),
    ("replace wheel.mass", _replace("wheel.mass"), (-350.0, 0.0, INF), ("wheel.mass", "(0, inf)")),
    ("replace wheel.inertia", _replace("wheel.inertia"), (-1.0, NAN, -INF), ("wheel.inertia", "[0, inf]")),
    ("replace ripple.amplitude", _replace("ripple.amplitude"), (0.0, NAN), ("ripple.amplitude", "(0, inf)")),
    ("replace model.creep", _replace("model.creep"), ("kalker", 1.0), ("model.creep", "carter")),
    ("replace model.transient", _replace("model.transient"), ("yes", 1), ("model.transient", "true")),
    (
        "validate contact.normal_load",
        lambda x: jc.validate(dataclasses.replace(S, contact=dataclasses.replace(S.contact, normal_load=x))),
        (-1.0, 0.0, NAN, "heavy"),
        ("contact.normal_load", "(0, inf)"),
    ),
    (
        "validate track.spacing",
        lambda x: jc.validate(dataclasses.replace(D, track=dataclasses.replace(D.track, spacing=x))),
        (-0.6, 0.0, NAN, INF),
        ("track.spacing", "(0, inf)"),
    ),
    ("get path", lambda x: jc.get(S, x), ("wheel.mas", "wheel"), ("wheel", "")),
    (
        "load_preset overrides",
        lambda x: jc.load_preset("afferrante2009", {"wheel.radius": x}),
        (-0.46, 0.0, NAN, INF),
        ("wheel.radius", "(0, inf)"),
    ),
    (
        "load_preset name_or_path",
        lambda x: jc.load_preset(x),
        ("afferante2009", "missing.toml"),
        ("preset", ""),
    ),
    (
        "optimise starts",
        lambda x: _optimise(starts=x),
        (0, -1),
        ("starts", ">= 1"),
    ),
    (
        "optimise learning_rate",
        lambda x: _optimise(learning_rate=x),
        (-0.1, 0.0, NAN, INF),
        ("learning_rate", "> 0"),
    ),
    (
        "optimise max_iter",
        lambda x: _optimise(max_iter=x),
        (0, -5),
        ("max_iter", ">= 1"),
    ),
    (
        "optimise tol",
        lambda x: _optimise(tol=x),
        (-1e-4, NAN),
        ("tol", ">= 0"),
    ),
    (
        "optimise patience",
        lambda x: _optimise(patience=x),
        (0, -1),
        ("patience", ">= 1"),
    ),
    (
        "optimise penalty",
        lambda x: _optimise(penalty=x),
        (-1.0, NAN),
        ("penalty", ">= 0"),
    ),
    (
        "optimise temperature",
        lambda x: _optimise(temperature=x),
        (-1.0, 0.0, NAN),
        ("temperature", "> 0"),
    ),
    (
        "optimise vary",
        lambda x: _optimise(vary=x),
        ((0.5, 0.1), (0.1, 1.5), (NAN, 0.5)),
        ("contact.tractive_ratio", ""),
    ),
    (
        "optimise conditions",
        lambda x: _optimise(conditions=x),
        ("fast",),
        ("conditions", "Conditions"),
    ),
    ("sensitivity conditions", lambda x: jc.sensitivity(S, x), ("fast", None), ("conditions", "Conditions")),
    ("map_chunked speeds", lambda x: jc.map_chunked(S, [x, 30.0], WAVES), (-10.0, NAN), ("speeds", "> 0")),
    (
        "map_chunked chunk_points",
        lambda x: jc.map_chunked(S, SPEEDS, WAVES, chunk_points=x),
        (0, -1, 2.5),
        ("chunk_points", ">= 1"),
    ),
    (
        "map_chunked n_devices",
        lambda x: jc.map_chunked(S, SPEEDS, WAVES, n_devices=x),
        (0, -1),
        ("n_devices", "1 <= n_devices"),
    ),
    (
        "parameter_sweep values",
        lambda x: jc.parameter_sweep(S, {"contact.tractive_ratio": [0.2, x]}, SPEEDS, WAVES),
        (-0.1, 1.5, NAN),
        ("contact.tractive_ratio", "[0, 1)"),
    ),
    (
        "parameter_sweep chunk_points",
        lambda x: jc.parameter_sweep(S, {"contact.tractive_ratio": [0.2]}, SPEEDS, WAVES, chunk_points=x),
        (0, -1),
        ("chunk_points", ">= 1"),
    ),
    (
        "product_sweep axes",
        lambda x: jc.product_sweep(S, {"wheel.mass": [300.0, x]}, SPEEDS, WAVES),
        (-1.0, 0.0, NAN),
        ("wheel.mass", "(0, inf)"),
    ),
    ("make_plan speed", lambda x: jc.make_plan(D, x, 5.0), (-30.0, 0.0, NAN, INF), ("speed", "> 0")),
    ("make_plan travel", lambda x: jc.make_plan(D, 30.0, x), (-5.0, 0.0, NAN, INF), ("travel", "> 0")),
    ("make_plan margin", lambda x: jc.make_plan(D, 30.0, 5.0, margin=x), (-1.0, NAN), ("margin", "")),
    (
        "make_plan f_max_hz",
        lambda x: jc.make_plan(D, 30.0, 5.0, f_max_hz=x),
        (-1.0, 0.0, NAN, INF),
        ("f_max_hz", "> 0"),
    ),
    (
        "make_plan settle_time",
        lambda x: jc.make_plan(D, 30.0, 5.0, settle_time=x),
        (-0.01, NAN, INF),
        ("settle_time", ">= 0"),
    ),
    (
        "make_plan creep_law",
        lambda x: jc.make_plan(D, 30.0, 5.0, creep_law=x),
        ("coulomb", 1),
        ("creep_law", "carter"),
    ),
    (
        "make_plan wheel_offsets",
        lambda x: jc.make_plan(D, 30.0, 5.0, wheel_offsets=(0.0, x)),
        (-2.5, NAN, INF),
        ("wheel_offsets", ""),
    ),
    ("make_plan system", lambda x: jc.make_plan(x, 30.0, 5.0), ("x", None), ("system", "jaxcorr.System")),
    ("make_plan track", lambda x: jc.make_plan(x, 30.0, 5.0), (S,), ("track", "")),
    (
        "validation_table speed",
        lambda x: jc.validation_table(D, x, [300.0]),
        (-30.0, 0.0, NAN),
        ("speed", "> 0"),
    ),
    (
        "validation_table frequencies_hz",
        lambda x: jc.validation_table(D, 30.0, [300.0, x]),
        (-300.0, 0.0, NAN, INF),
        ("frequencies_hz", "> 0"),
    ),
    (
        "validation_table amplitude",
        lambda x: jc.validation_table(D, 30.0, [300.0], amplitude=x),
        (-1e-7, 0.0, NAN),
        ("amplitude", "> 0"),
    ),
    (
        "enable_compilation_cache min_compile_time",
        lambda x: jc.enable_compilation_cache(os.devnull + "_nope", min_compile_time=x),
        (-1.0, NAN),
        ("min_compile_time", ">= 0"),
    ),
]


@pytest.mark.parametrize("kind", ["nan", "short", "2-D", "inf in a good shape"])
def test_simulate_refuses_a_bad_profile(kind):
    plan = jc.make_plan(D, 30.0, 2.0)
    n = 2 * plan.n_steps + 1
    profile = {
        "nan": np.full((41, 2), NAN),
        "short": np.zeros((0, 2)),
        "2-D": np.zeros((2, 2, 2)),
        "inf in a good shape": np.where(np.arange(n) == 3, np.inf, 0.0),
    }[kind]
    with pytest.raises(ValueError, match="profile"):
        jc.simulate(D, plan, profile)


def _spelled(value):
    """How a message spells the bad value."""
    if isinstance(value, float) and math.isnan(value):
        return "nan"
    if isinstance(value, float) and math.isinf(value):
        return "inf"
    if isinstance(value, float) and value == int(value):
        return f"{value:g}"
    if isinstance(value, (int, float, str)):
        return str(value)
    return ""


CASES = [(name, call, bad, words) for name, call, bads, words in ROWS for bad in bads]


@pytest.mark.parametrize("name, call, bad, words", CASES, ids=[f"{c[0]} = {c[2]!r}"[:60] for c in CASES])
def test_library_refuses_with_the_parameter_value_and_range(name, call, bad, words):
    with pytest.raises(ValueError) as err:
        call(bad)
    message = str(err.value).lower()
    for word in (*words, _spelled(bad)):
        assert word.lower() in message, f"{name}: {word!r} missing from {err.value}"


def test_every_public_function_has_a_row():
    rowed = {name.split()[0] for name, *_ in ROWS}
    # no argument to get wrong (parameter_paths, list_presets), files (read_traffic, below), pure
    # special functions that take any real (j0, j1), the compiled pass (simulate, above)
    untested = {"parameter_paths", "list_presets", "preset_toml", "j0", "j1", "read_traffic", "simulate"}
    functions = {
        n
        for n in jc.__all__
        if callable(getattr(jc, n)) and not isinstance(getattr(jc, n), type(jc)) and n[0].islower()
    }
    assert functions - rowed - untested == set()
    classes_with_arguments = {"Conditions", "EnergyWear", "ArchardWear"}
    assert classes_with_arguments <= rowed


# --- files -------------------------------------------------------------------------------------------

FILE_ROWS = [
    # name, call(path), which file, words
    ("read_traffic path", lambda p: jc.read_traffic(p, S), "missing", ("traffic file", "does not exist")),
    ("read_traffic path", lambda p: jc.read_traffic(p, S), "empty", ("vehicle",)),
    ("read_traffic path", lambda p: jc.read_traffic(p, S), "words", ("invalid toml",)),
    ("read_traffic speeds", lambda p: jc.read_traffic(p, S), "negative_speed", ("speeds", "-20", "> 0")),
    ("load_preset name_or_path", jc.load_preset, "empty", ("[rail]",)),
    ("load_preset name_or_path", jc.load_preset, "words", ("toml",)),
    ("load_preset name_or_path", jc.load_preset, "bad_value", ("contact.friction", "-0.4", "(0, inf)")),
    ("measured receptance", lambda p: _measured(p), "empty", ("4 rows",)),
    ("measured receptance", lambda p: _measured(p), "wrong_columns", ("line 2", "2 columns", "expected 3")),
    ("measured receptance", lambda p: _measured(p), "words", ("line 2", "three numbers")),
    ("measured receptance", lambda p: _measured(p), "missing", ("cannot read",)),
]


def _measured(path):
    from jaxcorr.receptances.measured_data import read_csv

    return read_csv(path)


@pytest.fixture
def bad_files(tmp_path):
    preset = jc.preset_toml(S).replace("friction = 0.4", "friction = -0.4")
    texts = {
        "empty": "",
        "wrong_columns": "f_hz,re\n100,1e-9\n",
        "words": "f_hz,re,im\n100,a,b\n",
        "negative_speed": '[[vehicle]]\nname = "x"\nspeeds = [-20.0]\nweights = [1.0]\npasses_per_year = 1e6\n',
        "bad_value": preset,
    }
    paths = {k: tmp_path / f"{k}.toml" for k in ("empty", "words", "negative_speed", "bad_value")}
    paths.update({k: tmp_path / f"{k}.csv" for k in ("wrong_columns",)})
    for k, p in paths.items():
        p.write_text(texts[k])
    csv_paths = {k: tmp_path / f"{k}.csv" for k in ("empty", "words")}
    for k, p in csv_paths.items():
        p.write_text(texts[k])
    return {"toml": paths, "csv": {**csv_paths, "wrong_columns": paths["wrong_columns"]}, "dir": tmp_path}


@pytest.mark.parametrize("name, call, which, words", FILE_ROWS, ids=[f"{r[0]}: {r[2]}" for r in FILE_ROWS])
def test_bad_files_are_refused_naming_the_file_and_the_problem(bad_files, name, call, which, words):
    kind = "csv" if name.startswith("measured") else "toml"
    path = bad_files[kind].get(which, bad_files["dir"] / f"none.{kind}")
    with pytest.raises(ValueError) as err:
        call(str(path))
    message = str(err.value).lower()
    for word in words:
        assert word.lower() in message, f"{name}: {word!r} missing from {err.value}"


# --- commands ------------------------------------------------------------------------------------------

FIG = "OUT/x.png"
VARY = ["--vary", "contact.tractive_ratio=0.1:0.6"]
CLI_ROWS = [
    # argv, words of the one-line message
    (["map", "--out", FIG, "--speeds", "10:nan:5"], ("--speeds", "10:nan:5")),
    (["map", "--out", FIG, "--speeds", "0:60:5"], ("--speeds", "0 < lo < hi")),
    (["map", "--out", FIG, "--speeds", "10:inf:5"], ("--speeds", "inf")),
    (["map", "--out", FIG, "--speeds", "10:60:x"], ("--speeds", "lo:hi:n")),
    (["map", "--out", FIG, "--wavelengths-mm", "20:200:2"], ("--wavelengths-mm", "3 <= n")),
    (["map", "--out", FIG, "--set", "wheel.mass=inf"], ("wheel.mass", "inf", "(0, inf)")),
    (["map", "--out", FIG, "--set", "contact.friction=nan"], ("contact.friction", "nan", "(0, inf)")),
    (["map", "--out", FIG, "--set", "contact.friction=high"], ("contact.friction", "high")),
    (["map", "--out", FIG, "--set", "rail.youngs_modulus=0"], ("rail.youngs_modulus", "0", "(0, inf)")),
    (["map", "--out", FIG, "--preset", "OUT/empty.toml"], ("[rail]",)),
    (
        ["receptance", "--preset", "grassie_br_concrete", "--out", FIG, "--freq-hz", "0:3000:10"],
        ("--freq-hz", "0 < lo"),
    ),
    (
        ["receptance", "--preset", "grassie_br_concrete", "--out", FIG, "--freq-hz", "20:nan:10"],
        ("--freq-hz", "nan"),
    ),
    (["stability", "--out", FIG, "--tractive-ratios", "nan:0.99:3"], ("--tractive-ratios", "nan")),
    (["stability", "--out", FIG, "--speeds", "0:60:4"], ("--speeds", "0 < lo")),
    (["forecast", "--years", "0", "--out", FIG], ("years", "0", ">= 1")),
    (["forecast", "--years", "2", "--threshold-um", "0", "--out", FIG], ("threshold", "0", "> 0")),
    (["forecast", "--years", "2", "--threshold-um", "nan", "--out", FIG], ("threshold", "nan", "> 0")),
    (["forecast", "--years", "2", "--roughness", "OUT/empty.csv", "--out", FIG], ("empty.csv",)),
    (["forecast", "--years", "2", "--roughness", "OUT/wrong.csv", "--out", FIG], ("wrong.csv", "columns")),
    (["forecast", "--years", "2", "--traffic", "OUT/empty.toml", "--out", FIG], ("empty.toml", "vehicle")),
    (
        ["reproduce", "--out", "OUT/figs", "--set", "contact.tractive_ratio=1.5"],
        ("contact.tractive_ratio", "1.5", "[0, 1)"),
    ),
    (["simulate", "--out", FIG, "--speed", "0"], ("--speed", "0", "> 0")),
    (["simulate", "--out", FIG, "--speed", "nan"], ("--speed", "nan", "> 0")),
    (["simulate", "--out", FIG, "--speed", "inf"], ("speed", "inf", "> 0")),
    (["simulate", "--out", FIG, "--speed", "fast"], ("--speed", "fast")),
    (["simulate", "--out", FIG, "--f-max-hz", "0"], ("--f-max-hz", "0", "> 0")),
    (["simulate", "--out", FIG, "--ripple-mm", "50:nan"], ("--ripple-mm", "nan")),
    (["simulate", "--out", FIG, "--wheel-offsets", "0,nan"], ("--wheel-offsets", "nan")),
    (["simulate", "--out", FIG, "--roughness", "OUT/empty.csv"], ("empty.csv",)),
    (["simulate", "--out", FIG, "--roughness", "OUT/wrong.csv"], ("wrong.csv", "columns")),
    (["simulate", "--validate", "--freq-hz", "0:1500:3"], ("--freq-hz", "0 < lo")),
    (["sensitivity", "--out", FIG, "--weights", "1,-1"], ("weights", "-1", ">= 0")),
    (["sensitivity", "--out", FIG, "--weights", "1,nan"], ("weights", "nan")),
    (["optimise", *VARY, "--out", "OUT/b.toml", "--learning-rate", "nan"], ("--learning-rate", "nan", "> 0")),
    (["optimise", *VARY, "--out", "OUT/b.toml", "--max-iter", "0"], ("--max-iter = 0", ">= 1")),
    (
        ["optimise", "--vary", "contact.tractive_ratio=0.1:1.5", "--out", "OUT/b.toml"],
        ("contact.tractive_ratio", "1.5", "[0, 1)"),
    ),
    (["optimise", "--vary", "wheel.mass=nan:400", "--out", "OUT/b.toml"], ("wheel.mass", "nan")),
    (
        ["sweep", "--vary", "contact.tractive_ratio=0.2:1.5:3", "--data", "OUT/s.csv"],
        ("contact.tractive_ratio", "[0, 1)"),
    ),
    (["sweep", "--vary", "wheel.mass=nan:400:3", "--data", "OUT/s.csv"], ("wheel.mass", "nan")),
    (["validate", "x9", "--out", "OUT/v"], ("study", "x9")),
]


@pytest.mark.parametrize("argv, words", CLI_ROWS, ids=[" ".join(a) for a, _ in CLI_ROWS])
def test_command_refuses_with_exit_code_2_naming_the_parameter(tmp_path, capsys, argv, words):
    inputs = tmp_path / "in"
    inputs.mkdir()
    (inputs / "empty.toml").write_text("")
    (inputs / "empty.csv").write_text("")
    (inputs / "wrong.csv").write_text("x,height,extra\n0.0,1e-6,1\n0.1,2e-6,1\n")
    out = tmp_path / "out"
    out.mkdir()
    args = [
        a.replace("OUT/empty", str(inputs / "empty")).replace("OUT/wrong", str(inputs / "wrong"))
        for a in argv
    ]
    code = main([a.replace("OUT", str(out)) for a in args])
    _, err = capsys.readouterr()
    assert code == 2, err
    assert err.count("\n") == 1 and err.startswith("jaxcorr: error:"), err
    for word in words:
        assert word.lower() in err.lower(), f"{word!r} missing from {err}"
    assert os.listdir(out) == []
