"""The X2 study run again with what the paper's model has: the statements table, the ablation table, the band
levels after 6 years, the wear budget and the paper's Tables A.1-A.2 beside the preset.

Run from the repository root:

    PYTHONPATH=$PWD python benchmarks/x2_rail_longitudinal.py [--quick] [--figures DIR]

The study (Johansson & Nielsen 2007, "Rail corrugation growth - influence of powered wheelsets with wheel
tread irregularities", Wear 262; `jaxcorr.validation.x2.run(time_domain=False)`): the X2 power bogie of two
wheelsets 2.9 m apart at 200 km/h, the ISO 3095 start contact-filtered over the Hertz patch length, the Hertz
ellipse of the wheel radius and the UIC60 head radius, the wear read on the centre line of the running band,
sleepers 0.645 m apart, the running surface moving along the rail by the section's rotation
(`model.rail_longitudinal = "rotation"`). Prints, in this order: the paper's table values against the study
and the preset; the statements table; the ablation table (growth per wheelset passage in the key bands 31.6,
39.8, 50.1 and 63.1 mm, and the largest level at 3-7 cm after 6 years); the band levels after 6 years; the
wear budget; the wall time of a one-year forecast after compilation. --quick: the 16 x 16 FASTSIM grid and
the first eleven ablations (813 s on the shared 2-core machine; the full run, 32 x 32 and all 22 rows, did
not finish in 34 minutes there: the steady-FASTSIM rows compile slowly). --figures DIR: also write
x2_spectra.png and x2_bands.csv there (the files of `jaxcorr validate x2`, linear rows only).
"""

import argparse
import os
import sys
import time

import jax

jax.config.update("jax_enable_x64", True)
import numpy as np  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))

from jaxcorr.params import replace  # noqa: E402
from jaxcorr.validation import x2  # noqa: E402
from jaxcorr.validation import x2_case as case  # noqa: E402
from jaxcorr.wear_budget import wear_budget  # noqa: E402


def _num(x):
    return "-" if x is None else f"{x:.4g}"


def table_values():
    print("## The paper's Tables A.1-A.2 against the study and the preset\n")
    print("| table | quantity | unit | paper | study | preset x2_uic60 | agrees |")
    print("| --- | --- | --- | --- | --- | --- | --- |")
    for table, quantity, unit, paper, ours, preset, ok in case.table_check():
        verdict = {True: "yes", False: "no", None: "not modelled"}[ok]
        print(
            f"| {table} | {quantity} | {unit} | {_num(paper)} | {_num(ours)} | {_num(preset)} | {verdict} |"
        )
    s = case.system()
    print(
        f"\nHertz ellipse of R = {float(s.wheel.radius):.3f} m and R_r = {case.RAIL_HEAD_RADIUS} m: d/a0 = "
        f"{float(s.contact.d_over_a):.3f}; contact length 2 a0 = {1e3 * case.contact_length(s):.2f} mm\n"
    )


def statements(study):
    print("## Statements (linear forecast)\n")
    print("| statement | paper | ours | reproduced |")
    print("| --- | --- | --- | --- |")
    for r in study.statements:
        verdict = {True: "yes", False: "no", None: "not comparable"}[r.reproduced]
        print(f"| {r.statement} | {r.paper} | {r.ours.removeprefix('linear: ')} | {verdict} |")
    print()


def ablations(study, system, quick):
    print("## Ablations: growth per wheelset passage in the key bands, largest 3-7 cm level after 6 years\n")
    print("| ingredient | 31.6 mm | 39.8 mm | 50.1 mm | 63.1 mm | max 3-7 cm, year 6 (dB) |")
    print("| --- | --- | --- | --- | --- | --- |")
    lam = case.band_centres()
    in_peak = (lam >= 0.03) & (lam <= 0.07)
    for row, (_, updates, spacings, _, reading) in zip(
        study.ablations, x2.ablation_cases(quick), strict=True
    ):
        level = "-"
        if spacings == case.SPACINGS and reading["band_reading"] == "energy":
            fc, _ = x2.linear_spectra(
                replace(system, updates),
                wear_reading=reading["wear_reading"],
                contact_filtered=reading["contact_filtered"],
            )
            level = f"{np.max(np.asarray(fc.levels)[-1][in_peak]):.2f}"
        g = "  | ".join(f"{x:+.2e}" for x in np.asarray(row.growth_per_pass))
        print(f"| {row.ingredient} | {g} | {level} |", flush=True)
    print()


def band_levels(study):
    s = study.spectra[0]
    print("## Band levels (dB re 1 um), linear forecast by band energy\n")
    print("| band (mm) | year 0 | year 6 | change (dB) | growth per wheelset passage |")
    print("| --- | --- | --- | --- | --- |")
    for lam, a, b, r in zip(s.wavelengths, s.levels[0], s.levels[-1], s.growth_per_pass, strict=True):
        print(f"| {1e3 * lam:.1f} | {a:.2f} | {b:.2f} | {b - a:+.3f} | {r:+.2e} |")
    print()


def budget(system):
    lv = case.initial_levels(case.KEY_BANDS, sys=system)
    b = wear_budget(
        system, case.SPEED, case.wear_law(), case.passes_per_year(), case.YEARS, lv, x2.FIELD_LEVEL_DB
    )
    print("## Wear budget (a ripple cannot grow deeper than the rail wears)\n")
    print("| quantity | mean over 2b | centre line |")
    print("| --- | --- | --- |")
    print(f"| depth per wheelset passage (nm) | {1e9 * b.depth_mean:.4f} | {1e9 * b.depth_centre:.4f} |")
    print(
        f"| depth per year, 22,000 passages (um) | {1e6 * b.per_year_mean:.3f} | {1e6 * b.per_year_centre:.3f} |"
    )
    print(f"| depth in 6 years (um) | {1e6 * b.over_years_mean:.2f} | {1e6 * b.over_years_centre:.2f} |")
    print()
    print(
        "| band (mm) | amplitude at start (um) | at 20 dB (um) | growth needed (um) | exponent needed | "
        "largest exponent the wear allows at start / at 20 dB |"
    )
    print("| --- | --- | --- | --- | --- | --- |")
    for k, lam in enumerate(case.band_centres(case.KEY_BANDS)):
        print(
            f"| {1e3 * lam:.1f} | {1e6 * b.amplitude_from[k]:.3f} | {1e6 * b.amplitude_to[k]:.2f} | "
            f"{1e6 * b.growth_needed[k]:.2f} | {b.exponent_needed[k]:.2e} | "
            f"{b.exponent_allowed_from[k]:.1e} / {b.exponent_allowed_to[k]:.1e} |"
        )
    print(
        f"\nthe four bands together need {1e6 * b.growth_needed_together:.1f} um at their worst-aligned point\n"
    )


def one_year_time(system):
    x2.linear_spectra(system, 1)  # compiled
    times = []
    for _ in range(5):
        t0 = time.perf_counter()
        fc, _ = x2.linear_spectra(system, 1)
        jax.block_until_ready(fc.levels)
        times.append(time.perf_counter() - t0)
    print(
        f"one-year X2 forecast after compilation: median {np.median(times):.3f} s of 5 (min {min(times):.3f} s)\n"
    )


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--quick", action="store_true", help="16 x 16 FASTSIM grid and the first eleven ablations")
    p.add_argument("--figures", default=None, help="directory for x2_spectra.png and x2_bands.csv")
    args = p.parse_args()
    t0 = time.perf_counter()
    table_values()
    study = x2.run(
        quick=args.quick, progress=lambda m: print(f"  [{m}]", file=sys.stderr, flush=True), time_domain=False
    )
    system = case.system()
    if args.quick:
        system = replace(system, {"model.creep_grid": 16})
    statements(study)
    ablations(study, system, args.quick)
    band_levels(study)
    budget(system)
    one_year_time(system)
    if args.figures:
        from jaxcorr.cli.validate import write_study

        write_study(study, args.figures)
    print(f"total {time.perf_counter() - t0:.0f} s")


if __name__ == "__main__":
    main()
