"""The public entry points: :func:`plan` and :func:`plan_problem`.

This module sits above everything it calls: the planner (problem -> shape solver
-> synchronization -> trajectory, :mod:`beztraj.planner`) and input shaping
(:mod:`beztraj.shaping`); nothing in the package imports it back.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from numpy.typing import ArrayLike

from beztraj.errors import InputError
from beztraj.limits import check_position_extremes, robot_problem
from beztraj.planner import DEFAULT_SOLVER, plan_problem, plan_validated
from beztraj.problem import as_seed
from beztraj.shaping import ShapedTrajectory, plan_shaped
from beztraj.solvers import APSOSettings
from beztraj.trajectory import Trajectory

__all__ = ["DEFAULT_SOLVER", "plan", "plan_problem"]


def plan(
    start: ArrayLike,
    goal: ArrayLike,
    max_velocity: ArrayLike,
    max_acceleration: ArrayLike,
    max_jerk: ArrayLike,
    *,
    solver: str = DEFAULT_SOLVER,
    seed: int | None = 0,
    rng: np.random.Generator | None = None,
    joint_names: Sequence[str] | None = None,
    apso: APSOSettings | None = None,
    sync: str = "time",
    shaper: str | None = None,
    natural_frequency: float | None = None,
    damping_ratio: float | None = None,
    min_position: ArrayLike | None = None,
    max_position: ArrayLike | None = None,
    velocity_scaling: float = 1.0,
    acceleration_scaling: float = 1.0,
) -> Trajectory | ShapedTrajectory:
    """Plan a smooth, time-optimal, time-synchronized rest-to-rest trajectory.

    Parameters
    ----------
    start, goal : array_like, shape (n_dof,)
        Joint positions (rad, m, ...).
    max_velocity, max_acceleration, max_jerk : array_like, shape (n_dof,), or float
        Limits > 0 (units/s, units/s², units/s³); a scalar applies to every joint.
        ``inf`` means no limit, as long as each joint keeps one finite limit.
    solver : {"exact", "apso"}
        Shape solver: ``"exact"`` (default) is the deterministic global optimum of
        eq 14 (:mod:`beztraj.solvers.exact`); ``"apso"`` is the paper's
        accelerated PSO (eq 17).
    seed : int or None
        Seed of APSO's generator (ignored when ``rng`` is given; unused by
        ``"exact"``).
    rng : numpy.random.Generator, optional
        Generator to draw from instead of ``default_rng(seed)``.
    joint_names : sequence of str, optional
        Names for tables and files; default ``j1 .. jN``.
    apso : APSOSettings, optional
        APSO settings; default the paper's (50 particles, 30 iterations).
    sync : {"time", "phase"}
        ``"time"`` (the paper's, eq 18-20): each joint keeps its own optimal shape,
        stretched to the slowest joint. ``"phase"``: all joints share the one shape
        that minimizes the common duration, so the joint-space path is a straight
        line (see :mod:`beztraj.sync`).
    shaper : {None, "zv", "zvd"}
        Beyond the paper: convolve the motion with a ZV or ZVD input shaper
        (Singer & Seering 1990) for the mode ``natural_frequency``, re-optimized so
        that the *shaped* motion is time-minimal within the limits
        (see :func:`beztraj.shaping.plan_shaped`).
    natural_frequency : float, optional
        The mode's undamped natural frequency, rad/s; required with ``shaper``.
    damping_ratio : float, optional
        The mode's damping ratio, ``0 <= xi <= 0.99``; default 0, only with ``shaper``.
    min_position, max_position : array_like, shape (n_dof,), or float, optional
        Position bounds (``-inf``/``inf`` or ``None`` for none): a start or goal
        outside them is an error naming the joint. Every motion of the Bezier
        family is monotone in each joint between its two rest points, so the whole
        motion then stays inside (see :mod:`beztraj.limits`).
    velocity_scaling, acceleration_scaling : float
        MoveIt-style factors in ``(0, 1]`` of the velocity and acceleration limits
        (jerk is not scaled).

    Returns
    -------
    Trajectory or ShapedTrajectory
        Certified: every reported peak is the supremum over the continuous motion
        and is within the limits. With ``shaper``, a
        :class:`~beztraj.shaping.ShapedTrajectory`.

    Raises
    ------
    ValueError
        (:class:`~beztraj.errors.InputError`) naming the bad field.

    Examples
    --------
    >>> traj = plan([0.0], [1.0], [1.0], [2.0], [5.0])
    >>> round(traj.duration, 5)
    2.06948
    >>> q, qd, qdd, qddd = traj.at_time(traj.duration)
    >>> q.tolist(), qd.tolist()
    ([1.0], [0.0])
    """
    robot = robot_problem(
        start,
        goal,
        max_velocity,
        max_acceleration,
        max_jerk,
        joint_names,
        min_position=min_position,
        max_position=max_position,
        velocity_scaling=velocity_scaling,
        acceleration_scaling=acceleration_scaling,
    )
    problem = robot.problem
    if shaper is None:
        for name, value in (
            ("natural_frequency", natural_frequency),
            ("damping_ratio", damping_ratio),
        ):
            if value is not None:
                raise InputError(f"{name}: only used with shaper; give shaper='zv' or 'zvd'")
        return plan_validated(problem, solver=solver, seed=seed, rng=rng, apso=apso, sync=sync)
    _check_shaped_options(solver, seed, rng, apso, sync)
    if natural_frequency is None:
        raise InputError("natural_frequency: required with shaper (rad/s)")
    shaped = plan_shaped(
        problem.start,
        problem.goal,
        problem.max_velocity,
        problem.max_acceleration,
        problem.max_jerk,
        shaper=shaper,
        natural_frequency=natural_frequency,
        damping_ratio=0.0 if damping_ratio is None else damping_ratio,
        joint_names=problem.joint_names,
    )
    if robot.min_position is not None and robot.max_position is not None:
        # A shaped motion stays between its rest points (a convex combination of
        # monotone copies); its certified extremes are checked against the bounds
        # as well, so a profile that could overshoot would be refused here.
        lowest, highest = shaped.position_extremes
        check_position_extremes(
            lowest, highest, robot.min_position, robot.max_position, problem.joint_names
        )
    return shaped


def _check_shaped_options(
    solver: str,
    seed: int | None,
    rng: np.random.Generator | None,
    apso: APSOSettings | None,
    sync: str,
) -> None:
    """Refuse the options a shaped plan cannot honour (it never drops one silently).

    The shaped planner re-optimizes every joint's shape for the shaped time itself
    (Nelder-Mead on certified shaped peaks, from the exact solver's plan), so
    ``solver="apso"``, ``rng`` and ``apso`` would have no effect, and the per-joint
    shapes cannot be one shared shape (``sync="phase"``). ``seed`` is validated and,
    as with ``solver="exact"``, unused.
    """
    as_seed(seed)
    if solver != DEFAULT_SOLVER:
        raise InputError(
            f"solver: {solver!r} is not used with shaper (the shaped plan re-optimizes "
            f"each joint's shape itself); use solver={DEFAULT_SOLVER!r}"
        )
    for name, value in (("rng", rng), ("apso", apso)):
        if value is not None:
            raise InputError(f"{name}: only used with solver='apso', which shaper does not use")
    if sync != "time":
        raise InputError(
            f"sync: {sync!r} is not available with shaper (each joint's shaped shape is "
            "re-optimized on its own); use sync='time'"
        )
