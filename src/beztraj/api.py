"""The public entry points: :func:`plan` and :func:`plan_problem`.

This module sits above everything it calls: the planner (problem -> shape solver
-> synchronization -> trajectory, :mod:`beztraj.planner`), input shaping
(:mod:`beztraj.shaping`) and the ``optimal`` profile family
(:mod:`beztraj.optimal`); nothing in the package imports it back.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from typing import TYPE_CHECKING, Literal, overload

import numpy as np
from numpy.typing import ArrayLike

from beztraj._types import FloatArray
from beztraj.errors import InputError
from beztraj.limits import RobotProblem, check_position_extremes, robot_problem
from beztraj.modes import Mode, as_modes
from beztraj.optimal.planner import check_profile, plan_optimal
from beztraj.optimal.trajectory import OptimalMotion
from beztraj.planner import DEFAULT_SOLVER, plan_validated
from beztraj.planner import plan_problem as plan_bezier
from beztraj.problem import Problem, as_seed, check_problem
from beztraj.solvers import APSOSettings
from beztraj.trajectory import Trajectory

if TYPE_CHECKING:
    from beztraj.shaping import ShapedTrajectory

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
    profile: str = "bezier",
    max_snap: ArrayLike | None = None,
    modes: Iterable[Mode] | Mode | None = (),
) -> Trajectory | ShapedTrajectory | OptimalMotion:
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

    profile : {"bezier", "optimal"}
        ``"bezier"`` (default): the paper's 10th-order Bezier profile.
        ``"optimal"`` (beyond the paper): the time-optimal motion of linear-jerk
        segments, the 7-segment profile without ``max_snap`` and ``modes``
        (Ruckig's duration), see :func:`beztraj.optimal.plan_optimal`.
    max_snap : array_like, shape (n_dof,) or scalar, optional
        With ``profile="optimal"``: a snap limit (units/s⁴), so the jerk is continuous.
    modes : sequence of Mode, optional
        Vibration modes the motion must leave at rest (:class:`beztraj.Mode`). With
        ``profile="optimal"`` any number, each with its frequency band; with the
        Bezier profile one mode, given to ``shaper`` (instead of
        ``natural_frequency`` and ``damping_ratio``).

    Returns
    -------
    Trajectory, ShapedTrajectory or OptimalMotion
        Certified: every reported peak is the supremum over the continuous motion
        and is within the limits. With ``shaper``, a
        :class:`~beztraj.shaping.ShapedTrajectory`; with ``profile="optimal"``, an
        :class:`~beztraj.optimal.trajectory.OptimalMotion`.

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
    >>> round(plan([0.0], [0.8], [1.24], [6.0], [80.0], profile="optimal").duration, 6)
    0.926828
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
    if check_profile(profile) == "optimal":
        _check_optimal_options(problem, solver, rng, apso, shaper, natural_frequency, damping_ratio)
        motion = plan_optimal(problem, max_snap=max_snap, modes=modes, sync=sync)
        if robot.min_position is not None and robot.max_position is not None:
            # With modes or a snap limit the optimum need not be monotone: a joint whose
            # certified range leaves its bounds is planned again with the shaped profile,
            # which never overshoots (the others re-solved at the new common duration
            # may in turn need it); the final range is checked.
            monotone: frozenset[int] = frozenset()
            for _ in range(problem.n_dof):
                lowest, highest = motion.position_range
                outside = (lowest < robot.min_position) | (highest > robot.max_position)
                more = frozenset(int(k) for k in np.flatnonzero(outside)) - monotone
                if not more:  # in bounds, or a monotone joint still outside (refused below)
                    break
                monotone |= more
                motion = plan_optimal(
                    problem, max_snap=max_snap, modes=modes, sync=sync, monotone=monotone
                )
            _check_extremes(robot, *motion.position_range)
        return motion
    if max_snap is not None:
        raise InputError("max_snap: only with profile 'optimal'")
    mode = _shaper_mode(modes, shaper, natural_frequency)
    if mode is not None:
        natural_frequency, damping_ratio = mode.natural_frequency, mode.damping_ratio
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
    from beztraj.shaping import plan_shaped  # lazy: a plain plan needs no shaper code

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
    # A shaped motion stays between its rest points (a convex combination of
    # monotone copies); its certified extremes are checked against the bounds
    # as well, so a profile that could overshoot would be refused here.
    if robot.min_position is not None:
        lowest, highest = shaped.position_extremes
        _check_extremes(robot, lowest, highest)
    return shaped


def _check_extremes(robot: RobotProblem, lowest: FloatArray, highest: FloatArray) -> None:
    """Refuse a motion whose certified position range leaves the robot's bounds."""
    if robot.max_position is not None and robot.min_position is not None:
        check_position_extremes(
            lowest, highest, robot.min_position, robot.max_position, robot.problem.joint_names
        )


def _check_optimal_options(
    problem: Problem,
    solver: str,
    rng: np.random.Generator | None,
    apso: APSOSettings | None,
    shaper: str | None,
    natural_frequency: float | None,
    damping_ratio: float | None,
) -> None:
    """Refuse what the ``optimal`` family cannot honour (it never drops an option)."""
    if shaper is not None:
        raise InputError("shaper: not used with profile 'optimal' (give the mode in modes=)")
    mode_numbers = (("natural_frequency", natural_frequency), ("damping_ratio", damping_ratio))
    for name, number in mode_numbers:
        if number is not None:
            raise InputError(f"{name}: not used with profile 'optimal' (give modes=[Mode(...)])")
    if solver != DEFAULT_SOLVER:
        raise InputError(
            f"solver: {solver!r} is a shape solver of the Bezier profile; profile 'optimal' "
            "has none (leave solver at its default)"
        )
    for name, value in (("rng", rng), ("apso", apso)):
        if value is not None:
            raise InputError(f"{name}: only used with solver='apso' of the Bezier profile")
    if problem.has_infinite_limit:
        raise InputError(
            "max_velocity, max_acceleration, max_jerk: 'inf' (no limit) is not supported "
            "with profile 'optimal'; give finite limits"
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


def _shaper_mode(
    modes: Iterable[Mode] | Mode | None, shaper: str | None, natural_frequency: float | None
) -> Mode | None:
    """The one mode a Bezier plan's shaper takes from ``modes``, or ``None`` if none is given."""
    if modes is None or (type(modes) is tuple and not modes):
        return None
    given = as_modes(modes)
    if not given:
        return None
    if shaper is None:
        raise InputError("modes: need profile='optimal' or a shaper ('zv', 'zvd') for 'bezier'")
    if len(given) != 1:
        raise InputError(f"modes: a shaper takes one mode, got {len(given)}")
    if natural_frequency is not None:
        raise InputError("natural_frequency: give the mode once (modes or natural_frequency)")
    if given[0].tolerance != 0.0 or given[0].joints is not None:
        raise InputError(
            "modes[0]: a shaper takes a nominal mode for every joint (no tolerance, no joints);"
            " use profile='optimal'"
        )
    return given[0]


@overload
def plan_problem(
    problem: Problem,
    *,
    solver: str = ...,
    seed: int | None = ...,
    rng: np.random.Generator | None = ...,
    apso: APSOSettings | None = ...,
    sync: str = ...,
    profile: Literal["bezier"] = ...,
) -> Trajectory: ...


@overload
def plan_problem(
    problem: Problem,
    *,
    solver: str = ...,
    seed: int | None = ...,
    rng: np.random.Generator | None = ...,
    apso: APSOSettings | None = ...,
    sync: str = ...,
    profile: str,
    max_snap: ArrayLike | None = ...,
    modes: Iterable[Mode] | Mode | None = ...,
) -> Trajectory | OptimalMotion: ...


def plan_problem(
    problem: Problem,
    *,
    solver: str = DEFAULT_SOLVER,
    seed: int | None = 0,
    rng: np.random.Generator | None = None,
    apso: APSOSettings | None = None,
    sync: str = "time",
    profile: str = "bezier",
    max_snap: ArrayLike | None = None,
    modes: Iterable[Mode] | Mode | None = (),
) -> Trajectory | OptimalMotion:
    """:func:`plan` for an already validated :class:`~beztraj.problem.Problem` (no shaper).

    ``solver``, ``seed``, ``rng`` and ``apso`` apply to the Bezier profile;
    ``max_snap`` and ``modes`` to ``profile="optimal"`` only.

    Examples
    --------
    >>> from beztraj.problem import make_problem
    >>> p = make_problem([0.0], [0.8], [1.24], [6.0], [80.0])
    >>> round(plan_problem(p).duration, 5), round(plan_problem(p, profile="optimal").duration, 5)
    (0.97799, 0.92683)
    """
    if check_profile(profile) == "optimal":
        # A problem built directly (not by make_problem) is validated first.
        return plan_optimal(check_problem(problem), max_snap=max_snap, modes=modes, sync=sync)
    if max_snap is not None:
        raise InputError("max_snap: only with profile 'optimal'")
    if as_modes(modes):
        raise InputError("modes: need profile='optimal' (plan_problem has no shaper)")
    return plan_bezier(problem, solver=solver, seed=seed, rng=rng, apso=apso, sync=sync)
