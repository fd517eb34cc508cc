"""Shared pieces of the benchmark scripts: the Table 1 case, the machine, medians."""

from __future__ import annotations

import math
import os
import platform
import time
from collections.abc import Callable

import numpy as np

PI = math.pi
T1 = dict(
    start=[0.0, -PI / 6, 0.0, -PI / 3, 0.0, 0.0],
    goal=[2 * PI / 3, PI / 6, PI / 4, PI / 3, -PI / 4, PI / 6],
    v=[8.0, 10.0, 10.0, 5.0, 5.0, 5.0],
    a=[10.0, 12.0, 12.0, 8.0, 8.0, 8.0],
    j=[30.0, 40.0, 40.0, 20.0, 20.0, 20.0],
)


def machine() -> str:
    """One line naming the machine the numbers were measured on."""
    cpu = "unknown"
    try:
        with open("/proc/cpuinfo") as f:
            cpu = next(line.split(":", 1)[1].strip() for line in f if "model name" in line)
    except (OSError, StopIteration):
        pass
    line = (
        f"{platform.platform()}; CPU {cpu}; {os.cpu_count()} cores; "
        f"Python {platform.python_version()}; numpy {np.__version__}"
    )
    try:
        import ruckig

        line += f"; ruckig {getattr(ruckig, '__version__', '?')}"
    except ImportError:
        pass
    return line


def median_time(fn: Callable[[], object], reps: int) -> float:
    """Median wall time of ``fn()`` over ``reps`` calls, s."""
    times = []
    for _ in range(reps):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return float(np.median(times))
