"""The search of a design study ([`jaxcorr.design_study`][jaxcorr.design_study]): optax L-BFGS or Adam on
the study's loss with its exact gradient, within an iteration and a wall-time budget, with a record of
every evaluation and the best feasible design.

- `lbfgs`: optax L-BFGS with its zoom line search. The loss (a host function: the worst point is located
  outside JAX, then the envelope-theorem gradient is taken) enters the compiled L-BFGS step through a
  callback with a custom VJP. The worst growth is a minimum over operating points, kinked where the worst
  point switches; where the line search finds no step (u unchanged), the memory is cleared and the next
  step is a steepest-descent one. One iteration is one L-BFGS step (one or more evaluations).
- `adam`: optax Adam (b2 = 0.9, as [`optimise`][jaxcorr.optimisation.optimise]) with a fixed step in u
  (`learning_rate`); one iteration is one evaluation.
"""

import dataclasses
import math
import time
from typing import Any

import jax
import jax.numpy as jnp
import numpy as np

from . import design_study as ds
from ._checks import check_count, check_positive
from .optimisation import ADAM_B2
from .progress import Progress

METHODS = ("lbfgs", "adam")
"""The optimisers of [`search`][jaxcorr.design_search.search]."""
SPENT = 1e10
"""The loss the L-BFGS line search sees (with a zero gradient) once the budget is spent, so it ends."""

_LBFGS = {}  # n -> (compiled L-BFGS step, holder of the host objective of the current run, optimiser)


def lbfgs_step(n):
    """(step, holder, opt) for n coordinates, compiled once per n: `step(u, state) -> (u, state)` one
    optax L-BFGS step (zoom line search) on the host objective `holder["fn"](u) -> (value, grad (n,))`,
    which enters through a callback with a custom VJP; `opt` the optax L-BFGS (for `opt.init(u)`)."""
    if n in _LBFGS:
        return _LBFGS[n]
    import optax

    holder = {"fn": None}
    shapes = (jax.ShapeDtypeStruct((), jnp.float64), jax.ShapeDtypeStruct((n,), jnp.float64))

    def host(u):
        value, grad = holder["fn"](np.asarray(u))
        return np.float64(value), np.asarray(grad, dtype=np.float64)

    @jax.custom_vjp
    def f(u):
        return jax.pure_callback(host, shapes, u)[0]

    def fwd(u):
        value, grad = jax.pure_callback(host, shapes, u)
        return value, grad

    f.defvjp(fwd, lambda grad, ct: (ct * grad,))
    opt = optax.lbfgs()

    def step(u, state):
        value, grad = optax.value_and_grad_from_state(f)(u, state=state)
        updates, state = opt.update(grad, state, u, value=value, grad=grad, value_fn=f)
        return optax.apply_updates(u, updates), state

    u = jnp.zeros(n)
    compiled = jax.jit(step).lower(u, opt.init(u)).compile()
    _LBFGS[n] = (compiled, holder, opt)
    return _LBFGS[n]


@dataclasses.dataclass(frozen=True)
class Search:
    """Outcome of [`search`][jaxcorr.design_search.search]. u (n,): the coordinates of the best design
    (the best feasible one if any evaluation was feasible, else the lowest loss); values (n,): its
    variables (SI); system: the base with them; loss (-), g (W) and violation (-) there; feasible: whether
    it satisfies every constraint (violation <= 1e-12); history: {column: array} with one row per
    evaluation (start, iteration = evaluation index, step, t_s, loss, worst_growth_w, violation, grad_norm,
    and one column per variable name); iterations: the steps taken; evaluations; elapsed_s (wall time after
    the compilation of the L-BFGS step). Not a pytree: the record of a host-side loop."""

    u: Any
    values: Any
    system: Any
    loss: float
    g: float
    violation: float
    feasible: bool
    history: dict
    iterations: int
    evaluations: int
    elapsed_s: float


class _Spent(Exception):
    """The iteration or wall-time budget is used up."""


def search(
    study, method="lbfgs", iterations=100, time_budget_s=None, learning_rate=0.1, u0=None, progress=True
):
    """Minimise the loss of `study` (a [`Study`][jaxcorr.design_study.Study]) from `u0` (n,; its start
    design if None) with `method` (`lbfgs` or `adam`) for at most `iterations` steps and, if given,
    `time_budget_s` seconds of wall time; `learning_rate`: Adam's step in u. Returns a
    [`Search`][jaxcorr.design_search.Search].

    Example:

    ```python
    from jaxcorr import design_search, design_study

    study = design_study.make_study(3)
    res = design_search.search(study, "adam", iterations=5, progress=False)
    print(-study.scale, "W ->", res.g, "W")
    ```
    """
    if method not in METHODS:
        raise ValueError(f"method = {method!r} must be one of {', '.join(METHODS)}")
    check_count("iterations", iterations)
    if time_budget_s is not None:
        check_positive("time_budget_s", time_budget_s, "s")
    check_positive("learning_rate", learning_rate, "-")
    u0 = np.asarray(study.u0 if u0 is None else u0, dtype=float)
    if u0.shape != (study.size,) or not np.all(np.isfinite(u0)):
        raise ValueError(f"u0 must be {study.size} finite coordinates, got shape {u0.shape}")
    names = [v.name for v in study.variables]
    rows = {k: [] for k in ("start", "iteration", "step", "t_s", "loss", "worst_growth_w", "violation")}
    rows["grad_norm"] = []
    rows.update({n: [] for n in names})
    best = {"key": (False, -math.inf), "u": u0}
    steps = [0]
    bar = Progress(iterations, f"search ({method})", enabled=progress)
    step_fn = lbfgs_step(study.size) if method == "lbfgs" else None
    t0 = time.perf_counter()

    def evaluate(u):
        if time_budget_s is not None and time.perf_counter() - t0 > time_budget_s:
            raise _Spent
        value, grad, g, violation = ds.loss_and_grad(study, u)
        values = ds.to_values(study.variables, u)
        record = (0, len(rows["loss"]), steps[0], time.perf_counter() - t0, value, g, violation)
        for key, x in zip(rows, (*record, float(np.linalg.norm(grad))), strict=False):
            rows[key].append(x)
        for n, x in zip(names, values, strict=True):
            rows[n].append(float(x))
        key = (violation <= 1e-12, -value)
        if key > best["key"]:
            best.update(key=key, u=np.array(u, dtype=float))
        bar.update(steps[0], f"g = {g:.4g} W")
        return value, grad

    try:
        if method == "adam":
            _adam(evaluate, u0, iterations, learning_rate, steps)
        else:
            _lbfgs(step_fn, evaluate, u0, iterations, steps)
    except _Spent:
        pass
    bar.close()
    elapsed = time.perf_counter() - t0
    u = best["u"]
    value, g, violation = ds.loss(study, u)
    values = ds.to_values(study.variables, u)
    return Search(
        u=u,
        values=values,
        system=ds.system_at(study.base, study.variables, values),
        loss=float(value),
        g=float(g),
        violation=float(violation),
        feasible=bool(violation <= 1e-12),
        history={k: np.asarray(v) for k, v in rows.items()},
        iterations=steps[0],
        evaluations=len(rows["loss"]),
        elapsed_s=elapsed,
    )


def _adam(evaluate, u0, iterations, learning_rate, steps):
    import optax

    opt = optax.adam(learning_rate, b2=ADAM_B2)
    u = np.asarray(u0, dtype=float)
    state = opt.init(u)
    for _ in range(iterations):
        _, grad = evaluate(u)
        updates, state = opt.update(grad, state, u)
        u = np.asarray(optax.apply_updates(u, updates))
        steps[0] += 1


def _lbfgs(step_fn, evaluate, u0, iterations, steps):
    step, holder, opt = step_fn
    spent = []

    def host(u):
        if spent:
            return SPENT, np.zeros(u.size)
        try:
            return evaluate(u)
        except _Spent:
            spent.append(True)
            return SPENT, np.zeros(u.size)

    holder["fn"] = host
    u = jnp.asarray(u0, dtype=float)
    state = opt.init(u)
    while steps[0] < iterations and not spent:
        u_new, state = step(u, state)
        if np.array_equal(np.asarray(u_new), np.asarray(u)):
            state = opt.init(u)
        u = u_new
        steps[0] += 1
