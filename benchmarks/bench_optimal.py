"""profile="optimal" without modes (the 7-segment family) vs Ruckig: latency and throughput.

Run in one process (ratios are measured in the same run)::

    .venv/bin/python benchmarks/bench_optimal.py [--reps R] [--batch N]

Single plans (the Table 4 stage, 1 DOF; Table 1, 6 DOF) are timed in interleaved
rounds, Ruckig then beztraj, and the figures are medians; the issue's target is
<= 20 us per single plan. The batch is ``N`` random 6-DOF problems in one
``plan_batch(..., profile="optimal")`` call against a loop of Ruckig calls.
Needs the ``compare`` extra (ruckig).
"""

from __future__ import annotations

import argparse
import time

import numpy as np
import ruckig
from _common import PI, T1, machine, median_time

import beztraj

TABLE4 = dict(start=[0.0], goal=[0.8], v=[1.24], a=[6.0], j=[80.0])


def _ruckig_call(dof: int):  # type: ignore[no-untyped-def]
    otg, inp, out = ruckig.Ruckig(dof), ruckig.InputParameter(dof), ruckig.Trajectory(dof)

    def call(s, g, v, a, j) -> float:  # type: ignore[no-untyped-def]
        inp.current_position = s
        inp.target_position = g
        inp.max_velocity = v
        inp.max_acceleration = a
        inp.max_jerk = j
        otg.calculate(inp, out)
        return float(out.duration)

    return call


def single(case: dict, reps: int, label: str) -> None:
    """Median latency of one plan of ``case``, beztraj and Ruckig, interleaved."""
    s, g, v, a, j = (case[k] for k in ("start", "goal", "v", "a", "j"))
    call = _ruckig_call(len(s))
    ours = beztraj.plan(s, g, v, a, j, profile="optimal")
    theirs = call(s, g, v, a, j)
    rounds, per_round = 20, max(reps // 20, 10)
    t_r, t_o = [], []
    for _ in range(rounds):
        t_r.append(median_time(lambda: call(s, g, v, a, j), per_round))
        t_o.append(median_time(lambda: beztraj.plan(s, g, v, a, j, profile="optimal"), per_round))
    ratio = np.array(t_o) / np.array(t_r)
    print(f"# single plan, {label} (median of {rounds} interleaved rounds of {per_round} calls)")
    print(f"ruckig calculate                 {np.median(t_r) * 1e6:8.2f} us")
    print(
        f"plan(profile='optimal')          {np.median(t_o) * 1e6:8.2f} us   ratio "
        f"{np.median(ratio):6.2f}x (rounds {ratio.min():.2f}-{ratio.max():.2f}x; target <= 20 us)"
    )
    print(f"duration: optimal {ours.duration:.9f} s, ruckig {theirs:.9f} s")
    print()


def batch(n: int, seed: int) -> None:
    """Throughput of plan_batch(profile='optimal') against a loop of Ruckig calls."""
    rng = np.random.default_rng(seed)
    start = rng.uniform(-PI, PI, (n, 6))
    goal = rng.uniform(-PI, PI, (n, 6))
    v = rng.uniform(0.5, 10.0, (n, 6))
    a = rng.uniform(0.5, 20.0, (n, 6))
    j = rng.uniform(0.5, 100.0, (n, 6))
    t0 = time.perf_counter()
    res = beztraj.plan_batch(start, goal, v, a, j, profile="optimal")
    t_ours = time.perf_counter() - t0
    call = _ruckig_call(6)
    m = min(n, 20_000)
    t0 = time.perf_counter()
    theirs = np.array(
        [
            call(start[i].tolist(), goal[i].tolist(), v[i].tolist(), a[i].tolist(), j[i].tolist())
            for i in range(m)
        ]
    )
    t_ruckig = (time.perf_counter() - t0) / m * n
    rel = np.abs(res.duration[:m] - theirs) / theirs
    print(f"# batch, {n} random 6-DOF problems (Ruckig timed on {m}, scaled)")
    print(f"plan_batch(profile='optimal')    {t_ours:8.3f} s   {t_ours / n * 1e6:8.3f} us/problem")
    print(
        f"ruckig loop                      {t_ruckig:8.3f} s   {t_ruckig / n * 1e6:8.3f} us/problem"
    )
    print(f"speed-up {t_ruckig / t_ours:.1f}x; duration vs ruckig worst relative {rel.max():.2e}")


def main() -> None:
    """Run the benchmark."""
    ap = argparse.ArgumentParser()
    ap.add_argument("--reps", type=int, default=4000, help="single plans per tool")
    ap.add_argument("--batch", type=int, default=100_000, help="random 6-DOF problems")
    ap.add_argument("--seed", type=int, default=0)
    args = ap.parse_args()
    print("machine:", machine())
    print()
    single(TABLE4, args.reps, "Table 4 stage, 1 DOF")
    single(T1, args.reps, "Table 1, 6 DOF")
    batch(args.batch, args.seed)


if __name__ == "__main__":
    main()
