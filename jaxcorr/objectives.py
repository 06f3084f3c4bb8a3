"""Design objectives: the worst corrugation growth over a set of operating conditions, as an exact
minimum with envelope-theorem gradients and as a smooth soft-minimum.

The operating conditions ([`Conditions`][jaxcorr.objectives.Conditions]) are a list of speeds, optionally with
traffic weights, a band of ripple wavelengths, and optionally several track positions (discrete tracks: above
a sleeper, mid-span, ...). Two aggregations:

- no weights: g = min over speeds, wavelengths (and positions) of Re(W1), the most unstable operating
  point (what [`jaxcorr.worst_re_w1`][jaxcorr.growth.worst_re_w1] returns for one position);
- weights w_s (passages at speed V_s): a corrugation is a fixed wavelength on the rail, crossed by every
  train, so the objective is the most unstable rail wavelength of the traffic mix, g = min over lambda of
  sum_s c_s Re(W1(V_s, lambda)), c_s = (w_s / V_s) / sum_r (w_r / V_r). The depth worn per passage is
  proportional to Re(W1)/V (the frictional-energy wear law, [`jaxcorr.wear`][jaxcorr.wear]), hence the 1/V;
  the normalisation makes one speed give its own Re(W1).

Gradients (the worst-point engine, `jaxcorr._worst`). The minimiser `λ*` (refined below the grid spacing by a
parabola and Newton steps) and the worst speed are located with the parameters held fixed; by the envelope
theorem dg/dtheta = partial f/partial theta at the minimiser, so the gradient costs a handful of points, not a
differentiated map, in forward and reverse mode. [`worst_wavelength`][jaxcorr.objectives.worst_wavelength]
carries the implicit-function derivative `dλ*/dθ = -f_λθ / f_λλ`. Each function is a thin check around
compiled programs that take the System pytree and arrays as arguments: a call with new values, or its
gradient, does not trace the engine again.

All values in W (Re(W1) for the system's ripple amplitude); negative means growth.
"""

import dataclasses
from typing import Any, NamedTuple

import jax
import jax.numpy as jnp
import numpy as np

from ._checks import check_grid, grid_frequencies
from ._worst import contract, grid, located_value, worst_minimiser, worst_value, worst_value_and_grad
from ._worst import locate as locate_point
from .coupling import check_wavelengths
from .params import DiscreteTrack
from .receptances import check_frequencies


@dataclasses.dataclass(frozen=True)
class Conditions:
    """Operating conditions of an objective.

    speeds (n_s,) m/s; wavelengths (n_l,) m, strictly increasing, the band searched (refined between grid
    points); weights (n_s,) passages per speed or None (worst case over speeds); positions: track
    positions (m from a sleeper, discrete tracks only) over which the worst is taken, or None (the
    system's own position). Not a pytree: a fixed configuration of host NumPy arrays, checked once at
    construction; the objectives take the System as the differentiated argument.
    """

    speeds: Any
    wavelengths: Any
    weights: Any = None
    positions: Any = None

    def __post_init__(self):
        speeds = np.atleast_1d(np.asarray(self.speeds, dtype=float))
        wavelengths = np.asarray(self.wavelengths, dtype=float)
        check_grid(speeds, wavelengths)
        object.__setattr__(self, "speeds", speeds)
        object.__setattr__(self, "wavelengths", wavelengths)
        if self.weights is not None:
            w = np.atleast_1d(np.asarray(self.weights, dtype=float))
            if w.shape != speeds.shape or not np.all(np.isfinite(w)) or np.any(w < 0) or w.sum() <= 0:
                raise ValueError(
                    f"weights must be {speeds.size} finite values >= 0 with a positive sum "
                    f"(one per speed), got {w.tolist()}"
                )
            object.__setattr__(self, "weights", w)
        if self.positions is not None:
            p = np.atleast_1d(np.asarray(self.positions, dtype=float))
            if p.ndim != 1 or not np.all(np.isfinite(p)) or np.any(p < 0):
                raise ValueError(f"positions must be finite values >= 0 (m), got {p.tolist()}")
            object.__setattr__(self, "positions", p)

    def speed_coefficients(self):
        """c_s (n_s,): traffic coefficients of the weighted objective (sum 1), or None."""
        if self.weights is None:
            return None
        c = self.weights / self.speeds
        return c / c.sum()


class Worst(NamedTuple):
    """Where the objective is attained: value g (W), `λ*` (m), index of the worst speed (-1 for a
    traffic-weighted objective), index of the worst position (0 without positions)."""

    value: Any
    wavelength: Any
    speed_index: Any
    position_index: Any


def systems_at_positions(system, conditions):
    """The system at each of `conditions.positions` (a list; `[system]` without positions)."""
    if conditions.positions is None:
        return [system]
    if not isinstance(system.track, DiscreteTrack):
        raise ValueError(
            "conditions.positions needs a discrete track (track.position); "
            f"this system's track is {type(system.track).__name__}"
        )
    spacing = system.track.spacing
    if not isinstance(spacing, jax.core.Tracer) and np.any(conditions.positions >= float(spacing)):
        raise ValueError(
            f"positions {conditions.positions.tolist()} must lie in [0, track.spacing = {float(spacing):g}) m"
        )
    return [
        dataclasses.replace(system, track=dataclasses.replace(system.track, position=float(p)))
        for p in conditions.positions
    ]


def _check(system, conditions):
    check_frequencies(system.track, grid_frequencies(conditions.speeds, conditions.wavelengths))
    check_wavelengths(system, conditions.wavelengths)


def check_conditions(conditions):
    """ValueError unless `conditions` is a `Conditions` (checked at its construction)."""
    if not isinstance(conditions, Conditions):
        raise ValueError(
            f"conditions = {conditions!r} must be a jaxcorr.Conditions(speeds, wavelengths, weights, positions)"
        )


def _arrays(conditions):
    """(speeds, wavelengths, coeffs or None) of the conditions: host float64 arrays, passed as they are to
    the compiled programs (`jnp.asarray` would compile and run a copy program for each of them)."""
    check_conditions(conditions)
    return conditions.speeds, conditions.wavelengths, conditions.speed_coefficients()


def _systems(system, conditions):
    systems = systems_at_positions(system, conditions)
    for s in systems:
        _check(s, conditions)
    return systems


def _worst_position(systems, arrays):
    """Index of the position with the lowest located value, and the located points."""
    speeds, wavelengths, coeffs = arrays
    found = [locate_point(jax.lax.stop_gradient(s), speeds, coeffs, wavelengths) for s in systems]
    return int(np.argmin([float(p.value) for p in found])), found


def locate(system, conditions):
    """The worst operating point of `conditions` (a [`Worst`][jaxcorr.objectives.Worst]; concrete, not
    differentiable)."""
    speeds, wavelengths, coeffs = _arrays(conditions)
    j, found = _worst_position(_systems(system, conditions), (speeds, wavelengths, coeffs))
    p = found[j]
    return Worst(
        value=float(p.value), wavelength=float(p.wavelength), speed_index=int(p.speed_index), position_index=j
    )


def worst_growth(system, conditions):
    """Exact worst growth g (W) over `conditions` (see the module docstring), differentiable in
    `system` (forward and reverse mode) with the envelope-theorem derivative. Over several positions,
    the worst one (and its gradient).

    Example:

    ```python
    import numpy as np
    import jaxcorr as jc

    system = jc.load_preset("afferrante2009")
    conditions = jc.Conditions(np.array([20.0, 30.0, 40.0]), np.linspace(0.02, 0.2, 46))
    print(jc.worst_growth(system, conditions))  # g (W), < 0: growth
    ```
    """
    speeds, wavelengths, coeffs = _arrays(conditions)
    systems = _systems(system, conditions)
    if len(systems) == 1:
        return worst_value(systems[0], speeds, coeffs, wavelengths)
    return _worst_over_positions(conditions)(system)


def _pick_worst(values, others):
    """(min of values, the matching entry of others): by index on the host when the values are concrete
    (no operation outside the compiled programs, each of which would compile a program of its own on a
    first call), else inside the caller's trace."""
    if not any(isinstance(v, jax.core.Tracer) for v in values):
        j = int(np.argmin([float(v) for v in values]))
        return values[j], others[j]
    j = jnp.argmin(jnp.stack(values))
    return jnp.stack(values)[j], jnp.stack(others)[j]


def _worst_over_positions(conditions):
    """The worst growth over the conditions' positions as a function of the system, differentiable by
    the envelope theorem: its JVP rule runs each position's compiled value-and-gradient program and
    contracts the worst one's gradient (the track position's own component 0: every position is set by
    the conditions) with the tangent."""
    speeds, wavelengths, coeffs = _arrays(conditions)

    @jax.custom_jvp
    def worst(system):
        values = [
            located_value(s, speeds, coeffs, wavelengths) for s in systems_at_positions(system, conditions)
        ]
        return _pick_worst(values, values)[0]

    @worst.defjvp
    def rule(primals, tangents):
        results = [
            worst_value_and_grad(s, speeds, coeffs, wavelengths)
            for s in systems_at_positions(primals[0], conditions)
        ]
        values = [v for v, _ in results]
        slopes = [contract(_without_position(g[0], conditions), tangents[0]) for _, g in results]
        return _pick_worst(values, slopes)

    return worst


def _without_position(grad, conditions):
    """With `conditions.positions` the system's own position is not used: its gradient is 0."""
    if conditions.positions is None:
        return grad
    track = dataclasses.replace(grad.track, position=jnp.zeros_like(grad.track.position))
    return dataclasses.replace(grad, track=track)


def worst_growth_and_grad(system, conditions):
    """(g, dg/dsystem): [`worst_growth`][jaxcorr.objectives.worst_growth] and its gradient (a System-shaped
    pytree) from one compiled program per position (the fast way to take gradients repeatedly outside
    `jax.grad`)."""
    speeds, wavelengths, coeffs = _arrays(conditions)
    results = [worst_value_and_grad(s, speeds, coeffs, wavelengths) for s in _systems(system, conditions)]
    j = int(np.argmin([float(v) for v, _ in results]))
    return results[j][0], _without_position(results[j][1][0], conditions)


def worst_wavelength(system, conditions):
    """`λ*` (m) of the worst growth, differentiable: `dλ*/dθ` = -f_lambda,theta /
    f_lambda,lambda at an interior minimiser (0 on a band edge). At the worst position if several.

    Example:

    ```python
    import numpy as np
    import jaxcorr as jc

    system = jc.load_preset("afferrante2009")
    conditions = jc.Conditions(np.array([20.0, 30.0, 40.0]), np.linspace(0.02, 0.2, 46))
    print(jc.worst_wavelength(system, conditions))  # lambda* (m)
    ```
    """
    arrays = _arrays(conditions)
    systems = _systems(system, conditions)
    j = _worst_position(systems, arrays)[0] if len(systems) > 1 else 0
    speeds, wavelengths, coeffs = arrays
    return worst_minimiser(systems[j], speeds, coeffs, wavelengths)


@jax.jit
def _soft_minimum(systems, speeds, coeffs, wavelengths, temperature):
    rows = [grid(s, speeds, wavelengths) for s in systems]  # (n_l, n_s) each
    f = jnp.concatenate([r.T.ravel() if coeffs is None else r @ coeffs for r in rows])
    return -temperature * (jax.nn.logsumexp(-f / temperature) - jnp.log(f.size))


def soft_worst_growth(system, conditions, temperature):
    """Smooth soft-minimum of the growth over the conditions' grid (W):
    g_T = -T log( mean_i exp(-f_i / T) ), f_i = Re(W1) at every (speed, wavelength, position) grid point
    (the weighted row f(lambda) for a traffic-weighted objective). temperature: T (W, > 0).
    min f <= g_T <= min f + T log N (N grid points), g_T -> min f as T -> 0; every point contributes to
    the gradient, so it is smooth where the exact minimum switches between speeds or positions.

    Example:

    ```python
    import numpy as np
    import jaxcorr as jc

    system = jc.load_preset("afferrante2009")
    conditions = jc.Conditions(np.array([20.0, 30.0, 40.0]), np.linspace(0.02, 0.2, 46))
    print(jc.soft_worst_growth(system, conditions, 0.01))  # g_T (W), within T log N of g
    ```
    """
    if not isinstance(temperature, jax.core.Tracer):
        t = float(temperature)
        if not (np.isfinite(t) and t > 0):
            raise ValueError(f"temperature = {temperature!r} (W) must be finite and > 0")
    speeds, wavelengths, coeffs = _arrays(conditions)
    return _soft_minimum(tuple(_systems(system, conditions)), speeds, coeffs, wavelengths, temperature)
