"""Shaped plans through the compiled core (issue 13: "a shaped plan is milliseconds").

    PYTHONPATH=src python benchmarks/bench_shaped.py [--reps 21] [--cli-runs 3]

Prints the machine and its load average, then (medians over ``--reps`` plans, wall
and CPU time of this process, with p10 / p90 of the wall time):

1. the README's 2-joint example shaped for the Table 4 mode (150.8 rad/s, damping
   0.03), ZVD and ZV, through ``beztraj.plan(..., shaper=...)`` (re-optimized: a
   shape search per joint and the certified final correction), with the objective's
   calls and the duration search's trials per plan, and the first such plan in a
   fresh interpreter (import excluded);
2. the Table 4 stage (1 joint), ZV and ZVD, with the shaped durations printed to the
   digits docs/vibration.md gives (0.99459 s, 1.01210 s);
3. the wall time of ``beztraj vibration`` (a fresh process each run, median), and
   the share of its Bezier ZV / ZVD rows (``plan_shaped`` and the 1-s shaped copies).

Targets (issue 13): a shaped plan (ZVD, 2 joints) <= 50 ms; ``beztraj vibration``
<= 3 s. The machine is shared, so the load average is printed beside the numbers.
"""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
import time
from collections.abc import Callable

import numpy as np
from _common import machine

import beztraj
from beztraj import kernel
from beztraj.baselines import TimeScaled
from beztraj.paper.comparison import PAPER_DURATION
from beztraj.shaping import ShapedTrajectory, plan_shaped

README_2DOF = dict(
    start=[0.0, -0.5236],
    goal=[2.0944, 0.5236],
    max_velocity=[8, 10],
    max_acceleration=[10, 12],
    max_jerk=[30, 40],
)
MODE = dict(natural_frequency=150.8, damping_ratio=0.03)
TABLE4 = ([0.0], [0.8], [1.24], [6.0], [80.0])


def load() -> str:
    """The 1, 5 and 15 minute load averages."""
    one, five, fifteen = os.getloadavg()
    return f"load average {one:.2f} {five:.2f} {fifteen:.2f} ({os.cpu_count()} cores)"


def timed(fn: Callable[[], object], reps: int) -> tuple[float, float, float, float]:
    """Median wall, p10 and p90 wall, median CPU time of ``fn()`` over ``reps`` calls, s."""
    wall, cpu = [], []
    for _ in range(reps):
        t0, c0 = time.perf_counter(), time.process_time()
        fn()
        wall.append(time.perf_counter() - t0)
        cpu.append(time.process_time() - c0)
    w = np.array(wall)
    return (
        float(np.median(w)),
        float(np.quantile(w, 0.1)),
        float(np.quantile(w, 0.9)),
        float(np.median(cpu)),
    )


def search_counts(shaper: str) -> tuple[int, int]:
    """Objective calls and duration-search trials of one README plan (all joints)."""
    made: list[kernel._ckernel.ShapedObjective] = []
    original = kernel.shaped_objective

    def counting(*args: object, **kwargs: object) -> kernel._ckernel.ShapedObjective:
        objective = original(*args, **kwargs)  # type: ignore[arg-type]
        made.append(objective)
        return objective

    kernel.shaped_objective = counting  # type: ignore[assignment]
    try:
        beztraj.plan(**README_2DOF, shaper=shaper, **MODE)  # type: ignore[arg-type]
    finally:
        kernel.shaped_objective = original
    return sum(o.calls for o in made), sum(o.trials for o in made)


def first_plan_in_fresh_interpreter() -> float:
    """Wall time of the first shaped plan after ``import beztraj``, s (fresh process)."""
    code = (
        "import time, beztraj; t = time.perf_counter(); "
        f"beztraj.plan(**{README_2DOF!r}, shaper='zvd', **{MODE!r}); "
        "print(time.perf_counter() - t)"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    return float(out.stdout)


def cli_vibration(runs: int) -> float:
    """Median wall time of ``beztraj vibration`` in a fresh process, s."""
    code = "import sys; sys.argv = ['beztraj', 'vibration']; import beztraj.cli as c; c.main()"
    times = []
    for _ in range(runs):
        t0 = time.perf_counter()
        subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
        times.append(time.perf_counter() - t0)
    return float(np.median(times))


def bezier_rows() -> float:
    """Wall time of the Bezier ZV and ZVD rows of ``beztraj vibration``, s: each
    ``plan_shaped`` and its 1-s copy (unshaped part stretched, then shaped)."""
    t0 = time.perf_counter()
    for shaper in ("zv", "zvd"):
        m = plan_shaped(*TABLE4, shaper=shaper, **MODE)  # type: ignore[arg-type]
        ShapedTrajectory(TimeScaled(m.inner, PAPER_DURATION - m.shaper.delay), m.shaper)
    return time.perf_counter() - t0


def main() -> None:
    """Run the benchmarks and print the table."""
    ap = argparse.ArgumentParser()
    ap.add_argument("--reps", type=int, default=21, help="plans per median")
    ap.add_argument("--cli-runs", type=int, default=3, help="runs of beztraj vibration")
    args = ap.parse_args()
    print("machine:", machine())
    print("at start:", load())
    beztraj.plan(**README_2DOF, shaper="zvd", **MODE)  # type: ignore[arg-type]  # warm

    print("\n# the README's 2-joint example, shaped (150.8 rad/s, damping 0.03), re-optimized")
    for shaper in ("zvd", "zv"):
        calls, trials = search_counts(shaper)
        wall, p10, p90, cpu = timed(
            lambda s=shaper: beztraj.plan(**README_2DOF, shaper=s, **MODE),  # type: ignore[arg-type]
            args.reps,
        )
        target = "  (<= 50 ms)" if shaper == "zvd" else ""
        print(
            f"{shaper.upper():<4} median {wall * 1e3:7.1f} ms wall (p10 {p10 * 1e3:.1f}, "
            f"p90 {p90 * 1e3:.1f}), {cpu * 1e3:6.1f} ms CPU{target}; {calls} objective "
            f"calls, {trials} search trials ({trials / calls:.2f} per call)"
        )
    print(
        f"ZVD, first plan in a fresh interpreter: {first_plan_in_fresh_interpreter() * 1e3:.1f} ms"
    )

    print("\n# the Table 4 stage (1 joint; docs/vibration.md: 0.99459 s, 1.01210 s)")
    for shaper in ("zv", "zvd"):
        m = plan_shaped(*TABLE4, shaper=shaper, **MODE)  # type: ignore[arg-type]
        wall, _, _, cpu = timed(
            lambda s=shaper: plan_shaped(*TABLE4, shaper=s, **MODE),  # type: ignore[arg-type]
            args.reps,
        )
        print(
            f"{shaper.upper():<4} {m.duration:.5f} s; median {wall * 1e3:6.1f} ms wall, "
            f"{cpu * 1e3:6.1f} ms CPU"
        )

    print("\n# beztraj vibration")
    rows = bezier_rows()
    cli = cli_vibration(args.cli_runs)
    print(f"whole command (fresh process, median of {args.cli_runs}): {cli:.2f} s  (<= 3 s)")
    print(f"its Bezier ZV / ZVD rows (plan_shaped + the 1-s copies): {rows * 1e3:.0f} ms")
    print("at end:", load())


if __name__ == "__main__":
    main()
