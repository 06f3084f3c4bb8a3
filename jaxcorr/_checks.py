"""Argument checks shared by the public functions: concrete values are checked before any computation
(a ValueError naming the argument, its value and the valid range); traced values pass through."""

import jax
import numpy as np


def check_positive(name, value, unit):
    """Refuse a concrete `value` (any shape) that is not finite and > 0; tracers pass."""
    if isinstance(value, jax.core.Tracer):
        return
    arr = np.asarray(value, dtype=float)
    bad = ~np.isfinite(arr) | (arr <= 0)
    if np.any(bad):
        raise ValueError(f"{name} = {arr[bad].ravel()[:3]} ({unit}) must be finite and > 0")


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


__all__ = ["check_grid", "check_positive", "grid_frequencies"]
