"""`jaxcorr reproduce`: Figs 3–10 of Afferrante & Ciavarella (2009) recomputed
([`jaxcorr.reproduce`][jaxcorr.reproduce]) into a folder, each as a figure (PNG, or PDF or SVG with
`--format`) and the CSV of the numbers behind it."""

import os
import time

from .. import reproduce as rp
from ..outputs import write_csv
from ..plots import save_figure
from .args import check_out_folder, load, load_system, parse_sets


def figure_systems(args) -> dict:
    """{figure name: system}: --preset with --set for Figs 3-7,
    [`jaxcorr.reproduce.discrete_system`][jaxcorr.reproduce.discrete_system] for Figs 8-10; prints which
    system Figs 8-10 use."""
    system = load(args)
    discrete, from_preset = rp.discrete_system(system, {})
    if from_preset:
        # loaded here, not by discrete_system, so that a bad --set for it is a usage error
        discrete = load_system(rp.DISCRETE_PRESET, args.set, where=f"Figs 8-10 ({rp.DISCRETE_PRESET}): ")
        print(
            f"Figs 8-10 need a discretely supported track: they use preset {rp.DISCRETE_PRESET} (the "
            f"paper's BR concrete track){' with the --set overrides' if parse_sets(args.set) else ''}, "
            f"not {args.preset}"
        )
    else:
        print(f"Figs 8-10 use {args.preset} (its track is discrete)")
    return {name: discrete if name in rp.DISCRETE_FIGURES else system for name in rp.FIGURES}


def cmd_reproduce(args) -> None:
    check_out_folder(args.out, "--out")
    systems = figure_systems(args)

    results = {}
    t0 = time.perf_counter()
    for k, (name, fun) in enumerate(rp.FIGURES.items()):
        print(f"[{k + 1}/{len(rp.FIGURES)}] {name} ...", flush=True)
        results[name] = fun(systems[name])
    os.makedirs(args.out, exist_ok=True)
    for name, (fig, cols) in results.items():
        save_figure(fig, os.path.join(args.out, f"{name}.{args.format}"))
        tables = cols if isinstance(cols, tuple) else (cols,)
        for j, table in enumerate(tables):
            suffix = "" if len(tables) == 1 else "ab"[j]
            write_csv(os.path.join(args.out, f"{name}{suffix}.csv"), table)
    print(f"wrote Figs 3-10 ({args.format.upper()} + CSV) to {args.out} in {time.perf_counter() - t0:.1f} s")
