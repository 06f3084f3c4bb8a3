"""Sensitivity of the worst growth g and of its wavelength `λ*` to every numeric parameter of a
System: gradients (one reverse pass each, envelope / implicit-function theorems,
[`objectives`][jaxcorr.objectives]), elasticities d ln|g| / d ln p = (p / g) dg/dp, and central finite
differences beside them as a check.
"""

import dataclasses
from typing import Any

import jax
import numpy as np

from .objectives import check_conditions, locate, worst_growth, worst_growth_and_grad, worst_wavelength
from .params import ParameterError, check_value, get, parameter_paths, replace

FD_STEP = 1e-4  # relative step of the finite-difference column (absolute 1e-6 SI for zero values)


@dataclasses.dataclass(frozen=True)
class Sensitivity:
    """One row per parameter, ranked by |elasticity of g| (largest first). Arrays (n_params,):
    paths (dotted, public spelling), values (SI), gradient dg/dp (W per unit of p), fd_gradient (central
    finite difference), elasticity (p/g) dg/dp (-), lambda_gradient `dλ*/dp` (m per unit),
    fd_lambda_gradient, lambda_elasticity `(p/λ*) dλ*/dp` (-); worst (W) and wavelength (m):
    g and `λ*` of the system; skipped: {path: reason} for parameters not differentiated. Not a
    pytree: a host-side table (strings and NumPy columns, ranked), the end product of a gradient
    computation rather than something to trace."""

    paths: Any
    values: Any
    gradient: Any
    fd_gradient: Any
    elasticity: Any
    lambda_gradient: Any
    fd_lambda_gradient: Any
    lambda_elasticity: Any
    worst: float
    wavelength: float
    skipped: dict


def _dynamic_paths(system):
    """Public dotted paths of the pytree's dynamic leaves (static model choices are not leaves)."""
    paths = set()
    for keys, _ in jax.tree_util.tree_flatten_with_path(system)[0]:
        names = [k.name for k in keys if isinstance(k, jax.tree_util.GetAttrKey)]
        paths.add(".".join(names))
    return {p if not p.startswith("track.rail.") else p[len("track.") :] for p in paths}


def numeric_paths(system):
    """Dotted paths of the scalar, finite, numeric parameters (the ones a gradient is taken for), and
    {path: reason} for the others (tuples such as wheel modes, infinite values, measured tables)."""
    paths, skipped = [], {}
    dynamic = _dynamic_paths(system)
    for path in parameter_paths(system, include_static=False):
        if path not in dynamic:
            continue
        value = get(system, path)
        arr = np.asarray(value)
        if arr.ndim != 0 or not np.issubdtype(arr.dtype, np.number) or isinstance(value, bool):
            if arr.size:
                skipped[path] = "not a scalar"
            continue
        if not np.isfinite(arr):
            skipped[path] = f"value {float(arr)} (the gradient there is a limit, not a slope)"
            continue
        paths.append(path)
    return paths, skipped


def _step(path, value):
    """A central step inside the valid range, or a one-sided one at its edge; (h_plus, h_minus)."""
    h = FD_STEP * abs(value) if value != 0 else 1e-6
    up, down = h, h
    for sign in (1, -1):
        try:
            check_value(path, value + sign * h)
        except ParameterError:
            if sign > 0:
                up = 0.0
            else:
                down = 0.0
    return up, down


def finite_difference(fun, system, path, value):
    """(f(p + h) - f(p - h')) / (h + h') at `path`, steps from `_step`."""
    value = float(value)  # a Python float keeps the leaf weakly typed: no recompilation per path
    up, down = _step(path, value)
    f_up = float(fun(replace(system, {path: value + up})))
    f_down = float(fun(replace(system, {path: value - down})))
    return (f_up - f_down) / (up + down)


def sensitivity(system, conditions, finite_differences=True, progress=None):
    """Gradient, finite difference and elasticity of the worst growth g (W) and of `λ*` (m) for every
    numeric parameter of `system` (SI units) over `conditions`
    ([`jaxcorr.objectives.Conditions`][jaxcorr.objectives.Conditions]). progress: optional callable(i, n) for
    the finite-difference loop. Returns a [`Sensitivity`][jaxcorr.sensitivities.Sensitivity].

    Example:

    ```python
    import numpy as np
    import jaxcorr as jc

    system = jc.load_preset("afferrante2009")
    conditions = jc.Conditions(np.array([30.0]), np.linspace(0.03, 0.12, 31))
    s = jc.sensitivity(system, conditions, finite_differences=False)
    print(s.paths[:3], s.elasticity[:3])  # the three most influential parameters, (p/g) dg/dp (-)
    ```
    """
    check_conditions(conditions)
    paths, skipped = numeric_paths(system)

    def g_fun(s):
        return worst_growth(s, conditions)

    def l_fun(s):
        # the refined minimiser itself: an independent check of the implicit-function gradient
        return locate(s, conditions).wavelength

    g, d_g = worst_growth_and_grad(system, conditions)
    d_l = jax.grad(lambda s: worst_wavelength(s, conditions))(system)
    g, lam = float(g), float(l_fun(system))
    values = np.array([float(get(system, p)) for p in paths])
    grad = np.array([float(get(d_g, p)) for p in paths])
    lgrad = np.array([float(get(d_l, p)) for p in paths])
    fd = np.full(len(paths), np.nan)
    lfd = np.full(len(paths), np.nan)
    if finite_differences:
        for i, (p, v) in enumerate(zip(paths, values, strict=False)):
            fd[i] = finite_difference(g_fun, system, p, v)
            lfd[i] = finite_difference(l_fun, system, p, v)
            if progress is not None:
                progress(i + 1, len(paths))
    elasticity = values * grad / g if g != 0 else np.full(len(paths), np.nan)
    lam_el = values * lgrad / lam
    order = np.argsort(-np.abs(elasticity), kind="stable")
    return Sensitivity(
        paths=[paths[i] for i in order],
        values=values[order],
        gradient=grad[order],
        fd_gradient=fd[order],
        elasticity=elasticity[order],
        lambda_gradient=lgrad[order],
        fd_lambda_gradient=lfd[order],
        lambda_elasticity=lam_el[order],
        worst=g,
        wavelength=lam,
        skipped=skipped,
    )
