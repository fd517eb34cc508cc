"""``beztraj plan PROBLEM``: plan a problem file, print a table or JSON, write samples."""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path
from typing import Any

from beztraj.errors import InputError
from beztraj.io.export import write_samples_csv
from beztraj.io.problem_file import load_problem_file
from beztraj.motion import sample_times
from beztraj.planner import DEFAULT_SOLVER, plan_problem
from beztraj.problem import as_seed
from beztraj.solvers import SOLVERS
from beztraj.trajectory import Trajectory

__all__ = ["register", "trajectory_summary", "format_table"]


def _seed(text: str) -> int:
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"must be a non-negative integer, got {text!r}") from None
    if value < 0:
        raise argparse.ArgumentTypeError(f"must be a non-negative integer, got {value}")
    return value


def _positive_float(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"must be a number, got {text!r}") from None
    if not value > 0.0 or value == float("inf"):
        raise argparse.ArgumentTypeError(f"must be a finite number > 0, got {text!r}")
    return value


def register(sub: Any) -> None:
    """Add the ``plan`` sub-command."""
    p = sub.add_parser(
        "plan",
        help="plan a problem file (TOML or JSON)",
        description="Plan a time-optimal, time-synchronized trajectory for a problem file.",
    )
    p.add_argument("problem", metavar="PROBLEM", help="problem file, .toml or .json")
    p.add_argument("--solver", choices=SOLVERS, help="shape solver (overrides the file)")
    p.add_argument("--seed", type=_seed, help="random seed (overrides the file)")
    p.add_argument("--json", action="store_true", help="print one JSON object instead of a table")
    p.add_argument("--samples", metavar="FILE.csv", help="write the sampled trajectory")
    p.add_argument(
        "--dt", type=_positive_float, default=0.001, help="sample period, s (default 0.001)"
    )
    p.set_defaults(run=run)


def trajectory_summary(traj: Trajectory) -> dict[str, Any]:
    """The ``--json`` document: duration, solver and one entry per joint (SI units)."""
    joints = []
    for k, name in enumerate(traj.joint_names):
        joints.append(
            {
                "name": name,
                "duration": float(traj.joint_durations[k]),
                "m_t": float(traj.m_t[k]),
                "m_p": float(traj.m_p[k]),
                "sync_factor": float(traj.sync_factors[k]),
                "peak_velocity": float(traj.peak_velocity[k]),
                "peak_acceleration": float(traj.peak_acceleration[k]),
                "peak_jerk": float(traj.peak_jerk[k]),
            }
        )
    return {"duration": traj.duration, "solver": traj.solver, "joints": joints}


def format_table(traj: Trajectory) -> str:
    """A readable per-joint table of the plan."""
    p = traj.problem
    width = max(5, *(len(n) for n in traj.joint_names))
    lines = [
        f"duration {traj.duration:.6f} s  ({traj.n_dof} joints, solver {traj.solver})",
        "",
        f"{'joint':<{width}}  {'T_k [s]':>9}  {'c_k':>6}  {'m_t':>7}  {'m_p':>7}"
        f"  {'|v|max / limit':>19}  {'|a|max / limit':>19}  {'|j|max / limit':>19}",
    ]
    for k, name in enumerate(traj.joint_names):
        lines.append(
            f"{name:<{width}}  {traj.joint_durations[k]:9.6f}  {traj.sync_factors[k]:6.4f}"
            f"  {traj.m_t[k]:7.4f}  {traj.m_p[k]:7.4f}"
            f"  {traj.peak_velocity[k]:9.4f} / {p.max_velocity[k]:<7.4g}"
            f"  {traj.peak_acceleration[k]:9.4f} / {p.max_acceleration[k]:<7.4g}"
            f"  {traj.peak_jerk[k]:9.4f} / {p.max_jerk[k]:<7.4g}"
        )
    lines.append("")
    lines.append("peaks are certified suprema of the synchronized motion (units/s, /s², /s³)")
    return "\n".join(lines)


def run(args: argparse.Namespace) -> int:
    """Run ``beztraj plan``."""
    if args.samples is not None and Path(args.samples).suffix.lower() != ".csv":
        raise InputError(f"--samples: unknown file type {Path(args.samples).suffix!r}; use .csv")
    loaded = load_problem_file(args.problem)
    solver = args.solver or loaded.solver or DEFAULT_SOLVER
    if solver not in SOLVERS:
        raise InputError(f"solver: unknown solver {solver!r}; choose one of {', '.join(SOLVERS)}")
    seed = as_seed(args.seed if args.seed is not None else loaded.seed)
    traj = plan_problem(loaded.problem, solver=solver, seed=0 if seed is None else seed)
    if args.samples is not None:
        sample_times(traj.duration, args.dt)  # validate dt before writing anything
        write_samples_csv(args.samples, traj, args.dt, traj.joint_names)
    if args.json:
        sys.stdout.write(json.dumps(trajectory_summary(traj), allow_nan=False) + "\n")
    else:
        sys.stdout.write(format_table(traj) + "\n")
    return 0
