"""Peak memory of ``plan_batch`` on many 1-DOF problems (issue: under 1 GB for 1,000,000).

Run in a fresh process (the peak resident set size is the process's own):

    .venv/bin/python benchmarks/bench_batch_memory.py [--n 1000000]

Problems are drawn like ``bench_vs_ruckig.py``'s random problems. Prints the machine,
the wall time, the peak resident set size (``getrusage``), the input and output
array sizes, and whether the peak is under 1 GB.
"""

from __future__ import annotations

import argparse
import resource
import time

import numpy as np
from _common import PI, machine

import beztraj

LIMIT_BYTES = 1 << 30


def peak_rss_bytes() -> int:
    """Peak resident set size of this process so far (Linux reports KiB)."""
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--n", type=int, default=1_000_000, help="1-DOF problems")
    args = ap.parse_args()
    print("machine:", machine())
    rng = np.random.default_rng(0)
    n = args.n
    start, goal = rng.uniform(-PI, PI, (n, 1)), rng.uniform(-PI, PI, (n, 1))
    v, a, j = (
        rng.uniform(0.5, 10.0, (n, 1)),
        rng.uniform(0.5, 20.0, (n, 1)),
        rng.uniform(0.5, 100.0, (n, 1)),
    )
    before = peak_rss_bytes()
    t0 = time.perf_counter()
    res = beztraj.plan_batch(start, goal, v, a, j)
    wall = time.perf_counter() - t0
    peak = peak_rss_bytes()
    inputs = sum(x.nbytes for x in (start, goal, v, a, j))
    outputs = sum(
        x.nbytes for x in (res.duration, res.joint_durations, res.m_t, res.m_p, res.sync_factors)
    )
    print(f"{n} 1-DOF problems: plan_batch {wall:.1f} s ({wall / n * 1e6:.1f} us/problem)")
    print(
        f"peak RSS {peak / 2**20:.0f} MiB (before planning {before / 2**20:.0f} MiB); "
        f"inputs {inputs / 2**20:.0f} MiB, main outputs {outputs / 2**20:.0f} MiB"
    )
    verdict = "under" if peak < LIMIT_BYTES else "OVER"
    print(f"{verdict} 1 GB (target: under)")
    assert np.all(np.isfinite(res.duration))


if __name__ == "__main__":
    main()
