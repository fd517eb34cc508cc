"""``beztraj plan PROBLEM``: plan a problem file, print a table or JSON, write files.

Outputs: ``--samples FILE.csv|.json|.npz`` (see :mod:`beztraj.io.export`) and
``--ros FILE.yaml|.json`` (see :mod:`beztraj.io.ros`), both sampled every ``--dt``
s (``--uniform``: equal intervals, for fixed-rate streamers). Limits, position
bounds and joint names may also come from ``--joint-limits joint_limits.yaml``
(MoveIt) and ``--urdf robot.urdf``: for each joint and quantity the tightest of
the problem file and the robot files wins. The joint order is the problem's
``joint_names``, else the URDF's; a YAML mapping's key order is never one.
``--velocity-scaling`` / ``--acceleration-scaling`` scale the limits as MoveIt
does (default: the YAML's ``default_*_scaling_factor``). A problem file with
``waypoints`` plans a motion that stops at each. Everything is validated before
planning, and the files are written only once every output is ready, each
atomically, so a failure leaves no file, complete or partial.
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import sys
from pathlib import Path
from typing import Any

import numpy as np

from beztraj.api import DEFAULT_SOLVER, plan
from beztraj.cli.plan_output import CliPlan, format_table, motion_summary, trajectory_summary
from beztraj.errors import InputError, renamed_field
from beztraj.io.atomic import Content, write_files
from beztraj.io.export import SAMPLE_SUFFIXES, check_output_path, sample_motion, samples_content
from beztraj.io.moveit import LimitsFile, load_joint_limits, merge_limits, scaling_defaults
from beztraj.io.optimal_input import PROFILES, mode_from_options, mode_from_spec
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
from beztraj.limits import check_scaling, robot_problem
from beztraj.modes import Mode
from beztraj.motion import Motion, sample_times
from beztraj.problem import as_seed
from beztraj.solvers import SOLVERS
from beztraj.sync import SYNC_MODES
from beztraj.waypoints import plan_waypoints

__all__ = [
    "CliPlan",
    "add_problem_arguments",
    "format_table",
    "load_problem_with_limits",
    "motion_summary",
    "plan_from_args",
    "register",
    "trajectory_summary",
]

#: Input shapers the command line offers (:mod:`beztraj.shaping`).
_SHAPERS = ("zv", "zvd")
#: The planner's fields the command line can set, and the options that set them.
_FIELD_OPTIONS = {"max_snap": "--max-snap", "shaper": "--shaper", "modes": "--mode"}


def _seed(text: str) -> int:
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"must be a non-negative integer, got {text!r}") from None
    if value < 0:
        raise argparse.ArgumentTypeError(f"must be a non-negative integer, got {value}")
    return value


def _float(text: str) -> float:
    try:
        return float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"must be a number, got {text!r}") from None


def _positive_float(text: str) -> float:
    value = _float(text)
    if not value > 0.0 or value == float("inf"):
        raise argparse.ArgumentTypeError(f"must be a finite number > 0, got {text!r}")
    return value


def _scaling(text: str) -> float:
    try:
        return check_scaling("value", _float(text))
    except InputError:
        raise argparse.ArgumentTypeError(f"must be in (0, 1], got {text!r}") from None


def add_problem_arguments(p: argparse.ArgumentParser) -> None:
    """Add PROBLEM and the planning options that ``plan`` and ``plot`` share to ``p``.

    These are the inputs :func:`plan_from_args` reads: ``--solver``, ``--seed``,
    ``--sync``, ``--shaper``, ``--natural-frequency``, ``--damping-ratio``,
    ``--joint-limits``, ``--urdf``, ``--velocity-scaling``,
    ``--acceleration-scaling``, ``--profile``, ``--mode`` and ``--max-snap``.
    """
    p.add_argument("problem", metavar="PROBLEM", help="problem file, .toml or .json")
    p.add_argument("--solver", choices=SOLVERS, help="shape solver (overrides the file)")
    p.add_argument("--seed", type=_seed, help="random seed (overrides the file)")
    p.add_argument(
        "--sync",
        choices=SYNC_MODES,
        default="time",
        help="time: each joint its own shape (the paper's); phase: one shared shape, "
        "a straight line in joint space (default time)",
    )
    p.add_argument(
        "--shaper",
        choices=_SHAPERS,
        help="input shaper for one vibration mode (needs --natural-frequency or --mode)",
    )
    p.add_argument(
        "--natural-frequency",
        type=_float,
        metavar="W",
        help="the mode's undamped natural frequency, rad/s (with --shaper)",
    )
    p.add_argument(
        "--damping-ratio",
        type=_float,
        metavar="Z",
        help="the mode's damping ratio, 0 <= Z <= 0.99 (with --shaper; default 0)",
    )
    p.add_argument(
        "--joint-limits",
        metavar="YAML",
        help="MoveIt joint_limits.yaml: limits and position bounds by joint name "
        "(the tightest of it, --urdf and PROBLEM wins)",
    )
    p.add_argument(
        "--urdf",
        metavar="URDF",
        help="URDF: velocity limits, position bounds and the joint order "
        "(acceleration and jerk from PROBLEM or --joint-limits)",
    )
    p.add_argument(
        "--velocity-scaling",
        type=_scaling,
        metavar="F",
        help="scale the velocity limits by F in (0, 1] "
        "(default: the YAML's default_velocity_scaling_factor, else 1)",
    )
    p.add_argument(
        "--acceleration-scaling",
        type=_scaling,
        metavar="F",
        help="scale the acceleration limits by F in (0, 1] "
        "(default: the YAML's default_acceleration_scaling_factor, else 1)",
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
        "ratio, relative band (repeatable; replaces the file's modes); with --shaper: "
        "the shaper's mode, FREQ[:DAMPING] (instead of --natural-frequency)",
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
        help="sample period of --samples and --ros, s (default 0.001)",
    )
    p.add_argument(
        "--uniform",
        action="store_true",
        help="equal sample intervals for --samples and --ros: the last sample at "
        "ceil(T/dt)*dt holds the goal at rest (for fixed-rate streamers)",
    )
    p.set_defaults(run=run)


def load_problem_with_limits(
    path: str | Path,
    joint_limits: str | Path | None = None,
    urdf: str | Path | None = None,
) -> ProblemFile:
    """Load a problem file whose limits, bounds and joint names may come from robot files.

    Parameters
    ----------
    path : str or Path
        Problem file (.toml or .json); with limit files, its ``max_*`` keys may be
        absent for the joints and limits the files cover.
    joint_limits : str or Path, optional
        MoveIt ``joint_limits.yaml`` (joints by name; never a joint order).
    urdf : str or Path, optional
        URDF: velocity limits, position bounds, and the joint order when the
        problem has no ``joint_names``.

    Returns
    -------
    ProblemFile
        For each joint and quantity the tightest of the problem file and the robot
        files; the YAML's scaling defaults in ``velocity_scaling`` and
        ``acceleration_scaling``.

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
    loaded = problem_from_mapping(merge_limits(document, files))
    velocity, acceleration = scaling_defaults(files)
    return dataclasses.replace(loaded, velocity_scaling=velocity, acceleration_scaling=acceleration)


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
    if not suffixes:
        for option, given in (("--dt", args.dt is not None), ("--uniform", args.uniform)):
            if given:
                raise InputError(f"{option}: only used with --samples or --ros")
        return suffixes
    if args.dt is None:
        args.dt = 0.001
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


def _cli_modes(args: argparse.Namespace) -> list[Mode]:
    """The modes of ``--mode`` and (with ``--shaper``) ``--natural-frequency``/``--damping-ratio``.

    Each a :class:`~beztraj.modes.Mode` (the one validation); a shaper takes one nominal mode.
    """
    modes = [mode_from_spec(text) for text in args.mode or ()]
    if args.shaper is None:
        for option, value in (
            ("--natural-frequency", args.natural_frequency),
            ("--damping-ratio", args.damping_ratio),
        ):
            if value is not None:
                raise InputError(f"{option}: only used with --shaper")
        return modes
    if args.natural_frequency is None:
        if args.damping_ratio is not None:
            raise InputError("--damping-ratio: only used with --natural-frequency")
        if not modes:
            return modes  # the file's [[modes]], checked once it is loaded
    elif modes:
        raise InputError("--mode: give the shaper's mode once (--mode or --natural-frequency)")
    else:
        options = {"natural_frequency": "--natural-frequency", "damping_ratio": "--damping-ratio"}
        modes = [mode_from_options(args.natural_frequency, args.damping_ratio, options)]
    if len(modes) != 1 or not modes[0].is_nominal:
        raise InputError("--mode: a shaper takes one nominal mode, FREQ[:DAMPING]")
    return modes


def plan_from_args(args: argparse.Namespace) -> CliPlan:
    """Load ``args.problem`` (with any robot files) and plan it, as :func:`beztraj.plan` does.

    ``--solver``, ``--seed``, ``--profile``, ``--mode`` and ``--max-snap`` override
    the file's ``solver``, ``seed``, ``profile``, ``modes`` and ``max_snap``;
    ``--velocity-scaling`` / ``--acceleration-scaling`` override the YAML's
    defaults. A file with ``waypoints`` goes to :func:`beztraj.plan_waypoints`.
    """
    modes = _cli_modes(args)
    loaded = load_problem_with_limits(args.problem, args.joint_limits, args.urdf)
    if args.shaper is not None and not modes and not loaded.modes:
        raise InputError("--natural-frequency: required with --shaper (rad/s), or --mode")
    problem = loaded.problem
    solver = args.solver or loaded.solver or DEFAULT_SOLVER
    seed = as_seed(args.seed if args.seed is not None else loaded.seed)
    velocity_scaling = args.velocity_scaling or loaded.velocity_scaling or 1.0
    acceleration_scaling = args.acceleration_scaling or loaded.acceleration_scaling or 1.0
    profile = args.profile or loaded.profile or "bezier"
    max_snap = loaded.max_snap if args.max_snap is None else args.max_snap
    if profile != "optimal":
        for flag, given in (
            ("--mode", args.mode and args.shaper is None),
            ("--max-snap", args.max_snap),
        ):
            if given:
                raise InputError(f"{flag}: needs --profile optimal")
    options: dict[str, Any] = {
        "solver": solver,
        "seed": 0 if seed is None else seed,
        "joint_names": problem.joint_names,
        "sync": args.sync,
        "shaper": args.shaper,
        "min_position": loaded.min_position,
        "max_position": loaded.max_position,
        "velocity_scaling": velocity_scaling,
        "acceleration_scaling": acceleration_scaling,
        "profile": profile,
        "max_snap": None if max_snap is None else _one_or_per_joint(max_snap),
        "modes": tuple(modes) if modes else loaded.modes,
    }
    limits = (problem.max_velocity, problem.max_acceleration, problem.max_jerk)
    motion: Motion
    # A field the command line set is named by its option (one the file set, by its key).
    given = {"max_snap": args.max_snap is not None, "shaper": args.shaper is not None}
    given["modes"] = bool(modes)
    options_used = {field: _FIELD_OPTIONS[field] for field, set_here in given.items() if set_here}
    try:
        if loaded.waypoints is None:
            motion = plan(problem.start, problem.goal, *limits, **options)
        else:
            motion = plan_waypoints(loaded.waypoints, *limits, **options)
    except InputError as err:
        raise renamed_field(err, options_used) from None
    # The limits and bounds the planner applied (the same function plan() calls).
    used = robot_problem(
        problem.start,
        problem.goal,
        *limits,
        problem.joint_names,
        min_position=loaded.min_position,
        max_position=loaded.max_position,
        velocity_scaling=velocity_scaling,
        acceleration_scaling=acceleration_scaling,
    )
    n = problem.n_dof
    scaled = used.problem
    return CliPlan(
        motion,
        problem.joint_names,
        np.stack([scaled.max_velocity, scaled.max_acceleration, scaled.max_jerk]),
        used.min_position if used.min_position is not None else np.full(n, -np.inf),
        used.max_position if used.max_position is not None else np.full(n, np.inf),
        solver,
        args.sync,
        args.shaper,
        velocity_scaling,
        acceleration_scaling,
        profile,
    )


def _one_or_per_joint(values: float | list[float]) -> float | list[float]:
    """A snap limit given once applies to every joint."""
    if isinstance(values, list) and len(values) == 1:
        return values[0]
    return values


def run(args: argparse.Namespace) -> int:
    """Run ``beztraj plan``."""
    suffixes = _check_outputs(args)
    result = plan_from_args(args)
    if suffixes:
        outputs: dict[str, tuple[str, Content]] = {}
        motion, names = result.motion, result.joint_names
        if "--samples" in suffixes:
            data = samples_content(
                motion, args.dt, names, suffixes["--samples"], "--samples", args.uniform
            )
            outputs["--samples"] = (args.samples, data)
        if "--ros" in suffixes:
            check_document_size(motion.duration + args.dt, args.dt, motion.n_dof)
            samples = sample_motion(motion, args.dt, names, args.uniform)
            doc = joint_trajectory_from_samples(samples)
            outputs["--ros"] = (args.ros, encode_joint_trajectory(doc, suffixes["--ros"], "--ros"))
        _write_all(outputs)
    if args.json:
        sys.stdout.write(json.dumps(motion_summary(result), allow_nan=False) + "\n")
    else:
        sys.stdout.write(format_table(result) + "\n")
    return 0
