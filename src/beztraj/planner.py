"""The public planning entry point: problem -> shape solver -> synchronization -> trajectory."""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike

from beztraj import profile
from beztraj.errors import InputError
from beztraj.problem import Problem, as_seed, check_problem, make_problem
from beztraj.solvers import (
    SOLVERS,
    APSOSettings,
    JointLimits,
    ShapeSolution,
    solve_apso,
    solve_exact,
)
from beztraj.sync import SYNC_MODES, phase_limits, time_synchronize
from beztraj.trajectory import Trajectory

if TYPE_CHECKING:
    from beztraj.shaping import ShapedTrajectory

__all__ = ["DEFAULT_SOLVER", "plan", "plan_problem"]

#: Solver used when none is named (by ``plan``, ``beztraj plan`` and ``beztraj paper``).
DEFAULT_SOLVER = "exact"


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
        # Imported here: shaping needs scipy.optimize, which plain plans do not.
        from beztraj.shaping import plan_shaped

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
    return _plan_checked(problem, solver=solver, seed=seed, rng=rng, apso=apso, sync=sync)


def plan_problem(
    problem: Problem,
    *,
    solver: str = DEFAULT_SOLVER,
    seed: int | None = 0,
    rng: np.random.Generator | None = None,
    apso: APSOSettings | None = None,
    sync: str = "time",
) -> Trajectory:
    """:func:`plan` for a :class:`~beztraj.problem.Problem`.

    A problem built directly (not by :func:`~beztraj.problem.make_problem`) is
    validated first, so a NaN or out-of-range field is an
    :class:`~beztraj.errors.InputError` here too.
    """
    return _plan_checked(
        check_problem(problem), solver=solver, seed=seed, rng=rng, apso=apso, sync=sync
    )


def _plan_checked(
    problem: Problem,
    *,
    solver: str,
    seed: int | None,
    rng: np.random.Generator | None,
    apso: APSOSettings | None,
    sync: str,
) -> Trajectory:
    """:func:`plan_problem` for a problem that :func:`make_problem` built."""
    if apso is not None and not isinstance(apso, APSOSettings):
        raise InputError(f"apso: must be an APSOSettings, got {type(apso).__name__}")
    if not isinstance(solver, str) or solver not in SOLVERS:
        raise InputError(f"solver: unknown solver {solver!r}; choose one of {', '.join(SOLVERS)}")
    if not isinstance(sync, str) or sync not in SYNC_MODES:
        raise InputError(f"sync: unknown mode {sync!r}; choose one of {', '.join(SYNC_MODES)}")
    if rng is not None and not isinstance(rng, np.random.Generator):
        raise InputError(f"rng: must be a numpy.random.Generator, got {type(rng).__name__}")
    seed = as_seed(seed)
    limits = JointLimits(
        distance=np.abs(problem.displacement),
        max_velocity=problem.max_velocity,
        max_acceleration=problem.max_acceleration,
        max_jerk=problem.max_jerk,
    )

    def solve(joints: JointLimits) -> ShapeSolution:
        if solver == "exact":
            return solve_exact(joints)
        # Only the stochastic solver needs a generator (building one costs ~20 us).
        return solve_apso(joints, rng if rng is not None else np.random.default_rng(seed), apso)

    if sync == "phase" and np.any(limits.distance > 0.0):
        solution = _share_shape(solve(phase_limits(limits)), limits)
    else:
        solution = solve(limits)
    duration, factors = time_synchronize(solution.durations)
    return Trajectory(problem, solution, duration, factors, solver, sync)


def _share_shape(shared: ShapeSolution, limits: JointLimits) -> ShapeSolution:
    """Give every joint the one shape of ``shared`` (phase synchronization).

    Each joint's duration is then its own eq-14 time with that shape; the slowest
    one is the virtual joint's duration.
    """
    n = limits.distance.size
    peaks = np.repeat(shared.normalized_peaks, n, axis=1)
    durations = profile.duration_from_peaks(
        peaks, limits.distance, limits.max_velocity, limits.max_acceleration, limits.max_jerk
    )
    return ShapeSolution(
        m_t=np.full(n, shared.m_t[0]),
        m_p=np.full(n, shared.m_p[0]),
        durations=np.where(limits.distance > 0.0, durations, 0.0),
        normalized_peaks=peaks,
        evaluations=shared.evaluations,
        cost_history=shared.cost_history,
        best_path=shared.best_path,
    )
