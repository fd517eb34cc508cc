"""Many problems at once: :func:`plan_batch`, vectorized over problems and joints.

Every joint of every problem goes through the same exact solver as
:func:`beztraj.plan` (:mod:`beztraj.solvers.exact`), on one flat array of
``N * n_dof`` joints, followed by the time synchronization of eq 18-19 along the
joint axis. There is no Python loop over problems; the solver works in chunks, so
memory is O(N * n_dof). ``profile="optimal"`` gives the 7-segment profile of every
joint in closed form instead (:mod:`beztraj.optimal.batch`).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal, overload

import numpy as np
from numpy.typing import ArrayLike, NDArray

from beztraj._types import FloatArray
from beztraj.errors import InputError
from beztraj.motion import frozen_array
from beztraj.optimal.batch import OptimalBatchResult, plan_seven_segment_batch
from beztraj.optimal.planner import check_profile
from beztraj.problem import (
    MASKED_MESSAGE,
    MAX_DOF,
    check_numerical_range,
    index_text,
    make_problem,
)
from beztraj.solvers import ShapeSolution, solve_exact
from beztraj.sync import time_synchronize
from beztraj.timing import JointMoves
from beztraj.trajectory import Trajectory

__all__ = ["BatchResult", "plan_batch"]


@dataclass(frozen=True, eq=False)
class BatchResult:
    """Plans of ``N`` problems of ``n_dof`` joints (read-only arrays).

    Attributes
    ----------
    start, goal : ndarray, shape (N, n_dof)
        Positions.
    max_velocity, max_acceleration, max_jerk : ndarray, shape (N, n_dof)
        Limits (broadcast), units/s, units/s², units/s³.
    duration : ndarray, shape (N,)
        Synchronized duration of each problem, s (eq 18).
    joint_durations : ndarray, shape (N, n_dof)
        Minimal duration of each joint alone, s (eq 14).
    sync_factors : ndarray, shape (N, n_dof)
        ``T_k / T`` (eq 19); 0 for a joint that does not move.
    m_t, m_p : ndarray, shape (N, n_dof)
        Optimal shape of each joint.
    normalized_peaks : ndarray, shape (3, N, n_dof)
        Certified ``S_1, S_2, S_3`` of each joint's shape.
    regimes : ndarray of int8, shape (N, n_dof)
        :class:`~beztraj.solvers.solution.Regime` of each joint.

    Examples
    --------
    >>> res = plan_batch([[0.0], [0.0]], [[1.0], [2.0]], [1.0], [2.0], [5.0])
    >>> res.duration.shape, bool(res.duration[1] > res.duration[0])
    ((2,), True)
    >>> round(res.trajectory(0).duration, 5)
    2.06948
    """

    start: FloatArray
    goal: FloatArray
    max_velocity: FloatArray
    max_acceleration: FloatArray
    max_jerk: FloatArray
    duration: FloatArray
    joint_durations: FloatArray
    sync_factors: FloatArray
    m_t: FloatArray
    m_p: FloatArray
    normalized_peaks: FloatArray
    regimes: NDArray[np.int8]

    def __len__(self) -> int:
        return int(self.duration.shape[0])

    def trajectory(self, i: int) -> Trajectory:
        """Problem ``i`` as a :class:`~beztraj.trajectory.Trajectory` (solver ``"exact"``)."""
        n = len(self)
        if isinstance(i, bool) or not isinstance(i, (int, np.integer)) or not -n <= i < n:
            raise InputError(f"i: must be an integer index in [-{n}, {n}), got {i!r}")
        problem = make_problem(
            self.start[i],
            self.goal[i],
            self.max_velocity[i],
            self.max_acceleration[i],
            self.max_jerk[i],
        )
        solution = ShapeSolution(
            m_t=self.m_t[i],
            m_p=self.m_p[i],
            durations=self.joint_durations[i],
            normalized_peaks=self.normalized_peaks[:, i],
            evaluations=0,
            regimes=self.regimes[i],
        )
        return Trajectory(problem, solution, float(self.duration[i]), self.sync_factors[i], "exact")


def _array(name: str, value: ArrayLike) -> FloatArray:
    if isinstance(value, np.ma.MaskedArray):
        raise InputError(f"{name}: {MASKED_MESSAGE}")
    try:
        out = np.asarray(value)
    except (ValueError, TypeError) as exc:  # ragged nested lists
        raise InputError(f"{name}: must be a rectangular array of numbers ({exc})") from None
    if out.dtype.kind not in "iuf":
        raise InputError(f"{name}: must hold real numbers, got dtype {out.dtype}")
    try:
        out = out.astype(np.float64)
    except OverflowError:  # pragma: no cover - integer dtypes always fit a float
        raise InputError(f"{name}: must hold numbers within the float range") from None
    bad = np.flatnonzero(~np.isfinite(out))
    if bad.size:
        k = int(bad[0])
        value_k = float(out.reshape(-1)[k])
        raise InputError(f"{name}[{index_text(k, out.shape)}]: must be finite, got {value_k!r}")
    return out


@overload
def plan_batch(
    start: ArrayLike,
    goal: ArrayLike,
    max_velocity: ArrayLike,
    max_acceleration: ArrayLike,
    max_jerk: ArrayLike,
    *,
    profile: Literal["bezier"] = ...,
    threads: int = 1,
) -> BatchResult: ...


@overload
def plan_batch(
    start: ArrayLike,
    goal: ArrayLike,
    max_velocity: ArrayLike,
    max_acceleration: ArrayLike,
    max_jerk: ArrayLike,
    *,
    profile: str,
    threads: int = 1,
) -> BatchResult | OptimalBatchResult: ...


def plan_batch(
    start: ArrayLike,
    goal: ArrayLike,
    max_velocity: ArrayLike,
    max_acceleration: ArrayLike,
    max_jerk: ArrayLike,
    *,
    profile: str = "bezier",
    threads: int = 1,
) -> BatchResult | OptimalBatchResult:
    """Plan ``N`` problems with the exact solver and time synchronization, vectorized.

    Equal, problem by problem, to ``plan(start[i], goal[i], ..., profile=profile)``
    (solver ``"exact"``, ``sync="time"``).

    Parameters
    ----------
    start, goal : array_like, shape (N, n_dof)
        Joint positions.
    max_velocity, max_acceleration, max_jerk : array_like, shape (N, n_dof) or (n_dof,)
        Limits > 0 (units/s, units/s², units/s³); a single row applies to all.
    profile : {"bezier", "optimal"}
        The profile family: the paper's Bezier (default), or the time-optimal
        7-segment profile in closed form
        (:func:`beztraj.optimal.batch.plan_seven_segment_batch`).
    threads : int, optional
        Threads the compiled solver's loop runs on (the GIL is released); the
        result does not depend on it.

    Returns
    -------
    BatchResult or OptimalBatchResult

    Raises
    ------
    ValueError
        (:class:`~beztraj.errors.InputError`) naming the bad field.
    """
    check_profile(profile)
    if isinstance(threads, bool) or not isinstance(threads, (int, np.integer)) or threads < 1:
        raise InputError(f"threads: must be an integer >= 1, got {threads!r}")
    q0 = _array("start", start)
    if q0.ndim != 2 or q0.shape[0] == 0 or not 0 < q0.shape[1] <= MAX_DOF:
        raise InputError(f"start: must have shape (N, n_dof) with N, n_dof >= 1, got {q0.shape}")
    q1 = _array("goal", goal)
    if q1.shape != q0.shape:
        raise InputError(f"goal: has shape {q1.shape}, expected {q0.shape} (as start)")
    limits = []
    for name, value in (
        ("max_velocity", max_velocity),
        ("max_acceleration", max_acceleration),
        ("max_jerk", max_jerk),
    ):
        arr = _array(name, value)
        if arr.shape not in (q0.shape, q0.shape[1:]):
            raise InputError(
                f"{name}: has shape {arr.shape}, expected {q0.shape} or {q0.shape[1:]}"
            )
        bad = np.flatnonzero(arr <= 0.0)
        if bad.size:
            k = int(bad[0])
            value_k = float(arr.reshape(-1)[k])
            raise InputError(f"{name}[{index_text(k, arr.shape)}]: must be > 0, got {value_k!r}")
        limits.append(np.broadcast_to(arr, q0.shape))
    v, a, j = limits
    check_numerical_range(q0, q1, v, a, j)  # the range make_problem enforces for plan()
    if profile == "optimal":
        return plan_seven_segment_batch(q0, q1, v, a, j)
    distance = np.abs(q1 - q0)
    sol = solve_exact(
        JointMoves(distance.ravel(), v.ravel().copy(), a.ravel().copy(), j.ravel().copy()),
        threads=int(threads),
    )
    shape = q0.shape
    joint_durations = sol.durations.reshape(shape)
    duration, factors = time_synchronize(joint_durations, axis=-1)
    return BatchResult(
        start=frozen_array(q0),
        goal=frozen_array(q1),
        max_velocity=frozen_array(v),
        max_acceleration=frozen_array(a),
        max_jerk=frozen_array(j),
        duration=frozen_array(duration),
        joint_durations=frozen_array(joint_durations),
        sync_factors=frozen_array(factors),
        m_t=frozen_array(sol.m_t.reshape(shape)),
        m_p=frozen_array(sol.m_p.reshape(shape)),
        normalized_peaks=frozen_array(sol.normalized_peaks.reshape((3,) + shape)),
        regimes=_regimes(sol).reshape(shape),
    )


def _regimes(solution: ShapeSolution) -> NDArray[np.int8]:
    """The solver's regimes (:func:`~beztraj.solvers.exact.solve_exact` always sets them)."""
    if solution.regimes is None:
        raise RuntimeError("solve_exact returned no regimes")
    return solution.regimes
