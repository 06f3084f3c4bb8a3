"""Shipped presets (one TOML file per published system) and the TOML loader/writer.

A preset file has top-level `name` and `description` strings and one table per parameter group,
keyed by the dotted paths of [`jaxcorr.params`][jaxcorr.params] (`[rail]`, `[wheel]`, `[contact]`, `[ripple]`,
`[model]`, and `[track]` whose `model` key names the track model).
"""

import dataclasses
import difflib
import math
import os
import tomllib
from importlib import resources

from ..params import (
    Contact,
    ContinuousTrack,
    DiscreteTrack,
    EulerTail,
    MeasuredTrack,
    Model,
    ParameterError,
    Rail,
    Ripple,
    System,
    Wheel,
    fields_info,
    get,
    parameter_paths,
    replace,
    validate,
)

TRACK_MODELS = {
    "euler_tail": EulerTail,
    "continuous": ContinuousTrack,
    "discrete": DiscreteTrack,
    "measured": MeasuredTrack,
}
_GROUPS = {"rail": Rail, "wheel": Wheel, "contact": Contact, "ripple": Ripple, "model": Model}


def list_presets():
    """Names of the presets shipped with jaxcorr, sorted (each a System in SI units).

    Example:

    ```python
    import jaxcorr as jc

    print(jc.list_presets())  # ['afferrante2009', ...]
    ```
    """
    return sorted(p.name[:-5] for p in resources.files(__package__).iterdir() if p.name.endswith(".toml"))


def _group(cls, table, where):
    names = [f.name for f in dataclasses.fields(cls)]
    for key in table:
        if key not in names:
            close = difflib.get_close_matches(key, names, n=3, cutoff=0.5)
            hint = f" (did you mean {', '.join(where + '.' + c for c in close)}?)" if close else ""
            raise ParameterError(
                f"unknown parameter '{where}.{key}'{hint}; known: {', '.join(where + '.' + n for n in names)}"
            )
    required = [
        f.name
        for f in dataclasses.fields(cls)
        if f.default is dataclasses.MISSING and f.default_factory is dataclasses.MISSING
    ]
    missing = [n for n in required if n not in table]
    if missing:
        raise ParameterError(f"missing parameter(s) {', '.join(where + '.' + n for n in missing)}")
    options = {n for n, info in fields_info(cls).items() if info.kind == "option"}

    def convert(key, v):
        if key in options:
            return v  # an option keeps its TOML type (track.layers = 2 is the int 2)
        if isinstance(v, list):
            return tuple(float(x) for x in v)
        return float(v) if isinstance(v, int) and not isinstance(v, bool) else v

    values = {k: convert(k, v) for k, v in table.items()}
    return cls(**values)


def system_from_dict(data, folder="."):
    """Build and validate a System from a parsed preset table. A measured track may name its CSV with
    `[track] file = "H.csv"` (relative to `folder`, the preset file's folder)."""
    unknown = set(data) - set(_GROUPS) - {"track", "name", "description"}
    if unknown:
        raise ParameterError(
            f"unknown preset section(s) {', '.join(sorted(unknown))}; "
            f"known: {', '.join(sorted(_GROUPS))}, track"
        )
    for key in ("rail", "wheel", "contact", "ripple", "track"):
        if key not in data:
            raise ParameterError(f"preset has no [{key}] section")
    track_table = dict(data["track"])
    kind = track_table.pop("model", None)
    if kind == "measured" and "file" in track_table:
        from ..receptances.measured_data import read_csv

        try:
            f, re, im = read_csv(os.path.join(folder, track_table.pop("file")))
        except ValueError as err:
            raise ParameterError(str(err)) from None
        track_table.update(frequencies_hz=f, real_part=re, imag_part=im)
    if kind not in TRACK_MODELS:
        raise ParameterError(f"track.model = {kind!r} is not one of {', '.join(TRACK_MODELS)}")
    rail = _group(Rail, data["rail"], "rail")
    track_cls = TRACK_MODELS[kind]
    track = _group(track_cls, {"rail": rail, **track_table}, "track")
    system = System(
        track=track,
        wheel=_group(Wheel, data["wheel"], "wheel"),
        contact=_group(Contact, data["contact"], "contact"),
        ripple=_group(Ripple, data["ripple"], "ripple"),
        model=_group(Model, data.get("model", {}), "model"),
    )
    return validate(system)


def load_preset(name_or_path, overrides=None):
    """Load a shipped preset by name, or a preset TOML file by path, and apply `overrides`.

    name_or_path: a name from [`list_presets`][jaxcorr.presets.list_presets] or a path ending in `.toml`.
    overrides: optional `{dotted_path: value}` (SI units) applied with
    [`jaxcorr.replace`][jaxcorr.params.replace].
    Raises `ParameterError` (a `ValueError`) for unknown names, bad files and invalid values.

    Example:

    ```python
    import jaxcorr as jc

    system = jc.load_preset("afferrante2009", {"contact.tractive_ratio": 0.2})  # tau (-)
    print(system.contact.tractive_ratio)
    ```
    """
    text = _read(str(name_or_path))
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as err:
        raise ParameterError(f"preset {name_or_path}: invalid TOML: {err}") from None
    folder = (
        os.path.dirname(os.path.abspath(str(name_or_path))) if str(name_or_path).endswith(".toml") else "."
    )
    system = system_from_dict(data, folder)
    return replace(system, overrides) if overrides else system


def _read(name_or_path):
    if name_or_path.endswith(".toml") or os.sep in name_or_path:
        if not os.path.isfile(name_or_path):
            raise ParameterError(f"preset file '{name_or_path}' does not exist")
        with open(name_or_path, encoding="utf-8") as fh:
            return fh.read()
    names = list_presets()
    if name_or_path not in names:
        close = difflib.get_close_matches(name_or_path, names, n=3, cutoff=0.4)
        hint = f"; did you mean {', '.join(close)}?" if close else ""
        raise ParameterError(f"unknown preset '{name_or_path}'{hint} (shipped: {', '.join(names)})")
    return resources.files(__package__).joinpath(name_or_path + ".toml").read_text(encoding="utf-8")


def _toml_value(value):
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, str):
        return '"' + value.replace("\\", "\\\\").replace('"', '\\"') + '"'
    if isinstance(value, int):
        return str(value)
    if isinstance(value, (tuple, list)):
        return "[" + ", ".join(_toml_value(v) for v in value) + "]"
    value = float(value)
    if math.isinf(value):
        return "inf" if value > 0 else "-inf"
    return repr(value)


def preset_toml(system, name="custom", description=""):
    """TOML text of `system` (every value in SI units) that [`load_preset`][jaxcorr.presets.load_preset]
    reads back to an equal System.

    Example:

    ```python
    import jaxcorr as jc

    text = jc.preset_toml(jc.load_preset("afferrante2009"), name="mine")
    print(text.splitlines()[0])  # write it to mine.toml and jc.load_preset("mine.toml") reads it back
    ```
    """
    track_kind = {cls: k for k, cls in TRACK_MODELS.items()}[type(system.track)]
    lines = [f"name = {_toml_value(name)}", f"description = {_toml_value(description)}", ""]
    groups = {"track": {"model": track_kind}}
    for path in parameter_paths(system):
        group, key = path.rsplit(".", 1)
        groups.setdefault(group, {})[key] = get(system, path)
    for group, table in groups.items():
        lines.append(f"[{group}]")
        lines += [f"{k} = {_toml_value(v)}" for k, v in table.items()]
        lines.append("")
    return "\n".join(lines)
