"""Design optimisation with optax: raise the worst growth g (make Re(W1) less negative) over chosen
parameters within bounds, with constraints, several starts, a convergence history and a stopping rule.

Bounded parameters are reparametrised smoothly, p = lo + (hi - lo) sigmoid(u) (or the same in log p when the
bounds span a decade or more, lo > 0), so every u is feasible and Adam works on an unconstrained u. The loss
is -g / |g0| (g0: g of the starting system) plus quadratic penalties for violated constraints c(system) >= 0
(parameter values, the rail deflection, the stability margin of the wheel's rotational loop); g is
[`jaxcorr.objectives.worst_growth`][jaxcorr.objectives.worst_growth] (exact minimum, envelope-theorem
gradient) or, with a temperature,
[`jaxcorr.objectives.soft_worst_growth`][jaxcorr.objectives.soft_worst_growth]. Stopping rule: a start ends
when its best loss has not improved by more than `tol` for `patience` iterations (converged) or after
`max_iter` iterations.
"""

import dataclasses
import math
from typing import Any

import jax
import jax.numpy as jnp
import numpy as np
import optax

from . import stability
from ._checks import check_count, check_nonnegative, check_positive
from ._worst import locate, weighted_re_w1
from .objectives import check_conditions, soft_worst_growth, systems_at_positions, worst_growth
from .params import ParameterError, check_value, get, replace
from .progress import Progress
from .receptances import receptance
from .sensitivities import numeric_paths

STATIC_HZ = 0.1  # frequency (Hz) at which the receptance is taken as the static compliance
# Adam's second-moment decay: the gradient in u shrinks as the sigmoid saturates next to a bound (where
# optima often lie); a short memory keeps the steps ~learning_rate there (0.999 stalls ~5 % short)
ADAM_B2 = 0.9


@dataclasses.dataclass(frozen=True)
class Bound:
    """Bounds of one varied parameter: lo < hi (SI); log: reparametrise log p (set when lo > 0 and
    hi / lo >= 10 unless given)."""

    lo: float
    hi: float
    log: bool

    def to_value(self, u):
        s = jax.nn.sigmoid(u)
        if self.log:
            return jnp.exp(math.log(self.lo) + (math.log(self.hi) - math.log(self.lo)) * s)
        return self.lo + (self.hi - self.lo) * s

    def to_u(self, value):
        """Inverse of `to_value` for a value strictly inside the bounds (clipped 1e-6 inside)."""
        lo, hi = (math.log(self.lo), math.log(self.hi)) if self.log else (self.lo, self.hi)
        x = math.log(value) if self.log else value
        s = min(max((x - lo) / (hi - lo), 1e-6), 1 - 1e-6)
        return math.log(s / (1 - s))


def make_bounds(system, vary):
    """{path: (lo, hi)} -> {path: Bound}, checked: numeric parameter of `system`, lo < hi, both valid."""
    numeric, _ = numeric_paths(system)
    bounds = {}
    for path, (lo, hi) in vary.items():
        get(system, path)  # unknown paths raise ParameterError with close names
        if path not in numeric:
            raise ParameterError(
                f"{path} cannot be varied: it is not a finite scalar parameter "
                f"(variable: {', '.join(numeric)})"
            )
        lo, hi = float(lo), float(hi)
        if not (lo < hi):
            raise ParameterError(f"bounds of {path}: need LO < HI, got {lo:g}:{hi:g}")
        check_value(path, lo)
        check_value(path, hi)
        bounds[path] = Bound(lo, hi, log=bool(lo > 0 and hi / lo >= 10))
    if not bounds:
        raise ParameterError("nothing to vary: give at least one PATH=LO:HI")
    return bounds


def minimum_value(path, value):
    """Constraint get(system, path) >= value, as c(system) = (p - value) / max(|value|, 1e-12)."""
    scale = max(abs(value), 1e-12)
    return lambda s: (get(s, path) - value) / scale


def maximum_value(path, value):
    """Constraint get(system, path) <= value."""
    scale = max(abs(value), 1e-12)
    return lambda s: (value - get(s, path)) / scale


def rail_deflection(system):
    """Quasi-static rail deflection under the wheel load, P0 |H(2 pi 0.1 Hz)| (m): softer pads lower the
    growth of some tracks but raise this, which track standards limit."""
    return system.contact.normal_load * jnp.abs(receptance(system.track, 2 * jnp.pi * STATIC_HZ))


def maximum_deflection(limit):
    """Constraint rail_deflection(system) <= limit (m)."""
    return lambda s: (limit - rail_deflection(s)) / limit


def minimum_stability_margin(speeds, minimum=0.0, scale=1.0):
    """Constraint: the stability margin of the wheel's rotational loop
    ([`jaxcorr.stability.margin`][jaxcorr.stability.margin], 1/s, the decay rate of its least-stable root) is
    at least `minimum` at every speed of `speeds` (m/s), as c(system) = (min_V margin - minimum) / scale,
    scale in 1/s. An optimisation of pad stiffness, inertia or traction with it cannot drift into a
    self-excited design."""
    speeds = jnp.atleast_1d(jnp.asarray(speeds, dtype=float))
    if speeds.ndim != 1 or not bool(jnp.all(speeds > 0)):
        raise ParameterError(f"speeds = {np.asarray(speeds)} must be values > 0 (m/s)")
    if not scale > 0:
        raise ParameterError(f"scale = {scale} must be > 0 (1/s)")

    def c(system):
        margins = jnp.stack([stability.margin(system, v) for v in speeds])
        return (jnp.min(margins) - minimum) / scale

    return c


@dataclasses.dataclass(frozen=True)
class Result:
    """Outcome of [`optimise`][jaxcorr.optimisation.optimise]. system: the best design (feasible if any start
    found one); value: its g (W, exact worst growth, over `others` too); initial_value: g of the starting
    system(s) (W); parameters {path: value}; history: {column: array} over all iterations (start, iteration,
    loss, worst_growth_w (g at that iterate; soft value when a temperature is used), violation, grad_norm, one
    column per varied path); converged: per start, whether the stopping rule ended it; iterations: per start;
    feasible: whether the best design satisfies every constraint (to 1e-6). Not a pytree: the record of a
    host-side optimisation loop (Python floats, lists and a dict of NumPy columns), nothing to trace or
    differentiate."""

    system: Any
    value: float
    initial_value: float
    parameters: dict
    history: dict
    converged: list
    iterations: list
    feasible: bool


def _apply(system, bounds, u):
    return replace(system, {p: b.to_value(u[i]) for i, (p, b) in enumerate(bounds.items())})


def optimise(
    system,
    conditions,
    vary,
    constraints=(),
    starts=1,
    seed=0,
    learning_rate=0.1,
    max_iter=200,
    tol=1e-4,
    patience=15,
    penalty=100.0,
    temperature=None,
    others=(),
    progress=True,
):
    """Raise the worst growth g (W) of `system` over `conditions` by varying `vary` = {path: (lo, hi)}
    (bounds in the parameter's SI unit).

    constraints: callables c(system) -> scalar, feasible when >= 0
    ([`minimum_value`][jaxcorr.optimisation.minimum_value],
    [`maximum_value`][jaxcorr.optimisation.maximum_value],
    [`maximum_deflection`][jaxcorr.optimisation.maximum_deflection]); penalty: weight of sum(min(c, 0)^2) in
    the loss. starts: number of starts, the first from the system's own values (clipped into the bounds), the
    others uniform in u in [-2.5, 2.5] (seeded by `seed`). learning_rate: Adam step in u. temperature: None
    for the exact objective, else the soft-minimum temperature (W). others: further Systems (e.g. other
    presets: another track or vehicle) that receive the same varied values; g is then the worst over all of
    them, and constraints apply to each. Every other parameter stays fixed. Returns a
    [`Result`][jaxcorr.optimisation.Result] (its `system` is `system` with the best values).

    Example:

    ```python
    import numpy as np
    import jaxcorr as jc

    system = jc.load_preset("afferrante2009")
    conditions = jc.Conditions(np.array([30.0]), np.linspace(0.03, 0.12, 31))
    vary = {"wheel.suspension_stiffness": (1e5, 1e7)}  # N/m, the bounds
    r = jc.optimise(system, conditions, vary, max_iter=10, progress=False)
    print(r.system.wheel.suspension_stiffness)  # N/m, the best value found
    ```
    """
    check_conditions(conditions)
    check_count("starts", starts)
    check_count("max_iter", max_iter)
    check_count("patience", patience)
    check_positive("learning_rate", learning_rate, "-")
    check_nonnegative("tol", tol, "-")
    check_nonnegative("penalty", penalty, "-")
    if temperature is not None:
        check_positive("temperature", temperature, "W")
    family = [system, *others]
    bounds = make_bounds(system, vary)
    for other in others:
        make_bounds(other, vary)
    paths = list(bounds)
    g0 = min(float(worst_growth(s, conditions)) for s in family)
    scale = max(abs(g0), 1e-30)

    speeds, wavelengths = jnp.asarray(conditions.speeds), jnp.asarray(conditions.wavelengths)
    coeffs = conditions.speed_coefficients()
    coeffs = None if coeffs is None else jnp.asarray(coeffs)

    def loss_fn(u, located):
        members = [_apply(m, bounds, u) for m in family]
        if temperature is None:
            # the worst points are located outside (parameters fixed) and passed in: envelope theorem
            g = jnp.min(
                jnp.stack(
                    [
                        weighted_re_w1(sp, speeds, c, lam)
                        for m, found in zip(members, located, strict=False)
                        for sp, (c, lam) in zip(systems_at_positions(m, conditions), found, strict=False)
                    ]
                )
            )
        else:
            g = jnp.min(jnp.stack([soft_worst_growth(m, conditions, temperature) for m in members]))
        cs = [c(m) for m in members for c in constraints]
        violation = sum((jnp.minimum(c, 0.0) ** 2 for c in cs), jnp.asarray(0.0))
        return -g / scale + penalty * violation, (g, violation)

    compiled = jax.jit(jax.value_and_grad(loss_fn, has_aux=True))

    def value_and_grad(u):
        located = []
        if temperature is None:
            # Python floats keep the leaves weakly typed, as in the system: no new compilation of locate
            values = {p: float(b.to_value(u[i])) for i, (p, b) in enumerate(bounds.items())}
            located = [
                [
                    tuple(locate(sp, speeds, coeffs, wavelengths)[:2])
                    for sp in systems_at_positions(replace(m, values), conditions)
                ]
                for m in family
            ]
        return compiled(u, located)

    optimiser = optax.adam(learning_rate, b2=ADAM_B2)
    rng = np.random.default_rng(seed)
    u_starts = [np.array([b.to_u(min(max(float(get(system, p)), b.lo), b.hi)) for p, b in bounds.items()])]
    u_starts += [rng.uniform(-2.5, 2.5, len(paths)) for _ in range(starts - 1)]

    rows = {k: [] for k in ("start", "iteration", "loss", "worst_growth_w", "violation", "grad_norm")}
    rows.update({p: [] for p in paths})
    converged, iterations = [], []
    best = (math.inf, None, False)  # (loss, u, feasible)
    bar = Progress(starts * max_iter, "optimise", enabled=progress)
    for j, u0 in enumerate(u_starts):
        u = jnp.asarray(u0, dtype=float)
        state = optimiser.init(u)
        start_best, stale, done = math.inf, 0, False
        for it in range(max_iter):
            (loss, (g, violation)), grad = value_and_grad(u)
            loss, g, violation = float(loss), float(g), float(violation)
            values = [float(b.to_value(u[i])) for i, b in enumerate(bounds.values())]
            for key, v in zip(
                ("start", "iteration", "loss", "worst_growth_w", "violation", "grad_norm"),
                (j, it, loss, g, violation, float(jnp.linalg.norm(grad))),
                strict=False,
            ):
                rows[key].append(v)
            for p, v in zip(paths, values, strict=False):
                rows[p].append(v)
            feasible = violation <= 1e-12
            if (feasible, -loss) > (best[2], -best[0]):
                best = (loss, np.asarray(u), feasible)
            if loss < start_best - tol:
                start_best, stale = loss, 0
            else:
                stale += 1
            bar.update(j * max_iter + it + 1, f"start {j + 1}/{starts} g = {g:.4g} W")
            if stale >= patience:
                done = True
                break
            updates, state = optimiser.update(grad, state, u)
            u = optax.apply_updates(u, updates)
        converged.append(done)
        iterations.append(it + 1)
    bar.close()
    best_system = _apply(system, bounds, jnp.asarray(best[1]))
    best_system = replace(system, {p: float(get(best_system, p)) for p in paths})
    best_value = min(
        float(worst_growth(replace(m, {p: float(get(best_system, p)) for p in paths}), conditions))
        for m in family
    )
    return Result(
        system=best_system,
        value=best_value,
        initial_value=g0,
        parameters={p: float(get(best_system, p)) for p in paths},
        history={k: np.asarray(v) for k, v in rows.items()},
        converged=converged,
        iterations=iterations,
        feasible=bool(best[2]),
    )
