"""The CPU calibration every `screwlfd bench` section prints first.

Absolute timings only compare between machines (and between loads of a
shared machine) with the speed of the CPU they ran on beside them. Two fixed
loops stand for the two kinds of work our 1 kHz Python does: interpreter
overhead (`sum(range(10**7))`) and small-array numpy calls (10^4 `np.cross`
of 3-vectors). Each is the best of three runs, so a brief stall of the
shared machine does not count.
"""

import os
import time

import numpy as np

PYTHON_LOOP = "sum(range(10**7))"
NUMPY_LOOP = "10^4 np.cross of 3-vectors"


def _best_of(fn, repeats=3):
    best = np.inf
    for _ in range(repeats):
        start = time.perf_counter()
        fn()
        best = min(best, time.perf_counter() - start)
    return best


def _numpy_loop():
    a, b = np.array([0.1, 0.2, 0.3]), np.array([-0.3, 0.5, 0.7])
    for _ in range(10 ** 4):
        np.cross(a, b)


def cpu_calibration():
    """(python loop s, numpy loop s, 1-min load average)."""
    python_s = _best_of(lambda: sum(range(10 ** 7)))
    numpy_s = _best_of(_numpy_loop)
    return python_s, numpy_s, os.getloadavg()[0]


def calibration_rows():
    """The calibration as bench rows (figure, value)."""
    python_s, numpy_s, load = cpu_calibration()
    return [(f"CPU calibration: {PYTHON_LOOP}", f"{python_s:.3f} s"),
            (f"CPU calibration: {NUMPY_LOOP}", f"{numpy_s:.3f} s ({100 * numpy_s:.0f} us per call)"),
            ("load average (1 min)", f"{load:.2f}")]
