"""The argument parser of `jaxcorr`: every sub-command and its options, and nothing else (the work is
in one module per command group, imported only when its command runs)."""

from .args import ArgumentParser, add_device_args, add_force_arg, add_process_args, add_system_args

DEFAULT_SPEEDS = "10:60:11"
DEFAULT_WAVELENGTHS = "20:200:91"
FIGURE = "figure file (.png, .pdf or .svg)"
FORECAST_PRESET = "x2_uic60"
FORECAST_YEARS = 10
FORECAST_BANDS = "4:16"


def add_format_arg(p) -> None:
    """--format of the figures a command writes into a folder (a figure file takes its suffix instead)."""
    p.add_argument(
        "--format",
        choices=("png", "pdf", "svg"),
        default="png",
        help="figure format: png (200 dpi) or the vector pdf or svg (default png)",
    )


def add_condition_args(p, speeds: str = DEFAULT_SPEEDS) -> None:
    p.add_argument("--speeds", default=speeds, help=f"LO:HI:N in m/s (default {speeds})")
    p.add_argument(
        "--wavelengths-mm",
        default=DEFAULT_WAVELENGTHS,
        help=f"band searched, LO:HI:N in mm (default {DEFAULT_WAVELENGTHS})",
    )
    p.add_argument(
        "--weights",
        help="traffic weights, one per speed, comma-separated: the objective is then "
        "the most unstable rail wavelength of the traffic mix",
    )
    p.add_argument(
        "--positions",
        help="track positions, comma-separated: metres from a sleeper, or "
        "'sleeper' / 'midspan' (discrete tracks; the worst is taken)",
    )


def add_map_parsers(sub) -> None:
    p = sub.add_parser("map", help="speed-wavelength map of the growth indicator -Re(W1)")
    add_system_args(p)
    p.add_argument("--speeds", default="10:60:101", help="LO:HI:N in m/s (default 10:60:101)")
    p.add_argument("--wavelengths-mm", default="20:200:361", help="LO:HI:N in mm (default 20:200:361)")
    p.add_argument("--out", required=True, help=FIGURE)
    p.add_argument("--data", help="numbers behind the figure: .csv (grid + _dominant.csv) or .npz")
    add_device_args(p)
    add_force_arg(p)

    p = sub.add_parser(
        "receptance", help="rail receptance of a preset's track (above a sleeper and at mid-span)"
    )
    add_system_args(p)
    p.add_argument("--freq-hz", default="20:3000:600", help="LO:HI:N in Hz, log-spaced (default 20:3000:600)")
    p.add_argument("--out", required=True, help=FIGURE)
    p.add_argument("--data", help="numbers behind the figure (.csv)")
    add_force_arg(p)


def add_stability_parser(sub) -> None:
    p = sub.add_parser(
        "stability",
        help="stability map of the wheel's rotational loop (self-excited oscillation) over speed x "
        "tractive ratio, beside the wear-driven growth",
    )
    add_system_args(p)
    p.add_argument("--speeds", default="5:60:23", help="LO:HI:N in m/s (default 5:60:23)")
    p.add_argument(
        "--tractive-ratios", default="0.9:0.999:12", help="LO:HI:N, below 1 (default 0.9:0.999:12)"
    )
    p.add_argument(
        "--wavelengths-mm",
        default=DEFAULT_WAVELENGTHS,
        help=f"band searched for the growth panel, LO:HI:N in mm (default {DEFAULT_WAVELENGTHS})",
    )
    p.add_argument("--out", required=True, help=FIGURE)
    p.add_argument("--data", help="one row per operating point (.csv)")
    add_force_arg(p)


def add_forecast_parser(sub) -> None:
    p = sub.add_parser(
        "forecast",
        help="roughness spectra by year under a traffic mix; years to the "
        "grinding threshold per one-third-octave band",
    )
    # the X2 line's track, which the shipped traffic example describes (valid at every band's frequency)
    add_system_args(p, default=FORECAST_PRESET)
    p.add_argument("--traffic", help="traffic TOML (default: the shipped 3-class example)")
    p.add_argument(
        "--roughness",
        help="initial rail profile CSV (position_m,height_m); default: the ISO 3095 limit spectrum",
    )
    p.add_argument(
        "--years",
        type=int,
        default=FORECAST_YEARS,
        help=f"years to forecast (>= 1; default {FORECAST_YEARS})",
    )
    p.add_argument(
        "--bands",
        default=FORECAST_BANDS,
        help="K0:K1, band indices k of lambda_k = 0.01*10^(k/10) m (default 4:16, 25-400 mm: the "
        "wavelengths >= 20 mm where the paper's lag correction holds; -5:16: the ISO 3095 range, "
        "3.15-400 mm)",
    )
    p.add_argument(
        "--threshold-um",
        type=float,
        default=50.0,
        help="grinding threshold, peak amplitude in um (default 50)",
    )
    p.add_argument(
        "--band-reading",
        choices=("energy", "centre"),
        default="energy",
        help="how a band is read: energy (default), the energy sum of 33 narrow-band components over the "
        "band, each growing with its own exponent; centre, the band-centre exponent alone",
    )
    p.add_argument("--out", required=True, help=FIGURE)
    p.add_argument("--data", help="numbers behind the figure (.csv)")
    add_force_arg(p)


def add_reproduce_parser(sub) -> None:
    p = sub.add_parser(
        "reproduce",
        help="recompute Figs 3-10 of Afferrante & Ciavarella (2009)",
        description="Recompute Figs 3-10 of Afferrante & Ciavarella (2009). Figs 3-7 use --preset with "
        "the --set overrides; each figure then sets the values it varies (tau, d, I_w, P0). Figs 8-10 "
        "are those of a discretely supported track: they use --preset when its track is discrete, and "
        "otherwise the preset grassie_br_concrete (the paper's BR concrete track), with the same --set "
        "overrides in both cases; the command prints which.",
    )
    add_system_args(p)
    p.add_argument("--out", required=True, help="output folder (created if missing)")
    add_format_arg(p)


def add_simulate_parser(sub) -> None:
    p = sub.add_parser(
        "simulate",
        help="time-domain pass with nonlinear contact and wear iteration; "
        "--validate: agreement with the linear model",
    )
    add_system_args(p, default="grassie_br_concrete")  # the time domain needs a supported track
    p.add_argument("--speed", type=float, default=30.0, help="train speed V in m/s (default 30)")
    p.add_argument("--travel-m", type=float, help="distance the wheel travels (m; default 30 bays)")
    p.add_argument("--ripple-mm", help="harmonic ripple WAVELENGTH:AMPLITUDE in mm, e.g. 50:0.01")
    p.add_argument("--roughness", help="rail profile CSV: x (m, from the start), height (m)")
    p.add_argument(
        "--passes", type=float, default=0.0, help="wheel passages of the wear loop (default 0: one pass)"
    )
    p.add_argument(
        "--iterations", type=int, default=1, help="wear iterations sharing the passages (default 1)"
    )
    p.add_argument(
        "--creep-law",
        default="carter",
        choices=("carter", "johnson_vermeulen", "fastsim", "transient_fastsim"),
        help="creep law of the time domain (default carter; fastsim, transient_fastsim: Kalker's FASTSIM "
        "on the patch, with the wear of each strip across the rail); --validate compares it with the "
        "linear model of the same law, both on model.creep_grid x model.creep_grid elements on the "
        "static patch (default 32; --set model.creep_grid=16 for a quicker table)",
    )
    p.add_argument("--f-max-hz", type=float, default=5000.0, help="highest resolved frequency (default 5000)")
    p.add_argument(
        "--wheel-offsets",
        default="0",
        help="several wheels on the rail: S0,S1,... in m, each "
        "wheel's distance behind the leading one, starting at 0, e.g. 0,2.9 for a bogie "
        "(default 0: one wheel); wear is summed in rail coordinates; with --validate the "
        "reference is the several-wheelset model jaxcorr.bogie",
    )
    p.add_argument("--validate", action="store_true", help="print the agreement table with the linear model")
    p.add_argument("--freq-hz", default="300:1500:13", help="--validate frequencies LO:HI:N in Hz")
    p.add_argument("--out", help="figure file (.png, .pdf or .svg); required unless --validate")
    p.add_argument("--data", help="numbers behind the figure (.npz), or the --validate table (.csv)")
    add_force_arg(p)


def add_design_parsers(sub) -> None:
    p = sub.add_parser(
        "sensitivity", help="gradients and elasticities of the worst growth for every parameter"
    )
    add_system_args(p)
    add_condition_args(p)
    p.add_argument(
        "--top", type=int, default=15, help="parameters shown in the plot and printed (default 15)"
    )
    p.add_argument("--out", required=True, help="tornado plot (.png, .pdf or .svg)")
    p.add_argument("--data", help="the full table (.csv)")
    add_force_arg(p)

    p = sub.add_parser("optimise", help="optimise parameters within bounds to slow the worst growth (optax)")
    add_system_args(p)
    add_condition_args(p)
    p.add_argument(
        "--vary",
        action="append",
        metavar="PATH=LO:HI",
        help="a parameter to vary and its bounds (repeatable; or --study)",
    )
    p.add_argument(
        "--study",
        metavar="FILE.toml",
        help="a design study file: base, parameters, conditions, constraints, optimiser (docs/design.md)",
    )
    p.add_argument(
        "--variables",
        metavar="FILE.csv",
        help="with --study: start, optimum, bounds and bound hit per variable",
    )
    p.add_argument(
        "--constraint",
        action="append",
        metavar="PATH>=VALUE",
        help="PATH>=VALUE or PATH<=VALUE (repeatable); a varied PATH has its bounds tightened",
    )
    p.add_argument(
        "--max-deflection-mm", type=float, help="limit on the quasi-static rail deflection under P0"
    )
    p.add_argument(
        "--min-stability-margin",
        type=float,
        metavar="RATE",
        help="least decay rate (1/s) of the wheel's rotational loop at every --speeds value (0: stable; "
        "see jaxcorr stability)",
    )
    p.add_argument(
        "--also-preset",
        action="append",
        metavar="NAME",
        help="another preset (name or .toml) that gets the same design; the worst over all "
        "counts (repeatable; --set applies to each)",
    )
    p.add_argument("--starts", type=int, help="number of starts (default 3; the first is the preset)")
    p.add_argument(
        "--max-iter", type=int, help="iterations per start (default 150; with --study: the file's iterations)"
    )
    p.add_argument(
        "--learning-rate",
        type=float,
        help="Adam step in the bounded coordinate (default 0.1, or the study's)",
    )
    p.add_argument("--soft", type=float, metavar="T", help="use the soft-minimum with temperature T (W)")
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--out", required=True, help="the best design as a preset (.toml)")
    p.add_argument("--data", help="convergence history (.csv)")
    p.add_argument("--plot", help="convergence plot (.png, .pdf or .svg)")
    add_force_arg(p)

    p = sub.add_parser("sweep", help="worst growth over a grid of parameter values (chunked, sharded)")
    add_system_args(p)
    p.add_argument(
        "--vary",
        action="append",
        required=True,
        metavar="PATH=LO:HI:N",
        help="a swept parameter (one or two for a figure; more for the CSV only)",
    )
    p.add_argument("--speeds", default=DEFAULT_SPEEDS, help=f"LO:HI:N in m/s (default {DEFAULT_SPEEDS})")
    p.add_argument("--wavelengths-mm", default=DEFAULT_WAVELENGTHS, help="LO:HI:N in mm")
    add_device_args(p)
    add_process_args(p)
    add_force_arg(p)
    p.add_argument("--out", help="figure (.png, .pdf or .svg), for one or two swept parameters")
    p.add_argument(
        "--data",
        required=True,
        help="every combination and its worst growth (.csv, or .npz in full precision)",
    )


def add_validate_parser(sub) -> None:
    p = sub.add_parser(
        "validate",
        help="field validation: the X2 line and the Cologne Egg curve against the papers' statements",
    )
    p.add_argument("study", choices=("x2", "cologne", "all"), help="the study to run (all: every one)")
    p.add_argument("--out", required=True, help="output folder (created if missing)")
    p.add_argument("--quick", action="store_true", help="a short version (fewer seeds and iterations)")
    add_format_arg(p)


def build_parser() -> ArgumentParser:
    """The `jaxcorr` parser, its sub-commands in the order of `jaxcorr --help`."""
    parser = ArgumentParser(prog="jaxcorr", description="Differentiable rail-corrugation growth model.")
    parser.add_argument(
        "--no-cache",
        action="store_true",
        help="do not use the persistent compilation cache (also: JAXCORR_NO_CACHE=1; JAXCORR_CACHE_DIR moves it)",
    )
    sub = parser.add_subparsers(dest="command", required=True, parser_class=ArgumentParser)
    add_map_parsers(sub)
    add_stability_parser(sub)
    add_forecast_parser(sub)
    add_reproduce_parser(sub)
    add_simulate_parser(sub)
    add_design_parsers(sub)
    add_validate_parser(sub)
    return parser
