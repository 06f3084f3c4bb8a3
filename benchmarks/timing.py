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


def interleaved_median_times(funs, repeats):
    """Median wall time (s) of each of ``funs`` (dict name -> callable) over ``repeats`` rounds, each
    round calling every function once in turn, after one warm-up call each: the baseline and the code
    under test see the same state of a shared machine (its load drifts over seconds), which separate
    blocks of repeats do not."""
    for fun in funs.values():
        fun()
    times = {name: [] for name in funs}
    for _ in range(repeats):
        for name, fun in funs.items():
            t0 = time.perf_counter()
            fun()
            times[name].append(time.perf_counter() - t0)
    return {name: statistics.median(t) for name, t in times.items()}
