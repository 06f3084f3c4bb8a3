"""Shared timing helper of the benchmark scripts."""

import statistics
import time


def median_time(fun, repeats):
    """Median wall time (s) of ``fun()`` over ``repeats`` calls, after one warm-up call (compilation)."""
    fun()
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        fun()
        times.append(time.perf_counter() - t0)
    return statistics.median(times)
