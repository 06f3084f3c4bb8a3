"""A design study described in a TOML file, for `jaxcorr optimise --study FILE.toml`: the base system, the
design variables with their bounds and maps, the operating conditions, the constraints and the optimiser.
[`load_study`][jaxcorr.design_toml.load_study] reads and checks the file (every bad entry is refused with
its name, value and valid range before anything is computed);
[`build`][jaxcorr.design_toml.build] makes the [`Study`][jaxcorr.design_study.Study] of
[`jaxcorr.design_study`][jaxcorr.design_study] from it. The format (all values SI unless the key names the
unit):

```toml
[base]
preset = "metro_cologne_egg"   # a shipped preset, or a system .toml (relative to this file)
[base.set]                     # optional overrides, dotted path = value
"model.wheel_rotation" = "torsion"

[conditions]
speeds_kmh = [30, 40, 50, 60, 70]           # or speeds_m_per_s; a list or {lo, hi, n}
wavelengths_mm = { lo = 30, hi = 300, n = 28 } # or a list
weights = [1, 2, 3, 2, 1]                   # optional: passages per speed (a traffic mix)
positions_m = [0.0, 0.3]                    # optional: metres from a support (the worst is taken)

[constraints]                  # optional, each entry too
max_deflection_mm = 1.5        # static rail deflection under the wheel load
min_stability_margin = 0.0     # 1/s, the wheel's rotational loop
stability_speeds_kmh = [30, 70] # optional: where the margin is checked (default: the conditions' speeds)
min_tractive_ratio = 0.25      # traction share the axle must transmit

[optimiser]                    # optional
method = "adam"                # or "lbfgs"
iterations = 150
time_budget_s = 60             # optional wall-time limit
learning_rate = 0.1            # Adam's step in the bounded coordinate

[[parameters]]                 # one table per design variable
path = "track.pad_stiffness"
lo = 5e6
hi = 200e6
transform = "log"              # optional: "log" (needs lo > 0) or "linear" (= "box"); default log if lo > 0
# index = 2                    # the entry of a list-valued parameter (e.g. wheel.modal_frequencies_hz)
```
"""

import dataclasses
import math
import os
import tomllib
from typing import Any

import numpy as np

from . import design_study as ds
from .objectives import Conditions
from .params import ParameterError, field_info, get, resolve_path
from .presets import load_preset

SECTIONS = {"base", "conditions", "constraints", "optimiser", "parameters"}
OPTIMISER_DEFAULTS = {"method": "adam", "iterations": 100, "time_budget_s": None, "learning_rate": 0.1}
MAX_ITERATIONS = 100_000
TRANSFORM_NAMES = {"log": "log", "linear": "box", "box": "box"}


@dataclasses.dataclass(frozen=True)
class StudyFile:
    """A checked study description: `base` System, `variables` (tuple of
    [`Variable`][jaxcorr.design_study.Variable]), `conditions`, the constraint limits `deflection_limit`
    (m or None), `stability_speeds` (m/s, (k,) or None), `stability_minimum` (1/s), `min_tractive_ratio`
    (- or None), and `optimiser` {method, iterations, time_budget_s, learning_rate}. Nothing computed yet."""

    base: Any
    variables: tuple
    conditions: Any
    deflection_limit: float | None
    stability_speeds: Any
    stability_minimum: float
    min_tractive_ratio: float | None
    optimiser: dict


def load_study(path):
    """The checked [`StudyFile`][jaxcorr.design_toml.StudyFile] of the TOML file `path`; `ParameterError`
    (a `ValueError`) for a missing, empty or malformed file and for any bad entry."""
    path = str(path)
    if not os.path.isfile(path):
        raise ParameterError(f"study file '{path}' does not exist")
    with open(path, "rb") as fh:
        raw = fh.read()
    if not raw.strip():
        raise ParameterError(f"study file '{path}' is empty")
    try:
        data = tomllib.loads(raw.decode("utf-8"))
    except (tomllib.TOMLDecodeError, UnicodeDecodeError) as err:
        raise ParameterError(f"study file '{path}': invalid TOML: {err}") from None
    return study_from_dict(data, os.path.dirname(os.path.abspath(path)), where=f"study '{path}'")


def build(spec):
    """The [`Study`][jaxcorr.design_study.Study] of a [`StudyFile`][jaxcorr.design_toml.StudyFile] (this
    evaluates the worst growth at the start design, its scale)."""
    return ds.build_study(
        spec.base,
        spec.variables,
        spec.conditions,
        deflection_limit=spec.deflection_limit,
        stability_speeds=spec.stability_speeds,
        stability_minimum=spec.stability_minimum,
        min_tractive_ratio=spec.min_tractive_ratio,
    )


def study_from_dict(data, folder=".", where="study"):
    """The checked [`StudyFile`][jaxcorr.design_toml.StudyFile] of a parsed study `data` (the TOML's
    tables); a relative preset path is taken from `folder`; `where` prefixes the error messages."""
    if not isinstance(data, dict) or not data:
        raise ParameterError(f"{where}: empty study; it needs [base], [conditions] and [[parameters]]")
    _known(data, SECTIONS, where)
    base = _base(_table(data, "base", where), folder, f"{where}: [base]")
    conditions = _conditions(_table(data, "conditions", where), f"{where}: [conditions]")
    limits = _constraints(_table(data, "constraints", where, required=False), conditions, where)
    optimiser = _optimiser(_table(data, "optimiser", where, required=False), f"{where}: [optimiser]")
    entries = data.get("parameters")
    if not isinstance(entries, list) or not entries or not all(isinstance(e, dict) for e in entries):
        raise ParameterError(f"{where}: needs one or more [[parameters]] tables, got {entries!r}")
    variables = tuple(_variable(base, e, f"{where}: parameters[{i}]") for i, e in enumerate(entries))
    names = [v.name for v in variables]
    repeated = sorted({n for n in names if names.count(n) > 1})
    if repeated:
        raise ParameterError(f"{where}: [[parameters]] repeat {', '.join(repeated)}")
    return StudyFile(base, variables, conditions, *limits, optimiser)


def _known(table, keys, where):
    unknown = sorted(set(table) - set(keys))
    if unknown:
        raise ParameterError(
            f"{where}: unknown key(s) {', '.join(unknown)}; known: {', '.join(sorted(keys))}"
        )


def _table(data, key, where, required=True):
    value = data.get(key)
    if value is None and not required:
        return {}
    if not isinstance(value, dict):
        raise ParameterError(f"{where}: needs a [{key}] table, got {value!r}")
    return value


def _number(value, where, lo=-math.inf, hi=math.inf, lo_open=False):
    """A finite number in [lo, hi] (or (lo, hi] with `lo_open`), else ParameterError naming it."""
    ok = isinstance(value, int | float) and not isinstance(value, bool) and math.isfinite(value)
    if ok:
        ok = (value > lo if lo_open else value >= lo) and value <= hi
    if not ok:
        low = "-inf" if lo == -math.inf else f"{lo:g}"
        high = "inf" if hi == math.inf else f"{hi:g}"
        interval = f"{'(' if lo_open else '['}{low}, {high}]"
        raise ParameterError(f"{where} = {value!r} must be a finite number in {interval}")
    return float(value)


def _flatten(table, prefix=""):
    out = {}
    for key, value in table.items():
        if isinstance(value, dict):
            out.update(_flatten(value, f"{prefix}{key}."))
        else:  # a TOML array is a list-valued parameter (a tuple, as the presets hold them)
            out[f"{prefix}{key}"] = tuple(value) if isinstance(value, list) else value
    return out


def _base(table, folder, where):
    _known(table, {"preset", "set"}, where)
    preset = table.get("preset")
    if not isinstance(preset, str) or not preset:
        raise ParameterError(f"{where}: preset = {preset!r} must be a shipped preset name or a .toml path")
    if preset.endswith(".toml") and not os.path.isabs(preset):
        preset = os.path.join(folder, preset)
    sets = table.get("set", {})
    if not isinstance(sets, dict):
        raise ParameterError(f"{where}: set = {sets!r} must be a table of dotted path = value")
    try:
        return load_preset(preset, overrides=_flatten(sets) or None)
    except ParameterError as err:
        raise ParameterError(f"{where}: {err}") from None


def _values(table, keys, where, scale, positive=True, required=True):
    """The values of the one key of `keys` ({key: scale to SI}) that `table` has: a list of numbers or a
    range {lo, hi, n} (n >= 2, linearly spaced), each > 0 (or >= 0 without `positive`)."""
    given = [k for k in keys if k in table]
    if len(given) > 1 or (required and not given):
        raise ParameterError(f"{where}: give exactly one of {', '.join(keys)}, got {given or 'none'}")
    if not given:
        return None
    key = given[0]
    value, div = table[key], scale[key]
    name = f"{where} {key}"
    if isinstance(value, dict):
        _known(value, {"lo", "hi", "n"}, name)
        lo = _number(value.get("lo"), f"{name}.lo", 0.0, lo_open=positive)
        hi = _number(value.get("hi"), f"{name}.hi", lo, lo_open=True)
        n = value.get("n")
        if not (isinstance(n, int) and not isinstance(n, bool) and 2 <= n <= 100_000):
            raise ParameterError(f"{name}.n = {n!r} must be an integer in [2, 100000]")
        return np.linspace(lo / div, hi / div, n)
    if not isinstance(value, list) or not value:
        raise ParameterError(f"{name} = {value!r} must be a list of numbers or a table {{lo, hi, n}}")
    return np.array([_number(x, f"{name}[{i}]", 0.0, lo_open=positive) / div for i, x in enumerate(value)])


SPEED_KEYS = {"speeds_kmh": 3.6, "speeds_m_per_s": 1.0}


def _conditions(table, where):
    _known(table, {*SPEED_KEYS, "wavelengths_mm", "wavelengths_m", "weights", "positions_m"}, where)
    speeds = _values(table, SPEED_KEYS, where, SPEED_KEYS)
    lengths = {"wavelengths_mm": 1000.0, "wavelengths_m": 1.0}
    wavelengths = _values(table, lengths, where, lengths)
    weights = _values(table, {"weights": 1.0}, where, {"weights": 1.0}, positive=False, required=False)
    positions = _values(
        table, {"positions_m": 1.0}, where, {"positions_m": 1.0}, positive=False, required=False
    )
    if weights is not None and weights.size != speeds.size:
        raise ParameterError(
            f"{where}: weights has {weights.size} values, need one per speed ({speeds.size})"
        )
    try:
        return Conditions(speeds=speeds, wavelengths=wavelengths, weights=weights, positions=positions)
    except ValueError as err:
        raise ParameterError(f"{where}: {err}") from None


def _constraints(table, conditions, where):
    where = f"{where}: [constraints]"
    stability_keys = {"stability_speeds_kmh": 3.6, "stability_speeds_m_per_s": 1.0}
    _known(table, {"max_deflection_mm", "min_stability_margin", "min_tractive_ratio", *stability_keys}, where)
    deflection = table.get("max_deflection_mm")
    if deflection is not None:
        deflection = _number(deflection, f"{where} max_deflection_mm", 0.0, 1000.0, lo_open=True) / 1000.0
    minimum = table.get("min_stability_margin")
    speeds = _values(table, stability_keys, where, stability_keys, required=False)
    if minimum is None:
        if speeds is not None:
            raise ParameterError(f"{where}: stability speeds need min_stability_margin (1/s)")
        minimum = 0.0
    else:
        minimum = _number(minimum, f"{where} min_stability_margin", -1e6, 1e6)
        speeds = conditions.speeds if speeds is None else speeds
    traction = table.get("min_tractive_ratio")
    if traction is not None:
        traction = _number(traction, f"{where} min_tractive_ratio", 0.0, 1.0, lo_open=True)
    return deflection, speeds, minimum, traction


def _optimiser(table, where):
    _known(table, set(OPTIMISER_DEFAULTS), where)
    out = dict(OPTIMISER_DEFAULTS)
    method = table.get("method", out["method"])
    from .design_search import METHODS

    if method not in METHODS:
        raise ParameterError(f"{where} method = {method!r} is not one of {', '.join(METHODS)}")
    out["method"] = method
    iterations = table.get("iterations", out["iterations"])
    if not (
        isinstance(iterations, int) and not isinstance(iterations, bool) and 1 <= iterations <= MAX_ITERATIONS
    ):
        raise ParameterError(
            f"{where} iterations = {iterations!r} must be an integer in [1, {MAX_ITERATIONS}]"
        )
    out["iterations"] = iterations
    if table.get("time_budget_s") is not None:
        out["time_budget_s"] = _number(
            table["time_budget_s"], f"{where} time_budget_s", 0.0, 1e7, lo_open=True
        )
    if "learning_rate" in table:
        out["learning_rate"] = _number(
            table["learning_rate"], f"{where} learning_rate", 0.0, 100.0, lo_open=True
        )
    return out


def _variable(base, entry, where):
    _known(entry, {"path", "lo", "hi", "transform", "index", "unit"}, where)
    path = entry.get("path")
    if not isinstance(path, str) or not path:
        raise ParameterError(
            f"{where}: path = {path!r} must be a dotted parameter path (e.g. track.pad_stiffness)"
        )
    where = f"{where} ({path})"
    try:
        value = get(base, path)
    except ParameterError as err:
        raise ParameterError(f"{where}: {err}") from None
    numeric = np.ndim(value) <= 1 and not isinstance(value, str | bool)
    if numeric:
        entries = np.atleast_1d(np.asarray(value))
        numeric = entries.dtype.kind in "fi" and entries.size > 0
    if not numeric:
        raise ParameterError(
            f"{where}: value {value!r} is not a number or a list of numbers, so it cannot be varied"
        )
    index = entry.get("index")
    if index is not None and not (isinstance(index, int) and not isinstance(index, bool)):
        raise ParameterError(f"{where}: index = {index!r} must be an integer")
    if index is None and np.ndim(value) == 1:
        raise ParameterError(f"{where}: the value {value!r} is a list; give index = 0..{len(value) - 1}")
    transform = entry.get("transform")
    if transform is not None and transform not in TRANSFORM_NAMES:
        raise ParameterError(f"{where}: transform = {transform!r} is not one of {', '.join(TRANSFORM_NAMES)}")
    lo = _number(entry.get("lo"), f"{where} lo")
    hi = _number(entry.get("hi"), f"{where} hi")
    unit = entry.get("unit", _unit(base, path))
    if not isinstance(unit, str):
        raise ParameterError(f"{where}: unit = {unit!r} must be a string")
    variable = ds.Variable(
        path, index, lo, hi, unit, None if transform is None else TRANSFORM_NAMES[transform]
    )
    try:
        ds.check_variables(base, (variable,))
    except ParameterError as err:
        raise ParameterError(f"{where}: {err}") from None
    return variable


def _unit(system, path):
    """The SI unit the parameter at `path` declares ("-" when it declares none)."""
    *groups, name = resolve_path(system, path)
    owner = system
    for group in groups:
        owner = getattr(owner, group)
    return field_info(owner, name).unit or "-"
