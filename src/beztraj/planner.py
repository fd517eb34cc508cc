"""The public planning entry point: problem -> shape solver -> synchronization -> trajectory."""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike

from beztraj import profile
from beztraj.errors import InputError
from beztraj.limits import finite_equivalent_limits, robot_problem
from beztraj.problem import Problem, as_seed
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
        The mode's damping ratio, ``0 <= xi < 1``; default 0, only with ``shaper``.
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
    problem = robot_problem(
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
    ).problem
    if shaper is None:
        for name, value in (
            ("natural_frequency", natural_frequency),
            ("damping_ratio", damping_ratio),
        ):
            if value is not None:
                raise InputError(f"{name}: only used with shaper; give shaper='zv' or 'zvd'")
        return plan_problem(problem, solver=solver, seed=seed, rng=rng, apso=apso, sync=sync)
    # Imported here: shaping needs scipy.optimize, which plain plans do not.
    from beztraj.shaping import plan_shaped

    _check_shaped_options(solver, seed, rng, apso, sync)
    if natural_frequency is None:
        raise InputError("natural_frequency: required with shaper (rad/s)")
    return plan_shaped(
        problem.start,
        problem.goal,
        problem.max_velocity,
        problem.max_acceleration,
        problem.max_jerk,
        shaper=shaper,
        natural_frequency=natural_frequency,
        damping_ratio=0.0 if damping_ratio is None else damping_ratio,
    )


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


def plan_problem(
    problem: Problem,
    *,
    solver: str = DEFAULT_SOLVER,
    seed: int | None = 0,
    rng: np.random.Generator | None = None,
    apso: APSOSettings | None = None,
    sync: str = "time",
) -> Trajectory:
    """:func:`plan` for an already validated :class:`~beztraj.problem.Problem`."""
    if solver not in SOLVERS:
        raise InputError(f"solver: unknown solver {solver!r}; choose one of {', '.join(SOLVERS)}")
    if sync not in SYNC_MODES:
        raise InputError(f"sync: unknown mode {sync!r}; choose one of {', '.join(SYNC_MODES)}")
    if rng is not None and not isinstance(rng, np.random.Generator):
        raise InputError(f"rng: must be a numpy.random.Generator, got {type(rng).__name__}")
    seed = as_seed(seed)
    distance = np.abs(problem.displacement)
    velocity, acceleration, jerk = problem.max_velocity, problem.max_acceleration, problem.max_jerk
    if problem.has_infinite_limit:  # "no limit": a finite stand-in that never binds
        velocity, acceleration, jerk = finite_equivalent_limits(
            distance, velocity, acceleration, jerk
        )
    limits = JointLimits(distance, velocity, acceleration, jerk)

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
