"""``beztraj plan PROBLEM``: plan a problem file, print a table or JSON, write files.

Outputs: ``--samples FILE.csv|.json|.npz`` (see :mod:`beztraj.io.export`) and
``--ros FILE.yaml|.json`` (see :mod:`beztraj.io.ros`), both sampled every ``--dt``
s. Limits and joint names may come from ``--joint-limits joint_limits.yaml``
(MoveIt) and ``--urdf robot.urdf`` (velocity only); those override the problem
file, ``--joint-limits`` before ``--urdf``. Everything is validated before
planning, and the files are written only once every output is ready, each
atomically, so a failure leaves no file, complete or partial.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path
from typing import Any

from beztraj.api import DEFAULT_SOLVER, plan_problem
from beztraj.cli.optimal_output import format_optimal_table, optimal_summary
from beztraj.errors import InputError
from beztraj.io.atomic import Content, write_files
from beztraj.io.export import SAMPLE_SUFFIXES, check_output_path, sample_motion, samples_content
from beztraj.io.moveit import LimitsFile, load_joint_limits, merge_limits
from beztraj.io.optimal_input import PROFILES, mode_from_spec
from beztraj.io.problem_file import (
    ProblemFile,
    load_problem_file,
    problem_from_mapping,
    read_problem_document,
)
from beztraj.io.ros import (
    ROS_SUFFIXES,
    check_document_size,
    encode_joint_trajectory,
    joint_trajectory_from_samples,
)
from beztraj.io.urdf import load_urdf_limits
from beztraj.motion import sample_times
from beztraj.optimal.trajectory import OptimalMotion
from beztraj.problem import as_seed
from beztraj.solvers import SOLVERS
from beztraj.solvers.solution import Regime
from beztraj.trajectory import Trajectory

__all__ = [
    "add_problem_arguments",
    "format_table",
    "load_problem_with_limits",
    "plan_from_args",
    "register",
    "trajectory_summary",
]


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


def add_problem_arguments(p: argparse.ArgumentParser) -> None:
    """Add PROBLEM and the options :func:`plan_from_args` reads to ``p``.

    ``--solver``, ``--seed``, ``--joint-limits``, ``--urdf``, ``--profile``, ``--mode``
    and ``--max-snap``; ``plan`` and ``plot`` share them.
    """
    p.add_argument("problem", metavar="PROBLEM", help="problem file, .toml or .json")
    p.add_argument("--solver", choices=SOLVERS, help="shape solver (overrides the file)")
    p.add_argument("--seed", type=_seed, help="random seed (overrides the file)")
    p.add_argument(
        "--joint-limits",
        metavar="YAML",
        help="MoveIt joint_limits.yaml: limits and joint names (override PROBLEM)",
    )
    p.add_argument(
        "--urdf",
        metavar="URDF",
        help="URDF: velocity limits and joint names (acceleration and jerk from "
        "PROBLEM or --joint-limits)",
    )
    p.add_argument(
        "--profile",
        choices=PROFILES,
        help="profile family: bezier (the paper's, default) or optimal (time-optimal "
        "jerk segments; overrides the file)",
    )
    p.add_argument(
        "--mode",
        action="append",
        metavar="FREQ[:DAMPING[:TOL]]",
        help="with --profile optimal: a vibration mode to leave at rest, rad/s, damping "
        "ratio, relative band (repeatable; replaces the file's modes)",
    )
    p.add_argument(
        "--max-snap",
        nargs="+",
        type=_positive_float,
        metavar="S",
        help="with --profile optimal: snap limit, one or one per joint, units/s^4",
    )


def register(sub: Any) -> None:
    """Add the ``plan`` sub-command."""
    p = sub.add_parser(
        "plan",
        help="plan a problem file (TOML or JSON)",
        description="Plan a time-optimal, time-synchronized trajectory for a problem file.",
    )
    add_problem_arguments(p)
    p.add_argument("--json", action="store_true", help="print one JSON object instead of a table")
    p.add_argument(
        "--samples",
        metavar="FILE",
        help="write the sampled trajectory: .csv, .json or .npz (by extension)",
    )
    p.add_argument(
        "--ros",
        metavar="FILE",
        help="write a ROS 2 trajectory_msgs/JointTrajectory document: .yaml or .json",
    )
    p.add_argument(
        "--dt",
        type=_positive_float,
        default=0.001,
        help="sample period of --samples and --ros, s (default 0.001)",
    )
    p.set_defaults(run=run)


def trajectory_summary(traj: Trajectory) -> dict[str, Any]:
    """The ``--json`` document: duration, solver and one entry per joint (SI units)."""
    joints = []
    regimes = traj.solution.regimes
    for k, name in enumerate(traj.joint_names):
        joints.append(
            {
                "name": name,
                "duration": float(traj.joint_durations[k]),
                "m_t": float(traj.m_t[k]),
                "m_p": float(traj.m_p[k]),
                "sync_factor": float(traj.sync_factors[k]),
                "regime": None if regimes is None else Regime(int(regimes[k])).label,
                "peak_velocity": float(traj.peak_velocity[k]),
                "peak_acceleration": float(traj.peak_acceleration[k]),
                "peak_jerk": float(traj.peak_jerk[k]),
            }
        )
    return {"profile": "bezier", "duration": traj.duration, "solver": traj.solver, "joints": joints}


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


def load_problem_with_limits(
    path: str | Path,
    joint_limits: str | Path | None = None,
    urdf: str | Path | None = None,
) -> ProblemFile:
    """Load a problem file whose limits and joint names may come from limit files.

    Parameters
    ----------
    path : str or Path
        Problem file (.toml or .json); with limit files, its ``max_*`` keys may be
        absent for the joints and limits the files cover.
    joint_limits : str or Path, optional
        MoveIt ``joint_limits.yaml``; wins over ``urdf`` and the problem file.
    urdf : str or Path, optional
        URDF; gives velocity limits only.

    Raises
    ------
    InputError
        Naming the file and field.
    """
    if joint_limits is None and urdf is None:
        return load_problem_file(path)
    files: list[LimitsFile] = []
    if joint_limits is not None:
        files.append(load_joint_limits(joint_limits))
    if urdf is not None:
        files.append(load_urdf_limits(urdf))
    document = read_problem_document(path)
    if not isinstance(document, dict):
        raise InputError("PROBLEM: top level must be a table/object of keys")
    return problem_from_mapping(merge_limits(document, files))


def _check_outputs(args: argparse.Namespace) -> dict[str, str]:
    """Validate output names before any work; returns ``{option: suffix}``."""
    suffixes: dict[str, str] = {}
    if args.samples is not None:
        suffixes["--samples"] = check_output_path(args.samples, SAMPLE_SUFFIXES, "--samples")
    if args.ros is not None:
        suffixes["--ros"] = check_output_path(args.ros, ROS_SUFFIXES, "--ros")
        if suffixes["--ros"] != ".json":
            encode_joint_trajectory({}, suffixes["--ros"], "--ros")  # fails now without PyYAML
    if args.samples is not None and args.ros is not None:
        if Path(args.samples).resolve() == Path(args.ros).resolve():
            raise InputError("--ros: same file as --samples")
    if suffixes:
        sample_times(0.0, args.dt)
        if args.dt < 1e-9 and "--ros" in suffixes:
            raise InputError(f"--dt: {args.dt!r} s is below the 1 ns resolution of ROS time")
    return suffixes


def _write_all(outputs: dict[str, tuple[str, Content]]) -> None:
    """Write every output atomically; if one fails, none is left behind.

    An ``OSError`` (disk full, permissions) becomes a one-line :class:`InputError`
    naming the options, not an internal error.
    """
    try:
        write_files([(path, data, field) for field, (path, data) in outputs.items()])
    except OSError as err:
        fields = "/".join(outputs)
        names = ", ".join(repr(str(path)) for path, _ in outputs.values())
        raise InputError(f"{fields}: cannot write {names}: {err.strerror or err}") from None


def plan_from_args(args: argparse.Namespace) -> Trajectory | OptimalMotion:
    """Load ``args.problem`` (with any limit files) and plan it.

    ``--solver``, ``--seed``, ``--profile``, ``--mode`` and ``--max-snap`` override
    the file's ``solver``, ``seed``, ``profile``, ``modes`` and ``max_snap``.
    """
    modes = [mode_from_spec(text) for text in args.mode or ()]
    loaded = load_problem_with_limits(args.problem, args.joint_limits, args.urdf)
    solver = args.solver or loaded.solver or DEFAULT_SOLVER
    seed = as_seed(args.seed if args.seed is not None else loaded.seed)
    profile = args.profile or loaded.profile or "bezier"
    max_snap = loaded.max_snap if args.max_snap is None else args.max_snap
    if profile != "optimal":
        for flag, given in (("--mode", args.mode), ("--max-snap", args.max_snap)):
            if given:
                raise InputError(f"{flag}: needs --profile optimal")
    return plan_problem(
        loaded.problem,
        solver=solver,
        seed=0 if seed is None else seed,
        profile=profile,
        max_snap=None if max_snap is None else _one_or_per_joint(max_snap),
        modes=tuple(modes) if args.mode else loaded.modes,
    )


def _one_or_per_joint(values: float | list[float]) -> float | list[float]:
    """A snap limit given once applies to every joint."""
    if isinstance(values, list) and len(values) == 1:
        return values[0]
    return values


def run(args: argparse.Namespace) -> int:
    """Run ``beztraj plan``."""
    suffixes = _check_outputs(args)
    traj = plan_from_args(args)
    if suffixes:
        outputs: dict[str, tuple[str, Content]] = {}
        if "--samples" in suffixes:
            data = samples_content(
                traj, args.dt, traj.joint_names, suffixes["--samples"], "--samples"
            )
            outputs["--samples"] = (args.samples, data)
        if "--ros" in suffixes:
            check_document_size(traj.duration, args.dt, traj.n_dof)
            samples = sample_motion(traj, args.dt, traj.joint_names)
            doc = joint_trajectory_from_samples(samples)
            outputs["--ros"] = (args.ros, encode_joint_trajectory(doc, suffixes["--ros"], "--ros"))
        _write_all(outputs)
    if isinstance(traj, OptimalMotion):
        summary, text = optimal_summary, format_optimal_table
        out = json.dumps(summary(traj), allow_nan=False) if args.json else text(traj)
    else:
        out = json.dumps(trajectory_summary(traj), allow_nan=False) if args.json else ""
        out = out or format_table(traj)
    sys.stdout.write(out + "\n")
    return 0
