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
from beztraj.planner import DEFAULT_SOLVER, plan_problem
from beztraj.problem import make_problem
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
    damping_ratio: float = 0.0,
) -> Trajectory | ShapedTrajectory:
    """Plan a smooth, time-optimal, time-synchronized rest-to-rest trajectory.

    Parameters
    ----------
    start, goal : array_like, shape (n_dof,)
        Joint positions (rad, m, ...).
    max_velocity, max_acceleration, max_jerk : array_like, shape (n_dof,)
        Limits > 0 (units/s, units/s², units/s³).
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
    damping_ratio : float
        The mode's damping ratio, ``0 <= xi < 1``.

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
    if shaper is not None:
        if natural_frequency is None:
            raise InputError("natural_frequency: required with shaper (rad/s)")
        return plan_shaped(
            start,
            goal,
            max_velocity,
            max_acceleration,
            max_jerk,
            shaper=shaper,
            natural_frequency=natural_frequency,
            damping_ratio=damping_ratio,
        )
    problem = make_problem(start, goal, max_velocity, max_acceleration, max_jerk, joint_names)
    return plan_problem(problem, solver=solver, seed=seed, rng=rng, apso=apso, sync=sync)
