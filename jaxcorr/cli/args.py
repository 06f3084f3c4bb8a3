"""Argument handling shared by every `jaxcorr` sub-command: the one
[`UsageError`][jaxcorr.cli.args.UsageError] (one line on stderr, exit code 2), value parsers (`LO:HI:N`
ranges, `--set PATH=VALUE`, comma lists), checks of output paths, loading `--preset` with its `--set`
overrides, and the start-up switches (host devices, compilation cache). Light on purpose: it imports the
numerical modules only inside the functions that need them, so that building the parser (`jaxcorr --help`)
stays fast."""

import argparse
import contextlib
import os
import re
from collections.abc import Iterable, Iterator, Sequence
from typing import Any

USAGE_ERROR = 2
FIGURE_EXTENSIONS = (".png", ".pdf", ".svg")
MAX_RANGE_N = 10**8  # values of one LO:HI:N range (800 MB as float64)


class UsageError(Exception):
    """A bad command line: reported in one line, exit code 2, before anything is written."""


# a value that starts with a minus and a digit (or '.digit'): '-10:60:11', '-5:16', '-0.1,0.2', '-1e-3'
NEGATIVE_VALUE = re.compile(r"^-\.?\d[\d.eE+\-:,]*$")


class ArgumentParser(argparse.ArgumentParser):
    """An argparse parser whose errors raise [`UsageError`][jaxcorr.cli.args.UsageError] instead of
    exiting, and which takes a value starting with a minus and a digit (a range `-10:60:11`, a list
    `-0.1,0.2`) as a value, not an option: `--bands -5:16` parses like `--bands=-5:16` (argparse itself
    only knows plain negative numbers such as `-5`; no option of `jaxcorr` looks like a number)."""

    def __init__(self, *args, **kwargs):
        super().__init__(*args, **kwargs)
        self._negative_number_matcher = NEGATIVE_VALUE

    def error(self, message: str):
        raise UsageError(message)


@contextlib.contextmanager
def usage_errors(prefix: str = "") -> Iterator[None]:
    """Turn the ValueError (and ParameterError, a ValueError) by which the library rejects an input
    into a [`UsageError`][jaxcorr.cli.args.UsageError], optionally prefixed (e.g. by the flag concerned)."""
    try:
        yield
    except ValueError as err:
        raise UsageError(f"{prefix}{err}") from None


def parse_range(text: str, name: str, scale: float = 1.0):
    """'LO:HI:N' -> N values from LO to HI (times `scale`), linearly spaced, 0 < LO < HI,
    3 <= N <= `MAX_RANGE_N` (a range is made before the resource guard can look at what it feeds)."""
    import numpy as np

    parts = text.split(":")
    try:
        if len(parts) != 3:
            raise ValueError
        lo, hi, n = float(parts[0]), float(parts[1]), int(parts[2])
    except ValueError:
        raise UsageError(f"{name} must be LO:HI:N (e.g. 10:60:51), got '{text}'") from None
    if not (np.isfinite(lo) and np.isfinite(hi) and 0 < lo < hi and 3 <= n <= MAX_RANGE_N):
        raise UsageError(
            f"{name} = '{text}': need 0 < LO < HI and 3 <= N <= {MAX_RANGE_N:.0e}, "
            f"got LO = {lo:g}, HI = {hi:g}, N = {n}"
        )
    return np.linspace(lo, hi, n) * scale


def parse_floats(text: str, flag: str) -> list[float]:
    """'A,B,C' -> [A, B, C] (empty items ignored)."""
    try:
        return [float(x) for x in text.split(",") if x.strip()]
    except ValueError:
        raise UsageError(f"{flag} must be comma-separated numbers, got '{text}'") from None


def parse_value(text: str) -> Any:
    """A --set value: true/false, a number (inf allowed), or a bare string (e.g. a lag option)."""
    low = text.strip().lower()
    if low in ("true", "false"):
        return low == "true"
    try:
        return float(text)
    except ValueError:
        return text.strip()


def parse_sets(items: Iterable[str] | None) -> dict[str, Any]:
    """The `--set PATH=VALUE` items as {dotted path: value}."""
    updates = {}
    for item in items or ():
        if "=" not in item:
            raise UsageError(f"--set expects PATH=VALUE, got '{item}'")
        path, value = item.split("=", 1)
        updates[path.strip()] = parse_value(value)
    return updates


def check_folder(folder: str, path: str, flag: str) -> None:
    """`folder` can hold the outputs: it exists, or the nearest folder above it that exists is a
    writable folder (the missing ones are created when the first file is written, as
    `jaxcorr.outputs.atomic_write` does; nothing is created here)."""
    top = os.path.abspath(folder)
    while not os.path.exists(top):
        top = os.path.dirname(top)
    if not os.path.isdir(top):
        raise UsageError(f"{flag} '{path}': cannot create folder '{folder}', '{top}' is a file")
    if not os.access(top, os.W_OK | os.X_OK):
        raise UsageError(f"{flag} '{path}': folder '{top}' is not writable")


def check_out(path: str, extensions: Sequence[str], flag: str) -> None:
    """An output file: one of `extensions`, not a folder itself, in a folder that exists or can be
    created (every command creates missing folders of its outputs, parents included)."""
    if not any(path.lower().endswith(e) for e in extensions):
        raise UsageError(f"{flag} '{path}' must end in {' or '.join(extensions)}")
    if os.path.isdir(path):
        raise UsageError(f"{flag} '{path}' is a folder")
    check_folder(os.path.dirname(os.path.abspath(path)), path, flag)


def check_out_folder(path: str, flag: str) -> None:
    """An output folder: an existing folder, or a new one (parents included) that can be created."""
    if os.path.exists(path) and not os.path.isdir(path):
        raise UsageError(f"{flag} '{path}' exists and is not a folder")
    check_folder(path, path, flag)


def check_in(path: str | None, flag: str) -> None:
    """An input file, when given, must exist."""
    if path and not os.path.isfile(path):
        raise UsageError(f"{flag} '{path}' does not exist")


def load_system(preset: str, sets: Iterable[str] | None = None, where: str = ""):
    """The System of `preset` (shipped name or .toml path) with the `--set` overrides applied."""
    from ..params import ParameterError
    from ..presets import load_preset

    try:
        return load_preset(preset, overrides=parse_sets(sets))
    except ParameterError as err:
        raise UsageError(f"{where}{err}") from None


def load(args: argparse.Namespace):
    """[`load_system`][jaxcorr.cli.args.load_system] of the command line's `--preset` and `--set`."""
    return load_system(args.preset, args.set)


def request_devices(n: int | None) -> None:
    """--devices N on CPU: create N host devices (XLA reads the flag when JAX first starts a backend).
    N is at most the machine's CPU cores: more host devices than cores only share them, and checking here
    gives the same answer whether or not a backend has already started."""
    if n is None:
        return
    cores = os.cpu_count() or 1
    if not 1 <= n <= cores:
        raise UsageError(f"--devices = {n}: need 1 <= devices <= {cores} (the CPU cores of this machine)")
    flag = f"--xla_force_host_platform_device_count={n}"
    if "xla_force_host_platform_device_count" not in os.environ.get("XLA_FLAGS", ""):
        os.environ["XLA_FLAGS"] = (os.environ.get("XLA_FLAGS", "") + " " + flag).strip()


def compilation_cache(off: bool = False) -> None:
    """Switch on the persistent compilation cache in the user's cache directory
    ([`enable_compilation_cache`][jaxcorr.compilation_cache.enable_compilation_cache]) unless `off`
    (`--no-cache`); `JAXCORR_NO_CACHE` and `JAXCORR_CACHE_DIR` are honoured there."""
    if off:
        return
    from ..compilation_cache import enable_compilation_cache

    enable_compilation_cache()


def add_system_args(p: argparse.ArgumentParser, default: str = "afferrante2009") -> None:
    p.add_argument(
        "--preset", default=default, help=f"shipped preset name or path to a preset .toml (default {default})"
    )
    p.add_argument(
        "--set",
        action="append",
        metavar="PATH=VALUE",
        help="override a parameter by dotted path, e.g. contact.tractive_ratio=0.5 (repeatable)",
    )


def add_device_args(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "--devices",
        type=int,
        help="number of devices to shard over (default: all; on CPU this many host devices are created)",
    )
    p.add_argument(
        "--chunk-points",
        type=int,
        default=2**20,
        help="grid points per chunk (bounds memory; default 1048576)",
    )


def add_process_args(p: argparse.ArgumentParser) -> None:
    g = p.add_argument_group(
        "several processes or hosts (jax.distributed; found from the environment under SLURM srun)"
    )
    g.add_argument("--coordinator", metavar="HOST:PORT", help="process 0's host and a free port on it")
    g.add_argument("--num-processes", type=int, metavar="N", help="number of processes (default 1)")
    g.add_argument("--process-id", type=int, metavar="I", help="this process, 0 to N-1 (0 writes)")


def start_processes(args: argparse.Namespace) -> None:
    """--coordinator / --num-processes / --process-id: start `jax.distributed` (checked, before any
    JAX computation). None of them: one process, unless this is one task of several of a SLURM
    `srun` step, whose environment JAX reads. Outside SLURM, several processes need all three."""
    from ..processes import check_arguments, initialize, slurm_tasks

    given = (args.coordinator, args.num_processes, args.process_id)
    flags = ("--coordinator", "--num-processes", "--process-id")
    with usage_errors():
        check_arguments(*given, names=flags)
    if given == (None, None, None):
        if slurm_tasks() > 1:
            initialize()
        return
    if args.num_processes == 1:
        return
    if not slurm_tasks():
        missing = [f for f, v in zip(flags, given, strict=True) if v is None]
        if missing:
            raise UsageError(f"several processes need {', '.join(missing)} too (outside a SLURM srun step)")
    initialize(*given)


def add_force_arg(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "--force",
        action="store_true",
        help="run even if the estimated peak memory exceeds the memory available (see docs/cli.md)",
    )


def check_chunk_points(n: int) -> None:
    if n < 1:
        raise UsageError(f"--chunk-points must be >= 1, got {n}")
