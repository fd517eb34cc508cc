"""The paper's Tables 2 and 3, ours beside the printed values, and the solvers on Table 1."""

from __future__ import annotations

import statistics
import time

import numpy as np

from beztraj.paper import cases as paper
from beztraj.planner import plan_problem
from beztraj.trajectory import Trajectory

__all__ = ["format_solvers", "format_tables", "timed_plan"]

#: Joints whose peak jerk is within this fraction of the maximum are listed with it,
#: as the paper lists "joint 1, 4".
_MAX_JERK_SHARE = 0.01


def _pct(ours: float, printed: float) -> str:
    return f"{100.0 * (ours - printed) / printed:+6.2f}%"


def format_tables(traj: Trajectory) -> str:
    """Tables 2 and 3 of the paper, ours beside the printed values."""
    before = traj.unsynchronized_peaks
    after = np.stack([traj.peak_velocity, traj.peak_acceleration, traj.peak_jerk])
    out = [
        "beztraj paper: " + paper.CITATION,
        f"solver {traj.solver}; Table 1 inputs (rad, rad/s, rad/s², rad/s³)",
        "",
        "Table 2: peaks before and after time synchronization (after / before in %)",
        f"{'joint':<6}{'quantity':<14}{'before':>9}{'paper':>8}{'diff':>9}"
        f"{'after':>10}{'(%)':>8}{'paper':>8}{'(%)':>8}{'diff':>9}",
    ]
    names = ("velocity", "acceleration", "jerk")
    for k in range(traj.n_dof):
        for r, name in enumerate(names):
            pb = paper.TABLE2_PRINTED["before"][k][r]
            pa = paper.TABLE2_PRINTED["after"][k][r]
            b, a = before[r, k], after[r, k]
            out.append(
                f"{k + 1 if r == 0 else '':<6}{name:<14}{b:9.3f}{pb:8.2f}{_pct(b, pb):>9}"
                f"{a:10.3f}{100 * a / b:7.1f}%{pa:8.2f}{100 * pa / pb:7.1f}%{_pct(a, pa):>9}"
            )
    jerk = after[2]
    top = jerk.max()
    joints = ", ".join(str(k + 1) for k in np.flatnonzero(jerk >= top * (1 - _MAX_JERK_SHARE)))
    t_paper = paper.TABLE3_PRESENT["execution_time"]
    j_paper = paper.TABLE3_PRESENT["max_jerk"]
    out += [
        "",
        'Table 3, row "Present" (higher-order Bezier curve)',
        f"{'':<22}{'beztraj':>12}{'paper':>10}{'diff':>10}",
        f"{'execution time (s)':<22}{traj.duration:12.5f}{t_paper:10.4f}"
        f"{_pct(traj.duration, t_paper):>10}",
        f"{'maximum jerk (rad/s³)':<22}{top:12.2f}{j_paper:10.2f}{_pct(top, j_paper):>10}"
        f"   (joints {joints}; paper: joints 1, 4)",
    ]
    return "\n".join(out)


#: Warm repetitions timed per solver (APSO takes ~0.1 s a plan, exact ~0.1 ms).
_REPEATS = {"exact": 21, "apso": 3}


def timed_plan(solver: str, seed: int) -> tuple[Trajectory, float, float]:
    """Plan Table 1; return the plan, the first call's time and the median warm time, s."""
    problem = paper.table1_problem()
    t0 = time.perf_counter()
    traj = plan_problem(problem, solver=solver, seed=seed)
    first = time.perf_counter() - t0
    warm = []
    for _ in range(_REPEATS.get(solver, 3)):
        t0 = time.perf_counter()
        plan_problem(problem, solver=solver, seed=seed)
        warm.append(time.perf_counter() - t0)
    return traj, first, statistics.median(warm)


def format_solvers(runs: list[tuple[Trajectory, float, float]]) -> str:
    """Duration, gap to the best of the runs and wall times of each solver's plan."""
    best = min(traj.duration for traj, _, _ in runs)
    out = [
        "",
        "Solvers on Table 1",
        f"{'solver':<8}{'duration (s)':>14}{'gap':>12}{'first (ms)':>12}{'median (ms)':>13}",
    ]
    for traj, first, warm in runs:
        gap = traj.duration / best - 1.0
        out.append(
            f"{traj.solver:<8}{traj.duration:14.6f}{gap:12.2e}{1e3 * first:12.3f}{1e3 * warm:13.3f}"
        )
    out.append(
        "(wall time in this process: the first plan includes one-time caches; the median is "
        f"over {_REPEATS['exact']} exact and {_REPEATS['apso']} APSO repeats)"
    )
    return "\n".join(out)
