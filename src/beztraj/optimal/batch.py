"""Many 7-segment plans at once: the ``optimal`` family in :func:`beztraj.plan_batch`.

Every joint of every problem is the time-optimal 7-segment profile, re-solved at
its problem's common duration (time synchronization), in closed form on arrays of
shape ``(N, n_dof)``: no Python loop over problems or joints. The result keeps the
phase durations, not the segments (three numbers per joint instead of fourteen);
:meth:`OptimalBatchResult.motion` builds one problem's :class:`OptimalMotion`.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from beztraj._types import FloatArray
from beztraj.errors import InputError
from beztraj.motion import frozen_array
from beztraj.optimal.seven_segment import (
    segments_from_timing,
    synchronized_timing,
)
from beztraj.optimal.trajectory import OptimalMotion
from beztraj.problem import make_problem

__all__ = ["OptimalBatchResult", "plan_seven_segment_batch"]


@dataclass(frozen=True, eq=False)
class OptimalBatchResult:
    """7-segment plans of ``N`` problems of ``n_dof`` joints (read-only arrays).

    Attributes
    ----------
    start, goal : ndarray, shape (N, n_dof)
        Positions.
    max_velocity, max_acceleration, max_jerk : ndarray, shape (N, n_dof)
        Limits, units/s, units/s², units/s³.
    duration : ndarray, shape (N,)
        Common duration of each problem, s.
    joint_durations : ndarray, shape (N, n_dof)
        Time-optimal duration of each joint alone, s.
    sync_factors : ndarray, shape (N, n_dof)
        ``T_k / T``; 0 for a problem that does not move.
    pulse, plateau, cruise : ndarray, shape (N, n_dof)
        Phase durations ``t_j, t_a, t_c`` of each joint's synchronized profile, s
        (see :mod:`beztraj.optimal.seven_segment`).
    peak_velocity, peak_acceleration, peak_jerk : ndarray, shape (N, n_dof)
        Certified suprema of the synchronized motion (closed form).

    Examples
    --------
    >>> res = plan_seven_segment_batch(
    ...     np.zeros((2, 1)), [[0.8], [0.0]], np.full((2, 1), 1.24), np.full((2, 1), 6.0),
    ...     np.full((2, 1), 80.0))
    >>> res.duration.round(9).tolist(), res.motion(0).peak_velocity.round(12).tolist()
    ([0.926827957, 0.0], [1.24])
    """

    start: FloatArray
    goal: FloatArray
    max_velocity: FloatArray
    max_acceleration: FloatArray
    max_jerk: FloatArray
    duration: FloatArray
    joint_durations: FloatArray
    sync_factors: FloatArray
    pulse: FloatArray
    plateau: FloatArray
    cruise: FloatArray
    peak_velocity: FloatArray
    peak_acceleration: FloatArray
    peak_jerk: FloatArray

    #: Profile family name.
    profile = "optimal"

    def __len__(self) -> int:
        return int(self.duration.shape[0])

    def motion(self, i: int) -> OptimalMotion:
        """Problem ``i`` as an :class:`~beztraj.optimal.trajectory.OptimalMotion`."""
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
        h, jerk0, snap = segments_from_timing(
            self.pulse[i], self.plateau[i], self.cruise[i], self.max_jerk[i]
        )
        peaks = np.stack(
            [
                self.peak_velocity[i],
                self.peak_acceleration[i],
                self.peak_jerk[i],
                np.zeros(problem.n_dof),
            ]
        )
        return OptimalMotion.from_trusted(
            problem, h, jerk0, snap, self.joint_durations[i].copy(), peaks, float(self.duration[i])
        )

    #: The same as :meth:`motion`, under the name :class:`beztraj.BatchResult` uses.
    trajectory = motion


def plan_seven_segment_batch(
    start: FloatArray,
    goal: FloatArray,
    max_velocity: FloatArray,
    max_acceleration: FloatArray,
    max_jerk: FloatArray,
) -> OptimalBatchResult:
    """Time-synchronized 7-segment plans of ``N`` validated problems, vectorized.

    Equal, problem by problem and to the bit, to
    ``plan_optimal(make_problem(start[i], ...))``: both run the compiled
    :func:`~beztraj.optimal.seven_segment.synchronized_timing` pass.

    Parameters
    ----------
    start, goal, max_velocity, max_acceleration, max_jerk : ndarray, shape (N, n_dof)
        Validated positions and limits (``> 0``), as :func:`beztraj.plan_batch` checks them.

    Returns
    -------
    OptimalBatchResult
    """
    distance = np.abs(goal - start)
    v, a, j = max_velocity, max_acceleration, max_jerk
    timing, joint_durations, duration = synchronized_timing(distance, v, a, j)
    t_j, t_a, t_c, v_p, a_p = timing
    with np.errstate(divide="ignore", invalid="ignore"):
        factors = np.where(duration[:, None] > 0.0, joint_durations / duration[:, None], 0.0)
    return OptimalBatchResult(
        start=frozen_array(start),
        goal=frozen_array(goal),
        max_velocity=frozen_array(v),
        max_acceleration=frozen_array(a),
        max_jerk=frozen_array(j),
        duration=frozen_array(duration),
        joint_durations=frozen_array(joint_durations),
        sync_factors=frozen_array(factors),
        pulse=frozen_array(t_j),
        plateau=frozen_array(t_a),
        cruise=frozen_array(t_c),
        peak_velocity=frozen_array(v_p),
        peak_acceleration=frozen_array(a_p),
        peak_jerk=frozen_array(np.where(t_j > 0.0, j, 0.0)),
    )
