"""Planning a validated problem: shape solver -> synchronization -> trajectory."""

from __future__ import annotations

import numpy as np

from beztraj.errors import InputError
from beztraj.problem import Problem, as_seed, check_problem
from beztraj.solvers import (
    SOLVERS,
    APSOSettings,
    ShapeSolution,
    solve_apso,
    solve_exact,
)
from beztraj.sync import SYNC_MODES, phase_limits, share_shape, time_synchronize
from beztraj.timing import JointMoves
from beztraj.trajectory import Trajectory

__all__ = ["DEFAULT_SOLVER", "plan_problem", "plan_validated"]

#: Solver used when none is named (by ``plan``, ``beztraj plan`` and ``beztraj paper``).
DEFAULT_SOLVER = "exact"


def plan_problem(
    problem: Problem,
    *,
    solver: str = DEFAULT_SOLVER,
    seed: int | None = 0,
    rng: np.random.Generator | None = None,
    apso: APSOSettings | None = None,
    sync: str = "time",
) -> Trajectory:
    """:func:`beztraj.api.plan` for a :class:`~beztraj.problem.Problem`.

    A problem built directly (not by :func:`~beztraj.problem.make_problem`) is
    validated first, so a NaN or out-of-range field is an
    :class:`~beztraj.errors.InputError` here too.
    """
    return plan_validated(
        check_problem(problem), solver=solver, seed=seed, rng=rng, apso=apso, sync=sync
    )


def plan_validated(
    problem: Problem,
    *,
    solver: str = DEFAULT_SOLVER,
    seed: int | None = 0,
    rng: np.random.Generator | None = None,
    apso: APSOSettings | None = None,
    sync: str = "time",
) -> Trajectory:
    """:func:`plan_problem` for a problem that :func:`~beztraj.problem.make_problem` built."""
    if apso is not None and not isinstance(apso, APSOSettings):
        raise InputError(f"apso: must be an APSOSettings, got {type(apso).__name__}")
    if not isinstance(solver, str) or solver not in SOLVERS:
        raise InputError(f"solver: unknown solver {solver!r}; choose one of {', '.join(SOLVERS)}")
    if not isinstance(sync, str) or sync not in SYNC_MODES:
        raise InputError(f"sync: unknown mode {sync!r}; choose one of {', '.join(SYNC_MODES)}")
    if rng is not None and not isinstance(rng, np.random.Generator):
        raise InputError(f"rng: must be a numpy.random.Generator, got {type(rng).__name__}")
    seed = as_seed(seed)
    limits = JointMoves(
        distance=np.abs(problem.displacement),
        max_velocity=problem.max_velocity,
        max_acceleration=problem.max_acceleration,
        max_jerk=problem.max_jerk,
    )

    def solve(joints: JointMoves) -> ShapeSolution:
        if solver == "exact":
            return solve_exact(joints)
        # Only the stochastic solver needs a generator (building one costs ~20 us).
        return solve_apso(joints, rng if rng is not None else np.random.default_rng(seed), apso)

    if sync == "phase" and np.any(limits.distance > 0.0):
        solution = share_shape(solve(phase_limits(limits)), limits)
    else:
        solution = solve(limits)
    duration, factors = time_synchronize(solution.durations)
    return Trajectory(problem, solution, float(duration), factors, solver, sync)
