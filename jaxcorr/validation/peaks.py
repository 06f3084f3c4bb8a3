"""Peaks of a sampled spectrum and their match to a paper's frequencies, shared by the validation
studies."""

import numpy as np


def local_maxima(x, y) -> np.ndarray:
    """x at the interior local maxima of y (1-D arrays of one length; the first point of a flat top)."""
    y = np.asarray(y)
    i = np.nonzero((y[1:-1] > y[:-2]) & (y[1:-1] >= y[2:]))[0] + 1
    return np.asarray(x)[i]


def nearest_peaks(peaks, targets) -> np.ndarray:
    """For each of `targets` (any shape), the nearest entry of `peaks` (1-D; nan if there is none)."""
    peaks, targets = np.asarray(peaks, dtype=float), np.asarray(targets, dtype=float)
    if peaks.size == 0:
        return np.full(targets.shape, np.nan)
    return peaks[np.argmin(np.abs(peaks - targets[..., None]), axis=-1)]


__all__ = ["local_maxima", "nearest_peaks"]
