"""The resource guard of the commands that allocate by grid size: an estimate of the peak host memory a
command will need, made from its grid sizes before anything is computed or written, and a refusal (a
`UsageError` that gives the estimate and the memory available) when it would not fit; `--force` runs
anyway.

The estimates are a per-point model: the bytes alive per grid point in each stage of a command (the
compiled evaluation of one chunk, the map kept on the host, the figure, the CSV or NPZ file), measured
once as the slope of the peak resident set between two grid sizes with `benchmarks/bench_cli_memory.py`
(`python benchmarks/bench_cli_memory.py STAGE SIZE...`, one process per stage and size; 2-core x86-64
CPU, JAX 0.10.2, float64). The peak of a command is its start-up, plus what it keeps for the whole run,
plus the largest of its stages. Checked against a whole run: `jaxcorr map --speeds 10:60:2000
--wavelengths-mm 20:200:361 --chunk-points 65536 --data v.csv` peaked at 677 MB (`/usr/bin/time -v`),
estimated 734 MB. Memory available is `MemAvailable` of /proc/meminfo (Linux), else `os.sysconf` (free
physical pages); where neither is known the guard lets the command run.

Only host memory is estimated: on a GPU the chunk's evaluation lives in the device's memory, which the
chunk size (`--chunk-points`) bounds."""

import os

from .args import UsageError

# the resident set of a command after its imports (JAX, matplotlib) and a first small compilation: the
# base_rss of bench_cli_memory.py's compute stage (383-404 MB), rounded up
START_BYTES = 450e6

# bytes per point of each stage: the slope of the peak resident set between the sizes given (a stage's
# arguments to bench_cli_memory.py), on the 2-core development machine, rounded up
# growth_map on the full grid (per speed x wavelength): compute 400 -> 4000 x 361 (1.44e6 points), 30 B
# (15 to 60 B between the neighbouring sizes 400, 1600, 4000: the peak moves by +-10 MB from run to
# run); grassie_br_concrete (tabulated receptance) 200 -> 800 x 361 grew by less than that noise
MAP_POINT = 30.0
GRAD_POINT = 84.0  # reverse-mode gradient of the worst growth (sensitivity, optimise): grad 400 -> 1600 x 361
FIGURE_POINT = 48.0  # the map figure saved as PNG: figure 400 -> 1600 x 361 (47 B in the 200 dpi house style)
CSV_POINT = 330.0  # the map CSV, 4 columns, every number formatted before the file is written: csv, 326 B
NPZ_POINT = 31.0  # the map NPZ (compressed): npz 400 -> 1600 x 361
CSV_CELL = CSV_POINT / 4  # one number of a CSV
HOST_POINT = 16.0  # a chunked map's Re(W1) on the host: the chunks (8 B) and their concatenation (8 B)
SWEEP_POINT = 30.0  # a grid point of a swept system (vmap over a chunk): sweep 300 -> 1000 x 11 x 91, 29 B
STABILITY_POINT = 125.0  # an operating point of the stability map: stability 500 x 200 -> 2000 x 500, 122 B
# one year of a 22-band forecast (a line of its figure, a CSV column): forecast 100 -> 400, 53 kB; in the
# house style (a change-since-year-0 panel) 50 -> 250 gave 16 kB, the peaks moving by +-30 MB between runs
FORECAST_YEAR = 53e3
# a frequency of the receptance command (two curves, the figure): receptance 2e4 -> 8e4, 188 B (155 B in
# the 200 dpi house style)
RECEPTANCE_POINT = 190.0
# one time step of one wheel of a pass at 30 m/s on grassie_br_concrete (the record, the checkpoints of
# the scan, the spectra, the figure): simulate 20 -> 80 -> 200 m (33,488, 133,590, 333,506 steps), 707 and
# 687 B
SIMULATE_STEP = 710.0
# a discrete track's modal model holds the N x S mode shapes at its S supports and the S x S sine block,
# made as three float64 arrays (the angle, its sine, the device copy): counted (8 B a number), not
# measured, it matters only for a pass of many kilometres (S = 71,000 supports for 50 km)
SUPPORT_BLOCKS = 3


class TooLarge(UsageError):
    """A command refused by the resource guard: its estimated peak memory exceeds the memory available."""


def available_bytes() -> int | None:
    """Memory available for a new process (bytes): `MemAvailable` of /proc/meminfo, else free physical
    pages times the page size from `os.sysconf`; None if neither is known."""
    try:
        with open("/proc/meminfo", encoding="ascii") as fh:
            for line in fh:
                if line.startswith("MemAvailable:"):
                    return int(line.split()[1]) * 1024
    except (OSError, ValueError, IndexError):
        pass
    try:
        return int(os.sysconf("SC_AVPHYS_PAGES")) * int(os.sysconf("SC_PAGE_SIZE"))
    except (AttributeError, OSError, ValueError):
        return None


def size(n: float) -> str:
    """Bytes as text: '1.2 GB', '340 MB'."""
    for unit, scale in (("TB", 1e12), ("GB", 1e9), ("MB", 1e6)):
        if n >= scale:
            return f"{n / scale:.3g} {unit}"
    return f"{n / 1e3:.3g} kB"


def check_memory(command: str, estimate: float, detail: str, force: bool, hint: str = "") -> None:
    """Refuse `command` (a `UsageError`) when `estimate` (bytes, the
    start-up included) exceeds the memory available, unless `force`. `detail` says what the estimate
    counts; `hint`, what makes it smaller."""
    available = available_bytes()
    if force or available is None or estimate <= available:
        return
    raise TooLarge(
        f"{command} would need about {size(estimate)} of memory ({detail}), more than the "
        f"{size(available)} available (MemAvailable); {hint + ', or ' if hint else ''}"
        "give --force to run anyway"
    )


def chunk_rows(per_row: int, n_rows: int, chunk_points: int, n_devices: int = 1) -> int:
    """Rows per chunk of the chunked evaluations of `jaxcorr.sweep`: as many as fit in
    `chunk_points`, a multiple of the device count, no more than needed."""
    rows = max(chunk_points // max(per_row, 1), 1)
    rows = max(n_devices, rows - rows % n_devices)
    return min(rows, -(-n_rows // n_devices) * n_devices)


def data_bytes(points: float, data: str | None) -> float:
    """The `--data` file of a map: CSV, NPZ or none."""
    if not data:
        return 0.0
    return points * (NPZ_POINT if data.lower().endswith(".npz") else CSV_POINT)


def map_estimate(n_s, n_l, chunk_points, chunked, data=None, n_devices=1):
    """(bytes, what they count) of `jaxcorr map` on n_s speeds x n_l wavelengths: the evaluation of one
    chunk (the whole grid when not `chunked`), the full map kept on the host for the figure, the figure
    and the `--data` file."""
    points = float(n_s) * n_l
    per_point = MAP_POINT
    evaluated = chunk_rows(n_l, n_s, chunk_points, n_devices) * float(n_l) if chunked else points
    kept = HOST_POINT * points if chunked else 0.0
    output = FIGURE_POINT * points + data_bytes(points, data)
    estimate = START_BYTES + kept + max(per_point * evaluated, output)
    detail = (
        f"{n_s} x {n_l} = {points:.4g} points: {size(per_point * evaluated)} to evaluate "
        f"{evaluated:.4g} points at once, {size(kept + output)} for the map on the host, its figure"
        + (" and --data" if data else "")
    )
    return estimate, detail


def sweep_estimate(n_systems, n_paths, grid_points, chunk_points, figure, n_devices=1):
    """(bytes, what they count) of `jaxcorr sweep`: the chunk of systems evaluated at once on
    `grid_points` speeds x wavelengths each, and per system its swept values (the grid of every
    combination, 8 B per path), its three results (the chunks and their concatenation, 48 B), its CSV row
    and, with `figure`, its cell of the figure."""
    rows = chunk_rows(grid_points, n_systems, chunk_points, n_devices)
    evaluated = SWEEP_POINT * rows * float(grid_points)
    per_system = 16.0 * n_paths + 48.0 + CSV_CELL * (n_paths + 3) + (FIGURE_POINT if figure else 0.0)
    estimate = START_BYTES + per_system * float(n_systems) + evaluated
    detail = (
        f"{n_systems:.4g} systems x {grid_points} points: {size(evaluated)} to evaluate {rows} systems at "
        f"once, {size(per_system * float(n_systems))} for the results, the CSV"
        + (" and the figure" if figure else "")
    )
    return estimate, detail


def stability_estimate(n_s, n_t, n_l):
    """(bytes, what they count) of `jaxcorr stability`: the stability map on n_s speeds x n_t tractive
    ratios, and one growth map (n_s x n_l points) at a time."""
    points = float(n_s) * n_t
    evaluated = max(STABILITY_POINT * points, MAP_POINT * float(n_s) * n_l)
    output = points * (FIGURE_POINT + 9 * CSV_CELL)
    detail = (
        f"{n_s} x {n_t} operating points and {n_s} x {n_l} wavelengths per growth map: {size(evaluated)} "
        f"to evaluate, {size(output)} for the figure and CSV"
    )
    return START_BYTES + evaluated + output, detail


def forecast_estimate(years):
    """(bytes, what they count) of `jaxcorr forecast` over `years` years: per year a line of the figure
    and a column of the CSV."""
    per_year = FORECAST_YEAR * (years + 1.0)
    return START_BYTES + per_year, f"{years} years: {size(per_year)} for the levels, figure and CSV"


def receptance_estimate(n_f):
    """(bytes, what they count) of `jaxcorr receptance` at `n_f` frequencies."""
    curves = RECEPTANCE_POINT * float(n_f)
    return START_BYTES + curves, f"{n_f} frequencies: {size(curves)} for the curves, figure and CSV"


def gradient_estimate(n_s, n_l, n_positions=1, n_systems=1):
    """(bytes, what they count) of `jaxcorr sensitivity` and `optimise`: the reverse-mode gradient of the
    worst growth over n_s speeds x n_l wavelengths at each track position, for each system."""
    points = float(n_s) * n_l * max(n_positions, 1)
    evaluated = GRAD_POINT * points * max(n_systems, 1)
    detail = f"{n_s} x {n_l} points x {max(n_positions, 1)} positions: {size(evaluated)} for the gradient"
    return START_BYTES + evaluated, detail


def simulate_estimate(track, speed, travel, f_max_hz, wheel_offsets):
    """(bytes, what they count) of `jaxcorr simulate` on `track` (a track of `jaxcorr.params`): the record
    of every time step of every wheel (at least `travel / (V dt)` steps, dt = 1 / (10 f_max), the rule of
    `jaxcorr.timedomain.integrate.make_plan`), and for a discrete track the rail's modes at every
    support and the supports' sine block; the rail length and number of modes as `make_plan` counts them
    (without building the modes)."""
    import math

    from ..params import DiscreteTrack, SupportedTrack
    from ..timedomain.integrate import STEPS_PER_PERIOD
    from ..timedomain.track import n_modes_for

    if not isinstance(track, SupportedTrack):  # the time domain refuses it, with its own message
        return START_BYTES, "no supported track"
    spacing = float(track.spacing)
    margin = max(5.0, 8 * spacing)
    length = travel + 2 * margin + wheel_offsets[-1]
    n_modes = n_modes_for(track, length, 2 * f_max_hz)
    n_supports = math.ceil(length / spacing) if isinstance(track, DiscreteTrack) else 0
    n_steps = travel / speed * STEPS_PER_PERIOD * f_max_hz
    record = SIMULATE_STEP * n_steps * len(wheel_offsets)
    modes = 8.0 * n_supports * (float(n_modes) + SUPPORT_BLOCKS * n_supports)
    detail = (
        f"{n_steps:.4g} time steps x {len(wheel_offsets)} wheels, {n_modes} modes x {n_supports} supports: "
        f"{size(record)} for the record, {size(modes)} for the modes"
    )
    return START_BYTES + record + modes, detail


__all__ = [
    "available_bytes",
    "check_memory",
    "forecast_estimate",
    "gradient_estimate",
    "map_estimate",
    "receptance_estimate",
    "simulate_estimate",
    "stability_estimate",
    "sweep_estimate",
    "TooLarge",
]
