"""Benchmark: the linear forecast of the X2 field study (jaxcorr.validation.x2: the power bogie of two
wheelsets 2.9 m apart at 200 km/h, transient FASTSIM creep law, 13 bands, 6 years), after compilation
(target: < 1 s).

Run from the repository root:  python benchmarks/bench_validation.py

Measured in one process: the first call (compilation included) and the median of repeats after it of
:func:`jaxcorr.validation.x2.linear_spectra` (jaxcorr.evolution.forecast with its checks). A figure
without a ratio: the target is absolute (the study's forecast must not dominate its run).
"""

import os
import sys
import time

import jax

jax.config.update("jax_enable_x64", True)

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, ROOT)
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from timing import median_time  # noqa: E402

from jaxcorr.validation import x2, x2_case  # noqa: E402


def main():
    system = x2_case.system()
    t0 = time.perf_counter()
    x2.linear_spectra(system)
    first = time.perf_counter() - t0
    after = median_time(lambda: x2.linear_spectra(system), 7)
    print(f"X2 linear forecast, first call (compilation included): {first:.2f} s")
    print(f"X2 linear forecast after compilation (median of 7): {1e3 * after:.1f} ms (target < 1 s)")


if __name__ == "__main__":
    main()
