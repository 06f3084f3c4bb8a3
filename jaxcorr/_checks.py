"""Argument checks shared by the public functions: concrete values are checked before any computation
(a ValueError naming the argument, its value and the valid range); traced values pass through."""

import jax
import numpy as np


def _concrete_floats(name, value, unit, valid):
    """`value` as a float array, or None for a traced value; ValueError for what is not numbers."""
    if isinstance(value, jax.core.Tracer):
        return None
    try:
        return np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise ValueError(f"{name} = {value!r} ({unit}) is not a number: it must be {valid}") from None


def _check(name, value, unit, valid, bad):
    """Refuse the concrete values of `value` where `bad(array)`; the message shows up to three."""
    arr = _concrete_floats(name, value, unit, valid)
    if arr is None:
        return
    wrong = bad(arr)
    if np.any(wrong):
        shown = ", ".join(f"{x:g}" for x in arr[wrong].ravel()[:3])
        raise ValueError(f"{name} = {shown} ({unit}) must be {valid}")


def check_positive(name, value, unit):
    """Refuse a concrete `value` (any shape) that is not finite and > 0; tracers pass."""
    _check(name, value, unit, "finite and > 0", lambda a: ~np.isfinite(a) | (a <= 0))


def check_nonnegative(name, value, unit):
    """Refuse a concrete `value` (any shape) that is not finite and >= 0; tracers pass."""
    _check(name, value, unit, "finite and >= 0", lambda a: ~np.isfinite(a) | (a < 0))


def check_finite(name, value, unit):
    """Refuse a concrete `value` (any shape) that is not finite (NaN, inf); tracers pass."""
    _check(name, value, unit, "finite", lambda a: ~np.isfinite(a))


def check_count(name, value, minimum=1):
    """Refuse a `value` that is not an integer >= `minimum` (a bool is not a count)."""
    ok = isinstance(value, (int, np.integer)) and not isinstance(value, bool) and value >= minimum
    if not ok:
        raise ValueError(f"{name} = {value!r} must be an integer >= {minimum}")


def check_bands(name, bands):
    """One-third-octave band indices: a non-empty list of integers; returned as an int array."""
    arr = _concrete_floats(name, bands, "band index", "integer band indices")
    arr = np.atleast_1d(arr)
    if arr.ndim != 1 or arr.size == 0 or not np.all(np.isfinite(arr)) or np.any(arr != np.round(arr)):
        raise ValueError(
            f"{name} = {np.asarray(bands).tolist()} must be a non-empty list of integer band indices"
        )
    return arr.astype(int)


def check_grid(speeds, wavelengths):
    """Validate map axes (concrete values): 1-D, finite, > 0, wavelengths strictly increasing, at least
    3 wavelengths (the refinement needs a bracket)."""
    for name, arr, unit in (("speeds", speeds, "m/s"), ("wavelengths", wavelengths, "m")):
        if isinstance(arr, jax.core.Tracer):
            continue
        a = np.asarray(arr, dtype=float)
        if a.ndim != 1 or a.size < (3 if name == "wavelengths" else 1):
            raise ValueError(
                f"{name} must be a 1-D array with at least "
                f"{3 if name == 'wavelengths' else 1} values, got shape {a.shape}"
            )
        check_positive(name, a, unit)
        if name == "wavelengths" and np.any(np.diff(a) <= 0):
            raise ValueError("wavelengths must be strictly increasing")


def grid_frequencies(speeds, wavelengths):
    """The lowest and highest angular frequencies 2 pi V / lambda (rad/s) of a concrete grid."""
    v, lam = np.asarray(speeds, dtype=float), np.asarray(wavelengths, dtype=float)
    return 2 * np.pi * np.array([v.min() / lam.max(), v.max() / lam.min()])


__all__ = [
    "check_bands",
    "check_count",
    "check_finite",
    "check_grid",
    "check_nonnegative",
    "check_positive",
    "grid_frequencies",
]


def track_model(models, track, what="receptance"):
    """`models[type(track)]`, the function of a track model, or a `ParameterTypeError` (a ValueError)
    naming the track models there are."""
    from .params import ParameterTypeError

    try:
        return models[type(track)]
    except KeyError:
        raise ParameterTypeError(
            f"track = {track!r}: no {what} model for track type {type(track).__name__}; the track "
            f"models are {', '.join(c.__name__ for c in models)}"
        ) from None
