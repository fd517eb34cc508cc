"""Distributions against Ruckig: duration ratio and single-plan wall time on random moves.

Run in one process (Ruckig is measured in the same run, on the same problems)::

    .venv/bin/python benchmarks/bench_distributions.py [--n N] [--reps R] [--quick]

Reports, for ``profile="bezier"`` (the default) and ``profile="optimal"``:

1. the duration ratio ``T_beztraj / T_ruckig`` (median, p10, p90, min, max) on ``N``
   random 1-DOF problems, ``N`` random 6-DOF problems (the generator of
   ``bench_vs_ruckig.py``) and ``N`` random Franka Panda moves (start and goal
   uniform inside the joint position limits, the Panda's v/a/j limits), Ruckig in
   time synchronization (its default);
2. the single-plan wall time of ``beztraj.plan`` (median and p99 over the same
   6-DOF and Panda problems), each problem timed right after Ruckig's Python call
   on it, so both see the same load; and Table 1 (the paper's 6-DOF case) in
   interleaved rounds.

Only the public API is used, so the same script measures whatever core the
installed ``beztraj`` has. The machine and its load average are printed at the
start and the end (the machine is shared). Needs the ``compare`` extra (ruckig).
"""

from __future__ import annotations

import argparse
import importlib.util
import os
import time
from collections.abc import Callable, Sequence

import numpy as np
import ruckig
from _common import PI, T1, machine, median_time

import beztraj

# Franka Emika Panda joint limits (rad, rad/s, rad/s^2, rad/s^3), per joint.
PANDA_V = [2.175, 2.175, 2.175, 2.175, 2.61, 2.61, 2.61]
PANDA_A = [15.0, 7.5, 10.0, 12.5, 15.0, 20.0, 20.0]
PANDA_J = [7500.0, 3750.0, 5000.0, 6250.0, 7500.0, 10000.0, 10000.0]
PANDA_LOWER = [-2.8973, -1.7628, -2.8973, -3.0718, -2.8973, -0.0175, -2.8973]
PANDA_UPPER = [2.8973, 1.7628, 2.8973, -0.0698, 2.8973, 3.7525, 2.8973]

PROFILES = ("bezier", "optimal")
# Ruckig's Python call is a few microseconds: more repetitions per problem give it
# a median as steady as beztraj's (which takes tens of microseconds to milliseconds).
RUCKIG_REPS_FACTOR = 10
TABLE1_ROUNDS = 20  # interleaved rounds (Ruckig, then beztraj) for Table 1

Problem = tuple[list[float], list[float], list[float], list[float], list[float]]


def load() -> str:
    """The 1, 5 and 15 minute load averages, one line."""
    one, five, fifteen = os.getloadavg()
    return f"load average {one:.2f} {five:.2f} {fifteen:.2f} on {os.cpu_count()} cores"


def compiled_core() -> str:
    """The file of beztraj's compiled kernel, or 'none' (the numpy kernel)."""
    spec = importlib.util.find_spec("beztraj._ckernel")
    return spec.origin if spec is not None and spec.origin else "none"


def random_problems(rng: np.random.Generator, n: int, dof: int) -> list[Problem]:
    """The random generator of bench_vs_ruckig.py, as a list of plan arguments."""
    start = rng.uniform(-PI, PI, (n, dof))
    goal = rng.uniform(-PI, PI, (n, dof))
    v = rng.uniform(0.5, 10.0, (n, dof))
    a = rng.uniform(0.5, 20.0, (n, dof))
    j = rng.uniform(0.5, 100.0, (n, dof))
    return list(zip(*(x.tolist() for x in (start, goal, v, a, j)), strict=True))


def panda_problems(rng: np.random.Generator, n: int) -> list[Problem]:
    """Random Panda moves: start and goal uniform inside the joint position limits."""
    start = rng.uniform(PANDA_LOWER, PANDA_UPPER, (n, 7))
    goal = rng.uniform(PANDA_LOWER, PANDA_UPPER, (n, 7))
    pairs = zip(start.tolist(), goal.tolist(), strict=True)
    return [(s, g, PANDA_V, PANDA_A, PANDA_J) for s, g in pairs]


def ruckig_call(dof: int) -> Callable[..., float]:
    """A function returning Ruckig's duration (time synchronization) for one problem."""
    otg, inp, out = ruckig.Ruckig(dof), ruckig.InputParameter(dof), ruckig.Trajectory(dof)
    inp.synchronization = ruckig.Synchronization.Time

    def call(s, g, v, a, j) -> float:  # type: ignore[no-untyped-def]
        inp.current_position = s
        inp.target_position = g
        inp.max_velocity = v
        inp.max_acceleration = a
        inp.max_jerk = j
        if otg.calculate(inp, out) != ruckig.Result.Working:
            raise RuntimeError(f"ruckig failed on start={s} goal={g} v={v} a={a} j={j}")
        return float(out.duration)

    return call


def summary(values: np.ndarray) -> str:
    """Median, p10, p90, min and max of ``values``, one line."""
    q = np.quantile(values, [0.5, 0.1, 0.9])
    return (
        f"median {q[0]:.4f}  p10 {q[1]:.4f}  p90 {q[2]:.4f}  "
        f"min {values.min():.4f}  max {values.max():.4f}"
    )


def measure(
    problems: Sequence[Problem], reps: int, timed: bool
) -> tuple[dict[str, np.ndarray], np.ndarray, dict[str, np.ndarray], np.ndarray]:
    """Durations and (if ``timed``) per-problem median wall times, beztraj and Ruckig.

    Returns ``(durations by profile, ruckig durations, plan times by profile,
    ruckig times)``, arrays of shape (n_problems,), s. Each problem is timed with
    Ruckig first, then each profile, so all see the same load.
    """
    call = ruckig_call(len(problems[0][0]))
    n = len(problems)
    durations = {p: np.empty(n) for p in PROFILES}
    times = {p: np.full(n, np.nan) for p in PROFILES}
    t_ruckig = np.full(n, np.nan)
    T_ruckig = np.empty(n)
    for i, problem in enumerate(problems):
        T_ruckig[i] = call(*problem)
        if timed:
            t_ruckig[i] = median_time(lambda p=problem: call(*p), reps * RUCKIG_REPS_FACTOR)
        for profile in PROFILES:
            durations[profile][i] = beztraj.plan(*problem, profile=profile).duration
            if timed:
                times[profile][i] = median_time(
                    lambda p=problem, f=profile: beztraj.plan(*p, profile=f), reps
                )
    return durations, T_ruckig, times, t_ruckig


def report(label: str, problems: Sequence[Problem], reps: int, timed: bool) -> None:
    """Print the duration-ratio distribution and (if ``timed``) the wall times."""
    t0 = time.perf_counter()
    durations, T_ruckig, times, t_ruckig = measure(problems, reps, timed)
    elapsed = time.perf_counter() - t0
    print(f"\n# {label}: {len(problems)} problems ({elapsed:.1f} s; {load()})")
    print("duration ratio T_beztraj / T_ruckig")
    for profile in PROFILES:
        ratio = durations[profile] / T_ruckig
        extra = ""
        if profile == "optimal":
            extra = f"  max |ratio - 1| {np.abs(ratio - 1.0).max():.1e}"
        print(f"  {profile:<8}{summary(ratio)}{extra}")
    if not timed:
        return
    rk_med, rk_p99 = np.quantile(t_ruckig, [0.5, 0.99])
    rk_reps = reps * RUCKIG_REPS_FACTOR
    print(f"single-plan wall time (per-problem medians of {reps} calls; Ruckig {rk_reps})")
    print(f"  {'ruckig':<24}median {rk_med * 1e6:9.1f} us   p99 {rk_p99 * 1e6:9.1f} us")
    for profile in PROFILES:
        med, p99 = np.quantile(times[profile], [0.5, 0.99])
        print(
            f"  {'plan(profile=' + repr(profile) + ')':<24}median {med * 1e6:9.1f} us   "
            f"p99 {p99 * 1e6:9.1f} us   ratio of medians {med / rk_med:8.1f}x"
        )


def table1(reps: int) -> None:
    """Table 1: one plan per profile against Ruckig, in interleaved rounds."""
    problem = tuple(T1[k] for k in ("start", "goal", "v", "a", "j"))
    call = ruckig_call(6)
    per_round = max(reps // TABLE1_ROUNDS, 10)
    T_r = call(*problem)
    print(f"\n# Table 1 (median of {TABLE1_ROUNDS} interleaved rounds of {per_round} calls)")
    for profile in PROFILES:
        T_b = beztraj.plan(*problem, profile=profile).duration
        t_r, t_b = [], []
        for _ in range(TABLE1_ROUNDS):
            t_r.append(median_time(lambda: call(*problem), per_round))
            t_b.append(median_time(lambda f=profile: beztraj.plan(*problem, profile=f), per_round))
        ratios = np.array(t_b) / np.array(t_r)
        print(
            f"  {'plan(profile=' + repr(profile) + ')':<24}{np.median(t_b) * 1e6:9.1f} us   "
            f"ruckig {np.median(t_r) * 1e6:6.2f} us   ratio {np.median(ratios):6.1f}x "
            f"(rounds {ratios.min():.1f}-{ratios.max():.1f}x)   "
            f"duration {T_b:.6f} s vs {T_r:.6f} s, ratio {T_b / T_r:.4f}"
        )


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n", 1)[0])
    ap.add_argument("--n", type=int, default=1000, help="random problems per set")
    ap.add_argument("--reps", type=int, default=20, help="timed calls per problem")
    ap.add_argument("--table1-reps", type=int, default=4000, help="Table 1 calls in all")
    ap.add_argument("--seed", type=int, default=0, help="seed of the problem generators")
    ap.add_argument("--quick", action="store_true", help="100 problems, 2 calls each")
    args = ap.parse_args()
    if args.quick:
        args.n, args.reps, args.table1_reps = 100, 2, 400
    print("machine:", machine())
    print(f"beztraj {getattr(beztraj, '__version__', '?')} from {beztraj.__file__}")
    print(f"compiled core: {compiled_core()}")
    print(f"start {time.strftime('%Y-%m-%d %H:%M:%S UTC', time.gmtime())}; {load()}")
    print(f"--n {args.n} --reps {args.reps} --table1-reps {args.table1_reps} --seed {args.seed}")
    # Warm the caches (first use of each profile loads tables).
    for profile in PROFILES:
        beztraj.plan(T1["start"], T1["goal"], T1["v"], T1["a"], T1["j"], profile=profile)

    seeds = np.random.SeedSequence(args.seed).spawn(3)
    one = random_problems(np.random.default_rng(seeds[0]), args.n, 1)
    six = random_problems(np.random.default_rng(seeds[1]), args.n, 6)
    panda = panda_problems(np.random.default_rng(seeds[2]), args.n)
    report("random 1-DOF", one, args.reps, timed=False)
    report("random 6-DOF", six, args.reps, timed=True)
    report("random Franka Panda moves (7-DOF)", panda, args.reps, timed=True)
    table1(args.table1_reps)
    print(f"\nend {time.strftime('%Y-%m-%d %H:%M:%S UTC', time.gmtime())}; {load()}")


if __name__ == "__main__":
    main()
