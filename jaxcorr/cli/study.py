"""`jaxcorr optimise --study FILE.toml`: a design study from a file
([`jaxcorr.design_toml`][jaxcorr.design_toml]) searched with exact gradients
([`jaxcorr.design_search`][jaxcorr.design_search]); writes the optimised preset, the variables table, the
history and its figure."""

import numpy as np

from .args import UsageError, check_out, usage_errors
from .resources import check_memory, gradient_estimate

# flags of the --vary form whose content the study file holds instead (argparse attribute, flag)
FILE_HOLDS = (
    ("vary", "--vary"),
    ("constraint", "--constraint"),
    ("max_deflection_mm", "--max-deflection-mm"),
    ("min_stability_margin", "--min-stability-margin"),
    ("also_preset", "--also-preset"),
    ("soft", "--soft"),
    ("starts", "--starts"),
    ("weights", "--weights"),
    ("positions", "--positions"),
    ("set", "--set"),
)


def _check_args(args):
    for name, flag in FILE_HOLDS:
        if getattr(args, name, None) is not None:
            raise UsageError(f"{flag} does not go with --study: the study file holds it")
    if args.variables:
        check_out(args.variables, (".csv",), "--variables")
    if args.max_iter is not None and not args.max_iter >= 1:
        raise UsageError(f"--max-iter must be >= 1, got {args.max_iter}")
    if args.learning_rate is not None and not args.learning_rate > 0:
        raise UsageError(f"--learning-rate must be > 0, got {args.learning_rate}")


def variables_columns(study, res):
    """The columns of the variables CSV: name, unit, lo, hi, transform, start, optimum, ratio
    (optimum / start), bound (the bound the optimum sits on: lower, upper or empty)."""
    from .. import design_study as ds

    start = ds.to_values(study.variables, study.u0)
    with np.errstate(divide="ignore", invalid="ignore"):
        ratio = np.where(start != 0, res.values / start, np.nan)
    return {
        "name": np.array([v.name for v in study.variables]),
        "unit": np.array([v.unit for v in study.variables]),
        "lo": np.array([v.lo for v in study.variables]),
        "hi": np.array([v.hi for v in study.variables]),
        "transform": np.array(["log" if v.log else "linear" for v in study.variables]),
        "start": start,
        "optimum": res.values,
        "ratio": ratio,
        "bound": np.array(ds.bound_hits(study, res.u)),
    }


def optimise_study(args) -> None:
    """The `--study` form of `jaxcorr optimise` (outputs already checked by the caller but `--variables`)."""
    _check_args(args)
    from .. import design_study as ds
    from ..design_search import search
    from ..design_toml import build, load_study
    from ..plots import study_history_figure
    from ..presets import preset_toml
    from .optimised import write_optimised

    with usage_errors("--study: "):
        spec = load_study(args.study)
    opt = dict(spec.optimiser)
    if args.max_iter is not None:
        opt["iterations"] = args.max_iter
    if args.learning_rate is not None:
        opt["learning_rate"] = args.learning_rate
    cond = spec.conditions
    n_positions = 1 if cond.positions is None else len(cond.positions)
    estimate = gradient_estimate(len(cond.speeds), len(cond.wavelengths), n_positions)
    check_memory("optimise", *estimate, args.force, "use fewer speeds, wavelengths or positions in the study")

    with usage_errors("--study: "):
        study = build(spec)
    start_constraints = ds.constraint_values(study, study.u0)
    res = search(study, opt["method"], opt["iterations"], opt["time_budget_s"], opt["learning_rate"])
    g0 = -study.scale
    print(
        f"worst growth before: g = {g0:.5g} W; after: g = {res.g:.5g} W "
        f"({'feasible' if res.feasible else 'INFEASIBLE: constraints violated'})"
    )
    columns = variables_columns(study, res)
    hits = [(n, b) for n, b in zip(columns["name"], columns["bound"], strict=True) if b]
    print(f"{study.size} variables, {len(hits)} on a bound" + (":" if hits else ""))
    for name, bound in hits:
        print(f"  {name} at its {bound} bound")
    final = ds.constraint_values(study, res.u)
    for name, c in final.items():
        state = "violated" if c < 0 else "binds" if c < 1e-2 else "slack"
        print(f"  constraint {name}: c = {start_constraints[name]:.4g} -> {c:.4g} ({state})")
    print(
        f"{opt['method']}: {res.iterations} iterations, {res.evaluations} evaluations, {res.elapsed_s:.1f} s "
        "(incl. compilation)"
    )
    text = preset_toml(
        res.system,
        name="optimised",
        description=f"{args.study} optimised by jaxcorr ({opt['method']}, {res.iterations} iterations): "
        f"g = {res.g:.5g} W (was {g0:.5g} W)",
    )
    fig = None
    if args.plot:
        names = [v.name for v in study.variables]
        positions = ds.bound_positions(study.variables, np.stack([res.history[n] for n in names], axis=1))
        fig = study_history_figure(res.history, positions, names)
    write_optimised(args, text, res.history, fig, [(args.variables, columns)])
