"""A 31-parameter corrugation design study: the track and the powered wheelset of a metro line over a
traffic mix, on the worst growth, with a rail-deflection limit and a stability margin.

The base system is the `metro_cologne_egg` preset (Cologne Egg fasteners on a slab, a metro type A wheelset
with primary suspension and four wheelset-track modes, after Wang, Lei, Zhao & Xu 2020, "Rail corrugation
characteristics of Cologne Egg fastener section in small radius curve", Shock and Vibration), run with the
torsional wheelset (`model.wheel_rotation = "torsion"`: the wheel on an elastic axle to a finite drive
inertia), because a powered metro wheelset is where the axle torsion, its damping and the drive enter.

The 31 design variables ([`VARIABLES`][jaxcorr.design_study.VARIABLES]) are what a track and a vehicle
engineer choose, each with engineering bounds (inside the valid range the parameter declares):

- track (9): rail loss factor (rail dampers), pad stiffness, damping and loss factor, slab/sleeper mass,
  foundation stiffness, damping and loss factor, support spacing;
- wheelset (5): unsprung mass, wheel rotational inertia, rolling radius, primary stiffness and damping;
- wheelset modes (12): frequency, damping ratio and modal mass of each of the four modes (tuning and
  damping the wheel; each list entry is one variable);
- drive (3): axle torsional stiffness and damping, drive inertia;
- contact (2): tractive ratio (traction share of the axle) and friction coefficient (friction management).

Every one of them enters the objective (the tests check a nonzero gradient for each at the start). The
frame's sprung mass is not a variable: its effect on the growth at 25-700 Hz is nil (elasticity below 1e-7).

Operating conditions ([`conditions`][jaxcorr.design_study.conditions]): a traffic mix of 30, 40, 50, 60
and 70 km/h (weights 1, 2, 3, 2, 1 passages), ripple wavelengths 30-300 mm, the wheel above a support and
0.3 m from it (mid-bay at the nominal 0.6 m spacing; positions are in metres from a support, so they stay
valid over the spacing's bounds 0.5-0.7 m). The objective is the traffic-weighted worst growth g (W,
[`jaxcorr.objectives.worst_growth`][jaxcorr.objectives.worst_growth]), raised by the optimisers.

Coordinates. Each variable p_i in [lo_i, hi_i] is mapped from an unconstrained u_i by a logistic map:
log-logistic p = exp(log lo + (log hi - log lo) sigmoid(u)) when lo > 0 (every positive quantity: the
bounds of stiffnesses and masses span decades), and box-logistic p = lo + (hi - lo) sigmoid(u) when lo = 0
(the loss factors, which may vanish). So every u is inside the bounds, and the steps of an optimiser in u
are relative changes of p. The loss minimised is L(u) = -g(p(u)) / |g0| + `PENALTY` sum_k min(c_k, 0)^2
(g0: g at the start design), constraints c_k >= 0 feasible.
"""

import dataclasses
import functools
import math
from typing import Any

import jax
import jax.numpy as jnp
import numpy as np

from .objectives import Conditions, worst_growth, worst_growth_and_grad
from .optimisation import maximum_deflection, minimum_stability_margin, minimum_value
from .params import ParameterError, check_value, get, replace
from .presets import load_preset

PRESET = "metro_cologne_egg"
"""The base preset of the study."""
PENALTY = 100.0
"""Weight (-) of the squared constraint violations in the loss."""
DEFLECTION_LIMIT = 1.5e-3
"""The static rail deflection allowed under the wheel load (m; 1.25 mm at the start design)."""
START_MARGIN = 0.05
"""The start design is the preset's values moved to sigmoid(u) in [0.05, 0.95], off the map's flat ends."""


TRANSFORMS = ("log", "box")
"""The maps of a variable: log-logistic (`log`, lo > 0) and box-logistic (`box`)."""
STABILITY_SCALE = 10.0
"""Scale (1/s) of the stability-margin constraint: a margin 10 1/s short of the minimum counts as a violation 1."""


@dataclasses.dataclass(frozen=True)
class Variable:
    """One design variable: the parameter `path`, the entry `index` of a list-valued parameter (None for a
    scalar), bounds lo < hi in the parameter's SI unit `unit`, the map `transform` (`log`: log-logistic,
    needs lo > 0; `box`: box-logistic; None: log-logistic when lo > 0, else box-logistic)."""

    path: str
    index: int | None
    lo: float
    hi: float
    unit: str
    transform: str | None = None

    @property
    def name(self):
        """The path, with `[index]` for a list entry."""
        return self.path if self.index is None else f"{self.path}[{self.index}]"

    @property
    def log(self):
        """Whether the map is log-logistic (`transform` "log", or lo > 0 when it is None)."""
        return self.lo > 0 if self.transform is None else self.transform == "log"


def _v(path, lo, hi, unit, index=None):
    return Variable(path, index, float(lo), float(hi), unit)


# modal bounds do not overlap, so the four modes keep their order
_MODE_FREQUENCIES = ((110.0, 160.0), (160.0, 220.0), (280.0, 440.0), (450.0, 700.0))

VARIABLES = (
    _v("rail.loss_factor", 0.005, 0.1, "-"),
    _v("track.pad_stiffness", 5e6, 200e6, "N/m"),
    _v("track.pad_damping", 500.0, 50e3, "N s/m"),
    _v("track.pad_loss_factor", 0.0, 0.3, "-"),
    _v("track.sleeper_mass", 100.0, 1000.0, "kg"),
    _v("track.ballast_stiffness", 20e6, 500e6, "N/m"),
    _v("track.ballast_damping", 5e3, 200e3, "N s/m"),
    _v("track.ballast_loss_factor", 0.0, 0.5, "-"),
    _v("track.spacing", 0.5, 0.7, "m"),
    _v("wheel.mass", 500.0, 900.0, "kg"),
    _v("wheel.inertia", 30.0, 70.0, "kg m^2"),
    _v("wheel.radius", 0.38, 0.46, "m"),
    _v("wheel.suspension_stiffness", 0.5e6, 3e6, "N/m"),
    _v("wheel.suspension_damping", 500.0, 10e3, "N s/m"),
    *(_v("wheel.modal_frequencies_hz", lo, hi, "Hz", j) for j, (lo, hi) in enumerate(_MODE_FREQUENCIES)),
    *(_v("wheel.modal_damping", 0.002, 0.1, "-", j) for j in range(4)),
    *(_v("wheel.modal_masses", 200.0, 1500.0, "kg", j) for j in range(4)),
    _v("wheel.axle_torsional_stiffness", 2e6, 2e7, "N m/rad"),
    _v("wheel.axle_torsional_damping", 100.0, 5000.0, "N m s/rad"),
    _v("wheel.drive_inertia", 10.0, 200.0, "kg m^2"),
    _v("contact.tractive_ratio", 0.2, 0.4, "-"),
    _v("contact.friction", 0.3, 0.4, "-"),
)
"""The 31 design variables of the study, in order (the subsets of [`make_study`][jaxcorr.design_study.make_study]
take the first n): track, wheelset, wheelset modes, drive, contact, each with its bounds (SI)."""

TORSION = {
    "model.wheel_rotation": "torsion",
    "wheel.axle_torsional_stiffness": 5e6,  # N m/rad: first torsional mode ~70 Hz with the preset's inertia
    "wheel.axle_torsional_damping": 500.0,  # N m s/rad
    "wheel.drive_inertia": 50.0,  # kg m^2, motor and gear referred to the axle
}
"""The base's torsional wheelset (the preset's wheel is rigid): a metro wheelset's axle and motor."""


def conditions():
    """The study's operating conditions (a [`Conditions`][jaxcorr.objectives.Conditions]): speeds
    (5,) m/s = 30-70 km/h with weights (5,) passages, wavelengths (28,) 30-300 mm, positions (2,) 0 and
    0.3 m from a support."""
    return Conditions(
        speeds=np.array([30.0, 40.0, 50.0, 60.0, 70.0]) / 3.6,
        wavelengths=np.linspace(0.03, 0.30, 28),
        weights=np.array([1.0, 2.0, 3.0, 2.0, 1.0]),
        positions=np.array([0.0, 0.3]),
    )


@dataclasses.dataclass(frozen=True)
class Study:
    """A design study: `base` System, `conditions`, `variables` (a tuple of
    [`Variable`][jaxcorr.design_study.Variable], n of them), `constraints` (callables c(system) -> scalar,
    feasible when >= 0), `u0` (n,) the start in transformed coordinates, `scale` |g0| (W),
    `penalty_and_grad` the compiled (sum of squared violations, its gradient System), `constraint_names`
    one name per constraint (`deflection`, `stability_margin`, `traction`). Not a pytree:
    a fixed configuration; the functions below take the coordinates u (n,) as the argument."""

    base: Any
    conditions: Any
    variables: tuple
    constraints: tuple
    u0: Any
    scale: float
    penalty_and_grad: Any = dataclasses.field(repr=False, compare=False)
    constraint_names: tuple = ()

    @property
    def size(self):
        """n, the number of design variables."""
        return len(self.variables)


def check_variables(base, variables):
    """ParameterError naming the variable for an index that does not fit its parameter's value, bounds not
    0 <= lo < hi < inf or outside the parameter's valid range, an unknown transform, the log map with
    lo <= 0, or a variable given twice."""
    for v in variables:
        value = get(base, v.path)
        if (v.index is None) != (np.ndim(value) == 0):
            raise ParameterError(f"{v.name}: index {v.index} does not match the value {value!r}")
        if v.index is not None and not 0 <= v.index < len(value):
            raise ParameterError(f"{v.name}: index {v.index} outside 0..{len(value) - 1}")
        if not (0 <= v.lo < v.hi and math.isfinite(v.hi)):
            raise ParameterError(f"bounds of {v.name}: need 0 <= LO < HI < inf, got {v.lo:g}:{v.hi:g}")
        if v.transform not in (None, *TRANSFORMS):
            raise ParameterError(f"{v.name}: transform {v.transform!r} is not one of {', '.join(TRANSFORMS)}")
        if v.log and not v.lo > 0:
            raise ParameterError(f"{v.name}: the log transform needs LO > 0, got LO = {v.lo:g}")
        check_value(v.path, v.lo)
        check_value(v.path, v.hi)
    names = [v.name for v in variables]
    if len(set(names)) != len(names):
        raise ParameterError(f"design variables repeat: {names}")


def make_study(n=None, stability_speeds=None):
    """The study of this module with its first `n` variables (all 31 for None; the others stay at the
    start design): base system, conditions, the deflection limit
    ([`maximum_deflection`][jaxcorr.optimisation.maximum_deflection], `DEFLECTION_LIMIT` m) and, with
    `stability_speeds` (m/s), a zero stability margin of the wheel's rotational loop at those speeds
    ([`minimum_stability_margin`][jaxcorr.optimisation.minimum_stability_margin], 1/s)."""
    if n is not None and not (isinstance(n, int) and 1 <= n <= len(VARIABLES)):
        raise ValueError(f"n = {n!r} must be an integer in [1, {len(VARIABLES)}]")
    variables = VARIABLES if n is None else VARIABLES[:n]
    base = replace(load_preset(PRESET), TORSION)
    return build_study(base, variables, conditions(), stability_speeds=stability_speeds)


def build_study(
    base,
    variables,
    conditions,
    deflection_limit=DEFLECTION_LIMIT,
    stability_speeds=None,
    stability_minimum=0.0,
    min_tractive_ratio=None,
):
    """A study of any `variables` (a sequence of [`Variable`][jaxcorr.design_study.Variable]) of the System
    `base` over `conditions` (a [`Conditions`][jaxcorr.objectives.Conditions]), with the optional
    constraints: the static rail deflection under the wheel load at most `deflection_limit` (m; None: no
    limit), the stability margin of the wheel's rotational loop at least `stability_minimum` (1/s) at
    every speed of `stability_speeds` (m/s; None: no stability constraint), the tractive ratio (the
    traction share of the axle, -) at least `min_tractive_ratio` (None: none). The start design is the
    base's values moved into the bounds (`START_MARGIN`)."""
    variables = tuple(variables)
    if not variables:
        raise ParameterError("a design study needs at least one variable")
    check_variables(base, variables)
    if deflection_limit is not None and not (math.isfinite(deflection_limit) and deflection_limit > 0):
        raise ParameterError(f"deflection_limit = {deflection_limit!r} must be > 0 and finite (m)")
    if not math.isfinite(stability_minimum):
        raise ParameterError(f"stability_minimum = {stability_minimum!r} must be finite (1/s)")
    if min_tractive_ratio is not None:
        check_value("contact.tractive_ratio", min_tractive_ratio)
    speeds = None if stability_speeds is None else tuple(float(v) for v in np.atleast_1d(stability_speeds))
    limits = (
        None if deflection_limit is None else float(deflection_limit),
        speeds,
        float(stability_minimum),
        None if min_tractive_ratio is None else float(min_tractive_ratio),
    )
    names, constraints, penalty = _constraints(*limits)
    start = [_clip_value(v, _entry(base, v)) for v in variables]
    u0 = to_u(variables, np.array(start))
    base = system_at(base, variables, to_values(variables, u0))
    scale = abs(float(worst_growth(base, conditions)))
    return Study(base, conditions, variables, constraints, u0, max(scale, 1e-30), penalty, names)


def _entry(system, v):
    value = get(system, v.path)
    return float(value if v.index is None else value[v.index])


def _clip_value(v, value):
    """The value moved into the bounds, then to sigmoid(u) in [START_MARGIN, 1 - START_MARGIN]."""
    s = _unit(v, min(max(value, v.lo), v.hi))
    s = min(max(s, START_MARGIN), 1 - START_MARGIN)
    return _from_unit(v, s)


def _unit(v, value):
    """sigmoid(u) of a value: its position in the bounds (log or linear), in [0, 1]."""
    if v.log:
        return (math.log(value) - math.log(v.lo)) / (math.log(v.hi) - math.log(v.lo))
    return (value - v.lo) / (v.hi - v.lo)


def _from_unit(v, s):
    if v.log:
        return math.exp(math.log(v.lo) + (math.log(v.hi) - math.log(v.lo)) * s)
    return v.lo + (v.hi - v.lo) * s


def to_values(variables, u):
    """Physical values p (n,) (SI, each in its unit) of the coordinates u (n,)."""
    u = np.asarray(u, dtype=float)
    s = 1.0 / (1.0 + np.exp(-u))
    return np.array([_from_unit(v, si) for v, si in zip(variables, s, strict=True)])


def value_slopes(variables, u):
    """dp_i/du_i (n,) of the map (SI unit of p_i per unit u)."""
    u = np.asarray(u, dtype=float)
    s = 1.0 / (1.0 + np.exp(-u))
    p = to_values(variables, u)
    out = []
    for v, si, pi in zip(variables, s, p, strict=True):
        span = (math.log(v.hi) - math.log(v.lo)) * pi if v.log else v.hi - v.lo
        out.append(span * si * (1 - si))
    return np.array(out)


def to_u(variables, values):
    """Coordinates u (n,) of values p (n,) strictly inside the bounds (sigmoid clipped to [1e-9, 1 - 1e-9]);
    ValueError naming the variable for a value outside its bounds."""
    values = np.asarray(values, dtype=float)
    u = []
    for v, p in zip(variables, values, strict=True):
        if not (v.lo <= p <= v.hi):
            raise ValueError(f"{v.name} = {p:g} ({v.unit}) is outside its bounds [{v.lo:g}, {v.hi:g}]")
        s = min(max(_unit(v, p) if p > 0 or not v.log else 0.0, 1e-9), 1 - 1e-9)
        u.append(math.log(s / (1 - s)))
    return np.array(u)


def system_at(base, variables, values):
    """`base` with the values p (n,) of `variables` applied (Python floats: the compiled objective
    programs are reused, not traced again)."""
    updates = {}
    for v, p in zip(variables, values, strict=True):
        if v.index is None:
            updates[v.path] = float(p)
        else:
            entries = list(updates.get(v.path, get(base, v.path)))
            entries[v.index] = float(p)
            updates[v.path] = tuple(float(x) for x in entries)
    return replace(base, updates)


@functools.cache
def _constraints(deflection_limit, stability_speeds, stability_minimum, min_tractive_ratio):
    """(names, constraints, compiled value and gradient of their penalty): one program per set of limits,
    shared by the studies of every size."""
    named = []
    if deflection_limit is not None:
        named.append(("deflection", maximum_deflection(deflection_limit)))
    if stability_speeds is not None:
        margin = minimum_stability_margin(stability_speeds, stability_minimum, scale=STABILITY_SCALE)
        named.append(("stability_margin", margin))
    if min_tractive_ratio is not None:
        named.append(("traction", minimum_value("contact.tractive_ratio", min_tractive_ratio)))
    constraints = tuple(c for _, c in named)

    def pen(system):
        return sum((jnp.minimum(c(system), 0.0) ** 2 for c in constraints), jnp.asarray(0.0))

    return tuple(n for n, _ in named), constraints, jax.jit(jax.value_and_grad(pen))


def _from_system(variables, tree):
    return np.array([_entry(tree, v) for v in variables])


def loss(study, u):
    """(L, g, violation) at u (n,): the loss L (-) of the module docstring, g (W) and the sum of squared
    constraint violations (-)."""
    system = system_at(study.base, study.variables, to_values(study.variables, u))
    g = float(worst_growth(system, study.conditions))
    violation = float(study.penalty_and_grad(system)[0])
    return -g / study.scale + PENALTY * violation, g, violation


def loss_and_grad(study, u):
    """(L, dL/du (n,), g (W), violation) at u (n,) from the exact gradient: the envelope-theorem gradient
    of the worst growth ([`worst_growth_and_grad`][jaxcorr.objectives.worst_growth_and_grad]) and the
    constraints' reverse-mode gradient, chained through the map."""
    values = to_values(study.variables, u)
    system = system_at(study.base, study.variables, values)
    g, dg = worst_growth_and_grad(system, study.conditions)
    violation, dv = study.penalty_and_grad(system)
    g, violation = float(g), float(violation)
    dp = -_from_system(study.variables, dg) / study.scale + PENALTY * _from_system(study.variables, dv)
    return -g / study.scale + PENALTY * violation, dp * value_slopes(study.variables, u), g, violation


def fd_loss_and_grad(study, u, step=1e-4):
    """(L, dL/du (n,), g (W), violation) at u (n,) with central finite differences in u (2n + 1 loss
    evaluations; `step` in u, a relative change ~step of p)."""
    u = np.asarray(u, dtype=float)
    value, g, violation = loss(study, u)
    grad = np.empty(u.size)
    for i in range(u.size):
        e = np.zeros(u.size)
        e[i] = step
        grad[i] = (loss(study, u + e)[0] - loss(study, u - e)[0]) / (2 * step)
    return value, grad, g, violation


def variables_table(study, u=None):
    """Rows (name, unit, lo, hi, map, value at u (the start if None)) of the study's variables."""
    values = to_values(study.variables, study.u0 if u is None else u)
    return [
        (v.name, v.unit, v.lo, v.hi, "log-logistic" if v.log else "box-logistic", float(p))
        for v, p in zip(study.variables, values, strict=True)
    ]


def bound_positions(variables, values):
    """Positions (..., n) of values p (..., n) in their bounds along their maps: 0 at lo, 1 at hi (log
    or linear in p); sigmoid(u) of the coordinates."""
    values = np.asarray(values, dtype=float)
    out = np.empty_like(values)
    for j, v in enumerate(variables):
        p = values[..., j]
        if v.log:
            out[..., j] = (np.log(p) - math.log(v.lo)) / (math.log(v.hi) - math.log(v.lo))
        else:
            out[..., j] = (p - v.lo) / (v.hi - v.lo)
    return out


def bound_hits(study, u, tol=1e-3):
    """Which bound each variable sits on at u (n,): "lower" or "upper" within `tol` of the span of its map
    (sigmoid(u) below tol or above 1 - tol), else "" (a list of n strings)."""
    s = 1.0 / (1.0 + np.exp(-np.asarray(u, dtype=float)))
    return ["lower" if si < tol else "upper" if si > 1 - tol else "" for si in s]


def constraint_values(study, u):
    """{name: c} of the study's constraints at u (n,): c >= 0 feasible, c < 0 violated (scaled, -)."""
    system = system_at(study.base, study.variables, to_values(study.variables, u))
    return {n: float(c(system)) for n, c in zip(study.constraint_names, study.constraints, strict=True)}


def elasticities(study, u):
    """(g, dg/dp, elasticity) of the worst growth at u (n,): g (W), its exact gradient (n,) in W per the SI
    unit of each variable, and the elasticities (p_i/g) dg/dp_i (n,; -): the relative change of g per
    relative change of p_i (positive: raising p_i makes g more negative, faster growth)."""
    values = to_values(study.variables, u)
    g, dg = worst_growth_and_grad(system_at(study.base, study.variables, values), study.conditions)
    g = float(g)
    grad = _from_system(study.variables, dg)
    return g, grad, values * grad / g
