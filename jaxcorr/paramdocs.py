"""Parameter reference tables (markdown), generated from the field metadata of
[`jaxcorr.params`][jaxcorr.params].

`python -m jaxcorr.paramdocs --write docs/parameters.md` rewrites the generated part of the page (between
`BEGIN` and `END`); `--markdown` prints it; `--check` exits 1 if the page is out of date.
"""

from __future__ import annotations

import argparse
import dataclasses
import inspect
import re
import sys
from pathlib import Path
from typing import Any

import numpy as np

from .params import (
    GROUP_CLASSES,
    TRACK_CLASSES,
    FieldInfo,
    System,
    fields_info,
    get,
    iter_fields,
    parameter_paths,
)

BEGIN = "<!-- BEGIN GENERATED PARAMETER TABLES (python -m jaxcorr.paramdocs --write docs/parameters.md) -->"
END = "<!-- END GENERATED PARAMETER TABLES -->"
REFERENCE_PRESET = "afferrante2009"


def _prefix(cls: type) -> str:
    if cls in TRACK_CLASSES:
        return "track."
    names = {c: n for n, c in GROUP_CLASSES.items()}
    if cls in names:
        return names[cls] + "."
    return ""


def _format(value: Any) -> str:
    if value is dataclasses.MISSING:
        return "required"
    if isinstance(value, bool):
        return "`true`" if value else "`false`"
    if isinstance(value, str):
        return f"`{value}`"
    if isinstance(value, int):
        return str(value)
    if isinstance(value, tuple) and not value:
        return "`()`"
    arr = np.asarray(value)
    if arr.ndim == 0:
        return _number(float(arr))
    return "(" + ", ".join(_number(float(x)) for x in arr.ravel()) + ")"


def _number(x: float) -> str:
    """Compact, as in a TOML file: 207e9, 2.35e-5, 0.46, 50000."""
    mantissa, _, exponent = f"{x:g}".partition("e")
    return mantissa + (f"e{int(exponent)}" if exponent else "")


def _valid(info: FieldInfo) -> str:
    if info.kind == "option":
        return ", ".join(_format(c) for c in info.choices)
    return f"`{info.range}`"


def _rows(obj: Any) -> list[tuple[str, FieldInfo, Any, Any]]:
    """(path, info, default, value or MISSING) of the table of `obj`: a System (class: its groups
    other than the track; instance: everything), or a group or track class or instance (its own fields,
    not the nested rail)."""
    cls = obj if isinstance(obj, type) else type(obj)
    instance = not isinstance(obj, type)
    if cls is System:
        if instance:
            return [(p, i, _default(o, p), getattr(o, p.rsplit(".", 1)[-1])) for p, i, o in iter_fields(obj)]
        return [row for c in GROUP_CLASSES.values() for row in _rows(c)]
    rows = []
    for f in dataclasses.fields(cls):
        info = fields_info(cls)[f.name]
        if info.kind != "group":
            value = getattr(obj, f.name) if instance else dataclasses.MISSING
            rows.append((_prefix(cls) + f.name, info, f.default, value))
    return rows


def _default(owner: Any, path: str) -> Any:
    name = path.rsplit(".", 1)[-1]
    return next(f.default for f in dataclasses.fields(owner) if f.name == name)


def parameter_table(obj: Any, reference: System | None = None, reference_title: str = "reference") -> str:
    """Markdown table of the parameters of `obj`: columns path, symbol, unit, valid range, default,
    static/dynamic, meaning; a `value` column when `obj` is an instance; a column `reference_title`
    with the values of the `reference` System at the same paths (blank where it has none).

    obj: [`System`][jaxcorr.params.System] or a System instance (every parameter), or a group or track
    class (Rail, Wheel, Contact, Ripple, Model, EulerTail, ContinuousTrack, DiscreteTrack,
    MeasuredTrack) or instance (its own fields).
    """
    rows = _rows(obj)
    instance = not isinstance(obj, type)
    head = ["path", "symbol", "unit", "valid range", "default", "kind", "meaning"]
    head += ["value"] if instance else []
    head += [reference_title] if reference is not None else []
    ref_paths = set(parameter_paths(reference)) if reference is not None else set()
    lines = ["| " + " | ".join(head) + " |", "|" + " --- |" * len(head)]
    for path, info, default, value in rows:
        cells = [
            f"`{path}`",
            info.symbol,
            info.unit,
            _valid(info),
            _format(default),
            "static" if info.is_static else "dynamic",
            info.doc,
        ]
        cells += [_format(value)] if instance else []
        if reference is not None:
            cells.append(_format(get(reference, path)) if path in ref_paths else "")
        lines.append("| " + " | ".join(cells) + " |")
    return "\n".join(lines)


def _summary(cls: type) -> str:
    doc = inspect.cleandoc(cls.__doc__ or "")
    doc = re.sub(r":(?:func|mod|class|meth|data):`~?([^`]+)`", r"`\1`", doc.split("Attributes:")[0])
    return " ".join(doc.split())


def generated_section(reference: System | None = None) -> str:
    """The generated part of `docs/parameters.md`: one table per System group and per track model.
    reference: the System whose values fill the reference column (default: the afferrante2009 preset)."""
    from .presets import TRACK_MODELS, load_preset

    if reference is None:
        reference = load_preset(REFERENCE_PRESET)
    kinds = {cls: k for k, cls in TRACK_MODELS.items()}
    out = [BEGIN, "", "## System groups", ""]
    for name, cls in GROUP_CLASSES.items():
        out += [
            f"### `{name}` ({cls.__name__})",
            "",
            _summary(cls),
            "",
            parameter_table(cls, reference, f"`{REFERENCE_PRESET}`"),
            "",
        ]
    out += ["## Track models", ""]
    for cls in TRACK_CLASSES:
        out += [f'### {cls.__name__} (`[track] model = "{kinds[cls]}"`)', "", _summary(cls), ""]
        rows = _rows(cls)
        out += [parameter_table(cls) if rows else "No parameters of its own: it uses `rail.*`.", ""]
    out.append(END)
    return "\n".join(out)


def parameter_docs(path: str | Path = "docs/parameters.md", write: bool = True) -> str:
    """The page at `path` with its generated part (between `BEGIN` and `END`) replaced by
    [`generated_section`][jaxcorr.paramdocs.generated_section]; written back when `write`. Raises ValueError
    if the markers are missing."""
    text = Path(path).read_text(encoding="utf-8")
    start, stop = text.find(BEGIN), text.find(END)
    if start < 0 or stop < start:
        raise ValueError(f"{path}: no generated section (the lines {BEGIN!r} ... {END!r})")
    new = text[:start] + generated_section() + text[stop + len(END) :]
    if write and new != text:
        Path(path).write_text(new, encoding="utf-8")
    return new


def main(argv: list[str] | None = None) -> int:
    """Command line: `--markdown` prints the tables, `--write PAGE` updates a page, `--check PAGE`
    returns 1 when the page's tables differ from the generated ones."""
    ap = argparse.ArgumentParser(prog="python -m jaxcorr.paramdocs", description=__doc__.splitlines()[0])
    how = ap.add_mutually_exclusive_group(required=True)
    how.add_argument("--markdown", action="store_true", help="print the generated tables")
    how.add_argument("--write", metavar="PAGE", help="rewrite the generated part of PAGE")
    how.add_argument("--check", metavar="PAGE", help="exit 1 if PAGE's generated part is out of date")
    args = ap.parse_args(argv)
    if args.markdown:
        print(generated_section())
        return 0
    page = args.write or args.check
    old = Path(page).read_text(encoding="utf-8")
    new = parameter_docs(page, write=bool(args.write))
    if args.check and new != old:
        print(f"{page} is out of date: run python -m jaxcorr.paramdocs --write {page}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
