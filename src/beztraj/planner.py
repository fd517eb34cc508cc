"""Planning a validated problem: shape solver -> synchronization -> trajectory."""

from __future__ import annotations

import numpy as np

from beztraj.errors import InputError
from beztraj.problem import Problem, as_seed
from beztraj.solvers import (
    SOLVERS,
    APSOSettings,
    JointLimits,
    ShapeSolution,
    solve_apso,
    solve_exact,
)
from beztraj.solvers.base import regimes_from_terms
from beztraj.sync import SYNC_MODES, phase_limits, time_synchronize
from beztraj.timing import duration_from_terms, limit_terms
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
    terms = limit_terms(
        peaks, limits.distance, limits.max_velocity, limits.max_acceleration, limits.max_jerk
    )
    return ShapeSolution(
        m_t=np.full(n, shared.m_t[0]),
        m_p=np.full(n, shared.m_p[0]),
        durations=np.where(limits.distance > 0.0, duration_from_terms(terms), 0.0),
        normalized_peaks=peaks,
        evaluations=shared.evaluations,
        regimes=regimes_from_terms(terms),
        cost_history=shared.cost_history,
        best_path=shared.best_path,
    )
