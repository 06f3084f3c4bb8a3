"""`jaxcorr validate x2|cologne|all --out DIR [--quick] [--format png|pdf|svg]`: runs the field validation
studies ([`jaxcorr.validation`][jaxcorr.validation]) and writes, per study, `DIR/<study>_bands.csv` (one row
per band, model and rail: levels by year in dB re 1 µm and the growth per wheelset passage),
`<study>_comparison.csv` (the paper's statements with our numbers), `<study>_ablations.csv`,
`<study>_spectra.png` (our spectra by year with the paper's wavelength ranges marked; `.pdf` or `.svg`
with `--format`) and, where the study has more, `<study>_extra.npz`."""

import os
import sys
import textwrap
import time

import numpy as np
from matplotlib import colormaps
from matplotlib.figure import Figure

from ..outputs import write_csv, write_npz
from ..plots import WAVELENGTH_LABEL, log_axis, new_figure, save_figure, styled
from ..validation import STUDIES, Study, run_study
from .args import UsageError, check_out_folder, usage_errors


def band_columns(study: Study) -> dict:
    """The `<study>_bands.csv` columns: model, rail, band, wavelength_mm, year_0 ... year_N (dB re 1 um),
    growth_per_pass; one row per band of each spectrum."""
    years = {s.levels.shape[0] for s in study.spectra}
    if len(years) != 1:
        raise ValueError(f"{study.name}: the spectra cover different numbers of years ({sorted(years)})")
    n = years.pop()
    cols: dict = {"model": [], "rail": [], "band": [], "wavelength_mm": []}
    cols.update({f"year_{y}": [] for y in range(n)})
    cols["growth_per_pass"] = []
    for s in study.spectra:
        cols["model"] += [s.model] * len(s.bands)
        cols["rail"] += [s.rail] * len(s.bands)
        cols["band"] += list(np.asarray(s.bands, dtype=int))
        cols["wavelength_mm"] += list(1e3 * np.asarray(s.wavelengths))
        for y in range(n):
            cols[f"year_{y}"] += list(np.asarray(s.levels)[y])
        cols["growth_per_pass"] += list(np.asarray(s.growth_per_pass))
    return {k: np.asarray(v, dtype=object if k in ("model", "rail") else float) for k, v in cols.items()}


def comparison_columns(study: Study) -> dict:
    """The `<study>_comparison.csv` columns, one row per statement of the paper."""
    rows = study.statements
    verdict = {True: "yes", False: "no", None: "not comparable"}
    return {
        "statement": np.asarray([r.statement for r in rows], dtype=object),
        "paper": np.asarray([r.paper for r in rows], dtype=object),
        "ours": np.asarray([r.ours for r in rows], dtype=object),
        "reproduced": np.asarray([verdict[r.reproduced] for r in rows], dtype=object),
        "note": np.asarray([r.note for r in rows], dtype=object),
    }


def ablation_columns(study: Study) -> dict:
    """The `<study>_ablations.csv` columns: ingredient, the growth per passage in each key band
    (`growth_per_pass_<mm>mm`), note."""
    cols: dict = {"ingredient": np.asarray([a.ingredient for a in study.ablations], dtype=object)}
    for j, lam in enumerate(np.asarray(study.key_wavelengths)):
        cols[f"growth_per_pass_{1e3 * lam:.3g}mm"] = np.asarray(
            [float(np.asarray(a.growth_per_pass)[j]) for a in study.ablations]
        )
    cols["note"] = np.asarray([a.note for a in study.ablations], dtype=object)
    return cols


@styled
def spectra_figure(study: Study) -> Figure:
    """One column per rail: above, the band levels of every year (lighter to darker); below, each year's
    change from year 0 (dB), which shows growth too small to see on the levels. The linear model solid,
    the time domain dashed, the paper's wavelength ranges shaded."""
    rails = sorted({s.rail for s in study.spectra})
    fig = new_figure(5.5 * len(rails), 6.0)
    grid = fig.subplots(2, len(rails), squeeze=False, sharex="col")
    for col, rail in enumerate(rails):
        top, bottom = grid[0, col], grid[1, col]
        for ax in (top, bottom):
            for lo, hi, label in study.marks:
                ax.axvspan(1e3 * lo, 1e3 * hi, color="0.88", zorder=0)
                if ax is top:
                    ax.text(
                        1e3 * np.sqrt(lo * hi),
                        1.0,
                        label,
                        transform=ax.get_xaxis_transform(),
                        ha="center",
                        va="top",
                        fontsize=7,
                    )
        for s in (s for s in study.spectra if s.rail == rail):
            levels = np.asarray(s.levels)
            cmap = colormaps["Blues" if s.model == "linear" else "Oranges"]
            lam = 1e3 * np.asarray(s.wavelengths)
            for y, row in enumerate(levels):
                style = {
                    "ls": "-" if s.model == "linear" else "--",
                    "color": cmap(0.35 + 0.65 * y / max(len(levels) - 1, 1)),
                    "label": f"{s.model}, year {y}" if y in (0, len(levels) - 1) else None,
                }
                top.semilogx(lam, row, **style)
                if y > 0:
                    bottom.semilogx(lam, row - levels[0], **style)
        bottom.axhline(0.0, color="k", lw=0.6)
        top.set_ylabel(r"rail roughness level $L_r$ (dB re 1 µm)")
        bottom.set_ylabel("change since year 0 (dB)")
        bottom.set_xlabel(WAVELENGTH_LABEL)
        log_axis(bottom.xaxis)
        top.set_title(f"{rail} rail" if rail else study.name, fontsize=9)
        for ax in (top, bottom):
            ax.grid(True, which="major")
            ax.grid(True, which="minor", alpha=0.12)
        top.legend()
    fig.suptitle(textwrap.fill(study.title, 60 * len(rails)), fontsize=10)
    return fig


def write_study(study: Study, out: str, fmt: str = "png") -> list[str]:
    """Write one study's files into the folder `out`, its figure in the format `fmt` (png, pdf or
    svg); returns their paths."""
    base = os.path.join(out, study.name)
    written = []
    for suffix, columns in (
        ("bands", band_columns(study)),
        ("comparison", comparison_columns(study)),
        ("ablations", ablation_columns(study)),
    ):
        write_csv(f"{base}_{suffix}.csv", columns)
        written.append(f"{base}_{suffix}.csv")
    if study.extra:
        write_npz(f"{base}_extra.npz", study.extra)
        written.append(f"{base}_extra.npz")
    save_figure(spectra_figure(study), f"{base}_spectra.{fmt}")
    written.append(f"{base}_spectra.{fmt}")
    return written


def comparison_text(study: Study) -> str:
    """The comparison as printed: one line per statement."""
    verdict = {True: "reproduced", False: "NOT reproduced", None: "not comparable"}
    lines = [f"{study.title}"]
    for r in study.statements:
        lines.append(f"  [{verdict[r.reproduced]}] {r.statement}: paper {r.paper}; ours {r.ours}")
    return "\n".join(lines)


def cmd_validate(args) -> None:
    names = STUDIES if args.study == "all" else (args.study,)
    if args.study != "all" and args.study not in STUDIES:
        raise UsageError(f"study '{args.study}': choose one of {', '.join(STUDIES)} or all")
    check_out_folder(args.out, "--out")
    os.makedirs(args.out, exist_ok=True)
    for name in names:
        t0 = time.perf_counter()
        with usage_errors(f"{name}: "):
            study = run_study(
                name,
                quick=args.quick,
                progress=lambda msg, n=name: print(f"{n}: {msg}", file=sys.stderr, flush=True),
            )
        written = write_study(study, args.out, args.format)
        print(comparison_text(study))
        print(f"{name} in {time.perf_counter() - t0:.1f} s; wrote " + ", ".join(written))
