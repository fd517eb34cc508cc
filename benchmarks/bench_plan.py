"""Median time of one plan of the paper's Table 1 case, per solver, on this machine.

    .venv/bin/python benchmarks/bench_plan.py [--reps R]

Issue target: ``plan(..., solver="apso")`` (the paper's 50 particles x 30
iterations, vectorized over particles and joints) in <= 100 ms.
"""

from __future__ import annotations

import argparse

from _common import T1, machine, median_time

import beztraj

APSO_TARGET_S = 0.100


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--reps", type=int, default=30, help="repetitions of the APSO plan")
    args = ap.parse_args()
    s, g, v, a, j = T1["start"], T1["goal"], T1["v"], T1["a"], T1["j"]
    print("machine:", machine())
    t_apso = median_time(lambda: beztraj.plan(s, g, v, a, j, solver="apso"), args.reps)
    t_exact = median_time(lambda: beztraj.plan(s, g, v, a, j, solver="exact"), 100 * args.reps)
    traj = beztraj.plan(s, g, v, a, j, solver="apso")
    print(f"Table 1, 6 joints, {traj.solution.evaluations} APSO shape evaluations per joint")
    verdict = "met" if t_apso <= APSO_TARGET_S else "NOT met"
    print(f"plan(solver='apso')  median {t_apso * 1e3:8.2f} ms  (target <= 100 ms: {verdict})")
    print(f"plan(solver='exact') median {t_exact * 1e6:8.1f} us")
    print(
        f"duration apso {traj.duration:.6f} s, exact {beztraj.plan(s, g, v, a, j).duration:.6f} s"
    )


if __name__ == "__main__":
    main()
