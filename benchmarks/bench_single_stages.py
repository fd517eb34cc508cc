"""Where a single plan's time goes, stage by stage, against Ruckig in the same run.

    PYTHONPATH=src python benchmarks/bench_single_stages.py [--problems 200] [--reps 200]

Issue 13 asks for a single plan at <= 1x Ruckig's Python call (Table 1) and <= 2x
(median of random 6-DOF problems). This script measures the floor under those
targets: each stage of ``beztraj.plan`` alone, on the Table 1 problem and on random
6-DOF problems, interleaved with Ruckig's call on the same problem so both see the
same load. Stages:

* ``np.array`` of the five input lists: the conversion any numpy-based planner does;
* ``make_problem``: the validation at the edge (its fast path for a few plain numbers:
  one array, finiteness, the numerical range, the time-scale rule);
* the compiled solve alone (``_ckernel`` ``solve`` on prepared arrays);
* ``solve_exact``: the solve with its Python wrapper (arrays in, ``ShapeSolution`` out);
* ``plan_validated`` minus ``solve_exact``: synchronization and the ``Trajectory``;
* ``plan``: all of it.

Prints, per stage, the median and the 99th percentile over problems (or rounds) of
the per-problem medians, and their ratios to Ruckig's median (the issue's ratios),
with the machine and the load average.
"""

from __future__ import annotations

import argparse
import os
import time

import numpy as np
import ruckig
from _common import T1, machine, median_time
from bench_vs_ruckig import random_problems, ruckig_duration

import beztraj
from beztraj.planner import plan_validated
from beztraj.problem import make_problem
from beztraj.solvers.exact import compiled, solve_exact
from beztraj.timing import JointMoves


def stages(problem: tuple[list[float], ...], reps: int, rk: ruckig.Ruckig, io: tuple) -> dict:
    """Median wall time of each stage for one problem, s."""
    prob = make_problem(*problem)
    joints = JointMoves(
        np.abs(prob.displacement), prob.max_velocity, prob.max_acceleration, prob.max_jerk
    )
    d, v, a, j = (
        np.ascontiguousarray(x, dtype=np.float64)
        for x in (joints.distance, joints.max_velocity, joints.max_acceleration, joints.max_jerk)
    )
    out = np.empty((7, d.size))
    solver = compiled._solver()
    t = {
        "ruckig calculate": median_time(lambda: ruckig_duration(rk, *io, *problem), reps),
        "np.array of the inputs": median_time(lambda: np.array(problem, dtype=np.float64), reps),
        "make_problem (validation)": median_time(lambda: make_problem(*problem), reps),
        "compiled solve alone": median_time(lambda: solver.solve(d, v, a, j, out, 0, d.size), reps),
        "solve_exact": median_time(lambda: solve_exact(joints), reps),
        "plan_validated": median_time(lambda: plan_validated(prob), reps),
        "plan": median_time(lambda: beztraj.plan(*problem), reps),
    }
    t["sync + Trajectory"] = t["plan_validated"] - t["solve_exact"]
    return t


def report(title: str, rows: list[dict]) -> None:
    """Print the median over problems of each stage and its ratio to Ruckig."""
    keys = list(rows[0])
    med = {k: float(np.median([r[k] for r in rows])) for k in keys}
    p99 = {k: float(np.quantile([r[k] for r in rows], 0.99)) for k in keys}
    print(f"\n# {title} (load average {' '.join(f'{x:.2f}' for x in os.getloadavg())})")
    order = [
        "ruckig calculate",
        "np.array of the inputs",
        "make_problem (validation)",
        "compiled solve alone",
        "solve_exact",
        "sync + Trajectory",
        "plan",
    ]
    for k in order:
        rk_med, rk_p99 = med["ruckig calculate"], p99["ruckig calculate"]
        print(
            f"  {k:<28} median {med[k] * 1e6:8.2f} us {med[k] / rk_med:6.2f}x ruckig"
            f"   p99 {p99[k] * 1e6:8.2f} us {p99[k] / rk_med:6.2f}x ruckig's median"
            f" ({p99[k] / rk_p99:5.2f}x its p99)"
        )


def main() -> None:
    """Run both cases and print the tables."""
    ap = argparse.ArgumentParser()
    ap.add_argument("--problems", type=int, default=200, help="random 6-DOF problems")
    ap.add_argument("--reps", type=int, default=200, help="calls per stage and problem")
    args = ap.parse_args()
    print("machine:", machine())
    print(f"start {time.strftime('%Y-%m-%d %H:%M:%S', time.gmtime())} UTC")
    rk, io = ruckig.Ruckig(6), (ruckig.InputParameter(6), ruckig.Trajectory(6))
    table1 = tuple(T1[k] for k in ("start", "goal", "v", "a", "j"))
    beztraj.plan(*table1)  # first use loads the table
    report("Table 1, 20 rounds", [stages(table1, args.reps, rk, io) for _ in range(20)])
    rng = np.random.default_rng(2)
    problems = list(zip(*(x.tolist() for x in random_problems(rng, args.problems, 6)), strict=True))
    rows = [stages(p, max(args.reps // 10, 5), rk, io) for p in problems]
    report(f"{args.problems} random 6-DOF problems, median over problems", rows)


if __name__ == "__main__":
    main()
