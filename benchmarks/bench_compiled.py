"""The compiled core against Ruckig, in one process (issue 13's targets).

    PYTHONPATH=src python benchmarks/bench_compiled.py [--batch 100000] [--single 300]

Prints, with ratios to Ruckig's Python call measured in the same run (medians; the
machine is shared and noisy): the Table 1 single plan; random 6-DOF single plans
(median and p99 over problems); a batch of random 6-DOF problems through
``plan_batch`` against a Python loop of Ruckig; the compiled solver alone on the
same joints (1 and 2 threads) with its fallback count; and ``import beztraj`` in a
fresh interpreter. Targets: <= 1x, <= 2x median and <= 10x p99, <= 1x, <= 0.2 s.
"""

from __future__ import annotations

import argparse
import subprocess
import sys
import time

import numpy as np
import ruckig
from _common import T1, machine, median_time
from bench_vs_ruckig import random_problems, ruckig_duration

import beztraj
from beztraj.solvers.exact import solve_exact
from beztraj.timing import JointMoves


def import_time(runs: int = 7) -> float:
    """Median wall time of ``import beztraj`` in a fresh interpreter, s."""
    code = "import time; t = time.perf_counter(); import beztraj; print(time.perf_counter() - t)"
    times = [
        float(subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                             check=True).stdout)
        for _ in range(runs)
    ]  # fmt: skip
    return float(np.median(times))


def joints_of(start, goal, v, a, j) -> JointMoves:
    """The flat joints of problems (N, n_dof), as plan_batch hands them to the solver."""
    return JointMoves(
        np.abs(np.asarray(goal) - np.asarray(start)).ravel(),
        np.asarray(v, dtype=float).ravel().copy(),
        np.asarray(a, dtype=float).ravel().copy(),
        np.asarray(j, dtype=float).ravel().copy(),
    )


def main() -> None:
    """Run the benchmarks and print the table."""
    ap = argparse.ArgumentParser()
    ap.add_argument("--batch", type=int, default=100_000, help="random 6-DOF problems")
    ap.add_argument("--single", type=int, default=300, help="random 6-DOF single plans")
    ap.add_argument("--reps", type=int, default=2000, help="Table 1 plans")
    args = ap.parse_args()
    print("machine:", machine())
    otg, inp, out = ruckig.Ruckig(6), ruckig.InputParameter(6), ruckig.Trajectory(6)

    # --- Table 1 ----------------------------------------------------------------
    s, g, v, a, j = (T1[k] for k in ("start", "goal", "v", "a", "j"))
    beztraj.plan(s, g, v, a, j)  # warm the caches (first use only)
    rounds, per_round = 20, max(args.reps // 20, 10)
    t_rs, t_es = [], []
    for _ in range(rounds):
        t_rs.append(median_time(lambda: ruckig_duration(otg, inp, out, s, g, v, a, j), per_round))
        t_es.append(median_time(lambda: beztraj.plan(s, g, v, a, j), per_round))
    ratio = float(np.median(np.array(t_es) / np.array(t_rs)))
    print(f"\n# single plan, Table 1 (median of {rounds} interleaved rounds of {per_round})")
    print(f"ruckig calculate        {np.median(t_rs) * 1e6:9.2f} us")
    print(f"beztraj.plan            {np.median(t_es) * 1e6:9.2f} us   ratio {ratio:6.2f}x  (<= 1x)")

    # --- random 6-DOF single plans ------------------------------------------------
    rng = np.random.default_rng(2)
    problems = list(zip(*(x.tolist() for x in random_problems(rng, args.single, 6)), strict=True))
    t_plan, t_solve, t_rk = [], [], []
    for p in problems:
        limits = joints_of(*p)
        t_rk.append(median_time(lambda p=p: ruckig_duration(otg, inp, out, *p), 20))
        t_plan.append(median_time(lambda p=p: beztraj.plan(*p), 5))
        t_solve.append(median_time(lambda lim=limits: solve_exact(lim), 5))
    rk = float(np.median(t_rk))
    print(f"\n# single plan, {args.single} random 6-DOF problems (over problems)")
    print(f"ruckig calculate        {rk * 1e6:9.2f} us (median)")
    for name, values in (("beztraj.plan", t_plan), ("solve_exact alone", t_solve)):
        med, p99 = float(np.median(values)), float(np.quantile(values, 0.99))
        print(
            f"{name:<22}  median {med * 1e6:8.2f} us  ratio {med / rk:6.2f}x (<= 2x)   "
            f"p99 {p99 * 1e6:8.2f} us  ratio {p99 / rk:6.2f}x (<= 10x)"
        )

    # --- batch ----------------------------------------------------------------------
    start, goal, v6, a6, j6 = random_problems(np.random.default_rng(0), args.batch, 6)
    t0 = time.perf_counter()
    res = beztraj.plan_batch(start, goal, v6, a6, j6)
    t_batch = time.perf_counter() - t0
    lists = [x.tolist() for x in (start, goal, v6, a6, j6)]
    t0 = time.perf_counter()
    for i in range(args.batch):
        ruckig_duration(otg, inp, out, *(x[i] for x in lists))
    t_loop = time.perf_counter() - t0
    limits = joints_of(start, goal, v6, a6, j6)
    solve_times, fallbacks = {}, {}
    for threads in (1, 2):
        t0 = time.perf_counter()
        sol = solve_exact(limits, threads=threads)
        solve_times[threads] = time.perf_counter() - t0
        fallbacks[threads] = sol.fallbacks
    same = bool(np.array_equal(sol.durations.reshape(args.batch, 6).max(axis=1), res.duration))
    n = args.batch
    print(f"\n# batch of {n} random 6-DOF problems")
    print(f"python loop of ruckig   {t_loop:8.3f} s  ({t_loop / n * 1e6:6.2f} us/problem)")
    print(
        f"beztraj.plan_batch      {t_batch:8.3f} s  ({t_batch / n * 1e6:6.2f} us/problem)  "
        f"ratio {t_batch / t_loop:6.2f}x (<= 1x)"
    )
    for threads, t in solve_times.items():
        print(
            f"solve_exact, {threads} thr.     {t:8.3f} s  ({t / n * 1e6:6.2f} us/problem)  "
            f"ratio {t / t_loop:6.2f}x; fallbacks {fallbacks[threads]} of {6 * n} joints"
        )
    print(f"plan_batch's durations equal the compiled solver's: {same}")

    # --- import -----------------------------------------------------------------------
    print(f"\n# import beztraj (fresh interpreter, median of 7): {import_time():.3f} s (<= 0.2 s)")


if __name__ == "__main__":
    main()
