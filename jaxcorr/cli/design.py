"""The design commands of `jaxcorr`: `sensitivity` (ranked gradients and elasticities, tornado
plot), `optimise` (optax search within bounds, writes a preset) and `sweep` (worst growth over a
grid of parameter values, chunked and sharded over devices)."""

import time

import numpy as np

from ..objectives import Conditions
from ..optimisation import (
    maximum_deflection,
    maximum_value,
    minimum_stability_margin,
    minimum_value,
    optimise,
    rail_deflection,
)
from ..outputs import write_csv, write_npz
from ..params import ParameterError, get
from ..plots import history_figure, save_figure, sweep_figure, tornado_figure
from ..presets import preset_toml
from ..progress import Progress
from ..sensitivities import sensitivity
from ..stability import margin as stability_margin
from ..sweep import product_sweep
from .args import (
    FIGURE_EXTENSIONS,
    MAX_RANGE_N,
    UsageError,
    check_chunk_points,
    check_out,
    load,
    load_system,
    parse_floats,
    parse_range,
    start_processes,
    usage_errors,
)
from .optimised import write_optimised
from .report import sensitivity_columns, sensitivity_table


def conditions(args, system) -> Conditions:
    """A [`jaxcorr.objectives.Conditions`][jaxcorr.objectives.Conditions] from the command line (checked)."""
    speeds = parse_range(args.speeds, "--speeds")
    wavelengths = parse_range(args.wavelengths_mm, "--wavelengths-mm", 1e-3)
    weights = None if not args.weights else parse_floats(args.weights, "--weights")
    positions = None
    if args.positions:
        positions = []
        for item in args.positions.split(","):
            item = item.strip().lower()
            if item in ("sleeper", "midspan"):
                spacing = getattr(system.track, "spacing", None)
                if spacing is None:
                    raise UsageError("--positions needs a discrete track (track.spacing)")
                positions.append(0.0 if item == "sleeper" else float(spacing) / 2)
            else:
                positions += parse_floats(item, "--positions")
    with usage_errors():
        return Conditions(speeds, wavelengths, weights=weights, positions=positions)


def parse_vary(items, with_n: bool) -> dict[str, list[float]]:
    """--vary PATH=LO:HI (optimise) or PATH=LO:HI:N (sweep) -> {path: [LO, HI(, N)]}, LO < HI."""
    form = "LO:HI:N" if with_n else "LO:HI"
    out = {}
    for item in items:
        if "=" not in item:
            raise UsageError(f"--vary expects PATH={form}, got '{item}'")
        path, text = (s.strip() for s in item.split("=", 1))
        try:
            nums = [float(x) for x in text.split(":")]
            if len(nums) != len(form.split(":")):
                raise ValueError
        except ValueError:
            raise UsageError(f"--vary {path}: expected {form}, got '{text}'") from None
        if not with_n and not (np.all(np.isfinite(nums)) and nums[0] < nums[1]):
            raise UsageError(f"--vary {path}={text}: need LO < HI")
        out[path] = nums
    return out


def parse_constraints(items, bounds, system) -> list:
    """--constraint PATH>=V / PATH<=V: tighten the bounds of varied paths, keep the rest as penalties."""
    constraints = []
    for item in items or ():
        op = ">=" if ">=" in item else "<=" if "<=" in item else None
        if op is None:
            raise UsageError(f"--constraint expects PATH>=VALUE or PATH<=VALUE, got '{item}'")
        path, value = (s.strip() for s in item.split(op, 1))
        try:
            get(system, path)
            value = float(value)
        except ParameterError as err:
            raise UsageError(str(err)) from None
        except ValueError:
            raise UsageError(f"--constraint '{item}': bad value") from None
        if path in bounds:
            lo, hi = bounds[path]
            bounds[path] = (max(lo, value), hi) if op == ">=" else (lo, min(hi, value))
            if bounds[path][0] >= bounds[path][1]:
                raise UsageError(f"--constraint '{item}' leaves no room within --vary {path}={lo:g}:{hi:g}")
        else:
            constraints.append((minimum_value if op == ">=" else maximum_value)(path, value))
    return constraints


def cmd_sensitivity(args) -> None:
    check_out(args.out, FIGURE_EXTENSIONS, "--out")
    if args.data:
        check_out(args.data, (".csv",), "--data")
    if args.top < 1:
        raise UsageError(f"--top must be >= 1, got {args.top}")
    system = load(args)
    cond = conditions(args, system)

    t0 = time.perf_counter()
    bar = Progress(1, "finite differences")
    with usage_errors():
        res = sensitivity(system, cond, progress=lambda i, n: (setattr(bar, "total", n), bar.update(i)))
    bar.close()
    print(sensitivity_table(res, args.top))
    for path, why in res.skipped.items():
        print(f"(not differentiated: {path}: {why})")
    fig = tornado_figure(res, args.top, f"{args.preset}: worst growth over $V$ = {args.speeds} m/s")
    written = []
    if args.data:
        write_csv(args.data, sensitivity_columns(res))
        written.append(args.data)
    save_figure(fig, args.out)
    written.append(args.out)
    print(
        f"{len(res.paths)} parameters in {time.perf_counter() - t0:.1f} s (incl. compilation and "
        f"{2 * 2 * len(res.paths)} finite-difference evaluations)"
    )
    print("wrote " + ", ".join(written))


def cmd_optimise(args) -> None:
    check_out(args.out, (".toml",), "--out")
    if args.data:
        check_out(args.data, (".csv",), "--data")
    if args.plot:
        check_out(args.plot, FIGURE_EXTENSIONS, "--plot")
    if args.study:
        from .study import optimise_study

        return optimise_study(args)
    if args.variables:
        raise UsageError("--variables is written by --study only")
    if not args.vary:
        raise UsageError("optimise needs --vary PATH=LO:HI (repeatable) or --study FILE.toml")
    args.starts = 3 if args.starts is None else args.starts
    args.max_iter = 150 if args.max_iter is None else args.max_iter
    args.learning_rate = 0.1 if args.learning_rate is None else args.learning_rate
    if args.starts < 1 or args.max_iter < 1:
        raise UsageError(f"--starts = {args.starts} and --max-iter = {args.max_iter} must be >= 1")
    if not args.learning_rate > 0:
        raise UsageError(f"--learning-rate must be > 0, got {args.learning_rate}")
    if args.soft is not None and not args.soft > 0:
        raise UsageError(f"--soft T must be > 0 (W), got {args.soft}")
    if args.max_deflection_mm is not None and not args.max_deflection_mm > 0:
        raise UsageError("--max-deflection-mm must be > 0")
    system = load(args)
    others = [load_system(name, args.set, where=f"--also-preset {name}: ") for name in args.also_preset or ()]
    cond = conditions(args, system)
    bounds = parse_vary(args.vary, with_n=False)
    constraints = parse_constraints(args.constraint, bounds, system)
    if args.max_deflection_mm is not None:
        constraints.append(maximum_deflection(args.max_deflection_mm * 1e-3))
    if args.min_stability_margin is not None:
        if not np.isfinite(args.min_stability_margin):
            raise UsageError(f"--min-stability-margin must be finite (1/s), got {args.min_stability_margin}")
        with usage_errors("--min-stability-margin: "):
            stability_margin(system, float(cond.speeds[0]))
        constraints.append(minimum_stability_margin(cond.speeds, args.min_stability_margin))

    t0 = time.perf_counter()
    with usage_errors():
        res = optimise(
            system,
            cond,
            bounds,
            constraints=constraints,
            starts=args.starts,
            seed=args.seed,
            learning_rate=args.learning_rate,
            max_iter=args.max_iter,
            temperature=args.soft,
            others=others,
        )
    elapsed = time.perf_counter() - t0
    print(
        f"worst growth before: g = {res.initial_value:.5g} W; after: g = {res.value:.5g} W "
        f"({'feasible' if res.feasible else 'INFEASIBLE: constraints violated'})"
    )
    for path, value in res.parameters.items():
        print(f"  {path} = {value:.6g}")
    print(f"  deflection under P0: {float(rail_deflection(res.system)) * 1e3:.3g} mm")
    print(f"{args.starts} start(s), iterations {res.iterations}, converged {res.converged}, {elapsed:.1f} s")
    text = preset_toml(
        res.system,
        name="optimised",
        description=f"{args.preset} optimised by jaxcorr over {', '.join(bounds)}: "
        f"g = {res.value:.5g} W (was {res.initial_value:.5g} W)",
    )
    fig = history_figure(res.history, list(bounds)) if args.plot else None
    write_optimised(args, text, res.history, fig)


def cmd_sweep(args) -> None:
    if args.out:
        check_out(args.out, FIGURE_EXTENSIONS, "--out")
    check_out(args.data, (".csv", ".npz"), "--data")
    axes = parse_vary(args.vary, with_n=True)
    if args.out and len(axes) > 2:
        raise UsageError("--out draws one or two swept parameters; drop --out or a --vary")
    speeds = parse_range(args.speeds, "--speeds")
    wavelengths = parse_range(args.wavelengths_mm, "--wavelengths-mm", 1e-3)
    check_chunk_points(args.chunk_points)
    values = {}
    for path, (lo, hi, n) in axes.items():
        if not (2 <= n <= MAX_RANGE_N and n == int(n)):
            raise UsageError(f"--vary {path}: N must be an integer from 2 to {MAX_RANGE_N:g}, got {n:g}")
        values[path] = np.linspace(lo, hi, int(n))
    start_processes(args)  # before the first JAX computation
    import jax

    system = load(args)
    t0 = time.perf_counter()
    with usage_errors():
        res = product_sweep(
            system,
            values,
            speeds,
            wavelengths,
            chunk_points=args.chunk_points,
            n_devices=args.devices,
            progress=True,
        )
    elapsed = time.perf_counter() - t0
    if jax.process_index() != 0:  # every process holds the gathered result; process 0 reports it
        jax.distributed.shutdown()
        return
    n = res.worst.size
    where = f" on {jax.process_count()} processes" if jax.process_count() > 1 else ""
    print(
        f"{n} systems x {speeds.size * wavelengths.size} points in {elapsed:.2f} s{where} "
        f"({n * speeds.size * wavelengths.size / elapsed:.3g} points/s incl. compilation)"
    )
    i = int(np.argmax(res.worst))
    print(
        "least growth at "
        + ", ".join(f"{p} = {res.values[p][i]:.4g}" for p in res.values)
        + f": g = {res.worst[i]:.4g} W"
    )
    cols = dict(res.values)
    cols.update({"worst_re_w1_w": res.worst, "wavelength_m": res.wavelength, "speed_m_per_s": res.speed})
    fig = sweep_figure(res, f"{args.preset}: worst growth") if args.out else None
    (write_npz if args.data.endswith(".npz") else write_csv)(args.data, cols)
    written = [args.data]
    if fig is not None:
        save_figure(fig, args.out)
        written.append(args.out)
    print("wrote " + ", ".join(written))
    jax.distributed.shutdown()  # after the files: the other processes wait here for process 0
