"""Track and wheel receptances: pure functions omega -> H (m/N, complex, exp(+i omega t) convention,
positive downward under a downward force). `receptance(track, omega, x)` dispatches on the track type."""

import functools

import jax

from .._checks import check_finite, check_positive, track_model
from ..params import ContinuousTrack, DiscreteTrack, EulerTail, MeasuredTrack
from .measured_data import check_range, measured
from .rail_continuous import continuous, euler_on_foundation, euler_tail, timoshenko_on_foundation
from .rail_discrete import cross_receptance, discrete
from .support import support_stiffness
from .surface import surface_point_parts, surface_receptance
from .wheel import rigid_wheel, wheel_receptance

_TRACK_RECEPTANCES = {
    EulerTail: euler_tail,
    ContinuousTrack: continuous,
    DiscreteTrack: discrete,
    MeasuredTrack: measured,
}


def receptance(track, omega, x=0.0):
    """Rail receptance (m/N, complex, positive downward) of `track` at angular frequency `omega` (rad/s),
    at distance `x` (m) from the force (x = 0: point receptance). Broadcasts over `omega`.

    Example:

    ```python
    import numpy as np
    import jaxcorr as jc

    system = jc.load_preset("afferrante2009")
    omega = 2 * np.pi * np.array([100.0, 500.0, 1000.0])  # rad/s
    print(abs(jc.receptance(system.track, omega)))  # |point receptance| (m/N)
    ```
    """
    fun = track_model(_TRACK_RECEPTANCES, track)
    check_positive("omega", omega, "rad/s")
    check_finite("x", x, "m")
    if isinstance(x, (int, float)) and x == 0:  # a track model may have a cheaper point receptance
        return _point(fun, track, omega)
    return _transfer(fun, track, omega, x)


# compiled once per track type and argument shapes: called outside a trace, the model runs as one program
# rather than as dozens of separately compiled operations
@functools.partial(jax.jit, static_argnums=0)
def _point(fun, track, omega):
    return fun(track, omega, 0.0)


@functools.partial(jax.jit, static_argnums=0)
def _transfer(fun, track, omega, x):
    return fun(track, omega, x)


def receptance_curves(track, omega):
    """The receptances a user compares for `track`: above a sleeper and at mid-span for a discrete
    track, the point receptance otherwise. Returns {label: complex array}."""
    if isinstance(track, DiscreteTrack):
        from .rail_discrete import point_receptance

        return {
            "above a sleeper": point_receptance(track, omega, 0.0),
            "mid-span": point_receptance(track, omega, track.spacing / 2),
        }
    return {"point": receptance(track, omega)}


_TABULATED = (DiscreteTrack,)


def grid_table(track, omega_min, omega_max, surface=False, axial=True):
    """A log-frequency Hermite table of the point receptance over [omega_min, omega_max] for costly
    track models ([`tabulate`][jaxcorr.receptances.tabulate]), or None where the exact receptance is cheap
    enough for a map. surface: tabulate the 2 x 2 surface receptance at the wheel's position by its three distinct
    entries ([`surface_point_parts`][jaxcorr.receptances.surface.surface_point_parts]) instead of the
    vertical one; axial: False holds the rail's axial motion at zero (`model.rail_longitudinal =
    "rotation"`)."""
    if not isinstance(track, _TABULATED):
        return None
    from .tabulate import hermite_table

    fun = (lambda w: surface_point_parts(track, w, axial)) if surface else (lambda w: receptance(track, w))
    # a hair outside the range, so that rounding in log() never leaves the table
    return hermite_table(fun, omega_min * (1 - 1e-9), omega_max * (1 + 1e-9))


def tabulated(track):
    """Whether maps interpolate this track's receptance from a table (see
    [`grid_table`][jaxcorr.receptances.grid_table])."""
    return isinstance(track, _TABULATED)


def check_frequencies(track, omega):
    """Refuse concrete frequencies a track model has no data for (a measured table's range)."""
    if isinstance(track, MeasuredTrack):
        check_range(track, omega)


__all__ = [
    "receptance",
    "surface_receptance",
    "wheel_receptance",
    "rigid_wheel",
    "euler_tail",
    "euler_on_foundation",
    "timoshenko_on_foundation",
    "continuous",
    "discrete",
    "cross_receptance",
    "measured",
    "support_stiffness",
    "receptance_curves",
    "grid_table",
    "tabulated",
    "check_frequencies",
]
