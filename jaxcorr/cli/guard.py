"""The resource guard, run by `main` right after the command line is parsed and
before JAX is imported, so that a command too large for the machine is refused at once (well under a
second) and writes nothing: per command, the grid sizes are read from the command line and their peak
memory estimated by `jaxcorr.cli.resources`. A value the guard cannot read is
left to the command's own checks (which say what is wrong with it); `--force` skips the guard.
`simulate` is guarded in its command, where its track is known; `reproduce` and `validate` have no
user-sized grid (their figures and studies fix them)."""

import argparse
import math

from .args import UsageError
from .resources import (
    TooLarge,
    check_memory,
    forecast_estimate,
    gradient_estimate,
    map_estimate,
    receptance_estimate,
    stability_estimate,
    sweep_estimate,
)


def sizes(*ranges: str) -> list[int]:
    """The N of each LO:HI:N range, read without making the range (ValueError or IndexError if one is
    malformed; the command's own check says what is wrong with it)."""
    counts = [int(text.split(":")[2]) for text in ranges]
    if min(counts) < 1:
        raise ValueError("no range")
    return counts


def guard_map(args):
    n_s, n_l = sizes(args.speeds, args.wavelengths_mm)
    chunked = args.devices is not None or n_s * n_l > args.chunk_points
    n_dev = max(args.devices or 1, 1)
    estimate = map_estimate(n_s, n_l, max(args.chunk_points, 1), chunked, args.data, n_devices=n_dev)
    check_memory("map", *estimate, args.force, "the map is kept whole for its figure: use fewer points")


def guard_receptance(args):
    (n_f,) = sizes(args.freq_hz)
    check_memory("receptance", *receptance_estimate(n_f), args.force, "use fewer frequencies")


def guard_stability(args):
    n_s, n_t, n_l = sizes(args.speeds, args.tractive_ratios, args.wavelengths_mm)
    estimate = stability_estimate(n_s, n_t, n_l)
    check_memory("stability", *estimate, args.force, "use fewer speeds, tractive ratios or wavelengths")


def guard_forecast(args):
    if args.years >= 1:
        check_memory("forecast", *forecast_estimate(args.years), args.force, "forecast fewer years")


def guard_gradient(args):
    n_s, n_l = sizes(args.speeds, args.wavelengths_mm)
    n_positions = len([p for p in (args.positions or "").split(",") if p.strip()])
    n_systems = 1 + len(getattr(args, "also_preset", None) or ())
    estimate = gradient_estimate(n_s, n_l, n_positions, n_systems)
    check_memory(args.command, *estimate, args.force, "use fewer speeds, wavelengths or positions")


def guard_sweep(args):
    n_s, n_l = sizes(args.speeds, args.wavelengths_mm)
    counts = [float(item.rsplit(":", 1)[1]) for item in args.vary]
    if not all(c >= 1 and math.isfinite(c) for c in counts):
        return
    n_dev = max(args.devices or 1, 1)
    estimate = sweep_estimate(
        math.prod(counts), len(counts), n_s * n_l, max(args.chunk_points, 1), bool(args.out), n_dev
    )
    check_memory(
        "sweep", *estimate, args.force, "sweep fewer values (--chunk-points bounds the evaluation only)"
    )


GUARDS = {
    "map": guard_map,
    "receptance": guard_receptance,
    "stability": guard_stability,
    "forecast": guard_forecast,
    "sensitivity": guard_gradient,
    "optimise": guard_gradient,
    "sweep": guard_sweep,
}


def preflight(args: argparse.Namespace) -> None:
    """Refuse (UsageError) the parsed command `args` when its estimated peak memory exceeds the memory
    available, unless `--force`; a value it cannot read is left to the command."""
    guard = GUARDS.get(args.command)
    if guard is None or getattr(args, "force", False):
        return
    try:
        guard(args)
    except TooLarge:
        raise
    except (UsageError, ValueError, IndexError):  # a malformed value: the command's checks report it
        return
