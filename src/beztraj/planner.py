"""Planning a validated problem: shape solver -> synchronization -> trajectory."""

from __future__ import annotations

import numpy as np

from beztraj.errors import InputError
from beztraj.problem import Problem, as_seed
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

__all__ = ["DEFAULT_SOLVER", "plan_problem"]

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
    """:func:`beztraj.api.plan` for an already validated :class:`~beztraj.problem.Problem`."""
    if solver not in SOLVERS:
        raise InputError(f"solver: unknown solver {solver!r}; choose one of {', '.join(SOLVERS)}")
    if sync not in SYNC_MODES:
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
